/* upload.c: the scene's device copy: vertex SoA, material index, triangle
 * indices, materials and lights. Re-uploaded when the scene changed since
 * (scene->generation). */
#include <string.h>

#include "internal.h"

/* SoA stride: a multiple of 16 elements, so every field starts aligned
 * (n is at most GLINT_MAX_VERTICES or GLINT_MAX_TRIANGLES: no overflow) */
uint32_t glint__soa_stride(uint32_t n) { return n ? (n + 15u) & ~15u : 16u; }

void glint__need_scene(glint_device_need *n, const glint_scene *s)
{
    const uint64_t st = glint__soa_stride(s->nv);
    glint__need_add(n, s->nv ? st * GLINT_VIN_FIELDS * sizeof(float) : 0, "vertex data");
    glint__need_add(n, st * 4, "vertex materials");
    glint__need_add(n, (uint64_t)s->nt * 12, "triangle indices");
    glint__need_add(n, (uint64_t)(s->nm ? s->nm : 1) * sizeof(glint_gpu_material), "materials");
    glint__need_add(n, (uint64_t)s->nl * sizeof(glint_gpu_light), "lights");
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
    if (!vin || !mats || !vmat) {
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
    GLINT_CHECK(r, glint__device_buffer(ctx, ro, (size_t)s->nl * sizeof(glint_gpu_light),
                                        s->lights, &s->d_lights, "lights"));
    s->d_vstride = st;
    s->uploaded_generation = s->generation;
    *upload_ms = glint__now_ms() - t0;
cleanup:
    if (r != GLINT_OK)
        glint__scene_release_device(s);
    glint__free(ctx, vin);
    glint__free(ctx, mats);
    glint__free(ctx, vmat);
    return r;
}
