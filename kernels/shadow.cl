/* shadow.cl: the casting lights at GLINT_LANES points, each weighted by its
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
/* The visibility of shadow record sh's light at GLINT_LANES points (world position,
 * unit normal) in the lanes of on, 1 elsewhere. The bias is applied in view
 * distance and then turned into the map's z, so that each tap is one
 * compare: a tap lights the point when the map's z (the nearest surface,
 * 0 where none) is at most the biased point's. */
GLINT_INLINE glint_vf glint_shadow_vis(__global const glint_gpu_shadow *restrict sh,
                                        __global const float *restrict maps, glint_vf px,
                                        glint_vf py, glint_vf pz, glint_vf nx, glint_vf ny,
                                        glint_vf nz, glint_vi on)
{
    const glint_vf zero = 0.0f, one = 1.0f;
    const glint_vf dx = px - sh->pos[0], dy = py - sh->pos[1], dz = pz - sh->pos[2];
    glint_vf lx = sh->dir[0], ly = sh->dir[1], lz = sh->dir[2];
    if (!sh->ortho) {
        const glint_vf l = sqrt(dx * dx + dy * dy + dz * dz);
        const glint_vf il = select(zero, -1.0f / l, l > 0.0f);
        lx = dx * il, ly = dy * il, lz = dz * il;
    }
    const glint_vf c = nx * lx + ny * ly + nz * lz;
    glint_vi need = on & (c > 0.0f); /* elsewhere the light's term is 0 */
    if (!glint_any(need))
        return one;
    const glint_vf s = sqrt(glint_vmax(zero, 1.0f - c * c));
    const glint_vf tn = min(s / select(one, c, need), (glint_vf)GLINT_SHADOW_TAN_MAX);
    /* each lane's face: a cube's by the dominant axis of P - light */
    glint_vi face = 0;
    if (sh->faces == GLINT_SHADOW_FACES) {
        const glint_vf ax = fabs(dx), ay = fabs(dy), az = fabs(dz);
        const glint_vi fx = select((glint_vi)0, (glint_vi)1, dx < 0.0f);
        const glint_vi fy = select((glint_vi)2, (glint_vi)3, dy < 0.0f);
        const glint_vi fz = select((glint_vi)4, (glint_vi)5, dz < 0.0f);
        face = select(select(fz, fy, ay >= az), fx, (ax >= ay) & (ax >= az));
    }
    uint f[GLINT_LANES];
    glint_lanes_v(face, f);
    /* the lanes that need no test take the first testing lane's face, so a
     * block whose points all fall on one face (most of them) loads each of
     * its matrix's elements once instead of gathering it */
    bool one_face = true;
    {
        int nd[GLINT_LANES];
        GLINT_VN(vstore)(need, 0, nd);
        uint f0 = 0;
        for (int j = GLINT_LANES - 1; j >= 0; --j)
            f0 = nd[j] ? f[j] : f0;
        for (int j = 0; j < GLINT_LANES; ++j) {
            one_face = one_face && (!nd[j] || f[j] == f0);
            f[j] = nd[j] ? f[j] : f0;
        }
    }
    glint_vf m[16];
    __global const float *restrict mb = &sh->m[0][0];
    for (int k = 0; k < 16; ++k) {
        uint e[GLINT_LANES];
        for (int j = 0; j < GLINT_LANES; ++j)
            e[j] = f[j] * 16u + (uint)k;
        m[k] = sh->faces == GLINT_SHADOW_FACES ? glint_gatherv_u(mb, 0, 0, e, one_face)
                                               : (glint_vf)mb[k];
    }
    /* the texel's world size at P: its view distance times the per-unit size */
    const glint_vf wp = m[3] * px + m[7] * py + m[11] * pz + m[15];
    const glint_vf t = sh->ortho ? (glint_vf)sh->texel : sh->texel * wp;
    const glint_vf off = sh->bias * t * s; /* the normal offset */
    const glint_vf qx = px + nx * off, qy = py + ny * off, qz = pz + nz * off;
    const glint_vf cx = m[0] * qx + m[4] * qy + m[8] * qz + m[12];
    const glint_vf cy = m[1] * qx + m[5] * qy + m[9] * qz + m[13];
    const glint_vf cz = m[2] * qx + m[6] * qy + m[10] * qz + m[14];
    const glint_vf cw = m[3] * qx + m[7] * qy + m[11] * qz + m[15];
    const glint_vf icw = select(zero, 1.0f / cw, cw > 0.0f);
    const glint_vf x = cx * icw, y = cy * icw, z = cz * icw;
    need &= (cw > 0.0f) & (x >= -1.0f) & (x <= 1.0f) & (y >= -1.0f) & (y <= 1.0f);
    if (!glint_any(need))
        return one; /* outside every map: lit */
    const int res = (int)sh->res, r = (int)sh->radius;
    const glint_vf fres = (float)res;
    const glint_vi ix = min(GLINT_VN(convert_int)((x * 0.5f + 0.5f) * fres), (glint_vi)(res - 1));
    const glint_vi iy = min(GLINT_VN(convert_int)((0.5f - y * 0.5f) * fres), (glint_vi)(res - 1));
    /* the biased view distance, back to the map's z */
    const float n = sh->near_z, fz = sh->far_z;
    const glint_vf d = sh->ortho ? fz - z * (fz - n) : n * fz / (z * (fz - n) + n);
    const glint_vf dq = d - sh->bias * t * (1.0f + (float)(r + 1) * tn);
    glint_vf zq = sh->ortho ? (fz - dq) / (fz - n) : n * (fz - dq) / (dq * (fz - n));
    zq = select((glint_vf)INFINITY, glint_vmax(zq, zero), sh->ortho ? (glint_vi)-1 : dq > 0.0f);
    glint_vi base = (glint_vi)(int)sh->offset[0];
    if (sh->faces == GLINT_SHADOW_FACES) {
        int o[GLINT_LANES];
        for (int j = 0; j < GLINT_LANES; ++j)
            o[j] = (int)sh->offset[f[j]];
        base = GLINT_VN(vload)(0, o);
    }
    glint_vf lit = zero;
    for (int oy = -r; oy <= r; ++oy) {
        const glint_vi row = base + clamp(iy + oy, 0, res - 1) * res;
        for (int ox = -r; ox <= r; ++ox) {
            uint at[GLINT_LANES];
            glint_lanes_v(row + clamp(ix + ox, 0, res - 1), at);
            lit += select(zero, one, glint_gatherv(maps, 0, 0, at) <= zq);
        }
    }
    return select(one, lit * (1.0f / (float)((2 * r + 1) * (2 * r + 1))), need);
}

/* Adds the casting lights' sums at the GLINT_LANES points of p (world position and
 * unit normal px..nz) into *sum, each light's weighted by its visibility
 * (casters: one light per group, group j the light of record j). */
GLINT_INLINE void glint_shadow_lights(__constant glint_gpu_view *view, const glint_vpoint *p,
                                      glint_vf px, glint_vf py, glint_vf pz, glint_vf nx,
                                      glint_vf ny, glint_vf nz, glint_vi lanes,
                                      __global const glint_gpu_light8 *restrict casters,
                                      __global const glint_gpu_shadow *restrict shadows,
                                      __global const float *restrict maps, glint_vsum *sum)
{
    glint_vbound b;
    glint_vbound_init(p, &b);
    for (uint j = 0; j < view->num_shadow_lights; ++j) {
        glint_vsum part;
        glint_light_run(p, &b, &part, casters, j, j + 1);
        /* only where the light adds something (a spot's cone, the lit side) */
        const glint_vi adds = lanes & ((part.dr != 0.0f) | (part.dg != 0.0f) | (part.db != 0.0f) |
                                       (part.sr != 0.0f) | (part.sg != 0.0f) | (part.sb != 0.0f));
        if (!glint_any(adds))
            continue;
        const glint_vf vis = glint_shadow_vis(&shadows[j], maps, px, py, pz, nx, ny, nz, adds);
        part.dr *= vis, part.dg *= vis, part.db *= vis;
        part.sr *= vis, part.sg *= vis, part.sb *= vis;
        glint_vsum_add(sum, &part);
    }
}
#endif
