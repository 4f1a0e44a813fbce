/* raster.c: stage 2 launches: triangle setup, chunk bounds, tile raster;
 * and its hand-offs: the bins (setup -> raster) and the planes (raster ->
 * shading, post stage, readback). */
#include <math.h>
#include <string.h>

#include "raster.h"

static void release_mem(cl_mem *m)
{
    if (*m)
        clReleaseMemObject(*m);
    *m = NULL;
}

/* ------------------------------------------------------------ bins */

/* Chunk and group bounds; twice with transparency (the opaque and the
 * transmissive triangles bounded apart: kernels/raster.cl, glint_chunks). */
static uint64_t chunk_bytes(uint32_t nchunks, bool transparent)
{
    return ((uint64_t)nchunks + (nchunks + GLINT_GROUP - 1) / GLINT_GROUP + 1) * 2 * 4 *
           (transparent ? 2 : 1);
}

glint_result glint__bins_reserve(glint_context *ctx, glint_bins *b, uint32_t tstride,
                                 uint32_t nchunks, bool transparent)
{
    GLINT_TRY(glint__buffer_grow(ctx, &b->d_tri, &b->tri_bytes, (size_t)tstride * GLINT_T_FIELDS * 4,
                                 "triangle setup records"));
    return glint__buffer_grow(ctx, &b->d_chunks, &b->chunk_bytes,
                              chunk_bytes(nchunks, transparent), "chunk bounds");
}

void glint__bins_release(glint_bins *b)
{
    release_mem(&b->d_tri);
    release_mem(&b->d_chunks);
    b->tri_bytes = b->chunk_bytes = 0;
}

void glint__need_bins(glint_device_need *n, uint32_t tstride, uint32_t nchunks, bool transparent)
{
    glint__need_add(n, (uint64_t)tstride * GLINT_T_FIELDS * 4, "triangle setup records");
    glint__need_add(n, chunk_bytes(nchunks, transparent), "chunk bounds");
}

/* ------------------------------------------------------------ planes */

glint_result glint__planes_create(glint_context *ctx, uint32_t width, uint32_t height,
                                  glint_planes *out)
{
    memset(out, 0, sizeof *out);
    out->width = width;
    out->height = height;
    out->tiles_x = (width + GLINT_TILE - 1) / GLINT_TILE;
    out->tiles_y = (height + GLINT_TILE - 1) / GLINT_TILE;
    const size_t px = (size_t)width * height;
    glint_result r = GLINT_OK;
    GLINT_CHECK(r, glint__device_buffer(ctx, CL_MEM_READ_WRITE, px * 3 * sizeof(float), NULL,
                                        &out->d_color, "the colour image"));
    out->color_bytes = px * 3 * sizeof(float);
    GLINT_CHECK(r, glint__device_buffer(ctx, CL_MEM_READ_WRITE, px * sizeof(float), NULL,
                                        &out->d_depth, "the depth image"));
    GLINT_CHECK(r, glint__device_buffer(ctx, CL_MEM_READ_WRITE,
                                        (size_t)out->tiles_x * out->tiles_y, NULL, &out->d_tiles,
                                        "the tile flags"));
    return GLINT_OK;
cleanup:
    glint__planes_release(out);
    return r;
}

void glint__planes_release(glint_planes *pl)
{
    release_mem(&pl->d_color);
    release_mem(&pl->d_depth);
    release_mem(&pl->d_tiles);
    release_mem(&pl->d_layers);
    release_mem(&pl->d_pyramid);
    release_mem(&pl->d_counts);
    release_mem(&pl->d_seen);
    pl->seen_bytes = pl->counts_bytes = 0;
    pl->layers_bytes = pl->pyramid_bytes = 0;
}

/* The layers' rows: the width rounded up to a multiple of 8 (raster.cl's
 * GLINT_LWIDTH: a block's 8 lanes stay in their row). */
static uint64_t layer_row(uint32_t w)
{
    return ((uint64_t)w + 7) & ~(uint64_t)7;
}

static uint64_t layers_bytes(uint32_t w, uint32_t h)
{
    return glint__mul_sat(layer_row(w) * h, GLINT_LAYER_PLANES * sizeof(float));
}

glint_result glint__planes_reserve_vis(glint_context *ctx, glint_planes *pl)
{
    return glint__buffer_grow(ctx, &pl->d_color, &pl->color_bytes,
                              (size_t)pl->width * pl->height * 4 * sizeof(float),
                              "the colour image");
}

/* Tiles of a width x height raster. */
static uint64_t tile_count(uint32_t w, uint32_t h)
{
    return (uint64_t)((w + GLINT_TILE - 1) / GLINT_TILE) * ((h + GLINT_TILE - 1) / GLINT_TILE);
}

static size_t counts_bytes(uint32_t tiles)
{
    return ((size_t)GLINT_AD_COUNTS + tiles) * sizeof(cl_uint);
}

glint_result glint__planes_reserve_adaptive(glint_context *ctx, glint_planes *pl, uint32_t nt)
{
    const size_t cb = counts_bytes(pl->tiles_x * pl->tiles_y);
    GLINT_TRY(glint__buffer_grow(ctx, &pl->d_counts, &pl->counts_bytes, cb,
                                 "the adaptive shading counters"));
    GLINT_TRY(glint__buffer_grow(ctx, &pl->d_seen, &pl->seen_bytes, nt ? nt : 1,
                                 "the triangles seen (adaptive shading)"));
    const cl_uchar zero = 0;
    cl_int err = clEnqueueFillBuffer(ctx->queue, pl->d_counts, &zero, 1, 0, cb, 0, NULL, NULL);
    if (err == CL_SUCCESS)
        err = clEnqueueFillBuffer(ctx->queue, pl->d_seen, &zero, 1, 0, nt ? nt : 1, 0, NULL, NULL);
    return err == CL_SUCCESS ? GLINT_OK
                             : glint__fail_cl(ctx, err, "clEnqueueFillBuffer (adaptive shading)");
}

glint_result glint__adaptive_counts(glint_context *ctx, const glint_planes *pl,
                                    uint64_t out[GLINT_AD_COUNTS])
{
    const uint32_t tiles = pl->tiles_x * pl->tiles_y;
    cl_uint *c = glint__alloc(ctx, counts_bytes(tiles));
    if (!c)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (counters)");
    const cl_int err = clEnqueueReadBuffer(ctx->queue, pl->d_counts, CL_TRUE, 0,
                                           counts_bytes(tiles), c, 0, NULL, NULL);
    if (err == CL_SUCCESS) {
        for (int k = 0; k < GLINT_AD_COUNTS; ++k)
            out[k] = c[k];
        for (uint32_t t = 0; t < tiles; ++t)
            out[GLINT_AD_PIX_PIXEL] += c[GLINT_AD_COUNTS + t];
    }
    glint__free(ctx, c);
    return err == CL_SUCCESS ? GLINT_OK
                             : glint__fail_cl(ctx, err, "clEnqueueReadBuffer (adaptive counters)");
}

void glint__need_adaptive(glint_device_need *n, uint32_t nt, uint32_t w, uint32_t h)
{
    glint__need_add(n, counts_bytes((uint32_t)tile_count(w, h)), "the adaptive shading counters");
    glint__need_add(n, nt, "the triangles seen (adaptive shading)");
}

void glint__need_planes_vis(glint_device_need *n, uint32_t w, uint32_t h)
{
    glint__need_add(n, (uint64_t)w * h * sizeof(float), "the colour image's triangle plane");
}

uint32_t glint__pyramid_levels(uint32_t w, uint32_t h)
{
    uint32_t l = 0;
    for (; w > 1 || h > 1; ++l)
        w = (w + 1) / 2, h = (h + 1) / 2;
    return l;
}

uint64_t glint__pyramid_bytes(uint32_t w, uint32_t h)
{
    uint64_t sum = 0;
    while (w > 1 || h > 1) {
        w = (w + 1) / 2, h = (h + 1) / 2;
        sum += (uint64_t)w * h * 3 * sizeof(float);
    }
    return sum;
}

void glint__need_layers(glint_device_need *n, uint32_t w, uint32_t h, bool frost, bool tile_layers)
{
    if (!tile_layers)
        glint__need_add(n, layers_bytes(w, h), "the transparency layers");
    if (frost)
        glint__need_add(n, glint__pyramid_bytes(w, h), "the frosted glass's image pyramid");
}

void glint__need_planes(glint_device_need *n, uint32_t w, uint32_t h)
{
    const uint64_t px = (uint64_t)w * h;
    glint__need_add(n, glint__mul_sat(px, 3 * sizeof(float)), "the colour image");
    glint__need_add(n, glint__mul_sat(px, sizeof(float)), "the depth image");
    glint__need_add(n, tile_count(w, h), "the tile flags");
}

/* Rows y0.. of plane c (0..2: colour R, G, B; 3: depth), columns x0..x0 + w
 * - 1, into out (w x h floats). */
static glint_result read_rect(glint_context *ctx, const glint_planes *pl, uint32_t c, uint32_t x0,
                              uint32_t y0, uint32_t w, uint32_t h, float *out)
{
    const size_t origin[3] = {(size_t)x0 * 4, (size_t)(c < 3 ? c : 0) * pl->height + y0, 0};
    const size_t host[3] = {0, 0, 0}, region[3] = {(size_t)w * 4, h, 1};
    cl_int err = clEnqueueReadBufferRect(ctx->queue, c < 3 ? pl->d_color : pl->d_depth, CL_TRUE,
                                         origin, host, region, (size_t)pl->width * 4, 0,
                                         (size_t)w * 4, 0, out, 0, NULL, NULL);
    return err == CL_SUCCESS ? GLINT_OK : glint__fail_cl(ctx, err, "clEnqueueReadBufferRect");
}

glint_result glint__planes_region(glint_context *ctx, const glint_planes *pl, uint32_t c,
                                  uint32_t x0, uint32_t y0, uint32_t w, uint32_t h, float *out)
{
    if (c > 3 || x0 > pl->width || w > pl->width - x0 || y0 > pl->height || h > pl->height - y0)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "image region out of range");
    if (w == 0 || h == 0)
        return GLINT_OK;
    GLINT_TRY(read_rect(ctx, pl, c, x0, y0, w, h, out));
    if (!pl->fused)
        return GLINT_OK;
    /* a fused raster: the background is where the tile was not drawn, or
     * (unless it cleared the colour too) the depth is 0 (kernels/raster.cl) */
    const size_t nt = (size_t)pl->tiles_x * pl->tiles_y;
    const size_t px = (size_t)w * h;
    glint_result r = GLINT_OK;
    uint8_t *drawn = glint__alloc(ctx, nt);
    const bool by_depth = !pl->colour_cleared || c == 3;
    float *depth = c < 3 && by_depth ? glint__alloc(ctx, px * sizeof(float)) : out;
    if (!drawn || !depth) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
        goto cleanup;
    }
    GLINT_CL(ctx, r,
             clEnqueueReadBuffer(ctx->queue, pl->d_tiles, CL_TRUE, 0, nt, drawn, 0, NULL, NULL),
             "clEnqueueReadBuffer (tile flags)");
    if (c < 3 && by_depth)
        GLINT_CHECK(r, read_rect(ctx, pl, 3, x0, y0, w, h, depth));
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const size_t i = (size_t)y * w + x;
            const size_t t = (size_t)((y0 + y) / GLINT_TILE) * pl->tiles_x + (x0 + x) / GLINT_TILE;
            if (!drawn[t] || (by_depth && depth[i] == 0.0f))
                out[i] = 0.0f;
        }
cleanup:
    glint__free(ctx, drawn);
    if (depth != out)
        glint__free(ctx, depth);
    return r;
}

/* ------------------------------------------------------------ stage */

glint_result glint__composite_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                    const glint_view_device *v, glint_planes *pl, bool frost,
                                    bool in_place, const uint32_t *tiles)
{
    const bool by_tile = tiles != NULL;
    const uint32_t levels = frost ? glint__pyramid_levels(pl->width, pl->height) : 0;
    if (levels) {
        GLINT_TRY(glint__buffer_grow(ctx, &pl->d_pyramid, &pl->pyramid_bytes,
                                     (size_t)glint__pyramid_bytes(pl->width, pl->height),
                                     "the frosted glass's image pyramid"));
        /* level l + 1 from level l, the colour image being level 0; the
         * levels lie one after the other in the pyramid (offsets in floats) */
        cl_uint w = pl->width, h = pl->height, from = 0, to = 0;
        for (uint32_t l = 0; l < levels; ++l) {
            const cl_uint dw = (w + 1) / 2, dh = (h + 1) / 2;
            cl_mem args[] = {l ? pl->d_pyramid : pl->d_color, pl->d_pyramid};
            const cl_uint vals[] = {from, to, w, h};
            size_t n = (size_t)dw * dh, ls = 64;
            GLINT_TRY(glint__kernel_mems(ctx, p->k_pyramid, 0, args, 2));
            GLINT_TRY(glint__kernel_uints(ctx, p->k_pyramid, 2, vals, 4));
            GLINT_TRY(glint__launch(ctx, p->k_pyramid, 1, &n, &ls, NULL));
            from = to, to += 3 * dw * dh;
            w = dw, h = dh;
        }
    }
    cl_mem args[] = {v->d_view,   s->d_idx,    s->d_vin,
                     s->d_tkt,    pl->d_color, levels ? pl->d_pyramid : NULL,
                     pl->d_layers, pl->d_tiles};
    GLINT_TRY(glint__kernel_mems(ctx, p->k_composite, 0, args, 8));
    const uint32_t big = pl->width > pl->height ? pl->width : pl->height;
    const cl_float lod_scale = (cl_float)log2((double)big);
    const cl_int nlev = (cl_int)levels;
    cl_int err = clSetKernelArg(p->k_composite, 8, sizeof lod_scale, &lod_scale);
    if (err == CL_SUCCESS)
        err = clSetKernelArg(p->k_composite, 9, sizeof nlev, &nlev);
    if (err != CL_SUCCESS)
        return glint__fail_cl(ctx, err, "clSetKernelArg (glint_composite)");
    size_t n = (size_t)pl->width * pl->height, ls = 64;
    if (by_tile) { /* 2D (GLINT_COMPOSITE_TILES) over the tiles glass can reach, in
                      work-groups of up to 1024 pixels along a row: those of 64 cost
                      ~1 ns a pixel more, where a tile without glass returns at once */
        if (tiles[0] > tiles[2] || tiles[1] > tiles[3])
            return GLINT_OK; /* no glass in the image */
        const size_t o2[2] = {(size_t)tiles[0] * GLINT_TILE, (size_t)tiles[1] * GLINT_TILE};
        const size_t g2[2] = {(size_t)(tiles[2] - tiles[0] + 1) * GLINT_TILE,
                              (size_t)(tiles[3] - tiles[1] + 1) * GLINT_TILE};
        size_t l2[2] = {GLINT_TILE, 1};
        while (l2[0] < 1024 && l2[0] < g2[0])
            l2[0] *= 2;
        GLINT_TRY(glint__launch_at(ctx, p->k_composite, 2, o2, g2, l2, NULL));
    } else {
        GLINT_TRY(glint__launch(ctx, p->k_composite, 1, &n, &ls, NULL));
    }
    if (in_place)
        return GLINT_OK;
    /* the sum planes (the first three) are the composite: their rows, less
     * the padding, to the colour planes */
    const size_t row = (size_t)layer_row(pl->width) * sizeof(float);
    const size_t origin[3] = {0, 0, 0};
    const size_t region[3] = {(size_t)pl->width * sizeof(float), pl->height, 3};
    err = clEnqueueCopyBufferRect(ctx->queue, pl->d_layers, pl->d_color, origin, origin, region,
                                  row, row * pl->height, (size_t)pl->width * sizeof(float),
                                  n * sizeof(float), 0, NULL, NULL);
    return err == CL_SUCCESS ? GLINT_OK
                             : glint__fail_cl(ctx, err, "clEnqueueCopyBufferRect (composite)");
}

glint_result glint__raster_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                 const glint_view_device *v, const glint_vertex_out *vo,
                                 const glint_bins *b, glint_planes *pl,
                                 const glint_raster_encode *enc, bool transparent,
                                 const glint_raster_lit *lit, const glint_adaptive_pass *ad,
                                 uint32_t local_size, glint_raster_events *ev)
{
    const glint_raster_lit unlit = {NULL, NULL, NULL, NULL};
    if (!lit)
        lit = &unlit;
    const bool lights = lit->lights != NULL;
    cl_mem setup_args[] = {v->d_view, s->d_idx, vo->d_vout, b->d_tri};
    GLINT_TRY(glint__kernel_mems(ctx, p->k_setup, 0, setup_args, 4));
    size_t n = ((size_t)s->nt + 7) / 8, ls = 8; /* 8 triangles per work-item */
    GLINT_TRY(glint__launch(ctx, p->k_setup, 1, &n, &ls, &ev->setup));
    cl_mem chunk_args[] = {v->d_view, b->d_tri, b->d_chunks, transparent ? s->d_tkt : NULL};
    GLINT_TRY(glint__kernel_mems(ctx, p->k_chunks, 0, chunk_args, 4));
    size_t nchunks = ((size_t)s->nt + GLINT_CHUNK - 1) / GLINT_CHUNK;
    n = (nchunks + GLINT_GROUP - 1) / GLINT_GROUP, ls = 4;
    GLINT_TRY(glint__launch(ctx, p->k_chunks, 1, &n, &ls, &ev->chunks));
    const glint_raster_encode none = {NULL, NULL, NULL};
    if (!enc)
        enc = &none;
    pl->fused = enc->rgb8 != NULL;
    pl->colour_cleared = pl->fused && transparent;
    /* a map draws no glass; a CPU's raster keeps a composite within the
     * tile in the tile's own array */
    const bool layers = transparent && !pl->depth_only && !pl->tile_layers;
    if (layers)
        GLINT_TRY(glint__buffer_grow(ctx, &pl->d_layers, &pl->layers_bytes,
                                     (size_t)layers_bytes(pl->width, pl->height),
                                     "the transparency layers"));
    cl_mem raster_args[] = {v->d_view,     s->d_idx,        vo->d_vout,      b->d_tri,
                            b->d_chunks,   pl->d_color,     pl->d_depth,     enc->constants,
                            enc->packed,   enc->rgb8,       pl->d_tiles,
                            transparent ? s->d_tkt : NULL,
                            layers ? pl->d_layers : NULL,
                            lights ? s->d_vin : NULL,
                            lights ? s->d_vmat : NULL,
                            lights ? s->d_mat : NULL,
                            lit->lights,   lit->casters,    lit->records,    lit->maps,
                            ad ? ad->counts : NULL, ad ? ad->seen : NULL};
    GLINT_TRY(glint__kernel_mems(ctx, p->k_raster, 0, raster_args, 22));
    /* one work-item per tile: any local size gives the same bytes */
    n = (size_t)pl->tiles_x * pl->tiles_y, ls = local_size ? local_size : 4;
    return glint__launch(ctx, p->k_raster, 1, &n, &ls, &ev->raster);
}
