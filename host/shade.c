/* shade.c: per-pixel shading launches: after the raster pass has resolved
 * visibility, each covered pixel is lit once, the program's lanes (8 or 16)
 * pixels per work-item
 * (GLINT_SHADING_PHONG); or, in a Gouraud frame with shadows, the casting
 * lights are added per pixel to the vertex colours of the rest. */
#include "shade.h"

glint_result glint__shade_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                const glint_view_device *v, const glint_planes *pl,
                                cl_mem lights, const glint_shadow_maps *sm, cl_event *ev)
{
    cl_kernel k = p->k_shade;
    const bool sh = sm->count > 0;
    cl_mem args[] = {v->d_view,  s->d_idx,   s->d_vin,
                     s->d_vmat,  s->d_mat,   lights,
                     sh ? sm->d_casters : NULL, sh ? sm->d_records : NULL, sh ? sm->d_maps : NULL,
                     pl->d_color, pl->d_depth};
    GLINT_TRY(glint__kernel_mems(ctx, k, 0, args, sizeof args / sizeof args[0]));
    size_t items = ((size_t)pl->width * pl->height + p->lanes - 1) / p->lanes, ls = 8;
    return glint__launch(ctx, k, 1, &items, &ls, ev);
}

glint_result glint__shadow_add_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                     const glint_view_device *v, const glint_vertex_out *vo,
                                     const glint_planes *pl, cl_mem lights,
                                     const glint_shadow_maps *sm, cl_mem tri, cl_event *ev)
{
    cl_kernel k = p->k_shadow_add;
    const bool sh = sm->count > 0;
    cl_mem args[] = {v->d_view,   s->d_idx,   s->d_vin,  s->d_vmat,
                     s->d_mat,    vo->d_vout, lights,    sh ? sm->d_casters : NULL,
                     sh ? sm->d_records : NULL, sh ? sm->d_maps : NULL, pl->d_color,
                     pl->d_depth, pl->d_tiles, tri, pl->d_counts};
    GLINT_TRY(glint__kernel_mems(ctx, k, 0, args, sizeof args / sizeof args[0]));
    size_t items = ((size_t)pl->width * pl->height + p->lanes - 1) / p->lanes, ls = 8;
    return glint__launch(ctx, k, 1, &items, &ls, ev);
}
