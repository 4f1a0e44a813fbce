/* context.c: OpenCL platform and device choice, context and queue. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "context.h"

#define MAX_PLATFORMS 16
#define MAX_DEVICES 64

/* Every device of every platform, in platform order. */
typedef struct device_entry {
    cl_platform_id platform;
    cl_device_id device;
    uint32_t p, d;
    cl_device_type type;
    char name[256];
} device_entry;

static uint32_t enumerate(device_entry *out, uint32_t cap)
{
    cl_platform_id plats[MAX_PLATFORMS];
    cl_uint np = 0;
    if (clGetPlatformIDs(MAX_PLATFORMS, plats, &np) != CL_SUCCESS)
        return 0;
    uint32_t n = 0;
    for (cl_uint p = 0; p < np && p < MAX_PLATFORMS; ++p) {
        cl_device_id devs[MAX_DEVICES];
        cl_uint nd = 0;
        if (clGetDeviceIDs(plats[p], CL_DEVICE_TYPE_ALL, MAX_DEVICES, devs, &nd) != CL_SUCCESS)
            continue;
        char pname[120] = "";
        clGetPlatformInfo(plats[p], CL_PLATFORM_NAME, sizeof pname - 1, pname, NULL);
        for (cl_uint d = 0; d < nd && d < MAX_DEVICES; ++d) {
            if (n >= cap)
                return n;
            device_entry *e = &out[n++];
            e->platform = plats[p];
            e->device = devs[d];
            e->p = p;
            e->d = d;
            e->type = 0;
            clGetDeviceInfo(devs[d], CL_DEVICE_TYPE, sizeof e->type, &e->type, NULL);
            char dname[128] = "";
            clGetDeviceInfo(devs[d], CL_DEVICE_NAME, sizeof dname - 1, dname, NULL);
            snprintf(e->name, sizeof e->name, "%s / %s", pname, dname);
        }
    }
    return n;
}

glint_result glint_device_list(glint_device_info *out, uint32_t cap, uint32_t *count)
{
    if (!count || (cap && !out))
        return glint__fail(NULL, GLINT_ERROR_INVALID_ARGUMENT, "glint_device_list: NULL argument");
    const size_t stride = cap ? out[0].size : 0; /* the caller's struct size */
    device_entry all[MAX_DEVICES];
    uint32_t n = enumerate(all, MAX_DEVICES);
    for (uint32_t i = 0; i < n && i < cap; ++i) {
        glint_device_info d = GLINT_DEVICE_INFO_INIT;
        d.platform_index = all[i].p;
        d.device_index = all[i].d;
        d.is_cpu = (all[i].type & CL_DEVICE_TYPE_CPU) != 0;
        d.is_gpu = (all[i].type & CL_DEVICE_TYPE_GPU) != 0;
        snprintf(d.name, sizeof d.name, "%s", all[i].name);
        glint_device_info *o = (glint_device_info *)((char *)out + i * stride);
        o->size = stride; /* out[0].size says it for every entry */
        GLINT_TRY(GLINT_STRUCT_OUT(NULL, &d, o));
    }
    *count = n;
    return GLINT_OK;
}

static bool contains_nocase(const char *hay, const char *needle)
{
    size_t n = strlen(needle);
    for (; *hay; ++hay) {
        size_t i = 0;
        while (i < n && hay[i] && tolower((unsigned char)hay[i]) == tolower((unsigned char)needle[i]))
            ++i;
        if (i == n)
            return true;
    }
    return n == 0;
}

/* "P:D" index pair? */
static bool parse_index(const char *sel, uint32_t *p, uint32_t *d)
{
    char *end;
    unsigned long a = strtoul(sel, &end, 10);
    if (end == sel || *end != ':')
        return false;
    const char *s2 = end + 1;
    unsigned long b = strtoul(s2, &end, 10);
    if (end == s2 || *end)
        return false;
    *p = (uint32_t)a;
    *d = (uint32_t)b;
    return true;
}

static glint_result choose(const glint_context *ctx, const char *sel, device_entry *chosen)
{
    device_entry all[MAX_DEVICES];
    uint32_t n = enumerate(all, MAX_DEVICES);
    if (n == 0)
        return glint__fail(ctx, GLINT_ERROR_NO_DEVICE,
                           "no OpenCL device found (is an ICD such as pocl-opencl-icd installed?)");
    if (!sel || !*sel) {
        for (uint32_t i = 0; i < n; ++i)
            if (all[i].type & CL_DEVICE_TYPE_CPU) {
                *chosen = all[i];
                return GLINT_OK;
            }
        *chosen = all[0];
        return GLINT_OK;
    }
    uint32_t p, d;
    bool by_index = parse_index(sel, &p, &d);
    for (uint32_t i = 0; i < n; ++i)
        if (by_index ? (all[i].p == p && all[i].d == d) : contains_nocase(all[i].name, sel)) {
            *chosen = all[i];
            return GLINT_OK;
        }
    return glint__fail(ctx, GLINT_ERROR_NO_DEVICE,
                       "no OpenCL device matches \"%s\" (%u devices; see 'glint devices')", sel, n);
}

glint_result glint_context_create(const glint_context_desc *desc, glint_context **out)
{
    if (!out)
        return glint__fail(NULL, GLINT_ERROR_INVALID_ARGUMENT, "glint_context_create: NULL out");
    *out = NULL;
    glint_context_desc d = GLINT_CONTEXT_DESC_INIT;
    if (desc)
        GLINT_TRY(GLINT_STRUCT_IN(NULL, desc, &d));
    desc = &d;
    if (!desc->allocator.alloc != !desc->allocator.free)
        return glint__fail(NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_context_desc.allocator: set both alloc and free, or neither");
    glint_context tmp = {0};
    tmp.host.allocator = desc->allocator;
    tmp.host.log = desc->log;
    tmp.host.log_user = desc->log_user;
    tmp.host.log_level = desc->log_level;
    glint_context *ctx = glint__calloc(&tmp, 1, sizeof *ctx);
    if (!ctx) {
        glint__fail(&tmp, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (context)");
        glint__keep_thread_error(&tmp);
        return GLINT_ERROR_OUT_OF_MEMORY;
    }
    *ctx = tmp;
    ctx->allow_outside_uris = desc->allow_outside_uris != 0;

    glint_result r = GLINT_OK;
    device_entry e;
    cl_int err = CL_SUCCESS;
    GLINT_CHECK(r, choose(ctx, desc->device, &e));
    ctx->platform = e.platform;
    ctx->device = e.device;
    snprintf(ctx->device_name, sizeof ctx->device_name, "%s", e.name);
    clGetDeviceInfo(e.device, CL_DRIVER_VERSION, sizeof ctx->driver_version - 1,
                    ctx->driver_version, NULL);
    clGetDeviceInfo(e.device, CL_DEVICE_MAX_MEM_ALLOC_SIZE, sizeof ctx->max_alloc,
                    &ctx->max_alloc, NULL);
    clGetDeviceInfo(e.device, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof ctx->global_mem,
                    &ctx->global_mem, NULL);
    cl_device_local_mem_type lmt = CL_GLOBAL;
    clGetDeviceInfo(e.device, CL_DEVICE_LOCAL_MEM_TYPE, sizeof lmt, &lmt, NULL);
    ctx->local_mem_dedicated = lmt == CL_LOCAL;
    ctx->is_gpu = (e.type & CL_DEVICE_TYPE_GPU) != 0;
    cl_uint native_float = 0;
    clGetDeviceInfo(e.device, CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT, sizeof native_float,
                    &native_float, NULL);
    ctx->lanes = !ctx->is_gpu && native_float >= 16 ? 16 : 8;
    cl_context_properties props[] = {CL_CONTEXT_PLATFORM, (cl_context_properties)e.platform, 0};
    ctx->cl = clCreateContext(props, 1, &e.device, NULL, NULL, &err);
    GLINT_CL(ctx, r, err, "clCreateContext");
    ctx->queue = clCreateCommandQueue(ctx->cl, e.device, CL_QUEUE_PROFILING_ENABLE, &err);
    GLINT_CL(ctx, r, err, "clCreateCommandQueue");
    glint__info(ctx, "device %u:%u %s (driver %s)", e.p, e.d, ctx->device_name,
                ctx->driver_version);
    *out = ctx;
    return GLINT_OK;
cleanup:
    glint__keep_thread_error(ctx); /* for glint_context_get_last_error(NULL) */
    glint_context_destroy(ctx);
    return r;
}

void glint_context_destroy(glint_context *ctx)
{
    if (!ctx)
        return;
    if (ctx->release_programs)
        ctx->release_programs(ctx);
    if (ctx->queue)
        clReleaseCommandQueue(ctx->queue);
    if (ctx->cl)
        clReleaseContext(ctx->cl);
    glint__free(ctx, ctx);
}

const char *glint_context_get_device_name(const glint_context *ctx)
{
    return ctx ? ctx->device_name : "";
}

const char *glint_context_get_driver_version(const glint_context *ctx)
{
    return ctx ? ctx->driver_version : "";
}

glint_result glint__device_buffer(const glint_context *ctx, cl_mem_flags flags, size_t size,
                                  const void *host, cl_mem *out, const char *what)
{
    *out = NULL;
    size_t n = size ? size : 64; /* OpenCL buffers cannot be empty */
    if (n > ctx->max_alloc)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "%s needs %zu bytes in one device buffer; the device allows %llu", what,
                           n, (unsigned long long)ctx->max_alloc);
    if (size && host)
        flags |= CL_MEM_COPY_HOST_PTR;
    cl_int err = CL_SUCCESS;
    cl_mem m = clCreateBuffer(ctx->cl, flags, n, size ? (void *)host : NULL, &err);
    if (err != CL_SUCCESS || !m)
        return glint__fail(ctx, err ? err : CL_MEM_OBJECT_ALLOCATION_FAILURE,
                           "cannot allocate %zu bytes of device memory for %s: %s", n, what,
                           glint_result_name(err));
    *out = m;
    return GLINT_OK;
}
