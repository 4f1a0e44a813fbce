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
    size_t checked, within1, within_t, worst_pixel;
    int worst;
    glint_render_stats stats;
} agreement;

static const char *const shading_name[] = {"gouraud", "phong", "adaptive"};

/* Renders scene_path with rd and compares each pixel whose reference hit
 * lies at least margin_min inside its triangle (silhouettes and triangle
 * edges are where the winner may legitimately differ): within1 counts
 * those within 1 step, within_t those within t steps. */
static agreement compare_desc(test_env *e, const char *scene_path, const glint_render_desc *rd,
                              uint32_t w, uint32_t h, double margin_min, int t)
{
    glint_scene *s;
    glint_result r = glint_scene_load_file(e->ctx, scene_path, &s);
    if (r != GLINT_OK)
        fail_msg("%s: %s", scene_path, e->last_error);
    glint_frame *f = test_render(e, s, w, h, rd);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
    const uint8_t *rgb = im.data;
    glint_view_setup vs;
    assert_int_equal(glint__view_setup(s, w, h, &vs), GLINT_OK);
    agreement a = {0, 0, 0, 0, 0, GLINT_RENDER_STATS_INIT};
    assert_int_equal(glint_frame_get_stats(f, &a.stats), GLINT_OK);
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
            a.within_t += d <= t;
            if (d > a.worst)
                a.worst = d, a.worst_pixel = (size_t)y * w + x;
        }
    ref_frame_free(&rf);
    free(ref);
    free(margin);
    printf("  %-26s %-8s %zu pixels, %.4f within 1 step, %.4f within %d, worst %d\n",
           scene_path, shading_name[rd->shading], a.checked,
           a.checked ? (double)a.within1 / a.checked : 0.0,
           a.checked ? (double)a.within_t / a.checked : 0.0, t, a.worst);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    return a;
}

static agreement compare(test_env *e, const char *scene_path, glint_shading shading, uint32_t w,
                         uint32_t h, double margin_min)
{
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shading = shading;
    return compare_desc(e, scene_path, &rd, w, h, margin_min, 1);
}

/* Adaptive shading at tolerance t: within t steps of the float64 per-pixel
 * truth on at least 99.9% of the pixels away from edges (the promise);
 * returns the share of covered pixels it lit per pixel. */
static double adaptive_within(test_env *e, const char *scene_path, uint32_t w, uint32_t h,
                              double margin_min, int t)
{
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shading = GLINT_SHADING_ADAPTIVE;
    rd.tolerance = (float)t;
    agreement a = compare_desc(e, scene_path, &rd, w, h, margin_min, t);
    const glint_render_stats *st = &a.stats;
    printf("    tolerance %d: %llu of %llu triangles, %llu of %llu pixels per pixel\n", t,
           (unsigned long long)st->adaptive_pixel_triangles,
           (unsigned long long)st->adaptive_triangles,
           (unsigned long long)st->adaptive_pixel_pixels, (unsigned long long)st->adaptive_pixels);
    assert_true(a.checked > 1000);
    assert_true(a.within_t >= 0.999 * a.checked);
    assert_true(st->adaptive_triangles > 0 && st->adaptive_pixels > 0);
    assert_true(st->adaptive_pixel_triangles <= st->adaptive_triangles);
    assert_true(st->adaptive_pixel_pixels <= st->adaptive_pixels);
    return (double)st->adaptive_pixel_pixels / (double)st->adaptive_pixels;
}

/* The quad, where Gouraud is 50+ steps off: both triangles per pixel, so
 * within 1 step as per-pixel shading is; the tessellated quad and the
 * curved scenes (a sphere under area light samples, the demo's five
 * lights on its meshes) at tolerances 1, 2 and 4, fewer pixels per pixel
 * as the tolerance grows. */
static void test_adaptive_promise(void **state)
{
    assert_true(adaptive_within(*state, "scenes/quad.gltf", 320, 240, 0, 1) == 1.0);
    const char *const scenes[] = {"scenes/quad_tess.gltf", "scenes/area_light.gltf",
                                  "scenes/demo.gltf"};
    const uint32_t size[][2] = {{320, 240}, {160, 90}, {320, 180}};
    const double margin[] = {0, 1e-3, 1e-3};
    for (int k = 0; k < 3; ++k) {
        double share[3];
        for (int i = 0; i < 3; ++i)
            share[i] = adaptive_within(*state, scenes[k], size[k][0], size[k][1], margin[k], 1 << i);
        assert_true(share[0] >= share[1] && share[1] >= share[2]);
    }
}

/* glint_adaptive samples two triangles without peaks in one batch: the
 * same choice as sampling each alone (GLINT_AD_PAIRS=0), triangle for
 * triangle, so the same bytes and counts, on curved scenes at tolerances
 * where some triangles go per pixel and some not. */
static void test_adaptive_pairs(void **state)
{
    test_env *e = *state;
    const char *const scenes[] = {"scenes/demo.gltf", "scenes/area_light.gltf",
                                  "scenes/shadows.gltf"};
    for (int k = 0; k < 3; ++k) {
        glint_scene *s;
        assert_int_equal(glint_scene_load_file(e->ctx, scenes[k], &s), GLINT_OK);
        glint_render_desc rd = GLINT_RENDER_DESC_INIT;
        rd.shading = GLINT_SHADING_ADAPTIVE;
        rd.tolerance = 0.5f;
        glint_kernel_features single = {0};
        single.ad_single = true;
        uint8_t *img[2];
        glint_render_stats st[2] = {GLINT_RENDER_STATS_INIT, GLINT_RENDER_STATS_INIT};
        for (int i = 0; i < 2; ++i) {
            glint_frame *f = test_render_with(e, s, 200, 120, &rd, i ? &single : NULL);
            assert_int_equal(glint_frame_get_stats(f, &st[i]), GLINT_OK);
            img[i] = test_rgb8_copy(f);
            glint_frame_destroy(f);
        }
        printf("  %-24s %llu of %llu triangles per pixel\n", scenes[k],
               (unsigned long long)st[0].adaptive_pixel_triangles,
               (unsigned long long)st[0].adaptive_triangles);
        assert_true(st[0].adaptive_pixel_triangles > 0 &&
                    st[0].adaptive_pixel_triangles < st[0].adaptive_triangles);
        assert_int_equal(st[0].adaptive_pixel_triangles, st[1].adaptive_pixel_triangles);
        assert_int_equal(st[0].adaptive_pixel_pixels, st[1].adaptive_pixel_pixels);
        assert_memory_equal(img[0], img[1], 200 * 120 * 3);
        free(img[0]);
        free(img[1]);
        glint_scene_destroy(s);
    }
}

/* A tolerance no error reaches leaves every triangle Gouraud: the bytes
 * of the Gouraud frame, none lit per pixel; the same bytes on a second
 * render; a tolerance outside 0.01..255 is refused. */
static void test_adaptive_gouraud_limit(void **state)
{
    test_env *e = *state, *env = e;
    glint_scene *s; /* curved, lit by many light samples, and no glass (lit per pixel) */
    assert_int_equal(glint_scene_load_file(e->ctx, "scenes/area_light.gltf", &s), GLINT_OK);
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    glint_frame *g = test_render(e, s, 320, 180, &rd);
    rd.shading = GLINT_SHADING_ADAPTIVE;
    rd.tolerance = 255;
    glint_frame *a = test_render(e, s, 320, 180, &rd);
    glint_image ig = GLINT_IMAGE_INIT, ia = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(g, GLINT_IMAGE_KIND_RGB8, &ig), GLINT_OK);
    assert_int_equal(glint_frame_get_image(a, GLINT_IMAGE_KIND_RGB8, &ia), GLINT_OK);
    assert_memory_equal(ig.data, ia.data, 320 * 180 * 3);
    glint_render_stats st = GLINT_RENDER_STATS_INIT;
    assert_int_equal(glint_frame_get_stats(a, &st), GLINT_OK);
    assert_true(st.adaptive_triangles > 0);
    assert_int_equal(st.adaptive_pixel_triangles, 0);
    assert_int_equal(st.adaptive_pixel_pixels, 0);
    /* tolerance 1: some per pixel; the same bytes twice */
    rd.tolerance = 1;
    glint_frame *a1 = test_render(e, s, 320, 180, &rd), *a2 = test_render(e, s, 320, 180, &rd);
    glint_image i1 = GLINT_IMAGE_INIT, i2 = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(a1, GLINT_IMAGE_KIND_RGB8, &i1), GLINT_OK);
    assert_int_equal(glint_frame_get_image(a2, GLINT_IMAGE_KIND_RGB8, &i2), GLINT_OK);
    assert_memory_equal(i1.data, i2.data, 320 * 180 * 3);
    assert_int_equal(glint_frame_get_stats(a1, &st), GLINT_OK);
    assert_true(st.adaptive_pixel_pixels > 0);
    glint_frame_destroy(a1), glint_frame_destroy(a2);
    const float bad[] = {-1.0f, 0.001f, 256.0f, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        rd.tolerance = bad[i];
        assert_error(glint_render(e->ctx, s, &rd, a), GLINT_ERROR_INVALID_ARGUMENT, "tolerance");
    }
    glint_frame_destroy(g);
    glint_frame_destroy(a);
    glint_scene_destroy(s);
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
        cmocka_unit_test(test_adaptive_promise),  cmocka_unit_test(test_adaptive_pairs),
        cmocka_unit_test(test_adaptive_gouraud_limit),
    };
    return test_main(argc, argv, "shading", tests, test_env_setup, test_env_teardown);
}
