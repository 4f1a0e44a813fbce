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
 * configuration, the camera at the eye of that configuration.
 *
 * The tests live by topic in tests/stability/: lighting.c, gouraud.c,
 * raster.c and output.c; this file runs them as one suite (one process:
 * one kernel library load). */
#include "stability/stability.h"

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
    return test_main(argc, argv, "stability", tests, test_env_setup, test_env_teardown);
}
