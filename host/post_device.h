/* post_device.h: stage 3 on the device (post_device.c): the post stage as
 * an object of its own, with its tables on the device, its scratch and the
 * 8-bit image it writes, run on a raster's planes (or an image given in
 * memory: glint_image_encode). */
#ifndef GLINT_POST_DEVICE_H
#define GLINT_POST_DEVICE_H
#include "post.h"
#include "raster.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The configuration of the last prepare, its tables on the device, the
 * wavefront's error ring, and the output. */
typedef struct glint_post {
    glint_post_params params;
    bool prepared;
    uint32_t width, height; /* of the planes it was prepared for */
    glint_post_tables tables;
    bool have_tables;
    cl_mem d_post;                 /* glint_gpu_post */
    cl_mem d_packed;               /* method none: the code table and qtab folded */
    cl_mem d_fine_t, d_fine_index; /* fine / cell table (a 1-entry dummy when unused) */
    cl_mem d_levels, d_qtab;
    cl_mem d_ring; /* int4 error ring of the raster wavefront */
    size_t ring_bytes;
    uint32_t ring_rows; /* its layout: band slots of this many rows */
    cl_mem d_acc;       /* error rows of the serpentine scan */
    size_t acc_bytes;
    cl_mem d_partial;               /* saturation maxima per work-item */
    glint_gpu_post gpu;             /* the constants of the last stage */
    cl_mem d_rgb8;                  /* uint8 RGB interleaved: the output */
    size_t rgb8_bytes;              /* its size (halftone output is larger than the input) */
    uint32_t out_width, out_height; /* of the RGB8 image the last stage wrote */
} glint_post;

/* Wavefront tuning (tests shrink it to cross many tiles on small images):
 * rows per band and steps per tile; 0 = the defaults. */
extern uint32_t glint__post_band_rows, glint__post_tile_steps;

/* A post stage for width x height planes with a 3 W H byte output. */
glint_result glint__post_create(glint_context *ctx, uint32_t width, uint32_t height,
                                glint_post *out);
void glint__post_release(glint_context *ctx, glint_post *st);
/* Builds the host tables of p unless st has them (dropping the device
 * copies of other tables); no device allocation. */
glint_result glint__post_tables_ready(glint_context *ctx, glint_post *st,
                                      const glint_post_params *p);
/* The post stage's device buffers for p on width x height planes, but its
 * output (tables: the ready ones; the output is glint__post_out_bytes). */
void glint__post_need(glint_device_need *n, const glint_post *st, uint32_t width, uint32_t height,
                      const glint_post_params *p);
/* Makes st's tables and buffers serve p on width x height planes (the
 * output grown to its size). */
glint_result glint__post_prepare(glint_context *ctx, glint_post *st, uint32_t width,
                                 uint32_t height, const glint_post_params *p);
/* True when the raster can encode its tiles itself for p (the plain encode:
 * no dithering, no saturation maximum; glint_gpu_view.encode_fused). */
bool glint__post_fusable(const glint_post_params *p);
/* Writes the prepared configuration's constants (saturation maximum max,
 * 0 unless "max") to the device, for a stage enqueued after it. */
glint_result glint__post_constants(glint_context *ctx, glint_post *st, float max);
/* What a raster that encodes its tiles needs of st (prepared, constants
 * written). */
void glint__post_raster_encode(const glint_post *st, glint_raster_encode *out);
/* Enqueues the post stage of the prepared configuration on pl's colour
 * planes; *first and *last (last may be NULL) get the events of its first
 * and last launch, for the stage's device time. Saturation "max" reads the
 * maximum back (one blocking read) before the quantization launches. The
 * plain encode runs from raster (the raster program, which holds it; NULL:
 * the context's default one), the rest from the dither program; a program
 * it builds adds its build time to *build_ms. */
glint_result glint__post_stage(glint_context *ctx, glint_program *raster, glint_post *st,
                               const glint_planes *pl, cl_event *first, cl_event *last,
                               double *build_ms);

#ifdef __cplusplus
}
#endif
#endif
