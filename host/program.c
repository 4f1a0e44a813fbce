/* program.c: the kernel program. The embedded source is specialized to the
 * features a scene uses by -D options assembled here, in one place; built
 * programs are cached in the context by their options (the source and the
 * device are fixed per context), and PoCL persists binaries in its own
 * kernel cache across processes. Every build logs its options. */
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "kernels_embed.h" /* glint_kernel_source: the kernels/ files, generated */

int glint__program_options(const glint_kernel_features *f, char *buf, size_t n)
{
    const bool g = f->general;
    return snprintf(buf, n,
             "-cl-std=CL1.2 -DGLINT_HAS_DIRECTIONAL=%d -DGLINT_HAS_POSITIONAL=%d "
             "-DGLINT_HAS_SPOT_SMOOTH=%d -DGLINT_HAS_SPOT_WARN=%d -DGLINT_HAS_RANGE=%d "
             "-DGLINT_HAS_EMPIRICAL=%d -DGLINT_HAS_DIFFUSE=%d -DGLINT_HAS_SPECULAR=%d "
             "-DGLINT_HAS_FRESNEL=%d -DGLINT_TWO_SIDED=%d -DGLINT_PHONG=%d "
             "-DGLINT_INFINITE_VIEWER=%d -DGLINT_CULL=%d -DGLINT_PER_PIXEL=%d -DGLINT_COVERAGE=%d "
             "-DGLINT_LIGHT_TILES=%d",
             g || f->directional, g || f->positional, g || f->spot_smooth, g || f->spot_warn,
             g || f->range, g || f->empirical, g || f->diffuse, g || f->specular, g || f->fresnel,
             g || f->two_sided, f->phong, f->infinite_viewer, !f->no_cull, f->per_pixel,
             f->coverage, f->light_tiles);
}

/* The error diffusion kernels of the post stage, by GLINT_PM_* (dither.cl). */
static const char *const diffuse_names[GLINT_PM_ATKINSON + 1] = {
    NULL, "fs", "jjn", "stucki", "sierra", "atkinson"};

static void release(glint_program *p)
{
    cl_kernel *ks[] = {&p->k_vertex,     &p->k_setup,      &p->k_chunks,     &p->k_raster,
                       &p->k_shade,      &p->k_encode,     &p->k_encode_grey, &p->k_post_max,
                       &p->k_ordered[0], &p->k_ordered[1], &p->k_ordered[2], &p->k_ordered[3],
                       &p->k_halftone};
    for (size_t i = 0; i < sizeof ks / sizeof ks[0]; ++i)
        if (*ks[i])
            clReleaseKernel(*ks[i]);
    for (int m = 0; m <= GLINT_PM_ATKINSON; ++m) {
        if (p->k_diffuse[m])
            clReleaseKernel(p->k_diffuse[m]);
        if (p->k_serpentine[m])
            clReleaseKernel(p->k_serpentine[m]);
    }
    if (p->program)
        clReleaseProgram(p->program);
    memset(p, 0, sizeof *p);
}

void glint__programs_release(glint_context *ctx)
{
    for (uint32_t i = 0; i < ctx->num_programs; ++i) {
        glint__free(ctx, ctx->programs[i].options);
        release(&ctx->programs[i]);
    }
    ctx->num_programs = 0;
}

/* The build log (compiler messages), or NULL; free with glint__free. */
char *glint__build_log(glint_context *ctx, cl_program prog)
{
    size_t len = 0;
    clGetProgramBuildInfo(prog, ctx->device, CL_PROGRAM_BUILD_LOG, 0, NULL, &len);
    char *log = len > 1 ? glint__alloc(ctx, len + 1) : NULL;
    if (log) {
        log[0] = 0;
        clGetProgramBuildInfo(prog, ctx->device, CL_PROGRAM_BUILD_LOG, len, log, NULL);
        log[len] = 0;
    }
    return log;
}

static glint_result build_log_fail(glint_context *ctx, cl_program prog, cl_int err,
                                   const char *options)
{
    char *log = glint__build_log(ctx, prog);
    glint_result r = glint__fail(ctx, GLINT_ERROR_BUILD,
                                 "kernel program build failed (%s, %d) with options \"%s\"%s%.700s",
                                 glint_result_string(err), (int)err, options,
                                 log && log[0] ? ":\n" : "", log ? log : "");
    glint__free(ctx, log);
    return r;
}

glint_result glint__program_get(glint_context *ctx, const glint_kernel_features *f,
                                glint_program **out, double *built_ms)
{
    char options[512];
    glint__program_options(f, options, sizeof options);
    *built_ms = 0;
    for (uint32_t i = 0; i < ctx->num_programs; ++i)
        if (!strcmp(ctx->programs[i].options, options)) {
            *out = &ctx->programs[i];
            return GLINT_OK;
        }
    if (ctx->num_programs == GLINT_MAX_PROGRAMS) { /* full: drop the oldest */
        glint__free(ctx, ctx->programs[0].options);
        release(&ctx->programs[0]);
        memmove(&ctx->programs[0], &ctx->programs[1],
                sizeof ctx->programs[0] * (GLINT_MAX_PROGRAMS - 1));
        memset(&ctx->programs[GLINT_MAX_PROGRAMS - 1], 0, sizeof ctx->programs[0]);
        ctx->num_programs--;
    }
    glint_program p = {0};
    glint_result r = GLINT_OK;
    cl_int err = CL_SUCCESS;
    double t0 = glint__now_ms();
    glint__info(ctx, "building kernel program: %s", options);
    const char *src = glint_kernel_source;
    p.program = clCreateProgramWithSource(ctx->cl, 1, &src, NULL, &err);
    GLINT_CL(ctx, r, err, "clCreateProgramWithSource");
    err = clBuildProgram(p.program, 1, &ctx->device, options, NULL, NULL);
    if (err != CL_SUCCESS) {
        r = build_log_fail(ctx, p.program, err, options);
        goto cleanup;
    }
    struct {
        cl_kernel *k;
        const char *name;
    } ks[] = {{&p.k_vertex, "glint_vertex"},
              {&p.k_setup, "glint_setup"},
              {&p.k_chunks, "glint_chunks"},
              {&p.k_raster, "glint_raster"},
              {&p.k_shade, "glint_shade"},
              {&p.k_encode, "glint_encode"},
              {&p.k_encode_grey, "glint_encode_grey"},
              {&p.k_post_max, "glint_post_max"},
              {&p.k_ordered[0], "glint_ordered"},
              {&p.k_ordered[1], "glint_ordered_linear"},
              {&p.k_ordered[2], "glint_ordered_grey"},
              {&p.k_ordered[3], "glint_ordered_grey_linear"},
              {&p.k_halftone, "glint_halftone"}};
    for (size_t i = 0; i < sizeof ks / sizeof ks[0]; ++i) {
        *ks[i].k = clCreateKernel(p.program, ks[i].name, &err);
        GLINT_CL(ctx, r, err, ks[i].name);
    }
    for (int m = GLINT_PM_FS; m <= GLINT_PM_ATKINSON; ++m) {
        char name[48];
        snprintf(name, sizeof name, "glint_diffuse_%s", diffuse_names[m]);
        p.k_diffuse[m] = clCreateKernel(p.program, name, &err);
        GLINT_CL(ctx, r, err, name);
        snprintf(name, sizeof name, "glint_serpentine_%s", diffuse_names[m]);
        p.k_serpentine[m] = clCreateKernel(p.program, name, &err);
        GLINT_CL(ctx, r, err, name);
    }
    size_t n = strlen(options) + 1;
    p.options = glint__alloc(ctx, n);
    if (!p.options) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (program)");
        goto cleanup;
    }
    memcpy(p.options, options, n);
    *built_ms = glint__now_ms() - t0;
    glint__info(ctx, "kernel program built in %.1f ms", *built_ms);
    if (ctx->log && ctx->log_level >= GLINT_LOG_DEBUG) {
        /* only when it is printed: a debug message, so a failed allocation
         * leaves it out instead of failing the build */
        char *log = glint__build_log(ctx, p.program);
        if (log && log[0] && log[1])
            glint__log(ctx, GLINT_LOG_DEBUG, "kernel build log:\n%.1500s", log);
        glint__free(ctx, log);
    }
    ctx->programs[ctx->num_programs] = p;
    *out = &ctx->programs[ctx->num_programs++];
    return GLINT_OK;
cleanup:
    release(&p);
    return r;
}
