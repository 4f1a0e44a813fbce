/* vertex.cl: stage 1. Each work-item lights GLINT_LANES (8 or 16)
 * consecutive unique vertices (one per lane) for all lights: clip position and the intensity of
 * the front side, and for two-sided materials the back side with the
 * flipped normal. The SoA stride is a multiple of 16, so the last block
 * reads and writes padding, never past the buffers.
 *
 * GLINT_LIGHT_TILES=1 (devices with dedicated local memory): the
 * work-group copies the lights into local memory a chunk of
 * GLINT_LIGHT_CHUNK (8 glint_gpu_light8) at a time, and every work-item
 * lights its block (front and back side) from the copy, so each light is
 * read from global memory once per work-group instead of once per
 * work-item. The sums are the
 * chunked sums of glint_light8 in the same order: the same bits. Every
 * work-item reaches the barriers, those past the last vertex too (they
 * light block 0 and store nothing); the host launches whole work-groups.
 *
 * Uses: glint_abi.h, glint_target.h, lighting.cl.
 */
#ifndef GLINT_LIGHT_TILES
#define GLINT_LIGHT_TILES 0
#endif

GLINT_INLINE glint_vf glint_vload(__global const float *restrict v, uint field, uint st, uint i)
{
    return GLINT_VN(vload)(0, v + field * st + i);
}

GLINT_INLINE void glint_vput(__global float *restrict v, uint field, uint st, uint i, glint_vf x)
{
    GLINT_VN(vstore)(x, 0, v + field * st + i);
}

GLINT_INLINE void glint_vertex_store(__constant glint_gpu_view *view, const glint_vpoint *p,
                                     const glint_vsum *sum, __global float *restrict vout,
                                     uint field, uint i)
{
    const uint st = view->vertex_stride;
    glint_vf r, g, b;
    glint_vfinish(view, p, sum, &r, &g, &b);
    glint_vput(vout, field, st, i, r);
    glint_vput(vout, field + 1, st, i, g);
    glint_vput(vout, field + 2, st, i, b);
}

/* The lights staged in local memory (the per-pixel vertex stage lights
 * nothing). The body is out of line (GLINT_BODY) except there: its barriers
 * must stay in the kernel itself. */
#define GLINT_VERTEX_STAGED (GLINT_LIGHT_TILES && !GLINT_PER_PIXEL)
#if GLINT_VERTEX_STAGED
#define GLINT_VERTEX_BODY GLINT_INLINE
/* OpenCL 1.2 declares __local variables in kernels only: the kernel's tile */
#define GLINT_VERTEX_TILE , __local glint_gpu_light8 *restrict tile
#define GLINT_VERTEX_TILE_ARG , tile
#else
#define GLINT_VERTEX_BODY GLINT_BODY
#define GLINT_VERTEX_TILE
#define GLINT_VERTEX_TILE_ARG
#endif

GLINT_VERTEX_BODY void glint_vertex_body(__constant glint_gpu_view *view,
                                         __global const float *restrict vin,
                                         __global const uint *restrict vmat,
                                         __global const glint_gpu_material *restrict materials,
                                         __global const glint_gpu_light8 *restrict lights,
                                         __global float *restrict vout,
                                         uint gid GLINT_VERTEX_TILE)
{
    const uint st = view->vertex_stride;
#if GLINT_VERTEX_STAGED
    const bool active = GLINT_LANES * gid < view->num_vertices;
    const uint i = active ? GLINT_LANES * gid : 0;
#else
    const uint i = GLINT_LANES * gid;
    if (i >= view->num_vertices)
        return;
    const bool active = true;
#endif
    const glint_vf px = glint_vload(vin, GLINT_VIN_PX, st, i), py = glint_vload(vin, GLINT_VIN_PY, st, i),
                   pz = glint_vload(vin, GLINT_VIN_PZ, st, i);
    __constant const float *M = view->view_proj;
    if (active) {
        glint_vput(vout, GLINT_VOUT_CX, st, i, M[0] * px + M[4] * py + M[8] * pz + M[12]);
        glint_vput(vout, GLINT_VOUT_CY, st, i, M[1] * px + M[5] * py + M[9] * pz + M[13]);
        glint_vput(vout, GLINT_VOUT_CZ, st, i, M[2] * px + M[6] * py + M[10] * pz + M[14]);
        glint_vput(vout, GLINT_VOUT_CW, st, i, M[3] * px + M[7] * py + M[11] * pz + M[15]);
    }
#if !GLINT_VERTEX_STAGED /* (staged, every work-item must reach the barriers: it lights) */
    if (view->depth_only) /* a shadow map: the raster reads the clip position alone */
        return;
#endif
#if !GLINT_PER_PIXEL /* per-pixel shading: the vertex stage only transforms */
    glint_vmaterial vm;
    glint_vi two;
    uint mi[GLINT_LANES];
    for (int k = 0; k < GLINT_LANES; ++k)
        mi[k] = vmat[i + k];
    glint_load_vmaterial(materials, mi, &vm, &two);
    glint_vpoint p;
    glint_vpoint_init(view, px, py, pz, glint_vload(vin, GLINT_VIN_NX, st, i),
                      glint_vload(vin, GLINT_VIN_NY, st, i), glint_vload(vin, GLINT_VIN_NZ, st, i),
                      glint_vload(vin, GLINT_VIN_KDR, st, i), glint_vload(vin, GLINT_VIN_KDG, st, i),
                      glint_vload(vin, GLINT_VIN_KDB, st, i), &vm, &p);
    glint_vsum sum;
#if GLINT_LIGHT_TILES
    glint_vsum back;
    glint_vpoint q = p; /* the back side: the flipped normal */
    glint_vpoint_flip(&q);
    const bool any_two = GLINT_TWO_SIDED && glint_any(two);
    glint_vsum_zero(&sum);
    glint_vsum_zero(&back);
#if GLINT_HAS_DIFFUSE || GLINT_HAS_SPECULAR
    const uint ng = view->num_light_groups, cg = GLINT_LIGHT_CHUNK / 8;
    glint_vbound bf, bb;
    glint_vbound_init(&p, &bf);
    bb = bf;
    glint_vbound_flip(&bb);
    for (uint c = 0; c < ng; c += cg) { /* the same trip count everywhere */
        const uint n = ng - c < cg ? ng - c : cg;
        event_t e = async_work_group_copy((__local uint *)tile, (__global const uint *)(lights + c),
                                          n * (uint)(sizeof(glint_gpu_light8) / 4), 0);
        wait_group_events(1, &e);
        for (int side = 0; active && side < (any_two ? 2 : 1); ++side) {
            /* one call for both sides: one copy of the light loop */
            glint_vsum part;
            glint_light_run(side ? &q : &p, side ? &bb : &bf, &part, tile, 0, n);
            glint_vsum_add(side ? &back : &sum, &part);
        }
        barrier(CLK_LOCAL_MEM_FENCE); /* the tile is read: the next may overwrite it */
    }
#endif
    if (!active)
        return;
    glint_vertex_store(view, &p, &sum, vout, GLINT_VOUT_R, i);
#if GLINT_TWO_SIDED
    glint_vsum_select(&sum, &back, two);
    glint_vertex_store(view, &q, &sum, vout, GLINT_VOUT_BR, i);
#endif
#else
    /* the front side, then for two-sided materials the back side (the
     * flipped normal, in the two-sided lanes only): a loop, so that the
     * program holds one copy of the light loop for both */
    const int sides = GLINT_TWO_SIDED && glint_any(two) ? 2 : 1;
    for (int side = 0; side < sides; ++side) {
        glint_vsum part;
        glint_light8(view, &p, &part, lights);
        if (side == 0) {
            sum = part;
            glint_vertex_store(view, &p, &sum, vout, GLINT_VOUT_R, i);
        } else {
            glint_vsum_select(&sum, &part, two);
        }
        glint_vpoint_flip(&p);
    }
#if GLINT_TWO_SIDED
    glint_vertex_store(view, &p, &sum, vout, GLINT_VOUT_BR, i);
#endif
#endif
#endif
}

__kernel void glint_vertex(__constant glint_gpu_view *view, __global const float *restrict vin,
                           __global const uint *restrict vmat,
                           __global const glint_gpu_material *restrict materials,
                           __global const glint_gpu_light8 *restrict lights,
                           __global float *restrict vout)
{
#if GLINT_VERTEX_STAGED
    __local glint_gpu_light8 tile[GLINT_LIGHT_CHUNK / 8];
#endif
    glint_vertex_body(view, vin, vmat, materials, lights, vout,
                      get_global_id(0) GLINT_VERTEX_TILE_ARG);
}
