/* upload.h: the scene's device copy, in the kernels' layouts (upload.c). */
#ifndef GLINT_UPLOAD_H
#define GLINT_UPLOAD_H
#include "memory.h"
#include "scene.h"

#ifdef __cplusplus
extern "C" {
#endif


glint_result glint__scene_upload(glint_scene *s, double *upload_ms);
/* glint_gpu_material.spec_cut for the exponent ns */
float glint__spec_cut(float ns);
/* The lights in the kernel's order: grouped by class (kind, attenuation
 * rule, Warn p = 1), scene order within a class. */
void glint__lights_ordered(const glint_gpu_light *in, uint32_t n, glint_gpu_light *out);
/* The number of glint_gpu_light8 groups of n lights: each class's lights
 * in groups of 8, the last one padded; at least 1 (no lights: one group of
 * padding). */
uint32_t glint__light_groups(const glint_gpu_light *in, uint32_t n);
/* The device layout of n ordered lights: glint__light_groups(in, n) groups. */
void glint__lights_pack(const glint_gpu_light *in, uint32_t n, glint_gpu_light8 *out);
/* The scene's device copy, as glint__scene_upload allocates it. */
void glint__need_scene(glint_device_need *n, const glint_scene *s);

#ifdef __cplusplus
}
#endif
#endif
