/* test_faults.c: failures get their documented code and a message, never a
 * crash or a leak: OpenCL program build, buffer allocation and enqueue
 * failures injected through link-time wrapping (cl_wrap.c), a missing
 * device, absurd frame sizes, and the n-th host allocation failing for
 * every n along a whole load + render. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cl_wrap.h"
#include "util.h"

static glint_scene *small_scene(test_env *e)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    const double xy[] = {4, 4, 60, 4, 4, 60};
    test_ortho_pixels(s, 64, 64);
    test_add_screen_tris(s, 64, 64, xy, 1, 0, mat, NULL);
    return s;
}

static void test_build_failure(void **state)
{
    test_env *e = *state;
    /* a fresh context: the programs of the group's context are cached */
    glint_context_desc d = GLINT_CONTEXT_DESC_INIT;
    d.log = e->ctx->host.log;
    d.log_user = e;
    glint_context *ctx;
    assert_int_equal(glint_context_create(&d, &ctx), GLINT_OK);
    glint_scene *s;
    assert_int_equal(glint_scene_create(ctx, &s), GLINT_OK);
    glint_frame *f;
    glint_frame_desc fd = {sizeof(glint_frame_desc), 32, 32};
    assert_int_equal(glint_frame_create(ctx, &fd, &f), GLINT_OK);
    test_env_clear(e);
    cl_wrap.fail_build = 1;
    assert_int_equal(glint_render(ctx, s, NULL, f), GLINT_ERROR_BUILD);
    assert_int_equal(e->last_code, GLINT_ERROR_BUILD);
    assert_non_null(strstr(e->last_error, "build failed"));
    assert_non_null(strstr(e->last_error, "-DGLINT_")); /* the options are named */
    cl_wrap.fail_build = 0;
    assert_int_equal(glint_render(ctx, s, NULL, f), GLINT_OK); /* recovers */
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    glint_context_destroy(ctx);
}

static void test_buffer_failure_every_call(void **state)
{
    test_env *e = *state;
    glint_scene *s = small_scene(e);
    /* fail the n-th buffer creation of frame create + render, for every n */
    for (long n = 1;; ++n) {
        test_env_clear(e);
        cl_wrap.buffer_calls = 0;
        cl_wrap.fail_buffer = n;
        glint_scene_destroy(s); /* fresh scene: its upload creates buffers too */
        cl_wrap.fail_buffer = 0;
        s = small_scene(e);
        cl_wrap.fail_buffer = n;
        glint_frame *f = NULL;
        glint_frame_desc fd = {sizeof(glint_frame_desc), 64, 64};
        glint_result r = glint_frame_create(e->ctx, &fd, &f);
        if (r == GLINT_OK)
            r = glint_render(e->ctx, s, NULL, f);
        long calls = cl_wrap.buffer_calls;
        cl_wrap.fail_buffer = 0;
        glint_frame_destroy(f);
        if (calls < n) { /* every buffer creation has been failed once */
            assert_int_equal(r, GLINT_OK);
            assert_true(n > 5);
            break;
        }
        assert_int_equal(r, CL_MEM_OBJECT_ALLOCATION_FAILURE);
        assert_int_equal(e->last_code, CL_MEM_OBJECT_ALLOCATION_FAILURE);
        assert_non_null(strstr(e->last_error, "bytes"));
    }
    glint_scene_destroy(s);
}

static void test_enqueue_failure(void **state)
{
    test_env *e = *state;
    glint_scene *s = small_scene(e);
    glint_frame *f;
    glint_frame_desc fd = {sizeof(glint_frame_desc), 64, 64};
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    for (long n = 1; n <= 4; ++n) { /* vertex, setup, chunks, raster (which encodes) */
        test_env_clear(e);
        cl_wrap.fail_enqueue = n;
        assert_int_equal(glint_render(e->ctx, s, NULL, f), CL_OUT_OF_RESOURCES);
        assert_non_null(strstr(e->last_error, "clEnqueueNDRangeKernel"));
        glint_image im = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_ERROR_NOT_READY);
    }
    cl_wrap.fail_enqueue = 0;
    assert_int_equal(glint_render(e->ctx, s, NULL, f), GLINT_OK);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

static void capture(void *user, glint_log_level level, glint_result code, const char *msg)
{
    snprintf(user, 512, "%s", msg);
}

static void test_no_device(void **state)
{
    char msg[512] = "";
    glint_context_desc d = GLINT_CONTEXT_DESC_INIT;
    d.device = "no such device anywhere";
    d.log = capture;
    d.log_user = msg;
    glint_context *ctx = (glint_context *)1;
    assert_int_equal(glint_context_create(&d, &ctx), GLINT_ERROR_NO_DEVICE);
    assert_null(ctx);
    assert_non_null(strstr(msg, "no such device anywhere"));
    d.device = "7:7";
    assert_int_equal(glint_context_create(&d, &ctx), GLINT_ERROR_NO_DEVICE);
    d.device = "0:0"; /* the index form works */
    assert_int_equal(glint_context_create(&d, &ctx), GLINT_OK);
    glint_context_destroy(ctx);
    /* an allocator needs both functions */
    glint_context_desc bad = GLINT_CONTEXT_DESC_INIT;
    bad.allocator.alloc = (void *(*)(void *, size_t))1;
    assert_int_equal(glint_context_create(&bad, &ctx), GLINT_ERROR_INVALID_ARGUMENT);
    glint_device_info info[4];
    info[0].size = sizeof info[0];
    uint32_t n = 0;
    assert_int_equal(glint_device_list(info, 4, &n), GLINT_OK);
    assert_true(n >= 1);
    assert_int_equal(glint_device_list(NULL, 1, &n), GLINT_ERROR_INVALID_ARGUMENT);
}

static void test_absurd_sizes(void **state)
{
    test_env *e = *state;
    glint_frame *f = NULL;
    glint_frame_desc fd = {sizeof(glint_frame_desc), GLINT_FRAME_MAX_SIDE + 1, 16};
    test_env_clear(e);
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_ERROR_TOO_LARGE);
    assert_null(f);
    assert_non_null(strstr(e->last_error, "32768 x 16"));
    assert_non_null(strstr(e->last_error, "largest side, 32767"));
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    glint_scene *s = small_scene(e);
    fd.width = fd.height = 16;
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    glint_encode_desc ed = GLINT_ENCODE_DESC_INIT;
    ed.gamma = -1;
    rd.encode = &ed;
    assert_int_equal(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT);
    rd.encode = NULL;
    rd.local_size = 3;
    assert_int_equal(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT);
    rd.local_size = 0;
    rd.interp = (glint_interp)7;
    assert_int_equal(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT);
    rd.interp = GLINT_INTERP_PERSPECTIVE;
    rd.lanes = 4; /* 0, 8 or 16 */
    assert_int_equal(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(e->last_error, "lanes 4: 0 (the device"));
    assert_int_equal(glint_render(e->ctx, NULL, NULL, f), GLINT_ERROR_INVALID_ARGUMENT);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* ------------------------------------------------------------ allocator */

/* Fail the n-th host allocation for every n along context creation, a glTF
 * load, a render, readback and a PNG write: every failure is a clean error
 * and nothing allocated through the hook is left behind. */
static void test_allocation_failure_every_n(void **state)
{
    char dir[] = "/tmp/glint-faults-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char png[64];
    snprintf(png, sizeof png, "%s/x.png", dir);
    long total = -1;
    for (long n = 1;; ++n) {
        test_alloc a = {0};
        a.fail_at = n;
        glint_context_desc d = GLINT_CONTEXT_DESC_INIT;
        d.allocator = test_alloc_hooks(&a);
        glint_context *ctx = NULL;
        glint_scene *s = NULL;
        glint_frame *f = NULL;
        glint_result r = glint_context_create(&d, &ctx);
        if (!r)
            r = glint_scene_load_file(ctx, "scenes/primitives.gltf", &s);
        glint_frame_desc fd = {sizeof(glint_frame_desc), 96, 64};
        if (!r)
            r = glint_frame_create(ctx, &fd, &f);
        if (!r)
            r = glint_render(ctx, s, NULL, f);
        if (!r)
            r = glint_frame_write(f, png);
        glint_frame_destroy(f);
        glint_scene_destroy(s);
        glint_context_destroy(ctx);
        assert_int_equal(a.live, 0); /* no leak through the hook */
        if (a.allocs < n) { /* the whole sequence ran without reaching n */
            assert_int_equal(r, GLINT_OK);
            total = a.allocs;
            break;
        }
        if (r != GLINT_ERROR_OUT_OF_MEMORY)
            fail_msg("allocation %ld failed: got %s", n, glint_result_name(r));
    }
    printf("  %ld allocations along the path, each failed once\n", total);
    assert_true(total > 10);
    remove(png);
    rmdir(dir);
}

int main(int argc, char **argv)
{
    /* every build a real one, so that an injected build failure is the
     * render's, and every host allocation one a render needs (the binary
     * cache treats its own failures as misses: tests/test_program_cache.c) */
    setenv("GLINT_CACHE_DIR", "off", 1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_build_failure),
        cmocka_unit_test(test_buffer_failure_every_call),
        cmocka_unit_test(test_enqueue_failure),
        cmocka_unit_test(test_no_device),
        cmocka_unit_test(test_absurd_sizes),
        cmocka_unit_test(test_allocation_failure_every_n),
    };
    return test_main(argc, argv, "faults", tests, test_env_setup, test_env_teardown);
}
