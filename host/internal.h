/*
 * internal.h: what the host files share. Not installed.
 *
 * Host files, in pipeline order:
 *   result.c        result names, version, logging, allocation (the error idiom)
 *   context.c       OpenCL platform/device choice, queue
 *   program.c       kernel programs per stage: -D options assembled in one place
 *   program_cache.c built programs kept on disk as device binaries
 *   scene.c         scene building, validation, features      (scene_gltf.cpp loads glTF into it)
 *   camera.c        camera, default camera, headlight, view constants
 *   upload.c        scene -> device buffers (SoA)
 *   vertex.c        stage 1: vertex lighting launch
 *   raster.c        stage 2: clip/setup, chunk binning, tile raster launches
 *   shade.c         stage 2b: per-pixel lighting (GLINT_SHADING_PHONG)
 *   output.c        stage 3: the exact lookup tables of the post stage (post.h)
 *   dither.c        post stage parameters, tables, the serial C reference
 *   post.c          stage 3 on the device: encode, dither, halftone launches;
 *                   glint_encode_image
 *   render.c        glint_render: the stages in order, timing
 *   memory.c        device memory a frame or render needs, checked before allocating
 *   frame.c         render target, readback
 *   image_png.c, image_ppm.c, image_exr.c   file writers (I/O at the edges)
 */
#ifndef GLINT_INTERNAL_H
#define GLINT_INTERNAL_H

#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdbool.h>

#include "glint.h"
#include "../kernels/glint_abi.h"
#include "../kernels/glint_post.h"

#ifdef __cplusplus
extern "C" {
#endif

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
#define glint__warn(ctx, ...) glint__log((ctx), GLINT_LOG_WARNING, __VA_ARGS__)
#define glint__info(ctx, ...) glint__log((ctx), GLINT_LOG_INFO, __VA_ARGS__)

/* Allocation through the context's allocator (ctx may be NULL: malloc). */
void *glint__alloc(const glint_context *ctx, size_t size);
void *glint__calloc(const glint_context *ctx, size_t count, size_t size);
void glint__free(const glint_context *ctx, void *ptr);
/* Grows *ptr (of *cap elements of size elem) to hold at least need elements. */
glint_result glint__reserve(const glint_context *ctx, void **ptr, size_t *cap, size_t need,
                            size_t elem);
double glint__now_ms(void);

/* ------------------------------------------------------------ device memory (memory.c)
 * The device buffers a frame or a render needs, added up before anything is
 * allocated, with the sizes the allocations use (tests compare the sum with
 * the buffers a render holds). Each file adds its own buffers:
 * glint__need_frame (frame.c), glint__need_scene (upload.c), glint__post_need
 * (post.c); glint__render_need (memory.c) puts them together. */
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
/* SoA stride of n elements: a multiple of 16, at least 16 (upload.c) */
uint32_t glint__soa_stride(uint32_t n);

/* ------------------------------------------------------------ context */

#define GLINT_MAX_PROGRAMS 24

/* The kernel programs, one per stage (program.c lists their files). */
typedef enum glint_program_kind {
    GLINT_PROGRAM_VERTEX, /* glint_vertex: the lighting features */
    GLINT_PROGRAM_RASTER, /* glint_setup, glint_chunks, glint_raster; glint_encode(_grey) */
    GLINT_PROGRAM_SHADE,  /* glint_shade (per-pixel lighting) */
    GLINT_PROGRAM_DITHER, /* the post stage's maximum, ordered, halftone, diffusion */
    GLINT_PROGRAM_KINDS
} glint_program_kind;
#define GLINT_PROGRAM_MAX_KERNELS 16
#define GLINT_PROGRAM_MAX_FILES 6 /* kernels/ files a program compiles */

typedef struct glint_program {
    glint_program_kind kind;
    char *options; /* key together with the kind and device: the sources are fixed */
    cl_program program;
    bool stored; /* in the binary cache (loaded from it, or written after its first use) */
    bool cached; /* loaded from the binary cache */
    /* the kernels of its kind; the others stay NULL */
    cl_kernel k_vertex, k_setup, k_chunks, k_raster, k_shade, k_encode;
    /* post stage (post.c): maximum, ordered/random, halftone, and per error
     * diffusion kernel (GLINT_PM_FS..ATKINSON) the raster wavefront and the
     * serpentine scan */
    cl_kernel k_encode_grey, k_post_max, k_halftone;
    cl_kernel k_ordered[4]; /* by 2 grey + linear */
    cl_kernel k_diffuse[GLINT_PM_ATKINSON + 1], k_serpentine[GLINT_PM_ATKINSON + 1];
} glint_program;

struct glint_context {
    glint_allocator allocator;
    glint_log_fn log;
    void *log_user;
    glint_log_level log_level;
    cl_platform_id platform;
    cl_device_id device;
    cl_context cl;
    cl_command_queue queue;
    cl_ulong max_alloc, global_mem;
    bool local_mem_dedicated; /* CL_DEVICE_LOCAL_MEM_TYPE is CL_LOCAL (GPUs) */
    bool is_gpu;
    char device_name[512];
    char driver_version[128];
    /* built programs, least recently used first; each allocated on its own,
     * so that a program a render holds stays put while it gets the next
     * (a render uses at most 4: vertex, raster, shade, dither) */
    glint_program *programs[GLINT_MAX_PROGRAMS];
    uint32_t num_programs;
};

/* A device buffer of size bytes (initialized from host when not NULL);
 * failures name what it was for and how many bytes it needed. */
glint_result glint__device_buffer(const glint_context *ctx, cl_mem_flags flags, size_t size,
                                  const void *host, cl_mem *out, const char *what);

/* ------------------------------------------------------------ program */

/* Kernel features a render needs; program.c turns them into -D options. */
typedef struct glint_kernel_features {
    /* what the lights and materials need (each false removes code whose
     * value would be zero for the scene) */
    bool directional, positional, spot_smooth, spot_warn, range, empirical;
    bool diffuse, specular, fresnel, two_sided;
    /* model choices */
    bool phong, infinite_viewer;
    bool general; /* tests and bench: every "needs" flag on (the unspecialized kernel) */
    bool no_cull; /* tests: skip no work whose value is exactly 0 (GLINT_CULL=0) */
    bool per_pixel; /* GLINT_SHADING_PHONG: visibility buffer, then a shade pass */
    bool coverage; /* tests only: raster counts covering triangles per pixel in R */
    bool light_tiles; /* the vertex stage stages the lights in local memory */
    /* a bit per light class (GLINT_LIGHT_CLASS_KEY) with a copy of the light loop
     * of its own, and whether any other class may occur */
    uint32_t classes;
    bool class_other;
} glint_kernel_features;

/* The -D options of the lighting specialization for f (every flag; what
 * glint_render_kernel_options reports; snprintf's return value). */
int glint__program_options(const glint_kernel_features *f, char *buf, size_t n);
/* The options of kind's program for f: only the flags its files read. */
int glint__program_kind_options(glint_program_kind kind, const glint_kernel_features *f,
                                char *buf, size_t n);
const char *glint__program_kind_name(glint_program_kind kind);
/* The embedded sources of kind's program, in order (*count of them, at
 * most GLINT_PROGRAM_MAX_FILES). */
glint_result glint__program_source(glint_program_kind kind, const char **src, cl_uint *count);
/* The features glint_render uses for s and desc (validated), with extra's
 * forced ones (tests) on top. */
void glint__render_features(const glint_scene *s, const glint_render_desc *desc,
                            const glint_kernel_features *extra, glint_kernel_features *kf);
/* prog's build log on the context's device (glint__free it), NULL where it
 * is empty or cannot be allocated */
char *glint__build_log(glint_context *ctx, cl_program prog);
/* The built program of kind for f (NULL: no features; cached in the
 * context). Adds its build time to *built_ms (nothing when cached). */
glint_result glint__program_get(glint_context *ctx, glint_program_kind kind,
                                const glint_kernel_features *f, glint_program **out,
                                double *built_ms);
void glint__programs_release(glint_context *ctx);
/* Writes the programs built from source since the last call to the binary
 * cache (after a frame: the binary then holds the work-group functions its
 * kernels were launched with). */
void glint__programs_store(glint_context *ctx);
/* The binary cache (program_cache.c): a program kept by an earlier process
 * for kind and options on this device (to be built), or NULL; and keeping
 * one. Failures are misses, never errors. */
cl_program glint__program_cache_load(glint_context *ctx, glint_program_kind kind,
                                     const char *options);
void glint__program_cache_store(glint_context *ctx, const glint_program *p);

/* ------------------------------------------------------------ scene */

typedef struct glint_scene_camera {
    bool present;
    glint_camera_type type;
    double world[16]; /* camera -> world, column-major */
    double yfov, ymag, znear, zfar;
} glint_scene_camera;

/* An area light as added (glint_area_light_desc, validated), and the range
 * of its samples in glint_scene.lights. */
typedef struct glint_area_rec {
    double world[16], size[2], axis[3];
    uint32_t samples[2]; /* its own grid */
    float color[3], intensity;
    uint32_t first, count;
} glint_area_rec;

struct glint_scene {
    glint_context *ctx;
    /* vertices, world space, SoA */
    uint32_t nv;
    size_t cap_v;
    float *px, *py, *pz, *nx, *ny, *nz, *kdr, *kdg, *kdb;
    uint32_t *mat; /* material index per vertex */
    /* triangles */
    uint32_t nt;
    size_t cap_t;
    uint32_t *idx; /* 3 per triangle, into the scene's vertices */
    /* materials: kd of the material (before COLOR_0) is kept for info */
    uint32_t nm;
    size_t cap_m;
    glint_material_desc *materials;
    /* lights, ready for the device (area lights expanded) */
    uint32_t nl;
    size_t cap_l;
    glint_gpu_light *lights;
    uint32_t punctual_lights, area_lights;
    /* area lights as given, and where their samples are in lights */
    uint32_t nareas, area_samples; /* area_samples: the knob, 0 = each light's own */
    size_t cap_a;
    glint_area_rec *areas;
    glint_scene_camera camera;
    glint_scene_settings settings;
    uint32_t used_features; /* GLINT_FEATURE_* accumulated while building */
    float bmin[3], bmax[3];
    /* device copy (upload.c) */
    uint64_t generation, uploaded_generation;
    cl_mem d_vin, d_vmat, d_idx, d_mat, d_lights;
    uint32_t d_vstride, d_ngroups; /* d_ngroups: light groups on the device (upload.c) */
    /* set by the glTF loader around each builder call: scene.c prefixes its
     * messages with it ("file.gltf: mesh 2 primitive 0 (node 5)") */
    const char *log_context;
};

/* Computes the scene's features (glint_scene_info.features) */
uint32_t glint__scene_features(const glint_scene *s);
/* The light classes of a scene that get a copy of the light loop of their
 * own (those with the most lights; lighting.cl, GLINT_CLASSES): each copy
 * costs the program build about as much as the rest of the vertex kernel. */
#define GLINT_CLASS_COPIES 2
/* Where a scene has more classes, it gets copies beside the general loop
 * from this many lights on (the loop is then most of the frame). */
#define GLINT_CLASS_COPIES_LIGHTS 64
/* Kernel features of a scene (program specialization). */
void glint__scene_kernel_features(const glint_scene *s, glint_kernel_features *f);
void glint__scene_release_device(glint_scene *s);

/* glTF loading (scene_gltf.cpp): fills an empty scene through the public
 * builder calls. data/size: the file contents; is_glb: binary container;
 * base_dir: where relative URIs resolve (NULL: data: URIs only). */
glint_result glint__gltf_load(glint_scene *scene, const void *data, size_t size, bool is_glb,
                              const char *base_dir, const char *name);

/* ------------------------------------------------------------ camera */

typedef struct glint_view_setup {
    glint_gpu_view view;
    glint_gpu_light headlight; /* used when the scene has no lights */
    bool use_headlight;
    double view_proj[16];     /* the double-precision matrix (tests, reference); world ->
                                 clip times 2^clip_scale_log2 (homogeneous: the same image) */
    int clip_scale_log2;      /* <= 0: scenes whose clip coordinates would pass 2^100 */
    double eye[3], to_viewer[3]; /* world space, unscaled */
} glint_view_setup;

/* Camera (or the default camera) for an image of width x height. */
glint_result glint__view_setup(const glint_scene *s, uint32_t width, uint32_t height,
                               glint_view_setup *out);

/* ------------------------------------------------------------ upload */

glint_result glint__scene_upload(glint_scene *s, double *upload_ms);
/* glint_gpu_material.spec_cut for the exponent ns */
float glint__spec_cut(float ns);
/* The lights in the kernel's order: grouped by class (kind, attenuation
 * rule, Warn p = 1), scene order within a class. */
void glint__lights_ordered(const glint_gpu_light *in, uint32_t n, glint_gpu_light *out);
/* The number of glint_gpu_light8 groups of n lights: each class's lights
 * in groups of 8, the last one padded; at least 1 (no lights: one group of
 * padding). */
uint32_t glint__light_groups(const glint_gpu_light *in, uint32_t n);
/* The device layout of n ordered lights: glint__light_groups(in, n) groups. */
void glint__lights_pack(const glint_gpu_light *in, uint32_t n, glint_gpu_light8 *out);
/* The scene's device copy, as glint__scene_upload allocates it. */
void glint__need_scene(glint_device_need *n, const glint_scene *s);

#include "post.h"

/* ------------------------------------------------------------ frame */

struct glint_frame {
    glint_context *ctx;
    uint32_t width, height;
    uint32_t tiles_x, tiles_y;
    cl_mem d_view;    /* glint_gpu_view */
    cl_mem d_vout;    /* vertex stage output SoA */
    size_t vout_bytes;
    cl_mem d_tri;     /* setup records SoA */
    size_t tri_bytes;
    cl_mem d_chunks;  /* chunk tile bounds SoA */
    size_t chunk_bytes;
    cl_mem d_color;   /* float R, G, B planes */
    cl_mem d_depth;   /* float plane */
    cl_mem d_rgb8;    /* uint8 RGB interleaved, the post stage's output */
    size_t rgb8_bytes; /* its size (halftone output is larger than the frame) */
    cl_mem d_headlight; /* one glint_gpu_light */
    cl_mem d_tiles;     /* uint8 per tile: drawn, written by a fused raster */
    bool fused; /* the last render encoded in the raster: the colour and
                 * depth images hold only the drawn tiles' covered pixels */
    glint_post_state post; /* post.c */
    uint32_t lut_shift; /* the code table's bucket shift (as the view had it) */
    bool rendered;
    bool have_rgb, have_linear, have_depth; /* host copies current */
    float *h_linear, *h_depth;
    uint8_t *h_rgb8;
    size_t h_rgb8_bytes;
};

/* Makes sure the per-scene-size buffers of the frame are large enough. */
glint_result glint__frame_reserve(glint_frame *f, uint32_t nv_fields_stride, uint32_t ntri_stride,
                                  uint32_t nchunks);
/* The frame's own buffers at width x height with an RGB8 image of
 * rgb8_bytes (3 W H, or the halftone output), as glint_frame_create and
 * the post stage allocate them. */
void glint__need_frame(glint_device_need *n, uint32_t width, uint32_t height, uint64_t rgb8_bytes);
/* The frame's per-scene buffers for vertex and triangle SoA strides vstride,
 * tstride and nchunks chunks, as glint__frame_reserve allocates them. */
void glint__need_frame_scene(glint_device_need *n, uint32_t vstride, uint32_t tstride,
                             uint32_t nchunks);
/* Plane c (0..2: colour R, G, B; 3: depth) of the rectangle x0, y0, w x h
 * of the last render into out (w h floats), as a cleared image would hold
 * it: after a fused render (the raster encoded) the device holds only the
 * drawn tiles' covered pixels, and the rest reads as 0. */
glint_result glint__frame_region(glint_frame *f, uint32_t c, uint32_t x0, uint32_t y0, uint32_t w,
                                 uint32_t h, float *out);
/* Sum of the sizes of the device buffers f and s hold now (tests, bench). */
uint64_t glint__held_bytes(const glint_frame *f, const glint_scene *s);

/* ------------------------------------------------------------ render */

/* Everything a render of s into f with post stage p needs on the device
 * (the post stage's tables must be ready: glint__post_tables_ready). */
void glint__render_need(glint_device_need *n, const glint_scene *s, const glint_frame *f,
                        const glint_post_params *p);

/* glint_render with the kernel features forced on top of the scene's
 * (tests: coverage counting). */
glint_result glint__render(glint_context *ctx, glint_scene *s, const glint_render_desc *desc,
                           glint_frame *f, const glint_kernel_features *extra);

/* ------------------------------------------------------------ stages */

typedef struct glint_stage_events {
    cl_event vertex, setup, chunks, raster, shade, encode, encode_last;
} glint_stage_events;

glint_result glint__vertex_stage(glint_context *ctx, glint_program *p, glint_scene *s,
                                 glint_frame *f, bool headlight, cl_event *ev);
glint_result glint__raster_stage(glint_context *ctx, glint_program *p, glint_scene *s,
                                 glint_frame *f, uint32_t local_size, glint_stage_events *ev);
/* Per-pixel lighting of the visibility buffer the raster stage left. */
glint_result glint__shade_stage(glint_context *ctx, glint_program *p, glint_scene *s,
                                glint_frame *f, bool headlight, cl_event *ev);

/* ------------------------------------------------------------ image files (image_ppm.c)
 * Shared by the writers: argument check (format names the file type in
 * messages), fopen with the errno text, and a close that checks fclose and
 * removes a partial regular file after any failure (r != GLINT_OK). */
glint_result glint__image_args(const glint_context *ctx, const char *format, const char *path,
                               uint32_t width, uint32_t height, const void *pixels);
glint_result glint__image_open(const glint_context *ctx, const char *format, const char *path,
                               FILE **out);
glint_result glint__image_close(const glint_context *ctx, const char *format, const char *path,
                                FILE *f, glint_result r);

/* ------------------------------------------------------------ math helpers (camera.c) */
void glint__mat4_mul(const double a[16], const double b[16], double out[16]);
bool glint__mat4_invert(const double m[16], double out[16]);
/* inverse transpose of the upper 3x3 of m, as a column-major 3x3; false if singular */
bool glint__normal_matrix(const double m[16], double out[9]);

#ifdef __cplusplus
}
#endif
#endif /* GLINT_INTERNAL_H */
