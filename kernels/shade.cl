/* shade.cl: per-pixel shading (GLINT_SHADING_PHONG), after the raster pass
 * left a visibility buffer: plane 0 the triangle index (bit 31: back
 * facing) as float bits, planes 1 and 2 its perspective-correct
 * barycentrics l1, l2 (l0 = 1 - l1 - l2); depth 0 marks the background.
 * Each work-item shades GLINT_LANES (8 or 16) consecutive pixels once each, whatever the
 * overdraw (glint_shade_lanes: the position, normal (renormalized) and kd
 * are interpolated from the triangle's world-space vertices, and the model
 * is the same glint_light8 the vertex stage uses). The result replaces the
 * buffer.
 *
 * Uses: glint_abi.h, glint_target.h, lighting.cl, shadow.cl.
 */

/* This file's own arithmetic (the interpolation) is not contracted to FMA,
 * as the raster's is not; the model (lighting.cl, above) is the vertex
 * stage's, contracted alike in both. */
#pragma OPENCL FP_CONTRACT OFF

/* Work-item gid's block of GLINT_LANES pixels: its first pixel *p, whether
 * it is whole (else its *n pixels reach the image's end) and its covered
 * lanes; false where it has none. */
GLINT_INLINE bool glint_block(__constant glint_gpu_view *view, __global const float *restrict depth,
                              uint gid, uint *p, bool *whole, int *n, glint_vi *covered)
{
    const uint plane = view->width * view->height;
    *p = GLINT_LANES * gid;
    if (*p >= plane)
        return false;
    *whole = *p + GLINT_LANES <= plane;
    *n = *whole ? GLINT_LANES : (int)(plane - *p);
    *covered = glint_loadv(depth, *p, *whole, *n) > 0.0f;
    return glint_any(*covered);
}

/* The three vertices of each lane's triangle (ids: triangle index | bit
 * 31); a lane outside covered takes the first covered lane's. True where
 * every lane has the same triangle (then glint_gatherv_u loads once). */
GLINT_INLINE bool glint_lane_vertices(__global const uint *restrict idx, glint_vi ids,
                                      glint_vi covered, uint v[3][GLINT_LANES])
{
    uint id[GLINT_LANES], cov[GLINT_LANES];
    glint_lanes_v(ids, id), glint_lanes_v(covered, cov);
    uint t0 = 0;
    for (int k = 0; k < GLINT_LANES; ++k)
        if (cov[k]) {
            t0 = id[k] & GLINT_VIS_INDEX;
            break;
        }
    uint t[GLINT_LANES];
    bool uni = true;
    for (int k = 0; k < GLINT_LANES; ++k) {
        t[k] = cov[k] ? id[k] & GLINT_VIS_INDEX : t0;
        uni = uni && t[k] == t0;
    }
    for (int c = 0; c < 3; ++c) {
        if (uni) {
            const uint vc = idx[3 * t0 + c];
            for (int k = 0; k < GLINT_LANES; ++k)
                v[c][k] = vc;
        } else {
            for (int k = 0; k < GLINT_LANES; ++k)
                v[c][k] = idx[3 * t[k] + c];
        }
    }
    return uni;
}

/* Which lights glint_shade_lanes sums: all (and the ambient term); the
 * casting lights alone, without the ambient term (what a Gouraud frame adds
 * per pixel to its vertex colours: glint_shadow_add); or all but the
 * casting lights (what the vertex colours hold: glint_adaptive's truth). */
#define GLINT_PART_ALL 0
#define GLINT_PART_CASTING 1
#define GLINT_PART_OTHERS 2

/* The model at GLINT_LANES visibility-buffer entries (ids: triangle index | bit
 * 31 back facing; l1, l2 its perspective-correct barycentrics) in the lanes
 * of covered: the position, normal (renormalized) and kd interpolated from
 * the triangle's world-space vertices, lit by glint_light8 and the casting
 * lights (GLINT_SHADOWS), as part says. The shade pass, the raster's
 * per-pixel transparency (kernels/raster.cl, glint_peel_tile) and adaptive
 * shading all light their fragments here. */
GLINT_INLINE void glint_shade_lanes(__constant glint_gpu_view *view,
                                    __global const uint *restrict idx,
                                    __global const float *restrict vin,
                                    __global const uint *restrict vmat,
                                    __global const glint_gpu_material *restrict materials,
                                    __global const glint_gpu_light8 *restrict lights,
                                    GLINT_SHADOW_PARAMS, glint_vi ids, glint_vf l1, glint_vf l2,
                                    glint_vi covered, const int part, glint_vf *r,
                                    glint_vf *g, glint_vf *b)
{
    /* the lanes outside covered read planes nothing wrote (the background,
     * an empty slot): zeros there, so that no value of theirs, defined or
     * not, steers a branch or an address of the block's (valgrind) */
    ids = select((glint_vi)0, ids, covered);
    l1 = select((glint_vf)0.0f, l1, covered), l2 = select((glint_vf)0.0f, l2, covered);
    const glint_vf l0 = 1.0f - l1 - l2;
    const glint_vi back = select((glint_vi)0, (glint_vi)-1, ids < 0); /* bit 31 */
    uint v[3][GLINT_LANES];
    const bool uni = glint_lane_vertices(idx, ids, covered, v);
    const uint *v0 = v[0], *v1 = v[1], *v2 = v[2];
    const uint st = view->vertex_stride;
#define GLINT_LERP(f) \
    (l0 * glint_gatherv_u(vin, f, st, v0, uni) + l1 * glint_gatherv_u(vin, f, st, v1, uni) + \
     l2 * glint_gatherv_u(vin, f, st, v2, uni))
    const glint_vf px = GLINT_LERP(GLINT_VIN_PX), py = GLINT_LERP(GLINT_VIN_PY),
                   pz = GLINT_LERP(GLINT_VIN_PZ);
    glint_vf nx = GLINT_LERP(GLINT_VIN_NX), ny = GLINT_LERP(GLINT_VIN_NY),
             nz = GLINT_LERP(GLINT_VIN_NZ);
    const glint_vf kdr = GLINT_LERP(GLINT_VIN_KDR), kdg = GLINT_LERP(GLINT_VIN_KDG),
                   kdb = GLINT_LERP(GLINT_VIN_KDB);
#undef GLINT_LERP
    const glint_vf nl = sqrt(nx * nx + ny * ny + nz * nz);
    const glint_vf ninv = select((glint_vf)0.0f, 1.0f / nl, nl > 0.0f);
    nx *= ninv, ny *= ninv, nz *= ninv;
    glint_vmaterial vm; /* materials are per primitive: vertex 0's */
    glint_vi two_sided;
    uint mi[GLINT_LANES];
    for (int k = 0; k < GLINT_LANES; ++k)
        mi[k] = vmat[v0[k]];
    glint_load_vmaterial(materials, mi, &vm, &two_sided);
    /* two-sided: a back-facing triangle is lit with the flipped normal */
    const glint_vi flip = back & two_sided;
    nx = select(nx, -nx, flip), ny = select(ny, -ny, flip), nz = select(nz, -nz, flip);
    glint_vpoint pt;
    glint_vpoint_init(view, px, py, pz, nx, ny, nz, kdr, kdg, kdb, &vm, &pt);
    glint_vsum sum;
    if (part == GLINT_PART_CASTING)
        glint_vsum_zero(&sum);
    else
        glint_light8(view, &pt, &sum, lights);
#if GLINT_SHADOWS /* the casting lights, each weighted by its visibility */
    if (part != GLINT_PART_OTHERS)
        glint_shadow_lights(view, &pt, px, py, pz, nx, ny, nz, covered, casters, shadows, maps,
                            &sum);
#else
    (void)casters, (void)shadows, (void)maps;
#endif
    glint_vfinish_part(view, &pt, &sum, part != GLINT_PART_CASTING, r, g, b);
}

/* Perspective-correct barycentrics l1, l2 of the pixel centres at NDC
 * (X, Y) in the triangles of ids, from their camera clip-space vertices
 * (the vertex stage's output): the point is sum_k l_k C_k with
 * (X, Y, 1) (sum_k l_k w_k) = M l, M's columns C_k = (x_k, y_k, w_k), so l
 * is M^-1 (X, Y, 1) = (C_1 x C_2, C_2 x C_0, C_0 x C_1) . (X, Y, 1) over
 * its sum (homogeneous: valid across w = 0, for what the raster drew);
 * *back: the lanes whose triangle faces away (the setup's determinant). */
GLINT_INLINE void glint_clip_bary(__global const uint *restrict idx,
                                  __global const float *restrict vout, uint st, glint_vi ids,
                                  glint_vi covered, glint_vf X, glint_vf Y, glint_vf *l1,
                                  glint_vf *l2, glint_vi *back)
{
    uint v[3][GLINT_LANES];
    const bool uni = glint_lane_vertices(idx, ids, covered, v);
    glint_vf x[3], y[3], w[3];
    for (int c = 0; c < 3; ++c) {
        x[c] = glint_gatherv_u(vout, GLINT_VOUT_CX, st, v[c], uni);
        y[c] = glint_gatherv_u(vout, GLINT_VOUT_CY, st, v[c], uni);
        w[c] = glint_gatherv_u(vout, GLINT_VOUT_CW, st, v[c], uni);
    }
    glint_vf b[3];
    for (int c = 0; c < 3; ++c) {
        const int i = (c + 1) % 3, j = (c + 2) % 3;
        b[c] = (y[i] * w[j] - w[i] * y[j]) * X + (w[i] * x[j] - x[i] * w[j]) * Y +
               (x[i] * y[j] - y[i] * x[j]);
    }
    const glint_vf sum = b[0] + b[1] + b[2];
    const glint_vf inv = select((glint_vf)0.0f, 1.0f / sum, sum != 0.0f);
    *l1 = b[1] * inv, *l2 = b[2] * inv;
    const glint_vf det = x[0] * (y[1] * w[2] - y[2] * w[1]) - x[1] * (y[0] * w[2] - y[2] * w[0]) +
                         x[2] * (y[0] * w[1] - y[1] * w[0]);
    *back = det < 0.0f;
}

/* The NDC x, y of the centres of the GLINT_LANES pixels from p (the
 * image's width and height). */
GLINT_INLINE void glint_pixel_ndc(uint p, uint width, uint height, glint_vf *X, glint_vf *Y)
{
    const glint_vi pi = (int)p + GLINT_IOTA;
    *X = (GLINT_VN(convert_float)(pi % (int)width) + 0.5f) / (float)width * 2.0f - 1.0f;
    *Y = 1.0f - (GLINT_VN(convert_float)(pi / (int)width) + 0.5f) / (float)height * 2.0f;
}

#ifndef GLINT_ADAPTIVE
#define GLINT_ADAPTIVE 0 /* adaptive shading: some triangles are lit per pixel */
#endif

/* The raster tile holding pixel p (row-major pixel index). */
GLINT_INLINE uint glint_tile_of(__constant glint_gpu_view *view, uint p)
{
    return (p / view->width / GLINT_TILE) * view->tiles_x + (p % view->width) / GLINT_TILE;
}

/* The per-pixel work of a Gouraud frame (the raster recorded each pixel's
 * triangle in the colour image's fourth plane: GLINT_SHADOW_VIS or
 * GLINT_ADAPTIVE there), GLINT_LANES pixels per work-item: a pixel of a triangle
 * glint_adaptive chose (GLINT_TF_PIXEL in its setup record) is lit per
 * pixel, its colour replaced (counted per tile after the GLINT_AD_COUNTS
 * counters: the host sums them into GLINT_AD_PIX_PIXEL); at every other
 * covered pixel the casting lights, lit per pixel and weighted by their
 * visibility, are added to the vertex colour (which holds the other
 * lights). Without casting lights a block in a tile glint_adaptive did not
 * flag returns at once. */
GLINT_BODY void glint_pixel_body(__constant glint_gpu_view *view,
                                 __global const uint *restrict idx,
                                 __global const float *restrict vin,
                                 __global const uint *restrict vmat,
                                 __global const glint_gpu_material *restrict materials,
                                 __global const float *restrict vout,
                                 __global const glint_gpu_light8 *restrict lights,
                                 GLINT_SHADOW_PARAMS, __global float *restrict color,
                                 __global const float *restrict depth,
                                 __global const uchar *restrict tile_flags,
                                 __global const int *restrict tri, __global uint *restrict counts,
                                 uint gid)
{
#if GLINT_SHADOWS || GLINT_ADAPTIVE
    const uint width = view->width, plane = width * view->height;
#if GLINT_ADAPTIVE && !GLINT_SHADOWS
    { /* the tiles of the block's first and last pixels (a block spans at most two rows) */
        const uint p0 = GLINT_LANES * gid, p1 = min(p0 + GLINT_LANES - 1, plane - 1);
        if (p0 >= plane)
            return;
        if (!tile_flags[glint_tile_of(view, p0)] && !tile_flags[glint_tile_of(view, p1)])
            return;
    }
#else
    (void)tile_flags;
#endif
    uint p;
    bool whole;
    int n;
    glint_vi covered;
    if (!glint_block(view, depth, gid, &p, &whole, &n, &covered))
        return;
    /* the triangle ids: the colour image's fourth plane (the raster's) */
    const glint_vi ids = GLINT_VN(as_int)(glint_loadv(color, 3 * plane + p, whole, n));
#if GLINT_ADAPTIVE /* the lanes whose triangle glint_adaptive chose */
    glint_vi pix;
    {
        int id[GLINT_LANES], cov[GLINT_LANES], px[GLINT_LANES];
        GLINT_VN(vstore)(ids, 0, id), GLINT_VN(vstore)(covered, 0, cov);
        const uint ts = view->tri_stride;
        for (int k = 0; k < GLINT_LANES; ++k)
            px[k] = cov[k] && (tri[GLINT_T_FLAGS * ts + ((uint)id[k] & GLINT_VIS_INDEX)] &
                               (int)GLINT_TF_PIXEL)
                        ? -1
                        : 0;
        pix = GLINT_VN(vload)(0, px);
        const uint np = popcount(glint_bits(pix));
        if (np) /* one counter per tile: the blocks running at once rarely share one */
            atomic_add(&counts[GLINT_AD_COUNTS + glint_tile_of(view, p)], np);
    }
#else
    const glint_vi pix = 0;
    (void)tri, (void)counts;
#endif
#if !GLINT_SHADOWS
    if (!glint_any(pix))
        return;
#endif
    glint_vf X, Y, l1, l2, r, g, b;
    glint_vi back;
    glint_pixel_ndc(p, width, view->height, &X, &Y);
    glint_clip_bary(idx, vout, view->vertex_stride, ids, covered, X, Y, &l1, &l2, &back);
    (void)back; /* the id's bit 31 has it (glint_vis_id) */
    glint_vf c[3] = {0.0f, 0.0f, 0.0f};
#if GLINT_SHADOWS
    const glint_vi add = covered & ~pix;
    if (glint_any(add)) {
        glint_shade_lanes(view, idx, vin, vmat, materials, casters, casters, shadows, maps, ids,
                          l1, l2, add, GLINT_PART_CASTING, &r, &g, &b);
        c[0] = r, c[1] = g, c[2] = b;
    }
#endif
    if (glint_any(pix)) {
        glint_shade_lanes(view, idx, vin, vmat, materials, lights, casters, shadows, maps, ids,
                          l1, l2, pix, GLINT_PART_ALL, &r, &g, &b);
        c[0] = select(c[0], r, pix), c[1] = select(c[1], g, pix), c[2] = select(c[2], b, pix);
    }
    for (int k = 0; k < 3; ++k) {
        const glint_vf old = glint_loadv(color, k * plane + p, whole, n);
        glint_storev(color, k * plane + p, old, select(old + c[k], c[k], pix), covered, whole);
    }
#else
    (void)view, (void)idx, (void)vin, (void)vmat, (void)materials, (void)vout, (void)lights;
    (void)casters, (void)shadows, (void)maps, (void)color, (void)depth, (void)tile_flags;
    (void)tri, (void)counts, (void)gid;
#endif
}

__kernel void glint_shadow_add(__constant glint_gpu_view *view, __global const uint *restrict idx,
                               __global const float *restrict vin,
                               __global const uint *restrict vmat,
                               __global const glint_gpu_material *restrict materials,
                               __global const float *restrict vout,
                               __global const glint_gpu_light8 *restrict lights,
                               GLINT_SHADOW_PARAMS, __global float *restrict color,
                               __global const float *restrict depth,
                               __global const uchar *restrict tile_flags,
                               __global const int *restrict tri, __global uint *restrict counts)
{
    glint_pixel_body(view, idx, vin, vmat, materials, vout, lights, casters, shadows, maps, color,
                     depth, tile_flags, tri, counts, get_global_id(0));
}

#ifndef GLINT_SHADE_PASS
#define GLINT_SHADE_PASS 1 /* glint_shade is used (per-pixel shading): else an empty kernel */
#endif
#if GLINT_SHADE_PASS
GLINT_BODY void glint_shade_body(__constant glint_gpu_view *view,
                                 __global const uint *restrict idx,
                                 __global const float *restrict vin,
                                 __global const uint *restrict vmat,
                                 __global const glint_gpu_material *restrict materials,
                                 __global const glint_gpu_light8 *restrict lights,
                                 GLINT_SHADOW_PARAMS, __global float *restrict color,
                                 __global const float *restrict depth, uint gid)
{
    const uint plane = view->width * view->height;
    uint p;
    bool whole;
    int n;
    glint_vi covered;
    if (!glint_block(view, depth, gid, &p, &whole, &n, &covered))
        return;
    glint_vf r, g, b;
    glint_shade_lanes(view, idx, vin, vmat, materials, lights, casters, shadows, maps,
                      GLINT_VN(as_int)(glint_loadv(color, p, whole, n)),
                      glint_loadv(color, plane + p, whole, n),
                      glint_loadv(color, 2 * plane + p, whole, n), covered, GLINT_PART_ALL, &r,
                      &g, &b);
    const glint_vf zero = 0.0f;
    glint_storev(color, p, zero, r, covered, whole);
    glint_storev(color, plane + p, zero, g, covered, whole);
    glint_storev(color, 2 * plane + p, zero, b, covered, whole);
}

#endif

__kernel void glint_shade(__constant glint_gpu_view *view, __global const uint *restrict idx,
                          __global const float *restrict vin, __global const uint *restrict vmat,
                          __global const glint_gpu_material *restrict materials,
                          __global const glint_gpu_light8 *restrict lights,
                          GLINT_SHADOW_PARAMS, __global float *restrict color,
                          __global const float *restrict depth)
{
#if GLINT_SHADE_PASS
    glint_shade_body(view, idx, vin, vmat, materials, lights, casters, shadows, maps, color, depth,
                     get_global_id(0));
#else
    (void)view, (void)idx, (void)vin, (void)vmat, (void)materials, (void)lights, (void)casters;
    (void)shadows, (void)maps, (void)color, (void)depth;
#endif
}

#if GLINT_ADAPTIVE
#define GLINT_AD_SAMPLES 20 /* the estimator's samples per triangle: 4 fixed, 16 peaks */
#ifndef GLINT_AD_PAIRS
#define GLINT_AD_PAIRS 1 /* 0 (tests): every triangle sampled alone */
#endif

GLINT_INLINE float glint_dot3(const float *a, const float *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

GLINT_INLINE void glint_unit3(float *a)
{
    const float l = sqrt(glint_dot3(a, a));
    const float il = l > 0.0f ? 1.0f / l : 0.0f;
    a[0] *= il, a[1] *= il, a[2] *= il;
}

/* The largest error, in output steps after the display transfer, of the
 * vertex colours' interpolation against the model at the GLINT_LANES points
 * (l1, l2) of a batch: the lanes below split are points of the triangle
 * with colours ca (its three vertices' colours in the order of idx, as the
 * setup read them), the others of the one with colours cb (ids: each
 * lane's visibility id); *wa and *wb get the largest over each part (INF
 * where a lane of it is NaN). Transfer E(sat(scale I)), E sRGB where
 * inv_gamma is 0, else x^inv_gamma; top steps to 1. */
GLINT_INLINE void glint_adaptive_batch(__constant glint_gpu_view *view,
                                       __global const uint *restrict idx,
                                       __global const float *restrict vin,
                                       __global const uint *restrict vmat,
                                       __global const glint_gpu_material *restrict materials,
                                       __global const glint_gpu_light8 *restrict lights,
                                       GLINT_SHADOW_PARAMS, glint_vi ids, const float *ca,
                                       const float *cb, int split, const float *l1,
                                       const float *l2, float scale, float inv_gamma, float top,
                                       float *wa, float *wb)
{
    const glint_vf b1 = GLINT_VN(vload)(0, l1), b2 = GLINT_VN(vload)(0, l2), b0 = 1.0f - b1 - b2;
    glint_vf I[3];
    glint_shade_lanes(view, idx, vin, vmat, materials, lights, casters, shadows, maps, ids, b1, b2,
                      (glint_vi)-1, GLINT_PART_OTHERS, &I[0], &I[1], &I[2]);
    const glint_vi second = GLINT_IOTA >= split;
    glint_vf worst = 0.0f;
    for (int k = 0; k < 3; ++k) {
        const glint_vf c0 = select((glint_vf)ca[k], (glint_vf)cb[k], second);
        const glint_vf c1 = select((glint_vf)ca[3 + k], (glint_vf)cb[3 + k], second);
        const glint_vf c2 = select((glint_vf)ca[6 + k], (glint_vf)cb[6 + k], second);
        const glint_vf g = b0 * c0 + b1 * c1 + b2 * c2;
        const glint_vf x[2] = {clamp(I[k] * scale, 0.0f, 1.0f), clamp(g * scale, 0.0f, 1.0f)};
        glint_vf e[2];
        for (int j = 0; j < 2; ++j) { /* lighting.cl's pow (x <= 0 masked) */
            const glint_vf pw = glint_vpow(x[j], (glint_vf)(inv_gamma > 0.0f ? inv_gamma
                                                                               : 1.0f / 2.4f));
            e[j] = inv_gamma > 0.0f
                       ? select((glint_vf)0.0f, pw, x[j] > 0.0f)
                       : select(1.055f * pw - 0.055f, 12.92f * x[j], x[j] <= 0.0031308f);
        }
        worst = glint_vmax(worst, fabs(e[0] - e[1]));
    }
    /* each part's largest lane (fmax leaves NaN out; a NaN lane sends it per pixel) */
    const glint_vi nan = isnan(worst);
    *wa = glint_any(nan & ~second) ? INFINITY : glint_hmax(select(worst, 0.0f, second)) * top;
    *wb = glint_any(nan & second) ? INFINITY : glint_hmax(select(0.0f, worst, second)) * top;
}

#endif

#if GLINT_ADAPTIVE
/* One triangle of glint_adaptive: judged (seen, opaque, not empty), and
 * then pixel (decided per pixel before any sample: clipped, too many peaks)
 * or its samples (s1, s2: barycentrics 1 and 2; ns of them) and vertex
 * colours c, in the order of idx (its record may hold them reordered): the
 * back side's where the raster lights two sides. */
typedef struct glint_ad_tri {
    float s1[GLINT_AD_SAMPLES], s2[GLINT_AD_SAMPLES], c[9];
    uint t, flags;
    int ns;
    bool judged, pixel, back;
} glint_ad_tri;

GLINT_INLINE void glint_ad_prepare(__constant glint_gpu_view *view,
                                   __global const uint *restrict idx,
                                   __global const float *restrict vin,
                                   __global const uint *restrict vmat,
                                   __global const glint_gpu_material *restrict materials,
                                   __global const glint_gpu_light8 *restrict lights,
                                   __global const float *restrict vout,
                                   __global const int *restrict tri,
                                   __global const float *restrict tkt,
                                   __global uint *restrict counts,
                                   __global const uchar *restrict seen, uint transparent,
                                   uint two_sided, uint t, glint_ad_tri *out)
{
    out->judged = false;
    if (t >= view->num_triangles)
        return;
    const uint ts = view->tri_stride;
    const uint flags = (uint)tri[GLINT_T_FLAGS * ts + t];
    if (flags == GLINT_TF_EMPTY || !seen[t] || (transparent && tkt[t] > 0.0f))
        return;
    atomic_inc(&counts[GLINT_AD_TRI]);
    out->judged = true, out->t = t, out->flags = flags, out->ns = 0;
    bool pixel = (flags & GLINT_TF_DIRECT) == 0; /* clipped: per pixel */
    if (!pixel) {
        const bool back = (flags & GLINT_TF_BACK) != 0;
        const uint st = view->vertex_stride;
        float P[3][3], N[3][3];
        for (int k = 0; k < 3; ++k) {
            const uint v = idx[3 * t + k];
            for (int i = 0; i < 3; ++i)
                P[k][i] = vin[(GLINT_VIN_PX + i) * st + v], N[k][i] = vin[(GLINT_VIN_NX + i) * st + v];
            glint_unit3(N[k]);
        }
        const bool flip = back && materials[vmat[idx[3 * t]]].double_sided;
        float Pc[3], Nc[3];
        for (int i = 0; i < 3; ++i) {
            if (flip)
                N[0][i] = -N[0][i], N[1][i] = -N[1][i], N[2][i] = -N[2][i];
            Pc[i] = (P[0][i] + P[1][i] + P[2][i]) * (1.0f / 3.0f);
            Nc[i] = N[0][i] + N[1][i] + N[2][i];
        }
        glint_unit3(Nc);
        /* cofactors of [N0 N1 N2]: x = M^-1 H is (H.(N1 x N2), H.(N2 x N0), H.(N0 x N1)) / det */
        float cx[3][3];
        for (int k = 0; k < 3; ++k) {
            const float *a = N[(k + 1) % 3], *b = N[(k + 2) % 3];
            cx[k][0] = a[1] * b[2] - a[2] * b[1];
            cx[k][1] = a[2] * b[0] - a[0] * b[2];
            cx[k][2] = a[0] * b[1] - a[1] * b[0];
        }
        const float det = glint_dot3(N[0], cx[0]);
        const bool curved = fabs(det) > 1e-6f;
        float E[3];
#if GLINT_INFINITE_VIEWER
        const bool vfin = false;
        for (int i = 0; i < 3; ++i)
            E[i] = view->to_viewer[i];
#else
        const bool vfin = true;
        for (int i = 0; i < 3; ++i)
            E[i] = view->eye[i];
#endif
        /* the viewer's direction at the centroid (one for all lights) */
        float v[3];
        for (int i = 0; i < 3; ++i)
            v[i] = vfin ? E[i] - Pc[i] : E[i];
        glint_unit3(v);
        /* the plane's barycentrics: the Gram matrix of the edges */
        float e1[3], e2[3];
        for (int i = 0; i < 3; ++i)
            e1[i] = P[1][i] - P[0][i], e2[i] = P[2][i] - P[0][i];
        const float d11 = glint_dot3(e1, e1), d12 = glint_dot3(e1, e2), d22 = glint_dot3(e2, e2);
        const float gden = d11 * d22 - d12 * d12, pcn = glint_dot3(Pc, Nc);
        const float de = vfin ? glint_dot3(E, Nc) - pcn : 0.0f, vn = glint_dot3(v, Nc);
        float *s1 = out->s1, *s2 = out->s2;
        s1[0] = 0.5f, s2[0] = 0.0f, s1[1] = 0.5f, s2[1] = 0.5f; /* edge midpoints */
        s1[2] = 0.0f, s2[2] = 0.5f, s1[3] = s2[3] = 1.0f / 3.0f; /* and the centroid */
        int ns = 4;
        for (uint g = 0; g < view->num_light_groups && !pixel; ++g) {
            /* the 8 lights of group g at once: where each one's lobe peaks */
            __global const glint_gpu_light8 *L = &lights[g];
            const glint_li live = vload8(0, (__global const int *)L->live) != 0;
            const glint_li lfin =
                vload8(0, (__global const int *)L->type) != (int)GLINT_L_DIRECTIONAL;
            const glint_lf lx = vload8(0, L->px), ly = vload8(0, L->py), lz = vload8(0, L->pz);
            glint_lf dx = select(lx, lx - Pc[0], lfin), dy = select(ly, ly - Pc[1], lfin),
                     dz = select(lz, lz - Pc[2], lfin);
            glint_lf il = glint_lrsqrt(dx * dx + dy * dy + dz * dz);
            dx *= il, dy *= il, dz *= il; /* L, unit */
            glint_lf hx = dx + v[0], hy = dy + v[1], hz = dz + v[2];
            const glint_lf ih = glint_lrsqrt(hx * hx + hy * hy + hz * hz);
            hx *= ih, hy *= ih, hz *= ih;
            glint_lf b1, b2;
            glint_li in;
            if (curved) { /* the interpolated normal along H */
                const glint_lf x0 = hx * cx[0][0] + hy * cx[0][1] + hz * cx[0][2];
                const glint_lf x1 = hx * cx[1][0] + hy * cx[1][1] + hz * cx[1][2];
                const glint_lf x2 = hx * cx[2][0] + hy * cx[2][1] + hz * cx[2][2];
                const glint_lf sum = x0 + x1 + x2, is = 1.0f / sum;
                b1 = x1 * is, b2 = x2 * is;
                in = (sum * det > 0.0f) & (x0 * is >= 0.0f) & (b1 >= 0.0f) & (b2 >= 0.0f);
            } else { /* the mirror point of the light and the viewer in the plane */
                const glint_lf dl = lx * Nc[0] + ly * Nc[1] + lz * Nc[2] - pcn; /* finite lights */
                const glint_lf ln = dx * Nc[0] + dy * Nc[1] + dz * Nc[2];
                glint_lf qx, qy, qz;
                glint_li ok;
                if (vfin) {
                    /* a finite light: towards the eye reflected in the plane; a
                     * directional one: back from the eye along L reflected */
                    const glint_lf t = dl / (dl + de), u = de / ln;
                    const float erx = E[0] - 2.0f * de * Nc[0], ery = E[1] - 2.0f * de * Nc[1],
                                erz = E[2] - 2.0f * de * Nc[2];
                    qx = select(E[0] - (2.0f * ln * Nc[0] - dx) * u, lx + (erx - lx) * t, lfin);
                    qy = select(E[1] - (2.0f * ln * Nc[1] - dy) * u, ly + (ery - ly) * t, lfin);
                    qz = select(E[2] - (2.0f * ln * Nc[2] - dz) * u, lz + (erz - lz) * t, lfin);
                    ok = (de > 0.0f) & select(ln > 0.0f, dl > 0.0f, lfin);
                } else { /* the viewer at infinity: back from a finite light along V reflected */
                    const glint_lf u = dl / vn;
                    qx = lx - (2.0f * vn * Nc[0] - v[0]) * u;
                    qy = ly - (2.0f * vn * Nc[1] - v[1]) * u;
                    qz = lz - (2.0f * vn * Nc[2] - v[2]) * u;
                    ok = lfin & (dl > 0.0f) & (vn > 0.0f);
                }
                const glint_lf rx = qx - P[0][0], ry = qy - P[0][1], rz = qz - P[0][2];
                const glint_lf r1 = rx * e1[0] + ry * e1[1] + rz * e1[2];
                const glint_lf r2 = rx * e2[0] + ry * e2[1] + rz * e2[2];
                b1 = (d22 * r1 - d12 * r2) / gden, b2 = (d11 * r2 - d12 * r1) / gden;
                in = ok & (gden > 0.0f) & (b1 >= 0.0f) & (b2 >= 0.0f) & (b1 + b2 <= 1.0f);
            }
            in &= live & isfinite(b1) & isfinite(b2);
            if (!glint_any8(in))
                continue;
            const int m[8] = {in.s0, in.s1, in.s2, in.s3, in.s4, in.s5, in.s6, in.s7};
            const float p1[8] = {b1.s0, b1.s1, b1.s2, b1.s3, b1.s4, b1.s5, b1.s6, b1.s7};
            const float p2[8] = {b2.s0, b2.s1, b2.s2, b2.s3, b2.s4, b2.s5, b2.s6, b2.s7};
            for (int k = 0; k < 8; ++k)
                if (m[k]) {
                    if (ns == GLINT_AD_SAMPLES) {
                        pixel = true; /* more peaks than the samples hold */
                        break;
                    }
                    s1[ns] = p1[k], s2[ns] = p2[k], ++ns;
                }
        }
        if (!pixel) {
            const uint f0 = back && two_sided ? GLINT_VOUT_BR : GLINT_VOUT_R;
            for (int k = 0; k < 3; ++k)
                for (int j = 0; j < 3; ++j)
                    out->c[3 * k + j] = vout[(f0 + (uint)j) * st + idx[3 * t + k]];
        }
        out->back = back, out->ns = ns;
    }
    out->pixel = pixel;
}

/* Triangle a alone, batch by batch (short ones repeat the centroid), until
 * one's error exceeds limit. */
GLINT_INLINE void glint_ad_sample(__constant glint_gpu_view *view,
                                  __global const uint *restrict idx,
                                  __global const float *restrict vin,
                                  __global const uint *restrict vmat,
                                  __global const glint_gpu_material *restrict materials,
                                  __global const glint_gpu_light8 *restrict lights,
                                  GLINT_SHADOW_PARAMS, float scale, float inv_gamma, float top,
                                  float limit, glint_ad_tri *a)
{
    const glint_vi ids = (glint_vi)(int)(a->t | (a->back ? GLINT_VIS_BACK : 0u));
    for (int b0 = 0; b0 < a->ns && !a->pixel; b0 += GLINT_LANES) {
        float l1[GLINT_LANES], l2[GLINT_LANES], w, unused;
        for (int j = 0; j < GLINT_LANES; ++j) {
            const int s = b0 + j < a->ns ? b0 + j : 3;
            l1[j] = a->s1[s], l2[j] = a->s2[s];
        }
        glint_adaptive_batch(view, idx, vin, vmat, materials, lights, casters, shadows, maps, ids,
                             a->c, a->c, GLINT_LANES, l1, l2, scale, inv_gamma, top, &w, &unused);
        a->pixel = w > limit;
    }
}
#endif

/* Adaptive shading's choice, two triangles per work-item, after the raster
 * marked the triangles it shows (seen; docs/pipeline.md, "Adaptive
 * shading"): a seen triangle is lit per pixel (GLINT_TF_PIXEL, and the
 * tiles its box reaches flagged) when the error its vertex
 * colours' interpolation makes, sampled, exceeds limit steps of the
 * output. The samples: the three edge midpoints and the centroid, and
 * where each light's specular lobe may peak inside it: the point whose
 * interpolated normal is along H (H at the centroid; a curved triangle)
 * and the mirror point of the light and the viewer in its plane (a flat
 * one). More peaks inside one triangle than GLINT_AD_SAMPLES leaves room for
 * (16), a clipped triangle, or a
 * non-finite error: per pixel. Transmissive triangles stay per vertex.
 * counts: GLINT_AD_TRI_PIXEL and GLINT_AD_TRI. Two triangles without peaks
 * inside are sampled in one batch (their 4 samples each in a half of the
 * lanes: each lane's value is what a batch of its own triangle gives it),
 * the others batch by batch alone. */
__kernel void glint_adaptive(__constant glint_gpu_view *view, __global const uint *restrict idx,
                             __global const float *restrict vin,
                             __global const uint *restrict vmat,
                             __global const glint_gpu_material *restrict materials,
                             __global const glint_gpu_light8 *restrict lights,
                             GLINT_SHADOW_PARAMS, __global const float *restrict vout,
                             __global int *restrict tri,
                             __global const float *restrict tkt, __global uint *restrict counts,
                             __global const uchar *restrict seen,
                             __global uchar *restrict tile_flags, float scale, float inv_gamma,
                             float top, float limit, uint transparent, uint two_sided)
{
#if GLINT_ADAPTIVE
    glint_ad_tri tr[2];
    for (int i = 0; i < 2; ++i)
        glint_ad_prepare(view, idx, vin, vmat, materials, lights, vout, tri, tkt, counts, seen,
                         transparent, two_sided, 2 * (uint)get_global_id(0) + (uint)i, &tr[i]);
    const int mid = GLINT_LANES / 2;
    bool open[2];
    for (int i = 0; i < 2; ++i)
        open[i] = tr[i].judged && !tr[i].pixel;
    if (GLINT_AD_PAIRS && open[0] && open[1] && tr[0].ns <= mid && tr[1].ns <= mid) {
        float l1[GLINT_LANES], l2[GLINT_LANES], w[2];
        int id[GLINT_LANES];
        for (int j = 0; j < GLINT_LANES; ++j) {
            const glint_ad_tri *q = &tr[j >= mid];
            const int k = j - (j >= mid ? mid : 0), s = k < q->ns ? k : 3;
            l1[j] = q->s1[s], l2[j] = q->s2[s];
            id[j] = (int)(q->t | (q->back ? GLINT_VIS_BACK : 0u));
        }
        glint_adaptive_batch(view, idx, vin, vmat, materials, lights, casters, shadows, maps,
                             GLINT_VN(vload)(0, id), tr[0].c, tr[1].c, mid, l1, l2, scale,
                             inv_gamma, top, &w[0], &w[1]);
        tr[0].pixel = w[0] > limit, tr[1].pixel = w[1] > limit;
    } else {
        for (int i = 0; i < 2; ++i)
            if (open[i])
                glint_ad_sample(view, idx, vin, vmat, materials, lights, casters, shadows, maps,
                                scale, inv_gamma, top, limit, &tr[i]);
    }
    const uint ts = view->tri_stride;
    for (int i = 0; i < 2; ++i) {
        if (!tr[i].judged || !tr[i].pixel)
            continue;
        /* per pixel, and the tiles its box reaches (every writer stores the same 1) */
        const uint t = tr[i].t;
        tri[GLINT_T_FLAGS * ts + t] = (int)(tr[i].flags | GLINT_TF_PIXEL);
        atomic_inc(&counts[GLINT_AD_TRI_PIXEL]);
        const int b0 = tri[GLINT_T_BB0 * ts + t], b1 = tri[GLINT_T_BB1 * ts + t];
        for (int ty = (b0 >> 16) / GLINT_TILE; ty <= (b1 >> 16) / GLINT_TILE; ++ty)
            for (int tx = (b0 & 0xffff) / GLINT_TILE; tx <= (b1 & 0xffff) / GLINT_TILE; ++tx)
                tile_flags[(uint)ty * view->tiles_x + (uint)tx] = 1;
    }
#else
    (void)view, (void)idx, (void)vin, (void)vmat, (void)materials, (void)lights, (void)casters;
    (void)shadows, (void)maps, (void)tri, (void)tkt, (void)counts, (void)seen, (void)tile_flags;
    (void)scale, (void)inv_gamma, (void)top, (void)limit, (void)transparent, (void)vout;
    (void)two_sided;
#endif
}
