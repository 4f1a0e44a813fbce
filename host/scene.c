/* scene.c: scene building, validation and features.
 *
 * The scene is kept the way the device wants it: world-space vertices as
 * structure-of-arrays, kd already multiplied by the vertex colour, global
 * triangle indices, lights converted to glint_gpu_light (area lights expanded
 * into their samples). Every builder call validates its input completely
 * before it commits anything, so a failed call leaves the scene as it was.
 * The glTF loader (scene_gltf.cpp) fills scenes through these same calls:
 * there is one validation path. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

#include "linalg.h"
#include "scene.h"

/* Per-vertex and per-triangle buffers are SoA indexed field * stride + i in
 * 32-bit arithmetic on the device (the vertex stage's output has the most
 * vertex fields, the setup records have 24 per triangle; glint_abi.h). The
 * SoA stride rounds the count up to a multiple of 16, which the limits are. */
#define MAX_VERTICES GLINT_MAX_VERTICES
#define MAX_TRIANGLES GLINT_MAX_TRIANGLES
/* Samples of one area light (each becomes a light evaluated at every vertex). */
#define MAX_AREA_SAMPLES (1u << 20)

/* ------------------------------------------------------------ messages */

/* glint__fail with the loader's context ("file.gltf: mesh 2 ...") in front. */
static glint_result scene_fail(const glint_scene *s, glint_result code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static glint_result scene_fail(const glint_scene *s, glint_result code, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (s->log_context)
        return glint__fail(s->ctx, code, "%s: %s", s->log_context, msg);
    return glint__fail(s->ctx, code, "%s", msg);
}

static void scene_log(const glint_scene *s, glint_log_level level, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void scene_log(const glint_scene *s, glint_log_level level, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (s->log_context)
        glint__log(s->ctx, level, "%s: %s", s->log_context, msg);
    else
        glint__log(s->ctx, level, "%s", msg);
}

/* ------------------------------------------------------------ small helpers */

static bool finite3f(const float v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static bool finite3d(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static bool is_zero3(const float v[3]) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

/* Checks that n coefficients are finite and >= 0; what names them in the message. */
static glint_result check_nonneg(const glint_scene *s, const char *what, const float *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!(isfinite(v[i]) && v[i] >= 0)) {
            if (n == 1)
                return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "%s = %g: must be finite and >= 0",
                                  what, (double)v[i]);
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "%s[%d] = %g: must be finite and >= 0",
                              what, i, (double)v[i]);
        }
    return GLINT_OK;
}

/* A desc transform (NULL = identity) as double; false if an element is not finite. */
static bool load_transform(const float *t, double out[16])
{
    for (int i = 0; i < 16; ++i)
        out[i] = t ? t[i] : (i % 5 == 0);
    for (int i = 0; i < 16; ++i)
        if (!isfinite(out[i]))
            return false;
    return true;
}

static void xform_point(const double m[16], const double p[3], double out[3])
{
    for (int i = 0; i < 3; ++i)
        out[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
}

static void xform_dir(const double m[16], const double d[3], double out[3])
{
    for (int i = 0; i < 3; ++i)
        out[i] = m[i] * d[0] + m[4 + i] * d[1] + m[8 + i] * d[2];
}

/* Normalizes v; returns its length (0 leaves v as it was). */
static double normalize3(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0 && isfinite(l))
        for (int i = 0; i < 3; ++i)
            v[i] /= l;
    return l;
}

/* ------------------------------------------------------------ create / destroy */

void glint__scene_changed(glint_scene *s)
{
    static _Atomic uint64_t last; /* every scene of the process draws from it */
    s->generation = atomic_fetch_add(&last, 1) + 1;
}

glint_result glint_scene_create(glint_context *ctx, glint_scene **out)
{
    if (!out)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "glint_scene_create: out is NULL");
    *out = NULL;
    if (!ctx)
        return glint__fail(NULL, GLINT_ERROR_INVALID_ARGUMENT, "glint_scene_create: ctx is NULL");
    glint_scene *s = glint__calloc(ctx, 1, sizeof *s);
    if (!s)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (scene)");
    s->ctx = ctx;
    for (int i = 0; i < 3; ++i) {
        s->bmin[i] = s->glass_bmin[i] = FLT_MAX;
        s->bmax[i] = s->glass_bmax[i] = -FLT_MAX;
    }
    glint__scene_changed(s); /* uploaded_generation 0: never uploaded */
    *out = s;
    return GLINT_OK;
}

void glint__scene_release_device(glint_scene *s)
{
    cl_mem *mems[] = {&s->d_vin, &s->d_vmat, &s->d_idx, &s->d_mat, &s->d_lights, &s->d_tkt};
    for (size_t i = 0; i < sizeof mems / sizeof mems[0]; ++i)
        if (*mems[i]) {
            clReleaseMemObject(*mems[i]);
            *mems[i] = NULL;
        }
    s->d_vstride = s->d_ngroups = 0;
    s->uploaded_generation = 0;
}

void glint_scene_destroy(glint_scene *s)
{
    if (!s)
        return;
    glint__scene_release_device(s);
    const glint_context *ctx = s->ctx;
    void *arrays[] = {s->px,  s->py,  s->pz,  s->nx,  s->ny,        s->nz,    s->kdr,
                      s->kdg, s->kdb, s->mat, s->idx, s->materials, s->lights, s->areas};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i)
        glint__free(ctx, arrays[i]);
    glint__free(ctx, s);
}

/* ------------------------------------------------------------ materials */

/* Feature bits a material brings to the scene once a mesh uses it. */
static uint32_t material_features(const glint_material_desc *m)
{
    uint32_t f = 0;
    if (m->fresnel)
        f |= GLINT_FEATURE_FRESNEL;
    if (m->ks[0] != 0 || m->ks[1] != 0 || m->ks[2] != 0)
        f |= GLINT_FEATURE_SPECULAR;
    if (m->kd[0] != 0 || m->kd[1] != 0 || m->kd[2] != 0)
        f |= GLINT_FEATURE_DIFFUSE;
    if (m->double_sided)
        f |= GLINT_FEATURE_TWO_SIDED;
    if (m->kt > 0)
        f |= GLINT_FEATURE_TRANSMISSION;
    return f;
}

glint_result glint_scene_add_material(glint_scene *s, const glint_material_desc *m_in,
                                      uint32_t *out_index)
{
    if (!s || !m_in)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_add_material: NULL argument");
    glint_material_desc m_v;
    GLINT_TRY(GLINT_STRUCT_IN(s->ctx, m_in, &m_v));
    const glint_material_desc *m = &m_v;
    /* kd first: the glTF loader copies a given kd into a missing ka, and the
     * message must name what the file says */
    GLINT_TRY(check_nonneg(s, "material kd", m->kd, 3));
    GLINT_TRY(check_nonneg(s, "material ka", m->ka, 3));
    GLINT_TRY(check_nonneg(s, "material ks", m->ks, 3));
    GLINT_TRY(check_nonneg(s, "material ns", &m->ns, 1));
    if (!(m->kt >= 0 && m->kt <= 1))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "material kt = %g: must be in [0, 1]",
                          (double)m->kt);
    if (m->ior != 0 && !(isfinite(m->ior) && m->ior > 0))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                          "material ior = %g: must be finite and > 0 (or 0: 1.5)", (double)m->ior);
    GLINT_TRY(check_nonneg(s, "material thickness", &m->thickness, 1));
    if (!(m->frost >= 0 && m->frost <= 1))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "material frost = %g: must be in [0, 1]",
                          (double)m->frost);
    if (s->nm == UINT32_MAX)
        return scene_fail(s, GLINT_ERROR_TOO_LARGE, "too many materials");
    GLINT_TRY(glint__reserve(s->ctx, (void **)&s->materials, &s->cap_m, (size_t)s->nm + 1,
                             sizeof *s->materials));
    glint_material_desc *d = &s->materials[s->nm];
    *d = *m;
    d->fresnel = m->fresnel != 0;
    d->double_sided = m->double_sided != 0;
    if (d->ior == 0)
        d->ior = 1.5f;
    if (out_index)
        *out_index = s->nm;
    s->nm++;
    glint__scene_changed(s);
    return GLINT_OK;
}

/* ------------------------------------------------------------ meshes */

/* Grows the ten vertex arrays together to hold need vertices: all or none,
 * so a failure leaves them as they were. */
static glint_result grow_vertices(glint_scene *s, size_t need)
{
    if (need <= s->cap_v)
        return GLINT_OK;
    size_t n = s->cap_v ? s->cap_v : 256;
    while (n < need)
        n = n > SIZE_MAX / 2 ? need : n * 2;
    float **fields[9] = {&s->px, &s->py, &s->pz, &s->nx, &s->ny, &s->nz, &s->kdr, &s->kdg, &s->kdb};
    void *fresh[10] = {0};
    for (int i = 0; i < 10; ++i) {
        fresh[i] = glint__calloc(s->ctx, n, i < 9 ? sizeof(float) : sizeof(uint32_t));
        if (!fresh[i]) {
            for (int j = 0; j < i; ++j)
                glint__free(s->ctx, fresh[j]);
            return scene_fail(s, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory for %zu vertices",
                              need);
        }
    }
    for (int i = 0; i < 9; ++i) {
        if (s->nv)
            memcpy(fresh[i], *fields[i], s->nv * sizeof(float));
        glint__free(s->ctx, *fields[i]);
        *fields[i] = fresh[i];
    }
    if (s->nv)
        memcpy(fresh[9], s->mat, s->nv * sizeof(uint32_t));
    glint__free(s->ctx, s->mat);
    s->mat = fresh[9];
    s->cap_v = n;
    return GLINT_OK;
}

/* Vertex v of triangle t of the mesh (local index). */
static uint32_t tri_vertex(const glint_mesh_desc *m, uint32_t t, int k)
{
    return m->indices ? m->indices[3 * t + k] : 3 * t + k;
}

glint_result glint_scene_add_mesh(glint_scene *s, const glint_mesh_desc *m_in)
{
    if (!s || !m_in)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_add_mesh: NULL argument");
    glint_mesh_desc m_v;
    GLINT_TRY(GLINT_STRUCT_IN(s->ctx, m_in, &m_v));
    const glint_mesh_desc *m = &m_v;
    const uint32_t nv = m->vertex_count;
    if (nv && !m->positions)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT, "mesh positions are NULL");
    if (m->material >= s->nm)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT,
                          "mesh material %u out of range (the scene has %u materials)", m->material,
                          s->nm);
    if (m->index_count % 3)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT,
                          "mesh index_count %u is not a multiple of 3", m->index_count);
    if (m->index_count && !m->indices)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT,
                          "mesh index_count is %u but indices are NULL", m->index_count);
    if (!m->indices && nv % 3)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT,
                          "non-indexed mesh with %u vertices: needs a multiple of 3", nv);
    const uint32_t ntri = m->indices ? m->index_count / 3 : nv / 3;
    double world[16];
    if (!load_transform(m->transform, world))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "mesh transform has a non-finite element");
    for (uint32_t i = 0; m->indices && i < m->index_count; ++i)
        if (m->indices[i] >= nv)
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                              "mesh index %u (entry %u) out of range: the mesh has %u vertices",
                              m->indices[i], i, nv);
    if (nv == 0)
        return GLINT_OK;
    if ((uint64_t)s->nv + nv > MAX_VERTICES)
        return scene_fail(s, GLINT_ERROR_TOO_LARGE,
                          "%llu vertices in the scene: at most %u are supported",
                          (unsigned long long)s->nv + nv, (unsigned)MAX_VERTICES);
    if ((uint64_t)s->nt + ntri > MAX_TRIANGLES)
        return scene_fail(s, GLINT_ERROR_TOO_LARGE,
                          "%llu triangles in the scene: at most %u are supported",
                          (unsigned long long)s->nt + ntri, (unsigned)MAX_TRIANGLES);
    GLINT_TRY(grow_vertices(s, (size_t)s->nv + nv));
    GLINT_TRY(glint__reserve(s->ctx, (void **)&s->idx, &s->cap_t, (size_t)s->nt + ntri,
                             3 * sizeof(uint32_t)));

    /* Write beyond s->nv / s->nt and commit only at the end: until then the
     * scene's contents are unchanged, whatever fails. */
    glint_result r = GLINT_OK;
    double *acc = NULL;
    const uint32_t base = s->nv;
    float *px = s->px + base, *py = s->py + base, *pz = s->pz + base;
    float *nx = s->nx + base, *ny = s->ny + base, *nz = s->nz + base;
    const glint_material_desc *mat = &s->materials[m->material];
    float lo[3] = {FLT_MAX, FLT_MAX, FLT_MAX}, hi[3] = {-FLT_MAX, -FLT_MAX, -FLT_MAX};
    for (uint32_t i = 0; i < nv; ++i) {
        const float *p = m->positions + 3 * (size_t)i;
        if (!finite3f(p)) {
            r = scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                           "mesh vertex %u has a non-finite position (%g, %g, %g)", i, (double)p[0],
                           (double)p[1], (double)p[2]);
            goto cleanup;
        }
        double q[3], pd[3] = {p[0], p[1], p[2]};
        xform_point(world, pd, q);
        float w[3] = {(float)q[0], (float)q[1], (float)q[2]};
        if (!finite3f(w)) {
            r = scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                           "mesh vertex %u is not finite after the transform (%g, %g, %g)", i, q[0],
                           q[1], q[2]);
            goto cleanup;
        }
        px[i] = w[0];
        py[i] = w[1];
        pz[i] = w[2];
        for (int k = 0; k < 3; ++k) {
            lo[k] = fminf(lo[k], w[k]);
            hi[k] = fmaxf(hi[k], w[k]);
        }
        const float *c = m->colors ? m->colors + 3 * (size_t)i : NULL;
        if (c && !(finite3f(c) && c[0] >= 0 && c[1] >= 0 && c[2] >= 0)) {
            r = scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                           "mesh vertex %u has an invalid colour (%g, %g, %g): must be finite "
                           "and >= 0",
                           i, (double)c[0], (double)c[1], (double)c[2]);
            goto cleanup;
        }
        s->kdr[base + i] = mat->kd[0] * (c ? c[0] : 1);
        s->kdg[base + i] = mat->kd[1] * (c ? c[1] : 1);
        s->kdb[base + i] = mat->kd[2] * (c ? c[2] : 1);
        s->mat[base + i] = m->material;
    }

    /* Given normals go through the inverse transpose. Those that are not
     * finite or come out zero are replaced by computed ones (marked NaN here). */
    double nmat[9];
    bool have_nmat = glint__normal_matrix(world, nmat);
    uint32_t bad = 0;
    bool compute_all = !m->normals || !have_nmat;
    if (m->normals && !have_nmat)
        scene_log(s, GLINT_LOG_LEVEL_INFO,
                  "mesh transform is singular: normals computed from the transformed positions");
    for (uint32_t i = 0; !compute_all && i < nv; ++i) {
        const float *n = m->normals + 3 * (size_t)i;
        double q[3] = {0, 0, 0};
        for (int r3 = 0; r3 < 3; ++r3)
            q[r3] = nmat[r3] * n[0] + nmat[3 + r3] * n[1] + nmat[6 + r3] * n[2];
        double len = normalize3(q);
        if (!(len > 0 && isfinite(len)) || !finite3f(n)) {
            nx[i] = NAN;
            bad++;
            continue;
        }
        nx[i] = (float)q[0];
        ny[i] = (float)q[1];
        nz[i] = (float)q[2];
    }
    if (compute_all || bad) {
        /* Area-weighted smooth normals per vertex index, in world space: the sum
         * of the unnormalized face cross products of the triangles using the
         * vertex (so a non-indexed mesh comes out flat), as the peer does. */
        acc = glint__calloc(s->ctx, (size_t)nv * 3, sizeof *acc);
        if (!acc) {
            r = scene_fail(s, GLINT_ERROR_OUT_OF_MEMORY,
                           "out of host memory for the normals of %u vertices", nv);
            goto cleanup;
        }
        for (uint32_t t = 0; t < ntri; ++t) {
            uint32_t v[3] = {tri_vertex(m, t, 0), tri_vertex(m, t, 1), tri_vertex(m, t, 2)};
            double e1[3] = {(double)px[v[1]] - px[v[0]], (double)py[v[1]] - py[v[0]],
                            (double)pz[v[1]] - pz[v[0]]};
            double e2[3] = {(double)px[v[2]] - px[v[0]], (double)py[v[2]] - py[v[0]],
                            (double)pz[v[2]] - pz[v[0]]};
            double f[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                           e1[0] * e2[1] - e1[1] * e2[0]};
            for (int k = 0; k < 3; ++k)
                for (int j = 0; j < 3; ++j)
                    acc[3 * (size_t)v[k] + j] += f[j];
        }
        for (uint32_t i = 0; i < nv; ++i) {
            if (!compute_all && !isnan(nx[i]))
                continue;
            /* A vertex no non-degenerate triangle uses keeps (0,0,0): N.L is
             * then 0 for every light, so it gets the ambient term only. */
            double *q = acc + 3 * (size_t)i;
            if (!(normalize3(q) > 0) || !finite3d(q))
                q[0] = q[1] = q[2] = 0;
            nx[i] = (float)q[0];
            ny[i] = (float)q[1];
            nz[i] = (float)q[2];
        }
    }
    if (bad)
        scene_log(s, GLINT_LOG_LEVEL_WARNING,
                  "%u of %u mesh normals are zero-length or not finite: replaced by "
                  "computed normals",
                  bad, nv);

    /* no triangles (an index count truncated to 0): s->idx may still be NULL,
     * and NULL + 0 is undefined (found by tests/fuzz) */
    for (uint32_t t = 0; t < ntri; ++t)
        for (int k = 0; k < 3; ++k)
            s->idx[3 * ((size_t)s->nt + t) + k] = base + tri_vertex(m, t, k);

    /* commit */
    s->nv += nv;
    s->nt += ntri;
    if (s->materials[m->material].kt > 0)
        s->transmissive_tris += ntri;
    if (s->materials[m->material].kt > 0 && s->materials[m->material].thickness > 0)
        s->thick_tris += ntri;
    if (s->materials[m->material].kt > 0 && glint__frost_weight(&s->materials[m->material]) > 0)
        s->frost_tris += ntri;
    for (int k = 0; k < 3; ++k) {
        s->bmin[k] = fminf(s->bmin[k], lo[k]);
        s->bmax[k] = fmaxf(s->bmax[k], hi[k]);
        if (s->materials[m->material].kt > 0 && ntri) {
            s->glass_bmin[k] = fminf(s->glass_bmin[k], lo[k]);
            s->glass_bmax[k] = fmaxf(s->glass_bmax[k], hi[k]);
        }
    }
    s->used_features |= material_features(mat);
    if (m->colors)
        s->used_features |= GLINT_FEATURE_VERTEX_COLOR;
    glint__scene_changed(s);
cleanup:
    glint__free(s->ctx, acc);
    return r;
}

/* ------------------------------------------------------------ lights */

static glint_result reserve_lights(glint_scene *s, uint64_t more)
{
    if ((uint64_t)s->nl + more > UINT32_MAX)
        return scene_fail(s, GLINT_ERROR_TOO_LARGE, "too many lights (%llu)",
                          (unsigned long long)s->nl + more);
    return glint__reserve(s->ctx, (void **)&s->lights, &s->cap_l, (size_t)(s->nl + more),
                          sizeof *s->lights);
}

/* colour (all zero = white) times intensity */
static void light_color(const float color[3], double scale, float out[3])
{
    bool white = is_zero3(color);
    for (int i = 0; i < 3; ++i)
        out[i] = (float)((white ? 1.0 : color[i]) * scale);
}

glint_result glint_scene_add_light(glint_scene *s, const glint_light_desc *l_in)
{
    if (!s || !l_in)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_add_light: NULL argument");
    glint_light_desc l_v;
    GLINT_TRY(GLINT_STRUCT_IN(s->ctx, l_in, &l_v));
    const glint_light_desc *l = &l_v;
    if ((unsigned)l->type > GLINT_LIGHT_TYPE_SPOT)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT, "unknown light type %d", (int)l->type);
    if ((unsigned)l->attenuation > GLINT_ATTENUATION_EMPIRICAL)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT, "unknown light attenuation %d",
                          (int)l->attenuation);
    const bool positional = l->type != GLINT_LIGHT_TYPE_DIRECTIONAL;
    if (positional && !finite3f(l->position))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "light position (%g, %g, %g) is not finite",
                          (double)l->position[0], (double)l->position[1], (double)l->position[2]);
    if (!finite3f(l->direction))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                          "light direction (%g, %g, %g) is not finite", (double)l->direction[0],
                          (double)l->direction[1], (double)l->direction[2]);
    GLINT_TRY(check_nonneg(s, "light colour", l->color, 3));
    GLINT_TRY(check_nonneg(s, "light intensity", &l->intensity, 1));
    GLINT_TRY(check_nonneg(s, "light range", &l->range, 1));
    GLINT_TRY(check_nonneg(s, "light attenuation a", l->a, 3));
    if (positional && l->attenuation == GLINT_ATTENUATION_RANGE && !(l->range > 0))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "GLINT_ATTENUATION_RANGE needs a range > 0");
    if (l->type == GLINT_LIGHT_TYPE_SPOT) {
        if (!(l->inner_cone >= 0 && l->inner_cone <= M_PI) ||
            !(l->outer_cone >= 0 && l->outer_cone <= M_PI))
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                              "spot cone angles (inner %g, outer %g) must be in [0, pi]",
                              (double)l->inner_cone, (double)l->outer_cone);
        if (l->warn)
            GLINT_TRY(check_nonneg(s, "spot warn_exponent", &l->warn_exponent, 1));
    }
    double dir[3] = {0, 0, -1}; /* zero = (0,0,-1) */
    if (!is_zero3(l->direction))
        for (int i = 0; i < 3; ++i)
            dir[i] = l->direction[i];
    if (!(normalize3(dir) > 0) || !finite3d(dir))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "light direction cannot be normalized");
    GLINT_TRY(reserve_lights(s, 1));

    glint_gpu_light g;
    memset(&g, 0, sizeof g);
    for (int i = 0; i < 3; ++i)
        g.axis[i] = (float)dir[i];
    light_color(l->color, l->intensity, g.color);
    uint32_t features;
    if (!positional) {
        g.type = GLINT_L_DIRECTIONAL;
        g.att = GLINT_A_NONE; /* directional lights never attenuate */
        for (int i = 0; i < 3; ++i)
            g.p[i] = (float)-dir[i]; /* unit direction towards the light */
        features = GLINT_FEATURE_DIRECTIONAL;
    } else {
        for (int i = 0; i < 3; ++i) {
            g.p[i] = l->position[i];
            g.a[i] = l->a[i];
        }
        glint_attenuation att = l->attenuation;
        if (att == GLINT_ATTENUATION_DEFAULT)
            att = l->range > 0 ? GLINT_ATTENUATION_RANGE : GLINT_ATTENUATION_INVSQ;
        static const uint32_t att_gpu[] = {0, GLINT_A_INVSQ, GLINT_A_RANGE, GLINT_A_EMPIRICAL};
        static const uint32_t att_feature[] = {0, GLINT_FEATURE_ATT_INVSQ, GLINT_FEATURE_ATT_RANGE,
                                               GLINT_FEATURE_ATT_EMPIRICAL};
        g.att = att_gpu[att];
        features = att_feature[att];
        if (l->range > 0)
            g.inv_range2 = (float)(1.0 / ((double)l->range * l->range));
        if (l->type == GLINT_LIGHT_TYPE_POINT) {
            g.type = GLINT_L_POINT;
            features |= GLINT_FEATURE_POINT;
        } else {
            double outer = l->outer_cone == 0 ? M_PI / 4 : l->outer_cone;
            double co = cos(outer), ci = cos(l->inner_cone);
            g.type = l->warn ? GLINT_L_SPOT_WARN : GLINT_L_SPOT_SMOOTH;
            g.cos_outer = (float)co;
            g.sin_outer = (float)sin(outer);
            g.spot_scale = (float)(1.0 / fmax(0.001, ci - co));
            g.warn_p = l->warn ? l->warn_exponent : 0;
            features |= l->warn ? GLINT_FEATURE_SPOT_WARN : GLINT_FEATURE_SPOT_SMOOTH;
        }
    }
    g.casts = l->shadows != 0;
    s->lights[s->nl++] = g;
    s->punctual_lights++;
    s->used_features |= features;
    glint__scene_changed(s);
    return GLINT_OK;
}

/* Writes area light a's n[0] x n[1] samples to out: point lights at the
 * cell centres, each a Warn spot with p = 1 over a 90 degree cone (the
 * emitter's cosine), intensity / (n[0] n[1]) each. */
static glint_result expand_area(glint_scene *s, const glint_area_rec *a, const uint32_t n[2],
                                glint_gpu_light *out)
{
    const uint32_t count = n[0] * n[1];
    glint_gpu_light g;
    memset(&g, 0, sizeof g);
    g.type = GLINT_L_SPOT_WARN;
    g.att = GLINT_A_INVSQ;
    g.cos_outer = 0;
    g.sin_outer = 1;
    g.spot_scale = 1;
    g.warn_p = 1;
    g.casts = a->casts;
    for (int i = 0; i < 3; ++i)
        g.axis[i] = (float)a->axis[i];
    light_color(a->color, (double)a->intensity / count, g.color);
    for (uint32_t j = 0; j < n[1]; ++j)
        for (uint32_t i = 0; i < n[0]; ++i) {
            double local[3] = {((i + 0.5) / n[0] - 0.5) * a->size[0],
                               ((j + 0.5) / n[1] - 0.5) * a->size[1], 0},
                   p[3];
            xform_point(a->world, local, p);
            for (int k = 0; k < 3; ++k)
                g.p[k] = (float)p[k];
            if (!finite3f(g.p))
                return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                                  "area light sample (%u, %u) is not finite in world space", i, j);
            *out++ = g;
        }
    return GLINT_OK;
}

/* The sample grid of area light a under the scene's area_samples knob. */
static void area_grid(const glint_scene *s, const glint_area_rec *a, uint32_t n[2])
{
    n[0] = s->area_samples ? s->area_samples : a->samples[0];
    n[1] = s->area_samples ? s->area_samples : a->samples[1];
}

glint_result glint_scene_add_area_light(glint_scene *s, const glint_area_light_desc *a_in)
{
    if (!s || !a_in)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_add_area_light: NULL argument");
    glint_area_light_desc a_v;
    GLINT_TRY(GLINT_STRUCT_IN(s->ctx, a_in, &a_v));
    const glint_area_light_desc *a = &a_v;
    glint_area_rec rec;
    memset(&rec, 0, sizeof rec);
    if (!load_transform(a->transform, rec.world))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                          "area light transform has a non-finite element");
    GLINT_TRY(check_nonneg(s, "area light extent", a->extent, 2));
    GLINT_TRY(check_nonneg(s, "area light colour", a->color, 3));
    GLINT_TRY(check_nonneg(s, "area light intensity", &a->intensity, 1));
    /* zero (each component) = the default */
    rec.size[0] = a->extent[0] ? a->extent[0] : 1, rec.size[1] = a->extent[1] ? a->extent[1] : 1;
    rec.samples[0] = a->samples[0] ? a->samples[0] : 1;
    rec.samples[1] = a->samples[1] ? a->samples[1] : 1;
    uint32_t n[2];
    area_grid(s, &rec, n);
    if ((uint64_t)n[0] * n[1] > MAX_AREA_SAMPLES)
        return scene_fail(s, GLINT_ERROR_TOO_LARGE,
                          "area light with %u x %u samples: at most %u samples per light", n[0],
                          n[1], MAX_AREA_SAMPLES);
    double down[3] = {0, 0, -1};
    xform_dir(rec.world, down, rec.axis);
    if (!(normalize3(rec.axis) > 0) || !finite3d(rec.axis))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                          "area light transform maps its -Z axis to zero");
    memcpy(rec.color, a->color, sizeof rec.color);
    rec.intensity = a->intensity;
    rec.casts = a->shadows != 0;
    GLINT_TRY(glint__reserve(s->ctx, (void **)&s->areas, &s->cap_a, (size_t)s->nareas + 1,
                             sizeof *s->areas));
    const uint32_t count = n[0] * n[1];
    GLINT_TRY(reserve_lights(s, count));
    GLINT_TRY(expand_area(s, &rec, n, s->lights + s->nl));
    rec.first = s->nl;
    rec.count = count;
    s->areas[s->nareas++] = rec;
    s->nl += count;
    s->area_lights++;
    s->used_features |= GLINT_FEATURE_AREA | GLINT_FEATURE_ATT_INVSQ;
    glint__scene_changed(s);
    return GLINT_OK;
}

glint_result glint_scene_set_area_samples(glint_scene *s, uint32_t n)
{
    if (!s)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_set_area_samples: NULL argument");
    if ((uint64_t)n * n > MAX_AREA_SAMPLES)
        return scene_fail(s, GLINT_ERROR_TOO_LARGE,
                          "%u x %u area light samples: at most %u samples per light", n, n,
                          MAX_AREA_SAMPLES);
    if (n == s->area_samples)
        return GLINT_OK;
    /* the new light list: punctual lights as they are, each area light
     * re-expanded in its place (the scene's order is kept) */
    const uint32_t old = s->area_samples;
    s->area_samples = n;
    uint64_t total = s->nl;
    for (uint32_t k = 0; k < s->nareas; ++k) {
        uint32_t g[2];
        area_grid(s, &s->areas[k], g);
        total += (uint64_t)g[0] * g[1] - s->areas[k].count;
        if ((uint64_t)g[0] * g[1] > MAX_AREA_SAMPLES) {
            s->area_samples = old;
            return scene_fail(s, GLINT_ERROR_TOO_LARGE,
                              "area light %u with %u x %u samples: at most %u per light", k, g[0],
                              g[1], MAX_AREA_SAMPLES);
        }
    }
    if (total > UINT32_MAX) {
        s->area_samples = old;
        return scene_fail(s, GLINT_ERROR_TOO_LARGE, "too many lights (%llu)",
                          (unsigned long long)total);
    }
    glint_gpu_light *lights = glint__calloc(s->ctx, total ? (size_t)total : 1, sizeof *lights);
    if (!lights) {
        s->area_samples = old;
        return scene_fail(s, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (area light samples)");
    }
    uint32_t in = 0, at = 0;
    glint_result r = GLINT_OK;
    for (uint32_t k = 0; k < s->nareas && r == GLINT_OK; ++k) {
        glint_area_rec *a = &s->areas[k];
        if (a->first > in) /* s->lights may be NULL where there are none to copy */
            memcpy(lights + at, s->lights + in, (size_t)(a->first - in) * sizeof *lights);
        at += a->first - in;
        in = a->first + a->count;
        uint32_t g[2];
        area_grid(s, a, g);
        r = expand_area(s, a, g, lights + at);
        a->first = at;
        a->count = g[0] * g[1];
        at += a->count;
    }
    if (r != GLINT_OK) { /* cannot happen for samples that expanded before; keep the old list */
        glint__free(s->ctx, lights);
        s->area_samples = old;
        return r;
    }
    if (s->nl > in)
        memcpy(lights + at, s->lights + in, (size_t)(s->nl - in) * sizeof *lights);
    glint__free(s->ctx, s->lights);
    s->lights = lights;
    s->nl = (uint32_t)total;
    s->cap_l = (size_t)total;
    glint__scene_changed(s);
    return GLINT_OK;
}

/* ------------------------------------------------------------ camera, settings */

glint_result glint_scene_set_camera(glint_scene *s, const glint_camera_desc *c_in)
{
    if (!s || !c_in)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_set_camera: NULL argument");
    glint_camera_desc c_v;
    GLINT_TRY(GLINT_STRUCT_IN(s->ctx, c_in, &c_v));
    const glint_camera_desc *c = &c_v;
    if ((unsigned)c->type > GLINT_CAMERA_TYPE_ORTHOGRAPHIC)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT, "unknown camera type %d", (int)c->type);
    glint_scene_camera cam;
    memset(&cam, 0, sizeof cam);
    double inv[16];
    if (!load_transform(c->transform, cam.world))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                          "camera transform has a non-finite element");
    if (!glint__mat4_invert(cam.world, inv))
        return scene_fail(s, GLINT_ERROR_INVALID_SCENE, "camera transform is singular");
    cam.type = c->type;
    double zn = c->znear, zf = c->zfar;
    if (c->type == GLINT_CAMERA_TYPE_PERSPECTIVE) {
        double yfov = c->yfov == 0 ? M_PI / 4 : c->yfov;
        if (zn == 0)
            zn = 0.1;
        if (!(yfov > 0 && yfov < M_PI))
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                              "perspective camera yfov = %g: must be in (0, pi)", yfov);
        if (!(zn > 0 && isfinite(zn)))
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                              "perspective camera znear = %g: must be > 0", zn);
        if (!(zf == 0 || (zf > zn && isfinite(zf))))
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                              "perspective camera zfar = %g: must be 0 (infinite) or > znear (%g)",
                              zf, zn);
        cam.yfov = yfov;
    } else {
        /* znear 0 is a valid orthographic near plane: kept as given */
        double ymag = c->ymag == 0 ? 1 : c->ymag;
        if (!(ymag > 0 && isfinite(ymag)))
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                              "orthographic camera ymag = %g: must be > 0", ymag);
        if (!(zn >= 0 && isfinite(zn)))
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                              "orthographic camera znear = %g: must be >= 0", zn);
        if (!(zf > zn && isfinite(zf)))
            return scene_fail(s, GLINT_ERROR_INVALID_SCENE,
                              "orthographic camera zfar = %g: must be > znear (%g)", zf, zn);
        cam.ymag = ymag;
    }
    cam.znear = zn;
    cam.zfar = zf;
    cam.present = true;
    s->camera = cam;
    glint__scene_changed(s);
    return GLINT_OK;
}

glint_result glint_scene_set_settings(glint_scene *s, const glint_scene_settings *st_in)
{
    if (!s || !st_in)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_set_settings: NULL argument");
    glint_scene_settings st_v;
    GLINT_TRY(GLINT_STRUCT_IN(s->ctx, st_in, &st_v));
    const glint_scene_settings *st = &st_v;
    GLINT_TRY(check_nonneg(s, "ambient", st->ambient, 3));
    if ((unsigned)st->specular > GLINT_SPECULAR_MODEL_PHONG)
        return scene_fail(s, GLINT_ERROR_INVALID_ARGUMENT, "unknown specular model %d",
                          (int)st->specular);
    s->settings = *st;
    s->settings.infinite_viewer = st->infinite_viewer != 0;
    s->settings.shadows = st->shadows != 0;
    glint__scene_changed(s);
    return GLINT_OK;
}

/* ------------------------------------------------------------ features, info */

uint32_t glint__scene_features(const glint_scene *s)
{
    uint32_t f = s->used_features; /* lights, used materials, vertex colours */
    f |= s->settings.specular == GLINT_SPECULAR_MODEL_PHONG ? GLINT_FEATURE_PHONG : GLINT_FEATURE_BLINN;
    if (s->settings.infinite_viewer)
        f |= GLINT_FEATURE_INFINITE_VIEWER;
    if (!is_zero3(s->settings.ambient))
        f |= GLINT_FEATURE_AMBIENT;
    if (s->nl == 0)
        f |= GLINT_FEATURE_HEADLIGHT;
    for (uint32_t i = 0; i < s->nl; ++i)
        if (s->lights[i].casts || s->settings.shadows) {
            f |= GLINT_FEATURE_SHADOWS;
            break;
        }
    if (!s->camera.present)
        f |= GLINT_FEATURE_DEFAULT_CAMERA;
    else if (s->camera.type == GLINT_CAMERA_TYPE_ORTHOGRAPHIC)
        f |= GLINT_FEATURE_ORTHOGRAPHIC;
    return f;
}

void glint__scene_kernel_features(const glint_scene *s, glint_kernel_features *k)
{
    uint32_t f = glint__scene_features(s);
    memset(k, 0, sizeof *k);
    k->directional = (f & (GLINT_FEATURE_DIRECTIONAL | GLINT_FEATURE_HEADLIGHT)) != 0;
    k->positional = (f & (GLINT_FEATURE_POINT | GLINT_FEATURE_SPOT_SMOOTH |
                          GLINT_FEATURE_SPOT_WARN | GLINT_FEATURE_AREA)) != 0;
    k->spot_smooth = (f & GLINT_FEATURE_SPOT_SMOOTH) != 0;
    k->spot_warn = (f & (GLINT_FEATURE_SPOT_WARN | GLINT_FEATURE_AREA)) != 0;
    k->range = (f & GLINT_FEATURE_ATT_RANGE) != 0;
    k->empirical = (f & GLINT_FEATURE_ATT_EMPIRICAL) != 0;
    k->diffuse = (f & GLINT_FEATURE_DIFFUSE) != 0;
    /* Schlick's W is not zero where ks is */
    k->specular = (f & (GLINT_FEATURE_SPECULAR | GLINT_FEATURE_FRESNEL)) != 0;
    k->fresnel = (f & GLINT_FEATURE_FRESNEL) != 0;
    k->phong = (f & GLINT_FEATURE_PHONG) != 0;
    k->infinite_viewer = (f & GLINT_FEATURE_INFINITE_VIEWER) != 0;
    k->two_sided = (f & GLINT_FEATURE_TWO_SIDED) != 0;
    k->transparent = s->transmissive_tris > 0;
    /* the light loop's classes: where the scene has at most two classes (the
     * headlight's where it has no lights), a copy for each and no general
     * loop; where it has more and many lights, copies for the two with the
     * most lights and the general loop; else the general loop alone */
    uint32_t count[16] = {0};
    if (!s->nl)
        count[GLINT_LIGHT_CLASS_KEY(GLINT_L_DIRECTIONAL, GLINT_A_NONE)] = 1;
    for (uint32_t i = 0; i < s->nl; ++i)
        count[GLINT_LIGHT_CLASS_KEY(s->lights[i].type, s->lights[i].att)]++;
    k->classes = 0;
    for (int pick = 0; pick < GLINT_CLASS_COPIES; ++pick) {
        int best = -1;
        for (int c = 0; c < 16; ++c)
            if (count[c] && !(k->classes >> c & 1u) && (best < 0 || count[c] > count[best]))
                best = c;
        if (best >= 0)
            k->classes |= 1u << best;
    }
    k->class_other = false;
    for (int c = 0; c < 16; ++c)
        k->class_other |= count[c] && !(k->classes >> c & 1u);
    if (k->class_other && s->nl < GLINT_CLASS_COPIES_LIGHTS)
        k->classes = 0;
}

glint_result glint_scene_get_info(const glint_scene *s, glint_scene_info *out)
{
    if (!s || !out)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_get_info: NULL argument");
    glint_scene_info full = GLINT_SCENE_INFO_INIT, *info = &full;
    info->triangles = s->nt;
    info->vertices = s->nv;
    info->lights = s->nl;
    info->punctual_lights = s->punctual_lights;
    info->area_lights = s->area_lights;
    info->materials = s->nm;
    for (uint32_t i = 0; i < s->nm; ++i)
        info->transmissive_materials += s->materials[i].kt > 0;
    info->features = glint__scene_features(s);
    if (s->nv)
        for (int i = 0; i < 3; ++i) {
            info->bounds_min[i] = s->bmin[i];
            info->bounds_max[i] = s->bmax[i];
        }
    return GLINT_STRUCT_OUT(s->ctx, info, out);
}

const char *glint_feature_name(uint32_t bit)
{
    static const char *const names[] = {
        "point",        "directional",  "spot-smooth",     "spot-warn",    "area",
        "att-invsq",    "att-range",    "att-empirical",   "blinn",        "phong",
        "fresnel",      "specular",     "infinite-viewer", "ambient",      "two-sided",
        "vertex-color", "transmission", "headlight",       "orthographic", "default-camera",
        "diffuse",      "shadows"};
    for (unsigned i = 0; i < sizeof names / sizeof names[0]; ++i)
        if (bit == 1u << i)
            return names[i];
    return NULL;
}

/* ------------------------------------------------------------ loading */

static glint_result load(glint_context *ctx, const void *data, size_t size, const char *base_dir,
                         const char *name, glint_scene **out)
{
    glint_scene *s;
    GLINT_TRY(glint_scene_create(ctx, &s));
    bool glb = size >= 4 && memcmp(data, "glTF", 4) == 0;
    glint_result r = glint__gltf_load(s, data, size, glb, base_dir, name);
    if (r != GLINT_OK) {
        glint_scene_destroy(s);
        return r;
    }
    *out = s;
    return GLINT_OK;
}

/* Reads a whole file with the context's allocator (any kind of file: no size
 * is trusted in advance). */
static glint_result read_file(const glint_context *ctx, const char *path, unsigned char **data,
                              size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return glint__fail(ctx, GLINT_ERROR_IO, "cannot open %s: %s", path, strerror(errno));
    glint_result r = GLINT_OK;
    unsigned char *buf = NULL;
    size_t cap = 0, n = 0;
    for (;;) {
        if (n == cap)
            GLINT_CHECK(r, glint__reserve(ctx, (void **)&buf, &cap, n + 65536, 1));
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f))
                r = glint__fail(ctx, GLINT_ERROR_IO, "cannot read %s: %s", path, strerror(errno));
            break;
        }
    }
cleanup:
    fclose(f);
    if (r != GLINT_OK) {
        glint__free(ctx, buf);
        return r;
    }
    *data = buf;
    *size = n;
    return GLINT_OK;
}

glint_result glint_scene_load_file(glint_context *ctx, const char *path, glint_scene **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_load_file: NULL argument");
    unsigned char *data = NULL;
    size_t size = 0;
    GLINT_TRY(read_file(ctx, path, &data, &size));
    /* relative URIs resolve against the file's directory */
    const char *slash = strrchr(path, '/');
    size_t dlen = slash ? (size_t)(slash - path) + (slash == path) : 1;
    char *dir = glint__alloc(ctx, dlen + 1);
    glint_result r;
    if (!dir) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory");
    } else {
        memcpy(dir, slash ? path : ".", dlen);
        dir[dlen] = 0;
        r = load(ctx, data, size, dir, path, out);
    }
    glint__free(ctx, dir);
    glint__free(ctx, data);
    return r;
}

glint_result glint_scene_load_memory(glint_context *ctx, const void *data, size_t size,
                                     const char *base_dir, glint_scene **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !out || (!data && size))
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_load_memory: NULL argument");
    return load(ctx, data ? data : "", size, base_dir, "<memory>", out);
}
