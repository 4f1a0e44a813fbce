/* shade.h: stage 2b, per-pixel lighting (GLINT_SHADING_PHONG, shade.c):
 * the visibility buffer the raster left in the planes becomes colour. */
#ifndef GLINT_SHADE_H
#define GLINT_SHADE_H
#include "raster.h"

#ifdef __cplusplus
extern "C" {
#endif

glint_result glint__shade_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                const glint_view_device *v, const glint_planes *pl,
                                bool headlight, cl_event *ev);

#ifdef __cplusplus
}
#endif
#endif
