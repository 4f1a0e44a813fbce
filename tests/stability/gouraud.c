/* stability/gouraud.c: Gouraud shading's own failures, measured against the per-pixel truth: a highlight inside a triangle, Mach bands, the quad's split (tests/test_stability.c runs them). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../reference.h"
#include "stability.h"

/* ------------------------------------------------------------ Gouraud's failures
 * The method's nature, not bugs: Gouraud lights the vertices and
 * interpolates, so what happens between them is lost. Each test pins that
 * glint's Gouraud image is exactly that interpolation, and measures the
 * error against per-pixel lighting of the same mesh (ref_pixel, float64). */

/* Gouraud against per-pixel truth over the pixels the reference hits. */
typedef struct truth_error {
    size_t pixels;
    double max_abs, rms, peak_truth, peak_got;
    int worst_step; /* in 8-bit sRGB codes */
} truth_error;

static truth_error against_truth(const glint_scene *s, const float *rgb, uint32_t w, uint32_t h)
{
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, w, h, &vs), GLINT_OK);
    ref_frame rf;
    ref_frame_init(&rf, s, &vs, w, h);
    truth_error t = {0, 0, 0, 0, 0, 0};
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            double c[3], margin;
            uint32_t tri;
            if (!ref_pixel(&rf, x, y, c, &margin, &tri))
                continue;
            const float *g = &rgb[3 * ((size_t)y * w + x)];
            for (int k = 0; k < 3; ++k) {
                double d = fabs(g[k] - c[k]);
                t.max_abs = fmax(t.max_abs, d);
                t.rms += d * d;
                int step = abs((int)ref_srgb8(g[k]) - (int)ref_srgb8(c[k]));
                t.worst_step = step > t.worst_step ? step : t.worst_step;
            }
            t.peak_truth = fmax(t.peak_truth, c[0]);
            t.peak_got = fmax(t.peak_got, g[0]);
            t.pixels++;
        }
    ref_frame_free(&rf);
    t.rms = sqrt(t.rms / fmax(1, 3.0 * t.pixels));
    return t;
}

/* Every pixel well inside a triangle (barycentric margin > 1e-3) is the
 * perspective-correct interpolation of its vertices' float64 intensities,
 * within float rounding and what the 1/256-pixel vertex snap moves. */
static void assert_interpolates_vertices(const glint_scene *s, const float *rgb, uint32_t w,
                                         uint32_t h)
{
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, w, h, &vs), GLINT_OK);
    ref_frame rf;
    ref_frame_init(&rf, s, &vs, w, h);
    size_t checked = 0;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            double truth[3], margin, clip[3][4], c[3][3], want[3];
            uint32_t tri;
            if (!ref_pixel(&rf, x, y, truth, &margin, &tri) || margin < 1e-3)
                continue;
            for (int k = 0; k < 3; ++k) {
                uint32_t v = s->idx[3 * tri + k];
                ref_clip(&vs, s, v, clip[k]);
                ref_vertex(s, &vs, v, 0, c[k], NULL);
            }
            if (!ref_interp(clip, c, x + 0.5, y + 0.5, w, h, 0, 1e-3, want))
                continue;
            const float *g = &rgb[3 * ((size_t)y * w + x)];
            for (int k = 0; k < 3; ++k)
                if (fabs(g[k] - want[k]) > 1e-4 * fmax(want[k], 1e-2))
                    fail_msg("pixel (%u, %u) ch %d: %.7g, the interpolated vertices give %.7g", x,
                             y, k, g[k], want[k]);
            checked++;
        }
    ref_frame_free(&rf);
    assert_true(checked > w * h / 10);
}

const float *st_linear_image(glint_frame *f)
{
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    return im.data;
}

/* A point light 0.5 above the centre of a 10 x 10 quad: per pixel, a bright
 * pool; the 2-triangle quad's vertices are all ~7 away, so Gouraud draws it
 * flat and dark. The 64 x 64-cell tessellation (quad_tess.gltf) recovers
 * most of it. test_shading checks the per-pixel mode on the same scenes. */
void test_gouraud_highlight_inside_triangle(void **state)
{
    test_env *e = *state;
    enum { W = 160, H = 120 };
    const char *paths[2] = {"scenes/quad.gltf", "scenes/quad_tess.gltf"};
    truth_error t[2];
    for (int k = 0; k < 2; ++k) {
        glint_scene *s;
        assert_int_equal(glint_scene_load_file(e->ctx, paths[k], &s), GLINT_OK);
        glint_frame *f = test_render(e, s, W, H, NULL);
        const float *rgb = st_linear_image(f);
        if (k == 0)
            assert_interpolates_vertices(s, rgb, W, H);
        t[k] = against_truth(s, rgb, W, H);
        printf("  %-22s peak %.3f of the true %.3f; error max %.3f, rms %.4f, worst %d codes\n",
               paths[k], t[k].peak_got, t[k].peak_truth, t[k].max_abs, t[k].rms, t[k].worst_step);
        glint_frame_destroy(f);
        glint_scene_destroy(s);
    }
    assert_true(t[0].pixels > 5000 && t[1].pixels > 5000);
    assert_true(t[0].peak_got < 0.1 * t[0].peak_truth); /* the highlight is missed */
    assert_true(t[0].worst_step > 50);
    assert_true(t[1].max_abs < 0.2 * t[0].max_abs); /* tessellation recovers it */
}

/* A UV sphere with smooth normals, indexed: positions on the unit sphere
 * (seg around, rings from pole to pole, shared pole vertices). */
void st_uv_sphere(glint_scene *s, uint32_t mat, int seg, int rings, const float *transform)
{
    uint32_t nv = 2 + (uint32_t)seg * (rings - 1), nt = 2 * (uint32_t)seg * (rings - 1);
    float *p = malloc(sizeof(float) * 3 * nv);
    uint32_t *idx = malloc(sizeof(uint32_t) * 3 * nt), n = 0;
    assert_non_null(p);
    assert_non_null(idx);
    p[0] = 0, p[1] = 1, p[2] = 0;
    p[3] = 0, p[4] = -1, p[5] = 0;
    for (int r = 1; r < rings; ++r)
        for (int i = 0; i < seg; ++i) {
            double th = M_PI * r / rings, ph = 2 * M_PI * i / seg;
            float *q = &p[3 * (2 + (r - 1) * seg + i)];
            q[0] = (float)(sin(th) * cos(ph));
            q[1] = (float)cos(th);
            q[2] = (float)(-sin(th) * sin(ph));
        }
#define V(r, i) ((r) == 0 ? 0u : (r) == rings ? 1u : 2u + ((r)-1) * seg + (uint32_t)((i) % seg))
    for (int r = 0; r < rings; ++r)
        for (int i = 0; i < seg; ++i) { /* counter-clockwise seen from outside */
            uint32_t a = V(r, i), b = V(r + 1, i), c = V(r + 1, i + 1), d = V(r, i + 1);
            if (r > 0)
                idx[n++] = a, idx[n++] = b, idx[n++] = d;
            if (r < rings - 1)
                idx[n++] = d, idx[n++] = b, idx[n++] = c;
        }
#undef V
    assert_int_equal(n, 3 * nt);
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = nv;
    m.positions = p;
    m.normals = p; /* the unit position is the smooth normal */
    m.index_count = n;
    m.indices = idx;
    m.material = mat;
    m.transform = transform;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    free(p);
    free(idx);
}

/* Slope jumps along a scanline across a sphere lit from the upper left,
 * within 0.6 of the centre (away from the silhouette): at each edge
 * crossed, |(I[x+2] - I[x+1]) - (I[x] - I[x-1])| for the Gouraud image of
 * the mesh and for per-pixel lighting of the true sphere at the same
 * place; and inside the triangles, the largest |second difference|. */
typedef struct scanline {
    double jump, truth_jump, inside;
    int crossings;
} scanline;

static scanline sphere_scanline(test_env *e, int seg, int rings)
{
    enum { W = 192, H = 192, ROW = 70 };
    const double mag = 1.1; /* orthographic half height: pixel x is at (2(x + 1/2)/W - 1) mag */
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    float cam[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1};
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.type = GLINT_CAMERA_TYPE_ORTHOGRAPHIC; /* Gouraud is then affine in each triangle */
    c.transform = cam;
    c.ymag = (float)mag;
    c.znear = 1;
    c.zfar = 10;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    glint_material_desc md = st_grey(0, 0.8f, 0, 1);
    uint32_t mat;
    assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    l.direction[0] = 0.6f, l.direction[1] = -0.5f, l.direction[2] = -1;
    l.intensity = 1;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    st_uv_sphere(s, mat, seg, rings, NULL);
    glint_frame *f = test_render(e, s, W, H, NULL);
    const float *rgb = st_linear_image(f);
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, W, H, &vs), GLINT_OK);
    ref_frame rf;
    ref_frame_init(&rf, s, &vs, W, H);
    const ref_material rm = {{0, 0, 0}, {0.8, 0.8, 0.8}, {0, 0, 0}, 1, 0};
    const double Ia[3] = {0, 0, 0}, V[3] = {0, 0, 1}, y = (1 - (ROW + 0.5) / H * 2) * mag;
    double I[W], T[W];
    uint32_t tri[W];
    int ok[W];
    for (uint32_t x = 0; x < W; ++x) {
        double t[3], margin, X = ((x + 0.5) / W * 2 - 1) * mag;
        ok[x] = ref_pixel(&rf, x, ROW, t, &margin, &tri[x]) && fabs(X) < 0.6;
        double P[3] = {X, y, sqrt(fmax(0, 1 - X * X - y * y))};
        ref_shade(P, P, V, &rm, s->lights, s->nl, Ia, 0, t, NULL); /* the true sphere */
        I[x] = rgb[3 * (ROW * W + x)];
        T[x] = t[0];
    }
    ref_frame_free(&rf);
    scanline sl = {0, 0, 0, 0};
    for (uint32_t x = 1; x + 2 < W; ++x) {
        if (!ok[x - 1] || !ok[x] || !ok[x + 1] || !ok[x + 2])
            continue;
        if (tri[x - 1] == tri[x] && tri[x] == tri[x + 1])
            sl.inside = fmax(sl.inside, fabs(I[x + 1] - 2 * I[x] + I[x - 1]));
        if (tri[x - 1] == tri[x] && tri[x] != tri[x + 1] && tri[x + 1] == tri[x + 2]) {
            sl.jump = fmax(sl.jump, fabs((I[x + 2] - I[x + 1]) - (I[x] - I[x - 1])));
            sl.truth_jump = fmax(sl.truth_jump, fabs((T[x + 2] - T[x + 1]) - (T[x] - T[x - 1])));
            sl.crossings++;
        }
    }
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    return sl;
}

/* Mach bands: Gouraud intensity is continuous across an edge but its slope
 * is not, and the eye exaggerates slope jumps into bands. On a coarse
 * sphere (12 x 6) the scanline is exactly affine inside each triangle and
 * kinks at each edge, where the true sphere's slope hardly changes; on a
 * fine sphere (48 x 24) the kinks shrink. */
void test_gouraud_mach_bands(void **state)
{
    test_env *e = *state;
    scanline coarse = sphere_scanline(e, 12, 6), fine = sphere_scanline(e, 48, 24);
    printf("  slope jumps at edges (intensity / pixel): 12 x 6 sphere %.2e at %d edges (the true "
           "sphere %.1e there; %.0e inside triangles), 48 x 24 sphere %.2e (true %.1e)\n",
           coarse.jump, coarse.crossings, coarse.truth_jump, coarse.inside, fine.jump,
           fine.truth_jump);
    assert_true(coarse.crossings >= 3);
    assert_true(coarse.inside < 1e-5);                 /* affine inside each triangle */
    assert_true(coarse.jump > 10 * coarse.truth_jump); /* a kink the surface does not have */
    assert_true(coarse.jump > 3 * fine.jump);          /* that shrinks with tessellation */
}

/* A quad's two triangulations interpolate its four vertex intensities
 * differently: at the centre one split gives (I0 + I2)/2, the other
 * (I1 + I3)/2. A point light near corner 0 makes them differ; the images
 * are the exact interpolations of each split, and differ most at the
 * centre by |I0 + I2 - I1 - I3| / 2. */
void test_gouraud_quad_split(void **state)
{
    test_env *e = *state;
    enum { W = 64, H = 64 };
    const double c[4][2] = {{8, 8}, {56, 8}, {56, 56}, {8, 56}};
    const int split[2][6] = {{0, 1, 2, 0, 2, 3}, {0, 1, 3, 1, 2, 3}};
    float *img[2];
    double corner[4];
    for (int k = 0; k < 2; ++k) {
        glint_scene *s;
        assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
        test_ortho_pixels(s, W, H);
        glint_material_desc md = st_grey(0, 1, 0, 1);
        uint32_t mat;
        assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
        st_add_point(s, 10 - W / 2.0f, H / 2.0f - 10, 20, 400); /* above corner 0: I0 ~ 1 */
        double xy[12];
        for (int v = 0; v < 6; ++v)
            xy[2 * v] = c[split[k][v]][0], xy[2 * v + 1] = c[split[k][v]][1];
        test_add_screen_tris(s, W, H, xy, 2, 0, mat, NULL);
        glint_frame *f = test_render(e, s, W, H, NULL);
        const float *rgb = st_linear_image(f);
        assert_interpolates_vertices(s, rgb, W, H);
        glint_view_setup vs;
        assert_int_equal(glint__view_setup(s, W, H, &vs), GLINT_OK);
        for (int v = 0; v < 6; ++v) {
            double I[3];
            ref_vertex(s, &vs, v, 0, I, NULL);
            corner[split[k][v]] = I[0];
        }
        img[k] = malloc(sizeof(float) * 3 * W * H);
        assert_non_null(img[k]);
        memcpy(img[k], rgb, sizeof(float) * 3 * W * H);
        glint_frame_destroy(f);
        glint_scene_destroy(s);
    }
    double dmax = 0, rms = 0, centre = fabs(corner[0] + corner[2] - corner[1] - corner[3]) / 2;
    int n = 0;
    for (int y = 8; y < 56; ++y)
        for (int x = 8; x < 56; ++x) {
            double d = fabs(img[0][3 * (y * W + x)] - img[1][3 * (y * W + x)]);
            dmax = fmax(dmax, d);
            rms += d * d;
            n++;
        }
    rms = sqrt(rms / n);
    printf("  corners %.3f %.3f %.3f %.3f: the splits differ by up to %.4f (rms %.4f), "
           "|I0 + I2 - I1 - I3| / 2 = %.4f\n",
           corner[0], corner[1], corner[2], corner[3], dmax, rms, centre);
    assert_true(centre > 0.05);
    assert_true(dmax > 0.95 * centre && dmax < 1.0001 * centre);
    free(img[0]);
    free(img[1]);
}
