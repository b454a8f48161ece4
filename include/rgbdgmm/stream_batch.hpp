// rgbdgmm/stream_batch.hpp - many cameras of one size in one engine.
//
//   rgbdgmm::StreamBatch<P, rgbdgmm::ThreadedBackend> batch(16, 640, 480);
//   batch.apply(colours, depths);   // one ImageView per stream, in stream order
//   rgbdgmm::ImageView mask = batch.fused_mask(3);
//
// Each frame of every stream runs as one pass of the engine: the streams'
// frames are stacked, one above the other, into one grid of width x
// (streams * height) rows, so the threaded backend makes one pool pass over
// every stream's rows and the OpenCL backend one launch per stage over the
// concatenated state. The per-pixel arithmetic never looks at a neighbour,
// and fusion's frame context is counted per stream (engine_contract.hpp:
// set_streams), so each stream's masks and model equal, byte for byte, those
// of a Segmenter of its own fed the same frames.
//
// The streams advance together: each apply() takes one frame of every
// stream, with one set of parameters and one learning rate, and every
// stream's model has seen the same number of frames. Depth comes on the
// colour grid (registered, or the same camera); a Calibration per stream is
// the Segmenter's. Every view is checked before anything is copied or
// learned; an error throws std::invalid_argument naming the stream, the
// model untouched. Threads: one call at a time, as Segmenter (a concurrent
// call throws std::logic_error; exclusive_use.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "segmenter.hpp"

namespace rgbdgmm {

template <class P, class Backend>
class StreamBatch {
public:
    using policy = P;
    using backend = Backend;

    StreamBatch(int streams, int width, int height, const Params& params = Params{},
                const typename Backend::Options& options = {})
        : seg_(detail::StackedStreams{streams}, width, height, params, options), streams_(streams), width_(width),
          height_(height)
    {
        if constexpr (P::has_colour) colour_.assign(stacked_bytes<typename P::colour_layout>(), 0);
        if constexpr (P::has_depth) depth_.assign(stacked_bytes<typename P::depth_layout>(), 0);
        for (int s = 0; s < streams_; ++s) {
            colour_what_.push_back("colour (stream " + std::to_string(s) + ")");
            depth_what_.push_back("depth (stream " + std::to_string(s) + ")");
        }
    }

    /// One colour and one depth frame of every stream (policies with both).
    const Result& apply(const std::vector<ImageView>& colour, const std::vector<ImageView>& depth)
    {
        return apply(colour, depth, seg_.params().learningRate);
    }
    const Result& apply(const std::vector<ImageView>& colour, const std::vector<ImageView>& depth, double learning_rate)
    {
        static_assert(P::has_colour && P::has_depth,
                      "rgbdgmm::StreamBatch::apply(colour, depth): this policy has one stream per camera; call apply(frames)");
        const auto held = in_use_.enter("StreamBatch", "apply");
        check<typename P::colour_layout>(colour, colour_what_);
        check<typename P::depth_layout>(depth, depth_what_);
        stack<typename P::colour_layout>(colour, colour_);
        stack<typename P::depth_layout>(depth, depth_);
        return seg_.apply(stacked_view<typename P::colour_layout>(colour_), stacked_view<typename P::depth_layout>(depth_),
                          learning_rate);
    }

    /// One frame of every stream (NoColour or NoDepth policies).
    const Result& apply(const std::vector<ImageView>& frames) { return apply(frames, seg_.params().learningRate); }
    const Result& apply(const std::vector<ImageView>& frames, double learning_rate)
    {
        static_assert(!(P::has_colour && P::has_depth),
                      "rgbdgmm::StreamBatch::apply(frames): this policy takes colour and depth frames");
        const auto held = in_use_.enter("StreamBatch", "apply");
        using Layout = std::conditional_t<P::has_colour, typename P::colour_layout, typename P::depth_layout>;
        std::vector<std::uint8_t>& into = P::has_colour ? colour_ : depth_;
        check<Layout>(frames, P::has_colour ? colour_what_ : depth_what_);
        stack<Layout>(frames, into);
        return seg_.apply(stacked_view<Layout>(into), learning_rate);
    }

    int streams() const { return streams_; }
    int width() const { return width_; }
    int height() const { return height_; }
    std::uint64_t frames_seen() const { return seg_.frames_seen(); }

    /// Stream s's masks of the last apply() (0 / 255, 127 = shadow), valid
    /// until the next one.
    ImageView fused_mask(int s) const { return mask(seg_.result().fused_mask, s); }
    ImageView colour_mask(int s) const
    {
        static_assert(P::has_colour, "rgbdgmm::StreamBatch::colour_mask: this policy has no colour stream");
        return mask(seg_.result().colour_mask, s);
    }
    ImageView depth_mask(int s) const
    {
        static_assert(P::depth_mixture, "rgbdgmm::StreamBatch::depth_mask: this policy has no depth mixture");
        return mask(seg_.result().depth_mask, s);
    }
    /// Every stream's planes, stream s on rows [s * height, (s + 1) * height).
    const Result& stacked_result() const { return seg_.result(); }

    /// Stream s's model, as Segmenter::state() of its own would give it.
    State state(int s) const
    {
        const auto held = in_use_.enter("StreamBatch", "state");
        const State all = seg_.state();
        State one = single_shape();
        one.frames_seen = all.frames_seen;
        copy_stream(all, one, stream_index(s), false);
        return one;
    }
    /// Continue stream s from a model saved by any Segmenter or StreamBatch of
    /// this policy and size. It must have seen as many frames as the others
    /// (the streams advance together); the others keep theirs.
    void set_state(int s, const State& one)
    {
        const auto held = in_use_.enter("StreamBatch", "set_state");
        const int index = stream_index(s);
        State all = seg_.state();
        check_stream_state(one, all, seg_.frames_seen(), "the batch's streams", "set_state: the state");
        copy_stream(one, all, index, true);
        seg_.set_state(all);  // checks the values, as Segmenter::set_state does
    }

    /// Every stream's model at once, states[s] for stream s (a batch rebuilt
    /// with other streams, each carrying its model): they must have seen the
    /// same number of frames, which the batch then has seen too.
    void set_states(const std::vector<State>& states)
    {
        const auto held = in_use_.enter("StreamBatch", "set_states");
        if (states.size() != static_cast<std::size_t>(streams_))
            throw std::invalid_argument("rgbdgmm: StreamBatch::set_states: " + std::to_string(states.size()) +
                                        " states; expected one per stream, " + std::to_string(streams_));
        State all = seg_.state();
        for (int s = 0; s < streams_; ++s) {
            const std::string what = "set_states: stream " + std::to_string(s);
            check_stream_state(states[static_cast<std::size_t>(s)], all, states.front().frames_seen, "stream 0",
                               what.c_str());
            copy_stream(states[static_cast<std::size_t>(s)], all, s, true);
        }
        all.frames_seen = states.front().frames_seen;
        seg_.set_state(all);
    }

    const Params& params() const { return seg_.params(); }
    /// New parameters for every stream from the next frame; the models are kept.
    void set_params(const Params& p) { seg_.set_params(p); }
    /// Forget every stream's model.
    void reset() { seg_.reset(); }

private:
    template <class L>
    std::size_t stacked_bytes() const
    {
        return static_cast<std::size_t>(streams_) * static_cast<std::size_t>(height_) * row_bytes<L>();
    }
    template <class L>
    std::size_t row_bytes() const
    {
        return static_cast<std::size_t>(width_) * bytes_per_pixel(L::format);
    }
    template <class L>
    ImageView stacked_view(const std::vector<std::uint8_t>& bytes) const
    {
        return ImageView::of<L>(reinterpret_cast<const layout_element_t<L>*>(bytes.data()), width_, streams_ * height_);
    }
    /// Every stream's view, before any is copied.
    template <class L>
    void check(const std::vector<ImageView>& views, const std::vector<std::string>& what) const
    {
        if (views.size() != static_cast<std::size_t>(streams_))
            throw std::invalid_argument("rgbdgmm: StreamBatch: " + std::to_string(views.size()) +
                                        " frames; expected one per stream, " + std::to_string(streams_));
        for (std::size_t s = 0; s < views.size(); ++s) check_view(views[s], L::format, width_, height_, what[s].c_str());
    }
    /// Copies stream s's frame to rows [s * height, (s + 1) * height).
    template <class L>
    void stack(const std::vector<ImageView>& views, std::vector<std::uint8_t>& into) const
    {
        const std::size_t row = row_bytes<L>();
        std::uint8_t* to = into.data();
        for (const ImageView& v : views)
            for (int y = 0; y < height_; ++y, to += row) std::memcpy(to, v.row<std::uint8_t>(y), row);
    }
    ImageView mask(const Plane<std::uint8_t>& plane, int s) const
    {
        const std::size_t offset = static_cast<std::size_t>(stream_index(s)) * width_ * height_;
        return ImageView::gray8(plane.data.data() + offset, width_, height_);
    }
    int stream_index(int s) const
    {
        if (s < 0 || s >= streams_)
            throw std::invalid_argument("rgbdgmm: StreamBatch: stream " + std::to_string(s) + "; expected 0 to " +
                                        std::to_string(streams_ - 1));
        return s;
    }
    State single_shape() const { return State::for_policy<P>(width_, height_, width_, height_); }
    /// Throws std::invalid_argument where `one` cannot be a stream of this
    /// batch: another shape or policy than `all`'s streams, or another
    /// number of frames seen than `frames` (those of `others`).
    void check_stream_state(const State& one, const State& all, std::uint64_t frames, const char* others,
                            const char* what) const
    {
        const std::string head = std::string("rgbdgmm: StreamBatch::") + what;
        if (!single_shape().same_shape(one))
            throw std::invalid_argument(head + ": the state's shape (modes, channels, sizes) does not match one stream "
                                               "of this batch");
        if (one.frames_seen != frames)
            throw std::invalid_argument(head + " has seen " + std::to_string(one.frames_seen) + " frames, " + others +
                                        " " + std::to_string(frames) + " (the streams advance together)");
        if (!one.policy.empty() && one.policy != all.policy)
            throw std::invalid_argument(head + ": the state belongs to policy " + one.policy.describe() +
                                        "; this batch's is " + all.policy.describe());
    }

    /// Copies stream s's part of every plane between a stacked state and a
    /// single stream's (to_stacked: one -> all). Each plane of the stacked
    /// state holds the streams' planes back to back.
    void copy_stream(const State& from, State& to, int s, bool to_stacked) const
    {
        const std::size_t plane = static_cast<std::size_t>(width_) * height_;
        auto planes = [&](const auto& src, auto& dst) {
            const auto& stacked = to_stacked ? dst : src;
            const std::size_t count = stacked.size() / (plane * static_cast<std::size_t>(streams_));
            for (std::size_t k = 0; k < count; ++k) {
                const std::size_t at = (k * streams_ + static_cast<std::size_t>(s)) * plane;
                const std::size_t one = k * plane;
                if (to_stacked)
                    std::copy(src.begin() + one, src.begin() + one + plane, dst.begin() + at);
                else
                    std::copy(src.begin() + at, src.begin() + at + plane, dst.begin() + one);
            }
        };
        auto mixture = [&](const MixtureState& a, MixtureState& b) {
            planes(a.weight, b.weight);
            planes(a.variance, b.variance);
            planes(a.mean, b.mean);
            planes(a.modes_used, b.modes_used);
        };
        mixture(from.colour, to.colour);
        mixture(from.depth, to.depth);
        planes(from.fusion_counter, to.fusion_counter);
        planes(from.fusion_output, to.fusion_output);
    }

    Segmenter<P, Backend> seg_;
    int streams_;
    int width_;
    int height_;
    detail::ExclusiveUse in_use_;  ///< one call at a time (exclusive_use.hpp)
    std::vector<std::uint8_t> colour_;  ///< every stream's colour frame, stacked
    std::vector<std::uint8_t> depth_;   ///< ... and depth frame
    std::vector<std::string> colour_what_, depth_what_;  ///< "colour (stream s)": error messages without a per-frame string
};

}  // namespace rgbdgmm
