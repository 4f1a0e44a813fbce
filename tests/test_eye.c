/* test_eye.c: the bench's eye-filtered error (bench/eye.c) against values
 * computed by hand: the blur's impulse response, a constant offset (which no
 * low-pass changes), a checkerboard whose blur is separable with known edge
 * and interior factors, and the post stage's decode and halftone cell
 * mapping. No device is needed. */
#include <math.h>
#include <stdlib.h>

#include "util.h"

#include "../bench/eye.h"

/* sigma 1: radius 3, weights exp(-i^2 / 2) / 2.5059630 */
static void test_blur_impulse(void **state)
{
    (void)state;
    static const double k[4] = {0.39905028, 0.24203623, 0.05400558, 0.00443305};
    float row[11] = {0};
    row[5] = 1;
    /* h = 1: the column pass is the identity */
    assert_int_equal(bench_eye_blur(row, 11, 1, 1, 1.0), 0);
    for (int x = 0; x < 11; ++x)
        assert_float_equal(row[x], abs(x - 5) <= 3 ? k[abs(x - 5)] : 0, 1e-7);
    float img[9 * 9 * 2] = {0}; /* two channels: the second stays zero */
    img[(4 * 9 + 4) * 2] = 1;
    assert_int_equal(bench_eye_blur(img, 9, 9, 2, 1.0), 0);
    assert_float_equal(img[(4 * 9 + 4) * 2], 0.15924113, 1e-7); /* k0^2 */
    assert_float_equal(img[(4 * 9 + 5) * 2], 0.09658463, 1e-7); /* k0 k1 */
    assert_float_equal(img[(7 * 9 + 6) * 2], k[3] * k[2], 1e-7);
    for (int i = 0; i < 81; ++i)
        assert_true(img[2 * i + 1] == 0);
}

/* Shown = want + 0.1 everywhere: 20 dB, filtered or not. */
static void test_constant_offset(void **state)
{
    (void)state;
    float shown[4 * 3 * 3], want[4 * 3 * 3];
    for (int i = 0; i < 36; ++i) {
        want[i] = 0.05f * (float)(i % 7);
        shown[i] = want[i] + 0.1f;
    }
    bench_eye_error e;
    assert_int_equal(bench_eye_compare(shown, want, 4, 3, 3, 1.5, &e), 0);
    assert_float_equal(e.mean, 0.1, 1e-6);
    assert_float_equal(e.rms, 0.1, 1e-6);
    assert_float_equal(e.psnr_db, 20.0, 1e-4);
    assert_float_equal(e.eye_rms, 0.1, 1e-6);
    assert_float_equal(e.eye_psnr_db, 20.0, 1e-4);
    for (int i = 0; i < 36; ++i)
        want[i] = shown[i];
    assert_int_equal(bench_eye_compare(shown, want, 4, 3, 3, 1.5, &e), 0);
    assert_true(isinf(e.psnr_db) && isinf(e.eye_psnr_db));
}

/* A 4 x 4 checkerboard of 0 and 1 against 0.5. Unfiltered: RMS 0.5 (6.02 dB).
 * sigma 1/3 has radius 1 and weights (e, 1, e) / (1 + 2e), e = exp(-4.5):
 * along a row of +-0.5 the blur leaves 1 / (1 + 2e) = 0.9782649 of it at the
 * two ends (the clamped neighbour has the pixel's own sign) and
 * (1 - 2e) / (1 + 2e) = 0.9565298 inside, so the RMS of the separable 2D
 * result is 0.5 (0.9782649^2 + 0.9565298^2) / 2 = 0.4679879 (6.5953 dB). */
static void test_checkerboard(void **state)
{
    (void)state;
    float shown[16], want[16];
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            shown[y * 4 + x] = (float)((x + y) % 2);
            want[y * 4 + x] = 0.5f;
        }
    bench_eye_error e;
    assert_int_equal(bench_eye_compare(shown, want, 4, 4, 1, 1.0 / 3, &e), 0);
    assert_float_equal(e.mean, 0, 1e-9);
    assert_float_equal(e.rms, 0.5, 1e-9);
    assert_float_equal(e.psnr_db, 6.0206, 1e-4);
    assert_float_equal(e.eye_rms, 0.4679879, 1e-6);
    assert_float_equal(e.eye_psnr_db, 6.5953, 1e-4);
}

static glint_post_params post_params(glint_dither dither, uint32_t bits)
{
    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
    d.dither = dither;
    d.bits = bits;
    d.grey = 1;
    glint_post_params p;
    assert_int_equal(glint__post_params(NULL, &d, &p), GLINT_OK);
    return p;
}

/* Stored bytes decode through sRGB: 255 shows 1.0 against the wanted 0.5
 * (1 bit, no dither, grey), and 188 (sRGB code of 0.5) shows 0.5 within
 * the 8-bit step. */
static void test_post_decode(void **state)
{
    (void)state;
    float planes[2 * 2 * 3];
    for (int i = 0; i < 12; ++i)
        planes[i] = 0.5f;
    uint8_t out[2 * 2 * 3];
    memset(out, 255, sizeof out);
    glint_post_params p = post_params(GLINT_DITHER_NONE, 1);
    bench_eye_error e;
    assert_int_equal(bench_eye_post(&p, out, 2, 2, planes, 1.5, &e), 0);
    assert_float_equal(e.mean, 0.5, 1e-7);
    assert_float_equal(e.rms, 0.5, 1e-7);
    assert_float_equal(e.eye_rms, 0.5, 1e-7);
    memset(out, 188, sizeof out); /* D(188 / 255) = 0.5028865 */
    p = post_params(GLINT_DITHER_NONE, 8);
    assert_int_equal(bench_eye_post(&p, out, 2, 2, planes, 1.5, &e), 0);
    assert_float_equal(e.mean, 0.0028865, 1e-6);
}

/* Halftone 2: one input pixel of 0.25 is the 2 x 2 cell of output pixels
 * (1, 0, 0, 0): the mean is right, the RMS is sqrt((0.75^2 + 3 0.25^2) / 4)
 * = 0.4330127; the eye's blur of the uniform want leaves it 0.25. */
static void test_post_halftone_cell(void **state)
{
    (void)state;
    float planes[3] = {0.25f, 0.25f, 0.25f};
    uint8_t out[2 * 2 * 3] = {255, 255, 255, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    glint_post_params p = post_params(GLINT_DITHER_HALFTONE2, 1);
    bench_eye_error e;
    assert_int_equal(bench_eye_post(&p, out, 1, 1, planes, 1.5, &e), 0);
    assert_float_equal(e.mean, 0, 1e-7);
    assert_float_equal(e.rms, 0.4330127, 1e-7);
    assert_true(e.eye_rms < e.rms);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_blur_impulse),
        cmocka_unit_test(test_constant_offset),
        cmocka_unit_test(test_checkerboard),
        cmocka_unit_test(test_post_decode),
        cmocka_unit_test(test_post_halftone_cell),
    };
    return test_main(argc, argv, "eye", tests, NULL, NULL);
}
