/* output.cl: stage 3 without dithering, one work-item per pixel: exposure
 * and clamp, then the output code through the tables of host/post_lut.c,
 * which make it equal a correctly rounded float64 evaluation of the sRGB or
 * pure-power curve for every float (NaN and negatives give 0), stored as 8
 * bits through qtab. No branch and no loop, so that PoCL may vectorize them
 * across work-items (a select between grey and RGB stopped it, hence two
 * kernels); on pthread-skylake-avx512 (PoCL 3.1) it does not: the RGB
 * kernel runs as scalar code, about 40 instructions a pixel, 10-18 ms at
 * 1080p (docs/bench.md). An explicit 8-pixel form was 4x slower, and one
 * with the AVX2 gathers by name (__builtin_ia32_gatherd_ps256) 2x slower
 * on this Skylake-SP (gathers take tens of cycles there). A Gouraud frame
 * skips this pass: the raster encodes each tile (glint_encode_tile).
 *
 * Uses: glint_abi.h, glint_post.h.
 */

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

/* The same encode for one raster tile, from the raster kernel while the
 * tile is in cache (glint_gpu_view.encode_fused): pixel rectangle
 * [x0,x1] x [y0,y1] of a width-wide image. A pixel no triangle covered
 * (depth 0: the raster clears only the depth of a tile it draws into, and
 * nothing of a tile it does not) gets the background's code, the code of
 * 0, which is what the separate encode gives the cleared colour. With
 * masked false (a program with transmissive triangles, whose raster clears
 * the colour of a drawn tile too: glass over the background has no depth)
 * a pixel whose colour is still the cleared +0 gets that code too. */
GLINT_INLINE void glint_encode_tile(__constant glint_gpu_post *pp, __global const float *restrict t,
                                    __global const ushort *restrict index,
                                    __global const uchar *restrict qtab,
                                    __global const float *restrict color,
                                    __global const float *restrict depth,
                                    __global uchar *restrict rgb8, int x0, int y0, int x1, int y1,
                                    uint width, bool drawn, bool masked)
{
    const uint plane = pp->plane;
    const bool grey = pp->grey != 0;
    const uchar bg = qtab[glint_post_code(pp, t, index, 0.0f)];
    for (int y = y0; y <= y1; ++y) {
        const uint row = (uint)y * width;
        __global uchar *restrict o = rgb8 + 3 * (row + (uint)x0);
        if (!drawn) {
            for (int i = 0; i < 3 * (x1 - x0 + 1); ++i)
                o[i] = bg;
            continue;
        }
        for (int x = x0; x <= x1; ++x, o += 3) {
            const uint p = row + (uint)x;
            uchar r = bg, g = bg, b = bg;
            const float cr = color[p], cg = color[plane + p], cb = color[2 * plane + p];
            /* the background: no triangle's depth, or with glass the cleared
             * colour, +0 (the code of 0: bg) */
            if (masked ? depth[p] != 0.0f : (as_uint(cr) | as_uint(cg) | as_uint(cb)) != 0u) {
                if (grey) {
                    r = g = b = qtab[glint_post_code(pp, t, index, glint_post_luma(cr, cg, cb))];
                } else {
                    r = qtab[glint_post_code(pp, t, index, cr)];
                    g = qtab[glint_post_code(pp, t, index, cg)];
                    b = qtab[glint_post_code(pp, t, index, cb)];
                }
            }
            o[0] = r, o[1] = g, o[2] = b;
        }
    }
}
