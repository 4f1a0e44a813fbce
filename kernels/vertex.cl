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
#if GLINT_INFINITE_VIEWER
    const glint_vf vx = view->to_viewer[0], vy = view->to_viewer[1], vz = view->to_viewer[2];
#else
    glint_vf vx = view->eye[0] - px, vy = view->eye[1] - py, vz = view->eye[2] - pz;
    const glint_vf vl = sqrt(vx * vx + vy * vy + vz * vz);
    const glint_vf vinv = select((glint_vf)0.0f, 1.0f / vl, vl > 0.0f);
    vx *= vinv, vy *= vinv, vz *= vinv;
#endif
    /* the material of each lane */
    float ka[3][8], ks[3][8], ns[8];
    int fr[8], two[8];
    for (int k = 0; k < 8; ++k) {
        __global const glint_gpu_material *m = &materials[vmat[i + k]];
        for (int c = 0; c < 3; ++c)
            ka[c][k] = m->ka[c], ks[c][k] = m->ks[c];
        ns[k] = m->ns;
        fr[k] = m->fresnel ? -1 : 0;
        two[k] = m->double_sided ? -1 : 0;
    }
    glint_vmaterial vm;
    vm.kar = vload8(0, ka[0]), vm.kag = vload8(0, ka[1]), vm.kab = vload8(0, ka[2]);
    vm.ksr = vload8(0, ks[0]), vm.ksg = vload8(0, ks[1]), vm.ksb = vload8(0, ks[2]);
    vm.ns = vload8(0, ns);
    vm.fresnel = vload8(0, fr);
    const uint nl = view->num_lights;
    const float iar = view->ambient[0], iag = view->ambient[1], iab = view->ambient[2];
    glint_vf r, g, b;
    glint_shade8(px, py, pz, nx, ny, nz, vx, vy, vz, kdr, kdg, kdb, &vm, lights, nl, iar, iag, iab,
                 &r, &g, &b);
    vstore8(r, 0, vout + GLINT_VOUT_R * st + i);
    vstore8(g, 0, vout + GLINT_VOUT_G * st + i);
    vstore8(b, 0, vout + GLINT_VOUT_B * st + i);
#if GLINT_TWO_SIDED
    const glint_vi two_sided = vload8(0, two);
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
