/* image_ppm.c: binary PPM (P6) writer, and the argument check and file
 * open/close that all three image writers share (image_png.c, image_exr.c). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "image.h"


glint_result glint__image_args(const glint_context *ctx, const char *format, const char *path,
                               uint32_t width, uint32_t height, const void *pixels)
{
    if (!path || !path[0])
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "%s writer: path is NULL or empty",
                           format);
    if (!pixels)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "%s writer: pixel data for '%s' is NULL", format, path);
    if (width == 0 || height == 0)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "%s writer: image size %ux%u for '%s' is empty", format, width,
                           height, path);
    /* The largest pixel is 3 floats; the writers index the whole image with size_t. */
    if ((uint64_t)width * height > SIZE_MAX / (3 * sizeof(float)))
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE, "%s writer: image size %ux%u is too large",
                           format, width, height);
    return GLINT_OK;
}

glint_result glint__image_open(const glint_context *ctx, const char *format, const char *path,
                               FILE **out)
{
    *out = fopen(path, "wb");
    if (!*out)
        return glint__fail(ctx, GLINT_ERROR_IO, "cannot open %s file '%s' for writing: %s", format,
                           path, strerror(errno));
    return GLINT_OK;
}

/* Closes f (r is the writer's result so far) and returns the final result.
 * A failed write removes what it wrote, so that no truncated image is left
 * looking like output, but only a regular file: never a device such as
 * /dev/full or /dev/stdout. */
glint_result glint__image_close(const glint_context *ctx, const char *format, const char *path,
                                FILE *f, glint_result r)
{
    struct stat st;
    bool regular = fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode);
    /* fclose flushes the stdio buffer: a full disk often shows only here. */
    if (fclose(f) != 0 && r == GLINT_OK)
        r = glint__fail(ctx, GLINT_ERROR_IO, "cannot write %s file '%s': %s", format, path,
                        strerror(errno));
    if (r != GLINT_OK && regular)
        remove(path);
    return r;
}

glint_result glint_ppm_write(glint_context *ctx, const char *path, uint32_t width,
                             uint32_t height, const uint8_t *rgb)
{
    GLINT_TRY(glint__image_args(ctx, "PPM", path, width, height, rgb));
    FILE *f;
    GLINT_TRY(glint__image_open(ctx, "PPM", path, &f));

    glint_result r = GLINT_OK;
    if (fprintf(f, "P6\n%u %u\n255\n", width, height) < 0 ||
        fwrite(rgb, (size_t)width * 3, height, f) != height)
        r = glint__fail(ctx, GLINT_ERROR_IO, "cannot write PPM file '%s': short write (%s)", path,
                        strerror(errno));
    return glint__image_close(ctx, "PPM", path, f, r);
}
