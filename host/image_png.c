/* image_png.c: 8-bit RGB PNG writer (libpng). */
#include <errno.h>
#include <png.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <zlib.h>
#include <string.h>

#include "image.h"


/* libpng reports errors by calling on_png_error, which must not return: it
 * records the message here and longjmps back to encode_png's setjmp. This
 * state lives in the caller of encode_png, so it stays well defined across
 * the longjmp (C11 7.13.2.1: only the locals of the function that called
 * setjmp, changed after it, are indeterminate unless volatile). */
typedef struct writer_state {
    const glint_context *ctx;
    const char *path;
    FILE *file;
    char message[256];
} writer_state;

static void on_png_error(png_structp png, png_const_charp message)
{
    writer_state *st = png_get_error_ptr(png);
    snprintf(st->message, sizeof st->message, "%s", message);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp message)
{
    writer_state *st = png_get_error_ptr(png);
    glint__warn(st->ctx, "PNG file '%s': %s", st->path, message);
}

/* libpng's own writer says only "Write Error"; this one keeps errno's reason. */
static void on_png_write(png_structp png, png_bytep data, size_t size)
{
    writer_state *st = png_get_io_ptr(png);
    if (fwrite(data, 1, size, st->file) != size) {
        char reason[128];
        snprintf(reason, sizeof reason, "short write (%s)", strerror(errno));
        png_error(png, reason);
    }
}

static void on_png_flush(png_structp png)
{
    writer_state *st = png_get_io_ptr(png);
    if (fflush(st->file) != 0) {
        char reason[128];
        snprintf(reason, sizeof reason, "flush failed (%s)", strerror(errno));
        png_error(png, reason);
    }
}

static glint_result encode_png(writer_state *st, uint32_t width, uint32_t height,
                               const uint8_t *rgb, glint_png_compression compression)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, st, on_png_error,
                                              on_png_warning);
    if (!png)
        return glint__fail(st->ctx, GLINT_ERROR_OUT_OF_MEMORY,
                           "cannot write PNG file '%s': libpng initialization failed", st->path);
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return glint__fail(st->ctx, GLINT_ERROR_OUT_OF_MEMORY,
                           "cannot write PNG file '%s': out of memory", st->path);
    }
    /* png and info are not changed after this point, so they need no volatile. */
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return glint__fail(st->ctx, GLINT_ERROR_IO, "cannot write PNG file '%s': %s", st->path,
                           st->message);
    }

    png_set_write_fn(png, st, on_png_write, on_png_flush);
    /* The default limits (1e6 pixels a side) guard readers; our own frames
     * may use the whole range the format allows. */
    png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (compression == GLINT_PNG_COMPRESSION_FAST) {
        /* rendered images are smooth along rows: "sub" leaves runs of small
         * differences that run-length matching finds (1080p demo: 44 ms,
         * 0.51 MB, against 380 ms, 0.41 MB for libpng's defaults) */
        png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
        png_set_compression_strategy(png, Z_RLE);
        png_set_compression_level(png, 1);
    } else if (compression == GLINT_PNG_COMPRESSION_SMALL) {
        png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
        png_set_compression_level(png, 9);
    }
    /* No tIME or text chunks: the same pixels always give the same bytes. */
    png_write_info(png, info);
    for (uint32_t y = 0; y < height; y++)
        png_write_row(png, rgb + (size_t)y * width * 3);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return GLINT_OK;
}

/* ------------------------------------------------------------ the fast path
 * GLINT_PNG_COMPRESSION_FAST on two cores: each half of the rows "sub"-filtered,
 * checksummed and deflated by its own thread in one pass (raw deflate,
 * zlib's run-length strategy at level 1; the first half's stream ends in
 * a sync flush, so the two concatenate into one), one zlib stream
 * (adler32_combine) in one IDAT chunk. The same bytes on every run: the
 * split is by rows. Where a buffer cannot be had (or a thread cannot
 * start, it runs on this one), libpng's streaming writer takes over, as it
 * does for the other levels. */

typedef struct deflate_part {
    const uint8_t *rgb; /* the part's first row */
    uint32_t width, rows;
    int last; /* the final part: Z_FINISH, else a sync flush */
    unsigned char *out;
    size_t out_n, cap;
    uLong adler; /* of the part's filtered bytes */
    int ok;
} deflate_part;

/* Filters the part's rows (type 1, sub, 3 bytes a pixel) into a buffer of
 * 64 KB or one row, whichever is larger, a buffer at a time, and deflates
 * and checksums each as it goes: each core reads its half of the image
 * once. */
static void *deflate_part_run(void *arg)
{
    deflate_part *d = arg;
    const size_t stride = (size_t)d->width * 3, row = 1 + stride;
    const size_t size = row > ((size_t)1 << 16) ? row : (size_t)1 << 16;
    const uint32_t per = (uint32_t)(size / row);
    d->ok = 0;
    d->adler = adler32(0, NULL, 0);
    unsigned char *buf = malloc(size);
    z_stream z;
    memset(&z, 0, sizeof z);
    if (!buf || deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) != Z_OK) {
        free(buf);
        return NULL;
    }
    z.next_out = d->out;
    z.avail_out = (uInt)d->cap;
    int rc = Z_OK;
    for (uint32_t y = 0; y < d->rows && rc == Z_OK;) {
        const uint32_t k = d->rows - y < per ? d->rows - y : per; /* rows y .. y + k - 1 */
        for (uint32_t j = 0; j < k; ++j) {
            const uint8_t *restrict in = d->rgb + (size_t)(y + j) * stride;
            unsigned char *restrict o = buf + (size_t)j * row;
            o[0] = 1;
            for (size_t i = 0; i < stride; ++i)
                o[1 + i] = (unsigned char)(in[i] - (i >= 3 ? in[i - 3] : 0));
        }
        const size_t n = (size_t)k * row;
        d->adler = adler32(d->adler, buf, (uInt)n);
        z.next_in = buf;
        z.avail_in = (uInt)n;
        y += k;
        const bool end = y == d->rows;
        rc = deflate(&z, end ? (d->last ? Z_FINISH : Z_SYNC_FLUSH) : Z_NO_FLUSH);
        if (end)
            rc = (d->last ? rc == Z_STREAM_END : rc == Z_OK && z.avail_in == 0) ? Z_STREAM_END
                                                                                : Z_BUF_ERROR;
        else if (rc == Z_OK && z.avail_in != 0)
            rc = Z_BUF_ERROR; /* the output buffer was too small */
    }
    d->out_n = d->cap - z.avail_out;
    d->ok = rc == Z_STREAM_END || (d->rows == 0 && rc == Z_OK);
    deflateEnd(&z);
    free(buf);
    return NULL;
}

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24), p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8), p[3] = (unsigned char)v;
}

/* One PNG chunk: length, type, its data from np pieces, and the CRC of
 * type and data. */
typedef struct chunk_piece {
    const unsigned char *data;
    size_t n;
} chunk_piece;

static bool write_chunk(FILE *f, const char *type, const chunk_piece *pieces, int np)
{
    size_t n = 0;
    for (int i = 0; i < np; ++i)
        n += pieces[i].n;
    unsigned char head[8], tail[4];
    put32(head, (uint32_t)n);
    memcpy(head + 4, type, 4);
    bool ok = fwrite(head, 1, 8, f) == 8;
    uLong crc = crc32(0, head + 4, 4);
    for (int i = 0; i < np && ok; ++i) {
        for (size_t at = 0; at < pieces[i].n;) { /* crc32's length is 32-bit */
            const size_t left = pieces[i].n - at, piece = left < (1u << 30) ? left : (1u << 30);
            crc = crc32(crc, pieces[i].data + at, (uInt)piece);
            at += piece;
        }
        ok = pieces[i].n == 0 || fwrite(pieces[i].data, 1, pieces[i].n, f) == pieces[i].n;
    }
    put32(tail, (uint32_t)crc);
    return ok && fwrite(tail, 1, 4, f) == 4;
}

/* GLINT_OK, GLINT_ERROR_IO (written in part), or GLINT_ERROR_OUT_OF_MEMORY
 * before a byte is written (the caller then streams through libpng). */
static glint_result encode_png_fast(writer_state *st, uint32_t width, uint32_t height,
                                    const uint8_t *rgb)
{
    const size_t row = 1 + (size_t)width * 3, n = row * height;
    if (n / row != height || n > ((size_t)1 << 31) - 65536)
        return GLINT_ERROR_OUT_OF_MEMORY; /* one IDAT: below 2^31 bytes */
    const uint32_t half = height / 2;
    deflate_part parts[2] = {{rgb, width, half, 0, NULL, 0, 0, 0, 0},
                             {rgb + (size_t)half * width * 3, width, height - half, 1, NULL, 0,
                              0, 0, 0}};
    glint_result r = GLINT_ERROR_OUT_OF_MEMORY;
    for (int i = 0; i < 2; ++i) {
        const size_t in = (size_t)parts[i].rows * row;
        parts[i].cap = in + in / 100 + 4096; /* > deflateBound's worst case */
        parts[i].out = malloc(parts[i].cap);
        if (!parts[i].out)
            goto done;
    }
    pthread_t t;
    const bool threaded = half > 0 && pthread_create(&t, NULL, deflate_part_run, &parts[0]) == 0;
    if (!threaded)
        deflate_part_run(&parts[0]);
    deflate_part_run(&parts[1]);
    if (threaded)
        pthread_join(t, NULL);
    if (!parts[0].ok || !parts[1].ok)
        goto done;
    /* the zlib stream: its header (deflate, 32K window, level "fastest"),
     * the two parts, the check */
    unsigned char zhead[2] = {0x78, 0x01}, check[4];
    put32(check, (uint32_t)adler32_combine(parts[0].adler, parts[1].adler,
                                           (z_off_t)((size_t)parts[1].rows * row)));
    const chunk_piece idat[4] = {{zhead, 2},
                                 {parts[0].out, parts[0].out_n},
                                 {parts[1].out, parts[1].out_n},
                                 {check, 4}};
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char ihdr[13];
    put32(ihdr, width);
    put32(ihdr + 4, height);
    ihdr[8] = 8, ihdr[9] = 2, ihdr[10] = ihdr[11] = ihdr[12] = 0; /* 8-bit RGB */
    const chunk_piece head = {ihdr, 13};
    const bool ok = fwrite(sig, 1, 8, st->file) == 8 && write_chunk(st->file, "IHDR", &head, 1) &&
                    write_chunk(st->file, "IDAT", idat, 4) &&
                    write_chunk(st->file, "IEND", NULL, 0);
    r = ok ? GLINT_OK
           : glint__fail(st->ctx, GLINT_ERROR_IO, "cannot write PNG file '%s': short write (%s)",
                         st->path, strerror(errno));
done:
    free(parts[0].out);
    free(parts[1].out);
    return r;
}

glint_result glint_png_write(glint_context *ctx, const char *path, uint32_t width,
                             uint32_t height, const uint8_t *rgb)
{
    return glint_png_write_compressed(ctx, path, width, height, rgb, GLINT_PNG_COMPRESSION_FAST);
}

glint_result glint_png_write_compressed(glint_context *ctx, const char *path, uint32_t width,
                                        uint32_t height, const uint8_t *rgb,
                                        glint_png_compression compression)
{
    GLINT_TRY(glint__image_args(ctx, "PNG", path, width, height, rgb));
    if ((unsigned)compression > GLINT_PNG_COMPRESSION_SMALL)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "PNG writer: unknown compression %d", (int)compression);
    if (width > PNG_UINT_31_MAX || height > PNG_UINT_31_MAX)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "PNG writer: image size %ux%u exceeds the format's limit", width,
                           height);
    writer_state st = {.ctx = ctx, .path = path};
    GLINT_TRY(glint__image_open(ctx, "PNG", path, &st.file));
    glint_result r = GLINT_ERROR_OUT_OF_MEMORY;
    if (compression == GLINT_PNG_COMPRESSION_FAST)
        r = encode_png_fast(&st, width, height, rgb);
    if (r == GLINT_ERROR_OUT_OF_MEMORY) /* nothing written yet: stream through libpng */
        r = encode_png(&st, width, height, rgb, compression);
    return glint__image_close(ctx, "PNG", path, st.file, r);
}
