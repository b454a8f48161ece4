// rgbdgmm/backends/opencl/kernel_args.hpp - kernel arguments in one call, in
// the order of the kernel's parameter list.
#pragma once

#include <type_traits>

#include "rgbdgmm/backends/opencl/error.hpp"

namespace rgbdgmm {
namespace opencl {

/// set_args(k, a0, a1, ...) sets argument i of `k` to the i-th value, by
/// value (a cl_mem, a scalar or a struct laid out as in OpenCL C).
template <class... Args>
void set_args(cl_kernel k, const Args&... args)
{
    static_assert((std::is_trivially_copyable_v<Args> && ...), "OpenCL kernel arguments are copied byte for byte");
    cl_uint index = 0;
    (check(clSetKernelArg(k, index++, sizeof(Args), &args), "clSetKernelArg"), ...);
}

}  // namespace opencl
}  // namespace rgbdgmm
