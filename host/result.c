/* result.c: result names, version, logging and allocation: the error idiom. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "result.h"

#define STR2(x) #x
#define STR(x) STR2(x)

int glint_version_number(void) { return GLINT_VERSION_NUMBER; }

const char *glint_version_string(void)
{
    return STR(GLINT_VERSION_MAJOR) "." STR(GLINT_VERSION_MINOR) "." STR(GLINT_VERSION_PATCH);
}

const char *glint_result_name(glint_result r)
{
    switch (r) {
#define G(name) \
    case name:  \
        return #name;
        G(GLINT_OK)
        G(GLINT_ERROR_INVALID_ARGUMENT)
        G(GLINT_ERROR_OUT_OF_MEMORY)
        G(GLINT_ERROR_NO_DEVICE)
        G(GLINT_ERROR_IO)
        G(GLINT_ERROR_PARSE)
        G(GLINT_ERROR_INVALID_SCENE)
        G(GLINT_ERROR_UNSUPPORTED)
        G(GLINT_ERROR_TOO_LARGE)
        G(GLINT_ERROR_BUILD)
        G(GLINT_ERROR_NOT_READY)
        G(GLINT_ERROR_INTERNAL)
        G(GLINT_ERROR_ACCESS)
#undef G
#define C(name) \
    case name:  \
        return #name;
        C(CL_DEVICE_NOT_FOUND)
        C(CL_DEVICE_NOT_AVAILABLE)
        C(CL_COMPILER_NOT_AVAILABLE)
        C(CL_MEM_OBJECT_ALLOCATION_FAILURE)
        C(CL_OUT_OF_RESOURCES)
        C(CL_OUT_OF_HOST_MEMORY)
        C(CL_PROFILING_INFO_NOT_AVAILABLE)
        C(CL_MEM_COPY_OVERLAP)
        C(CL_IMAGE_FORMAT_MISMATCH)
        C(CL_IMAGE_FORMAT_NOT_SUPPORTED)
        C(CL_BUILD_PROGRAM_FAILURE)
        C(CL_MAP_FAILURE)
        C(CL_MISALIGNED_SUB_BUFFER_OFFSET)
        C(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
        C(CL_COMPILE_PROGRAM_FAILURE)
        C(CL_LINKER_NOT_AVAILABLE)
        C(CL_LINK_PROGRAM_FAILURE)
        C(CL_DEVICE_PARTITION_FAILED)
        C(CL_KERNEL_ARG_INFO_NOT_AVAILABLE)
        C(CL_INVALID_VALUE)
        C(CL_INVALID_DEVICE_TYPE)
        C(CL_INVALID_PLATFORM)
        C(CL_INVALID_DEVICE)
        C(CL_INVALID_CONTEXT)
        C(CL_INVALID_QUEUE_PROPERTIES)
        C(CL_INVALID_COMMAND_QUEUE)
        C(CL_INVALID_HOST_PTR)
        C(CL_INVALID_MEM_OBJECT)
        C(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR)
        C(CL_INVALID_IMAGE_SIZE)
        C(CL_INVALID_SAMPLER)
        C(CL_INVALID_BINARY)
        C(CL_INVALID_BUILD_OPTIONS)
        C(CL_INVALID_PROGRAM)
        C(CL_INVALID_PROGRAM_EXECUTABLE)
        C(CL_INVALID_KERNEL_NAME)
        C(CL_INVALID_KERNEL_DEFINITION)
        C(CL_INVALID_KERNEL)
        C(CL_INVALID_ARG_INDEX)
        C(CL_INVALID_ARG_VALUE)
        C(CL_INVALID_ARG_SIZE)
        C(CL_INVALID_KERNEL_ARGS)
        C(CL_INVALID_WORK_DIMENSION)
        C(CL_INVALID_WORK_GROUP_SIZE)
        C(CL_INVALID_WORK_ITEM_SIZE)
        C(CL_INVALID_GLOBAL_OFFSET)
        C(CL_INVALID_EVENT_WAIT_LIST)
        C(CL_INVALID_EVENT)
        C(CL_INVALID_OPERATION)
        C(CL_INVALID_GL_OBJECT)
        C(CL_INVALID_BUFFER_SIZE)
        C(CL_INVALID_MIP_LEVEL)
        C(CL_INVALID_GLOBAL_WORK_SIZE)
        C(CL_INVALID_PROPERTY)
        C(CL_INVALID_IMAGE_DESCRIPTOR)
        C(CL_INVALID_COMPILER_OPTIONS)
        C(CL_INVALID_LINKER_OPTIONS)
        C(CL_INVALID_DEVICE_PARTITION_COUNT)
#undef C
    case -1001:
        return "CL_PLATFORM_NOT_FOUND_KHR";
    default:
        return r < 0 ? "CL_UNKNOWN_ERROR" : "GLINT_UNKNOWN_ERROR";
    }
}

/* The host services of a context: its first member (context.h). Failures
 * of calls without a context are kept per thread. */
static glint_host *host_of(const glint_context *ctx) { return (glint_host *)ctx; }
static _Thread_local glint_host thread_host;

static void vlog(const glint_context *ctx, glint_log_level level, glint_result code,
                 const char *fmt, va_list ap)
{
    glint_host *h = ctx ? host_of(ctx) : &thread_host;
    const bool keep = level == GLINT_LOG_LEVEL_ERROR; /* glint_context_get_last_error */
    if (!keep && (!h->log || level > h->log_level))
        return;
    char msg[sizeof h->last_error];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (keep) {
        h->last_code = code;
        memcpy(h->last_error, msg, sizeof msg);
    }
    if (h->log && level <= h->log_level)
        h->log(h->log_user, level, code, msg);
}

glint_result glint__fail(const glint_context *ctx, glint_result code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(ctx, GLINT_LOG_LEVEL_ERROR, code, fmt, ap);
    va_end(ap);
    return code;
}

glint_result glint__fail_cl(const glint_context *ctx, cl_int err, const char *what)
{
    glint_result code = err;
    if (err == CL_MEM_OBJECT_ALLOCATION_FAILURE || err == CL_OUT_OF_RESOURCES ||
        err == CL_OUT_OF_HOST_MEMORY || err == CL_INVALID_BUFFER_SIZE)
        return glint__fail(ctx, code, "%s failed: %s (%d): the device is out of memory", what,
                           glint_result_name(code), (int)err);
    return glint__fail(ctx, code, "%s failed: %s (%d)", what, glint_result_name(code), (int)err);
}

void glint__log(const glint_context *ctx, glint_log_level level, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(ctx, level, GLINT_OK, fmt, ap);
    va_end(ap);
}

void *glint__alloc(const glint_context *ctx, size_t size)
{
    if (size == 0)
        size = 1;
    const glint_host *h = ctx ? host_of(ctx) : NULL;
    if (h && h->allocator.alloc)
        return h->allocator.alloc(h->allocator.user, size);
    return malloc(size);
}

void *glint__calloc(const glint_context *ctx, size_t count, size_t size)
{
    if (size && count > SIZE_MAX / size)
        return NULL;
    size_t n = count * size;
    void *p = glint__alloc(ctx, n);
    if (p && n)
        memset(p, 0, n);
    return p;
}

void glint__free(const glint_context *ctx, void *ptr)
{
    if (!ptr)
        return;
    const glint_host *h = ctx ? host_of(ctx) : NULL;
    if (h && h->allocator.free)
        h->allocator.free(h->allocator.user, ptr);
    else
        free(ptr);
}

void glint_free(glint_context *ctx, void *ptr) { glint__free(ctx, ptr); }

glint_result glint__reserve(const glint_context *ctx, void **ptr, size_t *cap, size_t need,
                            size_t elem)
{
    if (need <= *cap)
        return GLINT_OK;
    size_t n = *cap ? *cap : 16;
    while (n < need)
        n = n > SIZE_MAX / 2 ? need : n * 2;
    if (n > SIZE_MAX / elem)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE, "array of %zu elements is too large", need);
    void *p = glint__alloc(ctx, n * elem);
    if (!p)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (%zu bytes)",
                           n * elem);
    if (*ptr) {
        memcpy(p, *ptr, *cap * elem);
        glint__free(ctx, *ptr);
    }
    *ptr = p;
    *cap = n;
    return GLINT_OK;
}

double glint__now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

const char *glint_context_get_last_error(const glint_context *ctx, glint_result *code)
{
    const glint_host *h = ctx ? host_of(ctx) : &thread_host;
    if (code)
        *code = h->last_code;
    return h->last_error;
}

void glint__keep_thread_error(const glint_context *ctx)
{
    if (!ctx)
        return;
    thread_host.last_code = host_of(ctx)->last_code;
    memcpy(thread_host.last_error, host_of(ctx)->last_error, sizeof thread_host.last_error);
}

/* ------------------------------------------------------------ versioned structs */

static bool all_zero(const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (p[i])
            return false;
    return true;
}

/* The size field a caller's struct begins with; under its own size: not
 * initialized. */
static glint_result caller_size(const glint_context *ctx, const void *p, size_t have,
                                const char *type, size_t *size)
{
    memcpy(size, p, sizeof *size);
    if (*size >= sizeof *size)
        return GLINT_OK;
    return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                       "%s.size is %zu: initialize it with its _INIT macro (the size of the "
                       "struct, %zu bytes in this version)",
                       type, *size, have);
}

glint_result glint__struct_in(const glint_context *ctx, const void *in, size_t have, void *out,
                              const char *type)
{
    size_t size;
    GLINT_TRY(caller_size(ctx, in, have, type, &size));
    if (size > have && !all_zero((const unsigned char *)in + have, size - have))
        return glint__fail(ctx, GLINT_ERROR_UNSUPPORTED,
                           "%s of %zu bytes sets fields this library (%s, %zu bytes) does not "
                           "know",
                           type, size, glint_version_string(), have);
    memset(out, 0, have);
    memcpy(out, in, size < have ? size : have);
    memcpy(out, &have, sizeof have);
    return GLINT_OK;
}

glint_result glint__struct_out(const glint_context *ctx, const void *src, size_t have, void *out,
                               const char *type)
{
    size_t size;
    GLINT_TRY(caller_size(ctx, out, have, type, &size));
    /* the fields the caller knows; a newer caller's own fields past ours: zero */
    memcpy((char *)out + sizeof size, (const char *)src + sizeof size,
           (size < have ? size : have) - sizeof size);
    if (size > have)
        memset((char *)out + have, 0, size - have);
    return GLINT_OK;
}
