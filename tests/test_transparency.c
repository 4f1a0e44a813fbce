/* test_transparency.c: transmissive surfaces (scene conventions,
 * "Transparency"; docs/pipeline.md): every pixel is the conventions'
 * composite I = sum_j (prod_{i<j} kt_i) (1 - kt_j) I_j + (prod kt_i) I_0
 * over all its transmissive fragments in front of the opaque surface,
 * nearest first, computed here in float64 from the scene; any number of
 * layers (64 stacked quads); the same bytes whatever the order of the
 * triangles in the file; equal depths ordered by the scene's order; glass
 * over the background; the same composite through the separate post stage
 * (dithering) as through the raster's own encode. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"
#include "util.h"

enum { W = 64, H = 48 };

/* An axis-aligned quad of pixels [x0, x1) x [y0, y1) at world depth z (the
 * ortho pixel camera: larger z is nearer), of constant intensity rgb and
 * transmission kt (0: opaque). Integer edges: pixel centres are never on
 * them, so coverage is the rectangle's. */
typedef struct quad {
    double x0, y0, x1, y1;
    float z, rgb[3], kt;
} quad;

static void add_quads(glint_scene *s, const quad *q, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
        md.kd[0] = md.kd[1] = md.kd[2] = 1; /* the intensity is COLOR_0 (test_flat_material) */
        md.kt = q[i].kt;
        uint32_t m;
        assert_int_equal(glint_scene_add_material(s, &md, &m), GLINT_OK);
        const double xy[12] = {q[i].x0, q[i].y0, q[i].x1, q[i].y0, q[i].x1, q[i].y1,
                               q[i].x0, q[i].y0, q[i].x1, q[i].y1, q[i].x0, q[i].y1};
        float col[18];
        for (int k = 0; k < 18; ++k)
            col[k] = q[i].rgb[k % 3];
        test_add_screen_tris(s, W, H, xy, 2, q[i].z, m, col);
    }
}

static glint_scene *quad_scene(test_env *e, const quad *q, size_t n)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, W, H);
    test_add_front_light(s);
    add_quads(s, q, n);
    return s;
}

/* The conventions' composite at pixel (x, y) in float64: the nearest opaque
 * quad (or black), the transmissive ones in front of it nearest first,
 * equal depths by their order in q. */
static void composite(const quad *q, size_t n, int x, int y, double out[3])
{
    const double cx = x + 0.5, cy = y + 0.5;
    int opaque = -1;
    for (size_t i = 0; i < n; ++i)
        if (q[i].kt == 0 && cx > q[i].x0 && cx < q[i].x1 && cy > q[i].y0 && cy < q[i].y1 &&
            (opaque < 0 || q[i].z > q[opaque].z))
            opaque = (int)i;
    int order[256], m = 0;
    for (size_t i = 0; i < n; ++i)
        if (q[i].kt > 0 && cx > q[i].x0 && cx < q[i].x1 && cy > q[i].y0 && cy < q[i].y1 &&
            (opaque < 0 || q[i].z > q[opaque].z))
            order[m++] = (int)i;
    for (int a = 1; a < m; ++a) /* stable: nearest first, ties in scene order */
        for (int b = a; b > 0 && q[order[b]].z > q[order[b - 1]].z; --b) {
            int t = order[b];
            order[b] = order[b - 1];
            order[b - 1] = t;
        }
    double T = 1;
    for (int c = 0; c < 3; ++c)
        out[c] = 0;
    for (int j = 0; j < m; ++j) {
        const quad *l = &q[order[j]];
        for (int c = 0; c < 3; ++c)
            out[c] += T * (1 - l->kt) * l->rgb[c];
        T *= l->kt;
    }
    for (int c = 0; c < 3; ++c)
        out[c] += T * (opaque >= 0 ? q[opaque].rgb[c] : 0);
}

/* glint's linear image against the composite: within float32 rounding
 * (a few ulps per layer), every pixel. */
static void expect_composite(glint_frame *f, const quad *q, size_t n, const char *what)
{
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    const float *lin = im.data;
    double worst = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double want[3];
            composite(q, n, x, y, want);
            for (int c = 0; c < 3; ++c) {
                const double got = lin[3 * (y * W + x) + c];
                const double err = fabs(got - want[c]) / fmax(fabs(want[c]), 1e-3);
                worst = fmax(worst, err);
                if (err > 2e-5 * (double)(n + 1))
                    fail_msg("%s: pixel (%d,%d) channel %d: glint %.9g, the composite %.9g", what,
                             x, y, c, got, want[c]);
            }
        }
    printf("  %s: largest relative error %.3g\n", what, worst);
}

static const quad layered[] = {
    {0, 0, 40, 48, -8, {0.8f, 0.2f, 0.1f}, 0},      /* opaque, left part */
    {30, 0, 64, 30, -9, {0.1f, 0.7f, 0.3f}, 0},     /* opaque, behind, upper right */
    {4, 4, 50, 20, -2, {0.2f, 0.4f, 0.9f}, 0.6f},   /* glass */
    {10, 10, 60, 40, -4, {0.9f, 0.9f, 0.1f}, 0.3f}, /* glass, behind the first */
    {20, 2, 36, 46, -1, {0.5f, 0.1f, 0.6f}, 0.8f},  /* glass, nearest */
    {44, 24, 60, 44, -12, {1.0f, 1.0f, 1.0f}, 0.5f}, /* glass behind the opaque: hidden where it is */
};

static void test_composite_formula(void **state)
{
    test_env *e = *state;
    const size_t n = sizeof layered / sizeof layered[0];
    glint_scene *s = quad_scene(e, layered, n);
    glint_frame *f = test_render(e, s, W, H, NULL);
    expect_composite(f, layered, n, "layers over opaque and over the background");
    /* glass over the black background is glass, not background: its 8-bit
     * code is the encode of its composite */
    uint8_t *rgb = test_rgb8_copy(f);
    double want[3];
    const int y = 42, x = 50; /* the white glass alone, over the background */
    composite(layered, n, x, y, want);
    assert_true(want[0] > 0.4);
    assert_int_equal(rgb[3 * (y * W + x)], glint__encode_reference(0, want[0]));
    free(rgb);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* a and b hold the same 8-bit image and the same linear floats */
static void expect_same_frames(glint_frame *a, glint_frame *b)
{
    assert_true(a->width == b->width && a->height == b->height);
    const size_t px = (size_t)a->width * a->height;
    uint8_t *ra = test_rgb8_copy(a), *rb = test_rgb8_copy(b);
    assert_memory_equal(ra, rb, px * 3);
    glint_image la = GLINT_IMAGE_INIT, lb = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(a, GLINT_IMAGE_KIND_RGB_LINEAR, &la), GLINT_OK);
    assert_int_equal(glint_frame_get_image(b, GLINT_IMAGE_KIND_RGB_LINEAR, &lb), GLINT_OK);
    assert_memory_equal(la.data, lb.data, px * 3 * sizeof(float));
    free(ra);
    free(rb);
}

/* The same bytes whatever the order of the quads (and their triangles) in
 * the scene: the composite orders by depth (Gouraud and per pixel). */
static void test_order_independent(void **state)
{
    test_env *e = *state;
    const size_t n = sizeof layered / sizeof layered[0];
    quad shuffled[sizeof layered / sizeof layered[0]];
    const int perm[] = {4, 2, 5, 0, 3, 1};
    for (size_t i = 0; i < n; ++i)
        shuffled[i] = layered[perm[i]];
    glint_scene *a = quad_scene(e, layered, n), *b = quad_scene(e, shuffled, n);
    for (int per_pixel = 0; per_pixel < 2; ++per_pixel) { /* Gouraud, then per pixel */
        glint_render_desc rd = GLINT_RENDER_DESC_INIT;
        rd.shading = per_pixel ? GLINT_SHADING_PHONG : GLINT_SHADING_GOURAUD;
        glint_frame *fa = test_render(e, a, W, H, &rd), *fb = test_render(e, b, W, H, &rd);
        expect_same_frames(fa, fb);
        if (per_pixel) /* flat quads lit per pixel: the same composite */
            expect_composite(fa, layered, n, "per pixel");
        glint_frame_destroy(fa);
        glint_frame_destroy(fb);
    }
    glint_scene_destroy(a);
    glint_scene_destroy(b);
}

/* 64 stacked glass quads over an opaque one: every layer counts (no cap),
 * in a tile and across tile edges, Gouraud and per pixel. */
static void test_64_layers(void **state)
{
    test_env *e = *state;
    enum { N = 64 };
    quad q[N + 1];
    q[0] = (quad){0, 0, W, H, -90, {0.9f, 0.8f, 0.7f}, 0}; /* the far plane is at -100 */
    for (int i = 1; i <= N; ++i) {
        const double m = i % 7;
        q[i] = (quad){m, m, W - m, H - m, -(float)(i * 1.25), {0, 0, 0}, 0.9f};
        q[i].rgb[0] = (float)(i % 5) / 4, q[i].rgb[1] = (float)(i % 3) / 2;
        q[i].rgb[2] = (float)(i % 8) / 7;
    }
    glint_scene *s = quad_scene(e, q, N + 1);
    glint_frame *f = test_render(e, s, W, H, NULL);
    expect_composite(f, q, N + 1, "64 layers");
    /* the layers in each tile's own array (a CPU's default) and in the
     * frame's buffer (a GPU's): the same bytes and floats, and the buffer's
     * bytes counted only where it is made */
    const glint_kernel_features global = {.global_layers = true};
    glint_frame *g = test_render_with(e, s, W, H, NULL, &global);
    expect_same_frames(f, g);
    const glint_render_stats sf = test_stats(f), sg = test_stats(g);
    assert_int_equal(sg.device_bytes - sf.device_bytes,
                     (uint64_t)W * H * GLINT_LAYER_PLANES * sizeof(float));
    glint_frame_destroy(g);
    glint_frame_destroy(f);
    /* a width that is no multiple of 8: the buffer's rows are padded to one
     * (61 -> 64 floats), and the blocks at the right edge use the padding */
    f = test_render(e, s, W - 3, H - 1, NULL);
    g = test_render_with(e, s, W - 3, H - 1, NULL, &global);
    expect_same_frames(f, g);
    assert_int_equal(test_stats(g).device_bytes - test_stats(f).device_bytes,
                     (uint64_t)W * (H - 1) * GLINT_LAYER_PLANES * sizeof(float));
    glint_frame_destroy(g);
    glint_frame_destroy(f);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shading = GLINT_SHADING_PHONG; /* each layer lit per pixel as it is composited */
    f = test_render(e, s, W, H, &rd);
    expect_composite(f, q, N + 1, "64 layers, per pixel");
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* Equal depths: the earlier primitive in scene order counts as nearer. */
static void test_equal_depths(void **state)
{
    test_env *e = *state;
    const quad q[] = {{0, 0, W, H, -5, {0.2f, 0.2f, 0.2f}, 0},
                      {8, 8, 40, 40, -1, {1, 0, 0}, 0.25f},
                      {20, 20, 56, 44, -1, {0, 0, 1}, 0.75f}};
    glint_scene *s = quad_scene(e, q, 3);
    glint_frame *f = test_render(e, s, W, H, NULL);
    expect_composite(f, q, 3, "equal depths, red first");
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    const float red_first = ((const float *)im.data)[3 * (30 * W + 30)];
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    const quad r[] = {q[0], q[2], q[1]}; /* now blue is earlier, so nearer */
    s = quad_scene(e, r, 3);
    f = test_render(e, s, W, H, NULL);
    expect_composite(f, r, 3, "equal depths, blue first");
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    assert_true(((const float *)im.data)[3 * (30 * W + 30)] != red_first);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* The separate post stage (dithering: the raster keeps the colour image)
 * sees the same composite as the raster's own encode. */
static void test_composite_through_post_stage(void **state)
{
    test_env *e = *state;
    const size_t n = sizeof layered / sizeof layered[0];
    glint_scene *s = quad_scene(e, layered, n);
    glint_encode_desc ed = GLINT_ENCODE_DESC_INIT;
    ed.dither = GLINT_DITHER_BAYER;
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.encode = &ed;
    glint_frame *f = test_render(e, s, W, H, &rd);
    assert_false(f->planes.fused);
    expect_composite(f, layered, n, "through the dithering post stage");
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* Bad glass parameters: a clear error naming the field and the material. */
static void test_glass_parameters(void **state)
{
    test_env *e = *state, *env = e; /* assert_error's name */
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    const struct {
        float kt, ior, thickness, frost;
        const char *msg;
    } bad[] = {{1.5f, 0, 0, 0, "material kt = 1.5: must be in [0, 1]"},
               {-0.1f, 0, 0, 0, "material kt = -0.1"},
               {0.5f, -1, 0, 0, "material ior = -1: must be finite and > 0"},
               {0.5f, NAN, 0, 0, "material ior = nan"},
               {0.5f, INFINITY, 0, 0, "material ior = inf"},
               {0.5f, 0, -2, 0, "material thickness = -2: must be finite and >= 0"},
               {0.5f, 0, 0, 1.5f, "material frost = 1.5: must be in [0, 1]"},
               {0.5f, 0, 0, -0.5f, "material frost = -0.5"}};
    uint32_t m;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
        md.kt = bad[i].kt, md.ior = bad[i].ior, md.thickness = bad[i].thickness;
        md.frost = bad[i].frost;
        test_env_clear(e);
        assert_error(glint_scene_add_material(s, &md, &m), GLINT_ERROR_INVALID_SCENE, bad[i].msg);
    }
    glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
    md.kt = 0.5f;
    md.frost = 0.3f;
    test_env_clear(e);
    assert_int_equal(glint_scene_add_material(s, &md, &m), GLINT_OK);
    assert_int_equal(e->warnings, 0);
    assert_float_equal(s->materials[m].ior, 1.5f, 0); /* 0 = the default */
    glint_scene_destroy(s);
}

/* A scene of the pixel camera with the infinite viewer: a colour ramp
 * (opaque, z = -50) and, with glass, a transmissive quad over pixels
 * [2, 56) x [8, 40) at z = 0 whose vertex normals lean to +x. */
static glint_scene *ramp_scene(test_env *e, bool glass, float kt, float ior, float thickness,
                               float frost, double sx)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, W, H);
    test_add_front_light(s);
    glint_scene_settings st = GLINT_SCENE_SETTINGS_INIT;
    st.infinite_viewer = 1;
    assert_int_equal(glint_scene_set_settings(s, &st), GLINT_OK);
    const quad ramp = {0, 0, W, H, -50, {0, 0, 0}, 0};
    uint32_t m = test_flat_material(s);
    const double xy[12] = {ramp.x0, ramp.y0, ramp.x1, ramp.y0, ramp.x1, ramp.y1,
                           ramp.x0, ramp.y0, ramp.x1, ramp.y1, ramp.x0, ramp.y1};
    float col[18];
    for (int v = 0; v < 6; ++v) { /* colour along x: every pixel its own value */
        const double u = xy[2 * v] / W;
        col[3 * v] = (float)u, col[3 * v + 1] = (float)(0.5 * u + 0.2), col[3 * v + 2] = 0.3f;
    }
    test_add_screen_tris(s, W, H, xy, 2, ramp.z, m, col);
    if (glass) {
        glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
        md.kd[0] = 0.2f, md.kd[1] = 0.6f, md.kd[2] = 0.9f;
        md.kt = kt, md.ior = ior, md.thickness = thickness, md.frost = frost;
        assert_int_equal(glint_scene_add_material(s, &md, &m), GLINT_OK);
        const double gx0 = 2, gx1 = 56, gy0 = 8, gy1 = 40;
        const float p[12] = {(float)(gx0 - W / 2.0), (float)(H / 2.0 - gy0), 0,
                             (float)(gx1 - W / 2.0), (float)(H / 2.0 - gy0), 0,
                             (float)(gx1 - W / 2.0), (float)(H / 2.0 - gy1), 0,
                             (float)(gx0 - W / 2.0), (float)(H / 2.0 - gy1), 0};
        const double l = sqrt(sx * sx + 1);
        float n[12];
        for (int v = 0; v < 4; ++v)
            n[3 * v] = (float)(sx / l), n[3 * v + 1] = 0, n[3 * v + 2] = (float)(1 / l);
        const uint32_t idx[6] = {0, 2, 1, 0, 3, 2};
        glint_mesh_desc mesh = GLINT_MESH_DESC_INIT;
        mesh.vertex_count = 4, mesh.positions = p, mesh.normals = n;
        mesh.index_count = 6, mesh.indices = idx, mesh.material = m;
        assert_int_equal(glint_scene_add_mesh(s, &mesh), GLINT_OK);
    }
    return s;
}

static const float *linear_of(glint_frame *f)
{
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    return im.data;
}

/* The refraction shift against float64: behind the glass, I_0 comes from
 * the pixel where P + thickness T projects, T = refract(-V, N, 1 / ior)
 * computed here in float64 (5 pixels to the left here, clamped at the
 * image's edge); the glass's own term is the unshifted render's; where the
 * thickness is 0 nothing moves. */
static void test_refraction_shift(void **state)
{
    test_env *e = *state;
    const float kt = 0.5f, ior = 1.5f, th = 31.2f;
    const double sx = 0.5;
    /* float64: T for N = (sx, 0, 1) / l, I = -V = (0, 0, -1), eta = 1 / ior */
    const double l = sqrt(sx * sx + 1), N[3] = {sx / l, 0, 1 / l}, eta = 1.0 / ior;
    const double c = -N[2], k = 1 - eta * eta * (1 - c * c), b = eta * c + sqrt(k);
    const double T[3] = {-b * N[0], 0, -eta - b * N[2]};
    glint_scene *ramp = ramp_scene(e, false, 0, 0, 0, 0, sx);
    glint_scene *flat = ramp_scene(e, true, kt, ior, th, 0, sx);
    glint_frame *f0 = test_render(e, ramp, W, H, NULL), *fn = test_render(e, flat, W, H, NULL);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.refraction = GLINT_REFRACTION_SHIFT;
    glint_frame *fs = test_render(e, flat, W, H, &rd);
    const float *i0 = linear_of(f0), *none = linear_of(fn), *shift = linear_of(fs);
    int shifted = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const bool in_glass = x >= 2 && x < 56 && y >= 8 && y < 40;
            int xs = x;
            if (in_glass) {
                const double px = x + 0.5 + th * T[0]; /* screen x of P + th T */
                xs = (int)floor(px);
                xs = xs < 0 ? 0 : xs > W - 1 ? W - 1 : xs;
                shifted += xs != x;
            }
            for (int ch = 0; ch < 3; ++ch) {
                const size_t p = 3 * ((size_t)y * W + x), q = 3 * ((size_t)y * W + xs);
                const double want = in_glass ? none[p] - kt * (double)i0[p] + kt * (double)i0[q]
                                             : none[p];
                if (fabs(shift[p] - want) > 1e-5)
                    fail_msg("pixel (%d,%d) channel %d: glint %.7g, want %.7g (from x = %d)", x,
                             y, ch, shift[p], want, xs);
            }
        }
    assert_true(shifted > 40 * 20); /* the shift moved what is seen behind the glass */
    printf("  %d pixels see I_0 from %.3f pixels away (float64)\n", shifted, th * T[0]);
    glint_frame_destroy(f0);
    glint_frame_destroy(fn);
    glint_frame_destroy(fs);
    glint_scene_destroy(flat);
    /* thickness 0: a thin wall, no shift: the same bytes as refraction none */
    glint_scene *thin = ramp_scene(e, true, kt, ior, 0, 0, sx);
    glint_frame *a = test_render(e, thin, W, H, NULL), *bsh = test_render(e, thin, W, H, &rd);
    assert_memory_equal(linear_of(a), linear_of(bsh), (size_t)W * H * 3 * sizeof(float));
    glint_frame_destroy(a);
    glint_frame_destroy(bsh);
    glint_scene_destroy(thin);
    glint_scene_destroy(ramp);
}

/* Frosted glass against float64: behind a frosted quad, I_0 is the
 * pyramid of the opaque image (here glint's own, stripes over a ramp, read
 * back) at lod = log2(max(W, H)) frost clamp(2 ior - 2, 0, 1), linearly
 * between levels, bilinearly within one (tests/reference.c, written from
 * the conventions); the glass's own term is the clear render's. Frost 0,
 * or an ior of 1, blurs nothing: the same bytes as clear glass. */
/* The tile of world point p in view vs (double precision), as the raster
 * maps clip space to pixels; false behind the eye. */
static bool tile_of(const glint_view_setup *vs, const double p[3], int *tx, int *ty)
{
    double c[4] = {0, 0, 0, 0};
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k)
            c[r] += (double)vs->view.view_proj[4 * k + r] * (k < 3 ? p[k] : 1.0);
    if (!(c[3] > 0))
        return false;
    *tx = (int)floor((c[0] / c[3] * 0.5 + 0.5) * vs->view.width / GLINT_TILE);
    *ty = (int)floor((0.5 - c[1] / c[3] * 0.5) * vs->view.height / GLINT_TILE);
    return true;
}

/* glint__view_box_tiles, the composite's launch over the glass: the tiles
 * of every point of a box in front of the eye (sampled) lie in its
 * rectangle; a box off the image gives none; a box around the eye, or an
 * empty one, every tile. */
static void test_glass_box_tiles(void **state)
{
    test_env *e = *state;
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    const float p[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const float n[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    glint_mesh_desc mesh = GLINT_MESH_DESC_INIT;
    mesh.vertex_count = 4, mesh.positions = p, mesh.normals = n;
    mesh.index_count = 6, mesh.indices = idx, mesh.material = test_flat_material(s);
    assert_int_equal(glint_scene_add_mesh(s, &mesh), GLINT_OK);
    glint_view_setup vs; /* the default camera, in perspective */
    assert_int_equal(glint__view_setup(s, 320, 200, &vs), GLINT_OK);
    const uint32_t nx = vs.view.tiles_x, ny = vs.view.tiles_y;
    uint32_t t[4];
    /* a small box off the quad's centre, and one the size of the quad */
    const float boxes[2][2][3] = {{{0.2f, -0.5f, -0.3f}, {0.6f, -0.1f, 0.2f}},
                                  {{-1, -1, -0.1f}, {1, 1, 0.1f}}};
    for (int b = 0; b < 2; ++b) {
        assert_true(glint__view_box_tiles(&vs.view, boxes[b][0], boxes[b][1], t));
        assert_true(t[0] <= t[2] && t[1] <= t[3] && t[2] < nx && t[3] < ny);
        if (b == 0)
            assert_true((t[2] - t[0] + 1) * (t[3] - t[1] + 1) < nx * ny); /* a part */
        uint32_t seed = 7;
        for (int k = 0; k < 2000; ++k) {
            double q[3];
            for (int c = 0; c < 3; ++c) {
                seed = seed * 1664525u + 1013904223u;
                const double u = (seed >> 8) / 16777216.0;
                q[c] = boxes[b][0][c] + u * (boxes[b][1][c] - boxes[b][0][c]);
            }
            int tx = -1, ty = -1;
            assert_true(tile_of(&vs, q, &tx, &ty));
            if (tx >= 0 && ty >= 0 && tx < (int)nx && ty < (int)ny)
                assert_true((uint32_t)tx >= t[0] && (uint32_t)tx <= t[2] &&
                            (uint32_t)ty >= t[1] && (uint32_t)ty <= t[3]);
        }
    }
    /* far to the side (along the image's x axis, as the view matrix has it) */
    double right[3] = {vs.view.view_proj[0], vs.view.view_proj[4], vs.view.view_proj[8]};
    const double rl = sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
    float lo[3], hi[3];
    for (int c = 0; c < 3; ++c)
        lo[c] = (float)(100 * right[c] / rl) - 0.1f, hi[c] = lo[c] + 0.2f;
    assert_true(glint__view_box_tiles(&vs.view, lo, hi, t));
    assert_true(t[0] > t[2] || t[1] > t[3]);
    /* around the eye; empty */
    for (int c = 0; c < 3; ++c)
        lo[c] = (float)vs.eye[c] - 0.5f, hi[c] = (float)vs.eye[c] + 0.5f;
    assert_false(glint__view_box_tiles(&vs.view, lo, hi, t));
    assert_true(t[0] == 0 && t[1] == 0 && t[2] == nx - 1 && t[3] == ny - 1);
    assert_false(glint__view_box_tiles(&vs.view, s->glass_bmin, s->glass_bmax, t)); /* no glass */
    assert_true(t[0] == 0 && t[1] == 0 && t[2] == nx - 1 && t[3] == ny - 1);
    glint_scene_destroy(s);
}

/* Stripes over the ramp, so that a blur shows. */
static void frost_stripes(quad stripes[8])
{
    for (int i = 0; i < 8; ++i)
        stripes[i] = (quad){8.0 * i + 1, 2, 8.0 * i + 4, 46, -40, {0.9f, 0.8f, 0.2f * i}, 0};
}

/* Frosted glass over the ramp at w x h (the scene's W x H scaled by
 * w / W): every pixel against the reference pyramid's blur of the opaque
 * image; with the raster's tile flags, where the frame has tiles no glass
 * reaches, exactly the tiles the glass reaches composited. */
static void frost_at(test_env *e, uint32_t w, uint32_t h)
{
    const float kt = 0.6f;
    const struct {
        float frost, ior;
    } cases[] = {{0.3f, 1.5f}, {0.55f, 1.2f}, {1.0f, 1.5f}};
    const uint32_t sc = w / W;
    quad stripes[8];
    frost_stripes(stripes);
    glint_scene *ramp = ramp_scene(e, false, 0, 0, 0, 0, 0);
    glint_scene *clear = ramp_scene(e, true, kt, 1.5f, 0, 0, 0);
    add_quads(ramp, stripes, 8);
    add_quads(clear, stripes, 8);
    glint_frame *f0 = test_render(e, ramp, w, h, NULL), *fc = test_render(e, clear, w, h, NULL);
    const float *i0 = linear_of(f0), *none = linear_of(fc);
    double *img = malloc(sizeof(double) * w * h * 3);
    assert_non_null(img);
    for (size_t i = 0; i < (size_t)w * h * 3; ++i)
        img[i] = i0[i];
    ref_pyramid py;
    ref_pyramid_build(&py, img, w, h);
    if (w == W)
        assert_int_equal(py.levels, 6); /* 64 x 48 -> 32 x 24 ... 2 x 2, 1 x 1 */
    /* the glass's pixels (ramp_scene's box, scaled) */
    const uint32_t gx0 = 2 * sc, gx1 = 56 * sc, gy0 = 8 * sc, gy1 = 40 * sc;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        glint_scene *fr = ramp_scene(e, true, kt, cases[k].ior, 0, cases[k].frost, 0);
        add_quads(fr, stripes, 8);
        glint_frame *ff = test_render(e, fr, w, h, NULL);
        const float *got = linear_of(ff);
        const double g = fmin(fmax(2.0 * cases[k].ior - 2, 0), 1);
        const double lod = log2((double)w) * cases[k].frost * g;
        double worst = 0, moved = 0;
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t x = 0; x < w; ++x) {
                const bool in_glass = x >= gx0 && x < gx1 && y >= gy0 && y < gy1;
                double blur[3];
                ref_pyramid_read(&py, lod, x + 0.5, y + 0.5, blur);
                for (int ch = 0; ch < 3; ++ch) {
                    const size_t p = 3 * ((size_t)y * w + x);
                    const double want =
                        in_glass ? none[p + ch] - kt * (double)i0[p + ch] + kt * blur[ch]
                                 : none[p + ch];
                    const double err = fabs(got[p + ch] - want);
                    worst = fmax(worst, err);
                    if (in_glass)
                        moved = fmax(moved, fabs(got[p + ch] - none[p + ch]));
                    if (err > 2e-6)
                        fail_msg("%u x %u, frost %g, ior %g: pixel (%u,%u) channel %d: glint "
                                 "%.7g, want %.7g (lod %.3f)",
                                 w, h, cases[k].frost, cases[k].ior, x, y, ch, got[p + ch], want,
                                 lod);
                }
            }
        assert_true(moved > 0.01); /* the blur changed what is seen behind the glass */
        printf("  %u x %u, frost %.2f ior %.2f: lod %.3f, largest error %.2g, largest change "
               "%.3f\n",
               w, h, cases[k].frost, cases[k].ior, lod, worst, moved);
        /* the tiles composited: those the glass reaches, and only those */
        const uint32_t tx = ff->planes.tiles_x, ty = ff->planes.tiles_y;
        uint8_t *flags = malloc((size_t)tx * ty);
        assert_non_null(flags);
        assert_int_equal(clEnqueueReadBuffer(e->ctx->queue, ff->planes.d_tiles, CL_TRUE, 0,
                                             (size_t)tx * ty, flags, 0, NULL, NULL),
                         CL_SUCCESS);
        uint32_t skipped = 0;
        for (uint32_t t = 0; t < tx * ty; ++t) {
            const uint32_t x0 = t % tx * GLINT_TILE, y0 = t / tx * GLINT_TILE;
            const bool reached = x0 < gx1 && x0 + GLINT_TILE > gx0 && y0 < gy1 &&
                                 y0 + GLINT_TILE > gy0;
            assert_int_equal(flags[t], reached);
            skipped += !reached;
        }
        if (w > W)
            assert_true(skipped > 0);
        free(flags);
        glint_frame_destroy(ff);
        glint_scene_destroy(fr);
    }
    ref_pyramid_free(&py);
    free(img);
    glint_frame_destroy(f0);
    glint_frame_destroy(fc);
    glint_scene_destroy(ramp);
    glint_scene_destroy(clear);
}

static void test_frost(void **state)
{
    test_env *e = *state;
    frost_at(e, W, H);
    frost_at(e, 4 * W, 4 * H); /* 8 x 6 tiles: a column and two rows without glass */
    const float kt = 0.6f;
    quad stripes[8];
    frost_stripes(stripes);
    /* no blur: frost 0, or ior 1 (clamp(2 ior - 2, 0, 1) = 0) */
    glint_scene *f1 = ramp_scene(e, true, kt, 1.0f, 0, 0.8f, 0);
    add_quads(f1, stripes, 8);
    glint_frame *ff1 = test_render(e, f1, W, H, NULL);
    glint_scene *c1 = ramp_scene(e, true, kt, 1.0f, 0, 0, 0);
    add_quads(c1, stripes, 8);
    glint_frame *fc1 = test_render(e, c1, W, H, NULL);
    assert_memory_equal(linear_of(ff1), linear_of(fc1), (size_t)W * H * 3 * sizeof(float));
    glint_frame_destroy(ff1);
    glint_frame_destroy(fc1);
    glint_scene_destroy(f1);
    glint_scene_destroy(c1);
}

/* scenes/glass.gltf (tinted and crossing panes, a glass sphere, a
 * refracting block, a frosted pane) against the float64 reference of every
 * fragment at every pixel centre (tests/reference.c, ref_glass_image),
 * Gouraud (the reference interpolating its own vertex intensities) and per
 * pixel, with and without the refraction shift: within 1 step of the 8-bit
 * sRGB output on at least 99.9% of the pixels away from silhouettes and
 * triangle edges. */
static void test_glass_reference(void **state)
{
    test_env *e = *state;
    enum { GW = 256, GH = 144 };
    glint_scene *s;
    if (glint_scene_load_file(e->ctx, "scenes/glass.gltf", &s) != GLINT_OK)
        fail_msg("scenes/glass.gltf: %s", e->last_error);
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, GW, GH, &vs), GLINT_OK);
    ref_frame rf;
    ref_frame_init(&rf, s, &vs, GW, GH);
    double *ref = malloc(sizeof(double) * GW * GH * 3), *margin = malloc(sizeof(double) * GW * GH);
    assert_non_null(ref);
    assert_non_null(margin);
    for (int mode = 0; mode < 4; ++mode) {
        const int per_pixel = mode & 1, refract = mode >> 1;
        glint_render_desc rd = GLINT_RENDER_DESC_INIT;
        rd.shading = per_pixel ? GLINT_SHADING_PHONG : GLINT_SHADING_GOURAUD;
        rd.refraction = refract ? GLINT_REFRACTION_SHIFT : GLINT_REFRACTION_NONE;
        glint_frame *f = test_render(e, s, GW, GH, &rd);
        glint_image im = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
        const uint8_t *rgb = im.data;
        ref_glass_image(&rf, per_pixel, refract, ref, margin);
        size_t checked = 0, within = 0;
        int worst = 0;
        for (size_t p = 0; p < (size_t)GW * GH; ++p) {
            if (margin[p] < 2e-2)
                continue;
            ++checked;
            const int d = ref_step_error(&rgb[3 * p], &ref[3 * p]);
            within += d <= 1;
            worst = d > worst ? d : worst;
        }
        if (getenv("GLINT_TEST_DUMP")) { /* where they differ, for a person to look at */
            char name[64];
            snprintf(name, sizeof name, "/tmp/glass_diff_%d.ppm", mode);
            FILE *fp = fopen(name, "wb");
            if (fp) {
                fprintf(fp, "P6 %d %d 255\n", GW * 2, GH);
                for (int y = 0; y < GH; ++y)
                    for (int x = 0; x < 2 * GW; ++x) {
                        const size_t p = (size_t)y * GW + (size_t)(x % GW);
                        const int d = ref_step_error(&rgb[3 * p], &ref[3 * p]);
                        uint8_t px[3];
                        for (int c = 0; c < 3; ++c)
                            px[c] = x < GW ? rgb[3 * p + c]
                                           : (uint8_t)(margin[p] < 2e-2 ? 40 : d > 1 ? 255 : 0);
                        fwrite(px, 1, 3, fp);
                    }
                fclose(fp);
            }
        }
        const double share = (double)within / (double)checked;
        printf("  %s, refraction %s: %zu pixels checked, %.3f%% within 1 step, worst %d\n",
               per_pixel ? "per pixel" : "Gouraud", refract ? "shift" : "none", checked,
               100 * share, worst);
        assert_true(checked > (size_t)GW * GH / 3);
        if (share < 0.999)
            fail_msg("only %.3f%% of the pixels within 1 step of the reference", 100 * share);
        glint_frame_destroy(f);
    }
    free(ref);
    free(margin);
    ref_frame_free(&rf);
    glint_scene_destroy(s);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_composite_formula),
        cmocka_unit_test(test_order_independent),
        cmocka_unit_test(test_64_layers),
        cmocka_unit_test(test_equal_depths),
        cmocka_unit_test(test_composite_through_post_stage),
        cmocka_unit_test(test_glass_parameters),
        cmocka_unit_test(test_refraction_shift),
        cmocka_unit_test(test_frost),
        cmocka_unit_test(test_glass_box_tiles),
        cmocka_unit_test(test_glass_reference),
    };
    return test_main(argc, argv, "transparency", tests, test_env_setup, test_env_teardown);
}
