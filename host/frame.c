/* frame.c: the render target (device images, host copies read back on
 * demand) and writing it to a file by extension. */
#include <string.h>
#include <strings.h>

#include "internal.h"

static void release_mem(cl_mem *m)
{
    if (*m)
        clReleaseMemObject(*m);
    *m = NULL;
}

static glint_result device_buffer(glint_context *ctx, size_t size, cl_mem *out, const char *what)
{
    return glint__device_buffer(ctx, CL_MEM_READ_WRITE, size, NULL, out, what);
}

glint_result glint_frame_create(glint_context *ctx, const glint_frame_desc *desc, glint_frame **out)
{
    if (!ctx || !out)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "glint_frame_create: NULL argument");
    *out = NULL;
    uint32_t w = desc && desc->width ? desc->width : 1920;
    uint32_t h = desc && desc->height ? desc->height : 1080;
    /* memory first: an absurd size is told how much it would need */
    glint_device_need need = {0};
    glint__need_frame(&need, w, h, glint__mul_sat((uint64_t)w * h, 3));
    char subject[64];
    snprintf(subject, sizeof subject, "a %u x %u frame", w, h);
    GLINT_TRY(glint__need_check(ctx, &need, subject));
    if (w > GLINT_FRAME_MAX_SIDE || h > GLINT_FRAME_MAX_SIDE)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "a %u x %u frame exceeds the largest side, %u (triangle boxes pack "
                           "pixel coordinates in 15 bits)",
                           w, h, GLINT_FRAME_MAX_SIDE);
    size_t px = (size_t)w * h;
    glint_frame *f = glint__calloc(ctx, 1, sizeof *f);
    if (!f)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (frame)");
    f->ctx = ctx;
    f->width = w;
    f->height = h;
    f->tiles_x = (w + GLINT_TILE - 1) / GLINT_TILE;
    f->tiles_y = (h + GLINT_TILE - 1) / GLINT_TILE;
    glint_result r = GLINT_OK;
    GLINT_CHECK(r, device_buffer(ctx, sizeof(glint_gpu_view), &f->d_view, "view constants"));
    GLINT_CHECK(r, device_buffer(ctx, px * 3 * sizeof(float), &f->d_color, "the colour image"));
    GLINT_CHECK(r, device_buffer(ctx, px * sizeof(float), &f->d_depth, "the depth image"));
    GLINT_CHECK(r, device_buffer(ctx, px * 3, &f->d_rgb8, "the 8-bit image"));
    f->rgb8_bytes = px * 3; /* the post stage grows it for halftone output */
    GLINT_CHECK(r, device_buffer(ctx, sizeof(glint_gpu_light8),
                                 &f->d_headlight, "headlight"));
    GLINT_CHECK(r, device_buffer(ctx, (size_t)f->tiles_x * f->tiles_y, &f->d_tiles,
                                 "the tile flags"));
    *out = f;
    return GLINT_OK;
cleanup:
    glint_frame_destroy(f);
    return r;
}

void glint_frame_destroy(glint_frame *f)
{
    if (!f)
        return;
    cl_mem *ms[] = {&f->d_view,  &f->d_vout, &f->d_tri,       &f->d_chunks, &f->d_color,
                    &f->d_depth, &f->d_rgb8, &f->d_headlight, &f->d_tiles};
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; ++i)
        release_mem(ms[i]);
    glint__free(f->ctx, f->h_linear);
    glint__free(f->ctx, f->h_depth);
    glint__free(f->ctx, f->h_rgb8);
    glint__post_release(f);
    glint__free(f->ctx, f);
}

void glint__need_frame(glint_device_need *n, uint32_t w, uint32_t h, uint64_t rgb8_bytes)
{
    const uint64_t px = (uint64_t)w * h;
    glint__need_add(n, sizeof(glint_gpu_view), "view constants");
    glint__need_add(n, glint__mul_sat(px, 3 * sizeof(float)), "the colour image");
    glint__need_add(n, glint__mul_sat(px, sizeof(float)), "the depth image");
    glint__need_add(n, rgb8_bytes, "the 8-bit image");
    glint__need_add(n, sizeof(glint_gpu_light8), "headlight");
    const uint64_t tiles = (uint64_t)((w + GLINT_TILE - 1) / GLINT_TILE) *
                           ((h + GLINT_TILE - 1) / GLINT_TILE);
    glint__need_add(n, tiles, "the tile flags");
}

static uint64_t chunk_bytes(uint32_t nchunks)
{
    return ((uint64_t)nchunks + (nchunks + GLINT_GROUP - 1) / GLINT_GROUP + 1) * 2 * 4;
}

void glint__need_frame_scene(glint_device_need *n, uint32_t vstride, uint32_t tstride,
                             uint32_t nchunks)
{
    glint__need_add(n, (uint64_t)vstride * GLINT_VOUT_FIELDS * sizeof(float),
                    "vertex stage output");
    glint__need_add(n, (uint64_t)tstride * GLINT_T_FIELDS * 4, "triangle setup records");
    glint__need_add(n, chunk_bytes(nchunks), "chunk bounds");
}

/* Grows a scene-size buffer to at least size bytes. */
static glint_result grow(glint_frame *f, cl_mem *m, size_t *have, size_t size, const char *what)
{
    if (*m && *have >= size)
        return GLINT_OK;
    release_mem(m);
    *have = 0;
    GLINT_TRY(device_buffer(f->ctx, size, m, what));
    *have = size;
    return GLINT_OK;
}

glint_result glint__frame_reserve(glint_frame *f, uint32_t vstride, uint32_t tstride,
                                  uint32_t nchunks)
{
    GLINT_TRY(grow(f, &f->d_vout, &f->vout_bytes,
                   (size_t)vstride * GLINT_VOUT_FIELDS * sizeof(float), "vertex stage output"));
    GLINT_TRY(grow(f, &f->d_tri, &f->tri_bytes, (size_t)tstride * GLINT_T_FIELDS * 4,
                   "triangle setup records"));
    return grow(f, &f->d_chunks, &f->chunk_bytes, chunk_bytes(nchunks), "chunk bounds");
}

static glint_result read(glint_frame *f, cl_mem m, size_t bytes, void *dst)
{
    cl_int err = clEnqueueReadBuffer(f->ctx->queue, m, CL_TRUE, 0, bytes, dst, 0, NULL, NULL);
    return err == CL_SUCCESS ? GLINT_OK : glint__fail_cl(f->ctx, err, "clEnqueueReadBuffer");
}

/* Rows y0.. of plane c (0..2: colour R, G, B; 3: depth) of the device
 * images, columns x0..x0 + w - 1, into out (w x h floats). */
static glint_result read_rect(glint_frame *f, uint32_t c, uint32_t x0, uint32_t y0, uint32_t w,
                              uint32_t h, float *out)
{
    const size_t origin[3] = {(size_t)x0 * 4, (size_t)(c < 3 ? c : 0) * f->height + y0, 0};
    const size_t host[3] = {0, 0, 0}, region[3] = {(size_t)w * 4, h, 1};
    cl_int err = clEnqueueReadBufferRect(f->ctx->queue, c < 3 ? f->d_color : f->d_depth, CL_TRUE,
                                         origin, host, region, (size_t)f->width * 4, 0,
                                         (size_t)w * 4, 0, out, 0, NULL, NULL);
    return err == CL_SUCCESS ? GLINT_OK : glint__fail_cl(f->ctx, err, "clEnqueueReadBufferRect");
}

glint_result glint__frame_region(glint_frame *f, uint32_t c, uint32_t x0, uint32_t y0, uint32_t w,
                                 uint32_t h, float *out)
{
    glint_context *ctx = f->ctx;
    if (c > 3 || x0 > f->width || w > f->width - x0 || y0 > f->height || h > f->height - y0)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "frame region out of range");
    if (w == 0 || h == 0)
        return GLINT_OK;
    GLINT_TRY(read_rect(f, c, x0, y0, w, h, out));
    if (!f->fused)
        return GLINT_OK;
    /* a fused render: the background is where the tile was not drawn, or
     * the depth is 0 (host/render.c, kernels/raster.cl) */
    const size_t nt = (size_t)f->tiles_x * f->tiles_y;
    const size_t px = (size_t)w * h;
    glint_result r = GLINT_OK;
    uint8_t *drawn = glint__alloc(ctx, nt);
    float *depth = c < 3 ? glint__alloc(ctx, px * sizeof(float)) : out;
    if (!drawn || !depth) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
        goto cleanup;
    }
    GLINT_CL(ctx, r,
             clEnqueueReadBuffer(ctx->queue, f->d_tiles, CL_TRUE, 0, nt, drawn, 0, NULL, NULL),
             "clEnqueueReadBuffer (tile flags)");
    if (c < 3)
        GLINT_CHECK(r, read_rect(f, 3, x0, y0, w, h, depth));
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const size_t i = (size_t)y * w + x;
            const size_t t = (size_t)((y0 + y) / GLINT_TILE) * f->tiles_x + (x0 + x) / GLINT_TILE;
            if (!drawn[t] || depth[i] == 0.0f)
                out[i] = 0.0f;
        }
cleanup:
    glint__free(ctx, drawn);
    if (depth != out)
        glint__free(ctx, depth);
    return r;
}

glint_result glint_frame_image(glint_frame *f, glint_image_kind kind, glint_image *out)
{
    if (!f || !out)
        return glint__fail(f ? f->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_frame_image: NULL argument");
    if (!f->rendered)
        return glint__fail(f->ctx, GLINT_ERROR_NOT_READY, "frame read before any render");
    glint_context *ctx = f->ctx;
    size_t px = (size_t)f->width * f->height;
    memset(out, 0, sizeof *out);
    out->width = f->width;
    out->height = f->height;
    switch (kind) {
    case GLINT_IMAGE_RGB8: { /* the post stage's size: halftone output is larger */
        size_t bytes = (size_t)f->post.out_width * f->post.out_height * 3;
        out->width = f->post.out_width;
        out->height = f->post.out_height;
        if (f->h_rgb8 && f->h_rgb8_bytes != bytes) {
            glint__free(ctx, f->h_rgb8);
            f->h_rgb8 = NULL;
        }
        if (!f->h_rgb8 && !(f->h_rgb8 = glint__alloc(ctx, bytes)))
            return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
        f->h_rgb8_bytes = bytes;
        if (!f->have_rgb)
            GLINT_TRY(read(f, f->d_rgb8, bytes, f->h_rgb8));
        f->have_rgb = true;
        out->channels = 3;
        out->bytes_per_channel = 1;
        out->data = f->h_rgb8;
        break;
    }
    case GLINT_IMAGE_RGB_LINEAR:
        if (!f->h_linear && !(f->h_linear = glint__alloc(ctx, px * 3 * sizeof(float))))
            return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
        if (!f->have_linear) {
            float *plane = glint__alloc(ctx, px * sizeof(float));
            if (!plane)
                return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
            glint_result r = GLINT_OK;
            for (uint32_t c = 0; c < 3 && r == GLINT_OK; ++c) {
                r = glint__frame_region(f, c, 0, 0, f->width, f->height, plane);
                for (size_t i = 0; r == GLINT_OK && i < px; ++i)
                    f->h_linear[3 * i + c] = plane[i];
            }
            glint__free(ctx, plane);
            GLINT_TRY(r);
        }
        f->have_linear = true;
        out->channels = 3;
        out->bytes_per_channel = 4;
        out->data = f->h_linear;
        break;
    case GLINT_IMAGE_DEPTH:
        if (!f->h_depth && !(f->h_depth = glint__alloc(ctx, px * sizeof(float))))
            return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
        if (!f->have_depth)
            GLINT_TRY(glint__frame_region(f, 3, 0, 0, f->width, f->height, f->h_depth));
        f->have_depth = true;
        out->channels = 1;
        out->bytes_per_channel = 4;
        out->data = f->h_depth;
        break;
    default:
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown image kind %d", (int)kind);
    }
    return GLINT_OK;
}

static bool has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && !strcasecmp(path + n - e, ext);
}

glint_result glint_frame_write(glint_frame *f, const char *path)
{
    if (!f || !path)
        return glint__fail(f ? f->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_frame_write: NULL argument");
    glint_image im;
    if (has_ext(path, ".exr")) {
        GLINT_TRY(glint_frame_image(f, GLINT_IMAGE_RGB_LINEAR, &im));
        return glint_write_exr(f->ctx, path, im.width, im.height, im.data, GLINT_EXR_HALF);
    }
    bool png = has_ext(path, ".png");
    if (!png && !has_ext(path, ".ppm"))
        return glint__fail(f->ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "%s: unknown image type (use .png, .ppm or .exr)", path);
    GLINT_TRY(glint_frame_image(f, GLINT_IMAGE_RGB8, &im));
    return png ? glint_write_png(f->ctx, path, im.width, im.height, im.data)
               : glint_write_ppm(f->ctx, path, im.width, im.height, im.data);
}
