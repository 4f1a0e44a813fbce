/* reference.c: see reference.h. Straight from ../shared/scene-conventions.md:
 *   I = ka Ia + sum f spot I [kd max(N.L,0) + W max(N.H,0)^ns], specular only
 *   where N.L > 0; W = ks or Schlick ks + (1-ks)(1-L.H)^5; H = norm(L+V), none
 *   when |L+V| ~ 0; Phong: max(V.R,0)^ns, R = 2(N.L)N - L. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void ref_shade(const double P[3], const double N[3], const double V[3], const ref_material *m,
               const glint_gpu_light *lights, uint32_t nl, const double Ia[3], int phong,
               double out[3], ref_stats *st)
{
    ref_stats local;
    if (!st)
        st = &local;
    memset(st, 0, sizeof *st);
    for (int c = 0; c < 3; ++c) {
        out[c] = m->ka[c] * Ia[c];
        st->magnitude[c] = fabs(out[c]);
    }
    for (uint32_t i = 0; i < nl; ++i) {
        const glint_gpu_light *l = &lights[i];
        double L[3], f = 1, cond = 0; /* cond: relative sensitivity of the term to float32 rounding */
        if (l->type == GLINT_L_DIRECTIONAL) {
            for (int c = 0; c < 3; ++c)
                L[c] = l->p[c];
        } else {
            double d[3] = {l->p[0] - P[0], l->p[1] - P[1], l->p[2] - P[2]};
            double d2 = dot3(d, d), dist = sqrt(d2);
            if (dist == 0)
                continue; /* no direction: no light */
            for (int c = 0; c < 3; ++c)
                L[c] = d[c] / dist;
            if (l->att == GLINT_A_EMPIRICAL) {
                f = 1 / ((double)l->a[0] + (double)l->a[1] * dist + (double)l->a[2] * d2);
                f = f < 1 ? f : 1;
            } else {
                f = 1 / fmax(d2, 1e-4);
                if (l->att == GLINT_A_RANGE) {
                    double r = d2 * (double)l->inv_range2; /* (d/range)^2 */
                    double w = 1 - r * r;
                    w = w < 0 ? 0 : w > 1 ? 1 : w;
                    f *= w * w;
                }
            }
            double cd = -(l->axis[0] * L[0] + l->axis[1] * L[1] + l->axis[2] * L[2]);
            if (l->type == GLINT_L_SPOT_WARN)
                f *= (cd >= l->cos_outer && cd > 0) ? pow(cd, l->warn_p) : 0;
            else if (l->type == GLINT_L_SPOT_SMOOTH) {
                double t = (cd - l->cos_outer) * (double)l->spot_scale;
                t = t < 0 ? 0 : t > 1 ? 1 : t;
                f *= t * t;
                /* on the ramp, t^2 turns a rounding e of cd into 2 scale e / t
                 * of the term (scale up to 1000): e = 2^-22, two float32 ulps */
                if (t > 0 && t < 1)
                    cond = fmin(1, 2 * (double)l->spot_scale * 0x1p-22 / t);
            }
        }
        double ndl = dot3(N, L);
        const int terminator = fabs(ndl) < 1e-6 && f > 0;
        if ((ndl <= 0 || f <= 0) && !terminator)
            continue;
        double s = 0, W[3] = {m->ks[0], m->ks[1], m->ks[2]};
        double H[3] = {L[0] + V[0], L[1] + V[1], L[2] + V[2]}, hl = sqrt(dot3(H, H));
        if (phong) {
            double R[3] = {2 * ndl * N[0] - L[0], 2 * ndl * N[1] - L[1], 2 * ndl * N[2] - L[2]};
            double vr = dot3(V, R);
            if (vr > 0)
                s = pow(vr, m->ns);
        } else if (hl > 1e-6) {
            double nh = dot3(N, H) / hl;
            if (nh > 0)
                s = pow(nh, m->ns);
        }
        if (s > 0 && m->ns > st->max_ns)
            st->max_ns = m->ns;
        if (m->fresnel && hl > 1e-6) {
            double x = 1 - dot3(L, H) / hl, x5 = x * x * x * x * x;
            for (int c = 0; c < 3; ++c)
                W[c] = m->ks[c] + (1 - m->ks[c]) * x5;
        }
        for (int c = 0; c < 3; ++c) {
            double term = f * l->color[c] * (m->kd[c] * fmax(ndl, 0) + W[c] * s);
            if (terminator)
                st->ambiguous[c] += fabs(term);
            else
                st->ambiguous[c] += cond * fabs(term);
            if (ndl <= 0)
                continue;
            out[c] += term;
            st->magnitude[c] += fabs(term);
        }
    }
}

void ref_clip(const glint_view_setup *vs, const glint_scene *s, uint32_t i, double clip[4])
{
    double p[4] = {s->px[i], s->py[i], s->pz[i], 1};
    for (int r = 0; r < 4; ++r) {
        clip[r] = 0;
        for (int k = 0; k < 4; ++k)
            clip[r] += vs->view_proj[k * 4 + r] * p[k];
    }
}

void ref_point(const glint_scene *s, const glint_view_setup *vs, const double P[3],
               const double N[3], uint32_t mat, const double kd[3], double out[3],
               ref_stats *stats)
{
    const glint_material_desc *md = &s->materials[mat];
    ref_material m;
    for (int c = 0; c < 3; ++c) {
        m.ka[c] = md->ka[c];
        m.ks[c] = md->ks[c];
        m.kd[c] = kd[c];
    }
    m.ns = md->ns;
    m.fresnel = md->fresnel != 0;
    double V[3];
    if (s->settings.infinite_viewer) {
        memcpy(V, vs->to_viewer, sizeof V);
    } else {
        double l = 0;
        for (int c = 0; c < 3; ++c) {
            V[c] = vs->eye[c] - P[c];
            l += V[c] * V[c];
        }
        l = sqrt(l);
        for (int c = 0; c < 3; ++c)
            V[c] = l > 0 ? V[c] / l : 0;
    }
    double Ia[3] = {s->settings.ambient[0], s->settings.ambient[1], s->settings.ambient[2]};
    const glint_gpu_light *lights = vs->use_headlight ? &vs->headlight : s->lights;
    uint32_t nl = vs->use_headlight ? 1 : s->nl;
    ref_shade(P, N, V, &m, lights, nl, Ia, s->settings.specular == GLINT_SPECULAR_MODEL_PHONG, out,
              stats);
}

void ref_vertex(const glint_scene *s, const glint_view_setup *vs, uint32_t i, int back,
                double out[3], ref_stats *stats)
{
    double P[3] = {s->px[i], s->py[i], s->pz[i]};
    double sg = back ? -1 : 1;
    double N[3] = {sg * s->nx[i], sg * s->ny[i], sg * s->nz[i]};
    double kd[3] = {s->kdr[i], s->kdg[i], s->kdb[i]};
    ref_point(s, vs, P, N, s->mat[i], kd, out, stats);
}

int ref_interp(const double clip[3][4], const double c[3][3], double px, double py,
               uint32_t width, uint32_t height, int linear, double eps, double out[3])
{
    double sx[3], sy[3];
    for (int k = 0; k < 3; ++k) {
        if (!(clip[k][3] > 0))
            return 0;
        sx[k] = (clip[k][0] / clip[k][3] * 0.5 + 0.5) * width;
        sy[k] = (0.5 - clip[k][1] / clip[k][3] * 0.5) * height;
    }
    double A = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    if (A == 0)
        return 0;
    double l[3];
    for (int k = 0; k < 3; ++k) {
        int i = (k + 1) % 3, j = (k + 2) % 3;
        l[k] = ((sx[j] - sx[i]) * (py - sy[i]) - (sy[j] - sy[i]) * (px - sx[i])) / A;
        if (l[k] < -eps)
            return 0;
    }
    double q[3], qs = 0;
    for (int k = 0; k < 3; ++k) {
        q[k] = linear ? l[k] : l[k] / clip[k][3];
        qs += q[k];
    }
    for (int ch = 0; ch < 3; ++ch) {
        out[ch] = 0;
        for (int k = 0; k < 3; ++k)
            out[ch] += q[k] / qs * c[k][ch];
    }
    return 1;
}

/* Perspective-correct barycentrics of pixel centre (px, py) in the
 * triangle with clip positions c[3][4]; 0 when outside or degenerate. */
static int ref_bary(const double c[3][4], double px, double py, uint32_t width, uint32_t height,
                    double q[3], double *zw)
{
    double sx[3], sy[3];
    for (int k = 0; k < 3; ++k) {
        if (!(c[k][3] > 0))
            return 0;
        sx[k] = (c[k][0] / c[k][3] * 0.5 + 0.5) * width;
        sy[k] = (0.5 - c[k][1] / c[k][3] * 0.5) * height;
    }
    double A = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    if (A == 0)
        return 0;
    double l[3], qs = 0;
    *zw = 0;
    for (int k = 0; k < 3; ++k) {
        int i = (k + 1) % 3, j = (k + 2) % 3;
        l[k] = ((sx[j] - sx[i]) * (py - sy[i]) - (sy[j] - sy[i]) * (px - sx[i])) / A;
        if (l[k] < 0)
            return 0;
        *zw += l[k] * c[k][2] / c[k][3];
        q[k] = l[k] / c[k][3];
        qs += q[k];
    }
    for (int k = 0; k < 3; ++k)
        q[k] /= qs;
    return 1;
}

void ref_frame_init(ref_frame *rf, const glint_scene *s, const glint_view_setup *vs,
                    uint32_t width, uint32_t height)
{
    rf->s = s, rf->vs = vs, rf->width = width, rf->height = height;
    rf->clip = malloc(sizeof(double) * 4 * (s->nv ? s->nv : 1));
    rf->box = malloc(sizeof(float) * 4 * (s->nt ? s->nt : 1));
    for (uint32_t i = 0; i < s->nv; ++i)
        ref_clip(vs, s, i, &rf->clip[4 * i]);
    for (uint32_t t = 0; t < s->nt; ++t) {
        float *b = &rf->box[4 * t];
        b[0] = b[1] = 1e30f, b[2] = b[3] = -1e30f;
        for (int k = 0; k < 3; ++k) {
            const double *c = &rf->clip[4 * s->idx[3 * t + k]];
            if (!(c[3] > 0)) { /* behind the eye: ref_bary rejects it anyway */
                b[0] = 1e30f, b[2] = -1e30f;
                break;
            }
            double sx = (c[0] / c[3] * 0.5 + 0.5) * width, sy = (0.5 - c[1] / c[3] * 0.5) * height;
            b[0] = fminf(b[0], (float)sx), b[1] = fminf(b[1], (float)sy);
            b[2] = fmaxf(b[2], (float)sx), b[3] = fmaxf(b[3], (float)sy);
        }
    }
}

void ref_frame_free(ref_frame *rf)
{
    free(rf->clip);
    free(rf->box);
}

/* The intensity of triangle t's fragment at perspective-correct
 * barycentrics bq: per pixel, its position, normal (renormalized) and kd
 * lit by ref_point; else (Gouraud) its vertices' reference intensities
 * interpolated. Two-sided: a back-facing triangle is lit with the flipped
 * normal. */
/* Triangle t's world point P and normal N (not renormalized) at the
 * barycentrics bq, and its kd where kd is not NULL. */
static void ref_tri_point(const glint_scene *s, uint32_t t, const double bq[3], double P[3],
                          double N[3], double kd[3])
{
    const uint32_t *v = &s->idx[3 * t];
    for (int c = 0; c < 3; ++c) {
        P[c] = N[c] = 0;
        if (kd)
            kd[c] = 0;
    }
    for (int k = 0; k < 3; ++k) {
        const double pk[3] = {s->px[v[k]], s->py[v[k]], s->pz[v[k]]};
        const double nk[3] = {s->nx[v[k]], s->ny[v[k]], s->nz[v[k]]};
        const double dk[3] = {s->kdr[v[k]], s->kdg[v[k]], s->kdb[v[k]]};
        for (int c = 0; c < 3; ++c) {
            P[c] += bq[k] * pk[c];
            N[c] += bq[k] * nk[c];
            if (kd)
                kd[c] += bq[k] * dk[c];
        }
    }
}

/* The transmission of triangle t's material (0: opaque). */
static double tri_kt(const glint_scene *s, uint32_t t)
{
    return s->materials[s->mat[s->idx[3 * t]]].kt;
}

static void ref_fragment(const ref_frame *rf, uint32_t t, const double bq[3], int per_pixel,
                         double out[3])
{
    const glint_scene *s = rf->s;
    const uint32_t *v = &s->idx[3 * t];
    const uint32_t mat = s->mat[v[0]]; /* materials are per primitive */
    double c3[3][4];
    for (int k = 0; k < 3; ++k)
        memcpy(c3[k], &rf->clip[4 * v[k]], sizeof c3[k]);
    const double det = c3[0][0] * (c3[1][1] * c3[2][3] - c3[2][1] * c3[1][3]) -
                       c3[1][0] * (c3[0][1] * c3[2][3] - c3[2][1] * c3[0][3]) +
                       c3[2][0] * (c3[0][1] * c3[1][3] - c3[1][1] * c3[0][3]);
    const int back = s->materials[mat].double_sided && det < 0;
    if (!per_pixel) {
        for (int c = 0; c < 3; ++c)
            out[c] = 0;
        for (int k = 0; k < 3; ++k) {
            double vi[3];
            ref_vertex(s, rf->vs, v[k], back, vi, NULL);
            for (int c = 0; c < 3; ++c)
                out[c] += bq[k] * vi[c];
        }
        return;
    }
    double P[3], N[3], kdi[3];
    ref_tri_point(s, t, bq, P, N, kdi);
    const double nl = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    for (int c = 0; c < 3; ++c)
        N[c] = nl > 0 ? (back ? -N[c] : N[c]) / nl : 0;
    ref_point(s, rf->vs, P, N, mat, kdi, out, NULL);
}

/* Every fragment at the centre of pixel (x, y) in front of the near plane
 * (at most max of them, into fr), in triangle order. */
typedef struct ref_frag {
    uint32_t t;
    double zw, bq[3];
} ref_frag;

static int ref_fragments(const ref_frame *rf, uint32_t x, uint32_t y, ref_frag *fr, int max)
{
    const glint_scene *s = rf->s;
    const double px = x + 0.5, py = y + 0.5;
    int n = 0;
    for (uint32_t t = 0; t < s->nt && n < max; ++t) {
        const float *b = &rf->box[4 * t];
        if (px < b[0] || px > b[2] || py < b[1] || py > b[3])
            continue;
        double c[3][4];
        for (int k = 0; k < 3; ++k)
            memcpy(c[k], &rf->clip[4 * s->idx[3 * t + k]], sizeof c[k]);
        if (!ref_bary(c, px, py, rf->width, rf->height, fr[n].bq, &fr[n].zw) ||
            !(fr[n].zw > 0) || fr[n].zw > 1)
            continue;
        fr[n++].t = t;
    }
    return n;
}

/* The nearest opaque fragment of fr[0..n) (equal depths: the earlier
 * triangle), -1 where there is none. */
static int nearest_opaque(const glint_scene *s, const ref_frag *fr, int n)
{
    int op = -1;
    for (int i = 0; i < n; ++i)
        if (tri_kt(s, fr[i].t) == 0 && (op < 0 || fr[i].zw > fr[op].zw))
            op = i;
    return op;
}

int ref_pixel(const ref_frame *rf, uint32_t x, uint32_t y, double out[3], double *margin,
              uint32_t *tri)
{
    ref_frag fr[256];
    const int n = ref_fragments(rf, x, y, fr, 256);
    int hit = -1;
    for (int i = 0; i < n; ++i)
        if (hit < 0 || fr[i].zw > fr[hit].zw)
            hit = i;
    if (hit < 0)
        return 0;
    ref_fragment(rf, fr[hit].t, fr[hit].bq, 1, out);
    *margin = fmin(fr[hit].bq[0], fmin(fr[hit].bq[1], fr[hit].bq[2]));
    *tri = fr[hit].t;
    return 1;
}

int ref_surface(const ref_frame *rf, uint32_t x, uint32_t y, double P[3], double N[3],
                uint32_t *tri, double *margin)
{
    const glint_scene *s = rf->s;
    ref_frag fr[1024];
    const int n = ref_fragments(rf, x, y, fr, 1024);
    const int op = nearest_opaque(s, fr, n);
    if (op < 0)
        return 0;
    const double *q = fr[op].bq;
    ref_tri_point(s, fr[op].t, q, P, N, NULL);
    const double l = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    for (int c = 0; c < 3; ++c)
        N[c] = l > 0 ? N[c] / l : 0;
    *tri = fr[op].t;
    *margin = fmin(q[0], fmin(q[1], q[2]));
    return 1;
}

/* Does the segment from o along d, for t in (0, tmax), cross triangle t
 * (Moller-Trumbore, float64)? */
static int ray_hits(const glint_scene *s, uint32_t t, const double o[3], const double d[3],
                    double tmax)
{
    const uint32_t *v = &s->idx[3 * t];
    const double a[3] = {s->px[v[0]], s->py[v[0]], s->pz[v[0]]};
    const double e1[3] = {s->px[v[1]] - a[0], s->py[v[1]] - a[1], s->pz[v[1]] - a[2]};
    const double e2[3] = {s->px[v[2]] - a[0], s->py[v[2]] - a[1], s->pz[v[2]] - a[2]};
    const double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
                         d[0] * e2[1] - d[1] * e2[0]};
    const double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (det == 0)
        return 0;
    const double tv[3] = {o[0] - a[0], o[1] - a[1], o[2] - a[2]};
    const double u = (tv[0] * p[0] + tv[1] * p[1] + tv[2] * p[2]) / det;
    if (u < 0 || u > 1)
        return 0;
    const double qv[3] = {tv[1] * e1[2] - tv[2] * e1[1], tv[2] * e1[0] - tv[0] * e1[2],
                          tv[0] * e1[1] - tv[1] * e1[0]};
    const double w = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) / det;
    if (w < 0 || u + w > 1)
        return 0;
    const double hit = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
    return hit > 0 && hit < tmax;
}

int ref_lit(const glint_scene *s, const glint_gpu_light *l, const double P[3], uint32_t skip)
{
    double d[3], tmax;
    if (l->type == GLINT_L_DIRECTIONAL) {
        for (int c = 0; c < 3; ++c)
            d[c] = l->p[c]; /* towards the light */
        tmax = INFINITY;
    } else {
        for (int c = 0; c < 3; ++c)
            d[c] = l->p[c] - P[c];
        tmax = 1; /* the segment to the light */
    }
    for (uint32_t t = 0; t < s->nt; ++t)
        if (t != skip && tri_kt(s, t) == 0 && ray_hits(s, t, P, d, tmax))
            return 0;
    return 1;
}

void ref_pyramid_build(ref_pyramid *py, const double *img, uint32_t w, uint32_t h)
{
    memset(py, 0, sizeof *py);
    py->lv[0] = malloc((size_t)w * h * 3 * sizeof(double));
    memcpy(py->lv[0], img, (size_t)w * h * 3 * sizeof(double));
    py->w[0] = w, py->h[0] = h;
    int l = 0;
    while (py->w[l] > 1 || py->h[l] > 1) {
        const uint32_t sw = py->w[l], sh = py->h[l], dw = (sw + 1) / 2, dh = (sh + 1) / 2;
        double *d = malloc((size_t)dw * dh * 3 * sizeof *d);
        for (uint32_t y = 0; y < dh; ++y)
            for (uint32_t x = 0; x < dw; ++x) {
                const uint32_t xs[2] = {2 * x, 2 * x + 1 < sw ? 2 * x + 1 : 2 * x};
                const uint32_t ys[2] = {2 * y, 2 * y + 1 < sh ? 2 * y + 1 : 2 * y};
                int cnt = 0;
                double sum[3] = {0, 0, 0};
                for (int b = 0; b < 2; ++b) /* the texels that exist, each once */
                    for (int a = 0; a < 2; ++a) {
                        if ((a && xs[1] == xs[0]) || (b && ys[1] == ys[0]))
                            continue;
                        ++cnt;
                        for (int c = 0; c < 3; ++c)
                            sum[c] += py->lv[l][3 * ((size_t)ys[b] * sw + xs[a]) + c];
                    }
                for (int c = 0; c < 3; ++c)
                    d[3 * ((size_t)y * dw + x) + c] = sum[c] / cnt;
            }
        ++l;
        py->lv[l] = d, py->w[l] = dw, py->h[l] = dh;
    }
    py->levels = l;
}

void ref_pyramid_free(ref_pyramid *py)
{
    for (int l = 0; l <= py->levels; ++l)
        free(py->lv[l]);
    memset(py, 0, sizeof *py);
}

/* Level l bilinear at level-0 position (x, y): texel i of level l covers
 * pixels [i 2^l, (i + 1) 2^l), clamped at the edges. */
static void level_sample(const ref_pyramid *py, int l, double x, double y, double out[3])
{
    const double u = ldexp(x, -l) - 0.5, v = ldexp(y, -l) - 0.5;
    const double fu = u - floor(u), fv = v - floor(v);
    const long w = py->w[l], h = py->h[l];
    long i[2] = {(long)floor(u), (long)floor(u) + 1}, j[2] = {(long)floor(v), (long)floor(v) + 1};
    for (int k = 0; k < 2; ++k) {
        i[k] = i[k] < 0 ? 0 : i[k] > w - 1 ? w - 1 : i[k];
        j[k] = j[k] < 0 ? 0 : j[k] > h - 1 ? h - 1 : j[k];
    }
    for (int c = 0; c < 3; ++c) {
#define TAP(a, b) py->lv[l][3 * ((size_t)j[b] * (size_t)w + (size_t)i[a]) + c]
        out[c] = (1 - fv) * ((1 - fu) * TAP(0, 0) + fu * TAP(1, 0)) +
                 fv * ((1 - fu) * TAP(0, 1) + fu * TAP(1, 1));
#undef TAP
    }
}

void ref_pyramid_read(const ref_pyramid *py, double lod, double x, double y, double out[3])
{
    lod = fmin(fmax(lod, 0), py->levels);
    const int l = (int)floor(lod);
    const double f = lod - l;
    level_sample(py, l, x, y, out);
    if (f > 0) {
        double o1[3];
        level_sample(py, l + 1, x, y, o1);
        for (int c = 0; c < 3; ++c)
            out[c] = (1 - f) * out[c] + f * o1[c];
    }
}

void ref_glass_image(const ref_frame *rf, int per_pixel, int refract, double *out, double *margin)
{
    const glint_scene *s = rf->s;
    const glint_view_setup *vs = rf->vs;
    const uint32_t W = rf->width, H = rf->height;
    const size_t np = (size_t)W * H;
    double *i0 = calloc(np * 3, sizeof *i0), *T = malloc(np * sizeof *T);
    int64_t *nearest = malloc(np * sizeof *nearest);
    double *nbq = malloc(np * 3 * sizeof *nbq);
    ref_frag *fr = malloc(1024 * sizeof *fr);
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            const size_t p = (size_t)y * W + x;
            const int n = ref_fragments(rf, x, y, fr, 1024);
            /* the nearest opaque fragment (equal depths: the earlier triangle) */
            const int op = nearest_opaque(s, fr, n);
            const double zop = op >= 0 ? fr[op].zw : 0;
            const ref_frag opf = op >= 0 ? fr[op] : fr[0];
            /* the transmissive ones in front of it, nearest first (ties: scene order) */
            int m = 0;
            double mg = 1;
            for (int i = 0; i < n; ++i) {
                const int glass = tri_kt(s, fr[i].t) > 0;
                if (i == op || (glass && fr[i].zw > zop))
                    mg = fmin(mg, fmin(fr[i].bq[0], fmin(fr[i].bq[1], fr[i].bq[2])));
                /* glass coplanar with the opaque surface: in front or behind by rounding */
                if (glass && op >= 0 && fabs(fr[i].zw - zop) <= 4e-6 * zop)
                    mg = 0;
                if (glass && fr[i].zw > zop)
                    fr[m++] = fr[i];
            }
            if (op >= 0)
                ref_fragment(rf, opf.t, opf.bq, per_pixel, &i0[3 * p]);
            for (int a = 1; a < m; ++a)
                for (int b = a; b > 0 && fr[b].zw > fr[b - 1].zw; --b) {
                    const ref_frag tmp = fr[b];
                    fr[b] = fr[b - 1], fr[b - 1] = tmp;
                }
            double acc[3] = {0, 0, 0}, tr = 1;
            for (int j = 0; j < m; ++j) {
                const double kt = tri_kt(s, fr[j].t);
                double I[3];
                ref_fragment(rf, fr[j].t, fr[j].bq, per_pixel, I);
                for (int c = 0; c < 3; ++c)
                    acc[c] += tr * (1 - kt) * I[c];
                tr *= kt;
            }
            memcpy(&out[3 * p], acc, sizeof acc);
            T[p] = tr;
            nearest[p] = m ? (int64_t)fr[0].t : -1;
            if (m)
                memcpy(&nbq[3 * p], fr[0].bq, sizeof fr[0].bq);
            margin[p] = n ? mg : -1;
        }
    ref_pyramid py; /* of the opaque image */
    ref_pyramid_build(&py, i0, W, H);
    const double lod_scale = log2((double)(W > H ? W : H));
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            const size_t p = (size_t)y * W + x;
            uint32_t sx = x, sy = y;
            const glint_material_desc *gm =
                nearest[p] >= 0 ? &s->materials[s->mat[s->idx[3 * nearest[p]]]] : NULL;
            if (refract && gm && gm->thickness > 0) {
                /* T = refract(-V, N, 1 / ior) at the nearest layer's point P */
                double P[3], N[3], V[3], nn = 0, vv = 0, c = 0;
                ref_tri_point(s, (uint32_t)nearest[p], &nbq[3 * p], P, N, NULL);
                for (int k = 0; k < 3; ++k) {
                    V[k] = s->settings.infinite_viewer ? vs->to_viewer[k] : vs->eye[k] - P[k];
                    nn += N[k] * N[k], vv += V[k] * V[k];
                }
                if (nn > 0 && vv > 0) {
                    for (int k = 0; k < 3; ++k)
                        N[k] /= sqrt(nn), V[k] /= sqrt(vv), c -= N[k] * V[k];
                    if (c > 0) { /* N faces the viewer */
                        for (int k = 0; k < 3; ++k)
                            N[k] = -N[k];
                        c = -c;
                    }
                    const double eta = 1 / gm->ior, k2 = 1 - eta * eta * (1 - c * c);
                    if (k2 >= 0) {
                        const double b = eta * c + sqrt(k2);
                        double Q[4] = {0, 0, 0, 1}, h[4];
                        for (int k = 0; k < 3; ++k)
                            Q[k] = P[k] + gm->thickness * (-eta * V[k] - b * N[k]);
                        for (int r = 0; r < 4; ++r) {
                            h[r] = 0;
                            for (int k = 0; k < 4; ++k)
                                h[r] += vs->view_proj[k * 4 + r] * Q[k];
                        }
                        const double fx = (h[0] / h[3] * 0.5 + 0.5) * W;
                        const double fy = (0.5 - h[1] / h[3] * 0.5) * H;
                        if (h[3] > 0 && isfinite(fx) && isfinite(fy)) {
                            const double cx = floor(fx), cy = floor(fy);
                            sx = cx < 0 ? 0 : cx > W - 1 ? W - 1 : (uint32_t)cx;
                            sy = cy < 0 ? 0 : cy > H - 1 ? H - 1 : (uint32_t)cy;
                            margin[p] = fmin(margin[p], margin[(size_t)sy * W + sx]);
                        }
                    }
                }
            }
            double I0[3];
            memcpy(I0, &i0[3 * ((size_t)sy * W + sx)], sizeof I0);
            const double g = gm ? fmin(fmax(2 * (double)gm->ior - 2, 0), 1) : 0;
            const double lod = gm ? lod_scale * gm->frost * g : 0;
            if (lod > 0)
                ref_pyramid_read(&py, lod, sx + 0.5, sy + 0.5, I0);
            for (int c = 0; c < 3; ++c)
                out[3 * p + c] += T[p] * I0[c];
        }
    ref_pyramid_free(&py);
    free(i0), free(T), free(nearest), free(nbq), free(fr);
}

uint8_t ref_srgb8(double x)
{
    if (!(x > 0))
        return 0;
    if (x >= 1)
        return 255;
    double v = x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
    return (uint8_t)floor(255 * v + 0.5);
}

int ref_step_error(const uint8_t rgb[3], const double lin[3])
{
    int d = 0;
    for (int c = 0; c < 3; ++c) {
        const int dc = abs((int)rgb[c] - (int)ref_srgb8(lin[c]));
        d = dc > d ? dc : d;
    }
    return d;
}

int ref_covers(const double x[3], const double y[3], int px, int py)
{
    /* in 1/256 pixel units: integers, so every product below is exact */
    double X[3], Y[3];
    for (int k = 0; k < 3; ++k)
        X[k] = x[k] * 256, Y[k] = y[k] * 256;
    double area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (area == 0)
        return 0;
    int o[3] = {0, 1, 2}; /* the vertex order with positive area (y down: clockwise on screen) */
    if (area < 0)
        o[1] = 2, o[2] = 1;
    const double cx = px * 256.0 + 128, cy = py * 256.0 + 128;
    for (int k = 0; k < 3; ++k) {
        int i = o[k], j = o[(k + 1) % 3];
        double dx = X[j] - X[i], dy = Y[j] - Y[i];
        double e = dx * (cy - Y[i]) - dy * (cx - X[i]); /* > 0: the interior side */
        int top_left = dy < 0 || (dy == 0 && dx > 0);
        if (e < 0 || (e == 0 && !top_left))
            return 0;
    }
    return 1;
}
