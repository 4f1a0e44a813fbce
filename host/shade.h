/* shade.h: stage 2b, per-pixel lighting (shade.c): the visibility buffer
 * the raster left in the planes becomes colour (GLINT_SHADING_PHONG), or a
 * Gouraud frame's casting lights are added per pixel (shadows). */
#ifndef GLINT_SHADE_H
#define GLINT_SHADE_H
#include "shadow.h"

#ifdef __cplusplus
extern "C" {
#endif

/* lights: the groups to light with (the headlight's, the scene's, or those
 * that cast no shadow); sm: the shadow maps (sm->count 0: none). */
glint_result glint__shade_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                const glint_view_device *v, const glint_planes *pl,
                                cl_mem lights, const glint_shadow_maps *sm, cl_event *ev);
/* The per-pixel work of a Gouraud frame at the triangles the raster
 * recorded (GLINT_SHADOW_VIS, GLINT_ADAPTIVE), from vo's clip positions:
 * adds the casting lights of sm, and lights the pixels of the triangles
 * adaptive shading chose (their setup records in tri) with lights and sm. */
glint_result glint__shadow_add_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                     const glint_view_device *v, const glint_vertex_out *vo,
                                     const glint_planes *pl, cl_mem lights,
                                     const glint_shadow_maps *sm, cl_mem tri, cl_event *ev);

#ifdef __cplusplus
}
#endif
#endif
