/* stability/lighting.c: the singular points of the model: exponents 0 and huge, unlit sides, zero and NaN normals, lights at the vertex and at cone edges, empirical attenuation of zero, hostile colours in a file, 10^4 lights, float range (tests/test_stability.c runs them). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../reference.h"
#include "stability.h"

/* ------------------------------------------------------------ probes */

typedef struct probe {
    float p[3], n[3];
} probe;

/* Every kernel feature the lighting tests use, at no cost to the rest of
 * the scene: a two-sided Schlick material on a triangle far away, and
 * zero-intensity smooth-spot, range and empirical lights (they add exact
 * zeros). One specialized program (the one test_lighting builds too) then
 * serves every lighting test. */
static void add_carriers(glint_scene *s)
{
    uint32_t carrier;
    glint_material_desc cm = {sizeof(glint_material_desc), {0}, {1, 1, 1}, {0.5f, 0.5f, 0.5f}, 8, 0, 1, 1, 0, 0, 0};
    assert_int_equal(glint_scene_add_material(s, &cm, &carrier), GLINT_OK);
    const float far_p[9] = {1e4f, 0, 0, 1e4f, 1, 0, 1e4f, 0, 1};
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = 3;
    m.positions = far_p;
    m.material = carrier;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    const glint_attenuation att[3] = {GLINT_ATTENUATION_INVSQ, GLINT_ATTENUATION_RANGE, GLINT_ATTENUATION_EMPIRICAL};
    for (int k = 0; k < 3; ++k) {
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = k ? GLINT_LIGHT_TYPE_POINT : GLINT_LIGHT_TYPE_SPOT;
        l.position[0] = -1e4f;
        l.attenuation = att[k];
        l.range = 1;
        l.a[0] = 1;
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK); /* intensity 0 */
    }
}

static void set_eye(glint_scene *s, const float eye[3])
{
    float cam[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, eye[0], eye[1], eye[2], 1};
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.transform = cam;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
}

/* A scene of probes (probe k is vertex 3k) with material md, seen from eye
 * (perspective camera looking down -Z, local viewer unless st says), with
 * the feature carriers. */
static glint_scene *probe_scene(test_env *e, const glint_material_desc *md, const float eye[3],
                                const glint_scene_settings *st, const probe *pr, uint32_t n)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    if (st)
        assert_int_equal(glint_scene_set_settings(s, st), GLINT_OK);
    set_eye(s, eye);
    uint32_t mat;
    assert_int_equal(glint_scene_add_material(s, md, &mat), GLINT_OK);
    float *p = malloc(sizeof(float) * 9 * n), *nn = malloc(sizeof(float) * 9 * n);
    assert_non_null(p);
    assert_non_null(nn);
    for (uint32_t k = 0; k < n; ++k)
        for (int v = 0; v < 3; ++v)
            for (int c = 0; c < 3; ++c) {
                p[9 * k + 3 * v + c] = pr[k].p[c];
                nn[9 * k + 3 * v + c] = pr[k].n[c];
            }
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = 3 * n;
    m.positions = p;
    m.normals = nn;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    free(p);
    free(nn);
    add_carriers(s);
    return s;
}

/* Renders the probes (8 x 8, Gouraud) and gives, for probe k and channel c,
 * the device intensity dev[3k + c], the float64 reference ref[3k + c] and the
 * sum of the magnitudes of its terms mag[3k + c] (the scale of float
 * rounding); NULL arrays are skipped. */
static void probe_light(test_env *e, glint_scene *s, uint32_t n, float *dev, double *ref,
                        double *mag)
{
    glint_frame *f = test_render(e, s, 8, 8, NULL);
    float *vout = test_vertex_out(e, s, f);
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, 8, 8, &vs), GLINT_OK);
    const uint32_t st = s->d_vstride;
    for (uint32_t k = 0; k < n; ++k) {
        double want[3];
        ref_stats rs;
        ref_vertex(s, &vs, 3 * k, 0, want, &rs);
        for (int c = 0; c < 3; ++c) {
            if (dev)
                dev[3 * k + c] = vout[(GLINT_VOUT_R + c) * st + 3 * k];
            if (ref)
                ref[3 * k + c] = want[c];
            if (mag)
                mag[3 * k + c] = rs.magnitude[c];
        }
    }
    free(vout);
    glint_frame_destroy(f);
}

/* Every channel of every probe agrees with the reference within rel times
 * the magnitude of its terms (and is finite); returns the worst ratio. */
static double probes_match(test_env *e, glint_scene *s, uint32_t n, double rel, const char *what)
{
    float *dev = malloc(sizeof(float) * 3 * n);
    double *ref = malloc(sizeof(double) * 3 * n), *mag = malloc(sizeof(double) * 3 * n);
    assert_non_null(dev);
    assert_non_null(ref);
    assert_non_null(mag);
    probe_light(e, s, n, dev, ref, mag);
    double worst = 0;
    for (uint32_t i = 0; i < 3 * n; ++i) {
        double err = fabs(dev[i] - ref[i]) / fmax(mag[i], 1e-30);
        if (!isfinite(dev[i]) || !(err <= rel))
            fail_msg("%s: probe %u channel %u: device %.9g, float64 %.9g (error %.3g of %.3g)",
                     what, i / 3, i % 3, dev[i], ref[i], err, mag[i]);
        worst = fmax(worst, err);
    }
    free(dev);
    free(ref);
    free(mag);
    return worst;
}

/* A material with the same coefficient on the three channels. */
glint_material_desc st_grey(float ka, float kd, float ks, float ns)
{
    glint_material_desc m = {sizeof(glint_material_desc), {ka, ka, ka}, {kd, kd, kd}, {ks, ks, ks}, ns, 0, 0, 0, 0, 0, 0};
    return m;
}

void st_add_point(glint_scene *s, float x, float y, float z, float intensity)
{
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_POINT;
    l.position[0] = x, l.position[1] = y, l.position[2] = z;
    l.intensity = intensity;
    l.attenuation = GLINT_ATTENUATION_INVSQ;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
}

static const glint_scene_settings ambient02 = {sizeof(glint_scene_settings), {0.2f, 0.2f, 0.2f}, GLINT_SPECULAR_MODEL_BLINN, 0, 0};

/* ------------------------------------------------------------ lighting */

/* ns = 0. pow(0, 0) is 1 in C: a naive max(N.H, 0)^ns lights a full ks
 * highlight where N.H = 0. glint's specular factor is 0 unless N.H > 0 (and
 * N.L > 0), and exactly 1 wherever it applies. */
void test_specular_exponent_zero(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = st_grey(0.1f, 0.25f, 0.5f, 0);
    const probe pr = {{0, 0, 0}, {0, 0, 1}};
    /* light, eye: N.H = 0 exactly (H = (L + V)/|L + V| lies in the surface),
     * the mirror direction (N.H = 1), and a generic point */
    const float cfg[3][2][3] = {
        {{1, 0, 1}, {1, 0, -1}}, {{0, 0, 1}, {0, 0, 3}}, {{0.3f, 0.2f, 1}, {-0.5f, 0.4f, 2}}};
    float got[3][3];
    for (int k = 0; k < 3; ++k) {
        glint_scene *s = probe_scene(e, &md, cfg[k][1], &ambient02, &pr, 1);
        st_add_point(s, cfg[k][0][0], cfg[k][0][1], cfg[k][0][2], 2);
        probes_match(e, s, 1, 1e-6, "ns = 0");
        probe_light(e, s, 1, got[k], NULL, NULL);
        glint_scene_destroy(s);
    }
    /* N.H = 0: ambient + diffuse only; f I = 2 / 2, N.L = 1/sqrt(2) */
    assert_float_equal(got[0][0], 0.1 * 0.2 + 0.25 / sqrt(2), 1e-6);
    /* mirror: the factor is exactly 1: 0.02 + 2 (0.25 + 0.5) */
    assert_float_equal(got[1][1], 0.02 + 2 * 0.75, 1e-6);
}

/* ns = 1e4, 1e6 and FLT_MAX: exp(ns ln x) over- and underflows for all but
 * x within ~1/ns of 1. N tilted by theta from H = L = V = +Z: the factor is
 * cos(theta)^ns, which glint's float pow must give with the accuracy of its
 * argument ns ln(cos theta) (the conditioning any float pow has), exactly 1
 * at the mirror point and exactly 0 far from it, never NaN or inf. */
void test_specular_exponent_huge(void **state)
{
    test_env *e = *state;
    const double theta[] = {0, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 0.1, 1.0};
    enum { NT = sizeof theta / sizeof theta[0] };
    probe pr[NT];
    for (int k = 0; k < NT; ++k) {
        double n[3] = {sin(theta[k]), 0, cos(theta[k])};
        for (int c = 0; c < 3; ++c)
            pr[k].p[c] = 0, pr[k].n[c] = (float)n[c];
    }
    const float ns[] = {1e4f, 1e6f, FLT_MAX}, eye[3] = {0, 0, 10};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; ++i) {
        const glint_material_desc md = st_grey(0, 0, 1, ns[i]);
        glint_scene *s = probe_scene(e, &md, eye, NULL, pr, NT);
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = GLINT_LIGHT_TYPE_DIRECTIONAL; /* towards -Z: L = +Z */
        l.intensity = 1;
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
        float dev[3 * NT];
        double ref[3 * NT], worst = 0;
        probe_light(e, s, NT, dev, ref, NULL);
        for (int k = 0; k < NT; ++k) {
            /* N.H is the float N_z itself here (H = +Z exactly, no rounding) */
            double t = fabs((double)ns[i] * log((double)pr[k].n[2]));
            double tol = 1e-6 + 4e-7 * t;
            double err = fabs(dev[3 * k] - ref[3 * k]) / fmax(ref[3 * k], 1e-30);
            if (!isfinite(dev[3 * k]) || (ref[3 * k] > 1e-30 && err > tol) ||
                (ref[3 * k] <= 1e-30 && dev[3 * k] > 1e-30))
                fail_msg("ns %g, theta %g: device %.9g, float64 %.9g (rel %.3g, tol %.3g)", ns[i],
                         theta[k], dev[3 * k], ref[3 * k], err, tol);
            if (ref[3 * k] > 1e-30)
                worst = fmax(worst, err / tol);
        }
        assert_true(dev[0] == 1.0f); /* the mirror point */
        printf("  ns %-8g worst error %.3g of the pow tolerance\n", ns[i], worst);
        glint_scene_destroy(s);
    }
}

/* N.L < 0 with N.H > 0 (the light just below the horizon, the viewer
 * above): H still leans towards N, so a Blinn term computed without the
 * N.L > 0 test, or Phong's V.R with this V, puts a highlight on the unlit
 * side. glint: the light contributes nothing, in both specular models. */
void test_unlit_side_no_highlight(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = st_grey(0.1f, 0.5f, 1, 1);
    const probe pr = {{0, 0, 0}, {0, 0, 1}};
    const float eye[3] = {-6, 0, 8};
    for (int phong = 0; phong < 2; ++phong) {
        glint_scene_settings st = ambient02;
        st.specular = phong ? GLINT_SPECULAR_MODEL_PHONG : GLINT_SPECULAR_MODEL_BLINN;
        glint_scene *s = probe_scene(e, &md, eye, &st, &pr, 1);
        st_add_point(s, 1, 0, -0.1f, 5);
        float dev[3];
        probe_light(e, s, 1, dev, NULL, NULL);
        const float ambient = 0.1f * 0.2f; /* ka Ia, the only term */
        for (int c = 0; c < 3; ++c)
            assert_true(dev[c] == ambient);
        probes_match(e, s, 1, 1e-6, phong ? "unlit side, Phong" : "unlit side, Blinn");
        glint_scene_destroy(s);
    }
}

/* L = -V: |L + V| = 0, and normalizing H divides 0 by 0 (NaN, in the
 * Blinn term and in Schlick's L.H). glint: no halfway vector, no specular
 * and no Fresnel term; the diffuse term stays. */
void test_light_opposite_viewer(void **state)
{
    test_env *e = *state;
    glint_material_desc md = st_grey(0.1f, 0.25f, 0.5f, 16);
    md.fresnel = 1;
    const probe pr = {{0, 0, 0}, {0, 0, 1}};
    const float eye[3] = {-1, 0, -1}; /* V = -L exactly, bit for bit */
    glint_scene *s = probe_scene(e, &md, eye, &ambient02, &pr, 1);
    st_add_point(s, 1, 0, 1, 2); /* f I = 1, N.L = 1/sqrt(2) */
    float dev[3];
    probe_light(e, s, 1, dev, NULL, NULL);
    for (int c = 0; c < 3; ++c)
        assert_float_equal(dev[c], 0.02 + 0.25 / sqrt(2), 1e-6);
    probes_match(e, s, 1, 1e-6, "L = -V");
    glint_scene_destroy(s);
}

/* ------------------------------------------------------------ normals */

/* A triangle in the XY plane (facing +Z) with positions then normals in the
 * buffer: (0,0,0), NaN and (0,0,3) (unnormalized). */
static const char normals_json[] =
    "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
    "\"nodes\": [{\"mesh\": 0}], "
    "\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0, \"NORMAL\": 1}}]}], "
    "\"buffers\": [{\"byteLength\": @LEN@, \"uri\": \"@URI@\"}], "
    "\"bufferViews\": [{\"buffer\": 0, \"byteLength\": 36}, "
    "{\"buffer\": 0, \"byteOffset\": 36, \"byteLength\": 36}], "
    "\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, "
    "\"type\": \"VEC3\"}, {\"bufferView\": 1, \"componentType\": 5126, \"count\": 3, "
    "\"type\": \"VEC3\"}]}";

/* Zero-length and NaN normals in a file: a naive renderer lights the first
 * with ambient only (N.L = 0) and turns the second into NaN pixels; an
 * unnormalized normal scales N.L (3 times too bright here). glint repairs
 * the first two at load with one warning (the area-weighted normal of the
 * mesh) and normalizes the third: the three vertices light exactly like
 * the same triangle given (0, 0, 1) normals. */
void test_normals_zero_nan_unnormalized(void **state)
{
    test_env *e = *state;
    const float buf[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, NAN, 0, 0, 0, 0, 3};
    char *text = test_with_buffer(normals_json, buf, sizeof buf);
    glint_scene *s;
    test_env_clear(e);
    assert_int_equal(glint_scene_load_memory(e->ctx, text, strlen(text), NULL, &s), GLINT_OK);
    free(text);
    assert_int_equal(e->errors, 0);
    assert_int_equal(e->warnings, 1);
    assert_contains(e->last_warning, "<memory>: mesh 0");
    assert_contains(e->last_warning, "2 of 3 mesh normals are zero-length or not finite");
    for (uint32_t v = 0; v < 3; ++v)
        assert_true(s->nx[v] == 0 && s->ny[v] == 0 && s->nz[v] == 1);
    /* lit exactly like the same triangle with the intended normals */
    const glint_material_desc md = s->materials[0]; /* the file's default material */
    const float eye[3] = {0.2f, 0.3f, 4};
    const probe pr[3] = {{{0, 0, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}}};
    glint_scene *want = probe_scene(e, &md, eye, NULL, pr, 3);
    set_eye(s, eye);
    add_carriers(s);
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    l.direction[0] = -0.3f, l.direction[2] = -1;
    l.intensity = 1;
    assert_int_equal(glint_scene_add_light(want, &l), GLINT_OK);
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    probes_match(e, want, 3, 1e-6, "intended normals");
    float a[9];
    probe_light(e, want, 3, a, NULL, NULL);
    glint_frame *f = test_render(e, s, 8, 8, NULL);
    float *vout = test_vertex_out(e, s, f);
    for (uint32_t v = 0; v < 3; ++v)
        for (int c = 0; c < 3; ++c)
            assert_true(vout[(GLINT_VOUT_R + c) * s->d_vstride + v] == a[3 * v + c]);
    free(vout);
    glint_frame_destroy(f);
    glint_scene_destroy(want);
    glint_scene_destroy(s);
}

/* ------------------------------------------------------------ lights */

/* A light exactly at the vertex (d = 0): L = d/|d| is 0/0, and the
 * attenuations 1/d^2, the range window and 1/(a0 + a1 d + a2 d^2) (with
 * a = 0: 1/0) blow up. glint: such a light contributes nothing, for every
 * attenuation rule and light kind. Probes 0..5 sit each on one light (and
 * in the others' tangent plane: N.L = 0 exactly), so they get exactly the
 * ambient term; probe 6, below, is lit by all six and matches the
 * reference. */
void test_light_at_vertex_every_rule(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = st_grey(0.1f, 0.5f, 0.3f, 8);
    probe pr[7];
    for (int k = 0; k < 7; ++k) {
        pr[k] = (probe){{(float)k, 0, 0}, {0, 0, 1}};
    }
    pr[6].p[0] = 3, pr[6].p[2] = -1;
    const float eye[3] = {2, 1, 5};
    glint_scene *s = probe_scene(e, &md, eye, &ambient02, pr, 7);
    const glint_attenuation att[6] = {GLINT_ATTENUATION_INVSQ,     GLINT_ATTENUATION_RANGE, GLINT_ATTENUATION_EMPIRICAL,
                                      GLINT_ATTENUATION_EMPIRICAL, GLINT_ATTENUATION_INVSQ, GLINT_ATTENUATION_RANGE};
    for (int k = 0; k < 6; ++k) {
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = k < 4 ? GLINT_LIGHT_TYPE_POINT : GLINT_LIGHT_TYPE_SPOT;
        l.position[0] = (float)k;
        l.intensity = 3;
        l.attenuation = att[k];
        l.range = 8;
        if (k == 2)
            l.a[0] = 1, l.a[1] = 0.5f, l.a[2] = 0.25f; /* k == 3: all zero */
        l.outer_cone = 1.3f;                           /* spots aim down -Z */
        l.warn = k == 5;
        l.warn_exponent = 2;
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    }
    float dev[21];
    probe_light(e, s, 7, dev, NULL, NULL);
    const float ambient = 0.1f * 0.2f;
    for (int k = 0; k < 6; ++k)
        for (int c = 0; c < 3; ++c)
            if (dev[3 * k + c] != ambient)
                fail_msg("light %d at its vertex: %.9g, want the ambient %.9g", k, dev[3 * k + c],
                         ambient);
    assert_true(dev[18] > 10 * ambient); /* probe 6 is really lit */
    probes_match(e, s, 7, 1e-5, "lights at vertices");
    glint_scene_destroy(s);
}

/* Spot cone edges. Smooth (KHR) spot: the factor ramps from 0 at the outer
 * cone, so it is exactly 0 on the cone; inner == outer makes the ramp
 * 1/(cos inner - cos outer) = 1/0 (NaN on the cone, a hard step inside);
 * glint widens a ramp narrower than 0.001 in cos to 0.001 and stays
 * finite. Warn spot: the cone includes its boundary (cd >= cos outer).
 * Spot at (0, 0, 4) pointing down; the probe at (-3, 0, 0) sees it at
 * cd = 4/5 exactly in float (3-4-5), which is the float cos(outer). */
void test_spot_cone_edges(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = st_grey(0.1f, 0.5f, 0, 1);
    const double outer = acos(0.8);
    /* probes at x = -4 tan(angle): on the axis, inside, on the cone, just
     * outside, and at cd = 0.8 + delta for the inner == outer ramp */
    const double delta[5] = {0, 0.00025, 0.0005, 0.001, 0.002};
    probe pr[9];
    const double xs[4] = {0, -2.9, -3, -3.1};
    for (int k = 0; k < 9; ++k) {
        double x = k < 4 ? xs[k] : -4 * sqrt(1 / ((0.8 + delta[k - 4]) * (0.8 + delta[k - 4])) - 1);
        pr[k] = (probe){{(float)x, 0, 0}, {0, 0, 1}};
    }
    const float eye[3] = {0, 0, 10};
    for (int kind = 0; kind < 3; ++kind) { /* smooth, smooth inner == outer, Warn */
        glint_scene *s = probe_scene(e, &md, eye, &ambient02, pr, 9);
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = GLINT_LIGHT_TYPE_SPOT;
        l.position[2] = 4;
        l.intensity = 16; /* f I = 1 on the axis */
        l.attenuation = GLINT_ATTENUATION_INVSQ;
        l.outer_cone = (float)outer;
        l.inner_cone = kind == 1 ? l.outer_cone : 0.3f;
        l.warn = kind == 2;
        l.warn_exponent = 2;
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
        assert_true(s->lights[s->nl - 1].cos_outer == 0.8f);
        float dev[27];
        probe_light(e, s, 9, dev, NULL, NULL);
        const float ambient = 0.1f * 0.2f;
        assert_true(dev[3] > ambient && dev[9] == ambient); /* inside; just outside */
        if (kind < 2) {
            assert_true(dev[6] == ambient); /* on the cone: exactly 0 */
        } else {
            /* on the cone, inside: f I cd^p kd N.L at cd = 0.8, d = 5 */
            assert_float_equal(dev[6], ambient + 16.0 / 25 * 0.64 * 0.5 * 0.8, 1e-6);
        }
        if (kind == 1) { /* the ramp over 0.001 in cos: t^2 with t = delta / 0.001 */
            for (int k = 4; k < 9; ++k) {
                double t = fmin(delta[k - 4] / 0.001, 1), d2 = 16 / pow(0.8 + delta[k - 4], 2);
                double want = ambient + 16 / d2 * t * t * 0.5 * (0.8 + delta[k - 4]);
                assert_float_equal(dev[3 * k], want, 2e-3 * want);
            }
            probes_match(e, s, 9, 1e-3, "inner == outer"); /* the ramp amplifies rounding */
        } else {
            /* The float64 reference computes cd = 0.8 for the probe on the
             * cone, just below the float cos(outer): it must see the
             * boundary as glint's float32 test does, so its cone is widened
             * by one ulp (not uploaded: the device keeps its own). */
            if (kind == 2)
                s->lights[s->nl - 1].cos_outer = nextafterf(0.8f, 0);
            probes_match(e, s, 9, 1e-5, "spot");
        }
        glint_scene_destroy(s);
    }
}

/* Empirical attenuation with a0 = a1 = a2 = 0: 1/(a0 + a1 d + a2 d^2) is
 * 1/0 = inf, and min(1, inf) = 1 (IEEE division by zero, no NaN): the light
 * does not attenuate at all, at any distance. The same as the reference;
 * glint accepts the coefficients (they are >= 0). */
void test_empirical_all_zero(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = st_grey(0.1f, 0.5f, 0, 1);
    const float dist[4] = {0.5f, 2, 50, 1000};
    probe pr[4];
    for (int k = 0; k < 4; ++k) /* below the light, facing it: N.L = 1 */
        pr[k] = (probe){{0, 0, -dist[k]}, {0, 0, 1}};
    const float eye[3] = {0, 0, 10};
    glint_scene *s = probe_scene(e, &md, eye, &ambient02, pr, 4);
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_POINT;
    l.intensity = 1;
    l.attenuation = GLINT_ATTENUATION_EMPIRICAL; /* a = 0 */
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    float dev[12];
    probe_light(e, s, 4, dev, NULL, NULL);
    for (int k = 0; k < 4; ++k)
        assert_float_equal(dev[3 * k], 0.02 + 0.5, 1e-6); /* f = 1 */
    probes_match(e, s, 4, 1e-6, "a = 0");
    glint_scene_destroy(s);
}

/* ks + kd > 1 is not energy-conserving, but it is valid input: glint
 * neither rejects nor renormalizes it. Lit head-on the surface reflects
 * kd + ks > 1: kept in the linear image (HDR), clamped to 255 in 8 bits. */
void test_ks_plus_kd_above_one(void **state)
{
    test_env *e = *state;
    enum { W = 16, H = 16 };
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, W, H);
    glint_material_desc md = st_grey(0, 0.8f, 0.8f, 1);
    uint32_t mat;
    assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
    test_add_front_light(s);
    const double xy[] = {-1, -1, 40, -1, -1, 40};
    test_add_screen_tris(s, W, H, xy, 1, 0, mat, NULL);
    glint_frame *f = test_render(e, s, W, H, NULL);
    float *vout = test_vertex_out(e, s, f);
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, W, H, &vs), GLINT_OK);
    float lo = INFINITY, hi = 0;
    for (uint32_t v = 0; v < 3; ++v) {
        double want[3];
        ref_vertex(s, &vs, v, 0, want, NULL);
        float got = vout[GLINT_VOUT_R * s->d_vstride + v];
        assert_float_equal(got, want[0], 1e-6 * want[0]);
        assert_true(got > 1.5f); /* kd N.L + ks (N.H)^1 with N.L = 1, N.H ~ 1 */
        lo = fminf(lo, got), hi = fmaxf(hi, got);
    }
    glint_image lin = GLINT_IMAGE_INIT, rgb = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &lin), GLINT_OK);
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &rgb), GLINT_OK);
    const float *l = lin.data;
    const uint8_t *b = rgb.data;
    for (int p = 0; p < W * H; ++p) {
        assert_true(l[3 * p] >= lo * (1 - 1e-6f) && l[3 * p] <= hi * (1 + 1e-6f));
        assert_int_equal(b[3 * p], 255);
    }
    free(vout);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* ------------------------------------------------------------ hostile values in a file */

/* One triangle (positions, then a float COLOR_0) with JSON spliced in:
 * top-level members, members of the scene, of the node, of the attributes
 * and of the primitive (each empty or starting with a comma). */
#define BAD_JSON(top, scene, node, attr, prim)                                                     \
    "{\"asset\": {\"version\": \"2.0\"}, \"extensionsUsed\": [\"KHR_lights_punctual\"]" top        \
    ", \"scenes\": [{\"nodes\": [0]" scene "}], \"nodes\": [{\"mesh\": 0" node "}], "              \
    "\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0" attr "}" prim "}]}], "      \
    "\"buffers\": [{\"byteLength\": @LEN@, \"uri\": \"@URI@\"}], "                                 \
    "\"bufferViews\": [{\"buffer\": 0, \"byteLength\": 36}, "                                      \
    "{\"buffer\": 0, \"byteOffset\": 36, \"byteLength\": 36}], "                                   \
    "\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, "                  \
    "\"type\": \"VEC3\"}, {\"bufferView\": 1, \"componentType\": 5126, \"count\": 3, "             \
    "\"type\": \"VEC3\"}]}"
#define LIGHT(json)                                                                                \
    BAD_JSON(", \"extensions\": {\"KHR_lights_punctual\": {\"lights\": [" json "]}}", "",          \
             ", \"extensions\": {\"KHR_lights_punctual\": {\"light\": 0}}", "", "")
#define PHONG(json)                                                                                \
    BAD_JSON(", \"materials\": [{\"extras\": {\"phong\": " json "}}]", "", "", "",                 \
             ", \"material\": 0")

/* Loads the one-triangle file (COLOR_0 from colors, else white); returns
 * the result, the scene destroyed. */
static glint_result load_bad(test_env *e, const char *json, const float colors[9])
{
    float buf[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (int i = 0; i < 9; ++i)
        buf[9 + i] = colors ? colors[i] : 1;
    char *text = test_with_buffer(json, buf, sizeof buf);
    glint_scene *s = NULL;
    glint_result r = glint_scene_load_memory(e->ctx, text, strlen(text), NULL, &s);
    free(text);
    if (r != GLINT_OK)
        assert_null(s);
    glint_scene_destroy(s);
    return r;
}

/* Negative, infinite and NaN colours and intensities: a naive loader passes
 * them on and the image gets negative or NaN pixels. glint refuses each
 * with GLINT_ERROR_INVALID_SCENE and one message naming the file, the
 * element and the value (NaN is not JSON: the parser refuses it). */
void test_bad_colours_in_file(void **state)
{
    test_env *env = *state; /* the name assert_error uses */
    const struct {
        const char *json, *part;
        glint_result code;
    } cases[] = {
        {LIGHT("{\"type\": \"point\", \"color\": [1, -0.5, 0]}"),
         "<memory>: light 0 ('') at node 0: light colour[1] = -0.5", GLINT_ERROR_INVALID_SCENE},
        {LIGHT("{\"type\": \"spot\", \"spot\": {}, \"intensity\": -3}"), "light intensity = -3",
         GLINT_ERROR_INVALID_SCENE},
        {LIGHT("{\"type\": \"point\", \"intensity\": 1e39}"), /* beyond float */
         "light intensity = inf", GLINT_ERROR_INVALID_SCENE},
        {LIGHT("{\"type\": \"point\", \"intensity\": NaN}"), "<memory>", GLINT_ERROR_PARSE},
        {LIGHT("{\"type\": \"point\", \"extras\": {\"attenuation\": [1, -1, 0]}}"),
         "light attenuation a[1] = -1", GLINT_ERROR_INVALID_SCENE},
        {LIGHT("{\"type\": \"spot\", \"spot\": {}, \"extras\": {\"warn_exponent\": -2}}"),
         "spot warn_exponent = -2", GLINT_ERROR_INVALID_SCENE},
        {PHONG("{\"kd\": [-0.1, 0.5, 0.5]}"), "<memory>: material 0 (''): material kd[0] = -0.1",
         GLINT_ERROR_INVALID_SCENE},
        {PHONG("{\"ks\": [1e39, 0, 0]}"), "material ks[0] = inf", GLINT_ERROR_INVALID_SCENE},
        {BAD_JSON("", ", \"extras\": {\"ambient\": [0, -1, 0]}", "", "", ""),
         "<memory>: scene extras: ambient[1] = -1", GLINT_ERROR_INVALID_SCENE},
        {BAD_JSON("", "", ", \"extras\": {\"area_light\": {\"intensity\": -1}}", "", ""),
         "area light at node 0: area light intensity = -1", GLINT_ERROR_INVALID_SCENE},
    };
    test_env_clear(env);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i)
        assert_error(load_bad(env, cases[i].json, NULL), cases[i].code, cases[i].part);
    /* COLOR_0 from the buffer: NaN and negative; white loads */
    const float nan_c[9] = {1, 1, 1, NAN, 0, 0, 1, 1, 1}, neg_c[9] = {1, 1, 1, 1, 1, 1, 0, -2, 0};
    const char *with_color = BAD_JSON("", "", "", ", \"COLOR_0\": 1", "");
    assert_error(load_bad(env, with_color, nan_c), GLINT_ERROR_INVALID_SCENE,
                 "<memory>: mesh 0 ('') primitive 0 (node 0): mesh vertex 1 has an invalid "
                 "colour (nan");
    assert_error(load_bad(env, with_color, neg_c), GLINT_ERROR_INVALID_SCENE,
                 "vertex 2 has an invalid colour (0, -2, 0)");
    test_env_clear(env);
    assert_int_equal(load_bad(env, with_color, NULL), GLINT_OK);
    assert_int_equal(env->errors, 0);
}

/* 10^4 lights summing far past saturation: a renderer that clamps per light
 * or in a fixed-point accumulator loses the HDR value, and float sums of
 * 10^4 terms accumulate rounding. glint sums in float32 (measured against
 * float64 below), keeps the sum in the linear image and in float EXR, and
 * clamps only the 8-bit encode. */
void test_ten_thousand_lights(void **state)
{
    test_env *e = *state;
    enum { W = 16, H = 16, NL = 10000 };
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, W, H);
    glint_material_desc md = st_grey(0.1f, 0.5f, 0.1f, 8);
    uint32_t mat;
    assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
    const double quad[] = {-1, -1, 17, -1, 17, 17, -1, -1, 17, 17, -1, 17};
    test_add_screen_tris(s, W, H, quad, 2, 0, mat, NULL);
    test_rng rng = {99};
    for (int i = 0; i < NL; ++i) { /* directional, from the upper hemisphere */
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
        for (int c = 0; c < 2; ++c)
            l.direction[c] = (float)(test_rng_unit(&rng) - 0.5);
        l.direction[2] = -1;
        l.intensity = 1;
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    }
    glint_frame *f = test_render(e, s, W, H, NULL);
    float *vout = test_vertex_out(e, s, f);
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, W, H, &vs), GLINT_OK);
    double worst = 0, lo = INFINITY, hi = 0;
    for (uint32_t v = 0; v < s->nv; ++v) {
        double want[3];
        ref_stats rs;
        ref_vertex(s, &vs, v, 0, want, &rs);
        double got = vout[GLINT_VOUT_R * s->d_vstride + v];
        worst = fmax(worst, fabs(got - want[0]) / rs.magnitude[0]);
        lo = fmin(lo, got), hi = fmax(hi, got);
    }
    printf("  %d lights: vertex intensity %.1f..%.1f, float32 sum error %.2g of the magnitude\n",
           NL, lo, hi, worst);
    assert_true(lo > 1000);
    assert_true(worst < 1e-4); /* 10^4 terms of float32: n eps would be 6e-4 */
    glint_image lin = GLINT_IMAGE_INIT, rgb = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &lin), GLINT_OK);
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &rgb), GLINT_OK);
    const float *l = lin.data;
    for (int p = 0; p < W * H; ++p) {
        assert_true(l[3 * p] >= lo * (1 - 1e-6) && l[3 * p] <= hi * (1 + 1e-6));
        assert_int_equal(((const uint8_t *)rgb.data)[3 * p], 255);
    }
    /* the HDR values survive a float EXR exactly */
    char path[] = "/tmp/glint-stability-XXXXXX.exr";
    int fd = mkstemps(path, 4);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(glint_exr_write(e->ctx, path, W, H, l, GLINT_EXR_TYPE_FLOAT), GLINT_OK);
    uint32_t rw, rh;
    float *back;
    assert_int_equal(glint_exr_read(e->ctx, path, &rw, &rh, &back), GLINT_OK);
    assert_memory_equal(back, l, sizeof(float) * 3 * W * H);
    glint_free(e->ctx, back);
    unlink(path);
    free(vout);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* The float range of squared lengths. |d|^2 overflows float32 for |d| >
 * 1.8e19 and underflows for |d| < 1e-19 (2e-23 with denormals), though d
 * itself is representable. Computed as d / sqrt(|d|^2), a vertex 1e20 from
 * the eye has V = 0, so H = L and a full highlight where there should be
 * none; a light 1e-25 from a vertex counts as "at the vertex" and gives
 * nothing instead of the 1e-4 floor of the inverse square; a light 2e19
 * away is dark instead of 1/d^2. glint scales d by its largest component
 * first where |d|^2 would leave the range (kernels/lighting.cl). */
static glint_scene *range_probe(test_env *e, float eye_x, float light_z, float intensity)
{
    const glint_material_desc md = st_grey(0, 0.5f, 1, 32);
    const probe pr = {{0, 0, 0}, {0, 0, 1}};
    const float eye[3] = {eye_x, 0, 0};
    glint_scene *s = probe_scene(e, &md, eye, NULL, &pr, 1);
    st_add_point(s, 0, 0, light_z, intensity);
    return s;
}

void test_float_range_in_range(void **state)
{
    test_env *e = *state;
    const float eyes[2] = {1e15f, 1e-15f}, lights[2] = {1e-15f, 1e15f};
    for (int k = 0; k < 2; ++k) {
        glint_scene *s = range_probe(e, eyes[k], lights[k], k ? 1e30f : 1e-30f);
        probes_match(e, s, 1, 1e-5, "in float range");
        glint_scene_destroy(s);
    }
}

void test_float_range_beyond(void **state)
{
    test_env *e = *state;
    /* eye 1e20 away: float64 0.5 + 0.707^32 = 0.500015 (unscaled: 1.5, V = 0: H = L) */
    glint_scene *s = range_probe(e, 1e20f, 1, 1);
    probes_match(e, s, 1, 1e-5, "eye 1e20 away");
    glint_scene_destroy(s);
    /* light 1e-25 away: float64 5000.15 (f = 1e4, the floor; unscaled: 0) */
    s = range_probe(e, 1, 1e-25f, 1);
    probes_match(e, s, 1, 1e-5, "light 1e-25 away");
    glint_scene_destroy(s);
    /* light 2e19 away, intensity 3e38: float64 0.375 (f I = 0.75; unscaled: 0) */
    s = range_probe(e, 1, 2e19f, 3e38f);
    probes_match(e, s, 1, 1e-5, "light 2e19 away");
    glint_scene_destroy(s);
}
