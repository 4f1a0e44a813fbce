/* shadow.h: stage 1b, the shadow maps (shadow.c): which lights cast in a
 * render (glint_render_desc.shadows over the scene's marks), a map per
 * casting light (six for a point light's cube) rendered depth-only by the
 * raster before the frame's own passes, and what the shading stages read
 * (kernels/shadow.cl): the records, the casting lights one per group, the
 * other lights' groups, the maps. */
#ifndef GLINT_SHADOW_H
#define GLINT_SHADOW_H
#include "raster.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct glint_shadow_maps {
    uint32_t count;  /* casting lights this render (0: no shadow work at all) */
    uint32_t faces;  /* maps rendered: 1 per directional or narrow spot, 6 per cube */
    uint32_t res;    /* texels per side */
    uint32_t light_groups; /* the other lights' groups (d_lights) */
    cl_mem d_maps;   /* float, the faces one after another, res x res each */
    size_t maps_bytes;
    cl_mem d_records; /* glint_gpu_shadow per casting light */
    size_t records_bytes;
    cl_mem d_casters; /* glint_gpu_light8 per casting light: it alone, padded */
    size_t casters_bytes;
    cl_mem d_lights;  /* the other lights' glint_gpu_light8 groups */
    size_t lights_bytes;
    cl_mem d_view;    /* a face's view constants, rewritten for each face in turn */
    cl_mem d_tiles;   /* the raster's tile flags for a map (unread: no encode) */
    size_t tiles_bytes;
    /* host copies the queue reads from: they live until the next render */
    glint_gpu_view views[GLINT_MAX_SHADOW_LIGHTS * GLINT_SHADOW_FACES];
    glint_gpu_shadow records[GLINT_MAX_SHADOW_LIGHTS];
    glint_gpu_light8 casters[GLINT_MAX_SHADOW_LIGHTS];
    glint_gpu_light8 *lights; /* light_groups of them (glint__alloc) */
    /* What d_maps holds, so that a render draws only the faces whose
     * content would change (glint__shadow_stage): the scene's generation,
     * the bins' kind and each face's view as it was drawn (its width and
     * height are the resolution); drawn_faces 0: nothing valid. */
    uint64_t drawn_generation;
    uint32_t drawn_faces;
    bool drawn_transparent;
    uint32_t redrawn; /* the faces the last render drew */
    glint_gpu_view drawn[GLINT_MAX_SHADOW_LIGHTS * GLINT_SHADOW_FACES];
} glint_shadow_maps;

/* The render's shadow settings, resolved: which lights cast (*count of s's
 * lights; casting[i] for each, NULL to count only), the resolution, filter
 * radius and bias. Checks desc's values (a clear error for a bad mode, a
 * resolution that is not a multiple of 32 or above 8192, a filter radius
 * above 16, a non-finite bias, more than GLINT_MAX_SHADOW_LIGHTS casting). */
typedef struct glint_shadow_params {
    glint_shadows mode;
    uint32_t count, faces, res, radius;
    uint32_t groups; /* the light groups of the lights that cast no shadow */
    float bias;
} glint_shadow_params;
glint_result glint__shadow_params(glint_context *ctx, const glint_scene *s,
                                  const glint_render_desc *desc, glint_shadow_params *out);

/* How many of s's lights cast under mode (no checks: glint__shadow_params). */
uint32_t glint__shadow_casters(const glint_scene *s, glint_shadows mode);
/* The device memory of the shadow work of p (nothing when p->count is 0). */
void glint__need_shadows(glint_device_need *n, const glint_scene *s, const glint_shadow_params *p);

/* Computes the maps' cameras for the view vs and the records, packs the
 * lights (the casting ones one per group, the others as the scene's are)
 * and enqueues their writes. */
glint_result glint__shadow_prepare(glint_context *ctx, const glint_scene *s,
                                   const glint_view_setup *vs, const glint_shadow_params *p,
                                   glint_shadow_maps *sm);

/* Whether no map's view (glint__shadow_prepare's) can meet a clip plane
 * (glint__view_needs_no_clip): a raster program the maps share with the
 * camera may leave its clip path out only then. */
bool glint__shadow_needs_no_clip(const glint_shadow_maps *sm, const glint_scene *s);

/* Renders the maps: per face, the vertex stage's transform (tprog: the
 * camera's vertex program, which in a map's view, depth_only, transforms
 * alone) into vo and the raster's depth-only pass (dprog: the camera's
 * raster program where glint__raster_draws_maps says, else the depth-only
 * one) through the bins b (reserved for the frame: transparent says
 * whether they bound the transmissive triangles apart). A face whose map
 * already holds what it would draw (the same scene generation, resolution,
 * bins and face view) is kept, unless redraw; sm->redrawn counts the
 * faces drawn. *first and *last: the first and last commands' events,
 * NULL where nothing was drawn (the caller releases them). */
glint_result glint__shadow_stage(glint_context *ctx, glint_program *tprog, glint_program *dprog,
                                 const glint_scene *s, glint_shadow_maps *sm,
                                 const glint_view_device *camera, const glint_vertex_out *vo,
                                 const glint_bins *b, bool transparent, bool redraw,
                                 uint32_t local_size, cl_event *first, cl_event *last);

void glint__shadow_release(glint_context *ctx, glint_shadow_maps *sm);

#ifdef __cplusplus
}
#endif
#endif
