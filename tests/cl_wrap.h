/* cl_wrap.h: fault injection into OpenCL calls (see cl_wrap.c). */
#ifndef GLINT_TEST_CL_WRAP_H
#define GLINT_TEST_CL_WRAP_H
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

typedef struct cl_wrap_state {
    long fail_build, fail_buffer, fail_enqueue; /* n > 0: the n-th next call fails */
    long build_calls, buffer_calls, enqueue_calls;
} cl_wrap_state;
extern cl_wrap_state cl_wrap;
#endif
