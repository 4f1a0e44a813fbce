/* suite_models.c: every shared model of at least MODEL_MIN_TRIANGLES triangles against gl-peer (bench/run.h). */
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

/* ------------------------------------------------------------------ models
 * Every model of $GLINT_SHARED/models with at least MODEL_MIN_TRIANGLES
 * triangles (the real files people have: small scenes, where the fixed
 * per-pixel costs of a 1080p frame are most of it), at 1920x1080, with
 * gl-peer side by side when given. A folder's first .gltf or .glb, in name
 * order. */

#define MODEL_MIN_TRIANGLES 1000

static int name_cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The model files (malloc'd paths, sorted), at most MODELS_MAX. */
size_t model_files(const bench *b, char **out)
{
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s/models", b->shared);
    DIR *d = opendir(dir);
    size_t n = 0;
    for (struct dirent *e; d && n < MODELS_MAX && (e = readdir(d));) {
        if (e->d_name[0] == '.')
            continue;
        char sub[PATH_MAX];
        if ((size_t)snprintf(sub, sizeof sub, "%s/%s", dir, e->d_name) >= sizeof sub)
            continue;
        DIR *m = opendir(sub);
        char *best = NULL;
        for (struct dirent *f; m && (f = readdir(m));) {
            const char *dot = strrchr(f->d_name, '.');
            if (!dot || (strcmp(dot, ".gltf") && strcmp(dot, ".glb")))
                continue;
            if (!best || strcmp(f->d_name, best) < 0) {
                free(best);
                best = strdup(f->d_name);
            }
        }
        if (m)
            closedir(m);
        if (best) {
            char path[PATH_MAX];
            if ((size_t)snprintf(path, sizeof path, "%s/%s", sub, best) < sizeof path) {
                out[n] = strdup(path);
                n += out[n] != NULL;
            }
            free(best);
        }
    }
    if (d)
        closedir(d);
    qsort(out, n, sizeof *out, name_cmp);
    return n;
}

/* The models of files[0..n) (model_files), each freed here. */
void run_models(bench *b, char **files, size_t n)
{
    if (!n)
        fprintf(stderr, "glint-bench: no models in %s/models: the models suite is empty\n",
                b->shared);
    for (size_t i = 0; i < n; ++i) {
        b->step++;
        glint_scene *s = NULL;
        glint_scene_info info = GLINT_SCENE_INFO_INIT;
        speed_result *c = NULL;
        const bool loaded = scene_load(b, files[i], &s, &info, NULL) == 0;
        if (loaded)
            glint_scene_destroy(s); /* the count was all it was loaded for */
        if (!loaded) {
            /* the shared models include hostile ones on purpose
             * (BoxWithInfinites): refused with an error is right, not a
             * failure of the bench */
            fprintf(stderr, "glint-bench: models: %s does not load: left out\n", files[i]);
        } else if (info.triangles < MODEL_MIN_TRIANGLES) {
            /* too small to say anything but the fixed costs */
        } else if (!(c = speed_push(b))) {
            bench_fail("out of memory");
            b->failures++;
        } else {
            c->sweep = "models";
            c->width = 1920;
            c->height = 1080;
            snprintf(c->scene, sizeof c->scene, "%s", files[i]);
            /* the model's folder names it (files are often scene.gltf) */
            const char *end = strrchr(files[i], '/'), *start = end;
            while (start && start > files[i] && start[-1] != '/')
                --start;
            snprintf(c->name, sizeof c->name, "%.*s", end ? (int)(end - start) : 0,
                     end ? start : "");
            speed_finish(b, c);
        }
        free(files[i]);
    }
}
