/* info.c: glint info SCENE (what a scene holds and the kernels it gets)
 * and glint devices. */
#define _POSIX_C_SOURCE 200809L

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char usage_info[] =
    "usage: glint info SCENE [options]\n"
    "\n"
    "Loads SCENE and prints its counts, world-space bounds and model features.\n"
    "\n"
    "options:\n"
    "      --json                print one line of JSON on stdout\n"
    "      --allow-outside-uris  let the glTF's buffer URIs name files outside its\n"
    "                            directory tree (absolute paths, ../, file:); refused\n"
    "                            by default\n"
    "      --device SEL          OpenCL device (default: $GLINT_DEVICE, else the first CPU)\n"
    "  -v, --verbose             log more\n"
    "  -h, --help                print this text and exit\n";

const char usage_devices[] =
    "usage: glint devices\n"
    "\n"
    "Lists the OpenCL devices, one per line: \"P:D  name  [CPU|GPU|other]\".\n"
    "P:D can be given to --device or GLINT_DEVICE.\n"
    "\n"
    "options:\n"
    "  -h, --help                print this text and exit\n";

/* ------------------------------------------------------------------ parsing */


/* ------------------------------------------------------------------ info */

int cmd_info(int argc, char **argv)
{
    static const struct option opts[] = {
        {"json", no_argument, NULL, OPT_JSON},
        {"device", required_argument, NULL, OPT_DEVICE},
        {"allow-outside-uris", no_argument, NULL, OPT_ALLOW_OUTSIDE_URIS},
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *cmd = "info";
    const char *scene_path = NULL, *device_opt = NULL;
    int json = 0;

    opterr = 0;
    for (;;) {
        /* "-": positional arguments come back in order as option 1, so that
         * options may follow SCENE; after "--" the rest is positional. */
        int c = getopt_long(argc, argv, "-:vh", opts, NULL);
        if (c == -1) { /* the end, or "--": the rest is positional */
            for (; optind < argc; ++optind)
                if (take_positional(cmd, &scene_path, argv[optind]))
                    return EXIT_USAGE;
            break;
        }
        switch (c) {
        case 1:
            if (take_positional(cmd, &scene_path, optarg))
                return EXIT_USAGE;
            break;
        case OPT_JSON: json = 1; break;
        case OPT_DEVICE: device_opt = optarg; break;
        case 'v': g_verbose++; break;
        case OPT_ALLOW_OUTSIDE_URIS: g_allow_outside_uris = 1; break;
        case 'h': fputs(usage_info, stdout); return finish_stdout(EXIT_OK);
        default: return option_error(cmd, c, opts, argv);
        }
    }
    if (!scene_path)
        return usage_error(cmd, "missing SCENE");

    int status = EXIT_FAIL;
    cli_log lg = {0};
    glint_context *ctx = NULL;
    glint_scene *scene = NULL;
    double load_ms = 0.0;
    if (!open_scene(&lg, device_selector(device_opt), scene_path, &ctx, &scene, &load_ms))
        goto done;

    glint_scene_info info = GLINT_SCENE_INFO_INIT;
    unsigned mark = lg.errors;
    glint_result rc = glint_scene_get_info(scene, &info);
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot query scene '%s'", scene_path);
        goto done;
    }

    /* the specialization glint render would build (default options) */
    char kopt[512];
    rc = glint_scene_get_kernel_options(scene, NULL, kopt, sizeof kopt);
    if (rc != GLINT_OK) {
        report_failure(&lg, mark, rc, "cannot list the kernel options of '%s'", scene_path);
        goto done;
    }
    char buf[32];
    if (json) {
        json_writer w;
        jw_begin(&w, stdout);
        jw_str(&w, "glint_version", glint_version_string());
        jw_str(&w, "device", glint_context_get_device_name(ctx));
        jw_str(&w, "scene", scene_path);
        jw_str(&w, "kernel_options", kopt);
        jw_num(&w, "load_ms", load_ms);
        jw_uint(&w, "triangles", info.triangles);
        jw_uint(&w, "vertices", info.vertices);
        jw_uint(&w, "lights", info.lights);
        jw_uint(&w, "punctual_lights", info.punctual_lights);
        jw_uint(&w, "area_lights", info.area_lights);
        jw_uint(&w, "materials", info.materials);
        jw_uint(&w, "transmissive_materials", info.transmissive_materials);
        jw_vec3(&w, "bounds_min", info.bounds_min);
        jw_vec3(&w, "bounds_max", info.bounds_max);
        jw_uint(&w, "features_mask", info.features);
        jw_key(&w, "features");
        fputc('[', stdout);
        int n = 0;
        for (unsigned b = 0; b < 32; ++b) {
            uint32_t bit = UINT32_C(1) << b;
            if (!(info.features & bit))
                continue;
            if (n++)
                fputc(',', stdout);
            json_string(stdout, feature_label(bit, buf));
        }
        fputc(']', stdout);
        jw_end(&w);
    } else {
        printf("scene:        %s\n", scene_path);
        printf("triangles:    %u\n", info.triangles);
        printf("vertices:     %u\n", info.vertices);
        printf("lights:       %u (punctual %u, area %u)\n", info.lights, info.punctual_lights,
               info.area_lights);
        printf("materials:    %u (transmissive %u)\n", info.materials,
               info.transmissive_materials);
        printf("bounds:       [%g %g %g] .. [%g %g %g]\n", info.bounds_min[0],
               info.bounds_min[1], info.bounds_min[2], info.bounds_max[0], info.bounds_max[1],
               info.bounds_max[2]);
        printf("features:    ");
        int n = 0;
        for (unsigned b = 0; b < 32; ++b) {
            uint32_t bit = UINT32_C(1) << b;
            if (info.features & bit) {
                printf(" %s", feature_label(bit, buf));
                ++n;
            }
        }
        printf("%s\n", n ? "" : " (none)");
        /* "-DGLINT_HAS_SPOT_WARN=1" -> "spot-warn" in the compiled or the left-out list;
         * the light loops (GLINT_CLASSES, a bit per GLINT_LIGHT_CLASS_KEY, and
         * GLINT_CLASS_OTHER) on a line of their own */
        static const char *const kinds[] = {"directional", "point", "smooth-spot", "warn-spot"};
        static const char *const rules[] = {"", "/inverse-square", "/range", "/empirical"};
        char on[512] = "", off[512] = "", loops[400] = "";
        for (const char *t = strstr(kopt, "-DGLINT_"); t; t = strstr(t + 1, "-DGLINT_")) {
            const char *name = t + 8, *eq = strchr(name, '=');
            if (!eq)
                break;
            if (!strncmp(name, "CLASS", 5)) {
                const unsigned long c = strtoul(eq + 1, NULL, 0);
                size_t used = strlen(loops);
                if (!strncmp(name, "CLASS_OTHER", 11)) {
                    if (c)
                        snprintf(loops + used, sizeof loops - used, " general (each light's kind)");
                } else {
                    for (int k = 0; k < 16; ++k)
                        if (c >> k & 1) {
                            snprintf(loops + used, sizeof loops - used, " %s%s",
                                     kinds[(k >> 2) & 3], rules[k & 3]);
                            used = strlen(loops);
                        }
                }
                continue;
            }
            if (!strncmp(name, "HAS_", 4))
                name += 4;
            char label[40];
            size_t len = (size_t)(eq - name) < sizeof label - 1 ? (size_t)(eq - name) : sizeof label - 1;
            for (size_t i = 0; i < len; ++i)
                label[i] = name[i] == '_' ? '-' : (char)tolower((unsigned char)name[i]);
            label[len] = 0;
            char *list = eq[1] == '1' ? on : off;
            size_t used = strlen(list);
            snprintf(list + used, sizeof on - used, " %s", label);
        }
        printf("kernel:       compiled in:%s\n", on[0] ? on : " (nothing)");
        printf("              left out:%s\n", off[0] ? off : " (nothing)");
        printf("              light loops:%s\n", loops);
        printf("              (%s)\n", kopt);
        if (info.transmissive_materials)
            printf("transparency: exact layers, depth-peeled per tile (lit per vertex, or per "
                   "pixel with --shading phong; --refraction shift for the path shift; frosted "
                   "glass blurs what is behind it)\n");
        if (info.features & GLINT_FEATURE_SHADOWS)
            printf("shadows:      a shadow map per casting light (a cube for a point light), "
                   "tested per pixel; --shadows none|scene|all\n");
    }
    status = EXIT_OK;

done:
    glint_scene_destroy(scene);
    glint_context_destroy(ctx);
    return finish_stdout(status);
}

/* ------------------------------------------------------------------ devices */

int cmd_devices(int argc, char **argv)
{
    static const struct option opts[] = {
        {"verbose", no_argument, NULL, 'v'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *cmd = "devices";
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":vh", opts, NULL)) != -1) {
        switch (c) {
        case 'v': g_verbose++; break;
        case 'h': fputs(usage_devices, stdout); return finish_stdout(EXIT_OK);
        default: return option_error(cmd, c, opts, argv);
        }
    }
    if (optind < argc)
        return usage_error(cmd, "unexpected argument '%s'", argv[optind]);

    uint32_t count = 0;
    glint_result rc = glint_device_list(NULL, 0, &count);
    if (rc != GLINT_OK) {
        report_failure(NULL, 0, rc, "cannot list OpenCL devices");
        return EXIT_FAIL;
    }
    if (count == 0) {
        cli_error("no OpenCL devices found");
        return EXIT_FAIL;
    }
    glint_device_info *devs = calloc(count, sizeof *devs);
    if (!devs) {
        cli_error("out of memory");
        return EXIT_FAIL;
    }
    devs[0].size = sizeof *devs;
    uint32_t cap = count;
    rc = glint_device_list(devs, cap, &count);
    if (rc != GLINT_OK) {
        report_failure(NULL, 0, rc, "cannot list OpenCL devices");
        free(devs);
        return EXIT_FAIL;
    }
    uint32_t n = count < cap ? count : cap;
    for (uint32_t i = 0; i < n; ++i) {
        const glint_device_info *d = &devs[i];
        printf("%u:%u  %.*s  [%s]\n", (unsigned)d->platform_index, (unsigned)d->device_index,
               (int)sizeof d->name, d->name,
               d->is_cpu ? "CPU" : d->is_gpu ? "GPU" : "other");
    }
    free(devs);
    return finish_stdout(EXIT_OK);
}
