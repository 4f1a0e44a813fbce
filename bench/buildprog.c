/* buildprog.c: what PoCL charges for a program, alone: the first build of
 * a one-line kernel (PoCL's one-time start: its kernel library), then
 * clBuildProgram of the given kernels/ files with the given options, then
 * each named kernel's first launch (its work-group function is compiled
 * there, for the local size given), with every argument a zeroed buffer (a
 * zeroed view: every glint kernel returns at once). Run it with
 * POCL_KERNEL_CACHE=0 for real compiles (docs/bench.md, "The first run").
 *   bench-buildprog "OPTIONS" FILE[,FILE...] KERNEL:LOCAL_SIZE...
 * e.g. POCL_KERNEL_CACHE=0 build/bench-buildprog "-cl-std=CL1.2 -DGLINT_TWO_SIDED=0
 *      -DGLINT_PER_PIXEL=0 -DGLINT_COVERAGE=0" kernels/glint_abi.h,kernels/glint_target.h,\
 *      kernels/raster.cl glint_setup:8 glint_chunks:4 glint_raster:4 */
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        exit(1);
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    rewind(f);
    char *b = malloc((size_t)n + 1);
    if (!b || fread(b, 1, (size_t)n, f) != (size_t)n) {
        fprintf(stderr, "%s: cannot read\n", path);
        exit(1);
    }
    b[n] = 0;
    fclose(f);
    return b;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench-buildprog \"OPTIONS\" FILE[,FILE...] KERNEL:LOCAL...\n");
        return 2;
    }
    cl_platform_id p;
    cl_device_id d;
    cl_int e;
    if (clGetPlatformIDs(1, &p, NULL) || clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 1, &d, NULL)) {
        fprintf(stderr, "no OpenCL device\n");
        return 1;
    }
    cl_context c = clCreateContext(NULL, 1, &d, NULL, NULL, &e);
    cl_command_queue q = clCreateCommandQueue(c, d, 0, &e);
    double t0 = now_ms();
    const char *one = "kernel void one(global int *x) { x[0] = 1; }";
    cl_program first = clCreateProgramWithSource(c, 1, &one, NULL, &e);
    clBuildProgram(first, 1, &d, "", NULL, NULL);
    printf("first build (one line)  %8.0f ms\n", now_ms() - t0);
    const char *src[32];
    cl_uint n = 0;
    for (char *tok = strtok(argv[2], ","); tok && n < 32; tok = strtok(NULL, ","))
        src[n++] = slurp(tok);
    t0 = now_ms();
    cl_program prog = clCreateProgramWithSource(c, n, src, NULL, &e);
    e = clBuildProgram(prog, 1, &d, argv[1], NULL, NULL);
    if (e != CL_SUCCESS) {
        static char log[65536];
        clGetProgramBuildInfo(prog, d, CL_PROGRAM_BUILD_LOG, sizeof log - 1, log, NULL);
        fprintf(stderr, "build failed (%d):\n%s\n", (int)e, log);
        return 1;
    }
    double total = now_ms() - t0;
    printf("clBuildProgram          %8.0f ms\n", total);
    static char zero[1 << 16];
    cl_mem z = clCreateBuffer(c, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, sizeof zero, zero, &e);
    for (int i = 3; i < argc; ++i) {
        char name[128];
        size_t ls = 1;
        if (sscanf(argv[i], "%127[^:]:%zu", name, &ls) < 1)
            continue;
        cl_kernel k = clCreateKernel(prog, name, &e);
        if (e != CL_SUCCESS) {
            fprintf(stderr, "%s: no such kernel (%d)\n", name, (int)e);
            return 1;
        }
        cl_uint na = 0;
        clGetKernelInfo(k, CL_KERNEL_NUM_ARGS, sizeof na, &na, NULL);
        for (cl_uint a = 0; a < na; ++a)
            clSetKernelArg(k, a, sizeof z, &z);
        t0 = now_ms();
        size_t gs = ls;
        e = clEnqueueNDRangeKernel(q, k, 1, NULL, &gs, &ls, 0, NULL, NULL);
        clFinish(q);
        double ms = now_ms() - t0;
        total += ms;
        printf("  %-22s%8.0f ms%s\n", name, ms, e ? " (launch failed)" : "");
        clReleaseKernel(k);
    }
    printf("program in all          %8.0f ms\n", total);
    clReleaseMemObject(z);
    clReleaseProgram(prog);
    clReleaseProgram(first);
    clReleaseCommandQueue(q);
    clReleaseContext(c);
    return 0;
}
