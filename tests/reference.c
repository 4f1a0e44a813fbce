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

int ref_pixel(const ref_frame *rf, uint32_t x, uint32_t y, double out[3], double *margin,
              uint32_t *tri)
{
    const glint_scene *s = rf->s;
    const glint_view_setup *vs = rf->vs;
    double px = x + 0.5, py = y + 0.5, best = 0, bq[3] = {0, 0, 0};
    int hit = -1;
    for (uint32_t t = 0; t < s->nt; ++t) {
        const float *b = &rf->box[4 * t];
        if (px < b[0] || px > b[2] || py < b[1] || py > b[3])
            continue;
        double c[3][4], q[3], zw;
        for (int k = 0; k < 3; ++k)
            memcpy(c[k], &rf->clip[4 * s->idx[3 * t + k]], sizeof c[k]);
        if (!ref_bary(c, px, py, rf->width, rf->height, q, &zw) || !(zw > best) || zw > 1)
            continue;
        best = zw, hit = (int)t;
        memcpy(bq, q, sizeof bq);
    }
    if (hit < 0)
        return 0;
    const uint32_t *v = &s->idx[3 * hit];
    const uint32_t mat = s->mat[v[0]]; /* materials are per primitive */
    double P[3] = {0, 0, 0}, N[3] = {0, 0, 0}, kdi[3] = {0, 0, 0}, nl = 0;
    for (int k = 0; k < 3; ++k) {
        const double pk[3] = {s->px[v[k]], s->py[v[k]], s->pz[v[k]]};
        const double nk[3] = {s->nx[v[k]], s->ny[v[k]], s->nz[v[k]]};
        const double kd[3] = {s->kdr[v[k]], s->kdg[v[k]], s->kdb[v[k]]};
        for (int c = 0; c < 3; ++c) {
            P[c] += bq[k] * pk[c];
            N[c] += bq[k] * nk[c];
            kdi[c] += bq[k] * kd[c];
        }
    }
    nl = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    for (int c = 0; c < 3; ++c)
        N[c] = nl > 0 ? N[c] / nl : 0;
    /* two-sided: a back-facing triangle is lit with the flipped normal */
    double c3[3][4];
    for (int k = 0; k < 3; ++k)
        memcpy(c3[k], &rf->clip[4 * v[k]], sizeof c3[k]);
    double det = c3[0][0] * (c3[1][1] * c3[2][3] - c3[2][1] * c3[1][3]) -
                 c3[1][0] * (c3[0][1] * c3[2][3] - c3[2][1] * c3[0][3]) +
                 c3[2][0] * (c3[0][1] * c3[1][3] - c3[1][1] * c3[0][3]);
    if (s->materials[mat].double_sided && det < 0)
        for (int c = 0; c < 3; ++c)
            N[c] = -N[c];
    ref_point(s, vs, P, N, mat, kdi, out, NULL);
    *margin = fmin(bq[0], fmin(bq[1], bq[2]));
    *tri = (uint32_t)hit;
    return 1;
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
