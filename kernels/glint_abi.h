/*
 * glint_abi.h: every struct and buffer layout that crosses the host/kernel
 * boundary. Included by the host (C11) and prepended to the kernel sources
 * (OpenCL C 1.2). Fixed-size types only, explicit padding, sizes checked by
 * _Static_assert on the host (host/abi_check.c).
 *
 * Per-vertex and per-triangle data are structure-of-arrays: one buffer,
 * field f of element i at [f * stride + i], stride >= count (PoCL vectorizes
 * scalar SoA loads across work-items; float3/float4 structs it does not).
 */
#ifndef GLINT_ABI_H
#define GLINT_ABI_H

#ifdef __OPENCL_VERSION__
/* Kernel helpers must inline: a call inside PoCL's work-item loop stops
 * its vectorization across work-items. Static, because PoCL compiles with
 * -Dinline= : an external helper is also kept and optimized on its own,
 * once more in every helper it is inlined into (the lighting loop five
 * times over), and unused helpers would be compiled too. */
#define GLINT_INLINE static inline __attribute__((always_inline))
typedef uint glint_u32;
typedef int glint_i32;
typedef float glint_f32;
#else
#include <stdint.h>
typedef uint32_t glint_u32;
typedef int32_t glint_i32;
typedef float glint_f32;
#endif

/* Lights summed into partial sums before the totals (blocked summation),
 * and staged in local memory at a time; a multiple of 8 (the lights of a
 * glint_gpu_light8). */
#define GLINT_LIGHT_CHUNK 64

/* Screen tiles: one work-item owns one tile for the whole raster pass. */
#define GLINT_TILE 32
/* Triangles per binning chunk (the raster pass skips whole chunks). */
#define GLINT_CHUNK 128
/* Sub-pixel precision of the fixed-point vertex positions. */
#define GLINT_SUBPIXEL_BITS 8
#define GLINT_SUBPIXEL (1 << GLINT_SUBPIXEL_BITS)
/* Screen coordinates are kept inside +-GLINT_GUARD_PIXELS by guard-band
 * clipping, so fixed-point coordinates fit 28 bits and 64-bit edge
 * functions are exact. The guard band ends 2^19 pixels from the origin
 * whatever the frame size (g = 2^20 / max(W, H) - 1 in clip space), so it
 * contains the screen for every side up to 2^19; the frame's limit
 * (GLINT_FRAME_MAX_SIDE, glint.h) comes from the packed boxes instead. */
#define GLINT_GUARD_PIXELS (1 << 19)

/* Kernels index buffers with 32-bit unsigned ints: field f of element i of
 * a SoA buffer at f * stride + i, pixel p of colour plane c at c * W * H + p,
 * byte 3 p + c of the RGB8 image. These keep every index below 2^32 (the
 * host checks them; host/abi_check.c asserts the arithmetic): triangles
 * (24 setup fields), vertices (10 vertex-stage output fields), pixels. */
#define GLINT_MAX_TRIANGLES 178956960u /* (2^32 - 1) / 24, a multiple of 16 */
#define GLINT_MAX_VERTICES 429496720u  /* (2^32 - 1) / 10, a multiple of 16 */

/* Light kinds (glint_gpu_light.type): the public glint_light_type's
 * numbers (host/abi_check.c asserts them), a Warn spot being a kind of its
 * own. Area lights arrive as WARN samples. */
#define GLINT_L_DIRECTIONAL 0u
#define GLINT_L_POINT 1u
#define GLINT_L_SPOT_SMOOTH 2u
#define GLINT_L_SPOT_WARN 3u
/* Attenuation rules (glint_gpu_light.att). */
#define GLINT_A_NONE 0u
#define GLINT_A_INVSQ 1u
#define GLINT_A_RANGE 2u
#define GLINT_A_EMPIRICAL 3u
/* The class of a light for the vertex stage's light-loop copies (0..15):
 * its kind and its attenuation rule (lighting.cl, GLINT_CLASSES; the host
 * picks the copies in glint__scene_kernel_features). */
#define GLINT_LIGHT_CLASS_KEY(type, att) (((type) & 3u) << 2 | ((att) & 3u))

typedef struct glint_gpu_light {
    glint_u32 type, att;
    glint_f32 p[3];     /* position; for directional: unit direction towards the light */
    glint_f32 axis[3];  /* spot axis, unit, the way the light travels */
    glint_f32 color[3]; /* I = colour * intensity */
    glint_f32 a[3];     /* empirical a0, a1, a2 */
    glint_f32 inv_range2; /* 1 / range^2 (range window) */
    glint_f32 cos_outer;
    glint_f32 spot_scale; /* smooth: 1 / max(0.001, cos_inner - cos_outer) */
    glint_f32 warn_p;     /* Warn exponent */
    glint_f32 sin_outer;  /* sin of the outer cone angle */
    glint_u32 casts;      /* 1: the scene marks it as casting shadows (read by the host) */
} glint_gpu_light; /* 80 bytes */

/* The device's copy of the lights: 8 at a time, field by field (the
 * kernel tests a block of points against 8 lights in one vector pass, and
 * reads the fields of one light as scalars). The lights are ordered by
 * class (kind, attenuation rule, Warn p = 1; host/upload.c) and each group
 * holds lights of one class only, in order: a class's last group is
 * padded, so the kernel picks the code for a group once, from lane 0
 * (always a light). live is ~0 for a light and 0 for padding (every other
 * field 0 there but type, att and warn_p, the group's). */
typedef struct glint_gpu_light8 {
    glint_u32 type[8], att[8];
    glint_f32 px[8], py[8], pz[8];
    glint_f32 ax[8], ay[8], az[8];
    glint_f32 cr[8], cg[8], cb[8];
    glint_f32 a0[8], a1[8], a2[8];
    glint_f32 inv_range2[8], cos_outer[8], sin_outer[8], spot_scale[8], warn_p[8];
    glint_u32 live[8];
} glint_gpu_light8; /* 640 bytes */

typedef struct glint_gpu_material {
    glint_f32 ka[3];
    glint_f32 ks[3];
    glint_f32 ns;
    glint_u32 fresnel;      /* Schlick W with ks as F0 */
    glint_u32 double_sided; /* two-sided lighting */
    glint_f32 spec_cut; /* exp(-100 / ns) rounded down: a specular cosine at
                           or below it gives x^ns = exactly 0 in the kernel's
                           pow (its exponent is below -125 in log2), so the
                           kernel may skip it */
    glint_u32 pad[2];
} glint_gpu_material; /* 48 bytes */

/* Per-frame constants, one instance in a constant buffer. */
typedef struct glint_gpu_view {
    glint_f32 view_proj[16]; /* column-major world -> clip (reversed Z) */
    glint_f32 eye[3];        /* camera position (local viewer) */
    glint_f32 pad0;
    glint_f32 to_viewer[3];  /* unit, towards the viewer (infinite viewer) */
    glint_f32 pad1;
    glint_f32 ambient[3];
    glint_f32 guard;         /* guard band: |x|,|y| <= guard * w in clip space */
    glint_u32 num_light_groups; /* glint_gpu_light8 groups of the lights, at least 1 */
    glint_u32 num_vertices, num_triangles, vertex_stride;
    glint_u32 width, height, tiles_x, tiles_y;
    glint_u32 tri_stride, num_chunks, interp_linear, encode_shift;
    glint_u32 encode_fused; /* 1: the raster encodes its tiles (glint_raster) */
    glint_u32 infinite_viewer; /* V is to_viewer, else eye - P (glint_composite) */
    glint_u32 num_shadow_lights; /* casting lights (glint_gpu_shadow records), 0 = none */
    glint_u32 depth_only; /* 1: a shadow map's view: the vertex stage transforms alone, the
                             raster writes depth alone (its colour image is none) */
    glint_f32 inv_view_proj[16]; /* clip -> world (the refraction shift's unprojection) */
} glint_gpu_view; /* 240 bytes */

/* A casting light's shadow map (kernels/shadow.cl; host/shadow.c): faces 1
 * (directional: orthographic; spot: perspective over its cone) or 6 (a
 * point light's cube, +X -X +Y -Y +Z -Z, each a perspective a little wider
 * than 90 degrees, so that a filter's taps stay in the face the point's
 * direction picks). m[f] is face f's world -> clip (reversed Z: the map
 * holds the nearest opaque surface's z / w, 0 where nothing was drawn), its
 * texels at maps[offset[f] + y res + x]. Depths are compared as view
 * distances: d = near far / (z (far - near) + near) for a perspective face,
 * far - z (far - near) for the orthographic one. texel: a texel's world
 * size per unit of view distance (perspective) or in all (orthographic);
 * bias: the bias in texels; radius: the filter's. */
#define GLINT_SHADOW_FACES 6
#define GLINT_SHADOW_TAN_MAX 12.0f /* the slope the bias covers: 85.2 degrees */
typedef struct glint_gpu_shadow {
    glint_f32 m[GLINT_SHADOW_FACES][16];
    glint_u32 offset[GLINT_SHADOW_FACES];
    glint_u32 faces, res, radius, ortho;
    glint_f32 pos[3];     /* the light's position (perspective faces) */
    glint_f32 near_z;
    glint_f32 dir[3];     /* unit, towards the light (orthographic) */
    glint_f32 far_z;
    glint_f32 texel, bias;
    glint_u32 pad[4];
} glint_gpu_shadow; /* 480 bytes */

/* Vertex-stage input fields (float SoA, stride glint_gpu_view.vertex_stride). */
#define GLINT_VIN_PX 0
#define GLINT_VIN_PY 1
#define GLINT_VIN_PZ 2
#define GLINT_VIN_NX 3
#define GLINT_VIN_NY 4
#define GLINT_VIN_NZ 5
#define GLINT_VIN_KDR 6
#define GLINT_VIN_KDG 7
#define GLINT_VIN_KDB 8
#define GLINT_VIN_FIELDS 9
/* (the material index of each vertex is a separate uint buffer) */

/* Vertex-stage output fields: clip position and the intensity of the front
 * side, then (two-sided scenes only) of the back side. */
#define GLINT_VOUT_CX 0
#define GLINT_VOUT_CY 1
#define GLINT_VOUT_CZ 2
#define GLINT_VOUT_CW 3
#define GLINT_VOUT_R 4
#define GLINT_VOUT_G 5
#define GLINT_VOUT_B 6
#define GLINT_VOUT_BR 7
#define GLINT_VOUT_BG 8
#define GLINT_VOUT_BB 9
#define GLINT_VOUT_FIELDS_ONE_SIDED 7
#define GLINT_VOUT_FIELDS 10

/* Per-triangle glass (float SoA, stride glint_gpu_view.tri_stride): kt,
 * ior, thickness, frost. */
#define GLINT_TGLASS_KT 0
#define GLINT_TGLASS_IOR 1
#define GLINT_TGLASS_THICKNESS 2
#define GLINT_TGLASS_FROST 3
#define GLINT_TGLASS_FIELDS 4

/* The planes of the transparency pass (float, plane k of pixel p at
 * k * W * H + p; kernels/raster.cl, glint_peel_tile): the sums
 * acc = sum T (1 - kt) I, the transmittance T, the last layer taken (depth,
 * triangle index as int bits), GLINT_LAYER_K slots for the pass's nearest
 * candidates in either order (depth, index, intensity r g b, kt; per-pixel
 * shading keeps the fragment's visibility id and barycentrics l1 l2 where
 * r g b go, and lights it when it is composited) and their count, and the
 * nearest layer of all. */
#define GLINT_LAYER_ACC_R 0
#define GLINT_LAYER_ACC_G 1
#define GLINT_LAYER_ACC_B 2
#define GLINT_LAYER_T 3
#define GLINT_LAYER_LAST_Z 4
#define GLINT_LAYER_LAST_KEY 5
#define GLINT_LAYER_K 2    /* candidates a pass keeps per pixel (the k-buffer's k) */
#define GLINT_LAYER_SLOT 6 /* planes of a slot: z, key, r, g, b, kt */
#define GLINT_LAYER_S(j) (6 + GLINT_LAYER_SLOT * (j)) /* slot j (either order) */
#define GLINT_LAYER_COUNT GLINT_LAYER_S(GLINT_LAYER_K)
/* the nearest layer of all (the refraction shift's): triangle index, depth */
#define GLINT_LAYER_NEAR_KEY (GLINT_LAYER_COUNT + 1)
#define GLINT_LAYER_NEAR_Z (GLINT_LAYER_COUNT + 2)
#define GLINT_LAYER_PLANES (GLINT_LAYER_COUNT + 3)
#define GLINT_LAYER_NONE 0x7fffffff /* no candidate (above every triangle index) */

/* Triangle setup records (32-bit SoA, stride glint_gpu_view.tri_stride).
 * X/Y: 24.8 fixed-point screen position (y down), Z: reversed depth,
 * IW: 1/w, C: intensities. BB0/BB1: the inclusive pixel bounding box,
 * packed x | y << 16 (min corner, max corner) into an int, read back with
 * & 0xffff and an arithmetic >> 16; an empty triangle has
 * BB0 = GLINT_BB_EMPTY, BB1 = 0, which overlaps no tile. Pixel coordinates
 * are clamped to the screen, so they stay below 2^15 - 1 = 0x7fff for
 * frames up to GLINT_FRAME_MAX_SIDE = 32767 a side: y << 16 stays positive
 * and no real box corner equals the empty one. */
#define GLINT_T_FLAGS 0
#define GLINT_T_X0 1
#define GLINT_T_Y0 2
#define GLINT_T_X1 3
#define GLINT_T_Y1 4
#define GLINT_T_X2 5
#define GLINT_T_Y2 6
#define GLINT_T_Z0 7
#define GLINT_T_Z1 8
#define GLINT_T_Z2 9
#define GLINT_T_IW0 10
#define GLINT_T_IW1 11
#define GLINT_T_IW2 12
#define GLINT_T_C0 13 /* r0 g0 b0 r1 g1 b1 r2 g2 b2: 13..21 */
#define GLINT_T_BB0 22
#define GLINT_T_BB1 23
#define GLINT_T_FIELDS 24
#define GLINT_BB_EMPTY 0x7fff7fff
/* FLAGS, BB0 and BB1 are planes (field f of triangle t at f ts + t: the
 * raster tests 8 boxes at once), the rest, what drawing a triangle reads,
 * lies per triangle in the planes between: field f (X0..C0 + 8) of t at
 * GLINT_T_AT(f, t, ts) = ts + GLINT_T_PAYLOAD t + f - 1, two cache lines
 * where a triangle's 21 planes cost 21. */
#define GLINT_T_PAYLOAD 21
#define GLINT_T_AT(f, t, ts) ((ts) + GLINT_T_PAYLOAD * (t) + (f)-1)

/* GLINT_T_FLAGS values */
#define GLINT_TF_EMPTY 0u  /* culled: outside, degenerate, non-finite */
#define GLINT_TF_DIRECT 1u /* snapped record is complete */
#define GLINT_TF_CLIP 2u   /* crosses the near or a guard-band plane: the raster
                              pass clips it from the vertex data */
#define GLINT_TF_BACK 4u   /* back-facing: two-sided materials use the back intensity */
#define GLINT_TF_PIXEL 8u  /* adaptive shading: lit per pixel (kernels/shade.cl,
                              glint_adaptive) */

/* A pixel's triangle as the raster records it (the visibility buffer's
 * first plane, or a Gouraud frame's fourth): the index, bit 31 where it
 * faces away. */
#define GLINT_VIS_BACK 0x80000000u
#define GLINT_VIS_INDEX 0x7fffffffu

/* Adaptive shading's counters (uint): triangles lit per pixel, triangles
 * seen (glint_adaptive's), covered pixels lit per pixel (the host's sum of
 * glint_shadow_add's per-tile counters, which follow these), covered pixels
 * (the raster's). */
#define GLINT_AD_TRI_PIXEL 0
#define GLINT_AD_TRI 1
#define GLINT_AD_PIX_PIXEL 2
#define GLINT_AD_PIX 3
#define GLINT_AD_COUNTS 4

/* Culling hierarchy: chunks of GLINT_CHUNK consecutive triangles, groups of
 * GLINT_GROUP chunks. Bounds buffer (int): chunk c's tile box at [2c],
 * [2c + 1] (packed like BB0/BB1, in tiles), then group g's at
 * [2 num_chunks + 2g], [2 num_chunks + 2g + 1]. */
#define GLINT_GROUP 32

/* Output encode tables (host/post_lut.c): thresholds t[0..GLINT_LUT_SIZE]
 * (float) and a bucket index by float bits (uint8); the shift travels in
 * glint_gpu_view.encode_shift. */
#define GLINT_LUT_SIZE 256

#endif /* GLINT_ABI_H */
