/* memory.c: the device memory a frame or a render needs, added up before
 * anything is allocated and compared with what the device has, so that a
 * frame or scene too large for the device is refused with one clear message
 * instead of failing halfway through its allocations (or later, on a device
 * that allocates lazily). docs/pipeline.md ("Limits") gives the formula. */
#include "internal.h"

uint64_t glint__mul_sat(uint64_t a, uint64_t b)
{
    return a && b > UINT64_MAX / a ? UINT64_MAX : a * b;
}

void glint__need_add(glint_device_need *n, uint64_t bytes, const char *what)
{
    if (bytes == 0)
        bytes = 64; /* glint__device_buffer's smallest buffer */
    n->total = n->total > UINT64_MAX - bytes ? UINT64_MAX : n->total + bytes;
    if (bytes > n->largest) {
        n->largest = bytes;
        n->largest_what = what;
    }
}

static unsigned long long mib_up(uint64_t b)
{
    return (unsigned long long)(b / (1u << 20) + (b % (1u << 20) != 0));
}

static unsigned long long mib_down(uint64_t b) { return (unsigned long long)(b >> 20); }

glint_result glint__need_check(const glint_context *ctx, const glint_device_need *n,
                               const char *subject)
{
    if (n->total <= ctx->global_mem && n->largest <= ctx->max_alloc)
        return GLINT_OK;
    char single[160] = "";
    if (n->largest > ctx->max_alloc)
        snprintf(single, sizeof single, "; its largest buffer, %s, needs %llu MiB alone",
                 n->largest_what ? n->largest_what : "?", mib_up(n->largest));
    return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                       "%s needs %s%llu MiB of device memory, device has %llu MiB (max single "
                       "allocation %llu MiB)%s",
                       subject, n->total == UINT64_MAX ? "more than " : "", mib_up(n->total),
                       mib_down(ctx->global_mem), mib_down(ctx->max_alloc), single);
}

void glint__render_need(glint_device_need *n, const glint_scene *s, const glint_frame *f,
                        const glint_post_params *p)
{
    const uint32_t vstride = glint__soa_stride(s->nv), tstride = glint__soa_stride(s->nt);
    const uint32_t nchunks = (uint32_t)(((uint64_t)s->nt + GLINT_CHUNK - 1) / GLINT_CHUNK);
    glint__need_frame(n, f->width, f->height, glint__post_out_bytes(p, f->width, f->height));
    glint__need_frame_scene(n, vstride, tstride, nchunks);
    glint__need_scene(n, s);
    glint__post_need(n, f, p);
}

static uint64_t mem_size(cl_mem m)
{
    size_t size = 0;
    if (m && clGetMemObjectInfo(m, CL_MEM_SIZE, sizeof size, &size, NULL) != CL_SUCCESS)
        size = 0;
    return m ? size : 0;
}

uint64_t glint__held_bytes(const glint_frame *f, const glint_scene *s)
{
    uint64_t sum = 0;
    if (f) {
        const glint_post_state *st = &f->post;
        const cl_mem ms[] = {f->d_view,       f->d_vout,         f->d_tri,        f->d_chunks,
                             f->d_color,      f->d_depth,        f->d_rgb8,       f->d_headlight,
                             st->d_post,      st->d_code_t,      st->d_code_index, st->d_fine_t,
                             st->d_fine_index, st->d_levels,     st->d_qtab,      st->d_ring,
                             st->d_acc,       st->d_partial,     f->d_tiles};
        for (size_t i = 0; i < sizeof ms / sizeof ms[0]; ++i)
            sum += mem_size(ms[i]);
    }
    if (s) {
        const cl_mem ms[] = {s->d_vin, s->d_vmat, s->d_idx, s->d_mat, s->d_lights};
        for (size_t i = 0; i < sizeof ms / sizeof ms[0]; ++i)
            sum += mem_size(ms[i]);
    }
    return sum;
}
