// rgbdgmm/backends/opencl/handle.hpp - owning handles for cl_* objects, so
// every OpenCL object is released once, also when a constructor throws.
#pragma once

#include "rgbdgmm/backends/opencl/error.hpp"

namespace rgbdgmm {
namespace opencl {
namespace detail {

/// Owning handle for a cl_* object (retain/release by the given functions).
template <class T, cl_int (*Release)(T)>
class Handle {
public:
    Handle() = default;
    explicit Handle(T h) : h_(h) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& o) noexcept : h_(o.h_) { o.h_ = nullptr; }
    Handle& operator=(Handle&& o) noexcept
    {
        if (this != &o) {
            reset();
            h_ = o.h_;
            o.h_ = nullptr;
        }
        return *this;
    }
    ~Handle() { reset(); }
    void reset(T h = nullptr)
    {
        if (h_) Release(h_);
        h_ = h;
    }
    T get() const { return h_; }
    explicit operator bool() const { return h_ != nullptr; }

private:
    T h_ = nullptr;
};

using Mem = Handle<cl_mem, clReleaseMemObject>;
using Kernel = Handle<cl_kernel, clReleaseKernel>;
using Queue = Handle<cl_command_queue, clReleaseCommandQueue>;
using Event = Handle<cl_event, clReleaseEvent>;
using Program = Handle<cl_program, clReleaseProgram>;
using ContextHandle = Handle<cl_context, clReleaseContext>;

}  // namespace detail
}  // namespace opencl
}  // namespace rgbdgmm
