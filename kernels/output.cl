/* output.cl: stage 3, one work-item per pixel: clamp and encode the linear
 * colour to 8 bits through the threshold table (host/output.c builds it so
 * that the result equals a correctly rounded float64 evaluation of the sRGB
 * or pure-power curve for every float; NaN and negatives give 0). */

inline uint glint_encode8(__constant const float *t, float x)
{
    uint k = 0;
    for (uint s = 128; s > 0; s >>= 1) /* branch-free binary search, 8 steps */
        k += (x >= t[k + s]) ? s : 0u;
    return k;
}

__kernel void glint_encode(__constant glint_gpu_view *view, __global const float *color,
                           __constant const float *lut, __global uchar *rgb8)
{
    const uint p = get_global_id(0);
    const uint plane = view->width * view->height;
    if (p >= plane)
        return;
    rgb8[3 * p] = (uchar)glint_encode8(lut, color[p]);
    rgb8[3 * p + 1] = (uchar)glint_encode8(lut, color[plane + p]);
    rgb8[3 * p + 2] = (uchar)glint_encode8(lut, color[2 * plane + p]);
}
