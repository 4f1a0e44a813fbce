/* glint_target.h: the one home of target quirks and of the lane helpers
 * every stage shares, so the model code (lighting.cl, raster.cl) reads the
 * same on every device. Included by each kernel program after glint_abi.h
 * (host/program.c lists every program's files in order).
 *
 * What is here and why:
 *  - explicit float8/int8 or float16/int16 lanes (glint_vf, glint_vi;
 *    GLINT_LANES): PoCL keeps explicit vectors as SIMD, but does not
 *    vectorize its work-item loop around a loop over lights or triangles;
 *  - movmskps by name on x86 with AVX (GLINT_X86_MOVMSK): LLVM lowers the
 *    portable OR tree of glint_any to a chain of extracts there;
 *  - vmaskmovps by name for the blocks at the image's right edge
 *    (GLINT_X86_MASKMOV): one masked load or store where the portable
 *    lane-by-lane loop was inlined at every access, which made the raster's
 *    work-group compile about a quarter longer;
 *  - no estimate instructions: 1/sqrt(x) and 1/x are the IEEE square root
 *    and division, correctly rounded on every device. The x86 estimates
 *    (rsqrtps, rcpps) differ between Intel and AMD, and one Newton step
 *    does not hide the difference (it left N.H at the mirror point 1 ulp
 *    below 1 on Skylake-SP: a huge exponent turned that into 6e-4), so
 *    they would make the image depend on the CPU.
 *
 * Uses: glint_abi.h.
 */
#ifndef GLINT_TARGET_H
#define GLINT_TARGET_H

/* A kernel's body, kept out of line: PoCL inlines a kernel into each of
 * the two launchers it makes for it (the work-group function and its
 * "fast" twin), so a body inlined into the kernel is optimized and compiled
 * three times over; out of line, once (the vertex kernel built in a third
 * of the time). The kernel itself only passes its arguments and global id
 * on. A body must hold no barrier, and kernels that PoCL vectorizes across
 * work-items (output.cl's) keep their code inline. */
#define GLINT_BODY static __attribute__((noinline))

/* GLINT_LANES: the points a vector of the lighting holds, 8 or 16. The
 * vertex program and per-pixel shading's shade program are built with the
 * render's width (host/program.h, glint__program_lanes); every other
 * program is built with 8 (the raster's pixel blocks are 8 wide). A lane's
 * arithmetic is the same at either width (the operations that mix lanes
 * are the blocks' bounds, which only skip exact zeros, and maxima over a
 * batch), so both give the same bits. GLINT_VN(f) names
 * f's overload of that width: GLINT_VN(vload) is vload8 or vload16. */
#ifndef GLINT_LANES
#define GLINT_LANES 8
#endif
#define GLINT_CAT_(a, b) a##b
#define GLINT_CAT(a, b) GLINT_CAT_(a, b)
#define GLINT_VN(f) GLINT_CAT(f, GLINT_LANES)
#if GLINT_LANES == 8
typedef float8 glint_vf;
typedef int8 glint_vi;
#elif GLINT_LANES == 16
typedef float16 glint_vf;
typedef int16 glint_vi;
#else
#error "GLINT_LANES is 8 or 16"
#endif

#if defined(__AVX__) && defined(__has_builtin)
#if __has_builtin(__builtin_ia32_movmskps256) /* the lanes' sign bits in one instruction */
#define GLINT_X86_MOVMSK 1
#endif
#if __has_builtin(__builtin_ia32_maskstoreps256) && __has_builtin(__builtin_ia32_maskloadps256)
#define GLINT_X86_MASKMOV 1 /* vmaskmovps: the lanes of a block past the image's edge */
#endif
#endif

/* 1/sqrt(x) and 1/x, correctly rounded (0 gives inf, as the callers
 * expect: they mask those lanes) */
GLINT_INLINE glint_vf glint_vrsqrt(glint_vf x) { return 1.0f / sqrt(x); }
GLINT_INLINE glint_vf glint_vrcp(glint_vf x) { return 1.0f / x; }

/* the 8 lanes' sign bits as a mask, lane k in bit k */
GLINT_INLINE uint glint_bits8(int8 m)
{
#ifdef GLINT_X86_MOVMSK
    return (uint)__builtin_ia32_movmskps256(as_float8(m));
#else
    const int8 bit = (int8)(1, 2, 4, 8, 16, 32, 64, 128) & (m >> 31);
    const int4 o4 = bit.lo | bit.hi;
    const int2 o2 = o4.lo | o4.hi;
    return (uint)(o2.x | o2.y);
#endif
}

/* the largest lane, NaN lanes left out (fmax; once per block) */
GLINT_INLINE float glint_hmax(glint_vf x)
{
#if GLINT_LANES == 16
    const float8 x8 = fmax(x.lo, x.hi);
#else
    const float8 x8 = x;
#endif
    const float4 a = fmax(x8.lo, x8.hi);
    const float2 b = fmax(a.lo, a.hi);
    return fmax(b.x, b.y);
}

/* the lowest set bit's index (x != 0) */
GLINT_INLINE uint glint_lowest(uint x) { return 31 - clz(x & (0u - x)); }

/* the highest set bit's index (x != 0) */
GLINT_INLINE uint glint_highest(uint x) { return 31 - clz(x); }

/* any of 8 lanes set (0 or -1 lanes): PoCL's any() tests the lanes one
 * branch at a time, so an OR tree the compiler lowers to a few vector ops,
 * or movmskps */
GLINT_INLINE bool glint_any8(int8 m)
{
#ifdef GLINT_X86_MOVMSK
    return glint_bits8(m) != 0;
#else
    const int4 a = m.lo | m.hi;
    const int2 b = a.lo | a.hi;
    return (b.x | b.y) < 0;
#endif
}

/* any of the GLINT_LANES lanes set */
GLINT_INLINE bool glint_any(glint_vi m)
{
#if GLINT_LANES == 16
    return glint_any8(m.lo | m.hi);
#else
    return glint_any8(m);
#endif
}

/* the GLINT_LANES lanes' sign bits as a mask, lane k in bit k */
GLINT_INLINE uint glint_bits(glint_vi m)
{
#if GLINT_LANES == 16
    return glint_bits8(m.lo) | glint_bits8(m.hi) << 8;
#else
    return glint_bits8(m);
#endif
}

/* 0, 1, ..., GLINT_LANES - 1 */
#if GLINT_LANES == 16
#define GLINT_IOTA ((glint_vi)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#else
#define GLINT_IOTA ((glint_vi)(0, 1, 2, 3, 4, 5, 6, 7))
#endif

/* The blocks' helpers, 8 lanes whatever GLINT_LANES (the raster's pixel
 * blocks are 8 wide), and after them their GLINT_LANES versions (the
 * per-pixel shading's blocks and the vertex stage's). */
/* The 8 lanes of an int8, as an array (the indices of a gather). */
GLINT_INLINE void glint_lanes_u(int8 v, uint out[8])
{
    out[0] = (uint)v.s0, out[1] = (uint)v.s1, out[2] = (uint)v.s2, out[3] = (uint)v.s3;
    out[4] = (uint)v.s4, out[5] = (uint)v.s5, out[6] = (uint)v.s6, out[7] = (uint)v.s7;
}

/* Lane k of the 8 values of field f at the elements vi (one per lane) of a
 * SoA buffer with stride st. Every vi[k] is below 2^31 (a vertex index is
 * below GLINT_MAX_VERTICES; the host keeps the shadow maps' texels below
 * it too): as int, its sign extension is the hardware gather's own, so
 * x86 gathers 8 lanes with 32-bit indices in one instruction (unsigned,
 * each index was widened to 64 bits and the gather took two). */
GLINT_INLINE float8 glint_gather(__global const float *restrict v, uint f, uint st,
                                   const uint *vi)
{
    __global const float *restrict b = v + (size_t)(f * st);
    return (float8)(b[(int)vi[0]], b[(int)vi[1]], b[(int)vi[2]], b[(int)vi[3]], b[(int)vi[4]],
                      b[(int)vi[5]], b[(int)vi[6]], b[(int)vi[7]]);
}

/* Stores v into the 8 pixels from p where mask is set (old holds their
 * current values). A block inside the image is one vector store; a block
 * reaching past the right edge (width not a multiple of 8) stores lane by
 * lane, since the pixels past the edge belong to another tile's row. */
GLINT_INLINE void glint_store8(__global float *restrict dst, uint p, float8 old, float8 v,
                               int8 mask, bool whole)
{
    const float8 out = select(old, v, mask);
    if (whole) {
        vstore8(out, 0, dst + p);
        return;
    }
#ifdef GLINT_X86_MASKMOV
    __builtin_ia32_maskstoreps256((__global float8 *)(dst + p), mask, out);
#else
    const float o[8] = {out.s0, out.s1, out.s2, out.s3, out.s4, out.s5, out.s6, out.s7};
    const int m[8] = {mask.s0, mask.s1, mask.s2, mask.s3, mask.s4, mask.s5, mask.s6, mask.s7};
    for (int k = 0; k < 8; ++k)
        if (m[k])
            dst[p + k] = o[k];
#endif
}

/* The 8 floats from p, or the first n of them (the rest 0) where the block
 * is not whole. */
GLINT_INLINE float8 glint_load8(__global const float *restrict src, uint p, bool whole, int n)
{
    if (whole)
        return vload8(0, src + p);
#ifdef GLINT_X86_MASKMOV
    return __builtin_ia32_maskloadps256((__global const float8 *)(src + p),
                                        (int8)(0, 1, 2, 3, 4, 5, 6, 7) < n);
#endif
    float v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int k = 0; k < n; ++k)
        v[k] = src[p + k];
    return (float8)(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]);
}

/* The GLINT_LANES versions of the 8-lane helpers above: the same loads and
 * stores, two halves at 16 lanes. */
#if GLINT_LANES == 16
GLINT_INLINE void glint_lanes_v(glint_vi v, uint out[GLINT_LANES])
{
    glint_lanes_u(v.lo, out);
    glint_lanes_u(v.hi, out + 8);
}

GLINT_INLINE glint_vf glint_gatherv(__global const float *restrict v, uint f, uint st,
                                    const uint *vi)
{
    return (glint_vf)(glint_gather(v, f, st, vi), glint_gather(v, f, st, vi + 8));
}

GLINT_INLINE glint_vf glint_loadv(__global const float *restrict src, uint p, bool whole, int n)
{
    if (whole)
        return vload16(0, src + p);
    const float8 lo = glint_load8(src, p, n >= 8, min(n, 8));
    return (glint_vf)(lo, n > 8 ? glint_load8(src, p + 8, false, n - 8) : (float8)0.0f);
}

GLINT_INLINE void glint_storev(__global float *restrict dst, uint p, glint_vf old, glint_vf v,
                               glint_vi mask, bool whole)
{
    if (whole) {
        vstore16(select(old, v, mask), 0, dst + p);
        return;
    }
    glint_store8(dst, p, old.lo, v.lo, mask.lo, false);
    if (glint_any8(mask.hi)) /* (a half past the image's end has no lane set) */
        glint_store8(dst, p + 8, old.hi, v.hi, mask.hi, false);
}
#else
#define glint_lanes_v glint_lanes_u
#define glint_gatherv glint_gather
#define glint_loadv glint_load8
#define glint_storev glint_store8
#endif

/* glint_gatherv where uni says every lane names the same element vi[0]:
 * one load, broadcast (a block inside one triangle or one material, the
 * common case, costs no gather). */
GLINT_INLINE glint_vf glint_gatherv_u(__global const float *restrict v, uint f, uint st,
                                      const uint *vi, bool uni)
{
    return uni ? (glint_vf)v[f * st + vi[0]] : glint_gatherv(v, f, st, vi);
}

#endif
