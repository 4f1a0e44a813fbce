/* util.c: see util.h. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

static void capture(void *user, glint_log_level level, glint_result code, const char *msg)
{
    test_env *e = user;
    if (level == GLINT_LOG_ERROR) {
        e->errors++;
        e->last_code = code;
        snprintf(e->last_error, sizeof e->last_error, "%s", msg);
    } else if (level == GLINT_LOG_WARNING) {
        e->warnings++;
        snprintf(e->last_warning, sizeof e->last_warning, "%s", msg);
    }
    if (getenv("GLINT_TEST_VERBOSE"))
        fprintf(stderr, "  log[%d] %s: %s\n", level, glint_result_string(code), msg);
}

int test_env_setup(void **state)
{
    test_env *e = calloc(1, sizeof *e);
    if (!e)
        return -1;
    glint_context_desc d = {0};
    d.log = capture;
    d.log_user = e;
    d.log_level = GLINT_LOG_WARNING;
    d.device = getenv("GLINT_DEVICE");
    if (glint_context_create(&d, &e->ctx) != GLINT_OK) {
        fprintf(stderr, "no OpenCL device: %s\n", e->last_error);
        free(e);
        return -1;
    }
    *state = e;
    return 0;
}

int test_env_teardown(void **state)
{
    test_env *e = *state;
    glint_context_destroy(e->ctx);
    free(e);
    return 0;
}

void test_env_clear(test_env *e)
{
    e->errors = e->warnings = 0;
    e->last_code = GLINT_OK;
    e->last_error[0] = e->last_warning[0] = 0;
}

void test_ortho_pixels(glint_scene *s, uint32_t w, uint32_t h)
{
    float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 100, 1};
    glint_camera_desc c = {0};
    c.type = GLINT_CAMERA_ORTHOGRAPHIC;
    c.transform = m;
    c.ymag = h / 2.0f;
    c.znear = 1;
    c.zfar = 200;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
}

void test_add_screen_tris(glint_scene *s, uint32_t w, uint32_t h, const double *xy, uint32_t ntri,
                          float z, uint32_t mat, const float *colors)
{
    uint32_t nv = ntri * 3;
    float *p = malloc(nv * 3 * sizeof *p), *n = malloc(nv * 3 * sizeof *n);
    assert_non_null(p);
    assert_non_null(n);
    for (uint32_t i = 0; i < nv; ++i) {
        p[3 * i] = (float)(xy[2 * i] - w / 2.0);
        p[3 * i + 1] = (float)(h / 2.0 - xy[2 * i + 1]);
        p[3 * i + 2] = z;
        n[3 * i] = n[3 * i + 1] = 0;
        n[3 * i + 2] = 1;
    }
    glint_mesh_desc m = {0};
    m.vertex_count = nv;
    m.positions = p;
    m.normals = n;
    m.colors = colors;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    free(p);
    free(n);
}

uint32_t test_flat_material(glint_scene *s)
{
    glint_material_desc md = {0};
    md.kd[0] = md.kd[1] = md.kd[2] = 1;
    uint32_t id;
    assert_int_equal(glint_scene_add_material(s, &md, &id), GLINT_OK);
    return id;
}

void test_add_front_light(glint_scene *s)
{
    glint_light_desc l = {0};
    l.type = GLINT_LIGHT_DIRECTIONAL;
    l.direction[2] = -1;
    l.intensity = 1;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
}

glint_frame *test_render(test_env *e, glint_scene *s, uint32_t w, uint32_t h,
                         const glint_render_desc *desc)
{
    glint_frame *f;
    glint_frame_desc fd = {w, h};
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    glint_result r = glint_render(e->ctx, s, desc, f);
    if (r != GLINT_OK)
        print_error("render: %s: %s\n", glint_result_string(r), e->last_error);
    assert_int_equal(r, GLINT_OK);
    return f;
}

void test_coverage(test_env *e, glint_scene *s, uint32_t w, uint32_t h, float *out)
{
    glint_frame *f;
    glint_frame_desc fd = {w, h};
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    glint_kernel_features extra = {0};
    extra.coverage = true;
    assert_int_equal(glint__render(e->ctx, s, NULL, f, &extra), GLINT_OK);
    glint_image im;
    assert_int_equal(glint_frame_image(f, GLINT_IMAGE_RGB_LINEAR, &im), GLINT_OK);
    const float *rgb = im.data;
    for (size_t i = 0; i < (size_t)w * h; ++i)
        out[i] = rgb[3 * i];
    glint_frame_destroy(f);
}
