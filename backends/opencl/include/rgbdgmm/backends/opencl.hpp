// rgbdgmm/backends/opencl.hpp - the OpenCL backend: one work-item per pixel
// running the shared kernel/*.h text, the model kept on the device.
//
//   rgbdgmm::Segmenter<P, rgbdgmm::OpenCLBackend> seg(640, 480);   // synchronous
//
//   rgbdgmm::opencl::PipelinedSegmenter<P> pipe(640, 480);          // overlapped: the same
//                                                                    // Segmenter, submit/receive
//   for (each frame) {
//       if (pipe.full()) use(pipe.receive());   // oldest frame's result, in order
//       pipe.submit(colour, depth);
//   }
//   while (pipe.in_flight()) use(pipe.receive());
//
// Bit-exact. The kernels (backends/opencl/kernels/rgbdgmm.cl) are thin
// wrappers around include/rgbdgmm/kernel/, embedded with it into a generated
// header at build time (cmake/embed_kernels.cmake), so nothing is read from
// disk at run time. The source starts with `#pragma OPENCL FP_CONTRACT OFF`;
// the program is built with -cl-fp32-correctly-rounded-divide-sqrt where the
// device supports it; never with fast/relaxed math. A device whose
// CL_DEVICE_SINGLE_FP_CONFIG lacks round-to-nearest, denormals or correctly
// rounded divide/sqrt is refused (std::runtime_error naming what is missing)
// unless Options::require_bit_exact is false; then Engine::bit_exact() and
// DeviceInfo::bit_exact say false, and its results must not be compared.
//
// Device choice (Options::platform / Options::device, else the environment):
//   RGBDGMM_OPENCL_DEVICE="P:D"   platform P, device D (indices as list_devices() gives)
//   RGBDGMM_OPENCL_DEVICE="N"     the N-th device of list_devices()
//   RGBDGMM_OPENCL_DEVICE="text"  the first device whose "platform / name" contains text
//   default: the first GPU, else the first device.
// opencl::list_devices() (or `rgbdgmm::opencl::print_devices(std::cout)`) lists them.
//
// Programs are built once per context (one context per device, shared by
// every engine in the process) and cached under (source hash, options,
// device name, driver version). A build failure throws opencl::Error with
// the build log.
//
// State. The model lives in device buffers in exactly the layout of
// state.hpp / kernel/state.h; state() downloads it, set_state() uploads it,
// so a model moves between backends unchanged.
//
// Pipeline (Fig. 4(a) of the paper). Each engine owns three in-order queues
// (upload, compute, download) and `pipeline_depth` slots of pinned
// (CL_MEM_ALLOC_HOST_PTR, mapped once) input and output staging plus device
// frame buffers. submit() packs the frame into a free slot's staging and
// enqueues: upload -> colour stage -> depth stage -> fusion -> download,
// linked by events, and returns at once; so while frame i computes, frame
// i+1 uploads and frame i-1's masks download. receive() waits for the oldest
// frame and hands its result over. Frames run on the compute queue in the
// order submitted; the model is updated by each in turn, so the results are
// those of the synchronous path (which is submit + receive).
//
// Streams. Each engine (each Segmenter / PipelinedSegmenter) has its own
// queues, buffers and kernel objects and only shares the context and the
// compiled program, so several cameras on one device never wait on each
// other's frames. One engine is used by one thread at a time; different
// engines may be used from different threads.
//
// Stages are separate kernels (colour mixture, depth mixture, fusion).
//
// Registration (engine_contract.hpp: process_registered and
// process_raw_registered, used by a calibrated Segmenter) runs on the device
// too: the passes of kernel/registration.h as kernels of their own (scatter,
// claim, resolve; rgbdgmm_reg_params by value, its layout being 19 four-byte
// members in both languages), enqueued on the compute queue between the
// depth mixture and fusion (foreground order) or before the mixtures
// (raw-depth order), after zkey/winner are filled with RGBDGMM_REG_NONE. The
// lookup table is uploaded once per engine and Registration. The registered
// planes download with the masks. These calls are synchronous; the pipelined
// path (submit/receive, PipelinedSegmenter) takes frames on one grid only.
#pragma once

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#if defined(__APPLE__)
#include <OpenCL/cl.h>
#else
#include <CL/cl.h>
#endif

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rgbdgmm/backends/opencl_kernel_headers.hpp"   // generated: kernel/*.h
#include "rgbdgmm/backends/opencl_kernel_wrappers.hpp"  // generated: kernels/rgbdgmm.cl
#include "rgbdgmm/frame.hpp"
#include "rgbdgmm/kernel/registration.h"
#include "rgbdgmm/params.hpp"
#include "rgbdgmm/policy.hpp"
#include "rgbdgmm/registration.hpp"
#include "rgbdgmm/segmenter.hpp"
#include "rgbdgmm/state.hpp"

namespace rgbdgmm {
namespace opencl {

/// An OpenCL call failed; code() is the cl_int status.
class Error : public std::runtime_error {
public:
    Error(const std::string& what, cl_int code) : std::runtime_error(what), code_(code) {}
    cl_int code() const { return code_; }

private:
    cl_int code_;
};

inline const char* error_name(cl_int e)
{
    switch (e) {
    case CL_SUCCESS: return "CL_SUCCESS";
    case CL_DEVICE_NOT_FOUND: return "CL_DEVICE_NOT_FOUND";
    case CL_DEVICE_NOT_AVAILABLE: return "CL_DEVICE_NOT_AVAILABLE";
    case CL_COMPILER_NOT_AVAILABLE: return "CL_COMPILER_NOT_AVAILABLE";
    case CL_MEM_OBJECT_ALLOCATION_FAILURE: return "CL_MEM_OBJECT_ALLOCATION_FAILURE";
    case CL_OUT_OF_RESOURCES: return "CL_OUT_OF_RESOURCES";
    case CL_OUT_OF_HOST_MEMORY: return "CL_OUT_OF_HOST_MEMORY";
    case CL_BUILD_PROGRAM_FAILURE: return "CL_BUILD_PROGRAM_FAILURE";
    case CL_MAP_FAILURE: return "CL_MAP_FAILURE";
    case CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST: return "CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST";
    case CL_INVALID_VALUE: return "CL_INVALID_VALUE";
    case CL_INVALID_DEVICE: return "CL_INVALID_DEVICE";
    case CL_INVALID_CONTEXT: return "CL_INVALID_CONTEXT";
    case CL_INVALID_COMMAND_QUEUE: return "CL_INVALID_COMMAND_QUEUE";
    case CL_INVALID_MEM_OBJECT: return "CL_INVALID_MEM_OBJECT";
    case CL_INVALID_BUILD_OPTIONS: return "CL_INVALID_BUILD_OPTIONS";
    case CL_INVALID_PROGRAM: return "CL_INVALID_PROGRAM";
    case CL_INVALID_PROGRAM_EXECUTABLE: return "CL_INVALID_PROGRAM_EXECUTABLE";
    case CL_INVALID_KERNEL_NAME: return "CL_INVALID_KERNEL_NAME";
    case CL_INVALID_KERNEL: return "CL_INVALID_KERNEL";
    case CL_INVALID_ARG_INDEX: return "CL_INVALID_ARG_INDEX";
    case CL_INVALID_ARG_VALUE: return "CL_INVALID_ARG_VALUE";
    case CL_INVALID_ARG_SIZE: return "CL_INVALID_ARG_SIZE";
    case CL_INVALID_KERNEL_ARGS: return "CL_INVALID_KERNEL_ARGS";
    case CL_INVALID_WORK_GROUP_SIZE: return "CL_INVALID_WORK_GROUP_SIZE";
    case CL_INVALID_EVENT_WAIT_LIST: return "CL_INVALID_EVENT_WAIT_LIST";
    case CL_INVALID_EVENT: return "CL_INVALID_EVENT";
    case CL_INVALID_BUFFER_SIZE: return "CL_INVALID_BUFFER_SIZE";
    case CL_INVALID_GLOBAL_WORK_SIZE: return "CL_INVALID_GLOBAL_WORK_SIZE";
    case -1001: return "CL_PLATFORM_NOT_FOUND_KHR (no OpenCL platform installed)";
    default: return "an OpenCL error";
    }
}

inline void check(cl_int status, const char* what)
{
    if (status != CL_SUCCESS)
        throw Error(std::string("rgbdgmm: OpenCL ") + what + " failed: " + error_name(status) + " (" +
                        std::to_string(status) + ")",
                    status);
}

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

inline std::string device_string(cl_device_id d, cl_device_info what)
{
    std::size_t n = 0;
    check(clGetDeviceInfo(d, what, 0, nullptr, &n), "clGetDeviceInfo");
    std::string s(n, '\0');
    check(clGetDeviceInfo(d, what, n, s.data(), nullptr), "clGetDeviceInfo");
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

inline std::string platform_string(cl_platform_id p, cl_platform_info what)
{
    std::size_t n = 0;
    check(clGetPlatformInfo(p, what, 0, nullptr, &n), "clGetPlatformInfo");
    std::string s(n, '\0');
    check(clGetPlatformInfo(p, what, n, s.data(), nullptr), "clGetPlatformInfo");
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

/// 64-bit FNV-1a, the source part of the program cache key.
inline std::uint64_t fnv1a(const std::string& s)
{
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

inline std::string lower(std::string s)
{
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace detail

/// One device as list_devices() reports it.
struct DeviceInfo {
    int platform = 0;          ///< index of its platform
    int device = 0;            ///< index within the platform
    int index = 0;             ///< index in list_devices()
    std::string platform_name;
    std::string name;
    std::string vendor;
    std::string version;       ///< CL_DEVICE_VERSION
    std::string driver;        ///< CL_DRIVER_VERSION
    bool gpu = false;
    /// Round-to-nearest, denormals and correctly rounded divide/sqrt (single precision).
    bool bit_exact = false;
    /// What bit-exact mode lacks here (empty when bit_exact).
    std::string missing;
    cl_device_id id = nullptr;
    cl_platform_id platform_id = nullptr;
};

/// Every device of every platform, in platform order.
inline std::vector<DeviceInfo> list_devices()
{
    std::vector<DeviceInfo> out;
    cl_uint np = 0;
    const cl_int st = clGetPlatformIDs(0, nullptr, &np);
    if (st == -1001 || np == 0) return out;  // -1001: CL_PLATFORM_NOT_FOUND_KHR, no ICD at all
    check(st, "clGetPlatformIDs");
    std::vector<cl_platform_id> platforms(np);
    check(clGetPlatformIDs(np, platforms.data(), nullptr), "clGetPlatformIDs");
    for (cl_uint p = 0; p < np; ++p) {
        cl_uint nd = 0;
        const cl_int s = clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, 0, nullptr, &nd);
        if (s == CL_DEVICE_NOT_FOUND || nd == 0) continue;
        check(s, "clGetDeviceIDs");
        std::vector<cl_device_id> devices(nd);
        check(clGetDeviceIDs(platforms[p], CL_DEVICE_TYPE_ALL, nd, devices.data(), nullptr), "clGetDeviceIDs");
        for (cl_uint d = 0; d < nd; ++d) {
            DeviceInfo info;
            info.platform = static_cast<int>(p);
            info.device = static_cast<int>(d);
            info.index = static_cast<int>(out.size());
            info.id = devices[d];
            info.platform_id = platforms[p];
            info.platform_name = detail::platform_string(platforms[p], CL_PLATFORM_NAME);
            info.name = detail::device_string(devices[d], CL_DEVICE_NAME);
            info.vendor = detail::device_string(devices[d], CL_DEVICE_VENDOR);
            info.version = detail::device_string(devices[d], CL_DEVICE_VERSION);
            info.driver = detail::device_string(devices[d], CL_DRIVER_VERSION);
            cl_device_type type = 0;
            check(clGetDeviceInfo(devices[d], CL_DEVICE_TYPE, sizeof type, &type, nullptr), "clGetDeviceInfo");
            info.gpu = (type & CL_DEVICE_TYPE_GPU) != 0;
            cl_device_fp_config fp = 0;
            check(clGetDeviceInfo(devices[d], CL_DEVICE_SINGLE_FP_CONFIG, sizeof fp, &fp, nullptr), "clGetDeviceInfo");
            if (!(fp & CL_FP_ROUND_TO_NEAREST)) info.missing += "round-to-nearest; ";
            if (!(fp & CL_FP_DENORM)) info.missing += "denormals; ";
            if (!(fp & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT)) info.missing += "correctly rounded divide/sqrt; ";
            info.bit_exact = info.missing.empty();
            out.push_back(info);
        }
    }
    return out;
}

/// One line per device: index, platform:device, type, name, bit-exact or not.
inline void print_devices(std::ostream& os)
{
    const std::vector<DeviceInfo> all = list_devices();
    if (all.empty()) os << "no OpenCL devices\n";
    for (const DeviceInfo& d : all)
        os << d.index << "  " << d.platform << ":" << d.device << "  " << (d.gpu ? "GPU" : "other") << "  "
           << d.platform_name << " / " << d.name << "  (" << d.version << ", driver " << d.driver << ")  "
           << (d.bit_exact ? "bit-exact" : "NOT bit-exact: lacks " + d.missing) << "\n";
}

/// The device Options / RGBDGMM_OPENCL_DEVICE / the default name (see the
/// header comment). Throws std::runtime_error with the device list when
/// nothing matches.
inline DeviceInfo choose_device(int platform, int device)
{
    const std::vector<DeviceInfo> all = list_devices();
    auto listing = [&] {
        std::string s;
        for (const DeviceInfo& d : all)
            s += "\n  " + std::to_string(d.index) + "  " + std::to_string(d.platform) + ":" + std::to_string(d.device) +
                 "  " + d.platform_name + " / " + d.name;
        return s.empty() ? std::string(" (none)") : s;
    };
    if (all.empty()) throw std::runtime_error("rgbdgmm: no OpenCL device found (is an ICD such as PoCL installed?)");
    if (platform >= 0 || device >= 0) {
        const int p = platform < 0 ? 0 : platform;
        const int d = device < 0 ? 0 : device;
        for (const DeviceInfo& i : all)
            if (i.platform == p && i.device == d) return i;
        throw std::runtime_error("rgbdgmm: OpenCL device " + std::to_string(p) + ":" + std::to_string(d) +
                                 " does not exist; devices:" + listing());
    }
    if (const char* env = std::getenv("RGBDGMM_OPENCL_DEVICE"); env != nullptr && *env != '\0') {
        const std::string e(env);
        const std::size_t colon = e.find(':');
        const bool digits = e.find_first_not_of("0123456789:") == std::string::npos;
        if (digits && colon != std::string::npos && colon > 0 && colon + 1 < e.size()) {
            const int p = std::atoi(e.substr(0, colon).c_str());
            const int d = std::atoi(e.substr(colon + 1).c_str());
            for (const DeviceInfo& i : all)
                if (i.platform == p && i.device == d) return i;
        } else if (digits && colon == std::string::npos) {
            const int n = std::atoi(e.c_str());
            if (n >= 0 && n < static_cast<int>(all.size())) return all[static_cast<std::size_t>(n)];
        } else {
            const std::string want = detail::lower(e);
            for (const DeviceInfo& i : all)
                if (detail::lower(i.platform_name + " / " + i.name).find(want) != std::string::npos) return i;
        }
        throw std::runtime_error("rgbdgmm: RGBDGMM_OPENCL_DEVICE=\"" + e +
                                 "\" matches no OpenCL device (use P:D, an index or part of a name); devices:" + listing());
    }
    for (const DeviceInfo& i : all)
        if (i.gpu) return i;
    return all.front();
}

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
        const std::string key = std::to_string(detail::fnv1a(source)) + "|" + std::to_string(source.size()) + "|" +
                                options + "|" + info_.name + "|" + info_.driver;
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

namespace detail {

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

template <class T>
void set_arg(cl_kernel k, cl_uint i, const T& v)
{
    check(clSetKernelArg(k, i, sizeof(T), &v), "clSetKernelArg");
}

}  // namespace detail

}  // namespace opencl

/// Backend tag: OpenCL device (see the header comment).
struct OpenCLBackend {
    static constexpr const char* name = "opencl";
    struct Options {
        int platform = -1;  ///< with device: an explicit choice; -1 = environment / default
        int device = -1;
        /// Refuse a device that cannot round like the host (see the header comment).
        bool require_bit_exact = true;
        /// Frames that may be in flight in a pipelined engine (at least 1).
        int pipeline_depth = 3;
    };

    template <class P>
    class Engine {
    public:
        Engine(int width, int height, int depth_width, int depth_height, const Options& options = {})
            : width_(width), height_(height), plane_(width * height), depth_width_(depth_width),
              depth_height_(depth_height), depth_plane_(depth_width * depth_height), options_(options)
        {
            if (P::augmented && (depth_width != width || depth_height != height))
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: the augmented B,G,R,D mixture needs depth on the "
                                            "colour grid (register raw depth first)");
            if (options.pipeline_depth < 1)
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: pipeline_depth = " +
                                            std::to_string(options.pipeline_depth) + "; expected >= 1");
            const opencl::DeviceInfo info = opencl::choose_device(options.platform, options.device);
            if (!info.bit_exact && options.require_bit_exact)
                throw std::runtime_error("rgbdgmm: OpenCL device " + info.platform_name + " / " + info.name +
                                         " cannot reproduce the host's float results (CL_DEVICE_SINGLE_FP_CONFIG lacks " +
                                         info.missing +
                                         "); choose another device or set Options::require_bit_exact = false");
            ctx_ = opencl::context_for(info);
            build();
            allocate();
        }
        ~Engine()
        {
            if (compute_) clFinish(compute_.get());
            if (upload_) clFinish(upload_.get());
            if (download_) clFinish(download_.get());
            for (Slot& s : slots_) {
                s.colour.release();
                s.depth.release();
                for (opencl::detail::Staged* o : s.outputs()) o->release();
            }
        }
        static_assert(sizeof(rgbdgmm_reg_params) == 19 * 4 && std::is_trivially_copyable_v<rgbdgmm_reg_params>,
                      "rgbdgmm_reg_params must be 19 four-byte members, as OpenCL C lays it out");
        Engine(const Engine&) = delete;
        Engine& operator=(const Engine&) = delete;

        /// Synchronous: one frame in, its result out (no frame may be in flight).
        void process(const FrameInputs& in, const FrameParams& fp, Result& out)
        {
            if (in_flight() != 0)
                throw std::logic_error("rgbdgmm: OpenCLBackend: process() while pipelined frames are in flight; "
                                       "receive them first");
            if (P::has_depth && (depth_width_ != width_ || depth_height_ != height_))
                throw std::logic_error("rgbdgmm: OpenCLBackend: depth and colour grids differ; call process_registered");
            submit(in, fp);
            receive(out);
        }

        /// Foreground order (engine_contract.hpp): the mixtures,
        /// the registration passes and fusion on the registered planes, all
        /// on the device; out.registered_* must be allocated (colour grid).
        void process_registered(const FrameInputs& in, const FrameParams& fp, const Registration& reg, Result& out)
        {
            static_assert(P::depth_mixture, "OpenCLBackend::process_registered: the policy has no depth mixture");
            synchronous_only();
            prepare(reg, depth_width_, depth_height_);
            enqueue(in, fp, Mode::foreground, reg);
            receive(out);
        }
        /// Raw-depth order (engine_contract.hpp): in.depth in the
        /// depth grid is registered on the device, converted to the policy's
        /// depth layout there, and fed to every stage of process().
        void process_raw_registered(const FrameInputs& in, const FrameParams& fp, const Registration& reg, Result& out)
        {
            static_assert(P::has_depth, "OpenCLBackend::process_raw_registered: the policy has no depth stream");
            synchronous_only();
            prepare(reg, reg.depth_width(), reg.depth_height());
            enqueue(in, fp, Mode::raw_depth, reg);
            receive(out);
        }

        /// Enqueues one frame and returns without waiting. Throws
        /// std::logic_error when pipeline_depth frames are already in flight.
        void submit(const FrameInputs& in, const FrameParams& fp)
        {
            if (P::has_depth && (depth_width_ != width_ || depth_height_ != height_))
                throw std::logic_error("rgbdgmm: OpenCLBackend: submit() takes frames on one grid; registered frames "
                                       "go through process_registered");
            enqueue(in, fp, Mode::none, nullptr);
        }

    private:
        enum class Mode { none, foreground, raw_depth };

        void synchronous_only() const
        {
            if (in_flight() != 0)
                throw std::logic_error("rgbdgmm: OpenCLBackend: a registered frame while pipelined frames are in "
                                       "flight; receive them first");
        }

        void enqueue(const FrameInputs& in, const FrameParams& fp, Mode mode, const Registration& reg)
        {
            enqueue(in, fp, mode, &reg);
        }
        void enqueue(const FrameInputs& in, const FrameParams& fp, Mode mode, const Registration* reg)
        {
            if (full())
                throw std::logic_error("rgbdgmm: OpenCLBackend: " + std::to_string(slots_.size()) +
                                       " frames in flight; receive() one before submitting more");
            Slot& s = slots_[head_ % slots_.size()];
            using opencl::check;
            using opencl::detail::set_arg;
            cl_event ev_colour = nullptr;
            cl_event ev_depth = nullptr;
            if constexpr (P::has_colour) {
                pack(in.colour, static_cast<std::uint8_t*>(s.colour.host), 3);
                check(clEnqueueWriteBuffer(upload_.get(), s.colour.device.get(), CL_FALSE, 0, s.colour.bytes,
                                           s.colour.host, 0, nullptr, &ev_colour),
                      "clEnqueueWriteBuffer");
                s.ev_up_colour.reset(ev_colour);
            }
            if constexpr (P::has_depth) {
                pack(in.depth, static_cast<std::uint8_t*>(s.depth.host), bytes_per_pixel(P::depth_layout::format));
                check(clEnqueueWriteBuffer(upload_.get(), s.depth.device.get(), CL_FALSE, 0, s.depth.bytes, s.depth.host,
                                           0, nullptr, &ev_depth),
                      "clEnqueueWriteBuffer");
                s.ev_up_depth.reset(ev_depth);
            }
            clFlush(upload_.get());

            const std::size_t global = round_up(static_cast<std::size_t>(plane_), 64);
            const std::size_t depth_global = round_up(static_cast<std::size_t>(depth_plane_), 64);
            const cl_int plane = plane_;
            const cl_int depth_plane = depth_plane_;
            cl_mem depth_in = P::has_depth ? s.depth.device.get() : dummy_.get();
            cl_event ev = nullptr;
            s.registered = mode == Mode::foreground;
            // Raw-depth order: register the uploaded frame first; the stages
            // below then read the registered frame (colour grid, same layout).
            if constexpr (P::has_depth) {
                if (mode == Mode::raw_depth) {
                    reset_keys(false);
                    enqueue_scatter(*reg, s.depth.device.get(), ev_depth);
                    cl_kernel k = resolve_depth_kernel_.get();
                    set_arg(k, 0, reg->params());
                    set_arg(k, 1, cl_int(reg->fills_cracks() ? 1 : 0));
                    set_arg(k, 2, reg_.zkey.get());
                    set_arg(k, 3, reg_.registered_mm.get());
                    set_arg(k, 4, reg_.registered_depth.get());
                    enqueue_kernel(k, reg_.colour_global, "resolve_depth", s.ev_compute);
                    depth_in = reg_.registered_depth.get();
                }
            }
            // Stage 1: colour (or augmented) mixture.
            if constexpr (P::has_colour) {
                cl_kernel k = colour_kernel_.get();
                set_arg(k, 0, colour_.weight.get());
                set_arg(k, 1, colour_.variance.get());
                set_arg(k, 2, colour_.mean.get());
                set_arg(k, 3, colour_.modes.get());
                set_arg(k, 4, s.colour.device.get());
                set_arg(k, 5, depth_in);
                set_arg(k, 6, plane);
                set_arg(k, 7, fp.colour);
                set_arg(k, 8, fp.augmented_depth_scale);
                set_arg(k, 9, s.colour_mask.device.get());
                set_arg(k, 10, s.colour_margin.device.get());
                set_arg(k, 11, s.colour_chroma.device.get());
                set_arg(k, 12, s.colour_hue.device.get());
                cl_event waits[2] = {ev_colour, ev_depth};
                const cl_uint nwait = P::augmented ? 2u : 1u;
                check(clEnqueueNDRangeKernel(compute_.get(), k, 1, nullptr, &global, nullptr, nwait, waits, &ev),
                      "clEnqueueNDRangeKernel(colour)");
                s.ev_compute.reset(ev);
            }
            // Stage 2: depth mixture.
            if constexpr (P::depth_mixture) {
                cl_kernel k = depth_kernel_.get();
                set_arg(k, 0, depth_.weight.get());
                set_arg(k, 1, depth_.variance.get());
                set_arg(k, 2, depth_.mean.get());
                set_arg(k, 3, depth_.modes.get());
                set_arg(k, 4, depth_in);
                set_arg(k, 5, depth_plane);
                set_arg(k, 6, fp.depth);
                set_arg(k, 7, s.depth_mask.device.get());
                set_arg(k, 8, s.depth_margin.device.get());
                check(clEnqueueNDRangeKernel(compute_.get(), k, 1, nullptr, &depth_global, nullptr, 1, &ev_depth, &ev),
                      "clEnqueueNDRangeKernel(depth)");
                s.ev_compute.reset(ev);
                // Foreground order: the depth foreground into the colour grid.
                if (mode == Mode::foreground) {
                    reset_keys(true);
                    enqueue_scatter(*reg, s.depth.device.get(), nullptr);
                    cl_kernel c = claim_kernel_.get();
                    set_arg(c, 0, reg_.target.get());
                    set_arg(c, 1, reg_.zbits.get());
                    set_arg(c, 2, reg_.zkey.get());
                    set_arg(c, 3, reg_.winner.get());
                    set_arg(c, 4, cl_int(reg_.depth_pixels));
                    enqueue_kernel(c, reg_.depth_global, "claim", s.ev_compute);
                    cl_kernel r = resolve_kernel_.get();
                    set_arg(r, 0, reg->params());
                    set_arg(r, 1, cl_int(reg->fills_cracks() ? 1 : 0));
                    set_arg(r, 2, reg_.zkey.get());
                    set_arg(r, 3, reg_.winner.get());
                    set_arg(r, 4, s.depth_mask.device.get());
                    set_arg(r, 5, s.depth_margin.device.get());
                    set_arg(r, 6, s.registered_mm.device.get());
                    set_arg(r, 7, s.registered_mask.device.get());
                    set_arg(r, 8, s.registered_margin.device.get());
                    enqueue_kernel(r, reg_.colour_global, "resolve", s.ev_compute);
                }
            }
            // Stage 3: the frame's counts, then fusion (on the registered
            // planes in the foreground order).
            if constexpr (P::fuses) {
                const bool registered = mode == Mode::foreground;
                cl_mem depth_mask = registered ? s.registered_mask.device.get() : s.depth_mask.device.get();
                cl_mem depth_margin = registered ? s.registered_margin.device.get() : s.depth_margin.device.get();
                // Without counting, the counts stay the zeros clear() left: a share of 0.
                if constexpr (P::counts_frame) {
                    const cl_uint zero = 0;
                    opencl::check(clEnqueueFillBuffer(compute_.get(), fusion_counts_.get(), &zero, sizeof zero, 0,
                                                      2 * sizeof zero, 0, nullptr, nullptr),
                                  "clEnqueueFillBuffer(fusion counts)");
                    cl_kernel c = count_kernel_.get();
                    set_arg(c, 0, s.colour_mask.device.get());
                    set_arg(c, 1, depth_margin);
                    set_arg(c, 2, fusion_counts_.get());
                    set_arg(c, 3, plane);
                    set_arg(c, 4, cl_int(count_global_));
                    enqueue_kernel(c, count_global_, "fusion_count", s.ev_compute);
                }
                cl_kernel k = registered ? fuse_registered_kernel_.get() : fuse_kernel_.get();
                set_arg(k, 0, s.colour_mask.device.get());
                set_arg(k, 1, s.colour_margin.device.get());
                set_arg(k, 2, s.colour_chroma.device.get());
                set_arg(k, 3, s.colour_hue.device.get());
                set_arg(k, 4, depth_mask);
                set_arg(k, 5, depth_margin);
                set_arg(k, 6, registered ? s.registered_mm.device.get() : depth_in);
                set_arg(k, 7, fusion_counts_.get());
                set_arg(k, 8, fusion_counter_.get());
                set_arg(k, 9, fusion_output_.get());
                set_arg(k, 10, s.fused_mask.device.get());
                set_arg(k, 11, plane);
                enqueue_kernel(k, global, registered ? "fuse_registered" : "fuse", s.ev_compute);
            }
            clFlush(compute_.get());

            // Download every output of this slot once the frame is computed.
            cl_event done = s.ev_compute.get();
            cl_event last = nullptr;
            for (opencl::detail::Staged* o : s.outputs()) {
                if (o->bytes == 0) continue;
                if (!s.registered && (o == &s.registered_mm || o == &s.registered_mask || o == &s.registered_margin))
                    continue;
                cl_event e = nullptr;
                check(clEnqueueReadBuffer(download_.get(), o->device.get(), CL_FALSE, 0, o->bytes, o->host, 1, &done, &e),
                      "clEnqueueReadBuffer");
                if (last) clReleaseEvent(last);
                last = e;
            }
            s.ev_download.reset(last);
            clFlush(download_.get());
            s.busy = true;
            ++head_;
        }

        /// One launch on the compute queue; `last` becomes its event.
        void enqueue_kernel(cl_kernel k, std::size_t global, const char* what, opencl::detail::Event& last)
        {
            cl_event ev = nullptr;
            opencl::check(clEnqueueNDRangeKernel(compute_.get(), k, 1, nullptr, &global, nullptr, 0, nullptr, &ev),
                          what);
            last.reset(ev);
        }
        /// Pass 0 on the compute queue: no sample yet.
        void reset_keys(bool with_winner)
        {
            const cl_uint none = RGBDGMM_REG_NONE;
            const std::size_t bytes = reg_.colour_pixels * sizeof(cl_uint);
            opencl::check(clEnqueueFillBuffer(compute_.get(), reg_.zkey.get(), &none, sizeof none, 0, bytes, 0, nullptr,
                                              nullptr),
                          "clEnqueueFillBuffer(zkey)");
            if (with_winner)
                opencl::check(clEnqueueFillBuffer(compute_.get(), reg_.winner.get(), &none, sizeof none, 0, bytes, 0,
                                                  nullptr, nullptr),
                              "clEnqueueFillBuffer(winner)");
        }
        /// Pass 1 over the depth grid, after the upload `after` (if any).
        void enqueue_scatter(const Registration& reg, cl_mem depth, cl_event after)
        {
            cl_kernel k = scatter_kernel_.get();
            using opencl::detail::set_arg;
            set_arg(k, 0, reg.params());
            set_arg(k, 1, reg_.dir_x.get());
            set_arg(k, 2, reg_.dir_y.get());
            set_arg(k, 3, reg_.dir_z.get());
            set_arg(k, 4, depth);
            set_arg(k, 5, reg_.mm.get());
            set_arg(k, 6, reg_.target.get());
            set_arg(k, 7, reg_.zbits.get());
            set_arg(k, 8, reg_.zkey.get());
            set_arg(k, 9, cl_int(reg_.depth_pixels));
            const std::size_t global = reg_.depth_global;
            opencl::check(clEnqueueNDRangeKernel(compute_.get(), k, 1, nullptr, &global, nullptr, after ? 1u : 0u,
                                                 after ? &after : nullptr, nullptr),
                          "clEnqueueNDRangeKernel(scatter)");
        }

        /// Device buffers for `reg` (built on its first use, kept while the
        /// same Registration comes back), the registered output planes, and
        /// depth upload staging of depth_w x depth_h.
        void prepare(const Registration& reg, int depth_w, int depth_h)
        {
            if (reg.is_identity())
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: an identity registration needs no passes "
                                            "(the Segmenter runs such data unregistered)");
            if (reg.colour_width() != width_ || reg.colour_height() != height_ || reg.depth_width() != depth_w ||
                reg.depth_height() != depth_h)
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: the registration's sizes do not match the engine's");
            if (reg_.owner == &reg) return;
            using opencl::detail::make_buffer;
            cl_context c = ctx_->get();
            const std::size_t nd = reg.depth_pixels();
            const std::size_t nc = reg.colour_pixels();
            reg_.depth_pixels = nd;
            reg_.colour_pixels = nc;
            reg_.depth_global = round_up(nd, 64);
            reg_.colour_global = round_up(nc, 64);
            auto upload = [&](opencl::detail::Mem& m, const std::vector<float>& v) {
                m = make_buffer(c, CL_MEM_READ_ONLY, v.size() * sizeof(float));
                opencl::check(clEnqueueWriteBuffer(compute_.get(), m.get(), CL_TRUE, 0, v.size() * sizeof(float), v.data(),
                                                   0, nullptr, nullptr),
                              "clEnqueueWriteBuffer(registration table)");
            };
            upload(reg_.dir_x, reg.dir_x());
            upload(reg_.dir_y, reg.dir_y());
            upload(reg_.dir_z, reg.dir_z());
            reg_.mm = make_buffer(c, CL_MEM_READ_WRITE, nd * sizeof(float));
            reg_.target = make_buffer(c, CL_MEM_READ_WRITE, nd * sizeof(cl_uint));
            reg_.zbits = make_buffer(c, CL_MEM_READ_WRITE, nd * sizeof(cl_uint));
            reg_.zkey = make_buffer(c, CL_MEM_READ_WRITE, nc * sizeof(cl_uint));
            reg_.winner = make_buffer(c, CL_MEM_READ_WRITE, nc * sizeof(cl_uint));
            reg_.registered_mm = make_buffer(c, CL_MEM_READ_WRITE, nc * sizeof(float));
            reg_.registered_depth = make_buffer(c, CL_MEM_READ_WRITE, nc * bytes_per_pixel(P::depth_layout::format));
            const std::size_t depth_bytes = nd * bytes_per_pixel(P::depth_layout::format);
            for (Slot& s : slots_) {
                if (s.depth.bytes != depth_bytes) {
                    s.depth.release();
                    s.depth.create(c, upload_.get(), depth_bytes, true);
                }
                if (P::depth_mixture && s.registered_mm.bytes == 0) {
                    s.registered_mm.create(c, download_.get(), nc * sizeof(float), false);
                    s.registered_mask.create(c, download_.get(), nc, false);
                    s.registered_margin.create(c, download_.get(), nc * sizeof(float), false);
                }
            }
            reg_.owner = &reg;
        }

    public:
        /// Waits for the oldest frame in flight and copies its result into out
        /// (planes allocated as Segmenter allocates them).
        void receive(Result& out)
        {
            if (in_flight() == 0) throw std::logic_error("rgbdgmm: OpenCLBackend: receive() with no frame in flight");
            Slot& s = slots_[tail_ % slots_.size()];
            cl_event e = s.ev_download.get();
            opencl::check(clWaitForEvents(1, &e), "clWaitForEvents");
            auto copy = [](const opencl::detail::Staged& from, auto& plane) {
                if (from.bytes) std::memcpy(plane.data.data(), from.host, from.bytes);
            };
            if constexpr (P::has_colour) {
                copy(s.colour_mask, out.colour_mask);
                copy(s.colour_margin, out.colour_margin);
                copy(s.colour_chroma, out.colour_chroma);
                copy(s.colour_hue, out.colour_hue);
            }
            if constexpr (P::depth_mixture) {
                copy(s.depth_mask, out.depth_mask);
                copy(s.depth_margin, out.depth_margin);
            }
            if (s.registered) {
                copy(s.registered_mm, out.registered_depth_mm);
                copy(s.registered_mask, out.registered_depth_mask);
                copy(s.registered_margin, out.registered_depth_margin);
            }
            if constexpr (P::fuses)
                copy(s.fused_mask, out.fused_mask);
            else
                out.fused_mask.data = P::has_colour ? out.colour_mask.data : out.depth_mask.data;
            s.busy = false;
            s.ev_up_colour.reset();
            s.ev_up_depth.reset();
            s.ev_compute.reset();
            s.ev_download.reset();
            ++tail_;
        }

        int in_flight() const { return static_cast<int>(head_ - tail_); }
        bool full() const { return in_flight() == static_cast<int>(slots_.size()); }
        int pipeline_depth() const { return static_cast<int>(slots_.size()); }

        /// The model after every frame submitted so far (waits for them to be
        /// computed, not received).
        const State& state() const
        {
            opencl::check(clFinish(compute_.get()), "clFinish");
            State& s = host_state_;
            read_mixture(colour_, s.colour);
            read_mixture(depth_, s.depth);
            read(fusion_counter_, s.fusion_counter);
            read(fusion_output_, s.fusion_output);
            return s;
        }
        /// Replaces the model; later frames continue from it.
        void set_state(const State& s)
        {
            opencl::check(clFinish(compute_.get()), "clFinish");
            write_mixture(colour_, s.colour);
            write_mixture(depth_, s.depth);
            write(fusion_counter_, s.fusion_counter);
            write(fusion_output_, s.fusion_output);
        }
        /// Empties the model (ordered after the frames already submitted).
        void clear()
        {
            for (cl_mem m : {colour_.weight.get(), colour_.variance.get(), colour_.mean.get(), colour_.modes.get(),
                             depth_.weight.get(), depth_.variance.get(), depth_.mean.get(), depth_.modes.get(),
                             fusion_counter_.get(), fusion_output_.get(), fusion_counts_.get()}) {
                std::size_t bytes = 0;
                opencl::check(clGetMemObjectInfo(m, CL_MEM_SIZE, sizeof bytes, &bytes, nullptr), "clGetMemObjectInfo");
                const cl_uchar zero = 0;
                opencl::check(clEnqueueFillBuffer(compute_.get(), m, &zero, 1, 0, bytes, 0, nullptr, nullptr),
                              "clEnqueueFillBuffer");
            }
        }

        /// False only on a device accepted with require_bit_exact = false
        /// that lacks what bit-exact results need.
        bool bit_exact() const { return ctx_->info().bit_exact; }
        const opencl::DeviceInfo& device() const { return ctx_->info(); }
        const std::shared_ptr<opencl::Context>& context() const { return ctx_; }
        /// The program's build options (the policy's -D defines and the rounding option).
        const std::string& build_options() const { return build_options_; }

    private:
        struct MixtureBuffers {
            opencl::detail::Mem weight, variance, mean, modes;
        };
        struct Slot {
            opencl::detail::Staged colour, depth;
            opencl::detail::Staged colour_mask, colour_margin, colour_chroma, colour_hue, depth_mask, depth_margin,
                fused_mask;
            /// Foreground order: the registered planes (colour grid).
            opencl::detail::Staged registered_mm, registered_mask, registered_margin;
            opencl::detail::Event ev_up_colour, ev_up_depth, ev_compute, ev_download;
            bool busy = false;
            bool registered = false;  ///< this frame downloads the registered planes
            std::vector<opencl::detail::Staged*> outputs()
            {
                return {&colour_mask, &colour_margin,  &colour_chroma,   &colour_hue,       &depth_mask,
                        &depth_margin, &fused_mask,    &registered_mm,   &registered_mask, &registered_margin};
            }
        };
        /// Device side of one Registration: its table, the pass buffers and
        /// the raw-depth order's registered frame.
        struct RegBuffers {
            const Registration* owner = nullptr;
            std::size_t depth_pixels = 0, colour_pixels = 0, depth_global = 0, colour_global = 0;
            opencl::detail::Mem dir_x, dir_y, dir_z, mm, target, zbits;  // depth grid
            opencl::detail::Mem zkey, winner, registered_mm, registered_depth;  // colour grid
        };

        static std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

        static std::string source()
        {
            std::string s = opencl::embedded::kernel_headers;
            if constexpr (P::fuses) {
                static_assert(std::is_same_v<decltype(P::fusion::kernel_source()), std::string>,
                              "rgbdgmm::OpenCLBackend: the fusion rule needs `static std::string kernel_source()` "
                              "defining RGBDGMM_FUSE(in, state) (see policy.hpp)");
                s += "\n/* ---- fusion rule " + std::string(P::fusion::name) + " ---- */\n";
                s += P::fusion::kernel_source();
                s += "\n";
            }
            s += opencl::embedded::kernel_wrappers;
            return s;
        }

        void build()
        {
            const int depth_layout = std::is_same_v<typename P::depth_layout, Depth16>         ? 1
                                     : std::is_same_v<typename P::depth_layout, DepthMetres32> ? 2
                                                                                               : 0;
            build_options_ = "-DRGBDGMM_MODES=" + std::to_string(P::modes) +
                             " -DRGBDGMM_COLOUR_CHANNELS=" + std::to_string(P::has_colour ? P::colour_channels : 3) +
                             " -DRGBDGMM_AUGMENTED=" + std::to_string(P::augmented ? 1 : 0) +
                             " -DRGBDGMM_DEPTH_LAYOUT=" + std::to_string(depth_layout) +
                             " -DRGBDGMM_FUSES=" + std::to_string(P::fuses ? 1 : 0);
            cl_device_fp_config fp = 0;
            opencl::check(clGetDeviceInfo(ctx_->device(), CL_DEVICE_SINGLE_FP_CONFIG, sizeof fp, &fp, nullptr),
                          "clGetDeviceInfo");
            if (fp & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) build_options_ += " -cl-fp32-correctly-rounded-divide-sqrt";
            cl_program program = ctx_->program(source(), build_options_);
            auto kernel = [&](const char* name) {
                cl_int st = CL_SUCCESS;
                opencl::detail::Kernel k(clCreateKernel(program, name, &st));
                opencl::check(st, name);
                return k;
            };
            if constexpr (P::has_colour) colour_kernel_ = kernel("rgbdgmm_colour_stage");
            if constexpr (P::depth_mixture) depth_kernel_ = kernel("rgbdgmm_depth_stage");
            if constexpr (P::fuses) {
                fuse_kernel_ = kernel("rgbdgmm_fuse_stage");
                fuse_registered_kernel_ = kernel("rgbdgmm_fuse_registered_stage");
                count_kernel_ = kernel("rgbdgmm_fusion_count_stage");
            }
            if constexpr (P::has_depth) {
                scatter_kernel_ = kernel("rgbdgmm_reg_scatter_stage");
                claim_kernel_ = kernel("rgbdgmm_reg_claim_stage");
                resolve_kernel_ = kernel("rgbdgmm_reg_resolve_stage");
                resolve_depth_kernel_ = kernel("rgbdgmm_reg_resolve_depth_stage");
            }
        }

        void allocate()
        {
            using opencl::detail::make_buffer;
            cl_context c = ctx_->get();
            auto queue = [&] {
                cl_int st = CL_SUCCESS;
                opencl::detail::Queue q(clCreateCommandQueue(c, ctx_->device(), 0, &st));
                opencl::check(st, "clCreateCommandQueue");
                return q;
            };
            upload_ = queue();
            compute_ = queue();
            download_ = queue();
            host_state_ = State::for_policy<P>(width_, height_, depth_width_, depth_height_);
            auto mixture = [&](MixtureBuffers& b, const MixtureState& m) {
                b.weight = make_buffer(c, CL_MEM_READ_WRITE, m.weight.size() * sizeof(float));
                b.variance = make_buffer(c, CL_MEM_READ_WRITE, m.variance.size() * sizeof(float));
                b.mean = make_buffer(c, CL_MEM_READ_WRITE, m.mean.size() * sizeof(float));
                b.modes = make_buffer(c, CL_MEM_READ_WRITE, m.modes_used.size());
            };
            mixture(colour_, host_state_.colour);
            mixture(depth_, host_state_.depth);
            fusion_counter_ = make_buffer(c, CL_MEM_READ_WRITE, host_state_.fusion_counter.size());
            fusion_output_ = make_buffer(c, CL_MEM_READ_WRITE, host_state_.fusion_output.size());
            dummy_ = make_buffer(c, CL_MEM_READ_ONLY, 4);
            fusion_counts_ = make_buffer(c, CL_MEM_READ_WRITE, 2 * sizeof(cl_uint));
            // About 256 pixels per counting work-item, in whole groups of 64.
            count_global_ = round_up((static_cast<std::size_t>(plane_) + 255) / 256, 64);
            clear();
            const std::size_t n = static_cast<std::size_t>(plane_);
            const std::size_t nd = static_cast<std::size_t>(depth_plane_);
            slots_.resize(static_cast<std::size_t>(options_.pipeline_depth));
            for (Slot& s : slots_) {
                if (P::has_colour) s.colour.create(c, upload_.get(), n * 3, true);
                if constexpr (P::has_depth) s.depth.create(c, upload_.get(), nd * bytes_per_pixel(P::depth_layout::format), true);
                if (P::has_colour) {
                    s.colour_mask.create(c, download_.get(), n, false);
                    s.colour_margin.create(c, download_.get(), n * sizeof(float), false);
                    s.colour_chroma.create(c, download_.get(), n * sizeof(float), false);
                    s.colour_hue.create(c, download_.get(), n * sizeof(float), false);
                }
                if (P::depth_mixture) {
                    s.depth_mask.create(c, download_.get(), nd, false);
                    s.depth_margin.create(c, download_.get(), nd * sizeof(float), false);
                }
                if (P::fuses) s.fused_mask.create(c, download_.get(), n, false);
            }
            opencl::check(clFinish(compute_.get()), "clFinish");
        }

        /// Copies a frame row by row into packed staging (stride = width).
        static void pack(const ImageView& v, std::uint8_t* to, std::size_t bpp)
        {
            const std::size_t row = static_cast<std::size_t>(v.width) * bpp;
            for (int y = 0; y < v.height; ++y) std::memcpy(to + row * static_cast<std::size_t>(y), v.row<std::uint8_t>(y), row);
        }

        template <class T>
        void read(const opencl::detail::Mem& m, std::vector<T>& v) const
        {
            if (v.empty()) return;
            opencl::check(clEnqueueReadBuffer(compute_.get(), m.get(), CL_TRUE, 0, v.size() * sizeof(T), v.data(), 0,
                                              nullptr, nullptr),
                          "clEnqueueReadBuffer(state)");
        }
        template <class T>
        void write(const opencl::detail::Mem& m, const std::vector<T>& v)
        {
            if (v.empty()) return;
            opencl::check(clEnqueueWriteBuffer(compute_.get(), m.get(), CL_TRUE, 0, v.size() * sizeof(T), v.data(), 0,
                                               nullptr, nullptr),
                          "clEnqueueWriteBuffer(state)");
        }
        void read_mixture(const MixtureBuffers& b, MixtureState& m) const
        {
            read(b.weight, m.weight);
            read(b.variance, m.variance);
            read(b.mean, m.mean);
            read(b.modes, m.modes_used);
        }
        void write_mixture(const MixtureBuffers& b, const MixtureState& m)
        {
            write(b.weight, m.weight);
            write(b.variance, m.variance);
            write(b.mean, m.mean);
            write(b.modes, m.modes_used);
        }

        int width_, height_, plane_;
        int depth_width_, depth_height_, depth_plane_;  ///< the depth mixture's grid
        Options options_;
        std::shared_ptr<opencl::Context> ctx_;
        std::string build_options_;
        opencl::detail::Kernel colour_kernel_, depth_kernel_, fuse_kernel_;
        opencl::detail::Kernel fuse_registered_kernel_, count_kernel_, scatter_kernel_, claim_kernel_, resolve_kernel_,
            resolve_depth_kernel_;
        RegBuffers reg_;
        opencl::detail::Queue upload_, compute_, download_;
        MixtureBuffers colour_, depth_;
        opencl::detail::Mem fusion_counter_, fusion_output_, dummy_;
        opencl::detail::Mem fusion_counts_;  ///< the frame context's two counts (rgbdgmm_fusion_count_stage)
        std::size_t count_global_ = 64;
        std::vector<Slot> slots_;
        std::uint64_t head_ = 0;
        std::uint64_t tail_ = 0;
        mutable State host_state_;
    };
};

namespace opencl {

/// The overlapped front end: Segmenter's submit() / receive() on this
/// backend (segmenter.hpp). Results come back in submission order, each equal
/// to what apply() on any backend gives for that frame; at most
/// pipeline_depth frames are in flight.
template <class P>
using PipelinedSegmenter = Segmenter<P, OpenCLBackend>;

}  // namespace opencl
}  // namespace rgbdgmm
