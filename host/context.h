/* context.h: the context: OpenCL platform, device, queue and the programs
 * built on it (context.c). */
#ifndef GLINT_CONTEXT_H
#define GLINT_CONTEXT_H
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------ context */

/* Built programs a context keeps (least recently used dropped past it).
 * Rebuilding a dropped one costs PoCL 3.1 about 1 MiB that it never gives
 * back (measured by tests/test_soak.c: 50 states cycling through 24 slots
 * grew 1.3 MiB a round, none with room for all), so the room is generous:
 * a program's own resident cost is small. */
#define GLINT_MAX_PROGRAMS 64

/* The programs it holds (program.h). */
typedef struct glint_program glint_program;

struct glint_context {
    glint_host host; /* first: result.c reaches it from the context pointer */
    cl_platform_id platform;
    cl_device_id device;
    cl_context cl;
    cl_command_queue queue;
    cl_ulong max_alloc, global_mem;
    bool local_mem_dedicated; /* CL_DEVICE_LOCAL_MEM_TYPE is CL_LOCAL (GPUs) */
    bool is_gpu;
    /* the device's lanes for the vertex stage and per-pixel shading: 16 on
     * a CPU device whose native float vector holds 16 (AVX-512: 0.76-0.84 of
     * the 8-lane time on Zen 4, docs/bench.md), else 8; glint__auto_lanes
     * takes them where the work is large */
    uint32_t lanes;
    bool allow_outside_uris; /* glint_context_desc's: glTF URIs may leave the scene's tree */
    char device_name[512];
    char driver_version[128];
    /* built programs, least recently used first; each allocated on its own,
     * so that a program a render holds stays put while it gets the next
     * (a render uses at most 4: vertex, raster, shade, dither) */
    glint_program *programs[GLINT_MAX_PROGRAMS];
    uint32_t num_programs;
    /* set by the program module with the first program it adds, so that
     * glint_context_destroy releases them (this module sits below it) */
    void (*release_programs)(glint_context *ctx);
};

/* A device buffer of size bytes (initialized from host when not NULL);
 * failures name what it was for and how many bytes it needed. */
glint_result glint__device_buffer(const glint_context *ctx, cl_mem_flags flags, size_t size,
                                  const void *host, cl_mem *out, const char *what);

#ifdef __cplusplus
}
#endif
#endif
