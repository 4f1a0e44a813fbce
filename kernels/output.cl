/* output.cl: stage 3, one work-item per pixel: clamp and encode the linear
 * colour to 8 bits through the tables of host/output.c, which make the
 * result equal a correctly rounded float64 evaluation of the sRGB or
 * pure-power curve for every float (NaN and negatives give 0). Two gathers
 * and a compare per channel, no loop: PoCL vectorizes it. */

GLINT_INLINE uint glint_encode8(__global const float *t, __global const uchar *index, uint shift,
                                float c)
{
    const float x = glint_sat(c);
    const uint k = index[as_uint(x) >> shift];
    return k + (x >= t[k + 1] ? 1u : 0u);
}

__kernel void glint_encode(__constant glint_gpu_view *view, __global const float *restrict color,
                           __global const float *restrict t, __global const uchar *restrict index,
                           __global uchar *restrict rgb8)
{
    const uint p = get_global_id(0);
    const uint plane = view->width * view->height, shift = view->encode_shift;
    if (p >= plane)
        return;
    rgb8[3 * p] = (uchar)glint_encode8(t, index, shift, color[p]);
    rgb8[3 * p + 1] = (uchar)glint_encode8(t, index, shift, color[plane + p]);
    rgb8[3 * p + 2] = (uchar)glint_encode8(t, index, shift, color[2 * plane + p]);
}
