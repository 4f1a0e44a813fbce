/* cl_wrap.c: link-time wrappers (-Wl,--wrap=...) around a few OpenCL entry
 * points, for fault injection in tests. Each passes through to the real
 * function unless its fail counter says the n-th call must fail. */
#include "cl_wrap.h"

cl_int __real_clBuildProgram(cl_program, cl_uint, const cl_device_id *, const char *,
                             void(CL_CALLBACK *)(cl_program, void *), void *);
cl_mem __real_clCreateBuffer(cl_context, cl_mem_flags, size_t, void *, cl_int *);
cl_int __real_clEnqueueNDRangeKernel(cl_command_queue, cl_kernel, cl_uint, const size_t *,
                                     const size_t *, const size_t *, cl_uint, const cl_event *,
                                     cl_event *);

cl_wrap_state cl_wrap = {0};

/* true when this call (counted from 1) is the one to fail */
static int hit(_Atomic long *countdown)
{
    if (*countdown <= 0)
        return 0;
    return --*countdown == 0;
}

cl_int __wrap_clBuildProgram(cl_program p, cl_uint n, const cl_device_id *d, const char *opt,
                             void(CL_CALLBACK *cb)(cl_program, void *), void *user)
{
    cl_wrap.build_calls++;
    if (hit(&cl_wrap.fail_build))
        return CL_BUILD_PROGRAM_FAILURE;
    return __real_clBuildProgram(p, n, d, opt, cb, user);
}

cl_mem __wrap_clCreateBuffer(cl_context c, cl_mem_flags f, size_t size, void *host, cl_int *err)
{
    cl_wrap.buffer_calls++;
    if (hit(&cl_wrap.fail_buffer)) {
        if (err)
            *err = CL_MEM_OBJECT_ALLOCATION_FAILURE;
        return NULL;
    }
    return __real_clCreateBuffer(c, f, size, host, err);
}

cl_int __wrap_clEnqueueNDRangeKernel(cl_command_queue q, cl_kernel k, cl_uint dim,
                                     const size_t *off, const size_t *gs, const size_t *ls,
                                     cl_uint nw, const cl_event *wl, cl_event *ev)
{
    cl_wrap.enqueue_calls++;
    if (hit(&cl_wrap.fail_enqueue))
        return CL_OUT_OF_RESOURCES;
    return __real_clEnqueueNDRangeKernel(q, k, dim, off, gs, ls, nw, wl, ev);
}
