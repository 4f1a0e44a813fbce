/* render.c: glint_render, the stages in order:
 *   upload (when the scene changed) -> program for the scene's features ->
 *   view constants -> (the shadow maps: transform, setup, chunk bounds and a
 *   depth-only raster per face) -> vertex lighting -> setup -> chunk bounds -> tile
 *   raster (which encodes its tiles itself in a Gouraud frame with the
 *   plain encode) -> (per-pixel shading, or a Gouraud frame's casting lights
 *   per pixel) -> (the deferred transparency composite) -> encode or dither. frame_ms is the wall time from the first enqueue of
 *   the frame to its completion on the device; stage times come from the
 *   queue's profiling events. */
#include <string.h>

#include "render.h"

static double event_ms(cl_event e)
{
    cl_ulong a = 0, b = 0;
    if (!e || clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_START, sizeof a, &a, NULL) ||
        clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_END, sizeof b, &b, NULL))
        return 0;
    return (b - a) * 1e-6;
}

/* From the start of a's command to the end of b's (the same queue). */
static double span_ms(cl_event a, cl_event b)
{
    cl_ulong s = 0, e = 0;
    if (!a || !b || clGetEventProfilingInfo(a, CL_PROFILING_COMMAND_START, sizeof s, &s, NULL) ||
        clGetEventProfilingInfo(b, CL_PROFILING_COMMAND_END, sizeof e, &e, NULL) || e < s)
        return 0;
    return (e - s) * 1e-6;
}

glint_result glint_render(glint_context *ctx, glint_scene *s, const glint_render_desc *desc,
                          glint_frame *f)
{
    return glint__render(ctx, s, desc, f, NULL);
}

glint_result glint_frame_get_stats(const glint_frame *f, glint_render_stats *out)
{
    if (!f || !out)
        return glint__fail(f ? f->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_frame_get_stats: NULL argument");
    if (!f->rendered)
        return glint__fail(f->ctx, GLINT_ERROR_NOT_READY, "frame stats read before any render");
    return GLINT_STRUCT_OUT(f->ctx, &f->stats, out);
}

uint32_t glint__auto_lanes(const glint_scene *s, bool per_pixel)
{
    const bool large = per_pixel || (uint64_t)s->nv * s->nl >= GLINT_WIDE_EVALS;
    return large ? s->ctx->lanes : 8;
}

void glint__render_features(const glint_scene *s, const glint_render_desc *desc,
                            const glint_kernel_features *extra, glint_kernel_features *kf)
{
    glint__scene_kernel_features(s, kf);
    kf->per_pixel = desc->shading == GLINT_SHADING_PHONG;
    kf->adaptive = desc->shading == GLINT_SHADING_ADAPTIVE;
    kf->general = desc->kernel == GLINT_KERNEL_GENERAL;
    kf->refract = desc->refraction == GLINT_REFRACTION_SHIFT && s->thick_tris > 0;
    kf->frost = s->frost_tris > 0;
    /* per-pixel shading lights in the shade pass, from global memory */
    kf->light_tiles = !kf->per_pixel &&
                      (desc->light_staging == GLINT_LIGHT_STAGING_LOCAL ||
                       (desc->light_staging == GLINT_LIGHT_STAGING_AUTO && s->ctx->local_mem_dedicated));
    kf->lanes = desc->lanes ? desc->lanes : glint__auto_lanes(s, kf->per_pixel);
    if (extra) {
        kf->coverage = extra->coverage;
        kf->general |= extra->general;
        kf->no_cull = extra->no_cull;
        kf->ad_single = extra->ad_single;
    }
    /* casting lights: the shading tests them per pixel; a Gouraud frame
     * adds them per pixel to its vertex colours (coverage draws none) */
    kf->shadows = !kf->coverage && glint__shadow_casters(s, desc->shadows) > 0;
    kf->shadow_vis = kf->shadows && !kf->per_pixel;
    kf->adaptive = kf->adaptive && !kf->coverage; /* coverage counts, it lights nothing */
    /* the raster composites transmissive layers (coverage counts them) */
    kf->transparent = kf->transparent && !kf->coverage;
    kf->refract = kf->refract && kf->transparent;
    kf->frost = kf->frost && kf->transparent;
    /* a GPU keeps the layers in the frame's buffer (a tile's 86 KB array
     * would spill from its registers) */
    kf->tile_layers = kf->transparent && !glint__composite_deferred(kf) && !s->ctx->is_gpu &&
                      !(extra && extra->global_layers);
}

glint_result glint_scene_get_kernel_options(const glint_scene *s, const glint_render_desc *desc,
                                            char *buf, size_t size)
{
    if (!s || !buf)
        return glint__fail(s ? s->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_scene_get_kernel_options: NULL argument");
    glint_render_desc d = GLINT_RENDER_DESC_INIT;
    if (desc)
        GLINT_TRY(GLINT_STRUCT_IN(s->ctx, desc, &d));
    glint_kernel_features kf;
    glint__render_features(s, &d, NULL, &kf);
    int n = glint__program_options(&kf, buf, size);
    return n >= 0 && (size_t)n < size ? GLINT_OK : GLINT_ERROR_INVALID_ARGUMENT;
}

glint_result glint__render(glint_context *ctx, glint_scene *s, const glint_render_desc *in,
                           glint_frame *f, const glint_kernel_features *extra)
{
    if (!ctx || !s || !f)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "glint_render: NULL argument");
    if (s->ctx != ctx || f->ctx != ctx)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_render: scene and frame must belong to this context");
    glint_render_desc dv = GLINT_RENDER_DESC_INIT;
    if (in)
        GLINT_TRY(GLINT_STRUCT_IN(ctx, in, &dv));
    const glint_render_desc *desc = &dv;
    if (desc->interp != GLINT_INTERP_PERSPECTIVE && desc->interp != GLINT_INTERP_LINEAR)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown interpolation %d",
                           (int)desc->interp);
    if ((unsigned)desc->shading > GLINT_SHADING_ADAPTIVE)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown shading %d",
                           (int)desc->shading);
    if (!(desc->tolerance == 0 || (desc->tolerance >= 0.01f && desc->tolerance <= 255.0f)))
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "tolerance %g: 0.01 to 255 steps of the 8-bit output (0: 1)",
                           (double)desc->tolerance);
    if (desc->shadow_redraw > 1)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "shadow_redraw %u: 0 (keep the maps that would not change) or 1",
                           desc->shadow_redraw);
    if (desc->kernel != GLINT_KERNEL_SPECIALIZED && desc->kernel != GLINT_KERNEL_GENERAL)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown kernel choice %d",
                           (int)desc->kernel);
    if ((unsigned)desc->refraction > GLINT_REFRACTION_SHIFT)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown refraction %d",
                           (int)desc->refraction);
    if ((unsigned)desc->light_staging > GLINT_LIGHT_STAGING_LOCAL)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown light staging %d",
                           (int)desc->light_staging);
    if (desc->lanes != 0 && desc->lanes != 8 && desc->lanes != 16)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "lanes %u: 0 (the device's), 8 or 16", desc->lanes);
    glint_post_params post;
    GLINT_TRY(glint__post_params(ctx, desc->encode, &post));
    glint_shadow_params shp;
    GLINT_TRY(glint__shadow_params(ctx, s, desc, &shp));
    if (desc->local_size > 256 || (desc->local_size & (desc->local_size - 1)))
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "local_size must be 0 or a power of two up to 256, not %u",
                           desc->local_size);
    /* Everything this render needs on the device, before any of it is
     * allocated (the post stage's host tables first: their sizes count). */
    GLINT_TRY(glint__post_tables_ready(ctx, &f->post, &post));
    glint_kernel_features kf;
    glint__render_features(s, desc, extra, &kf);
    glint_device_need need = {0};
    if (!kf.shadows)
        shp.count = shp.faces = 0;
    glint__render_need(&need, s, f, &post, &kf, &shp);
    char subject[160];
    snprintf(subject, sizeof subject, "rendering %u triangles (%u vertices) into a %u x %u frame",
             s->nt, s->nv, f->width, f->height);
    GLINT_TRY(glint__need_check(ctx, &need, subject));
    glint_render_stats st = GLINT_RENDER_STATS_INIT;
    st.device_bytes = need.total;
    glint_result r = GLINT_OK;
    glint_stage_events ev = {0};
    f->rendered = false;
    f->have_rgb = f->have_linear = f->have_depth = false;

    GLINT_CHECK(r, glint__scene_upload(s, &st.upload_ms));
    glint_view_setup vs;
    GLINT_CHECK(r, glint__view_setup(s, f->width, f->height, &vs));
    /* the camera's raster needs no clip path where no vertex can reach a
     * clip plane (the shadow maps' views keep theirs) */
    kf.no_clip = glint__view_needs_no_clip(&vs.view, s) && !(extra && extra->clip);
    uint32_t nchunks = (s->nt + GLINT_CHUNK - 1) / GLINT_CHUNK; /* nt <= GLINT_MAX_TRIANGLES */
    glint_gpu_light8 headlight; /* lives on: the write does not block */
    if (vs.use_headlight)
        glint__lights_pack(&vs.headlight, 1, &headlight);
    const uint32_t real_lights = vs.use_headlight ? 1 : s->nl;
    vs.view.num_vertices = s->nv;
    vs.view.num_triangles = s->nt;
    vs.view.vertex_stride = s->d_vstride;
    vs.view.tri_stride = glint__soa_stride(s->nt);
    vs.view.num_chunks = nchunks;
    vs.view.interp_linear = desc->interp == GLINT_INTERP_LINEAR;
    GLINT_CHECK(r, glint__post_prepare(ctx, &f->post, f->width, f->height, &post));
    vs.view.encode_shift = f->post.tables.code.shift;
    /* the plain encode of a Gouraud frame runs in the raster, tile by tile */
    const bool deferred = glint__composite_deferred(&kf);
    const bool fused = glint__post_fusable(&post) && !kf.per_pixel && !kf.coverage && !deferred &&
                       !kf.shadow_vis && !kf.adaptive;
    vs.view.encode_fused = fused;
    vs.view.infinite_viewer = s->settings.infinite_viewer != 0;
    glint_raster_encode enc;
    if (fused) {
        GLINT_CHECK(r, glint__post_constants(ctx, &f->post, 0));
        glint__post_raster_encode(&f->post, &enc);
    }
    GLINT_CHECK(r, glint__vertex_out_reserve(ctx, &f->vout, s->d_vstride));
    /* the shadow maps' cameras and the lights split: the casting ones one
     * per group, the others lit as any (per vertex in a Gouraud frame) */
    GLINT_CHECK(r, glint__shadow_prepare(ctx, s, &vs, &shp, &f->shadows));
    /* the programs (the maps' views decide whether a raster program they
     * share may leave its clip path out) */
    const bool share =
        kf.shadows && glint__raster_draws_maps(&kf) && !(extra && extra->maps_apart);
    if (share && !glint__shadow_needs_no_clip(&f->shadows, s))
        kf.no_clip = false;
    /* one program with the lighting where it can: the lit raster's holds
     * the shade and vertex kernels, the shade program the vertex kernel
     * (each reads its lights from global memory: not where they are staged) */
    glint_program *vprog = NULL, *rprog, *sprog = NULL, *dprog = NULL;
    const glint_program_kind rkind = glint__raster_kind(&kf);
    GLINT_CHECK(r, glint__program_get(ctx, rkind, &kf, &rprog, &st.build_ms));
    if ((kf.per_pixel && !kf.coverage) || glint__triangle_plane(&kf)) {
        if (rkind == GLINT_PROGRAM_RASTER_LIT)
            sprog = rprog;
        else
            GLINT_CHECK(r, glint__program_get(ctx, GLINT_PROGRAM_SHADE, &kf, &sprog, &st.build_ms));
    }
    /* its glint_vertex is the vertex stage's (at its lanes: the lit
     * raster's are 8, a Gouraud frame's shade program's too), unless the
     * desc asks for another width, or the vertex stage lights many lights
     * (GLINT_CLASS_COPIES_LIGHTS: it is then much of the frame, and a program
     * at the render's width pays its build back: 100k triangles x 256
     * lights with 4 casting, vertex stage 19.6 -> 9.7 ms); per-pixel
     * shading's vertex stage only transforms, so auto asks nothing of it */
    const uint32_t want = kf.per_pixel && !desc->lanes ? 0 : kf.lanes;
    const bool own_width = want && sprog && want != sprog->lanes &&
                           (desc->lanes || s->nl >= GLINT_CLASS_COPIES_LIGHTS);
    if (sprog && !kf.light_tiles && !own_width)
        vprog = sprog;
    else
        GLINT_CHECK(r, glint__program_get(ctx, GLINT_PROGRAM_VERTEX, &kf, &vprog, &st.build_ms));
    if (share) {
        dprog = rprog;
    } else if (kf.shadows) { /* the maps' own depth-only raster */
        glint_kernel_features df = {0};
        df.depth_only = true;
        df.transparent = kf.transparent; /* the frame's bins bound the glass apart */
        GLINT_CHECK(r, glint__program_get(ctx, GLINT_PROGRAM_RASTER, &df, &dprog, &st.build_ms));
    }
    glint_program *tprog = vprog; /* the maps' transform */
    if (kf.shadows && extra && extra->maps_apart) {
        const glint_kernel_features tf = {.per_pixel = true}; /* the transform alone */
        GLINT_CHECK(r, glint__program_get(ctx, GLINT_PROGRAM_VERTEX, &tf, &tprog, &st.build_ms));
    }
    vs.view.num_light_groups = kf.shadows ? f->shadows.light_groups
                               : vs.use_headlight ? 1 : s->d_ngroups;
    vs.view.num_shadow_lights = kf.shadows ? shp.count : 0;
    const cl_mem lights = kf.shadows          ? f->shadows.d_lights
                          : vs.use_headlight ? f->view.d_headlight
                                             : s->d_lights;
    const glint_raster_lit lit = {lights, kf.shadows ? f->shadows.d_casters : NULL,
                                  kf.shadows ? f->shadows.d_records : NULL,
                                  kf.shadows ? f->shadows.d_maps : NULL};
    if (glint__triangle_plane(&kf))
        GLINT_CHECK(r, glint__planes_reserve_vis(ctx, &f->planes));
    const bool transparent = kf.transparent;
    GLINT_CHECK(r, glint__bins_reserve(ctx, &f->bins, vs.view.tri_stride, nchunks, transparent));
    glint_adaptive_pass ad = {NULL, NULL};
    cl_kernel estimator = NULL;
    if (kf.adaptive) { /* the estimator's arguments; the counters and seen bytes zeroed */
        GLINT_CHECK(r, glint__planes_reserve_adaptive(ctx, &f->planes, s->nt));
        ad.counts = f->planes.d_counts, ad.seen = f->planes.d_seen;
        estimator = sprog->k_adaptive;
        const bool sh = kf.shadows;
        cl_mem args[] = {f->view.d_view,
                         s->d_idx,
                         s->d_vin,
                         s->d_vmat,
                         s->d_mat,
                         lights,
                         sh ? f->shadows.d_casters : NULL,
                         sh ? f->shadows.d_records : NULL,
                         sh ? f->shadows.d_maps : NULL,
                         f->vout.d_vout,
                         f->bins.d_tri,
                         kf.transparent ? s->d_tkt : NULL,
                         f->planes.d_counts,
                         f->planes.d_seen,
                         f->planes.d_tiles};
        GLINT_CHECK(r, glint__kernel_mems(ctx, estimator, 0, args, 15));
        /* the steps of the 8-bit image after the transfer, and the
         * tolerance: the limit on the sampled error (docs/pipeline.md) */
        const cl_float fv[] = {glint__post_scale(&post, post.display_max),
                               post.gamma > 0 ? 1.0f / post.gamma : 0.0f, 255.0f,
                               desc->tolerance > 0 ? desc->tolerance : 1.0f};
        const cl_uint uv[] = {kf.transparent, glint__raster_two_sided(&kf)};
        GLINT_CHECK(r, glint__kernel_floats(ctx, estimator, 15, fv, 4));
        GLINT_CHECK(r, glint__kernel_uints(ctx, estimator, 19, uv, 2));
    }

    double t0 = glint__now_ms();
    GLINT_CHECK(r, glint__view_device_write(ctx, &f->view, &vs.view,
                                            vs.use_headlight ? &headlight : NULL));
    if (kf.shadows)
        GLINT_CHECK(r, glint__shadow_stage(ctx, tprog, dprog, s, &f->shadows, &f->view, &f->vout,
                                           &f->bins, transparent, desc->shadow_redraw != 0,
                                           desc->local_size, &ev.shadow_first, &ev.shadow_last));
    GLINT_CHECK(r, glint__vertex_stage(ctx, vprog, s, &f->view, lights, &f->vout, &ev.vertex));
    f->planes.tile_layers = kf.tile_layers;
    GLINT_CHECK(r, glint__raster_stage(ctx, rprog, s, &f->view, &f->vout, &f->bins, &f->planes,
                                       fused ? &enc : NULL, transparent,
                                       glint__raster_kind(&kf) == GLINT_PROGRAM_RASTER_LIT ? &lit
                                                                                           : NULL,
                                       kf.adaptive ? &ad : NULL, desc->local_size, &ev.raster));
    if (estimator) { /* a work-item per two triangles: it marks their records only */
        size_t n = ((size_t)s->nt + 1) / 2, ls = 8;
        GLINT_CHECK(r, glint__launch(ctx, estimator, 1, &n, &ls, &ev.adaptive));
    }
    if (sprog && kf.per_pixel)
        GLINT_CHECK(r, glint__shade_stage(ctx, sprog, s, &f->view, &f->planes, lights,
                                          &f->shadows, &ev.shade));
    if (glint__triangle_plane(&kf))
        GLINT_CHECK(r, glint__shadow_add_stage(ctx, sprog, s, &f->view, &f->vout, &f->planes,
                                               lights, &f->shadows, f->bins.d_tri, &ev.shade));
    if (deferred) { /* by tile where it can: over the tiles the glass can reach */
        uint32_t gt[4];
        const bool by_tile = glint__composite_by_tile(&kf);
        if (by_tile)
            glint__view_box_tiles(&vs.view, s->glass_bmin, s->glass_bmax, gt);
        GLINT_CHECK(r, glint__composite_stage(ctx, rprog, s, &f->view, &f->planes, kf.frost,
                                              !kf.refract, by_tile ? gt : NULL));
    }
    if (!fused)
        GLINT_CHECK(r, glint__post_stage(ctx, rprog, &f->post, &f->planes, &ev.encode,
                                         &ev.encode_last, &st.build_ms));
    GLINT_CL(ctx, r, clFinish(ctx->queue), "clFinish");
    st.frame_ms = glint__now_ms() - t0;
    if (kf.adaptive) {
        uint64_t c[GLINT_AD_COUNTS];
        GLINT_CHECK(r, glint__adaptive_counts(ctx, &f->planes, c));
        st.adaptive_triangles = c[GLINT_AD_TRI], st.adaptive_pixel_triangles = c[GLINT_AD_TRI_PIXEL];
        st.adaptive_pixels = c[GLINT_AD_PIX], st.adaptive_pixel_pixels = c[GLINT_AD_PIX_PIXEL];
        st.adaptive_ms = event_ms(ev.adaptive);
    }
    st.vertex_ms = event_ms(ev.vertex);
    st.setup_ms = event_ms(ev.raster.setup);
    st.bin_ms = event_ms(ev.raster.chunks);
    st.raster_ms = event_ms(ev.raster.raster);
    st.shade_ms = event_ms(ev.shade);
    st.output_ms = span_ms(ev.encode, ev.encode_last); /* dithering: many launches */
    st.vertex_light_evals = kf.per_pixel ? 0 : (uint64_t)s->nv * real_lights;
    st.light_tiles = kf.light_tiles;
    st.lanes = vprog->lanes;
    st.shadow_ms = span_ms(ev.shadow_first, ev.shadow_last);
    st.shadow_lights = kf.shadows ? shp.count : 0;
    st.shadow_maps = kf.shadows ? shp.faces : 0;
    st.shadow_maps_drawn = kf.shadows ? f->shadows.redrawn : 0;
    f->rendered = true;
    glint__programs_store(ctx); /* the first frame's programs, for the next process */
    f->stats = st;
cleanup:
    if (r != GLINT_OK)
        clFinish(ctx->queue); /* nothing of this frame may still run on failure */
    cl_event *es[] = {&ev.vertex,        &ev.raster.setup, &ev.raster.chunks,
                      &ev.raster.raster, &ev.shade,        &ev.encode,
                      &ev.encode_last,   &ev.shadow_first, &ev.shadow_last,
                      &ev.adaptive};
    for (size_t i = 0; i < sizeof es / sizeof es[0]; ++i)
        if (*es[i])
            clReleaseEvent(*es[i]);
    return r;
}

/* ------------------------------------------------------------ what a render holds */

void glint__render_need(glint_device_need *n, const glint_scene *s, const glint_frame *f,
                        const glint_post_params *p, const glint_kernel_features *kf,
                        const glint_shadow_params *shp)
{
    const bool transparent = kf->transparent;
    const uint32_t vstride = glint__soa_stride(s->nv), tstride = glint__soa_stride(s->nt);
    const uint32_t nchunks = (uint32_t)(((uint64_t)s->nt + GLINT_CHUNK - 1) / GLINT_CHUNK);
    glint__need_frame(n, f->width, f->height, glint__post_out_bytes(p, f->width, f->height));
    glint__need_vertex_out(n, vstride);
    glint__need_bins(n, tstride, nchunks, transparent);
    glint__need_scene(n, s);
    glint__post_need(n, &f->post, f->width, f->height, p);
    if (transparent)
        glint__need_layers(n, f->width, f->height, kf->frost, kf->tile_layers);
    if (shp && shp->count)
        glint__need_shadows(n, s, shp);
    if (glint__triangle_plane(kf))
        glint__need_planes_vis(n, f->width, f->height);
    if (kf->adaptive)
        glint__need_adaptive(n, s->nt, f->width, f->height);
}

uint64_t glint__held_bytes(const glint_frame *f, const glint_scene *s)
{
    uint64_t sum = 0;
    if (f) {
        const glint_post *st = &f->post;
        const cl_mem ms[] = {f->view.d_view,   f->view.d_headlight, f->vout.d_vout,
                             f->bins.d_tri,    f->bins.d_chunks,    f->planes.d_color,
                             f->planes.d_depth, f->planes.d_tiles,  st->d_rgb8,
                             st->d_post,       st->d_packed,
                             st->d_fine_t,     st->d_fine_index,    st->d_levels,
                             st->d_qtab,       st->d_ring,          st->d_acc,
                             st->d_partial,    f->planes.d_layers, f->planes.d_pyramid,
                             f->shadows.d_maps, f->shadows.d_records, f->shadows.d_casters,
                             f->shadows.d_lights, f->shadows.d_view, f->shadows.d_tiles,
                             f->planes.d_counts, f->planes.d_seen};
        for (size_t i = 0; i < sizeof ms / sizeof ms[0]; ++i)
            sum += glint__mem_size(ms[i]);
    }
    if (s) {
        const cl_mem ms[] = {s->d_vin, s->d_vmat, s->d_idx, s->d_mat, s->d_lights, s->d_tkt};
        for (size_t i = 0; i < sizeof ms / sizeof ms[0]; ++i)
            sum += glint__mem_size(ms[i]);
    }
    return sum;
}
