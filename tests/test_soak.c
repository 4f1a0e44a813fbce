/* test_soak.c: one context renders frame after frame while the scene, its
 * lights, the camera, the frame size and the shading change between them,
 * with failures injected on purpose (a bad render option, an absurd frame,
 * a light with a NaN position); afterwards every frame's image is rendered
 * again by a fresh context from the same state and must be the same bytes;
 * the states come round twice (or every GLINT_SOAK_PERIOD frames), each
 * frame is the bytes of its twin in the first round, device_bytes repeat,
 * glint's own host memory (counted through the context's allocator) is the
 * same to the byte at every round's end, and so are the C heap's bytes in
 * use within 1 MiB, and the resident set within 8 MiB (PoCL's and the C
 * library's slack).
 * GLINT_SOAK_FIRST starts at another state and GLINT_SOAK_VERBOSE prints each
 * frame's resident set, to look closer.
 * GLINT_SOAK_FRAMES sets the length (default 100, in make test; the bench's
 * soak, make bench-soak, runs 10^4 in rounds of 50 states). */
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "util.h"

static const char *const soak_scenes[] = {"scenes/quad.gltf", "scenes/demo.gltf",
                                          "scenes/shadows.gltf", "scenes/glass.gltf",
                                          "scenes/primitives.gltf"};
#define NSCENES (sizeof soak_scenes / sizeof soak_scenes[0])

/* Everything a frame is rendered from: rebuilt the same in any context. */
typedef struct soak_state {
    uint32_t scene, extra_lights, width, height;
    float angle, height_frac;
    glint_shading shading;
} soak_state;

static uint32_t hash(uint32_t x)
{
    x ^= x >> 16, x *= 0x7feb352du, x ^= x >> 15, x *= 0x846ca68bu, x ^= x >> 16;
    return x;
}

/* Frame i's state: the scene changes every 5 frames, the lights every 3,
 * the camera every frame, the size every 4, the shading every 2. */
static soak_state state_of(uint32_t i)
{
    soak_state s;
    s.scene = hash(i / 5) % NSCENES;
    s.extra_lights = hash(i / 3 + 1000) % 4;
    s.width = 16 + hash(i / 4 + 2000) % 81, s.height = 9 + hash(i / 4 + 3000) % 56;
    s.angle = (float)(hash(i + 4000) % 360) * 0.0174533f;
    s.height_frac = (float)(hash(i + 5000) % 100) / 100.0f;
    s.shading = (glint_shading)(hash(i / 2 + 6000) % 3);
    return s;
}

/* A camera on a circle around the scene's box, looking at its centre
 * (camera -> world, column-major: right, up, back, eye). */
static void look_at(const glint_scene_info *info, const soak_state *st, float m[16])
{
    float c[3], r = 0;
    for (int k = 0; k < 3; ++k) {
        c[k] = (info->bounds_min[k] + info->bounds_max[k]) / 2;
        const float d = info->bounds_max[k] - info->bounds_min[k];
        r += d * d;
    }
    r = sqrtf(r) * 1.2f + 1e-3f;
    const float eye[3] = {c[0] + r * cosf(st->angle), c[1] + r * (0.2f + st->height_frac),
                          c[2] + r * sinf(st->angle)};
    float z[3] = {eye[0] - c[0], eye[1] - c[1], eye[2] - c[2]}; /* back */
    float l = sqrtf(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (int k = 0; k < 3; ++k)
        z[k] /= l;
    float x[3] = {z[2], 0, -z[0]}; /* up (0,1,0) x back */
    l = sqrtf(x[0] * x[0] + x[2] * x[2]);
    x[0] /= l, x[2] /= l;
    const float y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                        z[0] * x[1] - z[1] * x[0]};
    const float cols[4][3] = {{x[0], x[1], x[2]}, {y[0], y[1], y[2]}, {z[0], z[1], z[2]},
                              {eye[0], eye[1], eye[2]}};
    for (int j = 0; j < 4; ++j) {
        for (int k = 0; k < 3; ++k)
            m[4 * j + k] = cols[j][k];
        m[4 * j + 3] = j == 3 ? 1.0f : 0.0f;
    }
}

/* The extra point lights of the state, above the scene's box. */
static void add_lights(glint_scene *s, const glint_scene_info *info, const soak_state *st)
{
    for (uint32_t k = 0; k < st->extra_lights; ++k) {
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = GLINT_LIGHT_TYPE_POINT;
        for (int a = 0; a < 3; ++a) {
            const float t = (float)(hash(st->scene * 16 + k * 3 + (uint32_t)a) % 1000) / 1000.0f;
            l.position[a] = info->bounds_min[a] + t * (info->bounds_max[a] - info->bounds_min[a]);
        }
        l.position[1] = info->bounds_max[1] + 0.5f * (info->bounds_max[1] - info->bounds_min[1]);
        l.color[0] = 1, l.color[1] = 0.9f, l.color[2] = 0.8f;
        l.intensity = 2;
        l.attenuation = GLINT_ATTENUATION_EMPIRICAL;
        l.a[0] = 1, l.a[1] = 0.1f, l.a[2] = 0.01f;
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    }
}

static glint_scene *build(glint_context *ctx, const soak_state *st)
{
    glint_scene *s = NULL;
    assert_int_equal(glint_scene_load_file(ctx, soak_scenes[st->scene], &s), GLINT_OK);
    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    assert_int_equal(glint_scene_get_info(s, &info), GLINT_OK);
    add_lights(s, &info, st);
    return s;
}

static void set_camera(glint_scene *s, const soak_state *st)
{
    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    assert_int_equal(glint_scene_get_info(s, &info), GLINT_OK);
    float m[16];
    look_at(&info, st, m);
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.transform = m;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
}

/* Renders s as st says into *f (created or resized as needed); a malloc'd
 * copy of its RGB8 image; *bytes gets device_bytes. */
static uint8_t *render(glint_context *ctx, glint_scene *s, const soak_state *st, glint_frame **f,
                       uint64_t *bytes)
{
    if (*f) {
        glint_frame_destroy(*f);
        *f = NULL;
    }
    glint_frame_desc fd = GLINT_FRAME_DESC_INIT;
    fd.width = st->width, fd.height = st->height;
    assert_int_equal(glint_frame_create(ctx, &fd, f), GLINT_OK);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shading = st->shading;
    assert_int_equal(glint_render(ctx, s, &rd, *f), GLINT_OK);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(*f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
    const size_t n = (size_t)st->width * st->height * 3;
    uint8_t *copy = malloc(n);
    assert_non_null(copy);
    memcpy(copy, im.data, n);
    glint_render_stats stats = GLINT_RENDER_STATS_INIT;
    assert_int_equal(glint_frame_get_stats(*f, &stats), GLINT_OK);
    *bytes = stats.device_bytes;
    return copy;
}

static size_t resident_bytes(void)
{
    unsigned long size = 0, rss = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f)
        return 0;
    if (fscanf(f, "%lu %lu", &size, &rss) != 2)
        rss = 0;
    fclose(f);
    return (size_t)rss * (size_t)sysconf(_SC_PAGESIZE);
}

/* Failures on purpose, between frames: each returns its code and leaves
 * the context, the scene and the frame as they were. */
static void inject(test_env *env, uint32_t i, glint_scene *s, glint_frame *f)
{
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    glint_frame *bad = NULL;
    glint_frame_desc fd = GLINT_FRAME_DESC_INIT;
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    switch (i % 3) {
    case 0:
        rd.shading = GLINT_SHADING_ADAPTIVE, rd.tolerance = -1;
        assert_error(glint_render(env->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT, "tolerance");
        break;
    case 1:
        fd.width = GLINT_FRAME_MAX_SIDE + 1;
        assert_int_not_equal(glint_frame_create(env->ctx, &fd, &bad), GLINT_OK);
        assert_null(bad);
        break;
    default:
        l.type = GLINT_LIGHT_TYPE_POINT;
        l.position[0] = NAN;
        assert_int_not_equal(glint_scene_add_light(s, &l), GLINT_OK);
        break;
    }
}

/* glint's own host memory, counted through the context's allocator. */
typedef struct counted {
    size_t live_bytes, live_blocks;
} counted;

static void *counted_alloc(void *user, size_t size)
{
    counted *c = user;
    size_t *p = malloc(size + 16);
    if (!p)
        return NULL;
    p[0] = size;
    c->live_bytes += size, c->live_blocks++;
    return (char *)p + 16;
}

static void counted_free(void *user, void *ptr)
{
    if (!ptr)
        return;
    counted *c = user;
    size_t *p = (size_t *)((char *)ptr - 16);
    c->live_bytes -= p[0], c->live_blocks--;
    free(p);
}

static void test_soak(void **state)
{
    (void)state;
    counted mem = {0, 0};
    const glint_allocator counting = {counted_alloc, counted_free, &mem};
    void *est = NULL;
    assert_int_equal(test_env_setup_with(&est, &counting), 0);
    test_env *env = est;
    const char *fs = getenv("GLINT_SOAK_FRAMES");
    const uint32_t frames = fs && atoi(fs) > 0 ? (uint32_t)atoi(fs) : 100;
    uint8_t **images = calloc(frames, sizeof *images); /* the first round's */
    uint64_t *dev = calloc(frames, sizeof *dev);
    assert_non_null(images);
    assert_non_null(dev);
    glint_scene *s = NULL;
    glint_frame *f = NULL;
    /* two rounds of the same states: the first builds every program the
     * states need (the context keeps up to GLINT_MAX_PROGRAMS of them) and
     * is the warm-up; over the second the resident set must stay flat, and
     * every frame is the bytes of its twin in the first */
    const char *ps = getenv("GLINT_SOAK_PERIOD"); /* a shorter cycle: a leak's slope */
    const uint32_t period = ps && atoi(ps) > 0 ? (uint32_t)atoi(ps) : frames > 1 ? frames / 2 : 1;
    const char *os = getenv("GLINT_SOAK_FIRST"); /* the states from this one (to look closer) */
    const uint32_t first = os && atoi(os) > 0 ? (uint32_t)atoi(os) : 0;
    soak_state prev = {UINT32_MAX, 0, 0, 0, 0, 0, GLINT_SHADING_GOURAUD};
    size_t rss_warm = 0, rss_end = 0; /* at the end of the first round, and of the last */
    size_t mem_warm = 0, mem_end = 0;  /* glint's own host bytes, likewise */
    size_t heap_warm = 0, heap_end = 0; /* the C heap's bytes in use (everyone's), likewise */
    for (uint32_t i = 0; i < frames; ++i) {
        const soak_state st = state_of(first + i % period);
        if (!s || st.scene != prev.scene || st.extra_lights != prev.extra_lights) {
            glint_scene_destroy(s); /* the scene and its lights change */
            s = build(env->ctx, &st);
        }
        set_camera(s, &st); /* the camera changes in place */
        uint64_t bytes;
        uint8_t *img = render(env->ctx, s, &st, &f, &bytes);
        if (i % 7 == 3)
            inject(env, i, s, f);
        prev = st;
        const size_t rss = resident_bytes();
        if ((i + 1) % period == 0) {
            const size_t heap = mallinfo2().uordblks;
            if (i + 1 == period)
                rss_warm = rss, mem_warm = mem.live_bytes, heap_warm = heap;
            rss_end = rss, mem_end = mem.live_bytes, heap_end = heap;
        }
        if (getenv("GLINT_SOAK_VERBOSE"))
            printf("    frame %u: scene %u, shading %d, %u x %u: resident %.1f MiB\n", i, st.scene,
                   (int)st.shading, st.width, st.height, rss / 1048576.0);
        if (i < period) { /* the first round's images are kept, the others compared */
            images[i] = img, dev[i] = bytes;
        } else {
            const uint32_t twin = i % period; /* the same state, the first round */
            if (memcmp(img, images[twin], (size_t)st.width * st.height * 3) != 0)
                fail_msg("frame %u: not the bytes of frame %u, the same state", i, twin);
            assert_true(bytes == dev[twin]);
            free(img);
        }
    }
    /* the first state again, in the same context: the same bytes and memory */
    const soak_state s0 = state_of(first);
    glint_scene_destroy(s);
    s = build(env->ctx, &s0);
    set_camera(s, &s0);
    uint64_t dev0;
    uint8_t *again = render(env->ctx, s, &s0, &f, &dev0);
    assert_memory_equal(again, images[0], (size_t)s0.width * s0.height * 3);
    assert_true(dev0 == dev[0]);
    free(again);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    /* the same state ends each round: what the resident set gained since
     * the first round's end is what the rounds after it kept: nothing of
     * glint's, the allocators' slack (the bound; a program evicted from the
     * LRU, GLINT_MAX_PROGRAMS, and rebuilt cost PoCL ~1 MiB it kept) */
    const double growth = rss_end > rss_warm ? (double)(rss_end - rss_warm) : 0.0;
    const double bound = 8.0 * 1048576.0;
    printf("  %u frames (%u states, %u rounds): resident set %.1f MiB after the first round, "
           "%.1f MiB after the last (growth %.2f MiB; bound %.1f MiB)\n",
           frames, period, frames / period, rss_warm / 1048576.0, rss_end / 1048576.0,
           growth / 1048576.0, bound / 1048576.0);
    printf("  glint's own host memory: %zu bytes after the first round, %zu after the last; the C "
           "heap in use (PoCL's too): %.1f MiB, %.1f MiB\n",
           mem_warm, mem_end, heap_warm / 1048576.0, heap_end / 1048576.0);
    if (frames >= 2 * period) {
        assert_true(mem_end == mem_warm); /* glint keeps nothing from a frame */
        assert_true(heap_end <= heap_warm + 1048576); /* nor does anyone else */
#if !defined(__SANITIZE_ADDRESS__) /* ASan's quarantine keeps freed memory resident:
                                      LeakSanitizer checks instead */
        assert_true(growth <= bound); /* PoCL's and the C library's slack */
#else
        (void)bound;
#endif
    }
    /* every state against a fresh context's render of it */
    uint32_t checked = 0;
    for (uint32_t i = 0; i < period; ++i) {
        const soak_state st = state_of(first + i);
        void *fst = NULL;
        assert_int_equal(test_env_setup(&fst), 0);
        test_env *fresh = fst;
        glint_scene *fs2 = build(fresh->ctx, &st);
        set_camera(fs2, &st);
        glint_frame *ff = NULL;
        uint64_t dv;
        uint8_t *img = render(fresh->ctx, fs2, &st, &ff, &dv);
        if (memcmp(img, images[i], (size_t)st.width * st.height * 3) != 0)
            fail_msg("frame %u (%s, %u x %u, shading %d, %u extra lights): not the fresh "
                     "context's bytes",
                     i, soak_scenes[st.scene], st.width, st.height, (int)st.shading,
                     st.extra_lights);
        assert_true(dv == dev[i]);
        free(img);
        glint_frame_destroy(ff);
        glint_scene_destroy(fs2);
        test_env_teardown(&fst);
        checked++;
    }
    printf("  %u states: every frame equals a fresh context's render of its state\n", checked);
    test_env_teardown(&est);
    assert_int_equal(mem.live_blocks, 0); /* and nothing is left once the context is gone */
    for (uint32_t i = 0; i < period; ++i)
        free(images[i]);
    free(images);
    free(dev);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_soak),
    };
    return test_main(argc, argv, "soak", tests, NULL, NULL);
}
