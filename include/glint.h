/*
 * glint: an OpenCL data-parallel renderer of the classic illumination model.
 *
 * Pipeline: scene (glTF or built through this API) -> vertex lighting (all
 * lights, per unique vertex) -> clip/setup -> tile rasterization into a
 * z-buffer with Gouraud interpolation -> the post stage: output encoding
 * (sRGB or a pure power gamma through exact lookup tables) at 1 to 8 bits,
 * with error diffusion, ordered or random dithering, or halftone cells.
 *
 * Objects: glint_context (OpenCL platform, device, queue, built programs),
 * glint_scene (flattened world-space geometry, materials, lights, camera),
 * glint_frame (render target: linear float RGB, depth, 8-bit RGB).
 * Each has a create/destroy pair; destroy accepts NULL.
 *
 * Errors: every fallible call returns a glint_result. 0 is success. OpenCL's
 * own error codes (negative) pass through unchanged; glint's own codes are
 * positive, from 1000 up. glint_result_name() names either kind. The
 * detailed message goes to the context's log callback (silent without one)
 * and stays readable with glint_context_get_last_error.
 *
 * Thread-safety: calls on different contexts, and on objects created from
 * different contexts, may run concurrently. Calls on one context or on any
 * object created from it must be serialized by the caller. The functions that
 * take no object (glint_result_name, glint_version_*, glint_device_list)
 * may be called from any thread at any time.
 *
 * Names: functions are glint_<object>_<verb> (glint_scene_add_mesh,
 * glint_frame_get_image, glint_png_write); enum values carry their type's
 * name (GLINT_LIGHT_TYPE_POINT of glint_light_type).
 *
 * Versioned structs: every struct passed in or filled in begins with
 * `size_t size`, the caller's sizeof, so that a program built against an
 * older header (whose structs lack the newer fields at their end) keeps
 * working with a newer library: the fields past its size take their
 * defaults, and results are written only up to it. Initialize each with
 * its GLINT_..._INIT macro (the size, every other field zero), then set
 * what you need; zero means the default written beside each field. A size
 * of 0 is refused (GLINT_ERROR_INVALID_ARGUMENT), and a size larger than
 * this library's struct is accepted only when the bytes it does not know
 * are zero (GLINT_ERROR_UNSUPPORTED otherwise). Fields are only ever added
 * at the end.
 */
#ifndef GLINT_H
#define GLINT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GLINT_VERSION_MAJOR 0
#define GLINT_VERSION_MINOR 3
#define GLINT_VERSION_PATCH 0
#define GLINT_VERSION_NUMBER \
    (GLINT_VERSION_MAJOR * 10000 + GLINT_VERSION_MINOR * 100 + GLINT_VERSION_PATCH)

#if defined(__GNUC__)
#define GLINT_API __attribute__((visibility("default")))
#else
#define GLINT_API
#endif

/* The initializer of a versioned struct: its size, every other field zero
 * (designated, so that -Wextra stays quiet; a function template in C++). */
#ifdef __cplusplus
}
template <class T> inline T glint_init_()
{
    T t{};
    t.size = sizeof(T);
    return t;
}
extern "C" {
#define GLINT_INIT_(type) glint_init_<type>()
#else
#define GLINT_INIT_(type) {.size = sizeof(type)}
#endif

/* ------------------------------------------------------------------ results */

typedef int32_t glint_result;
enum {
    GLINT_OK = 0,
    /* Negative values are OpenCL error codes (CL_OUT_OF_RESOURCES = -5,
     * CL_BUILD_PROGRAM_FAILURE = -11, ...), passed through unchanged. */
    GLINT_ERROR_INVALID_ARGUMENT = 1000, /* NULL where an object is needed, bad enum */
    GLINT_ERROR_OUT_OF_MEMORY = 1001,    /* host allocation failed */
    GLINT_ERROR_NO_DEVICE = 1002,        /* no OpenCL platform/device matches */
    GLINT_ERROR_IO = 1003,               /* file cannot be opened, read or written */
    GLINT_ERROR_PARSE = 1004,            /* malformed glTF (JSON, GLB container) */
    GLINT_ERROR_INVALID_SCENE = 1005,    /* scene content breaks the conventions */
    GLINT_ERROR_UNSUPPORTED = 1006,      /* valid input glint cannot handle */
    GLINT_ERROR_TOO_LARGE = 1007,        /* size beyond limits or device memory */
    GLINT_ERROR_BUILD = 1008,            /* kernel program build failed */
    GLINT_ERROR_NOT_READY = 1009,        /* frame read before any render */
    GLINT_ERROR_INTERNAL = 1010,         /* a glint bug: please report */
    GLINT_ERROR_ACCESS = 1011            /* a file the input may not read: a glTF buffer
                                            URI outside the scene's directory tree
                                            (glint_context_desc.allow_outside_uris) */
};

/* Static name of a result: "GLINT_OK", "CL_OUT_OF_RESOURCES", ... Never NULL. */
GLINT_API const char *glint_result_name(glint_result r);

/* Run-time version, equal to GLINT_VERSION_NUMBER of the header it was built with. */
GLINT_API int glint_version_number(void);
GLINT_API const char *glint_version_string(void); /* "0.3.0" */

/* ------------------------------------------------------------------ context */

typedef struct glint_context glint_context;
typedef struct glint_scene glint_scene;
typedef struct glint_frame glint_frame;

typedef enum glint_log_level {
    GLINT_LOG_LEVEL_ERROR = 0,
    GLINT_LOG_LEVEL_WARNING = 1,
    GLINT_LOG_LEVEL_INFO = 2, /* program builds and their options, device chosen */
    GLINT_LOG_LEVEL_DEBUG = 3
} glint_log_level;

/* code is the result the message explains (GLINT_OK for warnings/info). */
typedef void (*glint_log_fn)(void *user, glint_log_level level, glint_result code,
                             const char *message);

/* Host allocator. Both or neither: with only one set, create fails with
 * GLINT_ERROR_INVALID_ARGUMENT. alloc returns NULL on failure; free(NULL)
 * must be accepted. Used for every host allocation glint owns, except the
 * temporary parse tree of the glTF parser (C++ standard allocator). */
typedef struct glint_allocator {
    void *(*alloc)(void *user, size_t size); /* NULL = malloc */
    void (*free)(void *user, void *ptr);     /* NULL = free */
    void *user;
} glint_allocator;

typedef struct glint_context_desc {
    size_t size; /* sizeof(glint_context_desc): GLINT_CONTEXT_DESC_INIT */
    /* Device selector: NULL or "" = the first CPU device of any platform,
     * else the first device of any type. "P:D" = device D of platform P
     * (indices as glint_device_list gives them). Anything else: the first
     * device whose "platform name / device name" contains it (case-insensitive).
     * The library does not read GLINT_DEVICE; the tools pass it here. */
    const char *device;
    glint_log_fn log;         /* NULL = silent */
    void *log_user;           /* passed to log */
    glint_log_level log_level; /* 0 = GLINT_LOG_LEVEL_ERROR: the most verbose level passed to log */
    glint_allocator allocator; /* zero = malloc/free */
    /* 0 (the default): a glTF file's buffer URIs may name files in its own
     * directory tree only (after "..", symbolic links); absolute paths and
     * file: URIs are GLINT_ERROR_ACCESS. 1: any file the process can read. */
    uint32_t allow_outside_uris;
} glint_context_desc;
#define GLINT_CONTEXT_DESC_INIT GLINT_INIT_(glint_context_desc)

/* desc NULL = defaults. */
GLINT_API glint_result glint_context_create(const glint_context_desc *desc, glint_context **out);
GLINT_API void glint_context_destroy(glint_context *ctx);
/* "platform name / device name" of the context's device. */
GLINT_API const char *glint_context_get_device_name(const glint_context *ctx);
/* Driver version string of the device (CL_DRIVER_VERSION). */
GLINT_API const char *glint_context_get_driver_version(const glint_context *ctx);
/* The message of the last failure of a call on ctx (or on an object made
 * from it), "" when none has failed; with ctx NULL, of the last failure on
 * the calling thread of a call that had no context (glint_context_create,
 * glint_device_list). *code (code may be NULL) gets its result. The text
 * stays valid until the next failure it would report. */
GLINT_API const char *glint_context_get_last_error(const glint_context *ctx, glint_result *code);

typedef struct glint_device_info {
    size_t size; /* sizeof(glint_device_info): GLINT_DEVICE_INFO_INIT */
    uint32_t platform_index, device_index;
    uint32_t is_cpu, is_gpu;
    char name[256]; /* "platform name / device name" */
} glint_device_info;
#define GLINT_DEVICE_INFO_INIT GLINT_INIT_(glint_device_info)

/* Lists every OpenCL device. Fills up to cap entries of out (out may be NULL
 * when cap is 0) and sets *count to the total number of devices. The
 * entries are out[0].size bytes apart (set it; the others' size fields are
 * written). */
GLINT_API glint_result glint_device_list(glint_device_info *out, uint32_t cap, uint32_t *count);

/* ------------------------------------------------------------------ scenes */

/* Model features a scene uses (glint_scene_info.features). */
enum {
    GLINT_FEATURE_POINT = 1u << 0,
    GLINT_FEATURE_DIRECTIONAL = 1u << 1,
    GLINT_FEATURE_SPOT_SMOOTH = 1u << 2,  /* KHR smooth cone */
    GLINT_FEATURE_SPOT_WARN = 1u << 3,    /* Warn cos^p cone */
    GLINT_FEATURE_AREA = 1u << 4,         /* area lights (as sampled Warn emitters) */
    GLINT_FEATURE_ATT_INVSQ = 1u << 5,    /* 1/max(d^2,1e-4) */
    GLINT_FEATURE_ATT_RANGE = 1u << 6,    /* KHR range window */
    GLINT_FEATURE_ATT_EMPIRICAL = 1u << 7, /* min(1, 1/(a0+a1 d+a2 d^2)) */
    GLINT_FEATURE_BLINN = 1u << 8,        /* N.H specular */
    GLINT_FEATURE_PHONG = 1u << 9,        /* V.R specular */
    GLINT_FEATURE_FRESNEL = 1u << 10,     /* Schlick W(theta) on some material */
    GLINT_FEATURE_SPECULAR = 1u << 11,    /* some material has ks != 0 */
    GLINT_FEATURE_INFINITE_VIEWER = 1u << 12,
    GLINT_FEATURE_AMBIENT = 1u << 13,     /* Ia != 0 */
    GLINT_FEATURE_TWO_SIDED = 1u << 14,   /* doubleSided material */
    GLINT_FEATURE_VERTEX_COLOR = 1u << 15, /* COLOR_0 */
    GLINT_FEATURE_TRANSMISSION = 1u << 16, /* kt > 0: composited layers (docs/pipeline.md) */
    GLINT_FEATURE_HEADLIGHT = 1u << 17,   /* no light in the scene: headlight added */
    GLINT_FEATURE_ORTHOGRAPHIC = 1u << 18,
    GLINT_FEATURE_DEFAULT_CAMERA = 1u << 19,
    GLINT_FEATURE_DIFFUSE = 1u << 20,     /* some material has kd != 0 */
    GLINT_FEATURE_SHADOWS = 1u << 21      /* some light casts shadows (GLINT_SHADOWS_SCENE) */
};

typedef struct glint_material_desc {
    size_t size;               /* sizeof(glint_material_desc): GLINT_MATERIAL_DESC_INIT */
    float ka[3], kd[3], ks[3]; /* RGB, linear; all zero is a valid black material */
    float ns;                  /* specular exponent, >= 0 */
    float kt;                  /* transmission 0..1: I = (1 - kt) I_refl + kt I_behind */
    uint32_t fresnel;          /* 0 = constant ks; 1 = Schlick with ks as F0 */
    uint32_t double_sided;     /* 0 = one-sided lighting; 1 = two-sided */
    /* Transmissive materials (kt > 0; scene conventions, "Transparency"): */
    float ior;                 /* index of refraction, > 0; 0 = 1.5 */
    float thickness;           /* the refraction shift's path, >= 0; 0 = a thin wall
                                  (applied with GLINT_REFRACTION_SHIFT) */
    float frost;               /* diffuse transmission, 0..1: what is seen through
                                  the glass is blurred; 0 = clear */
} glint_material_desc;
#define GLINT_MATERIAL_DESC_INIT GLINT_INIT_(glint_material_desc)

typedef struct glint_mesh_desc {
    size_t size;            /* sizeof(glint_mesh_desc): GLINT_MESH_DESC_INIT */
    uint32_t vertex_count;
    const float *positions; /* required: 3 floats per vertex */
    const float *normals;   /* NULL = area-weighted smooth normals per vertex */
    const float *colors;    /* NULL = white; else RGB per vertex, multiplies kd */
    uint32_t index_count;   /* multiple of 3; 0 with indices NULL = non-indexed */
    const uint32_t *indices; /* NULL = vertices taken three by three */
    uint32_t material;      /* index returned by glint_scene_add_material */
    const float *transform; /* NULL = identity; else 16 floats, column-major, model->world */
} glint_mesh_desc;
#define GLINT_MESH_DESC_INIT GLINT_INIT_(glint_mesh_desc)

/* The same numbers as the kernels' light kinds (kernels/glint_abi.h, where
 * a spot with warn = 1 is a kind of its own, 3). */
typedef enum glint_light_type {
    GLINT_LIGHT_TYPE_DIRECTIONAL = 0,
    GLINT_LIGHT_TYPE_POINT = 1,
    GLINT_LIGHT_TYPE_SPOT = 2
} glint_light_type;

typedef enum glint_attenuation {
    GLINT_ATTENUATION_DEFAULT = 0,  /* range > 0 ? GLINT_ATTENUATION_RANGE : GLINT_ATTENUATION_INVSQ */
    GLINT_ATTENUATION_INVSQ = 1,    /* 1 / max(d^2, 1e-4) */
    GLINT_ATTENUATION_RANGE = 2,    /* clamp(1-(d/range)^4,0,1)^2 / max(d^2,1e-4) */
    GLINT_ATTENUATION_EMPIRICAL = 3 /* min(1, 1/(a0 + a1 d + a2 d^2)) */
} glint_attenuation;

typedef struct glint_light_desc {
    size_t size;             /* sizeof(glint_light_desc): GLINT_LIGHT_DESC_INIT */
    glint_light_type type;   /* 0 = directional (set it: the default is no choice) */
    float position[3];       /* world space (point, spot) */
    float direction[3];      /* world space, the way the light travels (spot axis,
                                directional); zero = (0,0,-1) */
    float color[3];          /* zero = white */
    float intensity;         /* I = color * intensity; 0 = dark light */
    glint_attenuation attenuation; /* 0 = by range */
    float range;             /* > 0 with GLINT_ATTENUATION_RANGE */
    float a[3];              /* empirical coefficients a0, a1, a2 */
    float inner_cone, outer_cone; /* spot half-angles in radians; outer 0 = pi/4 */
    uint32_t warn;           /* 0 = KHR smooth cone; 1 = Warn cos^p inside outer_cone */
    float warn_exponent;     /* p with warn = 1 */
    uint32_t shadows;        /* 1 = casts shadows (with GLINT_SHADOWS_SCENE) */
} glint_light_desc;
#define GLINT_LIGHT_DESC_INIT GLINT_INIT_(glint_light_desc)

/* A rectangle in the light's local XY plane facing its local -Z, emitting as
 * samples[0]*samples[1] point samples at cell centres, each a Warn spot with
 * p = 1 aimed down -Z, with intensity/(nx*ny) each. */
typedef struct glint_area_light_desc {
    size_t size;             /* sizeof(glint_area_light_desc): GLINT_AREA_LIGHT_DESC_INIT */
    const float *transform;  /* NULL = identity; 16 floats column-major, local->world */
    float extent[2];         /* the rectangle, zero = 1 x 1 */
    uint32_t samples[2];     /* zero = 1 */
    float color[3];          /* zero = white */
    float intensity;
    uint32_t shadows;        /* 1 = every sample casts shadows (GLINT_SHADOWS_SCENE) */
} glint_area_light_desc;
#define GLINT_AREA_LIGHT_DESC_INIT GLINT_INIT_(glint_area_light_desc)

typedef enum glint_camera_type {
    GLINT_CAMERA_TYPE_PERSPECTIVE = 0,
    GLINT_CAMERA_TYPE_ORTHOGRAPHIC = 1
} glint_camera_type;

typedef struct glint_camera_desc {
    size_t size;            /* sizeof(glint_camera_desc): GLINT_CAMERA_DESC_INIT */
    glint_camera_type type; /* 0 = perspective */
    const float *transform; /* NULL = identity; camera->world (looks down -Z, +Y up) */
    float yfov;             /* perspective vertical field of view, radians; 0 = pi/4 */
    float ymag;             /* orthographic half height; 0 = 1 */
    float znear;            /* > 0 (perspective); 0 = 0.1 */
    float zfar;             /* 0 = infinite (perspective only) */
} glint_camera_desc;
#define GLINT_CAMERA_DESC_INIT GLINT_INIT_(glint_camera_desc)

typedef enum glint_specular_model {
    GLINT_SPECULAR_MODEL_BLINN = 0, /* max(N.H,0)^ns */
    GLINT_SPECULAR_MODEL_PHONG = 1  /* max(V.R,0)^ns */
} glint_specular_model;

typedef struct glint_scene_settings {
    size_t size;                   /* sizeof(glint_scene_settings): GLINT_SCENE_SETTINGS_INIT */
    float ambient[3];              /* Ia; zero = none */
    glint_specular_model specular; /* 0 = Blinn */
    uint32_t infinite_viewer;      /* 0 = local viewer */
    uint32_t shadows;              /* 1 = every light casts shadows (GLINT_SHADOWS_SCENE) */
} glint_scene_settings;
#define GLINT_SCENE_SETTINGS_INIT GLINT_INIT_(glint_scene_settings)

/* An empty scene. Add materials, meshes and lights; set a camera. */
GLINT_API glint_result glint_scene_create(glint_context *ctx, glint_scene **out);
/* Loads .gltf (with its .bin files beside it) or .glb by file name. */
GLINT_API glint_result glint_scene_load_file(glint_context *ctx, const char *path,
                                             glint_scene **out);
/* Loads from memory: GLB, or glTF JSON whose buffers are data: URIs. base_dir
 * (may be NULL) resolves relative buffer URIs of JSON input. */
GLINT_API glint_result glint_scene_load_memory(glint_context *ctx, const void *data, size_t size,
                                               const char *base_dir, glint_scene **out);
GLINT_API void glint_scene_destroy(glint_scene *scene);

GLINT_API glint_result glint_scene_add_material(glint_scene *scene, const glint_material_desc *m,
                                                uint32_t *out_index);
/* Copies the data, transforms to world space, validates (NaN/inf positions,
 * indices out of range: errors; zero-length or NaN normals: recomputed with
 * a warning). Degenerate triangles are kept (they draw nothing). */
GLINT_API glint_result glint_scene_add_mesh(glint_scene *scene, const glint_mesh_desc *m);
GLINT_API glint_result glint_scene_add_light(glint_scene *scene, const glint_light_desc *l);
GLINT_API glint_result glint_scene_add_area_light(glint_scene *scene,
                                                  const glint_area_light_desc *a);
/* Without a camera, the default camera of the conventions frames the scene. */
GLINT_API glint_result glint_scene_set_camera(glint_scene *scene, const glint_camera_desc *c);
/* The quality knob of area lights: n > 0 samples every area light of the
 * scene (added before or after) on an n x n grid instead of its own
 * samples[]; 0 restores each light's own. At most 2^20 samples per light. */
GLINT_API glint_result glint_scene_set_area_samples(glint_scene *scene, uint32_t n);
GLINT_API glint_result glint_scene_set_settings(glint_scene *scene,
                                                const glint_scene_settings *s);

typedef struct glint_scene_info {
    size_t size;              /* sizeof(glint_scene_info): GLINT_SCENE_INFO_INIT */
    uint32_t triangles, vertices;
    uint32_t lights;          /* point lights after area-light expansion, headlight excluded */
    uint32_t punctual_lights, area_lights;
    uint32_t materials;
    uint32_t transmissive_materials; /* kt > 0 */
    uint32_t features;        /* GLINT_FEATURE_* bits */
    float bounds_min[3], bounds_max[3]; /* world-space box of the vertices */
} glint_scene_info;
#define GLINT_SCENE_INFO_INIT GLINT_INIT_(glint_scene_info)

/* Fills *info up to info->size. */
GLINT_API glint_result glint_scene_get_info(const glint_scene *scene, glint_scene_info *info);
/* Name of one GLINT_FEATURE_* bit ("point", "spot-warn", ...); NULL if unknown. */
GLINT_API const char *glint_feature_name(uint32_t feature_bit);

/* ------------------------------------------------------------------ frames */

/* The largest frame side: triangle bounding boxes travel as packed 16-bit
 * pixel coordinates (docs/pipeline.md, "Limits"). Device memory usually
 * ends first: about 19 bytes per pixel (docs/pipeline.md gives the formula). */
#define GLINT_FRAME_MAX_SIDE 32767u

typedef struct glint_frame_desc {
    size_t size;            /* sizeof(glint_frame_desc): GLINT_FRAME_DESC_INIT */
    uint32_t width, height; /* 0 = 1920 x 1080; each at most GLINT_FRAME_MAX_SIDE */
} glint_frame_desc;
#define GLINT_FRAME_DESC_INIT GLINT_INIT_(glint_frame_desc)

/* glint_frame_create and glint_render check, before allocating, that the
 * device buffers they need fit the device (CL_DEVICE_GLOBAL_MEM_SIZE in all,
 * CL_DEVICE_MAX_MEM_ALLOC_SIZE each): when not, they fail with
 * GLINT_ERROR_TOO_LARGE and a message "needs N MiB of device memory, device
 * has M MiB (max single allocation K MiB)". The check counts the frame and
 * scene at hand, not other objects of the context or other processes. */

/* desc NULL = 1920 x 1080. */
GLINT_API glint_result glint_frame_create(glint_context *ctx, const glint_frame_desc *desc,
                                          glint_frame **out);
GLINT_API void glint_frame_destroy(glint_frame *frame);

typedef enum glint_image_kind {
    GLINT_IMAGE_KIND_RGB_LINEAR = 0, /* float RGB interleaved, linear radiance, unclamped */
    GLINT_IMAGE_KIND_DEPTH = 1,      /* float, reversed-Z: 1 at near, 0 at far and background */
    GLINT_IMAGE_KIND_RGB8 = 2        /* uint8 RGB interleaved, the post stage's output
                                        (glint_render_desc.encode); n times the frame's
                                        width and height under GLINT_DITHER_HALFTONEn */
} glint_image_kind;

typedef struct glint_image {
    size_t size;             /* sizeof(glint_image): GLINT_IMAGE_INIT */
    uint32_t width, height;
    uint32_t channels;       /* 3 or 1 */
    uint32_t bytes_per_channel; /* 4 (float) or 1 (uint8) */
    const void *data;        /* rows top to bottom, tightly packed; owned by the frame */
} glint_image;
#define GLINT_IMAGE_INIT GLINT_INIT_(glint_image)

/* The frame's image of the last render, read back from the device on first
 * use after each render (time this call to measure readback; it is not part
 * of glint_render_stats.frame_ms), into *out up to out->size. Valid until
 * the next render or destroy. */
GLINT_API glint_result glint_frame_get_image(glint_frame *frame, glint_image_kind kind,
                                             glint_image *out);

/* ------------------------------------------------------------------ post stage
 * What turns linear radiance into the encoded 8-bit image, in this order:
 * Rec. 709 luminance (grey), exposure and saturation, the display transfer
 * through exact tables, then quantization to 2^bits levels by rounding,
 * error diffusion, ordered or random thresholds, or halftone cells.
 * docs/dithering.md defines every step exactly; the device result equals
 * glint's serial C reference bit for bit. */

typedef enum glint_saturate {
    GLINT_SATURATE_CLAMP = 0, /* values outside [0, 1] (after exposure) are clamped */
    GLINT_SATURATE_MAX = 1    /* divide by the image's largest finite value first
                                 (instead of display_max), then clamp */
} glint_saturate;

typedef enum glint_dither {
    GLINT_DITHER_NONE = 0,      /* the nearest code, correctly rounded */
    GLINT_DITHER_FS = 1,        /* error diffusion: Floyd-Steinberg */
    GLINT_DITHER_JJN = 2,       /* error diffusion: Jarvis-Judice-Ninke */
    GLINT_DITHER_STUCKI = 3,    /* error diffusion: Stucki */
    GLINT_DITHER_SIERRA = 4,    /* error diffusion: Sierra (three rows) */
    GLINT_DITHER_ATKINSON = 5,  /* error diffusion: Atkinson (keeps 6/8 of the error) */
    GLINT_DITHER_BAYER = 6,     /* ordered, Bayer 8x8 */
    GLINT_DITHER_RANDOM = 7,    /* random threshold: a hash of (x, y, channel, seed) */
    GLINT_DITHER_HALFTONE2 = 8, /* each pixel becomes a 2x2 cell of output pixels: */
    GLINT_DITHER_HALFTONE3 = 9, /*   the RGB8 image is n times wider and taller, */
    GLINT_DITHER_HALFTONE4 = 10 /*   with n^2 (2^bits - 1) + 1 levels per channel */
} glint_dither;

typedef enum glint_scan {
    GLINT_SCAN_RASTER = 0,    /* every row left to right */
    GLINT_SCAN_SERPENTINE = 1 /* odd rows right to left, the kernel mirrored */
} glint_scan;

typedef enum glint_domain {
    GLINT_DOMAIN_DISPLAY = 0, /* dither the display code values (the common way) */
    GLINT_DOMAIN_LINEAR = 1   /* dither linear light towards the displayed linear
                                 value of each output level (keeps the displayed mean) */
} glint_domain;

typedef struct glint_encode_desc {
    size_t size;        /* sizeof(glint_encode_desc): GLINT_ENCODE_DESC_INIT */
    float gamma;        /* 0 = exact sRGB (IEC 61966-2-1); else the pure power
                           V = (I / a)^(1 / gamma), gamma in [0.2, 10] */
    float display_max;  /* a: the display's maximum, I = a V^gamma; 0 = 1; > 0, finite */
    float exposure;     /* EV: intensities are multiplied by 2^EV first; 0 = none; |EV| <= 64 */
    glint_saturate saturate; /* 0 = clamp */
    uint32_t bits;      /* bits per channel of the output codes, 1..8; 0 = 8. The RGB8
                           image stores code k of L = 2^bits - 1 as round(255 k / L) */
    uint32_t grey;      /* 0 = RGB; 1 = one luminance channel (Rec. 709 weights on
                           linear RGB, before exposure), stored in R = G = B */
    glint_dither dither; /* 0 = none */
    glint_scan scan;    /* error diffusion only; 0 = raster */
    glint_domain domain; /* error diffusion, ordered, random, halftone; 0 = display */
    uint32_t seed;      /* GLINT_DITHER_RANDOM: the seed of the threshold hash */
} glint_encode_desc;
#define GLINT_ENCODE_DESC_INIT GLINT_INIT_(glint_encode_desc)

/* Runs the post stage on a linear float RGB image (interleaved, rows top to
 * bottom, as glint_exr_read returns it) on the context's device: the same
 * code path as glint_render's. desc NULL = defaults. *out gets out_width x
 * out_height RGB8 pixels (halftone: n times the input size), allocated with
 * the context's allocator; release it with glint_free. */
GLINT_API glint_result glint_image_encode(glint_context *ctx, const glint_encode_desc *desc,
                                          uint32_t width, uint32_t height, const float *rgb,
                                          uint8_t **out, uint32_t *out_width,
                                          uint32_t *out_height);

/* ------------------------------------------------------------------ render */

typedef enum glint_interp {
    GLINT_INTERP_PERSPECTIVE = 0, /* perspective-correct Gouraud */
    GLINT_INTERP_LINEAR = 1       /* classic screen-linear Gouraud */
} glint_interp;

typedef enum glint_shading {
    GLINT_SHADING_GOURAUD = 0, /* light each vertex, interpolate the intensity */
    GLINT_SHADING_PHONG = 1,   /* per pixel: interpolate position and normal
                                  (renormalized) and light each visible pixel
                                  once, with the same model */
    GLINT_SHADING_ADAPTIVE = 2 /* per triangle: Gouraud where the sampled error of
                                  its interpolation is at most half the tolerance
                                  (glint_render_desc.tolerance), else per pixel
                                  (docs/pipeline.md, "Adaptive shading") */
} glint_shading;

typedef struct glint_render_stats {
    size_t size;         /* sizeof(glint_render_stats): GLINT_RENDER_STATS_INIT */
    double frame_ms;     /* wall time: scene resident on device -> image on device */
    double upload_ms;    /* scene upload to the device (0 when already resident) */
    /* per stage, from OpenCL profiling events (device time) */
    double vertex_ms, setup_ms, bin_ms, raster_ms, output_ms;
    double shade_ms;     /* per-pixel lighting (GLINT_SHADING_PHONG), else 0 */
    double build_ms;     /* program builds this render needed (0 when cached) */
    uint64_t vertex_light_evals; /* vertices x lights */
    uint32_t light_tiles; /* 1: the vertex stage staged the lights in local memory */
    uint64_t device_bytes; /* device memory this render needs: the frame's images and
                              per-scene buffers, the scene's copy and the post
                              stage's tables and scratch (what the check compares
                              with the device's memory) */
    double shadow_ms;      /* the shadow maps' passes (device time), 0 without */
    uint32_t shadow_lights; /* lights that cast shadows in this render */
    uint32_t shadow_maps;   /* maps the render used (a point light's cube counts 6) */
    /* GLINT_SHADING_ADAPTIVE (else 0): triangles seen (covering a pixel) and
     * the ones of them lit per pixel; covered pixels and the ones of them
     * lit per pixel */
    uint64_t adaptive_triangles, adaptive_pixel_triangles;
    uint64_t adaptive_pixels, adaptive_pixel_pixels;
    double adaptive_ms; /* the per-triangle choice (device time); the per-pixel
                           lighting of the chosen pixels is in shade_ms */
    uint32_t shadow_maps_drawn; /* of shadow_maps, those this render drew: a map
                                   is kept from the frame's last render while the
                                   scene and its light's view are unchanged
                                   (glint_render_desc.shadow_redraw) */
    uint32_t lanes; /* the points a work-item of the vertex stage lit at once: 8 or 16
                       (glint_render_desc.lanes; per-pixel shading's pass ran
                       at the same width unless the lit raster held it: 8) */
} glint_render_stats;
#define GLINT_RENDER_STATS_INIT GLINT_INIT_(glint_render_stats)

/* Which kernel program renders: by default one built for the features the
 * scene uses (light kinds, attenuation rules, cones, specular model,
 * Schlick, ks = 0, kd = 0, infinite viewer, two-sided; see
 * glint_scene_get_kernel_options), which gives the same image as the general
 * program (every feature compiled in) within float rounding; GENERAL is
 * for measuring what specialization buys. */
typedef enum glint_kernel {
    GLINT_KERNEL_SPECIALIZED = 0,
    GLINT_KERNEL_GENERAL = 1
} glint_kernel;

/* Where the vertex stage reads the lights: AUTO stages them through local
 * memory in tiles of 64 (each light read from global memory once per
 * work-group) on devices whose local memory is dedicated (GPUs), and reads
 * them from global memory on the others (CPU devices, where local memory is
 * the same cached memory and the copy only costs). The image is the same
 * bit for bit either way. */
typedef enum glint_light_staging {
    GLINT_LIGHT_STAGING_AUTO = 0,
    GLINT_LIGHT_STAGING_GLOBAL = 1,
    GLINT_LIGHT_STAGING_LOCAL = 2
} glint_light_staging;

/* The refraction path shift of transmissive surfaces (scene conventions,
 * "Transparency"). */
typedef enum glint_refraction {
    GLINT_REFRACTION_NONE = 0, /* ignored: what lies behind is seen at the same pixel */
    GLINT_REFRACTION_SHIFT = 1 /* behind the nearest layer, seen where P + thickness T
                                  projects (T the refracted ray) */
} glint_refraction;

/* Which lights cast shadows (scene conventions, "Shadows"). */
typedef enum glint_shadows {
    GLINT_SHADOWS_SCENE = 0, /* those the scene marks (glint_light_desc.shadows,
                                glint_scene_settings.shadows) */
    GLINT_SHADOWS_NONE = 1,  /* none: every light reaches every point facing it */
    GLINT_SHADOWS_ALL = 2    /* every light, area lights included */
} glint_shadows;
/* The most lights one render may shadow (GLINT_ERROR_TOO_LARGE past it). */
#define GLINT_MAX_SHADOW_LIGHTS 16

/* Input only: what a render computes is read back from the frame
 * (glint_frame_get_image, glint_frame_get_stats). */
typedef struct glint_render_desc {
    size_t size;           /* sizeof(glint_render_desc): GLINT_RENDER_DESC_INIT */
    glint_interp interp;   /* 0 = perspective-correct */
    glint_shading shading; /* 0 = Gouraud */
    uint32_t local_size;   /* raster work-group size, 0 = automatic; output
                              bytes are the same for every value */
    glint_kernel kernel;   /* 0 = specialized to the features the scene uses */
    glint_light_staging light_staging; /* 0 = by the device */
    /* The post stage that makes GLINT_IMAGE_KIND_RGB8 (a desc of its own,
     * versioned by its own size). NULL = exact sRGB to 8 bits, clamped, no
     * dither. */
    const glint_encode_desc *encode;
    glint_refraction refraction; /* 0 = none */
    /* Shadows: a shadow map per casting light (a point light: a cube of six),
     * rendered by glint's own raster, depth only; docs/pipeline.md. */
    glint_shadows shadows;      /* 0 = the lights the scene marks */
    uint32_t shadow_resolution; /* texels per side of a map, a multiple of 32 up to
                                   8192; 0 = 1024 */
    int32_t shadow_filter;      /* percentage-closer filter radius in texels,
                                   (2 r + 1)^2 taps; 0 = 1; -1 = one hard tap */
    float shadow_bias;          /* the slope-scaled depth bias and the normal offset,
                                   in texels; 0 = 1; negative = none (tests) */
    float tolerance;            /* GLINT_SHADING_ADAPTIVE: the error allowed, in steps of
                                   the 8-bit output, finite, 0.01..255; 0 = 1 */
    uint32_t shadow_redraw;     /* 0 = keep the frame's shadow maps that the scene (no
                                   glint_scene_* change since) and their light's view
                                   would draw the same; 1 = draw every map (timing) */
    /* The points a work-item lights at once, one per vector lane: the vertices
     * of the vertex stage and the pixels of per-pixel shading's pass; 8 or 16;
     * 0 = the device's own width (16 on a CPU device whose native float vector
     * holds 16, an AVX-512 one; else 8) where the work is large (per-pixel
     * shading; 2^21 vertex-light evaluations a frame), else 8, and where the
     * stage's program has that choice (docs/pipeline.md, "Lanes"). The image
     * is the same bit for bit either way. */
    uint32_t lanes;
} glint_render_desc;
#define GLINT_RENDER_DESC_INIT GLINT_INIT_(glint_render_desc)

/* Renders scene into frame (uploading the scene first if needed); desc NULL
 * = defaults. Device work completes before it returns; images are read
 * back on demand. */
GLINT_API glint_result glint_render(glint_context *ctx, glint_scene *scene,
                                    const glint_render_desc *desc, glint_frame *frame);

/* The figures of the last render into frame, into *out up to out->size
 * (GLINT_ERROR_NOT_READY before any render). */
GLINT_API glint_result glint_frame_get_stats(const glint_frame *frame, glint_render_stats *out);

/* The build options (-D flags) of the kernel program glint_render would
 * use for scene and desc (NULL = defaults): the specialization chosen.
 * Writes a NUL-terminated string; GLINT_ERROR_INVALID_ARGUMENT when size
 * is too small. */
GLINT_API glint_result glint_scene_get_kernel_options(const glint_scene *scene,
                                                      const glint_render_desc *desc, char *buf,
                                                      size_t size);

/* ------------------------------------------------------------------ image files */

/* How hard the PNG writer compresses (the pixels are the same). FAST, the
 * default, suits a renderer: the "sub" row filter and zlib's run-length
 * strategy on two threads, about 8x faster than libpng's defaults for
 * 1.25x their size;
 * BALANCED: libpng's defaults (level 6, adaptive filters); SMALL: level 9,
 * adaptive filters (seconds for a 1080p frame). */
typedef enum glint_png_compression {
    GLINT_PNG_COMPRESSION_FAST = 0,
    GLINT_PNG_COMPRESSION_BALANCED = 1,
    GLINT_PNG_COMPRESSION_SMALL = 2
} glint_png_compression;

/* 8-bit RGB as PNG (libpng) or binary PPM (P6), rows top to bottom.
 * glint_png_write compresses GLINT_PNG_COMPRESSION_FAST. */
GLINT_API glint_result glint_png_write(glint_context *ctx, const char *path, uint32_t width,
                                       uint32_t height, const uint8_t *rgb);
GLINT_API glint_result glint_png_write_compressed(glint_context *ctx, const char *path,
                                                  uint32_t width, uint32_t height,
                                                  const uint8_t *rgb,
                                                  glint_png_compression compression);
GLINT_API glint_result glint_ppm_write(glint_context *ctx, const char *path, uint32_t width,
                                       uint32_t height, const uint8_t *rgb);

typedef enum glint_exr_type {
    GLINT_EXR_TYPE_HALF = 0,
    GLINT_EXR_TYPE_FLOAT = 1
} glint_exr_type;

/* Linear float RGB (interleaved) as OpenEXR (R, G, B channels, ZIP compression). */
GLINT_API glint_result glint_exr_write(glint_context *ctx, const char *path, uint32_t width,
                                       uint32_t height, const float *rgb, glint_exr_type type);
/* Reads an RGB EXR back as float RGB interleaved; *rgb is allocated with the
 * context's allocator and released with glint_free. */
GLINT_API glint_result glint_exr_read(glint_context *ctx, const char *path, uint32_t *width,
                                      uint32_t *height, float **rgb);
/* Writes by extension: .png, .ppm (RGB8) or .exr (half) of the frame. */
GLINT_API glint_result glint_frame_write(glint_frame *frame, const char *path);

GLINT_API void glint_free(glint_context *ctx, void *ptr);

#ifdef __cplusplus
}
#endif
#endif /* GLINT_H */
