/* lighting.cl: the illumination model of the scene conventions, one
 * definition for every stage that lights (the vertex stage now; per-pixel
 * shading later). Scalar arguments, no float3 (PoCL vectorizes scalar code
 * across work-items).
 *
 *   I = ka Ia + sum_i f_i spot_i I_i [kd max(N.L,0) + W_i max(N.H,0)^ns]
 *
 * with the specular term only where N.L > 0, W = ks or Schlick's
 * ks + (1 - ks)(1 - L.H)^5, H = normalize(L + V) (0 when |L + V| ~ 0), or
 * Phong's max(V.R, 0)^ns with R = 2(N.L)N - L. A light exactly at the point
 * (d = 0) has no direction and contributes nothing.
 *
 * Specialization (-D, host/program.c): GLINT_HAS_SPOT, GLINT_HAS_RANGE,
 * GLINT_HAS_EMPIRICAL, GLINT_HAS_FRESNEL, GLINT_PHONG, GLINT_INFINITE_VIEWER. */

/* x^y for x > 0 as exp(y ln x), with Cephes' single-precision polynomials
 * (about 1e-7 relative, before the conditioning |y ln x| that any float pow
 * shares). Pure arithmetic and bit moves, so PoCL vectorizes it; its
 * built-in pow is a scalar library call (4x the vertex stage's time). */
/* clamp to [0, 1] by compares (PoCL's clamp/fmin/fmax builtins stop its
 * vectorizer); NaN gives 0 */
GLINT_INLINE float glint_sat(float x)
{
    x = x > 0.0f ? x : 0.0f;
    return x < 1.0f ? x : 1.0f;
}

GLINT_INLINE float glint_pow(float x, float y)
{
    int e = ((as_int(x) >> 23) & 0xff) - 126;
    float m = as_float((as_int(x) & 0x007fffff) | 0x3f000000); /* [0.5, 1) */
    if (m < 0.70710678f) {
        m += m;
        e -= 1;
    }
    const float f = m - 1.0f, z = f * f;
    float p = 7.0376836292e-2f;
    p = p * f - 1.1514610310e-1f;
    p = p * f + 1.1676998740e-1f;
    p = p * f - 1.2420140846e-1f;
    p = p * f + 1.4249322787e-1f;
    p = p * f - 1.6668057665e-1f;
    p = p * f + 2.0000714765e-1f;
    p = p * f - 2.4999993993e-1f;
    p = p * f + 3.3333331174e-1f;
    const float fe = (float)e;
    const float ln = f + (f * z * p - 2.12194440e-4f * fe - 0.5f * z) + 0.693359375f * fe;
    const float t = y * ln; /* exp(t) */
    if (t < -87.0f)
        return 0.0f;
    const float tc = t < 88.0f ? t : 88.0f, nf = tc * 1.44269504089f;
    const float n = (float)(int)(nf + (nf >= 0.0f ? 0.5f : -0.5f)); /* round, as casts */
    const float r = (t - n * 0.693359375f) + n * 2.12194440e-4f;
    float q = 1.9875691500e-4f;
    q = q * r + 1.3981999507e-3f;
    q = q * r + 8.3334519073e-3f;
    q = q * r + 4.1665795894e-2f;
    q = q * r + 1.6666665459e-1f;
    q = q * r + 5.0000001201e-1f;
    q = q * r * r + r + 1.0f;
    return q * as_float(((int)n + 127) << 23);
}

GLINT_INLINE void glint_shade(float px, float py, float pz, float nx, float ny, float nz,
                        float vx, float vy, float vz, /* unit, towards the viewer */
                        float kdr, float kdg, float kdb, __global const glint_gpu_material *m,
                        __global const glint_gpu_light *lights, uint num_lights,
                        float iar, float iag, float iab, float *outr, float *outg, float *outb)
{
    const float ksr = m->ks[0], ksg = m->ks[1], ksb = m->ks[2], ns = m->ns;
    float cr = m->ka[0] * iar, cg = m->ka[1] * iag, cb = m->ka[2] * iab;
#if GLINT_HAS_FRESNEL
    const uint fresnel = m->fresnel;
#endif
    for (uint i = 0; i < num_lights; ++i) {
        __global const glint_gpu_light *l = &lights[i];
        float lx = l->p[0], ly = l->p[1], lz = l->p[2], f = 1.0f;
        if (l->type != GLINT_L_DIRECTIONAL) {
            float dx = lx - px, dy = ly - py, dz = lz - pz;
            float d2 = dx * dx + dy * dy + dz * dz, dist = sqrt(d2);
            float inv = dist > 0.0f ? 1.0f / dist : 0.0f; /* d = 0: L = 0, no light */
            lx = dx * inv;
            ly = dy * inv;
            lz = dz * inv;
            f = 1.0f / (d2 > 1e-4f ? d2 : 1e-4f);
#if GLINT_HAS_RANGE
            if (l->att == GLINT_A_RANGE) {
                float r = d2 * l->inv_range2, w = glint_sat(1.0f - r * r);
                f *= w * w;
            }
#endif
#if GLINT_HAS_EMPIRICAL
            if (l->att == GLINT_A_EMPIRICAL)
            {
                const float e = 1.0f / (l->a[0] + l->a[1] * dist + l->a[2] * d2);
                f = e < 1.0f ? e : 1.0f;
            }
#endif
#if GLINT_HAS_SPOT
            float cd = -(l->axis[0] * lx + l->axis[1] * ly + l->axis[2] * lz);
            if (l->type == GLINT_L_SPOT_WARN)
                f *= (cd >= l->cos_outer && cd > 0.0f) ? glint_pow(cd, l->warn_p) : 0.0f;
            else if (l->type == GLINT_L_SPOT_SMOOTH) {
                float t = glint_sat((cd - l->cos_outer) * l->spot_scale);
                f *= t * t;
            }
#endif
        }
        float ndl = nx * lx + ny * ly + nz * lz;
        if (ndl <= 0.0f || f <= 0.0f)
            continue;
        float s = 0.0f, wr = ksr, wg = ksg, wb = ksb;
        float hx = lx + vx, hy = ly + vy, hz = lz + vz;
        float hl = sqrt(hx * hx + hy * hy + hz * hz);
#if GLINT_PHONG
        float k2 = 2.0f * ndl;
        float vr = vx * (k2 * nx - lx) + vy * (k2 * ny - ly) + vz * (k2 * nz - lz);
        if (vr > 0.0f)
            s = glint_pow(vr, ns);
#else
        if (hl > 1e-6f) {
            float nh = (nx * hx + ny * hy + nz * hz) / hl;
            if (nh > 0.0f)
                s = glint_pow(nh, ns);
        }
#endif
#if GLINT_HAS_FRESNEL
        if (fresnel && hl > 1e-6f) {
            float x = 1.0f - (lx * hx + ly * hy + lz * hz) / hl, x2 = x * x, x5 = x2 * x2 * x;
            wr = ksr + (1.0f - ksr) * x5;
            wg = ksg + (1.0f - ksg) * x5;
            wb = ksb + (1.0f - ksb) * x5;
        }
#endif
        float fr = f * l->color[0], fg = f * l->color[1], fb = f * l->color[2];
        cr += fr * (kdr * ndl + wr * s);
        cg += fg * (kdg * ndl + wg * s);
        cb += fb * (kdb * ndl + wb * s);
    }
    *outr = cr;
    *outg = cg;
    *outb = cb;
}
