/* fuzz_gltf.c: libFuzzer target for the glTF loader and scene validation, in
 * cgltf's shape (fuzz/main.c there): parse from memory, check, free.
 *
 * The input is loaded as glint_scene_load_memory would load a file (GLB, or
 * JSON whose buffers are data: URIs; no base directory, so nothing is read
 * from disk), then the scene is asked for its info and its view constants
 * (the default camera frames the bounds). Beyond the sanitizers, the target
 * aborts on a broken contract: a failure must return one of glint's codes,
 * leave no scene, and log exactly one error with that code; a success must
 * log none and give finite view constants, or (the one way a loaded scene
 * may fail there) the default camera of a local-viewer scene whose bounds
 * approach FLT_MAX stands beyond float range: GLINT_ERROR_INVALID_SCENE
 * with exactly one error (docs/stability.md).
 *
 * Loading needs no OpenCL device, so the context is a bare struct (only its
 * log fields set): the target runs without PoCL (a few hundred inputs a
 * second per process under ASan and UBSan). The same file is linked into
 * tests/test_fuzz_corpus.c, which replays tests/fuzz/corpus/ in make test
 * without libFuzzer. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../host/camera.h"
#include "fuzz_log.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The default camera stands r / sin(half fov) from the centre of the
 * bounds, up to 4e4 r for a 1 x 16384 frame: beyond float range once the
 * bounds near 1e34, and the local viewer needs the eye in float. */
static bool eye_may_overflow(const glint_scene *s)
{
    if (s->camera.present || s->settings.infinite_viewer)
        return false;
    for (int i = 0; i < 3; ++i)
        if (fabsf(s->bmin[i]) > 1e33f || fabsf(s->bmax[i]) > 1e33f)
            return true;
    return false;
}

static bool finite_view(const glint_view_setup *vs)
{
    for (int i = 0; i < 16; ++i)
        if (!isfinite(vs->view.view_proj[i]))
            return false;
    for (int i = 0; i < 3; ++i)
        if (!isfinite(vs->view.eye[i]) || !isfinite(vs->view.to_viewer[i]))
            return false;
    return true;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_log log = {0, GLINT_OK};
    glint_context ctx;
    fuzz_bare_context(&ctx, &log);

    glint_scene *scene = (glint_scene *)&ctx; /* must come back NULL on failure */
    glint_result r = glint_scene_load_memory(&ctx, data, size, NULL, &scene);
    if (r != GLINT_OK) {
        bool own_code = r >= GLINT_ERROR_INVALID_ARGUMENT && r <= GLINT_ERROR_INTERNAL;
        if (!own_code || r == GLINT_ERROR_INTERNAL || scene || log.errors != 1 || log.code != r)
            abort();
        return 0;
    }
    if (!scene || log.errors)
        abort();
    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    if (glint_scene_get_info(scene, &info) != GLINT_OK || info.triangles != scene->nt)
        abort();
    /* the extremes of the frame sizes a render accepts */
    const uint32_t sizes[3][2] = {{64, 48}, {16384, 1}, {1, 16384}};
    for (int k = 0; k < 3; ++k) {
        glint_view_setup vs;
        log.errors = 0;
        r = glint__view_setup(scene, sizes[k][0], sizes[k][1], &vs);
        if (r == GLINT_OK ? log.errors || !finite_view(&vs)
                          : r != GLINT_ERROR_INVALID_SCENE || log.errors != 1 ||
                                log.code != r || !eye_may_overflow(scene))
            abort();
    }
    glint_scene_destroy(scene);
    return 0;
}
