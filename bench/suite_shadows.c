/* suite_shadows.c: the shadows' speed targets (issue 15): the spheres
 * scene (gen_scene.py --seed 1) with its first directional light and its
 * first three spots casting, at 100k triangles x 8 lights, 1M x 8 and
 * 100k x 256, 1920x1080, Gouraud: each beside the same scene with no light
 * casting, and with the maps drawn again every frame (shadow_redraw: what
 * a frame costs when a light or an object moves) beside the frames that
 * keep them (nothing moved). docs/pipeline.md, "Shadows" (bench/run.h). */
#include <stdio.h>
#include <string.h>

#include "run.h"

typedef struct shadow_point {
    uint32_t tris, lights, w, h;
} shadow_point;

static const shadow_point points[] = {
    {100000, 8, 1920, 1080}, {1000000, 8, 1920, 1080}, {100000, 256, 1920, 1080}};
static const shadow_point quick[] = {{10000, 8, 640, 360}};
static const char *const modes[] = {"", "-sh4", "-sh4-redraw"}; /* casters, redraw */

static size_t npoints(const bench *b) { return b->quick ? COUNT(quick) : COUNT(points); }

size_t shadows_steps(const bench *b) { return COUNT(modes) * npoints(b); }

void run_shadows(bench *b)
{
    const shadow_point *pts = b->quick ? quick : points;
    for (size_t i = 0; i < npoints(b); ++i)
        for (size_t m = 0; m < COUNT(modes); ++m) {
            speed_result *c = speed_next(b, "shadows", pts[i].w, pts[i].h);
            if (!c)
                return;
            c->kind = "spheres";
            c->nominal = pts[i].tris;
            c->cast_lights = m ? 4 : 0;
            c->shadow_redraw = m == 2;
            snprintf(c->name, sizeof c->name, "spheres-%uk-%uL%s", pts[i].tris / 1000,
                     pts[i].lights, modes[m]);
            if (scene_generate(b, "spheres", pts[i].tris, pts[i].lights, NULL, c->scene,
                               sizeof c->scene))
                b->failures++;
            else
                speed_finish(b, c);
        }
}
