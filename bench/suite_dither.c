/* suite_dither.c: each method of the post stage at 1, 2 and 4 bits: its eye-filtered error against its time (bench/run.h). */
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

/* ------------------------------------------------------------------ dither
 * The output stage: each dither method at 1, 2 and 4 bits per channel on the
 * demo scene's render (smooth shading, soft light pools, highlights above 1
 * that clamp), its error after the eye's low-pass (eye.h) and unfiltered,
 * in linear light, against its time. The continuous image is the render's
 * linear radiance, clamped (sat(u)), the target of every method. */


const dither_method dither_methods[] = {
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
const uint32_t dither_bits[] = {1, 2, 4};

size_t dither_steps(const bench *b) { return COUNT(dither_methods) * COUNT(dither_bits); }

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

void run_dither(bench *b)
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

const size_t ndither_bits = COUNT(dither_bits);
