/* suite_speed.c: the speed cases (glint and gl-peer side by side) and the sweeps of triangles, lights, resolution and scale (bench/run.h). */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "run.h"

/* ------------------------------------------------------------------ speed cases */

/* The rendered case: scene file, generator kind and nominal triangle count
 * (NULL when the scene is a given file), counts, size and render modes. */
void rec_case(record *r, const char *scene, const char *kind, uint32_t nominal,
                     const glint_scene_info *info, uint32_t width, uint32_t height,
                     glint_interp interp, glint_shading shading)
{
    rec_str(r, "scene", scene);
    rec_str(r, "kind", kind);
    if (kind)
        rec_uint(r, "nominal_triangles", nominal);
    else
        rec_str(r, "nominal_triangles", NULL);
    rec_uint(r, "triangles", info->triangles);
    rec_uint(r, "vertices", info->vertices);
    rec_uint(r, "lights", info->lights);
    rec_uint(r, "width", width);
    rec_uint(r, "height", height);
    rec_str(r, "interp", interp_name(interp));
    rec_str(r, "shading", shading_name(shading));
}

speed_result *speed_push(bench *b)
{
    void *arr = b->speed;
    speed_result *r = push_zeroed(&arr, &b->nspeed, &b->cap_speed, sizeof *r, 16);
    b->speed = arr;
    return r;
}

speed_result *speed_next(bench *b, const char *sweep_name, uint32_t w, uint32_t h)
{
    b->step++;
    speed_result *c = speed_push(b);
    if (!c) {
        bench_fail("out of memory");
        b->failures++;
        return NULL;
    }
    c->sweep = sweep_name;
    c->width = w;
    c->height = h;
    return c;
}

void speed_finish(bench *b, speed_result *c)
{
    if (speed_measure(b, c))
        b->failures++;
    else
        speed_record(b, c);
}

void speed_record(bench *b, const speed_result *c)
{
    record r;
    rec_common(b, &r);
    rec_str(&r, "sweep", c->sweep);
    rec_str(&r, "case", c->name);
    rec_uint(&r, "lanes", c->lanes);
    rec_case(&r, c->scene, c->kind, c->nominal, &c->info, c->width, c->height, b->interp,
             b->shading);
    rec_num(&r, "load_ms", c->load_ms);
    rec_timing(&r, &c->g);
    rec_num(&r, "triangles_per_s", c->info.triangles / (c->g.med * 1e-3));
    rec_num(&r, "vertex_light_evals_per_s", (double)c->g.evals / (c->g.med * 1e-3));
    /* the lighting stage's own rate: over the vertex stage's median time */
    rec_num(&r, "vertex_stage_evals_per_s",
            c->g.stage[0] > 0 ? (double)c->g.evals / (c->g.stage[0] * 1e-3) : 0);
    rec_str(&r, "peer", c->p.ok ? b->peer : NULL);
    rec_str(&r, "peer_renderer", c->p.ok ? c->p.renderer : NULL);
    rec_uint(&r, "peer_threads", b->threads);
    rec_num(&r, "peer_first_frame_ms", c->p.ok ? c->p.first_ms : NAN);
    rec_num(&r, "peer_frame_ms_median", c->p.ok ? c->p.med : NAN);
    rec_num(&r, "peer_frame_ms_min", c->p.ok ? c->p.min : NAN);
    /* > 1: glint is that many times as fast as the peer (best frames) */
    rec_num(&r, "peer_ratio", c->p.ok ? c->p.min / c->g.min : NAN);
    rec_emit(b, &r, b->speed_jsonl, b->speed_csv, &b->speed_header);
}

/* Times one scene file with glint and (when given) the peer, interleaved
 * round by round. */
int speed_measure(bench *b, speed_result *c)
{
    glint_scene *s = NULL;
    glint_frame *f = NULL;
    glint_render_stats *st = NULL;
    double *pmed = NULL;
    int rc = -1;
    progress(b, "%s %s: loading", c->sweep, c->name);
    if (scene_load(b, c->scene, &s, &c->info, &c->load_ms))
        goto done;
    if (c->kt_ignored) { /* the opaque twin: the same scene with every kt 0 */
        for (uint32_t i = 0; i < s->nm; ++i)
            s->materials[i].kt = 0;
        s->transmissive_tris = 0;
        glint__scene_changed(s);
    }
    if (c->cast_lights) { /* the first directional light and the first spots cast */
        uint32_t cast = 0;
        for (int pass = 0; pass < 2; ++pass)
            for (uint32_t i = 0; i < s->nl && cast < c->cast_lights; ++i) {
                glint_gpu_light *l = &s->lights[i];
                const uint32_t t = l->type;
                const int want = pass ? t == GLINT_L_SPOT_SMOOTH || t == GLINT_L_SPOT_WARN
                                      : t == GLINT_L_DIRECTIONAL;
                if (want && !l->casts && (pass || cast == 0))
                    l->casts = 1, cast++;
            }
        if (cast < c->cast_lights) {
            bench_fail("%s: %u of %u casting lights (too few directional and spot lights)",
                       c->scene, cast, c->cast_lights);
            goto done;
        }
        glint__scene_changed(s);
    }
    glint_frame_desc fd = {sizeof(glint_frame_desc), c->width, c->height};
    glint_result r = glint_frame_create(b->ctx, &fd, &f);
    if (r != GLINT_OK) {
        bench_fail("cannot create a %u x %u frame: %s", c->width, c->height,
                   glint_result_name(r));
        goto done;
    }
    st = calloc((size_t)b->frames * b->rounds, sizeof *st);
    pmed = calloc(b->rounds, sizeof *pmed);
    if (!st || !pmed) {
        bench_fail("out of memory");
        goto done;
    }
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.interp = b->interp;
    rd.shading = b->shading;
    rd.tolerance = b->tolerance;
    rd.shadow_redraw = (uint32_t)c->shadow_redraw;
    rd.lanes = c->lanes;
    uint32_t frames = 0;
    size_t n = 0;
    c->p.ok = b->peer != NULL && !c->kt_ignored && !c->cast_lights; /* gl-peer has no shadows */
    /* glass, as an application draws it: sorted and blended after the rest
     * (a model with a transmissive material, not only the transparency suite) */
    c->peer_sorted |= s->transmissive_tris > 0;
    c->p.min = INFINITY;
    for (uint32_t round = 0; round < b->rounds; ++round) {
        progress(b, "%s %s: glint, round %u of %u", c->sweep, c->name, round + 1, b->rounds);
        if (glint_round(b, s, f, &rd, b->frames, b->budget_ms, &frames, st, &n, &c->g,
                        round == 0))
            goto done;
        if (!c->p.ok)
            continue;
        progress(b, "%s %s: gl-peer, round %u of %u", c->sweep, c->name, round + 1, b->rounds);
        double mn, first;
        if (peer_round(b, c->scene, c->width, c->height, frames, c->peer_sorted, &pmed[round],
                       &mn, &first,
                       c->p.renderer, sizeof c->p.renderer)) {
            c->p.ok = 0; /* glint's numbers still stand */
            continue;
        }
        c->p.min = fmin(c->p.min, mn);
        if (round == 0)
            c->p.first_ms = first;
    }
    if (c->p.ok)
        c->p.med = median(pmed, b->rounds);
    c->g.frames = frames;
    c->g.rounds = b->rounds;
    timing_finish(&c->g, st, n);
    c->ok = 1;
    rc = 0;
done:
    free(pmed);
    free(st);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    return rc;
}

/* A generated case: the scene (generated if needed), then the measurement,
 * reused when an earlier sweep measured the same file at the same size. */
static void speed_case(bench *b, const char *sweep_name, const char *kind, uint32_t tris,
                       uint32_t lights, uint32_t w, uint32_t h)
{
    speed_result *c = speed_next(b, sweep_name, w, h);
    if (!c)
        return;
    c->kind = kind;
    c->nominal = tris;
    const char *unit = tris >= 1000000 && tris % 1000000 == 0 ? "M" : tris % 1000 == 0 ? "k" : "";
    uint32_t shown = *unit == 'M' ? tris / 1000000 : *unit == 'k' ? tris / 1000 : tris;
    snprintf(c->name, sizeof c->name, "%s-%u%s-%uL-%ux%u", kind, shown, unit, lights, w, h);
    progress(b, "%s %s: generating the scene", sweep_name, c->name);
    if (scene_generate(b, kind, tris, lights, NULL, c->scene, sizeof c->scene)) {
        b->failures++;
        return;
    }
    for (size_t i = 0; i + 1 < b->nspeed; ++i) {
        const speed_result *o = &b->speed[i];
        if (o->ok && strcmp(o->scene, c->scene) == 0 && o->width == w && o->height == h) {
            c->ok = 1;
            c->info = o->info;
            c->load_ms = o->load_ms;
            c->g = o->g;
            c->p = o->p;
            speed_record(b, c);
            return;
        }
    }
    if (speed_measure(b, c)) {
        bench_warn("case %s skipped", c->name);
        b->failures++;
        return;
    }
    speed_record(b, c);
}

/* ------------------------------------------------------------------ sweeps */


/* The default points: every sweep passes through 100k triangles, 8 lights,
 * 1920x1080 (measured once). Their range follows the issue: 10k..4M
 * triangles, 1..4096 lights, 640x480..3840x2160. */
static const sweep_point sweep_triangles[] = {
    {10000, 8, 1920, 1080}, {100000, 8, 1920, 1080}, {1000000, 8, 1920, 1080},
    {4000000, 8, 1920, 1080}};
static const sweep_point sweep_lights[] = {{100000, 1, 1920, 1080},
                                           {100000, 8, 1920, 1080},
                                           {100000, 64, 1920, 1080},
                                           {100000, 512, 1920, 1080},
                                           {100000, 4096, 1920, 1080}};
static const sweep_point sweep_resolution[] = {
    {100000, 8, 640, 480}, {100000, 8, 1280, 720}, {100000, 8, 1920, 1080},
    {100000, 8, 3840, 2160}};
/* BENCH_QUICK: a smoke run of every code path in well under a minute */
static const sweep_point quick_triangles[] = {{10000, 8, 640, 360}, {100000, 8, 640, 360}};
static const sweep_point quick_lights[] = {{10000, 1, 640, 360}, {10000, 64, 640, 360}};
static const sweep_point quick_resolution[] = {{10000, 8, 320, 240}, {10000, 8, 640, 360}};
/* The scale suite (docs/pipeline.md, "Limits"): the tess-quad (one light) at
 * 8192^2 and 16384^2 (1.2 and 4.8 GiB of device memory), and with 10M
 * triangles at 1920x1080 (about 1.5 GiB; generating it takes gen_scene.py
 * about 20 s and 3 GB). Not in the default suite: minutes, and 6 GB of host
 * memory on a CPU device. */
static const sweep_point sweep_scale[] = {
    {2, 1, 8192, 8192}, {2, 1, 16384, 16384}, {10000000, 1, 1920, 1080}};
static const sweep_point quick_scale[] = {{2, 1, 4096, 4096}, {100000, 1, 640, 360}};


const sweep sweeps[] = {
    {"triangles", "spheres", sweep_triangles, quick_triangles, COUNT(sweep_triangles),
     COUNT(quick_triangles), 1},
    {"lights", "spheres", sweep_lights, quick_lights, COUNT(sweep_lights), COUNT(quick_lights),
     1},
    {"resolution", "spheres", sweep_resolution, quick_resolution, COUNT(sweep_resolution),
     COUNT(quick_resolution), 1},
    {"scale", "tess-quad", sweep_scale, quick_scale, COUNT(sweep_scale), COUNT(quick_scale), 0}};

size_t sweep_size(const bench *b, const sweep *sw) { return b->quick ? sw->nquick : sw->n; }

void run_sweep(bench *b, const sweep *sw)
{
    const sweep_point *p = b->quick ? sw->quick : sw->points;
    const char *peer = b->peer;
    if (!sw->peer)
        b->peer = NULL;
    for (size_t i = 0; i < sweep_size(b, sw); ++i)
        speed_case(b, sw->name, sw->kind, p[i].tris, p[i].lights, p[i].w, p[i].h);
    b->peer = peer;
}

const size_t nsweeps = COUNT(sweeps);
