/* shade.c: per-pixel shading launch (GLINT_SHADING_PHONG): after the raster
 * pass has resolved visibility, each covered pixel is lit once, 8 pixels per
 * work-item. */
#include "shade.h"

glint_result glint__shade_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                const glint_view_device *v, const glint_planes *pl,
                                bool headlight, cl_event *ev)
{
    cl_kernel k = p->k_shade;
    cl_mem lights = headlight ? v->d_headlight : s->d_lights;
    cl_mem args[] = {v->d_view, s->d_idx,  s->d_vin,   s->d_vmat,
                     s->d_mat,  lights,    pl->d_color, pl->d_depth};
    GLINT_TRY(glint__kernel_mems(ctx, k, 0, args, sizeof args / sizeof args[0]));
    size_t items = ((size_t)pl->width * pl->height + 7) / 8, ls = 8;
    return glint__launch(ctx, k, 1, &items, &ls, ev);
}
