// rgbdgmm/backends/scalar.hpp - the reference backend: the rows in order on
// the calling thread, each row's pixels RGBDGMM_LANES at a time in SIMD lanes
// (kernel/compat.h; the lane count changes no byte). Every other backend is
// checked against it byte for byte.
//
// The stage functions below are the backend's whole arithmetic; each runs a
// range of rows and touches only those rows' pixels, so a parallel backend can
// run them on disjoint row bands and get the same bytes.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "rgbdgmm/depth.hpp"
#include "rgbdgmm/frame.hpp"
#include "rgbdgmm/kernel/fusion.h"
#include "rgbdgmm/kernel/mixture.h"
#include "rgbdgmm/kernel/pixel.h"
#include "rgbdgmm/params.hpp"
#include "rgbdgmm/policy.hpp"
#include "rgbdgmm/state.hpp"

namespace rgbdgmm {

// The stage functions batch pixels by lanes, and every caller's code (the
// engines, and through their tags every Segmenter and StreamBatch of them)
// depends on the lane count: all of it is in kernel/compat.h's lane
// namespace, so programs mixing lane counts or targets link apart.
inline namespace RGBDGMM_LANE_ABI {

namespace scalar {

using rgbdgmm::load_depth_mm;

/// Lane l of a lane vector, read and written (with one lane, the value).
template <class V>
auto lane(const V& v, int l)
{
    if constexpr (RGBDGMM_LANES == 1) {
        (void)l;
        return v;
    } else {
        return v[l];
    }
}
template <class V, class T>
void set_lane(V& v, int l, T value)
{
    if constexpr (RGBDGMM_LANES == 1) {
        (void)l;
        v = value;
    } else {
        v[l] = value;
    }
}

/// The first n lanes of a float lane vector into to[0 .. n-1] (a lane
/// vector's lanes lie in memory in order).
inline void store_lanes(const rgbdgmm_vf& v, int n, float* to)
{
    static_assert(sizeof(rgbdgmm_vf) == RGBDGMM_LANES * sizeof(float), "rgbdgmm: a lane vector holds its lanes only");
    std::memcpy(to, &v, static_cast<std::size_t>(n) * sizeof(float));
}

/// RGBDGMM_LANES neighbouring pixels of a row as the mixture update takes
/// them: observations and the lanes that learn, in; labels, margins and
/// colour evidence, out.
struct LaneBatch {
    rgbdgmm_vf x[RGBDGMM_MAX_CHANNELS];
    rgbdgmm_vi update;
    rgbdgmm_vi label;
    rgbdgmm_vf margin;
    rgbdgmm_vf chroma;
    rgbdgmm_vf hue;
};

/// The mixture update of pixels [first, first + n) of m, n <= RGBDGMM_LANES:
/// in place for a whole batch; a shorter run (a row's last pixels) through a
/// copy padded to whole lanes, so no pixel outside the run is read or written
/// (the next row may be another thread's band, or past the plane's end).
template <int Modes, int Channels>
void update_lanes(MixtureState& m, int first, int n, const rgbdgmm_mixture_params& p, LaneBatch& b)
{
    constexpr int L = RGBDGMM_LANES;
    if (n == L) {
        rgbdgmm_mixture_update(m.weight.data(), m.variance.data(), m.mean.data(), m.modes_used.data(), first, m.plane(),
                               Modes, Channels, b.x, b.update, p, &b.label, &b.margin, &b.chroma, &b.hue);
        return;
    }
    if constexpr (L > 1) {  // with one lane every run is a whole batch
        float weight[Modes * L] = {};
        float variance[Modes * L] = {};
        float mean[Modes * Channels * L] = {};
        std::uint8_t modes[L] = {};
        const std::size_t plane = static_cast<std::size_t>(m.plane());
        const std::size_t bytes = static_cast<std::size_t>(n) * sizeof(float);
        auto each_plane = [&](auto&& copy) {
            for (int k = 0; k < Modes; ++k) {
                copy(m.weight.data() + k * plane + first, weight + k * L);
                copy(m.variance.data() + k * plane + first, variance + k * L);
            }
            for (int k = 0; k < Modes * Channels; ++k) copy(m.mean.data() + k * plane + first, mean + k * L);
        };
        each_plane([&](const float* state, float* lanes) { std::memcpy(lanes, state, bytes); });
        std::memcpy(modes, m.modes_used.data() + first, static_cast<std::size_t>(n));
        for (int l = n; l < L; ++l) set_lane(b.update, l, 0);
        rgbdgmm_mixture_update(weight, variance, mean, modes, 0, L, Modes, Channels, b.x, b.update, p, &b.label, &b.margin,
                               &b.chroma, &b.hue);
        each_plane([&](float* state, const float* lanes) { std::memcpy(state, lanes, bytes); });
        std::memcpy(m.modes_used.data() + first, modes, static_cast<std::size_t>(n));
    }
}

/// Runs batch(x0, n) over a row of `width` pixels: whole batches of
/// RGBDGMM_LANES (n a compile-time constant there, so the per-lane loops
/// unroll), then the rest.
template <class Batch>
void for_each_batch(int width, Batch&& batch)
{
    constexpr int L = RGBDGMM_LANES;
    int x0 = 0;
    for (; x0 + L <= width; x0 += L) batch(x0, std::integral_constant<int, L>{});
    if (x0 < width) batch(x0, width - x0);
}

/// Colour (or augmented B,G,R,D) mixture on rows [y0, y1).
template <class P>
void colour_rows(State& s, const FrameInputs& in, const FrameParams& fp, Result& out, int y0, int y1)
{
    using Colour = typename P::colour_layout;
    MixtureState& m = s.colour;
    const int width = m.width;
    for (int y = y0; y < y1; ++y) {
        const auto* row = in.colour.row<typename Colour::element>(y);
        for_each_batch(width, [&](int x0, auto n) {
            LaneBatch b{};
            b.update = rgbdgmm_splati(-1);
            for (int l = 0; l < n; ++l) {
                float obs[RGBDGMM_MAX_CHANNELS];
                Colour::load(row, x0 + l, obs);
                if constexpr (P::augmented) {
                    float mm;
                    const int reading = load_depth_mm<typename P::depth_layout>(in.depth, x0 + l, y, &mm);
                    obs[Colour::channels] = rgbdgmm_augmented_depth(reading, mm, fp.augmented_depth_scale);
                }
                for (int c = 0; c < P::colour_channels; ++c) set_lane(b.x[c], l, obs[c]);
            }
            const int first = y * width + x0;
            update_lanes<P::modes, P::colour_channels>(m, first, n, fp.colour, b);
            for (int l = 0; l < n; ++l) out.colour_mask.data[first + l] = static_cast<std::uint8_t>(lane(b.label, l));
            store_lanes(b.margin, n, out.colour_margin.data.data() + first);
            store_lanes(b.chroma, n, out.colour_chroma.data.data() + first);
            store_lanes(b.hue, n, out.colour_hue.data.data() + first);
        });
    }
}

/// Depth mixture on rows [y0, y1) of the depth frame (a pixel with no
/// reading keeps its model: kernel/pixel.h, rgbdgmm_depth_label).
template <class P>
void depth_rows(State& s, const FrameInputs& in, const FrameParams& fp, Result& out, int y0, int y1)
{
    MixtureState& m = s.depth;
    const int width = m.width;
    for (int y = y0; y < y1; ++y) {
        for_each_batch(width, [&](int x0, auto n) {
            LaneBatch b{};
            for (int l = 0; l < n; ++l) {
                float mm;
                set_lane(b.update, l, load_depth_mm<typename P::depth_layout>(in.depth, x0 + l, y, &mm) ? -1 : 0);
                set_lane(b.x[0], l, mm);
            }
            const int first = y * width + x0;
            update_lanes<P::modes, 1>(m, first, n, fp.depth, b);
            for (int l = 0; l < n; ++l) {
                const int reading = lane(b.update, l) != 0;
                out.depth_mask.data[first + l] = static_cast<std::uint8_t>(rgbdgmm_depth_label(reading, lane(b.label, l)));
                out.depth_margin.data[first + l] = rgbdgmm_depth_margin(reading, lane(b.margin, l));
            }
        });
    }
}

/// The depth evidence in the colour frame's grid: the registered planes when
/// the depth foreground was registered, else the depth mixture's own output
/// (same grid).
inline const Plane<std::uint8_t>& fusion_depth_mask(const Result& out)
{
    return out.registered_depth_margin.empty() ? out.depth_mask : out.registered_depth_mask;
}
inline const Plane<float>& fusion_depth_margin(const Result& out)
{
    return out.registered_depth_margin.empty() ? out.depth_margin : out.registered_depth_margin;
}

/// The frame context's counts (kernel/fusion.h) over rows [y0, y1) of the
/// fusion grid; a parallel backend sums its bands' counts.
struct FusionCounts {
    unsigned colour_only = 0;
    unsigned readings = 0;
    float share() const { return rgbdgmm_fusion_share(colour_only, readings); }
};

inline FusionCounts fusion_counts(const Result& out, int y0, int y1)
{
    const float* depth_margin = fusion_depth_margin(out).data.data();
    const std::uint8_t* colour_mask = out.colour_mask.data.data();
    const int width = out.fused_mask.width;
    FusionCounts c;
    for (int p = y0 * width; p < y1 * width; ++p) rgbdgmm_fusion_count(p, colour_mask, depth_margin, &c.colour_only, &c.readings);
    return c;
}

/// Fusion on rows [y0, y1) of the colour frame, from the colour stage's
/// output, the depth evidence in the same grid and the frame's share.
template <class P>
void fuse_rows(State& s, const FrameInputs& in, Result& out, float share, int y0, int y1)
{
    const int width = out.fused_mask.width;
    const bool registered = !out.registered_depth_margin.empty();
    const std::uint8_t* depth_mask = fusion_depth_mask(out).data.data();
    const float* depth_margin = fusion_depth_margin(out).data.data();
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < width; ++x) {
            const int p = y * width + x;
            float mm;
            if (registered)
                mm = out.registered_depth_mm.data[p];
            else
                load_depth_mm<typename P::depth_layout>(in.depth, x, y, &mm);
            rgbdgmm_fusion_input f;
            rgbdgmm_fusion_state st;
            rgbdgmm_fusion_load(p, out.colour_mask.data.data(), out.colour_margin.data.data(), out.colour_chroma.data.data(),
                                out.colour_hue.data.data(), depth_mask, depth_margin, mm, share, s.fusion_counter.data(),
                                s.fusion_output.data(), &f, &st);
            const int fused = P::fusion::fuse(&f, &st);
            rgbdgmm_fusion_store(p, &st, fused, s.fusion_counter.data(), s.fusion_output.data(), out.fused_mask.data.data());
        }
    }
}

/// The fused output of rows [y0, y1): fusion with the frame's share (from
/// fusion_counts over the whole frame), or a copy of the one mask.
template <class P>
void output_rows(State& s, const FrameInputs& in, Result& out, float share, int y0, int y1)
{
    if constexpr (P::fuses) {
        fuse_rows<P>(s, in, out, share, y0, y1);
    } else {
        (void)share;
        const Plane<std::uint8_t>& only = P::has_colour ? out.colour_mask : out.depth_mask;
        const std::size_t begin = static_cast<std::size_t>(y0) * only.width;
        const std::size_t end = static_cast<std::size_t>(y1) * only.width;
        std::copy(only.data.begin() + static_cast<std::ptrdiff_t>(begin), only.data.begin() + static_cast<std::ptrdiff_t>(end),
                  out.fused_mask.data.begin() + static_cast<std::ptrdiff_t>(begin));
    }
}

/// The mixture stages on rows [y0, y1), for inputs whose colour and depth
/// frames share one pixel grid.
template <class P>
void mixture_rows(State& s, const FrameInputs& in, const FrameParams& fp, Result& out, int y0, int y1)
{
    if constexpr (P::has_colour) colour_rows<P>(s, in, fp, out, y0, y1);
    if constexpr (P::depth_mixture) depth_rows<P>(s, in, fp, out, y0, y1);
}

/// The share for fusion of the frame on rows [y0, y1) of the grid; 0 when
/// nothing is fused or the rule does not read it.
template <class P>
float frame_share(const Result& out, int y0, int y1)
{
    if constexpr (P::counts_frame) return fusion_counts(out, y0, y1).share();
    (void)out;
    (void)y0;
    (void)y1;
    return 0.0f;
}

}  // namespace scalar

/// Backend tag: the reference, single-threaded.
struct ScalarBackend {
    static constexpr const char* name = "scalar";
    struct Options {};

    template <class P>
    class Engine {
    public:
        Engine(int width, int height, int depth_width, int depth_height, const Options& = {})
            : state_(State::for_policy<P>(width, height, depth_width, depth_height)), height_(height)
        {
        }
        /// All stages, colour and depth on one grid.
        void process(const FrameInputs& in, const FrameParams& fp, Result& out)
        {
            scalar::mixture_rows<P>(state_, in, fp, out, 0, height_);
            fuse(in, out);
        }
        /// Registered pipelines, in two halves around the registration: the
        /// mixtures (each on its own grid), then fusion in the colour grid.
        void mixtures(const FrameInputs& in, const FrameParams& fp, Result& out)
        {
            if constexpr (P::has_colour) scalar::colour_rows<P>(state_, in, fp, out, 0, height_);
            if constexpr (P::depth_mixture) scalar::depth_rows<P>(state_, in, fp, out, 0, state_.depth.height);
        }
        /// Fusion of each stream's rows with its own frame's share.
        void fuse(const FrameInputs& in, Result& out)
        {
            const int rows = height_ / streams_;
            for (int y0 = 0; y0 < height_; y0 += rows)
                scalar::output_rows<P>(state_, in, out, scalar::frame_share<P>(out, y0, y0 + rows), y0, y0 + rows);
        }
        /// engine_contract.hpp: the rows as `streams` cameras' frames.
        void set_streams(int streams) { streams_ = streams; }
        const State& state() const { return state_; }
        void set_state(const State& s) { state_ = s; }
        void clear() { state_.clear(); }

    private:
        State state_;
        int height_;
        int streams_ = 1;
    };
};

}  // namespace RGBDGMM_LANE_ABI
}  // namespace rgbdgmm
