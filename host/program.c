/* program.c: the kernel programs, one per pipeline stage, so that a program
 * holds only the kernels one stage launches and its options name only the
 * features those kernels read: the raster and post programs do not depend
 * on the lighting, so a new scene rebuilds only the lighting stages, and
 * PoCL's kernel cache (keyed by source and options) finds the rest. Each
 * kind lists the kernels/ files it compiles, in order: glint_abi.h, then
 * glint_target.h, then what its stage uses. The lighting options are -D
 * flags assembled here, in one place; built programs are cached in the
 * context by kind and options, and every build logs its options. */
#include <stdio.h>
#include <string.h>

#include "program.h"
#include "kernels_embed.h" /* glint_kernel_files: the kernels/ files, generated */

int glint__program_options(const glint_kernel_features *f, char *buf, size_t n)
{
    const bool g = f->general;
    return snprintf(buf, n,
             "-cl-std=CL1.2 -DGLINT_HAS_DIRECTIONAL=%d -DGLINT_HAS_POSITIONAL=%d "
             "-DGLINT_HAS_SPOT_SMOOTH=%d -DGLINT_HAS_SPOT_WARN=%d -DGLINT_HAS_RANGE=%d "
             "-DGLINT_HAS_EMPIRICAL=%d -DGLINT_HAS_DIFFUSE=%d -DGLINT_HAS_SPECULAR=%d "
             "-DGLINT_HAS_FRESNEL=%d -DGLINT_TWO_SIDED=%d -DGLINT_PHONG=%d "
             "-DGLINT_INFINITE_VIEWER=%d -DGLINT_CULL=%d -DGLINT_PER_PIXEL=%d -DGLINT_COVERAGE=%d "
             "-DGLINT_LIGHT_TILES=%d -DGLINT_CLASSES=0x%x -DGLINT_CLASS_OTHER=%d",
             g || f->directional, g || f->positional, g || f->spot_smooth, g || f->spot_warn,
             g || f->range, g || f->empirical, g || f->diffuse, g || f->specular, g || f->fresnel,
             g || f->two_sided, f->phong, f->infinite_viewer, !f->no_cull, f->per_pixel,
             f->coverage, f->light_tiles, g ? 0u : f->classes, g || f->class_other || !f->classes);
}

/* What each kind compiles and creates. */
typedef struct kind_info {
    const char *name;
    const char *files[GLINT_PROGRAM_MAX_FILES + 1]; /* NULL-terminated */
    struct {
        size_t offset; /* of the cl_kernel in glint_program */
        const char *name;
    } kernels[GLINT_PROGRAM_MAX_KERNELS];
} kind_info;

#define K(field, name) {offsetof(glint_program, field), name}
static const kind_info kinds[GLINT_PROGRAM_KINDS] = {
    [GLINT_PROGRAM_VERTEX] = {"vertex",
                              {"glint_abi.h", "glint_target.h", "lighting.cl", "vertex.cl"},
                              {K(k_vertex, "glint_vertex")}},
    /* the encode kernels ride with the raster's: neither depends on the
     * lighting, a program of its own costs PoCL ~0.4 s more to build, and
     * the raster calls output.cl's tile encode (so output.cl comes first) */
    [GLINT_PROGRAM_RASTER] = {"raster",
                              {"glint_abi.h", "glint_target.h", "glint_post.h", "output.cl",
                               "raster.cl"},
                              {K(k_setup, "glint_setup"), K(k_chunks, "glint_chunks"),
                               K(k_raster, "glint_raster"), K(k_encode, "glint_encode"),
                               K(k_encode_grey, "glint_encode_grey"),
                               K(k_composite, "glint_composite"), K(k_pyramid, "glint_pyramid")}},
    /* the same with the lighting: per-pixel transparency lights each layer
     * as it composites it (the lighting's options, so it is rebuilt with
     * the scene's features, as the shade program is); and the vertex and
     * shade programs' kernels, so that such a render builds one program
     * with the lighting, not two (the lighting parsed and linked once:
     * ~0.25 s less at clBuildProgram, demo --shading phong, Zen 4) */
    [GLINT_PROGRAM_RASTER_LIT] = {"raster_lit",
                                  {"glint_abi.h", "glint_target.h", "glint_post.h", "output.cl",
                                   "lighting.cl", "vertex.cl", "shadow.cl", "shade.cl",
                                   "raster.cl"},
                                  {K(k_setup, "glint_setup"), K(k_chunks, "glint_chunks"),
                                   K(k_raster, "glint_raster"), K(k_encode, "glint_encode"),
                                   K(k_encode_grey, "glint_encode_grey"),
                                   K(k_composite, "glint_composite"),
                                   K(k_pyramid, "glint_pyramid"), K(k_vertex, "glint_vertex"),
                                   K(k_shade, "glint_shade"), K(k_shadow_add, "glint_shadow_add"),
                                   K(k_adaptive, "glint_adaptive")}},
    /* the vertex stage's kernel with the per-pixel ones: a render that
     * shades per pixel builds one program with the lighting, not two (a
     * program of its own costs PoCL ~0.15 s more: the lighting is parsed
     * and linked once) */
    [GLINT_PROGRAM_SHADE] = {"shade",
                             {"glint_abi.h", "glint_target.h", "lighting.cl", "vertex.cl",
                              "shadow.cl", "shade.cl"},
                             {K(k_vertex, "glint_vertex"), K(k_shade, "glint_shade"),
                              K(k_shadow_add, "glint_shadow_add"),
                              K(k_adaptive, "glint_adaptive")}},
    [GLINT_PROGRAM_DITHER] = {"dither",
                              {"glint_abi.h", "glint_post.h", "dither.cl"},
                              {K(k_post_max, "glint_post_max"), K(k_ordered[0], "glint_ordered"),
                               K(k_ordered[1], "glint_ordered_linear"),
                               K(k_ordered[2], "glint_ordered_grey"),
                               K(k_ordered[3], "glint_ordered_grey_linear"),
                               K(k_halftone, "glint_halftone"),
                               K(k_diffuse[GLINT_PM_FS], "glint_diffuse_fs"),
                               K(k_diffuse[GLINT_PM_JJN], "glint_diffuse_jjn"),
                               K(k_diffuse[GLINT_PM_STUCKI], "glint_diffuse_stucki"),
                               K(k_diffuse[GLINT_PM_SIERRA], "glint_diffuse_sierra"),
                               K(k_diffuse[GLINT_PM_ATKINSON], "glint_diffuse_atkinson"),
                               K(k_serpentine[GLINT_PM_FS], "glint_serpentine_fs"),
                               K(k_serpentine[GLINT_PM_JJN], "glint_serpentine_jjn"),
                               K(k_serpentine[GLINT_PM_STUCKI], "glint_serpentine_stucki"),
                               K(k_serpentine[GLINT_PM_SIERRA], "glint_serpentine_sierra"),
                               K(k_serpentine[GLINT_PM_ATKINSON], "glint_serpentine_atkinson")}},
};
#undef K

glint_program_kind glint__raster_kind(const glint_kernel_features *f)
{
    return f->transparent && !f->depth_only && (f->per_pixel || f->shadow_vis || f->adaptive)
               ? GLINT_PROGRAM_RASTER_LIT
               : GLINT_PROGRAM_RASTER;
}

const char *glint__program_kind_name(glint_program_kind kind)
{
    return (unsigned)kind < GLINT_PROGRAM_KINDS ? kinds[kind].name : "?";
}

/* The options of kind's program: the -D flags its files read, nothing else
 * (so its cache key does not change with features it does not use). */
int glint__program_kind_options(glint_program_kind kind, const glint_kernel_features *f,
                                char *buf, size_t n)
{
    switch (kind) {
    case GLINT_PROGRAM_VERTEX: {
        const unsigned lanes = glint__program_lanes(kind, f);
        if (f->per_pixel) /* it only transforms: no lighting code */
            return snprintf(buf, n, "-cl-std=CL1.2 -DGLINT_PER_PIXEL=1 -DGLINT_LANES=%u", lanes);
        const int k = glint__program_options(f, buf, n);
        if (k < 0 || (size_t)k >= n)
            return k;
        return k + snprintf(buf + k, n - (size_t)k, " -DGLINT_LANES=%u", lanes);
    }
    case GLINT_PROGRAM_SHADE: { /* the vertex program's options, and the shading's */
        glint_kernel_features s = *f;
        /* its kernels read the lights from global memory (a render that
         * stages them builds the vertex program as well); no coverage there */
        s.light_tiles = s.coverage = false;
        const int k = glint__program_options(&s, buf, n);
        if (k < 0 || (size_t)k >= n)
            return k;
        /* glint_shade only for per-pixel shading */
        return k + snprintf(buf + k, n - (size_t)k,
                            " -DGLINT_SHADOWS=%d -DGLINT_ADAPTIVE=%d -DGLINT_SHADE_PASS=%d "
                            "-DGLINT_LANES=%u%s",
                            f->shadows, f->adaptive, f->per_pixel,
                            (unsigned)glint__program_lanes(kind, f),
                            f->ad_single ? " -DGLINT_AD_PAIRS=0" : "");
    }
    case GLINT_PROGRAM_RASTER_LIT: {
        glint_kernel_features s = *f;
        s.coverage = s.light_tiles = false; /* not used there */
        /* the lit raster's setup reads the back colours as the raster's does */
        s.two_sided = glint__raster_two_sided(f);
        s.per_pixel = f->per_pixel;
        const int k = glint__program_options(&s, buf, n);
        if (k < 0 || (size_t)k >= n)
            return k;
        return k + snprintf(buf + k, n - (size_t)k,
                            " -DGLINT_TRANSPARENT=1 -DGLINT_REFRACT=%d -DGLINT_FROST=%d "
                            "-DGLINT_SHADOWS=%d -DGLINT_SHADOW_VIS=%d -DGLINT_ADAPTIVE=%d "
                            "-DGLINT_CLIP=%d -DGLINT_SHADE_PASS=%d%s",
                            f->refract, f->frost, f->shadows, f->shadow_vis, f->adaptive,
                            !f->no_clip, f->per_pixel, f->ad_single ? " -DGLINT_AD_PAIRS=0" : "");
    }
    case GLINT_PROGRAM_RASTER: /* and the encode kernels */
        return snprintf(buf, n, "-cl-std=CL1.2 -DGLINT_TWO_SIDED=%d -DGLINT_PER_PIXEL=%d "
                        "-DGLINT_COVERAGE=%d -DGLINT_TRANSPARENT=%d -DGLINT_REFRACT=%d "
                        "-DGLINT_FROST=%d -DGLINT_DEPTH_ONLY=%d -DGLINT_SHADOW_VIS=%d "
                        "-DGLINT_ADAPTIVE=%d -DGLINT_LAYER_TILE=%d -DGLINT_CLIP=%d",
                        glint__raster_two_sided(f),
                        f->per_pixel || f->depth_only, f->coverage, f->transparent, f->refract,
                        f->frost, f->depth_only, f->shadow_vis, f->adaptive && !f->depth_only,
                        f->tile_layers && !f->depth_only, !f->no_clip);
    case GLINT_PROGRAM_DITHER:
        return snprintf(buf, n, "-cl-std=CL1.2 -DGLINT_DITHER_MASK=0x%x", f->dither_mask);
    default:
        return snprintf(buf, n, "-cl-std=CL1.2");
    }
}

static void release(glint_program *p)
{
    const kind_info *ki = &kinds[p->kind];
    for (size_t i = 0; i < GLINT_PROGRAM_MAX_KERNELS && ki->kernels[i].name; ++i) {
        cl_kernel *k = (cl_kernel *)((char *)p + ki->kernels[i].offset);
        if (*k)
            clReleaseKernel(*k);
    }
    if (p->program)
        clReleaseProgram(p->program);
    memset(p, 0, sizeof *p);
}

static void destroy(glint_context *ctx, glint_program *p)
{
    glint__free(ctx, p->options);
    release(p);
    glint__free(ctx, p);
}

void glint__programs_store(glint_context *ctx)
{
    for (uint32_t i = 0; i < ctx->num_programs; ++i)
        if (!ctx->programs[i]->stored) {
            glint__program_cache_store(ctx, ctx->programs[i]);
            ctx->programs[i]->stored = true; /* tried: once is enough */
        }
}

void glint__programs_release(glint_context *ctx)
{
    for (uint32_t i = 0; i < ctx->num_programs; ++i)
        destroy(ctx, ctx->programs[i]);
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
                                   const char *what, const char *options)
{
    char *log = glint__build_log(ctx, prog);
    glint_result r = glint__fail(ctx, GLINT_ERROR_BUILD,
                                 "%s kernel program build failed (%s, %d) with options \"%s\"%s%.700s",
                                 what, glint_result_name(err), (int)err, options,
                                 log && log[0] ? ":\n" : "", log ? log : "");
    glint__free(ctx, log);
    return r;
}

glint_result glint__program_source(glint_program_kind kind, const char **src, cl_uint *count)
{
    cl_uint n = 0;
    for (const char *const *f = kinds[kind].files; *f; ++f) {
        size_t i = 0;
        while (i < sizeof glint_kernel_files / sizeof glint_kernel_files[0] &&
               strcmp(glint_kernel_files[i].name, *f))
            ++i;
        if (i == sizeof glint_kernel_files / sizeof glint_kernel_files[0])
            return GLINT_ERROR_INTERNAL; /* a kernels/ file the Makefile did not embed */
        src[n++] = glint_kernel_files[i].text;
    }
    *count = n;
    return GLINT_OK;
}

glint_result glint__program_get(glint_context *ctx, glint_program_kind kind,
                                const glint_kernel_features *f, glint_program **out,
                                double *built_ms)
{
    char options[1024];
    const glint_kernel_features none = {0};
    const int olen = glint__program_kind_options(kind, f ? f : &none, options, sizeof options);
    if (olen < 0 || (size_t)olen >= sizeof options)
        return glint__fail(ctx, GLINT_ERROR_INTERNAL, "kernel program options too long (%d)", olen);
    for (uint32_t i = 0; i < ctx->num_programs; ++i) {
        glint_program *p = ctx->programs[i];
        if (p->kind == kind && !strcmp(p->options, options)) { /* now the most recent */
            memmove(&ctx->programs[i], &ctx->programs[i + 1],
                    (ctx->num_programs - i - 1) * sizeof ctx->programs[0]);
            ctx->programs[ctx->num_programs - 1] = p;
            *out = p;
            return GLINT_OK;
        }
    }
    if (ctx->num_programs == GLINT_MAX_PROGRAMS) { /* full: drop the least recently used */
        destroy(ctx, ctx->programs[0]);
        memmove(&ctx->programs[0], &ctx->programs[1],
                sizeof ctx->programs[0] * (GLINT_MAX_PROGRAMS - 1));
        ctx->num_programs--;
    }
    const kind_info *ki = &kinds[kind];
    glint_program p = {0};
    p.kind = kind;
    p.lanes = glint__program_lanes(kind, f);
    glint_result r = GLINT_OK;
    cl_int err = CL_SUCCESS;
    double t0 = glint__now_ms();
    glint__info(ctx, "building the %s kernel program: %s", ki->name, options);
    const char *src[GLINT_PROGRAM_MAX_FILES];
    cl_uint nsrc;
    if (glint__program_source(kind, src, &nsrc) != GLINT_OK) {
        r = glint__fail(ctx, GLINT_ERROR_INTERNAL, "%s kernel program: a source file is missing",
                        ki->name);
        goto cleanup;
    }
    /* a binary a previous process kept (program_cache.c), else the source;
     * not the dither program: its binary would compile all 16 of its
     * kernels, where a render launches one or two */
    p.stored = kind == GLINT_PROGRAM_DITHER;
    p.program = p.stored ? NULL : glint__program_cache_load(ctx, kind, options);
    if (p.program && clBuildProgram(p.program, 1, &ctx->device, options, NULL, NULL) == CL_SUCCESS) {
        p.stored = p.cached = true;
    } else {
        if (p.program)
            clReleaseProgram(p.program);
        p.program = clCreateProgramWithSource(ctx->cl, nsrc, src, NULL, &err);
        GLINT_CL(ctx, r, err, "clCreateProgramWithSource");
        err = clBuildProgram(p.program, 1, &ctx->device, options, NULL, NULL);
        if (err != CL_SUCCESS) {
            r = build_log_fail(ctx, p.program, err, ki->name, options);
            goto cleanup;
        }
    }
    for (size_t i = 0; i < GLINT_PROGRAM_MAX_KERNELS && ki->kernels[i].name; ++i) {
        cl_kernel *k = (cl_kernel *)((char *)&p + ki->kernels[i].offset);
        *k = clCreateKernel(p.program, ki->kernels[i].name, &err);
        GLINT_CL(ctx, r, err, ki->kernels[i].name);
    }
    size_t n = strlen(options) + 1;
    p.options = glint__alloc(ctx, n);
    if (!p.options) {
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (program)");
        goto cleanup;
    }
    memcpy(p.options, options, n);
    *built_ms += glint__now_ms() - t0;
    glint__info(ctx, "%s kernel program built in %.1f ms%s", ki->name, glint__now_ms() - t0,
                p.cached ? " (from the binary cache)" : "");
    if (ctx->host.log && ctx->host.log_level >= GLINT_LOG_LEVEL_DEBUG) {
        /* only when it is printed: a debug message, so a failed allocation
         * leaves it out instead of failing the build */
        char *log = glint__build_log(ctx, p.program);
        if (log && log[0] && log[1])
            glint__log(ctx, GLINT_LOG_LEVEL_DEBUG, "kernel build log:\n%.1500s", log);
        glint__free(ctx, log);
    }
    glint_program *kept = glint__alloc(ctx, sizeof *kept);
    if (!kept) {
        glint__free(ctx, p.options);
        p.options = NULL;
        r = glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "out of host memory (program)");
        goto cleanup;
    }
    *kept = p;
    ctx->programs[ctx->num_programs++] = kept;
    ctx->release_programs = glint__programs_release;
    *out = kept;
    return GLINT_OK;
cleanup:
    glint__free(ctx, p.options);
    release(&p);
    return r;
}

/* ------------------------------------------------------------ launches */

/* The kernel's function name, for messages. */
static const char *kernel_name(cl_kernel k, char *buf, size_t n)
{
    if (clGetKernelInfo(k, CL_KERNEL_FUNCTION_NAME, n, buf, NULL) != CL_SUCCESS)
        snprintf(buf, n, "?");
    return buf;
}

static glint_result arg_fail(glint_context *ctx, cl_kernel k, cl_uint i, cl_int err)
{
    char name[64], what[96];
    snprintf(what, sizeof what, "clSetKernelArg (%s, argument %u)",
             kernel_name(k, name, sizeof name), i);
    return glint__fail_cl(ctx, err, what);
}

glint_result glint__kernel_mems(glint_context *ctx, cl_kernel k, cl_uint first, const cl_mem *mems,
                                cl_uint n)
{
    for (cl_uint i = 0; i < n; ++i) {
        cl_int err = clSetKernelArg(k, first + i, sizeof(cl_mem), &mems[i]);
        if (err != CL_SUCCESS)
            return arg_fail(ctx, k, first + i, err);
    }
    return GLINT_OK;
}

/* n scalar arguments of size bytes each, from vals, from index first on. */
static glint_result kernel_scalars(glint_context *ctx, cl_kernel k, cl_uint first,
                                   const void *vals, size_t size, cl_uint n)
{
    for (cl_uint i = 0; i < n; ++i) {
        cl_int err = clSetKernelArg(k, first + i, size, (const char *)vals + i * size);
        if (err != CL_SUCCESS)
            return arg_fail(ctx, k, first + i, err);
    }
    return GLINT_OK;
}

glint_result glint__kernel_uints(glint_context *ctx, cl_kernel k, cl_uint first,
                                 const cl_uint *vals, cl_uint n)
{
    return kernel_scalars(ctx, k, first, vals, sizeof *vals, n);
}

glint_result glint__kernel_floats(glint_context *ctx, cl_kernel k, cl_uint first,
                                  const cl_float *vals, cl_uint n)
{
    return kernel_scalars(ctx, k, first, vals, sizeof *vals, n);
}

glint_result glint__launch(glint_context *ctx, cl_kernel k, cl_uint dims, const size_t *global,
                           const size_t *local, cl_event *ev)
{
    return glint__launch_at(ctx, k, dims, NULL, global, local, ev);
}

glint_result glint__launch_at(glint_context *ctx, cl_kernel k, cl_uint dims, const size_t *offset,
                              const size_t *global, const size_t *local, cl_event *ev)
{
    size_t gs[2];
    for (cl_uint d = 0; d < dims && d < 2; ++d) {
        const size_t ls = local ? local[d] : 1;
        gs[d] = (global[d] + ls - 1) / ls * ls;
        if (gs[d] == 0)
            gs[d] = ls;
    }
    cl_int err = clEnqueueNDRangeKernel(ctx->queue, k, dims, offset, gs, local, 0, NULL, ev);
    if (err == CL_SUCCESS)
        return GLINT_OK;
    char name[64], what[96];
    snprintf(what, sizeof what, "clEnqueueNDRangeKernel (%s)", kernel_name(k, name, sizeof name));
    return glint__fail_cl(ctx, err, what);
}
