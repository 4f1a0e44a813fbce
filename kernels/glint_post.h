/*
 * glint_post.h: the exact arithmetic of the post stage (transfer tables,
 * dithering, halftoning), shared by the host and the kernels. The host
 * (host/post_lut.c, host/post_serial.c, host/post_device.c) includes it as C11; the kernel
 * programs get it as part of their concatenated source (after glint_abi.h;
 * the raster program's before output.cl and raster.cl), so the serial C reference and the device evaluate the
 * same text and agree bit for bit. docs/dithering.md is the specification;
 * the comments here only say how the text maps onto it.
 *
 * Everything past the lookup tables is integer arithmetic on values bounded
 * well inside int32 (bounds in docs/dithering.md), so evaluation order and
 * the device's float rules cannot change a result. The one float expression
 * (the Rec. 709 luminance) is evaluated in a fixed order without contraction.
 *
 * Uses: glint_abi.h.
 */
#ifndef GLINT_POST_H
#define GLINT_POST_H

#ifdef __OPENCL_VERSION__
#pragma OPENCL FP_CONTRACT OFF
#define GLINT_PI static inline __attribute__((always_inline)) /* static: see GLINT_INLINE */
#define GLINT_UNROLL _Pragma("unroll")
#define GLINT_UNROLL_HOST /* a loop whose bounds are constants on the host only */
#define GLINT_PG __global
#define GLINT_PC __constant
#define GLINT_PTABLE __constant
typedef uchar glint_u8;
typedef ushort glint_u16;
typedef long glint_i64;
GLINT_PI glint_u32 glint_post_bits(float x)
{
    return as_uint(x);
}
#else
#include <stdint.h>
#include <string.h>

#include "glint_abi.h"
#define GLINT_PI static inline __attribute__((always_inline))
#define GLINT_UNROLL _Pragma("GCC unroll 8")
#define GLINT_UNROLL_HOST GLINT_UNROLL
#define GLINT_PG
#define GLINT_PC
#define GLINT_PTABLE static const
typedef uint8_t glint_u8;
typedef uint16_t glint_u16;
typedef int64_t glint_i64;
GLINT_PI glint_u32 glint_post_bits(float x)
{
    glint_u32 u;
    memcpy(&u, &x, 4);
    return u;
}
#endif

/* Methods; the values equal the public glint_dither enum (host/post_device.c checks). */
#define GLINT_PM_NONE 0
#define GLINT_PM_FS 1
#define GLINT_PM_JJN 2
#define GLINT_PM_STUCKI 3
#define GLINT_PM_SIERRA 4
#define GLINT_PM_ATKINSON 5
#define GLINT_PM_BAYER 6
#define GLINT_PM_RANDOM 7
#define GLINT_PM_HALFTONE2 8
#define GLINT_PM_HALFTONE3 9
#define GLINT_PM_HALFTONE4 10
#define GLINT_PM_COUNT 11
#define GLINT_PM_IS_DIFFUSION(m) ((m) >= GLINT_PM_FS && (m) <= GLINT_PM_ATKINSON)

/* Fixed point of the dithered value X: the display domain has 2^FINE_BITS
 * steps over the full range (S = 2^(FINE_BITS - bits) steps per output code);
 * the linear domain has 2^LINEAR_BITS steps of linear light. */
#define GLINT_POST_FINE_BITS 12
#define GLINT_POST_LINEAR_BITS 23
/* Thresholds a bucket may hold past its index: 1 for the output-code tables
 * (one compare), 3 for the fine and halftone-cell tables (two compares). */
#define GLINT_POST_PROBES_CODE 1
#define GLINT_POST_PROBES_FINE 3
/* Threshold resolution of ordered (Bayer 8x8: 64 levels) and random dithering. */
#define GLINT_POST_BAYER_BITS 6
#define GLINT_POST_RANDOM_BITS 16

/* Per-run constants of the post stage, one instance in a constant buffer
 * (host/post_device.c fills it; sizes checked there). */
typedef struct glint_gpu_post {
    glint_u32 width, height, plane, grey;  /* input size, plane = width * height */
    glint_u32 out_width, bits, top, log2s; /* top = 2^bits - 1, S = 2^log2s */
    glint_i32 hmax, divisor, domain, method;
    glint_u32 code_shift, fine_shift, seed, cell; /* cell: halftone n */
    glint_u32 rows, steps, ring_mask, ring_width; /* diffusion bands, tiles, ring */
    glint_f32 scale;
    glint_u32 scan; /* glint_scan */
    glint_u32 pad[2];
} glint_gpu_post; /* 96 bytes */

/* ------------------------------------------------------------ kernels
 * Error diffusion weights w[dy][dx + 2] (dy = 0: the current row, right of
 * the pixel; dy = 1, 2: the rows below), the divisor, and the wavefront skew:
 * a sender at (x, y) reaches (x + dx, y + dy) with dx >= -2 for dy >= 1, so
 * in raster order pixel (x, y) may run at step x + skew * y when skew > 2 / 1
 * for the 3-row kernels (they send to (x - 2, y + 1)) and skew > 1 for
 * Floyd-Steinberg and Atkinson (nothing beyond (x - 1, y + 1)). */
/* clang-format off */
GLINT_PTABLE glint_i32 GLINT_POST_W[6][3][5] = {
    {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}},
    {{0, 0, 0, 7, 0}, {0, 3, 5, 1, 0}, {0, 0, 0, 0, 0}}, /* Floyd-Steinberg / 16 */
    {{0, 0, 0, 7, 5}, {3, 5, 7, 5, 3}, {1, 3, 5, 3, 1}}, /* Jarvis-Judice-Ninke / 48 */
    {{0, 0, 0, 8, 4}, {2, 4, 8, 4, 2}, {1, 2, 4, 2, 1}}, /* Stucki / 42 */
    {{0, 0, 0, 5, 3}, {2, 4, 5, 4, 2}, {0, 2, 3, 2, 0}}, /* Sierra (3 rows) / 32 */
    {{0, 0, 0, 1, 1}, {0, 1, 1, 1, 0}, {0, 0, 1, 0, 0}}, /* Atkinson / 8 (6/8 kept) */
};
GLINT_PTABLE glint_i32 GLINT_POST_DIVISOR[6] = {1, 16, 48, 42, 32, 8};
GLINT_PTABLE glint_i32 GLINT_POST_SKEW[6] = {1, 2, 3, 3, 3, 2};
GLINT_PTABLE glint_i32 GLINT_POST_ROWS[6] = {1, 2, 3, 3, 3, 3}; /* rows a kernel spans */
/* clang-format on */

/* Bayer 8x8, B[y & 7][x & 7]: B_2n = [[4B_n, 4B_n + 2], [4B_n + 3, 4B_n + 1]]. */
/* clang-format off */
GLINT_PTABLE glint_u8 GLINT_POST_BAYER[64] = {
     0, 32,  8, 40,  2, 34, 10, 42,
    48, 16, 56, 24, 50, 18, 58, 26,
    12, 44,  4, 36, 14, 46,  6, 38,
    60, 28, 52, 20, 62, 30, 54, 22,
     3, 35, 11, 43,  1, 33,  9, 41,
    51, 19, 59, 27, 49, 17, 57, 25,
    15, 47,  7, 39, 13, 45,  5, 37,
    63, 31, 55, 23, 61, 29, 53, 21};
/* clang-format on */

/* Halftone fill orders, rank[i * n + j] for the output pixel (column j, row
 * i) of a cell: the pixels of rank < m are lit at cell level m. How they were
 * chosen (no stripes, no isolated dots): docs/dithering.md. */
GLINT_PTABLE glint_u8 GLINT_POST_CELL2[4] = {0, 2, 3, 1};
GLINT_PTABLE glint_u8 GLINT_POST_CELL3[9] = {8, 4, 7, 5, 0, 1, 3, 2, 6};
GLINT_PTABLE glint_u8 GLINT_POST_CELL4[16] = {11, 8, 14, 15, 10, 0, 1, 4, 9, 2, 3, 5, 7, 6, 12, 13};

GLINT_PI glint_u32 glint_post_cell_rank(int n, int i, int j)
{
    return n == 2   ? GLINT_POST_CELL2[i * 2 + j]
           : n == 3 ? GLINT_POST_CELL3[i * 3 + j]
                    : GLINT_POST_CELL4[i * 4 + j];
}

/* ------------------------------------------------------------ values */

/* clamp to [0, 1] with compares (NaN and negatives give 0; PoCL's fmin/fmax
 * builtins are calls that stop vectorization) */
GLINT_PI float glint_post_sat(float x)
{
    x = x > 0.0f ? x : 0.0f;
    return x < 1.0f ? x : 1.0f;
}

/* Rec. 709 luminance of linear RGB: three products, summed left to right. */
GLINT_PI float glint_post_luma(float r, float g, float b)
{
    const float yr = 0.2126f * r, yg = 0.7152f * g, yb = 0.0722f * b;
    const float s = yr + yg;
    return s + yb;
}

/* The value the transfer sees: w = sat(u * scale) (one float product). */
GLINT_PI float glint_post_value(float u, float scale)
{
    return glint_post_sat(u * scale);
}

/* Step function through a threshold table (host/post_lut.c builds it): the
 * bucket of w's bits gives the count at the bucket's start; the bucket holds
 * at most `probes` (1 or 3) more thresholds, counted by a binary search of 1
 * or 2 compares (t is padded with +inf). w in [0, 1]. */
GLINT_PI glint_u32 glint_post_lut(GLINT_PG const float *t, GLINT_PG const glint_u16 *index,
                                  glint_u32 shift, int probes, float w)
{
    glint_u32 k = index[glint_post_bits(w) >> shift];
    if (probes == 3)
        k += w >= t[k + 2] ? 2u : 0u;
    return k + (w >= t[k + 1] ? 1u : 0u);
}

/* Linear-domain fixed point: round_half_up(w * 2^23), exact in float32 (the
 * product is exact and w * 2^23 + 1/2 is representable below 2^23). */
GLINT_PI glint_i32 glint_post_linear_fixed(float w)
{
    return (glint_i32)(w * 8388608.0f + 0.5f);
}

/* The dithered fixed-point value X of w: the display-domain table
 * (round_half_up(top * S * E(w))) or the linear fixed point. */
GLINT_PI glint_i32 glint_post_fixed(float w, glint_i32 linear, GLINT_PG const float *t,
                                    GLINT_PG const glint_u16 *index, glint_u32 shift)
{
    if (linear)
        return glint_post_linear_fixed(w);
    return (glint_i32)glint_post_lut(t, index, shift, GLINT_POST_PROBES_FINE, w);
}

/* ------------------------------------------------------------ quantizers
 * a: the accumulated value in units of 1/divisor of X; level k; e: the error
 * carried on, in units of X, rounded half up and bounded by hmax (the clamp of
 * e' = a - divisor * L_k to +-divisor * hmax never acts on in-range input; it
 * is what keeps any input's carried error bounded). */

/* e = floor((e' + wd / 2) / wd) after the clamp, by a positive division. */
#define GLINT_POST_DEFINE_ERROR(NAME, T, U, S)                                                     \
    GLINT_PI T NAME(T ep, glint_i32 wd, glint_i32 hmax)                                            \
    {                                                                                              \
        const glint_i32 lim = wd * hmax;                                                           \
        ep = ep < -lim ? -lim : ep;                                                                \
        ep = ep > lim ? lim : ep;                                                                  \
        return S(U(ep + (wd >> 1) + lim + wd) / (glint_u32)wd) - (hmax + 1);                       \
    }

/* Display domain: levels L_k = k * 2^log2s, nearest with ties up:
 * k = clamp(floor((a + wd * S / 2) / (wd * S)), 0, top), as shifts and a
 * division by the kernel's constant divisor (vectorizable). The divisions
 * are of values known to be >= 0, done unsigned: no rounding fix-up for the
 * sign (U and S: the conversions of T to and from unsigned). */
#define GLINT_POST_DEFINE_DISPLAY(NAME, ERR, T, U, S)                                              \
    GLINT_PI T NAME(T a, glint_i32 wd, glint_i32 log2s, glint_i32 top, T *e)                       \
    {                                                                                              \
        const T t = a + ((wd << log2s) >> 1);                                                      \
        T k = t < 0 ? 0 : S((U(t) >> log2s) / (glint_u32)wd);                                      \
        k = k > top ? top : k;                                                                     \
        *e = ERR(a - ((k * wd) << log2s), wd, (1 << log2s) >> 1);                                  \
        return k;                                                                                  \
    }

#define GLINT_POST_U(x) ((glint_u32)(x))
#define GLINT_POST_S(x) ((glint_i32)(x))
GLINT_POST_DEFINE_ERROR(glint_post_error, glint_i32, GLINT_POST_U, GLINT_POST_S)
GLINT_POST_DEFINE_DISPLAY(glint_post_quant_display, glint_post_error, glint_i32, GLINT_POST_U,
                          GLINT_POST_S)
#ifdef __OPENCL_VERSION__
GLINT_POST_DEFINE_ERROR(glint_post_error4, int4, as_uint4, as_int4)
GLINT_POST_DEFINE_DISPLAY(glint_post_quant_display4, glint_post_error4, int4, as_uint4, as_int4)
#endif

/* Largest k in [1, top] with v >= tab[k], else 0 (tab increasing, top =
 * 2^bits - 1; tab[0] is not read): a binary search of 8 fixed steps, the
 * ones past top skipped, so that it unrolls whatever the bit depth. */
GLINT_PI glint_i32 glint_post_search(GLINT_PG const glint_i32 *tab, glint_i32 top, glint_i32 v)
{
    glint_i32 k = 0;
    GLINT_UNROLL
    for (glint_i32 step = 128; step > 0; step >>= 1)
        k += k + step <= top && v >= tab[k + step] ? step : 0;
    return k;
}

/* Linear domain (any increasing levels): lv[0..top] the levels, q[1..top] the
 * decision thresholds q_k = ceil(wd (L_(k-1) + L_k) / 2), so a >= q_k picks
 * k or above (nearest, ties up). q[0] is unused. */
GLINT_PI glint_i32 glint_post_quant_linear(glint_i32 a, GLINT_PG const glint_i32 *lv,
                                           GLINT_PG const glint_i32 *q, glint_i32 top, glint_i32 wd,
                                           glint_i32 hmax, glint_i32 *e)
{
    const glint_i32 k = glint_post_search(q, top, a);
    *e = glint_post_error(a - wd * lv[k], wd, hmax);
    return k;
}

/* ------------------------------------------------------------ thresholds */

/* lowbias32 (C. Wellons): the integer hash of random-threshold dithering. */
GLINT_PI glint_u32 glint_post_mix(glint_u32 h)
{
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

/* 16-bit threshold of pixel (x, y), channel c: no state, any order. */
GLINT_PI glint_u32 glint_post_random(glint_u32 seed, glint_u32 x, glint_u32 y, glint_u32 c)
{
    return glint_post_mix(glint_post_mix(glint_post_mix(glint_post_mix(seed) ^ x) ^ y) ^ c) >> 16;
}

/* Ordered/random threshold between the levels lo <= X < hi of level j:
 * j + 1 when (X - lo) / (hi - lo) >= (2r + 1) / 2^(rbits + 1). */
GLINT_PI glint_i32 glint_post_threshold(glint_i32 X, glint_i32 j, glint_i32 lo, glint_i32 hi,
                                        glint_u32 r, glint_i32 rbits)
{
    const glint_i64 lhs = (glint_i64)(X - lo) << (rbits + 1);
    const glint_i64 rhs = (glint_i64)(2 * r + 1) * (glint_i64)(hi - lo);
    return j + (lhs >= rhs ? 1 : 0);
}

/* Ordered and random dithering: the level j with L_j <= X < L_(j+1) (a
 * shift in the display domain, whose levels are j * S), then the threshold. */
GLINT_PI glint_i32 glint_post_ordered_level(glint_i32 X, glint_i32 linear,
                                            GLINT_PG const glint_i32 *lv, glint_i32 log2s,
                                            glint_i32 top, glint_u32 r, glint_i32 rbits)
{
    if (!linear) { /* gap S = 2^log2s: the same compare in 32 bits (both sides < 2^29) */
        const glint_i32 j = X >> log2s, rem = X - (j << log2s);
        const glint_i32 up = (rem << (rbits + 1)) >= ((glint_i32)(2 * r + 1) << log2s) ? 1 : 0;
        return j >= top ? top : j + up;
    }
    const glint_i32 j = glint_post_search(lv, top, X);
    if (j >= top)
        return top;
    return glint_post_threshold(X, j, lv[j], lv[j + 1], r, rbits);
}

/* Output level of subpixel rank r in a cell at level m (n2 = n * n pixels):
 * every pixel gets m / n2, the first m % n2 in fill order one more. */
GLINT_PI glint_i32 glint_post_cell_level(glint_i32 m, glint_i32 n2, glint_u32 r)
{
    return m / n2 + ((glint_i32)r < m % n2 ? 1 : 0);
}

/* ------------------------------------------------------------ images
 * Colour input: float R, G, B planes of `plane` pixels (the frame's layout);
 * output: RGB8 interleaved, grey stored in all three channels. */

GLINT_PI float glint_post_u(GLINT_PG const float *planes, glint_u32 plane, glint_u32 i, glint_u32 c,
                            glint_u32 grey)
{
    if (grey)
        return glint_post_luma(planes[i], planes[plane + i], planes[2 * plane + i]);
    return planes[c * plane + i];
}

GLINT_PI void glint_post_put(GLINT_PG glint_u8 *rgb8, glint_u32 o, glint_u32 c, glint_u32 grey,
                             glint_u8 v)
{
    if (grey) {
        rgb8[3 * o] = v;
        rgb8[3 * o + 1] = v;
        rgb8[3 * o + 2] = v;
    } else {
        rgb8[3 * o + c] = v;
    }
}

/* Method none in one lookup: the code table (probes 1) and qtab folded
 * into one 32-bit entry per bucket (host/post_serial.c builds it from them,
 * so it gives their bytes). With k = index[i] and t[k + 1] the one threshold
 * the bucket may hold: bits 0-15 the low shift bits of t[k + 1] (shift <= 16:
 * the table builder starts there), bits 16-23 qtab[k] (below it), bits
 * 24-31 qtab[k + 1] (from it on); a bucket without a threshold holds 0 and
 * qtab[k] twice. In a bucket the floats order like their low bits, so
 * w >= t[k + 1] is one integer compare. */
GLINT_PI glint_u32 glint_post_pack(glint_u32 shift, glint_u32 bucket, glint_u32 threshold_bits,
                                   glint_u8 below, glint_u8 from)
{
    if (threshold_bits >> shift != bucket)
        return (glint_u32)below << 16 | (glint_u32)below << 24;
    return (threshold_bits & ((1u << shift) - 1u)) | (glint_u32)below << 16 |
           (glint_u32)from << 24;
}

/* The stored byte of channel value u through the packed table. */
GLINT_PI glint_u8 glint_post_byte(GLINT_PC const glint_gpu_post *pp,
                                  GLINT_PG const glint_u32 *packed, float u)
{
    const glint_u32 b = glint_post_bits(glint_post_value(u, pp->scale));
    const glint_u32 e = packed[b >> pp->code_shift];
    return (glint_u8)((b & ((1u << pp->code_shift) - 1u)) >= (e & 0xffffu) ? e >> 24 : e >> 16);
}

/* Method none: the output code of channel value u. */
GLINT_PI glint_u32 glint_post_code(GLINT_PC const glint_gpu_post *pp, GLINT_PG const float *t,
                                   GLINT_PG const glint_u16 *index, float u)
{
    return glint_post_lut(t, index, pp->code_shift, GLINT_POST_PROBES_CODE,
                          glint_post_value(u, pp->scale));
}

/* Ordered or random dithering of the value u of channel c of pixel (x, y);
 * linear (the domain) is a constant in the kernels, one per domain. */
GLINT_PI glint_i32 glint_post_ordered_value(const glint_i32 linear,
                                            GLINT_PC const glint_gpu_post *pp,
                                            GLINT_PG const float *ft, GLINT_PG const glint_u16 *fi,
                                            GLINT_PG const glint_i32 *lv, float u, glint_u32 x,
                                            glint_u32 y, glint_u32 c)
{
    const glint_i32 X =
        glint_post_fixed(glint_post_value(u, pp->scale), linear, ft, fi, pp->fine_shift);
    const bool bayer = pp->method == GLINT_PM_BAYER;
    const glint_u32 r =
        bayer ? GLINT_POST_BAYER[(y & 7) * 8 + (x & 7)] : glint_post_random(pp->seed, x, y, c);
    return glint_post_ordered_level(X, linear, lv, (glint_i32)pp->log2s, (glint_i32)pp->top, r,
                                    bayer ? GLINT_POST_BAYER_BITS : GLINT_POST_RANDOM_BITS);
}

/* Halftone: the cell of channel c of input pixel (x, y), written whole. */
GLINT_PI void glint_post_halftone_pixel(GLINT_PC const glint_gpu_post *pp,
                                        GLINT_PG const float *planes, GLINT_PG const float *ft,
                                        GLINT_PG const glint_u16 *fi, GLINT_PG const glint_u8 *qtab,
                                        glint_u32 x, glint_u32 y, glint_u32 c,
                                        GLINT_PG glint_u8 *rgb8)
{
    const glint_u32 i = y * pp->width + x, n = pp->cell;
    const float w = glint_post_value(glint_post_u(planes, pp->plane, i, c, pp->grey), pp->scale);
    const glint_i32 m =
        (glint_i32)glint_post_lut(ft, fi, pp->fine_shift, GLINT_POST_PROBES_FINE, w);
    for (glint_u32 a = 0; a < n; ++a)
        for (glint_u32 b = 0; b < n; ++b) {
            const glint_i32 k = glint_post_cell_level(m, (glint_i32)(n * n),
                                                      glint_post_cell_rank((int)n, (int)a, (int)b));
            glint_post_put(rgb8, (y * n + a) * pp->out_width + x * n + b, c, pp->grey, qtab[k]);
        }
}

/* Error diffusion by its definition, one pixel after the other in scan
 * order: each adds the error it received, takes the nearest level and sends
 * w * e to its kernel's neighbours (mirrored on the odd rows of serpentine
 * scanning), channels c0 <= c < c1 side by side. grey and linear (the
 * domain) repeat pp's, as constants where the caller can make them so. acc: three rows of received
 * error (rows y, y + 1, y + 2 by y mod 3), each (width + 4) x (c1 - c0),
 * padded by two columns each side so that sends past the left and right
 * edges land in the padding and are dropped; sends below the last row are
 * never read. Returns the largest |e| carried. This is the serial C reference
 * (host/post_serial.c) and, per channel, the device's serpentine scan, which has no
 * parallel schedule (docs/dithering.md). method must be a constant. */
GLINT_PI glint_i32 glint_post_diffuse_serial(
    const int method, const glint_u32 grey, const glint_i32 linear,
    GLINT_PC const glint_gpu_post *pp, GLINT_PG const float *planes, GLINT_PG const float *ft,
    GLINT_PG const glint_u16 *fi, GLINT_PG const glint_i32 *lv, GLINT_PG const glint_u8 *qtab,
    GLINT_PG glint_i32 *acc, const glint_u32 c0, const glint_u32 c1, GLINT_PG glint_u8 *rgb8)
{
    /* the constants in locals: the byte stores below may alias anything */
    const glint_i32 wd = GLINT_POST_DIVISOR[method];
    const glint_u32 w = pp->width, h = pp->height, nc = c1 - c0, stride = (w + 4) * nc;
    const glint_u32 plane = pp->plane, shift = pp->fine_shift;
    const glint_i32 hmax = pp->hmax, log2s = (glint_i32)pp->log2s;
    const glint_i32 top = (glint_i32)pp->top;
    const float scale = pp->scale;
    const bool serpentine = pp->scan != 0;
    glint_i32 worst = 0;
    for (glint_u32 i = 0; i < 3 * stride; ++i)
        acc[i] = 0;
    for (glint_u32 y = 0; y < h; ++y) {
        const bool back = serpentine && (y & 1) != 0;
        GLINT_PG glint_i32 *r0 = acc + (y % 3) * stride, *r1 = acc + ((y + 1) % 3) * stride,
                           *r2 = acc + ((y + 2) % 3) * stride;
        for (glint_u32 i = 0; i < stride; ++i) /* row y - 1's buffer becomes row y + 2's */
            r2[i] = 0;
        for (glint_u32 i = 0; i < w; ++i) {
            const glint_u32 x = back ? w - 1 - i : i, px = y * w + x;
            GLINT_UNROLL_HOST
            for (glint_u32 c = c0; c < c1; ++c) {
                const float v = glint_post_value(glint_post_u(planes, plane, px, c, grey), scale);
                const glint_i32 X = glint_post_fixed(v, linear, ft, fi, shift);
                const glint_i32 a = wd * X + r0[(x + 2) * nc + (c - c0)];
                glint_i32 e;
                const glint_i32 k =
                    linear ? glint_post_quant_linear(a, lv, lv + 256, top, wd, hmax, &e)
                           : glint_post_quant_display(a, wd, log2s, top, &e);
                glint_post_put(rgb8, px, c, grey, qtab[k]);
                worst = e > worst ? e : -e > worst ? -e : worst;
                GLINT_UNROLL
                for (int dy = 0; dy < 3; ++dy) {
                    GLINT_PG glint_i32 *row = dy == 0 ? r0 : dy == 1 ? r1 : r2;
                    GLINT_UNROLL
                    for (int dx = -2; dx <= 2; ++dx) {
                        const glint_i32 wt = GLINT_POST_W[method][dy][dx + 2];
                        if (wt)
                            row[(glint_u32)((glint_i32)x + 2 + (back ? -dx : dx)) * nc +
                                (c - c0)] += wt * e;
                    }
                }
            }
        }
    }
    return worst;
}

#endif /* GLINT_POST_H */
