/* vertex.c: stage 1 launch: every unique vertex is lit once, for all
 * lights, 8 vertices per work-item. */
#include "internal.h"

glint_result glint__vertex_stage(glint_context *ctx, glint_program *p, glint_scene *s,
                                 glint_frame *f, bool headlight, cl_event *ev)
{
    glint_result r = GLINT_OK;
    cl_kernel k = p->k_vertex;
    cl_mem lights = headlight ? f->d_headlight : s->d_lights;
    cl_mem args[] = {f->d_view, s->d_vin, s->d_vmat, s->d_mat, lights, f->d_vout};
    for (cl_uint i = 0; i < sizeof args / sizeof args[0]; ++i)
        GLINT_CL(ctx, r, clSetKernelArg(k, i, sizeof(cl_mem), &args[i]), "clSetKernelArg (vertex)");
    size_t items = ((size_t)s->nv + 7) / 8; /* 8 vertices per work-item */
    /* whole work-groups only (the light tiles' barriers need them); a
     * GPU's group spans 64 work-items, so that a staged light serves 512
     * vertices */
    size_t ls = ctx->is_gpu ? 64 : 8, gs = (items + ls - 1) / ls * ls;
    if (gs == 0)
        gs = ls;
    GLINT_CL(ctx, r, clEnqueueNDRangeKernel(ctx->queue, k, 1, NULL, &gs, &ls, 0, NULL, ev),
             "clEnqueueNDRangeKernel (glint_vertex)");
cleanup:
    return r;
}
