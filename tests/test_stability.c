/* test_stability.c: the cases where the methods fail (issue 7,
 * docs/stability.md): lighting at the singular points of the model, Gouraud
 * shading's own failures (measured), rasterization of hostile geometry, and
 * the output of extreme images. Each test states what a naive
 * implementation does and checks what glint does against the float64
 * reference (tests/reference.c) or an exact property. (A behaviour glint
 * gets wrong would be kept as a test marked with skip() and the reason
 * until fixed; none is left.)
 *
 * Lighting tests read the vertex stage's intensities (Gouraud) of probe
 * vertices: one vertex (three copies: a degenerate triangle) per lighting
 * configuration, the camera at the eye of that configuration. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "reference.h"
#include "util.h"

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
    glint_material_desc cm = {{0}, {1, 1, 1}, {0.5f, 0.5f, 0.5f}, 8, 0, 1, 1};
    assert_int_equal(glint_scene_add_material(s, &cm, &carrier), GLINT_OK);
    const float far_p[9] = {1e4f, 0, 0, 1e4f, 1, 0, 1e4f, 0, 1};
    glint_mesh_desc m = {0};
    m.vertex_count = 3;
    m.positions = far_p;
    m.material = carrier;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    const glint_attenuation att[3] = {GLINT_ATT_INVSQ, GLINT_ATT_RANGE, GLINT_ATT_EMPIRICAL};
    for (int k = 0; k < 3; ++k) {
        glint_light_desc l = {0};
        l.type = k ? GLINT_LIGHT_POINT : GLINT_LIGHT_SPOT;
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
    glint_camera_desc c = {0};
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
    glint_mesh_desc m = {0};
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
static glint_material_desc grey(float ka, float kd, float ks, float ns)
{
    glint_material_desc m = {{ka, ka, ka}, {kd, kd, kd}, {ks, ks, ks}, ns, 0, 0, 0};
    return m;
}

static void add_point(glint_scene *s, float x, float y, float z, float intensity)
{
    glint_light_desc l = {0};
    l.type = GLINT_LIGHT_POINT;
    l.position[0] = x, l.position[1] = y, l.position[2] = z;
    l.intensity = intensity;
    l.attenuation = GLINT_ATT_INVSQ;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
}

static const glint_scene_settings ambient02 = {{0.2f, 0.2f, 0.2f}, GLINT_SPECULAR_BLINN, 0};

/* ------------------------------------------------------------ lighting */

/* ns = 0. pow(0, 0) is 1 in C: a naive max(N.H, 0)^ns lights a full ks
 * highlight where N.H = 0. glint's specular factor is 0 unless N.H > 0 (and
 * N.L > 0), and exactly 1 wherever it applies. */
static void test_specular_exponent_zero(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = grey(0.1f, 0.25f, 0.5f, 0);
    const probe pr = {{0, 0, 0}, {0, 0, 1}};
    /* light, eye: N.H = 0 exactly (H = (L + V)/|L + V| lies in the surface),
     * the mirror direction (N.H = 1), and a generic point */
    const float cfg[3][2][3] = {
        {{1, 0, 1}, {1, 0, -1}}, {{0, 0, 1}, {0, 0, 3}}, {{0.3f, 0.2f, 1}, {-0.5f, 0.4f, 2}}};
    float got[3][3];
    for (int k = 0; k < 3; ++k) {
        glint_scene *s = probe_scene(e, &md, cfg[k][1], &ambient02, &pr, 1);
        add_point(s, cfg[k][0][0], cfg[k][0][1], cfg[k][0][2], 2);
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
static void test_specular_exponent_huge(void **state)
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
        const glint_material_desc md = grey(0, 0, 1, ns[i]);
        glint_scene *s = probe_scene(e, &md, eye, NULL, pr, NT);
        glint_light_desc l = {0};
        l.type = GLINT_LIGHT_DIRECTIONAL; /* towards -Z: L = +Z */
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
static void test_unlit_side_no_highlight(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = grey(0.1f, 0.5f, 1, 1);
    const probe pr = {{0, 0, 0}, {0, 0, 1}};
    const float eye[3] = {-6, 0, 8};
    for (int phong = 0; phong < 2; ++phong) {
        glint_scene_settings st = ambient02;
        st.specular = phong ? GLINT_SPECULAR_PHONG : GLINT_SPECULAR_BLINN;
        glint_scene *s = probe_scene(e, &md, eye, &st, &pr, 1);
        add_point(s, 1, 0, -0.1f, 5);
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
static void test_light_opposite_viewer(void **state)
{
    test_env *e = *state;
    glint_material_desc md = grey(0.1f, 0.25f, 0.5f, 16);
    md.fresnel = 1;
    const probe pr = {{0, 0, 0}, {0, 0, 1}};
    const float eye[3] = {-1, 0, -1}; /* V = -L exactly, bit for bit */
    glint_scene *s = probe_scene(e, &md, eye, &ambient02, &pr, 1);
    add_point(s, 1, 0, 1, 2); /* f I = 1, N.L = 1/sqrt(2) */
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
static void test_normals_zero_nan_unnormalized(void **state)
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
    glint_light_desc l = {0};
    l.type = GLINT_LIGHT_DIRECTIONAL;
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
static void test_light_at_vertex_every_rule(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = grey(0.1f, 0.5f, 0.3f, 8);
    probe pr[7];
    for (int k = 0; k < 7; ++k) {
        pr[k] = (probe){{(float)k, 0, 0}, {0, 0, 1}};
    }
    pr[6].p[0] = 3, pr[6].p[2] = -1;
    const float eye[3] = {2, 1, 5};
    glint_scene *s = probe_scene(e, &md, eye, &ambient02, pr, 7);
    const glint_attenuation att[6] = {GLINT_ATT_INVSQ,     GLINT_ATT_RANGE, GLINT_ATT_EMPIRICAL,
                                      GLINT_ATT_EMPIRICAL, GLINT_ATT_INVSQ, GLINT_ATT_RANGE};
    for (int k = 0; k < 6; ++k) {
        glint_light_desc l = {0};
        l.type = k < 4 ? GLINT_LIGHT_POINT : GLINT_LIGHT_SPOT;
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
static void test_spot_cone_edges(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = grey(0.1f, 0.5f, 0, 1);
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
        glint_light_desc l = {0};
        l.type = GLINT_LIGHT_SPOT;
        l.position[2] = 4;
        l.intensity = 16; /* f I = 1 on the axis */
        l.attenuation = GLINT_ATT_INVSQ;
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
static void test_empirical_all_zero(void **state)
{
    test_env *e = *state;
    const glint_material_desc md = grey(0.1f, 0.5f, 0, 1);
    const float dist[4] = {0.5f, 2, 50, 1000};
    probe pr[4];
    for (int k = 0; k < 4; ++k) /* below the light, facing it: N.L = 1 */
        pr[k] = (probe){{0, 0, -dist[k]}, {0, 0, 1}};
    const float eye[3] = {0, 0, 10};
    glint_scene *s = probe_scene(e, &md, eye, &ambient02, pr, 4);
    glint_light_desc l = {0};
    l.type = GLINT_LIGHT_POINT;
    l.intensity = 1;
    l.attenuation = GLINT_ATT_EMPIRICAL; /* a = 0 */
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
static void test_ks_plus_kd_above_one(void **state)
{
    test_env *e = *state;
    enum { W = 16, H = 16 };
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, W, H);
    glint_material_desc md = grey(0, 0.8f, 0.8f, 1);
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
    glint_image lin, rgb;
    assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB_LINEAR, &lin), GLINT_OK);
    assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB8, &rgb), GLINT_OK);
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
static void test_bad_colours_in_file(void **state)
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
static void test_ten_thousand_lights(void **state)
{
    test_env *e = *state;
    enum { W = 16, H = 16, NL = 10000 };
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    test_ortho_pixels(s, W, H);
    glint_material_desc md = grey(0.1f, 0.5f, 0.1f, 8);
    uint32_t mat;
    assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
    const double quad[] = {-1, -1, 17, -1, 17, 17, -1, -1, 17, 17, -1, 17};
    test_add_screen_tris(s, W, H, quad, 2, 0, mat, NULL);
    uint32_t rng = 99;
    for (int i = 0; i < NL; ++i) { /* directional, from the upper hemisphere */
        glint_light_desc l = {0};
        l.type = GLINT_LIGHT_DIRECTIONAL;
        for (int c = 0; c < 2; ++c) {
            rng = rng * 1664525u + 1013904223u;
            l.direction[c] = (float)((rng >> 8) / 16777216.0 - 0.5);
        }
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
    glint_image lin, rgb;
    assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB_LINEAR, &lin), GLINT_OK);
    assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB8, &rgb), GLINT_OK);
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
    assert_int_equal(glint_write_exr(e->ctx, path, W, H, l, GLINT_EXR_FLOAT), GLINT_OK);
    uint32_t rw, rh;
    float *back;
    assert_int_equal(glint_read_exr(e->ctx, path, &rw, &rh, &back), GLINT_OK);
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
    const glint_material_desc md = grey(0, 0.5f, 1, 32);
    const probe pr = {{0, 0, 0}, {0, 0, 1}};
    const float eye[3] = {eye_x, 0, 0};
    glint_scene *s = probe_scene(e, &md, eye, NULL, &pr, 1);
    add_point(s, 0, 0, light_z, intensity);
    return s;
}

static void test_float_range_in_range(void **state)
{
    test_env *e = *state;
    const float eyes[2] = {1e15f, 1e-15f}, lights[2] = {1e-15f, 1e15f};
    for (int k = 0; k < 2; ++k) {
        glint_scene *s = range_probe(e, eyes[k], lights[k], k ? 1e30f : 1e-30f);
        probes_match(e, s, 1, 1e-5, "in float range");
        glint_scene_destroy(s);
    }
}

static void test_float_range_beyond(void **state)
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

static const float *linear_image(glint_frame *f)
{
    glint_image im;
    assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB_LINEAR, &im), GLINT_OK);
    return im.data;
}

/* A point light 0.5 above the centre of a 10 x 10 quad: per pixel, a bright
 * pool; the 2-triangle quad's vertices are all ~7 away, so Gouraud draws it
 * flat and dark. The 64 x 64-cell tessellation (quad_tess.gltf) recovers
 * most of it. test_shading checks the per-pixel mode on the same scenes. */
static void test_gouraud_highlight_inside_triangle(void **state)
{
    test_env *e = *state;
    enum { W = 160, H = 120 };
    const char *paths[2] = {"scenes/quad.gltf", "scenes/quad_tess.gltf"};
    truth_error t[2];
    for (int k = 0; k < 2; ++k) {
        glint_scene *s;
        assert_int_equal(glint_scene_load_file(e->ctx, paths[k], &s), GLINT_OK);
        glint_frame *f = test_render(e, s, W, H, NULL);
        const float *rgb = linear_image(f);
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
static void uv_sphere(glint_scene *s, uint32_t mat, int seg, int rings, const float *transform)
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
    glint_mesh_desc m = {0};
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
    glint_camera_desc c = {0};
    c.type = GLINT_CAMERA_ORTHOGRAPHIC; /* Gouraud is then affine in each triangle */
    c.transform = cam;
    c.ymag = (float)mag;
    c.znear = 1;
    c.zfar = 10;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    glint_material_desc md = grey(0, 0.8f, 0, 1);
    uint32_t mat;
    assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
    glint_light_desc l = {0};
    l.type = GLINT_LIGHT_DIRECTIONAL;
    l.direction[0] = 0.6f, l.direction[1] = -0.5f, l.direction[2] = -1;
    l.intensity = 1;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    uv_sphere(s, mat, seg, rings, NULL);
    glint_frame *f = test_render(e, s, W, H, NULL);
    const float *rgb = linear_image(f);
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
static void test_gouraud_mach_bands(void **state)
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
static void test_gouraud_quad_split(void **state)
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
        glint_material_desc md = grey(0, 1, 0, 1);
        uint32_t mat;
        assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
        add_point(s, 10 - W / 2.0f, H / 2.0f - 10, 20, 400); /* above corner 0: I0 ~ 1 */
        double xy[12];
        for (int v = 0; v < 6; ++v)
            xy[2 * v] = c[split[k][v]][0], xy[2 * v + 1] = c[split[k][v]][1];
        test_add_screen_tris(s, W, H, xy, 2, 0, mat, NULL);
        glint_frame *f = test_render(e, s, W, H, NULL);
        const float *rgb = linear_image(f);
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

/* ------------------------------------------------------------ rasterization */

static glint_scene *flat_scene(test_env *e, uint32_t *mat)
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
    glint_mesh_desc m = {0};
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
static void test_eye_plane_and_behind(void **state)
{
    test_env *e = *state;
    enum { W = 128, H = 96 };
    const float yfov = 1.2f;
    glint_camera_desc cam = {0};
    cam.yfov = yfov;
    cam.znear = 0.5f;
    cam.zfar = 500; /* at the origin, looking down -Z */
    uint32_t mat;
    glint_scene *s = flat_scene(e, &mat);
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
    const float *rgb = linear_image(f);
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
        s = flat_scene(e, &mat);
        assert_int_equal(glint_scene_set_camera(s, &cam), GLINT_OK);
        const float T[2][9] = {{0, 0, 0, -1, -1, -3, 1, -1, -3}, {-1, -1, 5, 1, -1, 5, 0, 1, 5}};
        glint_mesh_desc m = {0};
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

static double grid(uint32_t *rng, double lo, double span);

/* The pixel scene (test_ortho_pixels) at world scale k: camera, positions
 * and depths all multiplied by k; 200 random triangles with random colours
 * under the flat material. */
static float *scaled_scene_image(test_env *e, double k)
{
    enum { W = 64, H = 64, NT = 200 };
    uint32_t mat;
    glint_scene *s = flat_scene(e, &mat);
    float cam[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, (float)(100 * k), 1};
    glint_camera_desc c = {0};
    c.type = GLINT_CAMERA_ORTHOGRAPHIC;
    c.transform = cam;
    c.ymag = (float)(H / 2 * k);
    c.znear = (float)k;
    c.zfar = (float)(200 * k);
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    float p[NT * 9], col[NT * 9];
    uint32_t rng = 777;
    for (int i = 0; i < NT * 3; ++i) {
        p[3 * i] = (float)((grid(&rng, -4, 72) - W / 2) * k);
        p[3 * i + 1] = (float)((H / 2 - grid(&rng, -4, 72)) * k);
        p[3 * i + 2] = (float)(floor(grid(&rng, 0, 3)) * 10 * k); /* three depth layers */
        for (int ch = 0; ch < 3; ++ch)
            col[3 * i + ch] = (float)grid(&rng, 0, 1);
    }
    glint_mesh_desc m = {0};
    m.vertex_count = NT * 3;
    m.positions = p;
    m.colors = col;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    glint_frame *f = test_render(e, s, W, H, NULL);
    float *img = malloc(sizeof(float) * 3 * W * H);
    assert_non_null(img);
    memcpy(img, linear_image(f), sizeof(float) * 3 * W * H);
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
static void test_coordinates_huge_and_tiny(void **state)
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
    glint_scene *s = flat_scene(e, &mat);
    test_ortho_pixels(s, W, H);
    const float P[9] = {8 - W / 2, H / 2 - 8, 0, 8 - W / 2, H / 2 - 56, 0, 1e30f, 0, 0};
    glint_mesh_desc m = {0};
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
    const float *lin = linear_image(f);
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
    glint_scene *s = flat_scene(e, &mat);
    if (infinite) {
        glint_scene_settings st = {{0}, GLINT_SPECULAR_BLINN, 1};
        assert_int_equal(glint_scene_set_settings(s, &st), GLINT_OK);
    }
    float P[9];
    for (int i = 0; i < 9; ++i)
        P[i] = q[i] * k;
    const float N[9] = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    const float C[9] = {0.2f, 0.5f, 0.9f, 0.9f, 0.2f, 0.5f, 0.5f, 0.9f, 0.2f};
    glint_mesh_desc m = {0};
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
    memcpy(img, linear_image(f), sizeof(float) * 3 * w * h);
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
static void test_default_camera_huge_bounds(void **state)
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
    glint_frame_desc fd = {64, 48};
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
    glint_camera_desc cd = {0};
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
    glint_scene *s = flat_scene(e, &mat);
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

static double grid(uint32_t *rng, double lo, double span) /* on the 1/256-pixel grid */
{
    *rng = *rng * 1664525u + 1013904223u;
    return lo + floor((*rng >> 8) / 16777216.0 * span * 256) / 256;
}

/* Sub-pixel triangles and slivers: a rasterizer that tests pixel centres in
 * float, or snaps by truncation, drops or doubles the centres near their
 * edges. glint's coverage is the exact fill rule on the snapped vertices:
 * sub-pixel triangles own exactly the centres inside them (edges through a
 * centre by the top-left rule), 400 random slivers (up to 60 pixels long,
 * 1/256 to 1/4 pixel wide) match the reference pixel for pixel, and a fan
 * of 64 slivers around a pixel centre owns it exactly once. */
static void test_subpixel_and_slivers(void **state)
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
    uint32_t rng = 4242;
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
static void test_t_junction(void **state)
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
static void test_coplanar_overlap(void **state)
{
    test_env *e = *state;
    enum { W = 96, H = 96 };
    glint_camera_desc cam = {0};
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
        glint_scene *s = flat_scene(e, &mat);
        assert_int_equal(glint_scene_set_camera(s, &cam), GLINT_OK);
        add_quad(s, mat, A, red);
        add_quad(s, mat, k == 0 ? A : B, green);
        glint_frame *f = test_render(e, s, W, H, NULL);
        const float *rgb = linear_image(f);
        static float cov[W * H];
        test_coverage(e, s, W, H, cov);
        int overlap = 0, later = 0;
        for (int p = 0; p < W * H; ++p)
            if (cov[p] == 2) {
                overlap++;
                later += rgb[3 * p + 1] > 0.5f;
            }
        glint_image im;
        assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB8, &im), GLINT_OK);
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
static void test_camera_inside_mesh(void **state)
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
            glint_scene *s = flat_scene(e, &mat);
            if (shape == 0) {
                glint_mesh_desc m = {0};
                m.vertex_count = 8;
                m.positions = &cube_p[0][0];
                m.index_count = 36;
                m.indices = cube_i;
                m.material = mat;
                assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
            } else {
                uv_sphere(s, mat, 24, 12, NULL);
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
            glint_camera_desc cam = {0};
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

/* ------------------------------------------------------------ output */

/* A constant image of value v: the guard-band triangle (test_raster's
 * test_guard_band) with COLOR_0 = v under the flat material. */
static glint_frame *constant_frame(test_env *e, uint32_t w, uint32_t h, float v)
{
    uint32_t mat;
    glint_scene *s = flat_scene(e, &mat);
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
static void test_constant_images(void **state)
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
        const float *lin = linear_image(f);
        glint_image im;
        assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB8, &im), GLINT_OK);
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
static void test_hdr_out_of_gamut_and_infinite(void **state)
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
            glint_write_exr(e->ctx, path, W, H, x, half ? GLINT_EXR_HALF : GLINT_EXR_FLOAT),
            GLINT_OK);
        uint32_t w, h;
        float *back;
        assert_int_equal(glint_read_exr(e->ctx, path, &w, &h, &back), GLINT_OK);
        assert_int_equal(w * h, W * H);
        for (int i = 0; i < 12; ++i) {
            float want = x[i];
            if (half) /* 65520 rounds to even: up to 2^16, beyond half */
                want = i == 1 || i == 9 || i == 11 ? INFINITY : i == 10 ? 0x1p-24f * 0 : x[i];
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
        glint_light_desc l = {0};
        l.type = GLINT_LIGHT_DIRECTIONAL;
        l.intensity = FLT_MAX * 0.75f;
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    }
    const double xy[] = {-1, -1, 40, -1, -1, 40};
    test_add_screen_tris(s, PW, PH, xy, 1, 0, mat, NULL);
    glint_frame *f = test_render(e, s, PW, PH, NULL);
    const float *lin = linear_image(f);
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
    glint_scene *s = flat_scene(e, &mat);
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
static void test_tiny_images(void **state)
{
    test_env *e = *state;
    /* 1 x 37: its last EXR chunk zlib does not shrink (test_exr_zip_equal_size) */
    const uint32_t sizes[][2] = {{1, 1}, {1, 36}, {1, 37}, {37, 1}, {1, 1000}, {1000, 1}, {2, 3}};
    char dir[] = "/tmp/glint-stability-XXXXXX";
    assert_non_null(mkdtemp(dir));
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; ++k) {
        const uint32_t w = sizes[k][0], h = sizes[k][1];
        glint_frame *f = gradient_frame(e, w, h);
        const float *lin = linear_image(f);
        glint_image im;
        assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB8, &im), GLINT_OK);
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
        assert_int_equal(glint_read_exr(e->ctx, exr, &rw, &rh, &hdr), GLINT_OK);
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
 * glint_write_exr's compress step stores the packed bytes unless zlib makes
 * them strictly smaller: every value must come back (float bit for bit,
 * half within its rounding), and an image zlib can shrink must still be
 * written compressed. */
static void test_exr_zip_equal_size(void **state)
{
    test_env *e = *state;
    float rgb[37 * 3];
    for (int i = 0; i < 37 * 3; ++i)
        rgb[i] = 0.3f + 0.001f * (i % 100);
    char path[] = "/tmp/glint-stability-XXXXXX.exr";
    int fd = mkstemps(path, 4);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(glint_write_exr(e->ctx, path, 37, 1, rgb, GLINT_EXR_FLOAT), GLINT_OK);
    uint32_t w, h;
    float *back;
    assert_int_equal(glint_read_exr(e->ctx, path, &w, &h, &back), GLINT_OK);
    unlink(path);
    int bad_float = 0, bad_half = 0;
    for (int i = 0; i < 37 * 3; ++i) /* got: all garbage (-6.7e-37, -0.0002, ...) */
        bad_float += back[i] != rgb[i];
    glint_free(e->ctx, back);
    glint_frame *f = gradient_frame(e, 1, 37); /* as test_tiny_images would draw it */
    assert_int_equal(glint_frame_write(f, path), GLINT_OK);
    assert_int_equal(glint_read_exr(e->ctx, path, &w, &h, &back), GLINT_OK);
    unlink(path);
    const float *lin = linear_image(f);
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
    assert_int_equal(glint_write_exr(e->ctx, path, N, N, big, GLINT_EXR_FLOAT), GLINT_OK);
    size_t bytes;
    uint8_t *file = test_read_file(path, &bytes);
    assert_non_null(file);
    free(file);
    assert_true(bytes < sizeof(float) * 3 * N * N / 8);
    assert_int_equal(glint_read_exr(e->ctx, path, &w, &h, &back), GLINT_OK);
    unlink(path);
    assert_true(w == N && h == N);
    assert_memory_equal(back, big, sizeof(float) * 3 * N * N);
    glint_free(e->ctx, back);
    free(big);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_specular_exponent_zero),
        cmocka_unit_test(test_specular_exponent_huge),
        cmocka_unit_test(test_unlit_side_no_highlight),
        cmocka_unit_test(test_light_opposite_viewer),
        cmocka_unit_test(test_normals_zero_nan_unnormalized),
        cmocka_unit_test(test_light_at_vertex_every_rule),
        cmocka_unit_test(test_spot_cone_edges),
        cmocka_unit_test(test_empirical_all_zero),
        cmocka_unit_test(test_ks_plus_kd_above_one),
        cmocka_unit_test(test_bad_colours_in_file),
        cmocka_unit_test(test_ten_thousand_lights),
        cmocka_unit_test(test_float_range_in_range),
        cmocka_unit_test(test_float_range_beyond),
        cmocka_unit_test(test_gouraud_highlight_inside_triangle),
        cmocka_unit_test(test_gouraud_mach_bands),
        cmocka_unit_test(test_gouraud_quad_split),
        cmocka_unit_test(test_eye_plane_and_behind),
        cmocka_unit_test(test_coordinates_huge_and_tiny),
        cmocka_unit_test(test_default_camera_huge_bounds),
        cmocka_unit_test(test_subpixel_and_slivers),
        cmocka_unit_test(test_t_junction),
        cmocka_unit_test(test_coplanar_overlap),
        cmocka_unit_test(test_camera_inside_mesh),
        cmocka_unit_test(test_constant_images),
        cmocka_unit_test(test_hdr_out_of_gamut_and_infinite),
        cmocka_unit_test(test_tiny_images),
        cmocka_unit_test(test_exr_zip_equal_size),
    };
    if (argc > 1)
        cmocka_set_test_filter(argv[1]);
    return cmocka_run_group_tests_name("stability", tests, test_env_setup, test_env_teardown);
}
