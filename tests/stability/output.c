/* stability/output.c: the output of extreme images: constant, HDR, out of gamut and infinite, tiny, and EXR sizes (tests/test_stability.c runs them). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../reference.h"
#include "stability.h"

/* ------------------------------------------------------------ output */

/* A constant image of value v: the guard-band triangle (test_raster's
 * test_guard_band) with COLOR_0 = v under the flat material. */
static glint_frame *constant_frame(test_env *e, uint32_t w, uint32_t h, float v)
{
    uint32_t mat;
    glint_scene *s = st_flat_scene(e, &mat);
    test_ortho_pixels(s, w, h);
    const double xy[] = {-1e6, -1e6, 3e6, -1e6, -1e6, 3e6};
    const float col[9] = {v, v, v, v, v, v, v, v, v};
    test_add_screen_tris(s, w, h, xy, 1, 0, mat, col);
    glint_frame *f = test_render(e, s, w, h, NULL);
    glint_scene_destroy(s);
    return f;
}

/* Constant images at 0, 1, just above 0 and just below 1: the 8-bit image
 * must be constant and each code the correctly rounded one. Just above 0
 * and just below 1 are taken in the two senses that matter: the extreme
 * floats (the smallest denormal 0x1p-149, FLT_MIN, the largest float below
 * 1) and the floats on either side of the thresholds of codes 1 and 255.
 * The encode kernel gets them exactly (constant planes); through a render,
 * the interpolation of a constant is not exactly constant in float32
 * (q0 c + q1 c + q2 c with q0 + q1 + q2 = 1 +- 1 ulp), which moves a value
 * that sits on a threshold by one code on some pixels (counted,
 * docs/stability.md). 8 bits only: the 1- and 2-bit (dithered) outputs are
 * not in glint yet. */
void test_constant_images(void **state)
{
    test_env *e = *state;
    enum { W = 48, H = 16 };
    glint_encode_lut lut;
    assert_int_equal(glint__encode_lut_build(NULL, 0, &lut), GLINT_OK);
    const float v[] = {0,          0x1p-149f,
                       FLT_MIN,    nextafterf(lut.t[1], 0),
                       lut.t[1],   nextafterf(lut.t[255], 0),
                       lut.t[255], nextafterf(1, 0),
                       1};
    const uint8_t want[] = {0, 0, 0, 0, 1, 254, 255, 255, 255};
    glint__encode_lut_free(NULL, &lut);
    float *planes = malloc(sizeof(float) * 3 * W * H);
    assert_non_null(planes);
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i) {
        assert_int_equal(glint__encode_reference(0, v[i]), want[i]);
        for (int p = 0; p < 3 * W * H; ++p)
            planes[p] = v[i];
        uint8_t *rgb = test_encode_planes(e->ctx, W, H, planes, 0);
        for (int p = 0; p < 3 * W * H; ++p)
            if (rgb[p] != want[i])
                fail_msg("constant %a: code %d at byte %d, want %d", v[i], rgb[p], p, want[i]);
        free(rgb);
        /* through a render */
        glint_frame *f = constant_frame(e, W, H, v[i]);
        const float *lin = st_linear_image(f);
        glint_image im = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
        const uint8_t *b = im.data;
        int off = 0, flushed = 0;
        for (int p = 0; p < 3 * W * H; ++p) {
            /* within 2 ulps, or a denormal flushed to zero by the device */
            bool flush = v[i] > 0 && v[i] < FLT_MIN && lin[p] == 0;
            if (!(fabsf(lin[p] - v[i]) <= 2 * FLT_EPSILON * v[i]) && !flush)
                fail_msg("constant %a rendered as %a at %d", v[i], lin[p], p);
            flushed += flush;
            off += b[p] != want[i];
            assert_true(abs((int)b[p] - want[i]) <= 1);
        }
        /* exactly constant unless the value sits within 2 ulps of a threshold */
        bool on_threshold = i >= 3 && i <= 6;
        if (!on_threshold)
            assert_int_equal(off, 0);
        if (off || flushed)
            printf("  constant %a: %d of %d channels one code off, %d flushed to 0\n", v[i], off,
                   3 * W * H, flushed);
        glint_frame_destroy(f);
    }
    free(planes);
}

/* Out-of-gamut and infinite values in the HDR image: the 8-bit encode
 * clamps (above 1 and +inf: 255; negative, -inf and NaN: 0) where a naive
 * cast wraps or is undefined; EXR keeps them (float bit for bit; half
 * rounds, overflowing to inf). Through a render, an intensity that
 * overflows to inf drops its triangle (docs/pipeline.md: non-finite
 * intensities are culled in setup), leaving the background. */
void test_hdr_out_of_gamut_and_infinite(void **state)
{
    test_env *e = *state;
    const float x[12] = {2,     1e30f, INFINITY, -1,    -INFINITY, NAN,
                         -0.0f, 0.5f,  65504,    65520, 1e-8f,     FLT_MAX};
    const uint8_t want8[12] = {255, 255, 255, 0, 0, 0, 0, 188, 255, 255, 0, 255};
    enum { W = 4, H = 1 }; /* 12 values: 4 pixels x 3 channels */
    float planes[12];
    for (int c = 0; c < 3; ++c)
        for (int p = 0; p < W; ++p)
            planes[c * W + p] = x[3 * p + c];
    uint8_t *rgb = test_encode_planes(e->ctx, W, H, planes, 0);
    for (int i = 0; i < 12; ++i)
        if (rgb[i] != want8[i])
            fail_msg("encode of %g: %d, want %d", x[i], rgb[i], want8[i]);
    free(rgb);
    char path[] = "/tmp/glint-stability-XXXXXX.exr";
    int fd = mkstemps(path, 4);
    assert_true(fd >= 0);
    close(fd);
    for (int half = 0; half < 2; ++half) {
        assert_int_equal(
            glint_exr_write(e->ctx, path, W, H, x, half ? GLINT_EXR_TYPE_HALF : GLINT_EXR_TYPE_FLOAT),
            GLINT_OK);
        uint32_t w, h;
        float *back;
        assert_int_equal(glint_exr_read(e->ctx, path, &w, &h, &back), GLINT_OK);
        assert_int_equal(w * h, W * H);
        for (int i = 0; i < 12; ++i) {
            float want = x[i];
            if (half) /* 65520 and beyond would round to infinity: the largest half,
                         65504, instead (a finite image stays finite) */
                want = i == 1 || i == 9 || i == 11 ? 65504.0f : i == 10 ? 0x1p-24f * 0 : x[i];
            if (half && i == 10) /* 1e-8 is below the smallest half denormal 2^-24 / 2 */
                want = 0;
            if (isnan(x[i]) ? !isnan(back[i]) : memcmp(&back[i], &want, 4) != 0)
                fail_msg("%s EXR: %a came back as %a, want %a", half ? "half" : "float", x[i],
                         back[i], want);
        }
        glint_free(e->ctx, back);
    }
    unlink(path);
    /* an intensity that overflows: two lights of FLT_MAX / 2 * 3 sum to inf */
    enum { PW = 16, PH = 16 };
    uint32_t mat;
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, PW, PH);
    mat = test_flat_material(s);
    for (int k = 0; k < 2; ++k) {
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
        l.intensity = FLT_MAX * 0.75f;
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    }
    const double xy[] = {-1, -1, 40, -1, -1, 40};
    test_add_screen_tris(s, PW, PH, xy, 1, 0, mat, NULL);
    glint_frame *f = test_render(e, s, PW, PH, NULL);
    const float *lin = st_linear_image(f);
    for (int p = 0; p < 3 * PW * PH; ++p)
        assert_true(lin[p] == 0); /* dropped, not white */
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* A triangle larger than the w x h image whose colour is affine in screen
 * position: (0.3 + 0.1 x / w, 0.3 + 0.1 y / h, 0.25). */
static glint_frame *gradient_frame(test_env *e, uint32_t w, uint32_t h)
{
    uint32_t mat;
    glint_scene *s = st_flat_scene(e, &mat);
    test_ortho_pixels(s, w, h);
    const double xy[6] = {-1.0 * w, -1.0 * h, 3.0 * w, -1.0 * h, -1.0 * w, 3.0 * h};
    float col[9];
    for (int v = 0; v < 3; ++v) {
        col[3 * v] = (float)(0.3 + 0.1 * xy[2 * v] / w);
        col[3 * v + 1] = (float)(0.3 + 0.1 * xy[2 * v + 1] / h);
        col[3 * v + 2] = 0.25f;
    }
    test_add_screen_tris(s, w, h, xy, 1, 0, mat, col);
    glint_frame *f = test_render(e, s, w, h, NULL);
    glint_scene_destroy(s);
    return f;
}

/* Images of 1 x 1, 1 x N and N x 1 pixels: aspect ratios of 1/1000 and
 * 1000, a single tile row or column, rows narrower than the 8-pixel raster
 * blocks. A triangle larger than the image with colour affine in screen
 * position must give, at every pixel centre, that function; the files
 * (PNG, PPM, EXR) must hold the same pixels. */
void test_tiny_images(void **state)
{
    test_env *e = *state;
    /* 1 x 37: its last EXR chunk zlib does not shrink (test_exr_zip_equal_size) */
    const uint32_t sizes[][2] = {{1, 1}, {1, 36}, {1, 37}, {37, 1}, {1, 1000}, {1000, 1}, {2, 3}};
    char dir[] = "/tmp/glint-stability-XXXXXX";
    assert_non_null(mkdtemp(dir));
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; ++k) {
        const uint32_t w = sizes[k][0], h = sizes[k][1];
        glint_frame *f = gradient_frame(e, w, h);
        const float *lin = st_linear_image(f);
        glint_image im = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
        const uint8_t *b = im.data;
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t x = 0; x < w; ++x) {
                const float *p = &lin[3 * (y * w + x)];
                double want[3] = {0.3 + 0.1 * (x + 0.5) / w, 0.3 + 0.1 * (y + 0.5) / h, 0.25};
                for (int c = 0; c < 3; ++c) {
                    if (fabs(p[c] - want[c]) > 2e-6)
                        fail_msg("%ux%u pixel (%u, %u) ch %d: %.8g, want %.8g", w, h, x, y, c, p[c],
                                 want[c]);
                    assert_int_equal(b[3 * (y * w + x) + c], glint__encode_reference(0, p[c]));
                }
            }
        char png[128], ppm[128], exr[128];
        snprintf(png, sizeof png, "%s/t.png", dir);
        snprintf(ppm, sizeof ppm, "%s/t.ppm", dir);
        snprintf(exr, sizeof exr, "%s/t.exr", dir);
        assert_int_equal(glint_frame_write(f, png), GLINT_OK);
        assert_int_equal(glint_frame_write(f, ppm), GLINT_OK);
        assert_int_equal(glint_frame_write(f, exr), GLINT_OK);
        uint32_t rw, rh;
        uint8_t *back = test_read_png(png, &rw, &rh);
        assert_non_null(back);
        assert_true(rw == w && rh == h);
        assert_memory_equal(back, b, (size_t)w * h * 3);
        free(back);
        size_t n;
        uint8_t *file = test_read_file(ppm, &n);
        char header[64];
        int hl = snprintf(header, sizeof header, "P6\n%u %u\n255\n", w, h);
        assert_int_equal(n, (size_t)hl + (size_t)w * h * 3);
        assert_memory_equal(file, header, (size_t)hl);
        assert_memory_equal(file + hl, b, (size_t)w * h * 3);
        free(file);
        float *hdr;
        assert_int_equal(glint_exr_read(e->ctx, exr, &rw, &rh, &hdr), GLINT_OK);
        assert_true(rw == w && rh == h);
        for (size_t i = 0; i < (size_t)w * h * 3; ++i) /* half: 11 significant bits */
            assert_float_equal(hdr[i], lin[i], lin[i] * 0x1p-11);
        glint_free(e->ctx, hdr);
        unlink(png);
        unlink(ppm);
        unlink(exr);
        glint_frame_destroy(f);
    }
    assert_int_equal(rmdir(dir), 0);
}

/* OpenEXR 3.1's ZIP encoder (Debian 12's libopenexr 3.1.5) stores the zlib
 * bytes of a chunk whose compressed size equals its packed size, and every
 * reader takes a chunk of that size for uncompressed data: the pixels came
 * back as garbage (upstream issue #2306, fixed by PR #2307). Tiny chunks
 * make the coincidence common: a 1 x 37 half image (its last chunk, 5 rows
 * of 30 bytes) and this 37 x 1 float one (444 bytes) both hit it.
 * glint_exr_write's compress step stores the packed bytes unless zlib makes
 * them strictly smaller: every value must come back (float bit for bit,
 * half within its rounding), and an image zlib can shrink must still be
 * written compressed. */
void test_exr_zip_equal_size(void **state)
{
    test_env *e = *state;
    float rgb[37 * 3];
    for (int i = 0; i < 37 * 3; ++i)
        rgb[i] = 0.3f + 0.001f * (i % 100);
    char path[] = "/tmp/glint-stability-XXXXXX.exr";
    int fd = mkstemps(path, 4);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(glint_exr_write(e->ctx, path, 37, 1, rgb, GLINT_EXR_TYPE_FLOAT), GLINT_OK);
    uint32_t w, h;
    float *back;
    assert_int_equal(glint_exr_read(e->ctx, path, &w, &h, &back), GLINT_OK);
    unlink(path);
    int bad_float = 0, bad_half = 0;
    for (int i = 0; i < 37 * 3; ++i) /* got: all garbage (-6.7e-37, -0.0002, ...) */
        bad_float += back[i] != rgb[i];
    glint_free(e->ctx, back);
    glint_frame *f = gradient_frame(e, 1, 37); /* as test_tiny_images would draw it */
    assert_int_equal(glint_frame_write(f, path), GLINT_OK);
    assert_int_equal(glint_exr_read(e->ctx, path, &w, &h, &back), GLINT_OK);
    unlink(path);
    const float *lin = st_linear_image(f);
    for (int i = 0; i < 37 * 3; ++i) /* got: -20384, ... from row 32 on */
        bad_half += !(fabsf(back[i] - lin[i]) <= lin[i] * 0x1p-11);
    glint_free(e->ctx, back);
    glint_frame_destroy(f);
    if (bad_float || bad_half)
        fail_msg("%d of 111 float values and %d of 111 half values came back wrong", bad_float,
                 bad_half);
    /* ZIP is kept where it pays: a smooth 64 x 64 float image takes far
     * less than its 48 KiB of raw pixels, and comes back bit for bit */
    enum { N = 64 };
    float *big = malloc(sizeof(float) * 3 * N * N);
    assert_non_null(big);
    for (int i = 0; i < 3 * N * N; ++i)
        big[i] = 0.25f + (float)(i / 3 / N) / 256;
    assert_int_equal(glint_exr_write(e->ctx, path, N, N, big, GLINT_EXR_TYPE_FLOAT), GLINT_OK);
    size_t bytes;
    uint8_t *file = test_read_file(path, &bytes);
    assert_non_null(file);
    free(file);
    assert_true(bytes < sizeof(float) * 3 * N * N / 8);
    assert_int_equal(glint_exr_read(e->ctx, path, &w, &h, &back), GLINT_OK);
    unlink(path);
    assert_true(w == N && h == N);
    assert_memory_equal(back, big, sizeof(float) * 3 * N * N);
    glint_free(e->ctx, back);
    free(big);
}
