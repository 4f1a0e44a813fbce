/* image.h: what the image file writers share (image_ppm.c), and the EXR
 * reader's memory entry (image_exr.c). */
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
/* The most pixels an EXR input may declare (16384^2: 3 GiB as float RGB),
 * and GLINT_FRAME_MAX_SIDE a side. */
#define GLINT_EXR_MAX_PIXELS (1ull << 28)
/* glint_exr_read of an EXR in memory (label names it in messages): the EXR
 * fuzz target's entry (tests/fuzz/fuzz_exr.c). */
glint_result glint__exr_read_memory(glint_context *ctx, const void *data, size_t size,
                                    const char *label, uint32_t *width, uint32_t *height,
                                    float **rgb);

#ifdef __cplusplus
}
#endif
#endif
