/* stability/raster.c: rasterization of hostile geometry: the eye plane, huge and tiny coordinates, default cameras of huge bounds, sub-pixel triangles and slivers, T-junctions, coplanar overlap, the camera inside a mesh (tests/test_stability.c runs them). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../reference.h"
#include "stability.h"

/* ------------------------------------------------------------ rasterization */

glint_scene *st_flat_scene(test_env *e, uint32_t *mat)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    *mat = test_flat_material(s);
    test_add_front_light(s);
    return s;
}

static void add_quad(glint_scene *s, uint32_t mat, const float P[4][3], const float C[4][3])
{
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    float N[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = 4;
    m.positions = &P[0][0];
    m.normals = N;
    m.colors = C ? &C[0][0] : NULL;
    m.index_count = 6;
    m.indices = idx;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
}

/* Vertices exactly on the eye plane (w = 0) and behind the eye (w < 0):
 * dividing by w first gives infinities, and a triangle behind the eye,
 * projected, comes out mirrored in front. glint clips against the near
 * plane before the divide. A ground quad whose near edge lies on the eye
 * plane shows, at every pixel, its colour at the ray's hit point (it is
 * affine in world position); a triangle through the eye itself is seen
 * edge-on (only the pixels along its line); a triangle behind the eye
 * covers nothing. test_raster's test_near_clip has vertices behind. */
void test_eye_plane_and_behind(void **state)
{
    test_env *e = *state;
    enum { W = 128, H = 96 };
    const float yfov = 1.2f;
    glint_camera_desc cam = GLINT_CAMERA_DESC_INIT;
    cam.yfov = yfov;
    cam.znear = 0.5f;
    cam.zfar = 500; /* at the origin, looking down -Z */
    uint32_t mat;
    glint_scene *s = st_flat_scene(e, &mat);
    assert_int_equal(glint_scene_set_camera(s, &cam), GLINT_OK);
    const float P[4][3] = {{-50, -1, 0}, {50, -1, 0}, {50, -1, -100}, {-50, -1, -100}};
    float C[4][3];
    for (int k = 0; k < 4; ++k)
        C[k][0] = (P[k][0] + 50) / 100, C[k][1] = (P[k][2] + 100) / 100, C[k][2] = 0.5f;
    add_quad(s, mat, P, C);
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, W, H, &vs), GLINT_OK);
    double clip[4];
    ref_clip(&vs, s, 0, clip);
    assert_true(clip[3] == 0); /* w = 0 exactly */
    glint_frame *f = test_render(e, s, W, H, NULL);
    const float *rgb = st_linear_image(f);
    int checked = 0;
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            const float *px = &rgb[3 * (y * W + x)];
            double hx, hz;
            for (int c = 0; c < 3; ++c)
                assert_true(isfinite(px[c]));
            if (!test_ground_hit(yfov, W, H, x, y, &hx, &hz)) {
                assert_true(px[2] == 0); /* sky */
                continue;
            }
            if (hz < -99 || fabs(hx) > 49)
                continue;
            if (fabs(px[0] - (hx + 50) / 100) > 2e-3 || fabs(px[1] - (hz + 100) / 100) > 2e-3 ||
                fabs(px[2] - 0.5) > 1e-5)
                fail_msg("pixel (%u, %u): %g %g %g, want %g %g 0.5", x, y, px[0], px[1], px[2],
                         (hx + 50) / 100, (hz + 100) / 100);
            checked++;
        }
    assert_true(checked > W * H / 3);
    glint_frame_destroy(f);
    glint_scene_destroy(s);

    /* through the eye (edge-on: the plane y = z / 3), and behind it */
    for (int k = 0; k < 2; ++k) {
        s = st_flat_scene(e, &mat);
        assert_int_equal(glint_scene_set_camera(s, &cam), GLINT_OK);
        const float T[2][9] = {{0, 0, 0, -1, -1, -3, 1, -1, -3}, {-1, -1, 5, 1, -1, 5, 0, 1, 5}};
        glint_mesh_desc m = GLINT_MESH_DESC_INIT;
        m.vertex_count = 3;
        m.positions = T[k];
        m.material = mat;
        assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
        static float cov[W * H];
        test_coverage(e, s, W, H, cov);
        double line = (0.5 + (1.0 / 3) / tan(yfov / 2) / 2) * H; /* the plane's screen row */
        int covered = 0;
        for (uint32_t y = 0; y < H; ++y)
            for (uint32_t x = 0; x < W; ++x) {
                covered += cov[y * W + x] != 0;
                if (cov[y * W + x] != 0 && (k == 1 || fabs(y + 0.5 - line) > 1))
                    fail_msg("%s: pixel (%u, %u) covered", k ? "behind the eye" : "edge-on", x, y);
            }
        if (k == 0)
            printf("  edge-on through the eye: %d pixels, all within a pixel of row %.2f\n",
                   covered, line);
        glint_scene_destroy(s);
    }
}

static double grid(test_rng *rng, double lo, double span);

/* The pixel scene (test_ortho_pixels) at world scale k: camera, positions
 * and depths all multiplied by k; 200 random triangles with random colours
 * under the flat material. */
static float *scaled_scene_image(test_env *e, double k)
{
    enum { W = 64, H = 64, NT = 200 };
    uint32_t mat;
    glint_scene *s = st_flat_scene(e, &mat);
    float cam[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, (float)(100 * k), 1};
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.type = GLINT_CAMERA_TYPE_ORTHOGRAPHIC;
    c.transform = cam;
    c.ymag = (float)(H / 2 * k);
    c.znear = (float)k;
    c.zfar = (float)(200 * k);
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    float p[NT * 9], col[NT * 9];
    test_rng rng = {777};
    for (int i = 0; i < NT * 3; ++i) {
        p[3 * i] = (float)((grid(&rng, -4, 72) - W / 2) * k);
        p[3 * i + 1] = (float)((H / 2 - grid(&rng, -4, 72)) * k);
        p[3 * i + 2] = (float)(floor(grid(&rng, 0, 3)) * 10 * k); /* three depth layers */
        for (int ch = 0; ch < 3; ++ch)
            col[3 * i + ch] = (float)grid(&rng, 0, 1);
    }
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = NT * 3;
    m.positions = p;
    m.colors = col;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    glint_frame *f = test_render(e, s, W, H, NULL);
    float *img = malloc(sizeof(float) * 3 * W * H);
    assert_non_null(img);
    memcpy(img, st_linear_image(f), sizeof(float) * 3 * W * H);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    return img;
}

/* Coordinates of 1e30 and 1e-30. A whole scene at either scale (camera
 * included) must look as it does at scale 1: float32 keeps relative
 * precision, and glint's snapping, depth and interpolation are
 * scale-free, so the same triangle wins every pixel, with its colour equal
 * within the rounding of the scaled positions (through the computed
 * normals): a renderer with absolute epsilons culls everything at 1e-30 as
 * degenerate, and overflows at 1e30 squaring. One vertex at 1e30 in a unit scene is
 * guard-band clipped: the triangle covers exactly the half-strip it should
 * (its two far edges are horizontal to within 1e-29 pixel), every value
 * finite. Lighting beyond the range of squared lengths: test_float_range_*. */
void test_coordinates_huge_and_tiny(void **state)
{
    test_env *e = *state;
    enum { W = 64, H = 64 };
    float *unit = scaled_scene_image(e, 1);
    const double scales[2] = {1e-30, 1e30};
    int covered = 0;
    for (int p = 0; p < 3 * W * H; ++p)
        covered += unit[p] != 0;
    assert_true(covered > W * H);
    for (int k = 0; k < 2; ++k) {
        float *img = scaled_scene_image(e, scales[k]);
        double worst = 0;
        for (int p = 0; p < 3 * W * H; ++p) {
            /* the same triangle wins each pixel (colours 1/256 apart), its
             * colour within the rounding of the scaled positions (normals) */
            double d = fabs(img[p] - unit[p]);
            if (!(d <= 1e-6 * unit[p]))
                fail_msg("scale %g: pixel %d ch %d = %a, at scale 1 %a", scales[k], p / 3, p % 3,
                         img[p], unit[p]);
            worst = fmax(worst, d / fmax(unit[p], 1e-30));
        }
        printf("  scale %g: the image of scale 1 within %.1e (relative)\n", scales[k], worst);
        free(img);
    }
    free(unit);
    /* a vertex at x = 1e30 (world), the others at pixels (8, 8) and (8, 56) */
    uint32_t mat;
    glint_scene *s = st_flat_scene(e, &mat);
    test_ortho_pixels(s, W, H);
    const float P[9] = {8 - W / 2, H / 2 - 8, 0, 8 - W / 2, H / 2 - 56, 0, 1e30f, 0, 0};
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = 3;
    m.positions = P;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    static float cov[W * H];
    test_coverage(e, s, W, H, cov);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            int want = x >= 8 && y >= 8 && y < 56;
            if (cov[y * W + x] != want)
                fail_msg("vertex at 1e30: pixel (%d, %d) covered %g times, want %d", x, y,
                         cov[y * W + x], want);
        }
    glint_frame *f = test_render(e, s, W, H, NULL);
    const float *lin = st_linear_image(f);
    for (int p = 0; p < 3 * W * H; ++p)
        assert_true(isfinite(lin[p]));
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* A default-camera scene: one triangle with colours, its normals given
 * (computed ones would square the positions), kd 1 under a directional
 * light, positions (q0, q1, q2) times k; infinite viewer or local. */
static glint_scene *bounds_scene(test_env *e, const float q[9], float k, bool infinite)
{
    uint32_t mat;
    glint_scene *s = st_flat_scene(e, &mat);
    if (infinite) {
        glint_scene_settings st = {sizeof(glint_scene_settings), {0}, GLINT_SPECULAR_MODEL_BLINN, 1, 0};
        assert_int_equal(glint_scene_set_settings(s, &st), GLINT_OK);
    }
    float P[9];
    for (int i = 0; i < 9; ++i)
        P[i] = q[i] * k;
    const float N[9] = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    const float C[9] = {0.2f, 0.5f, 0.9f, 0.9f, 0.2f, 0.5f, 0.5f, 0.9f, 0.2f};
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = 3;
    m.positions = P;
    m.normals = N;
    m.colors = C;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    return s;
}

/* The image of bounds_scene at scale k (a power of two), and its view. */
static float *bounds_image(test_env *e, const float q[9], float k, bool infinite, uint32_t w,
                           uint32_t h, glint_view_setup *vs)
{
    glint_scene *s = bounds_scene(e, q, k, infinite);
    assert_int_equal(glint__view_setup(s, w, h, vs), GLINT_OK);
    glint_frame *f = test_render(e, s, w, h, NULL);
    float *img = malloc(sizeof(float) * 3 * w * h);
    assert_non_null(img);
    memcpy(img, st_linear_image(f), sizeof(float) * 3 * w * h);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    return img;
}

static bool view_finite(const glint_view_setup *vs)
{
    for (int i = 0; i < 16; ++i)
        if (!isfinite(vs->view.view_proj[i]))
            return false;
    for (int i = 0; i < 3; ++i)
        if (!isfinite(vs->view.eye[i]) || !isfinite(vs->view.to_viewer[i]))
            return false;
    return true;
}

/* Bounds near FLT_MAX under the default camera (found by tests/fuzz). It
 * stands r / sin(fov / 2) from the centre of the bounds, placed in double;
 * the world -> clip matrix its float view constants hold was inf (every
 * triangle culled: a silent black image) and is now scaled by a power of
 * two, which changes no x/w, y/w, z/w. So a scene at 2^100 times a
 * moderate one must give that scene's image bit for bit:
 * - bounds 1e38, 64 x 48, infinite viewer: the camera 3.7e38 away;
 * - bounds 1e35, 16 x 2048, local viewer: the camera is finite (4.4e37
 *   away) but the depth constants n f / (f - n) reach 7e39.
 * With the local viewer, bounds 1e38 put the eye itself beyond float, and
 * the kernels need it in float (V = eye - P): glint_render fails with one
 * error naming the bounds. A camera whose view constants are not finite
 * (not reachable through the public API, which validates cameras) fails
 * the same way rather than drawing nothing. */
void test_default_camera_huge_bounds(void **state)
{
    test_env *e = *state;
    const float q[9] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
    const float k100 = 0x1p100f;
    const struct {
        float scale; /* world size of the moderate scene (times k100: the huge one) */
        uint32_t w, h;
        bool infinite;
    } cases[2] = {{1e38f / 0x1p100f, 64, 48, true}, {1e35f / 0x1p100f, 16, 2048, false}};
    for (int c = 0; c < 2; ++c) {
        const uint32_t w = cases[c].w, h = cases[c].h;
        glint_view_setup vs_small, vs_huge;
        float *small = bounds_image(e, q, cases[c].scale, cases[c].infinite, w, h, &vs_small);
        float *huge = bounds_image(e, q, cases[c].scale * k100, cases[c].infinite, w, h, &vs_huge);
        assert_int_equal(vs_small.clip_scale_log2, 0);
        assert_true(vs_huge.clip_scale_log2 < 0);
        assert_true(view_finite(&vs_huge));
        /* the triangle's area in pixels through the (scaled) double matrix */
        double sx[3], sy[3], area = 0, perimeter = 0;
        for (int v = 0; v < 3; ++v) {
            double P[4] = {q[3 * v] * (double)(cases[c].scale * k100),
                           q[3 * v + 1] * (double)(cases[c].scale * k100), 0, 1}, clip[4];
            for (int r = 0; r < 4; ++r) {
                clip[r] = 0;
                for (int j = 0; j < 4; ++j)
                    clip[r] += vs_huge.view_proj[4 * j + r] * P[j];
            }
            sx[v] = (clip[0] / clip[3] * 0.5 + 0.5) * w;
            sy[v] = (0.5 - clip[1] / clip[3] * 0.5) * h;
        }
        for (int v = 0; v < 3; ++v) {
            int u = (v + 1) % 3;
            area += (sx[v] * sy[u] - sx[u] * sy[v]) / 2;
            perimeter += hypot(sx[u] - sx[v], sy[u] - sy[v]);
        }
        area = fabs(area);
        int covered = 0;
        for (uint32_t p = 0; p < 3 * w * h; ++p) {
            covered += p % 3 == 0 && small[p] > 0;
            if (memcmp(&huge[p], &small[p], sizeof(float)))
                fail_msg("%ux%u, bounds %g: pixel %u ch %u = %a, at bounds %g %a", w, h,
                         (double)(cases[c].scale * k100), p / 3, p % 3, huge[p],
                         (double)cases[c].scale, small[p]);
        }
        printf("  %ux%u, bounds %g, %s viewer: view scaled by 2^%d, %d pixels lit (area %.1f), "
               "the same bits as at bounds %g\n",
               w, h, (double)(cases[c].scale * k100), cases[c].infinite ? "infinite" : "local",
               vs_huge.clip_scale_log2, covered, area, (double)cases[c].scale);
        /* it is framed: the pixels lit are the triangle's, to within its edges */
        assert_true(area > 50);
        assert_true(fabs(covered - area) <= perimeter / 2 + 1);
        free(small);
        free(huge);
    }
    /* local viewer, bounds 1e38: the eye does not fit float */
    glint_scene *s = bounds_scene(e, q, 1e38f, false);
    glint_frame *f;
    glint_frame_desc fd = {sizeof(glint_frame_desc), 64, 48};
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    test_env_clear(e);
    assert_int_equal(glint_render(e->ctx, s, NULL, f), GLINT_ERROR_INVALID_SCENE);
    assert_int_equal(e->errors, 1);
    assert_contains(e->last_error, "default camera for scene bounds [-1e+38, 1e+38]");
    assert_contains(e->last_error, "beyond float range");
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    /* any camera: non-finite view constants are an error, not a black image */
    s = bounds_scene(e, q, 1, true);
    float cam[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1};
    glint_camera_desc cd = GLINT_CAMERA_DESC_INIT;
    cd.transform = cam;
    assert_int_equal(glint_scene_set_camera(s, &cd), GLINT_OK);
    s->camera.yfov = NAN; /* what glint_scene_set_camera refuses */
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    test_env_clear(e);
    assert_int_equal(glint_render(e->ctx, s, NULL, f), GLINT_ERROR_INVALID_SCENE);
    assert_int_equal(e->errors, 1);
    assert_contains(e->last_error, "the camera's view-projection is not finite");
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* Screen triangles (pixels, on the 1/256 grid) drawn by glint against the
 * reference fill rule: every pixel's coverage count equals the number of
 * triangles ref_covers says own its centre. */
static void coverage_matches(test_env *e, const double *xy, uint32_t nt, float *cov, float *ref_cov)
{
    enum { W = 64, H = 64 };
    uint32_t mat;
    glint_scene *s = st_flat_scene(e, &mat);
    test_ortho_pixels(s, W, H);
    test_add_screen_tris(s, W, H, xy, nt, 0, mat, NULL);
    test_coverage(e, s, W, H, cov);
    glint_scene_destroy(s);
    int bad = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            int want = 0;
            for (uint32_t t = 0; t < nt; ++t) {
                const double X[3] = {xy[6 * t], xy[6 * t + 2], xy[6 * t + 4]};
                const double Y[3] = {xy[6 * t + 1], xy[6 * t + 3], xy[6 * t + 5]};
                want += ref_covers(X, Y, x, y);
            }
            if (ref_cov)
                ref_cov[y * W + x] = (float)want;
            if (cov[y * W + x] != want && bad++ < 5)
                print_error("pixel (%d, %d) covered %g times, the fill rule says %d\n", x, y,
                            cov[y * W + x], want);
        }
    assert_int_equal(bad, 0);
}

static double grid(test_rng *rng, double lo, double span) /* on the 1/256-pixel grid */
{
    return lo + floor(test_rng_unit(rng) * span * 256) / 256;
}

/* Sub-pixel triangles and slivers: a rasterizer that tests pixel centres in
 * float, or snaps by truncation, drops or doubles the centres near their
 * edges. glint's coverage is the exact fill rule on the snapped vertices:
 * sub-pixel triangles own exactly the centres inside them (edges through a
 * centre by the top-left rule), 400 random slivers (up to 60 pixels long,
 * 1/256 to 1/4 pixel wide) match the reference pixel for pixel, and a fan
 * of 64 slivers around a pixel centre owns it exactly once. */
void test_subpixel_and_slivers(void **state)
{
    test_env *e = *state;
    static float cov[64 * 64], ref[64 * 64];
    const double tiny[5][6] = {
        {20.4, 20.4, 20.6, 20.4, 20.5, 20.6},     /* holds the centre (20.5, 20.5) */
        {30.1, 30.1, 30.4, 30.1, 30.1, 30.4},     /* holds none */
        {10.5, 40.5, 10.75, 40.5, 10.5, 40.75},   /* corner on a centre: top and left edges */
        {40.25, 10.25, 40.5, 10.5, 40.25, 10.75}, /* a centre on its right edge */
        {50.5, 50.5, 50.5 + 1 / 256.0, 50.5, 50.5, 50.5 + 1 / 256.0}, /* one subpixel */
    };
    coverage_matches(e, &tiny[0][0], 5, cov, ref);
    assert_true(cov[20 * 64 + 20] == 1 && cov[40 * 64 + 10] == 1 && cov[50 * 64 + 50] == 1);
    assert_true(cov[10 * 64 + 40] == 0);
    enum { NS = 400 };
    double *xy = malloc(sizeof(double) * 6 * NS);
    assert_non_null(xy);
    test_rng rng = {4242};
    for (int t = 0; t < NS; ++t) { /* a long edge and a third vertex just off it */
        double x0 = grid(&rng, 2, 60), y0 = grid(&rng, 2, 60), x1 = grid(&rng, 2, 60),
               y1 = grid(&rng, 2, 60), u = grid(&rng, 0, 1), w = grid(&rng, 1 / 256.0, 0.25);
        double len = hypot(x1 - x0, y1 - y0) + 1e-9;
        xy[6 * t] = x0, xy[6 * t + 1] = y0, xy[6 * t + 2] = x1, xy[6 * t + 3] = y1;
        xy[6 * t + 4] = floor((x0 + u * (x1 - x0) - w * (y1 - y0) / len) * 256) / 256;
        xy[6 * t + 5] = floor((y0 + u * (y1 - y0) + w * (x1 - x0) / len) * 256) / 256;
    }
    coverage_matches(e, xy, NS, cov, NULL);
    free(xy);
    enum { NF = 64 };
    double fan[6 * NF];
    for (int t = 0; t < NF; ++t)
        for (int k = 0; k < 2; ++k) {
            double a = 2 * M_PI * (t + k) / NF;
            fan[6 * t + 2 + 2 * k] = floor((32.5 + 25 * cos(a)) * 256) / 256;
            fan[6 * t + 3 + 2 * k] = floor((32.5 + 25 * sin(a)) * 256) / 256;
            fan[6 * t] = 32.5, fan[6 * t + 1] = 32.5;
        }
    coverage_matches(e, fan, NF, cov, ref);
    for (int p = 0; p < 64 * 64; ++p)
        assert_true(cov[p] <= 1); /* no centre twice */
    assert_true(cov[32 * 64 + 32] == 1);
}

/* T-junctions: a vertex of two triangles on the edge of a third, where the
 * mesh does not share it. If the vertex lies exactly on that edge after
 * snapping, the three triangles still own each centre once; if it snaps
 * off the edge (here by 1/256 pixel, below), the sliver between is owned
 * by nobody: a crack, the geometry's, drawn exactly as the fill rule says
 * (the mesh must not have T-junctions; a renderer cannot close them). */
void test_t_junction(void **state)
{
    test_env *e = *state;
    static float cov[64 * 64], ref[64 * 64];
    const double off[2] = {0, 1 / 256.0};
    int holes[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        const double ty = 16.5 + off[k];
        /* long edge (4, 16.5)-(60, 16.5) through the centres of row 16 */
        const double xy[] = {4,    16.5, 60,   16.5, 32, 4,  /* above it */
                             4,    16.5, 32.5, ty,   32, 30, /* below, with the T vertex */
                             32.5, ty,   60,   16.5, 32, 30};
        coverage_matches(e, xy, 3, cov, ref);
        for (int x = 5; x < 60; ++x) /* the row the long edge runs along */
            holes[k] += cov[16 * 64 + x] == 0;
        for (int p = 0; p < 64 * 64; ++p)
            assert_true(cov[p] <= 1);
    }
    printf("  T-junction: %d uncovered centres on the edge when the T vertex is on it, %d when "
           "it snaps 1/256 pixel off\n",
           holes[0], holes[1]);
    assert_int_equal(holes[0], 0);
    assert_int_equal(holes[1], 55); /* x = 5..59: every centre strictly between */
}

/* Two coplanar overlapping triangles. Identical vertices give bit-identical
 * depths, and the strictly-greater depth test keeps the earlier one
 * everywhere (docs/pipeline.md; test_raster's test_depth_order has the
 * orthographic case). Different vertices on one tilted plane interpolate
 * depths that differ in the last float bits: which one shows is decided
 * pixel by pixel (z-fighting), deterministically (measured). */
void test_coplanar_overlap(void **state)
{
    test_env *e = *state;
    enum { W = 96, H = 96 };
    glint_camera_desc cam = GLINT_CAMERA_DESC_INIT;
    cam.yfov = 0.9f;
    cam.znear = 0.1f;
    cam.zfar = 100;
    /* two rectangles of the plane through o spanned by e1, e2 (seen
     * obliquely), overlapping in the middle: (u, v) corners in that basis */
    const double o[3] = {0.1, -0.2, -6}, e1[3] = {0.8, 0.36, -0.48}, e2[3] = {0, 0.8, 0.6};
    const double uv[2][4][2] = {{{-2.3, -2.1}, {0.9, -2.1}, {0.9, 1.7}, {-2.3, 1.7}},
                                {{-0.7, -1.6}, {2.2, -1.6}, {2.2, 2.3}, {-0.7, 2.3}}};
    float A[4][3], B[4][3];
    for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 3; ++c) {
            A[k][c] = (float)(o[c] + uv[0][k][0] * e1[c] + uv[0][k][1] * e2[c]);
            B[k][c] = (float)(o[c] + uv[1][k][0] * e1[c] + uv[1][k][1] * e2[c]);
        }
    float red[4][3], green[4][3];
    for (int k = 0; k < 4; ++k)
        red[k][0] = 1, red[k][1] = red[k][2] = 0, green[k][1] = 1, green[k][0] = green[k][2] = 0;
    uint8_t first[W * H * 3];
    for (int k = 0; k < 3; ++k) { /* identical twice; different; different again */
        uint32_t mat;
        glint_scene *s = st_flat_scene(e, &mat);
        assert_int_equal(glint_scene_set_camera(s, &cam), GLINT_OK);
        add_quad(s, mat, A, red);
        add_quad(s, mat, k == 0 ? A : B, green);
        glint_frame *f = test_render(e, s, W, H, NULL);
        const float *rgb = st_linear_image(f);
        static float cov[W * H];
        test_coverage(e, s, W, H, cov);
        int overlap = 0, later = 0;
        for (int p = 0; p < W * H; ++p)
            if (cov[p] == 2) {
                overlap++;
                later += rgb[3 * p + 1] > 0.5f;
            }
        glint_image im = GLINT_IMAGE_INIT;
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
        if (k == 1)
            memcpy(first, im.data, sizeof first);
        if (k == 2)
            assert_memory_equal(first, im.data, sizeof first); /* the same pixels win */
        if (k == 0)
            assert_int_equal(later, 0);
        else if (k == 1)
            printf("  coplanar, different vertices: the later triangle shows on %d of %d "
                   "overlapping pixels (%.1f%%)\n",
                   later, overlap, 100.0 * later / overlap);
        assert_true(overlap > 500);
        glint_frame_destroy(f);
        glint_scene_destroy(s);
    }
}

/* A camera inside a closed mesh: walls beside and behind the eye cross the
 * eye plane, and a naive projection folds them over the screen. glint
 * clips them, and each ray from the eye meets the closed surface once in
 * front of it: every pixel is covered exactly once, for a cube and a
 * sphere, in several orientations. */
void test_camera_inside_mesh(void **state)
{
    test_env *e = *state;
    enum { W = 80, H = 60 };
    static float cov[W * H];
    const float cube_p[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    const uint32_t cube_i[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                 2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3};
    for (int shape = 0; shape < 2; ++shape)
        for (int o = 0; o < 4; ++o) {
            uint32_t mat;
            glint_scene *s = st_flat_scene(e, &mat);
            if (shape == 0) {
                glint_mesh_desc m = GLINT_MESH_DESC_INIT;
                m.vertex_count = 8;
                m.positions = &cube_p[0][0];
                m.index_count = 36;
                m.indices = cube_i;
                m.material = mat;
                assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
            } else {
                st_uv_sphere(s, mat, 24, 12, NULL);
            }
            /* the eye off centre, turned by o x 50 degrees about a tilted axis */
            double a = o * 50 * M_PI / 180, ax[3] = {0.3, 1, 0.2}, l = sqrt(1.13);
            for (int i = 0; i < 3; ++i)
                ax[i] /= l;
            double c = cos(a), sn = sin(a), R[9];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    const double skew[9] = {0, ax[2], -ax[1], -ax[2], 0, ax[0], ax[1], -ax[0], 0};
                    R[j * 3 + i] =
                        (i == j ? c : 0) + (1 - c) * ax[i] * ax[j] + sn * skew[j * 3 + i];
                }
            float M[16] = {
                (float)R[0], (float)R[1], (float)R[2], 0, (float)R[3], (float)R[4], (float)R[5], 0,
                (float)R[6], (float)R[7], (float)R[8], 0, 0.2f,        -0.1f,       0.3f,        1};
            glint_camera_desc cam = GLINT_CAMERA_DESC_INIT;
            cam.transform = M;
            cam.yfov = 1.5f;
            cam.znear = 0.01f;
            assert_int_equal(glint_scene_set_camera(s, &cam), GLINT_OK);
            test_coverage(e, s, W, H, cov);
            int bad = 0;
            for (int p = 0; p < W * H; ++p)
                if (cov[p] != 1 && bad++ < 5)
                    print_error("%s, orientation %d: pixel (%d, %d) covered %g times\n",
                                shape ? "sphere" : "cube", o, p % W, p / W, cov[p]);
            assert_int_equal(bad, 0);
            glint_scene_destroy(s);
        }
}
