/* frame.h: the render target (frame.c): the view constants, the stages'
 * hand-offs (vertex output, bins, planes), the post stage and its output,
 * and the host copies read back on demand. */
#ifndef GLINT_FRAME_H
#define GLINT_FRAME_H
#include "image.h"
#include "post_device.h"
#include "shade.h"

#ifdef __cplusplus
extern "C" {
#endif

struct glint_frame {
    glint_context *ctx;
    uint32_t width, height;
    glint_view_device view;
    glint_vertex_out vout; /* vertex stage -> raster */
    glint_bins bins;       /* setup -> raster */
    glint_planes planes;   /* raster (and shading) -> post stage, readback */
    glint_shadow_maps shadows; /* shadow maps -> the shading */
    glint_post post;       /* -> the 8-bit image */
    bool rendered;
    glint_render_stats stats; /* of the last render (glint_frame_get_stats) */
    bool have_rgb, have_linear, have_depth; /* host copies current */
    float *h_linear, *h_depth;
    uint8_t *h_rgb8;
    size_t h_rgb8_bytes;
};

/* The frame's own buffers at width x height with an RGB8 image of
 * rgb8_bytes (3 W H, or the halftone output), as glint_frame_create and
 * the post stage allocate them. */
void glint__need_frame(glint_device_need *n, uint32_t width, uint32_t height, uint64_t rgb8_bytes);

#ifdef __cplusplus
}
#endif
#endif
