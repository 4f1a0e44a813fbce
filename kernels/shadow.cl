/* shadow.cl: the casting lights at 8 points, each weighted by its
 * visibility from its shadow map (scene conventions, "Shadows";
 * docs/pipeline.md, "Shadows"). The maps are depth-only renders of glint's
 * own raster from each light (host/shadow.c); a point is tested per pixel,
 * wherever the shading happens.
 *
 * The test, per point P with unit normal N and L towards the light: the
 * cosine c = N.L (no light where c <= 0: visibility does not matter), the
 * texel's world size t at P, the normal offset Q = P + N b t sin(theta), and
 * Q is lit by a tap when its view distance minus b t (1 + (r + 1)
 * min(tan(theta), GLINT_SHADOW_TAN_MAX)) is at most the map's distance
 * there (the slope-scaled bias: a plane tilted by theta changes its
 * distance by t tan(theta) a texel, over the r texels of the filter and the
 * one of the texel's own extent). The visibility is the lit share of the
 * (2 r + 1)^2 taps around Q's texel, clamped to the map's edge; outside a
 * map's square (a directional map's sides, behind a spot) the point is lit.
 *
 * Uses: glint_abi.h, glint_target.h, lighting.cl.
 */

#ifndef GLINT_SHADOWS
#define GLINT_SHADOWS 0 /* some light casts: shade.cl adds the casting lights here */
#endif
/* The casting lights (one per group), their records and their maps: every
 * kernel that shades per pixel takes them (NULL where none casts). */
#define GLINT_SHADOW_PARAMS                                                             \
    __global const glint_gpu_light8 *restrict casters,                                \
        __global const glint_gpu_shadow *restrict shadows, __global const float *restrict maps

#if GLINT_SHADOWS
/* The view distance of a map's value (reversed Z; 0: nothing drawn). */
GLINT_INLINE float glint_shadow_distance(__global const glint_gpu_shadow *sh, float z)
{
    const float n = sh->near_z, f = sh->far_z;
    return sh->ortho ? f - z * (f - n) : n * f / (z * (f - n) + n);
}

/* The visibility of shadow record sh's light at one point. */
GLINT_INLINE float glint_shadow_vis1(__global const glint_gpu_shadow *restrict sh,
                                     __global const float *restrict maps, float px, float py,
                                     float pz, float nx, float ny, float nz)
{
    float L[3], d[3] = {px - sh->pos[0], py - sh->pos[1], pz - sh->pos[2]};
    if (sh->ortho) {
        L[0] = sh->dir[0], L[1] = sh->dir[1], L[2] = sh->dir[2];
    } else {
        const float l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!(l > 0.0f))
            return 1.0f;
        L[0] = -d[0] / l, L[1] = -d[1] / l, L[2] = -d[2] / l;
    }
    const float c = nx * L[0] + ny * L[1] + nz * L[2];
    if (!(c > 0.0f))
        return 1.0f; /* the light does not reach the side: its term is 0 */
    const float s = sqrt(max(1.0f - c * c, 0.0f));
    const float tn = min(s / c, GLINT_SHADOW_TAN_MAX);
    /* the face: a cube's by the dominant axis of P - light */
    uint f = 0;
    if (sh->faces == GLINT_SHADOW_FACES) {
        const float ax = fabs(d[0]), ay = fabs(d[1]), az = fabs(d[2]);
        f = ax >= ay && ax >= az ? (d[0] < 0.0f ? 1u : 0u)
            : ay >= az           ? (d[1] < 0.0f ? 3u : 2u)
                                 : (d[2] < 0.0f ? 5u : 4u);
    }
    __global const float *m = sh->m[f];
    /* the texel's world size at P: its view distance times the per-unit size */
    const float wp = m[3] * px + m[7] * py + m[11] * pz + m[15];
    const float t = sh->ortho ? sh->texel : sh->texel * wp;
    const float off = sh->bias * t * s;
    const float qx = px + nx * off, qy = py + ny * off, qz = pz + nz * off;
    const float cx = m[0] * qx + m[4] * qy + m[8] * qz + m[12];
    const float cy = m[1] * qx + m[5] * qy + m[9] * qz + m[13];
    const float cz = m[2] * qx + m[6] * qy + m[10] * qz + m[14];
    const float cw = m[3] * qx + m[7] * qy + m[11] * qz + m[15];
    if (!(cw > 0.0f))
        return 1.0f;
    const float x = cx / cw, y = cy / cw;
    if (!(x >= -1.0f && x <= 1.0f && y >= -1.0f && y <= 1.0f))
        return 1.0f;
    const int res = (int)sh->res, r = (int)sh->radius;
    const int ix = min((int)((x * 0.5f + 0.5f) * (float)res), res - 1);
    const int iy = min((int)((0.5f - y * 0.5f) * (float)res), res - 1);
    const float dq = glint_shadow_distance(sh, cz / cw) - sh->bias * t * (1.0f + (float)(r + 1) * tn);
    __global const float *restrict map = maps + sh->offset[f];
    int lit = 0;
    for (int dy = -r; dy <= r; ++dy) {
        const int ty = clamp(iy + dy, 0, res - 1);
        for (int dx = -r; dx <= r; ++dx) {
            const int tx = clamp(ix + dx, 0, res - 1);
            const float z = map[ty * res + tx];
            lit += z == 0.0f || dq <= glint_shadow_distance(sh, z);
        }
    }
    return (float)lit / (float)((2 * r + 1) * (2 * r + 1));
}

/* Adds the casting lights' sums at the 8 points of p (world position and
 * unit normal px..nz) into *sum, each light's weighted by its visibility
 * (casters: one light per group, group j the light of record j). */
GLINT_INLINE void glint_shadow_lights(__constant glint_gpu_view *view, const glint_vpoint *p,
                                      glint_vf px, glint_vf py, glint_vf pz, glint_vf nx,
                                      glint_vf ny, glint_vf nz, glint_vi lanes,
                                      __global const glint_gpu_light8 *restrict casters,
                                      __global const glint_gpu_shadow *restrict shadows,
                                      __global const float *restrict maps, glint_vsum *sum)
{
    const float ax[8] = {px.s0, px.s1, px.s2, px.s3, px.s4, px.s5, px.s6, px.s7};
    const float ay[8] = {py.s0, py.s1, py.s2, py.s3, py.s4, py.s5, py.s6, py.s7};
    const float az[8] = {pz.s0, pz.s1, pz.s2, pz.s3, pz.s4, pz.s5, pz.s6, pz.s7};
    const float bx[8] = {nx.s0, nx.s1, nx.s2, nx.s3, nx.s4, nx.s5, nx.s6, nx.s7};
    const float by[8] = {ny.s0, ny.s1, ny.s2, ny.s3, ny.s4, ny.s5, ny.s6, ny.s7};
    const float bz[8] = {nz.s0, nz.s1, nz.s2, nz.s3, nz.s4, nz.s5, nz.s6, nz.s7};
    const int on[8] = {lanes.s0, lanes.s1, lanes.s2, lanes.s3,
                       lanes.s4, lanes.s5, lanes.s6, lanes.s7};
    glint_vbound b;
    glint_vbound_init(p, &b);
    for (uint j = 0; j < view->num_shadow_lights; ++j) {
        glint_vsum part;
        glint_light_run(p, &b, &part, casters, j, j + 1);
        float v[8];
        for (int k = 0; k < 8; ++k)
            v[k] = on[k] ? glint_shadow_vis1(&shadows[j], maps, ax[k], ay[k], az[k], bx[k], by[k],
                                             bz[k])
                         : 0.0f;
        const glint_vf vis = (glint_vf)(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]);
        part.dr *= vis, part.dg *= vis, part.db *= vis;
        part.sr *= vis, part.sg *= vis, part.sb *= vis;
        glint_vsum_add(sum, &part);
    }
}
#endif
