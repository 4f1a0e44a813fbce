/*
 * post.h: the post stage's internals (included by internal.h, after the
 * error idiom). Files:
 *   output.c   exact lookup tables (transfer codes, dithering fixed point,
 *              halftone cells)
 *   dither.c   parameters, per-configuration tables, and the serial C
 *              reference of every method (tests, bench)
 *   post.c     the device post stage (launch schedule of the wavefront),
 *              glint_encode_image
 * kernels/glint_post.h holds the arithmetic both sides evaluate.
 */
#ifndef GLINT_POST_INTERNAL_H
#define GLINT_POST_INTERNAL_H

#include "../kernels/glint_post.h"

/* ------------------------------------------------------------ tables (output.c)
 * A step function of w in [0, 1] with `levels` steps: t[k] (k = 1..levels)
 * is the smallest float whose code is >= k (t[0] = 0, t[levels + 1] = t[levels + 2] = +inf);
 * index[i] is the code of the first float of bucket i = bits(w) >> shift,
 * and no bucket holds more than `probes` thresholds, hence
 * code(w) = index[i] + (probes compares with the following thresholds),
 * exactly, for every float w in [0, 1]. */
typedef struct glint_encode_lut {
    float gamma;     /* the transfer (0 = sRGB) of transfer tables */
    uint32_t levels; /* the code of w = 1 */
    uint32_t probes; /* GLINT_POST_PROBES_CODE or _FINE */
    uint32_t shift;  /* bucket = float bits >> shift */
    uint32_t count;  /* index entries: (bits(1.0f) >> shift) + 1 */
    float *t;        /* levels + 3 entries, context allocator */
    uint16_t *index; /* count entries, context allocator */
} glint_encode_lut;

/* gamma 0 (sRGB) or in [GLINT_GAMMA_MIN, GLINT_GAMMA_MAX] */
#define GLINT_GAMMA_MIN 0.2f
#define GLINT_GAMMA_MAX 10.0f
glint_result glint__check_gamma(const glint_context *ctx, float gamma);

/* A monotone step function: fn(user, 0) = 0, fn(user, 1) = levels. */
typedef uint32_t (*glint_step_fn)(const void *user, float w);
glint_result glint__lut_build(const glint_context *ctx, uint32_t levels, uint32_t probes,
                              glint_step_fn fn, const void *user, glint_encode_lut *out);
/* The transfer table round_half_up(levels * E(w)), E in float64. */
glint_result glint__code_lut_build(const glint_context *ctx, float gamma, uint32_t levels,
                                   uint32_t probes, glint_encode_lut *out);
/* 8-bit codes (levels 255, one probe). */
glint_result glint__encode_lut_build(const glint_context *ctx, float gamma, glint_encode_lut *out);
void glint__encode_lut_free(const glint_context *ctx, glint_encode_lut *lut);
/* The host twin of the device lookup (same table, same steps): sat(x) first. */
uint32_t glint__lut_apply(const glint_encode_lut *lut, float x);
uint8_t glint__encode_lut_apply(const glint_encode_lut *lut, float x);
/* float64 references: round_half_up(levels * E(clamp(x, 0, 1))), NaN -> 0;
 * the 8-bit one; and the inverse transfer D = E^-1 (decode). */
uint32_t glint__code_reference(float gamma, uint32_t levels, double x);
uint8_t glint__encode_reference(float gamma, double x);
double glint__decode64(float gamma, double v);

/* ------------------------------------------------------------ parameters (dither.c) */

/* A validated post stage configuration, defaults applied. */
typedef struct glint_post_params {
    float gamma;       /* 0 = sRGB */
    float display_max; /* a > 0 */
    float exposure;    /* EV */
    uint32_t saturate; /* glint_saturate */
    uint32_t bits;     /* 1..8 */
    uint32_t grey;     /* 0, 1 */
    uint32_t method;   /* GLINT_PM_* (= glint_dither) */
    uint32_t scan;     /* glint_scan */
    uint32_t domain;   /* glint_domain */
    uint32_t seed;
} glint_post_params;

glint_result glint__post_params(const glint_context *ctx, const glint_encode_desc *d,
                                glint_post_params *out);
/* The post fields of a render desc (its gamma) as an encode desc. */
void glint__post_desc_of_render(const glint_render_desc *r, glint_encode_desc *out);
/* The output size: n times the input under halftone n. */
void glint__post_out_size(const glint_post_params *p, uint32_t w, uint32_t h, uint32_t *ow,
                          uint32_t *oh);
/* Bytes of the output image of a width x height input (0 on overflow). */
size_t glint__post_out_bytes(const glint_post_params *p, uint32_t w, uint32_t h);
/* The scale w = sat(u * scale) of the docs: 2^EV / a, or 2^EV / max. */
float glint__post_scale(const glint_post_params *p, float max);
/* The saturation maximum of float planes (the definition the device
 * reduction implements): the largest finite u, or 1 when none is > 0. */
float glint__post_max(const float *planes, size_t plane, uint32_t grey);

/* The tables of a configuration (host copies; post.c uploads them). */
typedef struct glint_post_tables {
    glint_post_params key; /* the params they were built for (scale-free fields) */
    glint_encode_lut code; /* output codes: method none */
    glint_encode_lut fine; /* display-domain X, or the halftone cell level */
    bool have_fine;
    int32_t levels[2 * 256]; /* L_0..L_top, then the thresholds q_1..q_top at 256 + k */
    uint8_t qtab[256];       /* the stored 8-bit value of each level */
    int32_t hmax, divisor, log2s, top, cell;
} glint_post_tables;

/* True when tables built for a serve b (same transfer, bits, method, domain). */
bool glint__post_tables_match(const glint_post_params *a, const glint_post_params *b);
glint_result glint__post_tables_build(const glint_context *ctx, const glint_post_params *p,
                                      glint_post_tables *out);
void glint__post_tables_free(const glint_context *ctx, glint_post_tables *tb);

/* The constants of a run, as the kernels get them (ring fields: post.c). */
void glint__post_gpu_fill(const glint_post_params *p, const glint_post_tables *tb, uint32_t width,
                          uint32_t height, float scale, glint_gpu_post *out);

/* The serial C reference of the whole post stage: float R, G, B planes of
 * width x height in, RGB8 of the output size out. max_err (may be NULL) gets
 * the largest |carried error| of error diffusion, in units of X. */
glint_result glint__post_serial(const glint_context *ctx, const glint_post_params *p,
                                const glint_post_tables *tb, uint32_t width, uint32_t height,
                                const float *planes, uint8_t *out, int32_t *max_err);

/* ------------------------------------------------------------ device (post.c) */

/* The frame's post stage state: the configuration of the last prepare, its
 * tables on the device, the wavefront's error ring. */
typedef struct glint_post_state {
    glint_post_params params;
    bool prepared;
    glint_post_tables tables;
    bool have_tables;
    cl_mem d_post;                 /* glint_gpu_post */
    cl_mem d_code_t, d_code_index; /* output code table */
    cl_mem d_fine_t, d_fine_index; /* fine / cell table (a 1-entry dummy when unused) */
    cl_mem d_levels, d_qtab;
    cl_mem d_ring; /* int4 error ring of the raster wavefront */
    size_t ring_bytes;
    uint32_t ring_rows; /* its layout: band slots of this many rows */
    cl_mem d_acc;       /* error rows of the serpentine scan */
    size_t acc_bytes;
    cl_mem d_partial;               /* saturation maxima per work-item */
    glint_gpu_post gpu;             /* the constants of the last stage */
    uint32_t out_width, out_height; /* of the RGB8 image the last stage wrote */
} glint_post_state;

/* Wavefront tuning (tests shrink it to cross many tiles on small images):
 * rows per band and steps per tile; 0 = the defaults. */
extern uint32_t glint__post_band_rows, glint__post_tile_steps;

/* Builds the host tables of p in the frame's state unless it has them
 * (dropping the device copies of other tables); no device allocation. */
glint_result glint__post_tables_ready(glint_context *ctx, glint_frame *f,
                                      const glint_post_params *p);
/* The post stage's own device buffers for p (tables: the ready ones;
 * the RGB8 image is the frame's, see glint__need_frame). */
void glint__post_need(glint_device_need *n, const glint_frame *f, const glint_post_params *p);
/* Makes the frame's tables and buffers serve p (the RGB8 buffer included). */
glint_result glint__post_prepare(glint_context *ctx, glint_frame *f, const glint_post_params *p);
/* Enqueues the post stage of the prepared configuration on the frame's
 * colour planes; *first and *last (last may be NULL) get the events of its
 * first and last launch, for the stage's device time. Saturation "max" reads
 * the maximum back (one blocking read) before the quantization launches.
 * The plain encode runs from raster (the raster program, which holds it;
 * NULL: the context's default one), the rest from the dither program; a
 * program it builds adds its build time to *build_ms. */
glint_result glint__post_stage(glint_context *ctx, glint_program *raster, glint_frame *f,
                               cl_event *first, cl_event *last, double *build_ms);
/* True when the raster can encode its tiles itself for p (the plain encode:
 * no dithering, no saturation maximum; glint_gpu_view.encode_fused). */
bool glint__post_fusable(const glint_post_params *p);
/* Writes the prepared configuration's constants (saturation maximum max,
 * 0 unless "max") to the device, for a stage enqueued after it. */
glint_result glint__post_constants(glint_context *ctx, glint_frame *f, float max);
void glint__post_release(glint_frame *f);

/* The stage as it was before dithering: 8-bit codes of gamma (tests). */
glint_result glint__output_prepare(glint_context *ctx, glint_frame *f, float gamma);
glint_result glint__output_stage(glint_context *ctx, glint_frame *f, cl_event *ev);

#endif /* GLINT_POST_INTERNAL_H */
