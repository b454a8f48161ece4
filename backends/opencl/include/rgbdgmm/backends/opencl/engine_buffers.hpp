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
    Staged colour_mask, colour_margin, colour_chroma, colour_hue, depth_mask, depth_margin, fused_mask;
    /// Foreground order: the registered planes (colour grid).
    Staged registered_mm, registered_mask, registered_margin;
    Event ev_up_colour, ev_up_depth, ev_compute, ev_download;
    bool registered = false;  ///< this frame downloads the registered planes
    /// A synchronous frame's Result: the downloads go straight into its
    /// planes instead of through the staging (one copy less); null otherwise.
    Result* direct = nullptr;

    std::array<Staged*, 10> outputs()  // an array: download() asks for it every frame
    {
        return {&colour_mask, &colour_margin,  &colour_chroma,   &colour_hue,       &depth_mask,
                &depth_margin, &fused_mask,    &registered_mm,   &registered_mask, &registered_margin};
    }
    /// The planes of `r` that outputs() download into, in the same order, with their sizes in bytes.
    static std::array<std::pair<void*, std::size_t>, 10> planes_of(Result& r)
    {
        auto plane = [](auto& p) { return std::pair<void*, std::size_t>(p.data.data(), p.data.size() * sizeof(p.data[0])); };
        return {plane(r.colour_mask),   plane(r.colour_margin), plane(r.colour_chroma),         plane(r.colour_hue),
                plane(r.depth_mask),    plane(r.depth_margin),  plane(r.fused_mask),            plane(r.registered_depth_mm),
                plane(r.registered_depth_mask), plane(r.registered_depth_margin)};
    }
    /// The margins, the colour evidence and the registered depth: the
    /// outputs that are not masks.
    bool is_float_plane(const Staged* o) const
    {
        return o == &colour_margin || o == &colour_chroma || o == &colour_hue || o == &depth_margin ||
               o == &registered_mm || o == &registered_margin;
    }
    /// The depth planes fusion reads: the registered ones in the foreground order.
    cl_mem fusion_depth_mask() const { return registered ? registered_mask.device.get() : depth_mask.device.get(); }
    cl_mem fusion_depth_margin() const
    {
        return registered ? registered_margin.device.get() : depth_margin.device.get();
    }
    /// Unmaps every staging buffer (the engine's queues are idle).
    void release()
    {
        colour.release();
        depth.release();
        for (Staged* o : outputs()) o->release();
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
};

}  // namespace detail
}  // namespace opencl
}  // namespace rgbdgmm
