/* vertex.cl: stage 1. Each work-item lights 8 consecutive unique vertices
 * (one per float8 lane) for all lights: clip position and the intensity of
 * the front side, and for two-sided materials the back side with the
 * flipped normal. The SoA stride is a multiple of 16, so the last block
 * reads and writes padding, never past the buffers. */

GLINT_INLINE glint_vf glint_vload(__global const float *restrict v, uint field, uint st, uint i)
{
    return vload8(0, v + field * st + i);
}

__kernel void glint_vertex(__constant glint_gpu_view *view, __global const float *restrict vin,
                           __global const uint *restrict vmat,
                           __global const glint_gpu_material *restrict materials,
                           __global const glint_gpu_light *restrict lights,
                           __global float *restrict vout)
{
    const uint i = 8 * get_global_id(0);
    const uint n = view->num_vertices, st = view->vertex_stride;
    if (i >= n)
        return;
    const glint_vf px = glint_vload(vin, GLINT_VIN_PX, st, i), py = glint_vload(vin, GLINT_VIN_PY, st, i),
                   pz = glint_vload(vin, GLINT_VIN_PZ, st, i);
    const glint_vf nx = glint_vload(vin, GLINT_VIN_NX, st, i), ny = glint_vload(vin, GLINT_VIN_NY, st, i),
                   nz = glint_vload(vin, GLINT_VIN_NZ, st, i);
    const glint_vf kdr = glint_vload(vin, GLINT_VIN_KDR, st, i),
                   kdg = glint_vload(vin, GLINT_VIN_KDG, st, i),
                   kdb = glint_vload(vin, GLINT_VIN_KDB, st, i);
    __constant const float *M = view->view_proj;
    vstore8(M[0] * px + M[4] * py + M[8] * pz + M[12], 0, vout + GLINT_VOUT_CX * st + i);
    vstore8(M[1] * px + M[5] * py + M[9] * pz + M[13], 0, vout + GLINT_VOUT_CY * st + i);
    vstore8(M[2] * px + M[6] * py + M[10] * pz + M[14], 0, vout + GLINT_VOUT_CZ * st + i);
    vstore8(M[3] * px + M[7] * py + M[11] * pz + M[15], 0, vout + GLINT_VOUT_CW * st + i);

#if GLINT_PER_PIXEL
    return; /* per-pixel shading: the vertex stage only transforms */
#endif
    glint_vf vx, vy, vz;
    glint_view_dir8(view, px, py, pz, &vx, &vy, &vz);
    glint_vmaterial vm;
    glint_vi two_sided;
    uint mi[8];
    for (int k = 0; k < 8; ++k)
        mi[k] = vmat[i + k];
    glint_load_vmaterial(materials, mi, &vm, &two_sided);
    const uint nl = view->num_lights;
    const float iar = view->ambient[0], iag = view->ambient[1], iab = view->ambient[2];
    glint_vf r, g, b;
    glint_shade8(px, py, pz, nx, ny, nz, vx, vy, vz, kdr, kdg, kdb, &vm, lights, nl, iar, iag, iab,
                 &r, &g, &b);
    vstore8(r, 0, vout + GLINT_VOUT_R * st + i);
    vstore8(g, 0, vout + GLINT_VOUT_G * st + i);
    vstore8(b, 0, vout + GLINT_VOUT_B * st + i);
#if GLINT_TWO_SIDED
    if (any(two_sided)) {
        glint_vf br, bg, bb;
        glint_shade8(px, py, pz, -nx, -ny, -nz, vx, vy, vz, kdr, kdg, kdb, &vm, lights, nl, iar,
                     iag, iab, &br, &bg, &bb);
        r = select(r, br, two_sided), g = select(g, bg, two_sided), b = select(b, bb, two_sided);
    }
    vstore8(r, 0, vout + GLINT_VOUT_BR * st + i);
    vstore8(g, 0, vout + GLINT_VOUT_BG * st + i);
    vstore8(b, 0, vout + GLINT_VOUT_BB * st + i);
#endif
}
