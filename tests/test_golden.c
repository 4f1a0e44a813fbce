/* test_golden.c: the scenes in scenes/ against reference images in
 * tests/golden/, with piglit's per-channel tolerance (3 / 2^bits of full
 * scale: 3 codes at 8 bits) and an allowed fraction of pixels beyond it
 * (0.5%: silhouette pixels may flip on another OpenCL device). Set
 * GLINT_UPDATE_GOLDEN=1 to rewrite the references (then look at them). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

#define GW 320
#define GH 180
#define TOLERANCE 3
#define ALLOWED_FRACTION 0.005

static void check_scene(test_env *e, const char *name)
{
    char scene_path[256], golden[256];
    snprintf(scene_path, sizeof scene_path, "scenes/%s.gltf", name);
    snprintf(golden, sizeof golden, "tests/golden/%s.png", name);
    glint_scene *s;
    glint_result r = glint_scene_load_file(e->ctx, scene_path, &s);
    if (r != GLINT_OK)
        fail_msg("%s: %s: %s", scene_path, glint_result_name(r), e->last_error);
    glint_frame *f = test_render(e, s, GW, GH, NULL);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
    const uint8_t *got = im.data;
    /* the same bytes again: rendering is deterministic */
    glint_frame *f2 = test_render(e, s, GW, GH, NULL);
    glint_image im2 = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f2, GLINT_IMAGE_KIND_RGB8, &im2), GLINT_OK);
    assert_memory_equal(im.data, im2.data, GW * GH * 3);
    glint_frame_destroy(f2);
    const char *update = getenv("GLINT_UPDATE_GOLDEN");
    if (update && *update && strcmp(update, "0")) {
        assert_int_equal(glint_png_write(e->ctx, golden, GW, GH, got), GLINT_OK);
        printf("  rewrote %s\n", golden);
    } else {
        uint32_t w = 0, h = 0;
        uint8_t *ref = test_read_png(golden, &w, &h);
        if (!ref)
            fail_msg("%s missing or unreadable (GLINT_UPDATE_GOLDEN=1 writes it)", golden);
        assert_int_equal(w, GW);
        assert_int_equal(h, GH);
        size_t over = 0, covered = 0;
        int worst = 0;
        for (size_t p = 0; p < (size_t)GW * GH; ++p) {
            int d = 0;
            for (int c = 0; c < 3; ++c) {
                int dc = abs((int)got[3 * p + c] - (int)ref[3 * p + c]);
                d = dc > d ? dc : d;
            }
            covered += (got[3 * p] | got[3 * p + 1] | got[3 * p + 2]) != 0;
            over += d > TOLERANCE;
            worst = d > worst ? d : worst;
        }
        free(ref);
        printf("  %-12s %zu covered pixels, %zu over %d codes (worst %d)\n", name, covered, over,
               TOLERANCE, worst);
        assert_true(covered > (size_t)GW * GH / 20); /* not a blank image */
        assert_true(over <= ALLOWED_FRACTION * GW * GH);
    }
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

#define SCENE_TEST(n) \
    static void test_##n(void **state) { check_scene(*state, #n); }
SCENE_TEST(demo)
SCENE_TEST(quad)
SCENE_TEST(quad_tess)
SCENE_TEST(two_sided)
SCENE_TEST(area_light)
SCENE_TEST(primitives)
SCENE_TEST(spot_warn)
SCENE_TEST(glass)
SCENE_TEST(shadows)

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_demo),       cmocka_unit_test(test_quad),
        cmocka_unit_test(test_quad_tess),  cmocka_unit_test(test_two_sided),
        cmocka_unit_test(test_area_light), cmocka_unit_test(test_primitives),
        cmocka_unit_test(test_spot_warn),  cmocka_unit_test(test_glass),
        cmocka_unit_test(test_shadows),
    };
    return test_main(argc, argv, "golden", tests, test_env_setup, test_env_teardown);
}
