/* suite_transparency.c: transmissive spheres and crossing glass panes
 * (gen_scene.py --transparent 0.4) at 100k and 1M triangles, 8 lights,
 * 1920x1080: glint against gl-peer --transparency sorted (an application's
 * back-to-front blending) side by side, and against its own frame of the
 * same scene with every kt 0 (the opaque twin: what the peeling costs).
 * docs/pipeline.md, "Transparency" (bench/run.h). */
#include <stdio.h>
#include <string.h>

#include "run.h"

typedef struct transparency_point {
    uint32_t tris, lights, w, h;
} transparency_point;

static const transparency_point points[] = {{100000, 8, 1920, 1080}, {1000000, 8, 1920, 1080}};
static const transparency_point quick[] = {{10000, 8, 640, 360}};
#define SHARE "0.4" /* gen_scene.py --transparent: the share of transmissive spheres */

static size_t npoints(const bench *b) { return b->quick ? COUNT(quick) : COUNT(points); }

size_t transparency_steps(const bench *b) { return 2 * npoints(b); }

void run_transparency(bench *b)
{
    const transparency_point *pts = b->quick ? quick : points;
    for (size_t i = 0; i < npoints(b); ++i)
        for (int opaque = 0; opaque < 2; ++opaque) {
            speed_result *c = speed_next(b, "transparency", pts[i].w, pts[i].h);
            if (!c)
                return;
            c->kind = "spheres";
            c->nominal = pts[i].tris;
            c->peer_sorted = 1;
            c->kt_ignored = opaque;
            snprintf(c->name, sizeof c->name, "spheres-%uk-t%s%s", pts[i].tris / 1000, SHARE,
                     opaque ? "-kt0" : "");
            if (scene_generate(b, "spheres", pts[i].tris, pts[i].lights, SHARE, c->scene,
                               sizeof c->scene))
                b->failures++;
            else
                speed_finish(b, c);
        }
}
