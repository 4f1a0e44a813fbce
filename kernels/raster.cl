/* raster.cl: stage 2. glint_setup (one work-item per triangle) classifies,
 * snaps to 24.8 fixed point and writes a setup record; glint_chunks (one per
 * chunk of GLINT_CHUNK triangles) bounds each chunk in tiles; glint_raster
 * (one work-item per GLINT_TILE^2 screen tile) owns its tile's colour and
 * depth and draws every triangle touching it in primitive order, so there
 * are no framebuffer atomics and the output does not depend on scheduling.
 *
 * Rules: near-plane clipping before the divide (reversed Z: inside where
 * z <= w), guard-band clipping at |x|,|y| <= guard * w so fixed-point values
 * stay below 2^28; exact 64-bit integer edge functions; pixel centres at
 * (x + 1/2, y + 1/2); the top-left fill rule (y down: a pixel centre on an
 * edge belongs to a triangle whose interior lies to its right or, for a
 * horizontal edge, below it). Depth: a fragment is written when its
 * reversed-Z depth is strictly greater than the stored one (cleared to 0:
 * far and background), so of two equal depths the earlier primitive wins.
 *
 * Uses: glint_abi.h, glint_target.h, glint_post.h, output.cl (glint_encode_tile).
 * Its per-pixel transparency (GLINT_PER_PIXEL or GLINT_ADAPTIVE with
 * GLINT_TRANSPARENT) lights the layers with shade.cl's glint_shade_lanes, and
 * a shadowed Gouraud frame's (GLINT_SHADOW_VIS) adds their casting lights
 * so: the raster_lit program
 * compiles lighting.cl, shadow.cl and shade.cl before it. GLINT_DEPTH_ONLY
 * (the shadow maps: host/shadow.c) draws the opaque triangles' depth and
 * nothing else.
 */
#if GLINT_LANES != 8 /* its pixel blocks are 8 wide (glint_target.h) */
#error "built with GLINT_LANES 8 only"
#endif

#pragma OPENCL FP_CONTRACT OFF /* bit-identical snapping wherever a vertex is snapped */

typedef struct glint_cvert {
    float x, y, z, w, r, g, b;
} glint_cvert;

#ifndef GLINT_CLIP
/* some triangle may cross the near plane or the guard band: the setup's
 * scalar clip path and the raster's fan (0 where the host proved none can:
 * glint__view_needs_no_clip; they were a third of the program's build) */
#define GLINT_CLIP 1
#endif
#ifndef GLINT_TRANSPARENT
#define GLINT_TRANSPARENT 0 /* transmissive triangles: depth-peeled layers per tile */
#endif
#ifndef GLINT_REFRACT
#define GLINT_REFRACT 0 /* the refraction shift (in glint_composite) */
#endif
#ifndef GLINT_FROST
#define GLINT_FROST 0 /* frosted glass: I_0 from the opaque image's pyramid */
#endif
#ifndef GLINT_DEPTH_ONLY
#define GLINT_DEPTH_ONLY 0 /* a shadow map: the opaque triangles' depth only */
#endif
#ifndef GLINT_ADAPTIVE
#define GLINT_ADAPTIVE 0 /* adaptive shading: the colour image's fourth plane gets each
                            pixel's triangle, and each tile marks the triangles it shows
                            (shade.cl, glint_adaptive, judges those) */
#endif
#ifndef GLINT_SHADOW_VIS
#define GLINT_SHADOW_VIS 0 /* a Gouraud frame with casting lights: the colour image's fourth
                              plane gets each pixel's triangle (shade.cl, glint_shadow_add) */
#endif
/* The last step, I = acc + T I_0, waits for every tile (glint_composite)
 * where I_0 is read elsewhere than at the pixel, or where the opaque image
 * is a visibility buffer until the shade pass lights it. */
#define GLINT_DEFERRED                                                                  \
    (GLINT_TRANSPARENT && !GLINT_DEPTH_ONLY &&                                           \
     (GLINT_REFRACT || GLINT_FROST || GLINT_PER_PIXEL || GLINT_SHADOW_VIS || GLINT_ADAPTIVE))
/* A deferred composite that reads I_0 at the pixel (no refraction shift)
 * composites the tiles some glass reached alone: the raster flags them
 * (its tile flags, unused there otherwise: no fused encode; adaptive
 * shading has them for its own marks) and leaves the others' layers
 * unwritten, and glint_composite skips their pixels. */
#define GLINT_COMPOSITE_TILES (GLINT_DEFERRED && !GLINT_REFRACT && !GLINT_ADAPTIVE)
/* Where the peeling's planes live: GLINT_LAYER_TILE=1 (a composite within
 * the tile, on a CPU: host/render.c) in the tile's own array (private: the
 * worker's stack, 86 KB, hot in its cache from tile to tile, where the
 * frame's planes cost a trip to memory for every tile; GLINT_TILE^2 pixels
 * a plane, row-major in the tile), else in the frame's layers buffer (a
 * plane of H rows of the width rounded up to a multiple of 8, so that a
 * block's lanes past the image's edge fall in its own row's spare room, as
 * in a tile's array), which glint_composite reads. glint_lload8 /
 * glint_lstore8 reach either, always 8 lanes at once (the lane-by-lane
 * edge code at every plane's access made the peeling raster's first build
 * twice as long). */
#ifndef GLINT_LAYER_TILE
#define GLINT_LAYER_TILE 0
#endif
#if GLINT_LAYER_TILE && (!GLINT_TRANSPARENT || GLINT_DEPTH_ONLY || GLINT_DEFERRED)
#error "GLINT_LAYER_TILE: a transparent raster that composites within the tile only"
#endif
#if GLINT_LAYER_TILE
#define GLINT_LAYER_AS /* private */
#else
#define GLINT_LAYER_AS __global
#endif
/* The scene's vertices, materials and lights: the raster lights its
 * transmissive layers itself with per-pixel shading (glint_shade_lanes). */
#define GLINT_LIT_PARAMS                                                              \
    __global const float *restrict vin, __global const uint *restrict vmat,          \
        __global const glint_gpu_material *restrict materials,                       \
        __global const glint_gpu_light8 *restrict lights,                            \
        __global const glint_gpu_light8 *restrict casters,                           \
        __global const glint_gpu_shadow *restrict shadows, __global const float *restrict maps
#define GLINT_CLIP_MAX 9 /* 3 vertices + one per clip plane (5 planes) + 1 */

/* Round to nearest, halves away from zero, from casts only (PoCL's rint is
 * an out-of-line call). Exact for |v| < 2^23 (v - trunc(v) is exact); larger
 * floats are integers already. Snapping only has to be one deterministic
 * function of the vertex: this is it, everywhere a vertex is snapped. */
GLINT_INLINE int glint_round(float v)
{
    const int t = (int)v;
    const float f = v - (float)t;
    return t + (f >= 0.5f ? 1 : 0) - (f <= -0.5f ? 1 : 0);
}

GLINT_INLINE int glint_snap_x(float cx, float iw, float width)
{
    return glint_round((cx * iw * 0.5f + 0.5f) * width * (float)GLINT_SUBPIXEL);
}

GLINT_INLINE int glint_snap_y(float cy, float iw, float height)
{
    return glint_round((0.5f - cy * iw * 0.5f) * height * (float)GLINT_SUBPIXEL);
}

GLINT_INLINE float glint_plane(const glint_cvert *v, int plane, float g)
{
    switch (plane) {
    case 0:
        return v->w - v->z; /* near */
    case 1:
        return g * v->w - v->x;
    case 2:
        return g * v->w + v->x;
    case 3:
        return g * v->w - v->y;
    default:
        return g * v->w + v->y;
    }
}

/* The point where the edge between an inside and an outside vertex crosses
 * a plane, always computed from the inside vertex, so the two triangles
 * sharing an edge get bit-identical vertices there. */
GLINT_INLINE glint_cvert glint_cross(const glint_cvert *in, float din, const glint_cvert *out,
                                     float dout)
{
    float t = din / (din - dout);
    glint_cvert c;
    c.x = in->x + t * (out->x - in->x);
    c.y = in->y + t * (out->y - in->y);
    c.z = in->z + t * (out->z - in->z);
    c.w = in->w + t * (out->w - in->w);
    c.r = in->r + t * (out->r - in->r);
    c.g = in->g + t * (out->g - in->g);
    c.b = in->b + t * (out->b - in->b);
    return c;
}

/* Sutherland-Hodgman against the near and guard-band planes. poly holds n
 * vertices in, the clipped polygon out; returns its vertex count. */
GLINT_INLINE int glint_clip(glint_cvert *poly, int n, float g)
{
    glint_cvert tmp[GLINT_CLIP_MAX];
    for (int plane = 0; plane < 5 && n > 0; ++plane) {
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const glint_cvert *a = &poly[i], *b = &poly[(i + 1) % n];
            float da = glint_plane(a, plane, g), db = glint_plane(b, plane, g);
            if (da >= 0.0f)
                tmp[m++] = *a;
            if ((da >= 0.0f) != (db >= 0.0f))
                tmp[m++] = da >= 0.0f ? glint_cross(a, da, b, db) : glint_cross(b, db, a, da);
        }
        for (int i = 0; i < m; ++i)
            poly[i] = tmp[i];
        n = m;
    }
    return n;
}

GLINT_INLINE int glint_ceil_div(int a, int b)
{
    return a >= 0 ? (a + b - 1) / b : -((-a) / b);
}
GLINT_INLINE int glint_floor_div(int a, int b)
{
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

/* Fixed-point triangle with its interpolants, oriented with positive area. */
typedef struct glint_stri {
    int x[3], y[3];
    float z[3], iw[3], c[9];
    int bx0, by0, bx1, by1; /* inclusive pixel box, clamped to the screen */
} glint_stri;

/* Snaps three clip-space vertices; false when the triangle covers no pixel
 * centre for certain (zero area, empty box). */
GLINT_INLINE bool glint_snap_tri(const glint_cvert *a, const glint_cvert *b, const glint_cvert *c,
                                 float width, float height, glint_stri *t)
{
    const glint_cvert *v[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
        const float iw = 1.0f / v[k]->w;
        t->x[k] = glint_snap_x(v[k]->x, iw, width);
        t->y[k] = glint_snap_y(v[k]->y, iw, height);
        t->z[k] = v[k]->z * iw;
        t->iw[k] = iw;
        t->c[3 * k] = v[k]->r;
        t->c[3 * k + 1] = v[k]->g;
        t->c[3 * k + 2] = v[k]->b;
    }
    long area = (long)(t->x[1] - t->x[0]) * (t->y[2] - t->y[0]) -
                (long)(t->x[2] - t->x[0]) * (t->y[1] - t->y[0]);
    if (area == 0)
        return false;
    if (area < 0) { /* orient: swap vertices 1 and 2 */
        int ti;
        float tf;
        ti = t->x[1], t->x[1] = t->x[2], t->x[2] = ti;
        ti = t->y[1], t->y[1] = t->y[2], t->y[2] = ti;
        tf = t->z[1], t->z[1] = t->z[2], t->z[2] = tf;
        tf = t->iw[1], t->iw[1] = t->iw[2], t->iw[2] = tf;
        for (int k = 0; k < 3; ++k)
            tf = t->c[3 + k], t->c[3 + k] = t->c[6 + k], t->c[6 + k] = tf;
    }
    int xmin = min(t->x[0], min(t->x[1], t->x[2])), xmax = max(t->x[0], max(t->x[1], t->x[2]));
    int ymin = min(t->y[0], min(t->y[1], t->y[2])), ymax = max(t->y[0], max(t->y[1], t->y[2]));
    const int hp = GLINT_SUBPIXEL / 2; /* half a pixel */
    t->bx0 = max(glint_ceil_div(xmin - hp, GLINT_SUBPIXEL), 0);
    t->by0 = max(glint_ceil_div(ymin - hp, GLINT_SUBPIXEL), 0);
    t->bx1 = min(glint_floor_div(xmax - hp, GLINT_SUBPIXEL), (int)width - 1);
    t->by1 = min(glint_floor_div(ymax - hp, GLINT_SUBPIXEL), (int)height - 1);
    return t->bx0 <= t->bx1 && t->by0 <= t->by1;
}

/* Clip position of vertex i, and the attributes the raster interpolates:
 * its intensity (front or back side), or in per-pixel mode the unit
 * barycentric basis of its corner, so that interpolation (and clipping,
 * which interpolates linearly in clip space) yields perspective-correct
 * barycentrics in the original triangle; in a shadow map's view
 * (depth_only: the vertex stage wrote the clip position alone) zeros. */
GLINT_INLINE void glint_load_cvert(__global const float *vout, uint st, uint i, int corner,
                                   bool back, bool depth_only, glint_cvert *v)
{
    v->x = vout[GLINT_VOUT_CX * st + i];
    v->y = vout[GLINT_VOUT_CY * st + i];
    v->z = vout[GLINT_VOUT_CZ * st + i];
    v->w = vout[GLINT_VOUT_CW * st + i];
    if (depth_only) {
        v->r = v->g = v->b = 0.0f;
        return;
    }
#if GLINT_PER_PIXEL
    v->r = corner == 0 ? 1.0f : 0.0f;
    v->g = corner == 1 ? 1.0f : 0.0f;
    v->b = corner == 2 ? 1.0f : 0.0f;
    return;
#endif
#if GLINT_TWO_SIDED
    if (back) {
        v->r = vout[GLINT_VOUT_BR * st + i];
        v->g = vout[GLINT_VOUT_BG * st + i];
        v->b = vout[GLINT_VOUT_BB * st + i];
        return;
    }
#endif
    v->r = vout[GLINT_VOUT_R * st + i];
    v->g = vout[GLINT_VOUT_G * st + i];
    v->b = vout[GLINT_VOUT_B * st + i];
}

/* outcode bits: outside x>w, x<-w, y>w, y<-w, z>w (near), z<0 (far) */
GLINT_INLINE uint glint_outcode(const glint_cvert *v)
{
    return (v->x > v->w) | (v->x < -v->w) << 1 | (v->y > v->w) << 2 | (v->y < -v->w) << 3 |
           (v->z > v->w) << 4 | (v->z < 0.0f) << 5;
}

GLINT_INLINE bool glint_needs_clip(const glint_cvert *v, float g)
{
    return !(v->z <= v->w) || !(fabs(v->x) <= g * v->w) || !(fabs(v->y) <= g * v->w);
}

GLINT_INLINE bool glint_finite(const glint_cvert *v)
{
    return isfinite(v->x) && isfinite(v->y) && isfinite(v->z) && isfinite(v->w) && isfinite(v->r) &&
           isfinite(v->g) && isfinite(v->b);
}

/* Loads triangle t's clipped polygon; returns its vertex count (0: nothing). */
GLINT_INLINE int glint_load_clipped(__constant glint_gpu_view *view, __global const uint *idx,
                                    __global const float *vout, uint t, bool back,
                                    glint_cvert *poly)
{
    const uint st = view->vertex_stride;
    for (int k = 0; k < 3; ++k)
        glint_load_cvert(vout, st, idx[3 * t + k], k, back, view->depth_only != 0, &poly[k]);
    return glint_clip(poly, 3, view->guard);
}

GLINT_INLINE void glint_put_box(__global int *restrict tri, uint ts, uint t, int bx0, int by0,
                                int bx1, int by1)
{
    tri[GLINT_T_BB0 * ts + t] = bx0 | by0 << 16;
    tri[GLINT_T_BB1 * ts + t] = bx1 | by1 << 16;
}

/* Setup of one triangle, scalar: the reference form of what glint_setup
 * does 8 triangles at a time, and its path for triangles that need
 * clipping (the same float operations in the same order, so a vertex snaps
 * to the same point either way). Out of line (rare): inlined into the
 * kernel, PoCL optimized and compiled it three times over (GLINT_BODY).
 * The vector path stays in the kernel: as a GLINT_BODY of its own it ran
 * 35% slower (1M triangles, Skylake-SP). */
static __attribute__((noinline)) void glint_setup_one(__constant glint_gpu_view *view,
                                                      __global const uint *restrict idx,
                                                      __global const float *restrict vout,
                                                      __global int *restrict tri, uint t)
{
    const uint ts = view->tri_stride, st = view->vertex_stride;
    const float width = (float)view->width, height = (float)view->height, g = view->guard;
    const bool depth_only = view->depth_only != 0;
    const uint i0 = idx[3 * t], i1 = idx[3 * t + 1], i2 = idx[3 * t + 2];
    glint_cvert a, b, c; /* scalars, not an array: the common path stays in registers */
    glint_load_cvert(vout, st, i0, 0, false, depth_only, &a);
    glint_load_cvert(vout, st, i1, 1, false, depth_only, &b);
    glint_load_cvert(vout, st, i2, 2, false, depth_only, &c);
    tri[GLINT_T_FLAGS * ts + t] = (int)GLINT_TF_EMPTY;
    glint_put_box(tri, ts, t, 0x7fff, 0x7fff, 0, 0); /* GLINT_BB_EMPTY */
    if (!glint_finite(&a) || !glint_finite(&b) || !glint_finite(&c) ||
        (glint_outcode(&a) & glint_outcode(&b) & glint_outcode(&c)))
        return;
    /* facing from the homogeneous determinant: valid across w = 0 */
    const float det = a.x * (b.y * c.w - c.y * b.w) - b.x * (a.y * c.w - c.y * a.w) +
                      c.x * (a.y * b.w - b.y * a.w);
    const bool back = det < 0.0f;
    const uint side = back ? GLINT_TF_BACK : 0u;
#if GLINT_TWO_SIDED
    if (back) {
        glint_load_cvert(vout, st, i0, 0, true, depth_only, &a);
        glint_load_cvert(vout, st, i1, 1, true, depth_only, &b);
        glint_load_cvert(vout, st, i2, 2, true, depth_only, &c);
    }
#endif
    glint_stri s;
    if (glint_needs_clip(&a, g) || glint_needs_clip(&b, g) || glint_needs_clip(&c, g)) {
        glint_cvert v[GLINT_CLIP_MAX];
        v[0] = a, v[1] = b, v[2] = c;
        const int n = glint_clip(v, 3, g);
        int bx0 = INT_MAX, by0 = INT_MAX, bx1 = INT_MIN, by1 = INT_MIN;
        for (int k = 1; k + 1 < n; ++k)
            if (glint_snap_tri(&v[0], &v[k], &v[k + 1], width, height, &s)) {
                bx0 = min(bx0, s.bx0), by0 = min(by0, s.by0);
                bx1 = max(bx1, s.bx1), by1 = max(by1, s.by1);
            }
        if (bx0 <= bx1) {
            tri[GLINT_T_FLAGS * ts + t] = (int)(GLINT_TF_CLIP | side);
            glint_put_box(tri, ts, t, bx0, by0, bx1, by1);
        }
        return;
    }
    if (!glint_snap_tri(&a, &b, &c, width, height, &s))
        return;
    tri[GLINT_T_FLAGS * ts + t] = (int)(GLINT_TF_DIRECT | side);
    for (int k = 0; k < 3; ++k) {
        tri[GLINT_T_AT(GLINT_T_X0 + 2 * k, t, ts)] = s.x[k];
        tri[GLINT_T_AT(GLINT_T_Y0 + 2 * k, t, ts)] = s.y[k];
        tri[GLINT_T_AT(GLINT_T_Z0 + k, t, ts)] = as_int(s.z[k]);
        tri[GLINT_T_AT(GLINT_T_IW0 + k, t, ts)] = as_int(s.iw[k]);
    }
    for (int k = 0; k < 9; ++k)
        tri[GLINT_T_AT(GLINT_T_C0 + k, t, ts)] = as_int(s.c[k]);
    glint_put_box(tri, ts, t, s.bx0, s.by0, s.bx1, s.by1);
}

/* finite, by the exponent bits (isfinite is an out-of-line call) */
GLINT_INLINE int8 glint_finite8(float8 x)
{
    return (as_int8(x) & 0x7fffffff) < 0x7f800000;
}

/* glint_round for 8 lanes: the same casts, so the same results */
GLINT_INLINE int8 glint_round8(float8 v)
{
    const int8 t = convert_int8(v); /* toward zero, as (int) */
    const float8 f = v - convert_float8(t);
    return t - (f >= 0.5f) + (f <= -0.5f); /* comparisons give -1 for true */
}

/* A corner of 8 triangles: clip position and the interpolated attributes. */
typedef struct glint_corner8 {
    float8 x, y, z, w, r, g, b;
} glint_corner8;

GLINT_INLINE void glint_load_corner8(__global const float *restrict vout, uint st, const uint *vi,
                                     int corner, int8 back, bool depth_only, glint_corner8 *c)
{
    c->x = glint_gather(vout, GLINT_VOUT_CX, st, vi);
    c->y = glint_gather(vout, GLINT_VOUT_CY, st, vi);
    c->z = glint_gather(vout, GLINT_VOUT_CZ, st, vi);
    c->w = glint_gather(vout, GLINT_VOUT_CW, st, vi);
    if (depth_only) { /* glint_load_cvert's zeros */
        c->r = c->g = c->b = 0.0f;
        return;
    }
#if GLINT_PER_PIXEL
    c->r = corner == 0 ? 1.0f : 0.0f;
    c->g = corner == 1 ? 1.0f : 0.0f;
    c->b = corner == 2 ? 1.0f : 0.0f;
#else
    c->r = glint_gather(vout, GLINT_VOUT_R, st, vi);
    c->g = glint_gather(vout, GLINT_VOUT_G, st, vi);
    c->b = glint_gather(vout, GLINT_VOUT_B, st, vi);
#if GLINT_TWO_SIDED
    if (any(back)) {
        c->r = select(c->r, glint_gather(vout, GLINT_VOUT_BR, st, vi), back);
        c->g = select(c->g, glint_gather(vout, GLINT_VOUT_BG, st, vi), back);
        c->b = select(c->b, glint_gather(vout, GLINT_VOUT_BB, st, vi), back);
    }
#endif
#endif
}

GLINT_INLINE int8 glint_corner_finite(const glint_corner8 *c)
{
    return glint_finite8(c->x) & glint_finite8(c->y) & glint_finite8(c->z) & glint_finite8(c->w) &
           glint_finite8(c->r) & glint_finite8(c->g) & glint_finite8(c->b);
}

/* glint_outcode for 8 lanes */
GLINT_INLINE int8 glint_outcode8(const glint_corner8 *c)
{
    return (-(c->x > c->w)) | (-(c->x < -c->w)) << 1 | (-(c->y > c->w)) << 2 |
           (-(c->y < -c->w)) << 3 | (-(c->z > c->w)) << 4 | (-(c->z < 0.0f)) << 5;
}

GLINT_INLINE int8 glint_needs_clip8(const glint_corner8 *c, float g)
{
    return !(c->z <= c->w) | !(fabs(c->x) <= g * c->w) | !(fabs(c->y) <= g * c->w);
}

/* Stage 2a, one work-item per 8 consecutive triangles (one per lane):
 * classify, snap to 24.8 fixed point, orient, bound, and write the setup
 * records with contiguous vector stores (the SoA stride is a multiple of
 * 16, so lanes past the last triangle write padding). Triangles that need
 * clipping go through glint_setup_one afterwards. */
__kernel void glint_setup(__constant glint_gpu_view *view, __global const uint *restrict idx,
                          __global const float *restrict vout, __global int *restrict tri)
{
    const uint t0 = 8 * get_global_id(0), nt = view->num_triangles;
    if (t0 >= nt)
        return;
    const uint ts = view->tri_stride, st = view->vertex_stride;
    const float width = (float)view->width, height = (float)view->height, g = view->guard;
    uint via[8], vib[8], vic[8];
    for (int k = 0; k < 8; ++k) { /* lanes past the end repeat the last triangle */
        const uint t = min(t0 + k, nt - 1);
        via[k] = idx[3 * t], vib[k] = idx[3 * t + 1], vic[k] = idx[3 * t + 2];
    }
    glint_corner8 a, b, c;
    a.x = glint_gather(vout, GLINT_VOUT_CX, st, via),
    a.y = glint_gather(vout, GLINT_VOUT_CY, st, via);
    a.w = glint_gather(vout, GLINT_VOUT_CW, st, via);
    b.x = glint_gather(vout, GLINT_VOUT_CX, st, vib),
    b.y = glint_gather(vout, GLINT_VOUT_CY, st, vib);
    b.w = glint_gather(vout, GLINT_VOUT_CW, st, vib);
    c.x = glint_gather(vout, GLINT_VOUT_CX, st, vic),
    c.y = glint_gather(vout, GLINT_VOUT_CY, st, vic);
    c.w = glint_gather(vout, GLINT_VOUT_CW, st, vic);
    /* facing from the homogeneous determinant: valid across w = 0 */
    const float8 det = a.x * (b.y * c.w - c.y * b.w) - b.x * (a.y * c.w - c.y * a.w) +
                       c.x * (a.y * b.w - b.y * a.w);
    const int8 back = det < 0.0f;
    const bool depth_only = view->depth_only != 0;
    glint_load_corner8(vout, st, via, 0, back, depth_only, &a);
    glint_load_corner8(vout, st, vib, 1, back, depth_only, &b);
    glint_load_corner8(vout, st, vic, 2, back, depth_only, &c);
    const int8 live = glint_corner_finite(&a) & glint_corner_finite(&b) & glint_corner_finite(&c) &
                      ((glint_outcode8(&a) & glint_outcode8(&b) & glint_outcode8(&c)) == 0);
    const int8 clip =
        live & (glint_needs_clip8(&a, g) | glint_needs_clip8(&b, g) | glint_needs_clip8(&c, g));
    /* snap: the float operations of glint_snap_tri, in the same order */
    const float sx = width * (float)GLINT_SUBPIXEL, sy = height * (float)GLINT_SUBPIXEL;
    const float8 iwa = 1.0f / a.w, iwb = 1.0f / b.w, iwc = 1.0f / c.w;
    const int8 xa = glint_round8((a.x * iwa * 0.5f + 0.5f) * sx);
    const int8 ya = glint_round8((0.5f - a.y * iwa * 0.5f) * sy);
    int8 xb = glint_round8((b.x * iwb * 0.5f + 0.5f) * sx);
    int8 yb = glint_round8((0.5f - b.y * iwb * 0.5f) * sy);
    int8 xc = glint_round8((c.x * iwc * 0.5f + 0.5f) * sx);
    int8 yc = glint_round8((0.5f - c.y * iwc * 0.5f) * sy);
    /* exact 64-bit area per lane (scalar multiplies: AVX2 has no 64-bit one) */
    int dxb[8], dyb[8], dxc[8], dyc[8], sign[8];
    vstore8(xb - xa, 0, dxb), vstore8(yb - ya, 0, dyb);
    vstore8(xc - xa, 0, dxc), vstore8(yc - ya, 0, dyc);
    for (int k = 0; k < 8; ++k) {
        const long area = (long)dxb[k] * dyc[k] - (long)dxc[k] * dyb[k];
        sign[k] = area > 0 ? 1 : area < 0 ? -1 : 0;
    }
    const int8 area_sign = vload8(0, sign);
    const int8 flip = area_sign < 0; /* orient: swap vertices 1 and 2 */
    float8 zb = b.z * iwb, zc = c.z * iwc, wb = iwb, wc = iwc;
    float8 rb = b.r, gb = b.g, bb = b.b, rc = c.r, gc = c.g, bc = c.b;
    {
        const int8 txb = xb, tyb = yb;
        xb = select(xb, xc, flip), yb = select(yb, yc, flip);
        xc = select(xc, txb, flip), yc = select(yc, tyb, flip);
        const float8 tz = zb, tw = wb, tr = rb, tg = gb, tb = bb;
        zb = select(zb, zc, flip), wb = select(wb, wc, flip);
        zc = select(zc, tz, flip), wc = select(wc, tw, flip);
        rb = select(rb, rc, flip), gb = select(gb, gc, flip), bb = select(bb, bc, flip);
        rc = select(rc, tr, flip), gc = select(gc, tg, flip), bc = select(bc, tb, flip);
    }
    /* inclusive pixel box of the centres, clamped to the screen: the
     * arithmetic shifts are glint_ceil_div / glint_floor_div by 256 */
    const int hp = GLINT_SUBPIXEL / 2;
    const int8 bx0 = max(-((hp - min(xa, min(xb, xc))) >> GLINT_SUBPIXEL_BITS), 0);
    const int8 by0 = max(-((hp - min(ya, min(yb, yc))) >> GLINT_SUBPIXEL_BITS), 0);
    const int8 bx1 = min((max(xa, max(xb, xc)) - hp) >> GLINT_SUBPIXEL_BITS, (int)view->width - 1);
    const int8 by1 = min((max(ya, max(yb, yc)) - hp) >> GLINT_SUBPIXEL_BITS, (int)view->height - 1);
    const int8 drawn = live & ~clip & (area_sign != 0) & (bx0 <= bx1) & (by0 <= by1);
    const int8 flags =
        select((int8)GLINT_TF_EMPTY,
               (int8)GLINT_TF_DIRECT | select((int8)0, (int8)GLINT_TF_BACK, back), drawn);
    __global int *restrict r = tri + t0;
    vstore8(flags, 0, r + GLINT_T_FLAGS * ts);
    vstore8(select((int8)GLINT_BB_EMPTY, bx0 | by0 << 16, drawn), 0, r + GLINT_T_BB0 * ts);
    vstore8(select((int8)0, bx1 | by1 << 16, drawn), 0, r + GLINT_T_BB1 * ts);
    /* the payload, per triangle (GLINT_T_AT): the 21 fields of each lane */
    const int8 f[GLINT_T_PAYLOAD] = {xa, ya, xb, yb, xc, yc, as_int8(a.z * iwa), as_int8(zb),
                                    as_int8(zc), as_int8(iwa), as_int8(wb), as_int8(wc),
                                    as_int8(a.r), as_int8(a.g), as_int8(a.b), as_int8(rb),
                                    as_int8(gb), as_int8(bb), as_int8(rc), as_int8(gc),
                                    as_int8(bc)};
    int lanes[GLINT_T_PAYLOAD][8];
    for (int k = 0; k < GLINT_T_PAYLOAD; ++k)
        vstore8(f[k], 0, lanes[k]);
    for (int j = 0; j < 8; ++j) {
        __global int *restrict q = tri + GLINT_T_AT(GLINT_T_X0, t0 + (uint)j, ts);
        for (int k = 0; k < GLINT_T_PAYLOAD; ++k)
            q[k] = lanes[k][j];
    }
    if (GLINT_CLIP && any(clip)) { /* rare: the scalar path clips and bounds those lanes */
        int cl[8];
        vstore8(clip, 0, cl);
        for (int k = 0; k < 8; ++k)
            if (cl[k] && t0 + k < nt)
                glint_setup_one(view, idx, vout, tri, t0 + k);
    }
}

/* Tile bounds of chunks and chunk groups: one work-item per group, in
 * triangle order. Packed like the boxes, in tiles; empty: BB_EMPTY, 0. */
/* With GLINT_TRANSPARENT the opaque and the transmissive triangles are
 * bounded apart: the opaque set first, the transmissive one
 * GLINT_GLASS_BOUNDS(nc) ints further, so that each pass of the tile
 * raster visits only the chunks of its own triangles. */
#define GLINT_GLASS_BOUNDS(nc) (2 * ((nc) + ((nc) + GLINT_GROUP - 1) / GLINT_GROUP + 1))

GLINT_BODY void glint_chunks_body(__constant glint_gpu_view *view, __global const int *restrict tri,
                                  __global int *restrict bounds, __global const float *restrict tkt,
                                  uint gid)
{
#if GLINT_TRANSPARENT
    for (int glass = 0; glass < 2; ++glass, bounds += GLINT_GLASS_BOUNDS(view->num_chunks)) {
#else
    {
#endif
        const uint grp = gid, nc = view->num_chunks;
        const uint c0 = grp * GLINT_GROUP, c1 = min(c0 + GLINT_GROUP, nc);
        if (c0 >= nc)
            return;
        const uint ts = view->tri_stride, nt = view->num_triangles;
        int gx0 = INT_MAX, gy0 = INT_MAX, gx1 = -1, gy1 = -1;
        for (uint c = c0; c < c1; ++c) {
            int x0 = INT_MAX, y0 = INT_MAX, x1 = -1, y1 = -1;
            const uint t1 = min((c + 1) * GLINT_CHUNK, nt);
            for (uint t = c * GLINT_CHUNK; t < t1; ++t) {
                const int b0 = tri[GLINT_T_BB0 * ts + t], b1 = tri[GLINT_T_BB1 * ts + t];
                if (b0 == GLINT_BB_EMPTY)
                    continue;
#if GLINT_TRANSPARENT
                if ((tkt[t] > 0.0f) != (glass != 0))
                    continue; /* the other set's */
#endif
                x0 = min(x0, b0 & 0xffff), y0 = min(y0, b0 >> 16);
                x1 = max(x1, b1 & 0xffff), y1 = max(y1, b1 >> 16);
            }
            const bool empty = x1 < 0;
            bounds[2 * c] = empty ? GLINT_BB_EMPTY : (x0 / GLINT_TILE) | (y0 / GLINT_TILE) << 16;
            bounds[2 * c + 1] = empty ? 0 : (x1 / GLINT_TILE) | (y1 / GLINT_TILE) << 16;
            gx0 = min(gx0, x0), gy0 = min(gy0, y0), gx1 = max(gx1, x1), gy1 = max(gy1, y1);
        }
        const bool empty = gx1 < 0;
        bounds[2 * nc + 2 * grp] =
            empty ? GLINT_BB_EMPTY : (gx0 / GLINT_TILE) | (gy0 / GLINT_TILE) << 16;
        bounds[2 * nc + 2 * grp + 1] = empty ? 0 : (gx1 / GLINT_TILE) | (gy1 / GLINT_TILE) << 16;
    }
}

__kernel void glint_chunks(__constant glint_gpu_view *view, __global const int *restrict tri,
                           __global int *restrict bounds, __global const float *restrict tkt)
{
    glint_chunks_body(view, tri, bounds, tkt, get_global_id(0));
}

/* Does the packed box (b0, b1) overlap the packed point range [x0,x1]x[y0,y1]? */
GLINT_INLINE bool glint_overlaps(int b0, int b1, int x0, int y0, int x1, int y1)
{
    return (b0 & 0xffff) <= x1 && (b1 & 0xffff) >= x0 && (b0 >> 16) <= y1 && (b1 >> 16) >= y0;
}

/* The same for 8 boxes at once: bit k set where box k overlaps, for the
 * lanes k < n only (n >= 8: all of them). */
GLINT_INLINE uint glint_overlaps8(int8 b0, int8 b1, int x0, int y0, int x1, int y1, uint n)
{
    const int8 m = ((b0 & 0xffff) <= x1) & ((b1 & 0xffff) >= x0) & ((b0 >> 16) <= y1) &
                   ((b1 >> 16) >= y0) & ((int8)(0, 1, 2, 3, 4, 5, 6, 7) < (int)n);
    return glint_bits8(m);
}

/* The layers' plane stride and the index of pixel (x, y) of the tile at
 * (tx0, ty0) in them. */
#define GLINT_LWIDTH(width) (((width) + 7u) & ~7u) /* the frame's layer rows */
#if GLINT_LAYER_TILE
#define GLINT_LPLANE(plane, width) ((uint)(GLINT_TILE * GLINT_TILE))
#define GLINT_LINDEX(x, y, tx0, ty0, width) ((uint)(((y) - (ty0)) * GLINT_TILE + ((x) - (tx0))))
#else
#define GLINT_LPLANE(plane, width) ((plane) / (width) * GLINT_LWIDTH(width))
#define GLINT_LINDEX(x, y, tx0, ty0, width) ((uint)(y) * GLINT_LWIDTH(width) + (uint)(x))
#endif

/* 8 floats of the layers from i (their rows are whole: the lanes past the
 * image's edge read and write the spare room) */
GLINT_INLINE float8 glint_lload8(GLINT_LAYER_AS const float *restrict l, uint i)
{
    return vload8(0, l + i);
}

GLINT_INLINE void glint_lstore8(GLINT_LAYER_AS float *restrict l, uint i, float8 old, float8 v,
                                int8 mask)
{
    vstore8(select(old, v, mask), 0, l + i);
}

#if GLINT_TRANSPARENT
/* a is before b in the layer order: nearer (greater reversed depth), or
 * as near and earlier in the scene (lower triangle index) */
GLINT_INLINE int8 glint_before(float8 za, int8 ka, float8 zb, int8 kb)
{
    return (za > zb) | ((za == zb) & (ka < kb));
}

/* Offers the 8 pixels from p (lanes in mask: covered, in front of the
 * opaque depth) a transmissive fragment at depth z of triangle key with
 * transmission kt and intensity q0 c[0..2] + q1 c[3..5] + q2 c[6..8] (with
 * per-pixel shading the barycentrics l0 l1 l2, of which l0 is replaced by
 * the visibility id): where it lies behind the layer the last pass took
 * (taken: some pass took one; zlim < inf in glint_draw), it is counted
 * and kept if it is one of the two nearest such. The two slots hold those
 * in either order (glint_peel_tile sorts them): a fragment takes the first
 * empty slot, else the farther one's where it goes before that; one
 * slot's planes are written, none moved. */
#if GLINT_LAYER_K != 2
#error "glint_peel_offer and glint_peel_tile keep two candidates a pixel"
#endif
GLINT_INLINE void glint_peel_offer(GLINT_LAYER_AS float *restrict layers, uint plane, uint p,
                                   bool taken, int8 mask, float8 z, int key, float id, float kt,
                                   float8 q0, float8 q1, float8 q2, const float *c)
{
#define GLINT_L8(f) glint_lload8(layers, (f)*plane + p)
    const int8 k = (int8)key;
    if (taken) {
        mask &= glint_before(GLINT_L8(GLINT_LAYER_LAST_Z), as_int8(GLINT_L8(GLINT_LAYER_LAST_KEY)),
                             z, k);
        if (!glint_any(mask))
            return;
    }
    const float8 cnt = GLINT_L8(GLINT_LAYER_COUNT);
    glint_lstore8(layers, GLINT_LAYER_COUNT * plane + p, cnt, cnt + 1.0f, mask);
    /* slot j holds a candidate where more than j were counted (the others
     * hold anything: nothing is cleared) */
    const float8 z0 = GLINT_L8(GLINT_LAYER_S(0)), z1 = GLINT_L8(GLINT_LAYER_S(1));
    const int8 k0 = as_int8(GLINT_L8(GLINT_LAYER_S(0) + 1));
    const int8 k1 = as_int8(GLINT_L8(GLINT_LAYER_S(1) + 1));
    const int8 both = cnt > 1.0f, far1 = glint_before(z0, k0, z1, k1);
    int8 to[2];
    to[0] = mask & select(cnt <= 0.0f, ~far1 & glint_before(z, k, z0, k0), both);
    to[1] = mask & select(cnt > 0.0f, far1 & glint_before(z, k, z1, k1), both);
    if (!glint_any(to[0] | to[1]))
        return;
    float8 fr[GLINT_LAYER_SLOT];
    fr[0] = z, fr[1] = as_float8(k), fr[5] = (float8)kt;
#pragma unroll
    for (int ch = 0; ch < 3; ++ch)
        fr[2 + ch] = q0 * c[ch] + q1 * c[3 + ch] + q2 * c[6 + ch];
#if GLINT_PER_PIXEL
    fr[2] = (float8)id; /* the setup's corners are the identity: r g b are l0 l1 l2 */
#else
    (void)id;
#endif
#pragma unroll
    for (int j = 0; j < 2; ++j) {
        if (!glint_any(to[j]))
            continue;
#pragma unroll
        for (int f = 0; f < GLINT_LAYER_SLOT; ++f)
            glint_lstore8(layers, (GLINT_LAYER_S(j) + f) * plane + p,
                          GLINT_L8(GLINT_LAYER_S(j) + f), fr[f], to[j]);
    }
#undef GLINT_L8
}
#endif

/* Draws one snapped triangle into the pixel rectangle [x0,x1] x [y0,y1] of
 * the tile whose first pixel is (tile_x0, tile_y0), in blocks of 8 pixels
 * aligned to the tile (explicit vectors: PoCL keeps them as SIMD).
 * Coverage is decided by the exact 64-bit edge functions; barycentrics are
 * float32 from the edge value at each block start plus the per-pixel step.
 * A peeling pass skips a triangle whose every depth is above zlim: all of
 * it lies in front of the layers the pass looks for. */
GLINT_INLINE void glint_draw(const glint_stri *t, int tile_x0, int tile_y0, int x0, int y0, int x1,
                             int y1, float zlim, uint width, uint plane, bool linear, float id,
                             __global float *restrict color, __global float *restrict depth,
                             const bool peel, uint key, float kt, const bool depth_only,
                             GLINT_LAYER_AS float *restrict layers)
{
    (void)tile_y0;
    if (peel && fmin(fmin(t->z[0], t->z[1]), t->z[2]) > zlim)
        return;
    x0 = max(x0, t->bx0), y0 = max(y0, t->by0);
    x1 = min(x1, t->bx1), y1 = min(y1, t->by1);
    if (x0 > x1 || y0 > y1)
        return;
    const int xb0 = x0 - ((x0 - tile_x0) & 7); /* first block, aligned in the tile */
    const long A = (long)(t->x[1] - t->x[0]) * (t->y[2] - t->y[0]) -
                   (long)(t->x[2] - t->x[0]) * (t->y[1] - t->y[0]);
    const float invA = 1.0f / (float)A;
    const int hp = GLINT_SUBPIXEL / 2; /* half a pixel */
    const long X0 = (long)xb0 * GLINT_SUBPIXEL + hp, Y0 = (long)y0 * GLINT_SUBPIXEL + hp;
    const float8 lanef = (float8)(0, 1, 2, 3, 4, 5, 6, 7);
    const int8 lanei = (int8)(0, 1, 2, 3, 4, 5, 6, 7);
    long ex[3], ey[3], e0[3];
    long8 exl[3];
    long bias[3];
#pragma unroll
    for (int k = 0; k < 3; ++k) { /* edge k: from vertex k+1 to vertex k+2 */
        int i = (k + 1) % 3, j = (k + 2) % 3;
        long dx = t->x[j] - t->x[i], dy = t->y[j] - t->y[i];
        ex[k] = -dy * GLINT_SUBPIXEL; /* per pixel step in x */
        ey[k] = dx * GLINT_SUBPIXEL;  /* per pixel step in y */
        e0[k] = dx * (Y0 - t->y[i]) - dy * (X0 - t->x[i]);
        const long e = ex[k]; /* lane offsets by adds: AVX2 has no 64-bit multiply */
        exl[k] = (long8)(0, e, 2 * e, 3 * e, 4 * e, 5 * e, 6 * e, 7 * e);
        bias[k] = (dy < 0 || (dy == 0 && dx > 0)) ? 0 : -1; /* top-left */
    }
    const float z0 = t->z[0], z1 = t->z[1], z2 = t->z[2];
    const float w0 = t->iw[0], w1 = t->iw[1], w2 = t->iw[2];
    for (int y = y0; y <= y1; ++y) {
        const uint row = (uint)y * width;
        long r[3];
#pragma unroll
        for (int k = 0; k < 3; ++k)
            r[k] = e0[k] + (y - y0) * ey[k];
        for (int xb = xb0; xb <= x1; xb += 8) {
            const long8 a0 = r[0] + exl[0] + bias[0], a1 = r[1] + exl[1] + bias[1],
                        a2 = r[2] + exl[2] + bias[2];
            const int8 xs = xb + lanei;
            /* all three >= 0 <=> the sign of (a0 | a1 | a2) is clear, and a long's
             * sign is its high word's: a shuffle, not a (slow) convert_int8 */
            const int8 hi = as_int16(a0 | a1 | a2).odd;
            const int8 in = (hi >= 0) & (xs >= x0) & (xs <= x1);
            const float l0s = (float)r[0] * invA, l1s = (float)r[1] * invA,
                        l2s = (float)r[2] * invA; /* at the block start */
#pragma unroll
            for (int k = 0; k < 3; ++k)
                r[k] += 8 * ex[k];
            if (!glint_any(in))
                continue;
            const uint p = row + (uint)xb;
            const bool whole = (uint)xb + 8 <= width;
            const int n = whole ? 8 : (int)width - xb;
#if GLINT_COVERAGE /* test mode: count the triangles covering each pixel centre */
            const float8 cov = glint_load8(color, p, whole, n);
            glint_store8(color, p, cov, cov + 1.0f, in, whole);
            continue;
#endif
            const float8 l0 = l0s + lanef * ((float)ex[0] * invA);
            const float8 l1 = l1s + lanef * ((float)ex[1] * invA);
            const float8 l2 = l2s + lanef * ((float)ex[2] * invA);
            const float8 z = z0 + l1 * (z1 - z0) + l2 * (z2 - z0); /* exact on a constant depth */
            const float8 d = glint_load8(depth, p, whole, n);
            int8 pass = in & (z > d);
            if (!glint_any(pass))
                continue;
            if (GLINT_DEPTH_ONLY || depth_only) { /* a shadow map: no barycentrics */
                glint_store8(depth, p, d, z, pass, whole);
                continue;
            }
            float8 q0 = l0, q1 = l1, q2 = l2;
            if (!linear) {
                q0 *= w0, q1 *= w1, q2 *= w2;
                const float8 s = 1.0f / (q0 + q1 + q2);
                q0 *= s, q1 *= s, q2 *= s;
            }
#if GLINT_TRANSPARENT
            if (peel) {
                glint_peel_offer(layers, GLINT_LPLANE(plane, width),
                                 GLINT_LINDEX(xb, y, tile_x0, tile_y0, width), zlim < INFINITY,
                                 pass, z, (int)key, id, kt, q0, q1, q2, t->c);
                continue;
            }
#endif
            glint_store8(depth, p, d, z, pass, whole);
#pragma unroll
            for (int c = 0; c < 3; ++c) {
                const uint pc = c * plane + p;
                const float8 old = glint_load8(color, pc, whole, n);
                float8 v = q0 * t->c[c] + q1 * t->c[3 + c] + q2 * t->c[6 + c];
#if GLINT_PER_PIXEL /* visibility buffer: triangle id, barycentrics 1 and 2 */
                if (c == 0)
                    v = id;
#endif
                glint_store8(color, pc, old, v, pass, whole);
            }
#if GLINT_SHADOW_VIS || GLINT_ADAPTIVE
            glint_store8(color, 3 * plane + p, glint_load8(color, 3 * plane + p, whole, n),
                         (float8)id, pass, whole);
#endif
        }
    }
}

/* Per-pixel mode: the visibility buffer's first plane holds the triangle
 * index and its facing (bit 31) as float bits. */
GLINT_INLINE float glint_vis_id(uint t, bool back)
{
    return as_float(t | (back ? GLINT_VIS_BACK : 0u));
}

#if GLINT_CLIP
/* A clipped triangle (rare): the same clip the setup did, then a fan; the
 * fan's triangles that cover a pixel centre go to out (at most
 * GLINT_CLIP_MAX - 2), and their count is returned. Kept out of line, and
 * the drawing left to the caller's one glint_draw: inlined, this path made
 * LLVM compile the hot per-tile loop about 8x slower (measured), and a copy
 * of glint_draw of its own doubled the raster program's build time. */
static __attribute__((noinline)) int glint_clip_fan(__constant glint_gpu_view *view,
                                                    __global const uint *restrict idx,
                                                    __global const float *restrict vout, uint t,
                                                    bool back, glint_stri *out)
{
    glint_cvert poly[GLINT_CLIP_MAX];
    const int n = glint_load_clipped(view, idx, vout, t, back, poly);
    const float fw = (float)view->width, fh = (float)view->height;
    int m = 0;
    for (int k = 1; k + 1 < n; ++k)
        if (glint_snap_tri(&poly[0], &poly[k], &poly[k + 1], fw, fh, &out[m]))
            ++m;
    return m;
}
#endif

/* Draws triangle t (its setup record, or clipped again from the vertex
 * data) into the pixel rectangle [x0,x1] x [y0,y1] of the tile at
 * (tile_x0, tile_y0) (glint_draw). */
GLINT_INLINE void glint_draw_triangle(__constant glint_gpu_view *view,
                                      __global const uint *restrict idx,
                                      __global const float *restrict vout,
                                      __global const int *restrict tri, uint t, uint flags,
                                      int tile_x0, int tile_y0, int x0, int y0, int x1, int y1,
                                      float zlim, __global float *restrict color,
                                      __global float *restrict depth, const bool peel, float kt,
                                      GLINT_LAYER_AS float *restrict layers)
{
    const uint ts = view->tri_stride, width = view->width, plane = width * view->height;
    const bool back = (flags & GLINT_TF_BACK) != 0;
    glint_stri s[GLINT_CLIP_MAX - 2];
    int n = 1;
    if (flags & GLINT_TF_DIRECT) {
        /* the record's 21 words in three plain loads (indexed one by one,
         * they became gathers) */
        __global const int *restrict rec = tri + GLINT_T_AT(1, t, ts);
        int w[GLINT_T_PAYLOAD];
        vstore8(vload8(0, rec), 0, w); /* 256-bit: no zmm on AVX-512 parts */
        vstore8(vload8(0, rec + 8), 0, w + 8);
        vstore4(vload4(0, rec + 16), 0, w + 16);
        w[20] = rec[20];
#define GLINT_W(f) w[(f)-1]
#pragma unroll
        for (int k = 0; k < 3; ++k) {
            s[0].x[k] = GLINT_W(GLINT_T_X0 + 2 * k);
            s[0].y[k] = GLINT_W(GLINT_T_Y0 + 2 * k);
            s[0].z[k] = as_float(GLINT_W(GLINT_T_Z0 + k));
            s[0].iw[k] = as_float(GLINT_W(GLINT_T_IW0 + k));
        }
#pragma unroll
        for (int k = 0; k < 9; ++k)
            s[0].c[k] = as_float(GLINT_W(GLINT_T_C0 + k));
#undef GLINT_W
        const int b0 = tri[GLINT_T_BB0 * ts + t], b1 = tri[GLINT_T_BB1 * ts + t];
        s[0].bx0 = b0 & 0xffff, s[0].by0 = b0 >> 16, s[0].bx1 = b1 & 0xffff, s[0].by1 = b1 >> 16;
    } else {
#if GLINT_CLIP
        n = glint_clip_fan(view, idx, vout, t, back, s);
#else
        n = 0; /* no triangle of the render has TF_CLIP */
#endif
    }
    for (int k = 0; k < n; ++k)
        glint_draw(&s[k], tile_x0, tile_y0, x0, y0, x1, y1, zlim, width, plane,
                   view->interp_linear != 0,
                   glint_vis_id(t, back), color, depth, peel, t, kt, view->depth_only != 0,
                   layers);
}

/* Clears the tile's depth (and its colour where all = true). */
GLINT_INLINE void glint_clear_tile(int x0, int y0, int x1, int y1, uint width, uint plane, bool all,
                                   __global float *restrict color, __global float *restrict depth)
{
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const uint p = (uint)y * width + (uint)x;
            depth[p] = 0.0f;
            if (all)
                color[p] = color[plane + p] = color[2 * plane + p] = 0.0f;
        }
}

/* The first n of 8 lanes (a block at the image's right edge). */
GLINT_INLINE int8 glint_lanes_below(int n)
{
    return (int8)(0, 1, 2, 3, 4, 5, 6, 7) < n;
}

/* Stores v to plane f of the block, all 8 lanes (v must hold the values
 * the lanes it does not change keep; the lanes past the image's edge are
 * the rows' spare room). */
GLINT_INLINE void glint_layer_put(GLINT_LAYER_AS float *restrict layers, uint f, uint plane,
                                  uint p, float8 v)
{
    vstore8(v, 0, layers + f * plane + p);
}

/* Empties the block's slots: their count is 0 (a slot holds a candidate
 * only where the count is above its rank). */
GLINT_INLINE void glint_peel_clear_slots(GLINT_LAYER_AS float *restrict layers, uint plane,
                                         uint p)
{
    glint_layer_put(layers, GLINT_LAYER_COUNT, plane, p, 0.0f);
}

/* The peeling's start at a tile: no layer taken, the slots empty; in the
 * frame's planes also nothing summed, T = 1 and no nearest layer (what
 * glint_composite reads at every pixel). In a tile's own array those wait
 * for the pixel's first layer (glint_peel_tile). */
GLINT_INLINE void glint_peel_init(int x0, int y0, int x1, int y1, uint width, uint plane,
                                  GLINT_LAYER_AS float *restrict layers)
{
    plane = GLINT_LPLANE(plane, width);
    for (int y = y0; y <= y1; ++y)
        for (int xb = x0; xb <= x1; xb += 8) { /* blocks of 8 along the tile's rows */
            const uint p = GLINT_LINDEX(xb, y, x0, y0, width);
            glint_layer_put(layers, GLINT_LAYER_LAST_Z, plane, p, INFINITY);
            glint_layer_put(layers, GLINT_LAYER_LAST_KEY, plane, p, as_float8((int8)-1));
            glint_peel_clear_slots(layers, plane, p);
#if !GLINT_LAYER_TILE
            const float8 zero = 0.0f;
            for (uint f = GLINT_LAYER_ACC_R; f <= GLINT_LAYER_ACC_B; ++f)
                glint_layer_put(layers, f, plane, p, zero);
            glint_layer_put(layers, GLINT_LAYER_T, plane, p, 1.0f);
            glint_layer_put(layers, GLINT_LAYER_NEAR_KEY, plane, p,
                            as_float8((int8)GLINT_LAYER_NONE));
#endif
        }
}

/* One pass over the triangles that reach tile (tx, ty), pixels [x0,x1] x
 * [y0,y1]: the opaque ones, or with peel the transmissive ones, drawn
 * into the part rect (x0, y0, x1, y1) of the tile, zlim the peeling's
 * depth limit (glint_draw); clear and init: the tile's lazy clear and the
 * peeling's start, at its first triangle. Returns whether one reached it.
 * One copy of the pass (and of glint_draw inside it) for both the opaque
 * and the peeling passes where there are both: two inlined copies made
 * the transparent raster's first build 1.3 s longer. */
#if GLINT_TRANSPARENT
#define GLINT_PASS static __attribute__((noinline))
#else
#define GLINT_PASS GLINT_INLINE
#endif
GLINT_PASS bool glint_tile_pass(__constant glint_gpu_view *view, __global const uint *restrict idx,
                                __global const float *restrict vout,
                                __global const int *restrict tri,
                                __global const int *restrict bounds,
                                __global const float *restrict tkt, __global float *restrict color,
                                __global float *restrict depth,
                                GLINT_LAYER_AS float *restrict layers, int tx, int ty, int x0,
                                int y0, int x1, int y1, int4 rect, float zlim, const bool peel,
                                bool clear, bool init)
{
    const uint ts = view->tri_stride, nc = view->num_chunks, nt = view->num_triangles;
    const uint width = view->width, plane = view->width * view->height;
    const uint ng = (nc + GLINT_GROUP - 1) / GLINT_GROUP;
#if GLINT_TRANSPARENT
    if (peel)
        bounds += GLINT_GLASS_BOUNDS(nc); /* the transmissive triangles' chunks */
#endif
    __global const int *restrict groups = bounds + 2 * nc;
    bool reached = false;
    for (uint g = 0; g < ng; ++g) {
        if (!glint_overlaps(groups[2 * g], groups[2 * g + 1], tx, ty, tx, ty))
            continue;
        /* 8 chunks and 8 triangles tested at a time, the hits drawn in
         * order, lowest bit first. A chunk starts at a multiple of 8, and
         * the records are written up to the next multiple of 8 past the
         * last triangle (glint_setup), inside the SoA stride. */
        const uint c1 = min((g + 1) * GLINT_GROUP, nc);
        for (uint c8 = g * GLINT_GROUP; c8 < c1; c8 += 8) {
            uint chunks = 0;
            if (c8 + 8 <= c1) {
                /* two int8 loads (an int16 is not a native vector here) */
                const int8 lo = vload8(0, bounds + 2 * c8), hi = vload8(1, bounds + 2 * c8);
                chunks = glint_overlaps8((int8)(lo.even, hi.even), (int8)(lo.odd, hi.odd), tx, ty,
                                         tx, ty, 8);
            } else {
                for (uint c = c8; c < c1; ++c)
                    if (glint_overlaps(bounds[2 * c], bounds[2 * c + 1], tx, ty, tx, ty))
                        chunks |= 1u << (c - c8);
            }
            for (; chunks; chunks &= chunks - 1) {
                const uint c = c8 + glint_lowest(chunks);
                const uint t1 = min((c + 1) * GLINT_CHUNK, nt);
                for (uint t8 = c * GLINT_CHUNK; t8 < t1; t8 += 8) {
                    uint hits = glint_overlaps8(vload8(0, tri + GLINT_T_BB0 * ts + t8),
                                                vload8(0, tri + GLINT_T_BB1 * ts + t8), rect.x,
                                                rect.y, rect.z, rect.w, t1 - t8);
#if GLINT_TRANSPARENT
                    /* the pass's own triangles (tkt is padded to the SoA stride) */
                    const int8 glass = vload8(0, tkt + t8) > 0.0f;
                    hits &= glint_bits8(peel ? glass : ~glass);
#endif
                    for (; hits; hits &= hits - 1) {
                        const uint t = t8 + glint_lowest(hits);
                        float kt = 0.0f;
#if GLINT_TRANSPARENT
                        kt = tkt[t];
#endif
                        if (!reached) {
                            if (clear)
                                glint_clear_tile(x0, y0, x1, y1, width, plane, GLINT_TRANSPARENT,
                                                 color, depth);
#if GLINT_TRANSPARENT
                            if (init)
                                glint_peel_init(x0, y0, x1, y1, width, plane, layers);
#endif
                        }
                        reached = true;
                        glint_draw_triangle(view, idx, vout, tri, t,
                                            (uint)tri[GLINT_T_FLAGS * ts + t], x0, y0, rect.x,
                                            rect.y, rect.z, rect.w, zlim, color, depth, peel, kt,
                                            layers);
                    }
                }
            }
        }
    }
    return reached;
}

#if GLINT_TRANSPARENT && !GLINT_DEPTH_ONLY
/* The transmissive layers of a tile whose opaque pass is done, exactly
 * and in any number (docs/pipeline.md, "Transparency"): each pass offers
 * every pixel the fragments of the transmissive triangles that reach the
 * tile, in front of its opaque depth and behind the last layer taken, and
 * keeps the two nearest (a 2-slot k-buffer: glint_peel_offer; nearest is
 * the greater reversed depth, equal depths the lower triangle index, the
 * scene's order) and their count; then composites them front to back,
 * acc += T (1 - kt) I, T *= kt. A pixel that counted more than two needs
 * another pass; when none did, the colour is acc + T I_0, I_0 the opaque
 * colour. The order of the fragments is a total one fixed by the depths
 * and indices, so the bytes do not depend on the order of the triangles
 * in the file. clear: the tile is not cleared yet (a fused raster's lazy
 * clear). Returns whether a transmissive triangle reached the tile. */
GLINT_INLINE bool
glint_peel_tile(__constant glint_gpu_view *view, __global const uint *restrict idx,
                __global const float *restrict vout, __global const int *restrict tri,
                __global const int *restrict bounds, __global const float *restrict tkt,
                __global float *restrict color, __global float *restrict depth,
                GLINT_LAYER_AS float *restrict layers, GLINT_LIT_PARAMS, int tx, int ty, int x0,
                int y0, int x1, int y1, bool clear)
{
    const uint width = view->width, plane = view->width * view->height;
    const uint lplane = GLINT_LPLANE(plane, width);
    /* a later pass draws only the box of the pixels that counted more than
     * two, and only triangles that reach behind their last layers (zlim:
     * the farthest of those, glint_draw) */
    int4 rect = (int4)(x0, y0, x1, y1);
    float zlim = INFINITY;
    for (bool first = true; rect.x <= rect.z; first = false) {
        if (!glint_tile_pass(view, idx, vout, tri, bounds, tkt, color, depth, layers, tx, ty, x0,
                             y0, x1, y1, rect, zlim, true, first && clear, first) &&
            first)
            return false; /* no transmissive triangle reaches the tile: colour stays I_0 */
        int4 next = (int4)(x1 + 1, y1 + 1, x0 - 1, y0 - 1); /* empty */
        float znext = -INFINITY;
        for (int y = rect.y; y <= rect.w; ++y)
            for (int xb = x0 + ((rect.x - x0) & ~7); xb <= rect.z; xb += 8) {
                const uint p = (uint)y * width + (uint)xb, lp = GLINT_LINDEX(xb, y, x0, y0, width);
                const int8 lanes = glint_lanes_below(min(8, x1 - xb + 1));
#define GLINT_G8(f) glint_lload8(layers, (f)*lplane + lp)
                const float8 cnt = GLINT_G8(GLINT_LAYER_COUNT);
                const int8 any1 = lanes & (cnt > 0.0f);
                if (!glint_any(any1))
                    continue;
                /* more behind the two kept: another pass */
                const int8 more = lanes & (cnt > 2.0f);
                const uint mbits = glint_bits8(more);
                float8 T = GLINT_G8(GLINT_LAYER_T), acc[3], lz = GLINT_G8(GLINT_LAYER_LAST_Z);
                float8 lk = GLINT_G8(GLINT_LAYER_LAST_KEY);
                /* the slots in either order (glint_peel_offer): slot 1 the
                 * nearer where both hold and it goes first */
                const int8 swap = any1 & (cnt > 1.0f) &
                                  glint_before(GLINT_G8(GLINT_LAYER_S(1)),
                                               as_int8(GLINT_G8(GLINT_LAYER_S(1) + 1)),
                                               GLINT_G8(GLINT_LAYER_S(0)),
                                               as_int8(GLINT_G8(GLINT_LAYER_S(0) + 1)));
#define GLINT_N8(j, x) /* field x of the pass's j-th nearest */                                    \
    select(GLINT_G8(GLINT_LAYER_S(j) + (x)), GLINT_G8(GLINT_LAYER_S(1 - (j)) + (x)), swap)
                /* the first layer a pixel takes is its nearest of all (the
                 * other lanes keep theirs: a store of the first lanes only) */
                const int8 first = any1 & (as_int8(lk) == -1);
#if GLINT_DEFERRED /* the refraction shift's (a composite within the tile reads none) */
                if (glint_any(first)) {
                    glint_lstore8(layers, GLINT_LAYER_NEAR_KEY * lplane + lp,
                                  GLINT_G8(GLINT_LAYER_NEAR_KEY), GLINT_N8(0, 1), first);
                    glint_lstore8(layers, GLINT_LAYER_NEAR_Z * lplane + lp,
                                  GLINT_G8(GLINT_LAYER_NEAR_Z), GLINT_N8(0, 0), first);
                }
#endif
                for (int c = 0; c < 3; ++c)
                    acc[c] = GLINT_G8(GLINT_LAYER_ACC_R + c);
#if GLINT_LAYER_TILE /* nothing summed before the first layer: the array was not cleared */
                T = select(T, 1.0f, first);
                for (int c = 0; c < 3; ++c)
                    acc[c] = select(acc[c], 0.0f, first);
#endif
                for (int slot = 0; slot < GLINT_LAYER_K; ++slot) { /* nearest first */
                    const int8 has = any1 & (cnt > (float)slot);
                    const float8 kt = GLINT_N8(slot, 5), w = T * (1.0f - kt);
                    float8 I[3] = {0.0f, 0.0f, 0.0f};
#if GLINT_PER_PIXEL /* the fragment is lit here, once: it is a layer */
                    if (glint_any(has))
                        glint_shade_lanes(view, idx, vin, vmat, materials, lights, casters, shadows,
                                          maps, as_int8(GLINT_N8(slot, 2)), GLINT_N8(slot, 3),
                                          GLINT_N8(slot, 4), has, GLINT_PART_ALL, &I[0], &I[1],
                                          &I[2]);
#else
                    for (int c = 0; c < 3; ++c)
                        I[c] = GLINT_N8(slot, 2 + c);
#if GLINT_SHADOW_VIS || GLINT_ADAPTIVE
                    /* per pixel at the pixel centre's barycentrics (the setup's
                     * vertex order may be another): the casting lights on the
                     * vertex colour of the rest; with adaptive shading the
                     * whole model (glass is not judged: it is exact) */
                    if (glint_any(has)) {
                        glint_vf X, Y, l1, l2, cr, cg, cb;
                        glint_vi back;
                        const glint_vi keys = as_int8(GLINT_N8(slot, 1));
                        glint_pixel_ndc(p, width, view->height, &X, &Y);
                        glint_clip_bary(idx, vout, view->vertex_stride, keys, has, X, Y, &l1, &l2,
                                        &back);
                        const glint_vi ids = keys | (back & (glint_vi)(int)GLINT_VIS_BACK);
                        glint_shade_lanes(view, idx, vin, vmat, materials, lights, casters, shadows,
                                          maps, ids, l1, l2, has,
                                          GLINT_ADAPTIVE ? GLINT_PART_ALL : GLINT_PART_CASTING, &cr,
                                          &cg, &cb);
                        if (GLINT_ADAPTIVE)
                            I[0] = cr, I[1] = cg, I[2] = cb;
                        else
                            I[0] += cr, I[1] += cg, I[2] += cb;
                    }
#endif
#endif
                    for (int c = 0; c < 3; ++c)
                        acc[c] = select(acc[c], acc[c] + w * I[c], has);
                    T = select(T, T * kt, has);
                    lz = select(lz, GLINT_N8(slot, 0), has);
                    lk = select(lk, GLINT_N8(slot, 1), has);
                }
#undef GLINT_N8
#undef GLINT_G8
                for (int c = 0; c < 3; ++c)
                    glint_layer_put(layers, GLINT_LAYER_ACC_R + c, lplane, lp, acc[c]);
                glint_layer_put(layers, GLINT_LAYER_T, lplane, lp, T);
                glint_layer_put(layers, GLINT_LAYER_LAST_Z, lplane, lp, lz);
                glint_layer_put(layers, GLINT_LAYER_LAST_KEY, lplane, lp, lk);
                glint_peel_clear_slots(layers, lplane, lp);
                if (mbits) {
                    next = (int4)(min(next.x, xb + (int)glint_lowest(mbits)), min(next.y, y),
                                  max(next.z, xb + (int)glint_highest(mbits)), y);
                    znext = fmax(znext, glint_hmax(select((float8)(-INFINITY), lz, more)));
                }
            }
        rect = next, zlim = znext;
    }
#if !GLINT_DEFERRED /* else glint_composite composites, once every tile is drawn */
    for (int y = y0; y <= y1; ++y)
        for (int xb = x0; xb <= x1; xb += 8) { /* blocks of 8 along the tile's rows */
            const uint p = (uint)y * width + (uint)xb, lp = GLINT_LINDEX(xb, y, x0, y0, width);
            const int n = min(8, x1 - xb + 1);
            const bool whole = n == 8;
            /* the pixels with a layer (the others keep I_0) */
            const int8 lanes = glint_lanes_below(n) &
                               (as_int8(glint_lload8(layers, GLINT_LAYER_LAST_KEY * lplane + lp)) !=
                                -1);
            if (!glint_any(lanes))
                continue;
            const float8 T = glint_lload8(layers, GLINT_LAYER_T * lplane + lp);
            for (int c = 0; c < 3; ++c) {
                const float8 acc =
                    glint_lload8(layers, (GLINT_LAYER_ACC_R + c) * lplane + lp);
                const float8 i0 = glint_load8(color, c * plane + p, whole, n);
                glint_store8(color, c * plane + p, i0, acc + T * i0, lanes, whole);
            }
        }
#endif
    return true;
}
#endif

/* One tile. With view->encode_fused (plain encode, Gouraud: host/render.c)
 * the tile is cleared only when a triangle's box reaches it, and then its
 * depth only (depth 0 marks the background; with transmissive triangles,
 * GLINT_TRANSPARENT, its colour too, since glass over the background is
 * not background); the tile is encoded at the end, while it is in cache,
 * and flags[tile] says whether it was drawn (the host masks what it reads
 * back of the colour and depth images with both: host/raster.c). A tile no
 * triangle reaches costs its 8-bit rows of the background code and
 * nothing else. Otherwise every tile is cleared whole first, for the
 * stages that read the colour image. */
GLINT_BODY void
glint_raster_body(__constant glint_gpu_view *view, __global const uint *restrict idx,
                  __global const float *restrict vout, __global const int *restrict tri,
                  __global const int *restrict bounds, __global float *restrict color,
                  __global float *restrict depth, __constant glint_gpu_post *pp,
                  __global const uint *restrict packed, __global uchar *restrict rgb8,
                  __global uchar *restrict flags, __global const float *restrict tkt,
                  __global float *restrict layers, GLINT_LIT_PARAMS,
                  __global uint *restrict counts, __global uchar *restrict seen, uint gid)
{
    const uint tile = gid;
    const uint tx_n = view->tiles_x;
    if (tile >= tx_n * view->tiles_y)
        return;
    const int tx = (int)(tile % tx_n), ty = (int)(tile / tx_n);
    const uint width = view->width, plane = view->width * view->height;
    const int x0 = tx * GLINT_TILE, y0 = ty * GLINT_TILE;
    const int x1 = min(x0 + GLINT_TILE, (int)width) - 1;
    const int y1 = min(y0 + GLINT_TILE, (int)view->height) - 1;
#if GLINT_PER_PIXEL || GLINT_COVERAGE
    const bool fused = false;
#else
    const bool fused = view->encode_fused != 0;
#endif
    if (!fused)
        glint_clear_tile(x0, y0, x1, y1, width, plane, !GLINT_DEPTH_ONLY && !view->depth_only,
                         color, depth);
#if GLINT_LAYER_TILE /* the tile's own planes (the frame's layers buffer goes unread) */
    float tile_layers[GLINT_LAYER_PLANES * GLINT_TILE * GLINT_TILE];
    float *restrict tl = tile_layers;
    (void)layers;
#else
    __global float *restrict tl = layers;
#endif
    bool drawn = glint_tile_pass(view, idx, vout, tri, bounds, tkt, color, depth, tl, tx, ty, x0,
                                 y0, x1, y1, (int4)(x0, y0, x1, y1), INFINITY, false, fused,
                                 false);
#if GLINT_TRANSPARENT && !GLINT_DEPTH_ONLY
    const bool glass = glint_peel_tile(view, idx, vout, tri, bounds, tkt, color, depth, tl,
                                       vin, vmat, materials, lights, casters, shadows, maps, tx,
                                       ty, x0, y0, x1, y1, fused && !drawn);
    drawn |= glass;
#if GLINT_COMPOSITE_TILES
    flags[tile] = glass ? 1 : 0;
#elif GLINT_DEFERRED
    if (!glass) /* glint_composite reads every pixel's layers */
        glint_peel_init(x0, y0, x1, y1, width, plane, tl);
#endif
#endif
#if GLINT_ADAPTIVE
    /* the triangles seen in the tile (glint_adaptive judges those alone:
     * every writer stores the same 1) and its covered pixels; its flag is
     * cleared, for glint_adaptive to set */
    uint cov = 0;
    for (int y = y0; y <= y1; ++y) {
        uint last = 0xffffffffu;
        for (int xb = x0; xb <= x1; xb += 8) {
            const uint p = (uint)y * width + (uint)xb;
            const int n = min(8, x1 - xb + 1);
            const bool whole = n == 8;
            const int8 in = glint_lanes_below(n) & (glint_load8(depth, p, whole, n) > 0.0f);
            const uint bits = glint_bits8(in);
            if (!bits)
                continue;
            cov += popcount(bits);
            uint ids[8];
            vstore8(as_uint8(glint_load8(color, 3 * plane + p, whole, n)), 0, ids);
            for (int k = 0; k < 8; ++k) {
                const uint t = ids[k] & GLINT_VIS_INDEX;
                if ((bits >> k & 1u) && t != last)
                    seen[t] = 1, last = t;
            }
        }
    }
    flags[tile] = 0;
    if (cov)
        atomic_add(&counts[GLINT_AD_PIX], cov);
#else
    (void)counts, (void)seen;
#endif
#if !(GLINT_PER_PIXEL || GLINT_COVERAGE)
    if (fused) {
        flags[tile] = drawn ? 1 : 0;
        glint_encode_tile(pp, packed, color, depth, rgb8, x0, y0, x1, y1, width, drawn,
                          !GLINT_TRANSPARENT);
    }
#endif
}

/* pp .. flags: the plain encode's constants and packed table, the 8-bit image
 * and the tile flags, read only where view->encode_fused is set; tkt, the
 * transmission of each triangle, and layers, the peeling's planes, only in
 * a GLINT_TRANSPARENT program; vin .. lights, the scene's vertices,
 * materials and lights, only where it lights its layers per pixel */
__kernel void glint_raster(__constant glint_gpu_view *view, __global const uint *restrict idx,
                           __global const float *restrict vout, __global const int *restrict tri,
                           __global const int *restrict bounds, __global float *restrict color,
                           __global float *restrict depth, __constant glint_gpu_post *pp,
                           __global const uint *restrict packed, __global uchar *restrict rgb8,
                           __global uchar *restrict flags, __global const float *restrict tkt,
                           __global float *restrict layers, GLINT_LIT_PARAMS,
                           __global uint *restrict counts, __global uchar *restrict seen)
{
    glint_raster_body(view, idx, vout, tri, bounds, color, depth, pp, packed, rgb8, flags,
                      tkt, layers, vin, vmat, materials, lights, casters, shadows, maps, counts,
                      seen, get_global_id(0));
}

/* Level l + 1 of the opaque image's pyramid from level l (sw x sh, three
 * planes): each texel the 2x2 box average of the one below, at an odd edge
 * of the texels that exist (the clamped tap counted twice is their mean),
 * one work-item per texel of the level made ((sw + 1) / 2 x (sh + 1) / 2).
 * The levels above the colour image lie one after the other in one buffer
 * (offsets in floats). */
__kernel void glint_pyramid(__global const float *restrict src, __global float *restrict dst,
                            uint src_offset, uint dst_offset, uint sw, uint sh)
{
    const uint dw = (sw + 1) / 2, dh = (sh + 1) / 2, p = get_global_id(0);
    src += src_offset, dst += dst_offset;
    if (p >= dw * dh)
        return;
    const uint x0 = 2 * (p % dw), y0 = 2 * (p / dw);
    const uint x1 = min(x0 + 1, sw - 1), y1 = min(y0 + 1, sh - 1);
    for (uint c = 0; c < 3; ++c) {
        __global const float *s = src + c * sw * sh;
        dst[c * dw * dh + p] =
            ((s[y0 * sw + x0] + s[y0 * sw + x1]) + (s[y1 * sw + x0] + s[y1 * sw + x1])) * 0.25f;
    }
}

#if GLINT_FROST
/* Level l (0: the colour image itself) of the pyramid, bilinear at the
 * level-0 position (x, y) (pixel units; texel i of level l covers pixels
 * [i 2^l, (i + 1) 2^l)), clamped to the level's edge. */
GLINT_INLINE void glint_level_sample(__global const float *restrict color,
                                     __global const float *restrict pyramid, uint width,
                                     uint height, int l, float x, float y, float out[3])
{
    __global const float *restrict lv = color;
    uint w = width, h = height;
    for (int k = 0; k < l; ++k) { /* level k + 1 follows level k (k >= 1) in pyramid */
        if (k > 0)
            lv += 3 * w * h;
        else
            lv = pyramid;
        w = (w + 1) / 2, h = (h + 1) / 2;
    }
    if (l == 0) { /* (x, y) is a pixel's centre: that pixel alone (the in-place
                   * composite must read no other pixel of the colour image) */
        for (int c = 0; c < 3; ++c)
            out[c] = color[(uint)c * w * h + (uint)y * w + (uint)x];
        return;
    }
    const float s = 1.0f / (float)(1u << l);
    const float u = x * s - 0.5f, v = y * s - 0.5f;
    const float fu0 = floor(u), fv0 = floor(v), fu = u - fu0, fv = v - fv0;
    const int i0 = clamp((int)fu0, 0, (int)w - 1), i1 = clamp((int)fu0 + 1, 0, (int)w - 1);
    const int j0 = clamp((int)fv0, 0, (int)h - 1), j1 = clamp((int)fv0 + 1, 0, (int)h - 1);
    for (int c = 0; c < 3; ++c) {
        __global const float *restrict q = lv + (uint)c * w * h;
        const float a = q[j0 * w + i0], b = q[j0 * w + i1];
        const float d = q[j1 * w + i0], e = q[j1 * w + i1];
        out[c] = (1.0f - fv) * ((1.0f - fu) * a + fu * b) + fv * ((1.0f - fu) * d + fu * e);
    }
}
#endif

/* The last step of a deferred composite (GLINT_DEFERRED) at pixel p,
 * once every tile is drawn (and, per pixel, lit): the colour is
 * acc + T I_0, written to the layers' sum planes (the host copies them to
 * the colour image), or, where I_0 is read at the pixel alone (no shift:
 * frost, per-pixel or shadowed Gouraud frames), into the colour image in
 * place, at the pixels with a layer only (of the tiles glass reached).
 * - I_0 is the opaque image at the pixel, or, with the refraction shift
 *   (scene conventions, "Transparency"; --refraction shift), at the pixel
 *   where P + thickness T projects: for the nearest transmissive layer, P
 *   is the pixel centre unprojected at its depth, N the triangle's vertex
 *   normals interpolated at P's barycentrics (in the triangle's own vertex
 *   order, whatever the raster's orientation or clipping did), flipped to
 *   face the viewer, T = refract(-V, N, 1 / ior) (clamped to the image; no
 *   shift where the thickness is 0, the point is behind the eye, N is
 *   zero, or the ray is totally reflected).
 * - Frosted glass (GLINT_FROST): where the nearest layer's lod =
 *   lod_scale frost clamp(2 ior - 2, 0, 1) is above 0 (lod_scale =
 *   log2(max(W, H)), from the host), I_0 is the pyramid read at the centre
 *   of that pixel, linearly between levels floor(lod) and floor(lod) + 1
 *   (the last level at most: levels of them above the colour image). */
#if GLINT_DEFERRED
GLINT_INLINE void glint_composite_pixel(__constant glint_gpu_view *view,
                                        __global const uint *restrict idx,
                                        __global const float *restrict vin,
                                        __global const float *restrict tglass,
                                        __global float *restrict color,
                                        __global const float *restrict pyramid,
                                        __global float *restrict layers, float lod_scale,
                                        int levels, uint p)
{
    const uint width = view->width, height = view->height;
    const uint plane = width * height;
    /* the pixel in the layers' padded rows */
    const uint lp = p / width * GLINT_LWIDTH(width) + p % width;
    const uint lplane = height * GLINT_LWIDTH(width);
    const float T = layers[GLINT_LAYER_T * lplane + lp];
    const int key = as_int(layers[GLINT_LAYER_NEAR_KEY * lplane + lp]);
#if !GLINT_REFRACT
    /* I_0 is read at the pixel alone (frost: at its centre, in level 0 the
     * pixel itself, above it in the pyramid, made before): the composite
     * goes in place, and a pixel with no layer keeps its colour (the host
     * copies nothing back) */
    if (key == GLINT_LAYER_NONE)
        return;
#endif
#if !GLINT_REFRACT && !GLINT_FROST
    for (int c = 0; c < 3; ++c)
        color[c * plane + p] = layers[(GLINT_LAYER_ACC_R + c) * lplane + lp] + T * color[c * plane + p];
    (void)idx, (void)vin, (void)tglass, (void)pyramid, (void)lod_scale, (void)levels;
    return;
#endif
    uint src = p;
    const uint ts = view->tri_stride;
#if GLINT_REFRACT
    const uint vs = view->vertex_stride;
    const float thickness =
        key != GLINT_LAYER_NONE ? tglass[GLINT_TGLASS_THICKNESS * ts + (uint)key] : 0.0f;
    /* P: the pixel centre at the layer's depth, back to world space */
    const float ndx = ((float)(p % width) + 0.5f) / (float)width * 2.0f - 1.0f;
    const float ndy = 1.0f - ((float)(p / width) + 0.5f) / (float)height * 2.0f;
    const float ndz = layers[GLINT_LAYER_NEAR_Z * lplane + lp];
    __constant const float *im = view->inv_view_proj;
    float h[4];
    for (int r = 0; r < 4; ++r)
        h[r] = im[r] * ndx + im[4 + r] * ndy + im[8 + r] * ndz + im[12 + r];
    if (thickness > 0.0f && h[3] != 0.0f) {
        const uint t = (uint)key;
        const uint iv[3] = {idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]};
        float P[3], A[3][3], N[3], V[3];
        for (int c = 0; c < 3; ++c) {
            P[c] = h[c] / h[3];
            for (int k = 0; k < 3; ++k)
                A[k][c] = vin[(GLINT_VIN_PX + c) * vs + iv[k]];
        }
        /* P's barycentrics in the world triangle: sub-areas along its normal */
        float e1[3], e2[3], ep[3];
        for (int c = 0; c < 3; ++c)
            e1[c] = A[1][c] - A[0][c], e2[c] = A[2][c] - A[0][c], ep[c] = P[c] - A[0][c];
        const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                            e1[0] * e2[1] - e1[1] * e2[0]};
        const float n2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        const float u[3] = {ep[1] * e2[2] - ep[2] * e2[1], ep[2] * e2[0] - ep[0] * e2[2],
                            ep[0] * e2[1] - ep[1] * e2[0]};
        const float w[3] = {e1[1] * ep[2] - e1[2] * ep[1], e1[2] * ep[0] - e1[0] * ep[2],
                            e1[0] * ep[1] - e1[1] * ep[0]};
        const float b1 = n2 > 0.0f ? (u[0] * n[0] + u[1] * n[1] + u[2] * n[2]) / n2 : 0.0f;
        const float b2 = n2 > 0.0f ? (w[0] * n[0] + w[1] * n[1] + w[2] * n[2]) / n2 : 0.0f;
        const float b0 = 1.0f - b1 - b2;
        for (int c = 0; c < 3; ++c) {
            const uint fn = (GLINT_VIN_NX + c) * vs;
            N[c] = b0 * vin[fn + iv[0]] + b1 * vin[fn + iv[1]] + b2 * vin[fn + iv[2]];
            V[c] = view->infinite_viewer ? view->to_viewer[c] : view->eye[c] - P[c];
        }
        const float nn = N[0] * N[0] + N[1] * N[1] + N[2] * N[2];
        const float vv = V[0] * V[0] + V[1] * V[1] + V[2] * V[2];
        if (nn > 0.0f && vv > 0.0f) {
            const float in = 1.0f / sqrt(nn), iv = 1.0f / sqrt(vv);
            float c = 0.0f; /* N . I with I = -V, N facing the viewer: c <= 0 */
            for (int k = 0; k < 3; ++k)
                N[k] *= in, V[k] *= iv, c -= N[k] * V[k];
            if (c > 0.0f) {
                for (int k = 0; k < 3; ++k)
                    N[k] = -N[k];
                c = -c;
            }
            const float eta = 1.0f / tglass[GLINT_TGLASS_IOR * ts + t];
            const float k2 = 1.0f - eta * eta * (1.0f - c * c);
            if (k2 >= 0.0f) { /* else total internal reflection: no transmitted ray, no shift */
                const float b = eta * c + sqrt(k2);
                float Q[3];
                for (int k = 0; k < 3; ++k)
                    Q[k] = P[k] + thickness * (-eta * V[k] - b * N[k]);
                __constant const float *m = view->view_proj;
                const float cx = m[0] * Q[0] + m[4] * Q[1] + m[8] * Q[2] + m[12];
                const float cy = m[1] * Q[0] + m[5] * Q[1] + m[9] * Q[2] + m[13];
                const float cw = m[3] * Q[0] + m[7] * Q[1] + m[11] * Q[2] + m[15];
                const float x = (cx / cw * 0.5f + 0.5f) * (float)width;
                const float y = (0.5f - cy / cw * 0.5f) * (float)height;
                if (cw > 0.0f && isfinite(x) && isfinite(y)) {
                    const int xi = clamp((int)floor(x), 0, (int)width - 1);
                    const int yi = clamp((int)floor(y), 0, (int)height - 1);
                    src = (uint)yi * width + (uint)xi;
                }
            }
        }
    }
#endif
    float i0[3] = {color[src], color[plane + src], color[2 * plane + src]};
#if GLINT_FROST
    if (key != GLINT_LAYER_NONE) {
        const float g = clamp(2.0f * tglass[GLINT_TGLASS_IOR * ts + (uint)key] - 2.0f, 0.0f, 1.0f);
        const float lod = min(lod_scale * tglass[GLINT_TGLASS_FROST * ts + (uint)key] * g,
                              (float)levels);
        if (lod > 0.0f) {
            const float x = (float)(src % width) + 0.5f, y = (float)(src / width) + 0.5f;
            const int l = (int)floor(lod);
            const float f = lod - (float)l;
            glint_level_sample(color, pyramid, width, height, l, x, y, i0);
            if (f > 0.0f) {
                float i1[3];
                glint_level_sample(color, pyramid, width, height, l + 1, x, y, i1);
                for (int c = 0; c < 3; ++c)
                    i0[c] = (1.0f - f) * i0[c] + f * i1[c];
            }
        }
    }
#else
    (void)pyramid, (void)lod_scale, (void)levels;
#endif
    for (int c = 0; c < 3; ++c) /* the shift reads other pixels: not in place */
#if GLINT_REFRACT
        layers[(GLINT_LAYER_ACC_R + c) * lplane + lp] += T * i0[c];
#else
        color[c * plane + p] = layers[(GLINT_LAYER_ACC_R + c) * lplane + lp] + T * i0[c];
#endif
}
#endif

/* One work-item per pixel (PoCL vectorizes across them: a work-item per
 * row of a tile, with a loop, ran a third slower). With
 * GLINT_COMPOSITE_TILES the launch is 2D and a pixel of a tile no glass
 * reached (the raster's flag) returns at once. */
__kernel void glint_composite(__constant glint_gpu_view *view, __global const uint *restrict idx,
                              __global const float *restrict vin,
                              __global const float *restrict tglass,
                              __global float *restrict color,
                              __global const float *restrict pyramid,
                              __global float *restrict layers,
                              __global const uchar *restrict flags, float lod_scale, int levels)
{
#if GLINT_COMPOSITE_TILES
    const uint x = get_global_id(0), y = get_global_id(1);
    if (x < view->width && y < view->height &&
        flags[y / GLINT_TILE * view->tiles_x + x / GLINT_TILE])
        glint_composite_pixel(view, idx, vin, tglass, color, pyramid, layers, lod_scale, levels,
                              y * view->width + x);
#elif GLINT_DEFERRED
    const uint p = get_global_id(0);
    (void)flags;
    if (p < view->width * view->height)
        glint_composite_pixel(view, idx, vin, tglass, color, pyramid, layers, lod_scale, levels,
                              p);
#else
    (void)view, (void)idx, (void)vin, (void)tglass, (void)color, (void)pyramid, (void)layers;
    (void)flags, (void)lod_scale, (void)levels;
#endif
}
