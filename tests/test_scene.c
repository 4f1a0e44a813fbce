/* test_scene.c: the scene builder API (host/scene.c): world-space transform,
 * normals, validation, all-or-nothing adds, light conversion, area light
 * expansion, camera validation, features and info.
 * usage: test_scene [FILTER]   (cmocka test-name pattern) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

/* ------------------------------------------------------------ fixtures */

/* The allocator of a second, silent context, told to fail an allocation. */
static test_alloc flaky_counts;

static test_env *env; /* the group's context and its captured log */

/* Each test gets a fresh scene with one material and a clean log. */
static glint_scene *scene;

static int setup(void **state)
{
    env = *state;
    test_env_clear(env);
    flaky_counts.fail_at = 0;
    if (glint_scene_create(env->ctx, &scene) != GLINT_OK)
        return -1;
    glint_material_desc m = {sizeof(glint_material_desc), {0.1f, 0.1f, 0.1f}, {0.5f, 0.25f, 1}, {0}, 16, 0, 0, 0, 0, 0, 0};
    uint32_t idx;
    return glint_scene_add_material(scene, &m, &idx) == GLINT_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    glint_scene_destroy(scene);
    scene = NULL;
    return 0;
}

static glint_scene_info info(void)
{
    glint_scene_info i = GLINT_SCENE_INFO_INIT;
    assert_int_equal(glint_scene_get_info(scene, &i), GLINT_OK);
    return i;
}


/* One triangle in the XY plane facing +Z. */
static const float tri_pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};

static glint_mesh_desc triangle(void)
{
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = 3;
    m.positions = tri_pos;
    m.material = 0;
    return m;
}

static void normal_of(uint32_t v, float n[3])
{
    n[0] = scene->nx[v];
    n[1] = scene->ny[v];
    n[2] = scene->nz[v];
}

/* ------------------------------------------------------------ creation */

static void test_empty_scene(void **state)
{
    (void)state;
    glint_scene *s;
    assert_int_equal(glint_scene_create(env->ctx, &s), GLINT_OK);
    glint_scene_info i = GLINT_SCENE_INFO_INIT;
    assert_int_equal(glint_scene_get_info(s, &i), GLINT_OK);
    assert_int_equal(i.triangles, 0);
    assert_int_equal(i.vertices, 0);
    assert_int_equal(i.materials, 0);
    assert_int_equal(i.lights, 0);
    assert_int_equal(i.features,
                     GLINT_FEATURE_BLINN | GLINT_FEATURE_HEADLIGHT | GLINT_FEATURE_DEFAULT_CAMERA);
    for (int k = 0; k < 3; ++k) {
        assert_true(i.bounds_min[k] == 0);
        assert_true(i.bounds_max[k] == 0);
    }
    glint_scene_destroy(s);
    glint_scene_destroy(NULL);
    assert_int_equal(glint_scene_create(env->ctx, NULL), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_scene_create(NULL, &s), GLINT_ERROR_INVALID_ARGUMENT);
    assert_null(s);
    assert_int_equal(glint_scene_add_mesh(NULL, NULL), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_scene_get_info(NULL, &i), GLINT_ERROR_INVALID_ARGUMENT);
}

static void test_generation(void **state)
{
    (void)state;
    uint64_t g = scene->generation;
    glint_mesh_desc m = triangle();
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    assert_true(scene->generation > g);
    g = scene->generation;
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.intensity = 1;
    assert_int_equal(glint_scene_add_light(scene, &l), GLINT_OK);
    assert_true(scene->generation > g);
    g = scene->generation;
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    assert_int_equal(glint_scene_set_camera(scene, &c), GLINT_OK);
    assert_true(scene->generation > g);
    g = scene->generation;
    glint_scene_settings st = {sizeof(glint_scene_settings), {0.1f, 0.1f, 0.1f}, 0, 0, 0};
    assert_int_equal(glint_scene_set_settings(scene, &st), GLINT_OK);
    assert_true(scene->generation > g);
    g = scene->generation;
    glint_area_light_desc a = GLINT_AREA_LIGHT_DESC_INIT;
    assert_int_equal(glint_scene_add_area_light(scene, &a), GLINT_OK);
    assert_true(scene->generation > g);
    g = scene->generation;
    /* a failed call changes nothing */
    l.intensity = -1;
    assert_int_equal(glint_scene_add_light(scene, &l), GLINT_ERROR_INVALID_SCENE);
    assert_true(scene->generation == g);
}

/* ------------------------------------------------------------ materials */

static void test_material_validation(void **state)
{
    (void)state;
    glint_material_desc m = {sizeof(glint_material_desc), {0}, {0.5f, 0.5f, 0.5f}, {0}, 8, 0, 7, 3, 0, 0, 0};
    uint32_t idx = 99;
    assert_int_equal(glint_scene_add_material(scene, &m, &idx), GLINT_OK);
    assert_int_equal(idx, 1);
    assert_int_equal(scene->materials[1].fresnel, 1); /* flags stored as 0/1 */
    assert_int_equal(scene->materials[1].double_sided, 1);
    glint_material_desc bad = m;
    bad.kd[1] = -0.5f;
    assert_error(glint_scene_add_material(scene, &bad, &idx), GLINT_ERROR_INVALID_SCENE,
                 "kd[1] = -0.5");
    bad = m;
    bad.ns = NAN;
    assert_error(glint_scene_add_material(scene, &bad, &idx), GLINT_ERROR_INVALID_SCENE, "ns");
    bad = m;
    bad.ks[2] = INFINITY;
    assert_error(glint_scene_add_material(scene, &bad, &idx), GLINT_ERROR_INVALID_SCENE, "ks[2]");
    bad = m;
    bad.kt = 1.5f;
    assert_error(glint_scene_add_material(scene, &bad, &idx), GLINT_ERROR_INVALID_SCENE, "kt");
    assert_int_equal(info().materials, 2);
    assert_int_equal(glint_scene_add_material(scene, NULL, &idx), GLINT_ERROR_INVALID_ARGUMENT);
}

/* ------------------------------------------------------------ meshes */

static void test_mesh_transform(void **state)
{
    (void)state;
    /* scale (2, 3, 4) then translate (10, 20, 30), column-major */
    const float t[16] = {2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 10, 20, 30, 1};
    const float pos[9] = {1, 1, 1, -1, 0, 0, 0, 0, -1};
    const uint32_t idx[3] = {0, 1, 2};
    glint_mesh_desc m = {sizeof(glint_mesh_desc), 3, pos, NULL, NULL, 3, idx, 0, t};
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    assert_near(scene->px[0], 12);
    assert_near(scene->py[0], 23);
    assert_near(scene->pz[0], 34);
    assert_near(scene->px[1], 8);
    assert_near(scene->pz[2], 26);
    glint_scene_info i = info();
    assert_int_equal(i.vertices, 3);
    assert_int_equal(i.triangles, 1);
    assert_near(i.bounds_min[0], 8);
    assert_near(i.bounds_max[0], 12);
    assert_near(i.bounds_min[1], 20);
    assert_near(i.bounds_max[1], 23);
    assert_near(i.bounds_min[2], 26);
    assert_near(i.bounds_max[2], 34);
    /* the material's kd goes to every vertex, the material index too */
    assert_near(scene->kdr[2], 0.5f);
    assert_near(scene->kdg[2], 0.25f);
    assert_near(scene->kdb[2], 1);
    assert_int_equal(scene->mat[1], 0);
}

static void test_normal_matrix_nonuniform_scale(void **state)
{
    (void)state;
    /* a normal (1, 1, 0)/sqrt2 under scale (2, 1, 1) becomes the inverse
     * transpose (1/2, 1, 0), normalized: not M n */
    const float t[16] = {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const float r = (float)M_SQRT1_2;
    const float nrm[9] = {r, r, 0, r, r, 0, 0, 0, 1};
    glint_mesh_desc m = triangle();
    m.normals = nrm;
    m.transform = t;
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    float n[3];
    normal_of(0, n);
    double l = sqrt(0.25 + 1);
    assert_near(n[0], 0.5 / l);
    assert_near(n[1], 1 / l);
    assert_near(n[2], 0);
    normal_of(2, n);
    assert_near(n[2], 1);
    /* a mirroring transform keeps normals consistent with the geometry */
    const float mirror[16] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    m.transform = mirror;
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    normal_of(3, n);
    assert_near(n[0], -r);
    assert_near(n[1], r);
    assert_int_equal(env->warnings, 0);
}

static void test_computed_normals(void **state)
{
    (void)state;
    /* Two triangles of a roof: faces (0,0,1)-ish and (1,0,0)-ish, sharing the
     * edge along Y. Non-indexed: every vertex gets its own face's normal. */
    const float pos[18] = {0, 0, 0, 0, 1, 0, -1, 0, 0,  /* in the z = 0 plane */
                           0, 0, 0, 0, 0, 1, 0,  1, 0}; /* in the x = 0 plane */
    glint_mesh_desc m = {sizeof(glint_mesh_desc), 6, pos, NULL, NULL, 0, NULL, 0, NULL};
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    float n[3];
    for (int v = 0; v < 3; ++v) { /* (0,1,0) x (-1,0,0) = (0,0,1) */
        normal_of(v, n);
        assert_near(n[0], 0);
        assert_near(n[1], 0);
        assert_near(n[2], 1);
    }
    for (int v = 3; v < 6; ++v) { /* (0,0,1) x (0,1,0) = (-1,0,0) */
        normal_of(v, n);
        assert_near(n[0], -1);
        assert_near(n[2], 0);
    }
    /* Indexed, shared vertices: area-weighted average. Second face twice
     * the area of the first: shared vertices get (−2, 0, 1)/sqrt5. */
    const float pos2[12] = {0, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0, 2};
    const uint32_t idx[6] = {0, 1, 2, 0, 3, 1};
    glint_mesh_desc m2 = {sizeof(glint_mesh_desc), 4, pos2, NULL, NULL, 6, idx, 0, NULL};
    assert_int_equal(glint_scene_add_mesh(scene, &m2), GLINT_OK);
    normal_of(6 + 0, n);
    assert_near(n[0], -2 / sqrt(5));
    assert_near(n[1], 0);
    assert_near(n[2], 1 / sqrt(5));
    normal_of(6 + 2, n); /* only in the first face */
    assert_near(n[2], 1);
    normal_of(6 + 3, n); /* only in the second */
    assert_near(n[0], -1);
    assert_int_equal(info().triangles, 4);
    assert_int_equal(env->warnings, 0);
}

static void test_zero_normals_repaired(void **state)
{
    (void)state;
    const float nrm[12] = {0, 0, 0, NAN, 0, 0, 0, 1, 0, 0, 0, 0};
    const float pos[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
    const uint32_t idx[3] = {0, 1, 2};
    /* vertex 3 is used by no triangle: its computed normal is zero and kept */
    glint_mesh_desc m = {sizeof(glint_mesh_desc), 4, pos, nrm, NULL, 3, idx, 0, NULL};
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    assert_int_equal(env->warnings, 1);
    assert_contains(env->last_warning, "3 of 4");
    assert_contains(env->last_warning, "computed");
    float n[3];
    for (int v = 0; v < 2; ++v) {
        normal_of(v, n);
        assert_near(n[2], 1); /* the face normal */
    }
    normal_of(2, n); /* given, kept */
    assert_near(n[1], 1);
    normal_of(3, n);
    assert_true(n[0] == 0 && n[1] == 0 && n[2] == 0);
}

static void test_nan_position(void **state)
{
    (void)state;
    const float pos[9] = {0, 0, 0, 1, NAN, 0, 0, 1, 0};
    glint_mesh_desc m = triangle();
    m.positions = pos;
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_SCENE, "vertex 1");
    /* finite, but not after the transform */
    const float big[16] = {1e30f, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const float pos2[9] = {0, 0, 0, 1e20f, 0, 0, 0, 1, 0};
    m.positions = pos2;
    m.transform = big;
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_SCENE, "vertex 1");
    const float nan_t[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, NAN, 0, 0, 1};
    m.transform = nan_t;
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_SCENE, "transform");
    assert_int_equal(info().vertices, 0);
}

static void test_mesh_argument_errors(void **state)
{
    (void)state;
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    glint_mesh_desc m = triangle();
    m.indices = idx;
    m.index_count = 6; /* index 3 of 3 vertices */
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_SCENE, "out of range");
    m.index_count = 4;
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_ARGUMENT, "multiple of 3");
    m = triangle();
    m.material = 1;
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_ARGUMENT, "material 1");
    m = triangle();
    m.vertex_count = 2; /* non-indexed */
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_ARGUMENT, "multiple of 3");
    m = triangle();
    m.positions = NULL;
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_ARGUMENT, "positions");
    m = triangle();
    m.index_count = 3;
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_ARGUMENT, "NULL");
    /* nothing at all: fine */
    glint_mesh_desc empty = GLINT_MESH_DESC_INIT;
    assert_int_equal(glint_scene_add_mesh(scene, &empty), GLINT_OK);
    /* beyond the 32-bit ranges: refused before any data is read */
    m = triangle();
    m.vertex_count = UINT32_MAX; /* a multiple of 3 */
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_TOO_LARGE, "vertices");
    assert_int_equal(info().vertices, 0);
}

static void test_failed_add_leaves_scene_unchanged(void **state)
{
    (void)state;
    glint_mesh_desc m = triangle();
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    glint_scene_info before = info();
    float px0[3] = {scene->px[0], scene->px[1], scene->px[2]};

    /* fails on its last vertex, after the others were written */
    const float pos[12] = {100, 100, 100, 200, 200, 200, -50, 0, 0, 0, INFINITY, 0};
    const float col[12] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
    const uint32_t idx[3] = {0, 1, 2};
    glint_mesh_desc bad = {sizeof(glint_mesh_desc), 4, pos, NULL, col, 3, idx, 0, NULL};
    assert_error(glint_scene_add_mesh(scene, &bad), GLINT_ERROR_INVALID_SCENE, "vertex 3");
    /* a bad colour */
    const float badcol[9] = {1, 1, 1, 1, -1, 1, 1, 1, 1};
    bad.vertex_count = 3;
    bad.colors = badcol;
    assert_error(glint_scene_add_mesh(scene, &bad), GLINT_ERROR_INVALID_SCENE, "colour");
    /* out of memory at each allocation of an add, in turn (each on a fresh
     * scene holding one triangle, so every allocation point is reached) */
    const float many[3 * 600] = {0};
    glint_mesh_desc big = {sizeof(glint_mesh_desc), 600, many, NULL, NULL, 0, NULL, 0, NULL};
    glint_context_desc cd = GLINT_CONTEXT_DESC_INIT;
    cd.device = getenv("GLINT_DEVICE");
    cd.allocator = test_alloc_hooks(&flaky_counts);
    glint_context *flaky;
    assert_int_equal(glint_context_create(&cd, &flaky), GLINT_OK);
    long n = 1;
    for (; n < 50; ++n) {
        glint_scene *s2;
        assert_int_equal(glint_scene_create(flaky, &s2), GLINT_OK);
        uint32_t idx2;
        glint_material_desc md = {sizeof(glint_material_desc), {0}, {1, 1, 1}, {0}, 1, 0, 0, 0, 0, 0, 0};
        assert_int_equal(glint_scene_add_material(s2, &md, &idx2), GLINT_OK);
        assert_int_equal(glint_scene_add_mesh(s2, &m), GLINT_OK);
        glint_scene_info i0 = GLINT_SCENE_INFO_INIT, i1 = GLINT_SCENE_INFO_INIT;
        assert_int_equal(glint_scene_get_info(s2, &i0), GLINT_OK);
        flaky_counts.fail_at = flaky_counts.allocs + n; /* the n-th allocation from here */
        glint_result r = glint_scene_add_mesh(s2, &big); /* 600 vertices: the arrays grow */
        flaky_counts.fail_at = 0;
        assert_int_equal(glint_scene_get_info(s2, &i1), GLINT_OK);
        glint_scene_destroy(s2);
        if (r == GLINT_OK) { /* the n-th allocation is beyond this add's */
            assert_int_equal(i1.vertices, 603);
            break;
        }
        assert_int_equal(r, GLINT_ERROR_OUT_OF_MEMORY);
        assert_memory_equal(&i1, &i0, sizeof i1);
    }
    glint_context_destroy(flaky);
    assert_true(n > 10 && n < 50); /* 10 vertex arrays, indices, normals at least */
    glint_scene_info now = info();
    assert_memory_equal(&now, &before, sizeof now);

    /* the first mesh is intact, the next add indexes after the successful ones */
    assert_true(scene->px[0] == px0[0] && scene->px[1] == px0[1] && scene->px[2] == px0[2]);
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    assert_int_equal(info().triangles, 2);
    assert_int_equal(scene->idx[3], 3);
    assert_int_equal(scene->idx[5], 5);
    assert_near(info().bounds_max[0], 1);
}

static void test_vertex_colors(void **state)
{
    (void)state;
    const float col[9] = {1, 0.5f, 0, 0, 0, 0, 2, 2, 2};
    glint_mesh_desc m = triangle();
    m.colors = col;
    assert_false(info().features & GLINT_FEATURE_VERTEX_COLOR);
    assert_int_equal(glint_scene_add_mesh(scene, &m), GLINT_OK);
    assert_near(scene->kdr[0], 0.5f);
    assert_near(scene->kdg[0], 0.125f);
    assert_near(scene->kdb[0], 0);
    assert_near(scene->kdb[2], 2);
    assert_true(info().features & GLINT_FEATURE_VERTEX_COLOR);
    const float nan_col[9] = {1, 1, 1, NAN, 0, 0, 1, 1, 1};
    m.colors = nan_col;
    assert_error(glint_scene_add_mesh(scene, &m), GLINT_ERROR_INVALID_SCENE, "vertex 1");
}

/* ------------------------------------------------------------ lights */

static void test_light_conversion(void **state)
{
    (void)state;
    glint_light_desc d = GLINT_LIGHT_DESC_INIT;
    d.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    d.direction[1] = -2;
    d.intensity = 3;
    d.range = 5; /* ignored: directional lights never attenuate */
    assert_int_equal(glint_scene_add_light(scene, &d), GLINT_OK);
    const glint_gpu_light *g = &scene->lights[0];
    assert_int_equal(g->type, GLINT_L_DIRECTIONAL);
    assert_int_equal(g->att, GLINT_A_NONE);
    assert_near(g->p[1], 1); /* towards the light */
    assert_near(g->axis[1], -1);
    assert_near(g->color[0], 3); /* zero colour = white */
    assert_near(g->color[2], 3);

    glint_light_desc p = GLINT_LIGHT_DESC_INIT; /* point, no range: inverse square */
    p.type = GLINT_LIGHT_TYPE_POINT;
    p.position[0] = 1;
    p.position[1] = 2;
    p.position[2] = 3;
    p.color[0] = 1;
    p.color[1] = 0.5f;
    p.intensity = 2;
    assert_int_equal(glint_scene_add_light(scene, &p), GLINT_OK);
    g = &scene->lights[1];
    assert_int_equal(g->type, GLINT_L_POINT);
    assert_int_equal(g->att, GLINT_A_INVSQ);
    assert_near(g->p[2], 3);
    assert_near(g->color[0], 2);
    assert_near(g->color[1], 1);
    assert_near(g->color[2], 0);
    p.range = 10; /* default rule with a range: the KHR window */
    assert_int_equal(glint_scene_add_light(scene, &p), GLINT_OK);
    assert_int_equal(scene->lights[2].att, GLINT_A_RANGE);
    assert_near(scene->lights[2].inv_range2, 0.01f);
    p.attenuation = GLINT_ATTENUATION_EMPIRICAL;
    p.a[0] = 1;
    p.a[1] = 0.5f;
    p.a[2] = 0.25f;
    assert_int_equal(glint_scene_add_light(scene, &p), GLINT_OK);
    assert_int_equal(scene->lights[3].att, GLINT_A_EMPIRICAL);
    assert_near(scene->lights[3].a[2], 0.25f);

    glint_light_desc s = GLINT_LIGHT_DESC_INIT;
    s.type = GLINT_LIGHT_TYPE_SPOT;
    s.direction[0] = 3; /* normalized */
    s.inner_cone = 0.2f;
    s.outer_cone = 0.5f;
    s.intensity = 1;
    assert_int_equal(glint_scene_add_light(scene, &s), GLINT_OK);
    g = &scene->lights[4];
    assert_int_equal(g->type, GLINT_L_SPOT_SMOOTH);
    assert_int_equal(g->att, GLINT_A_INVSQ);
    assert_near(g->axis[0], 1);
    assert_near(g->cos_outer, cosf(0.5f));
    assert_float_equal(g->spot_scale, 1 / (cosf(0.2f) - cosf(0.5f)), 1e-2);
    s.outer_cone = 0; /* = pi/4 */
    s.inner_cone = 0;
    s.warn = 1;
    s.warn_exponent = 8;
    s.direction[0] = 0; /* zero = (0,0,-1) */
    assert_int_equal(glint_scene_add_light(scene, &s), GLINT_OK);
    g = &scene->lights[5];
    assert_int_equal(g->type, GLINT_L_SPOT_WARN);
    assert_near(g->cos_outer, (float)M_SQRT1_2);
    assert_near(g->warn_p, 8);
    assert_near(g->axis[2], -1);
    /* inner >= outer: the smooth scale saturates instead of dividing by ~0 */
    s.warn = 0;
    s.inner_cone = s.outer_cone = 0.3f;
    assert_int_equal(glint_scene_add_light(scene, &s), GLINT_OK);
    assert_near(scene->lights[6].spot_scale, 1000);

    glint_scene_info i = info();
    assert_int_equal(i.lights, 7);
    assert_int_equal(i.punctual_lights, 7);
    assert_int_equal(i.area_lights, 0);
    uint32_t want = GLINT_FEATURE_DIRECTIONAL | GLINT_FEATURE_POINT | GLINT_FEATURE_SPOT_SMOOTH |
                    GLINT_FEATURE_SPOT_WARN | GLINT_FEATURE_ATT_INVSQ | GLINT_FEATURE_ATT_RANGE |
                    GLINT_FEATURE_ATT_EMPIRICAL | GLINT_FEATURE_BLINN |
                    GLINT_FEATURE_DEFAULT_CAMERA;
    assert_int_equal(i.features, want);
    glint_kernel_features k;
    glint__scene_kernel_features(scene, &k);
    assert_true(k.spot_smooth && k.spot_warn && k.range && k.empirical);
    assert_true(k.directional && k.positional);
    assert_false(k.diffuse || k.specular); /* no mesh uses a material yet */
    assert_false(k.fresnel || k.phong || k.infinite_viewer || k.two_sided);
}

static void test_light_validation(void **state)
{
    (void)state;
    glint_light_desc base = GLINT_LIGHT_DESC_INIT;
    base.type = GLINT_LIGHT_TYPE_POINT;
    base.intensity = 1;
    glint_light_desc d = base;
    d.color[1] = NAN;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_SCENE, "colour");
    d = base;
    d.intensity = -1;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_SCENE, "intensity");
    d = base;
    d.range = -2;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_SCENE, "range");
    d = base;
    d.attenuation = GLINT_ATTENUATION_RANGE; /* without a range */
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_SCENE, "range");
    d = base;
    d.attenuation = GLINT_ATTENUATION_EMPIRICAL;
    d.a[1] = -0.5f;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_SCENE, "a[1]");
    d = base;
    d.position[2] = INFINITY;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_SCENE, "position");
    d = base;
    d.type = GLINT_LIGHT_TYPE_SPOT;
    d.outer_cone = -1;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_SCENE, "cone");
    d.outer_cone = 0.5f;
    d.warn = 1;
    d.warn_exponent = NAN;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_SCENE, "warn_exponent");
    d = base;
    d.type = (glint_light_type)7;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_ARGUMENT, "type");
    d = base;
    d.attenuation = (glint_attenuation)9;
    assert_error(glint_scene_add_light(scene, &d), GLINT_ERROR_INVALID_ARGUMENT, "attenuation");
    /* a directional light has no position: a NaN one there is ignored */
    d = base;
    d.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    d.position[0] = NAN;
    assert_int_equal(glint_scene_add_light(scene, &d), GLINT_OK);
    assert_int_equal(info().lights, 1);
}

static void test_area_light(void **state)
{
    (void)state;
    /* rotation -90 degrees about X (local -Z -> world -Y, local Y -> world -Z)
     * then translation (1, 5, 2) */
    const float t[16] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 1, 5, 2, 1};
    glint_area_light_desc a = {sizeof(glint_area_light_desc), t, {2, 1}, {2, 3}, {1, 0.5f, 0}, 12, 0};
    assert_int_equal(glint_scene_add_area_light(scene, &a), GLINT_OK);
    glint_scene_info i = info();
    assert_int_equal(i.lights, 6);
    assert_int_equal(i.area_lights, 1);
    assert_int_equal(i.punctual_lights, 0);
    assert_true(i.features & GLINT_FEATURE_AREA);
    assert_true(i.features & GLINT_FEATURE_ATT_INVSQ);
    assert_false(i.features & GLINT_FEATURE_HEADLIGHT);
    for (uint32_t j = 0, k = 0; j < 3; ++j)
        for (uint32_t c = 0; c < 2; ++c, ++k) {
            const glint_gpu_light *g = &scene->lights[k];
            double lx = ((c + 0.5) / 2 - 0.5) * 2, ly = ((j + 0.5) / 3 - 0.5) * 1;
            assert_near(g->p[0], 1 + lx);
            assert_near(g->p[1], 5);
            assert_near(g->p[2], 2 - ly);
            assert_int_equal(g->type, GLINT_L_SPOT_WARN);
            assert_int_equal(g->att, GLINT_A_INVSQ);
            assert_near(g->warn_p, 1);
            assert_near(g->cos_outer, 0);
            assert_near(g->axis[0], 0);
            assert_near(g->axis[1], -1);
            assert_near(g->axis[2], 0);
            assert_near(g->color[0], 2); /* 12 / 6 samples */
            assert_near(g->color[1], 1);
            assert_near(g->color[2], 0);
        }
    glint_kernel_features k;
    glint__scene_kernel_features(scene, &k);
    assert_true(k.spot_warn && k.positional && !k.spot_smooth);
    /* defaults: identity, 1 x 1, one sample, white */
    glint_area_light_desc def = GLINT_AREA_LIGHT_DESC_INIT;
    def.intensity = 1;
    assert_int_equal(glint_scene_add_area_light(scene, &def), GLINT_OK);
    const glint_gpu_light *g = &scene->lights[6];
    assert_near(g->p[0], 0);
    assert_near(g->axis[2], -1);
    assert_near(g->color[1], 1);
    assert_int_equal(info().lights, 7);
    /* errors */
    glint_area_light_desc bad = def;
    bad.samples[0] = bad.samples[1] = 100000;
    assert_error(glint_scene_add_area_light(scene, &bad), GLINT_ERROR_TOO_LARGE, "samples");
    bad = def;
    bad.intensity = NAN;
    assert_error(glint_scene_add_area_light(scene, &bad), GLINT_ERROR_INVALID_SCENE, "intensity");
    const float flat[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
    bad = def;
    bad.transform = flat;
    assert_error(glint_scene_add_area_light(scene, &bad), GLINT_ERROR_INVALID_SCENE, "-Z");
    assert_int_equal(info().lights, 7);
    assert_int_equal(info().area_lights, 2);
}

/* ------------------------------------------------------------ camera, settings */

static void test_camera_validation(void **state)
{
    (void)state;
    const float t[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1};
    glint_camera_desc c = {sizeof(glint_camera_desc), GLINT_CAMERA_TYPE_PERSPECTIVE, t, 0, 0, 0, 0};
    assert_int_equal(glint_scene_set_camera(scene, &c), GLINT_OK); /* all defaults */
    assert_true(scene->camera.present);
    assert_float_equal(scene->camera.yfov, M_PI / 4, 1e-9);
    assert_float_equal(scene->camera.znear, 0.1, 1e-9);
    assert_true(scene->camera.zfar == 0);
    assert_true(scene->camera.world[12] == 1 && scene->camera.world[14] == 3);
    assert_false(info().features & (GLINT_FEATURE_DEFAULT_CAMERA | GLINT_FEATURE_ORTHOGRAPHIC));

    glint_camera_desc bad = c;
    bad.znear = -1;
    assert_error(glint_scene_set_camera(scene, &bad), GLINT_ERROR_INVALID_SCENE, "znear");
    bad = c;
    bad.znear = 1;
    bad.zfar = 0.5f;
    assert_error(glint_scene_set_camera(scene, &bad), GLINT_ERROR_INVALID_SCENE, "zfar");
    bad = c;
    bad.yfov = 4;
    assert_error(glint_scene_set_camera(scene, &bad), GLINT_ERROR_INVALID_SCENE, "yfov");
    const float singular[16] = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    bad = c;
    bad.transform = singular;
    assert_error(glint_scene_set_camera(scene, &bad), GLINT_ERROR_INVALID_SCENE, "singular");
    bad.type = (glint_camera_type)5;
    assert_error(glint_scene_set_camera(scene, &bad), GLINT_ERROR_INVALID_ARGUMENT, "type");

    glint_camera_desc o = {sizeof(glint_camera_desc), GLINT_CAMERA_TYPE_ORTHOGRAPHIC, NULL, 0, 2, 0, 50};
    assert_int_equal(glint_scene_set_camera(scene, &o), GLINT_OK);
    assert_true(scene->camera.type == GLINT_CAMERA_TYPE_ORTHOGRAPHIC);
    assert_true(scene->camera.ymag == 2 && scene->camera.znear == 0 && scene->camera.zfar == 50);
    assert_true(info().features & GLINT_FEATURE_ORTHOGRAPHIC);
    glint_camera_desc ob = o;
    ob.zfar = 0; /* an orthographic camera needs a far plane */
    assert_error(glint_scene_set_camera(scene, &ob), GLINT_ERROR_INVALID_SCENE, "zfar");
    ob = o;
    ob.ymag = -1;
    assert_error(glint_scene_set_camera(scene, &ob), GLINT_ERROR_INVALID_SCENE, "ymag");
    /* the failed calls kept the orthographic camera */
    assert_true(scene->camera.type == GLINT_CAMERA_TYPE_ORTHOGRAPHIC && scene->camera.ymag == 2);
}

static void test_settings_and_material_features(void **state)
{
    (void)state;
    glint_scene_settings st = {sizeof(glint_scene_settings), {0, 0.1f, 0}, GLINT_SPECULAR_MODEL_PHONG, 1, 0};
    assert_int_equal(glint_scene_set_settings(scene, &st), GLINT_OK);
    uint32_t f = info().features;
    assert_true(f & GLINT_FEATURE_AMBIENT);
    assert_true(f & GLINT_FEATURE_PHONG);
    assert_false(f & GLINT_FEATURE_BLINN);
    assert_true(f & GLINT_FEATURE_INFINITE_VIEWER);
    glint_kernel_features k;
    glint__scene_kernel_features(scene, &k);
    assert_true(k.phong && k.infinite_viewer);
    st.ambient[0] = NAN;
    assert_error(glint_scene_set_settings(scene, &st), GLINT_ERROR_INVALID_SCENE, "ambient");
    st.ambient[0] = 0;
    st.specular = (glint_specular_model)3;
    assert_error(glint_scene_set_settings(scene, &st), GLINT_ERROR_INVALID_ARGUMENT, "specular");

    /* material features count once a mesh uses the material */
    glint_material_desc m = {sizeof(glint_material_desc), {0}, {1, 1, 1}, {0.5f, 0, 0}, 10, 0.25f, 1, 1, 0, 0, 0};
    uint32_t idx;
    assert_int_equal(glint_scene_add_material(scene, &m, &idx), GLINT_OK);
    const uint32_t mf = GLINT_FEATURE_FRESNEL | GLINT_FEATURE_SPECULAR | GLINT_FEATURE_TWO_SIDED |
                        GLINT_FEATURE_TRANSMISSION;
    glint_scene_info i = info();
    assert_int_equal(i.features & mf, 0);
    assert_int_equal(i.transmissive_materials, 1);
    glint_mesh_desc t = triangle();
    t.material = idx;
    assert_int_equal(glint_scene_add_mesh(scene, &t), GLINT_OK);
    assert_int_equal(info().features & mf, mf);
    glint__scene_kernel_features(scene, &k);
    assert_true(k.fresnel && k.two_sided);
    assert_false(k.spot_smooth || k.spot_warn || k.range || k.empirical);
}

static void test_feature_names(void **state)
{
    (void)state;
    const char *seen[32] = {0};
    for (uint32_t b = 0; b < 22; ++b) {
        const char *n = glint_feature_name(1u << b);
        assert_non_null(n);
        for (uint32_t j = 0; j < b; ++j)
            assert_string_not_equal(n, seen[j]);
        seen[b] = n;
    }
    assert_string_equal(glint_feature_name(GLINT_FEATURE_SPOT_WARN), "spot-warn");
    assert_string_equal(glint_feature_name(GLINT_FEATURE_DEFAULT_CAMERA), "default-camera");
    assert_null(glint_feature_name(0));
    assert_null(glint_feature_name(3));
    assert_string_equal(glint_feature_name(GLINT_FEATURE_DIFFUSE), "diffuse");
    assert_string_equal(glint_feature_name(GLINT_FEATURE_SHADOWS), "shadows");
    assert_null(glint_feature_name(1u << 22));
}

int main(int argc, char **argv)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(test_empty_scene),
        T(test_generation),
        T(test_material_validation),
        T(test_mesh_transform),
        T(test_normal_matrix_nonuniform_scale),
        T(test_computed_normals),
        T(test_zero_normals_repaired),
        T(test_nan_position),
        T(test_mesh_argument_errors),
        T(test_failed_add_leaves_scene_unchanged),
        T(test_vertex_colors),
        T(test_light_conversion),
        T(test_light_validation),
        T(test_area_light),
        T(test_camera_validation),
        T(test_settings_and_material_features),
        T(test_feature_names),
    };
#undef T
    return test_main(argc, argv, "scene", tests, test_env_setup, test_env_teardown);
}
