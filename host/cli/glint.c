/*
 * glint.c: the glint command-line tool. Uses only the public API (glint.h).
 *
 *   glint render SCENE -o OUT.png|OUT.ppm|OUT.exr [options]
 *   glint encode IN.exr -o OUT.png|OUT.ppm [options]
 *   glint info SCENE [--json]
 *   glint devices
 *   glint bench [ARGS]   (runs glint-bench, built beside this program by make bench)
 *   glint --help | --version
 *
 * Messages go to stderr ("glint: error: ...", "glint: warning: ..."); results
 * (JSON, info, device lists) go to stdout. Exit status: 0 success, 1 failure,
 * 2 usage error.
 */
#define _POSIX_C_SOURCE 200809L

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <getopt.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>
#include <unistd.h>

#include "glint.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

/* Verbosity from -v/--verbose (global or per command): 1 = info, 2 = debug. */
static int g_verbose;

/* ------------------------------------------------------------------ logging */

/* Counts the errors the library logged, so that a failing call whose error
 * was not logged still gets one line of explanation. */
typedef struct cli_log {
    unsigned errors;
} cli_log;

/* The first-run notice: a kernel program build that has not finished
 * after NOTICE_MS is a real compile (PoCL's cache answers in well under
 * that), so the user hears once why the first run waits. Armed by the
 * library's "building the ... kernel program" message, disarmed by its
 * "... built in" one. */
#define NOTICE_MS 300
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

static void cli_context_desc(glint_context_desc *cd, cli_log *lg, const char *device)
{
    const glint_context_desc init = GLINT_CONTEXT_DESC_INIT;
    *cd = init;
    cd->device = device;
    cd->log = cli_log_fn;
    cd->log_user = lg;
    cd->log_level = g_verbose >= 2 ? GLINT_LOG_LEVEL_DEBUG : GLINT_LOG_LEVEL_INFO; /* INFO: the notice */
}

/* After a failing call: explain it unless the logger already did (errors
 * counted since mark). */
static void report_failure(const cli_log *lg, unsigned mark, glint_result rc, const char *fmt,
                           ...) __attribute__((format(printf, 4, 5)));
static void report_failure(const cli_log *lg, unsigned mark, glint_result rc, const char *fmt,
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

static void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("glint: error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

static void cli_warning(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void cli_warning(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("glint: warning: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

/* Usage error: message, a pointer to help, exit status 2. cmd may be NULL. */
static int usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The command's one positional argument: the first fills *slot, another is
 * a usage error (non-zero). */
static int take_positional(const char *cmd, const char **slot, const char *arg)
{
    if (*slot)
        return usage_error(cmd, "unexpected argument '%s'", arg);
    *slot = arg;
    return 0;
}

static int usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int usage_error(const char *cmd, const char *fmt, ...)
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

static const char usage_main[] =
    "usage: glint [-v] COMMAND [ARGS]\n"
    "\n"
    "glint renders glTF scenes with the classic illumination model on OpenCL.\n"
    "\n"
    "commands:\n"
    "  render SCENE -o OUT   render a scene to OUT.png, OUT.ppm or OUT.exr\n"
    "  encode IN.exr -o OUT  run the post stage (gamma, dithering, halftoning) on an\n"
    "                        HDR image, to OUT.png or OUT.ppm\n"
    "  info SCENE            print the scene's counts, bounds and features\n"
    "  devices               list the OpenCL devices\n"
    "  bench [ARGS]          run the benchmark (glint-bench, built by make bench)\n"
    "  help [COMMAND]        print this text or a command's help\n"
    "\n"
    "options:\n"
    "  -h, --help            print this text and exit\n"
    "      --version         print the version and exit\n"
    "  -v, --verbose         log more (program builds, device chosen); twice for debug\n"
    "\n"
    "environment:\n"
    "  GLINT_DEVICE          device selector used when --device is not given\n"
    "\n"
    "Run 'glint COMMAND --help' for a command's options.\n";

/* The post stage's options, shared by render and encode. */
#define POST_OPTIONS_HELP                                                                     \
    "post stage (PNG and PPM output; docs/dithering.md):\n"                                  \
    "      --exposure EV         multiply intensities by 2^EV first, |EV| <= 64 (default 0)\n"  \
    "      --saturate MODE       clamp (default): values above 1 saturate; max: divide by\n"   \
    "                            the image's largest finite value first\n"                     \
    "      --gamma srgb|G        transfer: exact sRGB (default) or power 1/G, G in 0.2..10\n"  \
    "      --display-max A       the display's maximum a, V = (I / a)^(1/G) (default 1)\n"     \
    "      --bits N              output bits per channel, 1..8 (default 8), stored as\n"       \
    "                            round(255 k / (2^N - 1)) in 8-bit files\n"                    \
    "      --grey                one Rec. 709 luminance channel (stored as R = G = B)\n"       \
    "      --dither METHOD       none (default), fs, jjn, stucki, sierra, atkinson (error\n"   \
    "                            diffusion), bayer (ordered 8x8), random, halftone2,\n"        \
    "                            halftone3, halftone4 (n x n cells: n times larger output)\n"  \
    "      --scan ORDER          raster (default) or serpentine (error diffusion)\n"           \
    "      --domain DOMAIN       display (default): dither code values; linear: dither\n"      \
    "                            linear light (keeps the displayed mean)\n"                    \
    "      --seed N              seed of --dither random, 0..4294967295 (default 0)\n"     \
    "      --png HOW             PNG compression: fast (default; ~8x libpng's default\n"  \
    "                            speed for ~1.3x its size), balanced (libpng's default)\n"  \
    "                            or small (zlib level 9: seconds for 1080p)\n"

static const char usage_render[] =
    "usage: glint render SCENE -o OUT.png|OUT.ppm|OUT.exr [options]\n"
    "\n"
    "Loads SCENE (.gltf or .glb), renders it and writes the image. PNG and PPM\n"
    "get the encoded 8-bit image; EXR gets the linear float image.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE         output file; the extension picks the format\n"
    "      --width W             image width, 1..32767 (default 1920)\n"
    "      --height H            image height, 1..32767 (default 1080); large frames\n"
    "                            need about 19 bytes of device memory per pixel\n"
    "      --interp MODE         perspective (default) or linear Gouraud interpolation\n"
    "      --shading MODE        gouraud (default) or phong (per-pixel lighting)\n"
    "      --area-samples N      sample every area light on an N x N grid, 1..1024\n"
    "                            (default: each light's own samples from the file)\n"
    "      --kernel KIND         specialized (default: built for the scene's features,\n"
    "                            see glint info) or general (every feature compiled in)\n"
    "      --light-staging WHERE auto (default: local memory on GPUs, else global),\n"
    "                            global or local: where the vertex stage reads the\n"
    "                            lights (the same image either way)\n"
    "      --device SEL          OpenCL device: \"P:D\" or part of \"platform / device\"\n"
    "                            (default: $GLINT_DEVICE, else the first CPU device)\n"
    "      --frames N            render one warm-up frame, then N timed frames,\n"
    "                            0..100000 (default 0: a single frame)\n"
    "      --json                print one line of JSON statistics on stdout\n"
    "      --exr-float           write 32-bit float EXR (default: half)\n"
    "  -v, --verbose             log more (program builds, device chosen)\n"
    "  -h, --help                print this text and exit\n"
    "\n" POST_OPTIONS_HELP;

static const char usage_encode[] =
    "usage: glint encode IN.exr -o OUT.png|OUT.ppm [options]\n"
    "\n"
    "Reads a linear RGB OpenEXR image and runs glint render's post stage on it,\n"
    "on the OpenCL device, to an 8-bit PNG or PPM (halftone: n times larger).\n"
    "\n"
    "options:\n"
    "  -o, --output FILE         output file, .png or .ppm\n"
    "      --device SEL          OpenCL device (default: $GLINT_DEVICE, else the first CPU)\n"
    "      --json                print one line of JSON (sizes, settings, times) on stdout\n"
    "  -v, --verbose             log more\n"
    "  -h, --help                print this text and exit\n"
    "\n" POST_OPTIONS_HELP;

static const char usage_info[] =
    "usage: glint info SCENE [options]\n"
    "\n"
    "Loads SCENE and prints its counts, world-space bounds and model features.\n"
    "\n"
    "options:\n"
    "      --json                print one line of JSON on stdout\n"
    "      --device SEL          OpenCL device (default: $GLINT_DEVICE, else the first CPU)\n"
    "  -v, --verbose             log more\n"
    "  -h, --help                print this text and exit\n";

static const char usage_devices[] =
    "usage: glint devices\n"
    "\n"
    "Lists the OpenCL devices, one per line: \"P:D  name  [CPU|GPU|other]\".\n"
    "P:D can be given to --device or GLINT_DEVICE.\n"
    "\n"
    "options:\n"
    "  -h, --help                print this text and exit\n";

/* ------------------------------------------------------------------ parsing */

static int parse_long(const char *s, long lo, long hi, long *out)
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
static int option_error(const char *cmd, int c, const struct option *opts, char **argv)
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

static void json_string(FILE *f, const char *s)
{
    static const char hex[] = "0123456789abcdef";
    fputc('"', f);
    const unsigned char *p = (const unsigned char *)(s ? s : "");
    while (*p) {
        unsigned c = *p;
        if (c == '"' || c == '\\') {
            fputc('\\', f);
            fputc((int)c, f);
            ++p;
        } else if (c < 0x20 || c == 0x7f) {
            switch (c) {
            case '\b': fputs("\\b", f); break;
            case '\f': fputs("\\f", f); break;
            case '\n': fputs("\\n", f); break;
            case '\r': fputs("\\r", f); break;
            case '\t': fputs("\\t", f); break;
            default: fprintf(f, "\\u00%c%c", hex[c >> 4], hex[c & 15]); break;
            }
            ++p;
        } else if (c < 0x80) {
            fputc((int)c, f);
            ++p;
        } else {
            /* Copy a well-formed UTF-8 sequence; replace anything else with U+FFFD
             * so that the line is always valid JSON. */
            int len = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c < 0xe0 ? 2 : 0;
            int ok = len > 0;
            for (int i = 1; ok && i < len; ++i)
                ok = (p[i] & 0xc0) == 0x80;
            if (ok && len == 3) {
                if ((c == 0xe0 && p[1] < 0xa0) || (c == 0xed && p[1] >= 0xa0))
                    ok = 0; /* overlong, surrogate */
            } else if (ok && len == 4) {
                if ((c == 0xf0 && p[1] < 0x90) || (c == 0xf4 && p[1] >= 0x90))
                    ok = 0; /* overlong, > U+10FFFF */
            }
            if (ok) {
                fwrite(p, 1, (size_t)len, f);
                p += len;
            } else {
                fputs("\\ufffd", f);
                ++p;
            }
        }
    }
    fputc('"', f);
}

typedef struct json_writer {
    FILE *f;
    int fields;
} json_writer;

static void jw_begin(json_writer *w, FILE *f)
{
    w->f = f;
    w->fields = 0;
    fputc('{', f);
}

static void jw_end(json_writer *w) { fputs("}\n", w->f); }

static void jw_key(json_writer *w, const char *key)
{
    if (w->fields++)
        fputc(',', w->f);
    json_string(w->f, key);
    fputc(':', w->f);
}

static void jw_str(json_writer *w, const char *key, const char *v)
{
    jw_key(w, key);
    json_string(w->f, v);
}

static void jw_uint(json_writer *w, const char *key, unsigned long long v)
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

static void jw_num(json_writer *w, const char *key, double v)
{
    jw_key(w, key);
    jw_num_raw(w->f, v);
}

static void jw_null(json_writer *w, const char *key)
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

static void jw_vec3(json_writer *w, const char *key, const float v[3])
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

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of n values (sorted in place); NAN when n == 0. */
static double median(double *v, size_t n)
{
    if (n == 0)
        return NAN;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Median of one stats field over the timed frames st[0..n). */
static double stats_median(const glint_render_stats *st, size_t n, size_t offset, double *tmp)
{
    for (size_t i = 0; i < n; ++i)
        memcpy(&tmp[i], (const char *)&st[i] + offset, sizeof(double));
    return median(tmp, n);
}

/* Selector: --device, else $GLINT_DEVICE, else NULL (library default). */
static const char *device_selector(const char *opt)
{
    if (opt)
        return opt;
    return getenv("GLINT_DEVICE");
}

static const char *feature_label(uint32_t bit, char buf[32])
{
    const char *name = glint_feature_name(bit);
    if (name)
        return name;
    snprintf(buf, 32, "unknown-0x%x", (unsigned)bit);
    return buf;
}

/* Finishes stdout; a failed write (full disk, closed pipe) is a failure. */
static int finish_stdout(int status)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_error("writing to standard output failed");
        return status == EXIT_OK ? EXIT_FAIL : status;
    }
    return status;
}

/* Opens the context and loads the scene; on failure reports and returns 0. */
static int open_scene(cli_log *lg, const char *device, const char *path, glint_context **ctx,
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

typedef enum out_format { OUT_PNG, OUT_PPM, OUT_EXR } out_format;

static int output_format(const char *path, out_format *fmt)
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

enum {
    OPT_WIDTH = 256,
    OPT_HEIGHT,
    OPT_INTERP,
    OPT_SHADING,
    OPT_KERNEL,
    OPT_LIGHT_STAGING,
    OPT_AREA_SAMPLES,
    OPT_GAMMA,
    OPT_DEVICE,
    OPT_FRAMES,
    OPT_JSON,
    OPT_EXR_FLOAT,
    OPT_EXPOSURE,
    OPT_SATURATE,
    OPT_DISPLAY_MAX,
    OPT_BITS,
    OPT_GREY,
    OPT_DITHER,
    OPT_SCAN,
    OPT_DOMAIN,
    OPT_SEED,
    OPT_PNG
};

/* ------------------------------------------------------------------ post stage options */

#define POST_LONG_OPTIONS                                         \
    {"gamma", required_argument, NULL, OPT_GAMMA},                \
    {"exposure", required_argument, NULL, OPT_EXPOSURE},          \
    {"saturate", required_argument, NULL, OPT_SATURATE},          \
    {"display-max", required_argument, NULL, OPT_DISPLAY_MAX},    \
    {"bits", required_argument, NULL, OPT_BITS},                  \
    {"grey", no_argument, NULL, OPT_GREY},                        \
    {"dither", required_argument, NULL, OPT_DITHER},              \
    {"scan", required_argument, NULL, OPT_SCAN},                  \
    {"domain", required_argument, NULL, OPT_DOMAIN},              \
    {"seed", required_argument, NULL, OPT_SEED},                  \
    {"png", required_argument, NULL, OPT_PNG}

/* Names by enum value (glint_dither, glint_scan, glint_domain, glint_saturate). */
static const char *const dither_names[] = {"none",     "fs",     "jjn",       "stucki",
                                           "sierra",   "atkinson", "bayer",   "random",
                                           "halftone2", "halftone3", "halftone4"};
static const char *const scan_names[] = {"raster", "serpentine"};
static const char *const domain_names[] = {"display", "linear"};
static const char *const saturate_names[] = {"clamp", "max"};
static const char *const png_names[] = {"fast", "balanced", "small"}; /* glint_png_compression */

typedef struct cli_post {
    glint_encode_desc d;
    double gamma_exact; /* as given, for the JSON */
    glint_png_compression png;
    int given;          /* some post option was given (EXR output ignores them) */
} cli_post;

static int name_index(const char *s, const char *const *names, int n)
{
    for (int i = 0; i < n; ++i)
        if (strcmp(s, names[i]) == 0)
            return i;
    return -1;
}

/* A finite number in [lo, hi] (the whole string). */
static int parse_double(const char *s, double lo, double hi, double *out)
{
    if (!s || !*s || !(s[0] == '+' || s[0] == '-' || s[0] == '.' || (s[0] >= '0' && s[0] <= '9')))
        return 0;
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v) || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

/* One post stage option: 0 = not one, 1 = taken, EXIT_USAGE (2) = a usage error,
 * reported. */
static int post_option(const char *cmd, int c, const char *arg, cli_post *p)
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
static uint32_t post_scale_of(const cli_post *p)
{
    return p->d.dither >= GLINT_DITHER_HALFTONE2 ? (uint32_t)p->d.dither - GLINT_DITHER_HALFTONE2 + 2
                                                 : 1;
}

static void jw_post(json_writer *w, const cli_post *p)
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

static int cmd_render(int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'},
        {"width", required_argument, NULL, OPT_WIDTH},
        {"height", required_argument, NULL, OPT_HEIGHT},
        {"interp", required_argument, NULL, OPT_INTERP},
        {"shading", required_argument, NULL, OPT_SHADING},
        {"kernel", required_argument, NULL, OPT_KERNEL},
        {"light-staging", required_argument, NULL, OPT_LIGHT_STAGING},
        {"area-samples", required_argument, NULL, OPT_AREA_SAMPLES},
        POST_LONG_OPTIONS,
        {"device", required_argument, NULL, OPT_DEVICE},
        {"frames", required_argument, NULL, OPT_FRAMES},
        {"json", no_argument, NULL, OPT_JSON},
        {"exr-float", no_argument, NULL, OPT_EXR_FLOAT},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *cmd = "render";
    const char *scene_path = NULL, *out_path = NULL, *device_opt = NULL;
    long width = 1920, height = 1080, frames = 0, area_samples = 0;
    glint_interp interp = GLINT_INTERP_PERSPECTIVE;
    glint_shading shading = GLINT_SHADING_GOURAUD;
    glint_kernel kernel = GLINT_KERNEL_SPECIALIZED;
    glint_light_staging staging = GLINT_LIGHT_STAGING_AUTO;
    cli_post post;
    memset(&post, 0, sizeof post);
    post.d.size = sizeof post.d;
    int json = 0, exr_float = 0;

    opterr = 0;
    for (;;) {
        /* "-": positional arguments come back in order as option 1, so that
         * options may follow SCENE; after "--" the rest is positional. */
        int c = getopt_long(argc, argv, "-:o:vh", opts, NULL);
        if (c == -1) { /* the end, or "--": the rest is positional */
            for (; optind < argc; ++optind)
                if (take_positional(cmd, &scene_path, argv[optind]))
                    return EXIT_USAGE;
            break;
        }
        switch (c) {
        case 1:
            if (take_positional(cmd, &scene_path, optarg))
                return EXIT_USAGE;
            break;
        case 'o': out_path = optarg; break;
        case OPT_WIDTH:
            if (!parse_long(optarg, 1, GLINT_FRAME_MAX_SIDE, &width))
                return usage_error(cmd, "--width must be an integer in 1..%u, not '%s'",
                                   GLINT_FRAME_MAX_SIDE, optarg);
            break;
        case OPT_HEIGHT:
            if (!parse_long(optarg, 1, GLINT_FRAME_MAX_SIDE, &height))
                return usage_error(cmd, "--height must be an integer in 1..%u, not '%s'",
                                   GLINT_FRAME_MAX_SIDE, optarg);
            break;
        case OPT_INTERP:
            if (strcmp(optarg, "perspective") == 0)
                interp = GLINT_INTERP_PERSPECTIVE;
            else if (strcmp(optarg, "linear") == 0)
                interp = GLINT_INTERP_LINEAR;
            else
                return usage_error(cmd, "--interp must be 'perspective' or 'linear', not '%s'",
                                   optarg);
            break;
        case OPT_SHADING:
            if (strcmp(optarg, "gouraud") == 0)
                shading = GLINT_SHADING_GOURAUD;
            else if (strcmp(optarg, "phong") == 0)
                shading = GLINT_SHADING_PHONG;
            else
                return usage_error(cmd, "--shading must be 'gouraud' or 'phong', not '%s'",
                                   optarg);
            break;
        case OPT_KERNEL:
            if (strcmp(optarg, "specialized") == 0)
                kernel = GLINT_KERNEL_SPECIALIZED;
            else if (strcmp(optarg, "general") == 0)
                kernel = GLINT_KERNEL_GENERAL;
            else
                return usage_error(cmd, "--kernel must be 'specialized' or 'general', not '%s'",
                                   optarg);
            break;
        case OPT_LIGHT_STAGING:
            if (strcmp(optarg, "auto") == 0)
                staging = GLINT_LIGHT_STAGING_AUTO;
            else if (strcmp(optarg, "global") == 0)
                staging = GLINT_LIGHT_STAGING_GLOBAL;
            else if (strcmp(optarg, "local") == 0)
                staging = GLINT_LIGHT_STAGING_LOCAL;
            else
                return usage_error(cmd,
                                   "--light-staging must be 'auto', 'global' or 'local', not '%s'",
                                   optarg);
            break;
        case OPT_AREA_SAMPLES:
            if (!parse_long(optarg, 1, 1024, &area_samples))
                return usage_error(cmd, "--area-samples must be an integer in 1..1024, not '%s'",
                                   optarg);
            break;
        case OPT_DEVICE: device_opt = optarg; break;
        case OPT_FRAMES:
            if (!parse_long(optarg, 0, 100000, &frames))
                return usage_error(cmd, "--frames must be an integer in 0..100000, not '%s'",
                                   optarg);
            break;
        case OPT_JSON: json = 1; break;
        case OPT_EXR_FLOAT: exr_float = 1; break;
        case 'v': g_verbose++; break;
        case 'h': fputs(usage_render, stdout); return finish_stdout(EXIT_OK);
        default: {
            int taken = post_option(cmd, c, optarg, &post);
            if (taken == 1)
                break;
            return taken ? EXIT_USAGE : option_error(cmd, c, opts, argv);
        }
        }
    }
    if (!scene_path)
        return usage_error(cmd, "missing SCENE");
    if (!out_path)
        return usage_error(cmd, "missing -o OUT (.png, .ppm or .exr)");
    out_format fmt;
    if (!output_format(out_path, &fmt))
        return usage_error(cmd, "output '%s': unknown extension (use .png, .ppm or .exr)",
                           out_path);
    if (exr_float && fmt != OUT_EXR)
        cli_warning("--exr-float applies to .exr output only; ignored");
    if (post.given && fmt == OUT_EXR)
        cli_warning("the post stage options apply to .png and .ppm output only; ignored");

    const char *device = device_selector(device_opt);
    int status = EXIT_FAIL;
    cli_log lg = {0};
    glint_context *ctx = NULL;
    glint_scene *scene = NULL;
    glint_frame *frame = NULL;
    glint_render_stats *st = NULL;
    double *tmp = NULL;
    glint_result rc;
    unsigned mark;
    double load_ms = 0.0;

    if (!open_scene(&lg, device, scene_path, &ctx, &scene, &load_ms))
        goto done;
    mark = lg.errors;
    if (area_samples && (rc = glint_scene_set_area_samples(scene, (uint32_t)area_samples)) != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot set %ld x %ld area light samples", area_samples,
                       area_samples);
        goto done;
    }

    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    mark = lg.errors;
    rc = glint_scene_get_info(scene, &info);
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot query scene '%s'", scene_path);
        goto done;
    }

    glint_frame_desc fd = GLINT_FRAME_DESC_INIT;
    fd.width = (uint32_t)width;
    fd.height = (uint32_t)height;
    mark = lg.errors;
    rc = glint_frame_create(ctx, &fd, &frame);
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot create a %ld x %ld frame", width, height);
        goto done;
    }

    /* frames == 0: one render. frames == N: a warm-up render, then N timed. */
    size_t renders = frames > 0 ? (size_t)frames + 1 : 1;
    size_t timed = (size_t)frames;
    st = calloc(renders, sizeof *st);
    tmp = calloc(timed > 0 ? timed : 1, sizeof *tmp);
    if (!st || !tmp) {
        cli_error("out of memory");
        goto done;
    }
    for (size_t i = 0; i < renders; ++i) {
        glint_render_desc rd = GLINT_RENDER_DESC_INIT;
        rd.interp = interp;
        rd.shading = shading;
        rd.kernel = kernel;
        rd.light_staging = staging;
        rd.encode = &post.d;
        mark = lg.errors;
        rc = glint_render(ctx, scene, &rd, frame);
        st[i].size = sizeof st[i];
        if (rc == GLINT_OK)
            rc = glint_frame_get_stats(frame, &st[i]);
        if (rc != GLINT_OK) {
            if (renders > 1)
                report_failure(&lg, mark, rc, "rendering '%s' (frame %zu of %zu) failed",
                               scene_path, i + 1, renders);
            else
                report_failure(&lg, mark, rc, "rendering '%s' failed", scene_path);
            goto done;
        }
    }
    glint_render_stats *last = &st[renders - 1];

    /* Read back the image the output needs (timed), then write it. */
    glint_image img = GLINT_IMAGE_INIT;
    glint_image_kind kind = fmt == OUT_EXR ? GLINT_IMAGE_KIND_RGB_LINEAR : GLINT_IMAGE_KIND_RGB8;
    uint32_t want_bpc = fmt == OUT_EXR ? 4 : 1;
    mark = lg.errors;
    double t0 = now_ms();
    rc = glint_frame_get_image(frame, kind, &img);
    double readback_ms = now_ms() - t0; /* not part of frame_ms */
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "reading back the %s image failed",
                       fmt == OUT_EXR ? "linear" : "RGB8");
        goto done;
    }
    uint32_t n = fmt == OUT_EXR ? 1 : post_scale_of(&post); /* halftone: n x larger */
    if (!img.data || img.width != (uint32_t)width * n || img.height != (uint32_t)height * n ||
        img.channels != 3 || img.bytes_per_channel != want_bpc) {
        cli_error("unexpected image from the library (%u x %u, %u channels, %u bytes each)",
                  img.width, img.height, img.channels, img.bytes_per_channel);
        goto done;
    }

    mark = lg.errors;
    t0 = now_ms();
    switch (fmt) {
    case OUT_PNG:
        rc = glint_png_write_compressed(ctx, out_path, img.width, img.height, img.data, post.png);
        break;
    case OUT_PPM: rc = glint_ppm_write(ctx, out_path, img.width, img.height, img.data); break;
    case OUT_EXR:
        rc = glint_exr_write(ctx, out_path, img.width, img.height, img.data,
                             exr_float ? GLINT_EXR_TYPE_FLOAT : GLINT_EXR_TYPE_HALF);
        break;
    }
    double write_ms = now_ms() - t0;
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot write '%s'", out_path);
        goto done;
    }

    /* Statistics: st[0] is the first (warm-up) render, st[1..] the timed ones. */
    const glint_render_stats *ts = renders > 1 ? &st[1] : NULL;
    double build_ms = 0.0;
    for (size_t i = 0; i < renders; ++i)
        build_ms += st[i].build_ms;
    double med = NAN, fmin = NAN, fmax = NAN, fmean = NAN;
    double med_vertex = NAN, med_setup = NAN, med_bin = NAN, med_raster = NAN, med_output = NAN,
           med_shade = NAN;
    if (ts) {
        fmin = fmax = ts[0].frame_ms;
        double sum = 0.0;
        for (size_t i = 0; i < timed; ++i) {
            fmin = fmin < ts[i].frame_ms ? fmin : ts[i].frame_ms;
            fmax = fmax > ts[i].frame_ms ? fmax : ts[i].frame_ms;
            sum += ts[i].frame_ms;
        }
        fmean = sum / (double)timed;
        med = stats_median(ts, timed, offsetof(glint_render_stats, frame_ms), tmp);
        med_vertex = stats_median(ts, timed, offsetof(glint_render_stats, vertex_ms), tmp);
        med_setup = stats_median(ts, timed, offsetof(glint_render_stats, setup_ms), tmp);
        med_bin = stats_median(ts, timed, offsetof(glint_render_stats, bin_ms), tmp);
        med_raster = stats_median(ts, timed, offsetof(glint_render_stats, raster_ms), tmp);
        med_output = stats_median(ts, timed, offsetof(glint_render_stats, output_ms), tmp);
        med_shade = stats_median(ts, timed, offsetof(glint_render_stats, shade_ms), tmp);
    }
    /* the lighting stage's rate: evaluations over the vertex stage's time */
    double evals_per_s =
        ts && med_vertex > 0.0 ? (double)last->vertex_light_evals / (med_vertex * 1e-3) : NAN;

    if (json) {
        json_writer w;
        jw_begin(&w, stdout);
        jw_str(&w, "glint_version", glint_version_string());
        jw_str(&w, "device", glint_context_get_device_name(ctx));
        jw_str(&w, "driver", glint_context_get_driver_version(ctx));
        jw_str(&w, "scene", scene_path);
        jw_str(&w, "output", out_path);
        jw_uint(&w, "triangles", info.triangles);
        jw_uint(&w, "vertices", info.vertices);
        jw_uint(&w, "lights", info.lights);
        jw_uint(&w, "width", (unsigned long long)width);
        jw_uint(&w, "height", (unsigned long long)height);
        jw_uint(&w, "frames", (unsigned long long)timed);
        jw_str(&w, "interp", interp == GLINT_INTERP_LINEAR ? "linear" : "perspective");
        jw_str(&w, "shading", shading == GLINT_SHADING_PHONG ? "phong" : "gouraud");
        jw_str(&w, "kernel", kernel == GLINT_KERNEL_GENERAL ? "general" : "specialized");
        jw_str(&w, "light_staging", st[0].light_tiles ? "local" : "global");
        jw_post(&w, &post);
        jw_num(&w, "load_ms", load_ms);
        jw_num(&w, "upload_ms", st[0].upload_ms);
        jw_num(&w, "first_frame_ms", st[0].frame_ms);
        jw_num(&w, "frame_ms_median", med);
        jw_num(&w, "frame_ms_min", fmin);
        jw_num(&w, "frame_ms_max", fmax);
        jw_num(&w, "frame_ms_mean", fmean);
        jw_num(&w, "readback_ms", readback_ms);
        jw_num(&w, "write_ms", write_ms);
        jw_num(&w, "build_ms", build_ms);
        jw_num(&w, "vertex_ms", med_vertex);
        jw_num(&w, "setup_ms", med_setup);
        jw_num(&w, "bin_ms", med_bin);
        jw_num(&w, "raster_ms", med_raster);
        jw_num(&w, "shade_ms", med_shade);
        jw_num(&w, "output_ms", med_output);
        jw_uint(&w, "vertex_light_evals", (unsigned long long)last->vertex_light_evals);
        jw_uint(&w, "device_bytes", (unsigned long long)last->device_bytes);
        if (isfinite(evals_per_s))
            jw_num(&w, "vertex_light_evals_per_s", evals_per_s);
        else
            jw_null(&w, "vertex_light_evals_per_s");
        jw_end(&w);
    } else {
        if (ts)
            fprintf(stderr, "glint: %zu timed frames: median %.3f ms, min %.3f ms, max %.3f ms\n",
                    timed, med, fmin, fmax);
        fprintf(stderr, "rendered %ld x %ld, %u triangles, %u lights in %.3f ms -> %s\n", width,
                height, info.triangles, info.lights, ts ? med : st[0].frame_ms, out_path);
    }
    if (g_verbose)
        fprintf(stderr,
                "glint: info: load %.3f ms, upload %.3f ms, build %.3f ms, readback %.3f ms, "
                "write %.3f ms; last frame: vertex %.3f, setup %.3f, bin %.3f, raster %.3f, "
                "output %.3f ms; device memory %.1f MiB\n",
                load_ms, st[0].upload_ms, build_ms, readback_ms, write_ms, last->vertex_ms,
                last->setup_ms, last->bin_ms, last->raster_ms, last->output_ms,
                last->device_bytes / 1048576.0);
    status = EXIT_OK;

done:
    glint_frame_destroy(frame);
    glint_scene_destroy(scene);
    glint_context_destroy(ctx);
    free(tmp);
    free(st);
    return finish_stdout(status);
}

/* ------------------------------------------------------------------ encode */

static int cmd_encode(int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'},
        POST_LONG_OPTIONS,
        {"device", required_argument, NULL, OPT_DEVICE},
        {"json", no_argument, NULL, OPT_JSON},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *cmd = "encode";
    const char *in_path = NULL, *out_path = NULL, *device_opt = NULL;
    cli_post post;
    memset(&post, 0, sizeof post);
    post.d.size = sizeof post.d;
    int json = 0;

    opterr = 0;
    for (;;) {
        int c = getopt_long(argc, argv, "-:o:vh", opts, NULL);
        if (c == -1) { /* the end, or "--": the rest is positional */
            for (; optind < argc; ++optind)
                if (take_positional(cmd, &in_path, argv[optind]))
                    return EXIT_USAGE;
            break;
        }
        switch (c) {
        case 1:
            if (take_positional(cmd, &in_path, optarg))
                return EXIT_USAGE;
            break;
        case 'o': out_path = optarg; break;
        case OPT_DEVICE: device_opt = optarg; break;
        case OPT_JSON: json = 1; break;
        case 'v': g_verbose++; break;
        case 'h': fputs(usage_encode, stdout); return finish_stdout(EXIT_OK);
        default: {
            int taken = post_option(cmd, c, optarg, &post);
            if (taken == 1)
                break;
            return taken ? EXIT_USAGE : option_error(cmd, c, opts, argv);
        }
        }
    }
    if (!in_path)
        return usage_error(cmd, "missing IN.exr");
    if (!out_path)
        return usage_error(cmd, "missing -o OUT (.png or .ppm)");
    out_format fmt;
    if (!output_format(out_path, &fmt) || fmt == OUT_EXR)
        return usage_error(cmd, "output '%s': unknown extension (use .png or .ppm)", out_path);

    int status = EXIT_FAIL;
    cli_log lg = {0};
    glint_context *ctx = NULL;
    float *rgb = NULL;
    uint8_t *out = NULL;
    glint_context_desc cd;
    const char *device = device_selector(device_opt);
    cli_context_desc(&cd, &lg, device);
    unsigned mark = lg.errors;
    glint_result rc = glint_context_create(&cd, &ctx);
    if (rc != GLINT_OK) {
        if (device && *device)
            report_failure(&lg, mark, rc, "cannot open OpenCL device '%s'", device);
        else
            report_failure(&lg, mark, rc, "cannot open an OpenCL device");
        goto done;
    }
    uint32_t w = 0, h = 0, ow = 0, oh = 0;
    mark = lg.errors;
    double t0 = now_ms();
    rc = glint_exr_read(ctx, in_path, &w, &h, &rgb);
    double read_ms = now_ms() - t0;
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot read '%s'", in_path);
        goto done;
    }
    mark = lg.errors;
    t0 = now_ms();
    rc = glint_image_encode(ctx, &post.d, w, h, rgb, &out, &ow, &oh);
    double encode_ms = now_ms() - t0; /* upload, tables, the device stage, readback */
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "encoding '%s' failed", in_path);
        goto done;
    }
    mark = lg.errors;
    t0 = now_ms();
    rc = fmt == OUT_PNG ? glint_png_write_compressed(ctx, out_path, ow, oh, out, post.png)
                        : glint_ppm_write(ctx, out_path, ow, oh, out);
    double write_ms = now_ms() - t0;
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot write '%s'", out_path);
        goto done;
    }
    if (json) {
        json_writer jw;
        jw_begin(&jw, stdout);
        jw_str(&jw, "glint_version", glint_version_string());
        jw_str(&jw, "device", glint_context_get_device_name(ctx));
        jw_str(&jw, "input", in_path);
        jw_str(&jw, "output", out_path);
        jw_uint(&jw, "width", w);
        jw_uint(&jw, "height", h);
        jw_uint(&jw, "out_width", ow);
        jw_uint(&jw, "out_height", oh);
        jw_post(&jw, &post);
        jw_num(&jw, "read_ms", read_ms);
        jw_num(&jw, "encode_ms", encode_ms);
        jw_num(&jw, "write_ms", write_ms);
        jw_end(&jw);
    } else {
        uint32_t bits = post.d.bits ? post.d.bits : 8;
        fprintf(stderr, "encoded %u x %u -> %u x %u (%s, %u bit%s%s) in %.3f ms -> %s\n", w, h,
                ow, oh, dither_names[post.d.dither], bits, bits > 1 ? "s" : "",
                post.d.grey ? ", grey" : "", encode_ms, out_path);
    }
    status = EXIT_OK;

done:
    if (ctx) {
        glint_free(ctx, rgb);
        glint_free(ctx, out);
    }
    glint_context_destroy(ctx);
    return finish_stdout(status);
}

/* ------------------------------------------------------------------ info */

static int cmd_info(int argc, char **argv)
{
    static const struct option opts[] = {
        {"json", no_argument, NULL, OPT_JSON},
        {"device", required_argument, NULL, OPT_DEVICE},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *cmd = "info";
    const char *scene_path = NULL, *device_opt = NULL;
    int json = 0;

    opterr = 0;
    for (;;) {
        /* "-": positional arguments come back in order as option 1, so that
         * options may follow SCENE; after "--" the rest is positional. */
        int c = getopt_long(argc, argv, "-:vh", opts, NULL);
        if (c == -1) { /* the end, or "--": the rest is positional */
            for (; optind < argc; ++optind)
                if (take_positional(cmd, &scene_path, argv[optind]))
                    return EXIT_USAGE;
            break;
        }
        switch (c) {
        case 1:
            if (take_positional(cmd, &scene_path, optarg))
                return EXIT_USAGE;
            break;
        case OPT_JSON: json = 1; break;
        case OPT_DEVICE: device_opt = optarg; break;
        case 'v': g_verbose++; break;
        case 'h': fputs(usage_info, stdout); return finish_stdout(EXIT_OK);
        default: return option_error(cmd, c, opts, argv);
        }
    }
    if (!scene_path)
        return usage_error(cmd, "missing SCENE");

    int status = EXIT_FAIL;
    cli_log lg = {0};
    glint_context *ctx = NULL;
    glint_scene *scene = NULL;
    double load_ms = 0.0;
    if (!open_scene(&lg, device_selector(device_opt), scene_path, &ctx, &scene, &load_ms))
        goto done;

    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    unsigned mark = lg.errors;
    glint_result rc = glint_scene_get_info(scene, &info);
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot query scene '%s'", scene_path);
        goto done;
    }

    /* the specialization glint render would build (default options) */
    char kopt[512];
    rc = glint_scene_get_kernel_options(scene, NULL, kopt, sizeof kopt);
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot list the kernel options of '%s'", scene_path);
        goto done;
    }
    char buf[32];
    if (json) {
        json_writer w;
        jw_begin(&w, stdout);
        jw_str(&w, "glint_version", glint_version_string());
        jw_str(&w, "device", glint_context_get_device_name(ctx));
        jw_str(&w, "scene", scene_path);
        jw_str(&w, "kernel_options", kopt);
        jw_num(&w, "load_ms", load_ms);
        jw_uint(&w, "triangles", info.triangles);
        jw_uint(&w, "vertices", info.vertices);
        jw_uint(&w, "lights", info.lights);
        jw_uint(&w, "punctual_lights", info.punctual_lights);
        jw_uint(&w, "area_lights", info.area_lights);
        jw_uint(&w, "materials", info.materials);
        jw_uint(&w, "transmissive_materials", info.transmissive_materials);
        jw_vec3(&w, "bounds_min", info.bounds_min);
        jw_vec3(&w, "bounds_max", info.bounds_max);
        jw_uint(&w, "features_mask", info.features);
        jw_key(&w, "features");
        fputc('[', stdout);
        int n = 0;
        for (unsigned b = 0; b < 32; ++b) {
            uint32_t bit = UINT32_C(1) << b;
            if (!(info.features & bit))
                continue;
            if (n++)
                fputc(',', stdout);
            json_string(stdout, feature_label(bit, buf));
        }
        fputc(']', stdout);
        jw_end(&w);
    } else {
        printf("scene:        %s\n", scene_path);
        printf("triangles:    %u\n", info.triangles);
        printf("vertices:     %u\n", info.vertices);
        printf("lights:       %u (punctual %u, area %u)\n", info.lights, info.punctual_lights,
               info.area_lights);
        printf("materials:    %u (transmissive %u)\n", info.materials,
               info.transmissive_materials);
        printf("bounds:       [%g %g %g] .. [%g %g %g]\n", info.bounds_min[0],
               info.bounds_min[1], info.bounds_min[2], info.bounds_max[0], info.bounds_max[1],
               info.bounds_max[2]);
        printf("features:    ");
        int n = 0;
        for (unsigned b = 0; b < 32; ++b) {
            uint32_t bit = UINT32_C(1) << b;
            if (info.features & bit) {
                printf(" %s", feature_label(bit, buf));
                ++n;
            }
        }
        printf("%s\n", n ? "" : " (none)");
        /* "-DGLINT_HAS_SPOT_WARN=1" -> "spot-warn" in the compiled or the left-out list;
         * the light loops (GLINT_CLASSES, a bit per GLINT_LIGHT_CLASS_KEY, and
         * GLINT_CLASS_OTHER) on a line of their own */
        static const char *const kinds[] = {"directional", "point", "smooth-spot", "warn-spot"};
        static const char *const rules[] = {"", "/inverse-square", "/range", "/empirical"};
        char on[512] = "", off[512] = "", loops[400] = "";
        for (const char *t = strstr(kopt, "-DGLINT_"); t; t = strstr(t + 1, "-DGLINT_")) {
            const char *name = t + 8, *eq = strchr(name, '=');
            if (!eq)
                break;
            if (!strncmp(name, "CLASS", 5)) {
                const unsigned long c = strtoul(eq + 1, NULL, 0);
                size_t used = strlen(loops);
                if (!strncmp(name, "CLASS_OTHER", 11)) {
                    if (c)
                        snprintf(loops + used, sizeof loops - used, " general (each light's kind)");
                } else {
                    for (int k = 0; k < 16; ++k)
                        if (c >> k & 1) {
                            snprintf(loops + used, sizeof loops - used, " %s%s",
                                     kinds[(k >> 2) & 3], rules[k & 3]);
                            used = strlen(loops);
                        }
                }
                continue;
            }
            if (!strncmp(name, "HAS_", 4))
                name += 4;
            char label[40];
            size_t len = (size_t)(eq - name) < sizeof label - 1 ? (size_t)(eq - name) : sizeof label - 1;
            for (size_t i = 0; i < len; ++i)
                label[i] = name[i] == '_' ? '-' : (char)tolower((unsigned char)name[i]);
            label[len] = 0;
            char *list = eq[1] == '1' ? on : off;
            size_t used = strlen(list);
            snprintf(list + used, sizeof on - used, " %s", label);
        }
        printf("kernel:       compiled in:%s\n", on[0] ? on : " (nothing)");
        printf("              left out:%s\n", off[0] ? off : " (nothing)");
        printf("              light loops:%s\n", loops);
        printf("              (%s)\n", kopt);
    }
    status = EXIT_OK;

done:
    glint_scene_destroy(scene);
    glint_context_destroy(ctx);
    return finish_stdout(status);
}

/* ------------------------------------------------------------------ devices */

static int cmd_devices(int argc, char **argv)
{
    static const struct option opts[] = {
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *cmd = "devices";
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":vh", opts, NULL)) != -1) {
        switch (c) {
        case 'v': g_verbose++; break;
        case 'h': fputs(usage_devices, stdout); return finish_stdout(EXIT_OK);
        default: return option_error(cmd, c, opts, argv);
        }
    }
    if (optind < argc)
        return usage_error(cmd, "unexpected argument '%s'", argv[optind]);

    uint32_t count = 0;
    glint_result rc = glint_device_list(NULL, 0, &count);
    if (rc != GLINT_OK) {
        report_failure(NULL, 0, rc, "cannot list OpenCL devices");
        return EXIT_FAIL;
    }
    if (count == 0) {
        cli_error("no OpenCL devices found");
        return EXIT_FAIL;
    }
    glint_device_info *devs = calloc(count, sizeof *devs);
    if (!devs) {
        cli_error("out of memory");
        return EXIT_FAIL;
    }
    devs[0].size = sizeof *devs;
    uint32_t cap = count;
    rc = glint_device_list(devs, cap, &count);
    if (rc != GLINT_OK) {
        report_failure(NULL, 0, rc, "cannot list OpenCL devices");
        free(devs);
        return EXIT_FAIL;
    }
    uint32_t n = count < cap ? count : cap;
    for (uint32_t i = 0; i < n; ++i) {
        const glint_device_info *d = &devs[i];
        printf("%u:%u  %.*s  [%s]\n", (unsigned)d->platform_index, (unsigned)d->device_index,
               (int)sizeof d->name, d->name,
               d->is_cpu ? "CPU" : d->is_gpu ? "GPU" : "other");
    }
    free(devs);
    return finish_stdout(EXIT_OK);
}

/* ------------------------------------------------------------------ bench */

/* glint bench ARGS: the benchmark is its own program (bench/glint_bench.c,
 * which links the library's internals and the tests' float64 reference),
 * built by make bench as glint-bench beside this binary; run it in place. */
static int cmd_bench(char **argv)
{
    static const char name[] = "glint-bench";
    char path[4096];
    ssize_t n = readlink("/proc/self/exe", path, sizeof path - sizeof name);
    if (n > 0)
        path[n] = '\0';
    char *slash = n > 0 ? strrchr(path, '/') : NULL;
    if (!slash) {
        cli_error("cannot find the folder of this program (where %s is)", name);
        return EXIT_FAIL;
    }
    memcpy(slash + 1, name, sizeof name);
    argv[0] = path;
    execv(path, argv);
    cli_error("cannot run '%s': %s (build it with 'make bench' or 'make build/%s')", path,
              strerror(errno), name);
    return EXIT_FAIL;
}

/* ------------------------------------------------------------------ main */

static int cmd_version(void)
{
    printf("glint %s\n", glint_version_string());
    if (glint_version_number() != GLINT_VERSION_NUMBER)
        cli_warning("library version %d differs from the header's %d", glint_version_number(),
                    GLINT_VERSION_NUMBER);
    return finish_stdout(EXIT_OK);
}

static int is_verbose_flag(const char *a)
{
    if (strcmp(a, "--verbose") == 0)
        return 1;
    if (a[0] != '-' || a[1] != 'v')
        return 0;
    int n = 0;
    for (const char *p = a + 1; *p; ++p, ++n)
        if (*p != 'v')
            return 0;
    return n;
}

int main(int argc, char **argv)
{
    int i = 1;
    for (; i < argc; ++i) {
        const char *a = argv[i];
        if (a[0] != '-' || a[1] == '\0')
            break;
        if (strcmp(a, "--") == 0) {
            ++i;
            break;
        }
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage_main, stdout);
            return finish_stdout(EXIT_OK);
        }
        if (strcmp(a, "--version") == 0)
            return cmd_version();
        int v = is_verbose_flag(a);
        if (v) {
            g_verbose += v;
            continue;
        }
        return usage_error(NULL, "unknown option '%s'", a);
    }
    if (i >= argc) {
        fputs(usage_main, stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[i];
    int sub_argc = argc - i;
    char **sub_argv = argv + i;
    if (strcmp(cmd, "render") == 0)
        return cmd_render(sub_argc, sub_argv);
    if (strcmp(cmd, "encode") == 0)
        return cmd_encode(sub_argc, sub_argv);
    if (strcmp(cmd, "info") == 0)
        return cmd_info(sub_argc, sub_argv);
    if (strcmp(cmd, "devices") == 0)
        return cmd_devices(sub_argc, sub_argv);
    if (strcmp(cmd, "bench") == 0)
        return cmd_bench(sub_argv);
    if (strcmp(cmd, "version") == 0)
        return cmd_version();
    if (strcmp(cmd, "help") == 0) {
        const char *topic = i + 1 < argc ? argv[i + 1] : NULL;
        const char *text = !topic                        ? usage_main
                           : strcmp(topic, "render") == 0  ? usage_render
                           : strcmp(topic, "encode") == 0  ? usage_encode
                           : strcmp(topic, "info") == 0    ? usage_info
                           : strcmp(topic, "devices") == 0 ? usage_devices
                                                           : NULL;
        if (!text)
            return usage_error(NULL, "no help for unknown command '%s'", topic);
        fputs(text, stdout);
        return finish_stdout(EXIT_OK);
    }
    return usage_error(NULL, "unknown command '%s'", cmd);
}
