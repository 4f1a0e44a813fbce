/* post_lut.c: the exact lookup tables of the post stage (post_device.c launches
 * them, kernels/glint_post.h evaluates them on either side).
 *
 * Table design: a table holds a monotone step function of a float w in
 * [0, 1] with `levels` steps, code(w) in [0, levels]: the output code
 * round_half_up(L * E(w)) (L = 2^bits - 1, E the sRGB curve of IEC 61966-2-1
 * or w^(1/gamma), evaluated in float64), the display-domain fixed point of
 * dithering (the same with L * 2^(12 - bits) steps), or a halftone cell level.
 * t[k] is the smallest float32 whose code is >= k, found by bisection over
 * the ordered float bit patterns in [0, 1] with the float64 evaluation
 * itself. A bucket index by the float's bits (bits >> shift, the largest
 * shift <= 16 that leaves at most `probes` thresholds in any bucket: one for
 * the output codes, 8-bit sRGB 16, 16K entries; three for the finer tables)
 * gives the code at the bucket's start; a binary search of one or two
 * compares with the next thresholds finishes (docs/dithering.md). The worst-case
 * error is therefore 0 codes for every float input (NaN and w <= 0 give 0,
 * w >= 1 gives the top code); the bench checks all floats in [0, 1] at 8 bits,
 * the tests a dense sample at every bit depth. */
#include <math.h>
#include <string.h>

#include "post.h"

static double encode64(float gamma, double x)
{
    if (gamma > 0)
        return pow(x, 1.0 / gamma);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
}

double glint__decode64(float gamma, double v)
{
    if (gamma > 0)
        return pow(v, gamma);
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

uint32_t glint__code_reference(float gamma, uint32_t levels, double x)
{
    if (!(x > 0)) /* NaN, negatives, zero */
        return 0;
    if (x >= 1)
        return levels;
    double v = levels * encode64(gamma, x);
    return (uint32_t)floor(v + 0.5);
}

uint8_t glint__encode_reference(float gamma, double x)
{
    return (uint8_t)glint__code_reference(gamma, 255, x);
}

static float from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, 4);
    return f;
}

#define ONE_BITS 0x3f800000u

glint_result glint__lut_build(const glint_context *ctx, uint32_t levels, uint32_t probes,
                              glint_step_fn fn, const void *user, glint_encode_lut *out)
{
    memset(out, 0, sizeof *out);
    if (levels < 1 || levels > 65535 ||
        (probes != GLINT_POST_PROBES_CODE && probes != GLINT_POST_PROBES_FINE) ||
        fn(user, 0.0f) != 0 || fn(user, 1.0f) != levels)
        return glint__fail(ctx, GLINT_ERROR_INTERNAL, "bad step function for a %u-level table",
                           levels);
    out->levels = levels;
    out->probes = probes;
    out->t = glint__alloc(ctx, (levels + 3) * sizeof(float));
    if (!out->t)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (encode table)");
    out->t[0] = 0.0f;
    uint32_t below = 0; /* a float whose code is < k (the predecessor of t[k - 1]) */
    for (uint32_t k = 1; k <= levels; ++k) {
        /* smallest u in (below, 1.0f] with code(u) >= k; positive floats order
         * like their bit patterns */
        uint32_t lo = below, hi = ONE_BITS; /* code(lo) < k <= code(hi) */
        while (hi - lo > 1) {
            uint32_t mid = lo + (hi - lo) / 2;
            if (fn(user, from_bits(mid)) >= k)
                hi = mid;
            else
                lo = mid;
        }
        out->t[k] = from_bits(hi);
        below = hi - 1;
    }
    out->t[levels + 1] = out->t[levels + 2] = INFINITY; /* the lookup may read both */
    uint32_t shift = 16;
    for (;; --shift) { /* at most `probes` thresholds in any bucket */
        uint32_t run = 0, bucket = UINT32_MAX, worst = 0;
        for (uint32_t k = 1; k <= levels; ++k) {
            uint32_t b;
            memcpy(&b, &out->t[k], 4);
            b >>= shift;
            run = b == bucket ? run + 1 : 1;
            bucket = b;
            worst = run > worst ? run : worst;
        }
        if (worst <= probes)
            break;
        if (shift == 8) {
            glint__encode_lut_free(ctx, out);
            return glint__fail(ctx, GLINT_ERROR_INTERNAL, "no %u-level table with %u probes",
                               levels, probes);
        }
    }
    out->shift = shift;
    out->count = (ONE_BITS >> shift) + 1;
    out->index = glint__alloc(ctx, out->count * sizeof *out->index);
    if (!out->index) {
        glint__encode_lut_free(ctx, out);
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (encode table)");
    }
    uint32_t k = 0;
    for (uint32_t i = 0; i < out->count; ++i) {
        uint32_t first = i << shift, tb; /* code of the bucket's first float */
        while (k < levels && (memcpy(&tb, &out->t[k + 1], 4), tb <= first))
            ++k;
        out->index[i] = (uint16_t)k;
    }
    return GLINT_OK;
}

typedef struct transfer_step {
    float gamma;
    uint32_t levels;
} transfer_step;

static uint32_t transfer_code(const void *user, float w)
{
    const transfer_step *s = user;
    return glint__code_reference(s->gamma, s->levels, w);
}

glint_result glint__check_gamma(const glint_context *ctx, float gamma)
{
    if (gamma != 0 && !(gamma >= GLINT_GAMMA_MIN && gamma <= GLINT_GAMMA_MAX))
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "gamma must be 0 (sRGB) or in [%g, %g], not %g", GLINT_GAMMA_MIN,
                           GLINT_GAMMA_MAX, gamma);
    return GLINT_OK;
}

glint_result glint__code_lut_build(const glint_context *ctx, float gamma, uint32_t levels,
                                   uint32_t probes, glint_encode_lut *out)
{
    memset(out, 0, sizeof *out);
    GLINT_TRY(glint__check_gamma(ctx, gamma));
    transfer_step s = {gamma, levels};
    GLINT_TRY(glint__lut_build(ctx, levels, probes, transfer_code, &s, out));
    out->gamma = gamma;
    return GLINT_OK;
}

glint_result glint__encode_lut_build(const glint_context *ctx, float gamma, glint_encode_lut *out)
{
    return glint__code_lut_build(ctx, gamma, 255, GLINT_POST_PROBES_CODE, out);
}

void glint__encode_lut_free(const glint_context *ctx, glint_encode_lut *lut)
{
    glint__free(ctx, lut->t);
    glint__free(ctx, lut->index);
    lut->t = NULL;
    lut->index = NULL;
}

uint32_t glint__lut_apply(const glint_encode_lut *lut, float x)
{
    const float w = glint_post_sat(x);
    /* the probe count is a constant at each call site */
    return lut->probes == GLINT_POST_PROBES_CODE
               ? glint_post_lut(lut->t, lut->index, lut->shift, GLINT_POST_PROBES_CODE, w)
               : glint_post_lut(lut->t, lut->index, lut->shift, GLINT_POST_PROBES_FINE, w);
}

uint8_t glint__encode_lut_apply(const glint_encode_lut *lut, float x)
{
    return (uint8_t)glint__lut_apply(lut, x);
}
