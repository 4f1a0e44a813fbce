/* suite_accuracy.c: the accuracy series against the float64 truth (accuracy.c), and --scene (bench/run.h). */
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

/* ------------------------------------------------------------------ accuracy */

/* A series: one way of rendering, at every tessellation level of one
 * generated scene. Add new render options here as they land (the output
 * stage's dither methods have their own chart: run_dither). */
typedef struct acc_series {
    const char *name, *label;
    const char *kind; /* gen_scene.py --kind */
    glint_interp interp;
    glint_shading shading;
    glint_specular_model specular;
    float tolerance; /* GLINT_SHADING_ADAPTIVE's, else 0 */
} acc_series;

static const acc_series series_list[] = {
    {"quad-gouraud", "quad, Gouraud", "tess-quad", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_GOURAUD, GLINT_SPECULAR_MODEL_BLINN, 0},
    {"quad-linear", "quad, Gouraud, screen-linear", "tess-quad", GLINT_INTERP_LINEAR,
     GLINT_SHADING_GOURAUD, GLINT_SPECULAR_MODEL_BLINN, 0},
    {"quad-phong-specular", "quad, Gouraud, Phong specular", "tess-quad",
     GLINT_INTERP_PERSPECTIVE, GLINT_SHADING_GOURAUD, GLINT_SPECULAR_MODEL_PHONG, 0},
    {"quad-per-pixel", "quad, per-pixel", "tess-quad", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_PHONG, GLINT_SPECULAR_MODEL_BLINN, 0},
    {"spheres-gouraud", "spheres, Gouraud", "spheres", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_GOURAUD, GLINT_SPECULAR_MODEL_BLINN, 0},
    {"spheres-per-pixel", "spheres, per-pixel", "spheres", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_PHONG, GLINT_SPECULAR_MODEL_BLINN, 0},
    {"quad-adaptive-1", "quad, adaptive T=1", "tess-quad", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_ADAPTIVE, GLINT_SPECULAR_MODEL_BLINN, 1},
    {"quad-adaptive-4", "quad, adaptive T=4", "tess-quad", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_ADAPTIVE, GLINT_SPECULAR_MODEL_BLINN, 4},
    {"spheres-adaptive-1", "spheres, adaptive T=1", "spheres", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_ADAPTIVE, GLINT_SPECULAR_MODEL_BLINN, 1},
    {"spheres-adaptive-4", "spheres, adaptive T=4", "spheres", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_ADAPTIVE, GLINT_SPECULAR_MODEL_BLINN, 4},
};

/* Tessellation levels: tess-quad's n x n cells (2 n^2 triangles, n = 1..1024);
 * the spheres scene from 2k up (below 1024 triangles gen_scene.py puts fewer
 * spheres in the scene, so it would be another scene, not a finer one). */
static const uint32_t quad_levels[] = {2, 32, 512, 8192, 131072, 2097152};
static const uint32_t sphere_levels[] = {2048, 8192, 32768, 131072, 524288, 2097152};
static const uint32_t quick_quad_levels[] = {2, 512, 8192};
static const uint32_t quick_sphere_levels[] = {2048, 32768};

/* References computed so far (the truth does not change with the level). */
#define REF_CACHE 4
typedef struct ref_entry {
    bench_truth *truth;
    bench_reference ref;
    char png[PATH_MAX]; /* written for FLIP on first use */
} ref_entry;

typedef struct ref_cache {
    ref_entry e[REF_CACHE];
    unsigned next;
} ref_cache;

static void ref_cache_free(ref_cache *rc)
{
    for (int i = 0; i < REF_CACHE; ++i) {
        bench_truth_free(rc->e[i].truth);
        bench_reference_free(&rc->e[i].ref);
        if (rc->e[i].png[0])
            unlink(rc->e[i].png);
    }
    memset(rc, 0, sizeof *rc);
}

/* The reference of scene s as seen at w x h: from the cache when the same
 * truth was rendered before; *fresh_ms gets the time spent (0 from the
 * cache). */
static ref_entry *reference_get(ref_cache *rc, glint_scene *s, uint32_t w, uint32_t h,
                                double *fresh_ms)
{
    bench_truth *t;
    *fresh_ms = 0;
    if (bench_truth_fit(s, w, h, &t))
        return NULL;
    for (int i = 0; i < REF_CACHE; ++i)
        if (rc->e[i].truth && bench_truth_same(rc->e[i].truth, t)) {
            bench_truth_free(t);
            return &rc->e[i];
        }
    ref_entry *e = &rc->e[rc->next++ % REF_CACHE];
    bench_truth_free(e->truth);
    bench_reference_free(&e->ref);
    if (e->png[0])
        unlink(e->png);
    e->png[0] = '\0';
    e->truth = t;
    if (bench_reference_render(t, s, &e->ref)) {
        bench_truth_free(e->truth);
        e->truth = NULL;
        return NULL;
    }
    *fresh_ms = e->ref.ms;
    return e;
}


/* A PNG of rgb in the scratch folder (its path into path), for FLIP. */
int scratch_png(bench *b, const char *what, const uint8_t *rgb, uint32_t w, uint32_t h,
                       char *path, size_t size)
{
    static unsigned counter;
    snprintf(path, size, "%s/%s-%u-%ld.png", b->scratch, what, counter++, (long)getpid());
    if (glint_png_write(b->ctx, path, w, h, rgb) != GLINT_OK) {
        path[0] = '\0';
        return -1;
    }
    return 0;
}

/* Mean LDR-FLIP of rgb against the PNG ref_png at ppd pixels per degree,
 * through the flip command of flip-evaluator; NAN without it. */
double flip_run(bench *b, const char *ref_png, const uint8_t *rgb, uint32_t w, uint32_t h,
                       double ppd)
{
    char test[PATH_MAX], sppd[32];
    if (!b->flip || scratch_png(b, "test", rgb, w, h, test, sizeof test))
        return NAN;
    snprintf(sppd, sizeof sppd, "%.4f", ppd);
    char *argv[] = {(char *)b->flip, "-r", (char *)ref_png, "-t", test, "-ppd", sppd, "-v", "1",
                    "-nerm", "-d", b->scratch, NULL};
    char *text;
    int st = run_capture(argv, &text);
    double mean = NAN;
    const char *m = text ? strstr(text, "Mean:") : NULL;
    if (st != 0 || !m || sscanf(m, "Mean: %lf", &mean) != 1) {
        bench_warn("flip failed (status %d); FLIP not measured:\n%s", st, text ? text : "");
        mean = NAN;
    }
    free(text);
    unlink(test);
    return mean;
}

/* Mean FLIP (LDR, default viewing conditions) of the image against the
 * reference; NAN without flip. */
static double flip_mean(bench *b, ref_entry *e, const uint8_t *rgb, uint32_t w, uint32_t h)
{
    if (!b->flip || (!e->png[0] && scratch_png(b, "reference", e->ref.rgb, w, h, e->png,
                                               sizeof e->png)))
        return NAN;
    return flip_run(b, e->png, rgb, w, h, FLIP_PPD);
}

static acc_result *acc_push(bench *b)
{
    void *arr = b->acc;
    acc_result *r = push_zeroed(&arr, &b->nacc, &b->cap_acc, sizeof *r, 32);
    b->acc = arr;
    return r;
}

static void acc_record(bench *b, const acc_result *a)
{
    record r;
    rec_common(b, &r);
    rec_str(&r, "series", a->series);
    rec_str(&r, "label", a->label);
    rec_case(&r, a->scene, a->kind, a->nominal, &a->info, a->width, a->height, a->interp,
             a->shading);
    rec_str(&r, "specular", a->specular == GLINT_SPECULAR_MODEL_PHONG ? "phong" : "blinn");
    rec_num(&r, "tolerance", a->tolerance);
    rec_num(&r, "per_pixel_share", a->pixel_share);
    rec_timing(&r, &a->g);
    const bench_error_part *part[2] = {&a->err.all, &a->err.interior};
    static const char *const keys[2][5] = {
        {"psnr_db", "rmse_steps", "max_steps", "over1_share", "over8_share"},
        {"psnr_interior_db", "rmse_interior_steps", "max_interior_steps", "over1_interior_share",
         "over8_interior_share"}};
    for (int k = 0; k < 2; ++k) {
        rec_num(&r, keys[k][0], part[k]->psnr_db);
        rec_num(&r, keys[k][1], part[k]->rmse_steps);
        rec_uint(&r, keys[k][2], part[k]->max_steps);
        rec_num(&r, keys[k][3], part[k]->over1);
        rec_num(&r, keys[k][4], part[k]->over8);
    }
    rec_num(&r, "edge_share", a->err.edge_share);
    rec_num(&r, "flip_mean", a->flip);
    rec_num(&r, "reference_ms", a->reference_ms);
    rec_uint(&r, "reference_planes", a->planes);
    rec_uint(&r, "reference_spheres", a->spheres);
    rec_emit(b, &r, b->acc_jsonl, b->acc_csv, &b->acc_header);
}

void note_skipped(bench *b, const char *series, const char *why)
{
    for (unsigned i = 0; i < b->nskipped; ++i)
        if (strncmp(b->skipped[i], series, strlen(series)) == 0)
            return;
    if (b->nskipped < COUNT(b->skipped))
        snprintf(b->skipped[b->nskipped++], sizeof b->skipped[0], "%s: %s", series, why);
}

/* One accuracy point: scene s (loaded) rendered the series' way, timed,
 * read back and compared with its truth. Returns 0, or -1 (reported). */
static int acc_point(bench *b, ref_cache *rc, glint_scene *s, const glint_scene_info *info,
                     const acc_series *se, const char *scene, const char *kind, uint32_t nominal,
                     uint32_t w, uint32_t h)
{
    glint_frame *f = NULL;
    glint_render_stats *st = NULL;
    int ret = -1;
    acc_result *a = acc_push(b);
    if (!a)
        return bench_fail("out of memory");
    a->series = se->name;
    a->label = se->label;
    snprintf(a->scene, sizeof a->scene, "%s", scene);
    a->kind = kind;
    a->nominal = nominal;
    a->width = w;
    a->height = h;
    a->interp = se->interp;
    a->shading = se->shading;
    a->specular = se->specular;
    a->tolerance = se->tolerance;
    a->info = *info;
    a->flip = NAN;

    glint_scene_settings set = s->settings;
    set.specular = se->specular;
    glint_result r = glint_scene_set_settings(s, &set);
    if (r != GLINT_OK) {
        bench_fail("cannot set the specular model: %s", glint_result_name(r));
        goto done;
    }
    glint_frame_desc fd = {sizeof(glint_frame_desc), w, h};
    if ((r = glint_frame_create(b->ctx, &fd, &f)) != GLINT_OK) {
        bench_fail("cannot create a %u x %u frame: %s", w, h, glint_result_name(r));
        goto done;
    }
    /* one round, no peer: more frames for the fast points (their best is the
     * chart's x), a third of the budget for the slow ones */
    uint32_t max_frames = 3 * b->frames;
    st = calloc(max_frames, sizeof *st);
    if (!st) {
        bench_fail("out of memory");
        goto done;
    }
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.interp = se->interp;
    rd.shading = se->shading;
    rd.tolerance = se->tolerance;
    uint32_t frames = 0;
    size_t n = 0;
    progress(b, "accuracy %s %u triangles: rendering", se->name, info->triangles);
    if (glint_round(b, s, f, &rd, max_frames, b->budget_ms / 3, &frames, st, &n, &a->g, 1)) {
        note_skipped(b, se->name, "render failed (see above)");
        goto done;
    }
    a->g.frames = frames;
    a->g.rounds = 1;
    timing_finish(&a->g, st, n);
    a->pixel_share = se->shading == GLINT_SHADING_PHONG ? 1.0 : 0.0;
    if (se->shading == GLINT_SHADING_ADAPTIVE && n && st[n - 1].adaptive_pixels)
        a->pixel_share =
            (double)st[n - 1].adaptive_pixel_pixels / (double)st[n - 1].adaptive_pixels;
    glint_image img = GLINT_IMAGE_INIT;
    if ((r = glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &img)) != GLINT_OK) {
        bench_fail("readback failed: %s", glint_result_name(r));
        goto done;
    }
    progress(b, "accuracy %s %u triangles: reference", se->name, info->triangles);
    ref_entry *e = reference_get(rc, s, w, h, &a->reference_ms);
    if (!e) {
        note_skipped(b, se->name, "no analytic truth (see above)");
        goto done;
    }
    a->planes = e->ref.planes;
    a->spheres = e->ref.spheres;
    bench_error_measure(&e->ref, img.data, &a->err);
    progress(b, "accuracy %s %u triangles: FLIP", se->name, info->triangles);
    a->flip = flip_mean(b, e, img.data, w, h);
    if (b->images) { /* to look at: the image and its truth side by side */
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s_%u.png", b->images, se->name, info->triangles);
        glint_png_write(b->ctx, path, w, h, img.data);
        snprintf(path, sizeof path, "%s/%s_%u_truth.png", b->images, se->name, info->triangles);
        glint_png_write(b->ctx, path, w, h, e->ref.rgb);
    }
    acc_record(b, a);
    ret = 0;
done:
    if (ret)
        b->nacc--; /* not charted */
    free(st);
    glint_frame_destroy(f);
    return ret;
}

static void accuracy_size(const bench *b, uint32_t *w, uint32_t *h)
{
    /* 720p: big enough for highlights and silhouettes to dominate as they
     * would at any size, small enough for FLIP and the float64 reference */
    *w = b->quick ? 320 : 1280;
    *h = b->quick ? 180 : 720;
}

size_t accuracy_steps(const bench *b)
{
    return b->quick ? COUNT(quick_quad_levels) + COUNT(quick_sphere_levels)
                    : COUNT(quad_levels) + COUNT(sphere_levels);
}

/* Level by level, each scene loaded once and drawn in every series of its kind. */
void run_accuracy(bench *b)
{
    static const char *const kinds[] = {"tess-quad", "spheres"};
    ref_cache rc;
    memset(&rc, 0, sizeof rc);
    uint32_t w, h;
    accuracy_size(b, &w, &h);
    for (size_t k = 0; k < COUNT(kinds); ++k) {
        int quad = k == 0;
        const uint32_t *lv = quad ? (b->quick ? quick_quad_levels : quad_levels)
                                  : (b->quick ? quick_sphere_levels : sphere_levels);
        size_t nlv = quad ? (b->quick ? COUNT(quick_quad_levels) : COUNT(quad_levels))
                          : (b->quick ? COUNT(quick_sphere_levels) : COUNT(sphere_levels));
        for (size_t l = 0; l < nlv; ++l) {
            b->step++;
            char path[PATH_MAX];
            glint_scene *s = NULL;
            glint_scene_info info = GLINT_SCENE_INFO_INIT;
            progress(b, "accuracy %s %u: generating the scene", kinds[k], lv[l]);
            if (scene_generate(b, kinds[k], lv[l], 8, NULL, path, sizeof path) ||
                scene_load(b, path, &s, &info, NULL)) {
                b->failures++;
                continue;
            }
            for (size_t i = 0; i < COUNT(series_list); ++i)
                if (strcmp(series_list[i].kind, kinds[k]) == 0 &&
                    acc_point(b, &rc, s, &info, &series_list[i], path, kinds[k], lv[l], w, h))
                    b->failures++;
            glint_scene_destroy(s);
        }
    }
    ref_cache_free(&rc);
}

/* --scene FILE: one speed case, and its accuracy when asked. */
void run_scene(bench *b)
{
    speed_result *c = speed_next(b, "scene", b->width, b->height);
    if (!c)
        return;
    snprintf(c->scene, sizeof c->scene, "%s", b->scene_file);
    const char *base = strrchr(b->scene_file, '/');
    snprintf(c->name, sizeof c->name, "%s-%ux%u", base ? base + 1 : b->scene_file, b->width,
             b->height);
    if (speed_measure(b, c)) {
        b->failures++;
        return;
    }
    speed_record(b, c);
    if (!b->scene_accuracy)
        return;
    b->step++;
    glint_scene *s = NULL;
    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    if (scene_load(b, b->scene_file, &s, &info, NULL)) {
        b->failures++;
        return;
    }
    acc_series se = {"scene", "scene", NULL, b->interp, b->shading, s->settings.specular,
                     b->tolerance};
    ref_cache rc;
    memset(&rc, 0, sizeof rc);
    if (acc_point(b, &rc, s, &info, &se, b->scene_file, NULL, 0, b->width, b->height))
        b->failures++;
    ref_cache_free(&rc);
    glint_scene_destroy(s);
}
