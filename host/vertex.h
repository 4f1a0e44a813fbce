/* vertex.h: stage 1, vertex lighting (vertex.c), and its hand-off to the
 * raster: the clip position and intensities of every unique vertex. */
#ifndef GLINT_VERTEX_H
#define GLINT_VERTEX_H
#include "camera.h"
#include "upload.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The vertex stage's output, SoA (GLINT_VOUT_* fields, stride
 * glint_gpu_view.vertex_stride), grown to the largest scene rendered. */
typedef struct glint_vertex_out {
    cl_mem d_vout;
    size_t bytes;
} glint_vertex_out;

/* At least vstride vertices' room. */
glint_result glint__vertex_out_reserve(glint_context *ctx, glint_vertex_out *vo, uint32_t vstride);
void glint__vertex_out_release(glint_vertex_out *vo);
void glint__need_vertex_out(glint_device_need *n, uint32_t vstride);

/* Lights every vertex of s with the light groups lights (the headlight's,
 * the scene's, or those that cast no shadow) into vo, with v's constants. */
glint_result glint__vertex_stage(glint_context *ctx, glint_program *p, const glint_scene *s,
                                 const glint_view_device *v, cl_mem lights,
                                 const glint_vertex_out *vo, cl_event *ev);

#ifdef __cplusplus
}
#endif
#endif
