/* test_shadows.c: shadow maps (scene conventions, "Shadows";
 * docs/pipeline.md, "Shadows") against the float64 truth: a point is lit
 * by a casting light only if the segment to the light meets no opaque
 * triangle but its own (tests/reference.c, ref_lit).
 * - visibility, per pixel and Gouraud, for a directional, a spot and a
 *   point light (the cube's faces), hard taps and filtered: every pixel
 *   where glint's visibility differs from the exact one lies within
 *   (radius + 1.5) texels of an exact shadow edge;
 * - acne: an unoccluded plane tilted from 0 to 85 degrees to the light has
 *   no shadowed pixel, and has some with the bias off (the test can fail);
 * - peter-panning: the gap at a wall's foot is at most the bias plus a
 *   texel; light leaks: a slab thicker than the bias shadows all below it;
 * - glass casts nothing; the same bytes on every run, work-group size and
 *   lane width;
 * - a frame keeps the maps nothing changed for, with a fresh frame's bytes;
 * - the camera's programs draw the maps: the maps and bytes of their own;
 * - bad settings get clear errors; no shadow work where no light casts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"
#include "util.h"

enum { W = 240, H = 180 };

static uint32_t material(glint_scene *s, float kt)
{
    glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
    md.kd[0] = md.kd[1] = md.kd[2] = 0.8f;
    md.ks[0] = md.ks[1] = md.ks[2] = 0.2f;
    md.ns = 20;
    md.kt = kt;
    md.double_sided = 1;
    uint32_t m;
    assert_int_equal(glint_scene_add_material(s, &md, &m), GLINT_OK);
    return m;
}

/* An axis-aligned box [lo, hi] with outward normals (12 triangles). */
static void add_box(glint_scene *s, const float lo[3], const float hi[3], uint32_t m)
{
    float p[72], n[72];
    uint32_t idx[36];
    int v = 0;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int k = 0; k < 4; ++k) {
                float q[3];
                q[axis] = side ? hi[axis] : lo[axis];
                q[a] = uv[k][0] ? hi[a] : lo[a];
                q[b] = uv[k][1] ? hi[b] : lo[b];
                for (int c = 0; c < 3; ++c) {
                    p[3 * (v + k) + c] = q[c];
                    n[3 * (v + k) + c] = c == axis ? (side ? 1.0f : -1.0f) : 0.0f;
                }
            }
            const int f = (v / 4) * 6;
            /* wound to face out: e_a x e_b is +axis */
            const uint32_t out_hi[6] = {0, 1, 2, 0, 2, 3}, out_lo[6] = {0, 2, 1, 0, 3, 2};
            for (int k = 0; k < 6; ++k)
                idx[f + k] = (uint32_t)v + (side ? out_hi[k] : out_lo[k]);
            v += 4;
        }
    glint_mesh_desc mesh = GLINT_MESH_DESC_INIT;
    mesh.vertex_count = 24, mesh.positions = p, mesh.normals = n;
    mesh.index_count = 36, mesh.indices = idx, mesh.material = m;
    assert_int_equal(glint_scene_add_mesh(s, &mesh), GLINT_OK);
}

/* A quad from corner o along edges u and v (2 triangles, facing u x v),
 * normal nrm. */
static void add_quad(glint_scene *s, const float o[3], const float u[3], const float v[3],
                     const float nrm[3], uint32_t m)
{
    float p[12], n[12];
    for (int c = 0; c < 3; ++c) {
        p[c] = o[c], p[3 + c] = o[c] + u[c], p[6 + c] = o[c] + u[c] + v[c], p[9 + c] = o[c] + v[c];
        for (int k = 0; k < 4; ++k)
            n[3 * k + c] = nrm[c];
    }
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    glint_mesh_desc mesh = GLINT_MESH_DESC_INIT;
    mesh.vertex_count = 4, mesh.positions = p, mesh.normals = n;
    mesh.index_count = 6, mesh.indices = idx, mesh.material = m;
    assert_int_equal(glint_scene_add_mesh(s, &mesh), GLINT_OK);
}

static void look_from(glint_scene *s, const double eye[3], const double at[3])
{
    double f[3] = {at[0] - eye[0], at[1] - eye[1], at[2] - eye[2]}, l = 0;
    for (int c = 0; c < 3; ++c)
        l += f[c] * f[c];
    for (int c = 0; c < 3; ++c)
        f[c] /= sqrt(l);
    double x[3] = {-f[2], 0, f[0]}; /* up = +Y: x = f x up */
    l = sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= l, x[2] /= l;
    const double y[3] = {-f[1] * x[2] + f[2] * x[1], -f[2] * x[0] + f[0] * x[2],
                         -f[0] * x[1] + f[1] * x[0]}; /* (-f) x x */
    const float cam[16] = {(float)x[0],    (float)x[1],    (float)x[2],    0,
                           (float)y[0],    (float)y[1],    (float)y[2],    0,
                           (float)-f[0],   (float)-f[1],   (float)-f[2],   0,
                           (float)eye[0],  (float)eye[1],  (float)eye[2],  1};
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.transform = cam;
    c.yfov = 0.9f;
    c.znear = 0.1f;
    c.zfar = 100;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
}

/* A scene of a floor of 2 triangles (10 x 10 at y = 0, facing up) in the
 * opaque material *m. */
static glint_scene *floor_scene(test_env *e, uint32_t *m)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    *m = material(s, 0);
    const float o[3] = {-5, 0, -5}, u[3] = {0, 0, 10}, v[3] = {10, 0, 0}, up[3] = {0, 1, 0};
    add_quad(s, o, u, v, up, *m);
    return s;
}

/* The floor, a floating box and a pillar standing on it, under one casting
 * light of the given type, ambient 0. */
static glint_scene *occluder_scene(test_env *e, glint_light_type type)
{
    uint32_t m;
    glint_scene *s = floor_scene(e, &m);
    const float blo[3] = {-1.2f, 1.2f, -0.6f}, bhi[3] = {0.2f, 1.8f, 0.8f};
    add_box(s, blo, bhi, m);
    const float plo[3] = {1.5f, 0, -1.5f}, phi[3] = {1.9f, 2.0f, -1.1f};
    add_box(s, plo, phi, m);
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = type;
    l.intensity = type == GLINT_LIGHT_TYPE_DIRECTIONAL ? 1.0f : 30.0f;
    l.shadows = 1;
    const float pos[3] = {-1.0f, 5.0f, 1.5f}, dir[3] = {0.35f, -1.0f, -0.25f};
    memcpy(l.position, pos, sizeof pos);
    memcpy(l.direction, dir, sizeof dir);
    l.outer_cone = 0.75f;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    look_from(s, (const double[3]){0.5, 7.0, 8.0}, (const double[3]){0, 0.3, 0});
    return s;
}

static const float *linear_of(glint_frame *f)
{
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    return im.data;
}

/* The world size of a texel of record r at P (its face by P's direction). */
static double texel_at(const glint_gpu_shadow *r, const double P[3])
{
    if (r->ortho)
        return r->texel;
    const double d[3] = {P[0] - r->pos[0], P[1] - r->pos[1], P[2] - r->pos[2]};
    uint32_t f = 0;
    if (r->faces == GLINT_SHADOW_FACES) {
        const double ax = fabs(d[0]), ay = fabs(d[1]), az = fabs(d[2]);
        f = ax >= ay && ax >= az ? (d[0] < 0 ? 1 : 0) : ay >= az ? (d[1] < 0 ? 3 : 2) : (d[2] < 0 ? 5 : 4);
    }
    const float *m = r->m[f];
    return r->texel * (m[3] * P[0] + m[7] * P[1] + m[11] * P[2] + m[15]);
}

/* Does the exact visibility change within a disc of radius rad around P
 * in the plane across the light's direction (a shadow edge nearby)? */
static int near_edge(const glint_scene *s, const glint_gpu_light *l, const double P[3],
                     uint32_t tri, double rad, int lit)
{
    double L[3];
    if (l->type == GLINT_L_DIRECTIONAL)
        L[0] = l->p[0], L[1] = l->p[1], L[2] = l->p[2];
    else
        L[0] = l->p[0] - P[0], L[1] = l->p[1] - P[1], L[2] = l->p[2] - P[2];
    double ll = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
    for (int c = 0; c < 3; ++c)
        L[c] /= ll;
    double a[3] = {fabs(L[0]) < 0.9 ? 1 : 0, fabs(L[0]) < 0.9 ? 0 : 1, 0}, b[3];
    const double d = a[0] * L[0] + a[1] * L[1] + a[2] * L[2];
    for (int c = 0; c < 3; ++c)
        a[c] -= d * L[c];
    ll = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int c = 0; c < 3; ++c)
        a[c] /= ll;
    b[0] = L[1] * a[2] - L[2] * a[1], b[1] = L[2] * a[0] - L[0] * a[2], b[2] = L[0] * a[1] - L[1] * a[0];
    for (int i = -4; i <= 4; ++i)
        for (int j = -4; j <= 4; ++j) {
            const double du = rad * i / 4, dv = rad * j / 4;
            if (du * du + dv * dv > rad * rad * 1.0001)
                continue;
            const double Q[3] = {P[0] + du * a[0] + dv * b[0], P[1] + du * a[1] + dv * b[1],
                                 P[2] + du * a[2] + dv * b[2]};
            if (ref_lit(s, l, Q, tri) != lit)
                return 1;
        }
    return 0;
}

typedef struct vis_report {
    size_t lit_pixels, checked, wrong, wrong_off_edge;
} vis_report;

/* glint's visibility (the shadowed render over the unshadowed one) against
 * the exact one at every pixel whose surface the light reaches. */
static vis_report compare_visibility(test_env *e, glint_scene *s, glint_shading shading,
                                     int32_t filter, uint32_t res)
{
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shading = shading;
    rd.shadow_resolution = res;
    rd.shadow_filter = filter;
    glint_frame *fs = test_render(e, s, W, H, &rd);
    /* the light unshadowed, per pixel: a Gouraud frame lights its casting
     * lights per pixel (the scene has no other light and no ambient) */
    rd.shadows = GLINT_SHADOWS_NONE;
    rd.shading = GLINT_SHADING_PHONG;
    glint_frame *fn = test_render(e, s, W, H, &rd);
    assert_int_equal(test_stats(fs).shadow_lights, 1);
    assert_int_equal(test_stats(fn).shadow_lights, 0);
    const glint_gpu_shadow rec = fs->shadows.records[0];
    const float *lit = linear_of(fs), *all = linear_of(fn);
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, W, H, &vs), GLINT_OK);
    ref_frame rf;
    ref_frame_init(&rf, s, &vs, W, H);
    const uint32_t r = filter < 0 ? 0 : filter == 0 ? 1 : (uint32_t)filter;
    vis_report rep = {0, 0, 0, 0};
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            double P[3], N[3], margin;
            uint32_t tri;
            const size_t p = 3 * ((size_t)y * W + x);
            if (!ref_surface(&rf, x, y, P, N, &tri, &margin) || margin < 1e-3 ||
                !(all[p] > 1e-3f))
                continue; /* background, a silhouette, or the light's term is 0 */
            rep.checked++;
            const double v = lit[p] / all[p];
            const int exact = ref_lit(s, &s->lights[0], P, tri);
            rep.lit_pixels += exact;
            /* hard taps: 0 or 1; filtered: in between near an edge only */
            const int wrong = exact ? v < 0.999 : v > 0.001;
            if (!wrong)
                continue;
            rep.wrong++;
            if (!near_edge(s, &s->lights[0], P, tri, (r + 1.5) * texel_at(&rec, P), exact)) {
                if (rep.wrong_off_edge++ < 5)
                    printf("    pixel (%u,%u): visibility %.3f, exact %d, not near an edge\n", x,
                           y, v, exact);
            }
        }
    ref_frame_free(&rf);
    glint_frame_destroy(fs);
    glint_frame_destroy(fn);
    return rep;
}

static void test_visibility(void **state)
{
    test_env *e = *state;
    const struct {
        glint_light_type type;
        const char *name;
    } lights[] = {{GLINT_LIGHT_TYPE_DIRECTIONAL, "directional"},
                  {GLINT_LIGHT_TYPE_SPOT, "spot"},
                  {GLINT_LIGHT_TYPE_POINT, "point (cube)"}};
    for (size_t k = 0; k < sizeof lights / sizeof lights[0]; ++k) {
        glint_scene *s = occluder_scene(e, lights[k].type);
        for (int mode = 0; mode < 6; ++mode) { /* adaptive: the casting light per pixel too */
            const glint_shading sh = (glint_shading)(mode % 3);
            const int32_t filter = mode >= 3 ? 0 : -1; /* the default radius 1, or hard */
            const vis_report r = compare_visibility(e, s, sh, filter, 512);
            printf("  %-13s %-8s %-6s %zu pixels, %zu lit, %zu (%.2f%%) differ from exact, all "
                   "near an edge: %s\n",
                   lights[k].name,
                   sh == GLINT_SHADING_PHONG ? "phong" : sh == GLINT_SHADING_ADAPTIVE ? "adaptive"
                                                                                      : "gouraud",
                   filter < 0 ? "hard" : "pcf r1", r.checked, r.lit_pixels, r.wrong,
                   100.0 * r.wrong / (double)r.checked, r.wrong_off_edge ? "NO" : "yes");
            assert_true(r.checked > W * H / 3);
            assert_true(r.lit_pixels > r.checked / 4 && r.lit_pixels < r.checked); /* shadows */
            assert_int_equal(r.wrong_off_edge, 0);
        }
        glint_scene_destroy(s);
    }
}

/* A plane through the origin tilted by a from facing the (directional)
 * light, nothing above it: no pixel may be shadowed. */
static glint_scene *tilted_scene(test_env *e, double a)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    const uint32_t m = material(s, 0);
    /* the light comes straight down; the plane's normal leans by a about Z */
    const float n[3] = {(float)sin(a), (float)cos(a), 0};
    const float u[3] = {(float)(8 * cos(a)), (float)(-8 * sin(a)), 0}, v[3] = {0, 0, 8};
    const float o[3] = {-u[0] / 2, -u[1] / 2, -4};
    add_quad(s, o, v, u, n, m); /* facing v x u: up */
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    l.direction[1] = -1;
    l.intensity = 1;
    l.shadows = 1;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    look_from(s, (const double[3]){0.5, 7.0, 8.0}, (const double[3]){0, 0.3, 0});
    return s;
}

static size_t shadowed_pixels(test_env *e, glint_scene *s, float bias, int32_t filter)
{
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shadow_bias = bias;
    rd.shadow_filter = filter;
    rd.shadow_resolution = 512;
    glint_frame *fs = test_render(e, s, W, H, &rd);
    rd.shadows = GLINT_SHADOWS_NONE;
    rd.shading = GLINT_SHADING_PHONG; /* as the Gouraud frame lights its casting light */
    glint_frame *fn = test_render(e, s, W, H, &rd);
    const float *lit = linear_of(fs), *all = linear_of(fn);
    size_t n = 0, on = 0;
    for (size_t p = 0; p < (size_t)W * H; ++p) {
        n += all[3 * p] > 1e-4f && lit[3 * p] < 0.999f * all[3 * p];
        on += all[3 * p] > 1e-4f;
    }
    if (on <= (size_t)W * H / 16)
        fail_msg("only %zu pixels of the plane are seen lit", on); /* the plane is seen, and lit */
    glint_frame_destroy(fs);
    glint_frame_destroy(fn);
    return n;
}

static void test_acne(void **state)
{
    test_env *e = *state;
    size_t without_bias = 0;
    for (int deg = 0; deg <= 85; deg += 5) {
        glint_scene *s = tilted_scene(e, deg * M_PI / 180);
        const size_t hard = shadowed_pixels(e, s, 0, -1), pcf = shadowed_pixels(e, s, 0, 2);
        if (hard || pcf)
            fail_msg("a plane tilted %d degrees: %zu (hard) and %zu (radius 2) pixels shadowed",
                     deg, hard, pcf);
        if (deg == 60)
            without_bias = shadowed_pixels(e, s, -1, -1);
        glint_scene_destroy(s);
    }
    printf("  0 to 85 degrees: no acne; without the bias, %zu pixels at 60 degrees\n",
           without_bias);
    assert_true(without_bias > 100); /* the bias is what keeps the plane lit */
}

/* A thin wall standing on the floor, the light low behind it: the shadow
 * must start at the wall's foot (peter-panning at most the bias plus a
 * texel), and the wall, thicker than the bias, lets no light through. */
static void test_contact_and_leaks(void **state)
{
    test_env *e = *state;
    uint32_t m;
    glint_scene *s = floor_scene(e, &m);
    const float wlo[3] = {-0.05f, 0, -3}, whi[3] = {0.05f, 1.5f, 3};
    add_box(s, wlo, whi, m); /* the wall, along Z at x = 0 */
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    const float dir[3] = {-1.0f, -0.6f, 0}; /* from +x, low: the shadow falls to -x */
    memcpy(l.direction, dir, sizeof dir);
    l.intensity = 1;
    l.shadows = 1;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    look_from(s, (const double[3]){0, 9.0, 0.01}, (const double[3]){0, 0, 0});
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shadow_resolution = 512;
    rd.shadow_filter = -1;
    glint_frame *f = test_render(e, s, W, H, &rd);
    const float *lit = linear_of(f);
    const glint_gpu_shadow rec = f->shadows.records[0];
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, W, H, &vs), GLINT_OK);
    ref_frame rf;
    ref_frame_init(&rf, s, &vs, W, H);
    /* around the middle rows: floor points the exact test shadows but glint
     * lights: at the wall's foot that is the gap; anywhere else, away from
     * the shadow's far edge, a leak */
    double gap = 0;
    size_t leaks = 0, shadowed = 0;
    for (uint32_t y = H / 2 - 10; y <= H / 2 + 10; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            double P[3], N[3], margin;
            uint32_t tri;
            if (!ref_surface(&rf, x, y, P, N, &tri, &margin) || N[1] < 0.99 || P[1] != 0 ||
                fabs(P[2]) > 2.5)
                continue; /* the floor beside the wall only */
            const size_t p = 3 * ((size_t)y * W + x);
            const int exact = ref_lit(s, &s->lights[0], P, tri);
            const int glint_lit = lit[p] > 1e-4f;
            shadowed += !exact;
            if (!exact && glint_lit) {
                if (-P[0] - 0.05 < 0.5)
                    gap = fmax(gap, -P[0] - 0.05);
                else if (!near_edge(s, &s->lights[0], P, tri, 1.5 * rec.texel, exact))
                    leaks++;
            }
        }
    /* the floor's slope to the light: cos = N.L */
    const double c = 0.6 / sqrt(1.36), tn = sqrt(1 - c * c) / c, t = rec.texel;
    const double bias = rec.bias * t * (1 + (rec.radius + 1) * fmin(tn, GLINT_SHADOW_TAN_MAX));
    printf("  contact: lit gap at the wall's foot %.4f world units (texel %.4f, bias %.4f); %zu of "
           "%zu shadowed floor pixels leak\n",
           gap, t, bias, leaks, shadowed);
    assert_true(shadowed > 500);
    assert_true(gap <= bias + t);
    assert_int_equal(leaks, 0);
    ref_frame_free(&rf);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* Glass casts no shadow: a transmissive slab between the spot light and
 * the floor changes no pixel where it is not itself seen (where the
 * unshadowed renders agree); the same slab opaque shadows them (so the
 * test can fail). */
static void test_glass_casts_none(void **state)
{
    test_env *e = *state;
    glint_scene *sc[3];
    for (int k = 0; k < 3; ++k) {
        sc[k] = occluder_scene(e, GLINT_LIGHT_TYPE_SPOT);
        if (k) { /* a slab just below the light */
            const float lo[3] = {-3.0f, 4.6f, -1.5f}, hi[3] = {1.0f, 4.7f, 4.5f};
            add_box(sc[k], lo, hi, material(sc[k], k == 1 ? 0.7f : 0));
        }
    }
    uint8_t *img[3][2];
    for (int k = 0; k < 3; ++k)
        for (int sh = 0; sh < 2; ++sh) {
            glint_render_desc rd = GLINT_RENDER_DESC_INIT;
            rd.shadow_resolution = 512;
            rd.shading = GLINT_SHADING_PHONG; /* the casting light per pixel either way */
            rd.shadows = sh ? GLINT_SHADOWS_SCENE : GLINT_SHADOWS_NONE;
            glint_frame *f = test_render(e, sc[k], W, H, &rd);
            img[k][sh] = test_rgb8_copy(f);
            glint_frame_destroy(f);
        }
    size_t unseen = 0, glass = 0, opaque = 0;
    for (size_t p = 0; p < (size_t)W * H; ++p) {
        if (memcmp(&img[1][0][3 * p], &img[0][0][3 * p], 3) ||
            memcmp(&img[2][0][3 * p], &img[0][0][3 * p], 3))
            continue; /* a slab is seen there (or its unshadowed light differs) */
        unseen++;
        glass += memcmp(&img[1][1][3 * p], &img[0][1][3 * p], 3) != 0;
        opaque += memcmp(&img[2][1][3 * p], &img[0][1][3 * p], 3) != 0;
    }
    printf("  a slab between the spot and the floor, where it is not seen (%zu pixels): glass "
           "changes %zu, opaque %zu\n",
           unseen, glass, opaque);
    assert_true(unseen > (size_t)W * H / 4);
    assert_int_equal(glass, 0);
    assert_true(opaque > 1000);
    for (int k = 0; k < 3; ++k) {
        free(img[k][0]);
        free(img[k][1]);
        glint_scene_destroy(sc[k]);
    }
}

static void test_deterministic(void **state)
{
    test_env *e = *state;
    glint_scene *s = occluder_scene(e, GLINT_LIGHT_TYPE_POINT);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shadow_resolution = 256;
    glint_frame *f0 = test_render(e, s, W, H, &rd);
    uint8_t *ref = test_rgb8_copy(f0);
    glint_image im = GLINT_IMAGE_INIT;
    const uint32_t sizes[] = {0, 1, 2, 8, 16};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; ++k) {
        rd.local_size = sizes[k];
        glint_frame *f = test_render(e, s, W, H, &rd);
        assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
        assert_memory_equal(im.data, ref, (size_t)W * H * 3);
        glint_frame_destroy(f);
    }
    free(ref);
    glint_frame_destroy(f0);
    glint_scene_destroy(s);
}

static size_t programs_with(const glint_context *ctx, glint_program_kind kind, const char *opt)
{
    size_t n = 0;
    for (uint32_t i = 0; i < ctx->num_programs; ++i)
        n += ctx->programs[i]->kind == kind && (!opt || strstr(ctx->programs[i]->options, opt));
    return n;
}

/* The same bytes at 8 and 16 lanes (docs/pipeline.md, "Lanes"): Gouraud
 * with the casting lights' pass (its vertex stage at the width asked for),
 * per-pixel shading (its shade program at that width: the point light's
 * cube faces gathered per lane) and adaptive shading, at a size whose last
 * 16-pixel block holds 11 pixels (63 x 37 = 2331 = 145 x 16 + 11: both of
 * its halves partly stored) and at W x H; only per-pixel shading builds
 * the shade program at 16. */
static void test_lanes(void **state)
{
    test_env *e = *state;
    glint_scene *s = occluder_scene(e, GLINT_LIGHT_TYPE_POINT);
    /* nearer, so that the floor reaches the image's last pixels */
    look_from(s, (const double[3]){0.5, 3.5, 4.0}, (const double[3]){0, 0.5, 0});
    const glint_shading modes[] = {GLINT_SHADING_GOURAUD, GLINT_SHADING_PHONG,
                                   GLINT_SHADING_ADAPTIVE};
    const uint32_t sizes[2][2] = {{63, 37}, {W, H}};
    for (size_t m = 0; m < sizeof modes / sizeof modes[0]; ++m)
        for (int z = 0; z < 2; ++z) {
            const uint32_t w = sizes[z][0], h = sizes[z][1];
            uint8_t *img[2];
            for (int k = 0; k < 2; ++k) {
                glint_render_desc rd = GLINT_RENDER_DESC_INIT;
                rd.shadow_resolution = 256;
                rd.shading = modes[m];
                rd.lanes = k ? 16 : 8;
                glint_frame *f = test_render(e, s, w, h, &rd);
                glint_render_stats st = GLINT_RENDER_STATS_INIT;
                assert_int_equal(glint_frame_get_stats(f, &st), GLINT_OK);
                assert_int_equal(st.lanes, rd.lanes);
                assert_int_equal(st.shadow_lights, 1);
                img[k] = test_rgb8_copy(f);
                glint_frame_destroy(f);
            }
            if (memcmp(img[0], img[1], (size_t)w * h * 3))
                fail_msg("shading %d at %u x %u: 8 and 16 lanes differ", (int)modes[m], w, h);
            free(img[0]);
            free(img[1]);
        }
    assert_int_equal(programs_with(e->ctx, GLINT_PROGRAM_SHADE, "-DGLINT_SHADE_PASS=1 "
                                                                "-DGLINT_LANES=16"),
                     1);
    assert_int_equal(programs_with(e->ctx, GLINT_PROGRAM_SHADE, "-DGLINT_SHADE_PASS=0 "
                                                                "-DGLINT_LANES=16"),
                     0);
    glint_scene_destroy(s);
}

/* The camera's programs draw the maps (in a map's view the vertex kernel
 * transforms alone and the raster writes depth alone): for each kind of
 * light, Gouraud and per pixel, the same maps and the same bytes as the
 * programs of their own draw, and the render builds no program for the
 * maps. The point light's cube faces cut the floor at their near planes:
 * the shared raster keeps the clip path the camera's view alone would
 * leave out. */
static void test_maps_share_programs(void **state)
{
    test_env *e = *state;
    const glint_light_type types[] = {GLINT_LIGHT_TYPE_DIRECTIONAL, GLINT_LIGHT_TYPE_SPOT,
                                      GLINT_LIGHT_TYPE_POINT};
    const glint_shading shadings[] = {GLINT_SHADING_GOURAUD, GLINT_SHADING_PHONG};
    glint_kernel_features apart = {0};
    apart.maps_apart = true;
    for (size_t t = 0; t < 3; ++t)
        for (size_t k = 0; k < 2; ++k) {
            glint_scene *s = occluder_scene(e, types[t]);
            glint_render_desc rd = GLINT_RENDER_DESC_INIT;
            rd.shadow_resolution = 256;
            rd.shadow_filter = -1; /* hard taps: a texel's change shows */
            rd.shading = shadings[k];
            glint__programs_release(e->ctx); /* what this render builds, alone */
            glint_frame *a = test_render(e, s, W, H, &rd);
            assert_int_equal(programs_with(e->ctx, GLINT_PROGRAM_VERTEX, NULL), 0);
            assert_int_equal(programs_with(e->ctx, GLINT_PROGRAM_SHADE, NULL), 1);
            assert_int_equal(programs_with(e->ctx, GLINT_PROGRAM_RASTER, NULL), 1);
            assert_int_equal(e->ctx->num_programs, 2);
            if (types[t] == GLINT_LIGHT_TYPE_POINT) {
                glint_view_setup vs;
                assert_int_equal(glint__view_setup(s, W, H, &vs), GLINT_OK);
                assert_true(glint__view_needs_no_clip(&vs.view, s));
                assert_int_equal(programs_with(e->ctx, GLINT_PROGRAM_RASTER, "GLINT_CLIP=1"), 1);
            }
            glint_frame *b = test_render_with(e, s, W, H, &rd, &apart);
            assert_int_equal(programs_with(e->ctx, GLINT_PROGRAM_RASTER, "GLINT_DEPTH_ONLY=1"), 1);
            const size_t bytes = a->shadows.maps_bytes;
            assert_int_equal(b->shadows.maps_bytes, bytes);
            float *ma = malloc(bytes), *mb = malloc(bytes);
            assert_non_null(ma);
            assert_non_null(mb);
            assert_int_equal(clEnqueueReadBuffer(e->ctx->queue, a->shadows.d_maps, CL_TRUE, 0,
                                                 bytes, ma, 0, NULL, NULL),
                             CL_SUCCESS);
            assert_int_equal(clEnqueueReadBuffer(e->ctx->queue, b->shadows.d_maps, CL_TRUE, 0,
                                                 bytes, mb, 0, NULL, NULL),
                             CL_SUCCESS);
            size_t drawn = 0;
            for (size_t i = 0; i < bytes / sizeof(float); ++i)
                drawn += ma[i] > 0.0f;
            assert_true(drawn > bytes / sizeof(float) / 8); /* the maps hold the scene */
            assert_memory_equal(ma, mb, bytes);
            uint8_t *ia = test_rgb8_copy(a), *ib = test_rgb8_copy(b);
            assert_memory_equal(ia, ib, (size_t)W * H * 3);
            free(ma);
            free(mb);
            free(ia);
            free(ib);
            glint_frame_destroy(a);
            glint_frame_destroy(b);
            glint_scene_destroy(s);
        }
}

/* A shadowed Gouraud frame's vertex stage runs in the shade program (8
 * lanes) but where the scene has GLINT_CLASS_COPIES_LIGHTS lights or more
 * (and work enough for the automatic width, GLINT_WIDE_EVALS): then in a
 * vertex program at the device's width; the same bytes. */
static void test_many_lights_vertex_width(void **state)
{
    test_env *e = *state;
    glint_scene *s = occluder_scene(e, GLINT_LIGHT_TYPE_SPOT);
    { /* a 200 x 200 vertex grid under the floor, hidden from the camera: vertices
       * enough that 64 lights reach GLINT_WIDE_EVALS */
        enum { G = 200 };
        float *p = malloc(sizeof(float) * 3 * G * G);
        uint32_t *idx = malloc(sizeof(uint32_t) * 6 * (G - 1) * (G - 1));
        assert_non_null(p);
        assert_non_null(idx);
        for (int j = 0; j < G; ++j)
            for (int i = 0; i < G; ++i) {
                float *q = &p[3 * (j * G + i)];
                q[0] = -4.0f + 8.0f * (float)i / (G - 1), q[1] = -2.0f;
                q[2] = -4.0f + 8.0f * (float)j / (G - 1);
            }
        size_t n = 0;
        for (uint32_t j = 0; j + 1 < G; ++j)
            for (uint32_t i = 0; i + 1 < G; ++i) {
                const uint32_t a = j * G + i;
                const uint32_t t[6] = {a, a + G, a + 1, a + 1, a + G, a + G + 1};
                memcpy(&idx[n], t, sizeof t);
                n += 6;
            }
        glint_mesh_desc mesh = GLINT_MESH_DESC_INIT;
        mesh.vertex_count = G * G, mesh.positions = p;
        mesh.index_count = (uint32_t)n, mesh.indices = idx, mesh.material = 0;
        assert_int_equal(glint_scene_add_mesh(s, &mesh), GLINT_OK);
        free(p);
        free(idx);
    }
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shadow_resolution = 256;
    for (int many = 0; many < 2; ++many) {
        if (many) /* dim point lights around the scene, none casting */
            for (uint32_t i = 0; s->nl < GLINT_CLASS_COPIES_LIGHTS; ++i) {
                glint_light_desc l = GLINT_LIGHT_DESC_INIT;
                l.type = GLINT_LIGHT_TYPE_POINT;
                l.intensity = 0.05f;
                l.position[0] = -4.0f + (float)(i % 8), l.position[1] = 2.0f + (float)(i / 8 % 2);
                l.position[2] = -4.0f + (float)(i / 16);
                assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
            }
        /* the scene's work takes the device's width (16 on an AVX-512 CPU) */
        assert_int_equal(glint__auto_lanes(s, false), many ? e->ctx->lanes : 8);
        uint8_t *img[2];
        for (int k = 0; k < 2; ++k) {
            rd.lanes = k ? 8 : 0; /* the default, then 8 */
            glint_frame *f = test_render(e, s, 63, 37, &rd);
            glint_render_stats st = GLINT_RENDER_STATS_INIT;
            assert_int_equal(glint_frame_get_stats(f, &st), GLINT_OK);
            assert_int_equal(st.shadow_lights, 1);
            assert_int_equal(st.lanes, k ? 8 : many ? glint__auto_lanes(s, false) : 8);
            img[k] = test_rgb8_copy(f);
            glint_frame_destroy(f);
        }
        assert_memory_equal(img[0], img[1], 63 * 37 * 3);
        free(img[0]);
        free(img[1]);
    }
    glint_scene_destroy(s);
}

/* Renders s into f with rd: the maps it drew must be drawn, and the image
 * must be the bytes of a fresh frame's render (which draws every map). */
static void render_kept(test_env *e, glint_scene *s, const glint_render_desc *rd, glint_frame *f,
                        uint32_t drawn)
{
    assert_int_equal(glint_render(e->ctx, s, rd, f), GLINT_OK);
    const glint_render_stats st = test_stats(f);
    assert_int_equal(st.shadow_maps_drawn, drawn);
    assert_true(drawn ? st.shadow_ms > 0 : st.shadow_ms == 0);
    glint_frame *fresh = test_render(e, s, W, H, rd);
    assert_int_equal(test_stats(fresh).shadow_maps_drawn, test_stats(fresh).shadow_maps);
    uint8_t *a = test_rgb8_copy(f), *b = test_rgb8_copy(fresh);
    assert_memory_equal(a, b, (size_t)W * H * 3);
    free(a);
    free(b);
    glint_frame_destroy(fresh);
}

/* A frame keeps its maps while nothing they depend on changed (the scene's
 * generation, the resolution, each face's view), draws again the faces
 * that did change, and gives the bytes of a fresh frame either way. */
static void test_kept_maps(void **state)
{
    test_env *e = *state, *env = e; /* assert_error's name */
    glint_scene *s = occluder_scene(e, GLINT_LIGHT_TYPE_POINT), *t;
    glint_light_desc l = GLINT_LIGHT_DESC_INIT; /* a directional light that casts with all */
    l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    l.intensity = 0.5f;
    l.direction[0] = -0.3f, l.direction[1] = -1.0f, l.direction[2] = 0.2f;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    glint_frame *f;
    glint_frame_desc fd = {sizeof(glint_frame_desc), W, H};
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shadow_resolution = 256;
    rd.shadows = GLINT_SHADOWS_ALL; /* the point light's cube and the directional map */
    render_kept(e, s, &rd, f, 7);
    render_kept(e, s, &rd, f, 0); /* nothing changed */
    rd.shadow_redraw = 1;
    render_kept(e, s, &rd, f, 7);
    rd.shadow_redraw = 0;
    rd.shadows = GLINT_SHADOWS_SCENE; /* the cube alone: kept */
    render_kept(e, s, &rd, f, 0);
    rd.shadows = GLINT_SHADOWS_ALL; /* the cube kept, the directional map drawn again */
    render_kept(e, s, &rd, f, 1);
    rd.shadows = GLINT_SHADOWS_NONE; /* no map used: they stay */
    render_kept(e, s, &rd, f, 0);
    rd.shadows = GLINT_SHADOWS_ALL;
    render_kept(e, s, &rd, f, 0);
    rd.shadow_filter = 3; /* wider faces */
    render_kept(e, s, &rd, f, 7);
    rd.shadow_resolution = 512;
    render_kept(e, s, &rd, f, 7);
    /* a change to the scene: a new box (it casts), then the camera */
    const float lo[3] = {-3.0f, 0.0f, 1.0f}, hi[3] = {-2.5f, 1.5f, 1.5f};
    add_box(s, lo, hi, 0);
    render_kept(e, s, &rd, f, 7);
    look_from(s, (const double[3]){1.5, 6.0, 8.0}, (const double[3]){0, 0.3, 0});
    render_kept(e, s, &rd, f, 7);
    /* another scene in the same frame, then the first again */
    t = occluder_scene(e, GLINT_LIGHT_TYPE_POINT);
    assert_int_equal(glint_scene_add_light(t, &l), GLINT_OK);
    render_kept(e, t, &rd, f, 7);
    render_kept(e, s, &rd, f, 7);
    render_kept(e, s, &rd, f, 0);
    rd.shadow_redraw = 2;
    assert_error(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT,
                 "shadow_redraw 2");
    glint_frame_destroy(f);
    glint_scene_destroy(t);
    glint_scene_destroy(s);
}

static void test_settings_and_errors(void **state)
{
    test_env *e = *state, *env = e; /* assert_error's name */
    glint_scene *s = occluder_scene(e, GLINT_LIGHT_TYPE_DIRECTIONAL);
    glint_frame *f;
    glint_frame_desc fd = {sizeof(glint_frame_desc), W, H};
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shadow_resolution = 100;
    assert_error(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT,
                 "shadow resolution 100: a multiple of 32 up to 8192");
    rd.shadow_resolution = 16384;
    assert_error(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT,
                 "shadow resolution 16384");
    rd = (glint_render_desc)GLINT_RENDER_DESC_INIT;
    rd.shadow_filter = 17;
    assert_error(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT,
                 "shadow filter radius 17");
    rd = (glint_render_desc)GLINT_RENDER_DESC_INIT;
    rd.shadow_bias = NAN;
    assert_error(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT,
                 "shadow bias nan is not finite");
    rd = (glint_render_desc)GLINT_RENDER_DESC_INIT;
    rd.shadows = (glint_shadows)7;
    assert_error(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_INVALID_ARGUMENT, "unknown shadows 7");
    assert_false(f->rendered); /* nothing drawn half-way */
    /* more casting lights than a render may shadow */
    glint_scene *many;
    assert_int_equal(glint_scene_create(e->ctx, &many), GLINT_OK);
    const uint32_t m = material(many, 0);
    const float lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    add_box(many, lo, hi, m);
    for (int i = 0; i < GLINT_MAX_SHADOW_LIGHTS + 1; ++i) {
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = GLINT_LIGHT_TYPE_POINT;
        l.position[0] = (float)i, l.position[1] = 5, l.intensity = 1;
        assert_int_equal(glint_scene_add_light(many, &l), GLINT_OK);
    }
    rd = (glint_render_desc)GLINT_RENDER_DESC_INIT;
    assert_int_equal(glint_render(e->ctx, many, &rd, f), GLINT_OK); /* none marked */
    assert_int_equal(test_stats(f).shadow_lights, 0);
    assert_null(f->shadows.d_maps); /* no shadow work where no light casts */
    char opts[1024];
    assert_int_equal(glint_scene_get_kernel_options(many, &rd, opts, sizeof opts), GLINT_OK);
    rd.shadows = GLINT_SHADOWS_ALL;
    assert_error(glint_render(e->ctx, many, &rd, f), GLINT_ERROR_TOO_LARGE,
                 "17 lights cast shadows: at most 16 per render");
    /* more texels than the lookups' 32-bit signed indices reach: 6 cubes
     * at 8192 (5 fit) */
    glint_scene *cubes;
    assert_int_equal(glint_scene_create(e->ctx, &cubes), GLINT_OK);
    add_box(cubes, lo, hi, material(cubes, 0));
    for (int i = 0; i < 6; ++i) {
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = GLINT_LIGHT_TYPE_POINT;
        l.position[0] = (float)i, l.position[1] = 5, l.intensity = 1, l.shadows = i < 5;
        assert_int_equal(glint_scene_add_light(cubes, &l), GLINT_OK);
    }
    rd.shadow_resolution = 8192;
    rd.shadows = GLINT_SHADOWS_SCENE; /* 30 faces: past this check, stopped by the memory one */
    const cl_ulong mem = e->ctx->global_mem;
    e->ctx->global_mem = 64u << 20;
    assert_error(glint_render(e->ctx, cubes, &rd, f), GLINT_ERROR_TOO_LARGE,
                 "of device memory, device has 64 MiB");
    e->ctx->global_mem = mem;
    rd.shadows = GLINT_SHADOWS_ALL;
    assert_error(glint_render(e->ctx, cubes, &rd, f), GLINT_ERROR_TOO_LARGE,
                 "36 shadow maps of 8192 x 8192 texels: 2415919104 texels, more than 2^31 - 1");
    glint_scene_destroy(cubes);
    /* the maps count in the device memory check */
    rd = (glint_render_desc)GLINT_RENDER_DESC_INIT;
    rd.shadow_resolution = 8192;
    const cl_ulong old = e->ctx->global_mem;
    e->ctx->global_mem = 64u << 20;
    assert_error(glint_render(e->ctx, s, &rd, f), GLINT_ERROR_TOO_LARGE,
                 "of device memory, device has 64 MiB");
    e->ctx->global_mem = old;
    rd.shadow_resolution = 256;
    assert_int_equal(glint_render(e->ctx, s, &rd, f), GLINT_OK);
    glint_render_stats st = test_stats(f);
    assert_int_equal(st.shadow_maps, 1);
    assert_true(st.shadow_ms > 0);
    assert_int_equal(st.device_bytes, glint__held_bytes(f, s));
    glint_frame_destroy(f);
    glint_scene_destroy(many);
    glint_scene_destroy(s);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_visibility),       cmocka_unit_test(test_acne),
        cmocka_unit_test(test_contact_and_leaks), cmocka_unit_test(test_glass_casts_none),
        cmocka_unit_test(test_deterministic),    cmocka_unit_test(test_kept_maps),
        cmocka_unit_test(test_maps_share_programs), cmocka_unit_test(test_lanes),
        cmocka_unit_test(test_many_lights_vertex_width),
        cmocka_unit_test(test_settings_and_errors),
    };
    return test_main(argc, argv, "shadows", tests, test_env_setup, test_env_teardown);
}
