/* abi_check.c: the host side of kernels/glint_abi.h must match what OpenCL C
 * compiles: sizes and offsets of every struct crossing the boundary. */
#include <stddef.h>

#include "result.h"

_Static_assert(sizeof(glint_gpu_light) == 80, "glint_gpu_light layout");
_Static_assert(offsetof(glint_gpu_light, p) == 8, "glint_gpu_light.p");
_Static_assert(offsetof(glint_gpu_light, color) == 32, "glint_gpu_light.color");
_Static_assert(offsetof(glint_gpu_light, inv_range2) == 56, "glint_gpu_light.inv_range2");
_Static_assert(offsetof(glint_gpu_light, warn_p) == 68, "glint_gpu_light.warn_p");
_Static_assert(sizeof(glint_gpu_light8) == 640, "glint_gpu_light8 layout");
_Static_assert(offsetof(glint_gpu_light8, live) == 608, "glint_gpu_light8.live");
_Static_assert(sizeof(glint_gpu_material) == 48, "glint_gpu_material layout");
_Static_assert(offsetof(glint_gpu_material, ns) == 24, "glint_gpu_material.ns");
_Static_assert(offsetof(glint_gpu_material, double_sided) == 32, "glint_gpu_material.double_sided");
_Static_assert(sizeof(glint_gpu_view) == 240, "glint_gpu_view layout");
_Static_assert(sizeof(glint_gpu_shadow) == 480, "glint_gpu_shadow layout");
_Static_assert(offsetof(glint_gpu_shadow, faces) == 408, "glint_gpu_shadow.faces");
_Static_assert(offsetof(glint_gpu_shadow, texel) == 456, "glint_gpu_shadow.texel");
_Static_assert(offsetof(glint_gpu_view, eye) == 64, "glint_gpu_view.eye");
_Static_assert(offsetof(glint_gpu_view, ambient) == 96, "glint_gpu_view.ambient");
_Static_assert(offsetof(glint_gpu_view, num_light_groups) == 112,
               "glint_gpu_view.num_light_groups");
_Static_assert(offsetof(glint_gpu_view, tri_stride) == 144, "glint_gpu_view.tri_stride");
_Static_assert(GLINT_LUT_SIZE == 256, "the encode search assumes 256 entries");
_Static_assert(GLINT_T_C0 + 9 == GLINT_T_BB0, "setup record colour fields");
_Static_assert(GLINT_T_BB1 + 1 == GLINT_T_FIELDS, "setup record size");
/* the limits of docs/pipeline.md, "Limits" */
_Static_assert(GLINT_FRAME_MAX_SIDE - 1 < 0x7fff,
               "packed boxes: the largest pixel coordinate stays below the empty box's 0x7fff "
               "and y << 16 stays positive");
_Static_assert(GLINT_BB_EMPTY == (0x7fff | 0x7fff << 16), "the empty box");
_Static_assert(3ull * GLINT_FRAME_MAX_SIDE * GLINT_FRAME_MAX_SIDE <= 0xffffffffull,
               "pixel indices: colour planes and RGB8 bytes (3 W H) fit 32 bits");
_Static_assert((1ull << 20) / GLINT_FRAME_MAX_SIDE >= 2,
               "the guard band (g = 2^20 / max(W, H) - 1 >= 1) contains the screen");
_Static_assert((unsigned long long)GLINT_T_FIELDS * GLINT_MAX_TRIANGLES <= 0xffffffffull &&
                   GLINT_MAX_TRIANGLES % 16 == 0,
               "setup record indices f * stride + t fit 32 bits");
_Static_assert((unsigned long long)GLINT_VOUT_FIELDS * GLINT_MAX_VERTICES <= 0xffffffffull &&
                   GLINT_MAX_VERTICES % 16 == 0 && GLINT_VOUT_FIELDS >= GLINT_VIN_FIELDS,
               "vertex SoA indices f * stride + i fit 32 bits");
_Static_assert(3ull * GLINT_MAX_TRIANGLES <= 0xffffffffull, "triangle index reads idx[3 t + k]");

/* one numbering of the light kinds, the API's and the kernels' */
_Static_assert(GLINT_L_POINT == GLINT_LIGHT_TYPE_POINT, "light kinds: point");
_Static_assert(GLINT_L_DIRECTIONAL == GLINT_LIGHT_TYPE_DIRECTIONAL, "light kinds: directional");
_Static_assert(GLINT_L_SPOT_SMOOTH == GLINT_LIGHT_TYPE_SPOT, "light kinds: spot");
