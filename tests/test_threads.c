/* test_threads.c: the thread-safety rule of include/glint.h. Two threads,
 * each with its own context, loading and rendering different scenes at
 * the same time (context creation, kernel builds, uploads, renders and
 * readbacks all overlapping) give the same bytes as the same work done one
 * job after the other. Failures in a thread are returned, not asserted
 * (cmocka's assertions jump, and only on the main thread). */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

typedef struct job {
    const char *scene;
    glint_shading shading;
    uint32_t w, h;
    /* results */
    glint_result r;
    char error[512];
    uint8_t *rgb8;
    float *linear;
} job;

static void keep_first_error(void *user, glint_log_level level, glint_result code, const char *msg)
{
    job *j = user;
    if (level == GLINT_LOG_LEVEL_ERROR && !j->error[0])
        snprintf(j->error, sizeof j->error, "%s", msg);
}

/* Copies an image of n bytes out of the frame (it lives until the next
 * render or destroy). */
static glint_result copy_image(glint_frame *f, glint_image_kind kind, size_t n, void **out)
{
    glint_image im = GLINT_IMAGE_INIT;
    glint_result r = glint_frame_get_image(f, kind, &im);
    if (r != GLINT_OK)
        return r;
    if (!(*out = malloc(n)))
        return GLINT_ERROR_OUT_OF_MEMORY;
    memcpy(*out, im.data, n);
    return GLINT_OK;
}

/* The whole life of a render: its own context, scene, frame. */
static void *run_job(void *arg)
{
    job *j = arg;
    j->error[0] = 0;
    j->rgb8 = NULL;
    j->linear = NULL;
    glint_context_desc cd = GLINT_CONTEXT_DESC_INIT;
    cd.device = getenv("GLINT_DEVICE");
    cd.log = keep_first_error;
    cd.log_user = j;
    glint_context *ctx = NULL;
    glint_scene *s = NULL;
    glint_frame *f = NULL;
    glint_result r = glint_context_create(&cd, &ctx);
    if (r == GLINT_OK)
        r = glint_scene_load_file(ctx, j->scene, &s);
    glint_frame_desc fd = {sizeof(glint_frame_desc), j->w, j->h};
    if (r == GLINT_OK)
        r = glint_frame_create(ctx, &fd, &f);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shading = j->shading;
    if (r == GLINT_OK)
        r = glint_render(ctx, s, &rd, f);
    const size_t px = (size_t)j->w * j->h;
    if (r == GLINT_OK)
        r = copy_image(f, GLINT_IMAGE_KIND_RGB8, px * 3, (void **)&j->rgb8);
    if (r == GLINT_OK)
        r = copy_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, px * 3 * sizeof(float), (void **)&j->linear);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    glint_context_destroy(ctx);
    j->r = r;
    return NULL;
}

static void check_ok(const job *j)
{
    if (j->r != GLINT_OK)
        fail_msg("%s: %s: %s", j->scene, glint_result_name(j->r), j->error);
}

static void free_job(job *j)
{
    free(j->rgb8);
    free(j->linear);
    j->rgb8 = NULL;
    j->linear = NULL;
}

/* Different scenes and both shading modes: the Gouraud demo (every light
 * type) and per-pixel shading of the area-light scene. */
static void test_concurrent_equals_sequential(void **state)
{
    (void)state;
    job seq[2] = {{"scenes/demo.gltf", GLINT_SHADING_GOURAUD, 320, 180, 0, "", NULL, NULL},
                  {"scenes/area_light.gltf", GLINT_SHADING_PHONG, 240, 135, 0, "", NULL, NULL}};
    for (int k = 0; k < 2; ++k) {
        run_job(&seq[k]);
        check_ok(&seq[k]);
    }
    for (int round = 0; round < 3; ++round) {
        job conc[2] = {seq[0], seq[1]};
        pthread_t t[2];
        for (int k = 0; k < 2; ++k)
            assert_int_equal(pthread_create(&t[k], NULL, run_job, &conc[k]), 0);
        for (int k = 0; k < 2; ++k)
            assert_int_equal(pthread_join(t[k], NULL), 0);
        for (int k = 0; k < 2; ++k) {
            check_ok(&conc[k]);
            const size_t px = (size_t)seq[k].w * seq[k].h;
            if (memcmp(conc[k].rgb8, seq[k].rgb8, px * 3) ||
                memcmp(conc[k].linear, seq[k].linear, px * 3 * sizeof(float)))
                fail_msg("round %d: %s rendered alongside another context differs from its "
                         "render alone",
                         round, seq[k].scene);
            free_job(&conc[k]);
        }
    }
    for (int k = 0; k < 2; ++k)
        free_job(&seq[k]);
}

/* The same scene in both threads at once (the same kernel program built
 * by two contexts concurrently, the same file read twice). */
static void test_same_scene_twice_at_once(void **state)
{
    (void)state;
    job alone = {"scenes/two_sided.gltf", GLINT_SHADING_GOURAUD, 200, 150, 0, "", NULL, NULL};
    run_job(&alone);
    check_ok(&alone);
    job conc[2] = {alone, alone};
    pthread_t t[2];
    for (int k = 0; k < 2; ++k)
        assert_int_equal(pthread_create(&t[k], NULL, run_job, &conc[k]), 0);
    for (int k = 0; k < 2; ++k)
        assert_int_equal(pthread_join(t[k], NULL), 0);
    for (int k = 0; k < 2; ++k) {
        check_ok(&conc[k]);
        assert_memory_equal(conc[k].rgb8, alone.rgb8, (size_t)200 * 150 * 3);
        free_job(&conc[k]);
    }
    free_job(&alone);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_concurrent_equals_sequential),
        cmocka_unit_test(test_same_scene_twice_at_once),
    };
    return test_main(argc, argv, "threads", tests, NULL, NULL);
}
