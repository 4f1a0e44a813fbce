/* camera.c: matrices, the camera (or the conventions' default camera), the
 * headlight, and the per-frame view constants handed to the kernels.
 *
 * Depth convention (reversed Z): clip z / w is 1 on the near plane and 0 on
 * the far plane (perspective: n (f - d) / (d (f - n)) at view depth d, or
 * n / d with an infinite far plane; orthographic: (f - d) / (f - n)). The
 * z-buffer stores it as float32 and a fragment wins with a strictly greater
 * value, so of two equal depths the earlier primitive stays (docs/pipeline.md). */
#include <math.h>
#include <string.h>

#include "camera.h"
#include "linalg.h"

static void normalize3(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0)
        for (int i = 0; i < 3; ++i)
            v[i] /= l;
}

/* The largest magnitude any partial sum of the float world -> clip product
 * (vertex.cl: M[r] px + M[r + 4] py + M[r + 8] pz + M[r + 12]) can reach for
 * positions with |p_j| <= a[j], and the largest entry of m itself. */
static double clip_bound(const double m[16], const double a[3])
{
    double b = 0;
    for (int r = 0; r < 4; ++r) {
        double sum = fabs(m[12 + r]);
        for (int j = 0; j < 3; ++j)
            sum += fabs(m[4 * j + r]) * a[j];
        if (!isfinite(sum)) /* a NaN or inf entry makes the sum NaN or inf */
            return INFINITY;
        b = fmax(b, sum);
        for (int j = 0; j < 3; ++j)
            b = fmax(b, fabs(m[4 * j + r]));
    }
    return b;
}

/* Clip coordinates are homogeneous: a world -> clip matrix scaled by any
 * k > 0 gives the same x/w, y/w, z/w and the same clipping (z <= w,
 * |x| <= guard w). The matrix is scaled by a power of two (exact in float
 * wherever nothing underflows) when its clip coordinates could pass 2^100,
 * down to 2^100: guard * w (guard <= 2^20) then stays finite, and scenes
 * below it keep their matrix bit for bit. A default camera for bounds
 * near FLT_MAX stands beyond float range, its view constants as they were
 * would be inf (a black image); scaled they are finite. */
#define GLINT_CLIP_MAX_LOG2 100

glint_result glint__view_setup(const glint_scene *s, uint32_t width, uint32_t height,
                               glint_view_setup *out)
{
    memset(out, 0, sizeof *out);
    double aspect = (double)width / height;
    glint_scene_camera cam = s->camera;
    double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1}; /* the bounds (an empty scene: a unit box) */
    if (s->nv)
        for (int i = 0; i < 3; ++i)
            lo[i] = s->bmin[i], hi[i] = s->bmax[i];
    if (!cam.present) { /* the conventions' default camera, placed in double */
        double c[3], r2 = 0;
        for (int i = 0; i < 3; ++i) {
            c[i] = (lo[i] + hi[i]) / 2;
            r2 += (hi[i] - lo[i]) * (hi[i] - lo[i]) / 4;
        }
        double r = fmax(sqrt(r2), 1e-6);
        cam.type = GLINT_CAMERA_TYPE_PERSPECTIVE;
        cam.yfov = M_PI / 4;
        double half = fmin(cam.yfov / 2, atan(tan(cam.yfov / 2) * aspect));
        double d = r / sin(half);
        memset(cam.world, 0, sizeof cam.world);
        cam.world[0] = cam.world[5] = cam.world[10] = cam.world[15] = 1;
        cam.world[12] = c[0];
        cam.world[13] = c[1];
        cam.world[14] = c[2] + d;
        cam.znear = fmax(d - r, d / 1000);
        cam.zfar = d + r;
    }
    double view[16], proj[16] = {0};
    if (!glint__mat4_invert(cam.world, view))
        return glint__fail(s->ctx, GLINT_ERROR_INVALID_SCENE, "camera transform is singular");
    double n = cam.znear, f = cam.zfar;
    if (cam.type == GLINT_CAMERA_TYPE_ORTHOGRAPHIC) {
        double ym = cam.ymag, xm = cam.ymag * aspect;
        proj[0] = 1 / xm;
        proj[5] = 1 / ym;
        proj[10] = 1 / (f - n); /* z/w = (z_view + f) / (f - n): 1 at near, 0 at far */
        proj[14] = f / (f - n);
        proj[15] = 1;
    } else {
        double t = 1 / tan(cam.yfov / 2);
        proj[0] = t / aspect;
        proj[5] = t;
        proj[11] = -1; /* w = -z_view */
        if (f > 0) {
            proj[10] = n / (f - n);
            proj[14] = n * f / (f - n);
        } else {
            proj[10] = 0; /* infinite far plane: z/w = n / depth */
            proj[14] = n;
        }
    }
    const char *which = cam.present ? "camera" : "default camera";
    double vp[16], a[3];
    glint__mat4_mul(proj, view, vp);
    for (int i = 0; i < 3; ++i)
        a[i] = fmax(fabs(lo[i]), fabs(hi[i]));
    double bound = clip_bound(vp, a);
    if (!isfinite(bound))
        return glint__fail(s->ctx, GLINT_ERROR_INVALID_SCENE,
                           "the %s's view-projection is not finite (scene bounds [%g, %g] x "
                           "[%g, %g] x [%g, %g])",
                           which, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    int e = 0;
    if (bound > 0x1p100)
        e = GLINT_CLIP_MAX_LOG2 - ilogb(bound);
    out->clip_scale_log2 = e;
    for (int i = 0; i < 16; ++i) {
        out->view_proj[i] = ldexp(vp[i], e);
        out->view.view_proj[i] = (float)out->view_proj[i];
    }
    double inv[16];
    if (glint__mat4_invert(out->view_proj, inv)) /* singular: zeros (no refraction shift) */
        for (int i = 0; i < 16; ++i)
            out->view.inv_view_proj[i] = (float)inv[i];
    for (int i = 0; i < 3; ++i) {
        out->eye[i] = cam.world[12 + i];
        out->to_viewer[i] = cam.world[8 + i];
    }
    normalize3(out->to_viewer);
    /* Lighting stays in world space: V is eye - P (local viewer) or
     * to_viewer (infinite viewer), neither touched by the clip scale. The
     * kernels read the eye only for the local viewer. */
    const bool local_viewer = !s->settings.infinite_viewer;
    for (int i = 0; i < 3; ++i) {
        float ev = (float)out->eye[i];
        out->view.eye[i] = isfinite(ev) || local_viewer ? ev : 0.0f; /* unread: infinite viewer */
        out->view.to_viewer[i] = (float)out->to_viewer[i];
        out->view.ambient[i] = s->settings.ambient[i];
    }
    if (local_viewer && !(isfinite(out->view.eye[0]) && isfinite(out->view.eye[1]) &&
                          isfinite(out->view.eye[2])))
        return glint__fail(s->ctx, GLINT_ERROR_INVALID_SCENE,
                           "the %s for scene bounds [%g, %g] x [%g, %g] x [%g, %g] stands at "
                           "(%g, %g, %g), beyond float range, and the local viewer needs the "
                           "eye in float (set a camera, or the infinite viewer)",
                           which, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], out->eye[0],
                           out->eye[1], out->eye[2]);
    /* whatever the camera: no non-finite constant reaches the kernels (a
     * black image); after the scale above this is a guard, not a path */
    for (int i = 0; i < 16; ++i)
        if (!isfinite(out->view.view_proj[i]))
            return glint__fail(s->ctx, GLINT_ERROR_INVALID_SCENE,
                               "the %s's view-projection does not fit float (element %d = %g "
                               "scaled by 2^%d; scene bounds [%g, %g] x [%g, %g] x [%g, %g])",
                               which, i, vp[i], e, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    for (int i = 0; i < 3; ++i)
        if (!isfinite(out->view.to_viewer[i]))
            return glint__fail(s->ctx, GLINT_ERROR_INVALID_SCENE,
                               "the %s's viewing direction is not finite", which);
    uint32_t m = width > height ? width : height;
    out->view.guard = (float)(2.0 * GLINT_GUARD_PIXELS / m - 1.0);
    out->view.width = width;
    out->view.height = height;
    out->view.tiles_x = (width + GLINT_TILE - 1) / GLINT_TILE;
    out->view.tiles_y = (height + GLINT_TILE - 1) / GLINT_TILE;
    out->view.interp_linear = 0;
    /* headlight: white directional light travelling along the camera's forward axis */
    out->use_headlight = s->nl == 0;
    glint_gpu_light *h = &out->headlight;
    h->type = GLINT_L_DIRECTIONAL;
    h->att = GLINT_A_NONE;
    for (int i = 0; i < 3; ++i) {
        h->p[i] = (float)out->to_viewer[i]; /* towards the light = camera +Z */
        h->axis[i] = (float)-out->to_viewer[i];
        h->color[i] = 1;
    }
    return GLINT_OK;
}

/* ------------------------------------------------------------ the device copy */

glint_result glint__view_device_create(glint_context *ctx, glint_view_device *v)
{
    GLINT_TRY(glint__device_buffer(ctx, CL_MEM_READ_WRITE, sizeof(glint_gpu_view), NULL,
                                   &v->d_view, "view constants"));
    return glint__device_buffer(ctx, CL_MEM_READ_WRITE, sizeof(glint_gpu_light8), NULL,
                                &v->d_headlight, "headlight");
}

void glint__view_device_release(glint_view_device *v)
{
    cl_mem *ms[] = {&v->d_view, &v->d_headlight};
    for (size_t i = 0; i < 2; ++i) {
        if (*ms[i])
            clReleaseMemObject(*ms[i]);
        *ms[i] = NULL;
    }
}

void glint__need_view_device(glint_device_need *n)
{
    glint__need_add(n, sizeof(glint_gpu_view), "view constants");
    glint__need_add(n, sizeof(glint_gpu_light8), "headlight");
}

glint_result glint__view_device_write(glint_context *ctx, glint_view_device *v,
                                      const glint_gpu_view *view,
                                      const glint_gpu_light8 *headlight)
{
    glint_result r = GLINT_OK;
    GLINT_CL(ctx, r,
             clEnqueueWriteBuffer(ctx->queue, v->d_view, CL_FALSE, 0, sizeof *view, view, 0, NULL,
                                  NULL),
             "clEnqueueWriteBuffer (view)");
    if (headlight)
        GLINT_CL(ctx, r,
                 clEnqueueWriteBuffer(ctx->queue, v->d_headlight, CL_FALSE, 0, sizeof *headlight,
                                      headlight, 0, NULL, NULL),
                 "clEnqueueWriteBuffer (headlight)");
cleanup:
    return r;
}

/* Corner k (bit 0: x, 1: y, 2: z from hi, else lo) of the box [lo, hi] in
 * view v's clip space, in double precision: *c its coordinates, *a the sum
 * of the magnitudes of each one's terms (the scale of the device's float
 * error there). */
static void box_corner_clip(const glint_gpu_view *v, const float lo[3], const float hi[3], int k,
                            double c[4], double a[4])
{
    const float *M = v->view_proj;
    const double p[4] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2], 1.0};
    for (int i = 0; i < 4; ++i) {
        c[i] = a[i] = 0.0;
        for (int j = 0; j < 4; ++j)
            c[i] += (double)M[4 * j + i] * p[j], a[i] += fabs((double)M[4 * j + i] * p[j]);
    }
}

/* The float margin a corner must clear a plane by: 1e-5 of the sum of the
 * magnitudes of the expression's terms. */
#define CLIP_MARGIN 1e-5

/* Each clip plane's expression (w - z: near; g w -+ x, g w -+ y: the guard
 * band) is affine in the world position, so its least value over the
 * scene's box is at a corner; every vertex lies in the box. A corner must
 * clear each plane by CLIP_MARGIN: the device evaluates the clip
 * coordinates in float (error a few ulps of that sum), and a vertex it puts
 * on the outside would be drawn by no path. */
bool glint__view_needs_no_clip(const glint_gpu_view *v, const glint_scene *s)
{
    if (!s->nv)
        return true;
    const double g = v->guard;
    for (int k = 0; k < 8; ++k) {
        double c[4], a[4];
        box_corner_clip(v, s->bmin, s->bmax, k, c, a);
        if (!(c[3] - c[2] > CLIP_MARGIN * (a[3] + a[2])))
            return false;
        for (int i = 0; i < 2; ++i)
            if (!(g * c[3] - fabs(c[i]) > CLIP_MARGIN * (g * a[3] + a[i])))
                return false;
    }
    return true;
}

/* In front of the eye (w clear of 0 by CLIP_MARGIN at every corner), the
 * box's projection lies in the bounding rectangle of its corners'. */
bool glint__view_box_tiles(const glint_gpu_view *v, const float lo[3], const float hi[3],
                           uint32_t tiles[4])
{
    tiles[0] = tiles[1] = 0, tiles[2] = v->tiles_x - 1, tiles[3] = v->tiles_y - 1;
    if (!(lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2]))
        return false;
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (int k = 0; k < 8; ++k) {
        double c[4], a[4];
        box_corner_clip(v, lo, hi, k, c, a);
        if (!(c[3] > CLIP_MARGIN * a[3])) /* at or behind the eye: no bound from the corners */
            return false;
        /* the pixel, y down (kernels/raster.cl, glint_snap_x / glint_snap_y) */
        const double x = (c[0] / c[3] * 0.5 + 0.5) * v->width;
        const double y = (0.5 - c[1] / c[3] * 0.5) * v->height;
        x0 = fmin(x0, x), x1 = fmax(x1, x), y0 = fmin(y0, y), y1 = fmax(y1, y);
    }
    if (!(x1 >= 0 && y1 >= 0 && x0 <= v->width && y0 <= v->height)) {
        tiles[0] = tiles[1] = 1, tiles[2] = tiles[3] = 0; /* none: off the image */
        return true;
    }
    /* a tile's margin for the float error of the corners' projection */
    const double t = GLINT_TILE;
    const double tx0 = fmax(floor(x0 / t) - 1, 0), ty0 = fmax(floor(y0 / t) - 1, 0);
    const double tx1 = fmin(floor(x1 / t) + 1, v->tiles_x - 1.0);
    const double ty1 = fmin(floor(y1 / t) + 1, v->tiles_y - 1.0);
    tiles[0] = (uint32_t)tx0, tiles[1] = (uint32_t)ty0, tiles[2] = (uint32_t)tx1,
    tiles[3] = (uint32_t)ty1;
    return true;
}
