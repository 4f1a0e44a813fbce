/* fuzz_exr.c: libFuzzer target for the EXR reader (glint_exr_read, through
 * its memory entry glint__exr_read_memory), in the shape of fuzz_gltf.c:
 * read, check the contract, free.
 *
 * The contract, beyond the sanitizers: a failure returns one of glint's
 * codes, leaves no image and logs exactly one error with that code; a
 * success logs none and gives a non-empty image within the pixel limit
 * whose every value can be read. A crafted header may declare any data
 * window: the limit (a frame's side, 2^28 pixels) is checked before
 * anything is allocated, so no input makes the reader allocate more than
 * 3 GiB (-rss_limit_mb in make fuzz-exr catches anything else).
 *
 * Reading needs no OpenCL device: the context is a bare struct, as in
 * fuzz_gltf.c. tests/test_fuzz_corpus.c links this file too (with
 * FUZZ_ENTRY renamed) and replays tests/fuzz/exr_corpus in make test. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../host/context.h"
#include "../../host/image.h"
#include "fuzz_log.h"

#ifndef FUZZ_ENTRY
#define FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

int FUZZ_ENTRY(const uint8_t *data, size_t size);

int FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    fuzz_log log = {0, GLINT_OK};
    glint_context ctx;
    fuzz_bare_context(&ctx, &log);

    uint32_t w = 7, h = 7;
    float *rgb = (float *)&ctx; /* must come back NULL on failure */
    glint_result r = glint__exr_read_memory(&ctx, data, size, "<fuzz>", &w, &h, &rgb);
    if (r != GLINT_OK) {
        bool own_code = r >= GLINT_ERROR_INVALID_ARGUMENT && r <= GLINT_ERROR_ACCESS;
        if (!own_code || rgb || w || h || log.errors != 1 || log.code != r)
            abort();
        return 0;
    }
    if (!rgb || !w || !h || log.errors != 0 || w > GLINT_FRAME_MAX_SIDE ||
        h > GLINT_FRAME_MAX_SIDE || (uint64_t)w * h > GLINT_EXR_MAX_PIXELS)
        abort();
    /* every value is there to read (ASan: within the allocation) */
    volatile float sink = 0;
    for (size_t i = 0; i < (size_t)w * h * 3; ++i)
        sink += isnan(rgb[i]) ? 0.0f : 1.0f;
    (void)sink;
    glint_free(&ctx, rgb);
    return 0;
}
