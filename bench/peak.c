/*
 * peak.c: the FP32 arithmetic ceiling this machine really delivers, built
 * as build/bench-peak (make bench-peak; never part of make test). The
 * vertex stage's GFLOP/s (bench/mix.sh) are read against it, not against
 * a data-sheet figure: on a shared VM the two differ by several times.
 *
 *   bench-peak [ROUNDS]
 *
 * Three measurements, best of ROUNDS each:
 *  - host: one thread per online core, each running 12 independent chains
 *    of 8-wide fused multiply-adds (AVX2 + FMA when the CPU has them,
 *    else 4-wide SSE multiply + add), enough chains to hide the latency;
 *    and 6 FMA chains beside 6 add chains (cores whose adders are pipes
 *    of their own issue both at once);
 *  - device: the same chains as float8 fma() in an OpenCL kernel on the
 *    default device (the one glint uses), many work-groups, timed by the
 *    kernel's profiling events: what PoCL's code generation reaches;
 *  - width (x86 with AVX): one thread's clock, from a chain of dependent
 *    integer adds (one per cycle on every x86 core), and its rate of
 *    8-wide and 4-wide float adds in 12 independent chains, per cycle. A
 *    core whose FP datapath is 128 bits wide (AMD Zen 1, as this VM's
 *    family 23 model 1) splits every 8-wide operation in two, so 8-wide
 *    code does no more FLOP per cycle than 4-wide: the figure that says
 *    what a data sheet's AVX2 peak is worth here. The CPU's family and
 *    model come from cpuid (the first values it reports, the same family
 *    and model arithmetic as the kernel's /proc/cpuinfo).
 * An FMA counts as 2 FLOP. One JSON line per measurement on stdout.
 * Exit status: 0 success, 1 a measurement failed, 2 usage error.
 */
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#if defined(__x86_64__)
#include <cpuid.h>
#include <immintrin.h>
#endif

#define CHAINS 12
#define HOST_ITERS 100000000L

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct host_job {
    int wide; /* 1: AVX2 + FMA */
    int mixed; /* 1: 6 FMA and 6 add chains */
    float sink;
} host_job;

#if defined(__x86_64__)
/* 12 chains in 12 named registers, nothing stored inside the loop (an
 * array of chains goes through memory every step, and the store port, not
 * the FMA units, then sets the pace: a third of the real rate here). OP is
 * applied to chain K; the sum at the end keeps every chain live. */
#define GLINT_CHAINS(T, SET, OP, SUM)                                               \
    T a0 = SET(1.000f), a1 = SET(1.001f), a2 = SET(1.002f), a3 = SET(1.003f);       \
    T a4 = SET(1.004f), a5 = SET(1.005f), a6 = SET(1.006f), a7 = SET(1.007f);       \
    T a8 = SET(1.008f), a9 = SET(1.009f), a10 = SET(1.010f), a11 = SET(1.011f);     \
    for (long n = 0; n < HOST_ITERS; ++n) {                                         \
        a0 = OP(0, a0), a1 = OP(1, a1), a2 = OP(2, a2), a3 = OP(3, a3);             \
        a4 = OP(4, a4), a5 = OP(5, a5), a6 = OP(6, a6), a7 = OP(7, a7);             \
        a8 = OP(8, a8), a9 = OP(9, a9), a10 = OP(10, a10), a11 = OP(11, a11);       \
    }                                                                               \
    return SUM(a0) + SUM(a1) + SUM(a2) + SUM(a3) + SUM(a4) + SUM(a5) + SUM(a6) +    \
           SUM(a7) + SUM(a8) + SUM(a9) + SUM(a10) + SUM(a11)

__attribute__((target("avx2,fma"))) static float sum256(__m256 v)
{
    float b[8];
    _mm256_storeu_ps(b, v);
    return b[0] + b[7];
}

__attribute__((target("avx2,fma"))) static float chains_fma(void)
{
    const __m256 m = _mm256_set1_ps(0.9999999f), c = _mm256_set1_ps(1e-7f);
#define FMA_OP(k, x) _mm256_fmadd_ps(x, m, c)
    GLINT_CHAINS(__m256, _mm256_set1_ps, FMA_OP, sum256);
#undef FMA_OP
}

/* even chains fused multiply-adds, odd chains adds */
__attribute__((target("avx2,fma"))) static float chains_fma_add(void)
{
    const __m256 m = _mm256_set1_ps(0.9999999f), c = _mm256_set1_ps(1e-7f);
#define MIX_OP(k, x) ((k) % 2 ? _mm256_add_ps(x, c) : _mm256_fmadd_ps(x, m, c))
    GLINT_CHAINS(__m256, _mm256_set1_ps, MIX_OP, sum256);
#undef MIX_OP
}

static float sum128(__m128 v)
{
    float b[4];
    _mm_storeu_ps(b, v);
    return b[0] + b[3];
}

/* 12 chains of adds, 8 and 4 wide (the width measurement) */
__attribute__((target("avx2,fma"))) static float chains_add256(void)
{
    const __m256 c = _mm256_set1_ps(1e-7f);
#define ADD_OP(k, x) _mm256_add_ps(x, c)
    GLINT_CHAINS(__m256, _mm256_set1_ps, ADD_OP, sum256);
#undef ADD_OP
}

__attribute__((target("avx"))) static float chains_add128(void)
{
    const __m128 c = _mm_set1_ps(1e-7f);
#define ADD_OP(k, x) _mm_add_ps(x, c)
    GLINT_CHAINS(__m128, _mm_set1_ps, ADD_OP, sum128);
#undef ADD_OP
}

/* cycles per second of one thread: HOST_ITERS steps of 4 dependent adds */
static double clock_hz(void)
{
    unsigned long x = 0;
    const double t0 = now_s();
    for (long n = 0; n < HOST_ITERS; ++n)
        __asm__ volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0" : "+r"(x));
    return 4.0 * (double)HOST_ITERS / (now_s() - t0);
}

/* adds per second of one thread (each 8 or 4 lanes wide) */
static double add_rate(int wide)
{
    const double t0 = now_s();
    volatile float sink = wide ? chains_add256() : chains_add128();
    (void)sink;
    return (double)CHAINS * (double)HOST_ITERS / (now_s() - t0);
}

static float chains_sse(void)
{
    const __m128 m = _mm_set1_ps(0.9999999f), c = _mm_set1_ps(1e-7f);
#define SSE_OP(k, x) _mm_add_ps(_mm_mul_ps(x, m), c)
    GLINT_CHAINS(__m128, _mm_set1_ps, SSE_OP, sum128);
#undef SSE_OP
}
#endif

static void *host_thread(void *arg)
{
    host_job *j = arg;
#if defined(__x86_64__)
    j->sink = !j->wide ? chains_sse() : j->mixed ? chains_fma_add() : chains_fma();
#else
    j->sink = 0.0f;
#endif
    return NULL;
}

/* FLOP per second of `threads` threads running the chains together */
static double host_peak(int threads, int wide, int mixed)
{
    pthread_t t[64];
    host_job jobs[64];
    const double t0 = now_s();
    for (int i = 0; i < threads; ++i) {
        jobs[i].wide = wide, jobs[i].mixed = mixed;
        if (pthread_create(&t[i], NULL, host_thread, &jobs[i]) != 0)
            return 0.0;
    }
    for (int i = 0; i < threads; ++i)
        pthread_join(t[i], NULL);
    const double dt = now_s() - t0;
    const double flop_per_iter = !wide ? CHAINS * 4 * 2 : mixed ? CHAINS / 2 * 8 * 3 : CHAINS * 8 * 2;
    return (double)threads * (double)HOST_ITERS * flop_per_iter / dt;
}

/* The device kernel: CHAINS (12, written out) float8 chains, DEV_ITERS steps
 * each, per work-item. */
#define DEV_ITERS 4096
#define PEAK_STR2(x) #x
#define PEAK_STR(x) PEAK_STR2(x)
static const char *dev_src =
    "__kernel void peak(__global float *out, float m, float c)\n"
    "{\n"
    "    float8 a0 = (float8)(get_global_id(0) * 1e-9f), a1 = a0 + 1e-3f, a2 = a0 + 2e-3f,\n"
    "           a3 = a0 + 3e-3f, a4 = a0 + 4e-3f, a5 = a0 + 5e-3f, a6 = a0 + 6e-3f,\n"
    "           a7 = a0 + 7e-3f, a8 = a0 + 8e-3f, a9 = a0 + 9e-3f, a10 = a0 + 1e-2f,\n"
    "           a11 = a0 + 1.1e-2f;\n"
    "    for (int n = 0; n < " PEAK_STR(DEV_ITERS) "; ++n) {\n"
    "        a0 = fma(a0, m, c); a1 = fma(a1, m, c); a2 = fma(a2, m, c);\n"
    "        a3 = fma(a3, m, c); a4 = fma(a4, m, c); a5 = fma(a5, m, c);\n"
    "        a6 = fma(a6, m, c); a7 = fma(a7, m, c); a8 = fma(a8, m, c);\n"
    "        a9 = fma(a9, m, c); a10 = fma(a10, m, c); a11 = fma(a11, m, c);\n"
    "    }\n"
    "    float8 s = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11;\n"
    "    out[get_global_id(0)] = s.s0 + s.s1 + s.s2 + s.s3 + s.s4 + s.s5 + s.s6 + s.s7;\n"
    "}\n";

#define CL_TRY(call, what)                                                     \
    do {                                                                       \
        cl_int e_ = (call);                                                    \
        if (e_ != CL_SUCCESS) {                                                \
            fprintf(stderr, "bench-peak: %s failed (OpenCL error %d)\n", what, \
                    (int)e_);                                                  \
            goto done;                                                         \
        }                                                                      \
    } while (0)

/* best FLOP per second of the kernel over `rounds` launches; 0 on failure */
static double device_peak(int rounds, char *name, size_t name_size)
{
    double best = 0.0;
    cl_int err = CL_SUCCESS;
    cl_platform_id plat;
    cl_device_id dev;
    cl_context ctx = NULL;
    cl_command_queue q = NULL;
    cl_program prog = NULL;
    cl_kernel k = NULL;
    cl_mem out = NULL;
    cl_uint np = 0;
    snprintf(name, name_size, "none");
    CL_TRY(clGetPlatformIDs(1, &plat, &np), "clGetPlatformIDs");
    CL_TRY(clGetDeviceIDs(plat, CL_DEVICE_TYPE_DEFAULT, 1, &dev, NULL), "clGetDeviceIDs");
    CL_TRY(clGetDeviceInfo(dev, CL_DEVICE_NAME, name_size, name, NULL), "clGetDeviceInfo");
    ctx = clCreateContext(NULL, 1, &dev, NULL, NULL, &err);
    CL_TRY(err, "clCreateContext");
    q = clCreateCommandQueue(ctx, dev, CL_QUEUE_PROFILING_ENABLE, &err);
    CL_TRY(err, "clCreateCommandQueue");
    prog = clCreateProgramWithSource(ctx, 1, &dev_src, NULL, &err);
    CL_TRY(err, "clCreateProgramWithSource");
    CL_TRY(clBuildProgram(prog, 1, &dev, "-cl-mad-enable", NULL, NULL), "clBuildProgram");
    k = clCreateKernel(prog, "peak", &err);
    CL_TRY(err, "clCreateKernel");
    const size_t global = 4096, local = 8; /* 512 work-groups, as glint's vertex stage */
    out = clCreateBuffer(ctx, CL_MEM_WRITE_ONLY, global * sizeof(float), NULL, &err);
    CL_TRY(err, "clCreateBuffer");
    const float m = 0.9999999f, c = 1e-7f;
    CL_TRY(clSetKernelArg(k, 0, sizeof out, &out), "clSetKernelArg");
    CL_TRY(clSetKernelArg(k, 1, sizeof m, &m), "clSetKernelArg");
    CL_TRY(clSetKernelArg(k, 2, sizeof c, &c), "clSetKernelArg");
    for (int r = 0; r <= rounds; ++r) { /* round 0 warms up */
        cl_event ev;
        CL_TRY(clEnqueueNDRangeKernel(q, k, 1, NULL, &global, &local, 0, NULL, &ev),
               "clEnqueueNDRangeKernel");
        CL_TRY(clWaitForEvents(1, &ev), "clWaitForEvents");
        cl_ulong t0 = 0, t1 = 0;
        clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_START, sizeof t0, &t0, NULL);
        clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_END, sizeof t1, &t1, NULL);
        clReleaseEvent(ev);
        const double flop = (double)global * DEV_ITERS * CHAINS * 8 * 2;
        const double rate = t1 > t0 ? flop / (1e-9 * (double)(t1 - t0)) : 0.0;
        if (r > 0 && rate > best)
            best = rate;
    }
done:
    if (out)
        clReleaseMemObject(out);
    if (k)
        clReleaseKernel(k);
    if (prog)
        clReleaseProgram(prog);
    if (q)
        clReleaseCommandQueue(q);
    if (ctx)
        clReleaseContext(ctx);
    return best;
}

int main(int argc, char **argv)
{
    int rounds = 3;
    if (argc > 2 || (argc == 2 && (rounds = atoi(argv[1])) < 1)) {
        fprintf(stderr, "usage: bench-peak [ROUNDS]\n");
        return 2;
    }
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    if (cores < 1 || cores > 64)
        cores = cores < 1 ? 1 : 64;
    int wide = 0;
#if defined(__x86_64__)
    __builtin_cpu_init();
    wide = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
    double one = 0.0, all = 0.0, mix = 0.0;
    for (int r = 0; r < rounds; ++r) {
        const double a = host_peak(1, wide, 0), b = host_peak((int)cores, wide, 0);
        const double c = wide ? host_peak((int)cores, wide, 1) : 0.0;
        one = a > one ? a : one;
        all = b > all ? b : all;
        mix = c > mix ? c : mix;
    }
    printf("{\"what\": \"host\", \"isa\": \"%s\", \"cores\": %ld, \"gflops_one_core\": %.1f, "
           "\"gflops_all_cores\": %.1f, \"gflops_all_cores_fma_add\": %.1f}\n",
           wide ? "avx2-fma" : "sse", cores, 1e-9 * one, 1e-9 * all, 1e-9 * mix);
#if defined(__x86_64__)
    if (__builtin_cpu_supports("avx")) {
        unsigned a = 0, b = 0, c = 0, d = 0;
        __get_cpuid(1, &a, &b, &c, &d);
        const unsigned fam = ((a >> 8) & 15) + ((a >> 8 & 15) == 15 ? (a >> 20) & 255 : 0);
        const unsigned model = ((a >> 4) & 15) | ((a >> 8 & 15) >= 6 ? (a >> 12) & 0xf0 : 0);
        double hz = 0, y = 0, x = 0;
        for (int r = 0; r < rounds; ++r) {
            const double h = clock_hz(), yr = wide ? add_rate(1) : 0.0, xr = add_rate(0);
            hz = h > hz ? h : hz, y = yr > y ? yr : y, x = xr > x ? xr : x;
        }
        /* 8-wide FLOP rate over 4-wide: 2 on a 256-bit datapath, 1 on 128 */
        const double ratio = x > 0 ? 2.0 * y / x : 0.0;
        printf("{\"what\": \"width\", \"cpu_family\": %u, \"cpu_model\": %u, "
               "\"clock_ghz\": %.2f, \"add8_per_cycle\": %.2f, \"add4_per_cycle\": %.2f, "
               "\"fp_datapath_bits\": %d}\n",
               fam, model, 1e-9 * hz, y / hz, x / hz, ratio > 1.5 ? 256 : 128);
    }
#endif
    char name[256];
    const double dev = device_peak(rounds, name, sizeof name);
    printf("{\"what\": \"device\", \"device\": \"%s\", \"gflops\": %.1f}\n", name, 1e-9 * dev);
    return one > 0.0 && all > 0.0 && dev > 0.0 ? 0 : 1;
}
