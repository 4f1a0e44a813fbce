/* lighting.cl: the illumination model of the scene conventions, one
 * definition for every stage that lights (the vertex stage now; per-pixel
 * shading later), evaluated for 8 points at once in explicit float8 lanes
 * (PoCL does not vectorize its work-item loop around the loop over lights,
 * but keeps explicit vectors as SIMD).
 *
 *   I = ka Ia + sum_i f_i spot_i I_i [kd max(N.L,0) + W_i max(N.H,0)^ns]
 *
 * with the specular term only where N.L > 0, W = ks or Schlick's
 * ks + (1 - ks)(1 - L.H)^5, H = normalize(L + V) (0 when |L + V| ~ 0), or
 * Phong's max(V.R, 0)^ns with R = 2(N.L)N - L. A light exactly at the point
 * (d = 0) has no direction and contributes nothing.
 *
 * Per-light choices (kind, attenuation rule) are branches: every lane sees
 * the same light. Per-point conditions are masks (select), taken after the
 * arithmetic so that no lane's NaN or inf can leak into another's result.
 *
 * Specialization (-D, host/program.c): GLINT_HAS_SPOT, GLINT_HAS_RANGE,
 * GLINT_HAS_EMPIRICAL, GLINT_HAS_FRESNEL, GLINT_PHONG, GLINT_INFINITE_VIEWER. */

typedef float8 glint_vf;
typedef int8 glint_vi;

/* clamp to [0, 1] by compares (PoCL's clamp/fmin/fmax builtins are calls
 * that stop vectorization); NaN gives 0 */
GLINT_INLINE float glint_sat(float x)
{
    x = x > 0.0f ? x : 0.0f;
    return x < 1.0f ? x : 1.0f;
}

GLINT_INLINE glint_vf glint_vsat(glint_vf x)
{
    x = select((glint_vf)0.0f, x, x > 0.0f);
    return select((glint_vf)1.0f, x, x < 1.0f);
}

/* x^y for x > 0 as exp(y ln x), with Cephes' single-precision polynomials
 * (about 1e-7 relative, before the conditioning |y ln x| that any float pow
 * shares). Arithmetic and bit moves only: PoCL's pow is an out-of-line
 * scalar call. Lanes with x <= 0 give garbage: callers mask them. */
GLINT_INLINE glint_vf glint_vpow(glint_vf x, glint_vf y)
{
    const glint_vi xi = as_int8(x);
    glint_vi e = ((xi >> 23) & 0xff) - 126;
    glint_vf m = as_float8((xi & 0x007fffff) | 0x3f000000); /* [0.5, 1) */
    const glint_vi small = m < 0.70710678f;
    m = select(m, m + m, small);
    e = e + small; /* small is -1 where true */
    const glint_vf f = m - 1.0f, z = f * f;
    glint_vf p = 7.0376836292e-2f;
    p = p * f - 1.1514610310e-1f;
    p = p * f + 1.1676998740e-1f;
    p = p * f - 1.2420140846e-1f;
    p = p * f + 1.4249322787e-1f;
    p = p * f - 1.6668057665e-1f;
    p = p * f + 2.0000714765e-1f;
    p = p * f - 2.4999993993e-1f;
    p = p * f + 3.3333331174e-1f;
    const glint_vf fe = convert_float8(e);
    const glint_vf ln = f + (f * z * p - 2.12194440e-4f * fe - 0.5f * z) + 0.693359375f * fe;
    const glint_vf t = y * ln; /* exp(t) */
    const glint_vf tc = select((glint_vf)88.0f, t, t < 88.0f);
    const glint_vf nf = tc * 1.44269504089f;
    const glint_vi ni = convert_int8(nf + select((glint_vf)-0.5f, (glint_vf)0.5f, nf >= 0.0f));
    const glint_vf n = convert_float8(ni); /* nearest integer, ties away from zero */
    const glint_vf r = (tc - n * 0.693359375f) + n * 2.12194440e-4f;
    glint_vf q = 1.9875691500e-4f;
    q = q * r + 1.3981999507e-3f;
    q = q * r + 8.3334519073e-3f;
    q = q * r + 4.1665795894e-2f;
    q = q * r + 1.6666665459e-1f;
    q = q * r + 5.0000001201e-1f;
    q = q * r * r + r + 1.0f;
    const glint_vf v = q * as_float8((ni + 127) << 23);
    return select(v, (glint_vf)0.0f, t < -87.0f); /* underflow */
}

/* The material of 8 points, one per lane. */
typedef struct glint_vmaterial {
    glint_vf kar, kag, kab, ksr, ksg, ksb, ns;
    glint_vi fresnel; /* -1 where Schlick */
} glint_vmaterial;

/* The materials of 8 points (mi: their material indices); *two_sided gets
 * -1 in the lanes whose material is two-sided. */
GLINT_INLINE void glint_load_vmaterial(__global const glint_gpu_material *restrict materials,
                                       const uint *mi, glint_vmaterial *vm, glint_vi *two_sided)
{
    float ka[3][8], ks[3][8], ns[8];
    int fr[8], two[8];
    for (int k = 0; k < 8; ++k) {
        __global const glint_gpu_material *m = &materials[mi[k]];
        for (int c = 0; c < 3; ++c)
            ka[c][k] = m->ka[c], ks[c][k] = m->ks[c];
        ns[k] = m->ns;
        fr[k] = m->fresnel ? -1 : 0;
        two[k] = m->double_sided ? -1 : 0;
    }
    vm->kar = vload8(0, ka[0]), vm->kag = vload8(0, ka[1]), vm->kab = vload8(0, ka[2]);
    vm->ksr = vload8(0, ks[0]), vm->ksg = vload8(0, ks[1]), vm->ksb = vload8(0, ks[2]);
    vm->ns = vload8(0, ns);
    vm->fresnel = vload8(0, fr);
    *two_sided = vload8(0, two);
}

/* V, unit, from 8 points towards the viewer (or the infinite viewer's
 * constant direction). */
GLINT_INLINE void glint_view_dir8(__constant glint_gpu_view *view, glint_vf px, glint_vf py,
                                  glint_vf pz, glint_vf *vx, glint_vf *vy, glint_vf *vz)
{
#if GLINT_INFINITE_VIEWER
    *vx = view->to_viewer[0], *vy = view->to_viewer[1], *vz = view->to_viewer[2];
#else
    const glint_vf x = view->eye[0] - px, y = view->eye[1] - py, z = view->eye[2] - pz;
    const glint_vf l = sqrt(x * x + y * y + z * z);
    const glint_vf inv = select((glint_vf)0.0f, 1.0f / l, l > 0.0f);
    *vx = x * inv, *vy = y * inv, *vz = z * inv;
#endif
}

GLINT_INLINE void glint_shade8(glint_vf px, glint_vf py, glint_vf pz, glint_vf nx, glint_vf ny,
                               glint_vf nz, glint_vf vx, glint_vf vy, glint_vf vz,
                               glint_vf kdr, glint_vf kdg, glint_vf kdb,
                               const glint_vmaterial *m, __global const glint_gpu_light *lights,
                               uint num_lights, float iar, float iag, float iab, glint_vf *outr,
                               glint_vf *outg, glint_vf *outb)
{
    const glint_vf zero = 0.0f;
    glint_vf cr = m->kar * iar, cg = m->kag * iag, cb = m->kab * iab;
    for (uint i = 0; i < num_lights; ++i) {
        __global const glint_gpu_light *l = &lights[i];
        glint_vf lx, ly, lz, f;
        if (l->type == GLINT_L_DIRECTIONAL) {
            lx = l->p[0], ly = l->p[1], lz = l->p[2], f = 1.0f;
        } else {
            const glint_vf dx = l->p[0] - px, dy = l->p[1] - py, dz = l->p[2] - pz;
            const glint_vf d2 = dx * dx + dy * dy + dz * dz, dist = sqrt(d2);
            const glint_vf inv = select(zero, 1.0f / dist, dist > 0.0f); /* d = 0: no light */
            lx = dx * inv, ly = dy * inv, lz = dz * inv;
            f = 1.0f / select((glint_vf)1e-4f, d2, d2 > 1e-4f);
#if GLINT_HAS_RANGE
            if (l->att == GLINT_A_RANGE) {
                const glint_vf r = d2 * l->inv_range2, w = glint_vsat(1.0f - r * r);
                f *= w * w;
            }
#endif
#if GLINT_HAS_EMPIRICAL
            if (l->att == GLINT_A_EMPIRICAL) {
                const glint_vf e = 1.0f / (l->a[0] + l->a[1] * dist + l->a[2] * d2);
                f = select((glint_vf)1.0f, e, e < 1.0f);
            }
#endif
#if GLINT_HAS_SPOT
            if (l->type != GLINT_L_POINT) {
                const glint_vf cd = -(l->axis[0] * lx + l->axis[1] * ly + l->axis[2] * lz);
                if (l->type == GLINT_L_SPOT_WARN) {
                    const glint_vi inside = (cd >= l->cos_outer) & (cd > 0.0f);
                    f = select(zero, f * glint_vpow(cd, (glint_vf)l->warn_p), inside);
                } else {
                    const glint_vf t = glint_vsat((cd - l->cos_outer) * l->spot_scale);
                    f *= t * t;
                }
            }
#endif
        }
        const glint_vf ndl = nx * lx + ny * ly + nz * lz;
        const glint_vi lit = (ndl > 0.0f) & (f > 0.0f);
        if (!any(lit))
            continue;
        const glint_vf hx = lx + vx, hy = ly + vy, hz = lz + vz;
        const glint_vf hl = sqrt(hx * hx + hy * hy + hz * hz);
        const glint_vi has_h = hl > 1e-6f;
        const glint_vf ihl = select(zero, 1.0f / hl, has_h);
#if GLINT_PHONG
        const glint_vf k2 = 2.0f * ndl;
        const glint_vf vr = vx * (k2 * nx - lx) + vy * (k2 * ny - ly) + vz * (k2 * nz - lz);
        const glint_vf s = select(zero, glint_vpow(vr, m->ns), vr > 0.0f);
#else
        const glint_vf nh = (nx * hx + ny * hy + nz * hz) * ihl;
        const glint_vf s = select(zero, glint_vpow(nh, m->ns), has_h & (nh > 0.0f));
#endif
        glint_vf wr = m->ksr, wg = m->ksg, wb = m->ksb;
#if GLINT_HAS_FRESNEL
        const glint_vi schlick = m->fresnel & has_h;
        if (any(schlick)) {
            const glint_vf x = 1.0f - (lx * hx + ly * hy + lz * hz) * ihl, x2 = x * x,
                           x5 = x2 * x2 * x;
            wr = select(wr, wr + (1.0f - wr) * x5, schlick);
            wg = select(wg, wg + (1.0f - wg) * x5, schlick);
            wb = select(wb, wb + (1.0f - wb) * x5, schlick);
        }
#endif
        const float ir = l->color[0], ig = l->color[1], ib = l->color[2];
        cr += select(zero, f * ir * (kdr * ndl + wr * s), lit);
        cg += select(zero, f * ig * (kdg * ndl + wg * s), lit);
        cb += select(zero, f * ib * (kdb * ndl + wb * s), lit);
    }
    *outr = cr;
    *outg = cg;
    *outb = cb;
}
