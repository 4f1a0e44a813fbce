/* vertex.cl: stage 1, one work-item per unique vertex: clip position and
 * the vertex intensity for all lights (front side, and for two-sided
 * materials the back side with the flipped normal). */

__kernel void glint_vertex(__constant glint_gpu_view *view, __global const float *restrict vin,
                           __global const uint *restrict vmat,
                           __global const glint_gpu_material *restrict materials,
                           __global const glint_gpu_light *restrict lights, __global float *restrict vout)
{
    const uint i = get_global_id(0);
    const uint n = view->num_vertices, st = view->vertex_stride;
    if (i >= n)
        return;
    const float px = vin[GLINT_VIN_PX * st + i], py = vin[GLINT_VIN_PY * st + i],
                pz = vin[GLINT_VIN_PZ * st + i];
    const float nx = vin[GLINT_VIN_NX * st + i], ny = vin[GLINT_VIN_NY * st + i],
                nz = vin[GLINT_VIN_NZ * st + i];
    const float kdr = vin[GLINT_VIN_KDR * st + i], kdg = vin[GLINT_VIN_KDG * st + i],
                kdb = vin[GLINT_VIN_KDB * st + i];
    __constant const float *M = view->view_proj;
    vout[GLINT_VOUT_CX * st + i] = M[0] * px + M[4] * py + M[8] * pz + M[12];
    vout[GLINT_VOUT_CY * st + i] = M[1] * px + M[5] * py + M[9] * pz + M[13];
    vout[GLINT_VOUT_CZ * st + i] = M[2] * px + M[6] * py + M[10] * pz + M[14];
    vout[GLINT_VOUT_CW * st + i] = M[3] * px + M[7] * py + M[11] * pz + M[15];

#if GLINT_INFINITE_VIEWER
    const float vx = view->to_viewer[0], vy = view->to_viewer[1], vz = view->to_viewer[2];
#else
    float vx = view->eye[0] - px, vy = view->eye[1] - py, vz = view->eye[2] - pz;
    const float vl = sqrt(vx * vx + vy * vy + vz * vz);
    const float vinv = vl > 0.0f ? 1.0f / vl : 0.0f;
    vx *= vinv;
    vy *= vinv;
    vz *= vinv;
#endif
    __global const glint_gpu_material *m = &materials[vmat[i]];
    const uint nl = view->num_lights;
    float r, g, b;
    glint_shade(px, py, pz, nx, ny, nz, vx, vy, vz, kdr, kdg, kdb, m, lights, nl,
                view->ambient[0], view->ambient[1], view->ambient[2], &r, &g, &b);
    vout[GLINT_VOUT_R * st + i] = r;
    vout[GLINT_VOUT_G * st + i] = g;
    vout[GLINT_VOUT_B * st + i] = b;
#if GLINT_TWO_SIDED
    if (m->double_sided)
        glint_shade(px, py, pz, -nx, -ny, -nz, vx, vy, vz, kdr, kdg, kdb, m, lights, nl,
                    view->ambient[0], view->ambient[1], view->ambient[2], &r, &g, &b);
    vout[GLINT_VOUT_BR * st + i] = r;
    vout[GLINT_VOUT_BG * st + i] = g;
    vout[GLINT_VOUT_BB * st + i] = b;
#endif
}
