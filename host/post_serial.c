/* post_serial.c: the post stage's parameters and tables, and its serial C
 * reference: every method written the plain way (one pixel after the other,
 * error diffusion scattering into row buffers), evaluating the same
 * arithmetic as the device (kernels/glint_post.h). The device version must
 * equal it bit for bit (tests/test_dither.c); the bench times the two. */
#include <math.h>
#include <string.h>

#include "post.h"

_Static_assert(GLINT_DITHER_NONE == GLINT_PM_NONE && GLINT_DITHER_FS == GLINT_PM_FS &&
                   GLINT_DITHER_JJN == GLINT_PM_JJN && GLINT_DITHER_STUCKI == GLINT_PM_STUCKI &&
                   GLINT_DITHER_SIERRA == GLINT_PM_SIERRA &&
                   GLINT_DITHER_ATKINSON == GLINT_PM_ATKINSON &&
                   GLINT_DITHER_BAYER == GLINT_PM_BAYER && GLINT_DITHER_RANDOM == GLINT_PM_RANDOM &&
                   GLINT_DITHER_HALFTONE2 == GLINT_PM_HALFTONE2 &&
                   GLINT_DITHER_HALFTONE4 == GLINT_PM_HALFTONE4,
               "glint_dither values are the kernels' method numbers");

/* ------------------------------------------------------------ parameters */

#define EXPOSURE_MAX 64.0f

glint_result glint__post_params(const glint_context *ctx, const glint_encode_desc *in,
                                glint_post_params *out)
{
    glint_encode_desc dv = GLINT_ENCODE_DESC_INIT;
    if (in)
        GLINT_TRY(GLINT_STRUCT_IN(ctx, in, &dv));
    const glint_encode_desc *d = &dv;
    memset(out, 0, sizeof *out);
    GLINT_TRY(glint__check_gamma(ctx, d->gamma));
    if (d->display_max != 0 && !(d->display_max > 0 && isfinite(d->display_max)))
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "display maximum must be 0 (1) or a finite value > 0, not %g",
                           (double)d->display_max);
    if (!(fabsf(d->exposure) <= EXPOSURE_MAX))
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "exposure must be in [-%g, %g] EV, not %g", (double)EXPOSURE_MAX,
                           (double)EXPOSURE_MAX, (double)d->exposure);
    if ((uint32_t)d->saturate > GLINT_SATURATE_MAX)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown saturation mode %d",
                           (int)d->saturate);
    if (d->bits > 8)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "bits must be 0 (8) or in 1..8, not %u", d->bits);
    if (d->grey > 1)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "grey must be 0 or 1, not %u",
                           d->grey);
    if ((uint32_t)d->dither >= GLINT_PM_COUNT)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown dither method %d",
                           (int)d->dither);
    if ((uint32_t)d->scan > GLINT_SCAN_SERPENTINE)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown scan order %d",
                           (int)d->scan);
    if ((uint32_t)d->domain > GLINT_DOMAIN_LINEAR)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "unknown dither domain %d",
                           (int)d->domain);
    out->gamma = d->gamma;
    out->display_max = d->display_max != 0 ? d->display_max : 1.0f;
    out->exposure = d->exposure;
    out->saturate = (uint32_t)d->saturate;
    out->bits = d->bits ? d->bits : 8;
    out->grey = d->grey;
    out->method = (uint32_t)d->dither;
    out->scan = (uint32_t)d->scan;
    out->domain = (uint32_t)d->domain;
    out->seed = d->seed;
    return GLINT_OK;
}

static uint32_t cell_of(uint32_t method)
{
    return method >= GLINT_PM_HALFTONE2 ? method - GLINT_PM_HALFTONE2 + 2 : 1;
}

void glint__post_out_size(const glint_post_params *p, uint32_t w, uint32_t h, uint32_t *ow,
                          uint32_t *oh)
{
    *ow = w * cell_of(p->method);
    *oh = h * cell_of(p->method);
}

size_t glint__post_out_bytes(const glint_post_params *p, uint32_t w, uint32_t h)
{
    uint32_t ow, oh;
    glint__post_out_size(p, w, h, &ow, &oh);
    return (size_t)ow * oh * 3;
}

float glint__post_scale(const glint_post_params *p, float max)
{
    double s = exp2((double)p->exposure);
    s /= p->saturate == GLINT_SATURATE_MAX ? (double)max : (double)p->display_max;
    return (float)s;
}

float glint__post_max(const float *planes, size_t plane, uint32_t grey)
{
    float m = -INFINITY;
    for (uint32_t c = 0; c < (grey ? 1u : 3u); ++c)
        for (size_t i = 0; i < plane; ++i) {
            float u = glint_post_u(planes, (uint32_t)plane, (uint32_t)i, c, grey);
            if (isfinite(u) && u > m)
                m = u;
        }
    return m > 0 ? m : 1.0f;
}

/* ------------------------------------------------------------ tables */

bool glint__post_tables_match(const glint_post_params *a, const glint_post_params *b)
{
    return a->gamma == b->gamma && a->bits == b->bits && a->method == b->method &&
           a->domain == b->domain;
}

/* Halftone cells in the linear domain: the cell level m is the one whose
 * cell mean of displayed linear values is nearest w (ties up). */
typedef struct cell_step {
    const double *mid; /* mid[m] (m = 1..levels): halfway between means m - 1 and m */
    uint32_t levels;
} cell_step;

static uint32_t cell_code(const void *user, float w)
{
    const cell_step *s = user;
    uint32_t lo = 0, hi = s->levels; /* count of mid[1..levels] <= w, by bisection */
    while (lo < hi) {
        uint32_t m = lo + (hi - lo + 1) / 2;
        if ((double)w >= s->mid[m])
            lo = m;
        else
            hi = m - 1;
    }
    return lo;
}

static glint_result cell_linear_table(const glint_context *ctx, const glint_post_params *p,
                                      glint_post_tables *tb)
{
    const uint32_t n2 = (uint32_t)(tb->cell * tb->cell), levels = n2 * (uint32_t)tb->top;
    double *mid = glint__alloc(ctx, (levels + 1) * sizeof *mid);
    if (!mid)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (halftone table)");
    double prev = 0;
    for (uint32_t m = 1; m <= levels; ++m) {
        uint32_t q = m / n2, rem = m % n2;
        double lo = glint__decode64(p->gamma, tb->qtab[q] / 255.0);
        double hi = q < (uint32_t)tb->top ? glint__decode64(p->gamma, tb->qtab[q + 1] / 255.0) : 1;
        double mean = ((n2 - rem) * lo + rem * hi) / n2;
        mid[m] = (prev + mean) / 2;
        prev = mean;
    }
    cell_step s = {mid, levels};
    glint_result r =
        glint__lut_build(ctx, levels, GLINT_POST_PROBES_FINE, cell_code, &s, &tb->fine);
    glint__free(ctx, mid);
    return r;
}

/* The code table and qtab as one entry per bucket (glint_post_pack). */
static glint_result pack_codes(const glint_context *ctx, glint_post_tables *tb)
{
    const glint_encode_lut *c = &tb->code;
    tb->packed = glint__alloc(ctx, c->count * sizeof *tb->packed);
    if (!tb->packed)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (encode table)");
    for (uint32_t i = 0; i < c->count; ++i) {
        const uint32_t k = c->index[i];
        uint32_t tb1;
        memcpy(&tb1, &c->t[k + 1], 4);
        tb->packed[i] = glint_post_pack(c->shift, i, tb1, tb->qtab[k],
                                        tb->qtab[k < c->levels ? k + 1 : k]);
    }
    return GLINT_OK;
}

glint_result glint__post_tables_build(const glint_context *ctx, const glint_post_params *p,
                                      glint_post_tables *tb)
{
    memset(tb, 0, sizeof *tb);
    tb->key = *p;
    const uint32_t m = p->method;
    const bool linear = p->domain == GLINT_DOMAIN_LINEAR;
    tb->top = (1 << p->bits) - 1;
    tb->log2s = GLINT_POST_FINE_BITS - (int32_t)p->bits;
    tb->divisor = GLINT_PM_IS_DIFFUSION(m) ? GLINT_POST_DIVISOR[m] : 1;
    tb->cell = (int32_t)cell_of(m);
    for (int32_t k = 0; k <= tb->top; ++k) /* round_half_up(255 k / top) */
        tb->qtab[k] = (uint8_t)((510 * k + tb->top) / (2 * tb->top));
    for (int32_t k = 0; k <= tb->top; ++k)
        tb->levels[k] = linear
                            ? (int32_t)floor(ldexp(glint__decode64(p->gamma, tb->qtab[k] / 255.0),
                                                   GLINT_POST_LINEAR_BITS) +
                                             0.5)
                            : k << tb->log2s;
    tb->hmax = 0;
    for (int32_t k = 1; k <= tb->top; ++k) {
        int64_t sum = (int64_t)tb->levels[k - 1] + tb->levels[k];
        tb->levels[256 + k] = (int32_t)((tb->divisor * sum + 1) >> 1); /* ceil(wd sum / 2) */
        int32_t half = (tb->levels[k] - tb->levels[k - 1] + 1) / 2;
        tb->hmax = half > tb->hmax ? half : tb->hmax;
    }
    glint_result r = GLINT_OK;
    if (m == GLINT_PM_NONE) {
        GLINT_CHECK(r, glint__code_lut_build(ctx, p->gamma, (uint32_t)tb->top,
                                             GLINT_POST_PROBES_CODE, &tb->code));
        GLINT_CHECK(r, pack_codes(ctx, tb));
    } else if (tb->cell > 1) {
        tb->have_fine = true;
        if (linear)
            GLINT_CHECK(r, cell_linear_table(ctx, p, tb));
        else
            GLINT_CHECK(r, glint__code_lut_build(ctx, p->gamma,
                                                 (uint32_t)(tb->cell * tb->cell * tb->top),
                                                 GLINT_POST_PROBES_FINE, &tb->fine));
    } else if (!linear) {
        tb->have_fine = true;
        GLINT_CHECK(r, glint__code_lut_build(ctx, p->gamma, (uint32_t)tb->top << tb->log2s,
                                             GLINT_POST_PROBES_FINE, &tb->fine));
    }
    return GLINT_OK;
cleanup:
    glint__post_tables_free(ctx, tb);
    return r;
}

void glint__post_tables_free(const glint_context *ctx, glint_post_tables *tb)
{
    glint__encode_lut_free(ctx, &tb->code);
    glint__encode_lut_free(ctx, &tb->fine);
    glint__free(ctx, tb->packed);
    tb->packed = NULL;
}

/* ------------------------------------------------------------ serial reference */

void glint__post_gpu_fill(const glint_post_params *p, const glint_post_tables *tb, uint32_t width,
                          uint32_t height, float scale, glint_gpu_post *out)
{
    memset(out, 0, sizeof *out);
    out->width = width;
    out->height = height;
    out->plane = width * height;
    out->grey = p->grey;
    out->out_width = width * (uint32_t)tb->cell;
    out->bits = p->bits;
    out->top = (uint32_t)tb->top;
    out->log2s = (uint32_t)tb->log2s;
    out->hmax = tb->hmax;
    out->divisor = tb->divisor;
    out->domain = p->domain;
    out->method = p->method;
    out->code_shift = tb->code.shift;
    out->fine_shift = tb->fine.shift;
    out->seed = p->seed;
    out->cell = (uint32_t)tb->cell;
    out->scale = scale;
    out->scan = p->scan;
}

/* Inlined per kernel, channel count and domain, so that the weights, the
 * channel loop and the quantizer are constants: the plain serial loop, as a
 * tool would write it for one setting. */
#define SERIAL(M, G, L)                                                                            \
    glint_post_diffuse_serial(M, G, L, pp, planes, tb->fine.t, tb->fine.index, tb->levels,         \
                              tb->qtab, acc, 0, (G) ? 1 : 3, out)
#define SERIAL_KERNEL(M)                                                                           \
    (pp->grey ? (pp->domain ? SERIAL(M, 1, 1) : SERIAL(M, 1, 0))                                   \
              : (pp->domain ? SERIAL(M, 0, 1) : SERIAL(M, 0, 0)))

static int32_t serial_diffuse(const glint_gpu_post *pp, const glint_post_tables *tb,
                              const float *planes, int32_t *acc, uint8_t *out)
{
    switch (pp->method) {
    case GLINT_PM_FS:
        return SERIAL_KERNEL(GLINT_PM_FS);
    case GLINT_PM_JJN:
        return SERIAL_KERNEL(GLINT_PM_JJN);
    case GLINT_PM_STUCKI:
        return SERIAL_KERNEL(GLINT_PM_STUCKI);
    case GLINT_PM_SIERRA:
        return SERIAL_KERNEL(GLINT_PM_SIERRA);
    default:
        return SERIAL_KERNEL(GLINT_PM_ATKINSON);
    }
}
#undef SERIAL_KERNEL
#undef SERIAL

glint_result glint__post_serial(const glint_context *ctx, const glint_post_params *p,
                                const glint_post_tables *tb, uint32_t width, uint32_t height,
                                const float *planes, uint8_t *out, int32_t *max_err)
{
    if (!glint__post_tables_match(&tb->key, p))
        return glint__fail(ctx, GLINT_ERROR_INTERNAL, "post tables built for another setting");
    const size_t plane = (size_t)width * height;
    float max = p->saturate == GLINT_SATURATE_MAX ? glint__post_max(planes, plane, p->grey) : 0;
    glint_gpu_post pp;
    glint__post_gpu_fill(p, tb, width, height, glint__post_scale(p, max), &pp);
    const uint32_t nc = p->grey ? 1 : 3;
    if (max_err)
        *max_err = 0;
    if (p->method == GLINT_PM_NONE) {
        for (uint32_t i = 0; i < pp.plane; ++i)
            for (uint32_t c = 0; c < nc; ++c) {
                uint32_t k = glint_post_code(&pp, tb->code.t, tb->code.index,
                                             glint_post_u(planes, pp.plane, i, c, p->grey));
                glint_post_put(out, i, c, p->grey, tb->qtab[k]);
            }
    } else if (p->method == GLINT_PM_BAYER || p->method == GLINT_PM_RANDOM) {
        for (uint32_t y = 0; y < height; ++y)
            for (uint32_t x = 0; x < width; ++x)
                for (uint32_t c = 0; c < nc; ++c) {
                    float u = glint_post_u(planes, pp.plane, y * width + x, c, p->grey);
                    int32_t k = glint_post_ordered_value((int32_t)p->domain, &pp, tb->fine.t,
                                                         tb->fine.index, tb->levels, u, x, y, c);
                    glint_post_put(out, y * width + x, c, p->grey, tb->qtab[k]);
                }
    } else if (tb->cell > 1) {
        for (uint32_t y = 0; y < height; ++y)
            for (uint32_t x = 0; x < width; ++x)
                for (uint32_t c = 0; c < nc; ++c)
                    glint_post_halftone_pixel(&pp, planes, tb->fine.t, tb->fine.index, tb->qtab, x,
                                              y, c, out);
    } else {
        int32_t *acc = glint__alloc(ctx, 3 * ((size_t)width + 4) * nc * sizeof *acc);
        if (!acc)
            return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (dither rows)");
        int32_t worst = serial_diffuse(&pp, tb, planes, acc, out);
        glint__free(ctx, acc);
        if (max_err)
            *max_err = worst;
    }
    return GLINT_OK;
}
