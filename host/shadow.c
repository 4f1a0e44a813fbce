/* shadow.c: stage 1b, the shadow maps (docs/pipeline.md, "Shadows").
 *
 * Each casting light gets its map(s), rendered by glint's own vertex
 * transform and raster, depth only (the opaque triangles, reversed Z; the
 * view's depth_only, in the camera's programs where they can draw it, else
 * GLINT_DEPTH_ONLY's), before the frame's passes:
 * - a directional light: an orthographic square along its direction over
 *   the part of the scene's box the camera's frustum covers (the receivers;
 *   the depth range spans the whole box, so casters outside the view cast);
 * - a spot light whose cone is at most 60 degrees: a perspective square
 *   over its cone; a wider spot (an area light's samples are 90 degree
 *   spots) and a point light: a cube of six perspective faces.
 * Every face is a little wider than its cone or its 90 degrees, by the
 * filter's radius and two texels, so that a lookup's taps stay inside the
 * face its point picks (no seams at a cube's edges). */
#include <math.h>
#include <string.h>

#include "camera.h"
#include "linalg.h"
#include "shadow.h"

#define DEFAULT_RES 1024u
#define MAX_RES 8192u
#define MAX_RADIUS 16u
#define NARROW_SPOT_COS 0.5 /* cos 60 degrees: a single face up to it */

static bool light_casts(const glint_scene *s, const glint_gpu_light *l, glint_shadows mode)
{
    return mode == GLINT_SHADOWS_ALL || (mode == GLINT_SHADOWS_SCENE && (l->casts || s->settings.shadows));
}

static uint32_t light_faces(const glint_gpu_light *l)
{
    if (l->type == GLINT_L_DIRECTIONAL)
        return 1;
    if (l->type == GLINT_L_POINT || !(l->cos_outer >= NARROW_SPOT_COS))
        return GLINT_SHADOW_FACES;
    return 1;
}

/* The lights of s that cast no shadow under mode, in scene order, into
 * out (s->nl of room); their count. */
static uint32_t other_lights(const glint_scene *s, glint_shadows mode, glint_gpu_light *out)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < s->nl; ++i)
        if (!light_casts(s, &s->lights[i], mode))
            out[n++] = s->lights[i];
    return n;
}

glint_result glint__shadow_params(glint_context *ctx, const glint_scene *s,
                                  const glint_render_desc *desc, glint_shadow_params *out)
{
    memset(out, 0, sizeof *out);
    if ((unsigned)desc->shadows > GLINT_SHADOWS_ALL)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown shadows %d",
                           (int)desc->shadows);
    const uint32_t res = desc->shadow_resolution ? desc->shadow_resolution : DEFAULT_RES;
    if (res % GLINT_TILE || res > MAX_RES)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "shadow resolution %u: a multiple of %d up to %u (0: %u)", res,
                           GLINT_TILE, MAX_RES, DEFAULT_RES);
    if (desc->shadow_filter < -1 || desc->shadow_filter > (int32_t)MAX_RADIUS)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "shadow filter radius %d: 1 to %u texels, 0 for the default (1), -1 for "
                           "one hard tap",
                           (int)desc->shadow_filter, MAX_RADIUS);
    if (!isfinite(desc->shadow_bias))
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "shadow bias %g is not finite",
                           (double)desc->shadow_bias);
    out->mode = desc->shadows;
    out->res = res;
    out->radius = desc->shadow_filter == 0 ? 1u : desc->shadow_filter < 0 ? 0u
                                                                           : (uint32_t)desc->shadow_filter;
    out->bias = desc->shadow_bias == 0 ? 1.0f : desc->shadow_bias < 0 ? 0.0f : desc->shadow_bias;
    for (uint32_t i = 0; i < s->nl; ++i) /* the headlight (no lights) never casts */
        if (light_casts(s, &s->lights[i], desc->shadows)) {
            out->count++;
            out->faces += light_faces(&s->lights[i]);
        }
    if (out->count > GLINT_MAX_SHADOW_LIGHTS)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "%u lights cast shadows: at most %d per render (mark fewer, or render "
                           "with shadows none)",
                           out->count, GLINT_MAX_SHADOW_LIGHTS);
    /* the lookups index the maps' texels as 32-bit signed (glint_gather) */
    const uint64_t texels = (uint64_t)res * res * out->faces;
    if (texels > INT32_MAX)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "%u shadow maps of %u x %u texels: %llu texels, more than 2^31 - 1 "
                           "(a lower resolution, or fewer casting lights)",
                           out->faces, res, res, (unsigned long long)texels);
    if (!out->count)
        return GLINT_OK;
    /* the other lights' groups, as glint__shadow_prepare packs them */
    glint_gpu_light *others = glint__alloc(ctx, (s->nl ? s->nl : 1) * sizeof *others);
    if (!others)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (shadows)");
    out->groups = glint__light_groups(others, other_lights(s, out->mode, others));
    glint__free(ctx, others);
    return GLINT_OK;
}

uint32_t glint__shadow_casters(const glint_scene *s, glint_shadows mode)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < s->nl; ++i)
        n += light_casts(s, &s->lights[i], mode);
    return n;
}

static uint64_t maps_bytes(const glint_shadow_params *p)
{
    return glint__mul_sat(glint__mul_sat((uint64_t)p->res * p->res, p->faces), sizeof(float));
}


void glint__need_shadows(glint_device_need *n, const glint_scene *s, const glint_shadow_params *p)
{
    if (!p->count)
        return;
    glint__need_add(n, maps_bytes(p), "the shadow maps");
    glint__need_add(n, (uint64_t)p->count * sizeof(glint_gpu_shadow), "shadow records");
    glint__need_add(n, (uint64_t)p->count * sizeof(glint_gpu_light8), "casting lights");
    glint__need_add(n, (uint64_t)p->groups * sizeof(glint_gpu_light8), "the other lights");
    glint__need_add(n, sizeof(glint_gpu_view), "shadow view constants");
    glint__need_add(n, (uint64_t)(p->res / GLINT_TILE) * (p->res / GLINT_TILE), "shadow tiles");
}

/* ------------------------------------------------------------ cameras */

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void normalize(double v[3])
{
    const double l = sqrt(dot3(v, v));
    if (l > 0)
        v[0] /= l, v[1] /= l, v[2] /= l;
}

/* world -> view for an eye looking along fwd (unit): view -Z is fwd */
static void look_along(const double eye[3], const double fwd[3], double m[16])
{
    const double up0[3] = {0, 1, 0}, up1[3] = {1, 0, 0};
    const double *up = fabs(fwd[1]) < 0.9 ? up0 : up1;
    const double z[3] = {-fwd[0], -fwd[1], -fwd[2]};
    double x[3] = {up[1] * z[2] - up[2] * z[1], up[2] * z[0] - up[0] * z[2],
                   up[0] * z[1] - up[1] * z[0]};
    normalize(x);
    const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                         z[0] * x[1] - z[1] * x[0]};
    memset(m, 0, 16 * sizeof *m);
    for (int i = 0; i < 3; ++i)
        m[4 * i] = x[i], m[4 * i + 1] = y[i], m[4 * i + 2] = z[i];
    m[12] = -dot3(x, eye), m[13] = -dot3(y, eye), m[14] = -dot3(z, eye), m[15] = 1;
}

static void box_corner(const double lo[3], const double hi[3], int k, double out[3])
{
    for (int i = 0; i < 3; ++i)
        out[i] = k >> i & 1 ? hi[i] : lo[i];
}

/* The part of the scene's box [lo, hi] the camera's frustum covers (its
 * box), or the scene's box where the frustum does not bound it. */
static void receivers(const glint_view_setup *vs, const double lo[3], const double hi[3],
                      double rlo[3], double rhi[3])
{
    memcpy(rlo, lo, 3 * sizeof *rlo);
    memcpy(rhi, hi, 3 * sizeof *rhi);
    double zfar = 1, inv[16];
    for (int k = 0; k < 8; ++k) {
        double c[3], h[4] = {0, 0, 0, 0};
        box_corner(lo, hi, k, c);
        for (int r = 0; r < 4; ++r)
            h[r] = vs->view_proj[r] * c[0] + vs->view_proj[4 + r] * c[1] +
                   vs->view_proj[8 + r] * c[2] + vs->view_proj[12 + r];
        if (!(h[3] > 0))
            return; /* a corner behind the eye: the whole box */
        zfar = fmin(zfar, h[2] / h[3]);
    }
    if (!(zfar > 0) || !glint__mat4_invert(vs->view_proj, inv))
        return;
    double flo[3] = {INFINITY, INFINITY, INFINITY}, fhi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int k = 0; k < 8; ++k) {
        const double ndc[4] = {k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : fmin(zfar, 1), 1};
        double w[4];
        for (int r = 0; r < 4; ++r)
            w[r] = inv[r] * ndc[0] + inv[4 + r] * ndc[1] + inv[8 + r] * ndc[2] + inv[12 + r];
        if (!(w[3] != 0) || !isfinite(w[3]))
            return;
        for (int i = 0; i < 3; ++i)
            flo[i] = fmin(flo[i], w[i] / w[3]), fhi[i] = fmax(fhi[i], w[i] / w[3]);
    }
    for (int i = 0; i < 3; ++i) {
        rlo[i] = fmax(lo[i], flo[i]), rhi[i] = fmin(hi[i], fhi[i]);
        if (!(rlo[i] <= rhi[i])) /* no overlap: the box, as it was */
            rlo[i] = lo[i], rhi[i] = hi[i];
    }
}

static void set_face(glint_gpu_shadow *rec, uint32_t f, const double proj[16], const double view[16])
{
    double m[16];
    glint__mat4_mul(proj, view, m);
    for (int i = 0; i < 16; ++i)
        rec->m[f][i] = (float)m[i];
}

/* The record of light l (its faces from face offset first) */
static void light_record(const glint_scene *s, const glint_view_setup *vs, const glint_gpu_light *l,
                         const glint_shadow_params *p, uint32_t first, glint_gpu_shadow *rec)
{
    memset(rec, 0, sizeof *rec);
    double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    if (s->nv)
        for (int i = 0; i < 3; ++i)
            lo[i] = s->bmin[i], hi[i] = s->bmax[i];
    const double widen = 1.0 + 2.0 * (p->radius + 2) / p->res; /* the filter's margin */
    rec->res = p->res, rec->radius = p->radius, rec->bias = p->bias;
    rec->faces = light_faces(l);
    for (uint32_t f = 0; f < rec->faces; ++f)
        rec->offset[f] = (first + f) * p->res * p->res;
    double view[16], proj[16] = {0};
    if (l->type == GLINT_L_DIRECTIONAL) {
        double fwd[3] = {-l->p[0], -l->p[1], -l->p[2]}, c[3], r2 = 0;
        normalize(fwd);
        for (int i = 0; i < 3; ++i)
            c[i] = (lo[i] + hi[i]) / 2, r2 += (hi[i] - lo[i]) * (hi[i] - lo[i]) / 4;
        const double R = fmax(sqrt(r2), 1e-6);
        const double eye[3] = {c[0] - 2 * R * fwd[0], c[1] - 2 * R * fwd[1], c[2] - 2 * R * fwd[2]};
        look_along(eye, fwd, view);
        double rlo[3], rhi[3], x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
        receivers(vs, lo, hi, rlo, rhi);
        for (int k = 0; k < 8; ++k) {
            double q[3];
            box_corner(rlo, rhi, k, q);
            const double vx = view[0] * q[0] + view[4] * q[1] + view[8] * q[2] + view[12];
            const double vy = view[1] * q[0] + view[5] * q[1] + view[9] * q[2] + view[13];
            x0 = fmin(x0, vx), x1 = fmax(x1, vx), y0 = fmin(y0, vy), y1 = fmax(y1, vy);
        }
        const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
        const double h = fmax(fmax(x1 - x0, y1 - y0) / 2 * widen, 1e-6 * R);
        const double n = 0.5 * R, fz = 3.5 * R;
        proj[0] = proj[5] = 1 / h;
        proj[12] = -cx / h, proj[13] = -cy / h;
        proj[10] = 1 / (fz - n), proj[14] = fz / (fz - n), proj[15] = 1;
        set_face(rec, 0, proj, view);
        rec->ortho = 1;
        rec->near_z = (float)n, rec->far_z = (float)fz;
        rec->texel = (float)(2 * h / p->res);
        for (int i = 0; i < 3; ++i)
            rec->dir[i] = (float)-fwd[i], rec->pos[i] = (float)eye[i];
        return;
    }
    const double eye[3] = {l->p[0], l->p[1], l->p[2]};
    double far = 0;
    for (int k = 0; k < 8; ++k) {
        double q[3];
        box_corner(lo, hi, k, q);
        const double d[3] = {q[0] - eye[0], q[1] - eye[1], q[2] - eye[2]};
        far = fmax(far, sqrt(dot3(d, d)));
    }
    far = far > 0 ? far * 1.01 : 1;
    const double n = far * 1e-4;
    double tan_half = widen; /* a cube face: 90 degrees, widened */
    if (rec->faces == 1)
        tan_half = tan(acos(fmin(fmax((double)l->cos_outer, -1), 1))) * widen;
    proj[0] = proj[5] = 1 / tan_half;
    proj[11] = -1, proj[10] = n / (far - n), proj[14] = n * far / (far - n);
    static const double axes[GLINT_SHADOW_FACES][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                                        {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (uint32_t f = 0; f < rec->faces; ++f) {
        double fwd[3] = {axes[f][0], axes[f][1], axes[f][2]};
        if (rec->faces == 1)
            fwd[0] = l->axis[0], fwd[1] = l->axis[1], fwd[2] = l->axis[2];
        normalize(fwd);
        look_along(eye, fwd, view);
        set_face(rec, f, proj, view);
    }
    rec->near_z = (float)n, rec->far_z = (float)far;
    rec->texel = (float)(2 * tan_half / p->res);
    for (int i = 0; i < 3; ++i)
        rec->pos[i] = (float)eye[i];
}

/* ------------------------------------------------------------ the stage */

glint_result glint__shadow_prepare(glint_context *ctx, const glint_scene *s,
                                   const glint_view_setup *vs, const glint_shadow_params *p,
                                   glint_shadow_maps *sm)
{
    const glint_shadows mode = p->mode;
    sm->count = p->count, sm->faces = p->faces, sm->res = p->res;
    if (!p->count)
        return GLINT_OK;
    glint_result r = GLINT_OK;
    glint_gpu_light *others = glint__calloc(ctx, s->nl ? s->nl : 1, sizeof *others);
    glint_gpu_light *ordered = glint__calloc(ctx, s->nl ? s->nl : 1, sizeof *ordered);
    if (!others || !ordered) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (shadows)");
        goto cleanup;
    }
    const uint32_t no = other_lights(s, mode, others);
    glint__lights_ordered(others, no, ordered);
    const uint32_t groups = p->groups;
    glint__free(ctx, sm->lights);
    sm->lights = glint__calloc(ctx, groups, sizeof *sm->lights);
    if (!sm->lights) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (shadows)");
        goto cleanup;
    }
    glint__lights_pack(ordered, no, sm->lights);
    sm->light_groups = groups;
    uint32_t j = 0, face = 0;
    for (uint32_t i = 0; i < s->nl; ++i) {
        const glint_gpu_light *l = &s->lights[i];
        if (!light_casts(s, l, mode))
            continue;
        memset(&sm->casters[j], 0, sizeof sm->casters[j]);
        glint__lights_pack(l, 1, &sm->casters[j]);
        light_record(s, vs, l, p, face, &sm->records[j]);
        for (uint32_t f = 0; f < sm->records[j].faces; ++f) {
            glint_gpu_view *v = &sm->views[face + f];
            *v = vs->view;
            memcpy(v->view_proj, sm->records[j].m[f], sizeof v->view_proj);
            v->width = v->height = p->res;
            v->tiles_x = v->tiles_y = p->res / GLINT_TILE;
            v->guard = (float)(2.0 * GLINT_GUARD_PIXELS / p->res - 1.0);
            v->interp_linear = 0, v->encode_fused = 0, v->num_shadow_lights = 0;
            v->num_light_groups = 1;
            v->depth_only = 1;
        }
        face += sm->records[j].faces;
        ++j;
    }
    const size_t held = sm->maps_bytes;
    GLINT_CHECK(r, glint__buffer_grow(ctx, &sm->d_maps, &sm->maps_bytes, (size_t)maps_bytes(p),
                                      "the shadow maps"));
    if (sm->maps_bytes != held) /* a new buffer: no map in it yet */
        sm->drawn_faces = 0;
    GLINT_CHECK(r, glint__buffer_grow(ctx, &sm->d_records, &sm->records_bytes,
                                      p->count * sizeof(glint_gpu_shadow), "shadow records"));
    GLINT_CHECK(r, glint__buffer_grow(ctx, &sm->d_casters, &sm->casters_bytes,
                                      p->count * sizeof(glint_gpu_light8), "casting lights"));
    GLINT_CHECK(r, glint__buffer_grow(ctx, &sm->d_lights, &sm->lights_bytes,
                                      groups * sizeof(glint_gpu_light8), "the other lights"));
    if (!sm->d_view)
        GLINT_CHECK(r, glint__device_buffer(ctx, CL_MEM_READ_WRITE, sizeof(glint_gpu_view), NULL,
                                            &sm->d_view, "shadow view constants"));
    GLINT_CHECK(r, glint__buffer_grow(ctx, &sm->d_tiles, &sm->tiles_bytes,
                                      (size_t)(p->res / GLINT_TILE) * (p->res / GLINT_TILE),
                                      "shadow tiles"));
    const struct {
        cl_mem m;
        size_t bytes;
        const void *src;
    } writes[] = {{sm->d_records, p->count * sizeof(glint_gpu_shadow), sm->records},
                  {sm->d_casters, p->count * sizeof(glint_gpu_light8), sm->casters},
                  {sm->d_lights, groups * sizeof(glint_gpu_light8), sm->lights}};
    for (size_t k = 0; k < sizeof writes / sizeof writes[0]; ++k)
        GLINT_CL(ctx, r,
                 clEnqueueWriteBuffer(ctx->queue, writes[k].m, CL_FALSE, 0, writes[k].bytes,
                                      writes[k].src, 0, NULL, NULL),
                 "clEnqueueWriteBuffer (shadows)");
cleanup:
    glint__free(ctx, others);
    glint__free(ctx, ordered);
    return r;
}

glint_result glint__shadow_stage(glint_context *ctx, glint_program *tprog, glint_program *dprog,
                                 const glint_scene *s, glint_shadow_maps *sm,
                                 const glint_view_device *camera, const glint_vertex_out *vo,
                                 const glint_bins *b, bool transparent, bool redraw,
                                 uint32_t local_size, cl_event *first, cl_event *last)
{
    glint_result r = GLINT_OK;
    glint_view_device vd = {sm->d_view, camera->d_headlight};
    const size_t face_bytes = (size_t)sm->res * sm->res * sizeof(float);
    /* the faces drawn before that still hold what they would draw now */
    const bool same = !redraw && sm->drawn_generation == s->generation &&
                      sm->drawn_transparent == transparent;
    const uint32_t valid = same ? sm->drawn_faces : 0;
    sm->drawn_faces = 0; /* none, until every face is drawn */
    sm->redrawn = 0;
    *first = *last = NULL;
    for (uint32_t f = 0; f < sm->faces; ++f) {
        if (f < valid && !memcmp(&sm->drawn[f], &sm->views[f], sizeof sm->views[f]))
            continue;
        GLINT_TRY(glint__view_device_write(ctx, &vd, &sm->views[f], NULL));
        GLINT_TRY(glint__vertex_stage(ctx, tprog, s, &vd, sm->d_lights, vo, *first ? NULL : first));
        const cl_buffer_region region = {f * face_bytes, face_bytes};
        cl_int err = CL_SUCCESS;
        cl_mem map = clCreateSubBuffer(sm->d_maps, CL_MEM_READ_WRITE, CL_BUFFER_CREATE_TYPE_REGION,
                                       &region, &err);
        if (err != CL_SUCCESS)
            return glint__fail_cl(ctx, err, "clCreateSubBuffer (a shadow map)");
        glint_planes pl;
        memset(&pl, 0, sizeof pl);
        pl.width = pl.height = sm->res;
        pl.tiles_x = pl.tiles_y = sm->res / GLINT_TILE;
        pl.d_depth = map;
        pl.d_tiles = sm->d_tiles;
        pl.depth_only = true;
        glint_raster_events ev = {NULL, NULL, NULL};
        r = glint__raster_stage(ctx, dprog, s, &vd, vo, b, &pl, NULL, transparent, NULL, NULL,
                                local_size, &ev);
        clReleaseMemObject(map); /* the queue keeps it while it needs it */
        if (ev.setup)
            clReleaseEvent(ev.setup);
        if (ev.chunks)
            clReleaseEvent(ev.chunks);
        if (r != GLINT_OK) {
            if (ev.raster)
                clReleaseEvent(ev.raster);
            return r;
        }
        if (*last)
            clReleaseEvent(*last);
        *last = ev.raster;
        sm->drawn[f] = sm->views[f];
        sm->redrawn++;
    }
    sm->drawn_generation = s->generation;
    sm->drawn_transparent = transparent;
    sm->drawn_faces = sm->faces;
    return r;
}

bool glint__shadow_needs_no_clip(const glint_shadow_maps *sm, const glint_scene *s)
{
    for (uint32_t f = 0; f < sm->faces; ++f)
        if (!glint__view_needs_no_clip(&sm->views[f], s))
            return false;
    return true;
}

void glint__shadow_release(glint_context *ctx, glint_shadow_maps *sm)
{
    cl_mem *ms[] = {&sm->d_maps, &sm->d_records, &sm->d_casters, &sm->d_lights, &sm->d_view,
                    &sm->d_tiles};
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; ++i) {
        if (*ms[i])
            clReleaseMemObject(*ms[i]);
        *ms[i] = NULL;
    }
    glint__free(ctx, sm->lights);
    sm->lights = NULL;
    sm->maps_bytes = sm->records_bytes = sm->casters_bytes = sm->lights_bytes = 0;
    sm->tiles_bytes = 0;
    sm->count = sm->faces = 0;
    sm->drawn_faces = sm->redrawn = 0;
}
