/* vertex.cl: stage 1. Each work-item lights 8 consecutive unique vertices
 * (one per float8 lane) for all lights: clip position and the intensity of
 * the front side, and for two-sided materials the back side with the
 * flipped normal. The SoA stride is a multiple of 16, so the last block
 * reads and writes padding, never past the buffers. */

GLINT_INLINE glint_vf glint_vload(__global const float *restrict v, uint field, uint st, uint i)
{
    return vload8(0, v + field * st + i);
}

GLINT_INLINE void glint_vertex_store(__constant glint_gpu_view *view, const glint_vpoint *p,
                                     const glint_vsum *sum, __global float *restrict vout,
                                     uint field, uint i)
{
    const uint st = view->vertex_stride;
    glint_vf r, g, b;
    glint_vfinish(view, p, sum, &r, &g, &b);
    vstore8(r, 0, vout + field * st + i);
    vstore8(g, 0, vout + (field + 1) * st + i);
    vstore8(b, 0, vout + (field + 2) * st + i);
}

__kernel void glint_vertex(__constant glint_gpu_view *view, __global const float *restrict vin,
                           __global const uint *restrict vmat,
                           __global const glint_gpu_material *restrict materials,
                           __global const glint_gpu_light *restrict lights,
                           __global float *restrict vout)
{
    const uint i = 8 * get_global_id(0);
    const uint st = view->vertex_stride;
    if (i >= view->num_vertices)
        return;
    const glint_vf px = glint_vload(vin, GLINT_VIN_PX, st, i), py = glint_vload(vin, GLINT_VIN_PY, st, i),
                   pz = glint_vload(vin, GLINT_VIN_PZ, st, i);
    __constant const float *M = view->view_proj;
    vstore8(M[0] * px + M[4] * py + M[8] * pz + M[12], 0, vout + GLINT_VOUT_CX * st + i);
    vstore8(M[1] * px + M[5] * py + M[9] * pz + M[13], 0, vout + GLINT_VOUT_CY * st + i);
    vstore8(M[2] * px + M[6] * py + M[10] * pz + M[14], 0, vout + GLINT_VOUT_CZ * st + i);
    vstore8(M[3] * px + M[7] * py + M[11] * pz + M[15], 0, vout + GLINT_VOUT_CW * st + i);
#if !GLINT_PER_PIXEL /* per-pixel shading: the vertex stage only transforms */
    glint_vmaterial vm;
    glint_vi two;
    uint mi[8];
    for (int k = 0; k < 8; ++k)
        mi[k] = vmat[i + k];
    glint_load_vmaterial(materials, mi, &vm, &two);
    glint_vpoint p;
    glint_vpoint_init(view, px, py, pz, glint_vload(vin, GLINT_VIN_NX, st, i),
                      glint_vload(vin, GLINT_VIN_NY, st, i), glint_vload(vin, GLINT_VIN_NZ, st, i),
                      glint_vload(vin, GLINT_VIN_KDR, st, i), glint_vload(vin, GLINT_VIN_KDG, st, i),
                      glint_vload(vin, GLINT_VIN_KDB, st, i), &vm, &p);
    glint_vsum sum;
    glint_light8(view, &p, &sum, lights);
    glint_vertex_store(view, &p, &sum, vout, GLINT_VOUT_R, i);
#if GLINT_TWO_SIDED
    /* the back side: the flipped normal, in the two-sided lanes only */
    if (glint_any(two)) {
        glint_vsum back;
        p.nx = -p.nx, p.ny = -p.ny, p.nz = -p.nz, p.ndv = -p.ndv;
        glint_light8(view, &p, &back, lights);
        sum.dr = select(sum.dr, back.dr, two), sum.dg = select(sum.dg, back.dg, two);
        sum.db = select(sum.db, back.db, two), sum.sr = select(sum.sr, back.sr, two);
        sum.sg = select(sum.sg, back.sg, two), sum.sb = select(sum.sb, back.sb, two);
    }
    glint_vertex_store(view, &p, &sum, vout, GLINT_VOUT_BR, i);
#endif
#endif
}
