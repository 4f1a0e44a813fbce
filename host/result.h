/* result.h: what every host file starts from (result.c): the OpenCL and
 * public headers, the kernels' shared structs, the error idiom, logging and
 * allocation through a context's host services. Host modules, each a header
 * and its .c files, include only the modules below them; the order, lowest
 * first (tests/include_graph.py checks that no include goes upwards):
 *   result    error idiom, logging, allocation   result.c
 *   context   device, queue, programs held       context.c
 *   memory    device memory a render needs       memory.c
 *   linalg    matrices                            linalg.c
 *   program   kernel programs and launches       program.c, program_cache.c
 *   scene     scene building and features        scene.c, scene_gltf.cpp
 *   camera    view constants                     camera.c
 *   upload    the scene's device copy            upload.c
 *   vertex    stage 1: vertex lighting           vertex.c
 *   raster    stage 2: setup, bins, tiles        raster.c
 *   shadow    stage 1b: the shadow maps          shadow.c
 *   shade     stage 2b: per-pixel lighting       shade.c
 *   post      stage 3 on the host: tables, the serial reference
 *                                                post_lut.c, post_serial.c
 *   post_device  stage 3 on the device           post_device.c
 *   image     image files                        image_ppm.c, image_png.c, image_exr.c
 *   frame     the render target                  frame.c
 *   render    glint_render                       render.c
 */
#ifndef GLINT_RESULT_H
#define GLINT_RESULT_H

#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>

#include "glint.h"
#include "../kernels/glint_abi.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A context's host services: the first member of struct glint_context
 * (context.h), so that the functions below reach them from a context
 * pointer without the rest of the context. The last error's message is
 * kept for glint_context_last_error. */
typedef struct glint_host {
    glint_allocator allocator;
    glint_log_fn log;
    void *log_user;
    glint_log_level log_level;
    glint_result last_code;
    char last_error[1024];
} glint_host;

/* ------------------------------------------------------------ error idiom
 * Every fallible internal function returns glint_result. A failure is
 * reported once, where it is detected, with glint__fail (logs the message
 * with the code, returns the code). Callers propagate with GLINT_TRY or
 * jump to one cleanup label:
 *
 *     glint_result r = GLINT_OK;
 *     GLINT_CHECK(r, step(...));          // r = step(); if (r) goto cleanup
 *     GLINT_CL(ctx, r, clFoo(...), "clFoo");   // CL error -> logged, goto cleanup
 *   cleanup:
 *     release...; return r;
 */
#define GLINT_TRY(expr)                 \
    do {                                \
        glint_result glint__r = (expr); \
        if (glint__r != GLINT_OK)       \
            return glint__r;            \
    } while (0)
#define GLINT_CHECK(r, expr)   \
    do {                       \
        (r) = (expr);          \
        if ((r) != GLINT_OK)   \
            goto cleanup;      \
    } while (0)
#define GLINT_CL(ctx, r, call, what)                         \
    do {                                                     \
        cl_int glint__e = (call);                            \
        if (glint__e != CL_SUCCESS) {                        \
            (r) = glint__fail_cl((ctx), glint__e, (what));   \
            goto cleanup;                                    \
        }                                                    \
    } while (0)

glint_result glint__fail(const glint_context *ctx, glint_result code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
glint_result glint__fail_cl(const glint_context *ctx, cl_int err, const char *what);
void glint__log(const glint_context *ctx, glint_log_level level, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
#define glint__warn(ctx, ...) glint__log((ctx), GLINT_LOG_LEVEL_WARNING, __VA_ARGS__)
#define glint__info(ctx, ...) glint__log((ctx), GLINT_LOG_LEVEL_INFO, __VA_ARGS__)

/* Allocation through the context's allocator (ctx may be NULL: malloc). */
void *glint__alloc(const glint_context *ctx, size_t size);
void *glint__calloc(const glint_context *ctx, size_t count, size_t size);
void glint__free(const glint_context *ctx, void *ptr);
/* Grows *ptr (of *cap elements of size elem) to hold at least need elements. */
glint_result glint__reserve(const glint_context *ctx, void **ptr, size_t *cap, size_t need,
                            size_t elem);
double glint__now_ms(void);

/* The failure a context keeps for glint_context_get_last_error, copied to
 * the calling thread's (a context about to go: glint_context_create). */
void glint__keep_thread_error(const glint_context *ctx);

/* Versioned structs (include/glint.h): a caller's struct `in`, whose first
 * member is its size_t size, into `out`, this library's struct of `have`
 * bytes: the fields the caller has, the rest zero (their defaults), and
 * out's size set to have. GLINT_ERROR_INVALID_ARGUMENT when the size is
 * under sizeof(size_t) (0: not initialized), GLINT_ERROR_UNSUPPORTED when
 * the caller's struct is larger and sets a byte this library does not
 * know. type names the struct in messages. */
glint_result glint__struct_in(const glint_context *ctx, const void *in, size_t have, void *out,
                              const char *type);
/* This library's struct src (have bytes) into the caller's out, up to
 * out's size (bytes past ours zeroed); out's size field kept. */
glint_result glint__struct_out(const glint_context *ctx, const void *src, size_t have, void *out,
                               const char *type);
#define GLINT_STRUCT_IN(ctx, in, out) \
    glint__struct_in((ctx), (in), sizeof *(out), (out), glint__type_name(*(out)))
#define GLINT_STRUCT_OUT(ctx, src, out) \
    glint__struct_out((ctx), (src), sizeof *(src), (out), glint__type_name(*(src)))
/* The public struct's name, for messages. */
#define glint__type_name(x)                                                  \
    _Generic((x), glint_context_desc: "glint_context_desc",                  \
             glint_device_info: "glint_device_info",                         \
             glint_material_desc: "glint_material_desc",                     \
             glint_mesh_desc: "glint_mesh_desc",                             \
             glint_light_desc: "glint_light_desc",                           \
             glint_area_light_desc: "glint_area_light_desc",                 \
             glint_camera_desc: "glint_camera_desc",                         \
             glint_scene_settings: "glint_scene_settings",                   \
             glint_scene_info: "glint_scene_info",                           \
             glint_frame_desc: "glint_frame_desc",                           \
             glint_image: "glint_image",                                     \
             glint_encode_desc: "glint_encode_desc",                         \
             glint_render_stats: "glint_render_stats",                       \
             glint_render_desc: "glint_render_desc", default: "struct")

#ifdef __cplusplus
}
#endif
#endif
