/* output.cl: stage 3 without dithering: exposure and clamp, then the
 * stored byte through the packed table (glint_post.h, glint_post_pack:
 * host/post_lut.c's code table and qtab folded, one 32-bit entry per
 * bucket), which makes it equal a correctly rounded float64 evaluation of
 * the sRGB or pure-power curve for every float (NaN and negatives give 0).
 * The separate pass (per-pixel shading, glint_image_encode) takes 8 pixels
 * a work-item, one gather per channel: 4.7 -> 2.0 ms at 1080p on Zen 4
 * against the scalar one-pixel kernel with three dependent lookups
 * (docs/bench.md; where gathers are slow, measure it again). A Gouraud
 * frame skips this pass: the raster encodes each tile (glint_encode_tile,
 * the same 8-pixel code).
 *
 * Uses: glint_abi.h, glint_target.h, glint_post.h.
 */

/* glint_post_byte of 8 channel values: the same float product, compares
 * and entries, so the same bytes bit for bit; one 32-bit gather (x86:
 * vgatherdps) where the code table and qtab took three dependent ones. */
GLINT_INLINE glint_vi glint_post_byte8(__constant glint_gpu_post *pp,
                                       __global const uint *restrict packed, glint_vf u)
{
    glint_vf w = u * pp->scale;
    w = select((glint_vf)0.0f, w, w > 0.0f); /* glint_post_sat: NaN gives 0 */
    w = select((glint_vf)1.0f, w, w < 1.0f);
    const uint8 bits = as_uint8(w), low = (1u << pp->code_shift) - 1u;
    uint at[8];
    glint_lanes_u(as_int8(bits >> pp->code_shift), at);
    const uint8 e = as_uint8(glint_gather((__global const float *)packed, 0, 0, at));
    return as_int8(select(e >> 16, e >> 24, (bits & low) >= (e & 0xffffu)) & 0xffu);
}

/* glint_post_luma of 8 pixels: lane by lane the same products and sums. */
GLINT_INLINE glint_vf glint_post_luma8(glint_vf r, glint_vf g, glint_vf b)
{
    const glint_vf yr = 0.2126f * r, yg = 0.7152f * g, yb = 0.0722f * b;
    const glint_vf s = yr + yg;
    return s + yb;
}

/* The 24 bytes of 8 RGB pixels from o, 8-byte aligned (24 bytes a block
 * from the buffer's start): three 64-bit stores (PoCL's vstore8 of uchar
 * stores byte by byte). */
#if defined(__clang__) && defined(__has_builtin)
#if __has_builtin(__builtin_shufflevector)
#define GLINT_BYTE_SHUFFLE 1
#endif
#endif

GLINT_INLINE void glint_rgb8_store(__global uchar *restrict o, glint_vi vr, glint_vi vg,
                                   glint_vi vb)
{
    __global ulong *restrict d = (__global ulong *)o;
#ifdef GLINT_BYTE_SHUFFLE
    /* each pixel's bytes in one int, then the first three of each packed
     * (one constant byte shuffle; LLVM made a dozen unpacks of the three
     * uchar8 interleaves below) */
    typedef uchar glint_b32 __attribute__((ext_vector_type(32)));
    const glint_b32 px = __builtin_astype(vr | vg << 8 | vb << 16, glint_b32);
    const ulong4 q = __builtin_astype(__builtin_shufflevector(px, px, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12,
                                                              13, 14, 16, 17, 18, 20, 21, 22, 24,
                                                              25, 26, 28, 29, 30, 0, 0, 0, 0, 0, 0,
                                                              0, 0),
                                      ulong4);
    d[0] = q.s0, d[1] = q.s1, d[2] = q.s2;
#else
    const uchar8 r = convert_uchar8(vr), g = convert_uchar8(vg), b = convert_uchar8(vb);
    d[0] = as_ulong((uchar8)(r.s0, g.s0, b.s0, r.s1, g.s1, b.s1, r.s2, g.s2));
    d[1] = as_ulong((uchar8)(b.s2, r.s3, g.s3, b.s3, r.s4, g.s4, b.s4, r.s5));
    d[2] = as_ulong((uchar8)(g.s5, b.s5, r.s6, g.s6, b.s6, r.s7, g.s7, b.s7));
#endif
}

/* The stored bytes of the first n (1..8) of 8 pixels (the luminance's in
 * all three where grey), bg where on is not set, at o: three 64-bit stores
 * where all 8 are stored and o is 8-byte aligned, else byte by byte. */
GLINT_INLINE void glint_encode8(__constant glint_gpu_post *pp, __global const uint *restrict packed,
                                glint_vf cr, glint_vf cg, glint_vf cb, bool grey, glint_vi on,
                                int bg, __global uchar *restrict o, int n, bool aligned)
{
    /* lanes off: pixels no triangle drew, whose colour nothing wrote (it
     * must not steer the table's addresses: valgrind) */
    const glint_vf zero = 0.0f;
    cr = select(zero, cr, on), cg = select(zero, cg, on), cb = select(zero, cb, on);
    glint_vi r, g, b;
    if (grey) {
        r = g = b = glint_post_byte8(pp, packed, glint_post_luma8(cr, cg, cb));
    } else {
        r = glint_post_byte8(pp, packed, cr);
        g = glint_post_byte8(pp, packed, cg);
        b = glint_post_byte8(pp, packed, cb);
    }
    const glint_vi vbg = bg;
    r = select(vbg, r, on), g = select(vbg, g, on), b = select(vbg, b, on);
    if (n == 8 && aligned) {
        glint_rgb8_store(o, r, g, b);
        return;
    }
    int vr[8], vg[8], vb[8];
    vstore8(r, 0, vr), vstore8(g, 0, vg), vstore8(b, 0, vb);
    for (int k = 0; k < n; ++k)
        o[3 * k] = (uchar)vr[k], o[3 * k + 1] = (uchar)vg[k], o[3 * k + 2] = (uchar)vb[k];
}

/* The 8 pixels from 8 gid (the last work-item: those left). */
GLINT_INLINE void glint_encode_block(__constant glint_gpu_post *pp,
                                     __global const float *restrict color,
                                     __global const uint *restrict packed,
                                     __global uchar *restrict rgb8, bool grey)
{
    const uint p = 8 * get_global_id(0), plane = pp->plane;
    if (p >= plane)
        return;
    const int n = (int)min(8u, plane - p);
    const bool whole = n == 8;
    glint_encode8(pp, packed, glint_load8(color, p, whole, n),
                  glint_load8(color, plane + p, whole, n), glint_load8(color, 2 * plane + p, whole, n),
                  grey, (glint_vi)-1, 0, rgb8 + 3 * p, n, true);
}

__kernel void glint_encode(__constant glint_gpu_post *pp, __global const float *restrict color,
                           __global const uint *restrict packed, __global uchar *restrict rgb8)
{
    glint_encode_block(pp, color, packed, rgb8, false);
}

/* Grey: the Rec. 709 luminance, in all three channels. */
__kernel void glint_encode_grey(__constant glint_gpu_post *pp, __global const float *restrict color,
                                __global const uint *restrict packed, __global uchar *restrict rgb8)
{
    glint_encode_block(pp, color, packed, rgb8, true);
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
GLINT_INLINE void glint_encode_tile(__constant glint_gpu_post *pp,
                                    __global const uint *restrict packed,
                                    __global const float *restrict color,
                                    __global const float *restrict depth,
                                    __global uchar *restrict rgb8, int x0, int y0, int x1, int y1,
                                    uint width, bool drawn, bool masked)
{
    const uint plane = pp->plane;
    const bool grey = pp->grey != 0;
    const uchar bg = glint_post_byte(pp, packed, 0.0f);
    for (int y = y0; y <= y1; ++y) {
        const uint row = (uint)y * width;
        __global uchar *restrict o = rgb8 + 3 * (row + (uint)x0);
        if (!drawn) {
            for (int i = 0; i < 3 * (x1 - x0 + 1); ++i)
                o[i] = bg;
            continue;
        }
        /* 8 pixels at a time (their bytes stored whole where they start a
         * block of the image: every row where width is a multiple of 8).
         * The background: no triangle's depth, or with glass the cleared
         * colour, +0 (the code of 0: bg) */
        for (int x = x0; x <= x1; x += 8, o += 24) {
            const uint p = row + (uint)x;
            const int n = min(8, x1 - x + 1);
            const bool whole = n == 8;
            const glint_vf cr = glint_load8(color, p, whole, n),
                           cg = glint_load8(color, plane + p, whole, n),
                           cb = glint_load8(color, 2 * plane + p, whole, n);
            const glint_vi on = masked ? glint_load8(depth, p, whole, n) != 0.0f
                                       : (as_int8(cr) | as_int8(cg) | as_int8(cb)) != 0;
            glint_encode8(pp, packed, cr, cg, cb, grey, on, bg, o, n, (p & 7u) == 0);
        }
    }
}
