/* render.c: glint render SCENE -o OUT: options, the frames, the image
 * written, the figures reported. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char usage_render[] =
    "usage: glint render SCENE -o OUT.png|OUT.ppm|OUT.exr [options]\n"
    "\n"
    "Loads SCENE (.gltf or .glb), renders it and writes the image. PNG and PPM\n"
    "get the encoded 8-bit image; EXR gets the linear float image.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE         output file; the extension picks the format\n"
    "      --width W             image width, 1..32767 (default 1920)\n"
    "      --height H            image height, 1..32767 (default 1080); large frames\n"
    "                            need about 19 bytes of device memory per pixel\n"
    "      --interp MODE         perspective (default) or linear Gouraud interpolation\n"
    "      --shading MODE        gouraud (default), phong (per-pixel lighting) or\n"
    "                            adaptive (per pixel only where Gouraud would be off by\n"
    "                            more than the tolerance)\n"
    "      --tolerance T         adaptive shading's error allowed, in steps of the 8-bit\n"
    "                            output, 0.01..255 (default 1)\n"
    "      --area-samples N      sample every area light on an N x N grid, 1..1024\n"
    "                            (default: each light's own samples from the file)\n"
    "      --refraction MODE     none (default: what lies behind glass is seen at the same\n"
    "                            pixel) or shift (seen where the refracted ray leaves a\n"
    "                            glass of the material's thickness)\n"
    "      --shadows MODE        scene (default: the lights the file marks cast shadows),\n"
    "                            none, or all (every light, area lights included)\n"
    "      --shadow-resolution N texels per side of a shadow map, a multiple of 32 up to\n"
    "                            8192 (default 1024; a point light has six maps)\n"
    "      --shadow-filter R     percentage-closer filter radius in texels, 0..16\n"
    "                            (default 1; 0: one hard tap)\n"
    "      --shadow-bias B       the depth bias and normal offset in texels, 0..64\n"
    "                            (default 1; 0: none)\n"
    "      --shadow-maps WHEN    keep (default: a frame after the first keeps the maps\n"
    "                            nothing changed for) or redraw (every map, every frame)\n"
    "      --kernel KIND         specialized (default: built for the scene's features,\n"
    "                            see glint info) or general (every feature compiled in)\n"
    "      --light-staging WHERE auto (default: local memory on GPUs, else global),\n"
    "                            global or local: where the vertex stage reads the\n"
    "                            lights (the same image either way)\n"
    "      --lanes N             auto (default: 16 on an AVX-512 CPU where the work\n"
    "                            is large, else 8), 8 or 16: the vertices or pixels\n"
    "                            a work-item lights at once (the same image)\n"
    "      --allow-outside-uris  let the glTF's buffer URIs name files outside its\n"
    "                            directory tree (absolute paths, ../, file:); refused\n"
    "                            by default\n"
    "      --device SEL          OpenCL device: \"P:D\" or part of \"platform / device\"\n"
    "                            (default: $GLINT_DEVICE, else the first CPU device)\n"
    "      --frames N            render one warm-up frame, then N timed frames,\n"
    "                            0..100000 (default 0: a single frame)\n"
    "      --json                print one line of JSON statistics on stdout\n"
    "      --exr-float           write 32-bit float EXR (default: half)\n"
    "  -v, --verbose             log more (program builds, device chosen)\n"
    "  -h, --help                print this text and exit\n"
    "\n" POST_OPTIONS_HELP;

/* The choices' names, in their enums' order. */
static const char *const interp_names[] = {"perspective", "linear"};    /* glint_interp */
static const char *const shading_names[] = {"gouraud", "phong", "adaptive"}; /* glint_shading */
static const char *const kernel_names[] = {"specialized", "general"};   /* glint_kernel */
static const char *const staging_names[] = {"auto", "global", "local"}; /* glint_light_staging */
static const char *const refraction_names[] = {"none", "shift"};        /* glint_refraction */
static const char *const shadows_names[] = {"scene", "none", "all"};    /* glint_shadows */
static const char *const shadow_maps_names[] = {"keep", "redraw"}; /* shadow_redraw */

/* What the command line asks for. */
typedef struct render_opts {
    const char *scene_path, *out_path, *device_opt;
    long width, height, frames, area_samples;
    glint_interp interp;
    glint_shading shading;
    glint_kernel kernel;
    glint_light_staging staging;
    uint32_t lanes; /* --lanes: 0 (auto), 8 or 16 */
    glint_refraction refraction;
    glint_shadows shadows;
    long shadow_res, shadow_filter, shadow_redraw;
    double shadow_bias, tolerance;
    cli_post post;
    int json, exr_float;
    out_format fmt;
} render_opts;

/* The options into *o; -1 when the render should go on, else the exit
 * status (help printed, or a usage error). */
static int parse_render_args(int argc, char **argv, render_opts *o)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'},
        {"width", required_argument, NULL, OPT_WIDTH},
        {"height", required_argument, NULL, OPT_HEIGHT},
        {"interp", required_argument, NULL, OPT_INTERP},
        {"shading", required_argument, NULL, OPT_SHADING},
        {"kernel", required_argument, NULL, OPT_KERNEL},
        {"light-staging", required_argument, NULL, OPT_LIGHT_STAGING},
        {"lanes", required_argument, NULL, OPT_LANES},
        {"area-samples", required_argument, NULL, OPT_AREA_SAMPLES},
        {"refraction", required_argument, NULL, OPT_REFRACTION},
        {"shadows", required_argument, NULL, OPT_SHADOWS},
        {"shadow-resolution", required_argument, NULL, OPT_SHADOW_RES},
        {"shadow-filter", required_argument, NULL, OPT_SHADOW_FILTER},
        {"shadow-bias", required_argument, NULL, OPT_SHADOW_BIAS},
        {"shadow-maps", required_argument, NULL, OPT_SHADOW_MAPS},
        {"tolerance", required_argument, NULL, OPT_TOLERANCE},
        POST_LONG_OPTIONS,
        {"device", required_argument, NULL, OPT_DEVICE},
        {"allow-outside-uris", no_argument, NULL, OPT_ALLOW_OUTSIDE_URIS},
        {"frames", required_argument, NULL, OPT_FRAMES},
        {"json", no_argument, NULL, OPT_JSON},
        {"exr-float", no_argument, NULL, OPT_EXR_FLOAT},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *cmd = "render";
    memset(o, 0, sizeof *o);
    o->width = 1920, o->height = 1080;
    o->interp = GLINT_INTERP_PERSPECTIVE;
    o->shading = GLINT_SHADING_GOURAUD;
    o->kernel = GLINT_KERNEL_SPECIALIZED;
    o->staging = GLINT_LIGHT_STAGING_AUTO;
    o->shadows = GLINT_SHADOWS_SCENE;
    o->shadow_filter = 1;
    o->shadow_bias = 1;
    o->tolerance = 1;
    cli_post_init(&o->post);

    opterr = 0;
    int i; /* a choice's index among its names */
    for (;;) {
        /* "-": positional arguments come back in order as option 1, so that
         * options may follow SCENE; after "--" the rest is positional. */
        int c = getopt_long(argc, argv, "-:o:vh", opts, NULL);
        if (c == -1) { /* the end, or "--": the rest is positional */
            for (; optind < argc; ++optind)
                if (take_positional(cmd, &o->scene_path, argv[optind]))
                    return EXIT_USAGE;
            break;
        }
        switch (c) {
        case 1:
            if (take_positional(cmd, &o->scene_path, optarg))
                return EXIT_USAGE;
            break;
        case 'o': o->out_path = optarg; break;
        case OPT_WIDTH:
            if (!parse_long(optarg, 1, GLINT_FRAME_MAX_SIDE, &o->width))
                return usage_error(cmd, "--width must be an integer in 1..%u, not '%s'",
                                   GLINT_FRAME_MAX_SIDE, optarg);
            break;
        case OPT_HEIGHT:
            if (!parse_long(optarg, 1, GLINT_FRAME_MAX_SIDE, &o->height))
                return usage_error(cmd, "--height must be an integer in 1..%u, not '%s'",
                                   GLINT_FRAME_MAX_SIDE, optarg);
            break;
        case OPT_INTERP:
            if ((i = name_index(optarg, interp_names, 2)) < 0)
                return usage_error(cmd, "--interp must be 'perspective' or 'linear', not '%s'",
                                   optarg);
            o->interp = (glint_interp)i;
            break;
        case OPT_SHADING:
            if ((i = name_index(optarg, shading_names, 3)) < 0)
                return usage_error(cmd,
                                   "--shading must be 'gouraud', 'phong' or 'adaptive', not '%s'",
                                   optarg);
            o->shading = (glint_shading)i;
            break;
        case OPT_KERNEL:
            if ((i = name_index(optarg, kernel_names, 2)) < 0)
                return usage_error(cmd, "--kernel must be 'specialized' or 'general', not '%s'",
                                   optarg);
            o->kernel = (glint_kernel)i;
            break;
        case OPT_LIGHT_STAGING:
            if ((i = name_index(optarg, staging_names, 3)) < 0)
                return usage_error(cmd,
                                   "--light-staging must be 'auto', 'global' or 'local', not '%s'",
                                   optarg);
            o->staging = (glint_light_staging)i;
            break;
        case OPT_LANES:
            if (!strcmp(optarg, "auto"))
                o->lanes = 0;
            else if (!strcmp(optarg, "8") || !strcmp(optarg, "16"))
                o->lanes = (uint32_t)atoi(optarg);
            else
                return usage_error(cmd, "--lanes must be 'auto', '8' or '16', not '%s'",
                                   optarg);
            break;
        case OPT_REFRACTION:
            if ((i = name_index(optarg, refraction_names, 2)) < 0)
                return usage_error(cmd, "--refraction must be 'none' or 'shift', not '%s'", optarg);
            o->refraction = (glint_refraction)i;
            break;
        case OPT_SHADOWS:
            if ((i = name_index(optarg, shadows_names, 3)) < 0)
                return usage_error(cmd, "--shadows must be 'scene', 'none' or 'all', not '%s'",
                                   optarg);
            o->shadows = (glint_shadows)i;
            break;
        case OPT_SHADOW_RES:
            if (!parse_long(optarg, 32, 8192, &o->shadow_res) || o->shadow_res % 32)
                return usage_error(cmd,
                                   "--shadow-resolution must be a multiple of 32 in 32..8192, "
                                   "not '%s'",
                                   optarg);
            break;
        case OPT_SHADOW_FILTER:
            if (!parse_long(optarg, 0, 16, &o->shadow_filter))
                return usage_error(cmd, "--shadow-filter must be an integer in 0..16, not '%s'",
                                   optarg);
            break;
        case OPT_SHADOW_BIAS:
            if (!parse_double(optarg, 0, 64, &o->shadow_bias))
                return usage_error(cmd, "--shadow-bias must be a number in 0..64, not '%s'",
                                   optarg);
            break;
        case OPT_SHADOW_MAPS:
            if ((i = name_index(optarg, shadow_maps_names, 2)) < 0)
                return usage_error(cmd, "--shadow-maps must be 'keep' or 'redraw', not '%s'",
                                   optarg);
            o->shadow_redraw = i;
            break;
        case OPT_TOLERANCE:
            if (!parse_double(optarg, 0.01, 255, &o->tolerance))
                return usage_error(cmd, "--tolerance must be a number in 0.01..255, not '%s'",
                                   optarg);
            break;
        case OPT_AREA_SAMPLES:
            if (!parse_long(optarg, 1, 1024, &o->area_samples))
                return usage_error(cmd, "--area-samples must be an integer in 1..1024, not '%s'",
                                   optarg);
            break;
        case OPT_DEVICE: o->device_opt = optarg; break;
        case OPT_FRAMES:
            if (!parse_long(optarg, 0, 100000, &o->frames))
                return usage_error(cmd, "--frames must be an integer in 0..100000, not '%s'",
                                   optarg);
            break;
        case OPT_JSON: o->json = 1; break;
        case OPT_EXR_FLOAT: o->exr_float = 1; break;
        case 'v': g_verbose++; break;
        case OPT_ALLOW_OUTSIDE_URIS: g_allow_outside_uris = 1; break;
        case 'h': fputs(usage_render, stdout); return finish_stdout(EXIT_OK);
        default: {
            int taken = post_option(cmd, c, optarg, &o->post);
            if (taken == 1)
                break;
            return taken ? EXIT_USAGE : option_error(cmd, c, opts, argv);
        }
        }
    }
    if (!o->scene_path)
        return usage_error(cmd, "missing SCENE");
    if (!o->out_path)
        return usage_error(cmd, "missing -o OUT (.png, .ppm or .exr)");
    if (!output_format(o->out_path, &o->fmt))
        return usage_error(cmd, "output '%s': unknown extension (use .png, .ppm or .exr)",
                           o->out_path);
    if (o->exr_float && o->fmt != OUT_EXR)
        cli_warning("--exr-float applies to .exr output only; ignored");
    if (o->post.given && o->fmt == OUT_EXR)
        cli_warning("the post stage options apply to .png and .ppm output only; ignored");
    return -1;
}

/* frames == 0: one render; frames == N: a warm-up render, then N timed.
 * st[i] gets render i's figures. 0 after reporting a failure. */
static int render_frames(cli_log *lg, glint_context *ctx, glint_scene *scene, glint_frame *frame,
                         const render_opts *o, glint_render_stats *st, size_t renders)
{
    for (size_t i = 0; i < renders; ++i) {
        glint_render_desc rd = GLINT_RENDER_DESC_INIT;
        rd.interp = o->interp;
        rd.shading = o->shading;
        rd.kernel = o->kernel;
        rd.light_staging = o->staging;
        rd.lanes = o->lanes;
        rd.encode = &o->post.d;
        rd.refraction = o->refraction;
        rd.shadows = o->shadows;
        rd.shadow_resolution = (uint32_t)o->shadow_res;
        rd.shadow_filter = o->shadow_filter ? (int32_t)o->shadow_filter : -1;
        rd.shadow_bias = o->shadow_bias > 0 ? (float)o->shadow_bias : -1.0f;
        rd.shadow_redraw = (uint32_t)o->shadow_redraw;
        rd.tolerance = (float)o->tolerance;
        unsigned mark = lg->errors;
        glint_result rc = glint_render(ctx, scene, &rd, frame);
        st[i].size = sizeof st[i];
        if (rc == GLINT_OK)
            rc = glint_frame_get_stats(frame, &st[i]);
        if (rc != GLINT_OK) {
            if (renders > 1)
                report_failure(lg, mark, rc, "rendering '%s' (frame %zu of %zu) failed",
                               o->scene_path, i + 1, renders);
            else
                report_failure(lg, mark, rc, "rendering '%s' failed", o->scene_path);
            return 0;
        }
    }
    return 1;
}

/* Reads back the image the output needs (timed: not part of frame_ms),
 * then writes it. 0 after reporting a failure. */
static int write_output(cli_log *lg, glint_context *ctx, glint_frame *frame, const render_opts *o,
                        double *readback_ms, double *write_ms)
{
    glint_image img = GLINT_IMAGE_INIT;
    glint_image_kind kind =
        o->fmt == OUT_EXR ? GLINT_IMAGE_KIND_RGB_LINEAR : GLINT_IMAGE_KIND_RGB8;
    uint32_t want_bpc = o->fmt == OUT_EXR ? 4 : 1;
    unsigned mark = lg->errors;
    double t0 = now_ms();
    glint_result rc = glint_frame_get_image(frame, kind, &img);
    *readback_ms = now_ms() - t0;
    if (rc != GLINT_OK) {
        report_failure(lg, mark, rc, "reading back the %s image failed",
                       o->fmt == OUT_EXR ? "linear" : "RGB8");
        return 0;
    }
    uint32_t n = o->fmt == OUT_EXR ? 1 : post_scale_of(&o->post); /* halftone: n x larger */
    if (!img.data || img.width != (uint32_t)o->width * n ||
        img.height != (uint32_t)o->height * n || img.channels != 3 ||
        img.bytes_per_channel != want_bpc) {
        cli_error("unexpected image from the library (%u x %u, %u channels, %u bytes each)",
                  img.width, img.height, img.channels, img.bytes_per_channel);
        return 0;
    }
    mark = lg->errors;
    t0 = now_ms();
    switch (o->fmt) {
    case OUT_PNG:
        rc = glint_png_write_compressed(ctx, o->out_path, img.width, img.height, img.data,
                                        o->post.png);
        break;
    case OUT_PPM: rc = glint_ppm_write(ctx, o->out_path, img.width, img.height, img.data); break;
    case OUT_EXR:
        rc = glint_exr_write(ctx, o->out_path, img.width, img.height, img.data,
                             o->exr_float ? GLINT_EXR_TYPE_FLOAT : GLINT_EXR_TYPE_HALF);
        break;
    }
    *write_ms = now_ms() - t0;
    if (rc != GLINT_OK) {
        report_failure(lg, mark, rc, "cannot write '%s'", o->out_path);
        return 0;
    }
    return 1;
}

/* The figures reported: of the timed frames (NAN without), the first one,
 * the build time of all. */
typedef struct render_figures {
    double load_ms, readback_ms, write_ms, build_ms;
    double median, min, max, mean;
    double vertex, setup, bin, raster, output, shade, shadow; /* medians */
    double evals_per_s; /* the lighting stage's rate */
} render_figures;

static void figures_of(const glint_render_stats *st, size_t renders, size_t timed, double *tmp,
                       render_figures *fg)
{
    const glint_render_stats *ts = renders > 1 ? &st[1] : NULL; /* st[0]: the warm-up */
    fg->build_ms = 0.0;
    for (size_t i = 0; i < renders; ++i)
        fg->build_ms += st[i].build_ms;
    fg->median = fg->min = fg->max = fg->mean = NAN;
    fg->vertex = fg->setup = fg->bin = fg->raster = fg->output = fg->shade = fg->shadow = NAN;
    fg->evals_per_s = NAN;
    if (!ts)
        return;
    fg->min = fg->max = ts[0].frame_ms;
    double sum = 0.0;
    for (size_t i = 0; i < timed; ++i) {
        fg->min = fg->min < ts[i].frame_ms ? fg->min : ts[i].frame_ms;
        fg->max = fg->max > ts[i].frame_ms ? fg->max : ts[i].frame_ms;
        sum += ts[i].frame_ms;
    }
    fg->mean = sum / (double)timed;
    fg->median = stats_median(ts, timed, offsetof(glint_render_stats, frame_ms), tmp);
    fg->vertex = stats_median(ts, timed, offsetof(glint_render_stats, vertex_ms), tmp);
    fg->setup = stats_median(ts, timed, offsetof(glint_render_stats, setup_ms), tmp);
    fg->bin = stats_median(ts, timed, offsetof(glint_render_stats, bin_ms), tmp);
    fg->raster = stats_median(ts, timed, offsetof(glint_render_stats, raster_ms), tmp);
    fg->output = stats_median(ts, timed, offsetof(glint_render_stats, output_ms), tmp);
    fg->shade = stats_median(ts, timed, offsetof(glint_render_stats, shade_ms), tmp);
    fg->shadow = stats_median(ts, timed, offsetof(glint_render_stats, shadow_ms), tmp);
    const glint_render_stats *last = &st[renders - 1];
    if (fg->vertex > 0.0)
        fg->evals_per_s = (double)last->vertex_light_evals / (fg->vertex * 1e-3);
}

/* part / whole, 0 where whole is 0 */
static double share(uint64_t part, uint64_t whole)
{
    return whole ? (double)part / (double)whole : 0.0;
}

static void report_json(const render_opts *o, glint_context *ctx, const glint_scene_info *info,
                        const glint_render_stats *st, size_t renders, const render_figures *fg)
{
    const glint_render_stats *last = &st[renders - 1];
    json_writer w;
    jw_begin(&w, stdout);
    jw_str(&w, "glint_version", glint_version_string());
    jw_str(&w, "device", glint_context_get_device_name(ctx));
    jw_str(&w, "driver", glint_context_get_driver_version(ctx));
    jw_str(&w, "scene", o->scene_path);
    jw_str(&w, "output", o->out_path);
    jw_uint(&w, "triangles", info->triangles);
    jw_uint(&w, "vertices", info->vertices);
    jw_uint(&w, "lights", info->lights);
    jw_uint(&w, "width", (unsigned long long)o->width);
    jw_uint(&w, "height", (unsigned long long)o->height);
    jw_uint(&w, "frames", (unsigned long long)o->frames);
    jw_str(&w, "interp", interp_names[o->interp]);
    jw_str(&w, "shading", shading_names[o->shading]);
    jw_str(&w, "kernel", kernel_names[o->kernel]);
    jw_str(&w, "light_staging", st[0].light_tiles ? "local" : "global");
    jw_uint(&w, "lanes", st[0].lanes);
    jw_str(&w, "refraction", refraction_names[o->refraction]);
    jw_str(&w, "shadows", shadows_names[o->shadows]);
    jw_uint(&w, "shadow_lights", last->shadow_lights);
    jw_uint(&w, "shadow_maps", last->shadow_maps);
    jw_uint(&w, "shadow_maps_drawn", last->shadow_maps_drawn);
    if (o->shading == GLINT_SHADING_ADAPTIVE) {
        jw_num(&w, "tolerance", o->tolerance);
        jw_num(&w, "adaptive_ms", last->adaptive_ms);
        jw_uint(&w, "adaptive_triangles", last->adaptive_triangles);
        jw_uint(&w, "adaptive_pixel_triangles", last->adaptive_pixel_triangles);
        jw_num(&w, "adaptive_triangle_share",
               share(last->adaptive_pixel_triangles, last->adaptive_triangles));
        jw_uint(&w, "adaptive_pixels", last->adaptive_pixels);
        jw_uint(&w, "adaptive_pixel_pixels", last->adaptive_pixel_pixels);
        jw_num(&w, "adaptive_pixel_share", share(last->adaptive_pixel_pixels, last->adaptive_pixels));
    }
    jw_post(&w, &o->post);
    jw_num(&w, "load_ms", fg->load_ms);
    jw_num(&w, "upload_ms", st[0].upload_ms);
    jw_num(&w, "first_frame_ms", st[0].frame_ms);
    jw_num(&w, "frame_ms_median", fg->median);
    jw_num(&w, "frame_ms_min", fg->min);
    jw_num(&w, "frame_ms_max", fg->max);
    jw_num(&w, "frame_ms_mean", fg->mean);
    jw_num(&w, "readback_ms", fg->readback_ms);
    jw_num(&w, "write_ms", fg->write_ms);
    jw_num(&w, "build_ms", fg->build_ms);
    jw_num(&w, "vertex_ms", fg->vertex);
    jw_num(&w, "setup_ms", fg->setup);
    jw_num(&w, "bin_ms", fg->bin);
    jw_num(&w, "raster_ms", fg->raster);
    jw_num(&w, "shade_ms", fg->shade);
    jw_num(&w, "shadow_ms", fg->shadow);
    jw_num(&w, "output_ms", fg->output);
    jw_uint(&w, "vertex_light_evals", (unsigned long long)last->vertex_light_evals);
    jw_uint(&w, "device_bytes", (unsigned long long)last->device_bytes);
    if (isfinite(fg->evals_per_s))
        jw_num(&w, "vertex_light_evals_per_s", fg->evals_per_s);
    else
        jw_null(&w, "vertex_light_evals_per_s");
    jw_end(&w);
}

static void report_text(const render_opts *o, const glint_scene_info *info,
                        const glint_render_stats *st, size_t renders, const render_figures *fg)
{
    const glint_render_stats *last = &st[renders - 1];
    const int timed = renders > 1;
    if (timed)
        fprintf(stderr, "glint: %ld timed frames: median %.3f ms, min %.3f ms, max %.3f ms\n",
                o->frames, fg->median, fg->min, fg->max);
    fprintf(stderr, "rendered %ld x %ld, %u triangles, %u lights in %.3f ms -> %s\n", o->width,
            o->height, info->triangles, info->lights, timed ? fg->median : st[0].frame_ms,
            o->out_path);
    if (g_verbose)
        fprintf(stderr,
                "glint: info: load %.3f ms, upload %.3f ms, build %.3f ms, readback %.3f ms, "
                "write %.3f ms; last frame: vertex %.3f, setup %.3f, bin %.3f, raster %.3f, "
                "output %.3f ms; device memory %.1f MiB\n",
                fg->load_ms, st[0].upload_ms, fg->build_ms, fg->readback_ms, fg->write_ms,
                last->vertex_ms, last->setup_ms, last->bin_ms, last->raster_ms, last->output_ms,
                last->device_bytes / 1048576.0);
}

int cmd_render(int argc, char **argv)
{
    render_opts o;
    int parsed = parse_render_args(argc, argv, &o);
    if (parsed >= 0)
        return parsed;
    const char *device = device_selector(o.device_opt);
    int status = EXIT_FAIL;
    cli_log lg = {0};
    glint_context *ctx = NULL;
    glint_scene *scene = NULL;
    glint_frame *frame = NULL;
    glint_render_stats *st = NULL;
    double *tmp = NULL;
    glint_result rc;
    unsigned mark;
    render_figures fg = {0};

    if (!open_scene(&lg, device, o.scene_path, &ctx, &scene, &fg.load_ms))
        goto done;
    mark = lg.errors;
    if (o.area_samples &&
        (rc = glint_scene_set_area_samples(scene, (uint32_t)o.area_samples)) != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot set %ld x %ld area light samples", o.area_samples,
                       o.area_samples);
        goto done;
    }
    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    mark = lg.errors;
    rc = glint_scene_get_info(scene, &info);
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot query scene '%s'", o.scene_path);
        goto done;
    }
    glint_frame_desc fd = GLINT_FRAME_DESC_INIT;
    fd.width = (uint32_t)o.width;
    fd.height = (uint32_t)o.height;
    mark = lg.errors;
    rc = glint_frame_create(ctx, &fd, &frame);
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot create a %ld x %ld frame", o.width, o.height);
        goto done;
    }
    const size_t renders = o.frames > 0 ? (size_t)o.frames + 1 : 1, timed = (size_t)o.frames;
    st = calloc(renders, sizeof *st);
    tmp = calloc(timed > 0 ? timed : 1, sizeof *tmp);
    if (!st || !tmp) {
        cli_error("out of memory");
        goto done;
    }
    if (!render_frames(&lg, ctx, scene, frame, &o, st, renders) ||
        !write_output(&lg, ctx, frame, &o, &fg.readback_ms, &fg.write_ms))
        goto done;
    figures_of(st, renders, timed, tmp, &fg);
    if (o.json)
        report_json(&o, ctx, &info, st, renders, &fg);
    else
        report_text(&o, &info, st, renders, &fg);
    status = EXIT_OK;
done:
    glint_frame_destroy(frame);
    glint_scene_destroy(scene);
    glint_context_destroy(ctx);
    free(tmp);
    free(st);
    return finish_stdout(status);
}
