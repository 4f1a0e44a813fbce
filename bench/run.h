/* run.h: the bench runner's parts (build/glint-bench), one file each:
 *   glint_bench.c     options and main
 *   runner.c          messages, records (JSON lines, CSV), scenes, timing
 *                     rounds for glint and gl-peer
 *   suite_speed.c     the speed cases and the sweeps
 *   suite_accuracy.c  the accuracy series (and --scene)
 *   suite_models.c    the shared models against gl-peer
 *   suite_dither.c    the post stage's methods
 *   report.c          gnuplot data and the summary table
 *   suite_transparency.c  transmissive spheres and panes against gl-peer sorted
 *   suite_shadows.c   casting lights against none; 16 lanes against 8
 * accuracy.c (bench.h) is the float64 truth they measure against. */
#ifndef GLINT_BENCH_RUN_H
#define GLINT_BENCH_RUN_H
#include <limits.h>
#include <stdio.h>

#include "bench.h"
#include "eye.h"
#include "../host/cli/shared.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

/* ------------------------------------------------------------------ state */

#define STAGES 6
extern const char *const stage_key[STAGES];
extern const size_t stage_off[STAGES];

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
    int peer_sorted; /* the peer blends sorted transmissive triangles (transparency suite) */
    int kt_ignored;  /* every material's kt set to 0 after loading (the opaque twin) */
    uint32_t cast_lights; /* shadows suite: the scene's first directional light and first
                             spots cast, this many in all (0: the file's marks) */
    int shadow_redraw;    /* glint_render_desc.shadow_redraw */
    uint32_t lanes; /* lanes suite: glint_render_desc.lanes (0: the device's) */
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
    double tolerance;     /* adaptive shading's, else 0 */
    double pixel_share;   /* covered pixels lit per pixel: 1 per-pixel, 0 Gouraud */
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
    float tolerance; /* --tolerance: adaptive shading's (0 = its default, 1) */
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

typedef struct sweep_point {
    uint32_t tris, lights, w, h;
} sweep_point;

typedef struct sweep {
    const char *name;
    const char *kind; /* gen_scene.py --kind */
    const sweep_point *points, *quick;
    size_t n, nquick;
    int peer; /* gl-peer beside glint (when given) */
} sweep;

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* FLIP's default observer: 0.7 m from a 0.7 m wide 3840-pixel display. */
#define FLIP_PPD (3840 * M_PI / 180)

#define DITHER_SCENE "scenes/demo.gltf"

#define MODELS_MAX 64

void progress(bench *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* report.c */
int close_out(const bench *b, FILE *f, const char *name);
FILE *open_out(const bench *b, const char *name);
void summary(bench *b, FILE *f);
int write_dat(bench *b);

/* runner.c */
void clear_progress(void);
const char *find_program(const char *name, char *buf, size_t size);
void glint_log(void *user, glint_log_level level, glint_result code, const char *message);
int glint_round(bench *b, glint_scene *s, glint_frame *f, const glint_render_desc *base, uint32_t max_frames, double budget_ms, uint32_t *frames, glint_render_stats *st, size_t *n, glint_timing *g, int first_round);
const char *interp_name(glint_interp i);
int mkdir_p(const char *path);
/* sorted: gl-peer --transparency sorted (an application's blending of the transmissive
 * triangles, sorted back to front) */
int peer_round(bench *b, const char *scene, uint32_t w, uint32_t h, uint32_t frames, int sorted, double *med, double *min, double *first, char *renderer, size_t rsize);
void *push_zeroed(void **arr, size_t *n, size_t *cap, size_t size, size_t first);
void rec_common(bench *b, record *r);
void rec_emit(bench *b, const record *r, FILE *jsonl, FILE *csv, int *header_done);
void rec_num(record *r, const char *key, double v);
void rec_str(record *r, const char *key, const char *v);
void rec_timing(record *r, const glint_timing *g);
void rec_uint(record *r, const char *key, uint64_t v);
int run_capture(char *const argv[], char **out);
/* transparent: gen_scene.py --transparent F (NULL: none) */
int scene_generate(bench *b, const char *kind, uint32_t tris, uint32_t lights, const char *transparent, char *path, size_t size);
int scene_load(bench *b, const char *path, glint_scene **s, glint_scene_info *info, double *load_ms);
const char *shading_name(glint_shading s);
void timing_finish(glint_timing *g, const glint_render_stats *st, size_t n);

/* suite_accuracy.c */
size_t accuracy_steps(const bench *b);
double flip_run(bench *b, const char *ref_png, const uint8_t *rgb, uint32_t w, uint32_t h, double ppd);
void note_skipped(bench *b, const char *series, const char *why);
void run_accuracy(bench *b);
void run_scene(bench *b);
int scratch_png(bench *b, const char *what, const uint8_t *rgb, uint32_t w, uint32_t h, char *path, size_t size);

/* suite_dither.c */
extern const uint32_t dither_bits[];
extern const dither_method dither_methods[];
size_t dither_steps(const bench *b);
void run_dither(bench *b);

/* suite_models.c */
size_t model_files(const bench *b, char **out);
void run_models(bench *b, char **files, size_t n);

/* suite_transparency.c */
size_t transparency_steps(const bench *b);
void run_transparency(bench *b);

/* suite_shadows.c: the shadows and lanes suites */
size_t shadows_steps(const bench *b);
void run_shadows(bench *b);
size_t lanes_steps(const bench *b);
void run_lanes(bench *b);

/* suite_speed.c */
void rec_case(record *r, const char *scene, const char *kind, uint32_t nominal, const glint_scene_info *info, uint32_t width, uint32_t height, glint_interp interp, glint_shading shading);
void run_sweep(bench *b, const sweep *sw);
int speed_measure(bench *b, speed_result *c);
speed_result *speed_push(bench *b);
/* The next speed case (a step of the run) of sweep_name at w x h, zeroed
 * but for those; NULL when out of memory (counted as a failure). */
speed_result *speed_next(bench *b, const char *sweep_name, uint32_t w, uint32_t h);
/* Measures c and records it, or counts a failure. */
void speed_finish(bench *b, speed_result *c);
void speed_record(bench *b, const speed_result *c);
size_t sweep_size(const bench *b, const sweep *sw);
extern const sweep sweeps[];
extern const size_t nsweeps, ndither_bits;

#endif
