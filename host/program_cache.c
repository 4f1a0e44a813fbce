/* program_cache.c: built kernel programs kept on disk as device binaries,
 * so that a later process skips the compiler. PoCL's own kernel cache
 * needs the source preprocessed to find a program (about 100 ms a program
 * on the machines measured, with every header) and keeps the work-group
 * functions apart; a PoCL binary taken after the first frame holds the
 * program and the work-group functions its kernels were launched with, and
 * loads in about 15 ms with no compile at the first launch.
 *
 * It is off unless $GLINT_CACHE_DIR names a directory (created if
 * missing): PoCL makes a binary by compiling a generic work-group function
 * for every kernel of the program, on top of the ones the first frame
 * compiled, which adds about 3 s to a first run (Skylake-SP: the demo
 * 5.9 -> 8.6 s) to save about 0.2 s on every later one (0.45 -> 0.23 s).
 * That pays for benchmarks, services and test suites that render the same
 * features many times, not for a first picture. A file is named by a
 * 64-bit FNV-1a hash of its key and starts with the key
 * itself (glint's version, the device, its driver, the options and a hash
 * of the sources), which a load compares in full, so a collision, another
 * device or another glint never loads; then the binary's size and hash,
 * checked before PoCL sees a byte (PoCL 3.1 asserts, and aborts the
 * process, on a truncated binary). Files are written whole to a temporary
 * name and renamed, so a reader never sees half a file; a file that does
 * not load only costs the compile it would have saved, and is replaced. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "program.h"

#define MAGIC "glint program binary 1\n"

static uint64_t fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; ++i)
        h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

/* The cache directory (created), or false when the cache is off. */
static bool cache_dir(char *buf, size_t n)
{
    const char *d = getenv("GLINT_CACHE_DIR");
    if (!d || !*d || !strcmp(d, "off"))
        return false;
    const int len = snprintf(buf, n, "%s", d);
    if (len < 0 || (size_t)len >= n)
        return false;
    /* each missing level */
    for (char *s = buf + 1; *s; ++s)
        if (*s == '/') {
            *s = 0;
            mkdir(buf, 0700);
            *s = '/';
        }
    return !mkdir(buf, 0700) || errno == EEXIST;
}

/* The key of kind's program with these options on the context's device:
 * its text (NUL-terminated in key) and the file it lives in. */
static bool cache_key(const glint_context *ctx, glint_program_kind kind, const char *options,
                      char *key, size_t keysize, char *path, size_t pathsize)
{
    char dir[900];
    if (!cache_dir(dir, sizeof dir))
        return false;
    const char *src[GLINT_PROGRAM_MAX_FILES];
    cl_uint nsrc = 0;
    if (glint__program_source(kind, src, &nsrc) != GLINT_OK)
        return false;
    uint64_t sh = 0xcbf29ce484222325ull;
    for (cl_uint i = 0; i < nsrc; ++i)
        sh = fnv1a(sh, src[i], strlen(src[i]) + 1);
    int n = snprintf(key, keysize, "glint %s\n%s\n%s\n%s\n%s\nsources %016llx\n",
                     glint_version_string(), glint__program_kind_name(kind), ctx->device_name,
                     ctx->driver_version, options, (unsigned long long)sh);
    if (n < 0 || (size_t)n >= keysize)
        return false;
    uint64_t kh = fnv1a(0xcbf29ce484222325ull, key, (size_t)n);
    n = snprintf(path, pathsize, "%s/%s-%016llx.bin", dir, glint__program_kind_name(kind),
                 (unsigned long long)kh);
    return n > 0 && (size_t)n < pathsize;
}

cl_program glint__program_cache_load(glint_context *ctx, glint_program_kind kind,
                                     const char *options)
{
    char key[1200], path[1000];
    if (!cache_key(ctx, kind, options, key, sizeof key, path, sizeof path))
        return NULL;
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    cl_program prog = NULL;
    unsigned char *data = NULL;
    const size_t head = strlen(MAGIC), klen = strlen(key);
    char *expect = glint__alloc(ctx, head + klen);
    long size = -1;
    char tail[64];
    unsigned long long want_size = 0, want_hash = 0;
    if (expect && !fseek(f, 0, SEEK_END) && (size = ftell(f)) > (long)(head + klen) &&
        !fseek(f, 0, SEEK_SET) && fread(expect, 1, head + klen, f) == head + klen &&
        !memcmp(expect, MAGIC, head) && !memcmp(expect + head, key, klen) &&
        fgets(tail, sizeof tail, f) && sscanf(tail, "data %llu %llx", &want_size, &want_hash) == 2 &&
        want_size > 0 && want_size == (unsigned long long)(size - ftell(f))) {
        size_t n = (size_t)want_size;
        data = glint__alloc(ctx, n);
        if (data && fread(data, 1, n, f) == n &&
            fnv1a(0xcbf29ce484222325ull, data, n) == (uint64_t)want_hash) {
            const unsigned char *bins[1] = {data};
            cl_int status = CL_SUCCESS, err = CL_SUCCESS;
            prog = clCreateProgramWithBinary(ctx->cl, 1, &ctx->device, &n, bins, &status, &err);
            if (prog && (err != CL_SUCCESS || status != CL_SUCCESS)) {
                clReleaseProgram(prog);
                prog = NULL;
            }
        }
    }
    fclose(f);
    glint__free(ctx, expect);
    glint__free(ctx, data);
    return prog;
}

void glint__program_cache_store(glint_context *ctx, const glint_program *p)
{
    char key[1200], path[1000], tmp[1100];
    if (!cache_key(ctx, p->kind, p->options, key, sizeof key, path, sizeof path))
        return;
    size_t size = 0;
    if (clGetProgramInfo(p->program, CL_PROGRAM_BINARY_SIZES, sizeof size, &size, NULL) !=
            CL_SUCCESS ||
        size == 0)
        return;
    unsigned char *data = glint__alloc(ctx, size);
    if (!data)
        return;
    unsigned char *bins[1] = {data};
    bool ok = clGetProgramInfo(p->program, CL_PROGRAM_BINARIES, sizeof bins, bins, NULL) ==
              CL_SUCCESS;
    static _Atomic unsigned seq; /* contexts in other threads of this process */
    snprintf(tmp, sizeof tmp, "%s.%ld.%u.tmp", path, (long)getpid(), seq++);
    FILE *f = ok ? fopen(tmp, "wb") : NULL;
    if (f) {
        ok = fwrite(MAGIC, 1, strlen(MAGIC), f) == strlen(MAGIC) &&
             fwrite(key, 1, strlen(key), f) == strlen(key) &&
             fprintf(f, "data %zu %016llx\n", size,
                     (unsigned long long)fnv1a(0xcbf29ce484222325ull, data, size)) > 0 &&
             fwrite(data, 1, size, f) == size;
        ok = !fclose(f) && ok;
        if (!ok || rename(tmp, path) != 0) {
            remove(tmp);
            ok = false;
        }
        if (ok)
            glint__info(ctx, "%s kernel program kept in %s", glint__program_kind_name(p->kind),
                        path);
    }
    glint__free(ctx, data);
}
