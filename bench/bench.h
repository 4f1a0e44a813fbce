/* bench.h: what the bench's two files share.
 *   glint_bench.c  suites, timing, the peer side by side, records, summary
 *   accuracy.c     the float64 per-pixel truth of a scene and the error metrics
 * Links build/libglint.a and reaches internal headers (the scene's flattened
 * geometry, the view setup) and tests/reference.c (the model in float64). */
#ifndef GLINT_BENCH_H
#define GLINT_BENCH_H
#include <stddef.h>
#include <stdint.h>

#include "../host/render.h"

/* Messages: "glint-bench: error: ..." on stderr. bench_fail returns -1. */
int bench_fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void bench_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* The scene as analytic surfaces, read off its meshes: each connected mesh
 * component is a plane (one normal; the region is the convex hull of its
 * vertices, checked against the triangles' area) or a sphere (vertices at
 * centre + r * normal). Anything else has no analytic truth. */
typedef struct bench_truth bench_truth;

/* Fits the scene seen at width x height. On failure says why and returns -1. */
int bench_truth_fit(glint_scene *s, uint32_t width, uint32_t height, bench_truth **out);
/* Same surfaces, materials, lights, settings and camera: one image serves both. */
int bench_truth_same(const bench_truth *a, const bench_truth *b);
void bench_truth_free(bench_truth *t);

/* The reference image: for each pixel centre, the nearest analytic surface,
 * lit by ref_point (float64) with the true normal; pixels whose corners and
 * centre see different surfaces (silhouettes) are the mean of 4x4 samples,
 * each clamped to [0, 1], in linear light. Encoded as glint encodes (exact
 * sRGB, 8 bits). */
typedef struct bench_reference {
    uint32_t width, height;
    uint8_t *rgb;        /* width * height * 3 */
    uint8_t *edge;       /* width * height: 1 where supersampled */
    uint32_t planes, spheres;
    double ms;           /* time it took */
} bench_reference;

int bench_reference_render(const bench_truth *t, glint_scene *s, bench_reference *out);
void bench_reference_free(bench_reference *r);

/* Error of an encoded image against the reference, in 8-bit steps, over
 * every channel: over all pixels (background included), and over the pixels
 * away from silhouettes (not supersampled), where what is left is shading
 * and tessellation error rather than the aliasing of point sampling. */
typedef struct bench_error_part {
    double psnr_db;      /* INFINITY when identical */
    double rmse_steps;
    uint32_t max_steps;  /* largest channel difference */
    double over1, over8; /* share of the pixels whose largest channel error is > 1, > 8 steps */
} bench_error_part;

typedef struct bench_error {
    bench_error_part all, interior;
    double edge_share; /* share of pixels supersampled */
} bench_error;

void bench_error_measure(const bench_reference *ref, const uint8_t *rgb, bench_error *out);

#endif
