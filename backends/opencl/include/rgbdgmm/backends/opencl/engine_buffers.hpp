// rgbdgmm/backends/opencl/engine_buffers.hpp - the device memory one
// OpenCLBackend engine owns: its model, its frame slots and the buffers of
// the registration passes.
//
// The model lives in device buffers in exactly the layout of state.hpp /
// kernel/state.h, so state() and set_state() copy it whole and a model moves
// between backends unchanged.
#pragma once

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "rgbdgmm/backends/opencl/error.hpp"
#include "rgbdgmm/backends/opencl/handle.hpp"
#include "rgbdgmm/backends/opencl/staging.hpp"
#include "rgbdgmm/frame.hpp"
#include "rgbdgmm/registration.hpp"
#include "rgbdgmm/state.hpp"

namespace rgbdgmm {
namespace opencl {
namespace detail {

/// n rounded up to a multiple of m.
inline std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

/// Blocking copy of the device array `m` into `v` (v.size() elements) on
/// `q`, after what is enqueued there.
template <class T>
void read_buffer(cl_command_queue q, const Mem& m, std::vector<T>& v)
{
    if (v.empty()) return;
    check(clEnqueueReadBuffer(q, m.get(), CL_TRUE, 0, v.size() * sizeof(T), v.data(), 0, nullptr, nullptr),
          "clEnqueueReadBuffer(state)");
}
/// Blocking copy of `v` into the device array `m` on `q`, after what is
/// enqueued there.
template <class T>
void write_buffer(cl_command_queue q, const Mem& m, const std::vector<T>& v)
{
    if (v.empty()) return;
    check(clEnqueueWriteBuffer(q, m.get(), CL_TRUE, 0, v.size() * sizeof(T), v.data(), 0, nullptr, nullptr),
          "clEnqueueWriteBuffer(state)");
}

/// One mixture of the model (MixtureState's four arrays).
struct MixtureBuffers {
    Mem weight, variance, mean, modes;

    void read(cl_command_queue q, MixtureState& m) const
    {
        read_buffer(q, weight, m.weight);
        read_buffer(q, variance, m.variance);
        read_buffer(q, mean, m.mean);
        read_buffer(q, modes, m.modes_used);
    }
    void write(cl_command_queue q, const MixtureState& m) const
    {
        write_buffer(q, weight, m.weight);
        write_buffer(q, variance, m.variance);
        write_buffer(q, mean, m.mean);
        write_buffer(q, modes, m.modes_used);
    }
};

/// One frame in flight: its input and output staging and the events that
/// order its commands across the upload, compute and download queues.
struct Slot {
    Staged colour, depth;
    /// Each Result plane's device buffer and download staging, by
    /// plane::Index (frame.hpp's plane table); empty where the engine has none.
    std::array<Staged, plane::count> out;
    Event ev_up_colour, ev_up_depth, ev_compute, ev_download;
    bool registered = false;  ///< this frame downloads the registered planes
    bool spatial = false;     ///< this frame runs the spatial stage (into fused_mask on the device)
    /// A synchronous frame's Result: the downloads go straight into its
    /// planes instead of through the staging (one copy less); null otherwise.
    Result* direct = nullptr;

    cl_mem device(plane::Index k) const { return out[static_cast<std::size_t>(k)].device.get(); }
    /// The planes of `r` that `out` downloads into, with their sizes in bytes.
    static std::array<std::pair<void*, std::size_t>, plane::count> planes_of(Result& r)
    {
        std::array<std::pair<void*, std::size_t>, plane::count> p{};
        for_each_plane(r, [&](int k, PlaneSource, auto& plane) {
            p[static_cast<std::size_t>(k)] = {plane.data.data(), plane.data.size() * sizeof(plane.data[0])};
        });
        return p;
    }
    /// The depth planes fusion reads: the registered ones in the foreground order.
    cl_mem fusion_depth_mask() const { return device(registered ? plane::registered_depth_mask : plane::depth_mask); }
    cl_mem fusion_depth_margin() const
    {
        return device(registered ? plane::registered_depth_margin : plane::depth_margin);
    }
    /// Unmaps every staging buffer (the engine's queues are idle).
    void release()
    {
        colour.release();
        depth.release();
        for (Staged& o : out) o.release();
    }
};

/// Device side of one Registration: its table, the pass buffers and the
/// raw-depth order's registered frame.
struct RegBuffers {
    const Registration* owner = nullptr;
    std::size_t depth_pixels = 0, colour_pixels = 0, depth_global = 0, colour_global = 0;
    Mem dir_x, dir_y, dir_z, mm, target, zbits;    // depth grid
    Mem zkey, winner, registered_mm, registered_depth;  // colour grid (zkey, winner: banded, the spare slots too)
    Mem row_first, row_end;                             // per depth row (banded)
    int band_rows = 1, bands = 1;                       // banded: colour rows per band, bands

    /// The buffers for `reg`, its table uploaded on `q` (blocking); banded:
    /// the nearest samples by bands; depth_bytes: the policy's bytes per
    /// depth pixel.
    void create(cl_context c, cl_command_queue q, const Registration& reg, bool banded, std::size_t depth_bytes)
    {
        const std::size_t nd = reg.depth_pixels();
        const std::size_t nc = reg.colour_pixels();
        depth_pixels = nd;
        colour_pixels = nc;
        depth_global = round_up(nd, 64);
        colour_global = round_up(nc, 64);
        auto upload = [&](Mem& m, const std::vector<float>& v) {
            m = make_buffer(c, CL_MEM_READ_ONLY, v.size() * sizeof(float));
            check(clEnqueueWriteBuffer(q, m.get(), CL_TRUE, 0, v.size() * sizeof(float), v.data(), 0, nullptr, nullptr),
                  "clEnqueueWriteBuffer(registration table)");
        };
        upload(dir_x, reg.dir_x());
        upload(dir_y, reg.dir_y());
        upload(dir_z, reg.dir_z());
        mm = make_buffer(c, CL_MEM_READ_WRITE, nd * sizeof(float));
        target = make_buffer(c, CL_MEM_READ_WRITE, nd * sizeof(cl_uint));
        zbits = make_buffer(c, CL_MEM_READ_WRITE, nd * sizeof(cl_uint));
        // Banded: about 64 bands (a few per thread on the CPUs that run
        // them), each with its spare slot past the image.
        band_rows = (reg.colour_height() + 63) / 64;
        bands = (reg.colour_height() + band_rows - 1) / band_rows;
        const std::size_t slots = nc + (banded ? RGBDGMM_REG_SPARE_STRIDE * static_cast<std::size_t>(bands) : 0);
        zkey = make_buffer(c, CL_MEM_READ_WRITE, slots * sizeof(cl_uint));
        winner = make_buffer(c, CL_MEM_READ_WRITE, slots * sizeof(cl_uint));
        row_first = make_buffer(c, CL_MEM_READ_WRITE, static_cast<std::size_t>(reg.depth_height()) * sizeof(cl_uint));
        row_end = make_buffer(c, CL_MEM_READ_WRITE, static_cast<std::size_t>(reg.depth_height()) * sizeof(cl_uint));
        registered_mm = make_buffer(c, CL_MEM_READ_WRITE, nc * sizeof(float));
        registered_depth = make_buffer(c, CL_MEM_READ_WRITE, nc * depth_bytes);
    }
};

}  // namespace detail
}  // namespace opencl
}  // namespace rgbdgmm
