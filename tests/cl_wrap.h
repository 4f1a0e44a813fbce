/* cl_wrap.h: fault injection into OpenCL calls (see cl_wrap.c). */
#ifndef GLINT_TEST_CL_WRAP_H
#define GLINT_TEST_CL_WRAP_H
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

/* Atomic: the wrappers also run under tests/test_threads.c, where two
 * contexts call OpenCL at once. */
typedef struct cl_wrap_state {
    _Atomic long fail_build, fail_buffer, fail_enqueue; /* n > 0: the n-th next call fails */
    _Atomic long build_calls, buffer_calls, enqueue_calls;
} cl_wrap_state;
extern cl_wrap_state cl_wrap;
#endif
