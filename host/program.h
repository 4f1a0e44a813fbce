/* program.h: the kernel programs, one per pipeline stage, their options,
 * the binary cache, and the one way the stages launch their kernels
 * (program.c, program_cache.c). */
#ifndef GLINT_PROGRAM_H
#define GLINT_PROGRAM_H
#include "context.h"
#include "../kernels/glint_post.h" /* GLINT_PM_*: the dither program's kernels */

#ifdef __cplusplus
extern "C" {
#endif

/* The kernel programs, one per stage (program.c lists their files). */
typedef enum glint_program_kind {
    GLINT_PROGRAM_VERTEX, /* glint_vertex: the lighting features */
    GLINT_PROGRAM_RASTER, /* glint_setup, glint_chunks, glint_raster; glint_encode(_grey) */
    GLINT_PROGRAM_RASTER_LIT, /* the raster's kernels with the lighting: it lights the
                                 transmissive layers of a per-pixel frame itself */
    GLINT_PROGRAM_SHADE,  /* glint_vertex, and glint_shade / glint_shadow_add /
                             glint_adaptive (per-pixel lighting): the vertex program's
                             place where a render lights any pixel itself (and reads
                             its lights from global memory) */
    GLINT_PROGRAM_DITHER, /* the post stage's maximum, ordered, halftone, diffusion */
    GLINT_PROGRAM_KINDS
} glint_program_kind;
#define GLINT_PROGRAM_MAX_KERNELS 16
#define GLINT_PROGRAM_MAX_FILES 9 /* kernels/ files a program compiles */

struct glint_program {
    glint_program_kind kind;
    char *options; /* key together with the kind and device: the sources are fixed */
    cl_program program;
    bool stored; /* in the binary cache (loaded from it, or written after its first use) */
    bool cached; /* loaded from the binary cache */
    uint32_t lanes; /* the points its kernels' work-items light at once: 8 or 16 */
    /* the kernels of its kind; the others stay NULL */
    cl_kernel k_vertex, k_setup, k_chunks, k_raster, k_shade, k_encode, k_composite;
    cl_kernel k_adaptive;
    cl_kernel k_pyramid, k_shadow_add;
    /* post stage (post_device.c): maximum, ordered/random, halftone, and per error
     * diffusion kernel (GLINT_PM_FS..ATKINSON) the raster wavefront and the
     * serpentine scan */
    cl_kernel k_encode_grey, k_post_max, k_halftone;
    cl_kernel k_ordered[4]; /* by 2 grey + linear */
    cl_kernel k_diffuse[GLINT_PM_ATKINSON + 1], k_serpentine[GLINT_PM_ATKINSON + 1];
};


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
    uint32_t lanes;   /* the points per vector the render asks for, 8 or 16 (0: 8);
                         glint__program_lanes says which programs take it */
    bool transparent; /* some triangle is transmissive and the frame is Gouraud (not
                         per-pixel, not coverage): the raster peels its layers */
    bool refract;     /* transparent, with the refraction shift, where some glass has a
                         thickness */
    bool frost;       /* transparent, and some glass is frosted (glint__frost_weight) */
    bool shadows;     /* some light casts shadows: the shading reads the shadow maps */
    bool shadow_vis;  /* a Gouraud frame with casting lights: the raster records each
                         pixel's triangle, glint_shadow_add lights the casting lights */
    bool depth_only;  /* the shadow maps' raster program: depth, nothing else */
    bool no_clip;     /* no triangle of the render can reach the near plane or the guard
                         band (glint__view_needs_no_clip): the setup's and the raster's
                         clip path left out (GLINT_CLIP=0) */
    bool clip;        /* tests: the clip path kept where the view needs none */
    bool ad_single;   /* tests: glint_adaptive samples every triangle alone (GLINT_AD_PAIRS=0) */
    bool maps_apart;  /* tests: the shadow maps drawn by programs of their own (the transform
                         alone, depth alone) where the camera's could draw them */
    bool tile_layers; /* transparent, composited within the tile on a CPU: the raster keeps
                         the layers in each tile's own array (GLINT_LAYER_TILE), and the
                         frame's layers buffer is not made */
    bool global_layers; /* tests: the layers in the frame's buffer, as on a GPU */
    bool adaptive;    /* GLINT_SHADING_ADAPTIVE: glint_adaptive marks the triangles lit per
                         pixel, the raster records each pixel's triangle, glint_shadow_add
                         lights those pixels */
    uint32_t dither_mask; /* the dither program: the methods whose kernels it compiles (bit
                             GLINT_PM_*; 0: every one) */
    /* a bit per light class (GLINT_LIGHT_CLASS_KEY) with a copy of the light loop
     * of its own, and whether any other class may occur */
    uint32_t classes;
    bool class_other;
} glint_kernel_features;

/* The -D options of the lighting specialization for f (every flag; what
 * glint_scene_get_kernel_options reports; snprintf's return value). */
int glint__program_options(const glint_kernel_features *f, char *buf, size_t n);
/* The options of kind's program for f: only the flags its files read. */
int glint__program_kind_options(glint_program_kind kind, const glint_kernel_features *f,
                                char *buf, size_t n);
const char *glint__program_kind_name(glint_program_kind kind);
/* The program of the raster stage for f: GLINT_PROGRAM_RASTER_LIT where the
 * raster lights transmissive layers per pixel (all lights: per-pixel and
 * adaptive shading; or the casting ones: a shadowed Gouraud frame), else
 * GLINT_PROGRAM_RASTER. */
glint_program_kind glint__raster_kind(const glint_kernel_features *f);
/* The raster records each pixel's triangle in a fourth colour plane
 * (GLINT_SHADOW_VIS, GLINT_ADAPTIVE) for glint_shadow_add's per-pixel work. */
static inline bool glint__triangle_plane(const glint_kernel_features *f)
{
    return f->shadow_vis || f->adaptive;
}
/* The raster interpolates the back side's vertex colours on back faces
 * (GLINT_TWO_SIDED in the raster program). */
static inline bool glint__raster_two_sided(const glint_kernel_features *f)
{
    return (f->general || f->two_sided) && !f->per_pixel && !f->depth_only;
}
/* The lanes kind's program is built with for f (GLINT_LANES): f's width
 * for the vertex program, and for the shade program of per-pixel shading
 * (0.75-0.83 of its 8-lane time on Zen 4); 8 for the others: the shade
 * program of a Gouraud frame's casting lights (16 lanes bought 5% of that
 * pass, its map taps being gathers, and cost its first build ~0.2 s) or of
 * adaptive shading (its estimate's batches of samples are mostly 8 or
 * fewer: 16 lanes would light twice the points for the same answer), and
 * the programs whose pixel blocks are 8 wide. */
static inline uint32_t glint__program_lanes(glint_program_kind kind,
                                            const glint_kernel_features *f)
{
    const bool wide = f && f->lanes == 16;
    if (kind == GLINT_PROGRAM_VERTEX)
        return wide ? 16 : 8;
    return kind == GLINT_PROGRAM_SHADE && wide && f->per_pixel && !f->adaptive ? 16 : 8;
}

/* The camera's raster program draws the shadow maps as well (in a map's
 * view, depth_only, it writes depth alone), so that a shadowed render
 * builds one raster program and its kernels once: where it is the plain
 * raster, with no per-pixel work in its tiles that would read the colour
 * image (layers, the adaptive tally, the coverage count). Else the maps
 * have a depth-only program of their own. */
static inline bool glint__raster_draws_maps(const glint_kernel_features *f)
{
    return !f->transparent && !f->adaptive && !f->coverage;
}
/* The composite waits for every tile (glint_composite, kernels/raster.cl):
 * I_0 is read elsewhere than at the pixel, or lit after the raster. */
static inline bool glint__composite_deferred(const glint_kernel_features *f)
{
    return f->transparent && (f->refract || f->frost || f->per_pixel || glint__triangle_plane(f));
}
/* A deferred composite of the tiles glass reached alone (GLINT_COMPOSITE_TILES
 * in kernels/raster.cl): I_0 read at the pixel, the tile flags free. */
static inline bool glint__composite_by_tile(const glint_kernel_features *f)
{
    return glint__composite_deferred(f) && !f->refract && !f->adaptive;
}
/* The embedded sources of kind's program, in order (*count of them, at
 * most GLINT_PROGRAM_MAX_FILES). */
glint_result glint__program_source(glint_program_kind kind, const char **src, cl_uint *count);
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

/* ------------------------------------------------------------ launches
 * Every stage sets arguments and enqueues through these; failures name the
 * kernel (its function name, asked of OpenCL). */

/* Sets n buffer arguments of k from index first on. */
glint_result glint__kernel_mems(glint_context *ctx, cl_kernel k, cl_uint first, const cl_mem *mems,
                                cl_uint n);
/* Sets n uint arguments of k from index first on. */
glint_result glint__kernel_uints(glint_context *ctx, cl_kernel k, cl_uint first,
                                 const cl_uint *vals, cl_uint n);
/* Sets n float arguments of k from index first on. */
glint_result glint__kernel_floats(glint_context *ctx, cl_kernel k, cl_uint first,
                                  const cl_float *vals, cl_uint n);
/* Enqueues k over dims (1 or 2) dimensions of global work-items, each
 * rounded up to a multiple of local[d] (local NULL: the implementation
 * chooses), at least one work-group; *ev (ev may be NULL) gets its event. */
glint_result glint__launch(glint_context *ctx, cl_kernel k, cl_uint dims, const size_t *global,
                           const size_t *local, cl_event *ev);
/* The same from the global offset offset (NULL: 0). */
glint_result glint__launch_at(glint_context *ctx, cl_kernel k, cl_uint dims, const size_t *offset,
                              const size_t *global, const size_t *local, cl_event *ev);

#ifdef __cplusplus
}
#endif
#endif
