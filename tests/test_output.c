/* test_output.c: the exact encode tables. The device encode kernel and its
 * host twin must equal the correctly rounded float64 evaluation of the sRGB
 * (and pure power) curve on a dense sample of floats and on every float
 * within a few ulps of each step. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "reference.h"
#include "util.h"

static float bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, 4);
    return f;
}

/* the sample: every 61st float bit pattern in [0, 1], the 9 floats around
 * each threshold, and specials */
static size_t make_sample(const float t[GLINT_LUT_SIZE], float *out, size_t cap)
{
    size_t n = 0;
    for (uint32_t u = 0; u <= 0x3f800000u && n < cap; u += 61)
        out[n++] = bits(u);
    for (int k = 1; k < GLINT_LUT_SIZE; ++k) {
        uint32_t u;
        memcpy(&u, &t[k], 4);
        for (int d = -4; d <= 4 && n < cap; ++d)
            out[n++] = bits(u + d);
    }
    const float special[] = {-1.0f, -0.0f, 0.0f, 1.0f, 1.0000001f, 2.0f, 1e30f, INFINITY,
                             -INFINITY, NAN, 1e-45f, 0.0031308f};
    for (size_t i = 0; i < sizeof special / sizeof special[0] && n < cap; ++i)
        out[n++] = special[i];
    return n;
}

static void check_host(float gamma)
{
    glint_encode_lut lut;
    assert_int_equal(glint__encode_lut_build(NULL, gamma, &lut), GLINT_OK);
    const float *t = lut.t;
    size_t cap = (0x3f800000u / 61) + 4000;
    float *x = malloc(cap * sizeof *x);
    assert_non_null(x);
    size_t n = make_sample(t, x, cap);
    size_t bad = 0;
    for (size_t i = 0; i < n; ++i) {
        uint8_t want = glint__encode_reference(gamma, x[i]);
        if (gamma == 0)
            assert_int_equal(want, ref_srgb8(x[i])); /* independent formula agrees */
        if (glint__encode_lut_apply(&lut, x[i]) != want && bad++ < 5)
            print_error("gamma %g: x = %a: lut %d, float64 %d\n", gamma, x[i],
                        glint__encode_lut_apply(&lut, x[i]), want);
    }
    free(x);
    glint__encode_lut_free(NULL, &lut);
    assert_int_equal(bad, 0);
}

static void test_srgb_lut_exact_host(void **state) { check_host(0); }
static void test_gamma_lut_exact_host(void **state)
{
    check_host(2.2f);
    check_host(1.0f);
    check_host(1.8f);
    check_host(0.2f);
    check_host(10.0f);
}

/* The device kernel over the same sample, through a frame's colour planes. */
static void check_device(glint_context *ctx, float gamma)
{
    glint_encode_lut lut;
    assert_int_equal(glint__encode_lut_build(NULL, gamma, &lut), GLINT_OK);
    const float *t = lut.t;
    const uint32_t W = 4096, H = 1024; /* 3 channels x 4M pixels */
    size_t plane = (size_t)W * H, cap = plane * 3;
    float *x = malloc(cap * sizeof *x);
    assert_non_null(x);
    size_t n = make_sample(t, x, cap);
    for (size_t i = n; i < cap; ++i)
        x[i] = x[i % n];
    uint8_t *rgb = test_encode_planes(ctx, W, H, x, gamma);
    size_t bad = 0;
    for (size_t c = 0; c < 3; ++c)
        for (size_t i = 0; i < plane; ++i) {
            float xi = x[c * plane + i];
            uint8_t want = glint__encode_reference(gamma, xi), got = rgb[3 * i + c];
            if (got != want && bad++ < 5)
                print_error("device gamma %g: x = %a: got %d, float64 %d\n", gamma, xi, got, want);
        }
    free(rgb);
    free(x);
    glint__encode_lut_free(NULL, &lut);
    assert_int_equal(bad, 0);
}

static void test_srgb_device_exact(void **state) { check_device(*state, 0); }
static void test_gamma_device_exact(void **state) { check_device(*state, 2.2f); }

static void test_thresholds_monotonic(void **state)
{
    glint_encode_lut lut;
    assert_int_equal(glint__encode_lut_build(NULL, 0, &lut), GLINT_OK);
    const float *t = lut.t;
    for (int k = 2; k <= GLINT_LUT_SIZE; ++k)
        assert_true(t[k] > t[k - 1]);
    assert_true(t[255] <= 1.0f);
    assert_true(isinf(t[256]));
    /* the first step of sRGB: 12.92 x * 255 = 0.5 */
    assert_true(fabs(t[1] - 0.5 / 255 / 12.92) < 1e-9);
    assert_int_equal(lut.shift, 16); /* 16K-entry index for sRGB */
    glint__encode_lut_free(NULL, &lut);
}

static void test_gamma_range(void **state)
{
    const float gammas[] = {0.2f, 0.5f, 1.0f, 2.2f, 10.0f};
    for (size_t i = 0; i < sizeof gammas / sizeof gammas[0]; ++i) {
        glint_encode_lut lut;
        assert_int_equal(glint__encode_lut_build(NULL, gammas[i], &lut), GLINT_OK);
        for (int k = 2; k < GLINT_LUT_SIZE; ++k) /* each threshold in its own bucket */
            assert_true(lut.t[k] > lut.t[k - 1]);
        glint__encode_lut_free(NULL, &lut);
    }
    glint_encode_lut lut;
    assert_int_equal(glint__encode_lut_build(NULL, 0.1f, &lut), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint__encode_lut_build(NULL, NAN, &lut), GLINT_ERROR_INVALID_ARGUMENT);
}

static int setup(void **state)
{
    glint_context *ctx;
    if (glint_context_create(NULL, &ctx) != GLINT_OK)
        return -1;
    *state = ctx;
    return 0;
}

static int teardown(void **state)
{
    glint_context_destroy(*state);
    return 0;
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thresholds_monotonic),
        cmocka_unit_test(test_gamma_range),
        cmocka_unit_test(test_srgb_lut_exact_host),
        cmocka_unit_test(test_gamma_lut_exact_host),
        cmocka_unit_test(test_srgb_device_exact),
        cmocka_unit_test(test_gamma_device_exact),
    };
    return test_main(argc, argv, "output", tests, setup, teardown);
}
