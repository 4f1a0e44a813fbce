/* memory.h: the device memory a frame or a render needs (memory.c). */
#ifndef GLINT_MEMORY_H
#define GLINT_MEMORY_H
#include "context.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------ device memory (memory.c)
 * The device buffers a frame or a render needs, added up before anything is
 * allocated, with the sizes the allocations use (tests compare the sum with
 * the buffers a render holds). Each module adds its own buffers:
 * glint__need_view_device (camera), glint__need_scene (upload),
 * glint__need_vertex_out (vertex), glint__need_bins and glint__need_planes
 * (raster), glint__post_need (post_device), glint__need_frame (frame);
 * glint__render_need (render.c) puts them together. */
typedef struct glint_device_need {
    uint64_t total;           /* bytes in all (saturating) */
    uint64_t largest;         /* the largest single buffer */
    const char *largest_what; /* what it is for */
} glint_device_need;

/* Adds a buffer of bytes (0 counts as the 64 bytes glint__device_buffer
 * allocates: OpenCL buffers cannot be empty). */
void glint__need_add(glint_device_need *n, uint64_t bytes, const char *what);
/* a * b, or UINT64_MAX when that overflows */
uint64_t glint__mul_sat(uint64_t a, uint64_t b);
/* GLINT_OK when n fits the device (global memory in all, max allocation per
 * buffer); else GLINT_ERROR_TOO_LARGE: "SUBJECT needs N MiB of device memory,
 * device has M MiB (max single allocation K MiB)". */
glint_result glint__need_check(const glint_context *ctx, const glint_device_need *n,
                               const char *subject);
/* SoA stride of n elements: a multiple of 16, at least 16 */
uint32_t glint__soa_stride(uint32_t n);
/* Grows the device buffer *m (of *have bytes) to at least size bytes: a
 * new, uninitialized buffer when it is smaller. */
glint_result glint__buffer_grow(glint_context *ctx, cl_mem *m, size_t *have, size_t size,
                                const char *what);
/* The size of a buffer (0 for NULL). */
uint64_t glint__mem_size(cl_mem m);

#ifdef __cplusplus
}
#endif
#endif
