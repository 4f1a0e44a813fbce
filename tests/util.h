/* util.h: shared test fixtures: a context with a capturing logger, and
 * scene-building shortcuts. */
#ifndef GLINT_TEST_UTIL_H
#define GLINT_TEST_UTIL_H
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "../host/render.h"

typedef struct test_env {
    glint_context *ctx;
    int errors, warnings;
    glint_result last_code;
    char last_error[2048], last_warning[2048];
} test_env;

#define assert_near(a, b) assert_float_equal((a), (b), 1e-5)
#define assert_contains(text, part)                                     \
    do {                                                                \
        if (!strstr((text), (part)))                                    \
            fail_msg("\"%s\" does not contain \"%s\"", (text), (part)); \
    } while (0)
/* call fails with code, logging exactly one error that contains part
 * (needs the test_env *env in scope) */
#define assert_error(call, code, part)                    \
    do {                                                  \
        int errors_before = env->errors;                  \
        assert_int_equal((call), (code));                 \
        assert_int_equal(env->errors, errors_before + 1); \
        assert_int_equal(env->last_code, (code));         \
        assert_contains(env->last_error, (part));         \
    } while (0)

/* The one shape of a suite's main: argv[1], when given, filters the tests
 * by name (cmocka's pattern), then the group runs. */
#define test_main(argc, argv, name, tests, setup, teardown)                  \
    ((argc) > 1 ? cmocka_set_test_filter((argv)[1]) : (void)0,               \
     cmocka_run_group_tests_name(name, tests, setup, teardown))

/* cmocka group setup/teardown: *state = test_env * */
int test_env_setup(void **state);
/* The same with the context's allocator (NULL: malloc/free). */
int test_env_setup_with(void **state, const glint_allocator *allocator);
int test_env_teardown(void **state);
void test_env_clear(test_env *e);

/* Orthographic camera where one world unit is one pixel: screen point
 * (sx, sy) (pixels, y down) is world (sx - W/2, H/2 - sy), at z = 0. */
void test_ortho_pixels(glint_scene *s, uint32_t w, uint32_t h);
/* Adds triangles given in screen pixels (x, y pairs, y down) at world z,
 * all with material mat, facing +Z (normals (0,0,1)); colors may be NULL. */
void test_add_screen_tris(glint_scene *s, uint32_t w, uint32_t h, const double *xy, uint32_t ntri,
                          float z, uint32_t mat, const float *colors);
/* A material that shows kd * COLOR_0 under a unit directional light along -Z
 * (kd = 1, ka = ks = 0): the pixel value is the interpolated vertex colour. */
uint32_t test_flat_material(glint_scene *s);
void test_add_front_light(glint_scene *s);

/* Renders with coverage counting: out[p] = number of triangles covering
 * pixel centre p. */
void test_coverage(test_env *e, glint_scene *s, uint32_t w, uint32_t h, float *out);
/* Renders and returns the frame (caller destroys). */
glint_frame *test_render(test_env *e, glint_scene *s, uint32_t w, uint32_t h,
                         const glint_render_desc *desc);
/* The vertex stage's output of the last render of s into f (malloc'd, all
 * GLINT_VOUT_FIELDS fields, field k of vertex i at [k * s->d_vstride + i];
 * the back-side fields are zero in one-sided scenes). */
/* test_render with kernel features forced (glint__render's extra: the
 * general kernel, no culling, coverage) */
glint_frame *test_render_with(test_env *e, glint_scene *s, uint32_t w, uint32_t h,
                              const glint_render_desc *desc, const glint_kernel_features *extra);
float *test_vertex_out(test_env *e, const glint_scene *s, const glint_frame *f);
/* The stats of the last render into f (glint_frame_get_stats). */
glint_render_stats test_stats(const glint_frame *f);
/* The frame's 8-bit RGB image, copied (the caller frees it). */
uint8_t *test_rgb8_copy(glint_frame *f);
/* The device encode (glint_image_encode, gamma as given) of w x h linear RGB given as
 * three planes (R, G, B, each w * h floats); returns RGB8 interleaved (malloc'd). */
uint8_t *test_encode_planes(glint_context *ctx, uint32_t w, uint32_t h, const float *planes,
                            float gamma);

/* The camera direction through the centre of pixel (x, y) of a w x h image,
 * for a perspective camera at the origin looking down -Z with vertical field
 * of view yfov: where that ray meets the plane y = -1 (hx, -1, hz). False
 * when it does not (at or above the horizon). */
bool test_ground_hit(double yfov, uint32_t w, uint32_t h, uint32_t x, uint32_t y, double *hx,
                     double *hz);

/* ------------------------------------------------------------ random numbers, allocation */

/* The tests' one random-number generator: the 32-bit LCG of Numerical
 * Recipes (x = 1664525 x + 1013904223), deterministic per seed; its
 * outputs are the high 24 bits of the state, the well-mixed ones. */
typedef struct test_rng {
    uint32_t state;
} test_rng;
uint32_t test_rng_u24(test_rng *r);  /* in [0, 2^24) */
double test_rng_unit(test_rng *r);   /* in [0, 1), steps of 2^-24 */
uint32_t test_rng_u32(test_rng *r);  /* every 32-bit pattern: two steps' high bits */

/* The tests' one counting allocator, for glint_allocator: counts the
 * allocations and frees through it and the blocks still live, and makes
 * allocation number fail_at (counted from 1; 0 = none) return NULL. */
typedef struct test_alloc {
    long allocs, frees, live;
    long fail_at;
} test_alloc;
/* The hooks (a glint_allocator with user = a). */
glint_allocator test_alloc_hooks(test_alloc *a);

/* ------------------------------------------------------------ files */

/* The whole file (malloc'd, with one NUL byte past the end); fails the test
 * when it cannot be read. */
uint8_t *test_read_file(const char *path, size_t *size);
/* An 8-bit RGB PNG decoded by libpng (malloc'd), or NULL when the file
 * cannot be opened; a file that opens but is not 8-bit RGB, non-interlaced,
 * with valid chunks fails the test. */
uint8_t *test_read_png(const char *path, uint32_t *w, uint32_t *h);

/* glTF JSON with @URI@ replaced by a base64 data: URI of buf (n bytes) and
 * @LEN@ by n (malloc'd): a self-contained file for glint_scene_load_memory. */
char *test_with_buffer(const char *json, const void *buf, size_t n);

#endif
