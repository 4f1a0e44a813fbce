/* runner.c: messages, helpers, records (JSON lines and CSV), scene files, the host's memory, and the timing rounds of glint and gl-peer (bench/run.h). */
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

const char *const stage_key[STAGES] = {"vertex_ms", "setup_ms",  "bin_ms",
                                               "raster_ms", "shade_ms", "output_ms"};
const size_t stage_off[STAGES] = {
    offsetof(glint_render_stats, vertex_ms), offsetof(glint_render_stats, setup_ms),
    offsetof(glint_render_stats, bin_ms),    offsetof(glint_render_stats, raster_ms),
    offsetof(glint_render_stats, shade_ms),  offsetof(glint_render_stats, output_ms)};

/* ------------------------------------------------------------------ messages */

static int g_progress_shown; /* a progress line is on the terminal: clear it first */

void clear_progress(void)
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

void glint_log(void *user, glint_log_level level, glint_result code, const char *message)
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

void progress(bench *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void progress(bench *b, const char *fmt, ...)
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


static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

int mkdir_p(const char *path)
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
const char *find_program(const char *name, char *buf, size_t size)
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
int run_capture(char *const argv[], char **out)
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

void rec_str(record *r, const char *key, const char *v)
{
    rec_add(r, key, FIELD_STR)->s = v;
}

void rec_num(record *r, const char *key, double v) { rec_add(r, key, FIELD_NUM)->d = v; }

void rec_uint(record *r, const char *key, uint64_t v)
{
    rec_add(r, key, FIELD_UINT)->u = v;
}


static void rec_json(const record *r, FILE *f)
{
    fputc('{', f);
    for (int i = 0; i < r->n; ++i) {
        const field *x = &r->f[i];
        if (i)
            fputc(',', f);
        json_string(f, x->key);
        fputc(':', f);
        if (x->type == FIELD_STR && x->s)
            json_string(f, x->s);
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

void rec_emit(bench *b, const record *r, FILE *jsonl, FILE *csv, int *header_done)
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
void rec_common(bench *b, record *r)
{
    r->n = 0;
    rec_str(r, "glint_version", glint_version_string());
    rec_str(r, "device", glint_context_get_device_name(b->ctx));
    rec_str(r, "driver", glint_context_get_driver_version(b->ctx));
}

void rec_timing(record *r, const glint_timing *g)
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

const char *interp_name(glint_interp i)
{
    return i == GLINT_INTERP_LINEAR ? "linear" : "perspective";
}

const char *shading_name(glint_shading s)
{
    return s == GLINT_SHADING_PHONG ? "phong" : s == GLINT_SHADING_ADAPTIVE ? "adaptive" : "gouraud";
}

/* ------------------------------------------------------------------ scenes */

/* The generated scene's path in the scratch folder, generating it with
 * gen_scene.py when it is not there yet. Generation goes to a fresh folder
 * and is renamed in place (.bin first), so an interrupted run never leaves a
 * .gltf without its data. */
int scene_generate(bench *b, const char *kind, uint32_t tris, uint32_t lights,
                   const char *transparent, char *path, size_t size)
{
    char name[96];
    if (strcmp(kind, "spheres") == 0 && transparent)
        snprintf(name, sizeof name, "spheres_%u_%u_s1_t%s", tris, lights, transparent);
    else if (strcmp(kind, "spheres") == 0)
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
                    "--lights", nlig, "--seed", "1", "--out", out,
                    transparent ? "--transparent" : NULL, (char *)transparent, NULL};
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

int scene_load(bench *b, const char *path, glint_scene **s, glint_scene_info *info,
                      double *load_ms)
{
    double t0 = glint__now_ms();
    glint_result r = glint_scene_load_file(b->ctx, path, s);
    if (load_ms)
        *load_ms = glint__now_ms() - t0;
    info->size = sizeof *info; /* it may be a zeroed member of a result */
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
int glint_round(bench *b, glint_scene *s, glint_frame *f, const glint_render_desc *base,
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

void timing_finish(glint_timing *g, const glint_render_stats *st, size_t n)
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
int peer_round(bench *b, const char *scene, uint32_t w, uint32_t h, uint32_t frames,
               int sorted, double *med, double *min, double *first, char *renderer,
               size_t rsize)
{
    char sw[16], sh[16], sf[16], st[16];
    snprintf(sw, sizeof sw, "%u", w);
    snprintf(sh, sizeof sh, "%u", h);
    snprintf(sf, sizeof sf, "%u", frames);
    snprintf(st, sizeof st, "%u", b->threads);
    char *argv[] = {(char *)b->peer, (char *)scene, "--width", sw, "--height", sh,
                    "--frames", sf, "--threads", st,
                    sorted ? "--transparency" : NULL, "sorted", NULL};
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
void *push_zeroed(void **arr, size_t *n, size_t *cap, size_t size, size_t first)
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
