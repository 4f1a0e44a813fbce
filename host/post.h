/*
 * post.h: the post stage on the host, by role:
 *   post_lut.c     its exact lookup tables (transfer codes, dithering
 *                  fixed point, halftone cells)
 *   post_serial.c  its parameters, per-configuration tables, and the serial
 *                  C reference of every method (tests, bench)
 * The device path is post_device.h (post_device.c); kernels/glint_post.h
 * holds the arithmetic both sides evaluate.
 */
#ifndef GLINT_POST_INTERNAL_H
#define GLINT_POST_INTERNAL_H

#include "result.h"
#include "../kernels/glint_post.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------ tables (post_lut.c)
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

/* ------------------------------------------------------------ parameters (post_serial.c) */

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

/* The tables of a configuration (host copies; post_device.c uploads them). */
typedef struct glint_post_tables {
    glint_post_params key; /* the params they were built for (scale-free fields) */
    glint_encode_lut code; /* output codes: method none */
    uint32_t *packed;      /* method none: code and qtab folded, code.count entries
                            * (glint_post_pack); context allocator */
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

/* The constants of a run, as the kernels get them (ring fields: post_device.c). */
void glint__post_gpu_fill(const glint_post_params *p, const glint_post_tables *tb, uint32_t width,
                          uint32_t height, float scale, glint_gpu_post *out);

/* The serial C reference of the whole post stage: float R, G, B planes of
 * width x height in, RGB8 of the output size out. max_err (may be NULL) gets
 * the largest |carried error| of error diffusion, in units of X. */
glint_result glint__post_serial(const glint_context *ctx, const glint_post_params *p,
                                const glint_post_tables *tb, uint32_t width, uint32_t height,
                                const float *planes, uint8_t *out, int32_t *max_err);

#ifdef __cplusplus
}
#endif
#endif /* GLINT_POST_INTERNAL_H */
