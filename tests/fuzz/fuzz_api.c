/* fuzz_api.c: libFuzzer target for the scene-building and render API: the
 * input is a program of calls (glint_scene_create, _add_material, _add_mesh,
 * _add_light, _add_area_light, _set_camera, _set_settings,
 * _set_area_samples, glint_frame_create, glint_render, the image and stats
 * readers, and calls with NULL where the header allows none), each call's
 * arguments read from the input: floats from raw bits (NaN, inf,
 * denormals), counts and sizes from bytes (huge ones included), indices
 * that may point anywhere.
 *
 * The contract, beyond the sanitizers (LeakSanitizer: nothing leaks): every
 * call returns GLINT_OK or one of glint's codes, and a failing call logs
 * exactly one error with its code; a render that succeeds gives an RGB8
 * image and a linear image whose every value is finite. One context lives
 * across all inputs, so it must stay usable after any failure.
 *
 * Rendering needs the OpenCL device (PoCL's CPU device), and renders use
 * the general kernel (one program per pipeline variant, built once, not one
 * per feature set: the fuzzer explores the host, not the compiler); frames
 * are at most 64 x 64, meshes 64 vertices. tests/test_fuzz_corpus.c links
 * this file too (FUZZ_ENTRY renamed) and replays tests/fuzz/api_corpus. */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glint.h"

#ifndef FUZZ_ENTRY
#define FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

int FUZZ_ENTRY(const uint8_t *data, size_t size);

typedef struct fuzz_in {
    const uint8_t *p;
    size_t n;
} fuzz_in;

static uint8_t u8(fuzz_in *in)
{
    if (!in->n)
        return 0;
    in->n--;
    return *in->p++;
}

static uint32_t u32(fuzz_in *in)
{
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
        v |= (uint32_t)u8(in) << (8 * k);
    return v;
}

/* A float: mostly small sane values, sometimes raw bits (any pattern). */
static float f32(fuzz_in *in)
{
    const uint8_t kind = u8(in);
    if (kind < 200)
        return ((float)kind - 100.0f) / 25.0f;
    const uint32_t bits = u32(in);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

static int g_errors;
static glint_result g_code;

static void count(void *user, glint_log_level level, glint_result code, const char *message)
{
    (void)user, (void)message;
    if (level == GLINT_LOG_LEVEL_ERROR)
        g_errors++, g_code = code;
}

/* A call's result: OK with no error logged, or one of glint's codes with
 * exactly one. */
static void check(glint_result r, int errors_before)
{
    const int logged = g_errors - errors_before;
    if (r == GLINT_OK) {
        if (logged != 0)
            abort();
        return;
    }
    const bool own = (r >= GLINT_ERROR_INVALID_ARGUMENT && r <= GLINT_ERROR_ACCESS) || r < 0;
    if (!own || logged != 1 || g_code != r)
        abort();
}

#define CALL(expr)                    \
    do {                              \
        const int before_ = g_errors; \
        check((expr), before_);       \
    } while (0)

static glint_context *g_ctx;

static void render_and_check(glint_scene *s, glint_frame *f, fuzz_in *in)
{
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.kernel = GLINT_KERNEL_GENERAL;
    rd.shading = (glint_shading)(u8(in) % 4); /* 3: an unknown one */
    rd.interp = (glint_interp)(u8(in) % 2);
    rd.tolerance = u8(in) < 240 ? 0 : f32(in);
    rd.refraction = (glint_refraction)(u8(in) % 2);
    rd.shadows = (glint_shadows)(u8(in) % 3);
    rd.shadow_resolution = u8(in) < 200 ? 64 : u32(in);
    rd.shadow_filter = (int32_t)(u8(in) % 4) - 1;
    rd.shadow_bias = u8(in) < 200 ? 0 : f32(in);
    const int before = g_errors;
    const glint_result r = glint_render(g_ctx, s, &rd, f);
    check(r, before);
    if (r != GLINT_OK)
        return;
    glint_image im = GLINT_IMAGE_INIT;
    CALL(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im));
    if (!im.data)
        abort();
    glint_image lin = GLINT_IMAGE_INIT;
    CALL(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &lin));
    const float *v = lin.data;
    for (size_t i = 0; v && i < (size_t)lin.width * lin.height * 3; ++i)
        if (!isfinite(v[i]))
            abort(); /* a scene the API accepted renders a finite image */
    glint_render_stats st = GLINT_RENDER_STATS_INIT;
    CALL(glint_frame_get_stats(f, &st));
}

static void add_mesh(glint_scene *s, fuzz_in *in)
{
    enum { MAXV = 64 };
    float pos[3 * MAXV], nrm[3 * MAXV], col[3 * MAXV], xf[16];
    uint32_t idx[3 * MAXV];
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = u8(in) % (MAXV + 1);
    for (uint32_t k = 0; k < 3 * m.vertex_count; ++k)
        pos[k] = f32(in), nrm[k] = f32(in), col[k] = (float)u8(in) / 255.0f;
    const uint8_t flags = u8(in);
    m.positions = flags & 1 ? NULL : pos;
    m.normals = flags & 2 ? nrm : NULL;
    m.colors = flags & 4 ? col : NULL;
    if (flags & 8) {
        m.index_count = u8(in) % (3 * MAXV + 1);
        for (uint32_t k = 0; k < m.index_count; ++k)
            idx[k] = u8(in) < 250 ? u8(in) % (m.vertex_count + 1) : u32(in);
        m.indices = flags & 16 ? NULL : idx;
    }
    if (flags & 32) {
        for (int k = 0; k < 16; ++k)
            xf[k] = f32(in);
        m.transform = xf;
    }
    m.material = u8(in) < 250 ? u8(in) % 4 : u32(in);
    CALL(glint_scene_add_mesh(s, &m));
}

static void add_light(glint_scene *s, fuzz_in *in)
{
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = (glint_light_type)(u8(in) % 4);
    for (int k = 0; k < 3; ++k)
        l.position[k] = f32(in), l.direction[k] = f32(in), l.color[k] = f32(in);
    l.intensity = f32(in);
    l.attenuation = (glint_attenuation)(u8(in) % 5);
    l.range = f32(in);
    for (int k = 0; k < 3; ++k)
        l.a[k] = f32(in);
    l.inner_cone = f32(in), l.outer_cone = f32(in);
    l.warn = u8(in) % 3;
    l.warn_exponent = f32(in);
    l.shadows = u8(in) % 3;
    CALL(glint_scene_add_light(s, &l));
}

int FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    if (!g_ctx) {
        glint_context_desc cd = GLINT_CONTEXT_DESC_INIT;
        cd.log = count;
        cd.log_level = GLINT_LOG_LEVEL_ERROR;
        cd.device = getenv("GLINT_DEVICE");
        if (glint_context_create(&cd, &g_ctx) != GLINT_OK) {
            fprintf(stderr, "fuzz_api: no OpenCL device\n");
            abort();
        }
    }
    fuzz_in in = {data, size};
    glint_scene *s = NULL;
    glint_frame *f = NULL;
    for (int op = 0; in.n && op < 64; ++op) {
        switch (u8(&in) % 14) {
        case 0:
            glint_scene_destroy(s);
            s = NULL;
            CALL(glint_scene_create(g_ctx, &s));
            break;
        case 1: {
            glint_material_desc m = GLINT_MATERIAL_DESC_INIT;
            for (int k = 0; k < 3; ++k)
                m.ka[k] = f32(&in), m.kd[k] = f32(&in), m.ks[k] = f32(&in);
            m.ns = f32(&in), m.kt = u8(&in) < 128 ? 0 : f32(&in);
            m.fresnel = u8(&in) % 3, m.double_sided = u8(&in) % 3;
            m.ior = f32(&in), m.thickness = f32(&in), m.frost = f32(&in);
            uint32_t id;
            if (s)
                CALL(glint_scene_add_material(s, &m, &id));
            break;
        }
        case 2:
            if (s)
                add_mesh(s, &in);
            break;
        case 3:
            if (s)
                add_light(s, &in);
            break;
        case 4: {
            glint_area_light_desc a = GLINT_AREA_LIGHT_DESC_INIT;
            float xf[16];
            for (int k = 0; k < 16; ++k)
                xf[k] = f32(&in);
            a.transform = u8(&in) & 1 ? xf : NULL;
            a.extent[0] = f32(&in), a.extent[1] = f32(&in);
            a.samples[0] = u8(&in) < 250 ? u8(&in) % 5 : u32(&in);
            a.samples[1] = u8(&in) % 5;
            for (int k = 0; k < 3; ++k)
                a.color[k] = f32(&in);
            a.intensity = f32(&in);
            a.shadows = u8(&in) % 2;
            if (s)
                CALL(glint_scene_add_area_light(s, &a));
            break;
        }
        case 5: {
            glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
            float xf[16];
            for (int k = 0; k < 16; ++k)
                xf[k] = f32(&in);
            c.type = (glint_camera_type)(u8(&in) % 3);
            c.transform = u8(&in) & 1 ? xf : NULL;
            c.yfov = f32(&in), c.ymag = f32(&in), c.znear = f32(&in), c.zfar = f32(&in);
            if (s)
                CALL(glint_scene_set_camera(s, &c));
            break;
        }
        case 6: {
            glint_scene_settings st = GLINT_SCENE_SETTINGS_INIT;
            for (int k = 0; k < 3; ++k)
                st.ambient[k] = f32(&in);
            st.specular = (glint_specular_model)(u8(&in) % 3);
            st.infinite_viewer = u8(&in) % 3;
            st.shadows = u8(&in) % 3;
            if (s)
                CALL(glint_scene_set_settings(s, &st));
            break;
        }
        case 7:
            if (s)
                CALL(glint_scene_set_area_samples(s, u8(&in) < 250 ? u8(&in) % 6 : u32(&in)));
            break;
        case 8: {
            glint_frame_destroy(f);
            f = NULL;
            glint_frame_desc fd = GLINT_FRAME_DESC_INIT;
            const uint8_t k = u8(&in);
            fd.width = k < 250 ? 1u + u8(&in) % 64u : u32(&in);
            fd.height = k < 250 ? 1u + u8(&in) % 64u : u32(&in);
            if ((fd.width == 0 || fd.width > 64) || (fd.height == 0 || fd.height > 64)) {
                /* an absurd size: refused, or accepted and not rendered into */
                const int before = g_errors;
                const glint_result r = glint_frame_create(g_ctx, &fd, &f);
                check(r, before);
                glint_frame_destroy(f);
                f = NULL;
            } else {
                CALL(glint_frame_create(g_ctx, &fd, &f));
            }
            break;
        }
        case 9:
            if (s && f)
                render_and_check(s, f, &in);
            break;
        case 10: {
            glint_scene_info info = GLINT_SCENE_INFO_INIT;
            if (s)
                CALL(glint_scene_get_info(s, &info));
            break;
        }
        case 11: { /* NULL where the header allows none */
            glint_light_desc l = GLINT_LIGHT_DESC_INIT;
            glint_render_desc rd = GLINT_RENDER_DESC_INIT;
            switch (u8(&in) % 5) {
            case 0: /* no object, no context: the code alone (the thread's error) */
                if (glint_scene_add_light(NULL, &l) != GLINT_ERROR_INVALID_ARGUMENT)
                    abort();
                break;
            case 1: if (s) CALL(glint_scene_add_light(s, NULL)); break;
            case 2: if (f) CALL(glint_render(g_ctx, NULL, &rd, f)); break;
            case 3: if (s) CALL(glint_render(g_ctx, s, &rd, NULL)); break;
            default: if (f) CALL(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, NULL)); break;
            }
            break;
        }
        case 12: { /* a desc of a size glint does not know: 0, or larger, its tail
                      (which must be zero) in the caller's memory */
            union {
                glint_light_desc l;
                uint8_t bytes[sizeof(glint_light_desc) + 64];
            } big;
            memset(&big, 0, sizeof big);
            const glint_light_desc init = GLINT_LIGHT_DESC_INIT;
            big.l = init;
            const uint8_t k = u8(&in);
            big.l.size = k < 64 ? 0 : sizeof big.l + k % 64;
            if (k % 3 == 0)
                big.bytes[sizeof big.l + u8(&in) % 64] = u8(&in); /* a non-zero tail */
            if (s)
                CALL(glint_scene_add_light(s, &big.l));
            break;
        }
        default: { /* the stats and the image before or after a render */
            glint_render_stats st = GLINT_RENDER_STATS_INIT;
            if (f) {
                const int before = g_errors;
                const glint_result r = glint_frame_get_stats(f, &st);
                check(r, before);
            }
            break;
        }
        }
    }
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    return 0;
}
