/* test_shading.c: per-pixel shading (GLINT_SHADING_PHONG) against the
 * float64 per-pixel reference (tests/reference.c, ref_glass_image: the
 * nearest surface lit per pixel, and glass composited over it): on the
 * two-triangle quad with a close point light, where Gouraud misses the
 * highlight, per-pixel shading matches within 1 step on at least 99.9% of
 * the pixels and Gouraud does not; on curved meshes (renormalized
 * normals), with the demo's many lights and two-sided lighting. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"
#include "util.h"

typedef struct agreement {
    size_t checked, within1, worst_pixel;
    int worst;
} agreement;

/* Renders scene_path and compares each pixel whose reference hit lies at
 * least margin_min inside its triangle (silhouettes and triangle edges are
 * where the winner may legitimately differ). */
static agreement compare(test_env *e, const char *scene_path, glint_shading shading, uint32_t w,
                         uint32_t h, double margin_min)
{
    glint_scene *s;
    glint_result r = glint_scene_load_file(e->ctx, scene_path, &s);
    if (r != GLINT_OK)
        fail_msg("%s: %s", scene_path, e->last_error);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shading = shading;
    glint_frame *f = test_render(e, s, w, h, &rd);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
    const uint8_t *rgb = im.data;
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, w, h, &vs), GLINT_OK);
    agreement a = {0, 0, 0, 0};
    ref_frame rf;
    ref_frame_init(&rf, s, &vs, w, h);
    double *ref = malloc(sizeof(double) * w * h * 3), *margin = malloc(sizeof(double) * w * h);
    assert_non_null(ref);
    assert_non_null(margin);
    ref_glass_image(&rf, 1, 0, ref, margin);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const size_t p = (size_t)y * w + x;
            if (margin[p] < 0 || margin[p] < margin_min) /* the background, or an edge */
                continue;
            const int d = ref_step_error(&rgb[3 * p], &ref[3 * p]);
            a.checked++;
            a.within1 += d <= 1;
            if (d > a.worst)
                a.worst = d, a.worst_pixel = (size_t)y * w + x;
        }
    ref_frame_free(&rf);
    free(ref);
    free(margin);
    printf("  %-26s %-7s %zu pixels, %.4f within 1 step, worst %d\n", scene_path,
           shading == GLINT_SHADING_PHONG ? "phong" : "gouraud", a.checked,
           a.checked ? (double)a.within1 / a.checked : 0.0, a.worst);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    return a;
}

static void test_quad_highlight(void **state)
{
    agreement p = compare(*state, "scenes/quad.gltf", GLINT_SHADING_PHONG, 320, 240, 0);
    assert_true(p.checked > 10000);
    assert_true(p.within1 >= 0.999 * p.checked);
    agreement g = compare(*state, "scenes/quad.gltf", GLINT_SHADING_GOURAUD, 320, 240, 0);
    assert_true(g.worst > 50); /* Gouraud misses the highlight: the method's nature */
}

static void test_tessellated_quad(void **state)
{
    agreement p = compare(*state, "scenes/quad_tess.gltf", GLINT_SHADING_PHONG, 320, 240, 0);
    assert_true(p.within1 >= 0.999 * p.checked);
}

static void test_curved_area_light(void **state)
{ /* a sphere and a floor under 8 area samples: renormalized normals */
    agreement p = compare(*state, "scenes/area_light.gltf", GLINT_SHADING_PHONG, 160, 90, 1e-3);
    assert_true(p.checked > 3000);
    assert_true(p.within1 >= 0.999 * p.checked);
}

static void test_two_sided(void **state)
{
    agreement p = compare(*state, "scenes/two_sided.gltf", GLINT_SHADING_PHONG, 160, 90, 1e-3);
    assert_true(p.checked > 3000);
    assert_true(p.within1 >= 0.999 * p.checked);
}

static void test_demo_many_lights(void **state)
{
    agreement p = compare(*state, "scenes/demo.gltf", GLINT_SHADING_PHONG, 160, 90, 1e-3);
    assert_true(p.checked > 3000);
    assert_true(p.within1 >= 0.999 * p.checked);
}

/* The headlight, an orthographic camera, Phong specular and infinite viewer. */
static void test_primitives(void **state)
{
    agreement p = compare(*state, "scenes/primitives.gltf", GLINT_SHADING_PHONG, 160, 90, 1e-3);
    assert_true(p.checked > 1000);
    assert_true(p.within1 >= 0.999 * p.checked);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quad_highlight),    cmocka_unit_test(test_tessellated_quad),
        cmocka_unit_test(test_curved_area_light), cmocka_unit_test(test_two_sided),
        cmocka_unit_test(test_demo_many_lights),  cmocka_unit_test(test_primitives),
    };
    return test_main(argc, argv, "shading", tests, test_env_setup, test_env_teardown);
}
