/* output.cl: stage 3 without dithering, one work-item per pixel: exposure
 * and clamp, then the output code through the tables of host/output.c,
 * which make it equal a correctly rounded float64 evaluation of the sRGB or
 * pure-power curve for every float (NaN and negatives give 0), stored as 8
 * bits through qtab. No branch and no loop, so that PoCL may vectorize them
 * across work-items (a select between grey and RGB stopped it, hence two
 * kernels); on pthread-skylake-avx512 (PoCL 3.1) it does not: the RGB
 * kernel runs as scalar code, about 40 instructions a pixel, 10-18 ms at
 * 1080p (docs/bench.md). An explicit 8-pixel form was 4x slower. */

__kernel void glint_encode(__constant glint_gpu_post *pp, __global const float *restrict color,
                           __global const float *restrict t, __global const ushort *restrict index,
                           __global const uchar *restrict qtab, __global uchar *restrict rgb8)
{
    const uint p = get_global_id(0), plane = pp->plane;
    if (p >= plane)
        return;
    const float r = color[p], g = color[plane + p], b = color[2 * plane + p];
    rgb8[3 * p] = qtab[glint_post_code(pp, t, index, r)];
    rgb8[3 * p + 1] = qtab[glint_post_code(pp, t, index, g)];
    rgb8[3 * p + 2] = qtab[glint_post_code(pp, t, index, b)];
}

/* Grey: the Rec. 709 luminance, in all three channels. */
__kernel void glint_encode_grey(__constant glint_gpu_post *pp, __global const float *restrict color,
                                __global const float *restrict t,
                                __global const ushort *restrict index,
                                __global const uchar *restrict qtab, __global uchar *restrict rgb8)
{
    const uint p = get_global_id(0), plane = pp->plane;
    if (p >= plane)
        return;
    const uchar v = qtab[glint_post_code(
        pp, t, index, glint_post_luma(color[p], color[plane + p], color[2 * plane + p]))];
    rgb8[3 * p] = v;
    rgb8[3 * p + 1] = v;
    rgb8[3 * p + 2] = v;
}
