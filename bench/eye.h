/* eye.h: the eye-filtered error of the post stage's output against its
 * continuous input, in linear light. Shared by glint-bench (the dither
 * chart) and bench-dither (its quality table); tests/test_eye.c checks it
 * against hand-computed values. docs/bench.md ("Dither") explains the model.
 *
 * The eye is a Gaussian low-pass of the displayed light, sigma
 * BENCH_EYE_SIGMA_PX = 1.5 pixels. A Gaussian of sigma s degrees passes
 * exp(-2 pi^2 s^2 f^2) of f cycles per degree: one half at f = 0.187 / s.
 * Put that half at 20 cycles per degree, where the eye's achromatic
 * contrast sensitivity (Mannos-Sakrison) has fallen to half its peak on
 * the high side, and 1.5 pixels is the eye at 160 pixels per degree: FLIP's
 * 0.7 m wide 3840-pixel display seen from 1.7 m (at FLIP's own 67 pixels
 * per degree, 0.7 m away, the same eye is 0.62 pixels). What is left after
 * it is the error seen as wrong tone or visible texture; dither noise above
 * the cut is what the eye averages away. */
#ifndef GLINT_BENCH_EYE_H
#define GLINT_BENCH_EYE_H
#include <stdint.h>

#include "../host/post.h"

#define BENCH_EYE_SIGMA_PX 1.5

/* Separable Gaussian blur of an nc-channel interleaved w x h image in place:
 * weights exp(-i^2 / (2 sigma^2)) for |i| <= ceil(3 sigma), normalized to
 * sum 1, edges clamped (the edge pixel repeats). Returns -1 when out of
 * memory, else 0. */
int bench_eye_blur(float *img, uint32_t w, uint32_t h, uint32_t nc, double sigma);

/* Errors of shown against want (both linear light in units of the display's
 * maximum, so the peak is 1), over every value.
 * PSNR = 20 log10(1 / RMS), INFINITY when they are equal. */
typedef struct bench_eye_error {
    double mean;                 /* mean of shown - want: the tone bias */
    double rms, psnr_db;         /* unfiltered */
    double eye_rms, eye_psnr_db; /* after the eye's blur of both */
} bench_eye_error;

/* Measures and then blurs both images in place by sigma (pixels). */
int bench_eye_compare(float *shown, float *want, uint32_t w, uint32_t h, uint32_t nc,
                      double sigma, bench_eye_error *out);

/* The post stage's output against its input. out: the RGB8 image p makes of
 * a w x h input (n times larger under halftone n); planes: that input, as R,
 * G, B float planes of w x h (linear, as glint renders it). The shown light
 * of a stored byte q is D(q / 255) (the transfer's inverse, float64); the
 * wanted light is the value the transfer sees, sat(u * scale) (grey: of the
 * luminance). Each input pixel stands for its n x n output pixels, and the
 * eye's sigma is sigma x n output pixels: the halftone is printed at n times
 * the dot density, the picture keeps its size. Returns -1 when out of memory. */
int bench_eye_post(const glint_post_params *p, const uint8_t *out, uint32_t w, uint32_t h,
                   const float *planes, double sigma, bench_eye_error *err);

#endif
