/* test_raster.c: rasterization properties on real renders: watertight
 * meshes (each pixel centre covered exactly once), the top-left rule, near
 * and guard-band clipping, rejection of off-screen and degenerate
 * triangles, depth order, perspective-correct against screen-linear
 * interpolation, and determinism across work-group sizes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"
#include "util.h"

#define W 64
#define H 64

static glint_scene *new_scene(test_env *e)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    return s;
}

static test_rng rng = {12345};

/* A 16x16 grid of quads over [8, 56]^2 pixels; interior vertices jittered
 * by multiples of 1/8 pixel in [-1/2, 1/2] (so many land exactly on pixel
 * centres and edges pass through centres), both windings. */
static void test_watertight_grid(void **state)
{
    test_env *e = *state;
    glint_scene *s = new_scene(e);
    test_ortho_pixels(s, W, H);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    enum { G = 16 };
    double vx[G + 1][G + 1], vy[G + 1][G + 1];
    for (int j = 0; j <= G; ++j)
        for (int i = 0; i <= G; ++i) {
            vx[j][i] = 8 + i * 3.0;
            vy[j][i] = 8 + j * 3.0;
            if (i > 0 && i < G && j > 0 && j < G) {
                vx[j][i] += ((int)(test_rng_u24(&rng) % 9) - 4) / 8.0;
                vy[j][i] += ((int)(test_rng_u24(&rng) % 9) - 4) / 8.0;
            }
        }
    double *xy = malloc(sizeof(double) * G * G * 12);
    assert_non_null(xy);
    uint32_t nt = 0;
    for (int j = 0; j < G; ++j)
        for (int i = 0; i < G; ++i) {
            int q[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
            int diag = test_rng_u24(&rng) & 1; /* split along either diagonal */
            int t[2][3] = {{0, 1, 2}, {0, 2, 3}};
            if (diag) {
                int t2[2][3] = {{0, 1, 3}, {1, 2, 3}};
                memcpy(t, t2, sizeof t);
            }
            for (int k = 0; k < 2; ++k) {
                int flip = test_rng_u24(&rng) & 1; /* winding */
                for (int v = 0; v < 3; ++v) {
                    int c = t[k][flip ? 2 - v : v];
                    xy[(nt * 3 + v) * 2] = vx[q[c][1]][q[c][0]];
                    xy[(nt * 3 + v) * 2 + 1] = vy[q[c][1]][q[c][0]];
                }
                nt++;
            }
        }
    test_add_screen_tris(s, W, H, xy, nt, 0, mat, NULL);
    free(xy);
    float cov[W * H];
    test_coverage(e, s, W, H, cov);
    int bad = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            float want = (x >= 8 && x < 56 && y >= 8 && y < 56) ? 1 : 0;
            if (cov[y * W + x] != want && bad++ < 5)
                print_error("pixel (%d,%d) covered %g times, want %g\n", x, y, cov[y * W + x], want);
        }
    assert_int_equal(bad, 0);
    glint_scene_destroy(s);
}

/* The same property under perspective: a jittered fan-and-grid mesh on a
 * tilted plane; no pixel is covered twice, and every pixel centre clearly
 * inside the projected outline is covered once. */
static void test_watertight_perspective(void **state)
{
    test_env *e = *state;
    glint_scene *s = new_scene(e);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    float cam[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.1f, 0.2f, 3, 1};
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.transform = cam;
    c.yfov = 1.0f;
    c.znear = 0.1f;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    enum { G = 24 };
    float p[(G + 1) * (G + 1) * 3];
    uint32_t idx[G * G * 6], n = 0;
    for (int j = 0; j <= G; ++j)
        for (int i = 0; i <= G; ++i) {
            float u = -1 + 2.0f * i / G, v = -1 + 2.0f * j / G;
            if (i > 0 && i < G && j > 0 && j < G) {
                u += ((int)(test_rng_u24(&rng) % 7) - 3) * 0.003f; /* < 1/4 of the spacing: no folds */
                v += ((int)(test_rng_u24(&rng) % 7) - 3) * 0.003f;
            }
            float *q = &p[(j * (G + 1) + i) * 3];
            q[0] = u;
            q[1] = v * 0.8f;
            q[2] = v * 0.6f; /* tilted */
        }
    for (int j = 0; j < G; ++j)
        for (int i = 0; i < G; ++i) {
            uint32_t a = j * (G + 1) + i, b = a + 1, cc = a + G + 2, d = a + G + 1;
            uint32_t t[6] = {a, b, cc, a, cc, d};
            memcpy(&idx[n], t, sizeof t);
            n += 6;
        }
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = (G + 1) * (G + 1);
    m.positions = p;
    m.index_count = n;
    m.indices = idx;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    enum { PW = 160, PH = 120 };
    static float cov[PW * PH];
    test_coverage(e, s, PW, PH, cov);
    /* outline: the 4 outer corners (undisplaced) projected in float64 */
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, PW, PH, &vs), GLINT_OK);
    uint32_t corner[4] = {0, G, (G + 1) * (G + 1) - 1, G * (G + 1)};
    double sx[4], sy[4];
    for (int k = 0; k < 4; ++k) {
        double clip[4];
        ref_clip(&vs, s, corner[k], clip);
        sx[k] = (clip[0] / clip[3] * 0.5 + 0.5) * PW;
        sy[k] = (0.5 - clip[1] / clip[3] * 0.5) * PH;
    }
    double area = 0; /* outline orientation */
    for (int k = 0; k < 4; ++k)
        area += sx[k] * sy[(k + 1) % 4] - sx[(k + 1) % 4] * sy[k];
    double orient = area > 0 ? 1 : -1;
    int twice = 0, holes = 0, inside_n = 0;
    for (int y = 0; y < PH; ++y)
        for (int x = 0; x < PW; ++x) {
            double cx = x + 0.5, cy = y + 0.5, mind = 1e9;
            int inside = 1;
            for (int k = 0; k < 4; ++k) { /* signed distance to each outline edge */
                int k2 = (k + 1) % 4;
                double ex = sx[k2] - sx[k], ey = sy[k2] - sy[k];
                double d = orient * (ex * (cy - sy[k]) - ey * (cx - sx[k])) /
                           sqrt(ex * ex + ey * ey);
                inside &= d > 0;
                mind = fmin(mind, fabs(d));
            }
            float v = cov[y * PW + x];
            if (v > 1 && twice++ < 5)
                print_error("pixel (%d,%d) covered %g times\n", x, y, v);
            if (inside && mind > 0.01) {
                inside_n++;
                if (v != 1 && holes++ < 5)
                    print_error("hole at (%d,%d): %g\n", x, y, v);
            }
        }
    assert_true(inside_n > 1000);
    assert_int_equal(twice, 0);
    assert_int_equal(holes, 0);
    glint_scene_destroy(s);
}

static void coverage_of(test_env *e, const double *xy, uint32_t nt, float *cov)
{
    glint_scene *s = new_scene(e);
    test_ortho_pixels(s, W, H);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    test_add_screen_tris(s, W, H, xy, nt, 0, mat, NULL);
    test_coverage(e, s, W, H, cov);
    glint_scene_destroy(s);
}

/* Edges through pixel centres: a horizontal top edge and a vertical left
 * edge own their centres, the bottom/right (hypotenuse) edge does not. */
static void test_top_left_rule(void **state)
{
    test_env *e = *state;
    const double t1[2][6] = {{2.5, 2.5, 10.5, 2.5, 2.5, 10.5},  /* one winding */
                             {2.5, 2.5, 2.5, 10.5, 10.5, 2.5}}; /* the other */
    const double t2[6] = {10.5, 2.5, 10.5, 10.5, 2.5, 10.5};
    float cov[W * H];
    for (int w = 0; w < 2; ++w) {
        coverage_of(e, t1[w], 1, cov);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                int want = x >= 2 && y >= 2 && x + y <= 11;
                if ((int)cov[y * W + x] != want)
                    fail_msg("upper-left triangle (winding %d): pixel (%d,%d) = %g, want %d", w, x,
                             y, cov[y * W + x], want);
            }
    }
    coverage_of(e, t2, 1, cov);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            int want = x <= 9 && y <= 9 && x + y >= 12;
            if ((int)cov[y * W + x] != want)
                fail_msg("lower-right triangle: pixel (%d,%d) = %g, want %d", x, y,
                         cov[y * W + x], want);
        }
}

/* Off-screen, behind the camera, beyond far, degenerate and sub-pixel
 * triangles cover nothing. */
static void test_rejects(void **state)
{
    test_env *e = *state;
    const double xy[] = {
        -30, 10, -5, 10, -20, 30,     /* left of the screen */
        70, 10, 90, 10, 80, 30,       /* right */
        10, -40, 30, -40, 20, -1,     /* above */
        10, 10, 30, 30, 50, 50,       /* collinear */
        20, 20, 20, 20, 40, 30,       /* repeated vertex */
        20.1, 20.1, 20.4, 20.1, 20.1, 20.4, /* sub-pixel, misses every centre */
    };
    float cov[W * H];
    coverage_of(e, xy, 6, cov);
    for (int i = 0; i < W * H; ++i)
        assert_true(cov[i] == 0);
    /* behind the (orthographic) camera and beyond its far plane */
    glint_scene *s = new_scene(e);
    test_ortho_pixels(s, W, H);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    const double big[] = {4, 4, 60, 4, 4, 60};
    test_add_screen_tris(s, W, H, big, 1, 150, mat, NULL);  /* camera at z=100 */
    test_add_screen_tris(s, W, H, big, 1, -150, mat, NULL); /* far = 200 */
    test_coverage(e, s, W, H, cov);
    for (int i = 0; i < W * H; ++i)
        assert_true(cov[i] == 0);
    glint_scene_destroy(s);
}

/* A triangle spanning a million pixels each way (guard-band clipped)
 * covers every pixel exactly once, with the right interpolated colour. */
static void test_guard_band(void **state)
{
    test_env *e = *state;
    const double xy[] = {-1e6, -1e6, 3e6, -1e6, -1e6, 3e6};
    float cov[W * H];
    coverage_of(e, xy, 1, cov);
    for (int i = 0; i < W * H; ++i)
        assert_true(cov[i] == 1);
    /* colour: affine in screen position, so interpolation must reproduce it */
    glint_scene *s = new_scene(e);
    test_ortho_pixels(s, W, H);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    float col[9];
    for (int v = 0; v < 3; ++v) {
        double x = xy[2 * v], y = xy[2 * v + 1];
        col[3 * v] = (float)(0.5 + x * 1e-7);
        col[3 * v + 1] = (float)(0.5 + y * 1e-7);
        col[3 * v + 2] = 0.25f;
    }
    test_add_screen_tris(s, W, H, xy, 1, 0, mat, col);
    glint_frame *f = test_render(e, s, W, H, NULL);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    const float *rgb = im.data;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float *c = &rgb[3 * (y * W + x)];
            assert_float_equal(c[0], 0.5 + (x + 0.5) * 1e-7, 2e-5);
            assert_float_equal(c[1], 0.5 + (y + 0.5) * 1e-7, 2e-5);
            assert_float_equal(c[2], 0.25, 1e-5);
        }
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* A quad (two triangles 0 1 2, 0 2 3) with normals N and vertex colours
 * C, kd 1, under a directional light shining along -axis (0: x, 1: y, 2:
 * z), seen by the camera at the origin looking down -Z (yfov 1.2, near
 * 0.5, far 500). */
static glint_scene *lit_quad(test_env *e, const float P[4][3], const float N[12],
                             const float C[12], int axis)
{
    glint_scene *s = new_scene(e);
    glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
    md.kd[0] = md.kd[1] = md.kd[2] = 1;
    uint32_t mat;
    assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    l.direction[axis] = -1;
    l.intensity = 1;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.yfov = 1.2f;
    c.znear = 0.5f;
    c.zfar = 500;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = 4;
    m.positions = &P[0][0];
    m.normals = N;
    m.colors = C;
    m.index_count = 6;
    m.indices = idx;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    return s;
}

/* A 10 x 10 quad facing the camera from z = -z0 to -z0 - 10, with vertex
 * colours across it. */
static glint_scene *depth_quad(test_env *e, float z0)
{
    const float P[4][3] = {{-5, -5, -z0}, {5, -5, -z0}, {5, 5, -z0 - 10}, {-5, 5, -z0 - 10}};
    const float N[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const float C[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0};
    return lit_quad(e, P, N, C, 2);
}

static bool needs_no_clip(glint_scene *s, uint32_t w, uint32_t h)
{
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, w, h, &vs), GLINT_OK);
    return glint__view_needs_no_clip(&vs.view, s);
}

/* A ground plane from behind the camera to far ahead: near-plane clipped.
 * Its colour is affine in world position, so each pixel must show that
 * function at the ray's hit point (float64, ray-plane intersection). */
static void test_near_clip(void **state)
{
    test_env *e = *state;
    const float P[4][3] = {{-50, -1, 20}, {50, -1, 20}, {50, -1, -100}, {-50, -1, -100}};
    float N[12], C[12];
    for (int k = 0; k < 4; ++k) {
        N[3 * k] = 0, N[3 * k + 1] = 1, N[3 * k + 2] = 0;
        C[3 * k] = (P[k][0] + 50) / 100;
        C[3 * k + 1] = (P[k][2] + 100) / 120;
        C[3 * k + 2] = 0.5f;
    }
    glint_scene *s = lit_quad(e, P, N, C, 1);
    enum { PW = 128, PH = 96 };
    assert_false(needs_no_clip(s, PW, PH)); /* the programs keep the clip path */
    glint_frame *f = test_render(e, s, PW, PH, NULL);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    const float *rgb = im.data;
    int checked = 0, bad = 0, sky_covered = 0;
    for (int y = 0; y < PH; ++y)
        for (int x = 0; x < PW; ++x) {
            const float *px = &rgb[3 * (y * PW + x)];
            double hx, hz;
            if (!test_ground_hit(1.2, PW, PH, x, y, &hx, &hz)) { /* above the horizon: sky */
                sky_covered += px[2] != 0;
                continue;
            }
            if (hz < -99 || fabs(hx) > 49) /* beyond the far edge or the sides */
                continue;
            double want_r = (hx + 50) / 100, want_g = (hz + 100) / 120;
            checked++;
            if (fabs(px[0] - want_r) > 2e-3 || fabs(px[1] - want_g) > 2e-3 ||
                fabs(px[2] - 0.5) > 1e-5)
                if (bad++ < 5)
                    print_error("pixel (%d,%d): %g %g %g, want %g %g 0.5\n", x, y, px[0], px[1],
                                px[2], want_r, want_g);
        }
    assert_true(checked > PW * PH / 3);
    assert_int_equal(bad, 0);
    assert_int_equal(sky_covered, 0);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* Depth: the nearer square wins whatever the order; of two coplanar
 * squares the earlier one wins (strict test on equal depths). */
static void test_depth_order(void **state)
{
    test_env *e = *state;
    const double sq[] = {10, 10, 40, 10, 40, 40, 10, 10, 40, 40, 10, 40};
    const double sq2[] = {20, 20, 50, 20, 50, 50, 20, 20, 50, 50, 20, 50};
    float red[18], green[18];
    for (int i = 0; i < 6; ++i) {
        red[3 * i] = 1, red[3 * i + 1] = 0, red[3 * i + 2] = 0;
        green[3 * i] = 0, green[3 * i + 1] = 1, green[3 * i + 2] = 0;
    }
    for (int order = 0; order < 3; ++order) {
        glint_scene *s = new_scene(e);
        test_ortho_pixels(s, W, H);
        uint32_t mat = test_flat_material(s);
        test_add_front_light(s);
        float zr = order == 2 ? 0 : 10, zg = 0; /* red near, or coplanar (order 2) */
        if (order == 1) {
            test_add_screen_tris(s, W, H, sq2, 2, zg, mat, green);
            test_add_screen_tris(s, W, H, sq, 2, zr, mat, red);
        } else {
            test_add_screen_tris(s, W, H, sq, 2, zr, mat, red);
            test_add_screen_tris(s, W, H, sq2, 2, zg, mat, green);
        }
        glint_frame *f = test_render(e, s, W, H, NULL);
        glint_image im = GLINT_IMAGE_INIT, dm = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_DEPTH, &dm), GLINT_OK);
        const float *c = &((const float *)im.data)[3 * (30 * W + 30)]; /* overlap */
        assert_float_equal(c[0], 1, 1e-6); /* red: nearer, or drawn first */
        assert_float_equal(c[1], 0, 1e-6);
        const float *d = dm.data;
        assert_true(d[30 * W + 30] > 0 && d[30 * W + 30] <= 1);
        assert_true(d[0] == 0); /* background */
        if (order != 2)
            assert_true(d[30 * W + 30] > d[45 * W + 45]); /* reversed Z: near is larger */
        glint_frame_destroy(f);
        glint_scene_destroy(s);
    }
}

/* Depth precision at a far/near ratio of 1e6 (near 0.01, far 1e4): two
 * parallel squares 5e-6 of their view depth apart are resolved, in both
 * drawing orders, at depths from 0.05 to 5000 (docs/pipeline.md). */
static void test_depth_precision(void **state)
{
    test_env *e = *state;
    const double depths[] = {0.05, 3, 1000, 5000};
    for (size_t k = 0; k < sizeof depths / sizeof depths[0]; ++k)
        for (int order = 0; order < 2; ++order) {
            glint_scene *s = new_scene(e);
            uint32_t mat = test_flat_material(s);
            test_add_front_light(s);
            glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
            c.yfov = 0.5f;
            c.znear = 0.01f;
            c.zfar = 1e4f;
            assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
            double d[2] = {depths[k], depths[k] * (1 + 5e-6)}; /* near, far */
            for (int q = 0; q < 2; ++q) {
                int which = order ? 1 - q : q;
                float z = (float)-d[which], h = (float)(d[which] * 0.2);
                const float P[4][3] = {{-h, -h, z}, {h, -h, z}, {h, h, z}, {-h, h, z}};
                float col[12] = {0};
                for (int v = 0; v < 4; ++v)
                    col[3 * v + which] = 1; /* near: red, far: green */
                const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
                glint_mesh_desc m = GLINT_MESH_DESC_INIT;
                m.vertex_count = 4;
                m.positions = &P[0][0];
                m.colors = col;
                m.index_count = 6;
                m.indices = idx;
                m.material = mat;
                assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
            }
            glint_frame *f = test_render(e, s, 48, 48, NULL);
            glint_image im = GLINT_IMAGE_INIT;
            assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
            const float *rgb = im.data;
            int red = 0, green = 0;
            for (int p = 0; p < 48 * 48; ++p) {
                red += rgb[3 * p] > 0.5f;
                green += rgb[3 * p + 1] > 0.5f;
            }
            if (green || red < 100)
                fail_msg("depth %g, order %d: %d near pixels, %d far pixels showing", depths[k],
                         order, red, green);
            glint_frame_destroy(f);
            glint_scene_destroy(s);
        }
}

/* A receding quad with per-vertex colours: perspective-correct mode matches
 * the float64 perspective interpolation, linear mode the screen-linear one,
 * and the two differ (so the test can tell them apart). */
static void test_perspective_vs_linear(void **state)
{
    test_env *e = *state;
    glint_scene *s = new_scene(e);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.yfov = 0.9f;
    c.znear = 0.1f;
    c.zfar = 100;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    const float P[4][3] = {{-1, -1, -1.5f}, {1, -1, -1.5f}, {1, 1, -12}, {-1, 1, -12}};
    const float C[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}};
    const float N[4][3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = 4;
    m.positions = &P[0][0];
    m.normals = &N[0][0];
    m.colors = &C[0][0];
    m.index_count = 6;
    m.indices = idx;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    enum { PW = 96, PH = 96 };
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, PW, PH, &vs), GLINT_OK);
    double clip[4][4];
    for (int k = 0; k < 4; ++k)
        ref_clip(&vs, s, k, clip[k]);
    double maxdiff = 0;
    for (int linear = 0; linear < 2; ++linear) {
        glint_render_desc rd = GLINT_RENDER_DESC_INIT;
        rd.interp = linear ? GLINT_INTERP_LINEAR : GLINT_INTERP_PERSPECTIVE;
        glint_frame *f = test_render(e, s, PW, PH, &rd);
        glint_image im = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
        const float *rgb = im.data;
        int checked = 0;
        for (int y = 0; y < PH; ++y)
            for (int x = 0; x < PW; ++x)
                for (int t = 0; t < 2; ++t) {
                    int v[3] = {idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]};
                    double tc[3][4], cc[3][3], want[3], other[3];
                    for (int k = 0; k < 3; ++k) {
                        memcpy(tc[k], clip[v[k]], sizeof tc[k]);
                        for (int ch = 0; ch < 3; ++ch)
                            cc[k][ch] = C[v[k]][ch];
                    }
                    if (!ref_interp(tc, cc, x + 0.5, y + 0.5, PW, PH, linear, -1e-3, want))
                        continue; /* keep a margin from the edges */
                    ref_interp(tc, cc, x + 0.5, y + 0.5, PW, PH, !linear, 1, other);
                    /* vertices snap to 1/256 pixel: allow what moving the
                     * sample by 1/256 pixel changes, plus float rounding */
                    double tol[3] = {2e-5, 2e-5, 2e-5}, near[3];
                    const double o = 1.0 / 256, off[4][2] = {{o, o}, {o, -o}, {-o, o}, {-o, -o}};
                    for (int q = 0; q < 4; ++q)
                        if (ref_interp(tc, cc, x + 0.5 + off[q][0], y + 0.5 + off[q][1], PW, PH,
                                       linear, 1, near))
                            for (int ch = 0; ch < 3; ++ch)
                                tol[ch] = fmax(tol[ch], 2e-5 + fabs(near[ch] - want[ch]));
                    const float *px = &rgb[3 * (y * PW + x)];
                    for (int ch = 0; ch < 3; ++ch) {
                        if (fabs(px[ch] - want[ch]) > tol[ch])
                            fail_msg("%s: pixel (%d,%d) ch %d = %g, want %g",
                                     linear ? "linear" : "perspective", x, y, ch, px[ch], want[ch]);
                        maxdiff = fmax(maxdiff, fabs(want[ch] - other[ch]));
                    }
                    checked++;
                }
        assert_true(checked > 1000);
        glint_frame_destroy(f);
    }
    assert_true(maxdiff > 0.1); /* the modes really differ on this quad */
    glint_scene_destroy(s);
}

/* Overlapping random triangles: identical bytes for every raster local
 * size and from run to run. */
static void test_deterministic_local_sizes(void **state)
{
    test_env *e = *state;
    glint_scene *s = new_scene(e);
    enum { PW = 200, PH = 150, NT = 3000 };
    test_ortho_pixels(s, PW, PH);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    double *xy = malloc(sizeof(double) * NT * 6);
    float *col = malloc(sizeof(float) * NT * 9);
    assert_non_null(xy);
    assert_non_null(col);
    for (int i = 0; i < NT * 3; ++i) {
        xy[2 * i] = (test_rng_u24(&rng) % 2200) / 10.0 - 10;
        xy[2 * i + 1] = (test_rng_u24(&rng) % 1700) / 10.0 - 10;
        for (int ch = 0; ch < 3; ++ch)
            col[3 * i + ch] = (test_rng_u24(&rng) % 1000) / 999.0f;
    }
    /* several depth layers, with exact ties inside each layer */
    for (int layer = 0; layer < 3; ++layer)
        test_add_screen_tris(s, PW, PH, xy + layer * (NT / 3) * 6, NT / 3, (float)(layer * 7 % 3),
                             mat, col + layer * (NT / 3) * 9);
    free(xy);
    free(col);
    uint8_t *first = NULL;
    float *first_lin = NULL;
    const uint32_t sizes[] = {0, 1, 2, 8, 32, 0};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; ++k) {
        glint_render_desc rd = GLINT_RENDER_DESC_INIT;
        rd.local_size = sizes[k];
        glint_frame *f = test_render(e, s, PW, PH, &rd);
        glint_image im = GLINT_IMAGE_INIT, lin = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &lin), GLINT_OK);
        if (!first) {
            first = malloc(PW * PH * 3);
            first_lin = malloc(PW * PH * 3 * sizeof(float));
            memcpy(first, im.data, PW * PH * 3);
            memcpy(first_lin, lin.data, PW * PH * 3 * sizeof(float));
        } else {
            assert_memory_equal(first, im.data, PW * PH * 3);
            assert_memory_equal(first_lin, lin.data, PW * PH * 3 * sizeof(float));
        }
        glint_frame_destroy(f);
    }
    free(first);
    free(first_lin);
    glint_scene_destroy(s);
}

/* Widths that are not a multiple of the 8-pixel blocks (the last block of
 * a row stores lane by lane): the same screen-space triangles at widths 61
 * and 64 give identical pixels where both images exist. */
static void test_odd_width(void **state)
{
    test_env *e = *state;
    enum { NT = 400, OH = 37 };
    double *xy = malloc(sizeof(double) * NT * 6);
    float *col = malloc(sizeof(float) * NT * 9);
    assert_non_null(xy);
    assert_non_null(col);
    for (int i = 0; i < NT * 3; ++i) { /* on a 1/8-pixel grid: exact in both */
        xy[2 * i] = (test_rng_u24(&rng) % (61 * 8)) / 8.0;
        xy[2 * i + 1] = (test_rng_u24(&rng) % (OH * 8)) / 8.0;
        for (int c = 0; c < 3; ++c)
            col[3 * i + c] = (test_rng_u24(&rng) % 256) / 255.0f;
    }
    float *img[2];
    const uint32_t widths[2] = {61, 64};
    for (int k = 0; k < 2; ++k) {
        glint_scene *s = new_scene(e);
        test_ortho_pixels(s, widths[k], OH);
        uint32_t mat = test_flat_material(s);
        test_add_front_light(s);
        test_add_screen_tris(s, widths[k], OH, xy, NT, 0, mat, col);
        glint_frame *f = test_render(e, s, widths[k], OH, NULL);
        glint_image im = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
        img[k] = malloc(widths[k] * OH * 3 * sizeof(float));
        assert_non_null(img[k]);
        memcpy(img[k], im.data, widths[k] * OH * 3 * sizeof(float));
        glint_frame_destroy(f);
        glint_scene_destroy(s);
    }
    int covered = 0;
    for (int y = 0; y < OH; ++y)
        for (int x = 0; x < 61; ++x) {
            const float *a = &img[0][3 * (y * 61 + x)], *b = &img[1][3 * (y * 64 + x)];
            covered += a[0] + a[1] + a[2] > 0;
            if (memcmp(a, b, 3 * sizeof(float)))
                fail_msg("pixel (%d,%d): width 61 gives %g %g %g, width 64 %g %g %g", x, y, a[0],
                         a[1], a[2], b[0], b[1], b[2]);
        }
    assert_true(covered > 61 * OH / 2);
    free(img[0]);
    free(img[1]);
    free(xy);
    free(col);
}

/* The raster's own encode (glint_gpu_view.encode_fused, every Gouraud
 * render with the plain encode): a frame first filled by a full-screen
 * render, then given a scene that reaches only some of its tiles. The 8-bit
 * image equals the separate encode kernel's of the linear image read back
 * (RGB and grey, exposure and gamma applied), and the linear and depth
 * images read back are 0 wherever the second scene drew nothing, in the
 * tiles it did not reach too (the device keeps the first scene there), and
 * the same as from a fresh frame. */
static void fused_encode_at(test_env *e, const uint32_t FW, const uint32_t FH)
{
    enum { NT = 12 };
    glint_scene *full = new_scene(e), *part = new_scene(e);
    const double cover[12] = {-1, -1, 2 * FW, -1, -1, 2 * FH, 2 * FW, -1, 2 * FW, 2 * FH, -1, 2 * FH};
    const float white[18] = {4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4};
    test_ortho_pixels(full, FW, FH);
    test_add_front_light(full);
    uint32_t m = test_flat_material(full);
    test_add_screen_tris(full, FW, FH, cover, 2, 0, m, white);
    double xy[NT * 6];
    float col[NT * 9];
    for (int i = 0; i < NT * 3; ++i) { /* small triangles in the left half's upper rows */
        xy[2 * i] = 5 + (i / 3) * 8 + (test_rng_u24(&rng) % 80) / 8.0;
        xy[2 * i + 1] = 3 + (test_rng_u24(&rng) % 300) / 8.0;
        for (int c = 0; c < 3; ++c)
            col[3 * i + c] = (test_rng_u24(&rng) % 1000) / 400.0f; /* some above 1: clamped */
    }
    test_ortho_pixels(part, FW, FH);
    test_add_front_light(part);
    m = test_flat_material(part);
    test_add_screen_tris(part, FW, FH, xy, NT, 0, m, col);
    const size_t px = (size_t)FW * FH;
    for (int grey = 0; grey < 2; ++grey) {
        glint_encode_desc ed = GLINT_ENCODE_DESC_INIT;
        ed.grey = (uint32_t)grey;
        ed.exposure = -0.5f;
        ed.gamma = grey ? 2.2f : 0;
        glint_render_desc rd = GLINT_RENDER_DESC_INIT;
        rd.encode = &ed;
        glint_frame *f = test_render(e, full, FW, FH, &rd), *g = test_render(e, part, FW, FH, &rd);
        assert_int_equal(glint_render(e->ctx, part, &rd, f), GLINT_OK);
        assert_true(f->planes.fused && g->planes.fused);
        glint_image a[3] = {GLINT_IMAGE_INIT, GLINT_IMAGE_INIT, GLINT_IMAGE_INIT};
        glint_image b[3] = {GLINT_IMAGE_INIT, GLINT_IMAGE_INIT, GLINT_IMAGE_INIT};
        const glint_image_kind kinds[3] = {GLINT_IMAGE_KIND_RGB8, GLINT_IMAGE_KIND_RGB_LINEAR,
                                           GLINT_IMAGE_KIND_DEPTH};
        const size_t bytes[3] = {px * 3, px * 3 * sizeof(float), px * sizeof(float)};
        for (int k = 0; k < 3; ++k) {
            assert_int_equal(glint_frame_get_image(f, kinds[k], &a[k]), GLINT_OK);
            assert_int_equal(glint_frame_get_image(g, kinds[k], &b[k]), GLINT_OK);
            assert_memory_equal(a[k].data, b[k].data, bytes[k]);
        }
        const float *lin = a[1].data, *depth = a[2].data;
        size_t drawn = 0, blank_tiles = 0;
        for (size_t i = 0; i < px; ++i) {
            drawn += depth[i] != 0;
            if (depth[i] == 0)
                assert_true(lin[3 * i] == 0 && lin[3 * i + 1] == 0 && lin[3 * i + 2] == 0);
        }
        for (uint32_t ty = 0; ty < f->planes.tiles_y; ++ty)
            for (uint32_t tx = 0; tx < f->planes.tiles_x; ++tx) {
                bool any = false;
                for (uint32_t y = ty * GLINT_TILE; y < FH && y < (ty + 1) * GLINT_TILE; ++y)
                    for (uint32_t x = tx * GLINT_TILE; x < FW && x < (tx + 1) * GLINT_TILE; ++x)
                        any |= depth[y * FW + x] != 0;
                blank_tiles += !any;
            }
        assert_true(drawn > 200 && drawn < px / 4);
        assert_true(blank_tiles >= 14); /* the right half and the lower rows */
        uint8_t *ref;
        uint32_t ow, oh;
        assert_int_equal(glint_image_encode(e->ctx, &ed, FW, FH, lin, &ref, &ow, &oh), GLINT_OK);
        assert_memory_equal(ref, a[0].data, px * 3);
        glint_free(e->ctx, ref);
        glint_frame_destroy(f);
        glint_frame_destroy(g);
    }
    glint_scene_destroy(full);
    glint_scene_destroy(part);
}


/* The setup's and the raster's clip path are left out of a render's
 * programs only where the host proves that no vertex can reach a clip
 * plane (glint__view_needs_no_clip): not for a quad reaching behind the
 * near plane, nor for one whose nearest edge is a hair in front of it
 * (inside the margin kept for the device's float arithmetic), nor for
 * test_near_clip's ground plane; yes for the quad well in front. There
 * the image without the path equals the image with it, byte for byte. */
static void test_clip_path_left_out(void **state)
{
    test_env *e = *state;
    enum { CW = 96, CH = 64 };
    glint_scene *behind = depth_quad(e, 0.2f), *hair = depth_quad(e, 0.5000001f);
    glint_scene *front = depth_quad(e, 3.0f);
    assert_false(needs_no_clip(behind, CW, CH));
    assert_false(needs_no_clip(hair, CW, CH));
    assert_true(needs_no_clip(front, CW, CH));
    glint_kernel_features keep = {0};
    keep.clip = true;
    glint_frame *a = test_render(e, front, CW, CH, NULL);
    glint_frame *b = test_render_with(e, front, CW, CH, NULL, &keep);
    glint_image ia = GLINT_IMAGE_INIT, ib = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(a, GLINT_IMAGE_KIND_RGB_LINEAR, &ia), GLINT_OK);
    assert_int_equal(glint_frame_get_image(b, GLINT_IMAGE_KIND_RGB_LINEAR, &ib), GLINT_OK);
    size_t lit = 0;
    for (size_t i = 0; i < (size_t)CW * CH * 3; ++i)
        lit += ((const float *)ia.data)[i] > 0;
    assert_true(lit > CW * CH); /* the quad fills much of the view */
    assert_memory_equal(ia.data, ib.data, (size_t)CW * CH * 3 * sizeof(float));
    glint_frame_destroy(a);
    glint_frame_destroy(b);
    glint_scene_destroy(behind);
    glint_scene_destroy(hair);
    glint_scene_destroy(front);
}

/* 7 x 4 tiles, the last column 8 wide: every row's pixels in whole blocks
 * of 8 (the tile encode's 8-pixel path); then a width that is no multiple
 * of 8 (most rows start inside a block: its pixel-by-pixel path). */
static void test_fused_encode(void **state)
{
    fused_encode_at(*state, 200, 100);
    fused_encode_at(*state, 203, 100);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_watertight_grid),
        cmocka_unit_test(test_watertight_perspective),
        cmocka_unit_test(test_top_left_rule),
        cmocka_unit_test(test_rejects),
        cmocka_unit_test(test_guard_band),
        cmocka_unit_test(test_near_clip),
        cmocka_unit_test(test_clip_path_left_out),
        cmocka_unit_test(test_depth_order),
        cmocka_unit_test(test_depth_precision),
        cmocka_unit_test(test_perspective_vs_linear),
        cmocka_unit_test(test_deterministic_local_sizes),
        cmocka_unit_test(test_odd_width),
        cmocka_unit_test(test_fused_encode),
    };
    return test_main(argc, argv, "raster", tests, test_env_setup, test_env_teardown);
}
