/* bench/dither.c: the post stage's bench (make bench-dither; not part of
 * make test).
 *
 *   build/bench-dither [--rounds N] [--no-lut] [--no-quality] [--scene FILE] [--width W]
 *                      [--height H] [--rows R] [--steps C]   (R, C: wavefront bands, tiles)
 *
 * 1. Speed: Floyd-Steinberg, RGB to 8 bits, on a rendered W x H image
 *    (default 1920 x 1080 of scenes/demo.gltf): the device's wavefront
 *    against the serial C reference in the same run, best of N, their
 *    outputs compared byte for byte; the ordered (Bayer) dither and the plain
 *    encode as the floor; ImageMagick's Floyd-Steinberg when installed.
 * 2. Quality per method (1-bit grey and 2-bit RGB of a ramp image): the mean
 *    error after the display transfer (displayed linear value - input) and
 *    the eye-filtered error (RMS difference of a Gaussian low-pass, sigma 1.5
 *    input pixels, of the displayed linear values and of the input), next to
 *    the device time.
 * 3. Exactness: the 8-bit tables (sRGB, gamma 2.2) against the float64
 *    definition for every float in [0, 1], on the host and on the device.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>

#include "../host/frame.h"
#include "eye.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static void die(const char *what, glint_result r)
{
    fprintf(stderr, "bench-dither: %s: %s\n", what, glint_result_name(r));
    exit(1);
}

#define CHECK(what, expr)                                                                          \
    do {                                                                                           \
        glint_result r_ = (expr);                                                                  \
        if (r_ != GLINT_OK)                                                                        \
            die(what, r_);                                                                         \
    } while (0)

static void log_fn(void *user, glint_log_level level, glint_result code, const char *msg)
{
    if (level <= GLINT_LOG_LEVEL_WARNING)
        fprintf(stderr, "bench-dither: %s\n", msg);
}

/* Planes holding `planes` and a post stage for them (the post stage's
 * objects alone, no frame). */
typedef struct bench_frame {
    glint_context *ctx;
    glint_planes pl;
    glint_post post;
    double build_ms; /* the post stage's programs, built at the first run */
    uint32_t w, h;
    const float *planes;
} bench_frame;

static void bench_frame_init(bench_frame *b, glint_context *ctx, uint32_t w, uint32_t h,
                             const float *planes)
{
    b->ctx = ctx;
    b->w = w;
    b->h = h;
    b->planes = planes;
    CHECK("planes", glint__planes_create(ctx, w, h, &b->pl));
    CHECK("post stage", glint__post_create(ctx, w, h, &b->post));
    if (clEnqueueWriteBuffer(ctx->queue, b->pl.d_color, CL_TRUE, 0, (size_t)w * h * 12, planes, 0,
                             NULL, NULL) != CL_SUCCESS)
        die("upload", GLINT_ERROR_INTERNAL);
    b->build_ms = 0;
}

/* One device run of d: wall time of enqueue + finish, and the device span
 * of its launches (profiling events). */
static void bench_frame_release(bench_frame *b)
{
    glint__planes_release(&b->pl);
    glint__post_release(b->ctx, &b->post);
}

static void device_once(bench_frame *b, const glint_post_params *p, double *wall, double *span)
{
    CHECK("prepare", glint__post_prepare(b->ctx, &b->post, b->w, b->h, p));
    clFinish(b->ctx->queue);
    cl_event e0, e1;
    double t0 = now_ms();
    CHECK("post stage", glint__post_stage(b->ctx, NULL, &b->post, &b->pl, &e0, &e1, &b->build_ms));
    clFinish(b->ctx->queue);
    *wall = now_ms() - t0;
    cl_ulong s = 0, e = 0;
    clGetEventProfilingInfo(e0, CL_PROFILING_COMMAND_START, sizeof s, &s, NULL);
    clGetEventProfilingInfo(e1, CL_PROFILING_COMMAND_END, sizeof e, &e, NULL);
    *span = (e - s) * 1e-6;
    clReleaseEvent(e0);
    clReleaseEvent(e1);
}

static double device_best(bench_frame *b, const glint_post_params *p, int rounds)
{
    double best = INFINITY, w, s;
    device_once(b, p, &w, &s); /* warm: tables, buffers, kernel code */
    for (int i = 0; i < rounds; ++i) {
        device_once(b, p, &w, &s);
        best = w < best ? w : best;
    }
    return best;
}

static uint8_t *device_image(bench_frame *b, const glint_post_params *p)
{
    double w, s;
    device_once(b, p, &w, &s);
    size_t n = (size_t)b->post.out_width * b->post.out_height * 3;
    uint8_t *out = malloc(n);
    if (!out || clEnqueueReadBuffer(b->ctx->queue, b->post.d_rgb8, CL_TRUE, 0, n, out, 0, NULL,
                                    NULL) != CL_SUCCESS)
        die("readback", GLINT_ERROR_INTERNAL);
    return out;
}

static double serial_best(const glint_post_params *p, uint32_t w, uint32_t h, const float *planes,
                          int rounds, uint8_t **keep)
{
    glint_post_tables tb;
    CHECK("tables", glint__post_tables_build(NULL, p, &tb));
    uint8_t *out = malloc(glint__post_out_bytes(p, w, h));
    double best = INFINITY;
    for (int i = 0; i < rounds; ++i) {
        double t0 = now_ms();
        CHECK("serial", glint__post_serial(NULL, p, &tb, w, h, planes, out, NULL));
        double t = now_ms() - t0;
        best = t < best ? t : best;
    }
    glint__post_tables_free(NULL, &tb);
    *keep = out;
    return best;
}

static glint_post_params params(glint_dither m, uint32_t bits, uint32_t grey, glint_domain dom)
{
    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
    d.dither = m;
    d.bits = bits;
    d.grey = grey;
    d.domain = dom;
    glint_post_params p;
    CHECK("params", glint__post_params(NULL, &d, &p));
    return p;
}

/* ------------------------------------------------------------ ImageMagick */

static const char *imagemagick(void)
{
    static const char *cands[] = {"convert-im6.q16", "/usr/bin/convert", "magick", "convert"};
    for (size_t i = 0; i < sizeof cands / sizeof cands[0]; ++i) {
        char cmd[256];
        snprintf(cmd, sizeof cmd, "%s -version 2>/dev/null | grep -q ImageMagick", cands[i]);
        if (system(cmd) == 0)
            return cands[i];
    }
    return NULL;
}

static double run_ms(const char *cmd)
{
    double t0 = now_ms();
    int rc = system(cmd);
    double t = now_ms() - t0;
    return rc == 0 ? t : NAN;
}

/* 16-bit PPM of the display-encoded image (what ImageMagick dithers). */
static void write_ppm16(const char *path, const float *planes, uint32_t w, uint32_t h)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        die(path, GLINT_ERROR_IO);
    fprintf(f, "P6\n%u %u\n65535\n", w, h);
    size_t plane = (size_t)w * h;
    for (size_t i = 0; i < plane; ++i)
        for (int c = 0; c < 3; ++c) {
            double x = planes[c * plane + i];
            x = x > 0 ? (x < 1 ? x : 1) : 0;
            double v = x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055;
            unsigned q = (unsigned)floor(v * 65535 + 0.5);
            fputc((int)(q >> 8), f);
            fputc((int)(q & 255), f);
        }
    fclose(f);
}

/* ------------------------------------------------------------ quality */

typedef struct quality {
    double mean_err, eye_rms;
} quality;

/* out: RGB8 of the output size; planes: the input (eye.h: the shown light
 * D(q / 255) of each stored byte against the value the transfer sees). */
static quality measure(const glint_post_params *p, const uint8_t *out, uint32_t w, uint32_t h,
                       const float *planes)
{
    bench_eye_error e;
    if (bench_eye_post(p, out, w, h, planes, BENCH_EYE_SIGMA_PX, &e))
        die("quality", GLINT_ERROR_OUT_OF_MEMORY);
    quality qu = {e.mean, e.eye_rms};
    return qu;
}

/* ------------------------------------------------------------ every float */

typedef struct lut_job {
    const glint_encode_lut *lut;
    float gamma;
    uint32_t lo, hi;
    uint64_t bad;
} lut_job;

static void *lut_worker(void *arg)
{
    lut_job *j = arg;
    for (uint64_t u = j->lo; u < j->hi; ++u) {
        float x;
        uint32_t b = (uint32_t)u;
        memcpy(&x, &b, 4);
        j->bad += glint__lut_apply(j->lut, x) != glint__code_reference(j->gamma, 255, x);
    }
    return NULL;
}

/* All floats in [0, 1]: host table (2 threads) and device encode (batches). */
static void check_all_floats(glint_context *ctx, float gamma)
{
    const uint32_t end = 0x3f800001u;
    glint_encode_lut lut;
    CHECK("table", glint__encode_lut_build(NULL, gamma, &lut));
    double t0 = now_ms();
    lut_job jobs[2] = {{&lut, gamma, 0, end / 2, 0}, {&lut, gamma, end / 2, end, 0}};
    pthread_t th;
    pthread_create(&th, NULL, lut_worker, &jobs[1]);
    lut_worker(&jobs[0]);
    pthread_join(th, NULL);
    uint64_t host_bad = jobs[0].bad + jobs[1].bad;
    double host_ms = now_ms() - t0;
    /* device: the encode kernel over batches of 3 x 2^22 floats */
    const uint32_t W = 2048, H = 2048, per = W * H * 3;
    float *batch = malloc((size_t)per * sizeof *batch);
    bench_frame b;
    bench_frame_init(&b, ctx, W, H, batch);
    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
    d.gamma = gamma;
    glint_post_params p;
    CHECK("params", glint__post_params(NULL, &d, &p));
    uint8_t *rgb = malloc(per);
    uint64_t dev_bad = 0;
    t0 = now_ms();
    for (uint64_t start = 0; start < end; start += per) {
        size_t plane = (size_t)W * H;
        for (uint32_t i = 0; i < per; ++i) {
            uint64_t u = start + i < end ? start + i : end - 1;
            uint32_t bits = (uint32_t)u;
            /* planes: channel c of pixel i at c * plane + i */
            memcpy(&batch[(i % 3) * plane + i / 3], &bits, 4);
        }
        clEnqueueWriteBuffer(ctx->queue, b.pl.d_color, CL_TRUE, 0, (size_t)per * 4, batch, 0, NULL,
                             NULL);
        CHECK("prepare", glint__post_prepare(ctx, &b.post, W, H, &p));
        cl_event e0;
        CHECK("encode", glint__post_stage(ctx, NULL, &b.post, &b.pl, &e0, NULL, &b.build_ms));
        clReleaseEvent(e0);
        clEnqueueReadBuffer(ctx->queue, b.post.d_rgb8, CL_TRUE, 0, per, rgb, 0, NULL, NULL);
        for (uint32_t i = 0; i < per && start + i < end; ++i) {
            float x = batch[(i % 3) * plane + i / 3];
            dev_bad += rgb[3 * (i / 3) + i % 3] != glint__code_reference(gamma, 255, x);
        }
    }
    double dev_ms = now_ms() - t0;
    printf("  %-8s %u floats: host %llu mismatches (%.1f s), device %llu mismatches (%.1f s)\n",
           gamma == 0 ? "sRGB" : "gamma", end, (unsigned long long)host_bad, host_ms / 1e3,
           (unsigned long long)dev_bad, dev_ms / 1e3);
    free(rgb);
    free(batch);
    bench_frame_release(&b);
    glint__encode_lut_free(NULL, &lut);
}

/* ------------------------------------------------------------ images */

static float *render_planes(glint_context *ctx, const char *scene, uint32_t w, uint32_t h)
{
    glint_scene *s;
    if (glint_scene_load_file(ctx, scene, &s) != GLINT_OK)
        return NULL;
    glint_frame *f;
    glint_frame_desc fd = {sizeof(glint_frame_desc), w, h};
    CHECK("frame", glint_frame_create(ctx, &fd, &f));
    CHECK("render", glint_render(ctx, s, NULL, f));
    size_t plane = (size_t)w * h;
    float *planes = malloc(plane * 3 * sizeof *planes);
    for (uint32_t c = 0; planes && c < 3; ++c)
        CHECK("readback", glint__planes_region(ctx, &f->planes, c, 0, 0, w, h, planes + c * plane));
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    return planes;
}

/* Linear ramps: grey left to right, red and blue top to bottom. */
static float *ramp_planes(uint32_t w, uint32_t h)
{
    size_t plane = (size_t)w * h;
    float *p = malloc(plane * 3 * sizeof *p);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            size_t i = (size_t)y * w + x;
            float g = (x + 0.5f) / w, v = (y + 0.5f) / h;
            p[i] = g * v;
            p[plane + i] = g;
            p[2 * plane + i] = g * (1 - v);
        }
    return p;
}

int main(int argc, char **argv)
{
    int rounds = 7, do_lut = 1, do_quality = 1;
    uint32_t w = 1920, h = 1080;
    const char *scene = "scenes/demo.gltf";
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--rounds") && i + 1 < argc)
            rounds = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--no-lut"))
            do_lut = 0;
        else if (!strcmp(argv[i], "--no-quality"))
            do_quality = 0;
        else if (!strcmp(argv[i], "--rows") && i + 1 < argc) /* wavefront tuning */
            glint__post_band_rows = (uint32_t)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--steps") && i + 1 < argc)
            glint__post_tile_steps = (uint32_t)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--scene") && i + 1 < argc)
            scene = argv[++i];
        else if (!strcmp(argv[i], "--width") && i + 1 < argc)
            w = (uint32_t)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--height") && i + 1 < argc)
            h = (uint32_t)atoi(argv[++i]);
        else {
            fprintf(stderr,
                    "usage: %s [--rounds N] [--no-lut] [--no-quality] [--scene FILE] "
                    "[--width W] [--height H]\n",
                    argv[0]);
            return 2;
        }
    }
    glint_context_desc cd = GLINT_CONTEXT_DESC_INIT;
    cd.device = getenv("GLINT_DEVICE");
    cd.log = log_fn;
    glint_context *ctx;
    CHECK("context", glint_context_create(&cd, &ctx));
    printf("bench-dither: %s, %u x %u, best of %d\n", glint_context_get_device_name(ctx), w, h, rounds);

    /* 1. speed */
    float *planes = render_planes(ctx, scene, w, h);
    const char *what = scene;
    if (!planes) {
        planes = ramp_planes(w, h);
        what = "ramps";
    }
    printf("\nspeed (%s, RGB):\n", what);
    bench_frame b;
    bench_frame_init(&b, ctx, w, h, planes);
    glint_post_params fs = params(GLINT_DITHER_FS, 8, 0, GLINT_DOMAIN_DISPLAY);
    uint8_t *ref;
    double serial = serial_best(&fs, w, h, planes, rounds, &ref);
    double device = device_best(&b, &fs, rounds);
    uint8_t *dev = device_image(&b, &fs);
    size_t n = (size_t)w * h * 3, diff = 0;
    for (size_t i = 0; i < n; ++i)
        diff += dev[i] != ref[i];
    printf("  Floyd-Steinberg 8 bits: device %.2f ms, serial C %.2f ms: device/serial %.3f "
           "(%zu bytes differ)\n",
           device, serial, device / serial, diff);
    free(dev);
    free(ref);
    glint_post_params fs1 = params(GLINT_DITHER_FS, 1, 0, GLINT_DOMAIN_DISPLAY);
    double serial1 = serial_best(&fs1, w, h, planes, rounds, &ref);
    free(ref);
    double device1 = device_best(&b, &fs1, rounds);
    printf("  Floyd-Steinberg 1 bit:  device %.2f ms, serial C %.2f ms\n", device1, serial1);
    glint_post_params bayer = params(GLINT_DITHER_BAYER, 8, 0, GLINT_DOMAIN_DISPLAY);
    glint_post_params none = params(GLINT_DITHER_NONE, 8, 0, GLINT_DOMAIN_DISPLAY);
    printf("  floor: Bayer 8x8 device %.2f ms; plain encode device %.2f ms\n",
           device_best(&b, &bayer, rounds), device_best(&b, &none, rounds));
    const char *im = imagemagick();
    if (im) {
        char cmd[1024], dir[] = "/tmp/bench-dither-XXXXXX";
        if (mkdtemp(dir)) {
            char in[128], pal[128];
            snprintf(in, sizeof in, "%s/in.ppm", dir);
            snprintf(pal, sizeof pal, "%s/pal.ppm", dir);
            write_ppm16(in, planes, w, h);
            /* the 8 colours of 1 bit per channel: FS to them is per-channel 1 bit */
            snprintf(cmd, sizeof cmd,
                     "%s -size 1x1 xc:black xc:red xc:lime xc:blue xc:yellow "
                     "xc:cyan xc:magenta xc:white +append %s",
                     im, pal);
            if (system(cmd) == 0) {
                double best = INFINITY, base = INFINITY;
                for (int i = 0; i < 3; ++i) {
                    snprintf(cmd, sizeof cmd, "%s %s -dither FloydSteinberg -remap %s %s/o.ppm", im,
                             in, pal, dir);
                    double t = run_ms(cmd);
                    best = t < best ? t : best;
                    snprintf(cmd, sizeof cmd, "%s %s %s/o.ppm", im, in, dir);
                    t = run_ms(cmd);
                    base = t < base ? t : base;
                }
                printf("  ImageMagick (%s) -dither FloydSteinberg -remap to the 8 colours of 1 bit "
                       "per channel: %.0f ms (%.0f ms of it reading and writing the files)\n",
                       im, best, base);
            }
            snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
            if (system(cmd) != 0)
                fprintf(stderr, "bench-dither: could not remove %s\n", dir);
        }
    } else {
        printf("  ImageMagick: not installed (apt-get install imagemagick)\n");
    }
    bench_frame_release(&b);
    free(planes);

    /* 2. quality */
    float *ramp = do_quality ? ramp_planes(w, h) : NULL;
    bench_frame q = {0};
    if (do_quality)
        bench_frame_init(&q, ctx, w, h, ramp);
    struct {
        glint_dither m;
        glint_scan scan;
    } methods[] = {
        {GLINT_DITHER_NONE, 0},      {GLINT_DITHER_FS, 0},        {GLINT_DITHER_FS, 1},
        {GLINT_DITHER_JJN, 0},       {GLINT_DITHER_STUCKI, 0},    {GLINT_DITHER_SIERRA, 0},
        {GLINT_DITHER_ATKINSON, 0},  {GLINT_DITHER_BAYER, 0},     {GLINT_DITHER_RANDOM, 0},
        {GLINT_DITHER_HALFTONE2, 0}, {GLINT_DITHER_HALFTONE3, 0}, {GLINT_DITHER_HALFTONE4, 0},
    };
    const char *mnames[] = {"none",  "fs",     "jjn",       "stucki",    "sierra",   "atkinson",
                            "bayer", "random", "halftone2", "halftone3", "halftone4"};
    for (int pass = 0; pass < (do_quality ? 2 : 0); ++pass) {
        uint32_t bits = pass ? 2 : 1, grey = pass ? 0 : 1;
        printf("\nquality (linear ramps, %s, %u bit%s): mean error after the display transfer "
               "(displayed linear - input),\neye-filtered RMS error (Gaussian low-pass, sigma 1.5 "
               "input pixels, of both), device time of the display domain\n",
               grey ? "grey" : "RGB", bits, bits > 1 ? "s" : "");
        printf("  %-20s %11s %11s   %11s %11s %9s\n", "", "display:", "", "linear:", "", "");
        printf("  %-20s %11s %11s   %11s %11s %9s\n", "method", "mean", "eye RMS", "mean",
               "eye RMS", "ms");
        for (size_t i = 0; i < sizeof methods / sizeof methods[0]; ++i) {
            quality qu[2];
            double t = 0;
            for (int dom = 0; dom < 2; ++dom) {
                glint_post_params p = params(methods[i].m, bits, grey, (glint_domain)dom);
                p.scan = methods[i].scan;
                if (dom == 0)
                    t = device_best(&q, &p, rounds > 3 ? 3 : rounds);
                uint8_t *out = device_image(&q, &p);
                qu[dom] = measure(&p, out, w, h, ramp);
                free(out);
            }
            char label[64];
            snprintf(label, sizeof label, "%s%s", mnames[methods[i].m],
                     methods[i].scan ? " serpentine" : "");
            printf("  %-20s %11.6f %11.6f   %11.6f %11.6f %9.2f\n", label, qu[0].mean_err,
                   qu[0].eye_rms, qu[1].mean_err, qu[1].eye_rms, t);
        }
    }
    if (do_quality)
        bench_frame_release(&q);
    free(ramp);

    /* 3. exactness */
    if (do_lut) {
        printf("\nexactness of the 8-bit tables against float64, every float in [0, 1]:\n");
        check_all_floats(ctx, 0);
        check_all_floats(ctx, 2.2f);
    }
    glint_context_destroy(ctx);
    return 0;
}
