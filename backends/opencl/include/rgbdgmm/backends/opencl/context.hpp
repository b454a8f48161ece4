// rgbdgmm/backends/opencl/context.hpp - one OpenCL context per device and
// process, and the programs compiled in it.
//
// Programs are built once per context (shared by every engine on the
// device) and cached under (source hash and length, options, device name,
// driver version), so a second engine of the same policy compiles nothing.
// A build failure throws opencl::Error with the build log.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "rgbdgmm/backends/opencl/device.hpp"
#include "rgbdgmm/backends/opencl/error.hpp"
#include "rgbdgmm/backends/opencl/handle.hpp"
#include "rgbdgmm/state.hpp"

namespace rgbdgmm {
namespace opencl {
/// A context on one device and the programs built in it. One per device per
/// process (context_for), shared by every engine on that device.
class Context {
public:
    explicit Context(const DeviceInfo& info) : info_(info)
    {
        cl_int st = CL_SUCCESS;
        const cl_context_properties props[] = {CL_CONTEXT_PLATFORM,
                                               reinterpret_cast<cl_context_properties>(info.platform_id), 0};
        context_.reset(clCreateContext(props, 1, &info.id, nullptr, nullptr, &st));
        check(st, "clCreateContext");
    }
    cl_context get() const { return context_.get(); }
    cl_device_id device() const { return info_.id; }
    const DeviceInfo& info() const { return info_; }

    /// The program built from `source` with `options`, built on first use.
    /// The returned handle is owned by the context (valid while it lives).
    cl_program program(const std::string& source, const std::string& options)
    {
        const std::uint64_t hash = rgbdgmm::detail::fnv1a(rgbdgmm::detail::fnv1a_start, source.data(), source.size());
        const std::string key = std::to_string(hash) + "|" + std::to_string(source.size()) + "|" + options + "|" +
                                info_.name + "|" + info_.driver;
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = programs_.find(key);
        if (it != programs_.end()) return it->second.get();
        cl_int st = CL_SUCCESS;
        const char* text = source.c_str();
        const std::size_t length = source.size();
        detail::Program prog(clCreateProgramWithSource(context_.get(), 1, &text, &length, &st));
        check(st, "clCreateProgramWithSource");
        st = clBuildProgram(prog.get(), 1, &info_.id, options.c_str(), nullptr, nullptr);
        if (st != CL_SUCCESS) {
            std::size_t n = 0;
            clGetProgramBuildInfo(prog.get(), info_.id, CL_PROGRAM_BUILD_LOG, 0, nullptr, &n);
            std::string log(n, '\0');
            if (n > 0) clGetProgramBuildInfo(prog.get(), info_.id, CL_PROGRAM_BUILD_LOG, n, log.data(), nullptr);
            throw Error("rgbdgmm: building the OpenCL program for " + info_.name + " with options \"" + options +
                            "\" failed (" + error_name(st) + "); build log:\n" + log,
                        st);
        }
        ++builds_;
        cl_program raw = prog.get();
        programs_.emplace(key, std::move(prog));
        return raw;
    }
    /// How many programs this context has compiled (the cache's misses).
    int builds() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return builds_;
    }

private:
    DeviceInfo info_;
    detail::ContextHandle context_;
    mutable std::mutex mutex_;
    std::map<std::string, detail::Program> programs_;
    int builds_ = 0;
};

/// The process-wide context of a device.
inline std::shared_ptr<Context> context_for(const DeviceInfo& info)
{
    static std::mutex mutex;
    static std::map<cl_device_id, std::shared_ptr<Context>> contexts;
    std::lock_guard<std::mutex> lock(mutex);
    std::shared_ptr<Context>& c = contexts[info.id];
    if (!c) c = std::make_shared<Context>(info);
    return c;
}

}  // namespace opencl
}  // namespace rgbdgmm
