// rgbdgmm/backends/opencl/device.hpp - the OpenCL devices of this machine
// (list_devices, print_devices) and the one an engine runs on
// (choose_device: Options, RGBDGMM_OPENCL_DEVICE or the default; see
// rgbdgmm/backends/opencl.hpp).
#pragma once

#include <cctype>
#include <cstddef>
#include <cstdlib>
#include <mutex>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rgbdgmm/backends/opencl/error.hpp"

namespace rgbdgmm {
namespace opencl {
namespace detail {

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
    /// CL_DEVICE_PREFERRED_VECTOR_WIDTH_FLOAT: floats per SIMD register.
    int preferred_float_width = 1;
    /// CL_DEVICE_MAX_WORK_GROUP_SIZE.
    std::size_t max_work_group_size = 1;
    /// Round-to-nearest, denormals and correctly rounded divide/sqrt (single precision).
    bool bit_exact = false;
    /// What bit-exact mode lacks here (empty when bit_exact).
    std::string missing;
    cl_device_id id = nullptr;
    cl_platform_id platform_id = nullptr;
};

/// Every device of every platform, in platform order. One thread at a
/// time: the ICD loader (ocl-icd) loads the platforms on the first call of
/// clGetPlatformIDs and, entered by two threads at once, may report none to
/// one of them or crash (two engines started together, e.g. by two
/// GStreamer elements).
inline std::vector<DeviceInfo> list_devices()
{
    static std::mutex discovery;
    std::lock_guard<std::mutex> lock(discovery);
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
            cl_uint width = 1;
            check(clGetDeviceInfo(devices[d], CL_DEVICE_PREFERRED_VECTOR_WIDTH_FLOAT, sizeof width, &width, nullptr),
                  "clGetDeviceInfo");
            info.preferred_float_width = static_cast<int>(width);
            check(clGetDeviceInfo(devices[d], CL_DEVICE_MAX_WORK_GROUP_SIZE, sizeof info.max_work_group_size,
                                  &info.max_work_group_size, nullptr),
                  "clGetDeviceInfo");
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

/// The device Options / RGBDGMM_OPENCL_DEVICE / the default name (see
/// rgbdgmm/backends/opencl.hpp). Throws std::runtime_error with the device
/// list when nothing matches.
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

}  // namespace opencl
}  // namespace rgbdgmm
