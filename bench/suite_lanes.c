/* suite_lanes.c: the vertex stage's width (issue 16): the spheres scene
 * (gen_scene.py --seed 1) at 100k and 1M triangles with 8 and 256 lights,
 * 1920x1080, Gouraud, rendered with 8 and with 16 vertices a work-item
 * (glint_render_desc.lanes), so that the width the device gets by
 * default (16 on AVX-512 CPUs) can be checked against the other on the CPU
 * at hand; the summary prints the ratio. docs/pipeline.md, "Lanes"
 * (bench/run.h). */
#include <stdio.h>

#include "run.h"

typedef struct lanes_point {
    uint32_t tris, lights, w, h;
} lanes_point;

static const lanes_point points[] = {{100000, 8, 1920, 1080},
                                     {1000000, 8, 1920, 1080},
                                     {100000, 256, 1920, 1080},
                                     {1000000, 256, 1920, 1080}};
static const lanes_point quick[] = {{10000, 8, 640, 360}};
static const uint32_t widths[] = {8, 16};

static size_t npoints(const bench *b) { return b->quick ? COUNT(quick) : COUNT(points); }

size_t lanes_steps(const bench *b) { return COUNT(widths) * npoints(b); }

void run_lanes(bench *b)
{
    const lanes_point *pts = b->quick ? quick : points;
    for (size_t i = 0; i < npoints(b); ++i)
        for (size_t k = 0; k < COUNT(widths); ++k) {
            speed_result *c = speed_next(b, "lanes", pts[i].w, pts[i].h);
            if (!c)
                return;
            c->kind = "spheres";
            c->nominal = pts[i].tris;
            c->lanes = widths[k];
            snprintf(c->name, sizeof c->name, "spheres-%uk-%uL-x%u", pts[i].tris / 1000,
                     pts[i].lights, widths[k]);
            if (scene_generate(b, "spheres", pts[i].tris, pts[i].lights, NULL, c->scene,
                               sizeof c->scene))
                b->failures++;
            else
                speed_finish(b, c);
        }
}
