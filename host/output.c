/* output.c: stage 3. The exact encode tables and the encode launch.
 *
 * Table design: the 8-bit code of a linear value x is the correctly rounded
 * float64 evaluation round_half_up(255 * E(clamp(x, 0, 1))), E the sRGB curve
 * of IEC 61966-2-1 or x^(1/gamma). E is monotonic, so the code is a step
 * function of x with 255 steps; t[k] is the smallest float32 whose code is
 * >= k, found by bisection over the ordered float bit patterns in [0, 1]
 * using the float64 evaluation itself. A bucket index by the float's bits
 * (bits >> shift, the largest shift <= 16 that leaves at most one threshold
 * in any bucket: 16 for sRGB, 16K entries) gives the code at the bucket's
 * start; one compare with the next threshold finishes. The worst-case error
 * is therefore 0 codes for every float input (NaN and x <= 0 give 0, x >= 1
 * gives 255); the bench checks all floats in [0, 1], the tests a dense
 * sample. */
#include <math.h>
#include <string.h>

#include "internal.h"

static double encode64(float gamma, double x)
{
    if (gamma > 0)
        return pow(x, 1.0 / gamma);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
}

uint8_t glint__encode_reference(float gamma, double x)
{
    if (!(x > 0)) /* NaN, negatives, zero */
        return 0;
    if (x >= 1)
        return 255;
    double v = 255.0 * encode64(gamma, x);
    return (uint8_t)floor(v + 0.5);
}

static float from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, 4);
    return f;
}

static uint32_t to_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    return u;
}

#define ONE_BITS 0x3f800000u

glint_result glint__encode_lut_build(const glint_context *ctx, float gamma, glint_encode_lut *out)
{
    memset(out, 0, sizeof *out);
    if (gamma != 0 && !(gamma >= GLINT_GAMMA_MIN && gamma <= GLINT_GAMMA_MAX))
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "gamma must be 0 (sRGB) or in [%g, %g], not %g", GLINT_GAMMA_MIN,
                           GLINT_GAMMA_MAX, gamma);
    out->gamma = gamma;
    out->t[0] = 0.0f;
    for (int k = 1; k < GLINT_LUT_SIZE; ++k) {
        /* smallest u in (0, 1.0f] with code(u) >= k; positive floats order
         * like their bit patterns */
        uint32_t lo = 0, hi = ONE_BITS; /* code(lo) < k <= code(hi) */
        while (hi - lo > 1) {
            uint32_t mid = lo + (hi - lo) / 2;
            if (glint__encode_reference(gamma, from_bits(mid)) >= k)
                hi = mid;
            else
                lo = mid;
        }
        out->t[k] = from_bits(hi);
    }
    out->t[GLINT_LUT_SIZE] = INFINITY;
    uint32_t shift = 16;
    for (;; --shift) { /* no two thresholds in one bucket */
        bool ok = true;
        for (int k = 2; k < GLINT_LUT_SIZE && ok; ++k)
            ok = (to_bits(out->t[k]) >> shift) != (to_bits(out->t[k - 1]) >> shift);
        if (ok)
            break;
        if (shift == 8)
            return glint__fail(ctx, GLINT_ERROR_INTERNAL, "no encode table for gamma %g", gamma);
    }
    out->shift = shift;
    out->count = (ONE_BITS >> shift) + 1;
    out->index = glint__alloc(ctx, out->count);
    if (!out->index)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (encode table)");
    uint32_t k = 0;
    for (uint32_t i = 0; i < out->count; ++i) {
        uint32_t first = i << shift; /* code of the bucket's first float */
        while (k + 1 < GLINT_LUT_SIZE && to_bits(out->t[k + 1]) <= first)
            ++k;
        out->index[i] = (uint8_t)k;
    }
    return GLINT_OK;
}

void glint__encode_lut_free(const glint_context *ctx, glint_encode_lut *lut)
{
    glint__free(ctx, lut->index);
    lut->index = NULL;
}

uint8_t glint__encode_lut_apply(const glint_encode_lut *lut, float c)
{
    float x = fminf(fmaxf(c, 0.0f), 1.0f); /* fmaxf(NaN, 0) = 0 */
    uint32_t k = lut->index[to_bits(x) >> lut->shift];
    return (uint8_t)(k + (x >= lut->t[k + 1]));
}

glint_result glint__output_prepare(glint_context *ctx, glint_frame *f, float gamma)
{
    if (f->lut_gamma == gamma && f->d_lut_index)
        return GLINT_OK;
    glint_result r = GLINT_OK;
    glint_encode_lut lut = {0};
    GLINT_CHECK(r, glint__encode_lut_build(ctx, gamma, &lut));
    if (f->d_lut_index)
        clReleaseMemObject(f->d_lut_index);
    GLINT_CHECK(r, glint__device_buffer(ctx, CL_MEM_READ_ONLY, lut.count, lut.index,
                                        &f->d_lut_index, "the encode index"));
    GLINT_CL(ctx, r,
             clEnqueueWriteBuffer(ctx->queue, f->d_lut, CL_TRUE, 0, sizeof lut.t, lut.t, 0, NULL,
                                  NULL),
             "clEnqueueWriteBuffer (encode table)");
    f->lut_gamma = gamma;
    f->lut_shift = lut.shift;
cleanup:
    if (r != GLINT_OK)
        f->lut_gamma = -1; /* rebuild next time */
    glint__encode_lut_free(ctx, &lut);
    return r;
}

glint_result glint__output_stage(glint_context *ctx, glint_program *p, glint_frame *f,
                                 cl_event *ev)
{
    glint_result r = GLINT_OK;
    cl_kernel k = p->k_encode;
    cl_mem args[] = {f->d_view, f->d_color, f->d_lut, f->d_lut_index, f->d_rgb8};
    for (cl_uint i = 0; i < 5; ++i)
        GLINT_CL(ctx, r, clSetKernelArg(k, i, sizeof(cl_mem), &args[i]), "clSetKernelArg");
    size_t n = (size_t)f->width * f->height, ls = 64, gs = (n + ls - 1) / ls * ls;
    GLINT_CL(ctx, r, clEnqueueNDRangeKernel(ctx->queue, k, 1, NULL, &gs, &ls, 0, NULL, ev),
             "clEnqueueNDRangeKernel (glint_encode)");
cleanup:
    return r;
}
