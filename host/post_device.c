/* post_device.c: stage 3 on the device. Prepare builds (or keeps) the tables of a
 * configuration and the buffers it needs; the stage enqueues, on the frame's
 * colour planes: the saturation maximum (one small blocking read), then the
 * encode (no dither), the ordered or halftone launch, or error diffusion:
 * the raster wavefront over launches (dither.cl explains the schedule) or
 * the serpentine scan. glint_image_encode runs the same on an image given in
 * memory, in planes of its own. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "post_device.h"

_Static_assert(sizeof(glint_gpu_post) == 96, "glint_gpu_post layout");
_Static_assert(offsetof(glint_gpu_post, hmax) == 32, "glint_gpu_post.hmax");
_Static_assert(offsetof(glint_gpu_post, rows) == 64, "glint_gpu_post.rows");
_Static_assert(offsetof(glint_gpu_post, scale) == 80, "glint_gpu_post.scale");

uint32_t glint__post_band_rows = 0, glint__post_tile_steps = 0;

#define PARTIALS 64u /* work-items of the saturation maximum */

/* ------------------------------------------------------------ wavefront schedule */

typedef struct wave {
    uint32_t w, h, rows, steps, skew, bands;
} wave;

static void wave_init(wave *v, uint32_t w, uint32_t h, uint32_t method)
{
    v->w = w;
    v->h = h;
    v->rows = glint__post_band_rows >= 2 ? glint__post_band_rows : 16;
    /* wide images get longer tiles: fewer launches, each with more work */
    v->steps = glint__post_tile_steps ? glint__post_tile_steps : (w / 16 > 128 ? w / 16 : 128);
    v->skew = (uint32_t)GLINT_POST_SKEW[method];
    v->bands = (h + v->rows - 1) / v->rows;
}

/* Launches of band i: i + its first and last tile (the tiles holding a
 * valid step T = x + skew y of its rows). */
static uint32_t wave_start(const wave *v, uint32_t i)
{
    return i + (uint32_t)((uint64_t)v->skew * i * v->rows / v->steps);
}

static uint32_t wave_end(const wave *v, uint32_t i)
{
    uint64_t last_row =
        ((uint64_t)i + 1) * v->rows < v->h ? ((uint64_t)i + 1) * v->rows - 1 : v->h - 1;
    return i + (uint32_t)((v->skew * last_row + v->w - 1) / v->steps);
}

/* The ring holds two band slots, band i in slot i & 1, and an all-zero slot
 * (the rows above the image). Two suffice: band i + 2 overwrites band i's
 * slot only behind band i + 1's reads. Band i + 2 writes position x of slot
 * row r at step T_w = x + skew ((i + 2) rows + r); band i + 1 reads it (as its
 * row above, rows r >= rows - 2) at a pixel x' >= x - 2 of its rows 0 or 1, at
 * step T_r = x' + skew ((i + 1) rows + r'), so T_w - T_r >= skew (2 rows - 3)
 * - 2 >= 0 for rows >= 2, and the write's launch (i + 2 + T_w / steps) comes
 * strictly after the read's (i + 1 + T_r / steps). */
#define RING_BANDS 2u

static size_t ring_bytes(const wave *v)
{
    return (RING_BANDS + 1) * v->rows * ((size_t)v->w + 4) * 4 * sizeof(cl_int);
}

/* ------------------------------------------------------------ prepare */

static void release_mem(cl_mem *m)
{
    if (*m)
        clReleaseMemObject(*m);
    *m = NULL;
}

static void release_tables(glint_context *ctx, glint_post *st)
{
    cl_mem *ms[] = {&st->d_packed, &st->d_fine_t, &st->d_fine_index, &st->d_levels,
                    &st->d_qtab};
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; ++i)
        release_mem(ms[i]);
    if (st->have_tables)
        glint__post_tables_free(ctx, &st->tables);
    st->have_tables = false;
}

void glint__post_release(glint_context *ctx, glint_post *st)
{
    release_tables(ctx, st);
    cl_mem *ms[] = {&st->d_post, &st->d_ring, &st->d_acc, &st->d_partial, &st->d_rgb8};
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; ++i)
        release_mem(ms[i]);
    st->ring_bytes = st->acc_bytes = st->rgb8_bytes = 0;
    st->prepared = false;
}

glint_result glint__post_create(glint_context *ctx, uint32_t width, uint32_t height,
                                glint_post *out)
{
    memset(out, 0, sizeof *out);
    out->width = width;
    out->height = height;
    out->out_width = width;
    out->out_height = height;
    out->rgb8_bytes = (size_t)width * height * 3; /* the post stage grows it for halftone output */
    return glint__device_buffer(ctx, CL_MEM_READ_WRITE, out->rgb8_bytes, NULL, &out->d_rgb8,
                                "the 8-bit image");
}

static glint_result upload(glint_context *ctx, size_t size, const void *host, cl_mem *out,
                           const char *what)
{
    return glint__device_buffer(ctx, CL_MEM_READ_ONLY, size, host, out, what);
}

glint_result glint__post_tables_ready(glint_context *ctx, glint_post *st,
                                      const glint_post_params *p)
{
    if (st->have_tables && glint__post_tables_match(&st->tables.key, p))
        return GLINT_OK;
    release_tables(ctx, st); /* the device copies of other tables go with them */
    GLINT_TRY(glint__post_tables_build(ctx, p, &st->tables));
    st->have_tables = true;
    return GLINT_OK;
}

/* The device copies of the host tables (sizes: glint__post_need). */
static glint_result load_tables(glint_context *ctx, glint_post *st)
{
    glint_post_tables *tb = &st->tables;
    glint_result r = GLINT_OK;
    const glint_encode_lut *fine = &tb->fine; /* the code table goes as the packed one */
    if (fine->t) {
        GLINT_CHECK(r, upload(ctx, (fine->levels + 3) * sizeof(float), fine->t, &st->d_fine_t,
                              "a post stage table"));
        GLINT_CHECK(r, upload(ctx, fine->count * sizeof(uint16_t), fine->index, &st->d_fine_index,
                              "a post stage index"));
    }
    if (tb->packed)
        GLINT_CHECK(r, upload(ctx, tb->code.count * sizeof *tb->packed, tb->packed, &st->d_packed,
                              "the packed encode table"));
    GLINT_CHECK(r, upload(ctx, sizeof tb->levels, tb->levels, &st->d_levels, "dither levels"));
    GLINT_CHECK(r, upload(ctx, sizeof tb->qtab, tb->qtab, &st->d_qtab, "dither output values"));
    return GLINT_OK;
cleanup:
    release_tables(ctx, st);
    return r;
}

/* A zeroed scratch buffer of at least size bytes (kept when large enough,
 * unless its layout changed: the ring's zero columns and zero slot). */
static glint_result scratch(glint_context *ctx, cl_mem *m, size_t *have, size_t size, bool fresh,
                            const char *what)
{
    if (*m && *have >= size && !fresh)
        return GLINT_OK;
    if (!*m || *have < size) {
        release_mem(m);
        *have = 0;
        GLINT_TRY(glint__device_buffer(ctx, CL_MEM_READ_WRITE, size, NULL, m, what));
        *have = size;
    }
    cl_int zero = 0;
    cl_int err = clEnqueueFillBuffer(ctx->queue, *m, &zero, sizeof zero, 0, *have, 0, NULL, NULL);
    return err == CL_SUCCESS ? GLINT_OK : glint__fail_cl(ctx, err, "clEnqueueFillBuffer");
}

glint_result glint__post_prepare(glint_context *ctx, glint_post *st, uint32_t width,
                                 uint32_t height, const glint_post_params *p)
{
    st->prepared = false;
    st->width = width;
    st->height = height;
    uint32_t ow, oh;
    glint__post_out_size(p, width, height, &ow, &oh);
    if ((uint64_t)ow * oh * 3 > UINT32_MAX)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "the halftone output of a %u x %u frame (%u x %u) is too large",
                           width, height, ow, oh);
    GLINT_TRY(glint__buffer_grow(ctx, &st->d_rgb8, &st->rgb8_bytes, (size_t)ow * oh * 3,
                                 "the 8-bit image"));
    GLINT_TRY(glint__post_tables_ready(ctx, st, p));
    if (!st->d_levels)
        GLINT_TRY(load_tables(ctx, st));
    if (!st->d_post)
        GLINT_TRY(glint__device_buffer(ctx, CL_MEM_READ_ONLY, sizeof(glint_gpu_post), NULL,
                                       &st->d_post, "post stage constants"));
    if (GLINT_PM_IS_DIFFUSION(p->method) && p->scan == GLINT_SCAN_RASTER) {
        wave v;
        wave_init(&v, width, height, p->method);
        GLINT_TRY(scratch(ctx, &st->d_ring, &st->ring_bytes, ring_bytes(&v),
                          v.rows != st->ring_rows, "the error diffusion ring"));
        st->ring_rows = v.rows;
    } else if (GLINT_PM_IS_DIFFUSION(p->method)) {
        GLINT_TRY(scratch(ctx, &st->d_acc, &st->acc_bytes,
                          3 * 3 * ((size_t)width + 4) * sizeof(cl_int), false,
                          "the error diffusion rows"));
    }
    if (p->saturate == GLINT_SATURATE_MAX && !st->d_partial)
        GLINT_TRY(glint__device_buffer(ctx, CL_MEM_READ_WRITE, PARTIALS * sizeof(float), NULL,
                                       &st->d_partial, "the saturation maxima"));
    st->params = *p;
    st->out_width = ow;
    st->out_height = oh;
    st->prepared = true;
    return GLINT_OK;
}

void glint__post_need(glint_device_need *n, const glint_post *st, uint32_t width, uint32_t height,
                      const glint_post_params *p)
{
    const glint_post_tables *tb = &st->tables;
    glint__need_add(n, sizeof(glint_gpu_post), "post stage constants");
    if (st->have_tables && tb->fine.t) {
        glint__need_add(n, (tb->fine.levels + 3) * sizeof(float), "a post stage table");
        glint__need_add(n, tb->fine.count * sizeof(uint16_t), "a post stage index");
    }
    if (st->have_tables && tb->packed)
        glint__need_add(n, tb->code.count * sizeof *tb->packed, "the packed encode table");
    glint__need_add(n, sizeof tb->levels, "dither levels");
    glint__need_add(n, sizeof tb->qtab, "dither output values");
    if (GLINT_PM_IS_DIFFUSION(p->method) && p->scan == GLINT_SCAN_RASTER) {
        wave v;
        wave_init(&v, width, height, p->method);
        glint__need_add(n, ring_bytes(&v), "the error diffusion ring");
    } else if (GLINT_PM_IS_DIFFUSION(p->method)) {
        glint__need_add(n, 3 * 3 * ((size_t)width + 4) * sizeof(cl_int),
                        "the error diffusion rows");
    }
    if (p->saturate == GLINT_SATURATE_MAX)
        glint__need_add(n, PARTIALS * sizeof(float), "the saturation maxima");
}

/* ------------------------------------------------------------ stage */

/* The events of a run: the first launch's and the latest one's. */
typedef struct run_events {
    cl_event first, last;
} run_events;

static glint_result enqueue(glint_context *ctx, cl_kernel k, cl_uint dim, const size_t *gs,
                            const size_t *ls, run_events *ev)
{
    cl_event e = NULL;
    GLINT_TRY(glint__launch(ctx, k, dim, gs, ls, &e));
    if (!ev->first) {
        ev->first = e;
        clRetainEvent(e);
    }
    if (ev->last)
        clReleaseEvent(ev->last);
    ev->last = e;
    return GLINT_OK;
}

static glint_result saturation_max(glint_context *ctx, glint_program *prog, glint_post *st,
                                   const glint_planes *pl, run_events *ev, float *out)
{
    const glint_post_params *p = &st->params;
    cl_uint plane = pl->width * pl->height, chunk = (plane + PARTIALS - 1) / PARTIALS;
    cl_mem mems[2] = {pl->d_color, st->d_partial};
    cl_uint vals[3] = {plane, p->grey, chunk};
    GLINT_TRY(glint__kernel_mems(ctx, prog->k_post_max, 0, mems, 2));
    GLINT_TRY(glint__kernel_uints(ctx, prog->k_post_max, 2, vals, 3));
    glint_result r = GLINT_OK;
    size_t gs = PARTIALS;
    GLINT_TRY(enqueue(ctx, prog->k_post_max, 1, &gs, NULL, ev));
    float part[PARTIALS];
    GLINT_CL(ctx, r,
             clEnqueueReadBuffer(ctx->queue, st->d_partial, CL_TRUE, 0, sizeof part, part, 0,
                                 NULL, NULL),
             "clEnqueueReadBuffer (saturation maximum)");
    float m = -INFINITY;
    for (uint32_t i = 0; i < PARTIALS; ++i)
        m = part[i] > m ? part[i] : m; /* the partials are finite or -inf */
    *out = m > 0 ? m : 1.0f;
cleanup:
    return r;
}

static glint_result diffuse_raster(glint_context *ctx, glint_program *prog, glint_post *st,
                                   const cl_mem *mems, run_events *ev)
{
    cl_kernel k = prog->k_diffuse[st->params.method];
    wave v;
    wave_init(&v, st->width, st->height, st->params.method);
    GLINT_TRY(glint__kernel_mems(ctx, k, 0, mems, 8));
    uint32_t nl = wave_end(&v, v.bands - 1) + 1, lo = 0, hi = 0;
    for (uint32_t L = 0; L < nl; ++L) {
        /* the bands with a tile in launch L: a contiguous range, both ends
         * nondecreasing in L */
        while (lo < v.bands && wave_end(&v, lo) < L)
            ++lo;
        while (hi < v.bands && wave_start(&v, hi) <= L)
            ++hi;
        if (lo >= hi)
            continue; /* tiny images can skip a launch */
        cl_uint vals[2] = {lo, L};
        GLINT_TRY(glint__kernel_uints(ctx, k, 8, vals, 2));
        size_t gs = hi - lo, ls = 1; /* one tile per work-group: any core takes any tile */
        GLINT_TRY(enqueue(ctx, k, 1, &gs, &ls, ev));
    }
    return GLINT_OK;
}

bool glint__post_fusable(const glint_post_params *p)
{
    return p->method == GLINT_PM_NONE && p->saturate != GLINT_SATURATE_MAX;
}

glint_result glint__post_constants(glint_context *ctx, glint_post *st, float max)
{
    const glint_post_params *p = &st->params;
    glint_gpu_post *g = &st->gpu; /* lives on: the write below does not block */
    glint__post_gpu_fill(p, &st->tables, st->width, st->height, glint__post_scale(p, max), g);
    if (GLINT_PM_IS_DIFFUSION(p->method) && p->scan == GLINT_SCAN_RASTER) {
        wave v;
        wave_init(&v, st->width, st->height, p->method);
        g->rows = v.rows;
        g->steps = v.steps;
        g->ring_mask = RING_BANDS - 1;
        g->ring_width = st->width + 4;
    }
    cl_int err = clEnqueueWriteBuffer(ctx->queue, st->d_post, CL_FALSE, 0, sizeof *g, g, 0, NULL,
                                      NULL);
    return err == CL_SUCCESS ? GLINT_OK
                             : glint__fail_cl(ctx, err, "clEnqueueWriteBuffer (post constants)");
}

void glint__post_raster_encode(const glint_post *st, glint_raster_encode *out)
{
    out->constants = st->d_post;
    out->packed = st->d_packed;
    out->rgb8 = st->d_rgb8;
}

glint_result glint__post_stage(glint_context *ctx, glint_program *raster, glint_post *st,
                               const glint_planes *pl, cl_event *first, cl_event *last,
                               double *build_ms)
{
    *first = NULL;
    if (last)
        *last = NULL;
    if (!st->prepared)
        return glint__fail(ctx, GLINT_ERROR_INTERNAL, "post stage run before prepare");
    const glint_post_params *p = &st->params;
    glint_result r = GLINT_OK;
    run_events ev = {NULL, NULL};
    float max = 0;
    /* the dither program holds everything but the plain encode, which is
     * in the raster's (a render has built it already) */
    glint_program *prog = NULL;
    const bool dither = p->saturate == GLINT_SATURATE_MAX || p->method != GLINT_PM_NONE;
    if (dither) { /* its own method's kernels alone (the saturation maximum's is in every one) */
        glint_kernel_features df = {0};
        df.dither_mask = 1u << p->method;
        GLINT_CHECK(r, glint__program_get(ctx, GLINT_PROGRAM_DITHER, &df, &prog, build_ms));
    }
    if (p->saturate == GLINT_SATURATE_MAX)
        GLINT_CHECK(r, saturation_max(ctx, prog, st, pl, &ev, &max));
    if (p->method == GLINT_PM_NONE) {
        prog = raster;
        if (!prog)
            GLINT_CHECK(r, glint__program_get(ctx, GLINT_PROGRAM_RASTER, NULL, &prog, build_ms));
    }
    GLINT_CHECK(r, glint__post_constants(ctx, st, max));
    const size_t plane = (size_t)pl->width * pl->height;
    size_t gs2[2] = {pl->width, pl->height};
    if (p->method == GLINT_PM_NONE) {
        cl_mem mems[] = {st->d_post, pl->d_color, st->d_packed, st->d_rgb8};
        cl_kernel k = p->grey ? prog->k_encode_grey : prog->k_encode;
        GLINT_CHECK(r, glint__kernel_mems(ctx, k, 0, mems, 4));
        size_t ls = 64, gs = ((plane + 7) / 8 + ls - 1) / ls * ls; /* 8 pixels a work-item */
        GLINT_CHECK(r, enqueue(ctx, k, 1, &gs, &ls, &ev));
    } else if (p->method == GLINT_PM_BAYER || p->method == GLINT_PM_RANDOM) {
        cl_mem mems[] = {st->d_post,   pl->d_color, st->d_fine_t, st->d_fine_index,
                         st->d_levels, st->d_qtab, st->d_rgb8};
        cl_kernel k = prog->k_ordered[2 * p->grey + p->domain];
        GLINT_CHECK(r, glint__kernel_mems(ctx, k, 0, mems, 7));
        GLINT_CHECK(r, enqueue(ctx, k, 2, gs2, NULL, &ev));
    } else if (p->method >= GLINT_PM_HALFTONE2) {
        cl_mem mems[] = {st->d_post,       pl->d_color, st->d_fine_t,
                         st->d_fine_index, st->d_qtab, st->d_rgb8};
        GLINT_CHECK(r, glint__kernel_mems(ctx, prog->k_halftone, 0, mems, 6));
        GLINT_CHECK(r, enqueue(ctx, prog->k_halftone, 2, gs2, NULL, &ev));
    } else if (p->scan == GLINT_SCAN_RASTER) {
        cl_mem mems[] = {st->d_post,   pl->d_color, st->d_fine_t, st->d_fine_index,
                         st->d_levels, st->d_qtab, st->d_ring,   st->d_rgb8};
        GLINT_CHECK(r, diffuse_raster(ctx, prog, st, mems, &ev));
    } else {
        cl_kernel k = prog->k_serpentine[p->method];
        cl_mem mems[] = {st->d_post,   pl->d_color, st->d_fine_t, st->d_fine_index,
                         st->d_levels, st->d_qtab, st->d_acc,    st->d_rgb8};
        GLINT_CHECK(r, glint__kernel_mems(ctx, k, 0, mems, 8));
        size_t gs = 3, ls = 1; /* one channel each */
        GLINT_CHECK(r, enqueue(ctx, k, 1, &gs, &ls, &ev));
    }
    *first = ev.first;
    if (last)
        *last = ev.last;
    else if (ev.last)
        clReleaseEvent(ev.last);
    return GLINT_OK;
cleanup:
    if (ev.first)
        clReleaseEvent(ev.first);
    if (ev.last)
        clReleaseEvent(ev.last);
    return r;
}

/* ------------------------------------------------------------ glint_image_encode */

glint_result glint_image_encode(glint_context *ctx, const glint_encode_desc *desc, uint32_t width,
                                uint32_t height, const float *rgb, uint8_t **out,
                                uint32_t *out_width, uint32_t *out_height)
{
    if (!ctx || !rgb || !out || !out_width || !out_height)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "glint_image_encode: NULL argument");
    *out = NULL;
    *out_width = *out_height = 0;
    if (width == 0 || height == 0)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "glint_image_encode: empty image (%u x %u)", width, height);
    if (width > GLINT_FRAME_MAX_SIDE || height > GLINT_FRAME_MAX_SIDE)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "glint_image_encode: a %u x %u image exceeds the largest side, %u",
                           width, height, GLINT_FRAME_MAX_SIDE);
    glint_post_params p;
    GLINT_TRY(glint__post_params(ctx, desc, &p));
    glint_planes pl = {0};
    glint_post st = {0};
    float *planes = NULL;
    uint8_t *image = NULL;
    cl_event e0 = NULL, e1 = NULL;
    glint_result r = GLINT_OK;
    /* everything it needs, before any of it is allocated: the planes, the
     * output, the post stage's tables and scratch */
    GLINT_CHECK(r, glint__post_tables_ready(ctx, &st, &p));
    glint_device_need need = {0};
    glint__need_planes(&need, width, height);
    glint__need_add(&need, glint__post_out_bytes(&p, width, height), "the 8-bit image");
    glint__post_need(&need, &st, width, height, &p);
    char subject[96];
    snprintf(subject, sizeof subject, "the post stage of a %u x %u image", width, height);
    GLINT_CHECK(r, glint__need_check(ctx, &need, subject));
    const size_t plane = (size_t)width * height;
    planes = glint__alloc(ctx, plane * 3 * sizeof *planes);
    if (!planes) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (%zu bytes)",
                        plane * 3 * sizeof *planes);
        goto cleanup;
    }
    for (size_t i = 0; i < plane; ++i) /* the planes' layout: one plane per channel */
        for (int c = 0; c < 3; ++c)
            planes[c * plane + i] = rgb[3 * i + c];
    GLINT_CHECK(r, glint__planes_create(ctx, width, height, &pl));
    GLINT_CL(ctx, r,
             clEnqueueWriteBuffer(ctx->queue, pl.d_color, CL_TRUE, 0, plane * 3 * sizeof *planes,
                                  planes, 0, NULL, NULL),
             "clEnqueueWriteBuffer (image)");
    double build_ms = 0;
    GLINT_CHECK(r, glint__post_prepare(ctx, &st, width, height, &p));
    GLINT_CHECK(r, glint__post_stage(ctx, NULL, &st, &pl, &e0, &e1, &build_ms));
    const size_t bytes = (size_t)st.out_width * st.out_height * 3;
    image = glint__alloc(ctx, bytes);
    if (!image) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (image)");
        goto cleanup;
    }
    GLINT_CL(ctx, r,
             clEnqueueReadBuffer(ctx->queue, st.d_rgb8, CL_TRUE, 0, bytes, image, 0, NULL, NULL),
             "clEnqueueReadBuffer (8-bit image)");
    glint__programs_store(ctx);
    *out = image; /* handed over: allocated with the context's allocator */
    image = NULL;
    *out_width = st.out_width;
    *out_height = st.out_height;
cleanup:
    if (r != GLINT_OK)
        clFinish(ctx->queue);
    if (e0)
        clReleaseEvent(e0);
    if (e1)
        clReleaseEvent(e1);
    glint__free(ctx, image);
    glint__free(ctx, planes);
    glint__planes_release(&pl);
    glint__post_release(ctx, &st);
    return r;
}
