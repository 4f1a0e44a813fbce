/* lighting.cl: the illumination model of the scene conventions, one
 * definition for every stage that lights (the vertex stage and per-pixel
 * shading), evaluated for blocks of 8 points in explicit float8 lanes
 * (PoCL does not vectorize its work-item loop around the loop over lights,
 * but keeps explicit vectors as SIMD).
 *
 *   I = ka Ia + sum_i f_i spot_i I_i [kd max(N.L,0) + W_i max(N.H,0)^ns]
 *
 * with the specular term only where N.L > 0, W = ks or Schlick's
 * ks + (1 - ks)(1 - L.H)^5, H = normalize(L + V) (none when |L + V| <= 1e-6),
 * or Phong's max(V.R, 0)^ns with R = 2(N.L)N - L. A light exactly at the
 * point (d = 0) has no direction and contributes nothing.
 *
 * Each light's terms are summed in light order (deterministic) into
 * D = sum f I max(N.L,0) and S = sum f I [W] s, and the point's colour is
 * ka Ia + kd D + ks S at the end (W inside S only for Schlick materials).
 *
 * Per-light choices (kind, attenuation rule) are branches: every lane sees
 * the same light. Per-point conditions are masks (select), taken after the
 * arithmetic so that no lane's NaN or inf can leak into another's result.
 * Work is skipped only where its value is exactly zero: a light the block's
 * bound proves dark at all 8 points is never visited (glint_live8, 8
 * lights per vector test); a visited light none of whose lanes faces it
 * (or is inside its cone or range window) skips the rest; a block with no
 * specular cosine above the material's cut skips the power.
 *
 * Specialization (-D, assembled in host/program.c from the scene's
 * features): GLINT_HAS_DIRECTIONAL, GLINT_HAS_POSITIONAL,
 * GLINT_HAS_SPOT_SMOOTH, GLINT_HAS_SPOT_WARN, GLINT_HAS_RANGE,
 * GLINT_HAS_EMPIRICAL, GLINT_HAS_DIFFUSE, GLINT_HAS_SPECULAR,
 * GLINT_HAS_FRESNEL, GLINT_PHONG, GLINT_INFINITE_VIEWER (H and V.L are
 * then constant per directional light). Each 0 removes code whose value
 * would be zero or unused for the scene, never an approximation.
 *
 * Uses: glint_abi.h, glint_target.h.
 */

/* The model is contracted to FMA where the compiler chooses (OpenCL's
 * default), in every program alike: a file before this one may have turned
 * contraction off for its own arithmetic (glint_post.h, in the lit raster),
 * and the lit raster's layers, the shade pass and the vertex stage must
 * light a point with the same operations. */
#pragma OPENCL FP_CONTRACT ON

/* GLINT_CULL=0 (tests): no work skipped, to show that skipping changes no
 * result bit. */
#ifndef GLINT_CULL
#define GLINT_CULL 1
#endif

/* clamp to [0, 1] by compares (PoCL's clamp/fmin/fmax builtins are calls
 * that stop vectorization); NaN gives 0 */
GLINT_INLINE glint_vf glint_vsat(glint_vf x)
{
    x = select((glint_vf)0.0f, x, x > 0.0f);
    return select((glint_vf)1.0f, x, x < 1.0f);
}

GLINT_INLINE glint_vf glint_vmax(glint_vf a, glint_vf b)
{
    return select(b, a, a > b);
}

/* x^y for x > 0 as 2^(y log2 x), arithmetic and bit moves only (PoCL's
 * pow is an out-of-line scalar call). log2 x = e + log2 m with m in
 * [sqrt(1/2), sqrt(2)), log2 m = (2 / ln 2) atanh(s), s = (m - 1)/(m + 1)
 * in +-0.1716, by its series to s^9 (truncation 2e-9); 2^t = 2^n 2^r,
 * n = round(t), r in +-1/2, with Cephes' exp2f polynomial. About 2e-7
 * relative before the conditioning |t| that any float pow shares. Lanes
 * with x <= 0 give garbage: callers mask them. The result is exactly 0
 * where t < -125 (callers may skip lanes that are sure to get there). */
GLINT_INLINE glint_vf glint_vpow(glint_vf x, glint_vf y)
{
    const glint_vi xi = GLINT_VN(as_int)(x);
    glint_vi e = (xi >> 23) - 127;
    glint_vf m = GLINT_VN(as_float)((xi & 0x007fffff) | 0x3f800000); /* [1, 2) */
    const glint_vi big = m > 1.41421356f;
    m = select(m, 0.5f * m, big);
    e = e - big; /* big is -1 where true */
    const glint_vf sv = (m - 1.0f) * glint_vrcp(m + 1.0f), z = sv * sv;
    glint_vf p = 0.32059889797532520f;
    p = p * z + 0.41219858311113240f;
    p = p * z + 0.57707801635558540f;
    p = p * z + 0.96179669392597560f;
    p = p * z + 2.88539008177792680f;
    const glint_vf t0 = y * (GLINT_VN(convert_float)(e) + sv * p); /* log2 of the result */
    const glint_vf t = select(t0, (glint_vf)127.0f, t0 > 127.0f);
    const glint_vf tm = t + 12582912.0f; /* 1.5 2^23: rounds t to an integer */
    const glint_vf n = tm - 12582912.0f, r = t - n;
    glint_vf q = 1.535336188319500e-4f;
    q = q * r + 1.339887440266574e-3f;
    q = q * r + 9.618437357674640e-3f;
    q = q * r + 5.550332471162809e-2f;
    q = q * r + 2.402264791363012e-1f;
    q = q * r + 6.931472028550421e-1f;
    q = q * r + 1.0f;
    const glint_vi ni = GLINT_VN(as_int)(tm) - 0x4b400000; /* n */
    const glint_vf v = q * GLINT_VN(as_float)((ni + 127) << 23);
    return select(v, (glint_vf)0.0f, t < -125.0f); /* underflow */
}

/* x^n for a whole n in 1..GLINT_POWI_MAX, the same in every lane, by
 * squaring (at most 2 log2 n products instead of glint_vpow's ~37
 * operations). Its rounding error grows with n (up to n ulp), glint_vpow's
 * with |n log2 x| only, on top of the n ulp that the rounding of x becomes
 * in x^n in any float pow: on a scene with ns up to 300 the float64
 * comparison measured 1.3e-5 of the term with glint_vpow and 1.9e-5 with
 * squaring up to 1024, so only exponents up to 64 square (2e-6 more at
 * most). The result is 0 where it is below 2^-125, as glint_vpow's, so
 * the callers' exact zeros stay the same. The products are the binary
 * powers from the lowest bit up (1 b is exact), the same in
 * glint_vpowi_lanes: a lane's value never depends on its neighbours. */
#define GLINT_POWI_MAX 64
GLINT_INLINE glint_vf glint_vpowi(glint_vf x, uint n)
{
    glint_vf r = x;
    if (!(n & (n - 1))) {
        /* a power of two: its one product is 1 b = b, so the squarings
         * alone (the compiler makes each skipped product a multiply by 1) */
        for (uint m = n; m > 1; m >>= 1)
            r *= r;
    } else {
        /* unrolled (the loop kept its counter and exit test per bit); the
         * first product 1 b is b itself */
        glint_vf b = x;
        r = n & 1u ? x : (glint_vf)1.0f;
#pragma unroll
        for (uint k = 1; k < 7; ++k) { /* n <= GLINT_POWI_MAX = 64: bits 1..6 */
            if (!(n >> k))
                break;
            b *= b;
            if (n & (1u << k))
                r *= b;
        }
    }
    return select(r, (glint_vf)0.0f, r < 2.3509887e-38f); /* 2^-125 */
}

/* The same with n per lane (0..GLINT_POWI_MAX; lanes with 0 get 1). */
GLINT_INLINE glint_vf glint_vpowi_lanes(glint_vf x, glint_vi n)
{
    glint_vf r = 1.0f, b = x;
    for (int k = 1; k <= GLINT_POWI_MAX; k <<= 1) {
        r = select(r, r * b, (n & k) != 0);
        b *= b;
    }
    return select(r, (glint_vf)0.0f, r < 2.3509887e-38f);
}

/* n for glint_vpowi where x is whole and in range, else 0 (glint_vpow) */
GLINT_INLINE uint glint_powi_of(float x)
{
    return x >= 1.0f && x <= (float)GLINT_POWI_MAX && x == rint(x) ? (uint)x : 0u;
}

/* The material of 8 points, one per lane. */
typedef struct glint_vmaterial {
    glint_vf kar, kag, kab, ksr, ksg, ksb, ns;
    glint_vf cut; /* specular cosines <= cut give exactly 0 (glint_gpu_material) */
    glint_vi fresnel; /* -1 where Schlick */
    glint_vi nsv; /* ns as glint_vpowi's n where whole and in range, else 0 */
    uint nsi;  /* nsv where all 8 lanes share it, else 0 */
    bool mixed; /* some lanes square, not all with one n */
} glint_vmaterial;

/* x^ns for the block's materials: squaring in the lanes whose ns is whole
 * and small (glint_vpowi), glint_vpow in the others */
GLINT_INLINE glint_vf glint_vpow_ns(const glint_vmaterial *m, glint_vf x)
{
    if (m->nsi)
        return glint_vpowi(x, m->nsi);
    const glint_vf v = glint_vpow(x, m->ns);
    return m->mixed ? select(v, glint_vpowi_lanes(x, m->nsv), m->nsv != 0) : v;
}

/* The materials of 8 points (mi: their material indices); *two_sided gets
 * -1 in the lanes whose material is two-sided. */
GLINT_INLINE void glint_load_vmaterial(__global const glint_gpu_material *restrict materials,
                                       const uint *mi, glint_vmaterial *vm, glint_vi *two_sided)
{
    bool uni = true;
    for (int k = 1; k < GLINT_LANES; ++k)
        uni = uni && mi[k] == mi[0];
    if (uni) { /* one material (the common case): its fields, broadcast */
        __global const glint_gpu_material *m = &materials[mi[0]];
        vm->kar = m->ka[0], vm->kag = m->ka[1], vm->kab = m->ka[2];
        vm->ksr = m->ks[0], vm->ksg = m->ks[1], vm->ksb = m->ks[2];
        vm->ns = m->ns;
        vm->cut = GLINT_CULL ? m->spec_cut : 0.0f;
        vm->fresnel = m->fresnel ? -1 : 0;
        *two_sided = m->double_sided ? -1 : 0;
        const int ni = (int)glint_powi_of(m->ns);
        vm->nsv = ni;
        vm->nsi = (uint)ni;
        vm->mixed = false;
        return;
    }
    float ka[3][GLINT_LANES], ks[3][GLINT_LANES], ns[GLINT_LANES], cut[GLINT_LANES];
    int fr[GLINT_LANES], two[GLINT_LANES], ni[GLINT_LANES];
    for (int k = 0; k < GLINT_LANES; ++k) {
        __global const glint_gpu_material *m = &materials[mi[k]];
        for (int c = 0; c < 3; ++c)
            ka[c][k] = m->ka[c], ks[c][k] = m->ks[c];
        ns[k] = m->ns;
        ni[k] = (int)glint_powi_of(m->ns);
        cut[k] = GLINT_CULL ? m->spec_cut : 0.0f;
        fr[k] = m->fresnel ? -1 : 0;
        two[k] = m->double_sided ? -1 : 0;
    }
#define GLINT_VLOAD GLINT_VN(vload)
    vm->kar = GLINT_VLOAD(0, ka[0]), vm->kag = GLINT_VLOAD(0, ka[1]);
    vm->kab = GLINT_VLOAD(0, ka[2]);
    vm->ksr = GLINT_VLOAD(0, ks[0]), vm->ksg = GLINT_VLOAD(0, ks[1]);
    vm->ksb = GLINT_VLOAD(0, ks[2]);
    vm->ns = GLINT_VLOAD(0, ns);
    vm->cut = GLINT_VLOAD(0, cut);
    vm->fresnel = GLINT_VLOAD(0, fr);
    *two_sided = GLINT_VLOAD(0, two);
    bool same = true, some = ni[0] != 0;
    for (int k = 1; k < GLINT_LANES; ++k)
        same = same && ni[k] == ni[0], some = some || ni[k] != 0;
    vm->nsv = GLINT_VLOAD(0, ni);
#undef GLINT_VLOAD
    vm->nsi = same ? (uint)ni[0] : 0u;
    vm->mixed = some && !vm->nsi;
}

/* 8 points to light: position, unit normal, unit V towards the viewer,
 * N.V, diffuse colour and material. */
typedef struct glint_vpoint {
    glint_vf px, py, pz, nx, ny, nz, vx, vy, vz, ndv, kdr, kdg, kdb;
    glint_vf vv1; /* 1 + |V|^2: 2, or 1 where V = 0 */
    glint_vmaterial m;
} glint_vpoint;

/* The sums of one block over the lights (see the top of the file). */
typedef struct glint_vsum {
    glint_vf dr, dg, db, sr, sg, sb;
} glint_vsum;

/* Fills p: V from the points towards the viewer (or the infinite viewer's
 * constant direction) and N.V. The eye vector is scaled by its largest
 * component before its length is taken, so that no squared length
 * overflows or underflows (an eye 1e20 away, or 1e-25 away, still gives a
 * unit V); the eye exactly at the point gives V = 0. */
GLINT_INLINE void glint_vpoint_init(__constant glint_gpu_view *view, glint_vf px, glint_vf py,
                                    glint_vf pz, glint_vf nx, glint_vf ny, glint_vf nz,
                                    glint_vf kdr, glint_vf kdg, glint_vf kdb,
                                    const glint_vmaterial *m, glint_vpoint *p)
{
    p->px = px, p->py = py, p->pz = pz, p->nx = nx, p->ny = ny, p->nz = nz;
    p->kdr = kdr, p->kdg = kdg, p->kdb = kdb, p->m = *m;
#if GLINT_INFINITE_VIEWER
    p->vx = view->to_viewer[0], p->vy = view->to_viewer[1], p->vz = view->to_viewer[2];
#else
    glint_vf x = view->eye[0] - px, y = view->eye[1] - py, z = view->eye[2] - pz;
    const glint_vf s = glint_vmax(glint_vmax(fabs(x), fabs(y)), fabs(z));
    const glint_vf is = select((glint_vf)0.0f, 1.0f / s, s >= 1.17549435e-38f);
    x *= is, y *= is, z *= is; /* the largest component is +-1 */
    const glint_vf l2 = x * x + y * y + z * z;
    const glint_vf inv = select((glint_vf)0.0f, 1.0f / sqrt(l2), l2 > 0.0f);
    p->vx = x * inv, p->vy = y * inv, p->vz = z * inv;
#endif
    p->ndv = nx * p->vx + ny * p->vy + nz * p->vz;
    p->vv1 = 1.0f + (p->vx * p->vx + p->vy * p->vy + p->vz * p->vz);
}

GLINT_INLINE void glint_vsum_zero(glint_vsum *a)
{
    a->dr = a->dg = a->db = a->sr = a->sg = a->sb = 0.0f;
}

/* Direction and attenuation f (with the spot factor) of one positional
 * light at 8 points: L = e il, unit (or 0 where d = 0). The callers take
 * their cosines as (N.e) il, so that L itself is never formed. */
GLINT_INLINE void glint_positional8(const glint_gpu_light *l, uint type, uint att,
                                    const glint_vpoint *p, glint_vf *oex, glint_vf *oey,
                                    glint_vf *oez, glint_vf *oil, glint_vf *of)
{
    const glint_vf zero = 0.0f;
    const glint_vf dx = l->p[0] - p->px, dy = l->p[1] - p->py, dz = l->p[2] - p->pz;
    glint_vf d2 = dx * dx + dy * dy + dz * dz;
    glint_vf inv = glint_vrsqrt(d2); /* 1 / |d| */
    glint_vf ex = dx, ey = dy, ez = dz, il = inv;
    glint_vf f = select((glint_vf)1e4f, inv * inv, d2 > 1e-4f); /* 1 / max(d2, 1e-4) */
    glint_vf dist = d2 * inv;
    const glint_vi odd = (d2 < 1e-30f) | (d2 > 1e30f);
    if (glint_any(odd)) {
        /* |d|^2 out of float range, or d = 0: scale d by its largest
         * component first (a light beyond 1e15 or within 1e-15 of the
         * point); d below 1.2e-38 counts as d = 0, which has no direction:
         * L = 0, f = 0 */
        const glint_vf s = glint_vmax(glint_vmax(fabs(dx), fabs(dy)), fabs(dz));
        const glint_vi some = s >= 1.17549435e-38f;
        const glint_vf is = select(zero, 1.0f / s, some);
        const glint_vf sx = dx * is, sy = dy * is, sz = dz * is;
        const glint_vf q = sx * sx + sy * sy + sz * sz; /* in [1, 3] */
        const glint_vf iq = select(zero, 1.0f / sqrt(q), some);
        const glint_vf id = iq * is, sd = s * (q * iq); /* 1 / |d|, |d| */
        ex = select(ex, sx, odd), ey = select(ey, sy, odd), ez = select(ez, sz, odd);
        il = select(il, iq, odd);
        inv = select(inv, id, odd);
        dist = select(dist, sd, odd);
        d2 = select(d2, sd * sd, odd); /* may be inf */
        const glint_vf fo = select((glint_vf)1e4f, id * id, sd > 1e-2f);
        f = select(f, select(zero, fo, some), odd);
    }
#if GLINT_HAS_RANGE
    if (att == GLINT_A_RANGE) {
        const glint_vf r = d2 * l->inv_range2, w = glint_vsat(1.0f - r * r);
        f *= w * w;
    }
#endif
#if GLINT_HAS_EMPIRICAL
    if (att == GLINT_A_EMPIRICAL) { /* Horner: no inf * 0 for huge d */
        const glint_vf e = 1.0f / (l->a[0] + dist * (l->a[1] + l->a[2] * dist));
        f = select(zero, select((glint_vf)1.0f, e, e < 1.0f), inv > 0.0f);
    }
#endif
#if GLINT_HAS_SPOT_SMOOTH || GLINT_HAS_SPOT_WARN
    if (type != GLINT_L_POINT) {
        const glint_vf cd = -(l->axis[0] * ex + l->axis[1] * ey + l->axis[2] * ez) * il;
#if GLINT_HAS_SPOT_WARN
#if GLINT_HAS_SPOT_SMOOTH
        if (type == GLINT_L_SPOT_WARN)
#endif
        {
            const glint_vi inside = (cd >= l->cos_outer) & (cd > 0.0f);
            if (GLINT_CULL && !glint_any(inside)) {
                f = zero; /* outside the cone everywhere */
            } else {
                /* p = 1 (area light samples): the cosine itself */
                const uint pi = glint_powi_of(l->warn_p);
                const glint_vf w = pi == 1u ? cd
                                   : pi      ? glint_vpowi(cd, pi)
                                             : glint_vpow(cd, (glint_vf)l->warn_p);
                f = select(zero, f * w, inside);
            }
        }
#endif
#if GLINT_HAS_SPOT_SMOOTH
#if GLINT_HAS_SPOT_WARN
        else
#endif
        {
            const glint_vf t = glint_vsat((cd - l->cos_outer) * l->spot_scale);
            f *= t * t;
        }
#endif
    }
#endif
    *oex = ex, *oey = ey, *oez = ez, *oil = il, *of = f;
}

/* The specular cosine cs (Blinn's N.H, Phong's V.R) where *has_s, and L.H
 * (Schlick) where *has_h, of a light direction L = e il (unit, or 0) with
 * N.L = ndl at 8 points. With unit L and V, |L + V|^2 = |V|^2 + 1 + 2 L.V,
 * N.(L + V) = N.L + N.V and L.(L + V) = 1 + L.V, so H is never formed:
 * one dot product instead of three. Where L.V < -1/2 (H short, from
 * nearly opposite L and V) the sum 1 + L.V would lose up to 1/|L + V| of
 * its bits more than the vector sum does, so those lanes take the sum L + V
 * itself. With an infinite viewer and a directional light, H is the same
 * for every point: the caller passes it (glint_spec8_const). */
GLINT_INLINE void glint_spec8(const glint_vpoint *p, glint_vf ex, glint_vf ey, glint_vf ez,
                              glint_vf il, glint_vf ndl, glint_vf *cs, glint_vi *has_s,
                              glint_vf *ldh, glint_vi *has_h)
{
    const glint_vf ldv = (p->vx * ex + p->vy * ey + p->vz * ez) * il;
#if GLINT_PHONG
    *cs = 2.0f * ndl * p->ndv - ldv; /* V.R */
    *has_s = (glint_vi)-1;
#endif
#if !GLINT_PHONG || GLINT_HAS_FRESNEL
    glint_vf hh = p->vv1 + 2.0f * ldv, ndh = ndl + p->ndv, ldhn = 1.0f + ldv;
    const glint_vi opposite = ldv < -0.5f;
    if (glint_any(opposite)) {
        const glint_vf hx = ex * il + p->vx, hy = ey * il + p->vy, hz = ez * il + p->vz;
        hh = select(hh, hx * hx + hy * hy + hz * hz, opposite);
        ndh = select(ndh, p->nx * hx + p->ny * hy + p->nz * hz, opposite);
        ldhn = select(ldhn, (ex * hx + ey * hy + ez * hz) * il, opposite);
    }
    *has_h = hh > 1e-12f; /* |L + V| > 1e-6 */
    const glint_vf ihl = glint_vrsqrt(hh);
#if !GLINT_PHONG
    *cs = ndh * ihl;
    *has_s = *has_h;
#endif
#if GLINT_HAS_FRESNEL
    *ldh = ldhn * ihl;
#else
    *ldh = 0.0f;
#endif
#else
    *has_h = (glint_vi)0, *ldh = 0.0f;
#endif
}

/* The same for the constant H of a directional light and an infinite
 * viewer: h = L + V (scalars). */
GLINT_INLINE void glint_spec8_const(const glint_vpoint *p, float lx, float ly, float lz,
                                    glint_vf ndl, glint_vf *cs, glint_vi *has_s, glint_vf *ldh,
                                    glint_vi *has_h)
{
    const float hx = lx + p->vx.s0, hy = ly + p->vy.s0, hz = lz + p->vz.s0;
    const float hh = hx * hx + hy * hy + hz * hz;
    const bool ok = hh > 1e-12f;
    const float ihl = ok ? 1.0f / sqrt(hh) : 0.0f;
    *has_h = (glint_vi)(ok ? -1 : 0);
#if GLINT_PHONG
    *cs = 2.0f * ndl * p->ndv - (lx * p->vx.s0 + ly * p->vy.s0 + lz * p->vz.s0);
    *has_s = (glint_vi)-1;
#else
    *cs = p->nx * (hx * ihl) + p->ny * (hy * ihl) + p->nz * (hz * ihl);
    *has_s = *has_h;
#endif
    *ldh = (glint_vf)((lx * hx + ly * hy + lz * hz) * ihl);
}

/* W s for one light where spec (s: the specular power times f): adds
 * f I W s to the S sums. */
GLINT_INLINE void glint_add_spec8(const glint_vpoint *p, glint_vsum *a, glint_vf s, glint_vf ldh,
                                  glint_vi has_h, const float *color)
{
#if GLINT_HAS_FRESNEL
    const glint_vi schlick = p->m.fresnel & has_h;
    glint_vf wr = p->m.ksr, wg = p->m.ksg, wb = p->m.ksb;
    if (glint_any(schlick)) {
        const glint_vf x = 1.0f - ldh, x2 = x * x, x5 = x2 * x2 * x;
        wr = select(wr, wr + (1.0f - wr) * x5, schlick);
        wg = select(wg, wg + (1.0f - wg) * x5, schlick);
        wb = select(wb, wb + (1.0f - wb) * x5, schlick);
    }
    a->sr += s * color[0] * wr, a->sg += s * color[1] * wg, a->sb += s * color[2] * wb;
#else
    a->sr += s * color[0], a->sg += s * color[1], a->sb += s * color[2];
#endif
}

/* One light (a private copy) of kind type and attenuation rule att at 8
 * points: adds its terms to *a. */
GLINT_INLINE void glint_light_one(const glint_vpoint *p, glint_vsum *a, const glint_gpu_light *l,
                                  uint type, uint att)
{
    const glint_vf zero = 0.0f;
    glint_vf ex, ey, ez, il, f;
    bool directional = false;
#if GLINT_HAS_DIRECTIONAL
#if GLINT_HAS_POSITIONAL
    directional = type == GLINT_L_DIRECTIONAL;
#else
    directional = true;
#endif
    if (directional)
        ex = l->p[0], ey = l->p[1], ez = l->p[2], il = 1.0f, f = 1.0f;
#endif
#if GLINT_HAS_POSITIONAL
    if (!directional)
        glint_positional8(l, type, att, p, &ex, &ey, &ez, &il, &f);
#endif
    const glint_vf ndl = (p->nx * ex + p->ny * ey + p->nz * ez) * il;
    /* f (finite, >= 0) where N.L > 0: a lane has terms where fl > 0 */
    const glint_vf fl = select(zero, f, ndl > 0.0f);
    const glint_vi lit = fl > 0.0f;
    if (GLINT_CULL && !glint_any(lit))
        return; /* every term is exactly 0 in every lane */
#if GLINT_HAS_DIFFUSE
    const glint_vf d = fl * ndl;
    a->dr += d * l->color[0], a->dg += d * l->color[1], a->db += d * l->color[2];
#endif
#if GLINT_HAS_SPECULAR
    glint_vf cs, ldh;
    glint_vi has_s, has_h;
#if GLINT_INFINITE_VIEWER && GLINT_HAS_DIRECTIONAL
    if (directional)
        glint_spec8_const(p, l->p[0], l->p[1], l->p[2], ndl, &cs, &has_s, &ldh, &has_h);
    else
#endif
        glint_spec8(p, ex, ey, ez, il, ndl, &cs, &has_s, &ldh, &has_h);
    /* cs <= cut: the power underflows to exactly 0 (cut >= 0, so cs > 0).
     * The lanes without a term compare 0 instead: one float compare gives
     * the mask (an AND of integer masks here became pack and byte-mask
     * instructions) */
    const glint_vi spec = select(zero, cs, lit & has_s) > p->m.cut;
    if (GLINT_CULL && !glint_any(spec))
        return; /* no specular term in any lane */
    const glint_vf sk = fl * select(zero, glint_vpow_ns(&p->m, cs), spec);
    glint_add_spec8(p, a, sk, ldh, has_h, l->color);
#endif
}

/* A bound on the 8 points of a block, for skipping the lights that are
 * exactly dark at all of them: the sphere (c, r) around the positions and
 * the cone of the normals (unit axis a, half angle with cosine ca and sine
 * sa; cone = false where they spread past 90 degrees or are longer than
 * 1). */
typedef struct glint_vbound {
    float cx, cy, cz, r, ax, ay, az, ca, sa;
    bool cone;
} glint_vbound;

GLINT_INLINE float glint_hsum(glint_vf x)
{
#if GLINT_LANES == 16
    const float8 x8 = x.lo + x.hi;
#else
    const float8 x8 = x;
#endif
    const float4 a = x8.lo + x8.hi;
    const float2 b = a.lo + a.hi;
    return b.x + b.y;
}

/* The bound of the block p over its lanes with finite positions (the
 * loader rejects others; per-pixel shading's uncovered lanes, whose results
 * are dropped, may hold anything). The sphere is the box's, its radius
 * rounded up; the cone's cosine is lowered by 1e-4, far above the rounding
 * of the normals and of this arithmetic. A NaN in the normals' sum leaves
 * no cone. */
GLINT_INLINE void glint_vbound_init(const glint_vpoint *p, glint_vbound *b)
{
    const float cx = 0.5f * (glint_hmax(p->px) - glint_hmax(-p->px));
    const float cy = 0.5f * (glint_hmax(p->py) - glint_hmax(-p->py));
    const float cz = 0.5f * (glint_hmax(p->pz) - glint_hmax(-p->pz));
    const glint_vf dx = p->px - cx, dy = p->py - cy, dz = p->pz - cz;
    b->cx = cx, b->cy = cy, b->cz = cz;
    b->r = sqrt(glint_hmax(dx * dx + dy * dy + dz * dz)) * 1.00001f + 1e-30f;
    float ax = glint_hsum(p->nx), ay = glint_hsum(p->ny), az = glint_hsum(p->nz);
    const float al = sqrt(ax * ax + ay * ay + az * az);
    const float ia = al > 1e-3f ? 1.0f / al : 0.0f;
    ax *= ia, ay *= ia, az *= ia;
    b->ax = ax, b->ay = ay, b->az = az;
    const float ca = -glint_hmax(-(p->nx * ax + p->ny * ay + p->nz * az)) - 1e-4f;
    const float nn = glint_hmax(p->nx * p->nx + p->ny * p->ny + p->nz * p->nz);
    b->cone = al > 1e-3f && ca > 0.0f && nn < 1.00001f;
    b->ca = ca;
    b->sa = sqrt(fmax(0.0f, 1.0f - ca * ca));
}

/* The other side of the block (two-sided materials): the normals flipped,
 * and the bound's cone with them (the same bits as glint_vbound_init of
 * the flipped block: negation is exact). */
GLINT_INLINE void glint_vpoint_flip(glint_vpoint *p)
{
    p->nx = -p->nx, p->ny = -p->ny, p->nz = -p->nz, p->ndv = -p->ndv;
}

GLINT_INLINE void glint_vbound_flip(glint_vbound *b)
{
    b->ax = -b->ax, b->ay = -b->ay, b->az = -b->az;
}

/* The lanes of a glint_gpu_light8 as vectors (the fields the test reads):
 * 8 lights, whatever GLINT_LANES. */
typedef float8 glint_lf;
typedef int8 glint_li;

GLINT_INLINE glint_lf glint_lmax(glint_lf a, glint_lf b)
{
    return select(b, a, a > b);
}

GLINT_INLINE glint_lf glint_lrsqrt(glint_lf x) { return 1.0f / sqrt(x); }

typedef struct glint_lbound8 {
    glint_lf px, py, pz, ax, ay, az, cos_outer, sin_outer, inv_range2;
    glint_li type, att, live;
} glint_lbound8;

/* A bit per light of the group that may add something at the block: live,
 * and not proven exactly dark at every point. Each test leaves a margin of
 * 1e-3 of the distances (1e-3 in the cosines), about a thousand times the
 * float32 rounding of the lanes' own arithmetic, so that no light a lane
 * would see is ever dropped (GLINT_CULL=0, which tests nothing, gives the
 * same bits). With V = q - c from the sphere's centre to the light q:
 *  - behind: the largest N.V over the normal cone is (a.V) ca + |V x a| sa,
 *    and N.(q - p) is at most that + r at every point p of the sphere (for
 *    a directional light, V is its unit direction and r drops out); N.L
 *    <= 0 leaves no term;
 *  - range: every point is further than the range (|V| - r beyond it);
 *  - cone: the sphere lies outside the spot cone, its centre further than
 *    r from the cone's surface, cos_o |V x axis| - t sin_o with t =
 *    -(V.axis) (an underestimate where the apex is nearest: it only skips
 *    less). */
#define GLINT_CLASS_ANY 0xffffffffu /* glint_live8: the kind and rule of each lane */
/* a lane mask: the lanes' test where the class is GLINT_CLASS_ANY, else
 * the class's own answer for all 8 (a constant the compiler folds) */
#define GLINT_CLASS_MASK(C, LANES, WHOLE)                                                        \
    ((C) == GLINT_CLASS_ANY ? (LANES) : (glint_li)((WHOLE) ? -1 : 0))

GLINT_INLINE uint glint_live8(const glint_vbound *b, const glint_lbound8 *g, uint type, uint att)
{
    glint_li live = g->live;
#if GLINT_CULL
    const float tol = 1e-3f;
    const glint_lf zero = 0.0f;
    const glint_lf vx = g->px - b->cx, vy = g->py - b->cy, vz = g->pz - b->cz;
    const glint_lf vv = vx * vx + vy * vy + vz * vz;
    const glint_li finite = (vv < 1e30f) & (glint_li)(b->r < 1e15f ? -1 : 0);
#if GLINT_HAS_DIRECTIONAL
    const glint_li dir = GLINT_CLASS_MASK(type, g->type == (int)GLINT_L_DIRECTIONAL,
                                          type == GLINT_L_DIRECTIONAL);
    const glint_lf wx = select(vx, g->px, dir), wy = select(vy, g->py, dir),
                   wz = select(vz, g->pz, dir), ww = select(vv, (glint_lf)1.0f, dir),
                   rr = select((glint_lf)b->r, zero, dir);
    const glint_li ok = finite | dir;
#else
    const glint_lf wx = vx, wy = vy, wz = vz, ww = vv, rr = b->r;
    const glint_li ok = finite;
#endif
    const glint_lf wl = sqrt(ww), m = tol * (wl + rr);
    glint_li dark = 0;
    if (b->cone) {
        const glint_lf t = b->ax * wx + b->ay * wy + b->az * wz;
        const glint_lf mx = t * b->ca + sqrt(glint_lmax(zero, ww - t * t)) * b->sa + rr;
        dark = ok & (mx < -m);
    }
#if GLINT_HAS_RANGE
    const glint_lf gap = wl - b->r; /* (1 + tol)^2 > 1.002 */
    dark |= finite & GLINT_CLASS_MASK(att, g->att == (int)GLINT_A_RANGE, att == GLINT_A_RANGE) &
            (gap > 0.0f) & (gap * gap * g->inv_range2 > 1.002f);
#endif
#if GLINT_HAS_SPOT_SMOOTH || GLINT_HAS_SPOT_WARN
    const glint_lf t = -(g->ax * vx + g->ay * vy + g->az * vz);
    const glint_lf dcl = g->cos_outer * sqrt(glint_lmax(zero, vv - t * t)) - t * g->sin_outer;
    dark |= finite &
            GLINT_CLASS_MASK(type, g->type >= (int)GLINT_L_SPOT_SMOOTH,
                             type == GLINT_L_SPOT_SMOOTH || type == GLINT_L_SPOT_WARN) &
            (dcl > b->r + m);
#endif
    live &= ~dark;
#endif
    return glint_bits8(live);
}

/* Where the light groups are read from: local memory where the vertex
 * stage stages them (GLINT_LIGHT_TILES), else global memory. A program
 * reads them from one space only. */
#if GLINT_LIGHT_TILES
#define GLINT_LIGHT_SPACE __local
#else
#define GLINT_LIGHT_SPACE __global
#endif

/* GLINT_CLASSES: a bit per class (GLINT_LIGHT_CLASS_KEY) that gets a copy of
 * the light loop of its own, with the kind and rule as constants (their
 * branches and the other classes' tests gone, only the fields the class
 * reads loaded). GLINT_CLASS_OTHER: some group may be of another class, so
 * the general loop (each light's kind and rule as values) is compiled too.
 * A scene gets copies for its classes where it has at most two, for the
 * two with the most lights (and the general loop) where it has more and
 * at least 64 lights, else the general loop alone
 * (glint__scene_kernel_features):
 * the copies buy 3-6% of the vertex stage at 256 lights, and each costs
 * the build about as much as the rest of the vertex kernel. */
#ifndef GLINT_CLASSES
#define GLINT_CLASSES 0
#endif
#ifndef GLINT_CLASS_OTHER
#define GLINT_CLASS_OTHER 1
#endif

/* The live lights of group g at the block, each added to *a, for class
 * (type, att): constants, or GLINT_CLASS_ANY for both (each light's own).
 * The group is tested against the block's bound in one vector pass; its
 * live lights are then visited lowest lane first. */
GLINT_INLINE void glint_light_group(const glint_vpoint *p, const glint_vbound *b, glint_vsum *a,
                                    GLINT_LIGHT_SPACE const glint_gpu_light8 *restrict g,
                                    uint type, uint att)
{
    glint_lbound8 lb;
    lb.px = vload8(0, g->px), lb.py = vload8(0, g->py), lb.pz = vload8(0, g->pz);
    lb.ax = vload8(0, g->ax), lb.ay = vload8(0, g->ay), lb.az = vload8(0, g->az);
    lb.cos_outer = vload8(0, g->cos_outer), lb.sin_outer = vload8(0, g->sin_outer);
    lb.inv_range2 = vload8(0, g->inv_range2);
    lb.type = as_int8(vload8(0, g->type)), lb.att = as_int8(vload8(0, g->att));
    lb.live = as_int8(vload8(0, g->live));
    for (uint live = glint_live8(b, &lb, type, att); live; live &= live - 1) {
        const uint k = glint_lowest(live);
        glint_gpu_light l;
        l.type = g->type[k], l.att = g->att[k];
        l.p[0] = g->px[k], l.p[1] = g->py[k], l.p[2] = g->pz[k];
        l.axis[0] = g->ax[k], l.axis[1] = g->ay[k], l.axis[2] = g->az[k];
        l.color[0] = g->cr[k], l.color[1] = g->cg[k], l.color[2] = g->cb[k];
        l.a[0] = g->a0[k], l.a[1] = g->a1[k], l.a[2] = g->a2[k];
        l.inv_range2 = g->inv_range2[k], l.cos_outer = g->cos_outer[k];
        l.sin_outer = g->sin_outer[k], l.spot_scale = g->spot_scale[k];
        l.warn_p = g->warn_p[k];
        glint_light_one(p, a, &l, type == GLINT_CLASS_ANY ? l.type : type,
                        att == GLINT_CLASS_ANY ? l.att : att);
    }
}

/* Light groups [begin, end) of an ordered list at 8 points: *a gets their
 * D and S sums (from 0), in light order. A group's lights share one class
 * (glint_gpu_light8, lane 0 names it), so the group picks its code once;
 * classes come in runs (the lights are in class order), so the choice is
 * predicted. */
GLINT_INLINE void glint_light_run(const glint_vpoint *p, const glint_vbound *b, glint_vsum *a,
                                  GLINT_LIGHT_SPACE const glint_gpu_light8 *restrict groups,
                                  uint begin, uint end)
{
    glint_vsum_zero(a);
    for (uint gi = begin; gi < end; ++gi) {
        GLINT_LIGHT_SPACE const glint_gpu_light8 *g = &groups[gi];
        const int key = (int)GLINT_LIGHT_CLASS_KEY(g->type[0], g->att[0]);
        /* one test per class the program has a copy for; the others fold away */
#define GLINT_CLASS_COPY(K)                                                                      \
    if ((GLINT_CLASSES >> (K) & 1) && key == (K)) {                                              \
        glint_light_group(p, b, a, g, (uint)(K) >> 2, (uint)(K) & 3u);                           \
        continue;                                                                                \
    }
        GLINT_CLASS_COPY(0) GLINT_CLASS_COPY(1) GLINT_CLASS_COPY(2) GLINT_CLASS_COPY(3)
        GLINT_CLASS_COPY(4) GLINT_CLASS_COPY(5) GLINT_CLASS_COPY(6) GLINT_CLASS_COPY(7)
        GLINT_CLASS_COPY(8) GLINT_CLASS_COPY(9) GLINT_CLASS_COPY(10) GLINT_CLASS_COPY(11)
        GLINT_CLASS_COPY(12) GLINT_CLASS_COPY(13) GLINT_CLASS_COPY(14) GLINT_CLASS_COPY(15)
#undef GLINT_CLASS_COPY
#if GLINT_CLASS_OTHER
        glint_light_group(p, b, a, g, GLINT_CLASS_ANY, GLINT_CLASS_ANY);
#endif
    }
}

GLINT_INLINE void glint_vsum_add(glint_vsum *a, const glint_vsum *b)
{
    a->dr += b->dr, a->dg += b->dg, a->db += b->db;
    a->sr += b->sr, a->sg += b->sg, a->sb += b->sb;
}

/* *a = b in the lanes of m (-1), unchanged elsewhere */
GLINT_INLINE void glint_vsum_select(glint_vsum *a, const glint_vsum *b, glint_vi m)
{
    a->dr = select(a->dr, b->dr, m), a->dg = select(a->dg, b->dg, m);
    a->db = select(a->db, b->db, m), a->sr = select(a->sr, b->sr, m);
    a->sg = select(a->sg, b->sg, m), a->sb = select(a->sb, b->sb, m);
}

#if !GLINT_LIGHT_TILES
/* All lights at 8 points: *a gets the D and S sums. */
GLINT_INLINE void glint_light8(__constant glint_gpu_view *view, const glint_vpoint *p,
                               glint_vsum *a, __global const glint_gpu_light8 *restrict lights)
{
    glint_vsum_zero(a);
#if GLINT_HAS_DIFFUSE || GLINT_HAS_SPECULAR
    /* blocked summation: each chunk of lights sums from 0 and then into the
     * totals, so the float error grows with chunk + lights / chunk terms,
     * not with the number of lights (10^4 random lights: 26 times less) */
    const uint ng = view->num_light_groups, cg = GLINT_LIGHT_CHUNK / 8;
    glint_vbound b;
    glint_vbound_init(p, &b);
    for (uint c = 0; c < ng; c += cg) {
        glint_vsum part;
        glint_light_run(p, &b, &part, lights, c, ng - c < cg ? ng : c + cg);
        glint_vsum_add(a, &part);
    }
#endif
}
#endif

/* The colour of a block from its sums: ka Ia + kd D + ks S (without the
 * ambient term: kd D + ks S, a part to add to a colour). */
GLINT_INLINE void glint_vfinish_part(__constant glint_gpu_view *view, const glint_vpoint *p,
                                     const glint_vsum *a, bool ambient, glint_vf *r, glint_vf *g,
                                     glint_vf *b)
{
    const glint_vmaterial *m = &p->m;
    *r = *g = *b = 0.0f;
    if (ambient)
        *r = m->kar * view->ambient[0], *g = m->kag * view->ambient[1],
        *b = m->kab * view->ambient[2];
#if GLINT_HAS_DIFFUSE
    *r += p->kdr * a->dr, *g += p->kdg * a->dg, *b += p->kdb * a->db;
#endif
#if GLINT_HAS_SPECULAR
#if GLINT_HAS_FRESNEL
    *r += a->sr, *g += a->sg, *b += a->sb;
#else
    *r += m->ksr * a->sr, *g += m->ksg * a->sg, *b += m->ksb * a->sb;
#endif
#endif
}

GLINT_INLINE void glint_vfinish(__constant glint_gpu_view *view, const glint_vpoint *p,
                                const glint_vsum *a, glint_vf *r, glint_vf *g, glint_vf *b)
{
    glint_vfinish_part(view, p, a, true, r, g, b);
}
