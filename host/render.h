/* render.h: glint_render, the stages in order (render.c), and what the
 * tests and the bench ask of a render. */
#ifndef GLINT_RENDER_H
#define GLINT_RENDER_H
#include "frame.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct glint_stage_events {
    cl_event vertex, shade, encode, encode_last, shadow_first, shadow_last, adaptive;
    glint_raster_events raster;
} glint_stage_events;

/* The vertex-light evaluations a frame's vertex stage must reach before an
 * automatic width takes the device's 16 lanes: below it the stage costs
 * about a millisecond at 8 lanes, so the 16-lane program's first build
 * (its vertex kernel's first launch ~0.23 s longer, Zen 4) would not pay. */
#define GLINT_WIDE_EVALS (UINT64_C(1) << 21)
/* The lanes an automatic width gives a render of s (per_pixel: per-pixel
 * shading, whose pass lights pixels x lights, always large enough): the
 * device's where the work is large (GLINT_WIDE_EVALS), else 8. */
uint32_t glint__auto_lanes(const glint_scene *s, bool per_pixel);
/* The features glint_render uses for s and desc (validated), with extra's
 * forced ones (tests) on top. */
void glint__render_features(const glint_scene *s, const glint_render_desc *desc,
                            const glint_kernel_features *extra, glint_kernel_features *kf);
/* Everything a render of s into f with post stage p and kernel features
 * kf needs on the device (the post stage's tables must be ready:
 * glint__post_tables_ready; kf->transparent: the layers and the second
 * chunk bounds, kf->frost: the pyramid). */
void glint__render_need(glint_device_need *n, const glint_scene *s, const glint_frame *f,
                        const glint_post_params *p, const glint_kernel_features *kf,
                        const glint_shadow_params *shp);
/* glint_render with the kernel features forced on top of the scene's
 * (tests: coverage counting). */
glint_result glint__render(glint_context *ctx, glint_scene *s, const glint_render_desc *desc,
                           glint_frame *f, const glint_kernel_features *extra);
/* Sum of the sizes of the device buffers f and s hold now (tests, bench). */
uint64_t glint__held_bytes(const glint_frame *f, const glint_scene *s);

#ifdef __cplusplus
}
#endif
#endif
