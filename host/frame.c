/* frame.c: the render target (the stages' buffers, host copies read back
 * on demand) and writing it to a file by extension. */
#include <string.h>
#include <strings.h>

#include "frame.h"

glint_result glint_frame_create(glint_context *ctx, const glint_frame_desc *desc, glint_frame **out)
{
    if (!ctx || !out)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "glint_frame_create: NULL argument");
    *out = NULL;
    glint_frame_desc d = GLINT_FRAME_DESC_INIT;
    if (desc)
        GLINT_TRY(GLINT_STRUCT_IN(ctx, desc, &d));
    uint32_t w = d.width ? d.width : 1920;
    uint32_t h = d.height ? d.height : 1080;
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
    glint_frame *f = glint__calloc(ctx, 1, sizeof *f);
    if (!f)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (frame)");
    f->ctx = ctx;
    f->width = w;
    f->height = h;
    glint_result r = GLINT_OK;
    GLINT_CHECK(r, glint__view_device_create(ctx, &f->view));
    GLINT_CHECK(r, glint__planes_create(ctx, w, h, &f->planes));
    GLINT_CHECK(r, glint__post_create(ctx, w, h, &f->post));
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
    glint__view_device_release(&f->view);
    glint__vertex_out_release(&f->vout);
    glint__bins_release(&f->bins);
    glint__planes_release(&f->planes);
    glint__shadow_release(f->ctx, &f->shadows);
    glint__post_release(f->ctx, &f->post);
    glint__free(f->ctx, f->h_linear);
    glint__free(f->ctx, f->h_depth);
    glint__free(f->ctx, f->h_rgb8);
    glint__free(f->ctx, f);
}

void glint__need_frame(glint_device_need *n, uint32_t w, uint32_t h, uint64_t rgb8_bytes)
{
    glint__need_view_device(n);
    glint__need_planes(n, w, h);
    glint__need_add(n, rgb8_bytes, "the 8-bit image");
}

static glint_result read(glint_frame *f, cl_mem m, size_t bytes, void *dst)
{
    cl_int err = clEnqueueReadBuffer(f->ctx->queue, m, CL_TRUE, 0, bytes, dst, 0, NULL, NULL);
    return err == CL_SUCCESS ? GLINT_OK : glint__fail_cl(f->ctx, err, "clEnqueueReadBuffer");
}

static glint_result frame_image(glint_frame *f, glint_image_kind kind, glint_image *out);

glint_result glint_frame_get_image(glint_frame *f, glint_image_kind kind, glint_image *caller)
{
    if (!f || !caller)
        return glint__fail(f ? f->ctx : NULL, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_frame_get_image: NULL argument");
    glint_image im = GLINT_IMAGE_INIT;
    GLINT_TRY(frame_image(f, kind, &im));
    return GLINT_STRUCT_OUT(f->ctx, &im, caller);
}

static glint_result frame_image(glint_frame *f, glint_image_kind kind, glint_image *out)
{
    if (!f->rendered)
        return glint__fail(f->ctx, GLINT_ERROR_NOT_READY, "frame read before any render");
    glint_context *ctx = f->ctx;
    size_t px = (size_t)f->width * f->height;
    out->width = f->width;
    out->height = f->height;
    switch (kind) {
    case GLINT_IMAGE_KIND_RGB8: { /* the post stage's size: halftone output is larger */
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
            GLINT_TRY(read(f, f->post.d_rgb8, bytes, f->h_rgb8));
        f->have_rgb = true;
        out->channels = 3;
        out->bytes_per_channel = 1;
        out->data = f->h_rgb8;
        break;
    }
    case GLINT_IMAGE_KIND_RGB_LINEAR:
        if (!f->h_linear && !(f->h_linear = glint__alloc(ctx, px * 3 * sizeof(float))))
            return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
        if (!f->have_linear) {
            float *plane = glint__alloc(ctx, px * sizeof(float));
            if (!plane)
                return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
            glint_result r = GLINT_OK;
            for (uint32_t c = 0; c < 3 && r == GLINT_OK; ++c) {
                r = glint__planes_region(ctx, &f->planes, c, 0, 0, f->width, f->height, plane);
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
    case GLINT_IMAGE_KIND_DEPTH:
        if (!f->h_depth && !(f->h_depth = glint__alloc(ctx, px * sizeof(float))))
            return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
        if (!f->have_depth)
            GLINT_TRY(glint__planes_region(ctx, &f->planes, 3, 0, 0, f->width, f->height, f->h_depth));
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
    glint_image im = GLINT_IMAGE_INIT;
    if (has_ext(path, ".exr")) {
        GLINT_TRY(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im));
        return glint_exr_write(f->ctx, path, im.width, im.height, im.data, GLINT_EXR_TYPE_HALF);
    }
    bool png = has_ext(path, ".png");
    if (!png && !has_ext(path, ".ppm"))
        return glint__fail(f->ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "%s: unknown image type (use .png, .ppm or .exr)", path);
    GLINT_TRY(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im));
    return png ? glint_png_write(f->ctx, path, im.width, im.height, im.data)
               : glint_ppm_write(f->ctx, path, im.width, im.height, im.data);
}
