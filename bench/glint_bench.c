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

#include "run.h"

extern char **environ;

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
    "  transparency 40% transmissive spheres and crossing panes, 100k and 1M triangles,\n"
    "               1920x1080: gl-peer --transparency sorted side by side, and the\n"
    "               same scenes with kt 0 (in default)\n"
    "  shadows      4 lights casting (a directional and 3 spots) in the spheres scene at\n"
    "               100k x 8, 1M x 8 and 100k x 256 lights, 1920x1080, beside no shadows,\n"
    "               the maps kept and drawn every frame (in default)\n"
    "  lanes        the vertex stage at 8 and 16 vertices a work-item, spheres at 100k\n"
    "               and 1M triangles x 8 and 256 lights, 1920x1080 (in default)\n"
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
    "  --shading MODE      gouraud (default), phong (per pixel) or adaptive, likewise\n"
    "  --tolerance T       adaptive shading's tolerance in 8-bit steps (default 1)\n"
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
    OPT_TOLERANCE,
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
        {"tolerance", required_argument, NULL, OPT_TOLERANCE},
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
            if (strcmp(optarg, "gouraud") && strcmp(optarg, "phong") && strcmp(optarg, "adaptive"))
                return usage_error("--shading must be gouraud, phong or adaptive, not '%s'",
                                   optarg);
            b->shading = strcmp(optarg, "phong") == 0      ? GLINT_SHADING_PHONG
                         : strcmp(optarg, "adaptive") == 0 ? GLINT_SHADING_ADAPTIVE
                                                           : GLINT_SHADING_GOURAUD;
            break;
        case OPT_TOLERANCE: {
            double t;
            if (!parse_double(optarg, 0.01, 255, &t))
                return usage_error("--tolerance must be a number in 0.01..255, not '%s'", optarg);
            b->tolerance = (float)t;
            break;
        }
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
                                         "models",     "transparency", "shadows",  "lanes"};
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
    int transparency = !b.scene_file && has(b.suite, "transparency");
    int shadows = !b.scene_file && has(b.suite, "shadows");
    int lanes = !b.scene_file && has(b.suite, "lanes");
    int speed = b.scene_file || has(b.suite, "triangles") || has(b.suite, "lights") ||
                has(b.suite, "resolution") || has(b.suite, "scale") || models || transparency ||
                shadows || lanes;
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
        for (size_t i = 0; i < nsweeps; ++i)
            if (has(b.suite, sweeps[i].name))
                b.steps += (unsigned)sweep_size(&b, &sweeps[i]);
        if (accuracy)
            b.steps += (unsigned)accuracy_steps(&b);
        if (dither)
            b.steps += (unsigned)dither_steps(&b);
        char *model_paths[MODELS_MAX];
        const size_t nmodels = models ? model_files(&b, model_paths) : 0;
        b.steps += (unsigned)nmodels;
        if (transparency)
            b.steps += (unsigned)transparency_steps(&b);
        if (shadows)
            b.steps += (unsigned)shadows_steps(&b);
        if (lanes)
            b.steps += (unsigned)lanes_steps(&b);
        for (size_t i = 0; i < nsweeps; ++i)
            if (has(b.suite, sweeps[i].name))
                run_sweep(&b, &sweeps[i]);
        if (models)
            run_models(&b, model_paths, nmodels);
        if (transparency)
            run_transparency(&b);
        if (shadows)
            run_shadows(&b);
        if (lanes)
            run_lanes(&b);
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

