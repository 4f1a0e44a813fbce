/* shade.c: per-pixel shading launch (GLINT_SHADING_PHONG): after the raster
 * pass has resolved visibility, each covered pixel is lit once, 8 pixels per
 * work-item. */
#include "internal.h"

glint_result glint__shade_stage(glint_context *ctx, glint_program *p, glint_scene *s,
                                glint_frame *f, bool headlight, cl_event *ev)
{
    glint_result r = GLINT_OK;
    cl_kernel k = p->k_shade;
    cl_mem lights = headlight ? f->d_headlight : s->d_lights;
    cl_mem args[] = {f->d_view, s->d_idx, s->d_vin, s->d_vmat, s->d_mat, lights, f->d_color,
                     f->d_depth};
    for (cl_uint i = 0; i < sizeof args / sizeof args[0]; ++i)
        GLINT_CL(ctx, r, clSetKernelArg(k, i, sizeof(cl_mem), &args[i]), "clSetKernelArg (shade)");
    size_t items = ((size_t)f->width * f->height + 7) / 8, ls = 8;
    size_t gs = (items + ls - 1) / ls * ls;
    GLINT_CL(ctx, r, clEnqueueNDRangeKernel(ctx->queue, k, 1, NULL, &gs, &ls, 0, NULL, ev),
             "clEnqueueNDRangeKernel (glint_shade)");
cleanup:
    return r;
}
