/* test_dither.c: the post stage (docs/dithering.md). Exact tables at every
 * output bit depth; the device bit-exact to the serial C reference for every
 * method, scan order, domain and bit depth on random images of awkward sizes
 * (1x1, 1xN, Nx1, odd, and larger than many wavefront tiles); Floyd-Steinberg
 * turning 50% grey into a checkerboard; bounded error without drift on
 * constant images; out-of-range input clamped before diffusion; the halftone
 * fill orders' properties; the API's checks; and render and encode sharing
 * one path. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

/* ------------------------------------------------------------ helpers */

static test_rng rng = {0x9e3779b9u};

static float rnd01(void)
{
    return (float)test_rng_unit(&rng);
}

static float bits_float(uint32_t u)
{
    float f;
    memcpy(&f, &u, 4);
    return f;
}

/* Random float RGB planes; with specials, some pixels are out of range,
 * huge, infinite or NaN. */
static float *random_planes(uint32_t w, uint32_t h, bool specials)
{
    size_t n = (size_t)w * h * 3;
    float *p = malloc(n * sizeof *p);
    assert_non_null(p);
    const float odd[] = {-1.0f, -0.0f, 1.5f, 1e30f, INFINITY, -INFINITY, NAN, 1e-40f, 2.0f};
    for (size_t i = 0; i < n; ++i) {
        uint32_t r = test_rng_u32(&rng);
        p[i] = specials && r % 13 == 0 ? odd[(r >> 8) % 9] : rnd01();
    }
    return p;
}

static float *interleave(const float *planes, uint32_t w, uint32_t h)
{
    size_t plane = (size_t)w * h;
    float *rgb = malloc(plane * 3 * sizeof *rgb);
    assert_non_null(rgb);
    for (size_t i = 0; i < plane; ++i)
        for (int c = 0; c < 3; ++c)
            rgb[3 * i + c] = planes[c * plane + i];
    return rgb;
}

/* The device result through the public API. */
static uint8_t *device_run(test_env *e, const glint_encode_desc *d, uint32_t w, uint32_t h,
                           const float *planes, uint32_t *ow, uint32_t *oh)
{
    float *rgb = interleave(planes, w, h);
    uint8_t *out = NULL;
    glint_result r = glint_image_encode(e->ctx, d, w, h, rgb, &out, ow, oh);
    if (r != GLINT_OK)
        print_error("glint_image_encode: %s: %s\n", glint_result_name(r), e->last_error);
    assert_int_equal(r, GLINT_OK);
    free(rgb);
    return out;
}

/* The serial reference, with its tables. */
static uint8_t *serial_run(const glint_encode_desc *d, uint32_t w, uint32_t h, const float *planes,
                           int32_t *max_err, int32_t *hmax)
{
    glint_post_params p;
    assert_int_equal(glint__post_params(NULL, d, &p), GLINT_OK);
    glint_post_tables tb;
    assert_int_equal(glint__post_tables_build(NULL, &p, &tb), GLINT_OK);
    uint8_t *out = malloc(glint__post_out_bytes(&p, w, h));
    assert_non_null(out);
    assert_int_equal(glint__post_serial(NULL, &p, &tb, w, h, planes, out, max_err), GLINT_OK);
    if (hmax)
        *hmax = tb.hmax;
    glint__post_tables_free(NULL, &tb);
    return out;
}

static const char *method_name(glint_dither m)
{
    static const char *names[] = {"none",      "fs",        "jjn",      "stucki",
                                  "sierra",    "atkinson",  "bayer",    "random",
                                  "halftone2", "halftone3", "halftone4"};
    return names[m];
}

/* Device and serial agree on every byte; reports the first difference. */
static void expect_same(test_env *e, const glint_encode_desc *d, uint32_t w, uint32_t h,
                        const float *planes)
{
    uint32_t ow, oh;
    uint8_t *dev = device_run(e, d, w, h, planes, &ow, &oh);
    int32_t max_err, hmax;
    uint8_t *ref = serial_run(d, w, h, planes, &max_err, &hmax);
    glint_post_params p;
    assert_int_equal(glint__post_params(NULL, d, &p), GLINT_OK);
    uint32_t ew, eh;
    glint__post_out_size(&p, w, h, &ew, &eh);
    assert_int_equal(ow, ew);
    assert_int_equal(oh, eh);
    size_t n = (size_t)ow * oh * 3, bad = 0, first = 0;
    for (size_t i = 0; i < n; ++i)
        if (dev[i] != ref[i] && bad++ == 0)
            first = i;
    if (bad)
        print_error("%s scan %d domain %d bits %u grey %u %ux%u: %zu bytes differ, first at pixel "
                    "(%zu, %zu) channel %zu: device %u, serial %u\n",
                    method_name(d->dither), d->scan, d->domain, p.bits, d->grey, w, h, bad,
                    first / 3 % ow, first / 3 / ow, first % 3, dev[first], ref[first]);
    assert_int_equal(bad, 0);
    assert_true(max_err <= hmax);
    glint_free(e->ctx, dev);
    free(ref);
}

/* ------------------------------------------------------------ exact tables */

/* every `step`-th float bit pattern in [0, 1], and the 9 floats around each
 * threshold */
static void check_table(const glint_encode_lut *lut, float gamma, uint32_t levels, uint32_t step)
{
    size_t bad = 0, n = 0;
    for (uint32_t u = 0; u <= 0x3f800000u; u += step, ++n) {
        float x = bits_float(u);
        if (glint__lut_apply(lut, x) != glint__code_reference(gamma, levels, x) && bad++ < 3)
            print_error("gamma %g levels %u: x = %a: table %u, float64 %u\n", gamma, levels, x,
                        glint__lut_apply(lut, x), glint__code_reference(gamma, levels, x));
    }
    for (uint32_t k = 1; k <= levels; ++k) {
        uint32_t u;
        memcpy(&u, &lut->t[k], 4);
        for (int d = -4; d <= 4; ++d, ++n) {
            float x = bits_float(u + d);
            if (!(x <= 1.0f))
                continue;
            if (glint__lut_apply(lut, x) != glint__code_reference(gamma, levels, x) && bad++ < 3)
                print_error("gamma %g levels %u: x = %a (threshold %u): table %u, float64 %u\n",
                            gamma, levels, x, k, glint__lut_apply(lut, x),
                            glint__code_reference(gamma, levels, x));
        }
    }
    const float special[] = {-1.0f, -0.0f, 1.0f, 1.5f, INFINITY, -INFINITY, NAN, 1e-45f};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; ++i)
        if (glint__lut_apply(lut, special[i]) != glint__code_reference(gamma, levels, special[i]))
            bad++;
    assert_true(n > 100000);
    assert_int_equal(bad, 0);
}

/* Output codes at every bit depth and the dithering tables, for sRGB and
 * the range of gammas, against the float64 definition. */
static void test_tables_exact_every_depth(void **state)
{
    const float gammas[] = {0, 2.2f, 1.0f, 0.2f, 10.0f};
    for (size_t g = 0; g < sizeof gammas / sizeof gammas[0]; ++g)
        for (uint32_t bits = 1; bits <= 8; ++bits) {
            uint32_t levels = (1u << bits) - 1;
            glint_encode_lut lut;
            assert_int_equal(
                glint__code_lut_build(NULL, gammas[g], levels, GLINT_POST_PROBES_CODE, &lut),
                GLINT_OK);
            check_table(&lut, gammas[g], levels, 1009);
            glint__encode_lut_free(NULL, &lut);
            if (bits == 1 || bits == 4 || bits == 8) { /* the display-domain fixed point */
                uint32_t fine = levels << (GLINT_POST_FINE_BITS - bits);
                assert_int_equal(
                    glint__code_lut_build(NULL, gammas[g], fine, GLINT_POST_PROBES_FINE, &lut),
                    GLINT_OK);
                check_table(&lut, gammas[g], fine, 4099);
                glint__encode_lut_free(NULL, &lut);
            }
        }
}

/* The device encode at 1, 2, 4 and 8 bits (codes stored as round(255k/L)),
 * over a sample holding every threshold's neighbours. */
static void test_device_codes_every_depth(void **state)
{
    test_env *e = *state;
    const float gammas[] = {0, 2.2f};
    for (size_t g = 0; g < 2; ++g)
        for (uint32_t bits = 1; bits <= 8; bits *= 2) {
            uint32_t levels = (1u << bits) - 1;
            glint_encode_lut lut;
            assert_int_equal(glint__code_lut_build(NULL, gammas[g], levels, 1, &lut), GLINT_OK);
            const uint32_t W = 512, H = 256;
            float *planes = malloc((size_t)W * H * 3 * sizeof *planes);
            assert_non_null(planes);
            size_t n = 0, cap = (size_t)W * H * 3;
            for (uint32_t k = 1; k <= levels; ++k) {
                uint32_t u;
                memcpy(&u, &lut.t[k], 4);
                for (int d = -3; d <= 3; ++d)
                    planes[n++] = bits_float(u + d);
            }
            for (; n < cap; ++n)
                planes[n] = bits_float(test_rng_u32(&rng) % 0x3f800001u);
            glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
            d.gamma = gammas[g];
            d.bits = bits;
            uint32_t ow, oh;
            uint8_t *dev = device_run(e, &d, W, H, planes, &ow, &oh);
            size_t bad = 0, plane = (size_t)W * H;
            for (size_t c = 0; c < 3; ++c)
                for (size_t i = 0; i < plane; ++i) {
                    uint32_t k = glint__code_reference(gammas[g], levels, planes[c * plane + i]);
                    uint32_t want = (510 * k + levels) / (2 * levels);
                    if (dev[3 * i + c] != want && bad++ < 3)
                        print_error("bits %u: x = %a: device %u, float64 code %u -> %u\n", bits,
                                    planes[c * plane + i], dev[3 * i + c], k, want);
                }
            assert_int_equal(bad, 0);
            glint_free(e->ctx, dev);
            free(planes);
            glint__encode_lut_free(NULL, &lut);
        }
}

/* ------------------------------------------------------------ device == serial */

static const uint32_t sizes[][2] = {{1, 1}, {1, 9}, {9, 1}, {37, 23}, {131, 67}};

/* Every error diffusion kernel x scan order x domain x bit depth x size, on
 * random images with out-of-range values, NaN and infinities; the wavefront
 * cut into small bands and tiles so that the small images cross many. */
static void test_diffusion_device_matches_serial(void **state)
{
    test_env *e = *state;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
        uint32_t w = sizes[s][0], h = sizes[s][1];
        float *planes = random_planes(w, h, true);
        for (int m = GLINT_DITHER_FS; m <= GLINT_DITHER_ATKINSON; ++m)
            for (int scan = 0; scan < 2; ++scan)
                for (int domain = 0; domain < 2; ++domain)
                    for (uint32_t bits = 1; bits <= 8; bits *= 2) {
                        glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
                        d.dither = (glint_dither)m;
                        d.scan = (glint_scan)scan;
                        d.domain = (glint_domain)domain;
                        d.bits = bits;
                        glint__post_band_rows = 2 + (uint32_t)(m + bits) % 4;
                        glint__post_tile_steps = 3 + (uint32_t)(m * 7 + bits) % 9;
                        expect_same(e, &d, w, h, planes);
                    }
        free(planes);
    }
    glint__post_band_rows = glint__post_tile_steps = 0;
}

/* The defaults of the wavefront on an image of many bands and tiles, with
 * grey, gamma, exposure and saturation to the maximum in the mix. */
static void test_diffusion_defaults_large(void **state)
{
    test_env *e = *state;
    const uint32_t w = 517, h = 301;
    float *planes = random_planes(w, h, true);
    for (int m = GLINT_DITHER_FS; m <= GLINT_DITHER_ATKINSON; ++m)
        for (int variant = 0; variant < 3; ++variant) {
            glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
            d.dither = (glint_dither)m;
            d.domain = (glint_domain)(variant & 1);
            d.grey = variant == 1;
            d.gamma = variant == 2 ? 2.2f : 0;
            d.exposure = variant == 2 ? -0.7f : 0.5f;
            d.saturate = variant == 1 ? GLINT_SATURATE_MAX : GLINT_SATURATE_CLAMP;
            d.bits = variant == 0 ? 8 : variant == 1 ? 1 : 3;
            expect_same(e, &d, w, h, planes);
        }
    free(planes);
}

/* docs/dithering.md section 5 written out independently (its tables, the
 * float64 definition of X instead of glint's table, plain floor division):
 * glint's reference must give the same bytes. */
static int64_t floor_div(int64_t a, int64_t b)
{
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

static void doc_diffusion(int method, int serpentine, int linear, uint32_t bits, uint32_t w,
                          uint32_t h, const float *planes, uint8_t *out)
{
    /* weights w[dy][dx + 2] and divisors, as the docs' table lists them */
    static const int wt[6][3][5] = {{{0}},
                                    {{0, 0, 0, 7, 0}, {0, 3, 5, 1, 0}, {0}},
                                    {{0, 0, 0, 7, 5}, {3, 5, 7, 5, 3}, {1, 3, 5, 3, 1}},
                                    {{0, 0, 0, 8, 4}, {2, 4, 8, 4, 2}, {1, 2, 4, 2, 1}},
                                    {{0, 0, 0, 5, 3}, {2, 4, 5, 4, 2}, {0, 2, 3, 2, 0}},
                                    {{0, 0, 0, 1, 1}, {0, 1, 1, 1, 0}, {0, 0, 1, 0, 0}}};
    static const int div[6] = {1, 16, 48, 42, 32, 8};
    const int64_t L = (1 << bits) - 1, S = 1 << (12 - bits), d = div[method];
    int64_t lv[256], H = 0; /* the levels Lv_k and half the largest gap */
    for (int64_t k = 0; k <= L; ++k) {
        double q = (double)((510 * k + L) / (2 * L)) / 255;
        lv[k] = linear ? (int64_t)floor(glint__decode64(0, q) * 8388608 + 0.5) : k * S;
        if (k && (lv[k] - lv[k - 1] + 1) / 2 > H)
            H = (lv[k] - lv[k - 1] + 1) / 2;
    }
    const size_t plane = (size_t)w * h;
    int64_t *A = calloc(plane, sizeof *A);
    assert_non_null(A);
    for (uint32_t c = 0; c < 3; ++c) {
        memset(A, 0, plane * sizeof *A);
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t i = 0; i < w; ++i) {
                const int back = serpentine && (y % 2 == 1);
                const uint32_t x = back ? w - 1 - i : i;
                float v = planes[c * plane + y * w + x];
                double wv = v > 0 ? (v < 1 ? v : 1) : 0;
                int64_t X = linear ? (int64_t)floor(wv * 8388608 + 0.5)
                                   : glint__code_reference(0, (uint32_t)(L * S), v);
                int64_t a = d * X + A[y * w + x], k = 0;
                for (int64_t j = 1; j <= L; ++j) /* T_j = ceil(d (Lv_(j-1) + Lv_j) / 2) */
                    if (a >= floor_div(d * (lv[j - 1] + lv[j]) + 1, 2))
                        k = j;
                int64_t ep = a - d * lv[k];
                ep = ep < -d * H ? -d * H : ep > d * H ? d * H : ep;
                int64_t e = floor_div(ep + d / 2, d);
                out[3 * (y * w + x) + c] = (uint8_t)((510 * k + L) / (2 * L));
                for (int dy = 0; dy < 3; ++dy)
                    for (int dx = -2; dx <= 2; ++dx) {
                        int64_t tx = (int64_t)x + (back ? -dx : dx), ty = (int64_t)y + dy;
                        if (wt[method][dy][dx + 2] && tx >= 0 && tx < w && ty < h)
                            A[ty * w + tx] += wt[method][dy][dx + 2] * e;
                    }
            }
    }
    free(A);
}

static void test_diffusion_matches_docs(void **state)
{
    const uint32_t w = 29, h = 17;
    float *planes = random_planes(w, h, false);
    uint8_t *want = malloc((size_t)w * h * 3);
    assert_non_null(want);
    for (int m = GLINT_DITHER_FS; m <= GLINT_DITHER_ATKINSON; ++m)
        for (int scan = 0; scan < 2; ++scan)
            for (int linear = 0; linear < 2; ++linear)
                for (uint32_t bits = 1; bits <= 8; bits *= 2) {
                    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
                    d.dither = (glint_dither)m;
                    d.scan = (glint_scan)scan;
                    d.domain = (glint_domain)linear;
                    d.bits = bits;
                    uint8_t *got = serial_run(&d, w, h, planes, NULL, NULL);
                    doc_diffusion(m, scan, linear, bits, w, h, planes, want);
                    if (memcmp(got, want, (size_t)w * h * 3))
                        print_error("%s scan %d domain %d bits %u: glint differs from the docs' "
                                    "definition\n",
                                    method_name(d.dither), scan, linear, bits);
                    assert_memory_equal(got, want, (size_t)w * h * 3);
                    free(got);
                }
    free(want);
    free(planes);
}

/* None, Bayer, random and halftone, both domains, grey and RGB. */
static void test_parallel_methods_match_serial(void **state)
{
    test_env *e = *state;
    const glint_dither methods[] = {GLINT_DITHER_NONE,      GLINT_DITHER_BAYER,
                                    GLINT_DITHER_RANDOM,    GLINT_DITHER_HALFTONE2,
                                    GLINT_DITHER_HALFTONE3, GLINT_DITHER_HALFTONE4};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
        uint32_t w = sizes[s][0], h = sizes[s][1];
        float *planes = random_planes(w, h, true);
        for (size_t m = 0; m < sizeof methods / sizeof methods[0]; ++m)
            for (int domain = 0; domain < 2; ++domain)
                for (uint32_t bits = 1; bits <= 8; bits *= 2)
                    for (uint32_t grey = 0; grey < 2; ++grey) {
                        glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
                        d.dither = methods[m];
                        d.domain = (glint_domain)domain;
                        d.bits = bits;
                        d.grey = grey;
                        d.seed = 12345 + (uint32_t)m;
                        d.gamma = grey ? 1.8f : 0;
                        expect_same(e, &d, w, h, planes);
                    }
        free(planes);
    }
}

/* ------------------------------------------------------------ properties */

static float *constant_planes(uint32_t w, uint32_t h, float v)
{
    size_t n = (size_t)w * h * 3;
    float *p = malloc(n * sizeof *p);
    assert_non_null(p);
    for (size_t i = 0; i < n; ++i)
        p[i] = v;
    return p;
}

/* 50% grey (display: the value E^-1(1/2); linear: 1/2) becomes a checkerboard
 * under Floyd-Steinberg at 1 bit, on the device and in the reference. */
static void test_fs_checkerboard(void **state)
{
    test_env *e = *state;
    const uint32_t w = 64, h = 48;
    for (int domain = 0; domain < 2; ++domain) {
        float half = domain ? 0.5f : (float)glint__decode64(0, 0.5);
        float *planes = constant_planes(w, h, half);
        glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
        d.dither = GLINT_DITHER_FS;
        d.bits = 1;
        d.domain = (glint_domain)domain;
        uint32_t ow, oh;
        uint8_t *dev = device_run(e, &d, w, h, planes, &ow, &oh);
        uint8_t *ref = serial_run(&d, w, h, planes, NULL, NULL);
        size_t bad = 0;
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t x = 0; x < w; ++x) {
                uint8_t want = (x + y) % 2 == 0 ? 255 : 0;
                for (int c = 0; c < 3; ++c)
                    bad += dev[3 * (y * w + x) + c] != want || ref[3 * (y * w + x) + c] != want;
            }
        if (bad)
            print_error("domain %d: %zu values off the checkerboard\n", domain, bad);
        assert_int_equal(bad, 0);
        glint_free(e->ctx, dev);
        free(ref);
        free(planes);
    }
}

/* Constant images at 0, 1, just above 0 and just below 1, at 1 and 2 bits,
 * every diffusion kernel, both scans and domains: the carried error stays
 * within half the largest level gap, 0 and 1 give flat output, the mean of
 * the displayed levels matches the input's to within what the borders drop,
 * and the top and bottom halves agree (no drift). */
static void test_constant_images_stable(void **state)
{
    const uint32_t w = 96, h = 96;
    for (uint32_t bits = 1; bits <= 2; ++bits)
        for (int domain = 0; domain < 2; ++domain) {
            glint_encode_desc base = GLINT_ENCODE_DESC_INIT;
            base.bits = bits;
            base.domain = (glint_domain)domain;
            glint_post_params p;
            assert_int_equal(glint__post_params(NULL, &base, &p), GLINT_OK);
            const uint32_t top = (1u << bits) - 1;
            /* values: the smallest display or linear step above 0, and below 1 */
            const float values[] = {0.0f, 1.0f, 1.2e-38f, 1e-4f, bits_float(0x3f7ffff0u), 0.97f};
            for (size_t v = 0; v < sizeof values / sizeof values[0]; ++v)
                for (int m = GLINT_DITHER_FS; m <= GLINT_DITHER_ATKINSON; ++m)
                    for (int scan = 0; scan < 2; ++scan) {
                        glint_encode_desc d = base;
                        d.dither = (glint_dither)m;
                        d.scan = (glint_scan)scan;
                        float *planes = constant_planes(w, h, values[v]);
                        int32_t max_err, hmax;
                        uint8_t *out = serial_run(&d, w, h, planes, &max_err, &hmax);
                        assert_true(max_err <= hmax);
                        /* the mean in the dithered domain, from the stored levels */
                        double sum[2] = {0, 0}, want;
                        for (uint32_t y = 0; y < h; ++y)
                            for (uint32_t x = 0; x < w; ++x) {
                                uint8_t q = out[3 * (y * w + x)];
                                uint32_t k = (q * top + 127) / 255;
                                double lv =
                                    domain ? glint__decode64(0, q / 255.0) : (double)k / top;
                                sum[y >= h / 2] += lv;
                            }
                        want = domain ? values[v]
                                      : glint__code_reference(0, top << (12 - bits), values[v]) /
                                            (double)(top << (12 - bits));
                        double n = (double)w * h, mean = (sum[0] + sum[1]) / n;
                        if (values[v] == 0.0f)
                            assert_true(sum[0] + sum[1] == 0);
                        if (values[v] == 1.0f)
                            assert_true(sum[0] + sum[1] == n);
                        /* Atkinson drops 1/4 of every error by design: bounded, not exact */
                        double tol = m == GLINT_DITHER_ATKINSON ? 0.5 / top + 1.0 / w
                                                                : 3.0 * (w + h) / n / top;
                        if (fabs(mean - want) > tol)
                            print_error("%s scan %d domain %d bits %u value %g: mean %g, want %g\n",
                                        method_name(d.dither), scan, domain, bits, values[v], mean,
                                        want);
                        assert_true(fabs(mean - want) <= tol);
                        double half = sum[0] / (n / 2) - sum[1] / (n / 2);
                        assert_true(fabs(half) <=
                                    (m == GLINT_DITHER_ATKINSON ? 2 : 1) * tol + 4.0 / w);
                        free(out);
                        free(planes);
                    }
        }
}

/* Out-of-range input is clamped before anything else: an image with NaN,
 * infinities, negatives and values above 1 gives the same bytes as the image
 * clamped by hand (NaN -> 0), for every method, and the carried error stays
 * bounded. */
static void test_out_of_range_clamped(void **state)
{
    test_env *e = *state;
    const uint32_t w = 41, h = 29;
    float *raw = random_planes(w, h, true);
    float *clamped = malloc((size_t)w * h * 3 * sizeof *clamped);
    assert_non_null(clamped);
    for (size_t i = 0; i < (size_t)w * h * 3; ++i)
        clamped[i] = raw[i] > 0 ? (raw[i] < 1 ? raw[i] : 1.0f) : 0.0f;
    for (int m = GLINT_DITHER_NONE; m <= GLINT_DITHER_HALFTONE4; ++m)
        for (int domain = 0; domain < 2; ++domain) {
            glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
            d.dither = (glint_dither)m;
            d.domain = (glint_domain)domain;
            d.bits = 2;
            int32_t e1, e2, hmax;
            uint8_t *a = serial_run(&d, w, h, raw, &e1, &hmax);
            uint8_t *b = serial_run(&d, w, h, clamped, &e2, NULL);
            glint_post_params p;
            assert_int_equal(glint__post_params(NULL, &d, &p), GLINT_OK);
            assert_memory_equal(a, b, glint__post_out_bytes(&p, w, h));
            assert_true(e1 <= hmax);
            uint32_t ow, oh;
            uint8_t *dev = device_run(e, &d, w, h, raw, &ow, &oh);
            assert_memory_equal(a, dev, (size_t)ow * oh * 3);
            glint_free(e->ctx, dev);
            free(a);
            free(b);
        }
    free(raw);
    free(clamped);
}

/* Saturation "max": the largest finite value maps to the top code. */
static void test_saturate_max(void **state)
{
    test_env *e = *state;
    const uint32_t w = 5, h = 3;
    float planes[5 * 3 * 3];
    for (size_t i = 0; i < sizeof planes / sizeof planes[0]; ++i)
        planes[i] = 0.25f * (float)(i % 9);
    planes[7] = INFINITY; /* not finite: ignored by the maximum, clamped to 1 */
    planes[8] = NAN;
    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
    d.saturate = GLINT_SATURATE_MAX;
    uint32_t ow, oh;
    uint8_t *dev = device_run(e, &d, w, h, planes, &ow, &oh);
    uint8_t *ref = serial_run(&d, w, h, planes, NULL, NULL);
    assert_memory_equal(dev, ref, (size_t)w * h * 3);
    const size_t plane = (size_t)w * h;
    size_t at_top = 0;
    for (size_t i = 0; i < plane; ++i)
        for (int c = 0; c < 3; ++c) {
            float v = planes[c * plane + i];
            if (v == 2.0f) { /* the maximum */
                assert_int_equal(dev[3 * i + c], 255);
                at_top++;
            }
            if (v == 1.0f) /* half the maximum: sRGB of 1/2 */
                assert_int_equal(dev[3 * i + c], glint__encode_reference(0, 0.5));
        }
    assert_true(at_top > 0);
    assert_int_equal(glint__post_max(planes, plane, 0), 2.0f);
    glint_free(e->ctx, dev);
    free(ref);
}

/* ------------------------------------------------------------ patterns */

static int cell_lit(const uint8_t *rank, int n, int i, int j, int m)
{
    return rank[((i % n + n) % n) * n + (j % n + n) % n] < m;
}

/* Some full line (of n pixels along dir on the n x n torus) lit and another
 * one dark: the cells tile into stripes. */
static bool has_stripes(const uint8_t *rank, int n, int m)
{
    for (int d = 0; d < (n >= 3 ? 4 : 2); ++d) { /* rows, columns, both diagonals */
        bool full = false, empty = false;
        for (int s = 0; s < n; ++s) {
            int lit = 0;
            for (int k = 0; k < n; ++k) {
                int i = d == 0 ? s : k;
                int j = d == 0 ? k : d == 1 ? s : d == 2 ? s + k : s - k;
                lit += cell_lit(rank, n, i, j, m);
            }
            full |= lit == n;
            empty |= lit == 0;
        }
        if (full && empty)
            return true;
    }
    return false;
}

/* A pixel of state `on` without an 8-neighbour of the same state. */
static bool has_isolated(const uint8_t *rank, int n, int m, int on)
{
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (cell_lit(rank, n, i, j, m) != on)
                continue;
            bool friend = false;
            for (int a = -1; a <= 1; ++a)
                for (int b = -1; b <= 1; ++b)
                    if ((a || b) && cell_lit(rank, n, i + a, j + b, m) == on &&
                        ((i + a + n) % n != i || (j + b + n) % n != j))
                        friend = true;
            if (!friend)
                return true;
        }
    return false;
}

static bool pattern_ok(const uint8_t *rank, int n)
{
    for (int m = 1; m < n * n; ++m)
        if (has_stripes(rank, n, m) || (m >= 2 && has_isolated(rank, n, m, 1)) ||
            (n * n - m >= 2 && has_isolated(rank, n, m, 0)))
            return false;
    return true;
}

/* glint's fill orders are permutations without stripes or isolated dots at
 * any level; the textbook tables they replace fail the same check. */
static void test_halftone_patterns(void **state)
{
    for (int n = 2; n <= 4; ++n) {
        uint8_t rank[16];
        int seen[16] = {0};
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                rank[i * n + j] = (uint8_t)glint_post_cell_rank(n, i, j);
                assert_true(rank[i * n + j] < n * n);
                seen[rank[i * n + j]]++;
            }
        for (int k = 0; k < n * n; ++k)
            assert_int_equal(seen[k], 1);
        assert_true(pattern_ok(rank, n));
    }
    /* Foley and van Dam's 3x3 table: the middle row lit and the top row dark
     * at level 4 tile into horizontal stripes */
    const uint8_t foley3[9] = {6, 8, 4, 1, 0, 3, 5, 2, 7};
    assert_true(has_stripes(foley3, 3, 4));
    /* the 4x4 clustered "spiral": stripes at 50% */
    const uint8_t spiral4[16] = {12, 5, 6, 13, 4, 0, 1, 7, 11, 3, 2, 8, 15, 10, 9, 14};
    assert_false(pattern_ok(spiral4, 4));
    /* Bayer 4x4 (dispersed): isolated dots */
    const uint8_t bayer4[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
    assert_true(has_isolated(bayer4, 4, 2, 1));
}

/* Halftone output: n times larger; a cell at level m lights exactly the
 * pixels of rank < m (1 bit, display domain: m = round(n^2 E(w))). */
static void test_halftone_cells(void **state)
{
    test_env *e = *state;
    const uint32_t w = 17, h = 5;
    float *planes = random_planes(w, h, false);
    for (int n = 2; n <= 4; ++n) {
        glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
        d.dither = (glint_dither)(GLINT_DITHER_HALFTONE2 + n - 2);
        d.bits = 1;
        uint32_t ow, oh;
        uint8_t *dev = device_run(e, &d, w, h, planes, &ow, &oh);
        assert_int_equal(ow, w * (uint32_t)n);
        assert_int_equal(oh, h * (uint32_t)n);
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c) {
                    float v = planes[c * w * h + y * w + x];
                    uint32_t m = glint__code_reference(0, (uint32_t)(n * n), v);
                    for (int a = 0; a < n; ++a)
                        for (int b = 0; b < n; ++b) {
                            uint8_t q = dev[3 * ((y * n + a) * ow + x * n + b) + c];
                            assert_int_equal(q, glint_post_cell_rank(n, a, b) < m ? 255 : 0);
                        }
                }
        glint_free(e->ctx, dev);
    }
    free(planes);
}

/* Bayer is a permutation of 0..63; the random thresholds are a function of
 * (x, y, channel, seed): the same seed repeats, another one differs; both
 * keep the mean of a flat grey. */
static void test_ordered_and_random(void **state)
{
    test_env *e = *state;
    int seen[64] = {0};
    for (int i = 0; i < 64; ++i)
        seen[GLINT_POST_BAYER[i]]++;
    for (int i = 0; i < 64; ++i)
        assert_int_equal(seen[i], 1);
    const uint32_t w = 64, h = 64;
    float *planes = constant_planes(w, h, 0.3f);
    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
    d.dither = GLINT_DITHER_RANDOM;
    d.bits = 1;
    d.domain = GLINT_DOMAIN_LINEAR;
    d.seed = 7;
    uint32_t ow, oh;
    uint8_t *a = device_run(e, &d, w, h, planes, &ow, &oh);
    uint8_t *b = device_run(e, &d, w, h, planes, &ow, &oh);
    d.seed = 8;
    uint8_t *c = device_run(e, &d, w, h, planes, &ow, &oh);
    assert_memory_equal(a, b, (size_t)w * h * 3);
    assert_memory_not_equal(a, c, (size_t)w * h * 3);
    size_t lit = 0;
    for (size_t i = 0; i < (size_t)w * h * 3; ++i)
        lit += a[i] == 255;
    assert_true(fabs(lit / (double)(w * h * 3) - 0.3) < 0.02);
    d.dither = GLINT_DITHER_BAYER;
    uint8_t *o = device_run(e, &d, w, h, planes, &ow, &oh);
    lit = 0;
    for (size_t i = 0; i < (size_t)w * h * 3; ++i)
        lit += o[i] == 255;
    assert_true(fabs(lit / (double)(w * h * 3) - 0.3) <= 1.0 / 64);
    glint_free(e->ctx, a);
    glint_free(e->ctx, b);
    glint_free(e->ctx, c);
    glint_free(e->ctx, o);
    free(planes);
    /* the display domain's threshold against the definition, written out
     * here in 64 bits: j = X / S, up when (X - j S) 2^(b+1) >= (2r + 1) S */
    const uint32_t rw = 67, rh = 13;
    float *rp = random_planes(rw, rh, false);
    for (int m = GLINT_DITHER_BAYER; m <= GLINT_DITHER_RANDOM; ++m)
        for (uint32_t bits = 1; bits <= 8; bits += 3) {
            glint_encode_desc od = GLINT_ENCODE_DESC_INIT;
            od.dither = (glint_dither)m;
            od.bits = bits;
            od.seed = 99;
            uint8_t *got = serial_run(&od, rw, rh, rp, NULL, NULL);
            const uint32_t top = (1u << bits) - 1, S = 1u << (12 - bits);
            for (uint32_t y = 0; y < rh; ++y)
                for (uint32_t x = 0; x < rw; ++x)
                    for (uint32_t ch = 0; ch < 3; ++ch) {
                        float v = rp[ch * rw * rh + y * rw + x];
                        int64_t X = glint__code_reference(0, top * S, v), j = X / S;
                        int rb = m == GLINT_DITHER_BAYER ? 6 : 16;
                        int64_t r = m == GLINT_DITHER_BAYER ? GLINT_POST_BAYER[(y % 8) * 8 + x % 8]
                                                            : glint_post_random(99, x, y, ch);
                        int64_t k =
                            j >= top ? top : j + ((X - j * S) << (rb + 1) >= (2 * r + 1) * S);
                        assert_int_equal(got[3 * (y * rw + x) + ch], (510 * k + top) / (2 * top));
                    }
            free(got);
        }
    free(rp);
}

/* ------------------------------------------------------------ API */

static void test_encode_api_errors(void **state)
{
    test_env *e = *state;
    float rgb[3] = {0.5f, 0.5f, 0.5f};
    uint8_t *out = (uint8_t *)1;
    uint32_t ow, oh;
    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
    assert_int_equal(glint_image_encode(NULL, &d, 1, 1, rgb, &out, &ow, &oh),
                     GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_image_encode(e->ctx, &d, 1, 1, NULL, &out, &ow, &oh),
                     GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_image_encode(e->ctx, &d, 0, 1, rgb, &out, &ow, &oh),
                     GLINT_ERROR_INVALID_ARGUMENT);
    assert_null(out);
    struct {
        glint_encode_desc d;
        const char *msg;
    } bad[] = {
        {.d = {.bits = 8}, "glint_encode_desc.size is 0: initialize it with its _INIT macro"},
        {.d = {.size = sizeof(glint_encode_desc), .bits = 9}, "bits"},
        {.d = {.size = sizeof(glint_encode_desc), .dither = (glint_dither)11}, "dither"},
        {.d = {.size = sizeof(glint_encode_desc), .scan = (glint_scan)2}, "scan"},
        {.d = {.size = sizeof(glint_encode_desc), .domain = (glint_domain)2}, "domain"},
        {.d = {.size = sizeof(glint_encode_desc), .saturate = (glint_saturate)2}, "saturation"},
        {.d = {.size = sizeof(glint_encode_desc), .grey = 2}, "grey"},
        {.d = {.size = sizeof(glint_encode_desc), .gamma = 0.1f}, "gamma"},
        {.d = {.size = sizeof(glint_encode_desc), .exposure = NAN}, "exposure"},
        {.d = {.size = sizeof(glint_encode_desc), .exposure = 65}, "exposure"},
        {.d = {.size = sizeof(glint_encode_desc), .display_max = -1}, "display maximum"},
        {.d = {.size = sizeof(glint_encode_desc), .display_max = INFINITY}, "display maximum"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        test_env_clear(e);
        assert_int_equal(glint_image_encode(e->ctx, &bad[i].d, 1, 1, rgb, &out, &ow, &oh),
                         GLINT_ERROR_INVALID_ARGUMENT);
        assert_non_null(strstr(e->last_error, bad[i].msg));
    }
    /* NULL desc: the defaults, 8-bit sRGB */
    assert_int_equal(glint_image_encode(e->ctx, NULL, 1, 1, rgb, &out, &ow, &oh), GLINT_OK);
    assert_int_equal(ow, 1);
    assert_int_equal(out[0], glint__encode_reference(0, 0.5));
    glint_free(e->ctx, out);
}

/* glint_render's RGB8 is glint_image_encode of the frame's linear image, for
 * any post setting (one code path), halftone frames report their size, and
 * exposure +1 EV equals doubling the input. */
static void test_render_and_encode_agree(void **state)
{
    test_env *e = *state;
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    const uint32_t w = 40, h = 30;
    test_ortho_pixels(s, w, h);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    const double xy[] = {2, 2, 38, 4, 10, 28};
    const float colors[] = {1.2f, 0.1f, 0.4f, 0.3f, 0.9f, 0.05f, 0.02f, 0.5f, 1.0f};
    test_add_screen_tris(s, w, h, xy, 1, 0, mat, colors);
    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
    d.dither = GLINT_DITHER_JJN;
    d.bits = 2;
    d.scan = GLINT_SCAN_SERPENTINE;
    d.exposure = 1;
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.encode = &d;
    glint_frame *f = test_render(e, s, w, h, &rd);
    glint_image lin = GLINT_IMAGE_INIT, rgb8 = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &lin), GLINT_OK);
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &rgb8), GLINT_OK);
    uint8_t *out;
    uint32_t ow, oh;
    assert_int_equal(glint_image_encode(e->ctx, &d, w, h, lin.data, &out, &ow, &oh), GLINT_OK);
    assert_memory_equal(out, rgb8.data, (size_t)w * h * 3);
    glint_free(e->ctx, out);
    /* +1 EV == twice the input (a power of two scales exactly) */
    float *twice = malloc((size_t)w * h * 3 * sizeof *twice);
    assert_non_null(twice);
    for (size_t i = 0; i < (size_t)w * h * 3; ++i)
        twice[i] = 2 * ((const float *)lin.data)[i];
    d.exposure = 0;
    assert_int_equal(glint_image_encode(e->ctx, &d, w, h, twice, &out, &ow, &oh), GLINT_OK);
    assert_memory_equal(out, rgb8.data, (size_t)w * h * 3);
    glint_free(e->ctx, out);
    free(twice);
    /* halftone: the frame's RGB8 image is 3 times larger */
    d.exposure = 1;
    d.dither = GLINT_DITHER_HALFTONE3;
    assert_int_equal(glint_render(e->ctx, s, &rd, f), GLINT_OK);
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &rgb8), GLINT_OK);
    assert_int_equal(rgb8.width, 3 * w);
    assert_int_equal(rgb8.height, 3 * h);
    /* and back to the default, whose bytes the golden images hold */
    assert_int_equal(glint_render(e->ctx, s, NULL, f), GLINT_OK);
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &rgb8), GLINT_OK);
    assert_int_equal(rgb8.width, w);
    const uint8_t *px = rgb8.data;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &lin), GLINT_OK);
    const float *lx = lin.data;
    for (size_t i = 0; i < (size_t)w * h * 3; ++i)
        assert_int_equal(px[i], glint__encode_reference(0, lx[i]));
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tables_exact_every_depth),
        cmocka_unit_test(test_device_codes_every_depth),
        cmocka_unit_test(test_diffusion_device_matches_serial),
        cmocka_unit_test(test_diffusion_defaults_large),
        cmocka_unit_test(test_diffusion_matches_docs),
        cmocka_unit_test(test_parallel_methods_match_serial),
        cmocka_unit_test(test_fs_checkerboard),
        cmocka_unit_test(test_constant_images_stable),
        cmocka_unit_test(test_out_of_range_clamped),
        cmocka_unit_test(test_saturate_max),
        cmocka_unit_test(test_halftone_patterns),
        cmocka_unit_test(test_halftone_cells),
        cmocka_unit_test(test_ordered_and_random),
        cmocka_unit_test(test_encode_api_errors),
        cmocka_unit_test(test_render_and_encode_agree),
    };
    return test_main(argc, argv, "dither", tests, test_env_setup, test_env_teardown);
}
