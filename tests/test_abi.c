/* test_abi.c: the public ABI (include/glint.h, "Versioned structs"): a
 * caller built against an older header, whose structs end earlier, keeps
 * working (its missing fields take their defaults, results are written
 * only up to its size); a newer caller's unknown fields are refused unless
 * zero; a struct left uninitialized (size 0) is refused with a message
 * naming it, by every function that takes one; the last error's message is
 * readable without a log callback; the version is the header's. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

/* A scene of two triangles with a specular highlight: per-pixel shading
 * shows something Gouraud does not, so a desc field that is dropped shows. */
static glint_scene *quad_scene(test_env *e)
{
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
    md.kd[0] = md.kd[1] = md.kd[2] = 0.5f;
    md.ks[0] = md.ks[1] = md.ks[2] = 0.8f;
    md.ns = 60;
    uint32_t m;
    assert_int_equal(glint_scene_add_material(s, &md, &m), GLINT_OK);
    const float p[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    glint_mesh_desc mesh = GLINT_MESH_DESC_INIT;
    mesh.vertex_count = 4;
    mesh.positions = p;
    mesh.index_count = 6;
    mesh.indices = idx;
    mesh.material = m;
    assert_int_equal(glint_scene_add_mesh(s, &mesh), GLINT_OK);
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_POINT;
    l.position[2] = 1.5f;
    l.intensity = 3;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    const float cam[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 3, 1};
    c.transform = cam;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
    return s;
}

/* The render desc as a caller built before `encode` was added would have
 * it: the same fields, in the same places, ending earlier. */
typedef struct older_render_desc {
    size_t size;
    glint_interp interp;
    glint_shading shading;
    uint32_t local_size;
    glint_kernel kernel;
    glint_light_staging light_staging;
} older_render_desc;

/* And a newer caller's, with a field this library does not know. */
typedef struct newer_render_desc {
    glint_render_desc known;
    uint64_t future;
} newer_render_desc;

static void test_older_and_newer_render_desc(void **state)
{
    test_env *e = *state, *env = e; /* assert_error's name */
    enum { W = 48, H = 32 };
    glint_scene *s = quad_scene(e);
    glint_render_desc cur = GLINT_RENDER_DESC_INIT;
    cur.shading = GLINT_SHADING_PHONG;
    glint_frame *f = test_render(e, s, W, H, &cur);
    uint8_t *want = test_rgb8_copy(f), *gouraud;
    glint_render_desc plain = GLINT_RENDER_DESC_INIT;
    assert_int_equal(glint_render(e->ctx, s, &plain, f), GLINT_OK);
    gouraud = test_rgb8_copy(f);
    assert_memory_not_equal(want, gouraud, W * H * 3); /* the shading field shows */
    /* older: its fields read, the missing encode the default */
    older_render_desc old = {sizeof old, GLINT_INTERP_PERSPECTIVE, GLINT_SHADING_PHONG, 0, 0, 0};
    assert_int_equal(glint_render(e->ctx, s, (const glint_render_desc *)&old, f), GLINT_OK);
    uint8_t *got = test_rgb8_copy(f);
    assert_memory_equal(got, want, W * H * 3);
    free(got);
    /* newer: accepted while its unknown field is zero, refused when set */
    newer_render_desc nd;
    memset(&nd, 0, sizeof nd);
    nd.known = cur;
    nd.known.size = sizeof nd;
    assert_int_equal(glint_render(e->ctx, s, &nd.known, f), GLINT_OK);
    got = test_rgb8_copy(f);
    assert_memory_equal(got, want, W * H * 3);
    free(got);
    nd.future = 1;
    test_env_clear(e);
    char msg[96];
    snprintf(msg, sizeof msg, "glint_render_desc of %zu bytes sets fields this library",
             sizeof nd);
    assert_error(glint_render(e->ctx, s, &nd.known, f), GLINT_ERROR_UNSUPPORTED, msg);
    free(want);
    free(gouraud);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* The material desc of 0.2.0, before the glass parameters (ior, thickness,
 * frost) were added at its end: a real older struct. */
typedef struct older_material_desc {
    size_t size;
    float ka[3], kd[3], ks[3];
    float ns, kt;
    uint32_t fresnel, double_sided;
} older_material_desc;

static void test_older_material_desc(void **state)
{
    test_env *e = *state;
    glint_scene *s;
    assert_int_equal(glint_scene_create(e->ctx, &s), GLINT_OK);
    older_material_desc old;
    memset(&old, 0, sizeof old);
    old.size = sizeof old;
    old.kd[0] = 0.5f;
    old.kt = 0.25f;
    assert_true(sizeof old < sizeof(glint_material_desc));
    uint32_t m;
    assert_int_equal(glint_scene_add_material(s, (const glint_material_desc *)&old, &m), GLINT_OK);
    assert_float_equal(s->materials[m].kd[0], 0.5f, 0);
    assert_float_equal(s->materials[m].kt, 0.25f, 0);
    assert_float_equal(s->materials[m].ior, 1.5f, 0); /* the fields it lacks: defaults */
    assert_float_equal(s->materials[m].thickness, 0, 0);
    assert_float_equal(s->materials[m].frost, 0, 0);
    glint_scene_destroy(s);
}

/* The stats as a caller built before device_bytes was added has them. */
typedef struct older_render_stats {
    size_t size;
    double frame_ms, upload_ms;
    double vertex_ms, setup_ms, bin_ms, raster_ms, output_ms;
    double shade_ms;
    double build_ms;
    uint64_t vertex_light_evals;
    uint32_t light_tiles;
} older_render_stats;

static void test_older_stats_and_info(void **state)
{
    test_env *e = *state;
    glint_scene *s = quad_scene(e);
    glint_frame *f = test_render(e, s, 16, 16, NULL);
    glint_render_stats full = test_stats(f);
    unsigned char buf[sizeof(older_render_stats) + 32];
    memset(buf, 0xa5, sizeof buf);
    older_render_stats old;
    memset(&old, 0, sizeof old);
    old.size = sizeof old;
    memcpy(buf, &old, sizeof old.size);
    assert_int_equal(glint_frame_get_stats(f, (glint_render_stats *)buf), GLINT_OK);
    memcpy(&old, buf, sizeof old);
    assert_int_equal(old.size, sizeof old);
    assert_true(old.frame_ms == full.frame_ms && old.raster_ms == full.raster_ms);
    assert_int_equal(old.vertex_light_evals, full.vertex_light_evals);
    assert_true(full.device_bytes > 0);
    for (size_t i = offsetof(older_render_stats, light_tiles) + sizeof old.light_tiles;
         i < sizeof buf; ++i)
        if (buf[i] != 0xa5 && i >= sizeof old) /* its padding may be written, nothing past it */
            fail_msg("byte %zu past the caller's %zu-byte struct was written", i, sizeof old);
    /* the scene info of a caller that knows the counts but not the features and bounds */
    struct {
        size_t size;
        uint32_t triangles, vertices;
    } small = {sizeof small, 0, 0};
    unsigned char ibuf[sizeof small + 16];
    memset(ibuf, 0x5a, sizeof ibuf);
    memcpy(ibuf, &small, sizeof small);
    assert_int_equal(glint_scene_get_info(s, (glint_scene_info *)ibuf), GLINT_OK);
    memcpy(&small, ibuf, sizeof small);
    assert_int_equal(small.triangles, 2);
    assert_int_equal(small.vertices, 4);
    for (size_t i = sizeof small; i < sizeof ibuf; ++i)
        assert_int_equal(ibuf[i], 0x5a);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* Every function that takes a versioned struct refuses one of size 0,
 * naming the struct. */
static void test_uninitialized_refused(void **state)
{
    test_env *e = *state, *env = e; /* assert_error's name */
    glint_scene *s = quad_scene(e);
    glint_frame *f = test_render(e, s, 16, 16, NULL);
    const glint_result bad = GLINT_ERROR_INVALID_ARGUMENT;
    glint_context *ctx = NULL;
    glint_context_desc cd;
    memset(&cd, 0, sizeof cd);
    assert_int_equal(glint_context_create(&cd, &ctx), bad);
    assert_null(ctx);
    assert_contains(glint_context_get_last_error(NULL, NULL), "glint_context_desc.size is 0");
    glint_device_info di[2];
    memset(di, 0, sizeof di);
    uint32_t n;
    assert_int_equal(glint_device_list(di, 2, &n), bad);
    assert_contains(glint_context_get_last_error(NULL, NULL), "glint_device_info.size is 0");
#define ZERO(type, var) \
    type var;           \
    memset(&var, 0, sizeof var)
    ZERO(glint_material_desc, md);
    uint32_t idx;
    test_env_clear(e);
    assert_error(glint_scene_add_material(s, &md, &idx), bad, "glint_material_desc.size is 0");
    ZERO(glint_mesh_desc, mesh);
    test_env_clear(e);
    assert_error(glint_scene_add_mesh(s, &mesh), bad, "glint_mesh_desc.size is 0");
    ZERO(glint_light_desc, l);
    test_env_clear(e);
    assert_error(glint_scene_add_light(s, &l), bad, "glint_light_desc.size is 0");
    ZERO(glint_area_light_desc, a);
    test_env_clear(e);
    assert_error(glint_scene_add_area_light(s, &a), bad, "glint_area_light_desc.size is 0");
    ZERO(glint_camera_desc, c);
    test_env_clear(e);
    assert_error(glint_scene_set_camera(s, &c), bad, "glint_camera_desc.size is 0");
    ZERO(glint_scene_settings, st);
    test_env_clear(e);
    assert_error(glint_scene_set_settings(s, &st), bad, "glint_scene_settings.size is 0");
    ZERO(glint_scene_info, info);
    test_env_clear(e);
    assert_error(glint_scene_get_info(s, &info), bad, "glint_scene_info.size is 0");
    ZERO(glint_frame_desc, fd);
    glint_frame *g = NULL;
    test_env_clear(e);
    assert_error(glint_frame_create(e->ctx, &fd, &g), bad, "glint_frame_desc.size is 0");
    assert_null(g);
    ZERO(glint_image, im);
    test_env_clear(e);
    assert_error(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), bad,
                 "glint_image.size is 0");
    ZERO(glint_render_stats, rs);
    test_env_clear(e);
    assert_error(glint_frame_get_stats(f, &rs), bad, "glint_render_stats.size is 0");
    ZERO(glint_render_desc, rd);
    test_env_clear(e);
    assert_error(glint_render(e->ctx, s, &rd, f), bad, "glint_render_desc.size is 0");
    char opts[1024];
    test_env_clear(e);
    assert_error(glint_scene_get_kernel_options(s, &rd, opts, sizeof opts), bad,
                 "glint_render_desc.size is 0");
    ZERO(glint_encode_desc, ed);
    glint_render_desc with = GLINT_RENDER_DESC_INIT;
    with.encode = &ed; /* the nested desc is checked too */
    test_env_clear(e);
    assert_error(glint_render(e->ctx, s, &with, f), bad, "glint_encode_desc.size is 0");
    float px[3] = {0.5f, 0.5f, 0.5f};
    uint8_t *out = NULL;
    uint32_t ow, oh;
    test_env_clear(e);
    assert_error(glint_image_encode(e->ctx, &ed, 1, 1, px, &out, &ow, &oh), bad,
                 "glint_encode_desc.size is 0");
    assert_null(out);
#undef ZERO
    /* and nothing was changed by the refusals: the frame renders as before */
    assert_int_equal(glint_render(e->ctx, s, NULL, f), GLINT_OK);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* A caller with no log callback reads the last error's message. */
static void test_last_error_without_log(void **state)
{
    (void)state;
    glint_context_desc d = GLINT_CONTEXT_DESC_INIT;
    d.device = "no such device anywhere";
    glint_context *ctx = NULL;
    assert_int_equal(glint_context_create(&d, &ctx), GLINT_ERROR_NO_DEVICE);
    glint_result code = GLINT_OK;
    assert_contains(glint_context_get_last_error(NULL, &code),
                    "no OpenCL device matches \"no such device anywhere\"");
    assert_int_equal(code, GLINT_ERROR_NO_DEVICE);
    d.device = getenv("GLINT_DEVICE");
    assert_int_equal(glint_context_create(&d, &ctx), GLINT_OK);
    assert_string_equal(glint_context_get_last_error(ctx, &code), "");
    assert_int_equal(code, GLINT_OK);
    glint_scene *s;
    assert_int_equal(glint_scene_create(ctx, &s), GLINT_OK);
    glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
    md.ns = -1;
    uint32_t m;
    assert_int_equal(glint_scene_add_material(s, &md, &m), GLINT_ERROR_INVALID_SCENE);
    assert_contains(glint_context_get_last_error(ctx, &code), "material ns");
    assert_int_equal(code, GLINT_ERROR_INVALID_SCENE);
    glint_scene_destroy(s);
    glint_context_destroy(ctx);
}

static void test_version(void **state)
{
    (void)state;
    assert_int_equal(glint_version_number(), GLINT_VERSION_NUMBER);
    assert_int_equal(GLINT_VERSION_NUMBER, 300);
    assert_string_equal(glint_version_string(), "0.3.0");
    assert_string_equal(glint_result_name(GLINT_ERROR_UNSUPPORTED), "GLINT_ERROR_UNSUPPORTED");
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_older_and_newer_render_desc),
        cmocka_unit_test(test_older_stats_and_info),
        cmocka_unit_test(test_older_material_desc),
        cmocka_unit_test(test_uninitialized_refused),
        cmocka_unit_test(test_last_error_without_log),
        cmocka_unit_test(test_version),
    };
    return test_main(argc, argv, "abi", tests, test_env_setup, test_env_teardown);
}
