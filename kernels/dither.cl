/* dither.cl: the post stage's dithering kernels (host/post_device.c launches them;
 * the arithmetic is kernels/glint_post.h, shared with the serial C
 * reference of host/post_serial.c).
 *
 * Error diffusion in raster order runs as a wavefront over launches: pixel
 * (x, y) belongs to step T = x + skew * y, after every pixel that sends it
 * error (GLINT_POST_SKEW). Bands of `rows` rows are cut into tiles of `steps`
 * consecutive steps; tile (band i, block j) needs only tiles of its band
 * with a smaller j and of the band above with j' <= j, so launch L runs the
 * tiles with i + j = L, one work-item each (two cores share them). Inside a
 * tile the rows go one after the other, each a run of consecutive pixels, the
 * three channels side by side in an int4, gathering the error its senders
 * stored (integer sums: the same values as the serial scatter, in any order).
 * The errors live in a ring of two band slots (band i in slot i & 1;
 * host/post.c shows why two suffice), padded by two zero columns each side;
 * a third, all-zero slot stands for the rows above the image.
 *
 * Uses: glint_abi.h, glint_post.h.
 */

/* The saturation maximum of the colour planes: work-item g takes pixels
 * [g chunk, (g + 1) chunk); the host takes the largest of the partials. A
 * value is finite when u - u == 0. */
#ifndef GLINT_DITHER_MASK
/* the methods whose kernels have bodies (bit GLINT_PM_*; 0: every one): a
 * render builds the program for its own method alone (host/post_device.c) */
#define GLINT_DITHER_MASK 0
#endif
#define GLINT_DITHER_HAS(m) (GLINT_DITHER_MASK == 0 || ((GLINT_DITHER_MASK >> (m)) & 1))

__kernel void glint_post_max(__global const float *restrict color, __global float *restrict partial,
                             uint plane, uint grey, uint chunk)
{
    const uint g = get_global_id(0), lo = g * chunk;
    const uint hi = lo + chunk < plane ? lo + chunk : plane;
    float m = -INFINITY;
    for (uint c = 0; c < (grey ? 1u : 3u); ++c)
        for (uint i = lo; i < hi; ++i) {
            const float u = glint_post_u(color, plane, i, c, grey);
            m = u - u == 0.0f && u > m ? u : m;
        }
    partial[g] = m;
}

/* Ordered (Bayer 8x8) and random-threshold dithering: one work-item per
 * pixel, a kernel per (grey, domain) so that neither is a branch (PoCL then
 * vectorizes across work-items). */
GLINT_INLINE void glint_ordered_body(const bool grey, const int linear,
                                     __constant glint_gpu_post *pp, __global const float *color,
                                     __global const float *ft, __global const ushort *fi,
                                     __global const int *lv, __global const uchar *qtab,
                                     __global uchar *rgb8)
{
    const uint x = get_global_id(0), y = get_global_id(1), plane = pp->plane;
    if (x >= pp->width || y >= pp->height)
        return;
    const uint o = y * pp->width + x;
    const float r = color[o], g = color[plane + o], b = color[2 * plane + o];
    if (grey) {
        const uchar v = qtab[glint_post_ordered_value(linear, pp, ft, fi, lv,
                                                      glint_post_luma(r, g, b), x, y, 0)];
        rgb8[3 * o] = v;
        rgb8[3 * o + 1] = v;
        rgb8[3 * o + 2] = v;
    } else {
        rgb8[3 * o] = qtab[glint_post_ordered_value(linear, pp, ft, fi, lv, r, x, y, 0)];
        rgb8[3 * o + 1] = qtab[glint_post_ordered_value(linear, pp, ft, fi, lv, g, x, y, 1)];
        rgb8[3 * o + 2] = qtab[glint_post_ordered_value(linear, pp, ft, fi, lv, b, x, y, 2)];
    }
}

#define GLINT_ORDERED_KERNEL(NAME, GREY, LINEAR)                                                   \
    __kernel void NAME(__constant glint_gpu_post *pp, __global const float *restrict color,        \
                       __global const float *restrict ft, __global const ushort *restrict fi,      \
                       __global const int *restrict lv, __global const uchar *restrict qtab,       \
                       __global uchar *restrict rgb8)                                              \
    {                                                                                              \
        if (GLINT_DITHER_HAS(GLINT_PM_BAYER) || GLINT_DITHER_HAS(GLINT_PM_RANDOM))                 \
            glint_ordered_body(GREY, LINEAR, pp, color, ft, fi, lv, qtab, rgb8);                   \
    }

GLINT_ORDERED_KERNEL(glint_ordered, false, 0)
GLINT_ORDERED_KERNEL(glint_ordered_linear, false, 1)
GLINT_ORDERED_KERNEL(glint_ordered_grey, true, 0)
GLINT_ORDERED_KERNEL(glint_ordered_grey_linear, true, 1)

/* Halftone cells: one work-item per input pixel writes its n x n cells. */
__kernel void glint_halftone(__constant glint_gpu_post *pp, __global const float *restrict color,
                             __global const float *restrict ft, __global const ushort *restrict fi,
                             __global const uchar *restrict qtab, __global uchar *restrict rgb8)
{
    const uint x = get_global_id(0), y = get_global_id(1);
    if (x >= pp->width || y >= pp->height)
        return;
    if (GLINT_DITHER_HAS(GLINT_PM_HALFTONE2) || GLINT_DITHER_HAS(GLINT_PM_HALFTONE3) ||
        GLINT_DITHER_HAS(GLINT_PM_HALFTONE4))
        for (uint c = 0; c < (pp->grey ? 1u : 3u); ++c)
            glint_post_halftone_pixel(pp, color, ft, fi, qtab, x, y, c, rgb8);
}

/* X of the three channels of pixel px (grey: lane 0). */
GLINT_INLINE int4 glint_fixed4(__global const float *color, __global const float *ft,
                               __global const ushort *fi, uint plane, uint shift, int lin, float s,
                               bool grey, uint px)
{
    const float r = color[px], g = color[plane + px], b = color[2 * plane + px];
    if (grey)
        return (int4)(glint_post_fixed(glint_post_value(glint_post_luma(r, g, b), s), lin, ft, fi,
                                       shift),
                      0, 0, 0);
    return (int4)(glint_post_fixed(glint_post_value(r, s), lin, ft, fi, shift),
                  glint_post_fixed(glint_post_value(g, s), lin, ft, fi, shift),
                  glint_post_fixed(glint_post_value(b, s), lin, ft, fi, shift), 0);
}

/* One tile of the raster wavefront. M is a constant: the weights fold. The
 * windows u_* (row y - 1) and v_* (row y - 2) hold the senders' errors at
 * x - dx for dx = -2..2 (p2 = x + 2 ... m2 = x - 2); l1, l2 the row's own. */
GLINT_INLINE void glint_diffuse_tile(const int M, __constant glint_gpu_post *pp,
                                     __global const float *color, __global const float *ft,
                                     __global const ushort *fi, __global const int *lv,
                                     __global const uchar *qtab, __global int4 *ring,
                                     __global uchar *rgb8, uint band0, uint launch)
{
    __constant int(*w)[5] = GLINT_POST_W[M];
    const int skew = GLINT_POST_SKEW[M], wd = GLINT_POST_DIVISOR[M];
    const bool three = GLINT_POST_ROWS[M] == 3;
    const int i = (int)(band0 + get_global_id(0)), j = (int)launch - i;
    const int W = (int)pp->width, H = (int)pp->height, R = (int)pp->rows, C = (int)pp->steps;
    const int RW = (int)pp->ring_width;
    /* the constants in locals: PoCL flattens the address spaces, so every store
     * below would otherwise reload them */
    const int hmax = pp->hmax, log2s = (int)pp->log2s, top = (int)pp->top;
    const bool linear = pp->domain != 0, grey = pp->grey != 0;
    const uint plane = pp->plane, shift = pp->fine_shift;
    const float scale = pp->scale;
    const uint slot = (uint)i & pp->ring_mask;
    const uint uslot = i > 0 ? (uint)(i - 1) & pp->ring_mask : pp->ring_mask + 1;
    __global int4 *band = ring + (size_t)slot * R * RW + 2;
    __global int4 *above = ring + (size_t)uslot * R * RW + 2;
    for (int r = 0; r < R; ++r) {
        const int y = i * R + r;
        if (y >= H)
            break;
        int x0 = j * C - skew * y, x1 = x0 + C;
        x0 = x0 > 0 ? x0 : 0;
        x1 = x1 < W ? x1 : W;
        if (x0 >= x1)
            continue;
        __global int4 *e0 = band + r * RW;
        __global int4 *e1 = r >= 1 ? e0 - RW : above + (R - 1) * RW;
        __global int4 *e2 = r >= 2 ? e0 - 2 * RW : above + (R - 2 + r) * RW;
        int4 l1 = e0[x0 - 1], l2 = e0[x0 - 2];
        int4 u_m2 = e1[x0 - 2], u_m1 = e1[x0 - 1], u_0 = e1[x0], u_p1 = e1[x0 + 1];
        int4 v_m2 = 0, v_m1 = 0, v_0 = 0, v_p1 = 0;
        if (three) {
            v_m2 = e2[x0 - 2];
            v_m1 = e2[x0 - 1];
            v_0 = e2[x0];
            v_p1 = e2[x0 + 1];
        }
        for (int x = x0; x < x1; ++x) {
            const int4 u_p2 = e1[x + 2];
            int4 s = w[0][3] * l1 + w[0][4] * l2 + w[1][0] * u_p2 + w[1][1] * u_p1 + w[1][2] * u_0 +
                     w[1][3] * u_m1 + w[1][4] * u_m2;
            if (three) {
                const int4 v_p2 = e2[x + 2];
                s += w[2][0] * v_p2 + w[2][1] * v_p1 + w[2][2] * v_0 + w[2][3] * v_m1 +
                     w[2][4] * v_m2;
                v_m2 = v_m1;
                v_m1 = v_0;
                v_0 = v_p1;
                v_p1 = v_p2;
            }
            const uint px = (uint)(y * W + x);
            const int4 a =
                wd * glint_fixed4(color, ft, fi, plane, shift, linear, scale, grey, px) + s;
            int4 k, e;
            if (linear) {
                int ex, ey, ez;
                k.x = glint_post_quant_linear(a.x, lv, lv + 256, top, wd, hmax, &ex);
                k.y = glint_post_quant_linear(a.y, lv, lv + 256, top, wd, hmax, &ey);
                k.z = glint_post_quant_linear(a.z, lv, lv + 256, top, wd, hmax, &ez);
                k.w = 0;
                e = (int4)(ex, ey, ez, 0);
            } else {
                k = glint_post_quant_display4(a, wd, log2s, top, &e);
            }
            e0[x] = e;
            if (grey) {
                const uchar q = qtab[k.x];
                rgb8[3 * px] = q;
                rgb8[3 * px + 1] = q;
                rgb8[3 * px + 2] = q;
            } else {
                rgb8[3 * px] = qtab[k.x];
                rgb8[3 * px + 1] = qtab[k.y];
                rgb8[3 * px + 2] = qtab[k.z];
            }
            l2 = l1;
            l1 = e;
            u_m2 = u_m1;
            u_m1 = u_0;
            u_0 = u_p1;
            u_p1 = u_p2;
        }
    }
}

/* Per error diffusion kernel: the raster wavefront tile, and the serpentine
 * scan, which has no parallel schedule (each pixel of a row waits for the
 * row above to finish) and runs the serial definition, one channel per
 * work-item. */
#define GLINT_DIFFUSE_KERNELS(NAME, M)                                                             \
    __kernel void glint_diffuse_##NAME(                                                            \
        __constant glint_gpu_post *pp, __global const float *restrict color,                       \
        __global const float *restrict ft, __global const ushort *restrict fi,                     \
        __global const int *restrict lv, __global const uchar *restrict qtab,                      \
        __global int4 *restrict ring, __global uchar *restrict rgb8, uint band0, uint launch)      \
    {                                                                                              \
        if (GLINT_DITHER_HAS(M))                                                                   \
            glint_diffuse_tile(M, pp, color, ft, fi, lv, qtab, ring, rgb8, band0, launch);         \
    }                                                                                              \
    __kernel void glint_serpentine_##NAME(                                                         \
        __constant glint_gpu_post *pp, __global const float *restrict color,                       \
        __global const float *restrict ft, __global const ushort *restrict fi,                     \
        __global const int *restrict lv, __global const uchar *restrict qtab,                      \
        __global int *restrict acc, __global uchar *restrict rgb8)                                 \
    {                                                                                              \
        const uint c = get_global_id(0);                                                           \
        if (GLINT_DITHER_HAS(M) && c < (pp->grey ? 1u : 3u))                                       \
            glint_post_diffuse_serial(M, pp->grey, (int)pp->domain, pp, color, ft, fi, lv, qtab,   \
                                      acc + c * 3 * (pp->width + 4), c, c + 1, rgb8);              \
    }

GLINT_DIFFUSE_KERNELS(fs, GLINT_PM_FS)
GLINT_DIFFUSE_KERNELS(jjn, GLINT_PM_JJN)
GLINT_DIFFUSE_KERNELS(stucki, GLINT_PM_STUCKI)
GLINT_DIFFUSE_KERNELS(sierra, GLINT_PM_SIERRA)
GLINT_DIFFUSE_KERNELS(atkinson, GLINT_PM_ATKINSON)
