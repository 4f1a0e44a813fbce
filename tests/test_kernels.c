/* test_kernels.c: every kind of kernel program compiles on the device with
 * an empty build log: no warning, no note. A warning is code the compiler
 * had to guess about (an int16 returned without AVX-512 changes the ABI,
 * a pragma it could not honour), and glint only shows build logs at debug
 * level, so this is where one is caught. PoCL's kernel cache is off in
 * this binary (set before OpenCL starts), so every build is a real
 * compile: a cached binary would come back with an empty log. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

/* Builds kind's program with f's options on the context's device, from the
 * sources host/program.c passes, and fails with the log when the build
 * fails or logs anything. */
static void build_clean(test_env *e, const char *what, glint_program_kind kind,
                        const glint_kernel_features *f)
{
    char options[1024];
    assert_true(glint__program_kind_options(kind, f, options, sizeof options) <
                (int)sizeof options);
    const char *src[GLINT_PROGRAM_MAX_FILES];
    cl_uint n = 0;
    assert_int_equal(glint__program_source(kind, src, &n), GLINT_OK);
    cl_int err = CL_SUCCESS;
    cl_program p = clCreateProgramWithSource(e->ctx->cl, n, src, NULL, &err);
    assert_int_equal(err, CL_SUCCESS);
    err = clBuildProgram(p, 1, &e->ctx->device, options, NULL, NULL);
    char *log = glint__build_log(e->ctx, p); /* NULL: empty */
    clReleaseProgram(p);
    /* PoCL's log of a clean build is empty or whitespace */
    bool clean = true;
    for (size_t i = 0; log && log[i]; ++i)
        clean = clean && (log[i] == ' ' || log[i] == '\n' || log[i] == '\r' || log[i] == '\t');
    if (err != CL_SUCCESS || !clean)
        fail_msg("%s %s (%s): build %d, log:\n%s", glint__program_kind_name(kind), what, options,
                 (int)err, log ? log : "");
    printf("  %-8s %-44s clean\n", glint__program_kind_name(kind), what);
    glint__free(e->ctx, log);
}

static void test_programs_build_clean(void **state)
{
    test_env *e = *state;
    const glint_kernel_features general = {.general = true};
    glint_kernel_features f = general;
    build_clean(e, "general, Gouraud", GLINT_PROGRAM_VERTEX, &f);
    build_clean(e, "general, two-sided", GLINT_PROGRAM_RASTER, &f);
    f = general, f.light_tiles = true;
    build_clean(e, "general, lights in local memory", GLINT_PROGRAM_VERTEX, &f);
    f = general, f.per_pixel = true, f.phong = true, f.infinite_viewer = true;
    build_clean(e, "per-pixel: transform only", GLINT_PROGRAM_VERTEX, &f);
    build_clean(e, "per-pixel: visibility buffer", GLINT_PROGRAM_RASTER, &f);
    build_clean(e, "general, Phong, infinite viewer", GLINT_PROGRAM_SHADE, &f);
    f.transparent = f.refract = f.frost = true;
    build_clean(e, "per-pixel glass: shift, frost", GLINT_PROGRAM_RASTER_LIT, &f);
    f = general, f.transparent = f.frost = true;
    build_clean(e, "glass, frosted", GLINT_PROGRAM_RASTER, &f);
    f = general, f.shadows = true;
    build_clean(e, "per-pixel, shadows", GLINT_PROGRAM_SHADE, &f);
    f.shadow_vis = true;
    build_clean(e, "Gouraud, shadows: the triangle plane", GLINT_PROGRAM_RASTER, &f);
    f.transparent = true;
    build_clean(e, "Gouraud glass, shadows", GLINT_PROGRAM_RASTER_LIT, &f);
    f = general, f.adaptive = true;
    build_clean(e, "adaptive: the estimator and the pixel pass", GLINT_PROGRAM_SHADE, &f);
    build_clean(e, "adaptive: the triangle plane, seen triangles", GLINT_PROGRAM_RASTER, &f);
    f.shadows = f.shadow_vis = f.transparent = true;
    build_clean(e, "adaptive glass, shadows", GLINT_PROGRAM_SHADE, &f);
    build_clean(e, "adaptive glass, shadows", GLINT_PROGRAM_RASTER_LIT, &f);
    f = (glint_kernel_features){.depth_only = true, .transparent = true};
    build_clean(e, "shadow maps: depth only", GLINT_PROGRAM_RASTER, &f);
    f = general, f.no_cull = true, f.coverage = true;
    build_clean(e, "general, no skipping (tests)", GLINT_PROGRAM_VERTEX, &f);
    build_clean(e, "coverage (tests)", GLINT_PROGRAM_RASTER, &f);
    f = (glint_kernel_features){.diffuse = true}; /* the smallest programs */
    build_clean(e, "diffuse only, no light kinds", GLINT_PROGRAM_VERTEX, &f);
    build_clean(e, "one-sided", GLINT_PROGRAM_RASTER, &f);
    f.no_clip = true;
    build_clean(e, "one-sided, no clip path", GLINT_PROGRAM_RASTER, &f);
    f = general, f.transparent = f.shadows = f.shadow_vis = f.no_clip = true;
    build_clean(e, "Gouraud glass, shadows, no clip path", GLINT_PROGRAM_RASTER_LIT, &f);
    build_clean(e, "every method", GLINT_PROGRAM_DITHER, &f);
    f.dither_mask = 1u << GLINT_PM_FS; /* what a render builds: its method alone */
    build_clean(e, "Floyd-Steinberg alone", GLINT_PROGRAM_DITHER, &f);
}

int main(int argc, char **argv)
{
    setenv("POCL_KERNEL_CACHE", "0", 1); /* before OpenCL starts: real compiles */
    setenv("GLINT_CACHE_DIR", "off", 1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_programs_build_clean),
    };
    return test_main(argc, argv, "kernels", tests, test_env_setup, test_env_teardown);
}
