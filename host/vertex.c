/* vertex.c: stage 1 launch: every unique vertex is lit once, for all
 * lights, 8 vertices per work-item; and its output buffer. */
#include "vertex.h"

glint_result glint__vertex_out_reserve(glint_context *ctx, glint_vertex_out *vo, uint32_t vstride)
{
    return glint__buffer_grow(ctx, &vo->d_vout, &vo->bytes,
                              (size_t)vstride * GLINT_VOUT_FIELDS * sizeof(float),
                              "vertex stage output");
}

void glint__vertex_out_release(glint_vertex_out *vo)
{
    if (vo->d_vout)
        clReleaseMemObject(vo->d_vout);
    vo->d_vout = NULL;
    vo->bytes = 0;
}

void glint__need_vertex_out(glint_device_need *n, uint32_t vstride)
{
    glint__need_add(n, (uint64_t)vstride * GLINT_VOUT_FIELDS * sizeof(float),
                    "vertex stage output");
}

glint_result glint__vertex_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                 const glint_view_device *v, cl_mem lights,
                                 const glint_vertex_out *vo, cl_event *ev)
{
    cl_kernel k = p->k_vertex;
    cl_mem args[] = {v->d_view, s->d_vin, s->d_vmat, s->d_mat, lights, vo->d_vout};
    GLINT_TRY(glint__kernel_mems(ctx, k, 0, args, sizeof args / sizeof args[0]));
    size_t items = ((size_t)s->nv + p->lanes - 1) / p->lanes; /* p->lanes vertices each */
    /* whole work-groups only (the light tiles' barriers need them); a
     * GPU's group spans 64 work-items, so that a staged light serves 512
     * vertices */
    size_t ls = ctx->is_gpu ? 64 : 8;
    return glint__launch(ctx, k, 1, &items, &ls, ev);
}
