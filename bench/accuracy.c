/* accuracy.c: the float64 per-pixel truth of a scene and the error metrics
 * of the speed-accuracy chart (see bench.h).
 *
 * The truth is the model of the conventions evaluated where the surface
 * really is: a tessellated sphere is drawn by glint as a polyhedron lit at
 * its vertices, while the truth intersects the sphere itself and shades with
 * its exact normal. So the error of a Gouraud image contains both the
 * shading error (highlights missed between vertices) and the geometric one
 * (polygonal silhouettes), as the chart intends. The shading is
 * tests/reference.c's ref_point, the same float64 model the tests check the
 * kernels against. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../host/linalg.h"
#include "../tests/reference.h"
#include "bench.h"

enum { OBJ_PLANE = 0, OBJ_SPHERE = 1 };

typedef struct bench_object {
    int kind;
    double c[3];        /* sphere centre; a point of the plane */
    double r;           /* sphere radius */
    double n[3];        /* plane: unit normal of its front side */
    double u[3], v[3];  /* plane: in-plane unit basis */
    double *hull;       /* plane: convex hull in (u, v), counter-clockwise, 2 doubles each */
    uint32_t nhull;
    uint32_t mat;
    double kd[3];       /* kd x COLOR_0, constant over the component */
    int two_sided;
} bench_object;

struct bench_truth {
    uint32_t width, height;
    bench_object *obj;
    uint32_t nobj;
    glint_view_setup vs;
    double inv_view_proj[16];
    glint_gpu_light *lights; /* copy, for bench_truth_same */
    uint32_t nl;
    glint_scene_settings settings;
    glint_material_desc *materials; /* copy */
    uint32_t nm;
};

/* ------------------------------------------------------------ small vector helpers */

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double out[3])
{
    double r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                   a[0] * b[1] - a[1] * b[0]};
    memcpy(out, r, sizeof r);
}

static double norm3(double v[3])
{
    double l = sqrt(dot3(v, v));
    if (l > 0)
        for (int i = 0; i < 3; ++i)
            v[i] /= l;
    return l;
}

static void vpos(const glint_scene *s, uint32_t i, double p[3])
{
    p[0] = s->px[i], p[1] = s->py[i], p[2] = s->pz[i];
}

static void vnrm(const glint_scene *s, uint32_t i, double n[3])
{
    n[0] = s->nx[i], n[1] = s->ny[i], n[2] = s->nz[i];
}

/* ------------------------------------------------------------ components */

static uint32_t uf_find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]]; /* path halving keeps the trees flat */
        x = parent[x];
    }
    return x;
}

/* Connected components of the triangle mesh: comp[v] (UINT32_MAX for a
 * vertex no triangle uses), *count of them. */
static int components(const glint_scene *s, uint32_t *comp, uint32_t *count)
{
    uint32_t *parent = malloc((size_t)s->nv * sizeof *parent);
    if (!parent)
        return bench_fail("out of memory (%u vertices)", s->nv);
    for (uint32_t v = 0; v < s->nv; ++v) {
        parent[v] = v;
        comp[v] = UINT32_MAX;
    }
    for (uint32_t t = 0; t < s->nt; ++t) {
        uint32_t a = uf_find(parent, s->idx[3 * t]);
        for (int k = 1; k < 3; ++k) {
            uint32_t b = uf_find(parent, s->idx[3 * t + k]);
            if (a != b)
                parent[b] = a;
        }
    }
    /* number the roots of used vertices in vertex order */
    uint32_t n = 0;
    for (uint32_t t = 0; t < 3 * s->nt; ++t) {
        uint32_t v = s->idx[t], root = uf_find(parent, v);
        if (comp[root] == UINT32_MAX)
            comp[root] = n++;
        comp[v] = comp[root];
    }
    free(parent);
    *count = n;
    return 0;
}

/* ------------------------------------------------------------ fitting */

static int cmp_point(const void *a, const void *b)
{
    const double *p = a, *q = b;
    return p[0] < q[0] ? -1 : p[0] > q[0] ? 1 : p[1] < q[1] ? -1 : p[1] > q[1];
}

static double turn(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Andrew's monotone chain; pts (n points, sorted in place) -> hull (malloc'd,
 * counter-clockwise, collinear points dropped). Returns the hull's size. */
static uint32_t convex_hull(double *pts, uint32_t n, double **out)
{
    qsort(pts, n, 2 * sizeof(double), cmp_point);
    double *h = malloc((size_t)(2 * n + 2) * 2 * sizeof(double));
    if (!h)
        return 0;
    uint32_t k = 0;
    for (uint32_t i = 0; i < n; ++i) { /* lower hull */
        while (k >= 2 && turn(&h[2 * (k - 2)], &h[2 * (k - 1)], &pts[2 * i]) <= 0)
            --k;
        memcpy(&h[2 * k++], &pts[2 * i], 2 * sizeof(double));
    }
    for (uint32_t i = n - 1, lo = k + 1; i-- > 0;) { /* upper hull */
        while (k >= lo && turn(&h[2 * (k - 2)], &h[2 * (k - 1)], &pts[2 * i]) <= 0)
            --k;
        memcpy(&h[2 * k++], &pts[2 * i], 2 * sizeof(double));
    }
    *out = h;
    return k > 1 ? k - 1 : k; /* the last point repeats the first */
}

/* Fits component vertices vert[0..n) (triangle area sum area) as a plane or
 * a sphere. Tolerances are a few float32 ulps of the coordinates, far below
 * what any other shape would leave. */
static int fit_component(const glint_scene *s, const uint32_t *vert, uint32_t n, double area,
                         uint32_t id, bench_object *o)
{
    memset(o, 0, sizeof *o);
    uint32_t v0 = vert[0];
    o->mat = s->mat[v0];
    o->kd[0] = s->kdr[v0], o->kd[1] = s->kdg[v0], o->kd[2] = s->kdb[v0];
    o->two_sided = s->materials[o->mat].double_sided != 0;
    double p0[3], n0[3], extent = 0, nspread = 0;
    vpos(s, v0, p0);
    vnrm(s, v0, n0);
    norm3(n0);
    for (uint32_t i = 0; i < n; ++i) {
        uint32_t v = vert[i];
        if (s->mat[v] != o->mat || s->kdr[v] != o->kd[0] || s->kdg[v] != o->kd[1] ||
            s->kdb[v] != o->kd[2])
            return bench_fail("mesh component %u has more than one material or vertex colour: "
                              "no analytic truth", id);
        double p[3], nv[3];
        vpos(s, v, p);
        vnrm(s, v, nv);
        norm3(nv);
        double d[3] = {p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
        double e[3] = {nv[0] - n0[0], nv[1] - n0[1], nv[2] - n0[2]};
        extent = fmax(extent, sqrt(dot3(d, d)));
        nspread = fmax(nspread, sqrt(dot3(e, e)));
    }
    if (nspread < 1e-5) { /* one normal: a plane, if flat */
        double tol = 1e-5 * fmax(extent, 1e-3);
        for (uint32_t i = 0; i < n; ++i) {
            double p[3];
            vpos(s, vert[i], p);
            double d[3] = {p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
            if (fabs(dot3(d, n0)) > tol)
                return bench_fail("mesh component %u has one normal but is not flat", id);
        }
        o->kind = OBJ_PLANE;
        memcpy(o->c, p0, sizeof p0);
        memcpy(o->n, n0, sizeof n0);
        double a[3] = {fabs(n0[0]) < 0.9 ? 1 : 0, fabs(n0[0]) < 0.9 ? 0 : 1, 0};
        cross3(n0, a, o->u);
        norm3(o->u);
        cross3(n0, o->u, o->v);
        double *pts = malloc((size_t)n * 2 * sizeof(double));
        if (!pts)
            return bench_fail("out of memory (%u vertices)", n);
        for (uint32_t i = 0; i < n; ++i) {
            double p[3];
            vpos(s, vert[i], p);
            double d[3] = {p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
            pts[2 * i] = dot3(d, o->u);
            pts[2 * i + 1] = dot3(d, o->v);
        }
        o->nhull = n >= 3 ? convex_hull(pts, n, &o->hull) : 0;
        free(pts);
        if (o->nhull < 3)
            return bench_fail("mesh component %u: planar with no area", id);
        double hull_area = 0;
        for (uint32_t i = 0; i < o->nhull; ++i) {
            const double *a0 = &o->hull[2 * i], *a1 = &o->hull[2 * ((i + 1) % o->nhull)];
            hull_area += 0.5 * (a0[0] * a1[1] - a1[0] * a0[1]);
        }
        /* the hull is the region only when the triangles tile it */
        if (fabs(area - hull_area) > 1e-4 * hull_area)
            return bench_fail("mesh component %u: planar but not convex (triangles %.9g, hull "
                              "%.9g): no analytic truth", id, area, hull_area);
        return 0;
    }
    /* p = c + r n: least squares for (c, r). With P, Nm the means over k
     * vertices, c = P - r Nm and r = (sum n.p - P.sum n) / (k - Nm.sum n). */
    double P[3] = {0, 0, 0}, Ns[3] = {0, 0, 0}, np = 0;
    for (uint32_t i = 0; i < n; ++i) {
        double p[3], nv[3];
        vpos(s, vert[i], p);
        vnrm(s, vert[i], nv);
        norm3(nv);
        for (int c = 0; c < 3; ++c) {
            P[c] += p[c];
            Ns[c] += nv[c];
        }
        np += dot3(nv, p);
    }
    double k = n;
    for (int c = 0; c < 3; ++c)
        P[c] /= k;
    double den = k - dot3(Ns, Ns) / k;
    double r = den > 0 ? (np - dot3(P, Ns)) / den : 0;
    if (!(r > 0))
        return bench_fail("mesh component %u is neither a plane nor an outward sphere: no "
                          "analytic truth", id);
    for (int c = 0; c < 3; ++c)
        o->c[c] = P[c] - r * Ns[c] / k;
    o->r = r;
    double tol = 1e-4 * r + 1e-5 * sqrt(dot3(o->c, o->c)), worst = 0;
    for (uint32_t i = 0; i < n; ++i) {
        double p[3], nv[3];
        vpos(s, vert[i], p);
        vnrm(s, vert[i], nv);
        norm3(nv);
        double d[3];
        for (int c = 0; c < 3; ++c)
            d[c] = p[c] - o->c[c] - r * nv[c];
        worst = fmax(worst, sqrt(dot3(d, d)));
    }
    if (worst > tol)
        return bench_fail("mesh component %u is neither a plane nor a sphere (off by %.3g): no "
                          "analytic truth", id, worst);
    o->kind = OBJ_SPHERE;
    return 0;
}

void bench_truth_free(bench_truth *t)
{
    if (!t)
        return;
    for (uint32_t i = 0; i < t->nobj; ++i)
        free(t->obj[i].hull);
    free(t->obj);
    free(t->lights);
    free(t->materials);
    free(t);
}

int bench_truth_fit(glint_scene *s, uint32_t width, uint32_t height, bench_truth **out)
{
    *out = NULL;
    uint32_t *comp = NULL, *start = NULL, *vert = NULL, count = 0;
    double *area = NULL;
    int rc = -1;
    bench_truth *t = calloc(1, sizeof *t);
    if (!t)
        return bench_fail("out of memory");
    t->width = width;
    t->height = height;
    if (glint__view_setup(s, width, height, &t->vs) != GLINT_OK) {
        bench_fail("no view of the scene at %u x %u", width, height);
        goto done;
    }
    if (!glint__mat4_invert(t->vs.view_proj, t->inv_view_proj)) {
        bench_fail("the view-projection matrix is singular");
        goto done;
    }
    comp = malloc((size_t)(s->nv ? s->nv : 1) * sizeof *comp);
    if (!comp) {
        bench_fail("out of memory (%u vertices)", s->nv);
        goto done;
    }
    if (components(s, comp, &count))
        goto done;
    /* vertices grouped by component (counting sort), triangle areas per component */
    start = calloc((size_t)count + 1, sizeof *start);
    vert = malloc((size_t)(s->nv ? s->nv : 1) * sizeof *vert);
    area = calloc(count ? count : 1, sizeof *area);
    t->obj = calloc(count ? count : 1, sizeof *t->obj);
    if (!start || !vert || !area || !t->obj) {
        bench_fail("out of memory (%u mesh components)", count);
        goto done;
    }
    for (uint32_t v = 0; v < s->nv; ++v)
        if (comp[v] != UINT32_MAX)
            start[comp[v] + 1]++;
    for (uint32_t c = 0; c < count; ++c)
        start[c + 1] += start[c];
    for (uint32_t v = 0; v < s->nv; ++v)
        if (comp[v] != UINT32_MAX)
            vert[start[comp[v]]++] = v;
    for (uint32_t c = count; c > 0; --c) /* the fill advanced each start to the next one */
        start[c] = start[c - 1];
    start[0] = 0;
    for (uint32_t tri = 0; tri < s->nt; ++tri) {
        double a[3], b[3], c[3], e1[3], e2[3], x[3];
        vpos(s, s->idx[3 * tri], a);
        vpos(s, s->idx[3 * tri + 1], b);
        vpos(s, s->idx[3 * tri + 2], c);
        for (int k = 0; k < 3; ++k) {
            e1[k] = b[k] - a[k];
            e2[k] = c[k] - a[k];
        }
        cross3(e1, e2, x);
        area[comp[s->idx[3 * tri]]] += 0.5 * sqrt(dot3(x, x));
    }
    for (uint32_t c = 0; c < count; ++c) {
        if (fit_component(s, &vert[start[c]], start[c + 1] - start[c], area[c], c, &t->obj[c]))
            goto done;
        t->nobj++;
    }
    t->nl = s->nl;
    t->nm = s->nm;
    t->lights = malloc((size_t)(s->nl ? s->nl : 1) * sizeof *t->lights);
    t->materials = malloc((size_t)(s->nm ? s->nm : 1) * sizeof *t->materials);
    if (!t->lights || !t->materials) {
        bench_fail("out of memory");
        goto done;
    }
    memcpy(t->lights, s->lights, (size_t)s->nl * sizeof *t->lights);
    memcpy(t->materials, s->materials, (size_t)s->nm * sizeof *t->materials);
    t->settings = s->settings;
    *out = t;
    t = NULL;
    rc = 0;
done:
    bench_truth_free(t);
    free(comp);
    free(start);
    free(vert);
    free(area);
    return rc;
}

/* The same truth up to float32 noise in the fit (levels of one generated
 * scene differ in tessellation only). */
int bench_truth_same(const bench_truth *a, const bench_truth *b)
{
    if (!a || !b || a->width != b->width || a->height != b->height || a->nobj != b->nobj ||
        a->nl != b->nl || a->nm != b->nm ||
        memcmp(a->vs.view_proj, b->vs.view_proj, sizeof a->vs.view_proj) ||
        memcmp(&a->settings, &b->settings, sizeof a->settings) ||
        memcmp(a->lights, b->lights, (size_t)a->nl * sizeof *a->lights) ||
        memcmp(a->materials, b->materials, (size_t)a->nm * sizeof *a->materials))
        return 0;
    for (uint32_t i = 0; i < a->nobj; ++i) {
        const bench_object *p = &a->obj[i], *q = &b->obj[i];
        double scale = 1 + fabs(p->r) + sqrt(dot3(p->c, p->c));
        if (p->kind != q->kind || p->mat != q->mat || p->two_sided != q->two_sided ||
            memcmp(p->kd, q->kd, sizeof p->kd) || fabs(p->r - q->r) > 1e-6 * scale)
            return 0;
        for (int c = 0; c < 3; ++c)
            if (fabs(p->c[c] - q->c[c]) > 1e-6 * scale || fabs(p->n[c] - q->n[c]) > 1e-9)
                return 0;
        if (p->kind == OBJ_PLANE) { /* same region: same hull corners */
            if (p->nhull != q->nhull)
                return 0;
            for (uint32_t k = 0; k < 2 * p->nhull; ++k)
                if (fabs(p->hull[k] - q->hull[k]) > 1e-6 * scale)
                    return 0;
        }
    }
    return 1;
}

/* ------------------------------------------------------------ tracing */

typedef struct trace_hit {
    int obj; /* -1: background */
    double P[3], N[3];
} trace_hit;

static void unproject(const double m[16], double x, double y, double z, double out[3])
{
    double p[4];
    for (int r = 0; r < 4; ++r)
        p[r] = m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r];
    for (int r = 0; r < 3; ++r)
        out[r] = p[r] / p[3];
}

/* The surface seen through screen point (sx, sy) (pixels, y down): the ray
 * from the near plane (reversed Z: z/w = 1) through z/w = 1/2, nearest hit,
 * dropped beyond the far plane as glint clips it. */
static void trace(const bench_truth *t, double sx, double sy, trace_hit *h)
{
    double x = 2 * sx / t->width - 1, y = 1 - 2 * sy / t->height, o[3], q[3], d[3];
    unproject(t->inv_view_proj, x, y, 1, o);
    unproject(t->inv_view_proj, x, y, 0.5, q);
    for (int c = 0; c < 3; ++c)
        d[c] = q[c] - o[c];
    norm3(d);
    double best = INFINITY;
    h->obj = -1;
    for (uint32_t i = 0; i < t->nobj; ++i) {
        const bench_object *ob = &t->obj[i];
        double tt;
        if (ob->kind == OBJ_SPHERE) {
            double oc[3] = {o[0] - ob->c[0], o[1] - ob->c[1], o[2] - ob->c[2]};
            double b = dot3(oc, d), cc = dot3(oc, oc) - ob->r * ob->r, disc = b * b - cc;
            if (disc < 0)
                continue;
            double sq = sqrt(disc);
            tt = -b - sq > 0 ? -b - sq : -b + sq;
        } else {
            double den = dot3(d, ob->n);
            if (den == 0)
                continue;
            double w[3] = {ob->c[0] - o[0], ob->c[1] - o[1], ob->c[2] - o[2]};
            tt = dot3(w, ob->n) / den;
            if (!(tt > 0 && tt < best))
                continue;
            double p[3], e[3];
            for (int c = 0; c < 3; ++c) {
                p[c] = o[c] + tt * d[c];
                e[c] = p[c] - ob->c[c];
            }
            double pt[2] = {dot3(e, ob->u), dot3(e, ob->v)};
            int inside = 1;
            for (uint32_t k = 0; inside && k < ob->nhull; ++k)
                inside = turn(&ob->hull[2 * k], &ob->hull[2 * ((k + 1) % ob->nhull)], pt) >= 0;
            if (!inside)
                continue;
        }
        if (tt > 0 && tt < best) {
            best = tt;
            h->obj = (int)i;
        }
    }
    if (h->obj < 0)
        return;
    const bench_object *ob = &t->obj[h->obj];
    for (int c = 0; c < 3; ++c)
        h->P[c] = o[c] + best * d[c];
    double clip[4];
    for (int r = 0; r < 4; ++r)
        clip[r] = t->vs.view_proj[r] * h->P[0] + t->vs.view_proj[4 + r] * h->P[1] +
                  t->vs.view_proj[8 + r] * h->P[2] + t->vs.view_proj[12 + r];
    if (clip[2] < 0) { /* beyond the far plane */
        h->obj = -1;
        return;
    }
    if (ob->kind == OBJ_SPHERE) {
        for (int c = 0; c < 3; ++c)
            h->N[c] = (h->P[c] - ob->c[c]) / ob->r;
    } else {
        memcpy(h->N, ob->n, sizeof h->N);
    }
}

/* Linear intensity of a hit, clamped to [0, 1] (what a pixel can show). */
static void shade(const bench_truth *t, glint_scene *s, const trace_hit *h, double out[3])
{
    if (h->obj < 0) {
        out[0] = out[1] = out[2] = 0;
        return;
    }
    const bench_object *ob = &t->obj[h->obj];
    double N[3] = {h->N[0], h->N[1], h->N[2]};
    if (ob->two_sided) { /* seen from behind: lit with the flipped normal */
        double V[3];
        if (t->settings.infinite_viewer) {
            memcpy(V, t->vs.to_viewer, sizeof V);
        } else {
            for (int c = 0; c < 3; ++c)
                V[c] = t->vs.eye[c] - h->P[c];
        }
        if (dot3(N, V) < 0)
            for (int c = 0; c < 3; ++c)
                N[c] = -N[c];
    }
    ref_point(s, &t->vs, h->P, N, ob->mat, ob->kd, out, NULL);
    for (int c = 0; c < 3; ++c)
        out[c] = out[c] > 1 ? 1 : out[c] > 0 ? out[c] : 0;
}

void bench_reference_free(bench_reference *r)
{
    if (!r)
        return;
    free(r->rgb);
    free(r->edge);
    memset(r, 0, sizeof *r);
}

int bench_reference_render(const bench_truth *t, glint_scene *s, bench_reference *out)
{
    memset(out, 0, sizeof *out);
    double t0 = glint__now_ms();
    uint32_t w = t->width, h = t->height;
    size_t np = (size_t)w * h;
    int *corner = malloc((size_t)(w + 1) * (h + 1) * sizeof *corner);
    out->rgb = malloc(np * 3);
    out->edge = calloc(np, 1);
    if (!corner || !out->rgb || !out->edge) {
        free(corner);
        bench_reference_free(out);
        return bench_fail("out of memory (reference image %u x %u)", w, h);
    }
    out->width = w;
    out->height = h;
    for (uint32_t i = 0; i < t->nobj; ++i)
        *(t->obj[i].kind == OBJ_SPHERE ? &out->spheres : &out->planes) += 1;
    trace_hit hit;
    for (uint32_t y = 0; y <= h; ++y)
        for (uint32_t x = 0; x <= w; ++x) {
            trace(t, x, y, &hit);
            corner[(size_t)y * (w + 1) + x] = hit.obj;
        }
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            size_t p = (size_t)y * w + x;
            const int *c0 = &corner[(size_t)y * (w + 1) + x], *c1 = c0 + w + 1;
            double sum[3] = {0, 0, 0}, v[3];
            trace(t, x + 0.5, y + 0.5, &hit);
            int id = hit.obj;
            if (c0[0] == id && c0[1] == id && c1[0] == id && c1[1] == id) {
                shade(t, s, &hit, sum);
            } else { /* a silhouette crosses the pixel: 4x4 samples */
                out->edge[p] = 1;
                for (int j = 0; j < 4; ++j)
                    for (int i = 0; i < 4; ++i) {
                        trace(t, x + (i + 0.5) / 4, y + (j + 0.5) / 4, &hit);
                        shade(t, s, &hit, v);
                        for (int c = 0; c < 3; ++c)
                            sum[c] += v[c] / 16;
                    }
            }
            for (int c = 0; c < 3; ++c)
                out->rgb[3 * p + c] = ref_srgb8(sum[c]);
        }
    free(corner);
    out->ms = glint__now_ms() - t0;
    return 0;
}

/* ------------------------------------------------------------ metrics */

typedef struct error_sum {
    double sq;
    size_t n, n1, n8;
    uint32_t max;
} error_sum;

static void error_finish(const error_sum *a, bench_error_part *e)
{
    double n = (double)a->n;
    e->psnr_db = a->sq > 0 ? 10 * log10(255.0 * 255.0 * 3 * n / a->sq) : INFINITY;
    e->rmse_steps = a->n ? sqrt(a->sq / (3 * n)) : 0;
    e->max_steps = a->max;
    e->over1 = a->n ? a->n1 / n : 0;
    e->over8 = a->n ? a->n8 / n : 0;
}

void bench_error_measure(const bench_reference *ref, const uint8_t *rgb, bench_error *e)
{
    error_sum all = {0}, in = {0};
    size_t np = (size_t)ref->width * ref->height;
    for (size_t p = 0; p < np; ++p) {
        uint32_t dmax = 0;
        double q = 0;
        for (int c = 0; c < 3; ++c) {
            int d = abs((int)rgb[3 * p + c] - (int)ref->rgb[3 * p + c]);
            q += (double)d * d;
            dmax = (uint32_t)d > dmax ? (uint32_t)d : dmax;
        }
        error_sum *part[2] = {&all, ref->edge[p] ? NULL : &in};
        for (int k = 0; k < 2; ++k) {
            if (!part[k])
                continue;
            part[k]->sq += q;
            part[k]->n++;
            part[k]->n1 += dmax > 1;
            part[k]->n8 += dmax > 8;
            part[k]->max = dmax > part[k]->max ? dmax : part[k]->max;
        }
    }
    error_finish(&all, &e->all);
    error_finish(&in, &e->interior);
    e->edge_share = np ? (double)(np - in.n) / np : 0;
}
