/*
 * glint_bench.c: glint's benchmark, built as build/glint-bench (make bench;
 * never part of make test).
 *
 *   glint-bench [--suite NAME | --scene FILE [--accuracy]] [options]
 *
 * A suite is a list of sweeps (triangles, lights, resolution: generated
 * spheres scenes; scale: the largest frames and scenes, tess-quad, in no
 * other suite), the accuracy series (tessellation levels of the quad
 * and of the spheres scene, against the float64 truth of accuracy.c) and
 * the dither points (each method of the output stage at 1, 2 and 4 bits,
 * its eye-filtered error (eye.c) against its time). Each
 * speed case renders one warm-up frame and N timed frames per round; when
 * gl-peer is given (GLINT_PEER or --peer) it runs the same scene file at the
 * same size right after glint in every round, so that both see the same
 * machine load, and the ratio of their best frame times is reported.
 *
 * Every speed case records the device memory its render needs
 * (glint_render_stats.device_bytes) and the host's resident set after it.
 *
 * Results: one JSON line and one CSV row per case (bench.jsonl, bench.csv,
 * accuracy.jsonl, accuracy.csv, dither.jsonl, dither.csv under --out), each
 * with the glint version, device and driver, gnuplot data for
 * bench/charts.gp, and a summary table on stdout. A progress line goes to stderr when it is a terminal.
 * Exit status: 0 success, 1 some case failed, 2 usage error.
 */
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench.h"
#include "eye.h"

extern char **environ;

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

/* ------------------------------------------------------------------ messages */

static int g_progress_shown; /* a progress line is on the terminal: clear it first */

static void clear_progress(void)
{
    if (g_progress_shown) {
        fputs("\r\033[K", stderr);
        g_progress_shown = 0;
    }
}

static void vmessage(const char *tag, const char *fmt, va_list ap)
{
    clear_progress();
    fprintf(stderr, "glint-bench: %s: ", tag);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

int bench_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage("error", fmt, ap);
    va_end(ap);
    return -1;
}

void bench_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage("warning", fmt, ap);
    va_end(ap);
}

static void glint_log(void *user, glint_log_level level, glint_result code, const char *message)
{
    (void)user;
    (void)code;
    size_t n = strlen(message);
    while (n > 0 && message[n - 1] == '\n')
        --n;
    clear_progress();
    fprintf(stderr, "glint-bench: glint %s: %.*s\n", level == GLINT_LOG_LEVEL_ERROR ? "error" : "warning",
            (int)n, message);
}

/* ------------------------------------------------------------------ state */

#define STAGES 6
static const char *const stage_key[STAGES] = {"vertex_ms", "setup_ms",  "bin_ms",
                                               "raster_ms", "shade_ms", "output_ms"};
static const size_t stage_off[STAGES] = {
    offsetof(glint_render_stats, vertex_ms), offsetof(glint_render_stats, setup_ms),
    offsetof(glint_render_stats, bin_ms),    offsetof(glint_render_stats, raster_ms),
    offsetof(glint_render_stats, shade_ms),  offsetof(glint_render_stats, output_ms)};

/* glint's side of a case, over every timed frame of every round. */
typedef struct glint_timing {
    uint32_t frames; /* timed frames per round */
    uint32_t rounds;
    double med, min, max;     /* frame_ms */
    double first_ms, upload_ms, build_ms, readback_ms; /* first round's warm-up; best readback */
    double stage[STAGES];     /* medians */
    uint64_t evals;           /* vertex-light evaluations per frame */
    uint64_t device_bytes;    /* device memory the render needs (stats.device_bytes) */
    uint64_t rss_bytes;       /* host resident set after the first round's readback */
    uint64_t peak_rss_bytes;  /* the process's peak resident set by then (VmHWM) */
} glint_timing;

typedef struct peer_timing {
    int ok;
    double med, min, first_ms; /* median of the rounds' medians; best min; first round */
    char renderer[128];
} peer_timing;

typedef struct speed_result {
    const char *sweep;   /* "triangles", "lights", "resolution", "scale", "scene" */
    char name[96];       /* case name */
    char scene[PATH_MAX];
    const char *kind;    /* generator kind, NULL for a given file */
    uint32_t nominal;    /* generator's triangle count */
    uint32_t width, height;
    int ok;
    glint_scene_info info;
    double load_ms;
    glint_timing g;
    peer_timing p;
} speed_result;

typedef struct acc_result {
    const char *series, *label;
    char scene[PATH_MAX];
    const char *kind;
    uint32_t nominal, width, height;
    glint_interp interp;
    glint_shading shading;
    glint_specular_model specular;
    glint_scene_info info;
    glint_timing g;
    bench_error err;
    double flip;          /* mean FLIP, NAN when not measured */
    double reference_ms;  /* 0 when the reference came from the cache */
    uint32_t planes, spheres;
} acc_result;

/* One dither point: a method at a bit depth on the demo render. */
typedef struct dither_method {
    glint_dither dither;
    glint_domain domain;
    const char *name, *label; /* name: one word (the chart's point label) */
} dither_method;

typedef struct dither_result {
    const dither_method *m;
    uint32_t bits, width, height, out_width, out_height, frames;
    double output_ms, output_med; /* post stage device time: best, median */
    double frame_ms, encode_ms;   /* best render frame; best glint_image_encode (wall) */
    int same;                     /* glint_image_encode gave the render's bytes */
    bench_eye_error err;
    double flip; /* mean FLIP against the 8-bit plain encode, NAN when not measured */
} dither_result;

typedef struct bench {
    /* options */
    const char *suite, *scene_file, *out_dir, *device, *peer, *shared, *python, *flip;
    const char *images; /* --images: where the accuracy images go, NULL = nowhere */
    char scratch[2048]; /* short enough for every path made from it */
    uint32_t width, height, frames, rounds, threads;
    double budget_ms;
    int quick, json, scene_accuracy;
    glint_interp interp;
    glint_shading shading;
    /* run */
    glint_context *ctx;
    FILE *speed_jsonl, *speed_csv, *acc_jsonl, *acc_csv, *dith_jsonl, *dith_csv;
    int speed_header, acc_header, dith_header;
    int tty;
    unsigned step, steps;
    speed_result *speed;
    size_t nspeed, cap_speed;
    acc_result *acc;
    size_t nacc, cap_acc;
    dither_result *dith;
    size_t ndith, cap_dith;
    unsigned failures;
    char skipped[8][160]; /* accuracy series that could not run, and why */
    unsigned nskipped;
} bench;

static void progress(bench *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void progress(bench *b, const char *fmt, ...)
{
    if (!b->tty)
        return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "\r\033[Kglint-bench [%u/%u] ", b->step, b->steps);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fflush(stderr);
    g_progress_shown = 1;
}

/* ------------------------------------------------------------------ helpers */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    if (n == 0)
        return NAN;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static int mkdir_p(const char *path)
{
    char buf[PATH_MAX];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return bench_fail("path too long: %s", path);
    for (char *p = buf + 1;; ++p) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) && errno != EEXIST)
                return bench_fail("cannot create folder '%s': %s", buf, strerror(errno));
            *p = c;
            if (!c)
                break;
        }
    }
    return 0;
}

/* The command name found on PATH (or a path that is executable), else NULL. */
static const char *find_program(const char *name, char *buf, size_t size)
{
    if (strchr(name, '/'))
        return access(name, X_OK) == 0 ? name : NULL;
    const char *path = getenv("PATH");
    while (path && *path) {
        const char *end = strchr(path, ':');
        size_t n = end ? (size_t)(end - path) : strlen(path);
        if (n > 0 && snprintf(buf, size, "%.*s/%s", (int)n, path, name) < (int)size &&
            access(buf, X_OK) == 0)
            return buf;
        path = end ? end + 1 : NULL;
    }
    return NULL;
}

/* Runs argv (no shell) with stdout and stderr captured into *out
 * (NUL-terminated, malloc'd, may be NULL on failure). Returns the exit
 * status, 128 + signal, or -1 when it could not be started. */
static int run_capture(char *const argv[], char **out)
{
    *out = NULL;
    int fd[2];
    if (pipe(fd))
        return bench_fail("pipe: %s", strerror(errno));
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fd[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&fa, fd[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, fd[0]);
    posix_spawn_file_actions_addclose(&fa, fd[1]);
    pid_t pid;
    int e = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fd[1]);
    if (e) {
        close(fd[0]);
        return bench_fail("cannot run '%s': %s", argv[0], strerror(e));
    }
    size_t len = 0, cap = 4096;
    char *buf = malloc(cap);
    for (;;) {
        if (buf && len + 1024 > cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
            } else {
                buf = nb;
                cap *= 2;
            }
        }
        char sink[1024];
        ssize_t n = read(fd[0], buf ? buf + len : sink, buf ? cap - len - 1 : sizeof sink);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        if (buf)
            len += (size_t)n;
    }
    close(fd[0]);
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return bench_fail("waitpid: %s", strerror(errno));
    if (buf)
        buf[len] = '\0';
    *out = buf;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* The last line of text that starts with '{' (a JSON record), or NULL. */
static const char *last_json_line(const char *text)
{
    const char *found = NULL;
    for (const char *p = text; p && *p; p = strchr(p, '\n'), p = p ? p + 1 : NULL)
        if (*p == '{')
            found = p;
    return found;
}

/* Number or string value of "key" in a flat JSON line (the peer's and the
 * generator's one-line records). */
static int json_number(const char *line, const char *key, double *out)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = line ? strstr(line, pat) : NULL;
    if (!p)
        return 0;
    p += strlen(pat);
    while (*p == ' ')
        ++p;
    char *end;
    double v = strtod(p, &end);
    if (end == p)
        return 0;
    *out = v;
    return 1;
}

static int json_text(const char *line, const char *key, char *out, size_t size)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = line ? strstr(line, pat) : NULL;
    if (!p || size == 0)
        return 0;
    p += strlen(pat);
    while (*p == ' ')
        ++p;
    if (*p++ != '"')
        return 0;
    size_t n = 0;
    for (; *p && *p != '"' && *p != '\n'; ++p) {
        if (*p == '\\' && p[1])
            ++p;
        if (n + 1 < size)
            out[n++] = *p;
    }
    out[n] = '\0';
    return 1;
}

/* ------------------------------------------------------------------ records
 * A record is built once as a list of fields and written both as a JSON line
 * and as a CSV row, so the two never disagree. */

enum { FIELD_STR, FIELD_NUM, FIELD_UINT };

typedef struct field {
    const char *key;
    int type;
    const char *s;
    double d;
    uint64_t u;
} field;

#define MAX_FIELDS 64
typedef struct record {
    field f[MAX_FIELDS];
    int n;
} record;

static field *rec_add(record *r, const char *key, int type)
{
    if (r->n >= MAX_FIELDS) { /* a bench bug: fail loudly rather than drop data */
        fprintf(stderr, "glint-bench: internal error: more than %d fields\n", MAX_FIELDS);
        abort();
    }
    field *f = &r->f[r->n++];
    memset(f, 0, sizeof *f);
    f->key = key;
    f->type = type;
    return f;
}

static void rec_str(record *r, const char *key, const char *v)
{
    rec_add(r, key, FIELD_STR)->s = v;
}

static void rec_num(record *r, const char *key, double v) { rec_add(r, key, FIELD_NUM)->d = v; }

static void rec_uint(record *r, const char *key, uint64_t v)
{
    rec_add(r, key, FIELD_UINT)->u = v;
}

static void json_escaped(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; ++p) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20)
            fprintf(f, "\\u%04x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

static void rec_json(const record *r, FILE *f)
{
    fputc('{', f);
    for (int i = 0; i < r->n; ++i) {
        const field *x = &r->f[i];
        if (i)
            fputc(',', f);
        json_escaped(f, x->key);
        fputc(':', f);
        if (x->type == FIELD_STR && x->s)
            json_escaped(f, x->s);
        else if (x->type == FIELD_UINT)
            fprintf(f, "%llu", (unsigned long long)x->u);
        else if (x->type == FIELD_NUM && isfinite(x->d))
            fprintf(f, "%.9g", x->d);
        else
            fputs("null", f); /* NULL string, NaN, inf */
    }
    fputs("}\n", f);
}

static void csv_escaped(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; ++s) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void rec_csv(const record *r, FILE *f, int *header_done)
{
    if (!*header_done) {
        for (int i = 0; i < r->n; ++i)
            fprintf(f, "%s%s", i ? "," : "", r->f[i].key);
        fputc('\n', f);
        *header_done = 1;
    }
    for (int i = 0; i < r->n; ++i) {
        const field *x = &r->f[i];
        if (i)
            fputc(',', f);
        if (x->type == FIELD_STR && x->s)
            csv_escaped(f, x->s);
        else if (x->type == FIELD_UINT)
            fprintf(f, "%llu", (unsigned long long)x->u);
        else if (x->type == FIELD_NUM && !isnan(x->d))
            fprintf(f, isinf(x->d) ? "inf" : "%.9g", x->d);
    }
    fputc('\n', f);
}

static void rec_emit(bench *b, const record *r, FILE *jsonl, FILE *csv, int *header_done)
{
    if (jsonl)
        rec_json(r, jsonl);
    if (csv)
        rec_csv(r, csv, header_done);
    if (b->json) {
        clear_progress();
        rec_json(r, stdout);
        fflush(stdout);
    }
}

/* The fields every record starts with. */
static void rec_common(bench *b, record *r)
{
    r->n = 0;
    rec_str(r, "glint_version", glint_version_string());
    rec_str(r, "device", glint_context_get_device_name(b->ctx));
    rec_str(r, "driver", glint_context_get_driver_version(b->ctx));
}

static void rec_timing(record *r, const glint_timing *g)
{
    rec_uint(r, "frames", g->frames);
    rec_uint(r, "rounds", g->rounds);
    rec_num(r, "upload_ms", g->upload_ms);
    rec_num(r, "build_ms", g->build_ms);
    rec_num(r, "first_frame_ms", g->first_ms);
    rec_num(r, "frame_ms_median", g->med);
    rec_num(r, "frame_ms_min", g->min);
    rec_num(r, "frame_ms_max", g->max);
    for (int i = 0; i < STAGES; ++i)
        rec_num(r, stage_key[i], g->stage[i]);
    rec_num(r, "readback_ms", g->readback_ms);
    rec_uint(r, "vertex_light_evals", g->evals);
    rec_uint(r, "device_bytes", g->device_bytes);
    rec_uint(r, "host_rss_bytes", g->rss_bytes);
    rec_uint(r, "host_peak_rss_bytes", g->peak_rss_bytes);
}

static const char *interp_name(glint_interp i)
{
    return i == GLINT_INTERP_LINEAR ? "linear" : "perspective";
}

static const char *shading_name(glint_shading s)
{
    return s == GLINT_SHADING_PHONG ? "phong" : "gouraud";
}

/* ------------------------------------------------------------------ scenes */

/* The generated scene's path in the scratch folder, generating it with
 * gen_scene.py when it is not there yet. Generation goes to a fresh folder
 * and is renamed in place (.bin first), so an interrupted run never leaves a
 * .gltf without its data. */
static int scene_generate(bench *b, const char *kind, uint32_t tris, uint32_t lights,
                          char *path, size_t size)
{
    char name[96];
    if (strcmp(kind, "spheres") == 0)
        snprintf(name, sizeof name, "spheres_%u_%u_s1", tris, lights);
    else
        snprintf(name, sizeof name, "%s_%u", kind, tris);
    snprintf(path, size, "%s/%s.gltf", b->scratch, name);
    if (file_exists(path))
        return 0;
    if (!b->shared)
        return bench_fail("no scene generator: set GLINT_SHARED to the folder with "
                          "tools/gen_scene.py");
    char gen[PATH_MAX], tmpdir[2100], out[PATH_MAX], tbin[PATH_MAX], bin[PATH_MAX];
    snprintf(gen, sizeof gen, "%s/tools/gen_scene.py", b->shared);
    if (!file_exists(gen))
        return bench_fail("no scene generator at '%s' (GLINT_SHARED)", gen);
    snprintf(tmpdir, sizeof tmpdir, "%s/gen-XXXXXX", b->scratch);
    if (!mkdtemp(tmpdir))
        return bench_fail("cannot create a folder in '%s': %s", b->scratch, strerror(errno));
    snprintf(out, sizeof out, "%s/%s.gltf", tmpdir, name);
    snprintf(tbin, sizeof tbin, "%s/%s.bin", tmpdir, name);
    snprintf(bin, sizeof bin, "%s/%s.bin", b->scratch, name);
    char ntri[16], nlig[16];
    snprintf(ntri, sizeof ntri, "%u", tris);
    snprintf(nlig, sizeof nlig, "%u", lights);
    char *argv[] = {(char *)b->python, gen, "--kind", (char *)kind, "--triangles", ntri,
                    "--lights", nlig, "--seed", "1", "--out", out, NULL};
    char *text;
    int st = run_capture(argv, &text), rc = 0;
    const char *line = text ? last_json_line(text) : NULL;
    if (st != 0 || !line || !strstr(line, "\"valid\": true")) {
        rc = bench_fail("generating %s failed (status %d):\n%s", name, st, text ? text : "");
    } else if (rename(tbin, bin) || rename(out, path)) {
        rc = bench_fail("cannot move the generated scene into '%s': %s", b->scratch,
                        strerror(errno));
    }
    free(text);
    unlink(out);
    unlink(tbin);
    rmdir(tmpdir);
    return rc;
}

static int scene_load(bench *b, const char *path, glint_scene **s, glint_scene_info *info,
                      double *load_ms)
{
    double t0 = glint__now_ms();
    glint_result r = glint_scene_load_file(b->ctx, path, s);
    if (load_ms)
        *load_ms = glint__now_ms() - t0;
    if (r == GLINT_OK)
        r = glint_scene_get_info(*s, info);
    if (r != GLINT_OK) {
        glint_scene_destroy(*s);
        *s = NULL;
        return bench_fail("cannot load '%s': %s", path, glint_result_name(r));
    }
    return 0;
}

/* ------------------------------------------------------------------ memory */

/* The resident set now (/proc/self/statm) and the peak so far (VmHWM of
 * /proc/self/status), in bytes; 0 where /proc does not tell. */
static uint64_t rss_now(void)
{
    unsigned long long size = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f)
        return 0;
    int n = fscanf(f, "%llu %llu", &size, &resident);
    fclose(f);
    long page = sysconf(_SC_PAGESIZE);
    return n == 2 && page > 0 ? resident * (uint64_t)page : 0;
}

static uint64_t rss_peak(void)
{
    char line[256];
    unsigned long long kb = 0;
    FILE *f = fopen("/proc/self/status", "r");
    if (!f)
        return 0;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "VmHWM: %llu kB", &kb) == 1)
            break;
    fclose(f);
    return (uint64_t)kb * 1024;
}

/* ------------------------------------------------------------------ timing */

/* One round of glint: a warm-up frame, then *frames timed frames. When
 * *frames is still 0 (the first round), the count is what fits budget_ms at
 * the warm-up frame's pace, between 3 and max_frames: slow cases get fewer
 * frames, fast ones enough for a stable best. Appends the stats to st[*n]. */
static int glint_round(bench *b, glint_scene *s, glint_frame *f, const glint_render_desc *base,
                       uint32_t max_frames, double budget_ms, uint32_t *frames,
                       glint_render_stats *st, size_t *n, glint_timing *g, int first_round)
{
    glint_render_desc rd = *base;
    glint_render_stats warm = GLINT_RENDER_STATS_INIT;
    glint_result r = glint_render(b->ctx, s, &rd, f);
    if (r == GLINT_OK)
        r = glint_frame_get_stats(f, &warm);
    if (r != GLINT_OK)
        return bench_fail("render failed: %s", glint_result_name(r));
    if (first_round) {
        g->first_ms = warm.frame_ms;
        g->upload_ms = warm.upload_ms;
        g->build_ms = warm.build_ms;
        g->evals = warm.vertex_light_evals;
        g->device_bytes = warm.device_bytes;
        g->readback_ms = INFINITY;
    }
    if (*frames == 0) {
        double fit = warm.frame_ms > 0 ? budget_ms / warm.frame_ms : max_frames;
        *frames = fit >= max_frames ? max_frames : fit > 3 ? (uint32_t)fit : 3;
        if (*frames > max_frames)
            *frames = max_frames;
    }
    for (uint32_t i = 0; i < *frames; ++i) {
        glint_render_stats *si = &st[(*n)++];
        si->size = sizeof *si;
        r = glint_render(b->ctx, s, &rd, f);
        if (r == GLINT_OK)
            r = glint_frame_get_stats(f, si);
        if (r != GLINT_OK)
            return bench_fail("render failed: %s", glint_result_name(r));
    }
    glint_image img = GLINT_IMAGE_INIT;
    double t0 = glint__now_ms();
    r = glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &img);
    double rb = glint__now_ms() - t0;
    if (r != GLINT_OK)
        return bench_fail("readback failed: %s", glint_result_name(r));
    g->readback_ms = fmin(g->readback_ms, rb);
    if (first_round) { /* frame, scene and the image read back are all resident */
        g->rss_bytes = rss_now();
        g->peak_rss_bytes = rss_peak();
    }
    return 0;
}

static void timing_finish(glint_timing *g, const glint_render_stats *st, size_t n)
{
    double *tmp = malloc((n ? n : 1) * sizeof *tmp);
    g->min = g->max = n ? st[0].frame_ms : NAN;
    for (size_t i = 0; i < n; ++i) {
        g->min = fmin(g->min, st[i].frame_ms);
        g->max = fmax(g->max, st[i].frame_ms);
    }
    if (!tmp) { /* the medians are lost, not the run */
        g->med = NAN;
        for (int k = 0; k < STAGES; ++k)
            g->stage[k] = NAN;
        return;
    }
    for (size_t i = 0; i < n; ++i)
        tmp[i] = st[i].frame_ms;
    g->med = median(tmp, n);
    for (int k = 0; k < STAGES; ++k) {
        for (size_t i = 0; i < n; ++i)
            memcpy(&tmp[i], (const char *)&st[i] + stage_off[k], sizeof(double));
        g->stage[k] = median(tmp, n);
    }
    free(tmp);
}

/* One round of the peer on the same file and size, with the same frames. */
static int peer_round(bench *b, const char *scene, uint32_t w, uint32_t h, uint32_t frames,
                      double *med, double *min, double *first, char *renderer, size_t rsize)
{
    char sw[16], sh[16], sf[16], st[16];
    snprintf(sw, sizeof sw, "%u", w);
    snprintf(sh, sizeof sh, "%u", h);
    snprintf(sf, sizeof sf, "%u", frames);
    snprintf(st, sizeof st, "%u", b->threads);
    char *argv[] = {(char *)b->peer, (char *)scene, "--width", sw, "--height", sh,
                    "--frames", sf, "--threads", st, NULL};
    char *text;
    int status = run_capture(argv, &text), rc = 0;
    const char *line = text ? last_json_line(text) : NULL;
    if (status != 0 || !json_number(line, "frame_ms_min", min) ||
        !json_number(line, "frame_ms_median", med)) {
        rc = bench_fail("gl-peer on '%s' failed (status %d):\n%s", scene, status,
                        text ? text : "");
    } else {
        if (!json_number(line, "first_frame_ms", first))
            *first = NAN;
        if (!json_text(line, "renderer", renderer, rsize))
            snprintf(renderer, rsize, "unknown");
    }
    free(text);
    return rc;
}

/* A new zeroed element at the end of a growing array (*arr, *n of *cap
 * elements of size bytes), or NULL when out of memory. */
static void *push_zeroed(void **arr, size_t *n, size_t *cap, size_t size, size_t first)
{
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : first;
        void *p = realloc(*arr, c * size);
        if (!p)
            return NULL;
        *arr = p;
        *cap = c;
    }
    void *r = (char *)*arr + (*n)++ * size;
    memset(r, 0, size);
    return r;
}

/* ------------------------------------------------------------------ speed cases */

/* The rendered case: scene file, generator kind and nominal triangle count
 * (NULL when the scene is a given file), counts, size and render modes. */
static void rec_case(record *r, const char *scene, const char *kind, uint32_t nominal,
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

static speed_result *speed_push(bench *b)
{
    void *arr = b->speed;
    speed_result *r = push_zeroed(&arr, &b->nspeed, &b->cap_speed, sizeof *r, 16);
    b->speed = arr;
    return r;
}

static void speed_record(bench *b, const speed_result *c)
{
    record r;
    rec_common(b, &r);
    rec_str(&r, "sweep", c->sweep);
    rec_str(&r, "case", c->name);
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
static int speed_measure(bench *b, speed_result *c)
{
    glint_scene *s = NULL;
    glint_frame *f = NULL;
    glint_render_stats *st = NULL;
    double *pmed = NULL;
    int rc = -1;
    progress(b, "%s %s: loading", c->sweep, c->name);
    if (scene_load(b, c->scene, &s, &c->info, &c->load_ms))
        goto done;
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
    uint32_t frames = 0;
    size_t n = 0;
    c->p.ok = b->peer != NULL;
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
        if (peer_round(b, c->scene, c->width, c->height, frames, &pmed[round], &mn, &first,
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
static void speed_case(bench *b, const char *sweep, const char *kind, uint32_t tris,
                       uint32_t lights, uint32_t w, uint32_t h)
{
    b->step++;
    speed_result *c = speed_push(b);
    if (!c) {
        bench_fail("out of memory");
        b->failures++;
        return;
    }
    c->sweep = sweep;
    c->kind = kind;
    c->nominal = tris;
    c->width = w;
    c->height = h;
    const char *unit = tris >= 1000000 && tris % 1000000 == 0 ? "M" : tris % 1000 == 0 ? "k" : "";
    uint32_t shown = *unit == 'M' ? tris / 1000000 : *unit == 'k' ? tris / 1000 : tris;
    snprintf(c->name, sizeof c->name, "%s-%u%s-%uL-%ux%u", kind, shown, unit, lights, w, h);
    progress(b, "%s %s: generating the scene", sweep, c->name);
    if (scene_generate(b, kind, tris, lights, c->scene, sizeof c->scene)) {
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

typedef struct sweep_point {
    uint32_t tris, lights, w, h;
} sweep_point;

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

typedef struct sweep {
    const char *name;
    const char *kind; /* gen_scene.py --kind */
    const sweep_point *points, *quick;
    size_t n, nquick;
    int peer; /* gl-peer beside glint (when given) */
} sweep;

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))
static const sweep sweeps[] = {
    {"triangles", "spheres", sweep_triangles, quick_triangles, COUNT(sweep_triangles),
     COUNT(quick_triangles), 1},
    {"lights", "spheres", sweep_lights, quick_lights, COUNT(sweep_lights), COUNT(quick_lights),
     1},
    {"resolution", "spheres", sweep_resolution, quick_resolution, COUNT(sweep_resolution),
     COUNT(quick_resolution), 1},
    {"scale", "tess-quad", sweep_scale, quick_scale, COUNT(sweep_scale), COUNT(quick_scale), 0}};

static size_t sweep_size(const bench *b, const sweep *sw) { return b->quick ? sw->nquick : sw->n; }

static void run_sweep(bench *b, const sweep *sw)
{
    const sweep_point *p = b->quick ? sw->quick : sw->points;
    const char *peer = b->peer;
    if (!sw->peer)
        b->peer = NULL;
    for (size_t i = 0; i < sweep_size(b, sw); ++i)
        speed_case(b, sw->name, sw->kind, p[i].tris, p[i].lights, p[i].w, p[i].h);
    b->peer = peer;
}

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
} acc_series;

static const acc_series series_list[] = {
    {"quad-gouraud", "quad, Gouraud", "tess-quad", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_GOURAUD, GLINT_SPECULAR_MODEL_BLINN},
    {"quad-linear", "quad, Gouraud, screen-linear", "tess-quad", GLINT_INTERP_LINEAR,
     GLINT_SHADING_GOURAUD, GLINT_SPECULAR_MODEL_BLINN},
    {"quad-phong-specular", "quad, Gouraud, Phong specular", "tess-quad",
     GLINT_INTERP_PERSPECTIVE, GLINT_SHADING_GOURAUD, GLINT_SPECULAR_MODEL_PHONG},
    {"quad-per-pixel", "quad, per-pixel", "tess-quad", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_PHONG, GLINT_SPECULAR_MODEL_BLINN},
    {"spheres-gouraud", "spheres, Gouraud", "spheres", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_GOURAUD, GLINT_SPECULAR_MODEL_BLINN},
    {"spheres-per-pixel", "spheres, per-pixel", "spheres", GLINT_INTERP_PERSPECTIVE,
     GLINT_SHADING_PHONG, GLINT_SPECULAR_MODEL_BLINN},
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

/* FLIP's default observer: 0.7 m from a 0.7 m wide 3840-pixel display. */
#define FLIP_PPD (3840 * M_PI / 180)

/* A PNG of rgb in the scratch folder (its path into path), for FLIP. */
static int scratch_png(bench *b, const char *what, const uint8_t *rgb, uint32_t w, uint32_t h,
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
static double flip_run(bench *b, const char *ref_png, const uint8_t *rgb, uint32_t w, uint32_t h,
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

static void note_skipped(bench *b, const char *series, const char *why)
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

static size_t accuracy_steps(const bench *b)
{
    return b->quick ? COUNT(quick_quad_levels) + COUNT(quick_sphere_levels)
                    : COUNT(quad_levels) + COUNT(sphere_levels);
}

/* Level by level, each scene loaded once and drawn in every series of its kind. */
static void run_accuracy(bench *b)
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
            if (scene_generate(b, kinds[k], lv[l], 8, path, sizeof path) ||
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
static void run_scene(bench *b)
{
    b->step++;
    speed_result *c = speed_push(b);
    if (!c) {
        bench_fail("out of memory");
        b->failures++;
        return;
    }
    c->sweep = "scene";
    c->width = b->width;
    c->height = b->height;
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
    acc_series se = {"scene", "scene", NULL, b->interp, b->shading, s->settings.specular};
    ref_cache rc;
    memset(&rc, 0, sizeof rc);
    if (acc_point(b, &rc, s, &info, &se, b->scene_file, NULL, 0, b->width, b->height))
        b->failures++;
    ref_cache_free(&rc);
    glint_scene_destroy(s);
}

/* ------------------------------------------------------------------ models
 * Every model of $GLINT_SHARED/models with at least MODEL_MIN_TRIANGLES
 * triangles (the real files people have: small scenes, where the fixed
 * per-pixel costs of a 1080p frame are most of it), at 1920x1080, with
 * gl-peer side by side when given. A folder's first .gltf or .glb, in name
 * order. */

#define MODEL_MIN_TRIANGLES 1000
#define MODELS_MAX 64

static int name_cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The model files (malloc'd paths, sorted), at most MODELS_MAX. */
static size_t model_files(const bench *b, char **out)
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
static void run_models(bench *b, char **files, size_t n)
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
            if (speed_measure(b, c))
                b->failures++;
            else
                speed_record(b, c);
        }
        free(files[i]);
    }
}

/* ------------------------------------------------------------------ dither
 * The output stage: each dither method at 1, 2 and 4 bits per channel on the
 * demo scene's render (smooth shading, soft light pools, highlights above 1
 * that clamp), its error after the eye's low-pass (eye.h) and unfiltered,
 * in linear light, against its time. The continuous image is the render's
 * linear radiance, clamped (sat(u)), the target of every method. */

#define DITHER_SCENE "scenes/demo.gltf"

static const dither_method dither_methods[] = {
    {GLINT_DITHER_NONE, GLINT_DOMAIN_DISPLAY, "none", "none (nearest code)"},
    {GLINT_DITHER_FS, GLINT_DOMAIN_DISPLAY, "fs", "Floyd-Steinberg"},
    {GLINT_DITHER_FS, GLINT_DOMAIN_LINEAR, "fs-linear", "Floyd-Steinberg, linear light"},
    {GLINT_DITHER_JJN, GLINT_DOMAIN_DISPLAY, "jjn", "Jarvis-Judice-Ninke"},
    {GLINT_DITHER_STUCKI, GLINT_DOMAIN_DISPLAY, "stucki", "Stucki"},
    {GLINT_DITHER_SIERRA, GLINT_DOMAIN_DISPLAY, "sierra", "Sierra"},
    {GLINT_DITHER_ATKINSON, GLINT_DOMAIN_DISPLAY, "atkinson", "Atkinson"},
    {GLINT_DITHER_BAYER, GLINT_DOMAIN_DISPLAY, "bayer", "Bayer 8x8"},
    {GLINT_DITHER_RANDOM, GLINT_DOMAIN_DISPLAY, "random", "random (seed 1)"},
    {GLINT_DITHER_HALFTONE2, GLINT_DOMAIN_DISPLAY, "halftone2", "halftone 2x2"},
    {GLINT_DITHER_HALFTONE3, GLINT_DOMAIN_DISPLAY, "halftone3", "halftone 3x3"},
    {GLINT_DITHER_HALFTONE4, GLINT_DOMAIN_DISPLAY, "halftone4", "halftone 4x4"},
};
static const uint32_t dither_bits[] = {1, 2, 4};

static size_t dither_steps(const bench *b) { return COUNT(dither_methods) * COUNT(dither_bits); }

static void dither_size(const bench *b, uint32_t *w, uint32_t *h)
{
    /* 640x360: FLIP of the 4x4 halftone (2560x1440) stays at a few seconds */
    *w = b->quick ? 320 : 640;
    *h = b->quick ? 180 : 360;
}

static dither_result *dither_push(bench *b)
{
    void *arr = b->dith;
    dither_result *r = push_zeroed(&arr, &b->ndith, &b->cap_dith, sizeof *r, 64);
    b->dith = arr;
    return r;
}

static void dither_record(bench *b, const dither_result *d)
{
    record r;
    rec_common(b, &r);
    rec_str(&r, "scene", DITHER_SCENE);
    rec_str(&r, "method", d->m->name);
    rec_str(&r, "label", d->m->label);
    rec_str(&r, "domain", d->m->domain == GLINT_DOMAIN_LINEAR ? "linear" : "display");
    rec_uint(&r, "bits", d->bits);
    rec_uint(&r, "seed", 1);
    rec_uint(&r, "width", d->width);
    rec_uint(&r, "height", d->height);
    rec_uint(&r, "out_width", d->out_width);
    rec_uint(&r, "out_height", d->out_height);
    rec_uint(&r, "frames", d->frames);
    rec_num(&r, "output_ms_min", d->output_ms);
    rec_num(&r, "output_ms_median", d->output_med);
    rec_num(&r, "frame_ms_min", d->frame_ms);
    rec_num(&r, "encode_ms_min", d->encode_ms);
    rec_uint(&r, "encode_same", (uint64_t)d->same);
    rec_num(&r, "eye_sigma_px", BENCH_EYE_SIGMA_PX);
    rec_num(&r, "mean_error", d->err.mean);
    rec_num(&r, "rms", d->err.rms);
    rec_num(&r, "psnr_db", d->err.psnr_db);
    rec_num(&r, "eye_rms", d->err.eye_rms);
    rec_num(&r, "eye_psnr_db", d->err.eye_psnr_db);
    rec_num(&r, "flip_mean", d->flip);
    rec_emit(b, &r, b->dith_jsonl, b->dith_csv, &b->dith_header);
}

/* One method at one bit depth: timed renders, then glint_image_encode of the
 * same linear image (timed, bytes compared), the errors and FLIP. */
static int dither_point(bench *b, glint_scene *s, glint_frame *f, const float *linear,
                        const float *planes, char *ref_png, const uint8_t *ref8,
                        const dither_method *m, uint32_t bits, uint32_t w, uint32_t h)
{
    dither_result *d = dither_push(b);
    if (!d)
        return bench_fail("out of memory");
    d->m = m;
    d->bits = bits;
    d->width = w;
    d->height = h;
    d->flip = NAN;
    glint_encode_desc ed = GLINT_ENCODE_DESC_INIT;
    ed.bits = bits;
    ed.dither = m->dither;
    ed.domain = m->domain;
    ed.seed = 1;
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.encode = &ed;
    glint_post_params p;
    uint8_t *enc = NULL;
    int ret = -1;
    if (glint__post_params(NULL, &ed, &p) != GLINT_OK) {
        bench_fail("dither %s: bad parameters", m->name);
        goto done;
    }
    progress(b, "dither %s %u bit%s: rendering", m->name, bits, bits > 1 ? "s" : "");
    glint_render_stats st = GLINT_RENDER_STATS_INIT;
    double out[100];
    uint32_t frames = b->frames < COUNT(out) ? b->frames : (uint32_t)COUNT(out);
    d->frame_ms = d->output_ms = INFINITY;
    for (uint32_t i = 0; i <= frames; ++i) { /* the first one warms up (tables, buffers) */
        glint_result r = glint_render(b->ctx, s, &rd, f);
        if (r == GLINT_OK)
            r = glint_frame_get_stats(f, &st);
        if (r != GLINT_OK) {
            bench_fail("dither %s: render failed: %s", m->name, glint_result_name(r));
            goto done;
        }
        if (i == 0)
            continue;
        out[i - 1] = st.output_ms;
        d->output_ms = fmin(d->output_ms, st.output_ms);
        d->frame_ms = fmin(d->frame_ms, st.frame_ms);
    }
    d->frames = frames;
    d->output_med = median(out, frames);
    glint_image img = GLINT_IMAGE_INIT;
    glint_result r = glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &img);
    if (r != GLINT_OK) {
        bench_fail("dither %s: readback failed: %s", m->name, glint_result_name(r));
        goto done;
    }
    d->out_width = img.width;
    d->out_height = img.height;
    progress(b, "dither %s %u bit%s: glint_image_encode", m->name, bits, bits > 1 ? "s" : "");
    d->encode_ms = INFINITY;
    for (uint32_t i = 0; i <= frames; ++i) {
        glint_free(b->ctx, enc);
        enc = NULL;
        uint32_t ow, oh;
        double t0 = glint__now_ms();
        r = glint_image_encode(b->ctx, &ed, w, h, linear, &enc, &ow, &oh);
        double t = glint__now_ms() - t0;
        if (r != GLINT_OK) {
            bench_fail("dither %s: glint_image_encode failed: %s", m->name,
                       glint_result_name(r));
            goto done;
        }
        if (i > 0)
            d->encode_ms = fmin(d->encode_ms, t);
    }
    d->same = memcmp(enc, img.data, (size_t)img.width * img.height * 3) == 0;
    if (!d->same)
        bench_warn("dither %s %u bits: glint_image_encode and glint_render differ", m->name,
                   bits);
    progress(b, "dither %s %u bit%s: error", m->name, bits, bits > 1 ? "s" : "");
    if (bench_eye_post(&p, img.data, w, h, planes, BENCH_EYE_SIGMA_PX, &d->err)) {
        bench_fail("out of memory");
        goto done;
    }
    /* FLIP of a halftone would be its n times larger image at n times the
     * pixels per degree (the same picture): FLIP's filters grow with the ppd,
     * 25 s for the 4x4 cells of 640x360 here, so the halftones go without */
    if (b->flip && img.width == w && !ref_png[0])
        scratch_png(b, "dither-reference", ref8, w, h, ref_png, PATH_MAX);
    progress(b, "dither %s %u bit%s: FLIP", m->name, bits, bits > 1 ? "s" : "");
    if (img.width == w && ref_png[0])
        d->flip = flip_run(b, ref_png, img.data, w, h, FLIP_PPD);
    if (b->images) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/dither_%s_%ubit.png", b->images, m->name, bits);
        glint_png_write(b->ctx, path, img.width, img.height, img.data);
    }
    dither_record(b, d);
    ret = 0;
done:
    glint_free(b->ctx, enc);
    if (ret)
        b->ndith--;
    return ret;
}

static void run_dither(bench *b)
{
    uint32_t w, h;
    dither_size(b, &w, &h);
    glint_scene *s = NULL;
    glint_frame *f = NULL;
    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    float *linear = NULL, *planes = NULL;
    uint8_t *ref8 = NULL;
    char ref_png[PATH_MAX] = ""; /* the 8-bit plain encode, for FLIP */
    if (scene_load(b, DITHER_SCENE, &s, &info, NULL)) {
        note_skipped(b, "dither", "cannot load " DITHER_SCENE " (run from the source tree)");
        b->failures++;
        return;
    }
    glint_frame_desc fd = {sizeof(glint_frame_desc), w, h};
    glint_image img = GLINT_IMAGE_INIT;
    glint_result r = glint_frame_create(b->ctx, &fd, &f);
    if (r == GLINT_OK)
        r = glint_render(b->ctx, s, NULL, f);
    size_t plane = (size_t)w * h;
    if (r == GLINT_OK && (!(linear = malloc(plane * 3 * sizeof *linear)) ||
                          !(planes = malloc(plane * 3 * sizeof *planes)) ||
                          !(ref8 = malloc(plane * 3))))
        r = GLINT_ERROR_OUT_OF_MEMORY;
    if (r == GLINT_OK && (r = glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &img)) == GLINT_OK)
        memcpy(ref8, img.data, plane * 3);
    if (r == GLINT_OK && (r = glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &img)) == GLINT_OK) {
        memcpy(linear, img.data, plane * 3 * sizeof *linear);
        for (size_t i = 0; i < plane; ++i) /* the post stage's R, G, B planes */
            for (int c = 0; c < 3; ++c)
                planes[c * plane + i] = linear[3 * i + (size_t)c];
    }
    if (r != GLINT_OK) {
        bench_fail("dither: the continuous image: %s", glint_result_name(r));
        b->failures++;
    } else {
        for (size_t k = 0; k < COUNT(dither_bits); ++k)
            for (size_t i = 0; i < COUNT(dither_methods); ++i) {
                b->step++;
                if (dither_point(b, s, f, linear, planes, ref_png, ref8, &dither_methods[i],
                                 dither_bits[k], w, h))
                    b->failures++;
            }
    }
    if (ref_png[0])
        unlink(ref_png);
    free(ref8);
    free(planes);
    free(linear);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
}

/* ------------------------------------------------------------------ outputs */

static FILE *open_out(const bench *b, const char *name)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", b->out_dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        bench_fail("cannot write '%s': %s", path, strerror(errno));
    return f;
}

static int close_out(const bench *b, FILE *f, const char *name)
{
    if (f && (fflush(f) || ferror(f) | fclose(f)))
        return bench_fail("writing '%s/%s' failed", b->out_dir, name);
    return 0;
}

static void dat_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, " %.6g", v);
    else
        fputs(" nan", f); /* gnuplot skips it */
}

/* dither.dat: one block per bit depth, one row per method (its index in
 * dither_methods, for the point type, and its name, for the label). */
static int write_dither_dat(bench *b)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/dither.dat", b->out_dir);
    if (b->ndith == 0) {
        unlink(path);
        return 0;
    }
    FILE *f = open_out(b, "dither.dat");
    if (!f)
        return -1;
    fprintf(f, "# glint-bench dither (%s, %s, glint %s); %s at %u x %u; linear light, eye: "
               "Gaussian sigma %.2g px\n",
            glint_context_get_device_name(b->ctx), glint_context_get_driver_version(b->ctx),
            glint_version_string(), DITHER_SCENE, b->dith[0].width, b->dith[0].height,
            BENCH_EYE_SIGMA_PX);
    fputs("# columns: output_ms_min eye_psnr_db psnr_db eye_rms rms flip_mean encode_ms_min "
          "method_index method\n", f);
    int blocks = 0;
    for (size_t k = 0; k < COUNT(dither_bits); ++k) {
        uint32_t bits = dither_bits[k];
        int any = 0;
        for (size_t i = 0; i < b->ndith; ++i)
            any |= b->dith[i].bits == bits;
        if (!any)
            continue;
        fprintf(f, "%s\"%u bit%s\" eye_psnr psnr eye_rms rms flip encode index method\n",
                blocks++ ? "\n\n" : "", bits, bits > 1 ? "s" : "");
        for (size_t i = 0; i < b->ndith; ++i) {
            const dither_result *d = &b->dith[i];
            if (d->bits != bits)
                continue;
            dat_num(f, d->output_ms);
            dat_num(f, d->err.eye_psnr_db);
            dat_num(f, d->err.psnr_db);
            dat_num(f, d->err.eye_rms);
            dat_num(f, d->err.rms);
            dat_num(f, d->flip);
            dat_num(f, d->encode_ms);
            fprintf(f, " %d %s\n", (int)(d->m - dither_methods), d->m->name);
        }
    }
    return close_out(b, f, "dither.dat");
}

/* Gnuplot data for bench/charts.gp: sweep-NAME.dat per sweep (x, glint min
 * and median, peer min and median, ratio, stage medians, then device memory,
 * host resident set and its peak in MiB, triangles and megapixels) and accuracy.dat
 * (one block per series, its label as the column header). */
static int write_dat(bench *b)
{
    int rc = 0;
    for (size_t s = 0; s < COUNT(sweeps); ++s) {
        char name[64];
        snprintf(name, sizeof name, "sweep-%s.dat", sweeps[s].name);
        size_t n = 0;
        for (size_t i = 0; i < b->nspeed; ++i)
            n += b->speed[i].ok && strcmp(b->speed[i].sweep, sweeps[s].name) == 0;
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", b->out_dir, name);
        if (n == 0) { /* not run: no stale data for the chart */
            unlink(path);
            continue;
        }
        FILE *f = open_out(b, name);
        if (!f)
            return -1;
        fprintf(f, "# glint-bench sweep '%s' (%s, %s, glint %s)\n", sweeps[s].name,
                glint_context_get_device_name(b->ctx), glint_context_get_driver_version(b->ctx),
                glint_version_string());
        fprintf(f, "x glint_min glint_median peer_min peer_median peer_ratio");
        for (int k = 0; k < STAGES; ++k)
            fprintf(f, " %s", stage_key[k]);
        fprintf(f, " device_mib host_rss_mib host_peak_rss_mib triangles megapixels\n");
        for (size_t i = 0; i < b->nspeed; ++i) {
            const speed_result *c = &b->speed[i];
            if (!c->ok || strcmp(c->sweep, sweeps[s].name) != 0)
                continue;
            double x = s == 0   ? c->info.triangles
                       : s == 1 ? c->info.lights
                                : c->width * (double)c->height / 1e6;
            dat_num(f, x);
            dat_num(f, c->g.min);
            dat_num(f, c->g.med);
            dat_num(f, c->p.ok ? c->p.min : NAN);
            dat_num(f, c->p.ok ? c->p.med : NAN);
            dat_num(f, c->p.ok ? c->p.min / c->g.min : NAN);
            for (int k = 0; k < STAGES; ++k)
                dat_num(f, c->g.stage[k]);
            dat_num(f, c->g.device_bytes / 1048576.0);
            dat_num(f, c->g.rss_bytes ? c->g.rss_bytes / 1048576.0 : NAN);
            dat_num(f, c->g.peak_rss_bytes ? c->g.peak_rss_bytes / 1048576.0 : NAN);
            dat_num(f, c->info.triangles);
            dat_num(f, c->width * (double)c->height / 1e6);
            fputc('\n', f);
        }
        rc |= close_out(b, f, name);
    }
    rc |= write_dither_dat(b);
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/accuracy.dat", b->out_dir);
    if (b->nacc == 0) {
        unlink(path);
        return rc;
    }
    FILE *f = open_out(b, "accuracy.dat");
    if (!f)
        return -1;
    fprintf(f, "# glint-bench accuracy (%s, %s, glint %s); %u x %u against the float64 truth\n",
            glint_context_get_device_name(b->ctx), glint_context_get_driver_version(b->ctx),
            glint_version_string(), b->acc[0].width, b->acc[0].height);
    fputs("# columns (_in: away from silhouettes): frame_ms_min psnr_db psnr_in_db max_steps "
          "max_in_steps over1 over1_in over8 over8_in flip_mean triangles frame_ms_median\n", f);
    int blocks = 0;
    for (size_t i = 0; i < b->nacc; ++i) {
        const char *se = b->acc[i].series;
        int seen = 0;
        for (size_t j = 0; j < i; ++j)
            seen |= strcmp(b->acc[j].series, se) == 0;
        if (seen)
            continue;
        fprintf(f, "%s\"%s\" psnr psnr_in max max_in over1 over1_in over8 over8_in flip "
                   "triangles median\n", blocks++ ? "\n\n" : "", b->acc[i].label);
        for (size_t j = i; j < b->nacc; ++j) {
            const acc_result *a = &b->acc[j];
            if (strcmp(a->series, se) != 0)
                continue;
            const bench_error *e = &a->err;
            dat_num(f, a->g.min);
            dat_num(f, e->all.psnr_db);
            dat_num(f, e->interior.psnr_db);
            dat_num(f, e->all.max_steps);
            dat_num(f, e->interior.max_steps);
            dat_num(f, e->all.over1);
            dat_num(f, e->interior.over1);
            dat_num(f, e->all.over8);
            dat_num(f, e->interior.over8);
            dat_num(f, a->flip);
            dat_num(f, a->info.triangles);
            dat_num(f, a->g.med);
            fputc('\n', f);
        }
    }
    return rc | close_out(b, f, "accuracy.dat");
}

static void summary(bench *b, FILE *f)
{
    if (b->nspeed) {
        fprintf(f, "\nspeed (%s, %s, glint %s; ms: best / median of %u round%s)\n",
                glint_context_get_device_name(b->ctx), glint_context_get_driver_version(b->ctx),
                glint_version_string(), b->rounds, b->rounds == 1 ? "" : "s");
        fprintf(f, "%-10s %-28s %9s %6s %15s | %6s %6s %5s %6s %6s %6s %6s | %7s %8s | %15s "
                   "%6s | %8s %8s\n",
                "sweep", "case", "triangles", "lights", "glint ms", "vertex", "setup", "bin",
                "raster", "shade", "output", "readbk", "Mtri/s", "Mev/s vx", "gl-peer ms",
                "ratio", "dev MiB", "RSS MiB");
        for (size_t i = 0; i < b->nspeed; ++i) {
            const speed_result *c = &b->speed[i];
            if (!c->ok) {
                fprintf(f, "%-10s %-28s failed\n", c->sweep, c->name);
                continue;
            }
            char g[32], p[32] = "-", ratio[16] = "-";
            snprintf(g, sizeof g, "%.1f / %.1f", c->g.min, c->g.med);
            if (c->p.ok) {
                snprintf(p, sizeof p, "%.1f / %.1f", c->p.min, c->p.med);
                snprintf(ratio, sizeof ratio, "%.2f", c->p.min / c->g.min);
            }
            fprintf(f, "%-10s %-28s %9u %6u %15s | %6.1f %6.1f %5.1f %6.1f %6.1f %6.1f %6.1f | "
                       "%7.1f %8.1f | %15s %6s | %8.1f %8.1f\n",
                    c->sweep, c->name, c->info.triangles, c->info.lights, g, c->g.stage[0],
                    c->g.stage[1], c->g.stage[2], c->g.stage[3], c->g.stage[4], c->g.stage[5],
                    c->g.readback_ms, c->info.triangles / (c->g.med * 1e3),
                    c->g.stage[0] > 0 ? (double)c->g.evals / (c->g.stage[0] * 1e3) : 0.0, p, ratio,
                    c->g.device_bytes / 1048576.0, c->g.rss_bytes / 1048576.0);
        }
        fprintf(f, "ratio = gl-peer best / glint best (> 1: glint faster)%s\n",
                b->peer ? "" : "; gl-peer not run (set GLINT_PEER=path)");
        fprintf(f, "dev MiB = device memory the render needs; RSS = host resident set after "
                   "the case's first round\n");
    }
    if (b->nacc) {
        fprintf(f, "\naccuracy (%u x %u against the float64 truth; steps of 8-bit sRGB)\n",
                b->acc[0].width, b->acc[0].height);
        fprintf(f, "%-20s %9s %8s | %6s %6s | %4s %4s | %8s %8s | %8s %8s | %7s\n", "series",
                "triangles", "ms best", "PSNR", "inner", "max", "in", ">1 step", "inner",
                ">8 steps", "inner", "FLIP");
        for (size_t i = 0; i < b->nacc; ++i) {
            const acc_result *a = &b->acc[i];
            const bench_error *e = &a->err;
            fprintf(f, "%-20s %9u %8.2f | %6.2f %6.2f | %4u %4u | %7.3f%% %7.3f%% | %7.3f%% "
                       "%7.3f%% | %7.5f\n",
                    a->series, a->info.triangles, a->g.min, e->all.psnr_db, e->interior.psnr_db,
                    e->all.max_steps, e->interior.max_steps, 100 * e->all.over1,
                    100 * e->interior.over1, 100 * e->all.over8, 100 * e->interior.over8,
                    a->flip);
        }
        fputs("PSNR in dB; inner, in: the pixels away from silhouettes (not supersampled)\n", f);
        if (!b->flip)
            fprintf(f, "FLIP not measured: no flip command (pip install flip-evaluator)\n");
    }
    if (b->ndith) {
        fprintf(f, "\ndither (%s at %u x %u; error in linear light, peak 1; eye: Gaussian "
                   "sigma %.2g px)\n",
                DITHER_SCENE, b->dith[0].width, b->dith[0].height, BENCH_EYE_SIGMA_PX);
        fprintf(f, "%-12s %4s | %8s %8s %8s %9s | %8s %8s | %8s %8s | %9s %7s\n", "method",
                "bits", "post ms", "median", "frame", "encode ms", "eye PSNR", "PSNR",
                "eye RMS", "RMS", "mean", "FLIP");
        for (size_t i = 0; i < b->ndith; ++i) {
            const dither_result *d = &b->dith[i];
            fprintf(f, "%-12s %4u | %8.2f %8.2f %8.2f %9.2f | %8.2f %8.2f | %8.5f %8.5f | "
                       "%+9.5f %7.4f\n",
                    d->m->name, d->bits, d->output_ms, d->output_med, d->frame_ms, d->encode_ms,
                    d->err.eye_psnr_db, d->err.psnr_db, d->err.eye_rms, d->err.rms, d->err.mean,
                    d->flip);
        }
        fputs("post ms: the output stage's device time in glint_render (best, median); encode "
              "ms: glint_image_encode\n(upload, post stage, readback); mean: shown - wanted "
              "light; FLIP against the 8-bit plain encode (not of halftones)\n", f);
        if (!b->flip)
            fprintf(f, "FLIP not measured: no flip command (pip install flip-evaluator)\n");
    }
    for (unsigned i = 0; i < b->nskipped; ++i)
        fprintf(f, "skipped %s\n", b->skipped[i]);
}

/* ------------------------------------------------------------------ main */

static const char usage[] =
    "usage: glint-bench [--suite NAME | --scene FILE [--accuracy]] [options]\n"
    "\n"
    "Times glint (and gl-peer, when given) on generated scenes and charts glint's\n"
    "error against a float64 truth. make bench runs the default suite.\n"
    "\n"
    "suites:\n"
    "  default      speed and accuracy (the default)\n"
    "  speed        the three sweeps: triangles, lights, resolution\n"
    "  triangles    10k..4M triangles, 8 lights, 1920x1080 (spheres scene)\n"
    "  lights       1..4096 lights, 100k triangles, 1920x1080\n"
    "  resolution   640x480..3840x2160, 100k triangles, 8 lights\n"
    "  accuracy     tessellation levels of the quad and of the spheres scene, 1280x720\n"
    "  dither       every dither method at 1, 2 and 4 bits on the demo render, 640x360:\n"
    "               eye-filtered error against the output stage's time\n"
    "  models       every model of $GLINT_SHARED/models with at least 1000 triangles,\n"
    "               1920x1080, gl-peer side by side (in default)\n"
    "  scale        not in default: the tess-quad at 8192x8192 and 16384x16384, and\n"
    "               with 10M triangles at 1920x1080 (minutes, ~6 GB of host memory)\n"
    "Every speed case records the device memory its render needs and the host's\n"
    "resident set (bench.jsonl: device_bytes, host_rss_bytes, host_peak_rss_bytes).\n"
    "\n"
    "options:\n"
    "  --scene FILE        time one scene file instead of a suite\n"
    "  --accuracy          with --scene: also its error (planes and spheres only)\n"
    "  --width W, --height H   image size for --scene (default 1920 x 1080)\n"
    "  --interp MODE       perspective (default) or linear, for --scene and the sweeps\n"
    "  --shading MODE      gouraud (default) or phong (per pixel), likewise\n"
    "  --frames N          timed frames per round after a warm-up (default 10)\n"
    "  --rounds R          glint / gl-peer rounds per case, interleaved (default 2)\n"
    "  --budget S          seconds of timed frames per round and renderer before the\n"
    "                      frame count is cut (to at least 3; default 3)\n"
    "  --out DIR           write bench.jsonl, bench.csv, accuracy.jsonl, accuracy.csv,\n"
    "                      dither.jsonl, dither.csv and the gnuplot data\n"
    "                      (bench/charts.gp) into DIR\n"
    "  --json              also print the JSON lines on stdout (summary on stderr)\n"
    "  --images DIR        write each accuracy image and its truth, and each dither\n"
    "                      image, as PNG into DIR\n"
    "  --peer PATH         gl-peer binary (default $GLINT_PEER); --no-peer: none\n"
    "  --device SEL        OpenCL device (default $GLINT_DEVICE, else the first CPU)\n"
    "  --quick             a fast smoke run (also BENCH_QUICK=1)\n"
    "  -h, --help          print this text\n"
    "\n"
    "environment: GLINT_SHARED (default ../shared: tools/gen_scene.py), GLINT_PEER,\n"
    "GLINT_DEVICE, BENCH_QUICK, GLINT_BENCH_SCRATCH (generated scenes, default\n"
    "$TMPDIR/glint-bench), PYTHON (default python3), FLIP (flip command of\n"
    "flip-evaluator, default flip on PATH; 'none' skips FLIP).\n";

enum {
    OPT_SUITE = 256,
    OPT_SCENE,
    OPT_ACCURACY,
    OPT_WIDTH,
    OPT_HEIGHT,
    OPT_INTERP,
    OPT_SHADING,
    OPT_FRAMES,
    OPT_ROUNDS,
    OPT_BUDGET,
    OPT_OUT,
    OPT_JSON,
    OPT_PEER,
    OPT_NO_PEER,
    OPT_DEVICE,
    OPT_QUICK,
    OPT_IMAGES
};

static int parse_uint(const char *s, unsigned long lo, unsigned long hi, uint32_t *out)
{
    char *end;
    errno = 0;
    unsigned long v = strtoul(s, &end, 10);
    if (!*s || *end || errno || v < lo || v > hi || *s == '-')
        return 0;
    *out = (uint32_t)v;
    return 1;
}

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("glint-bench: error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputs("\nTry 'glint-bench --help'.\n", stderr);
    va_end(ap);
    return EXIT_USAGE;
}

static int parse_args(bench *b, int argc, char **argv)
{
    static const struct option opts[] = {
        {"suite", required_argument, NULL, OPT_SUITE},
        {"scene", required_argument, NULL, OPT_SCENE},
        {"accuracy", no_argument, NULL, OPT_ACCURACY},
        {"width", required_argument, NULL, OPT_WIDTH},
        {"height", required_argument, NULL, OPT_HEIGHT},
        {"interp", required_argument, NULL, OPT_INTERP},
        {"shading", required_argument, NULL, OPT_SHADING},
        {"frames", required_argument, NULL, OPT_FRAMES},
        {"rounds", required_argument, NULL, OPT_ROUNDS},
        {"budget", required_argument, NULL, OPT_BUDGET},
        {"out", required_argument, NULL, OPT_OUT},
        {"json", no_argument, NULL, OPT_JSON},
        {"peer", required_argument, NULL, OPT_PEER},
        {"no-peer", no_argument, NULL, OPT_NO_PEER},
        {"device", required_argument, NULL, OPT_DEVICE},
        {"quick", no_argument, NULL, OPT_QUICK},
        {"images", required_argument, NULL, OPT_IMAGES},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    int frames_set = 0, rounds_set = 0, no_peer = 0;
    uint32_t budget_s = 3;
    const char *q = getenv("BENCH_QUICK");
    b->quick = q && *q && strcmp(q, "0") != 0;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case OPT_SUITE: b->suite = optarg; break;
        case OPT_SCENE: b->scene_file = optarg; break;
        case OPT_ACCURACY: b->scene_accuracy = 1; break;
        case OPT_WIDTH:
            if (!parse_uint(optarg, 1, GLINT_FRAME_MAX_SIDE, &b->width))
                return usage_error("--width must be in 1..%u, not '%s'", GLINT_FRAME_MAX_SIDE,
                                   optarg);
            break;
        case OPT_HEIGHT:
            if (!parse_uint(optarg, 1, GLINT_FRAME_MAX_SIDE, &b->height))
                return usage_error("--height must be in 1..%u, not '%s'", GLINT_FRAME_MAX_SIDE,
                                   optarg);
            break;
        case OPT_INTERP:
            if (strcmp(optarg, "perspective") && strcmp(optarg, "linear"))
                return usage_error("--interp must be perspective or linear, not '%s'", optarg);
            b->interp = strcmp(optarg, "linear") == 0 ? GLINT_INTERP_LINEAR
                                                      : GLINT_INTERP_PERSPECTIVE;
            break;
        case OPT_SHADING:
            if (strcmp(optarg, "gouraud") && strcmp(optarg, "phong"))
                return usage_error("--shading must be gouraud or phong, not '%s'", optarg);
            b->shading = strcmp(optarg, "phong") == 0 ? GLINT_SHADING_PHONG
                                                      : GLINT_SHADING_GOURAUD;
            break;
        case OPT_FRAMES:
            if (!parse_uint(optarg, 1, 10000, &b->frames))
                return usage_error("--frames must be in 1..10000, not '%s'", optarg);
            frames_set = 1;
            break;
        case OPT_ROUNDS:
            if (!parse_uint(optarg, 1, 100, &b->rounds))
                return usage_error("--rounds must be in 1..100, not '%s'", optarg);
            rounds_set = 1;
            break;
        case OPT_BUDGET:
            if (!parse_uint(optarg, 1, 3600, &budget_s))
                return usage_error("--budget must be 1..3600 seconds, not '%s'", optarg);
            break;
        case OPT_OUT: b->out_dir = optarg; break;
        case OPT_JSON: b->json = 1; break;
        case OPT_PEER: b->peer = optarg; break;
        case OPT_NO_PEER: no_peer = 1; break;
        case OPT_DEVICE: b->device = optarg; break;
        case OPT_QUICK: b->quick = 1; break;
        case OPT_IMAGES: b->images = optarg; break;
        case 'h': fputs(usage, stdout); return -1;
        case ':': return usage_error("option '%s' needs an argument", argv[optind - 1]);
        default: return usage_error("unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc)
        return usage_error("unexpected argument '%s'", argv[optind]);
    if (b->scene_file && b->suite)
        return usage_error("--scene and --suite exclude each other");
    if (b->scene_accuracy && !b->scene_file)
        return usage_error("--accuracy goes with --scene (the suites have their own)");
    if (!b->scene_file && (b->width || b->height))
        return usage_error("--width and --height go with --scene (the suites set sizes)");
    static const char *const suites[] = {"default",    "speed",    "triangles", "lights",
                                         "resolution", "accuracy", "dither",    "scale",
                                         "models"};
    if (!b->suite)
        b->suite = "default";
    int known = 0;
    for (size_t i = 0; i < COUNT(suites); ++i)
        known |= strcmp(b->suite, suites[i]) == 0;
    if (!known)
        return usage_error("unknown suite '%s'", b->suite);
    if (!b->width)
        b->width = 1920;
    if (!b->height)
        b->height = 1080;
    if (!frames_set)
        b->frames = b->quick ? 3 : 10;
    if (!rounds_set)
        b->rounds = b->quick ? 1 : 2;
    b->budget_ms = (b->quick ? 1 : budget_s) * 1000.0;
    if (!b->peer)
        b->peer = getenv("GLINT_PEER");
    if (no_peer || (b->peer && !*b->peer))
        b->peer = NULL;
    if (b->peer && access(b->peer, X_OK) != 0)
        return usage_error("gl-peer '%s' is not executable (GLINT_PEER / --peer); build it "
                           "with make -C ../shared/peers/gl-peer OUT=/tmp/gl-peer/gl-peer",
                           b->peer);
    if (!b->device)
        b->device = getenv("GLINT_DEVICE");
    b->shared = getenv("GLINT_SHARED");
    if (!b->shared || !*b->shared)
        b->shared = "../shared";
    b->python = getenv("PYTHON");
    if (!b->python || !*b->python)
        b->python = "python3";
    const char *scratch = getenv("GLINT_BENCH_SCRATCH"), *tmp = getenv("TMPDIR");
    if (!tmp || !*tmp)
        tmp = "/tmp";
    int len = scratch && *scratch ? snprintf(b->scratch, sizeof b->scratch, "%s", scratch)
                                  : snprintf(b->scratch, sizeof b->scratch, "%s/glint-bench", tmp);
    if (len >= (int)sizeof b->scratch)
        return usage_error("the scratch folder's path is too long (GLINT_BENCH_SCRATCH, TMPDIR)");
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    b->threads = n > 0 ? (uint32_t)n : 1;
    return 0;
}

static int has(const char *suite, const char *part)
{
    if (strcmp(part, "scale") == 0) /* minutes and gigabytes: only when asked for */
        return strcmp(suite, part) == 0;
    return strcmp(suite, part) == 0 || strcmp(suite, "default") == 0 ||
           (strcmp(suite, "speed") == 0 && strcmp(part, "accuracy") != 0 &&
            strcmp(part, "dither") != 0);
}

int main(int argc, char **argv)
{
    static bench b;
    int a = parse_args(&b, argc, argv);
    if (a)
        return a < 0 ? EXIT_OK : a;
    static char flip_buf[PATH_MAX];
    const char *flip = getenv("FLIP");
    b.flip = flip && strcmp(flip, "none") == 0 ? NULL
                                               : find_program(flip && *flip ? flip : "flip",
                                                              flip_buf, sizeof flip_buf);
    b.tty = isatty(STDERR_FILENO);
    int status = EXIT_FAIL;
    if (mkdir_p(b.scratch) || (b.out_dir && mkdir_p(b.out_dir)) ||
        (b.images && mkdir_p(b.images)))
        return EXIT_FAIL;

    glint_context_desc cd = GLINT_CONTEXT_DESC_INIT;
    cd.device = b.device;
    cd.log = glint_log;
    cd.log_level = GLINT_LOG_LEVEL_WARNING;
    glint_result r = glint_context_create(&cd, &b.ctx);
    if (r != GLINT_OK) {
        bench_fail("cannot open an OpenCL device%s%s: %s", b.device ? " " : "",
                   b.device ? b.device : "", glint_result_name(r));
        return EXIT_FAIL;
    }
    int models = !b.scene_file && has(b.suite, "models");
    int speed = b.scene_file || has(b.suite, "triangles") || has(b.suite, "lights") ||
                has(b.suite, "resolution") || has(b.suite, "scale") || models;
    int accuracy = b.scene_accuracy || (!b.scene_file && has(b.suite, "accuracy"));
    int dither = !b.scene_file && has(b.suite, "dither");
    if (b.out_dir) {
        if ((speed && (!(b.speed_jsonl = open_out(&b, "bench.jsonl")) ||
                       !(b.speed_csv = open_out(&b, "bench.csv")))) ||
            (accuracy && (!(b.acc_jsonl = open_out(&b, "accuracy.jsonl")) ||
                          !(b.acc_csv = open_out(&b, "accuracy.csv")))) ||
            (dither && (!(b.dith_jsonl = open_out(&b, "dither.jsonl")) ||
                        !(b.dith_csv = open_out(&b, "dither.csv")))))
            goto done;
    }
    if (b.scene_file) {
        b.steps = 1 + (unsigned)b.scene_accuracy;
        run_scene(&b);
    } else {
        for (size_t i = 0; i < COUNT(sweeps); ++i)
            if (has(b.suite, sweeps[i].name))
                b.steps += (unsigned)sweep_size(&b, &sweeps[i]);
        if (accuracy)
            b.steps += (unsigned)accuracy_steps(&b);
        if (dither)
            b.steps += (unsigned)dither_steps(&b);
        char *model_paths[MODELS_MAX];
        const size_t nmodels = models ? model_files(&b, model_paths) : 0;
        b.steps += (unsigned)nmodels;
        for (size_t i = 0; i < COUNT(sweeps); ++i)
            if (has(b.suite, sweeps[i].name))
                run_sweep(&b, &sweeps[i]);
        if (models)
            run_models(&b, model_paths, nmodels);
        if (accuracy)
            run_accuracy(&b);
        if (dither)
            run_dither(&b);
    }
    clear_progress();
    int out_failed = 0;
    if (b.out_dir) {
        out_failed |= close_out(&b, b.speed_jsonl, "bench.jsonl");
        out_failed |= close_out(&b, b.speed_csv, "bench.csv");
        out_failed |= close_out(&b, b.acc_jsonl, "accuracy.jsonl");
        out_failed |= close_out(&b, b.acc_csv, "accuracy.csv");
        out_failed |= close_out(&b, b.dith_jsonl, "dither.jsonl");
        out_failed |= close_out(&b, b.dith_csv, "dither.csv");
        b.speed_jsonl = b.speed_csv = b.acc_jsonl = b.acc_csv = b.dith_jsonl = b.dith_csv = NULL;
        out_failed |= write_dat(&b);
    }
    summary(&b, b.json ? stderr : stdout);
    if (b.failures)
        fprintf(stderr, "glint-bench: %u case%s failed (see above)\n", b.failures,
                b.failures == 1 ? "" : "s");
    status = b.failures || out_failed ? EXIT_FAIL : EXIT_OK;
done:
    if (b.speed_jsonl)
        fclose(b.speed_jsonl);
    if (b.speed_csv)
        fclose(b.speed_csv);
    if (b.acc_jsonl)
        fclose(b.acc_jsonl);
    if (b.acc_csv)
        fclose(b.acc_csv);
    if (b.dith_jsonl)
        fclose(b.dith_jsonl);
    if (b.dith_csv)
        fclose(b.dith_csv);
    free(b.speed);
    free(b.acc);
    free(b.dith);
    glint_context_destroy(b.ctx);
    if (fflush(stdout) || ferror(stdout))
        status = EXIT_FAIL;
    return status;
}
