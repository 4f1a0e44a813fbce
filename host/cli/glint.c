/*
 * glint.c: the glint command-line tool: main and the small commands. Uses
 * only the public API (glint.h); the shared parts are cli.c, the commands
 * render.c, encode.c and info.c.
 *
 *   glint render SCENE -o OUT.png|OUT.ppm|OUT.exr [options]
 *   glint encode IN.exr -o OUT.png|OUT.ppm [options]
 *   glint info SCENE [--json]
 *   glint devices
 *   glint bench [ARGS]   (runs glint-bench, built beside this program by make bench)
 *   glint --help | --version
 *
 * Messages go to stderr ("glint: error: ...", "glint: warning: ..."); results
 * (JSON, info, device lists) go to stdout. Exit status: 0 success, 1 failure,
 * 2 usage error.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static const char usage_main[] =
    "usage: glint [-v] COMMAND [ARGS]\n"
    "\n"
    "glint renders glTF scenes with the classic illumination model on OpenCL.\n"
    "\n"
    "commands:\n"
    "  render SCENE -o OUT   render a scene to OUT.png, OUT.ppm or OUT.exr\n"
    "  encode IN.exr -o OUT  run the post stage (gamma, dithering, halftoning) on an\n"
    "                        HDR image, to OUT.png or OUT.ppm\n"
    "  info SCENE            print the scene's counts, bounds and features\n"
    "  devices               list the OpenCL devices\n"
    "  bench [ARGS]          run the benchmark (glint-bench, built by make bench)\n"
    "  help [COMMAND]        print this text or a command's help\n"
    "\n"
    "options:\n"
    "  -h, --help            print this text and exit\n"
    "      --version         print the version and exit\n"
    "  -v, --verbose         log more (program builds, device chosen); twice for debug\n"
    "\n"
    "environment:\n"
    "  GLINT_DEVICE          device selector used when --device is not given\n"
    "\n"
    "Run 'glint COMMAND --help' for a command's options.\n";

/* The post stage's options, shared by render and encode. */


/* ------------------------------------------------------------------ bench */

/* glint bench ARGS: the benchmark is its own program (bench/glint_bench.c,
 * which links the library's internals and the tests' float64 reference),
 * built by make bench as glint-bench beside this binary; run it in place. */
static int cmd_bench(char **argv)
{
    static const char name[] = "glint-bench";
    char path[4096];
    ssize_t n = readlink("/proc/self/exe", path, sizeof path - sizeof name);
    if (n > 0)
        path[n] = '\0';
    char *slash = n > 0 ? strrchr(path, '/') : NULL;
    if (!slash) {
        cli_error("cannot find the folder of this program (where %s is)", name);
        return EXIT_FAIL;
    }
    memcpy(slash + 1, name, sizeof name);
    argv[0] = path;
    execv(path, argv);
    cli_error("cannot run '%s': %s (build it with 'make bench' or 'make build/%s')", path,
              strerror(errno), name);
    return EXIT_FAIL;
}

/* ------------------------------------------------------------------ main */

static int cmd_version(void)
{
    printf("glint %s\n", glint_version_string());
    if (glint_version_number() != GLINT_VERSION_NUMBER)
        cli_warning("library version %d differs from the header's %d", glint_version_number(),
                    GLINT_VERSION_NUMBER);
    return finish_stdout(EXIT_OK);
}

static int is_verbose_flag(const char *a)
{
    if (strcmp(a, "--verbose") == 0)
        return 1;
    if (a[0] != '-' || a[1] != 'v')
        return 0;
    int n = 0;
    for (const char *p = a + 1; *p; ++p, ++n)
        if (*p != 'v')
            return 0;
    return n;
}

int main(int argc, char **argv)
{
    int i = 1;
    for (; i < argc; ++i) {
        const char *a = argv[i];
        if (a[0] != '-' || a[1] == '\0')
            break;
        if (strcmp(a, "--") == 0) {
            ++i;
            break;
        }
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage_main, stdout);
            return finish_stdout(EXIT_OK);
        }
        if (strcmp(a, "--version") == 0)
            return cmd_version();
        int v = is_verbose_flag(a);
        if (v) {
            g_verbose += v;
            continue;
        }
        return usage_error(NULL, "unknown option '%s'", a);
    }
    if (i >= argc) {
        fputs(usage_main, stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[i];
    int sub_argc = argc - i;
    char **sub_argv = argv + i;
    if (strcmp(cmd, "render") == 0)
        return cmd_render(sub_argc, sub_argv);
    if (strcmp(cmd, "encode") == 0)
        return cmd_encode(sub_argc, sub_argv);
    if (strcmp(cmd, "info") == 0)
        return cmd_info(sub_argc, sub_argv);
    if (strcmp(cmd, "devices") == 0)
        return cmd_devices(sub_argc, sub_argv);
    if (strcmp(cmd, "bench") == 0)
        return cmd_bench(sub_argv);
    if (strcmp(cmd, "version") == 0)
        return cmd_version();
    if (strcmp(cmd, "help") == 0) {
        const char *topic = i + 1 < argc ? argv[i + 1] : NULL;
        const char *text = !topic                        ? usage_main
                           : strcmp(topic, "render") == 0  ? usage_render
                           : strcmp(topic, "encode") == 0  ? usage_encode
                           : strcmp(topic, "info") == 0    ? usage_info
                           : strcmp(topic, "devices") == 0 ? usage_devices
                                                           : NULL;
        if (!text)
            return usage_error(NULL, "no help for unknown command '%s'", topic);
        fputs(text, stdout);
        return finish_stdout(EXIT_OK);
    }
    return usage_error(NULL, "unknown command '%s'", cmd);
}

