/* util.h: shared test fixtures: a context with a capturing logger, and
 * scene-building shortcuts. */
#ifndef GLINT_TEST_UTIL_H
#define GLINT_TEST_UTIL_H
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "../host/internal.h"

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

/* cmocka group setup/teardown: *state = test_env * */
int test_env_setup(void **state);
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

#endif
