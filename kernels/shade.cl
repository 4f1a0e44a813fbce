/* shade.cl: per-pixel shading (GLINT_SHADING_PHONG), after the raster pass
 * left a visibility buffer: plane 0 the triangle index (bit 31: back
 * facing) as float bits, planes 1 and 2 its perspective-correct
 * barycentrics l1, l2 (l0 = 1 - l1 - l2); depth 0 marks the background.
 * Each work-item shades 8 consecutive pixels once each, whatever the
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

/* Work-item gid's block of 8 pixels: its first pixel *p, whether it is
 * whole (else its *n pixels reach the image's end) and its covered lanes;
 * false where it has none. */
GLINT_INLINE bool glint_block8(__constant glint_gpu_view *view, __global const float *restrict depth,
                               uint gid, uint *p, bool *whole, int *n, glint_vi *covered)
{
    const uint plane = view->width * view->height;
    *p = 8 * gid;
    if (*p >= plane)
        return false;
    *whole = *p + 8 <= plane;
    *n = *whole ? 8 : (int)(plane - *p);
    *covered = glint_load8(depth, *p, *whole, *n) > 0.0f;
    return glint_any(*covered);
}

/* The three vertices of each lane's triangle (ids: triangle index | bit
 * 31); a lane outside covered takes the first covered lane's. True where
 * every lane has the same triangle (then glint_gather_u loads once). */
GLINT_INLINE bool glint_lane_vertices(__global const uint *restrict idx, glint_vi ids,
                                      glint_vi covered, uint v[3][8])
{
    const int id[8] = {ids.s0, ids.s1, ids.s2, ids.s3, ids.s4, ids.s5, ids.s6, ids.s7};
    const int cov[8] = {covered.s0, covered.s1, covered.s2, covered.s3,
                        covered.s4, covered.s5, covered.s6, covered.s7};
    uint t0 = 0;
    for (int k = 0; k < 8; ++k)
        if (cov[k]) {
            t0 = (uint)id[k] & 0x7fffffffu;
            break;
        }
    uint t[8];
    bool uni = true;
    for (int k = 0; k < 8; ++k) {
        t[k] = cov[k] ? (uint)id[k] & 0x7fffffffu : t0;
        uni = uni && t[k] == t0;
    }
    for (int c = 0; c < 3; ++c) {
        if (uni) {
            const uint vc = idx[3 * t0 + c];
            for (int k = 0; k < 8; ++k)
                v[c][k] = vc;
        } else {
            for (int k = 0; k < 8; ++k)
                v[c][k] = idx[3 * t[k] + c];
        }
    }
    return uni;
}

/* The model at 8 visibility-buffer entries (ids: triangle index | bit 31
 * back facing; l1, l2 its perspective-correct barycentrics) in the lanes
 * of covered: the position, normal (renormalized) and kd interpolated from
 * the triangle's world-space vertices, lit by glint_light8 and the casting
 * lights (GLINT_SHADOWS). The shade pass and the raster's per-pixel
 * transparency (kernels/raster.cl, glint_peel_tile) both light their
 * fragments here. casting_only: the casting lights alone, without the
 * ambient term (what a Gouraud frame adds per pixel to its vertex colours:
 * glint_shadow_add). */
GLINT_INLINE void glint_shade_lanes(__constant glint_gpu_view *view,
                                    __global const uint *restrict idx,
                                    __global const float *restrict vin,
                                    __global const uint *restrict vmat,
                                    __global const glint_gpu_material *restrict materials,
                                    __global const glint_gpu_light8 *restrict lights,
                                    GLINT_SHADOW_PARAMS, glint_vi ids, glint_vf l1, glint_vf l2,
                                    glint_vi covered, const bool casting_only, glint_vf *r,
                                    glint_vf *g, glint_vf *b)
{
    const glint_vf l0 = 1.0f - l1 - l2;
    const glint_vi back = select((glint_vi)0, (glint_vi)-1, ids < 0); /* bit 31 */
    uint v[3][8];
    const bool uni = glint_lane_vertices(idx, ids, covered, v);
    const uint *v0 = v[0], *v1 = v[1], *v2 = v[2];
    const uint st = view->vertex_stride;
#define GLINT_LERP(f) \
    (l0 * glint_gather_u(vin, f, st, v0, uni) + l1 * glint_gather_u(vin, f, st, v1, uni) + \
     l2 * glint_gather_u(vin, f, st, v2, uni))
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
    uint mi[8];
    for (int k = 0; k < 8; ++k)
        mi[k] = vmat[v0[k]];
    glint_load_vmaterial(materials, mi, &vm, &two_sided);
    /* two-sided: a back-facing triangle is lit with the flipped normal */
    const glint_vi flip = back & two_sided;
    nx = select(nx, -nx, flip), ny = select(ny, -ny, flip), nz = select(nz, -nz, flip);
    glint_vpoint pt;
    glint_vpoint_init(view, px, py, pz, nx, ny, nz, kdr, kdg, kdb, &vm, &pt);
    glint_vsum sum;
    if (casting_only)
        glint_vsum_zero(&sum);
    else
        glint_light8(view, &pt, &sum, lights);
#if GLINT_SHADOWS /* the casting lights, each weighted by its visibility */
    glint_shadow_lights(view, &pt, px, py, pz, nx, ny, nz, covered, casters, shadows, maps, &sum);
#else
    (void)casters, (void)shadows, (void)maps;
#endif
    glint_vfinish_part(view, &pt, &sum, !casting_only, r, g, b);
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
    uint v[3][8];
    const bool uni = glint_lane_vertices(idx, ids, covered, v);
    glint_vf x[3], y[3], w[3];
    for (int c = 0; c < 3; ++c) {
        x[c] = glint_gather_u(vout, GLINT_VOUT_CX, st, v[c], uni);
        y[c] = glint_gather_u(vout, GLINT_VOUT_CY, st, v[c], uni);
        w[c] = glint_gather_u(vout, GLINT_VOUT_CW, st, v[c], uni);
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

/* The NDC x, y of the centres of the 8 pixels from p (the image's width
 * and height). */
GLINT_INLINE void glint_pixel_ndc(uint p, uint width, uint height, glint_vf *X, glint_vf *Y)
{
    const glint_vi pi = (int)p + (glint_vi)(0, 1, 2, 3, 4, 5, 6, 7);
    *X = (convert_float8(pi % (int)width) + 0.5f) / (float)width * 2.0f - 1.0f;
    *Y = 1.0f - (convert_float8(pi / (int)width) + 0.5f) / (float)height * 2.0f;
}

/* A Gouraud frame with casting lights (GLINT_SHADOW_VIS in the raster):
 * the vertex colours hold the other lights; each covered pixel adds the
 * casting lights, lit per pixel and weighted by their visibility, at the
 * triangle the raster recorded there (its id in the colour image's fourth
 * plane), 8 pixels per work-item. */
__kernel void glint_shadow_add(__constant glint_gpu_view *view, __global const uint *restrict idx,
                               __global const float *restrict vin,
                               __global const uint *restrict vmat,
                               __global const glint_gpu_material *restrict materials,
                               __global const float *restrict vout, GLINT_SHADOW_PARAMS,
                               __global float *restrict color, __global const float *restrict depth)
{
#if GLINT_SHADOWS
    const uint width = view->width, plane = width * view->height;
    uint p;
    bool whole;
    int n;
    glint_vi covered;
    if (!glint_block8(view, depth, get_global_id(0), &p, &whole, &n, &covered))
        return;
    /* the triangle ids: the colour image's fourth plane (the raster's) */
    const glint_vi ids = as_int8(glint_load8(color, 3 * plane + p, whole, n));
    glint_vf X, Y, l1, l2, r, g, b;
    glint_vi back;
    glint_pixel_ndc(p, width, view->height, &X, &Y);
    glint_clip_bary(idx, vout, view->vertex_stride, ids, covered, X, Y, &l1, &l2, &back);
    (void)back; /* the id's bit 31 has it (glint_vis_id) */
    glint_shade_lanes(view, idx, vin, vmat, materials, casters, casters, shadows, maps, ids, l1, l2,
                      covered, true, &r, &g, &b);
    glint_vf c[3] = {r, g, b};
    for (int k = 0; k < 3; ++k) {
        const glint_vf old = glint_load8(color, k * plane + p, whole, n);
        glint_store8(color, k * plane + p, old, old + c[k], covered, whole);
    }
#else
    (void)view, (void)idx, (void)vin, (void)vmat, (void)materials, (void)vout, (void)casters;
    (void)shadows, (void)maps, (void)color, (void)depth;
#endif
}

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
    if (!glint_block8(view, depth, gid, &p, &whole, &n, &covered))
        return;
    glint_vf r, g, b;
    glint_shade_lanes(view, idx, vin, vmat, materials, lights, casters, shadows, maps,
                      as_int8(glint_load8(color, p, whole, n)),
                      glint_load8(color, plane + p, whole, n),
                      glint_load8(color, 2 * plane + p, whole, n), covered, false, &r, &g, &b);
    const glint_vf zero = 0.0f;
    glint_store8(color, p, zero, r, covered, whole);
    glint_store8(color, plane + p, zero, g, covered, whole);
    glint_store8(color, 2 * plane + p, zero, b, covered, whole);
}

__kernel void glint_shade(__constant glint_gpu_view *view, __global const uint *restrict idx,
                          __global const float *restrict vin, __global const uint *restrict vmat,
                          __global const glint_gpu_material *restrict materials,
                          __global const glint_gpu_light8 *restrict lights,
                          GLINT_SHADOW_PARAMS, __global float *restrict color,
                          __global const float *restrict depth)
{
    glint_shade_body(view, idx, vin, vmat, materials, lights, casters, shadows, maps, color, depth,
                     get_global_id(0));
}
