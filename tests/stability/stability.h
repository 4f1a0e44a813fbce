/* stability.h: the stability suite's shared helpers and its tests, one
 * file per topic (tests/stability/), run by tests/test_stability.c. */
#ifndef GLINT_TEST_STABILITY_H
#define GLINT_TEST_STABILITY_H
#include "../util.h"

/* lighting.c: a grey material (ka, kd, ks with exponent ns) and a white
 * point light of the given intensity at (x, y, z) */
glint_material_desc st_grey(float ka, float kd, float ks, float ns);
void st_add_point(glint_scene *s, float x, float y, float z, float intensity);
/* gouraud.c: the frame's linear image (owned by the frame), and a UV
 * sphere of seg x rings quads with material mat */
const float *st_linear_image(glint_frame *f);
void st_uv_sphere(glint_scene *s, uint32_t mat, int seg, int rings, const float *transform);
/* raster.c: a scene with one flat (unlit colour) material, *mat */
glint_scene *st_flat_scene(test_env *e, uint32_t *mat);

/* lighting.c */
void test_specular_exponent_zero(void **state);
void test_specular_exponent_huge(void **state);
void test_unlit_side_no_highlight(void **state);
void test_light_opposite_viewer(void **state);
void test_normals_zero_nan_unnormalized(void **state);
void test_light_at_vertex_every_rule(void **state);
void test_spot_cone_edges(void **state);
void test_empirical_all_zero(void **state);
void test_ks_plus_kd_above_one(void **state);
void test_bad_colours_in_file(void **state);
void test_ten_thousand_lights(void **state);
void test_float_range_in_range(void **state);
void test_float_range_beyond(void **state);
/* gouraud.c */
void test_gouraud_highlight_inside_triangle(void **state);
void test_gouraud_mach_bands(void **state);
void test_gouraud_quad_split(void **state);
/* raster.c */
void test_eye_plane_and_behind(void **state);
void test_coordinates_huge_and_tiny(void **state);
void test_default_camera_huge_bounds(void **state);
void test_subpixel_and_slivers(void **state);
void test_t_junction(void **state);
void test_coplanar_overlap(void **state);
void test_camera_inside_mesh(void **state);
/* output.c */
void test_constant_images(void **state);
void test_hdr_out_of_gamut_and_infinite(void **state);
void test_tiny_images(void **state);
void test_exr_zip_equal_size(void **state);

#endif
