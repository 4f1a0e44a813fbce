/* upload.c: the scene's device copy: vertex SoA, material index, triangle
 * indices, materials and lights. Re-uploaded when the scene changed since
 * (scene->generation). */
#include <math.h>
#include <string.h>

#include "upload.h"

/* SoA stride: a multiple of 16 elements, so every field starts aligned
 * (n is at most GLINT_MAX_VERTICES or GLINT_MAX_TRIANGLES: no overflow) */

void glint__need_scene(glint_device_need *n, const glint_scene *s)
{
    const uint64_t st = glint__soa_stride(s->nv);
    glint__need_add(n, s->nv ? st * GLINT_VIN_FIELDS * sizeof(float) : 0, "vertex data");
    glint__need_add(n, st * 4, "vertex materials");
    glint__need_add(n, (uint64_t)s->nt * 12, "triangle indices");
    glint__need_add(n, (uint64_t)(s->nm ? s->nm : 1) * sizeof(glint_gpu_material), "materials");
    glint__need_add(n, (uint64_t)glint__light_groups(s->lights, s->nl) * sizeof(glint_gpu_light8),
                    "lights");
    if (s->transmissive_tris)
        glint__need_add(n, (uint64_t)glint__soa_stride(s->nt) * GLINT_TGLASS_FIELDS * sizeof(float),
                        "triangle glass");
}

/* The kernel's light loop (kernels/lighting.cl: glint_light_run) picks
 * the code for each group of 8 lights by its class: kind, attenuation
 * rule, and Warn p = 1 (where the spot factor is the cosine itself). */
static uint32_t light_class(const glint_gpu_light *l)
{
    return (l->type & 3u) * 8u + (l->att & 3u) * 2u + (l->warn_p == 1.0f);
}
#define LIGHT_CLASSES 32u

/* count[c]: the lights of class c */
static void class_counts(const glint_gpu_light *in, uint32_t n, uint32_t count[LIGHT_CLASSES])
{
    memset(count, 0, LIGHT_CLASSES * sizeof *count);
    for (uint32_t i = 0; i < n; ++i)
        count[light_class(&in[i])]++;
}

void glint__lights_ordered(const glint_gpu_light *in, uint32_t n, glint_gpu_light *out)
{
    uint32_t at[LIGHT_CLASSES + 1] = {0};
    class_counts(in, n, at + 1);
    for (uint32_t c = 1; c <= LIGHT_CLASSES; ++c)
        at[c] += at[c - 1];
    for (uint32_t i = 0; i < n; ++i) /* stable: scene order within a class */
        out[at[light_class(&in[i])]++] = in[i];
}

uint32_t glint__light_groups(const glint_gpu_light *in, uint32_t n)
{
    uint32_t count[LIGHT_CLASSES], groups = 0;
    class_counts(in, n, count);
    for (uint32_t c = 0; c < LIGHT_CLASSES; ++c)
        groups += count[c] / 8 + (count[c] % 8 != 0);
    return groups ? groups : 1;
}

void glint__lights_pack(const glint_gpu_light *in, uint32_t n, glint_gpu_light8 *out)
{
    memset(out, 0, glint__light_groups(in, n) * sizeof *out);
    glint_gpu_light8 *g = out - 1;
    uint32_t k = 8;
    for (uint32_t i = 0; i < n; ++i) {
        const glint_gpu_light *l = &in[i];
        if (k == 8 || light_class(l) != light_class(&in[i - 1])) { /* a new group */
            ++g, k = 0;
            for (uint32_t j = 0; j < 8; ++j) /* the padding's class: the group's */
                g->type[j] = l->type, g->att[j] = l->att, g->warn_p[j] = l->warn_p;
        }
        g->type[k] = l->type, g->att[k] = l->att;
        g->px[k] = l->p[0], g->py[k] = l->p[1], g->pz[k] = l->p[2];
        g->ax[k] = l->axis[0], g->ay[k] = l->axis[1], g->az[k] = l->axis[2];
        g->cr[k] = l->color[0], g->cg[k] = l->color[1], g->cb[k] = l->color[2];
        g->a0[k] = l->a[0], g->a1[k] = l->a[1], g->a2[k] = l->a[2];
        g->inv_range2[k] = l->inv_range2, g->cos_outer[k] = l->cos_outer;
        g->sin_outer[k] = l->sin_outer, g->spot_scale[k] = l->spot_scale;
        g->warn_p[k] = l->warn_p;
        g->live[k] = ~0u;
        ++k;
    }
}

float glint__spec_cut(float ns)
{
    if (!(ns > 0))
        return 0;
    /* x <= c: ns ln(x) <= -100, log2 of x^ns below -144 (underflow at -125,
     * a margin far above any rounding of c); below 1 always, as x = 1
     * gives 1 whatever ns */
    const double c = exp(-100.0 / ns);
    float f = (float)c;
    if ((double)f > c)
        f = nextafterf(f, 0);
    return f < 1.0f ? f : nextafterf(1.0f, 0);
}

glint_result glint__scene_upload(glint_scene *s, double *upload_ms)
{
    *upload_ms = 0;
    if (s->d_vin && s->uploaded_generation == s->generation)
        return GLINT_OK;
    glint_context *ctx = s->ctx;
    double t0 = glint__now_ms();
    glint__scene_release_device(s);
    glint_result r = GLINT_OK;
    uint32_t st = glint__soa_stride(s->nv);
    size_t vin_bytes = (size_t)st * GLINT_VIN_FIELDS * sizeof(float);
    float *vin = glint__calloc(ctx, (size_t)st * GLINT_VIN_FIELDS, sizeof(float));
    glint_gpu_material *mats = glint__calloc(ctx, s->nm ? s->nm : 1, sizeof *mats);
    uint32_t *vmat = glint__calloc(ctx, st, sizeof *vmat); /* padded: blocks of 8 read it */
    glint_gpu_light *ordered = glint__calloc(ctx, s->nl ? s->nl : 1, sizeof *ordered);
    const uint32_t ngroups = glint__light_groups(s->lights, s->nl);
    glint_gpu_light8 *lights = glint__calloc(ctx, ngroups, sizeof *lights);
    float *tkt = NULL;
    if (!vin || !mats || !vmat || !ordered || !lights) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (scene upload)");
        goto cleanup;
    }
    const float *fields[GLINT_VIN_FIELDS] = {s->px, s->py, s->pz, s->nx, s->ny,
                                              s->nz, s->kdr, s->kdg, s->kdb};
    for (int f = 0; f < GLINT_VIN_FIELDS; ++f)
        if (s->nv)
            memcpy(vin + (size_t)f * st, fields[f], s->nv * sizeof(float));
    if (s->nv)
        memcpy(vmat, s->mat, s->nv * sizeof *vmat);
    for (uint32_t i = 0; i < s->nm; ++i) {
        const glint_material_desc *m = &s->materials[i];
        memcpy(mats[i].ka, m->ka, sizeof m->ka);
        memcpy(mats[i].ks, m->ks, sizeof m->ks);
        mats[i].ns = m->ns;
        mats[i].spec_cut = glint__spec_cut(m->ns);
        mats[i].fresnel = m->fresnel != 0;
        mats[i].double_sided = m->double_sided != 0;
    }
    const cl_mem_flags ro = CL_MEM_READ_ONLY;
    GLINT_CHECK(r, glint__device_buffer(ctx, ro, s->nv ? vin_bytes : 0, vin, &s->d_vin,
                                        "vertex data"));
    GLINT_CHECK(r, glint__device_buffer(ctx, ro, (size_t)st * 4, vmat, &s->d_vmat,
                                        "vertex materials"));
    GLINT_CHECK(r, glint__device_buffer(ctx, ro, (size_t)s->nt * 12, s->idx, &s->d_idx,
                                        "triangle indices"));
    GLINT_CHECK(r, glint__device_buffer(ctx, ro, (size_t)(s->nm ? s->nm : 1) * sizeof *mats, mats,
                                        &s->d_mat, "materials"));
    glint__lights_ordered(s->lights, s->nl, ordered);
    glint__lights_pack(ordered, s->nl, lights);
    GLINT_CHECK(r, glint__device_buffer(ctx, ro, ngroups * sizeof *lights,
                                        lights, &s->d_lights, "lights"));
    if (s->transmissive_tris) { /* the raster's transparency pass reads kt by triangle */
        const uint32_t ts = glint__soa_stride(s->nt); /* padded: read 8 at a time */
        tkt = glint__calloc(ctx, (size_t)ts * GLINT_TGLASS_FIELDS, sizeof *tkt);
        if (!tkt) {
            r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (scene upload)");
            goto cleanup;
        }
        for (uint32_t t = 0; t < s->nt; ++t) {
            const glint_material_desc *m = &s->materials[s->mat[s->idx[3 * t]]];
            tkt[GLINT_TGLASS_KT * ts + t] = m->kt;
            tkt[GLINT_TGLASS_IOR * ts + t] = m->ior;
            tkt[GLINT_TGLASS_THICKNESS * ts + t] = m->thickness;
            tkt[GLINT_TGLASS_FROST * ts + t] = m->frost;
        }
        GLINT_CHECK(r, glint__device_buffer(ctx, ro, (size_t)ts * GLINT_TGLASS_FIELDS * sizeof *tkt,
                                            tkt, &s->d_tkt, "triangle glass"));
    }
    s->d_vstride = st;
    s->d_ngroups = ngroups;
    s->uploaded_generation = s->generation;
    *upload_ms = glint__now_ms() - t0;
cleanup:
    if (r != GLINT_OK)
        glint__scene_release_device(s);
    glint__free(ctx, vin);
    glint__free(ctx, mats);
    glint__free(ctx, vmat);
    glint__free(ctx, ordered);
    glint__free(ctx, lights);
    glint__free(ctx, tkt);
    return r;
}
