/* test_image.c: PNG, PPM and EXR writers and the EXR reader.
 *
 * Files are read back with code independent of the writers: libpng's reader
 * for PNG, a byte comparison for PPM, and for EXR a float -> half reference
 * of its own, plus files this test writes itself through OpenEXRCore (other
 * layouts, data windows, tiles) for the reader. No OpenCL: ctx is NULL, or a
 * fake context (only its log and allocator fields) where messages or the
 * allocator are checked. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <openexr.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "../host/image.h"
#include "util.h"

/* ------------------------------------------------------------ fixtures */

static char tmp_dir[64];

static int group_setup(void **state)
{
    snprintf(tmp_dir, sizeof tmp_dir, "/tmp/glint_test_image_XXXXXX");
    return mkdtemp(tmp_dir) ? 0 : -1;
}

static int group_teardown(void **state)
{
    /* Fails (and so reports) when a test left a file behind. */
    return rmdir(tmp_dir);
}

static const char *tmp_path(char buf[256], const char *name)
{
    snprintf(buf, 256, "%s/%s", tmp_dir, name);
    return buf;
}

static bool file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static test_rng rng = {12345};

static uint8_t *random_rgb8(uint32_t w, uint32_t h)
{
    uint8_t *p = malloc((size_t)w * h * 3);
    assert_non_null(p);
    for (size_t i = 0; i < (size_t)w * h * 3; i++)
        p[i] = (uint8_t)(test_rng_u32(&rng) >> 7);
    return p;
}

static float bits_float(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static uint32_t float_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* A context with only what the image code uses: a log that keeps the last
 * error, and an allocator that counts. */
typedef struct capture {
    int errors;
    glint_result code;
    char message[1024];
    test_alloc alloc;
} capture;

static void capture_log(void *user, glint_log_level level, glint_result code, const char *msg)
{
    capture *c = user;
    if (level == GLINT_LOG_LEVEL_ERROR) {
        c->errors++;
        c->code = code;
        snprintf(c->message, sizeof c->message, "%s", msg);
    }
}

static glint_context fake_ctx;

static glint_context *fake_context(capture *c)
{
    memset(c, 0, sizeof *c);
    memset(&fake_ctx, 0, sizeof fake_ctx);
    fake_ctx.host.log = capture_log;
    fake_ctx.host.log_user = c;
    fake_ctx.host.log_level = GLINT_LOG_LEVEL_WARNING;
    fake_ctx.host.allocator = test_alloc_hooks(&c->alloc);
    return &fake_ctx;
}

/* ------------------------------------------------------------ PNG */

/* The PNG at path reads back (libpng) as w x h pixels rgb. */
static void assert_png_is(const char *path, uint32_t w, uint32_t h, const uint8_t *rgb)
{
    uint32_t rw, rh;
    uint8_t *back = test_read_png(path, &rw, &rh);
    assert_non_null(back);
    assert_int_equal(rw, w);
    assert_int_equal(rh, h);
    assert_memory_equal(back, rgb, (size_t)w * h * 3);
    free(back);
}

static void test_png_round_trip(void **state)
{
    char path[256], path2[256];
    const uint32_t w = 37, h = 23; /* odd width: rows are not 4-byte multiples */
    uint8_t *rgb = random_rgb8(w, h);
    assert_int_equal(glint_png_write(NULL, tmp_path(path, "a.png"), w, h, rgb), GLINT_OK);
    assert_png_is(path, w, h, rgb);

    /* Deterministic: the same pixels give the same bytes. */
    assert_int_equal(glint_png_write(NULL, tmp_path(path2, "b.png"), w, h, rgb), GLINT_OK);
    size_t n1, n2;
    uint8_t *f1 = test_read_file(path, &n1), *f2 = test_read_file(path2, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(f1, f2, n1);

    free(f1);
    free(f2);
    free(rgb);
    unlink(path);
    unlink(path2);
}

/* Every compression level gives the same pixels back; the smaller levels
 * give smaller files on a smooth image (a gradient, as renders are);
 * an unknown level is refused. */
static void test_png_compression_levels(void **state)
{
    const uint32_t w = 320, h = 200;
    uint8_t *rgb = malloc((size_t)w * h * 3);
    assert_non_null(rgb);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                rgb[3 * ((size_t)y * w + x) + c] = (uint8_t)((x * (c + 1) + y * 3) / 5);
    size_t sizes[3];
    for (int level = GLINT_PNG_COMPRESSION_FAST; level <= GLINT_PNG_COMPRESSION_SMALL; ++level) {
        char path[256];
        assert_int_equal(glint_png_write_compressed(NULL, tmp_path(path, "level.png"), w, h, rgb,
                                                    (glint_png_compression)level),
                         GLINT_OK);
        assert_png_is(path, w, h, rgb);
        free(test_read_file(path, &sizes[level]));
        unlink(path);
    }
    /* the levels are taken: small is strictly smaller than fast */
    assert_true(sizes[GLINT_PNG_COMPRESSION_SMALL] <= sizes[GLINT_PNG_COMPRESSION_BALANCED]);
    assert_true(sizes[GLINT_PNG_COMPRESSION_SMALL] < sizes[GLINT_PNG_COMPRESSION_FAST]);
    char path[256];
    assert_int_equal(glint_png_write_compressed(NULL, tmp_path(path, "bad.png"), w, h, rgb,
                                                (glint_png_compression)3),
                     GLINT_ERROR_INVALID_ARGUMENT);
    free(rgb);
    /* rows longer than the fast writer's 64 KB buffer (it takes them in
     * pieces), an odd number of them (the halves differ) */
    const uint32_t ww = 25000, wh = 3;
    uint8_t *wide = random_rgb8(ww, wh);
    assert_int_equal(glint_png_write(NULL, tmp_path(path, "wide.png"), ww, wh, wide), GLINT_OK);
    assert_png_is(path, ww, wh, wide);
    free(wide);
    unlink(path);
}

static void test_png_one_pixel(void **state)
{
    char path[256];
    const uint8_t px[3] = {255, 0, 128};
    assert_int_equal(glint_png_write(NULL, tmp_path(path, "one.png"), 1, 1, px), GLINT_OK);
    assert_png_is(path, 1, 1, px);
    unlink(path);
}

/* ------------------------------------------------------------ PPM */

static void test_ppm_round_trip(void **state)
{
    char path[256];
    const uint32_t w = 13, h = 7;
    uint8_t *rgb = random_rgb8(w, h);
    assert_int_equal(glint_ppm_write(NULL, tmp_path(path, "a.ppm"), w, h, rgb), GLINT_OK);

    size_t n;
    uint8_t *file = test_read_file(path, &n);
    const char header[] = "P6\n13 7\n255\n";
    size_t hl = sizeof header - 1;
    assert_int_equal(n, hl + (size_t)w * h * 3);
    assert_memory_equal(file, header, hl);
    assert_memory_equal(file + hl, rgb, (size_t)w * h * 3);

    /* A parse as a reader would do it agrees. */
    unsigned pw, ph, maxval;
    char magic[3];
    file[n] = '\0';
    assert_int_equal(sscanf((char *)file, "%2s %u %u %u", magic, &pw, &ph, &maxval), 4);
    assert_string_equal(magic, "P6");
    assert_int_equal(pw, w);
    assert_int_equal(ph, h);
    assert_int_equal(maxval, 255);

    free(file);
    free(rgb);
    unlink(path);
}

/* ------------------------------------------------------------ EXR */

/* Reference float -> half -> float, written from the definition rather
 * than bit twiddling: round |x| to the nearest multiple of the half quantum
 * at its binade (2^-24 below 2^-14), ties to even (nearbyint in the default
 * rounding mode); at or above 65520, the midpoint to 2^16, infinity. */
static float ref_half(float x)
{
    if (isnan(x) || isinf(x))
        return x;
    double a = fabs((double)x);
    if (a >= 65520.0)
        return copysignf(INFINITY, x);
    double q = ldexp(1.0, -24);
    if (a >= ldexp(1.0, -14)) {
        int e;
        frexp(a, &e); /* a in [2^(e-1), 2^e) */
        q = ldexp(1.0, e - 1 - 10);
    }
    return copysignf((float)(nearbyint(a / q) * q), x);
}

static void test_half_reference(void **state)
{
    /* Known values, so that the reference itself is checked. */
    assert_true(ref_half(1.0f / 3.0f) == 0.333251953125f);
    assert_true(ref_half(0.1f) == 0.0999755859375f);
    assert_true(ref_half(65504.0f) == 65504.0f);
    assert_true(ref_half(65519.0f) == 65504.0f);
    assert_true(isinf(ref_half(65520.0f)));
    assert_true(ref_half(1.0f + 0x1p-11f) == 1.0f);                /* tie: to even */
    assert_true(ref_half(1.0f + 3 * 0x1p-11f) == 1.0f + 0x1p-9f);  /* tie: to even */
    assert_true(ref_half(0x1p-25f) == 0.0f);                       /* tie with 0 */
    assert_true(ref_half(1.5f * 0x1p-24f) == 0x1p-23f);            /* subnormal tie */
    assert_true(ref_half(0x1p-14f - 0x1p-25f) == 0x1p-14f);        /* into normals */
    assert_true(ref_half(1e-8f) == 0.0f);
    assert_true(signbit(ref_half(-1e-9f)));
}

enum { EW = 19, EH = 37 }; /* 37 rows: ZIP chunks of 16 rows, the last partial */

/* Values worth a round trip; the rest of the image is random. */
static const float special_values[] = {
    0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 2.0f, 1.0f / 3.0f, 0.1f, 100.25f, -3.75f, 1e6f, -1e6f,
    65504.0f, 65519.0f, 65520.0f, -65520.0f, 1e30f, FLT_MAX, -FLT_MAX, FLT_MIN, 1e-40f,
    -1e-40f, 1e-45f, 0x1p-14f, 0x1p-24f, 0x1p-25f, 1.5f * 0x1p-24f, 0x1p-14f - 0x1p-25f,
    1.0f + 0x1p-11f, 1.0f + 3 * 0x1p-11f, 3e-8f, 1e-8f, 6e-5f, INFINITY, -INFINITY,
};

static float *exr_test_image(bool any_bits)
{
    size_t n = (size_t)EW * EH * 3;
    float *v = malloc(n * sizeof *v);
    assert_non_null(v);
    size_t ns = sizeof special_values / sizeof special_values[0];
    for (size_t i = 0; i < n; i++) {
        if (i < ns) {
            v[i] = special_values[i];
        } else if (any_bits) {
            v[i] = bits_float(test_rng_u32(&rng)); /* every pattern: NaN payloads, denormals */
        } else {
            /* magnitudes 2^-27 .. 2^17: half subnormals, normals, overflow */
            uint32_t e = (uint32_t)(127 - 27 + (int)(test_rng_u32(&rng) % 45));
            v[i] = bits_float((test_rng_u32(&rng) & 0x80000000u) | (e << 23) | (test_rng_u32(&rng) & 0x7fffffu));
        }
    }
    v[n - 1] = NAN;
    v[n - 2] = -bits_float(0x7fc01234u); /* a NaN with a payload */
    return v;
}

static void test_exr_float_round_trip(void **state)
{
    char path[256];
    float *rgb = exr_test_image(true);
    assert_int_equal(glint_exr_write(NULL, tmp_path(path, "f.exr"), EW, EH, rgb, GLINT_EXR_TYPE_FLOAT),
                     GLINT_OK);
    uint32_t w = 0, h = 0;
    float *back = NULL;
    assert_int_equal(glint_exr_read(NULL, path, &w, &h, &back), GLINT_OK);
    assert_int_equal(w, EW);
    assert_int_equal(h, EH);
    /* Bit-exact, NaN payloads and the sign of zero included. */
    assert_memory_equal(back, rgb, (size_t)EW * EH * 3 * sizeof(float));
    glint_free(NULL, back);
    free(rgb);
    unlink(path);
}

static void test_exr_half_round_trip(void **state)
{
    char path[256];
    float *rgb = exr_test_image(false);
    assert_int_equal(glint_exr_write(NULL, tmp_path(path, "h.exr"), EW, EH, rgb, GLINT_EXR_TYPE_HALF),
                     GLINT_OK);
    uint32_t w = 0, h = 0;
    float *back = NULL;
    assert_int_equal(glint_exr_read(NULL, path, &w, &h, &back), GLINT_OK);
    assert_int_equal(w, EW);
    assert_int_equal(h, EH);
    for (size_t i = 0; i < (size_t)EW * EH * 3; i++) {
        /* finite values beyond the half range are clamped to it, not infinite */
        float want = isfinite(rgb[i]) && fabsf(rgb[i]) >= 65520.0f ? copysignf(65504.0f, rgb[i])
                                                                    : ref_half(rgb[i]);
        assert_true(!isfinite(rgb[i]) || isfinite(back[i]));
        if (isnan(want)) {
            assert_true(isnan(back[i]));
            continue;
        }
        if (float_bits(back[i]) != float_bits(want))
            fail_msg("value %zu: %a (%.9g) became %a, want %a", i, (double)rgb[i],
                     (double)rgb[i], (double)back[i], (double)want);
    }
    assert_true(back[6] == 0.333251953125f); /* 1/3, pixel 2 red */

    /* Half files are smaller than float ones of the same image. */
    char fpath[256];
    assert_int_equal(glint_exr_write(NULL, tmp_path(fpath, "f.exr"), EW, EH, rgb, GLINT_EXR_TYPE_FLOAT),
                     GLINT_OK);
    struct stat sh, sf;
    assert_int_equal(stat(path, &sh), 0);
    assert_int_equal(stat(fpath, &sf), 0);
    assert_true(sh.st_size < sf.st_size);

    glint_free(NULL, back);
    free(rgb);
    unlink(path);
    unlink(fpath);
}

/* An EXR written by this test through OpenEXRCore, not through glint:
 * channel c holds base + x + 8 y at pixel (x, y) of the data window (exact in
 * half for the small sizes used here). Tiled: a single 32x32 tile. */
typedef struct test_channel {
    const char *name;
    exr_pixel_type_t type;
    float base;
} test_channel;

static float test_value(const test_channel *c, int x, int y) { return c->base + x + 8.0f * y; }

static void make_exr(const char *path, bool tiled, int ox, int oy, int w, int h,
                     const test_channel *ch, int nch)
{
    assert_true(w <= 32 && h <= 32 && nch <= 8);
    exr_context_t exr = NULL;
    assert_int_equal(exr_start_write(&exr, path, EXR_WRITE_FILE_DIRECTLY, NULL), EXR_ERR_SUCCESS);
    int part;
    assert_int_equal(
        exr_add_part(exr, NULL, tiled ? EXR_STORAGE_TILED : EXR_STORAGE_SCANLINE, &part),
        EXR_ERR_SUCCESS);
    exr_attr_box2i_t dw = {.min = {.x = ox, .y = oy}, .max = {.x = ox + w - 1, .y = oy + h - 1}};
    exr_attr_v2f_t center = {.x = 0, .y = 0};
    assert_int_equal(exr_initialize_required_attr(exr, part, &dw, &dw, 1.0f, &center, 1.0f,
                                                  EXR_LINEORDER_INCREASING_Y, EXR_COMPRESSION_ZIP),
                     EXR_ERR_SUCCESS);
    if (tiled)
        assert_int_equal(
            exr_set_tile_descriptor(exr, part, 32, 32, EXR_TILE_ONE_LEVEL, EXR_TILE_ROUND_DOWN),
            EXR_ERR_SUCCESS);
    for (int c = 0; c < nch; c++)
        assert_int_equal(exr_add_channel(exr, part, ch[c].name, ch[c].type,
                                         EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1),
                         EXR_ERR_SUCCESS);
    assert_int_equal(exr_write_header(exr), EXR_ERR_SUCCESS);

    /* Planar source data per channel, in the order added (the library
     * sorts its channel list, so match by name below). */
    uint32_t planes[8][32 * 32];
    for (int c = 0; c < nch; c++)
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                float v = test_value(&ch[c], x, y);
                planes[c][y * w + x] = ch[c].type == EXR_PIXEL_UINT ? (uint32_t)v : float_bits(v);
            }

    int32_t lines = 32;
    if (!tiled)
        assert_int_equal(exr_get_scanlines_per_chunk(exr, part, &lines), EXR_ERR_SUCCESS);
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    for (int y = 0; y < h; y += lines) {
        exr_chunk_info_t chunk;
        if (tiled)
            assert_int_equal(exr_write_tile_chunk_info(exr, part, 0, 0, 0, 0, &chunk),
                             EXR_ERR_SUCCESS);
        else
            assert_int_equal(exr_write_scanline_chunk_info(exr, part, oy + y, &chunk),
                             EXR_ERR_SUCCESS);
        assert_int_equal(y == 0 ? exr_encoding_initialize(exr, part, &chunk, &enc)
                                : exr_encoding_update(exr, part, &chunk, &enc),
                         EXR_ERR_SUCCESS);
        for (int i = 0; i < enc.channel_count; i++) {
            exr_coding_channel_info_t *ci = &enc.channels[i];
            int c = 0;
            while (strcmp(ch[c].name, ci->channel_name) != 0)
                c++;
            ci->user_data_type = ch[c].type == EXR_PIXEL_UINT ? EXR_PIXEL_UINT : EXR_PIXEL_FLOAT;
            ci->user_bytes_per_element = 4;
            ci->user_pixel_stride = 4;
            ci->user_line_stride = 4 * w;
            ci->encode_from_ptr = (const uint8_t *)&planes[c][y * w];
        }
        if (y == 0)
            assert_int_equal(exr_encoding_choose_default_routines(exr, part, &enc),
                             EXR_ERR_SUCCESS);
        assert_int_equal(exr_encoding_run(exr, part, &enc), EXR_ERR_SUCCESS);
    }
    assert_int_equal(exr_encoding_destroy(exr, &enc), EXR_ERR_SUCCESS);
    assert_int_equal(exr_finish(&exr), EXR_ERR_SUCCESS);
}

/* The reader against a file glint did not write: channels by name (B and
 * A before G and R in the file), mixed types, an extra channel, a data
 * window away from the origin, 20 rows = two ZIP chunks. Also checks the
 * buffer comes from the context's allocator. */
/* A finite image stays finite in a half EXR: 271,148 (10,000 point lights
 * on a small mesh) and FLT_MAX become 65504, with one warning that names
 * the float EXR; an image within the half range writes no warning. */
static void test_exr_half_stays_finite(void **state)
{
    (void)state;
    void *st = NULL; /* a context whose log the test reads */
    assert_int_equal(test_env_setup(&st), 0);
    test_env *e = st;
    char path[256];
    const float rgb[6] = {271148.0f, -FLT_MAX, 65504.0f, 1.0f, 65519.0f, 0.5f};
    test_env_clear(e);
    assert_int_equal(glint_exr_write(e->ctx, tmp_path(path, "big.exr"), 2, 1, rgb,
                                     GLINT_EXR_TYPE_HALF),
                     GLINT_OK);
    assert_int_equal(e->warnings, 1);
    assert_contains(e->last_warning, "2 values above the largest half");
    assert_contains(e->last_warning, "--exr-float");
    uint32_t w = 0, h = 0;
    float *back = NULL;
    assert_int_equal(glint_exr_read(e->ctx, path, &w, &h, &back), GLINT_OK);
    const float want[6] = {65504.0f, -65504.0f, 65504.0f, 1.0f, 65504.0f, 0.5f};
    assert_memory_equal(back, want, sizeof want);
    glint_free(e->ctx, back);
    const float small[6] = {1, 2, 3, 4, 5, 65504};
    test_env_clear(e);
    assert_int_equal(glint_exr_write(e->ctx, path, 2, 1, small, GLINT_EXR_TYPE_HALF), GLINT_OK);
    assert_int_equal(e->warnings, 0);
    /* float keeps the value */
    assert_int_equal(glint_exr_write(e->ctx, path, 2, 1, rgb, GLINT_EXR_TYPE_FLOAT), GLINT_OK);
    assert_int_equal(glint_exr_read(e->ctx, path, &w, &h, &back), GLINT_OK);
    assert_true(back[0] == 271148.0f);
    glint_free(e->ctx, back);
    unlink(path);
    test_env_teardown(&st);
}

static void test_exr_read_foreign(void **state)
{
    char path[256];
    const test_channel ch[] = {
        {"R", EXR_PIXEL_HALF, 0.25f},
        {"G", EXR_PIXEL_FLOAT, 0.5f},
        {"B", EXR_PIXEL_HALF, 0.75f},
        {"A", EXR_PIXEL_FLOAT, 1000.0f},
    };
    const int w = 5, h = 20;
    make_exr(tmp_path(path, "foreign.exr"), false, -3, 7, w, h, ch, 4);

    capture cap;
    glint_context *ctx = fake_context(&cap);
    uint32_t rw, rh;
    float *rgb = NULL;
    assert_int_equal(glint_exr_read(ctx, path, &rw, &rh, &rgb), GLINT_OK);
    assert_int_equal(cap.errors, 0);
    assert_int_equal(rw, w);
    assert_int_equal(rh, h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            for (int k = 0; k < 3; k++)
                assert_true(rgb[(y * w + x) * 3 + k] == test_value(&ch[k], x, y));
    assert_int_equal(cap.alloc.allocs, 1);
    glint_free(ctx, rgb);
    assert_int_equal(cap.alloc.frees, 1);
    unlink(path);
}

static void expect_read_unsupported(const char *name, bool tiled, const test_channel *ch, int nch,
                                    const char *words)
{
    char path[256];
    make_exr(tmp_path(path, name), tiled, 0, 0, 4, 3, ch, nch);
    capture cap;
    glint_context *ctx = fake_context(&cap);
    uint32_t w = 1, h = 1;
    float *rgb = (float *)&w; /* must be reset to NULL */
    assert_int_equal(glint_exr_read(ctx, path, &w, &h, &rgb), GLINT_ERROR_UNSUPPORTED);
    assert_null(rgb);
    assert_int_equal(w, 0);
    assert_int_equal(cap.errors, 1);
    assert_int_equal(cap.code, GLINT_ERROR_UNSUPPORTED);
    assert_non_null(strstr(cap.message, path));
    assert_non_null(strstr(cap.message, words));
    assert_int_equal(cap.alloc.allocs, cap.alloc.frees);
    unlink(path);
}

static void test_exr_read_unsupported(void **state)
{
    const test_channel rgb[] = {
        {"R", EXR_PIXEL_FLOAT, 1}, {"G", EXR_PIXEL_FLOAT, 2}, {"B", EXR_PIXEL_FLOAT, 3}};
    expect_read_unsupported("tiled.exr", true, rgb, 3, "tiled");
    const test_channel y_only[] = {{"Y", EXR_PIXEL_HALF, 1}};
    expect_read_unsupported("y.exr", false, y_only, 1, "R, G and B");
    const test_channel no_blue[] = {{"R", EXR_PIXEL_FLOAT, 1}, {"G", EXR_PIXEL_FLOAT, 2}};
    expect_read_unsupported("rg.exr", false, no_blue, 2, "R, G and B");
    const test_channel uint_green[] = {
        {"R", EXR_PIXEL_FLOAT, 1}, {"G", EXR_PIXEL_UINT, 2}, {"B", EXR_PIXEL_FLOAT, 3}};
    expect_read_unsupported("uint.exr", false, uint_green, 3, "channel G");
}

/* ------------------------------------------------------------ errors */

typedef glint_result (*writer_fn)(glint_context *ctx, const char *path, uint32_t w, uint32_t h,
                                  const void *pixels);

static glint_result write_png(glint_context *c, const char *p, uint32_t w, uint32_t h,
                              const void *px)
{
    return glint_png_write(c, p, w, h, px);
}
static glint_result write_ppm(glint_context *c, const char *p, uint32_t w, uint32_t h,
                              const void *px)
{
    return glint_ppm_write(c, p, w, h, px);
}
static glint_result write_exr(glint_context *c, const char *p, uint32_t w, uint32_t h,
                              const void *px)
{
    return glint_exr_write(c, p, w, h, px, GLINT_EXR_TYPE_HALF);
}

static const struct {
    const char *ext;
    writer_fn write;
} writers[] = {{"png", write_png}, {"ppm", write_ppm}, {"exr", write_exr}};
enum { NWRITERS = sizeof writers / sizeof writers[0] };

static const float some_pixels[4 * 4 * 3]; /* large enough for every writer at 4x4 */

static void test_write_invalid_arguments(void **state)
{
    char path[256];
    for (int i = 0; i < NWRITERS; i++) {
        char name[16];
        snprintf(name, sizeof name, "x.%s", writers[i].ext);
        tmp_path(path, name);
        assert_int_equal(writers[i].write(NULL, NULL, 4, 4, some_pixels),
                         GLINT_ERROR_INVALID_ARGUMENT);
        assert_int_equal(writers[i].write(NULL, "", 4, 4, some_pixels),
                         GLINT_ERROR_INVALID_ARGUMENT);
        assert_int_equal(writers[i].write(NULL, path, 4, 4, NULL), GLINT_ERROR_INVALID_ARGUMENT);
        assert_int_equal(writers[i].write(NULL, path, 0, 4, some_pixels),
                         GLINT_ERROR_INVALID_ARGUMENT);
        assert_int_equal(writers[i].write(NULL, path, 4, 0, some_pixels),
                         GLINT_ERROR_INVALID_ARGUMENT);
        assert_int_equal(writers[i].write(NULL, path, UINT32_MAX, UINT32_MAX, some_pixels),
                         GLINT_ERROR_TOO_LARGE);
        assert_false(file_exists(path)); /* checked before anything is created */
    }
    tmp_path(path, "x.exr");
    assert_int_equal(glint_exr_write(NULL, path, 4, 4, some_pixels, (glint_exr_type)7),
                     GLINT_ERROR_INVALID_ARGUMENT);
    assert_false(file_exists(path));

    /* The message names the writer. */
    capture cap;
    glint_context *ctx = fake_context(&cap);
    assert_int_equal(glint_ppm_write(ctx, path, 4, 4, NULL), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(cap.errors, 1);
    assert_int_equal(cap.code, GLINT_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(cap.message, "PPM"));
}

static void test_write_unwritable_path(void **state)
{
    for (int i = 0; i < NWRITERS; i++) {
        char path[64];
        snprintf(path, sizeof path, "/nonexistent/dir/x.%s", writers[i].ext);
        assert_int_equal(writers[i].write(NULL, path, 4, 4, some_pixels), GLINT_ERROR_IO);

        capture cap;
        glint_context *ctx = fake_context(&cap);
        assert_int_equal(writers[i].write(ctx, path, 4, 4, some_pixels), GLINT_ERROR_IO);
        assert_int_equal(cap.errors, 1);
        assert_int_equal(cap.code, GLINT_ERROR_IO);
        assert_non_null(strstr(cap.message, path));
        assert_non_null(strstr(cap.message, strerror(ENOENT)));
    }
}

/* A device that refuses every write (ENOSPC), at the first write or at
 * fclose. The writers must not remove it: as root, a private node of the
 * same device is used, so that a broken check cannot delete /dev/full. */
static bool full_device(char path[256])
{
    tmp_path(path, "full");
    if (mknod(path, S_IFCHR | 0666, makedev(1, 7)) == 0) {
        int fd = open(path, O_WRONLY); /* fails on a nodev mount */
        if (fd >= 0) {
            close(fd);
            return true;
        }
        unlink(path);
    }
    if (geteuid() != 0 && access("/dev/full", W_OK) == 0) {
        snprintf(path, 256, "/dev/full"); /* not removable without root */
        return true;
    }
    return false;
}

static void test_write_device_full(void **state)
{
    char path[256];
    if (!full_device(path))
        skip();
    for (int i = 0; i < NWRITERS; i++) {
        capture cap;
        glint_context *ctx = fake_context(&cap);
        assert_int_equal(writers[i].write(ctx, path, 4, 4, some_pixels), GLINT_ERROR_IO);
        assert_int_equal(cap.errors, 1);
        assert_non_null(strstr(cap.message, path));
        assert_non_null(strstr(cap.message, strerror(ENOSPC)));
        assert_true(file_exists(path));
    }
    if (strcmp(path, "/dev/full") != 0)
        unlink(path);
}

/* A write cut short on a regular file (file size limit: EFBIG) fails with
 * GLINT_ERROR_IO and leaves no partial file. */
static void test_write_short_removes_file(void **state)
{
    struct rlimit old;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
    const uint32_t w = 64, h = 64;
    float *pixels = malloc((size_t)w * h * 3 * sizeof(float));
    assert_non_null(pixels);
    for (size_t i = 0; i < (size_t)w * h * 3; i++)
        pixels[i] = bits_float((test_rng_u32(&rng) & 0x3fffffffu) | 0x30000000u); /* incompressible */

    struct rlimit small = old;
    small.rlim_cur = 4096;
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &small), 0);
    glint_result r[NWRITERS];
    bool left[NWRITERS];
    char message[NWRITERS][1024];
    for (int i = 0; i < NWRITERS; i++) {
        char path[256], name[16];
        snprintf(name, sizeof name, "big.%s", writers[i].ext);
        tmp_path(path, name);
        capture cap;
        r[i] = writers[i].write(fake_context(&cap), path, w, h, pixels);
        left[i] = file_exists(path);
        snprintf(message[i], sizeof message[i], "%s", cap.message);
        unlink(path);
    }
    /* Restore before asserting: a failed assert must not keep the limit. */
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, old_handler);
    free(pixels);
    for (int i = 0; i < NWRITERS; i++) {
        assert_int_equal(r[i], GLINT_ERROR_IO);
        assert_false(left[i]);
        assert_non_null(strstr(message[i], strerror(EFBIG)));
    }
}

static void test_read_exr_errors(void **state)
{
    char path[256];
    uint32_t w, h;
    float *rgb;
    assert_int_equal(glint_exr_read(NULL, NULL, &w, &h, &rgb), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_exr_read(NULL, "x.exr", NULL, &h, &rgb), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_exr_read(NULL, "x.exr", &w, NULL, &rgb), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_exr_read(NULL, "x.exr", &w, &h, NULL), GLINT_ERROR_INVALID_ARGUMENT);

    /* Missing file. */
    capture cap;
    glint_context *ctx = fake_context(&cap);
    tmp_path(path, "missing.exr");
    assert_int_equal(glint_exr_read(ctx, path, &w, &h, &rgb), GLINT_ERROR_IO);
    assert_null(rgb);
    assert_int_equal(cap.errors, 1);
    assert_non_null(strstr(cap.message, path));

    /* A header that declares more pixels than glint reads (46341 x 46341,
     * tests/fuzz/craft_exr.py): refused before anything is allocated. */
    ctx = fake_context(&cap);
    assert_int_equal(glint_exr_read(ctx, "tests/fuzz/exr_corpus/window_wide.exr", &w, &h, &rgb),
                     GLINT_ERROR_TOO_LARGE);
    assert_null(rgb);
    assert_int_equal(cap.errors, 1);
    assert_non_null(strstr(cap.message, "declares 46341 x 46341 pixels"));
    assert_int_equal(cap.alloc.allocs, 0);
    /* the same bytes from memory: the fuzz target's entry */
    size_t nb = 0;
    uint8_t *bytes = test_read_file("tests/fuzz/exr_corpus/window_wide.exr", &nb);
    assert_int_equal(glint__exr_read_memory(ctx, bytes, nb, "mem", &w, &h, &rgb),
                     GLINT_ERROR_TOO_LARGE);
    free(bytes);
    bytes = test_read_file("tests/fuzz/exr_corpus/quad_5x3_float.exr", &nb);
    assert_int_equal(glint__exr_read_memory(ctx, bytes, nb, "mem", &w, &h, &rgb), GLINT_OK);
    assert_int_equal(w, 5);
    assert_int_equal(h, 3);
    glint_free(ctx, rgb);
    free(bytes);
    /* a data window offset in x reads at its size; a tiled image (built by
     * craft_exr.py) is refused by name */
    assert_int_equal(glint_exr_read(ctx, "tests/fuzz/exr_corpus/window_offset_x.exr", &w, &h, &rgb),
                     GLINT_OK);
    assert_int_equal(w, 5);
    assert_int_equal(h, 3);
    glint_free(ctx, rgb);
    ctx = fake_context(&cap);
    assert_int_equal(glint_exr_read(ctx, "tests/fuzz/exr_corpus/tiled_8x8.exr", &w, &h, &rgb),
                     GLINT_ERROR_UNSUPPORTED);
    assert_int_equal(cap.errors, 1);
    assert_non_null(strstr(cap.message, "not tiled"));

    /* Not an EXR: a PPM, then an empty file. */
    uint8_t px[12] = {0};
    assert_int_equal(glint_ppm_write(NULL, tmp_path(path, "not.exr"), 2, 2, px), GLINT_OK);
    ctx = fake_context(&cap);
    assert_int_equal(glint_exr_read(ctx, path, &w, &h, &rgb), GLINT_ERROR_IO);
    assert_null(rgb);
    assert_int_equal(cap.errors, 1);
    assert_int_equal(cap.code, GLINT_ERROR_IO);
    assert_non_null(strstr(cap.message, path));
    assert_int_equal(cap.alloc.allocs, 0);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(glint_exr_read(NULL, path, &w, &h, &rgb), GLINT_ERROR_IO);
    unlink(path);

    /* A truncated EXR: the header survives, the pixel data does not. */
    float *img = exr_test_image(false);
    assert_int_equal(glint_exr_write(NULL, tmp_path(path, "cut.exr"), EW, EH, img, GLINT_EXR_TYPE_FLOAT),
                     GLINT_OK);
    free(img);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(truncate(path, st.st_size / 2), 0);
    ctx = fake_context(&cap);
    assert_int_equal(glint_exr_read(ctx, path, &w, &h, &rgb), GLINT_ERROR_IO);
    assert_null(rgb);
    assert_int_equal(cap.alloc.allocs, cap.alloc.frees);
    unlink(path);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_png_round_trip),
        cmocka_unit_test(test_png_one_pixel),
        cmocka_unit_test(test_png_compression_levels),
        cmocka_unit_test(test_ppm_round_trip),
        cmocka_unit_test(test_half_reference),
        cmocka_unit_test(test_exr_float_round_trip),
        cmocka_unit_test(test_exr_half_round_trip),
        cmocka_unit_test(test_exr_half_stays_finite),
        cmocka_unit_test(test_exr_read_foreign),
        cmocka_unit_test(test_exr_read_unsupported),
        cmocka_unit_test(test_write_invalid_arguments),
        cmocka_unit_test(test_write_unwritable_path),
        cmocka_unit_test(test_write_device_full),
        cmocka_unit_test(test_write_short_removes_file),
        cmocka_unit_test(test_read_exr_errors),
    };
    return test_main(argc, argv, "image", tests, group_setup, group_teardown);
}
