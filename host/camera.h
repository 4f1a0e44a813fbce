/* camera.h: the camera (or the default one), the headlight and the view
 * constants every stage reads, and their device copy (camera.c). */
#ifndef GLINT_CAMERA_H
#define GLINT_CAMERA_H
#include "memory.h"
#include "scene.h"

#ifdef __cplusplus
extern "C" {
#endif


typedef struct glint_view_setup {
    glint_gpu_view view;
    glint_gpu_light headlight; /* used when the scene has no lights */
    bool use_headlight;
    double view_proj[16];     /* the double-precision matrix (tests, reference); world ->
                                 clip times 2^clip_scale_log2 (homogeneous: the same image) */
    int clip_scale_log2;      /* <= 0: scenes whose clip coordinates would pass 2^100 */
    double eye[3], to_viewer[3]; /* world space, unscaled */
} glint_view_setup;

/* Camera (or the default camera) for an image of width x height. */
glint_result glint__view_setup(const glint_scene *s, uint32_t width, uint32_t height,
                               glint_view_setup *out);

/* True when no triangle of s can need the raster's clip path in view v
 * (every vertex inside the near plane and the guard band, with a margin for
 * the device's float arithmetic): the programs may leave it out. */
bool glint__view_needs_no_clip(const glint_gpu_view *v, const glint_scene *s);

/* The tiles of view v (tiles_x x tiles_y) the box [lo, hi] can reach, with
 * a tile's margin, into tiles[4] (x0, y0, x1, y1, inclusive): true when the
 * box lies in front of the eye with the same float margin as
 * glint__view_needs_no_clip, so that its corners' projections bound it;
 * false (every tile) where it does not, or the box is empty. */
bool glint__view_box_tiles(const glint_gpu_view *v, const float lo[3], const float hi[3],
                           uint32_t tiles[4]);

/* The view constants on the device, one copy per render target: the
 * glint_gpu_view and the headlight's group (used when the scene has no
 * lights). Every stage reads them. */
typedef struct glint_view_device {
    cl_mem d_view;      /* glint_gpu_view */
    cl_mem d_headlight; /* one glint_gpu_light8 */
} glint_view_device;

glint_result glint__view_device_create(glint_context *ctx, glint_view_device *v);
void glint__view_device_release(glint_view_device *v);
void glint__need_view_device(glint_device_need *n);
/* Enqueues the writes of view and (when not NULL) the headlight's group;
 * both must stay valid until the queue has run them. */
glint_result glint__view_device_write(glint_context *ctx, glint_view_device *v,
                                      const glint_gpu_view *view,
                                      const glint_gpu_light8 *headlight);

#ifdef __cplusplus
}
#endif
#endif
