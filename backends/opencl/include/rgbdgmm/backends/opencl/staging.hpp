// rgbdgmm/backends/opencl/staging.hpp - device buffers, and device buffers
// paired with pinned host staging (CL_MEM_ALLOC_HOST_PTR, mapped once for
// the buffer's life): the host side of every frame's uploads and downloads.
#pragma once

#include <algorithm>
#include <cstddef>

#include "rgbdgmm/backends/opencl/error.hpp"
#include "rgbdgmm/backends/opencl/handle.hpp"

namespace rgbdgmm {
namespace opencl {
namespace detail {

/// A device buffer of `bytes` (at least 4: OpenCL refuses empty buffers).
inline Mem make_buffer(cl_context ctx, cl_mem_flags flags, std::size_t bytes)
{
    cl_int st = CL_SUCCESS;
    Mem m(clCreateBuffer(ctx, flags, std::max<std::size_t>(bytes, 4), nullptr, &st));
    check(st, "clCreateBuffer");
    return m;
}

/// A device buffer and its pinned host staging, mapped for the buffer's life.
struct Staged {
    Mem device;
    Mem pinned;
    void* host = nullptr;
    std::size_t bytes = 0;
    cl_command_queue map_queue = nullptr;

    void create(cl_context ctx, cl_command_queue q, std::size_t n, bool to_device)
    {
        bytes = n;
        map_queue = q;
        device = make_buffer(ctx, CL_MEM_READ_WRITE, n);
        pinned = make_buffer(ctx, CL_MEM_ALLOC_HOST_PTR | (to_device ? CL_MEM_READ_ONLY : CL_MEM_WRITE_ONLY), n);
        cl_int st = CL_SUCCESS;
        host = clEnqueueMapBuffer(q, pinned.get(), CL_TRUE, to_device ? CL_MAP_WRITE : CL_MAP_READ, 0,
                                  std::max<std::size_t>(n, 4), 0, nullptr, nullptr, &st);
        check(st, "clEnqueueMapBuffer");
    }
    void release()
    {
        if (host && pinned) {
            clEnqueueUnmapMemObject(map_queue, pinned.get(), host, 0, nullptr, nullptr);
            clFinish(map_queue);
        }
        host = nullptr;
    }
};

}  // namespace detail
}  // namespace opencl
}  // namespace rgbdgmm
