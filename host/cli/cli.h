/* cli.h: what the glint commands share (cli.c). Every command file
 * (render.c, encode.c, info.c, and glint.c with main) uses only the public
 * API, glint.h. */
#ifndef GLINT_CLI_H
#define GLINT_CLI_H

#include <getopt.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "glint.h"
#include "shared.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

/* Verbosity from -v/--verbose (global or per command): 1 = info, 2 = debug. */
extern int g_verbose;
extern int g_allow_outside_uris; /* --allow-outside-uris: glint_context_desc's */

/* ------------------------------------------------------------------ logging and errors */

/* Counts the errors the library logged, so that a failing call whose error
 * was not logged still gets one line of explanation. */
typedef struct cli_log {
    unsigned errors;
} cli_log;

/* A context desc whose log callback prints to stderr (and arms the
 * first-run notice), counting errors in lg. */
void cli_context_desc(glint_context_desc *cd, cli_log *lg, const char *device);
/* After a failing call: explain it unless the logger already did (errors
 * counted since mark). */
void report_failure(const cli_log *lg, unsigned mark, glint_result rc, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void cli_warning(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* "glint CMD: MESSAGE" and the hint to --help; returns EXIT_USAGE. */
int usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The command's one positional argument (a second one is a usage error). */
int take_positional(const char *cmd, const char **slot, const char *arg);
/* The usage error of a getopt_long result c that no case took. */
int option_error(const char *cmd, int c, const struct option *opts, char **argv);
/* Flushes stdout; a write error there turns status into EXIT_FAIL. */
int finish_stdout(int status);

/* ------------------------------------------------------------------ parsing */

/* An integer in [lo, hi] (the whole string). */
int parse_long(const char *s, long lo, long hi, long *out);
/* The index of s among names[0..n), -1 when it is none of them. */
int name_index(const char *s, const char *const *names, int n);
/* --device, else GLINT_DEVICE, else NULL. */
const char *device_selector(const char *opt);
/* "point", ... or "bit-N". */
const char *feature_label(uint32_t bit, char buf[32]);

typedef enum out_format { OUT_PNG, OUT_PPM, OUT_EXR } out_format;
/* The output format from the file name's extension; 0 when unknown. */
int output_format(const char *path, out_format *fmt);

/* ------------------------------------------------------------------ JSON */

typedef struct json_writer {
    FILE *f;
    int fields;
} json_writer;

void jw_begin(json_writer *w, FILE *f);
void jw_end(json_writer *w);
void jw_key(json_writer *w, const char *key);
void jw_str(json_writer *w, const char *key, const char *v);
void jw_uint(json_writer *w, const char *key, unsigned long long v);
void jw_num(json_writer *w, const char *key, double v);
void jw_null(json_writer *w, const char *key);
void jw_vec3(json_writer *w, const char *key, const float v[3]);

/* ------------------------------------------------------------------ helpers */

double now_ms(void);
/* The median of the double at offset in each of st[0..n), through tmp. */
double stats_median(const glint_render_stats *st, size_t n, size_t offset, double *tmp);
/* A context on device and the scene at path loaded into it (load_ms: the
 * load's wall time); 0 after reporting a failure. */
int open_scene(cli_log *lg, const char *device, const char *path, glint_context **ctx,
               glint_scene **scene, double *load_ms);

/* ------------------------------------------------------------------ options */

enum {
    OPT_WIDTH = 256,
    OPT_HEIGHT,
    OPT_INTERP,
    OPT_SHADING,
    OPT_KERNEL,
    OPT_LIGHT_STAGING,
    OPT_LANES,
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
    OPT_PNG,
    OPT_REFRACTION,
    OPT_SHADOWS,
    OPT_SHADOW_RES,
    OPT_SHADOW_FILTER,
    OPT_SHADOW_BIAS,
    OPT_SHADOW_MAPS,
    OPT_TOLERANCE,
    OPT_ALLOW_OUTSIDE_URIS
};

/* The post stage's options, shared by render and encode. */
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

/* The help text of the post stage's options (render and encode). */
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

/* Names by enum value (glint_dither, glint_scan, glint_domain,
 * glint_saturate, glint_png_compression). */
extern const char *const dither_names[], *const scan_names[], *const domain_names[],
    *const saturate_names[], *const png_names[];

typedef struct cli_post {
    glint_encode_desc d;
    double gamma_exact; /* as given, for the JSON */
    glint_png_compression png;
    int given;          /* some post option was given (EXR output ignores them) */
} cli_post;

/* Defaults: the encode desc initialized, nothing given. */
void cli_post_init(cli_post *p);
/* One post stage option: 0 = not one, 1 = taken, EXIT_USAGE (2) = a usage error. */
int post_option(const char *cmd, int c, const char *arg, cli_post *p);
/* n of a halftone n (the output n times larger), else 1. */
uint32_t post_scale_of(const cli_post *p);
/* The post stage fields of the JSON line. */
void jw_post(json_writer *w, const cli_post *p);

/* ------------------------------------------------------------------ commands */

int cmd_render(int argc, char **argv); /* render.c */
int cmd_encode(int argc, char **argv); /* encode.c */
int cmd_info(int argc, char **argv);   /* info.c */
int cmd_devices(int argc, char **argv);
/* Their help texts (glint help CMD). */
extern const char usage_render[], usage_encode[], usage_info[], usage_devices[];

#endif
