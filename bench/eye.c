/* eye.c: the eye-filtered error of the post stage's output (eye.h). */
#include "eye.h"

#include <math.h>
#include <stdlib.h>

int bench_eye_blur(float *img, uint32_t w, uint32_t h, uint32_t nc, double sigma)
{
    int r = (int)ceil(3 * sigma);
    uint32_t m = w > h ? w : h;
    double *k = malloc((size_t)(2 * r + 1) * sizeof *k), *line = malloc(m * sizeof *line);
    if (!k || !line) {
        free(k);
        free(line);
        return -1;
    }
    double sum = 0;
    for (int i = -r; i <= r; ++i)
        sum += k[i + r] = exp(-0.5 * i * i / (sigma * sigma));
    for (int i = 0; i <= 2 * r; ++i)
        k[i] /= sum;
    for (int pass = 0; pass < 2; ++pass) {
        uint32_t len = pass ? h : w, count = pass ? w : h;
        size_t step = pass ? (size_t)w * nc : nc;
        for (uint32_t c = 0; c < nc; ++c)
            for (uint32_t l = 0; l < count; ++l) {
                float *base = img + (pass ? (size_t)l * nc : (size_t)l * w * nc) + c;
                for (uint32_t i = 0; i < len; ++i) {
                    double acc = 0;
                    for (int t = -r; t <= r; ++t) {
                        int j = (int)i + t;
                        j = j < 0 ? 0 : j >= (int)len ? (int)len - 1 : j;
                        acc += k[t + r] * base[(size_t)j * step];
                    }
                    line[i] = acc;
                }
                for (uint32_t i = 0; i < len; ++i)
                    base[i * step] = (float)line[i];
            }
    }
    free(line);
    free(k);
    return 0;
}

static double psnr(double rms) { return rms > 0 ? -20 * log10(rms) : INFINITY; }

static double rms_of(const float *a, const float *b, size_t n, double *mean)
{
    double sq = 0, sum = 0;
    for (size_t i = 0; i < n; ++i) {
        double d = (double)a[i] - b[i];
        sum += d;
        sq += d * d;
    }
    if (mean)
        *mean = sum / n;
    return sqrt(sq / n);
}

int bench_eye_compare(float *shown, float *want, uint32_t w, uint32_t h, uint32_t nc,
                      double sigma, bench_eye_error *out)
{
    size_t n = (size_t)w * h * nc;
    out->rms = rms_of(shown, want, n, &out->mean);
    out->psnr_db = psnr(out->rms);
    if (bench_eye_blur(shown, w, h, nc, sigma) || bench_eye_blur(want, w, h, nc, sigma))
        return -1;
    out->eye_rms = rms_of(shown, want, n, NULL);
    out->eye_psnr_db = psnr(out->eye_rms);
    return 0;
}

int bench_eye_post(const glint_post_params *p, const uint8_t *out, uint32_t w, uint32_t h,
                   const float *planes, double sigma, bench_eye_error *err)
{
    uint32_t ow, oh, nc = p->grey ? 1 : 3;
    glint__post_out_size(p, w, h, &ow, &oh);
    uint32_t n = ow / w;
    size_t on = (size_t)ow * oh, plane = (size_t)w * h;
    float *shown = malloc(on * nc * sizeof *shown), *want = malloc(on * nc * sizeof *want);
    if (!shown || !want) {
        free(shown);
        free(want);
        return -1;
    }
    float max = p->saturate == GLINT_SATURATE_MAX ? glint__post_max(planes, plane, p->grey) : 0;
    float scale = glint__post_scale(p, max);
    double dec[256];
    for (int q = 0; q < 256; ++q)
        dec[q] = glint__decode64(p->gamma, q / 255.0);
    for (uint32_t y = 0; y < oh; ++y)
        for (uint32_t x = 0; x < ow; ++x)
            for (uint32_t c = 0; c < nc; ++c) {
                size_t o = (size_t)y * ow + x, i = (size_t)(y / n) * w + x / n;
                shown[o * nc + c] = (float)dec[out[3 * o + c]];
                want[o * nc + c] = glint_post_value(
                    glint_post_u(planes, (uint32_t)plane, (uint32_t)i, c, p->grey), scale);
            }
    int rc = bench_eye_compare(shown, want, ow, oh, nc, sigma * n, err);
    free(shown);
    free(want);
    return rc;
}
