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
 * Uses: glint_abi.h, glint_target.h, lighting.cl.
 */

/* This file's own arithmetic (the interpolation) is not contracted to FMA,
 * as the raster's is not; the model (lighting.cl, above) is the vertex
 * stage's, contracted alike in both. */
#pragma OPENCL FP_CONTRACT OFF

/* The model at 8 visibility-buffer entries (ids: triangle index | bit 31
 * back facing; l1, l2 its perspective-correct barycentrics) in the lanes
 * of covered: the position, normal (renormalized) and kd interpolated from
 * the triangle's world-space vertices, lit by glint_light8. The shade pass
 * and the raster's per-pixel transparency (kernels/raster.cl,
 * glint_peel_tile) both light their fragments here. */
GLINT_INLINE void glint_shade_lanes(__constant glint_gpu_view *view,
                                    __global const uint *restrict idx,
                                    __global const float *restrict vin,
                                    __global const uint *restrict vmat,
                                    __global const glint_gpu_material *restrict materials,
                                    __global const glint_gpu_light8 *restrict lights,
                                    glint_vi ids, glint_vf l1, glint_vf l2, glint_vi covered,
                                    glint_vf *r, glint_vf *g, glint_vf *b)
{
    const glint_vf l0 = 1.0f - l1 - l2;
    const glint_vi back = select((glint_vi)0, (glint_vi)-1, ids < 0); /* bit 31 */
    /* the triangle's three vertices per lane (lane 0's for uncovered lanes) */
    const int id[8] = {ids.s0, ids.s1, ids.s2, ids.s3, ids.s4, ids.s5, ids.s6, ids.s7};
    const int cov[8] = {covered.s0, covered.s1, covered.s2, covered.s3,
                        covered.s4, covered.s5, covered.s6, covered.s7};
    uint v0[8], v1[8], v2[8], t0 = 0;
    for (int k = 0; k < 8; ++k)
        if (cov[k]) {
            t0 = (uint)id[k] & 0x7fffffffu;
            break;
        }
    for (int k = 0; k < 8; ++k) {
        const uint t = cov[k] ? (uint)id[k] & 0x7fffffffu : t0;
        v0[k] = idx[3 * t], v1[k] = idx[3 * t + 1], v2[k] = idx[3 * t + 2];
    }
    const uint st = view->vertex_stride;
#define GLINT_LERP(f) \
    (l0 * glint_gather(vin, f, st, v0) + l1 * glint_gather(vin, f, st, v1) + \
     l2 * glint_gather(vin, f, st, v2))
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
    glint_light8(view, &pt, &sum, lights);
    glint_vfinish(view, &pt, &sum, r, g, b);
}

GLINT_BODY void glint_shade_body(__constant glint_gpu_view *view,
                                 __global const uint *restrict idx,
                                 __global const float *restrict vin,
                                 __global const uint *restrict vmat,
                                 __global const glint_gpu_material *restrict materials,
                                 __global const glint_gpu_light8 *restrict lights,
                                 __global float *restrict color,
                                 __global const float *restrict depth, uint gid)
{
    const uint plane = view->width * view->height, p = 8 * gid;
    if (p >= plane)
        return;
    const bool whole = p + 8 <= plane;
    const int n = whole ? 8 : (int)(plane - p);
    const glint_vi covered = glint_load8(depth, p, whole, n) > 0.0f;
    if (!any(covered))
        return;
    glint_vf r, g, b;
    glint_shade_lanes(view, idx, vin, vmat, materials, lights,
                      as_int8(glint_load8(color, p, whole, n)),
                      glint_load8(color, plane + p, whole, n),
                      glint_load8(color, 2 * plane + p, whole, n), covered, &r, &g, &b);
    const glint_vf zero = 0.0f;
    glint_store8(color, p, zero, r, covered, whole);
    glint_store8(color, plane + p, zero, g, covered, whole);
    glint_store8(color, 2 * plane + p, zero, b, covered, whole);
}

__kernel void glint_shade(__constant glint_gpu_view *view, __global const uint *restrict idx,
                          __global const float *restrict vin, __global const uint *restrict vmat,
                          __global const glint_gpu_material *restrict materials,
                          __global const glint_gpu_light8 *restrict lights,
                          __global float *restrict color, __global const float *restrict depth)
{
    glint_shade_body(view, idx, vin, vmat, materials, lights, color, depth, get_global_id(0));
}
