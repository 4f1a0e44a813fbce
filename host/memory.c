/* memory.c: the device memory a frame or a render needs, added up before
 * anything is allocated and compared with what the device has, so that a
 * frame or scene too large for the device is refused with one clear message
 * instead of failing halfway through its allocations (or later, on a device
 * that allocates lazily). docs/pipeline.md ("Limits") gives the formula. */
#include "memory.h"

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

uint32_t glint__soa_stride(uint32_t n) { return n ? (n + 15u) & ~15u : 16u; }

glint_result glint__buffer_grow(glint_context *ctx, cl_mem *m, size_t *have, size_t size,
                                const char *what)
{
    if (*m && *have >= size)
        return GLINT_OK;
    if (*m)
        clReleaseMemObject(*m);
    *m = NULL;
    *have = 0;
    GLINT_TRY(glint__device_buffer(ctx, CL_MEM_READ_WRITE, size, NULL, m, what));
    *have = size;
    return GLINT_OK;
}

uint64_t glint__mem_size(cl_mem m)
{
    size_t size = 0;
    if (m && clGetMemObjectInfo(m, CL_MEM_SIZE, sizeof size, &size, NULL) != CL_SUCCESS)
        size = 0;
    return m ? size : 0;
}
