/* test_lighting.c: the vertex stage against the float64 reference on random
 * scenes that use every light type (directional, point, smooth and Warn
 * spots, area lights), every attenuation rule and every material option
 * (constant ks and Schlick, two-sided, vertex colours), with Blinn and
 * Phong specular and local and infinite viewers. Tolerance: 1e-5 of the
 * sum of the magnitudes of the terms (the scale of float32 rounding).
 * Each scene is lit three ways: by the program specialized to its features
 * (host/program.c), by the general program (every feature compiled in),
 * and by the specialized one with no work skipped (GLINT_CULL=0), which
 * must give the same bits as the culled one. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"
#include "util.h"

static test_rng rng = {777};
static double srand1(void) { return 2 * test_rng_unit(&rng) - 1; }

typedef struct config {
    const char *name;
    glint_specular_model specular;
    int infinite_viewer;
    int lights_mask; /* bit 0 dir, 1 point, 2 spot smooth, 3 spot warn, 4 area */
    int fresnel, two_sided;
    double max_ns;
    int materials; /* 0: random kd, ks; MAT_DIFFUSE: ks = 0; MAT_AMBIENT: kd = ks = 0 */
    uint32_t lights; /* how many to add (0: 30) */
    int coherent; /* points on spheres, ring by ring (blocks of 8 neighbours), not random */
} config;
enum { MAT_DIFFUSE = 1, MAT_AMBIENT = 2 };

static glint_scene *random_scene(test_env *e, const config *cf, uint32_t nv)
{
    /* each configuration its own scene, whichever tests run before it */
    rng.state = 777;
    for (const char *c = cf->name; *c; ++c)
        rng.state = rng.state * 31u + (uint8_t)*c;
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    glint_scene_settings st = {sizeof(glint_scene_settings), {0.05f, 0.04f, 0.03f}, cf->specular, (uint32_t)cf->infinite_viewer, 0};
    assert_int_equal(glint_scene_set_settings(s, &st), GLINT_OK);
    float cam[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.3f, -0.2f, 6, 1};
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.transform = cam;
    c.znear = 0.1f;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    enum { NM = 6 };
    uint32_t mats[NM];
    for (int m = 0; m < NM; ++m) {
        glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
        for (int k = 0; k < 3; ++k) {
            md.ka[k] = (float)test_rng_unit(&rng);
            md.kd[k] = cf->materials == MAT_AMBIENT ? 0 : (float)test_rng_unit(&rng);
            md.ks[k] = cf->materials ? 0 : (float)(0.5 * test_rng_unit(&rng));
        }
        md.ns = (float)(1 + test_rng_unit(&rng) * (cf->max_ns - 1));
        if (m & 1) /* whole exponents: the kernel's squaring path */
            md.ns = roundf(md.ns);
        md.fresnel = cf->fresnel && (m & 1);
        md.double_sided = cf->two_sided && (m & 2);
        assert_int_equal(glint_scene_add_material(s, &md, &mats[m]), GLINT_OK);
    }
    /* one mesh per material: random points, random (unnormalized) normals */
    for (int m = 0; m < NM; ++m) {
        uint32_t n = nv / NM / 3 * 3; /* non-indexed: whole triangles */
        float *p = malloc(n * 12), *nn = malloc(n * 12), *col = malloc(n * 12);
        assert_non_null(p);
        assert_non_null(nn);
        assert_non_null(col);
        for (uint32_t i = 0; i < n * 3; ++i) {
            p[i] = (float)(2.5 * srand1());
            nn[i] = (float)srand1();
            col[i] = (float)(0.2 + 0.8 * test_rng_unit(&rng));
        }
        if (cf->coherent) { /* a sphere, ring after ring: each block's normals in a narrow cone */
            const double o[3] = {2 * srand1(), 1.5 * srand1(), 2 * srand1()}, r = 0.5 + 0.5 * test_rng_unit(&rng);
            const uint32_t rings = (uint32_t)sqrt(n / 2.0), seg = (n + rings - 1) / rings;
            for (uint32_t i = 0; i < n; ++i) {
                const double th = M_PI * (i / seg + 0.5) / rings, ph = 2 * M_PI * (i % seg) / seg;
                const double d[3] = {sin(th) * cos(ph), cos(th), sin(th) * sin(ph)};
                for (int k = 0; k < 3; ++k) {
                    p[3 * i + k] = (float)(o[k] + r * d[k]);
                    nn[3 * i + k] = (float)(1.3 * d[k]);
                }
            }
        }
        glint_mesh_desc md = GLINT_MESH_DESC_INIT;
        md.vertex_count = n;
        md.positions = p;
        md.normals = nn;
        md.colors = (m % 3) ? col : NULL;
        md.material = mats[m];
        assert_int_equal(glint_scene_add_mesh(s, &md), GLINT_OK);
        free(p);
        free(nn);
        free(col);
    }
    const int nl = cf->lights ? (int)cf->lights : 30;
    for (int i = 0; i < nl; ++i) {
        int kind = i % 5;
        if (!(cf->lights_mask & (1 << kind)))
            continue;
        if (kind == 4) {
            float tr[16] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 3.5f, 0, 1}; /* faces -Y */
            tr[12] = (float)srand1();
            glint_area_light_desc a = GLINT_AREA_LIGHT_DESC_INIT;
            a.transform = tr;
            a.extent[0] = 2;
            a.extent[1] = 1;
            a.samples[0] = 3;
            a.samples[1] = 2;
            a.color[0] = 1, a.color[1] = 0.9f, a.color[2] = 0.8f;
            a.intensity = (float)(5 * test_rng_unit(&rng));
            assert_int_equal(glint_scene_add_area_light(s, &a), GLINT_OK);
            continue;
        }
        glint_light_desc l = GLINT_LIGHT_DESC_INIT;
        l.type = kind == 0 ? GLINT_LIGHT_TYPE_DIRECTIONAL : kind == 1 ? GLINT_LIGHT_TYPE_POINT : GLINT_LIGHT_TYPE_SPOT;
        for (int k = 0; k < 3; ++k) {
            l.position[k] = (float)(4 * srand1());
            l.direction[k] = (float)srand1();
            l.color[k] = (float)(0.3 + test_rng_unit(&rng));
        }
        l.intensity = (float)(3 * test_rng_unit(&rng));
        int att = i / 5 % 3;
        if (kind != 0) {
            l.attenuation = att == 0 ? GLINT_ATTENUATION_INVSQ : att == 1 ? GLINT_ATTENUATION_RANGE : GLINT_ATTENUATION_EMPIRICAL;
            l.range = (float)(2 + 4 * test_rng_unit(&rng));
            l.a[0] = (float)(0.5 + test_rng_unit(&rng));
            l.a[1] = (float)test_rng_unit(&rng);
            l.a[2] = (float)test_rng_unit(&rng);
        }
        if (kind >= 2) {
            l.outer_cone = (float)(0.3 + test_rng_unit(&rng));
            l.inner_cone = (float)(l.outer_cone * test_rng_unit(&rng));
            l.warn = kind == 3;
            l.warn_exponent = (float)(1 + 30 * test_rng_unit(&rng));
            if (i & 1) /* whole exponents: the kernel's squaring path */
                l.warn_exponent = roundf(l.warn_exponent);
        }
        assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    }
    return s;
}

/* The vertex stage's output of scene s rendered with kernel features extra
 * and the lights read from global memory (local: staged in local memory,
 * and the render must say it did), lanes vertices a work-item (0: the
 * automatic width, glint__auto_lanes; the render must say which it used). */
static float *vertex_out_staged(test_env *e, glint_scene *s, const glint_kernel_features *extra,
                                bool local, uint32_t lanes)
{
    glint_render_stats st = GLINT_RENDER_STATS_INIT;
    glint_render_desc d = GLINT_RENDER_DESC_INIT;
    d.light_staging = local ? GLINT_LIGHT_STAGING_LOCAL : GLINT_LIGHT_STAGING_GLOBAL;
    d.lanes = lanes;
    glint_frame *f = test_render_with(e, s, 32, 32, &d, extra);
    assert_int_equal(glint_frame_get_stats(f, &st), GLINT_OK);
    assert_int_equal(st.light_tiles, local);
    assert_int_equal(st.lanes, lanes ? lanes : glint__auto_lanes(s, false));
    float *vout = test_vertex_out(e, s, f);
    glint_frame_destroy(f);
    return vout;
}

static float *vertex_out(test_env *e, glint_scene *s, const glint_kernel_features *extra)
{
    return vertex_out_staged(e, s, extra, false, 0);
}

/* Worst error of vout against the reference, in units of the term
 * magnitude; prints up to 5 vertices over 1e-5 and counts them in *bad. */
static double against_reference(test_env *e, const config *cf, glint_scene *s, const float *vout,
                                const char *program, int *bad, double *lit)
{
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, 32, 32, &vs), GLINT_OK);
    const uint32_t st = s->d_vstride;
    glint_kernel_features kf;
    glint__scene_kernel_features(s, &kf);
    double worst = 0;
    *lit = 0;
    (void)e;
    for (uint32_t i = 0; i < s->nv; ++i)
        for (int back = 0; back <= (kf.two_sided ? 1 : 0); ++back) {
            double want[3];
            ref_stats rs;
            const glint_material_desc *md = &s->materials[s->mat[i]];
            ref_vertex(s, &vs, i, back && md->double_sided, want, &rs);
            for (int c = 0; c < 3; ++c) {
                int field = (back ? GLINT_VOUT_BR : GLINT_VOUT_R) + c;
                double got = vout[(size_t)field * st + i];
                /* a light at the terminator may count or not (ref_stats) */
                double scale = fmax(rs.magnitude[c] + rs.ambiguous[c], 1e-30);
                double err = fmax(fabs(got - want[c]) - rs.ambiguous[c], 0) / scale;
                worst = fmax(worst, err);
                *lit += want[c] > 1e-3;
                if (err > 1e-5 && (*bad)++ < 5)
                    print_error("%s (%s program): vertex %u side %d ch %d: device %.9g, "
                                "float64 %.9g (rel err %.3g of %.3g)\n",
                                cf->name, program, i, back, c, got, want[c], err, scale);
            }
        }
    return worst;
}

/* The fraction of (block of 8 vertices, light) pairs where the light adds
 * exactly 0 at every vertex of the block in float64 (N.L <= 0, outside its
 * range or cone): the work the kernel may skip. */
static double dark_fraction(const glint_scene *s)
{
    const ref_material m = {{0, 0, 0}, {1, 1, 1}, {0, 0, 0}, 1, 0};
    const double V[3] = {0, 0, 1}, Ia[3] = {0, 0, 0};
    uint64_t dark = 0, pairs = 0;
    for (uint32_t b = 0; b + 8 <= s->nv; b += 8)
        for (uint32_t j = 0; j < s->nl; ++j, ++pairs) {
            int lit = 0;
            for (uint32_t i = b; i < b + 8 && !lit; ++i) {
                const double P[3] = {s->px[i], s->py[i], s->pz[i]}, N[3] = {s->nx[i], s->ny[i], s->nz[i]};
                double out[3];
                ref_shade(P, N, V, &m, &s->lights[j], 1, Ia, 0, out, NULL);
                lit = out[0] != 0 || out[1] != 0 || out[2] != 0;
            }
            dark += !lit;
        }
    return pairs ? (double)dark / pairs : 0;
}

static void check_config(test_env *e, const config *cf)
{
    glint_scene *s = random_scene(e, cf, cf->lights > 1000 ? 1200 : 6000);
    glint_kernel_features general = {0}, no_cull = {0};
    general.general = true;
    no_cull.no_cull = true;
    float *spec = vertex_out(e, s, NULL), *gen = vertex_out(e, s, &general),
          *all = vertex_out(e, s, &no_cull), *tiles = vertex_out_staged(e, s, NULL, true, 0);
    /* the other vertex width than the automatic one (both are in use: 16
     * on AVX-512 CPUs for large scenes, 8 elsewhere), staged or not by turns */
    const uint32_t other = glint__auto_lanes(s, false) == 16 ? 8 : 16;
    float *wide = vertex_out_staged(e, s, NULL, cf->lights_mask % 2 == 1, other);
    int bad = 0;
    double lit, lit_gen;
    double worst = against_reference(e, cf, s, spec, "specialized", &bad, &lit);
    double worst_gen = against_reference(e, cf, s, gen, "general", &bad, &lit_gen);
    printf("  %-30s worst error %.3g (general %.3g) of the term magnitude (%.0f lit channels)\n",
           cf->name, worst, worst_gen, lit);
    assert_int_equal(bad, 0);
    assert_true(lit > s->nv / 2); /* most vertices are really lit */
    if (cf->coherent) { /* the block test has work: culled must still equal unculled */
        const double dark = dark_fraction(s);
        printf("  %-30s %.0f%% of the (block, light) pairs are exactly dark\n", "", 100 * dark);
        assert_true(dark > 0.3);
    }
    /* skipping work whose value is exactly 0 changes no bit, and neither
     * does staging the lights in local memory (the vertex count leaves the
     * last work-group partly past the vertices) or the vertex width (the
     * blocks' bounds cover 8 or 16 points; the count leaves the last block
     * partly past the vertices) */
    glint_kernel_features kf;
    glint__scene_kernel_features(s, &kf);
    assert_true(s->nv % 64 != 0 && s->nv % 16 != 0);
    const int fields = kf.two_sided ? GLINT_VOUT_FIELDS : GLINT_VOUT_FIELDS_ONE_SIDED;
    for (int fi = 0; fi < fields; ++fi) { /* the vertices, not the stride's padding */
        assert_memory_equal(spec + (size_t)fi * s->d_vstride, all + (size_t)fi * s->d_vstride,
                            s->nv * sizeof *spec);
        assert_memory_equal(spec + (size_t)fi * s->d_vstride, tiles + (size_t)fi * s->d_vstride,
                            s->nv * sizeof *spec);
        assert_memory_equal(spec + (size_t)fi * s->d_vstride, wide + (size_t)fi * s->d_vstride,
                            s->nv * sizeof *spec);
    }
    free(wide);
    free(tiles);
    free(spec);
    free(gen);
    free(all);
    glint_scene_destroy(s);
}

static void test_all_features_blinn(void **state)
{
    config cf = {"all lights, Blinn, local", GLINT_SPECULAR_MODEL_BLINN, 0, 31, 1, 1, 32, 0, 0, 0};
    check_config(*state, &cf);
}
/* Blocks of neighbouring points (as real meshes give): the kernel's block
 * test skips most of the lights there; the result must be the same bits as
 * the unculled kernel's, and match the reference. */
static void test_coherent_blinn(void **state)
{
    config cf = {"coherent spheres, Blinn, local", GLINT_SPECULAR_MODEL_BLINN, 0, 31, 1, 1, 64, 0, 64, 1};
    check_config(*state, &cf);
}
static void test_coherent_phong_infinite(void **state)
{
    config cf = {"coherent spheres, Phong, inf.", GLINT_SPECULAR_MODEL_PHONG, 1, 15, 0, 1, 64, 0, 64, 1};
    check_config(*state, &cf);
}
static void test_all_features_phong(void **state)
{
    config cf = {"all lights, Phong, local", GLINT_SPECULAR_MODEL_PHONG, 0, 31, 1, 1, 32, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_infinite_viewer(void **state)
{
    config cf = {"all lights, Blinn, infinite", GLINT_SPECULAR_MODEL_BLINN, 1, 31, 1, 0, 32, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_phong_infinite_fresnel(void **state)
{
    config cf = {"all lights, Phong, infinite", GLINT_SPECULAR_MODEL_PHONG, 1, 31, 1, 1, 32, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_directional_only(void **state)
{
    config cf = {"directional, constant ks", GLINT_SPECULAR_MODEL_BLINN, 1, 1, 0, 0, 32, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_directional_local_fresnel(void **state)
{
    config cf = {"directional, local, fresnel", GLINT_SPECULAR_MODEL_BLINN, 0, 1, 1, 1, 64, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_points_no_spot(void **state)
{
    config cf = {"point lights, fresnel", GLINT_SPECULAR_MODEL_BLINN, 0, 2, 1, 0, 32, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_smooth_spots_only(void **state)
{
    config cf = {"smooth spots only", GLINT_SPECULAR_MODEL_BLINN, 0, 4, 0, 0, 32, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_warn_spots_only(void **state)
{
    config cf = {"Warn spots only", GLINT_SPECULAR_MODEL_BLINN, 0, 8, 0, 0, 32, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_area_lights_only(void **state)
{
    config cf = {"area lights only", GLINT_SPECULAR_MODEL_PHONG, 0, 16, 0, 1, 32, 0, 0, 0};
    check_config(*state, &cf);
}
static void test_diffuse_only(void **state) /* ks = 0 everywhere: no specular code */
{
    config cf = {"ks = 0, all lights", GLINT_SPECULAR_MODEL_BLINN, 0, 31, 0, 1, 32, MAT_DIFFUSE, 0, 0};
    check_config(*state, &cf);
}
static void test_ambient_only(void **state) /* kd = ks = 0: no light loop */
{
    config cf = {"kd = ks = 0, all lights", GLINT_SPECULAR_MODEL_BLINN, 0, 31, 0, 0, 32, MAT_AMBIENT, 0, 0};
    check_config(*state, &cf);
}
static void test_ten_thousand_lights(void **state)
{
    config cf = {"10^4 lights, all kinds", GLINT_SPECULAR_MODEL_BLINN, 0, 31, 1, 0, 64, 0, 10000, 0};
    check_config(*state, &cf);
}

/* The headlight of a scene without lights: V.N lighting only from the eye. */
static void test_headlight(void **state)
{
    config cf = {"no lights (headlight)", GLINT_SPECULAR_MODEL_BLINN, 0, 0, 0, 1, 16, 0, 0, 0};
    check_config(*state, &cf);
}

/* The area light quality knob (glint_scene_set_area_samples): one 2 x 2
 * area light 0.6 above a 24 x 24 grid of vertices; the vertex stage at
 * n x n samples against a dense float64 reference (64 x 64 samples). The
 * midpoint rule's error falls about 4x per doubling of n once the samples
 * resolve the light's size against its distance. */
static void test_area_samples_converge(void **state)
{
    test_env *e = *state;
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    float cam[16] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 5, 0, 1}; /* looks down -Y */
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.transform = cam;
    c.znear = 0.1f;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
    md.kd[0] = md.kd[1] = md.kd[2] = 0.7f;
    md.ks[0] = md.ks[1] = md.ks[2] = 0.3f;
    md.ns = 8;
    uint32_t mat;
    assert_int_equal(glint_scene_add_material(s, &md, &mat), GLINT_OK);
    enum { G = 24, NV = 3 * G * G };
    static float p[3 * NV], nn[3 * NV];
    for (int k = 0; k < G * G; ++k)
        for (int c3 = 0; c3 < 3; ++c3) { /* each vertex three times: a point triangle */
            float *q = p + 9 * k + 3 * c3, *m = nn + 9 * k + 3 * c3;
            q[0] = -2 + 4 * (k % G + 0.5f) / G, q[1] = 0, q[2] = -2 + 4 * (k / G + 0.5f) / G;
            m[0] = 0, m[1] = 1, m[2] = 0;
        }
    glint_mesh_desc mesh = GLINT_MESH_DESC_INIT;
    mesh.vertex_count = NV;
    mesh.positions = p;
    mesh.normals = nn;
    mesh.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &mesh), GLINT_OK);
    float tr[16] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0.3f, 0.6f, 0, 1}; /* faces -Y */
    glint_area_light_desc a = GLINT_AREA_LIGHT_DESC_INIT;
    a.transform = tr;
    a.extent[0] = a.extent[1] = 2;
    a.samples[0] = a.samples[1] = 1;
    a.intensity = 4;
    assert_int_equal(glint_scene_add_area_light(s, &a), GLINT_OK);
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, 32, 32, &vs), GLINT_OK);
    /* the dense reference */
    assert_int_equal(glint_scene_set_area_samples(s, 64), GLINT_OK);
    assert_int_equal(s->nl, 64 * 64);
    static double ref[NV];
    double ref2 = 0;
    for (uint32_t i = 0; i < s->nv; ++i) {
        double want[3];
        ref_stats rs;
        ref_vertex(s, &vs, i, 0, want, &rs);
        ref[i] = want[0];
        ref2 += want[0] * want[0];
    }
    const double ref_rms = sqrt(ref2 / s->nv);
    const uint32_t ns[] = {1, 2, 4, 8, 16, 32};
    double err[6];
    printf("  area light samples: relative RMS error against 64 x 64 (float64)\n");
    for (int k = 0; k < 6; ++k) {
        assert_int_equal(glint_scene_set_area_samples(s, ns[k]), GLINT_OK);
        assert_int_equal(s->nl, ns[k] * ns[k]);
        assert_int_equal(s->area_lights, 1);
        float *vout = vertex_out(e, s, NULL);
        double e2 = 0;
        for (uint32_t i = 0; i < s->nv; ++i) {
            double d = vout[(size_t)GLINT_VOUT_R * s->d_vstride + i] - ref[i];
            e2 += d * d;
        }
        free(vout);
        err[k] = sqrt(e2 / s->nv) / ref_rms;
        printf("    %2u x %-2u  %.3g\n", ns[k], ns[k], err[k]);
        if (k)
            assert_true(err[k] < err[k - 1]); /* more samples, less error */
    }
    assert_true(err[5] < err[2] / 20); /* 4 -> 32: about 64x by the midpoint rule */
    assert_true(err[0] > 0.05);        /* one sample is visibly wrong this close */
    /* 0 restores the light's own samples (1 x 1) */
    assert_int_equal(glint_scene_set_area_samples(s, 0), GLINT_OK);
    assert_int_equal(s->nl, 1);
    assert_int_equal(glint_scene_set_area_samples(s, 2000), GLINT_ERROR_TOO_LARGE);
    assert_int_equal(s->nl, 1);
    glint_scene_destroy(s);
}

/* The light order the kernel sums in: classes, scene order within a
 * class; deterministic. And the device layout: 8 lights a group, lane by
 * lane, each group of one class (a class's last group padded, the padding
 * not live and of the group's class), the groups in light order. */
static void test_light_order(void **state)
{
    (void)state;
    enum { N = 20 };
    glint_gpu_light in[N] = {{0}}, out[N];
    const uint32_t kinds[7] = {GLINT_L_SPOT_WARN, GLINT_L_POINT, GLINT_L_DIRECTIONAL, GLINT_L_POINT,
                               GLINT_L_SPOT_WARN, GLINT_L_POINT, GLINT_L_SPOT_SMOOTH};
    for (int i = 0; i < N; ++i) {
        in[i].type = kinds[i % 7];
        in[i].att = in[i].type == GLINT_L_DIRECTIONAL ? GLINT_A_NONE : GLINT_A_INVSQ;
        in[i].warn_p = i == 4 ? 1.0f : 8.0f; /* light 4: an area sample (p = 1) */
        in[i].color[0] = (float)(i + 1);
        in[i].p[1] = (float)(100 + i);
    }
    glint__lights_ordered(in, 7, out);
    /* directional, points (scene order), smooth, Warn p 8, Warn p 1 */
    const int want[7] = {2, 1, 3, 5, 6, 0, 4};
    for (int i = 0; i < 7; ++i)
        assert_int_equal((int)out[i].color[0], want[i] + 1);
    glint__lights_ordered(in, N, out);
    /* classes of 3 directional, 9 point (a full group and one more), 2
     * smooth, 5 Warn p 8, 1 Warn p 1: 6 groups */
    assert_int_equal(glint__light_groups(out, N), 6);
    assert_int_equal(glint__light_groups(out, 0), 1);
    glint_gpu_light8 g[6];
    glint__lights_pack(out, N, g);
    int next = 0; /* the next light of out, in order */
    for (int gi = 0; gi < 6; ++gi) {
        const glint_gpu_light8 *h = &g[gi];
        assert_int_equal(h->live[0], ~0u); /* lane 0 is a light */
        for (int k = 0; k < 8; ++k) {
            /* one class per group */
            assert_int_equal(h->type[k], h->type[0]);
            assert_int_equal(h->att[k], h->att[0]);
            assert_true((h->warn_p[k] == 1.0f) == (h->warn_p[0] == 1.0f));
            if (!h->live[k]) { /* padding: nothing in it, to the group's end */
                assert_true(h->cr[k] == 0 && h->py[k] == 0);
                assert_true(k == 7 || !h->live[k + 1]);
                continue;
            }
            assert_int_equal(h->live[k], ~0u);
            assert_int_equal(h->type[k], out[next].type);
            assert_true(h->cr[k] == out[next].color[0] && h->py[k] == out[next].p[1]);
            assert_true(h->warn_p[k] == out[next].warn_p);
            ++next;
        }
    }
    assert_int_equal(next, N); /* every light, once */
    assert_true(g[1].live[7] && g[1].type[0] == GLINT_L_POINT && !g[2].live[1] &&
                g[2].type[0] == GLINT_L_POINT); /* 9 points: 8 + 1 */
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_all_features_blinn),  cmocka_unit_test(test_all_features_phong),
        cmocka_unit_test(test_infinite_viewer),     cmocka_unit_test(test_phong_infinite_fresnel),
        cmocka_unit_test(test_directional_only),    cmocka_unit_test(test_directional_local_fresnel),
        cmocka_unit_test(test_points_no_spot),      cmocka_unit_test(test_smooth_spots_only),
        cmocka_unit_test(test_warn_spots_only),     cmocka_unit_test(test_area_lights_only),
        cmocka_unit_test(test_diffuse_only),        cmocka_unit_test(test_ambient_only),
        cmocka_unit_test(test_ten_thousand_lights), cmocka_unit_test(test_headlight),
        cmocka_unit_test(test_light_order),         cmocka_unit_test(test_area_samples_converge),
        cmocka_unit_test(test_coherent_blinn),      cmocka_unit_test(test_coherent_phong_infinite),
    };
    return test_main(argc, argv, "lighting", tests, test_env_setup, test_env_teardown);
}
