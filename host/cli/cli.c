/* cli.c: what the glint commands share: logging through the library's
 * callback (with the first-run notice), errors and usage errors, option
 * parsing, the JSON writer, the post stage's options, opening a scene. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "cli.h"

/* The first-run notice: a kernel program build that has not finished
 * after NOTICE_MS is a real compile (PoCL's cache answers in well under
 * that), so the user hears once why the first run waits. Armed by the
 * library's "building the ... kernel program" message, disarmed by its
 * "... built in" one. */
#define NOTICE_MS 300

int g_verbose;
int g_allow_outside_uris;

/* ------------------------------------------------------------------ logging */

static struct {
    pthread_mutex_t m;
    pthread_cond_t c;
    int building, printed;
    unsigned generation;
} g_notice = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, 0, 0, 0};

static void *notice_thread(void *arg)
{
    unsigned gen = (unsigned)(uintptr_t)arg;
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_nsec += NOTICE_MS * 1000000L;
    until.tv_sec += until.tv_nsec / 1000000000L;
    until.tv_nsec %= 1000000000L;
    pthread_mutex_lock(&g_notice.m);
    int rc = 0;
    while (g_notice.building && g_notice.generation == gen && rc == 0)
        rc = pthread_cond_timedwait(&g_notice.c, &g_notice.m, &until);
    if (g_notice.building && g_notice.generation == gen && !g_notice.printed) {
        g_notice.printed = 1;
        fputs("glint: building kernels for this scene's features (first run only)...\n", stderr);
    }
    pthread_mutex_unlock(&g_notice.m);
    return NULL;
}

static void notice_observe(const char *message)
{
    const int start = !strncmp(message, "building the ", 13) && strstr(message, "kernel program");
    const int end = strstr(message, "kernel program built in") != NULL;
    if (!start && !end)
        return;
    pthread_mutex_lock(&g_notice.m);
    g_notice.generation++;
    g_notice.building = start;
    pthread_cond_broadcast(&g_notice.c);
    const int arm = start && !g_notice.printed;
    const unsigned gen = g_notice.generation;
    pthread_mutex_unlock(&g_notice.m);
    pthread_t t;
    if (arm && pthread_create(&t, NULL, notice_thread, (void *)(uintptr_t)gen) == 0)
        pthread_detach(t);
}

static void cli_log_fn(void *user, glint_log_level level, glint_result code, const char *message)
{
    cli_log *lg = user;
    if (level == GLINT_LOG_LEVEL_INFO && message)
        notice_observe(message);
    if ((int)level > (g_verbose >= 2 ? GLINT_LOG_LEVEL_DEBUG : g_verbose == 1 ? GLINT_LOG_LEVEL_INFO
                                                                         : GLINT_LOG_LEVEL_WARNING))
        return; /* asked for at INFO for the notice only */
    const char *tag;
    switch (level) {
    case GLINT_LOG_LEVEL_ERROR: tag = "error"; break;
    case GLINT_LOG_LEVEL_WARNING: tag = "warning"; break;
    case GLINT_LOG_LEVEL_INFO: tag = "info"; break;
    default: tag = "debug"; break;
    }
    (void)code;
    if (!message)
        message = "(no message)";
    size_t n = strlen(message);
    while (n > 0 && (message[n - 1] == '\n' || message[n - 1] == '\r'))
        --n;
    fprintf(stderr, "glint: %s: %.*s\n", tag, (int)(n > (size_t)INT32_MAX ? INT32_MAX : n),
            message);
    if (lg && level == GLINT_LOG_LEVEL_ERROR)
        lg->errors++;
}

void cli_context_desc(glint_context_desc *cd, cli_log *lg, const char *device)
{
    const glint_context_desc init = GLINT_CONTEXT_DESC_INIT;
    *cd = init;
    cd->device = device;
    cd->log = cli_log_fn;
    cd->log_user = lg;
    cd->allow_outside_uris = g_allow_outside_uris != 0;
    cd->log_level = g_verbose >= 2 ? GLINT_LOG_LEVEL_DEBUG : GLINT_LOG_LEVEL_INFO; /* INFO: the notice */
}

/* After a failing call: explain it unless the logger already did (errors
 * counted since mark). */
void report_failure(const cli_log *lg, unsigned mark, glint_result rc, const char *fmt,
                           ...)
{
    if (lg && lg->errors != mark)
        return;
    va_list ap;
    va_start(ap, fmt);
    fputs("glint: error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, ": %s\n", glint_result_name(rc));
    va_end(ap);
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("glint: error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

void cli_warning(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("glint: warning: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

/* The command's one positional argument: the first fills *slot, another is
 * a usage error (non-zero). */
int take_positional(const char *cmd, const char **slot, const char *arg)
{
    if (*slot)
        return usage_error(cmd, "unexpected argument '%s'", arg);
    *slot = arg;
    return 0;
}

int usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("glint: error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    fprintf(stderr, "Try 'glint %s%s--help' for more information.\n", cmd ? cmd : "",
            cmd ? " " : "");
    return EXIT_USAGE;
}

/* ------------------------------------------------------------------ help */

int parse_long(const char *s, long lo, long hi, long *out)
{
    if (!s || !*s || !(s[0] == '+' || s[0] == '-' || (s[0] >= '0' && s[0] <= '9')))
        return 0;
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

/* "srgb" -> 0; a finite number > 0 (representable as a positive float) -> it. */
static int parse_gamma(const char *s, float *out, double *out_exact)
{
    if (!s || !*s)
        return 0;
    if (strcasecmp(s, "srgb") == 0) {
        *out = 0.0f;
        *out_exact = 0.0;
        return 1;
    }
    if (!(s[0] == '+' || s[0] == '.' || (s[0] >= '0' && s[0] <= '9')))
        return 0;
    char *end = NULL;
    errno = 0;
    double g = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(g) || !(g > 0.0) ||
        g > FLT_MAX)
        return 0;
    float f = (float)g;
    if (!(f > 0.0f) || !isfinite(f))
        return 0;
    *out = f;
    *out_exact = g;
    return 1;
}

/* Name of a long option by its val, for "missing argument" messages. */
static const char *option_name(const struct option *opts, int val)
{
    for (const struct option *o = opts; o->name; ++o)
        if (o->val == val)
            return o->name;
    return NULL;
}

/* The getopt_long error cases, as usage errors. */
int option_error(const char *cmd, int c, const struct option *opts, char **argv)
{
    const char *name = option_name(opts, optopt);
    if (c == ':') {
        if (name)
            return usage_error(cmd, "option '--%s' needs an argument", name);
        return usage_error(cmd, "option '-%c' needs an argument", optopt);
    }
    if (optopt > 0 && optopt < 256 && !name)
        return usage_error(cmd, "unknown option '-%c'", optopt);
    if (optopt > 0 && name) /* e.g. an argument given to a flag: --json=1 */
        return usage_error(cmd, "option '--%s' takes no argument", name);
    return usage_error(cmd, "unknown option '%s'", argv[optind - 1]);
}

/* ------------------------------------------------------------------ JSON */


void jw_begin(json_writer *w, FILE *f)
{
    w->f = f;
    w->fields = 0;
    fputc('{', f);
}

void jw_end(json_writer *w) { fputs("}\n", w->f); }

void jw_key(json_writer *w, const char *key)
{
    if (w->fields++)
        fputc(',', w->f);
    json_string(w->f, key);
    fputc(':', w->f);
}

void jw_str(json_writer *w, const char *key, const char *v)
{
    jw_key(w, key);
    json_string(w->f, v);
}

void jw_uint(json_writer *w, const char *key, unsigned long long v)
{
    jw_key(w, key);
    fprintf(w->f, "%llu", v);
}

static void jw_num_raw(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.9g", v);
    else
        fputs("null", f);
}

void jw_num(json_writer *w, const char *key, double v)
{
    jw_key(w, key);
    jw_num_raw(w->f, v);
}

void jw_null(json_writer *w, const char *key)
{
    jw_key(w, key);
    fputs("null", w->f);
}

/* A float in the fewest digits that read back as the same float. */
static void jw_float_raw(FILE *f, float v)
{
    if (!isfinite(v)) {
        fputs("null", f);
        return;
    }
    char buf[32];
    for (int prec = 6; prec <= 9; ++prec) {
        snprintf(buf, sizeof buf, "%.*g", prec, (double)v);
        if (strtof(buf, NULL) == v)
            break;
    }
    fputs(buf, f);
}

void jw_vec3(json_writer *w, const char *key, const float v[3])
{
    jw_key(w, key);
    fputc('[', w->f);
    for (int i = 0; i < 3; ++i) {
        if (i)
            fputc(',', w->f);
        jw_float_raw(w->f, v[i]);
    }
    fputc(']', w->f);
}

/* ------------------------------------------------------------------ helpers */

double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* Median of one stats field over the timed frames st[0..n). */
double stats_median(const glint_render_stats *st, size_t n, size_t offset, double *tmp)
{
    for (size_t i = 0; i < n; ++i)
        memcpy(&tmp[i], (const char *)&st[i] + offset, sizeof(double));
    return median(tmp, n);
}

/* Selector: --device, else $GLINT_DEVICE, else NULL (library default). */
const char *device_selector(const char *opt)
{
    if (opt)
        return opt;
    return getenv("GLINT_DEVICE");
}

const char *feature_label(uint32_t bit, char buf[32])
{
    const char *name = glint_feature_name(bit);
    if (name)
        return name;
    snprintf(buf, 32, "unknown-0x%x", (unsigned)bit);
    return buf;
}

/* Finishes stdout; a failed write (full disk, closed pipe) is a failure. */
int finish_stdout(int status)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_error("writing to standard output failed");
        return status == EXIT_OK ? EXIT_FAIL : status;
    }
    return status;
}

/* Opens the context and loads the scene; on failure reports and returns 0. */
int open_scene(cli_log *lg, const char *device, const char *path, glint_context **ctx,
                      glint_scene **scene, double *load_ms)
{
    glint_context_desc cd;
    cli_context_desc(&cd, lg, device);
    unsigned mark = lg->errors;
    glint_result rc = glint_context_create(&cd, ctx);
    if (rc != GLINT_OK) {
        if (device && *device)
            report_failure(lg, mark, rc, "cannot open OpenCL device '%s'", device);
        else
            report_failure(lg, mark, rc, "cannot open an OpenCL device");
        return 0;
    }
    if (g_verbose)
        fprintf(stderr, "glint: info: device %s (driver %s)\n",
                glint_context_get_device_name(*ctx), glint_context_get_driver_version(*ctx));
    mark = lg->errors;
    double t0 = now_ms();
    rc = glint_scene_load_file(*ctx, path, scene);
    *load_ms = now_ms() - t0;
    if (rc != GLINT_OK) {
        report_failure(lg, mark, rc, "cannot load scene '%s'", path);
        return 0;
    }
    return 1;
}

/* ------------------------------------------------------------------ render */

int output_format(const char *path, out_format *fmt)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(path, '.');
    if (!dot || (slash && dot < slash) || dot == path || (slash && dot == slash + 1))
        return 0;
    if (strcasecmp(dot, ".png") == 0)
        *fmt = OUT_PNG;
    else if (strcasecmp(dot, ".ppm") == 0)
        *fmt = OUT_PPM;
    else if (strcasecmp(dot, ".exr") == 0)
        *fmt = OUT_EXR;
    else
        return 0;
    return 1;
}

/* ------------------------------------------------------------------ post stage options */

/* Names by enum value (glint_dither, glint_scan, glint_domain, glint_saturate). */
const char *const dither_names[] = {"none",     "fs",     "jjn",       "stucki",
                                           "sierra",   "atkinson", "bayer",   "random",
                                           "halftone2", "halftone3", "halftone4"};

const char *const scan_names[] = {"raster", "serpentine"};

const char *const domain_names[] = {"display", "linear"};

const char *const saturate_names[] = {"clamp", "max"};

const char *const png_names[] = {"fast", "balanced", "small"}; /* glint_png_compression */

int name_index(const char *s, const char *const *names, int n)
{
    for (int i = 0; i < n; ++i)
        if (strcmp(s, names[i]) == 0)
            return i;
    return -1;
}

/* One post stage option: 0 = not one, 1 = taken, EXIT_USAGE (2) = a usage error,
 * reported. */
int post_option(const char *cmd, int c, const char *arg, cli_post *p)
{
    double v;
    long n;
    int i;
    switch (c) {
    case OPT_GAMMA:
        if (!parse_gamma(arg, &p->d.gamma, &p->gamma_exact))
            return usage_error(cmd, "--gamma must be 'srgb' or a number > 0, not '%s'", arg);
        break;
    case OPT_EXPOSURE:
        if (!parse_double(arg, -64, 64, &v))
            return usage_error(cmd, "--exposure must be a number of EV in -64..64, not '%s'",
                               arg);
        p->d.exposure = (float)v;
        break;
    case OPT_SATURATE:
        if ((i = name_index(arg, saturate_names, 2)) < 0)
            return usage_error(cmd, "--saturate must be 'clamp' or 'max', not '%s'", arg);
        p->d.saturate = (glint_saturate)i;
        break;
    case OPT_DISPLAY_MAX:
        if (!parse_double(arg, 0, FLT_MAX, &v) || !((float)v > 0))
            return usage_error(cmd, "--display-max must be a number > 0, not '%s'", arg);
        p->d.display_max = (float)v;
        break;
    case OPT_BITS:
        if (!parse_long(arg, 1, 8, &n))
            return usage_error(cmd, "--bits must be an integer in 1..8, not '%s'", arg);
        p->d.bits = (uint32_t)n;
        break;
    case OPT_GREY: p->d.grey = 1; break;
    case OPT_DITHER:
        if ((i = name_index(arg, dither_names, 11)) < 0)
            return usage_error(cmd,
                               "--dither must be none, fs, jjn, stucki, sierra, atkinson, "
                               "bayer, random, halftone2, halftone3 or halftone4, not '%s'",
                               arg);
        p->d.dither = (glint_dither)i;
        break;
    case OPT_SCAN:
        if ((i = name_index(arg, scan_names, 2)) < 0)
            return usage_error(cmd, "--scan must be 'raster' or 'serpentine', not '%s'", arg);
        p->d.scan = (glint_scan)i;
        break;
    case OPT_DOMAIN:
        if ((i = name_index(arg, domain_names, 2)) < 0)
            return usage_error(cmd, "--domain must be 'display' or 'linear', not '%s'", arg);
        p->d.domain = (glint_domain)i;
        break;
    case OPT_SEED:
        if (!parse_long(arg, 0, 4294967295L, &n))
            return usage_error(cmd, "--seed must be an integer in 0..4294967295, not '%s'", arg);
        p->d.seed = (uint32_t)n;
        break;
    case OPT_PNG:
        if ((i = name_index(arg, png_names, 3)) < 0)
            return usage_error(cmd, "--png must be fast, balanced or small, not '%s'", arg);
        p->png = (glint_png_compression)i;
        break;
    default: return 0;
    }
    p->given = 1;
    return 1;
}

/* The post stage's output size for a width x height image (halftone n: n times). */
uint32_t post_scale_of(const cli_post *p)
{
    return p->d.dither >= GLINT_DITHER_HALFTONE2 ? (uint32_t)p->d.dither - GLINT_DITHER_HALFTONE2 + 2
                                                 : 1;
}

void jw_post(json_writer *w, const cli_post *p)
{
    if (p->d.gamma > 0.0f)
        jw_num(w, "gamma", p->gamma_exact);
    else
        jw_str(w, "gamma", "srgb");
    jw_num(w, "exposure", p->d.exposure);
    jw_str(w, "saturate", saturate_names[p->d.saturate]);
    jw_num(w, "display_max", p->d.display_max > 0 ? p->d.display_max : 1.0);
    jw_uint(w, "bits", p->d.bits ? p->d.bits : 8);
    jw_key(w, "grey");
    fputs(p->d.grey ? "true" : "false", w->f);
    jw_str(w, "dither", dither_names[p->d.dither]);
    jw_str(w, "scan", scan_names[p->d.scan]);
    jw_str(w, "domain", domain_names[p->d.domain]);
    jw_uint(w, "seed", p->d.seed);
    jw_str(w, "png", png_names[p->png]);
}

void cli_post_init(cli_post *p)
{
    memset(p, 0, sizeof *p);
    const glint_encode_desc init = GLINT_ENCODE_DESC_INIT;
    p->d = init;
}
