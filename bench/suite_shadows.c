/* suite_shadows.c: the shadows' speed targets (issue 15): the spheres
 * scene (gen_scene.py --seed 1) with its first directional light and its
 * first three spots casting, at 100k triangles x 8 lights, 1M x 8 and
 * 100k x 256, 1920x1080, Gouraud: each beside the same scene with no light
 * casting, and with the maps drawn again every frame (shadow_redraw: what
 * a frame costs when a light or an object moves) beside the frames that
 * keep them (nothing moved). docs/pipeline.md, "Shadows" (bench/run.h).
 * Also the lanes suite's (issue 16): the spheres scene at 8 and at 16
 * points a work-item (glint_render_desc.lanes), so that the width the
 * device gets by default (16 on AVX-512 CPUs) can be checked against the
 * other on the CPU at hand; docs/pipeline.md, "Lanes". */
#include <stdio.h>
#include <string.h>

#include "run.h"

typedef struct spheres_point {
    uint32_t tris, lights, w, h;
} spheres_point;

static const spheres_point shadow_points[] = {
    {100000, 8, 1920, 1080}, {1000000, 8, 1920, 1080}, {100000, 256, 1920, 1080}};
static const spheres_point lanes_points[] = {{100000, 8, 1920, 1080},
                                             {1000000, 8, 1920, 1080},
                                             {100000, 256, 1920, 1080},
                                             {1000000, 256, 1920, 1080}};
static const spheres_point quick[] = {{10000, 8, 640, 360}};
static const char *const modes[] = {"", "-sh4", "-sh4-redraw"}; /* casters, redraw */
static const uint32_t widths[] = {8, 16};

/* The points of a suite (its own, or the quick one). */
static size_t points_of(const bench *b, const spheres_point *all, size_t n,
                        const spheres_point **out)
{
    *out = b->quick ? quick : all;
    return b->quick ? COUNT(quick) : n;
}

/* Variant k of a suite's case: its name's suffix and its settings. */
typedef void (*variant_fn)(speed_result *c, size_t k, char *suffix, size_t size);

/* Every point of a suite (its own, or the quick one) in each of its
 * variants: the spheres scene (generated if needed), named
 * spheres-<k>k-<L>L<suffix>, measured and recorded. */
static void run_points(bench *b, const char *name, const spheres_point *all, size_t n,
                       size_t variants, variant_fn set)
{
    const spheres_point *pts;
    n = points_of(b, all, n, &pts);
    for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < variants; ++k) {
            speed_result *c = speed_next(b, name, pts[i].w, pts[i].h);
            if (!c)
                return;
            char suffix[16];
            set(c, k, suffix, sizeof suffix);
            c->kind = "spheres";
            c->nominal = pts[i].tris;
            snprintf(c->name, sizeof c->name, "spheres-%uk-%uL%s", pts[i].tris / 1000,
                     pts[i].lights, suffix);
            if (scene_generate(b, "spheres", pts[i].tris, pts[i].lights, NULL, c->scene,
                               sizeof c->scene))
                b->failures++;
            else
                speed_finish(b, c);
        }
}

size_t shadows_steps(const bench *b)
{
    const spheres_point *pts;
    return COUNT(modes) * points_of(b, shadow_points, COUNT(shadow_points), &pts);
}

static void shadows_variant(speed_result *c, size_t k, char *suffix, size_t size)
{
    snprintf(suffix, size, "%s", modes[k]);
    c->cast_lights = k ? 4 : 0;
    c->shadow_redraw = k == 2;
}

void run_shadows(bench *b)
{
    run_points(b, "shadows", shadow_points, COUNT(shadow_points), COUNT(modes), shadows_variant);
}

size_t lanes_steps(const bench *b)
{
    const spheres_point *pts;
    return COUNT(widths) * points_of(b, lanes_points, COUNT(lanes_points), &pts);
}

static void lanes_variant(speed_result *c, size_t k, char *suffix, size_t size)
{
    snprintf(suffix, size, "-x%u", widths[k]);
    c->lanes = widths[k];
}

void run_lanes(bench *b)
{
    run_points(b, "lanes", lanes_points, COUNT(lanes_points), COUNT(widths), lanes_variant);
}
