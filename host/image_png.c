/* image_png.c: 8-bit RGB PNG writer (libpng). */
#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <zlib.h>
#include <string.h>

#include "internal.h"


/* libpng reports errors by calling on_png_error, which must not return: it
 * records the message here and longjmps back to encode_png's setjmp. This
 * state lives in the caller of encode_png, so it stays well defined across
 * the longjmp (C11 7.13.2.1: only the locals of the function that called
 * setjmp, changed after it, are indeterminate unless volatile). */
typedef struct writer_state {
    const glint_context *ctx;
    const char *path;
    FILE *file;
    char message[256];
} writer_state;

static void on_png_error(png_structp png, png_const_charp message)
{
    writer_state *st = png_get_error_ptr(png);
    snprintf(st->message, sizeof st->message, "%s", message);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp message)
{
    writer_state *st = png_get_error_ptr(png);
    glint__warn(st->ctx, "PNG file '%s': %s", st->path, message);
}

/* libpng's own writer says only "Write Error"; this one keeps errno's reason. */
static void on_png_write(png_structp png, png_bytep data, size_t size)
{
    writer_state *st = png_get_io_ptr(png);
    if (fwrite(data, 1, size, st->file) != size) {
        char reason[128];
        snprintf(reason, sizeof reason, "short write (%s)", strerror(errno));
        png_error(png, reason);
    }
}

static void on_png_flush(png_structp png)
{
    writer_state *st = png_get_io_ptr(png);
    if (fflush(st->file) != 0) {
        char reason[128];
        snprintf(reason, sizeof reason, "flush failed (%s)", strerror(errno));
        png_error(png, reason);
    }
}

static glint_result encode_png(writer_state *st, uint32_t width, uint32_t height,
                               const uint8_t *rgb, glint_png_compression compression)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, st, on_png_error,
                                              on_png_warning);
    if (!png)
        return glint__fail(st->ctx, GLINT_ERROR_OUT_OF_MEMORY,
                           "cannot write PNG file '%s': libpng initialization failed", st->path);
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return glint__fail(st->ctx, GLINT_ERROR_OUT_OF_MEMORY,
                           "cannot write PNG file '%s': out of memory", st->path);
    }
    /* png and info are not changed after this point, so they need no volatile. */
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return glint__fail(st->ctx, GLINT_ERROR_IO, "cannot write PNG file '%s': %s", st->path,
                           st->message);
    }

    png_set_write_fn(png, st, on_png_write, on_png_flush);
    /* The default limits (1e6 pixels a side) guard readers; our own frames
     * may use the whole range the format allows. */
    png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (compression == GLINT_PNG_FAST) {
        /* rendered images are smooth along rows: "sub" leaves runs of small
         * differences that run-length matching finds (1080p demo: 44 ms,
         * 0.51 MB, against 380 ms, 0.41 MB for libpng's defaults) */
        png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
        png_set_compression_strategy(png, Z_RLE);
        png_set_compression_level(png, 1);
    } else if (compression == GLINT_PNG_SMALL) {
        png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
        png_set_compression_level(png, 9);
    }
    /* No tIME or text chunks: the same pixels always give the same bytes. */
    png_write_info(png, info);
    for (uint32_t y = 0; y < height; y++)
        png_write_row(png, rgb + (size_t)y * width * 3);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return GLINT_OK;
}

glint_result glint_write_png(glint_context *ctx, const char *path, uint32_t width,
                             uint32_t height, const uint8_t *rgb)
{
    return glint_write_png_compressed(ctx, path, width, height, rgb, GLINT_PNG_FAST);
}

glint_result glint_write_png_compressed(glint_context *ctx, const char *path, uint32_t width,
                                        uint32_t height, const uint8_t *rgb,
                                        glint_png_compression compression)
{
    GLINT_TRY(glint__image_args(ctx, "PNG", path, width, height, rgb));
    if ((unsigned)compression > GLINT_PNG_SMALL)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "PNG writer: unknown compression %d", (int)compression);
    if (width > PNG_UINT_31_MAX || height > PNG_UINT_31_MAX)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "PNG writer: image size %ux%u exceeds the format's limit", width,
                           height);
    writer_state st = {.ctx = ctx, .path = path};
    GLINT_TRY(glint__image_open(ctx, "PNG", path, &st.file));
    glint_result r = encode_png(&st, width, height, rgb, compression);
    return glint__image_close(ctx, "PNG", path, st.file, r);
}
