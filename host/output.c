/* output.c: stage 3. The exact encode tables and the encode launch.
 *
 * Table design: the 8-bit code of a linear value x is the correctly rounded
 * float64 evaluation round(255 * E(clamp(x, 0, 1))), E the sRGB curve of
 * IEC 61966-2-1 or x^(1/gamma). E is monotonic, so the code is a step
 * function of x with 255 steps; t[k] is the smallest float32 whose code is
 * >= k, found by bisection over the ordered float bit patterns in [0, 1]
 * using the float64 evaluation itself. The device finds the code with an
 * 8-step binary search over t. The worst-case error is therefore 0 codes for
 * every float input (NaN and x <= 0 give 0, x >= 1 gives 255); the bench
 * checks all floats in [0, 1], the tests a dense sample. */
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

void glint__encode_thresholds(float gamma, float t[GLINT_LUT_SIZE])
{
    t[0] = 0.0f;
    const uint32_t one = 0x3f800000u;
    for (int k = 1; k < GLINT_LUT_SIZE; ++k) {
        /* smallest bit pattern u in (0, one] with code(u) >= k; positive
         * floats order like their bit patterns */
        uint32_t lo = 0, hi = one; /* code(lo) < k <= code(hi) */
        while (hi - lo > 1) {
            uint32_t mid = lo + (hi - lo) / 2;
            if (glint__encode_reference(gamma, from_bits(mid)) >= k)
                hi = mid;
            else
                lo = mid;
        }
        t[k] = from_bits(hi);
    }
}

uint8_t glint__encode_lut(const float t[GLINT_LUT_SIZE], float x)
{
    unsigned k = 0;
    for (unsigned s = 128; s > 0; s >>= 1)
        k += (x >= t[k + s]) ? s : 0u;
    return (uint8_t)k;
}

glint_result glint__output_stage(glint_context *ctx, glint_program *p, glint_frame *f,
                                 float gamma, cl_event *ev)
{
    glint_result r = GLINT_OK;
    if (f->lut_gamma != gamma) {
        float t[GLINT_LUT_SIZE];
        glint__encode_thresholds(gamma, t);
        GLINT_CL(ctx, r,
                 clEnqueueWriteBuffer(ctx->queue, f->d_lut, CL_TRUE, 0, sizeof t, t, 0, NULL, NULL),
                 "clEnqueueWriteBuffer (encode table)");
        f->lut_gamma = gamma;
    }
    cl_kernel k = p->k_encode;
    GLINT_CL(ctx, r, clSetKernelArg(k, 0, sizeof(cl_mem), &f->d_view), "clSetKernelArg");
    GLINT_CL(ctx, r, clSetKernelArg(k, 1, sizeof(cl_mem), &f->d_color), "clSetKernelArg");
    GLINT_CL(ctx, r, clSetKernelArg(k, 2, sizeof(cl_mem), &f->d_lut), "clSetKernelArg");
    GLINT_CL(ctx, r, clSetKernelArg(k, 3, sizeof(cl_mem), &f->d_rgb8), "clSetKernelArg");
    size_t n = (size_t)f->width * f->height, ls = 64, gs = (n + ls - 1) / ls * ls;
    GLINT_CL(ctx, r, clEnqueueNDRangeKernel(ctx->queue, k, 1, NULL, &gs, &ls, 0, NULL, ev),
             "clEnqueueNDRangeKernel (glint_encode)");
cleanup:
    return r;
}
