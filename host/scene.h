/* scene.h: the scene: world-space geometry, materials, lights, camera and
 * the features they use (scene.c; scene_gltf.cpp loads glTF into it). */
#ifndef GLINT_SCENE_H
#define GLINT_SCENE_H
#include "program.h"

#ifdef __cplusplus
extern "C" {
#endif


typedef struct glint_scene_camera {
    bool present;
    glint_camera_type type;
    double world[16]; /* camera -> world, column-major */
    double yfov, ymag, znear, zfar;
} glint_scene_camera;

/* An area light as added (glint_area_light_desc, validated), and the range
 * of its samples in glint_scene.lights. */
typedef struct glint_area_rec {
    double world[16], size[2], axis[3];
    uint32_t samples[2]; /* its own grid */
    float color[3], intensity;
    uint32_t first, count;
    uint32_t casts; /* its samples cast shadows */
} glint_area_rec;

struct glint_scene {
    glint_context *ctx;
    /* vertices, world space, SoA */
    uint32_t nv;
    size_t cap_v;
    float *px, *py, *pz, *nx, *ny, *nz, *kdr, *kdg, *kdb;
    uint32_t *mat; /* material index per vertex */
    /* triangles */
    uint32_t nt;
    size_t cap_t;
    uint32_t *idx; /* 3 per triangle, into the scene's vertices */
    /* materials: kd of the material (before COLOR_0) is kept for info */
    uint32_t nm;
    size_t cap_m;
    glint_material_desc *materials;
    /* lights, ready for the device (area lights expanded) */
    uint32_t nl;
    size_t cap_l;
    glint_gpu_light *lights;
    uint32_t punctual_lights, area_lights;
    /* area lights as given, and where their samples are in lights */
    uint32_t nareas, area_samples; /* area_samples: the knob, 0 = each light's own */
    size_t cap_a;
    glint_area_rec *areas;
    glint_scene_camera camera;
    glint_scene_settings settings;
    uint32_t used_features; /* GLINT_FEATURE_* accumulated while building */
    uint32_t transmissive_tris; /* triangles whose material has kt > 0 */
    uint32_t thick_tris;        /* of them, those with a thickness > 0 (the refraction shift) */
    uint32_t frost_tris;        /* of them, those frosted (glint__frost_weight > 0) */
    float bmin[3], bmax[3];
    float glass_bmin[3], glass_bmax[3]; /* the transmissive meshes' box (empty: min > max) */
    /* device copy (upload.c) */
    uint64_t generation, uploaded_generation;
    cl_mem d_vin, d_vmat, d_idx, d_mat, d_lights;
    cl_mem d_tkt; /* kt per triangle, where some triangle is transmissive (else NULL) */
    uint32_t d_vstride, d_ngroups; /* d_ngroups: light groups on the device (upload.c) */
    /* set by the glTF loader around each builder call: scene.c prefixes its
     * messages with it ("file.gltf: mesh 2 primitive 0 (node 5)") */
    const char *log_context;
};

/* Computes the scene's features (glint_scene_info.features) */
uint32_t glint__scene_features(const glint_scene *s);
/* A frosted material's blur level per log2 of the image size (scene
 * conventions, "Transparency": lod = log2(max(W, H)) frost clamp(2 ior - 2,
 * 0, 1); kernels/raster.cl, glint_composite, computes the same). */
static inline float glint__frost_weight(const glint_material_desc *m)
{
    const float g = 2.0f * m->ior - 2.0f;
    return m->frost * (g < 0.0f ? 0.0f : g > 1.0f ? 1.0f : g);
}
/* The light classes of a scene that get a copy of the light loop of their
 * own (those with the most lights; lighting.cl, GLINT_CLASSES): each copy
 * costs the program build about as much as the rest of the vertex kernel. */
#define GLINT_CLASS_COPIES 2
/* Where a scene has more classes, it gets copies beside the general loop
 * from this many lights on (the loop is then most of the frame). */
#define GLINT_CLASS_COPIES_LIGHTS 64
/* Kernel features of a scene (program specialization). */
void glint__scene_kernel_features(const glint_scene *s, glint_kernel_features *f);
/* A new generation for s after a change: one counter for every scene of
 * the process, so a generation names one state of one scene (what the
 * upload and a frame's shadow maps compare). */
void glint__scene_changed(glint_scene *s);
void glint__scene_release_device(glint_scene *s);

/* glTF loading (scene_gltf.cpp): fills an empty scene through the public
 * builder calls. data/size: the file contents; is_glb: binary container;
 * base_dir: where relative URIs resolve (NULL: data: URIs only). */
glint_result glint__gltf_load(glint_scene *scene, const void *data, size_t size, bool is_glb,
                              const char *base_dir, const char *name);

#ifdef __cplusplus
}
#endif
#endif
