/* raster.h: stage 2 (raster.c): triangle setup, chunk bounds and the tile
 * raster, with its two hand-offs: the bins (setup records and chunk bounds,
 * setup -> raster) and the planes (the colour and depth images, raster ->
 * shading and the post stage, and what the frame reads back). */
#ifndef GLINT_RASTER_H
#define GLINT_RASTER_H
#include "vertex.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Setup records (GLINT_T_* fields, SoA, stride glint_gpu_view.tri_stride)
 * and chunk and group bounds, grown to the largest scene rendered. */
typedef struct glint_bins {
    cl_mem d_tri;
    size_t tri_bytes;
    cl_mem d_chunks;
    size_t chunk_bytes;
} glint_bins;

/* transparent: the opaque and the transmissive triangles bounded apart */
glint_result glint__bins_reserve(glint_context *ctx, glint_bins *b, uint32_t tstride,
                                 uint32_t nchunks, bool transparent);
void glint__bins_release(glint_bins *b);
void glint__need_bins(glint_device_need *n, uint32_t tstride, uint32_t nchunks, bool transparent);

/* The raster's images: float R, G, B planes and a depth plane of width x
 * height, and a byte per 32x32 tile. After a raster that encoded its
 * tiles (fused), the device holds only the covered pixels of the drawn
 * tiles (d_tiles says which): glint__planes_region reads them as a
 * cleared image would hold them. */
typedef struct glint_planes {
    uint32_t width, height, tiles_x, tiles_y;
    cl_mem d_color; /* float R, G, B planes */
    cl_mem d_depth; /* float plane */
    cl_mem d_tiles; /* uint8 per tile: drawn, written by a fused raster */
    cl_mem d_layers; /* GLINT_LAYER_PLANES float planes: the transparency pass's, or NULL */
    size_t layers_bytes;
    cl_mem d_pyramid; /* frosted glass: the opaque image's levels 1.. (glint__pyramid_levels) */
    cl_mem d_counts;  /* adaptive shading's GLINT_AD_COUNTS counters and one per tile, or NULL */
    size_t counts_bytes;
    cl_mem d_seen;    /* adaptive shading: a byte per triangle, 1 where it is seen */
    size_t seen_bytes;
    size_t pyramid_bytes;
    size_t color_bytes; /* of d_color: 3 planes, or 4 with the shadows' triangle plane */
    bool fused;
    bool depth_only; /* a shadow map: d_depth only (d_color NULL) */
    bool tile_layers; /* the raster keeps the transparency layers per tile (GLINT_LAYER_TILE):
                         no d_layers */
    bool colour_cleared; /* the fused raster cleared the colour of the tiles it drew too
                            (transparency): only the tile flags mask what is read back */
} glint_planes;

glint_result glint__planes_create(glint_context *ctx, uint32_t width, uint32_t height,
                                  glint_planes *out);
void glint__planes_release(glint_planes *pl);
void glint__need_planes(glint_device_need *n, uint32_t width, uint32_t height);
/* The colour image with a fourth plane, the triangle of each pixel (a
 * Gouraud frame with shadows: GLINT_SHADOW_VIS), and its bytes beyond the
 * three planes. */
glint_result glint__planes_reserve_vis(glint_context *ctx, glint_planes *pl);
void glint__need_planes_vis(glint_device_need *n, uint32_t width, uint32_t height);
/* The transparency pass's planes of a width x height raster, and with
 * frost the pyramid of the opaque image. */
void glint__need_layers(glint_device_need *n, uint32_t width, uint32_t height, bool frost,
                        bool tile_layers);
/* Levels of the pyramid above a width x height image (halving, rounded
 * up, down to 1 x 1), and their bytes (three float planes each). */
uint32_t glint__pyramid_levels(uint32_t width, uint32_t height);
uint64_t glint__pyramid_bytes(uint32_t width, uint32_t height);
/* Plane c (0..2: colour R, G, B; 3: depth) of the rectangle x0, y0, w x h
 * into out (w h floats), as a cleared image would hold it (see above). */
glint_result glint__planes_region(glint_context *ctx, const glint_planes *pl, uint32_t c,
                                  uint32_t x0, uint32_t y0, uint32_t w, uint32_t h, float *out);

/* What a raster that encodes its tiles reads and writes
 * (glint_gpu_view.encode_fused): the post stage's constants, its packed
 * table (glint_post_pack), and the 8-bit image (post_device.h fills it). */
typedef struct glint_raster_encode {
    cl_mem constants, packed, rgb8;
} glint_raster_encode;

typedef struct glint_raster_events {
    cl_event setup, chunks, raster;
} glint_raster_events;

/* Setup, chunk bounds and the tile raster of s from vo into pl (the bins
 * in between); enc NULL: the raster leaves the encode to the post stage
 * (the view's encode_fused must say the same). local_size: the raster's
 * work-group size, 0 = automatic (the bytes are the same for every one). */
/* What a raster that lights transmissive layers per pixel reads
 * (GLINT_PROGRAM_RASTER_LIT): the lights (the headlight's group, the
 * scene's, or those that cast no shadow), and with shadows the casting
 * lights, their records and maps (host/shadow.h), else NULL. */
typedef struct glint_raster_lit {
    cl_mem lights, casters, records, maps;
} glint_raster_lit;

/* Adaptive shading's buffers the raster writes: the counters (it adds its
 * covered pixels) and a byte per triangle, 1 where a tile shows it. */
typedef struct glint_adaptive_pass {
    cl_mem counts, seen;
} glint_adaptive_pass;

/* lit: where the raster lights transmissive layers (NULL: it does not);
 * ad: adaptive shading (NULL: none). */
glint_result glint__raster_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                 const glint_view_device *v, const glint_vertex_out *vo,
                                 const glint_bins *b, glint_planes *pl,
                                 const glint_raster_encode *enc, bool transparent,
                                 const glint_raster_lit *lit, const glint_adaptive_pass *ad,
                                 uint32_t local_size, glint_raster_events *ev);
/* Adaptive shading's counters (GLINT_AD_COUNTS uints) and seen bytes (nt),
 * kept in pl, zeroed. */
glint_result glint__planes_reserve_adaptive(glint_context *ctx, glint_planes *pl, uint32_t nt);
void glint__need_adaptive(glint_device_need *n, uint32_t nt, uint32_t width, uint32_t height);
/* The counters of the frame drawn into pl (after it finished), the
 * per-tile ones summed into GLINT_AD_PIX_PIXEL. */
glint_result glint__adaptive_counts(glint_context *ctx, const glint_planes *pl,
                                    uint64_t out[GLINT_AD_COUNTS]);
/* The deferred composite (glint__composite_deferred; kernels/raster.cl,
 * glint_composite), after the raster and the shade pass: with frost the
 * pyramid of the opaque image first; then the planes' colour becomes the
 * layers' composite (in_place: the program has no shift, and writes the
 * colour image itself; tiles, where the program composites by tile
 * (GLINT_COMPOSITE_TILES; else NULL): the inclusive tile rectangle x0 y0 x1
 * y1 all glass lies in (glint__view_box_tiles), the tiles no glass reached
 * returning at once). */
glint_result glint__composite_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                    const glint_view_device *v, glint_planes *pl, bool frost,
                                    bool in_place, const uint32_t *tiles);

#ifdef __cplusplus
}
#endif
#endif
