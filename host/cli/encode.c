/* encode.c: glint encode IN.exr -o OUT: the post stage on an EXR image. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char usage_encode[] =
    "usage: glint encode IN.exr -o OUT.png|OUT.ppm [options]\n"
    "\n"
    "Reads a linear RGB OpenEXR image and runs glint render's post stage on it,\n"
    "on the OpenCL device, to an 8-bit PNG or PPM (halftone: n times larger).\n"
    "\n"
    "options:\n"
    "  -o, --output FILE         output file, .png or .ppm\n"
    "      --device SEL          OpenCL device (default: $GLINT_DEVICE, else the first CPU)\n"
    "      --json                print one line of JSON (sizes, settings, times) on stdout\n"
    "  -v, --verbose             log more\n"
    "  -h, --help                print this text and exit\n"
    "\n" POST_OPTIONS_HELP;


/* ------------------------------------------------------------------ encode */

int cmd_encode(int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'},
        POST_LONG_OPTIONS,
        {"device", required_argument, NULL, OPT_DEVICE},
        {"json", no_argument, NULL, OPT_JSON},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *cmd = "encode";
    const char *in_path = NULL, *out_path = NULL, *device_opt = NULL;
    cli_post post;
    memset(&post, 0, sizeof post);
    post.d.size = sizeof post.d;
    int json = 0;

    opterr = 0;
    for (;;) {
        int c = getopt_long(argc, argv, "-:o:vh", opts, NULL);
        if (c == -1) { /* the end, or "--": the rest is positional */
            for (; optind < argc; ++optind)
                if (take_positional(cmd, &in_path, argv[optind]))
                    return EXIT_USAGE;
            break;
        }
        switch (c) {
        case 1:
            if (take_positional(cmd, &in_path, optarg))
                return EXIT_USAGE;
            break;
        case 'o': out_path = optarg; break;
        case OPT_DEVICE: device_opt = optarg; break;
        case OPT_JSON: json = 1; break;
        case 'v': g_verbose++; break;
        case 'h': fputs(usage_encode, stdout); return finish_stdout(EXIT_OK);
        default: {
            int taken = post_option(cmd, c, optarg, &post);
            if (taken == 1)
                break;
            return taken ? EXIT_USAGE : option_error(cmd, c, opts, argv);
        }
        }
    }
    if (!in_path)
        return usage_error(cmd, "missing IN.exr");
    if (!out_path)
        return usage_error(cmd, "missing -o OUT (.png or .ppm)");
    out_format fmt;
    if (!output_format(out_path, &fmt) || fmt == OUT_EXR)
        return usage_error(cmd, "output '%s': unknown extension (use .png or .ppm)", out_path);

    int status = EXIT_FAIL;
    cli_log lg = {0};
    glint_context *ctx = NULL;
    float *rgb = NULL;
    uint8_t *out = NULL;
    glint_context_desc cd;
    const char *device = device_selector(device_opt);
    cli_context_desc(&cd, &lg, device);
    unsigned mark = lg.errors;
    glint_result rc = glint_context_create(&cd, &ctx);
    if (rc != GLINT_OK) {
        if (device && *device)
            report_failure(&lg, mark, rc, "cannot open OpenCL device '%s'", device);
        else
            report_failure(&lg, mark, rc, "cannot open an OpenCL device");
        goto done;
    }
    uint32_t w = 0, h = 0, ow = 0, oh = 0;
    mark = lg.errors;
    double t0 = now_ms();
    rc = glint_exr_read(ctx, in_path, &w, &h, &rgb);
    double read_ms = now_ms() - t0;
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot read '%s'", in_path);
        goto done;
    }
    mark = lg.errors;
    t0 = now_ms();
    rc = glint_image_encode(ctx, &post.d, w, h, rgb, &out, &ow, &oh);
    double encode_ms = now_ms() - t0; /* upload, tables, the device stage, readback */
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "encoding '%s' failed", in_path);
        goto done;
    }
    mark = lg.errors;
    t0 = now_ms();
    rc = fmt == OUT_PNG ? glint_png_write_compressed(ctx, out_path, ow, oh, out, post.png)
                        : glint_ppm_write(ctx, out_path, ow, oh, out);
    double write_ms = now_ms() - t0;
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot write '%s'", out_path);
        goto done;
    }
    if (json) {
        json_writer jw;
        jw_begin(&jw, stdout);
        jw_str(&jw, "glint_version", glint_version_string());
        jw_str(&jw, "device", glint_context_get_device_name(ctx));
        jw_str(&jw, "input", in_path);
        jw_str(&jw, "output", out_path);
        jw_uint(&jw, "width", w);
        jw_uint(&jw, "height", h);
        jw_uint(&jw, "out_width", ow);
        jw_uint(&jw, "out_height", oh);
        jw_post(&jw, &post);
        jw_num(&jw, "read_ms", read_ms);
        jw_num(&jw, "encode_ms", encode_ms);
        jw_num(&jw, "write_ms", write_ms);
        jw_end(&jw);
    } else {
        uint32_t bits = post.d.bits ? post.d.bits : 8;
        fprintf(stderr, "encoded %u x %u -> %u x %u (%s, %u bit%s%s) in %.3f ms -> %s\n", w, h,
                ow, oh, dither_names[post.d.dither], bits, bits > 1 ? "s" : "",
                post.d.grey ? ", grey" : "", encode_ms, out_path);
    }
    status = EXIT_OK;

done:
    if (ctx) {
        glint_free(ctx, rgb);
        glint_free(ctx, out);
    }
    glint_context_destroy(ctx);
    return finish_stdout(status);
}
