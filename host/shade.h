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
/* Adds the casting lights of sm to a Gouraud frame's colour, per pixel, at
 * the triangles the raster recorded (GLINT_SHADOW_VIS), from vo's clip
 * positions. */
glint_result glint__shadow_add_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                     const glint_view_device *v, const glint_vertex_out *vo,
                                     const glint_planes *pl, const glint_shadow_maps *sm,
                                     cl_event *ev);

#ifdef __cplusplus
}
#endif
#endif
