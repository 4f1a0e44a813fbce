/* shadows.c: the shadows' speed-accuracy chart (docs/bench.md, "Shadows";
 * never part of make test): for each map resolution and filter radius, the
 * share of pixels whose visibility differs from the exact one (the float64
 * segment test of tests/reference.c, ref_lit), light by light at W x H, and
 * the frame time of scenes/shadows.gltf with all its casting lights at
 * 1920x1080, Gouraud, best of ROUNDS: with every map drawn again each frame
 * (shadow_redraw, a scene whose lights or objects move) and with the maps
 * kept (nothing moved: a frame after the first draws none).
 *   bench-shadows [ROUNDS [W H]]   (make bench-shadows) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../host/render.h"
#include "../tests/reference.h"

static void die(const char *what, glint_result r)
{
    fprintf(stderr, "bench-shadows: %s: %s\n", what, glint_result_name(r));
    exit(1);
}

static glint_frame *render(glint_context *ctx, glint_scene *s, uint32_t w, uint32_t h,
                           const glint_render_desc *rd)
{
    glint_frame *f;
    glint_frame_desc fd = GLINT_FRAME_DESC_INIT;
    fd.width = w, fd.height = h;
    glint_result r = glint_frame_create(ctx, &fd, &f);
    if (r == GLINT_OK)
        r = glint_render(ctx, s, rd, f);
    if (r != GLINT_OK)
        die("render", r);
    return f;
}

static const float *linear(glint_frame *f)
{
    glint_image im = GLINT_IMAGE_INIT;
    glint_result r = glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im);
    if (r != GLINT_OK)
        die("readback", r);
    return im.data;
}

static void usage(void)
{
    fprintf(stderr, "usage: bench-shadows [ROUNDS [W H]]  (ROUNDS 1..100, W H 1..4096)\n");
    exit(2);
}

/* argv[i] as a whole number in [1, max], or exit with the usage */
static uint32_t arg_count(char **argv, int i, long max)
{
    char *end;
    const long v = strtol(argv[i], &end, 10);
    if (end == argv[i] || *end || v < 1 || v > max)
        usage();
    return (uint32_t)v;
}

int main(int argc, char **argv)
{
    if (argc != 1 && argc != 2 && argc != 4)
        usage();
    const int rounds = argc > 1 ? (int)arg_count(argv, 1, 100) : 3;
    const uint32_t W = argc > 3 ? arg_count(argv, 2, 4096) : 480;
    const uint32_t H = argc > 3 ? arg_count(argv, 3, 4096) : 270;
    glint_context *ctx;
    glint_context_desc cd = GLINT_CONTEXT_DESC_INIT;
    glint_result r = glint_context_create(&cd, &ctx);
    if (r != GLINT_OK)
        die("context", r);
    glint_scene *s;
    if ((r = glint_scene_load_file(ctx, "scenes/shadows.gltf", &s)) != GLINT_OK)
        die("scenes/shadows.gltf", r);
    printf("device: %s\n", glint_context_get_device_name(ctx));
    const uint32_t res[] = {256, 512, 1024, 2048};
    const int32_t filt[] = {-1, 0, 2}; /* radius 0 (hard), 1 (the default), 2 */
    /* the exact visibility of each casting light at each pixel's surface */
    glint_view_setup vs;
    if ((r = glint__view_setup(s, W, H, &vs)) != GLINT_OK)
        die("view", r);
    ref_frame rf;
    ref_frame_init(&rf, s, &vs, W, H);
    const uint32_t nl = s->nl;
    int8_t *exact = calloc((size_t)W * H * nl, 1); /* -1: not checked */
    glint_gpu_light saved[16];
    if (nl > 16)
        die("more than 16 lights", GLINT_ERROR_TOO_LARGE);
    memcpy(saved, s->lights, nl * sizeof *saved);
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            double P[3], N[3], margin;
            uint32_t tri;
            const int hit = ref_surface(&rf, x, y, P, N, &tri, &margin) && margin >= 1e-3;
            for (uint32_t j = 0; j < nl; ++j)
                exact[((size_t)y * W + x) * nl + j] =
                    hit && saved[j].casts ? (int8_t)ref_lit(s, &saved[j], P, tri) : -1;
        }
    printf("\n| map texels | filter radius | wrong pixels (share of %ux%u) | frame at 1920x1080, "
           "maps drawn (ms) | maps kept (ms) |\n",
           W, H);
    printf("|---|---|---|---|---|\n");
    const float ambient[3] = {s->settings.ambient[0], s->settings.ambient[1], s->settings.ambient[2]};
    for (size_t a = 0; a < sizeof res / sizeof res[0]; ++a)
        for (size_t b = 0; b < sizeof filt / sizeof filt[0]; ++b) {
            glint_render_desc rd = GLINT_RENDER_DESC_INIT;
            rd.shadow_resolution = res[a];
            rd.shadow_filter = filt[b];
            /* accuracy: each casting light alone, ambient 0, per pixel */
            size_t checked = 0, wrong = 0;
            for (uint32_t j = 0; j < nl; ++j) {
                if (!saved[j].casts)
                    continue;
                for (uint32_t i = 0; i < nl; ++i) {
                    s->lights[i] = saved[i];
                    if (i != j)
                        memset(s->lights[i].color, 0, sizeof s->lights[i].color);
                }
                memset(s->settings.ambient, 0, sizeof s->settings.ambient);
                glint__scene_changed(s);
                glint_render_desc ra = rd, rn = rd;
                ra.shading = rn.shading = GLINT_SHADING_PHONG;
                rn.shadows = GLINT_SHADOWS_NONE;
                glint_frame *fs = render(ctx, s, W, H, &ra), *fn = render(ctx, s, W, H, &rn);
                const float *lit = linear(fs), *all = linear(fn);
                for (size_t p = 0; p < (size_t)W * H; ++p) {
                    const int e = exact[p * nl + j];
                    if (e < 0 || !(all[3 * p] + all[3 * p + 1] + all[3 * p + 2] > 1e-3f))
                        continue;
                    const double v = (lit[3 * p] + lit[3 * p + 1] + lit[3 * p + 2]) /
                                     (all[3 * p] + all[3 * p + 1] + all[3 * p + 2]);
                    checked++;
                    wrong += e ? v < 0.999 : v > 0.001;
                }
                glint_frame_destroy(fs);
                glint_frame_destroy(fn);
            }
            memcpy(s->lights, saved, nl * sizeof *saved);
            memcpy(s->settings.ambient, ambient, sizeof ambient);
            glint__scene_changed(s);
            /* speed: the scene as it is, Gouraud, 1080p, the maps drawn
             * every frame, then kept (interleaved) */
            double best[2] = {INFINITY, INFINITY};
            glint_frame *f = render(ctx, s, 1920, 1080, &rd); /* warm */
            for (int k = 0; k < rounds; ++k)
                for (int kept = 0; kept < 2; ++kept) {
                    glint_render_desc rk = rd;
                    rk.shadow_redraw = !kept;
                    for (int n = 0; n < 1 + kept; ++n) /* kept: the second frame */
                        if ((r = glint_render(ctx, s, &rk, f)) != GLINT_OK)
                            die("render", r);
                    glint_render_stats st = GLINT_RENDER_STATS_INIT;
                    glint_frame_get_stats(f, &st);
                    best[kept] = fmin(best[kept], st.frame_ms);
                }
            glint_frame_destroy(f);
            printf("| %u | %d | %.3f%% | %.1f | %.1f |\n", res[a],
                   filt[b] < 0 ? 0 : filt[b] ? filt[b] : 1,
                   100.0 * wrong / (double)(checked ? checked : 1), best[0], best[1]);
            fflush(stdout);
        }
    glint_render_desc rd = GLINT_RENDER_DESC_INIT;
    rd.shadows = GLINT_SHADOWS_NONE;
    double best = INFINITY;
    glint_frame *f = render(ctx, s, 1920, 1080, &rd);
    for (int k = 0; k < rounds; ++k) {
        glint_render(ctx, s, &rd, f);
        glint_render_stats st = GLINT_RENDER_STATS_INIT;
        glint_frame_get_stats(f, &st);
        best = fmin(best, st.frame_ms);
    }
    glint_frame_destroy(f);
    printf("| (no shadows) | - | - | %.1f | %.1f |\n", best, best);
    free(exact);
    ref_frame_free(&rf);
    glint_scene_destroy(s);
    glint_context_destroy(ctx);
    return 0;
}
