/* image.h: what the image file writers share (image_ppm.c). */
#ifndef GLINT_IMAGE_H
#define GLINT_IMAGE_H
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Shared by the writers: argument check (format names the file type in
 * messages), fopen with the errno text, and a close that checks fclose and
 * removes a partial regular file after any failure (r != GLINT_OK). */
glint_result glint__image_args(const glint_context *ctx, const char *format, const char *path,
                               uint32_t width, uint32_t height, const void *pixels);
glint_result glint__image_open(const glint_context *ctx, const char *format, const char *path,
                               FILE **out);
glint_result glint__image_close(const glint_context *ctx, const char *format, const char *path,
                                FILE *f, glint_result r);

#ifdef __cplusplus
}
#endif
#endif
