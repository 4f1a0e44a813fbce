/* image_exr.c: OpenEXR writer and reader of linear float RGB, through the C
 * API of OpenEXR 3.1 (OpenEXRCore). Scanline files only; the reader takes
 * the first part of a multi-part file and the channels named R, G, B. */
#include <errno.h>
#include <math.h>
#include <openexr.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "image.h"

#define GLINT_HALF_MAX 65504.0f /* the largest finite half float */
#define GLINT_HALF_INF 65520.0f /* the smallest float that rounds to infinity */


/* ------------------------------------------------------------ errors
 * OpenEXRCore gives the details of an error only to the context's error
 * handler, on the thread that made the failing call. The handler has no
 * user pointer, and exr_get_user_data would take the context's mutex, which
 * the library may hold while it reports (a deadlock in write mode). So the
 * handler keeps the first message of the current call in a thread-local
 * buffer, cleared when each call starts (make_initializer). */
static _Thread_local char exr_error_text[256];

static void on_exr_error(exr_const_context_t exr, exr_result_t code, const char *message)
{
    (void)exr;
    if (exr_error_text[0] == '\0')
        snprintf(exr_error_text, sizeof exr_error_text, "%s",
                 message ? message : exr_get_default_error_message(code));
}

/* The glint error for a failed OpenEXR call that returned rv. */
static glint_result fail_exr(const glint_context *ctx, const char *doing, const char *path,
                             exr_result_t rv)
{
    return glint__fail(ctx, GLINT_ERROR_IO, "cannot %s EXR file '%s': %s", doing, path,
                       exr_error_text[0] ? exr_error_text : exr_get_default_error_message(rv));
}

static exr_context_initializer_t make_initializer(void)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = on_exr_error;
    exr_error_text[0] = '\0';
    return init;
}

/* Interleaved position of the channel: R, G, B -> 0, 1, 2; others -1. */
static int rgb_component(const char *name)
{
    if (name && name[0] && !name[1]) {
        const char *p = strchr("RGB", name[0]);
        if (p)
            return (int)(p - "RGB");
    }
    return -1;
}

/* ------------------------------------------------------------ writing */

/* Our own stream instead of the library's file I/O: the library unlinks the
 * path when a write fails, whatever it names (a device, a symbolic link);
 * with this one the three writers share one open/close/cleanup policy
 * (glint__image_close). pwrite, not fwrite: the library gives an offset per
 * write (the chunk table goes last, at an offset before the chunks) and may
 * write from several threads; nothing goes through the FILE buffer. */
static int64_t stream_write(exr_const_context_t exr, void *user, const void *buffer, uint64_t size,
                            uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    int fd = fileno((FILE *)user);
    const uint8_t *p = buffer;
    uint64_t done = 0;
    while (done < size) {
        ssize_t n = pwrite(fd, p + done, (size_t)(size - done), (off_t)(offset + done));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            error_cb(exr, EXR_ERR_WRITE_IO, "short write (%s)",
                     n < 0 ? strerror(errno) : "no progress");
            return -1;
        }
        done += (uint64_t)n;
    }
    return (int64_t)done;
}

/* The ZIP step of OpenEXR 3.1 (3.1.5 here) keeps the zlib bytes of a chunk
 * whose compressed size equals its packed size, and every reader (this
 * library's among them) takes a chunk of exactly the packed size for raw
 * data: the pixels come back as garbage (upstream issue #2306, fixed by PR
 * #2307, which stores the raw bytes unless zlib makes them strictly
 * smaller). This step runs the library's and applies that rule after it;
 * with a fixed library it changes nothing. */
typedef struct exr_compress_step {
    exr_result_t (*library_fn)(exr_encode_pipeline_t *enc);
} exr_compress_step;

static exr_result_t compress_strictly_smaller(exr_encode_pipeline_t *enc)
{
    const exr_compress_step *step = enc->encoding_user_data;
    exr_result_t rv = step->library_fn(enc);
    if (rv != EXR_ERR_SUCCESS || enc->compressed_bytes < enc->packed_bytes)
        return rv;
    /* the library sized the buffer for the worst case, never below the
     * packed size (and copies the packed bytes into it itself when zlib
     * makes them larger) */
    if (!enc->compressed_buffer || enc->compressed_alloc_size < enc->packed_bytes)
        return EXR_ERR_OUT_OF_MEMORY;
    memcpy(enc->compressed_buffer, enc->packed_buffer, (size_t)enc->packed_bytes);
    enc->compressed_bytes = (size_t)enc->packed_bytes;
    return EXR_ERR_SUCCESS;
}

/* Defines the part and writes every scanline chunk; exr_finish (by the
 * caller) writes the chunk table. */
static exr_result_t encode_rgb(exr_context_t exr, uint32_t width, uint32_t height,
                               const float *rgb, exr_pixel_type_t type)
{
    int part;
    exr_result_t rv = exr_add_part(exr, NULL, EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(exr, part, (int32_t)width, (int32_t)height,
                                                 EXR_COMPRESSION_ZIP);
    /* Added in the order EXR stores them (alphabetical). */
    for (const char *c = "BGR"; rv == EXR_ERR_SUCCESS && *c; c++) {
        char name[2] = {*c, '\0'};
        rv = exr_add_channel(exr, part, name, type, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    }
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(exr);
    int32_t lines = 0;
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_scanlines_per_chunk(exr, part, &lines);

    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    exr_compress_step step = {NULL};
    bool started = false;
    const int32_t pixel_stride = 3 * sizeof(float);
    for (int64_t y = 0; rv == EXR_ERR_SUCCESS && y < height; y += lines) {
        exr_chunk_info_t chunk;
        rv = exr_write_scanline_chunk_info(exr, part, (int)y, &chunk);
        if (rv != EXR_ERR_SUCCESS)
            break;
        rv = started ? exr_encoding_update(exr, part, &chunk, &enc)
                     : exr_encoding_initialize(exr, part, &chunk, &enc);
        if (rv != EXR_ERR_SUCCESS)
            break;
        /* The library converts our floats to the file's type (half: round
         * to nearest even; nothing finite overflows: glint_exr_write clamped
         * it) while it packs. */
        for (int c = 0; c < enc.channel_count; c++) {
            exr_coding_channel_info_t *ch = &enc.channels[c];
            int k = rgb_component(ch->channel_name);
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_bytes_per_element = sizeof(float);
            ch->user_pixel_stride = pixel_stride;
            ch->user_line_stride = (int32_t)width * pixel_stride;
            ch->encode_from_ptr = (const uint8_t *)(rgb + (size_t)y * width * 3 + k);
        }
        if (!started) {
            started = true;
            rv = exr_encoding_choose_default_routines(exr, part, &enc);
            if (rv != EXR_ERR_SUCCESS)
                break;
            if (enc.compress_fn) { /* kept by exr_encoding_update */
                step.library_fn = enc.compress_fn;
                enc.encoding_user_data = &step;
                enc.compress_fn = compress_strictly_smaller;
            }
        }
        rv = exr_encoding_run(exr, part, &enc);
    }
    if (started) {
        exr_result_t drv = exr_encoding_destroy(exr, &enc);
        if (rv == EXR_ERR_SUCCESS)
            rv = drv;
    }
    return rv;
}

glint_result glint_exr_write(glint_context *ctx, const char *path, uint32_t width,
                             uint32_t height, const float *rgb, glint_exr_type type)
{
    GLINT_TRY(glint__image_args(ctx, "EXR", path, width, height, rgb));
    if (type != GLINT_EXR_TYPE_HALF && type != GLINT_EXR_TYPE_FLOAT)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "EXR writer: unknown pixel type %d",
                           (int)type);
    /* The format's sizes are int32, and so are the library's line strides. */
    if (width > INT32_MAX / (3 * sizeof(float)) || height > INT32_MAX)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "EXR writer: image size %ux%u exceeds the library's limit", width,
                           height);
    /* Half: a finite value that would round to infinity (|v| >= 65520) is
     * clamped to the largest half (65504) instead, with a warning. */
    float *clamped = NULL;
    if (type == GLINT_EXR_TYPE_HALF) {
        const size_t n = (size_t)width * height * 3;
        size_t over = 0;
        float top = 0;
        for (size_t i = 0; i < n; ++i)
            if (isfinite(rgb[i]) && fabsf(rgb[i]) >= GLINT_HALF_INF)
                over++, top = fmaxf(top, fabsf(rgb[i]));
        if (over) {
            clamped = glint__alloc(ctx, n * sizeof *clamped);
            if (!clamped)
                return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY,
                                   "out of host memory (EXR writer, %zu bytes)",
                                   n * sizeof *clamped);
            for (size_t i = 0; i < n; ++i)
                clamped[i] = isfinite(rgb[i]) && fabsf(rgb[i]) >= GLINT_HALF_INF
                                 ? copysignf(GLINT_HALF_MAX, rgb[i])
                                 : rgb[i];
            glint__warn(ctx,
                        "EXR '%s': %zu values above the largest half float clamped to it "
                        "(65504; the largest was %g); a float EXR keeps them (glint "
                        "--exr-float, GLINT_EXR_TYPE_FLOAT)",
                        path, over, (double)top);
            rgb = clamped;
        }
    }
    FILE *f;
    glint_result r = glint__image_open(ctx, "EXR", path, &f);
    if (r != GLINT_OK) {
        glint__free(ctx, clamped);
        return r;
    }

    exr_context_initializer_t init = make_initializer();
    init.user_data = f;
    init.write_fn = stream_write;
    exr_context_t exr = NULL;
    exr_result_t rv = exr_start_write(&exr, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS)
        rv = encode_rgb(exr, width, height, rgb,
                        type == GLINT_EXR_TYPE_HALF ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT);
    /* Always finish: it frees the context, and on success writes the chunk table. */
    exr_result_t frv = exr_finish(&exr);
    if (rv == EXR_ERR_SUCCESS)
        rv = frv;

    r = rv == EXR_ERR_SUCCESS ? GLINT_OK : fail_exr(ctx, "write", path, rv);
    glint__free(ctx, clamped);
    return glint__image_close(ctx, "EXR", path, f, r);
}

/* ------------------------------------------------------------ reading */

/* Checks that part 0 is a scanline image with R, G, B channels glint can
 * read; gets its data window and the size of that window. */
static glint_result check_input(const glint_context *ctx, exr_const_context_t exr,
                                const char *path, exr_attr_box2i_t *window, uint32_t *width,
                                uint32_t *height)
{
    exr_storage_t storage;
    exr_result_t rv = exr_get_storage(exr, 0, &storage);
    if (rv != EXR_ERR_SUCCESS)
        return fail_exr(ctx, "read", path, rv);
    if (storage != EXR_STORAGE_SCANLINE)
        return glint__fail(ctx, GLINT_ERROR_UNSUPPORTED,
                           "EXR file '%s': only scanline images are supported, not %s", path,
                           storage == EXR_STORAGE_TILED ? "tiled" : "deep");

    const exr_attr_chlist_t *channels;
    rv = exr_get_channels(exr, 0, &channels);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_data_window(exr, 0, window);
    if (rv != EXR_ERR_SUCCESS)
        return fail_exr(ctx, "read", path, rv);

    bool found[3] = {false, false, false};
    for (int i = 0; i < channels->num_channels; i++) {
        const exr_attr_chlist_entry_t *e = &channels->entries[i];
        int k = rgb_component(e->name.str);
        if (k < 0)
            continue; /* other channels (A, Z, ...) are skipped */
        if (e->pixel_type != EXR_PIXEL_HALF && e->pixel_type != EXR_PIXEL_FLOAT)
            return glint__fail(ctx, GLINT_ERROR_UNSUPPORTED,
                               "EXR file '%s': channel %s is not half or float", path,
                               e->name.str);
        if (e->x_sampling != 1 || e->y_sampling != 1)
            return glint__fail(ctx, GLINT_ERROR_UNSUPPORTED,
                               "EXR file '%s': channel %s is subsampled", path, e->name.str);
        found[k] = true;
    }
    if (!found[0] || !found[1] || !found[2])
        return glint__fail(ctx, GLINT_ERROR_UNSUPPORTED,
                           "EXR file '%s': R, G and B channels are required", path);

    /* In 64 bits: no window, however corrupt, overflows. The pixels an
     * input declares are bounded before anything is allocated: a frame's
     * (GLINT_FRAME_MAX_SIDE a side, GLINT_EXR_MAX_PIXELS in all), whatever
     * a crafted header claims. */
    int64_t w = (int64_t)window->max.x - window->min.x + 1;
    int64_t h = (int64_t)window->max.y - window->min.y + 1;
    if (w <= 0 || h <= 0)
        return glint__fail(ctx, GLINT_ERROR_UNSUPPORTED, "EXR file '%s': empty data window",
                           path);
    if (w > GLINT_FRAME_MAX_SIDE || h > GLINT_FRAME_MAX_SIDE ||
        (uint64_t)w * (uint64_t)h > GLINT_EXR_MAX_PIXELS)
        return glint__fail(ctx, GLINT_ERROR_TOO_LARGE,
                           "EXR file '%s': its data window declares %lld x %lld pixels; glint "
                           "reads at most %u a side and %llu in all",
                           path, (long long)w, (long long)h, GLINT_FRAME_MAX_SIDE,
                           (unsigned long long)GLINT_EXR_MAX_PIXELS);
    *width = (uint32_t)w;
    *height = (uint32_t)h;
    return GLINT_OK;
}

/* Decodes every scanline chunk of part 0 into out (interleaved float RGB). */
static exr_result_t decode_rgb(exr_const_context_t exr, const exr_attr_box2i_t *window, float *out)
{
    const int32_t width = window->max.x - window->min.x + 1;
    const int32_t pixel_stride = 3 * sizeof(float);
    int32_t lines = 0;
    exr_result_t rv = exr_get_scanlines_per_chunk(exr, 0, &lines);

    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    bool started = false;
    /* Chunks start at min.y and every `lines` rows after it. */
    for (int64_t y = window->min.y; rv == EXR_ERR_SUCCESS && y <= window->max.y; y += lines) {
        exr_chunk_info_t chunk;
        rv = exr_read_scanline_chunk_info(exr, 0, (int)y, &chunk);
        if (rv != EXR_ERR_SUCCESS)
            break;
        rv = started ? exr_decoding_update(exr, 0, &chunk, &dec)
                     : exr_decoding_initialize(exr, 0, &chunk, &dec);
        if (rv != EXR_ERR_SUCCESS)
            break;
        float *row = out + (size_t)(chunk.start_y - window->min.y) * (size_t)width * 3;
        for (int c = 0; c < dec.channel_count; c++) {
            exr_coding_channel_info_t *ch = &dec.channels[c];
            int k = rgb_component(ch->channel_name);
            /* A NULL pointer makes the library skip the channel. */
            ch->decode_to_ptr = k < 0 ? NULL : (uint8_t *)(row + k);
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_bytes_per_element = sizeof(float);
            ch->user_pixel_stride = pixel_stride;
            ch->user_line_stride = width * pixel_stride;
        }
        if (!started) {
            started = true;
            rv = exr_decoding_choose_default_routines(exr, 0, &dec);
            if (rv != EXR_ERR_SUCCESS)
                break;
        }
        rv = exr_decoding_run(exr, 0, &dec);
    }
    if (started) {
        exr_result_t drv = exr_decoding_destroy(exr, &dec);
        if (rv == EXR_ERR_SUCCESS)
            rv = drv;
    }
    return rv;
}

/* Reads part 0 of the open exr (label: what messages name) into *rgb. */
static glint_result read_rgb(glint_context *ctx, exr_context_t exr, const char *label,
                             uint32_t *width, uint32_t *height, float **rgb)
{
    exr_attr_box2i_t window;
    uint32_t w = 0, h = 0;
    GLINT_TRY(check_input(ctx, exr, label, &window, &w, &h));
    size_t bytes = (size_t)w * h * 3 * sizeof(float);
    float *out = glint__alloc(ctx, bytes);
    if (!out)
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY,
                           "EXR file '%s': out of host memory (%zu bytes)", label, bytes);
    exr_result_t rv = decode_rgb(exr, &window, out);
    if (rv != EXR_ERR_SUCCESS) {
        glint__free(ctx, out);
        return fail_exr(ctx, "read", label, rv);
    }
    *rgb = out;
    *width = w;
    *height = h;
    return GLINT_OK;
}

static glint_result read_args(glint_context *ctx, uint32_t *width, uint32_t *height, float **rgb)
{
    if (!width || !height || !rgb)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "EXR reader: output pointers must not be NULL");
    *rgb = NULL;
    *width = *height = 0;
    return GLINT_OK;
}

glint_result glint_exr_read(glint_context *ctx, const char *path, uint32_t *width,
                            uint32_t *height, float **rgb)
{
    if (!path || !path[0])
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT,
                           "EXR reader: path and output pointers must not be NULL");
    GLINT_TRY(read_args(ctx, width, height, rgb));
    exr_context_initializer_t init = make_initializer();
    exr_context_t exr = NULL;
    exr_result_t rv = exr_start_read(&exr, path, &init);
    if (rv != EXR_ERR_SUCCESS) {
        exr_finish(&exr); /* start_read has freed it already; NULL is accepted */
        return fail_exr(ctx, "read", path, rv);
    }
    glint_result r = read_rgb(ctx, exr, path, width, height, rgb);
    exr_finish(&exr);
    return r;
}

/* The memory an EXR is read from (glint__exr_read_memory). */
typedef struct exr_memory {
    const uint8_t *data;
    uint64_t size;
} exr_memory;

static int64_t memory_read(exr_const_context_t exr, void *user, void *buffer, uint64_t size,
                           uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    const exr_memory *m = user;
    if (offset > m->size) {
        error_cb(exr, EXR_ERR_READ_IO, "read at %llu, past the end (%llu bytes)",
                 (unsigned long long)offset, (unsigned long long)m->size);
        return -1;
    }
    const uint64_t n = size < m->size - offset ? size : m->size - offset;
    memcpy(buffer, m->data + offset, (size_t)n);
    return (int64_t)n;
}

static int64_t memory_size(exr_const_context_t exr, void *user)
{
    (void)exr;
    return (int64_t)((const exr_memory *)user)->size;
}

glint_result glint__exr_read_memory(glint_context *ctx, const void *data, size_t size,
                                    const char *label, uint32_t *width, uint32_t *height,
                                    float **rgb)
{
    if (!data && size)
        return glint__fail(ctx, GLINT_ERROR_INVALID_ARGUMENT, "EXR reader: NULL data");
    GLINT_TRY(read_args(ctx, width, height, rgb));
    exr_memory m = {data, size};
    exr_context_initializer_t init = make_initializer();
    init.user_data = &m;
    init.read_fn = memory_read;
    init.size_fn = memory_size;
    exr_context_t exr = NULL;
    exr_result_t rv = exr_start_read(&exr, label, &init);
    if (rv != EXR_ERR_SUCCESS) {
        exr_finish(&exr);
        return fail_exr(ctx, "read", label, rv);
    }
    glint_result r = read_rgb(ctx, exr, label, width, height, rgb);
    exr_finish(&exr);
    return r;
}
