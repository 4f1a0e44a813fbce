/* test_scale.c: the limits of docs/pipeline.md ("Limits") on real renders.
 * Large frames draw what small ones do: a set of triangles drawn into the
 * corners of an 8192 x 8192 frame (and of 16384 x 64, 64 x 16384 and, with
 * GLINT_TEST_LARGE=1, 16384 x 16384) gives, pixel for pixel, bit for bit,
 * the colours and depths of the same triangles drawn into a 64 x 64 frame
 * (the sizes are powers of two, so the orthographic snap is exact, and the
 * corners sit on tile boundaries, so the raster's blocks line up); in the
 * largest frames, 32767 wide or tall, coverage at the far corner is the fill
 * rule's. The device memory a render needs is the documented formula and
 * equals what the render holds; sizes beyond the device are refused before
 * anything is allocated, with the memory message, and leave nothing behind;
 * scene sizes beyond 32-bit indexing are refused. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"
#include "util.h"

#define S 64 /* the small frame, and the corner regions compared with it */
#define NT 48

static test_rng rng;

/* NT triangles inside [0, S]^2 with vertices on the 1/256 pixel grid (the
 * rasterizer's), and colours in [0.2, 1]. */
static double tri_xy[NT * 6];
static float tri_col[NT * 9];
static void make_triangles(void)
{
    rng.state = 4242;
    for (int i = 0; i < NT * 6; ++i)
        tri_xy[i] = (test_rng_u24(&rng) % (S * 256 + 1)) / 256.0;
    for (int i = 0; i < NT * 9; ++i)
        tri_col[i] = 0.2f + (test_rng_u24(&rng) % 205) / 256.0f;
}

/* The triangles at offset (ox, oy) of each corner given, in a w x h scene. */
static glint_scene *corner_scene(test_env *e, uint32_t w, uint32_t h, const uint32_t *offsets,
                                 int ncorners)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, w, h);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    double xy[NT * 6];
    for (int c = 0; c < ncorners; ++c) {
        for (int i = 0; i < NT * 3; ++i) {
            xy[2 * i] = tri_xy[2 * i] + offsets[2 * c];
            xy[2 * i + 1] = tri_xy[2 * i + 1] + offsets[2 * c + 1];
        }
        test_add_screen_tris(s, w, h, xy, NT, 0, mat, tri_col);
    }
    return s;
}

/* n x m floats of plane `plane` of a float image buffer of width w and
 * height h, from pixel (x, y) (a rectangle read: big frames stay on the device). */
/* The S x S frame of the triangles: colour planes, depth and RGB8 (malloc'd). */
typedef struct small_ref {
    float color[3][S * S], depth[S * S];
    uint8_t rgb8[S * S * 3];
    uint32_t covered;
} small_ref;

static small_ref *small_render(test_env *e)
{
    small_ref *r = calloc(1, sizeof *r);
    assert_non_null(r);
    const uint32_t zero[2] = {0, 0};
    glint_scene *s = corner_scene(e, S, S, zero, 1);
    glint_frame *f = test_render(e, s, S, S, NULL);
    for (uint32_t c = 0; c < 3; ++c)
        assert_int_equal(glint__planes_region(e->ctx, &f->planes, c, 0, 0, S, S, r->color[c]), GLINT_OK);
    assert_int_equal(glint__planes_region(e->ctx, &f->planes, 3, 0, 0, S, S, r->depth), GLINT_OK);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
    memcpy(r->rgb8, im.data, sizeof r->rgb8);
    for (int i = 0; i < S * S; ++i)
        r->covered += r->depth[i] > 0;
    assert_true(r->covered > S * S / 4); /* a real picture, not an empty one */
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    /* the small frame's coverage is the fill rule's (coordinates are exact) */
    float *cov = malloc(sizeof(float) * S * S);
    assert_non_null(cov);
    s = corner_scene(e, S, S, zero, 1);
    test_coverage(e, s, S, S, cov);
    for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) {
            int want = 0;
            for (int t = 0; t < NT; ++t) {
                const double X[3] = {tri_xy[6 * t], tri_xy[6 * t + 2], tri_xy[6 * t + 4]};
                const double Y[3] = {tri_xy[6 * t + 1], tri_xy[6 * t + 3], tri_xy[6 * t + 5]};
                want += ref_covers(X, Y, x, y);
            }
            if (cov[y * S + x] != want)
                fail_msg("small frame: pixel (%d,%d) covered %g times, the fill rule says %d", x,
                         y, cov[y * S + x], want);
        }
    free(cov);
    glint_scene_destroy(s);
    return r;
}

/* Renders the triangles into the corners of a w x h frame and compares
 * each corner's S x S region with the small frame bit for bit (colour,
 * depth, RGB8), and counts the covered pixels of the whole RGB8 image
 * (nothing drawn elsewhere: the background is 0). */
static void check_corners(test_env *e, const small_ref *ref, uint32_t w, uint32_t h)
{
    uint32_t offsets[8];
    int n = 0;
    const uint32_t xs[2] = {0, w - S}, ys[2] = {0, h - S};
    for (int j = 0; j < (h > S ? 2 : 1); ++j)
        for (int i = 0; i < (w > S ? 2 : 1); ++i) {
            offsets[2 * n] = xs[i];
            offsets[2 * n + 1] = ys[j];
            assert_true(xs[i] % GLINT_TILE == 0 && ys[j] % GLINT_TILE == 0);
            n++;
        }
    glint_scene *s = corner_scene(e, w, h, offsets, n);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    double t0 = glint__now_ms();
    glint_frame *f = test_render(e, s, w, h, &rd);
    double ms = glint__now_ms() - t0;
    const glint_render_stats st = test_stats(f);
    float *region = malloc(sizeof(float) * S * S);
    assert_non_null(region);
    for (int k = 0; k < n; ++k) {
        const uint32_t ox = offsets[2 * k], oy = offsets[2 * k + 1];
        for (uint32_t c = 0; c < 4; ++c) {
            const float *want = c < 3 ? ref->color[c] : ref->depth;
            assert_int_equal(glint__planes_region(e->ctx, &f->planes, c, ox, oy, S, S, region), GLINT_OK);
            for (int p = 0; p < S * S; ++p)
                if (memcmp(&region[p], &want[p], sizeof(float)))
                    fail_msg("%u x %u, corner (%u,%u): pixel (%d,%d) %s %.9g, the %d x %d frame "
                             "has %.9g",
                             w, h, ox, oy, p % S, p / S, c < 3 ? "colour" : "depth", region[p], S,
                             S, want[p]);
        }
    }
    free(region);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
    assert_int_equal(im.width, w);
    assert_int_equal(im.height, h);
    const uint8_t *rgb = im.data;
    uint64_t covered = 0;
    for (size_t p = 0; p < (size_t)w * h; ++p)
        covered += (rgb[3 * p] | rgb[3 * p + 1] | rgb[3 * p + 2]) != 0;
    assert_int_equal(covered, (uint64_t)n * ref->covered);
    for (int k = 0; k < n; ++k)
        for (int y = 0; y < S; ++y)
            assert_memory_equal(rgb + 3 * ((size_t)(offsets[2 * k + 1] + y) * w + offsets[2 * k]),
                                ref->rgb8 + 3 * y * S, 3 * S);
    printf("  %u x %u: %d corners equal the %d x %d frame; render %.0f ms, device %.1f MiB\n",
           w, h, n, S, S, ms, st.device_bytes / 1048576.0);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

static void test_corners_8192(void **state)
{
    test_env *e = *state;
    make_triangles();
    small_ref *ref = small_render(e);
    check_corners(e, ref, 8192, 8192);
    free(ref);
}

/* The longest sides a cheap frame can have: 16384 x 64 and 64 x 16384 (the
 * coordinate range of a 16384 x 16384 frame, along one axis at a time). */
static void test_corners_long_sides(void **state)
{
    test_env *e = *state;
    make_triangles();
    small_ref *ref = small_render(e);
    check_corners(e, ref, 16384, S);
    check_corners(e, ref, S, 16384);
    free(ref);
}

/* 16384 x 16384: 4.9 GiB of device memory and about 15 s on two CPU cores,
 * so only with GLINT_TEST_LARGE=1 (glint-bench --suite scale times it). */
static void test_corners_16384(void **state)
{
    test_env *e = *state;
    const char *on = getenv("GLINT_TEST_LARGE");
    if (!on || !*on || !strcmp(on, "0")) {
        printf("  skipped: set GLINT_TEST_LARGE=1 to render 16384 x 16384\n");
        skip();
    }
    make_triangles();
    small_ref *ref = small_render(e);
    check_corners(e, ref, 16384, 16384);
    free(ref);
}

/* The largest side, 32767 (not a power of two: the snap rounds, so the
 * geometry keeps pixel centres a quarter pixel from every edge and the fill
 * rule on the exact coordinates is the truth): right triangles with legs
 * along the axes at quarter pixels and a 45-degree hypotenuse, near the far
 * corner, one of them reaching 10^6 pixels past it (guard-band clipped). */
static void check_far_corner_coverage(test_env *e, uint32_t w, uint32_t h)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, w, h);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    enum { R = 32, NR = 4 }; /* the region checked: R x R pixels at the far corner */
    const double x0 = w - R, y0 = h - R;
    /* legs from (ax, ay): along +x and +y by l (or towards -x/-y when l < 0) */
    const double tris[NR][3] = {{2.25, 3.25, 9}, {20.75, 14.75, -6}, {12.25, 24.25, 5},
                                {25.25, 28.25, 1e6}};
    double xy[NR * 6];
    for (int t = 0; t < NR; ++t) {
        const double ax = x0 + tris[t][0], ay = y0 + tris[t][1], l = tris[t][2];
        const double v[6] = {ax, ay, ax + l, ay, ax, ay + l};
        memcpy(&xy[6 * t], v, sizeof v);
    }
    test_add_screen_tris(s, w, h, xy, NR, 0, mat, NULL);
    glint_kernel_features extra = {0};
    extra.coverage = true;
    glint_frame *f = test_render_with(e, s, w, h, NULL, &extra);
    float cov[R * R];
    assert_int_equal(glint__planes_region(e->ctx, &f->planes, 0, w - R, h - R, R, R, cov), GLINT_OK);
    int covered = 0;
    for (int y = 0; y < R; ++y)
        for (int x = 0; x < R; ++x) {
            int want = 0;
            for (int t = 0; t < NR; ++t) {
                const double X[3] = {xy[6 * t] - x0, xy[6 * t + 2] - x0, xy[6 * t + 4] - x0};
                const double Y[3] = {xy[6 * t + 1] - y0, xy[6 * t + 3] - y0, xy[6 * t + 5] - y0};
                want += ref_covers(X, Y, x, y);
            }
            covered += want;
            if (cov[y * R + x] != want)
                fail_msg("%u x %u: pixel (%u,%u) covered %g times, the fill rule says %d", w, h,
                         w - R + x, h - R + y, cov[y * R + x], want);
        }
    assert_true(covered > 60);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

static void test_largest_side(void **state)
{
    test_env *e = *state;
    check_far_corner_coverage(e, GLINT_FRAME_MAX_SIDE, 32);
    check_far_corner_coverage(e, 32, GLINT_FRAME_MAX_SIDE);
    check_far_corner_coverage(e, 8192, 8192); /* the same geometry where the snap is exact */
}

/* ------------------------------------------------------------ device memory */

static glint_scene *grid_scene(test_env *e, uint32_t w, uint32_t h, uint32_t n)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, w, h);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    double *xy = malloc(sizeof(double) * 6 * n);
    assert_non_null(xy);
    for (uint32_t t = 0; t < n; ++t) {
        const double x = t % 61, y = (t / 61) % 41;
        const double v[6] = {x, y, x + 3.5, y, x, y + 2.5};
        memcpy(&xy[6 * t], v, sizeof v);
    }
    test_add_screen_tris(s, w, h, xy, n, 0, mat, NULL);
    free(xy);
    return s;
}

/* docs/pipeline.md's formula, for the default post stage (8-bit sRGB: a
 * packed table of 16,257 32-bit entries: the code table and qtab folded). */
static uint64_t formula(uint64_t w, uint64_t h, uint64_t nv, uint64_t nt, uint64_t nm, uint64_t nl)
{
    const uint64_t vs = nv ? (nv + 15) / 16 * 16 : 16, ts = nt ? (nt + 15) / 16 * 16 : 16;
    const uint64_t nc = (nt + 127) / 128, ng = (nc + 31) / 32;
    const uint64_t per_pixel = 19 * w * h;                       /* colour, depth, RGB8 */
    const uint64_t per_tile = ((w + 31) / 32) * ((h + 31) / 32); /* drawn flags */
    const uint64_t per_vertex = vs * (40 + 36 + 4);              /* output, input, material */
    const uint64_t per_triangle = ts * 96 + (nt ? nt * 12 : 64) + (nc + ng + 1) * 8;
    const uint64_t scene = (nm ? nm : 1) * 48 + (nl ? (nl + 7) / 8 : 1) * 640;
    const uint64_t fixed = 240 + 640 + 96 + 16257 * 4 + 2048 + 256;
    return per_pixel + per_tile + per_vertex + per_triangle + scene + fixed;
}

/* The figure in the stats is the formula, and the buffers a fresh render
 * holds add up to it, in every post stage configuration; it is linear in
 * pixels and triangles. */
static void test_device_bytes(void **state)
{
    test_env *e = *state;
    const uint32_t w = 96, h = 64;
    glint_render_stats st;
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    const uint32_t counts[] = {1, 300, 5000};
    uint64_t prev = 0;
    for (int k = 0; k < 3; ++k) {
        glint_scene *s = grid_scene(e, w, h, counts[k]);
        glint_frame *f = test_render(e, s, w, h, &rd);
        st = test_stats(f);
        assert_int_equal(st.device_bytes, formula(w, h, s->nv, s->nt, s->nm, s->nl));
        assert_int_equal(st.device_bytes, glint__held_bytes(f, s));
        assert_true(st.device_bytes > prev);
        prev = st.device_bytes;
        glint_frame_destroy(f);
        /* pixels: 19 bytes each, tiles 1 (96 x 64: 6 tiles), nothing else changes */
        f = test_render(e, s, 2 * w, h, &rd);
        st = test_stats(f);
        assert_int_equal(st.device_bytes, formula(2 * w, h, s->nv, s->nt, s->nm, s->nl));
        assert_int_equal(st.device_bytes - prev, 19ull * w * h + 6);
        glint_frame_destroy(f);
        glint_scene_destroy(s);
    }
    /* transparency: the glass per triangle and the second set of chunk bounds,
     * as docs/pipeline.md's formula has them, and the layer planes where the
     * composite is deferred (frost here; a plain Gouraud frame's on a CPU
     * stay in each tile's own array) */
    {
        glint_scene *g = grid_scene(e, w, h, 300);
        glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
        md.kd[0] = md.kd[1] = md.kd[2] = 1;
        md.kt = 0.5f;
        uint32_t m;
        assert_int_equal(glint_scene_add_material(g, &md, &m), GLINT_OK);
        const double glass[6] = {4, 4, 60, 8, 10, 50};
        test_add_screen_tris(g, w, h, glass, 1, 1, m, NULL);
        glint_frame *f = test_render(e, g, w, h, &rd);
        st = test_stats(f);
        const uint64_t nt = g->nt, ts = (nt + 15) / 16 * 16, nc = (nt + 127) / 128;
        const uint64_t extra = (e->ctx->is_gpu ? 84ull * w * h : 0) + 16 * ts +
                               (nc + (nc + 31) / 32 + 1) * 8;
        assert_int_equal(st.device_bytes,
                         formula(w, h, g->nv, g->nt, g->nm, g->nl) + extra);
        assert_int_equal(st.device_bytes, glint__held_bytes(f, g));
        glint_frame_destroy(f);
        /* frosted glass: the pyramid too, 12 bytes a texel of every level
         * above the image, each half the one below (rounded up) */
        md.frost = 0.5f;
        assert_int_equal(glint_scene_add_material(g, &md, &m), GLINT_OK);
        const double frosted[6] = {40, 40, 90, 44, 60, 60};
        test_add_screen_tris(g, w, h, frosted, 1, 2, m, NULL);
        f = test_render(e, g, w, h, &rd);
        st = test_stats(f);
        uint64_t pyramid = 0;
        for (uint64_t lw = w, lh = h; lw > 1 || lh > 1;)
            lw = (lw + 1) / 2, lh = (lh + 1) / 2, pyramid += 12 * lw * lh;
        assert_int_equal(pyramid, 12 * (48 * 32 + 24 * 16 + 12 * 8 + 6 * 4 + 3 * 2 + 2 + 1));
        const uint64_t nt2 = g->nt, ts2 = (nt2 + 15) / 16 * 16, nc2 = (nt2 + 127) / 128;
        assert_int_equal(st.device_bytes, formula(w, h, g->nv, g->nt, g->nm, g->nl) +
                                              84ull * w * h + 16 * ts2 +
                                              (nc2 + (nc2 + 31) / 32 + 1) * 8 + pyramid);
        assert_int_equal(st.device_bytes, glint__held_bytes(f, g));
        glint_frame_destroy(f);
        glint_scene_destroy(g);
    }
    /* every post stage and shading configuration: what the render holds */
    glint_scene *s = grid_scene(e, w, h, 300);
    const glint_dither dithers[] = {GLINT_DITHER_NONE, GLINT_DITHER_FS,      GLINT_DITHER_FS,
                                    GLINT_DITHER_BAYER, GLINT_DITHER_RANDOM, GLINT_DITHER_HALFTONE3};
    for (size_t k = 0; k < sizeof dithers / sizeof dithers[0]; ++k) {
        glint_encode_desc ed = GLINT_ENCODE_DESC_INIT;
        ed.dither = dithers[k];
        ed.scan = k == 2 ? GLINT_SCAN_SERPENTINE : GLINT_SCAN_RASTER;
        ed.bits = k == 3 ? 3 : 0;
        ed.saturate = k == 4 ? GLINT_SATURATE_MAX : GLINT_SATURATE_CLAMP;
        glint_render_desc d = GLINT_RENDER_DESC_INIT;
        d.encode = &ed;
        d.shading = k == 5 ? GLINT_SHADING_PHONG : GLINT_SHADING_GOURAUD;
        glint_frame *f = test_render(e, s, w, h, &d);
        st = test_stats(f);
        assert_int_equal(st.device_bytes, glint__held_bytes(f, s));
        glint_frame_destroy(f);
    }
    glint_scene_destroy(s);
}

/* The test context's device limits, lowered for a test and restored. */
typedef struct saved_limits {
    cl_ulong global_mem, max_alloc;
} saved_limits;

static saved_limits limit(test_env *e, cl_ulong global_mem, cl_ulong max_alloc)
{
    saved_limits old = {e->ctx->global_mem, e->ctx->max_alloc};
    e->ctx->global_mem = global_mem;
    e->ctx->max_alloc = max_alloc;
    return old;
}

static void unlimit(test_env *e, saved_limits old)
{
    e->ctx->global_mem = old.global_mem;
    e->ctx->max_alloc = old.max_alloc;
}

static void expect_memory_message(test_env *e, const char *subject, uint64_t need)
{
    char want[512];
    snprintf(want, sizeof want,
             "%s needs %" PRIu64 " MiB of device memory, device has %llu MiB (max single "
             "allocation %llu MiB)",
             subject, (need + (1u << 20) - 1) >> 20,
             (unsigned long long)(e->ctx->global_mem >> 20),
             (unsigned long long)(e->ctx->max_alloc >> 20));
    assert_contains(e->last_error, want);
}

/* A frame of 10^6 x 10^6 is refused with what it would need (19 bytes a
 * pixel), before any allocation: nothing allocated through the context's
 * allocator is left behind, and no device buffer exists to leak. */
static void test_absurd_frame_refused(void **state)
{
    test_env *e = *state, *env = e; /* assert_error's name */
    glint_frame *f = (glint_frame *)&f; /* overwritten with NULL */
    glint_frame_desc fd = {sizeof(glint_frame_desc), 1000000, 1000000};
    test_env_clear(e);
    assert_error(glint_frame_create(e->ctx, &fd, &f), GLINT_ERROR_TOO_LARGE,
                 "of device memory, device has");
    assert_null(f);
    expect_memory_message(e, "a 1000000 x 1000000 frame",
                          19000000000000ull + 31250ull * 31250 + 240 + 80); /* tiles */
    assert_contains(e->last_error, "its largest buffer, the colour image, needs 11444092 MiB");
    /* the same sizes that overflow 64 bits: still a clean refusal */
    glint_frame_desc huge = {sizeof(glint_frame_desc), UINT32_MAX, UINT32_MAX};
    assert_error(glint_frame_create(e->ctx, &huge, &f), GLINT_ERROR_TOO_LARGE,
                 "needs more than");
    assert_null(f);
    /* a context with a counting allocator: a refusal allocates nothing */
    test_alloc a = {0};
    glint_context_desc d = GLINT_CONTEXT_DESC_INIT;
    d.log = e->ctx->host.log;
    d.log_user = e;
    d.allocator = test_alloc_hooks(&a);
    glint_context *ctx;
    assert_int_equal(glint_context_create(&d, &ctx), GLINT_OK);
    const long after_create = a.live;
    for (int k = 0; k < 3; ++k) {
        assert_int_equal(glint_frame_create(ctx, &fd, &f), GLINT_ERROR_TOO_LARGE);
        assert_null(f);
        assert_int_equal(a.live, after_create);
    }
    glint_context_destroy(ctx);
    assert_int_equal(a.live, 0);
}

/* Renders and images too large for the device (its limits lowered here)
 * are refused before the scene is uploaded, with the message; frame and
 * scene stay usable. */
static void test_render_refused(void **state)
{
    test_env *e = *state, *env = e; /* assert_error's name */
    glint_scene *s = grid_scene(e, 256, 256, 20000);
    glint_frame *f;
    /* one buffer too large for the single allocation limit */
    saved_limits old = limit(e, e->ctx->global_mem, 1u << 20);
    glint_frame_desc fd = {sizeof(glint_frame_desc), 512, 512};
    test_env_clear(e);
    assert_error(glint_frame_create(e->ctx, &fd, &f), GLINT_ERROR_TOO_LARGE,
                 "max single allocation 1 MiB");
    assert_contains(e->last_error, "its largest buffer, the colour image, needs 3 MiB alone");
    unlimit(e, old);
    /* the frame fits, the render does not (the setup records: 96 bytes a triangle) */
    fd.width = fd.height = 256;
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    old = limit(e, 2u << 20, e->ctx->max_alloc);
    glint_encode_desc red = GLINT_ENCODE_DESC_INIT;
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.encode = &red;
    test_env_clear(e);
    assert_error(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_TOO_LARGE,
                 "rendering 20000 triangles (60000 vertices) into a 256 x 256 frame needs");
    glint_device_need need = {0};
    glint_post_params pp;
    glint_encode_desc ed = GLINT_ENCODE_DESC_INIT;
    assert_int_equal(glint__post_params(e->ctx, &ed, &pp), GLINT_OK);
    const glint_kernel_features opaque = {0};
    glint__render_need(&need, s, f, &pp, &opaque, NULL);
    expect_memory_message(e, "rendering 20000 triangles (60000 vertices) into a 256 x 256 frame",
                          need.total);
    assert_null(s->d_vin); /* refused before the upload */
    assert_null(f->bins.d_tri);
    glint_render_stats st = GLINT_RENDER_STATS_INIT;
    assert_int_equal(glint_frame_get_stats(f, &st), GLINT_ERROR_NOT_READY); /* none rendered */
    /* halftone output counts: 9 times the RGB8 image */
    glint_scene *small = grid_scene(e, 256, 256, 1);
    red.dither = GLINT_DITHER_HALFTONE3;
    unlimit(e, old);
    assert_int_equal(glint_render(e->ctx, small, &rd, f), GLINT_OK);
    const uint64_t with_halftone = test_stats(f).device_bytes;
    red.dither = GLINT_DITHER_NONE;
    assert_int_equal(glint_render(e->ctx, small, &rd, f), GLINT_OK);
    assert_true(with_halftone - test_stats(f).device_bytes >= 8ull * 3 * 256 * 256);
    old = limit(e, with_halftone - 1, e->ctx->max_alloc);
    red.dither = GLINT_DITHER_HALFTONE3;
    test_env_clear(e);
    assert_error(glint_render(e->ctx, small, &rd, f), GLINT_ERROR_TOO_LARGE,
                 "rendering 1 triangles (3 vertices) into a 256 x 256 frame needs");
    /* glint_image_encode checks its output too */
    float *img = calloc(256 * 256 * 3, sizeof(float));
    assert_non_null(img);
    uint8_t *out = NULL;
    uint32_t ow, oh;
    glint_encode_desc hd = GLINT_ENCODE_DESC_INIT;
    hd.dither = GLINT_DITHER_HALFTONE4;
    assert_error(glint_image_encode(e->ctx, &hd, 256, 256, img, &out, &ow, &oh),
                 GLINT_ERROR_TOO_LARGE, "the post stage of a 256 x 256 image needs");
    assert_null(out);
    unlimit(e, old);
    /* recovers: the same frame and scene render once the device allows it */
    red.dither = GLINT_DITHER_NONE;
    assert_int_equal(glint_render(e->ctx, s, &rd, f), GLINT_OK);
    assert_int_equal(test_stats(f).device_bytes, need.total);
    free(img);
    glint_frame_destroy(f);
    glint_scene_destroy(small);
    glint_scene_destroy(s);
}

/* Scene sizes beyond the kernels' 32-bit indexing are refused when the mesh
 * is added, before its data is read or copied. */
static void test_scene_limits(void **state)
{
    test_env *e = *state, *env = e; /* assert_error's name */
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    uint32_t mat = test_flat_material(s);
    float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.positions = p; /* refused on the count: never read past the 3 vertices */
    m.material = mat;
    m.vertex_count = GLINT_MAX_VERTICES + 3;
    m.vertex_count -= m.vertex_count % 3;
    test_env_clear(e);
    assert_error(glint_scene_add_mesh(s, &m), GLINT_ERROR_TOO_LARGE, "at most 429496720");
    /* triangles: the scene's count set just below the limit */
    m.vertex_count = 3;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    const uint32_t nt = s->nt;
    s->nt = GLINT_MAX_TRIANGLES;
    assert_error(glint_scene_add_mesh(s, &m), GLINT_ERROR_TOO_LARGE, "at most 178956960");
    s->nt = nt;
    glint_scene_destroy(s);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_device_bytes),
        cmocka_unit_test(test_absurd_frame_refused),
        cmocka_unit_test(test_render_refused),
        cmocka_unit_test(test_scene_limits),
        cmocka_unit_test(test_largest_side),
        cmocka_unit_test(test_corners_long_sides),
        cmocka_unit_test(test_corners_8192),
        cmocka_unit_test(test_corners_16384),
    };
    return test_main(argc, argv, "scale", tests, test_env_setup, test_env_teardown);
}
