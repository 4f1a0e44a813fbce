/* report.c: the gnuplot data for bench/charts.gp and the summary table (bench/run.h). */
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

/* ------------------------------------------------------------------ outputs */

FILE *open_out(const bench *b, const char *name)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", b->out_dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        bench_fail("cannot write '%s': %s", path, strerror(errno));
    return f;
}

int close_out(const bench *b, FILE *f, const char *name)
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
    for (size_t k = 0; k < ndither_bits; ++k) {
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
int write_dat(bench *b)
{
    int rc = 0;
    for (size_t s = 0; s < nsweeps; ++s) {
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

/* The case c is measured against in the same run: the same scene and size
 * with no light casting (a shadows case), with every kt 0 (a glass case of
 * the transparency suite) or at 8 lanes (a 16-lane case of the
 * lanes suite); NULL where there is none. */
static const speed_result *plain_twin(const bench *b, const speed_result *c)
{
    if (c->kt_ignored || c->lanes == 8)
        return NULL;
    const uint32_t lanes = c->lanes == 16 ? 8 : 0;
    for (size_t i = 0; i < b->nspeed; ++i) {
        const speed_result *o = &b->speed[i];
        if (o == c || !o->ok || strcmp(o->scene, c->scene) || o->width != c->width ||
            o->height != c->height || o->cast_lights || o->lanes != lanes)
            continue;
        if (lanes || (c->cast_lights ? !o->kt_ignored : o->kt_ignored))
            return o;
    }
    return NULL;
}

/* Each case against its plain twin: what shadows or glass cost, side by
 * side in one run. */
static void speed_twins(const bench *b, FILE *f)
{
    int header = 0;
    for (size_t i = 0; i < b->nspeed; ++i) {
        const speed_result *c = &b->speed[i], *t = c->ok ? plain_twin(b, c) : NULL;
        if (!t)
            continue;
        if (!header++)
            fprintf(f, "against the same scene without shadows or glass, or at 8 lanes "
                       "(frame ratio, best / median; vertex stage, median):\n");
        fprintf(f, "  %-28s %5.2f / %5.2f", c->name, c->g.min / t->g.min, c->g.med / t->g.med);
        if (c->lanes && t->g.stage[0] > 0)
            fprintf(f, "  vertex %5.2f", c->g.stage[0] / t->g.stage[0]);
        fprintf(f, "  x %s\n", t->name);
    }
}

void summary(bench *b, FILE *f)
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
        speed_twins(b, f);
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
