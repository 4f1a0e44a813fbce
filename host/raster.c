/* raster.c: stage 2 launches: triangle setup, chunk bounds, tile raster. */
#include "internal.h"

static glint_result launch(glint_context *ctx, cl_kernel k, size_t n, size_t ls, cl_event *ev,
                           const char *what)
{
    size_t gs = (n + ls - 1) / ls * ls;
    if (gs == 0)
        gs = ls;
    cl_int err = clEnqueueNDRangeKernel(ctx->queue, k, 1, NULL, &gs, &ls, 0, NULL, ev);
    return err == CL_SUCCESS ? GLINT_OK : glint__fail_cl(ctx, err, what);
}

static glint_result set_args(glint_context *ctx, cl_kernel k, const cl_mem *args, cl_uint n)
{
    for (cl_uint i = 0; i < n; ++i) {
        cl_int err = clSetKernelArg(k, i, sizeof(cl_mem), &args[i]);
        if (err != CL_SUCCESS)
            return glint__fail_cl(ctx, err, "clSetKernelArg (raster)");
    }
    return GLINT_OK;
}

glint_result glint__raster_stage(glint_context *ctx, glint_program *p, glint_scene *s,
                                 glint_frame *f, uint32_t local_size, glint_stage_events *ev)
{
    cl_mem setup_args[] = {f->d_view, s->d_idx, f->d_vout, f->d_tri};
    GLINT_TRY(set_args(ctx, p->k_setup, setup_args, 4));
    GLINT_TRY(launch(ctx, p->k_setup, ((size_t)s->nt + 7) / 8, 8, &ev->setup,
                     "clEnqueueNDRangeKernel (glint_setup)")); /* 8 triangles per work-item */
    cl_mem chunk_args[] = {f->d_view, f->d_tri, f->d_chunks};
    GLINT_TRY(set_args(ctx, p->k_chunks, chunk_args, 3));
    size_t nchunks = ((size_t)s->nt + GLINT_CHUNK - 1) / GLINT_CHUNK;
    size_t ngroups = (nchunks + GLINT_GROUP - 1) / GLINT_GROUP;
    GLINT_TRY(launch(ctx, p->k_chunks, ngroups, 4, &ev->chunks,
                     "clEnqueueNDRangeKernel (glint_chunks)"));
    const glint_post_state *ps = &f->post; /* read where the view says encode_fused */
    cl_mem raster_args[] = {f->d_view,    s->d_idx,          f->d_vout,  f->d_tri,
                            f->d_chunks,  f->d_color,        f->d_depth, ps->d_post,
                            ps->d_code_t, ps->d_code_index, ps->d_qtab, f->d_rgb8,
                            f->d_tiles};
    GLINT_TRY(set_args(ctx, p->k_raster, raster_args, 13));
    /* one work-item per tile: any local size gives the same bytes */
    size_t ls = local_size ? local_size : 4;
    return launch(ctx, p->k_raster, (size_t)f->tiles_x * f->tiles_y, ls, &ev->raster,
                  "clEnqueueNDRangeKernel (glint_raster)");
}
