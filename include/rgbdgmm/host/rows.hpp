// rgbdgmm/host/rows.hpp - the host's stage functions: each runs one stage of
// the policy over a range of rows, calling kernel/stages.h's glue for each
// batch of RGBDGMM_LANES neighbouring pixels of a row (kernel/compat.h; the
// lane count changes no byte). A function touches only its rows' pixels, so
// the scalar backend runs them over all rows in order and the threaded
// backend over disjoint row bands, to the same bytes.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "rgbdgmm/depth.hpp"
#include "rgbdgmm/frame.hpp"
#include "rgbdgmm/kernel/spatial.h"
#include "rgbdgmm/kernel/stages.h"
#include "rgbdgmm/params.hpp"
#include "rgbdgmm/policy.hpp"
#include "rgbdgmm/state.hpp"

namespace rgbdgmm {

// Every function here, and every caller's code (the engines, and through
// their tags every Segmenter and StreamBatch of them), depends on the lane
// count: all of it is in kernel/compat.h's lane namespace, so programs mixing
// lane counts or targets link apart.
inline namespace RGBDGMM_LANE_ABI {

namespace host {

/// Result's planes of group `group` (kernel/planes.h) as kernel/stages.h takes them.
#define RGBDGMM_RESULT_DATA(type, name) out.name.data.data(),
#define RGBDGMM_STAGE_PLANES(group) {group(RGBDGMM_RESULT_DATA, RGBDGMM_PLANE_TYPE)}

/// A mixture's planes as kernel/stages.h takes them.
inline rgbdgmm_mixture_planes planes_of(MixtureState& m)
{
    return {m.weight.data(), m.variance.data(), m.mean.data(), m.modes_used.data(), m.plane()};
}

/// The mixture update of the batch at pixels [first, first + n) of m,
/// n <= RGBDGMM_LANES: in place for a whole batch; a shorter run (a row's
/// last pixels) through a copy padded to whole lanes, so no pixel outside the
/// run is read or written (the next row may be another thread's band, or past
/// the plane's end). The batch's lanes from n on must be zero.
template <int Modes, int Channels>
void update_batch(MixtureState& m, int first, int n, const rgbdgmm_mixture_params& p, rgbdgmm_lane_batch& b)
{
    constexpr int L = RGBDGMM_LANES;
    if (n == L) {
        const rgbdgmm_mixture_planes planes = planes_of(m);
        rgbdgmm_batch_update(&planes, first, Modes, Channels, p, &b);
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
        const rgbdgmm_mixture_planes padded{weight, variance, mean, modes, L};
        rgbdgmm_batch_update(&padded, 0, Modes, Channels, p, &b);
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
    const rgbdgmm_colour_planes planes RGBDGMM_STAGE_PLANES(RGBDGMM_COLOUR_PLANES);
    const int width = m.width;
    for (int y = y0; y < y1; ++y) {
        const auto* row = in.colour.row<typename Colour::element>(y);
        for_each_batch(width, [&](int x0, auto n) {
            rgbdgmm_lane_batch b{};
            for (int l = 0; l < n; ++l) {
                float obs[RGBDGMM_MAX_CHANNELS];
                Colour::load(row, x0 + l, obs);
                float mm = 0.0f;
                int reading = 0;
                if constexpr (P::augmented) reading = load_depth_mm<typename P::depth_layout>(in.depth, x0 + l, y, &mm);
                rgbdgmm_colour_lane(&b, l, obs, Colour::channels, P::augmented, reading, mm, fp.augmented_depth_scale);
            }
            const int first = y * width + x0;
            update_batch<P::modes, P::colour_channels>(m, first, n, fp.colour, b);
            rgbdgmm_colour_store(&planes, first, n, &b);
        });
    }
}

/// Depth mixture on rows [y0, y1) of the depth frame.
template <class P>
void depth_rows(State& s, const FrameInputs& in, const FrameParams& fp, Result& out, int y0, int y1)
{
    MixtureState& m = s.depth;
    const rgbdgmm_depth_planes planes RGBDGMM_STAGE_PLANES(RGBDGMM_DEPTH_PLANES);
    const int width = m.width;
    for (int y = y0; y < y1; ++y) {
        for_each_batch(width, [&](int x0, auto n) {
            rgbdgmm_lane_batch b{};
            for (int l = 0; l < n; ++l) {
                float mm;
                const int reading = load_depth_mm<typename P::depth_layout>(in.depth, x0 + l, y, &mm);
                rgbdgmm_depth_lane(&b, l, reading, mm);
            }
            const int first = y * width + x0;
            update_batch<P::modes, 1>(m, first, n, fp.depth, b);
            rgbdgmm_depth_store(&planes, first, n, &b);
        });
    }
}

/// Where fusion's depth evidence comes from: the depth stage's own planes
/// (depth on the colour grid) or registration's (the depth foreground
/// registered into the colour grid).
enum class FusionDepth { own_grid, registered };

/// What fusion reads and writes, for depth evidence `from`.
inline rgbdgmm_fusion_planes fusion_planes(State& s, Result& out, FusionDepth from)
{
    const bool registered = from == FusionDepth::registered;
    return {out.colour_mask.data.data(),
            out.colour_margin.data.data(),
            out.colour_chroma.data.data(),
            out.colour_hue.data.data(),
            (registered ? out.registered_depth_mask : out.depth_mask).data.data(),
            (registered ? out.registered_depth_margin : out.depth_margin).data.data(),
            s.fusion_counter.data(),
            s.fusion_output.data(),
            out.fused_mask.data.data()};
}

/// The frame context's counts (kernel/fusion.h) over rows [y0, y1) of the
/// fusion grid; a parallel backend sums its bands' counts.
struct FusionCounts {
    unsigned colour_only = 0;
    unsigned readings = 0;
    float share() const { return rgbdgmm_fusion_share(colour_only, readings); }
};

inline FusionCounts fusion_counts(const rgbdgmm_fusion_planes& f, int width, int y0, int y1)
{
    FusionCounts c;
    rgbdgmm_fusion_count(y0 * width, y1 * width, 1, f.colour_mask, f.depth_margin, &c.colour_only, &c.readings);
    return c;
}

/// Fusion on rows [y0, y1) of the colour frame with the frame's share, into
/// `answer` (fused_mask, or the spatial stage's input); each pixel's depth in
/// mm from the registered planes, or from the input frame.
template <class P>
void fuse_rows(State& s, const FrameInputs& in, Result& out, FusionDepth from, float share, int y0, int y1,
               std::uint8_t* answer)
{
    rgbdgmm_fusion_planes f = fusion_planes(s, out, from);
    f.fused = answer;
    const int width = out.fused_mask.width;
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < width; ++x) {
            const int p = y * width + x;
            float mm;
            if (from == FusionDepth::registered)
                mm = out.registered_depth_mm.data[p];
            else
                load_depth_mm<typename P::depth_layout>(in.depth, x, y, &mm);
            rgbdgmm_fusion_input input;
            rgbdgmm_fusion_state state;
            rgbdgmm_fusion_load(&f, p, mm, share, &input, &state);
            rgbdgmm_fusion_store(&f, p, &state, P::fusion::fuse(&input, &state));
        }
    }
}

/// The share for fusion of the frame on rows [y0, y1) of the grid; 0 when
/// nothing is fused or the rule does not read it.
template <class P>
float frame_share(State& s, Result& out, FusionDepth from, int y0, int y1)
{
    if constexpr (P::counts_frame) return fusion_counts(fusion_planes(s, out, from), out.fused_mask.width, y0, y1).share();
    (void)s;
    (void)out;
    (void)from;
    (void)y0;
    (void)y1;
    return 0.0f;
}

/// The per-pixel answer, which the spatial stage (when a frame runs it) reads
/// while it writes fused_mask: a fusion's goes to a plane of its own here; a
/// policy with one mask answers with that mask.
template <class P>
class Answer {
public:
    /// Sized for `out`, with the stage (run in `bands` bands at once) or
    /// without it; the buffers are kept from frame to frame.
    void prepare(const Result& out, bool spatial, int bands)
    {
        spatial_ = spatial;
        if (!spatial) return;
        if constexpr (P::fuses) decided_.resize(out.fused_mask.data.size());
        columns_.resize(static_cast<std::size_t>(bands) * static_cast<std::size_t>(out.fused_mask.width));
    }
    bool spatial() const { return spatial_; }
    /// Where fusion writes: fused_mask itself unless the stage follows.
    std::uint8_t* fusion_target(Result& out) { return spatial_ ? decided_.data() : out.fused_mask.data.data(); }
    const std::uint8_t* plane(const Result& out) const
    {
        if constexpr (P::fuses) return decided_.data();
        return (P::has_colour ? out.colour_mask : out.depth_mask).data.data();
    }
    /// Band b's scratch of the stage's column counts, `width` entries.
    std::uint16_t* columns(int b, int width) { return columns_.data() + static_cast<std::size_t>(b) * width; }

private:
    bool spatial_ = false;
    std::vector<std::uint8_t> decided_;
    std::vector<std::uint16_t> columns_;
};

/// The per-pixel answer of rows [y0, y1): fusion with the frame's share (from
/// frame_share over the frame's rows), or without the spatial stage a copy of
/// the one mask into fused_mask.
template <class P>
void output_rows(State& s, const FrameInputs& in, Result& out, FusionDepth from, float share, Answer<P>& answer, int y0,
                 int y1)
{
    if constexpr (P::fuses) {
        fuse_rows<P>(s, in, out, from, share, y0, y1, answer.fusion_target(out));
    } else {
        (void)s;
        (void)in;
        (void)from;
        (void)share;
        if (answer.spatial()) return;
        const Plane<std::uint8_t>& only = P::has_colour ? out.colour_mask : out.depth_mask;
        const std::size_t begin = static_cast<std::size_t>(y0) * only.width;
        const std::size_t end = static_cast<std::size_t>(y1) * only.width;
        std::copy(only.data.begin() + static_cast<std::ptrdiff_t>(begin), only.data.begin() + static_cast<std::ptrdiff_t>(end),
                  out.fused_mask.data.begin() + static_cast<std::ptrdiff_t>(begin));
    }
}

/// The spatial stage on rows [y0, y1) of the image of rows [top, bottom)
/// (a stream's), from the answer into fused_mask, with fp's window and rule,
/// as band `band` of those prepared. It reads the answer up to the window's
/// radius beyond the band, so every row of the image must be answered first.
template <class P>
void spatial_rows(Answer<P>& answer, Result& out, const FrameParams& fp, int top, int bottom, int y0, int y1, int band)
{
    const int width = out.fused_mask.width;
    rgbdgmm_spatial_rows(answer.plane(out), out.fused_mask.data.data(), width, top, bottom, y0, y1, fp.spatial_radius,
                         fp.spatial_keep, answer.columns(band, width));
}

/// The mixture stages on rows [y0, y1), for inputs whose colour and depth
/// frames share one pixel grid.
template <class P>
void mixture_rows(State& s, const FrameInputs& in, const FrameParams& fp, Result& out, int y0, int y1)
{
    if constexpr (P::has_colour) colour_rows<P>(s, in, fp, out, y0, y1);
    if constexpr (P::depth_mixture) depth_rows<P>(s, in, fp, out, y0, y1);
}

#undef RGBDGMM_STAGE_PLANES
#undef RGBDGMM_RESULT_DATA

}  // namespace host
}  // namespace RGBDGMM_LANE_ABI
}  // namespace rgbdgmm
