/* reference.h: float64 CPU reference of the illumination model and of
 * Gouraud interpolation, written from docs (scene conventions), not from the
 * kernels, for the tests and the bench (bench/accuracy.c). */
#ifndef GLINT_TEST_REFERENCE_H
#define GLINT_TEST_REFERENCE_H
#include "../host/camera.h"

typedef struct ref_material {
    double ka[3], kd[3], ks[3], ns;
    int fresnel;
} ref_material;

typedef struct ref_stats {
    double magnitude[3]; /* sum of |terms|: the scale of the float rounding error */
    double max_ns;       /* highest exponent met in an active specular term */
    /* terms of lights at the terminator (|N.L| < 1e-6, below the float32
     * rounding of N.L): float32 may count them or not, so a comparison
     * allows their size (the specular term jumps there); plus, on a smooth
     * spot's ramp, the term times the ramp's amplification of two float32
     * ulps of the cone cosine (2 scale 2^-22 / t) */
    double ambiguous[3];
} ref_stats;

/* Intensity at point P with normal N (not renormalized), viewer direction V
 * (unit). phong: V.R specular; else Blinn. lights as the scene stores them. */
void ref_shade(const double P[3], const double N[3], const double V[3], const ref_material *m,
               const glint_gpu_light *lights, uint32_t nl, const double Ia[3], int phong,
               double out[3], ref_stats *stats);

/* The reference intensity at world point P with normal N (not renormalized)
 * of a surface with material mat and diffuse colour kd (kd x COLOR_0), under
 * the scene's lights (or the headlight), ambient, specular model and viewer,
 * with the camera of the view setup. The bench's per-pixel truth uses it. */
void ref_point(const glint_scene *s, const glint_view_setup *vs, const double P[3],
               const double N[3], uint32_t mat, const double kd[3], double out[3],
               ref_stats *stats);

/* The reference intensity of scene vertex i (front side, or back with the
 * flipped normal), with the camera of the view setup. */
void ref_vertex(const glint_scene *s, const glint_view_setup *vs, uint32_t i, int back,
                double out[3], ref_stats *stats);

/* Clip-space position of vertex i, in float64. */
void ref_clip(const glint_view_setup *vs, const glint_scene *s, uint32_t i, double clip[4]);

/* Perspective-correct (or screen-linear) interpolation of per-vertex values
 * c[3][3] at pixel centre (px, py) of a width x height image, for a triangle
 * with clip positions clip[3][4]. Returns 0 when the centre is outside the
 * triangle (by more than eps in barycentric terms) or it is degenerate. */
int ref_interp(const double clip[3][4], const double c[3][3], double px, double py,
               uint32_t width, uint32_t height, int linear, double eps, double out[3]);

/* Per-pixel reference renderer: clip coordinates of every vertex and the
 * screen box of every triangle, computed once per image. */
typedef struct ref_frame {
    const glint_scene *s;
    const glint_view_setup *vs;
    uint32_t width, height;
    double *clip;  /* 4 per vertex */
    float *box;    /* x0 y0 x1 y1 per triangle (pixels; empty when behind the eye) */
} ref_frame;

void ref_frame_init(ref_frame *rf, const glint_scene *s, const glint_view_setup *vs,
                    uint32_t width, uint32_t height);
void ref_frame_free(ref_frame *rf);

/* The reference at the centre of pixel (x, y): the nearest triangle
 * (largest reversed-Z depth), its perspective-correct position, normal
 * (renormalized) and kd, lit by ref_shade in float64. Returns 0 for the
 * background; *margin gets the smallest barycentric of the hit (how far
 * from an edge), *tri the triangle. */
int ref_pixel(const ref_frame *rf, uint32_t x, uint32_t y, double out[3], double *margin,
              uint32_t *tri);

/* The frosted glass's pyramid of an image (scene conventions,
 * "Transparency"): level 0 the image (3 doubles a pixel, copied), each
 * level above the 2x2 box average of the one below (at an odd edge, of the
 * texels that exist), down to 1 x 1; read at a level-0 position (x, y)
 * (pixel units), linearly between levels and bilinearly within one (clamped
 * to the edges). */
typedef struct ref_pyramid {
    int levels; /* above level 0 */
    double *lv[40];
    uint32_t w[40], h[40];
} ref_pyramid;
void ref_pyramid_build(ref_pyramid *py, const double *img, uint32_t w, uint32_t h);
void ref_pyramid_read(const ref_pyramid *py, double lod, double x, double y, double out[3]);
void ref_pyramid_free(ref_pyramid *py);

/* The scene conventions' transparency ("Transparency") at every pixel
 * centre of the frame, in float64, into out (3 linear values a pixel): every
 * fragment at the centre, the nearest opaque one I_0 (black where none),
 * the transmissive ones in front of it sorted nearest first (equal depths:
 * scene order), composited I = sum_j (prod_{i<j} kt_i) (1 - kt_j) I_j +
 * (prod kt_i) I_0. per_pixel: each fragment lit at the pixel (else its
 * vertices' reference intensities interpolated: Gouraud). refract: I_0
 * shifted by the refraction rule; frost where the nearest layer's material
 * asks (the pyramid of the reference's own I_0 image). margin: per pixel,
 * the smallest barycentric of the fragments it uses (near 0: a silhouette
 * or a triangle edge, where the winner may legitimately differ), 0 where a
 * transmissive fragment lies within float rounding of the opaque depth, -1
 * where there is no fragment (the background). */
void ref_glass_image(const ref_frame *rf, int per_pixel, int refract, double *out, double *margin);

/* The nearest opaque surface at the centre of pixel (x, y): its world
 * point P, unit normal N (interpolated), triangle and smallest barycentric.
 * 0 where there is none. */
int ref_surface(const ref_frame *rf, uint32_t x, uint32_t y, double P[3], double N[3],
                uint32_t *tri, double *margin);
/* The scene conventions' shadow truth ("Shadows"): is P lit by light l,
 * i.e. does the segment from P to the light (a directional light: the ray
 * towards it) meet no opaque triangle but skip (P's own)? float64. */
int ref_lit(const glint_scene *s, const glint_gpu_light *l, const double P[3], uint32_t skip);

/* sRGB encode of a linear value, float64, clamped, rounded half up to 8 bits */
uint8_t ref_srgb8(double x);
/* The largest of the three channels' distances, in 8-bit steps, between
 * an RGB8 pixel and the sRGB encode of a linear reference (ref_srgb8). */
int ref_step_error(const uint8_t rgb[3], const double lin[3]);

/* Coverage by the fill rule of docs/pipeline.md: does the triangle with
 * screen vertices (x[k], y[k]) (pixels, y down, multiples of 1/256 as the
 * rasterizer snaps them) own the centre of pixel (px, py)? A centre strictly
 * inside, or on a top edge (horizontal, interior below) or a left edge
 * (interior to its right); never for zero area. Exact (the products stay
 * below 2^53) for coordinates within 2^13 pixels. */
int ref_covers(const double x[3], const double y[3], int px, int py);

#endif
