/* reference.c: see reference.h. Straight from ../shared/scene-conventions.md:
 *   I = ka Ia + sum f spot I [kd max(N.L,0) + W max(N.H,0)^ns], specular only
 *   where N.L > 0; W = ks or Schlick ks + (1-ks)(1-L.H)^5; H = norm(L+V), none
 *   when |L+V| ~ 0; Phong: max(V.R,0)^ns, R = 2(N.L)N - L. */
#include <math.h>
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
        double L[3], f = 1;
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
            }
        }
        double ndl = dot3(N, L);
        if (ndl <= 0 || f <= 0)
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
            double term = f * l->color[c] * (m->kd[c] * ndl + W[c] * s);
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

void ref_vertex(const glint_scene *s, const glint_view_setup *vs, uint32_t i, int back,
                double out[3], ref_stats *stats)
{
    const glint_material_desc *md = &s->materials[s->mat[i]];
    ref_material m;
    for (int c = 0; c < 3; ++c) {
        m.ka[c] = md->ka[c];
        m.ks[c] = md->ks[c];
    }
    m.kd[0] = s->kdr[i];
    m.kd[1] = s->kdg[i];
    m.kd[2] = s->kdb[i];
    m.ns = md->ns;
    m.fresnel = md->fresnel != 0;
    double P[3] = {s->px[i], s->py[i], s->pz[i]};
    double sg = back ? -1 : 1;
    double N[3] = {sg * s->nx[i], sg * s->ny[i], sg * s->nz[i]};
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
    ref_shade(P, N, V, &m, lights, nl, Ia, s->settings.specular == GLINT_SPECULAR_PHONG, out,
              stats);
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

uint8_t ref_srgb8(double x)
{
    if (!(x > 0))
        return 0;
    if (x >= 1)
        return 255;
    double v = x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
    return (uint8_t)floor(255 * v + 0.5);
}
