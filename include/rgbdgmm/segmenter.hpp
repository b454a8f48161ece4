// rgbdgmm/segmenter.hpp - the front end: checks what comes in, counts frames,
// derives the frame's constants once, and lets a backend do the arithmetic.
//
//   rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend> seg(640, 480);
//   const rgbdgmm::Result& r = seg.apply(colour_view, depth_view);
//   // r.fused_mask, r.colour_mask, r.depth_mask: 0 / 255 (127 = shadow)
//
// With a Calibration the depth frames come from their own camera and are
// registered into the colour frame (registration.hpp), in either order:
//   RegistrationOrder::foreground - model depth in the depth camera's grid and
//     register its foreground (the paper's order; a stable per-pixel history);
//   RegistrationOrder::raw_depth - register the raw depth, then model it in
//     the colour grid (one grid for everything; holes move with the scene).
// registration.hpp's header weighs the two. Registration runs on the host
// (the scalar reference passes) unless the backend's engine runs it itself.
//
// What a backend provides (name, Options, Engine<P> and its optional
// members, registration included) is engine_contract.hpp; Segmenter checks it.
//
// Any error - a frame of the wrong size or type, a null or empty frame, an
// impossible stride, a bad parameter or state - throws std::invalid_argument
// saying what was wrong and what was expected, before the model is touched.
//
// Threads: one segmenter takes one call at a time. A call that touches the
// model or the result while another call of the same segmenter runs throws
// std::logic_error (exclusive_use.hpp); the plain getters (width(), params(),
// frames_seen(), result()) are not checked and must not race with a call.
// Distinct segmenters are independent, on any threads.
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "calibration.hpp"
#include "depth.hpp"
#include "engine_contract.hpp"
#include "exclusive_use.hpp"
#include "frame.hpp"
#include "kernel/mixture.h"
#include "kernel/pixel.h"
#include "params.hpp"
#include "policy.hpp"
#include "registration.hpp"
#include "state.hpp"

namespace rgbdgmm {

enum class RegistrationOrder {
    foreground,  ///< register the depth mixture's foreground (the paper's order)
    raw_depth,   ///< register the raw depth and model it in the colour grid
};

template <class P, class Backend>
class StreamBatch;

namespace detail {
/// Segmenter's grid as `count` frames of height rows stacked (StreamBatch).
struct StackedStreams {
    int count;
};
}  // namespace detail

template <class P, class Backend>
class Segmenter {
public:
    using policy = P;
    using backend = Backend;
    static_assert(check_engine_contract<P, Backend>(), "rgbdgmm::Segmenter: the backend breaks the engine contract");

    /// A model for colour and depth frames of width x height (depth already
    /// registered to the colour camera, or the same camera).
    Segmenter(int width, int height, const Params& params = Params{}, const typename Backend::Options& options = {})
        : width_(checked_size(width, "width")), height_(checked_height(width_, height, "height")), depth_width_(width_),
          depth_height_(height_), params_(checked(params)), engine_(width_, height_, width_, height_, options)
    {
        allocate_result();
    }

    /// A model for colour frames of calibration.colour's size and depth frames
    /// of calibration.depth's size, registered into the colour frame in the
    /// given order. An identity calibration needs no registration.
    Segmenter(const Calibration& calibration, const Params& params = Params{},
              RegistrationOrder order = RegistrationOrder::foreground, const RegistrationOptions& registration = {},
              const typename Backend::Options& options = {})
        : width_(checked_size(calibration.colour.width, "colour width")),
          height_(checked_height(width_, calibration.colour.height, "colour height")),
          depth_width_(checked_size(calibration.depth.width, "depth width")),
          depth_height_(checked_height(depth_width_, calibration.depth.height, "depth height")), params_(checked(params)),
          order_(order), registration_(make_registration(calibration, registration)),
          engine_(width_, height_, registers_foreground() ? depth_width_ : width_,
                  registers_foreground() ? depth_height_ : height_, options)
    {
        static_assert(P::has_colour && P::has_depth,
                      "rgbdgmm::Segmenter(Calibration): registration needs a colour and a depth stream");
        if (registers_foreground() && !P::depth_mixture)
            throw std::invalid_argument("rgbdgmm: AugmentedBgrd has no depth foreground to register; use "
                                        "RegistrationOrder::raw_depth");
        if (registers_foreground() && !detail::has_split_stages<Engine>::value &&
            !detail::has_registered_foreground<Engine>::value)
            throw std::invalid_argument(std::string("rgbdgmm: the ") + Backend::name +
                                        " backend cannot register the depth foreground; use RegistrationOrder::raw_depth");
        allocate_result();
        // The host registration's scratch buffers are sized on first use:
        // engines that register by themselves never need them.
    }

    /// One colour and one depth frame (policies with both streams).
    const Result& apply(const ImageView& colour, const ImageView& depth) { return apply(colour, depth, params_.learningRate); }

    const Result& apply(const ImageView& colour, const ImageView& depth, double learning_rate)
    {
        static_assert(P::has_colour && P::has_depth, "rgbdgmm::Segmenter::apply(colour, depth): this policy has one stream; "
                                                     "call apply(frame)");
        return run(FrameInputs{colour, depth}, learning_rate);
    }

    /// One frame of the policy's only stream (NoColour or NoDepth policies).
    const Result& apply(const ImageView& frame) { return apply(frame, params_.learningRate); }

    const Result& apply(const ImageView& frame, double learning_rate)
    {
        static_assert(!(P::has_colour && P::has_depth),
                      "rgbdgmm::Segmenter::apply(frame): this policy takes a colour and a depth frame");
        if constexpr (P::has_colour)
            return run(FrameInputs{frame, ImageView{}}, learning_rate);
        else
            return run(FrameInputs{ImageView{}, frame}, learning_rate);
    }

    /// Overlapped use, for backends with a pipeline (OpenCLBackend): submit()
    /// queues a frame and returns its number at once (the views are copied
    /// first); receive() waits for the oldest frame in flight and gives its
    /// result. Results come in submission order and equal apply()'s. Frames
    /// share one grid (no registration). submit() when full() throws.
    std::uint64_t submit(const ImageView& colour, const ImageView& depth)
    {
        return submit(colour, depth, params_.learningRate);
    }
    std::uint64_t submit(const ImageView& colour, const ImageView& depth, double learning_rate)
    {
        static_assert(P::has_colour && P::has_depth, "rgbdgmm::Segmenter::submit(colour, depth): this policy has one "
                                                     "stream; call submit(frame)");
        return enqueue(FrameInputs{colour, depth}, learning_rate);
    }
    std::uint64_t submit(const ImageView& frame) { return submit(frame, params_.learningRate); }
    std::uint64_t submit(const ImageView& frame, double learning_rate)
    {
        static_assert(!(P::has_colour && P::has_depth),
                      "rgbdgmm::Segmenter::submit(frame): this policy takes a colour and a depth frame");
        if constexpr (P::has_colour)
            return enqueue(FrameInputs{frame, ImageView{}}, learning_rate);
        else
            return enqueue(FrameInputs{ImageView{}, frame}, learning_rate);
    }
    const Result& receive()
    {
        static_assert(detail::has_pipeline<Engine>::value, "rgbdgmm::Segmenter::receive: this backend has no pipeline");
        const auto held = in_use_.enter("Segmenter", "receive");
        if (engine_.in_flight() == 0) throw std::logic_error("rgbdgmm: receive() with no frame in flight");
        engine_.receive(result_);
        return result_;
    }
    int in_flight() const
    {
        if constexpr (detail::has_pipeline<Engine>::value)
            return engine_.in_flight();
        else
            return 0;
    }
    bool full() const
    {
        static_assert(detail::has_pipeline<Engine>::value, "rgbdgmm::Segmenter::full: this backend has no pipeline");
        return engine_.full();
    }
    int pipeline_depth() const
    {
        static_assert(detail::has_pipeline<Engine>::value, "rgbdgmm::Segmenter::pipeline_depth: this backend has no pipeline");
        return engine_.pipeline_depth();
    }

    /// The masks of the last apply() or receive().
    const Result& result() const { return result_; }

    /// The colour background, 8-bit, as the model observes it: B,G,R for
    /// every three-channel layout (OpenCV's getBackgroundImage), grey for Gray8.
    Plane<std::uint8_t> background_colour() const
    {
        static_assert(P::has_colour, "rgbdgmm::Segmenter::background_colour: this policy has no colour stream");
        const auto held = in_use_.enter("Segmenter", "background_colour");
        constexpr int channels = P::colour_layout::channels;
        const MixtureState& m = engine_.state().colour;
        Plane<std::uint8_t> out(m.width, m.height, channels);
        float value[RGBDGMM_MAX_CHANNELS];
        for (int p = 0; p < m.plane(); ++p) {
            rgbdgmm_mixture_background(m.weight.data(), m.mean.data(), m.modes_used.data(), p, m.plane(), m.channels,
                                       static_cast<float>(params_.colour.backgroundRatio), value);
            for (int c = 0; c < channels; ++c)
                out.data[static_cast<std::size_t>(p) * channels + c] = static_cast<std::uint8_t>(rgbdgmm_round_clamp(value[c], 0, 255));
        }
        return out;
    }

    /// The depth background in millimetres (0 where never seen).
    Plane<std::uint16_t> background_depth() const
    {
        static_assert(P::depth_mixture, "rgbdgmm::Segmenter::background_depth: this policy has no depth mixture");
        const auto held = in_use_.enter("Segmenter", "background_depth");
        const MixtureState& m = engine_.state().depth;
        Plane<std::uint16_t> out(m.width, m.height);
        float value;
        for (int p = 0; p < m.plane(); ++p) {
            rgbdgmm_mixture_background(m.weight.data(), m.mean.data(), m.modes_used.data(), p, m.plane(), 1,
                                       static_cast<float>(params_.depth.backgroundRatio), &value);
            out.data[static_cast<std::size_t>(p)] = static_cast<std::uint16_t>(rgbdgmm_round_clamp(value, 0, 65535));
        }
        return out;
    }

    /// Forget everything learned: the next frame starts a new model.
    void reset()
    {
        const auto held = in_use_.enter("Segmenter", "reset");
        clear_model();
    }

    /// A copy of the model (from the device, for device backends).
    State state() const
    {
        const auto held = in_use_.enter("Segmenter", "state");
        State s = engine_.state();
        s.frames_seen = frames_seen_;
        s.policy = state_policy<P>();
        return s;
    }

    /// Continue from a model saved by state() of any backend. Throws
    /// std::invalid_argument, the model untouched, for a state of another
    /// shape or policy or one state_problem() refuses.
    void set_state(const State& s)
    {
        const auto held = in_use_.enter("Segmenter", "set_state");
        const State expected = registers_foreground()
                                   ? State::for_policy<P>(width_, height_, depth_width_, depth_height_)
                                   : State::for_policy<P>(width_, height_, width_, height_);
        if (!expected.same_shape(s))
            throw std::invalid_argument("rgbdgmm: set_state: the state's shape (modes, channels, sizes) does not match this "
                                        "segmenter's policy and frame size");
        // A hand-made state records no policy; one from state() or a file does.
        if (!s.policy.empty() && s.policy != expected.policy)
            throw std::invalid_argument("rgbdgmm: set_state: the state belongs to policy " + s.policy.describe() +
                                        "; this segmenter's is " + expected.policy.describe());
        const std::string problem = state_problem(s, expected.policy.counter_limit);
        if (!problem.empty()) throw std::invalid_argument("rgbdgmm: set_state: " + problem);
        engine_.set_state(s);
        frames_seen_ = s.frames_seen;
    }

    const Params& params() const { return params_; }
    /// New parameters apply from the next frame; the model is kept.
    void set_params(const Params& p)
    {
        const auto held = in_use_.enter("Segmenter", "set_params");
        params_ = checked(p);
    }

    int width() const { return width_; }
    int height() const { return height_; }
    /// The size depth frames must have (the colour size unless calibrated).
    int depth_width() const { return depth_width_; }
    int depth_height() const { return depth_height_; }
    /// The registration in use; nullptr for one shared grid.
    const Registration* registration() const { return registration_ ? &*registration_ : nullptr; }
    std::uint64_t frames_seen() const { return frames_seen_; }

private:
    using Engine = typename Backend::template Engine<P>;
    friend class StreamBatch<P, Backend>;

    /// StreamBatch's model: `stacked.count` frames of width x height, one
    /// above the other, each a camera with its own frame context.
    Segmenter(detail::StackedStreams stacked, int width, int height, const Params& params,
              const typename Backend::Options& options)
        : width_(checked_size(width, "width")),
          height_(checked_height(width_, stacked_height(stacked.count, height), "height")), depth_width_(width_),
          depth_height_(height_), params_(checked(params)), engine_(width_, height_, width_, height_, options)
    {
        static_assert(detail::has_streams<Engine>::value,
                      "rgbdgmm::StreamBatch: the backend's engine has no set_streams (engine_contract.hpp)");
        engine_.set_streams(stacked.count);
        allocate_result();
    }
    static int stacked_height(int streams, int height)
    {
        if (streams < 1) throw std::invalid_argument("rgbdgmm: StreamBatch streams = " + std::to_string(streams) + "; expected >= 1");
        checked_size(height, "height");
        if (static_cast<std::int64_t>(streams) * height > std::numeric_limits<int>::max())
            throw std::invalid_argument("rgbdgmm: StreamBatch of " + std::to_string(streams) + " streams of " +
                                        std::to_string(height) + " rows is too large");
        return streams * height;
    }

    static std::optional<Registration> make_registration(const Calibration& c, const RegistrationOptions& o)
    {
        validate(c);
        if (c.is_identity()) return std::nullopt;
        return Registration(c, o);
    }
    bool registers_foreground() const { return registration_ && order_ == RegistrationOrder::foreground; }

    static int checked_size(int v, const char* what)
    {
        if (v <= 0) throw std::invalid_argument(std::string("rgbdgmm: Segmenter ") + what + " = " + std::to_string(v) + "; expected > 0");
        return v;
    }
    static const Params& checked(const Params& p)
    {
        validate(p);
        return p;
    }
    /// The height, once it and the frame's size are known to be possible.
    /// Called from the member initialisers, so that a frame too large is
    /// refused before anything is allocated. Kernel indices are int: the
    /// largest plane index must fit.
    static int checked_height(int width, int height, const char* what)
    {
        checked_size(height, what);
        const std::int64_t planes = static_cast<std::int64_t>(P::modes) * (RGBDGMM_MAX_CHANNELS + 2);
        if (static_cast<std::int64_t>(width) * height * planes >= (std::int64_t{1} << 31))
            throw std::invalid_argument("rgbdgmm: frame of " + std::to_string(width) + "x" + std::to_string(height) +
                                        " is too large (the model's planes must have fewer than 2^31 entries)");
        return height;
    }
    /// Every plane of the table (frame.hpp) that this policy and order have,
    /// on its grid: the depth mixture's is the depth camera's when the depth
    /// foreground is registered.
    void allocate_result()
    {
        const bool registering = registers_foreground();
        for_each_plane(result_, [&](int, PlaneSource source, auto& plane) {
            if (!has_plane<P>(source, registering)) return;
            const bool depth_grid = source == PlaneSource::depth && registering;
            plane = std::decay_t<decltype(plane)>(depth_grid ? depth_width_ : width_, depth_grid ? depth_height_ : height_);
        });
    }

    void clear_model()
    {
        engine_.clear();
        frames_seen_ = 0;
    }

    /// Checks a frame and derives its constants; nothing is touched before
    /// every check has passed.
    FrameParams prepare(const FrameInputs& in, double learning_rate)
    {
        if constexpr (P::has_colour) check_view(in.colour, P::colour_layout::format, width_, height_, "colour");
        if constexpr (P::has_depth) check_view(in.depth, P::depth_layout::format, depth_width_, depth_height_, "depth");
        validate_learning_rate(learning_rate);
        if (learning_rate == 1.0) clear_model();  // MOG2: a rate of 1 restarts the model from this frame
        return derive_frame_params(params_, learning_rate, frames_seen_ + 1, P::fuses);
    }

    std::uint64_t enqueue(const FrameInputs& in, double learning_rate)
    {
        static_assert(detail::has_pipeline<Engine>::value, "rgbdgmm::Segmenter::submit: this backend has no pipeline");
        const auto held = in_use_.enter("Segmenter", "submit");
        if (registration_)
            throw std::invalid_argument("rgbdgmm: submit(): pipelined frames share one grid; use apply() with a calibration");
        if (engine_.full())
            throw std::logic_error("rgbdgmm: submit(): " + std::to_string(engine_.pipeline_depth()) +
                                   " frames in flight; receive() one before submitting more");
        const FrameParams fp = prepare(in, learning_rate);
        engine_.submit(in, fp);
        return ++frames_seen_;
    }

    const Result& run(const FrameInputs& in, double learning_rate)
    {
        const auto held = in_use_.enter("Segmenter", "apply");
        if (in_flight() != 0)
            throw std::logic_error("rgbdgmm: apply() while submitted frames are in flight; receive() them first");
        const FrameParams fp = prepare(in, learning_rate);
        if (!registration_)
            engine_.process(in, fp, result_);
        else if (order_ == RegistrationOrder::foreground)
            process_registering_foreground(in, fp);
        else if constexpr (P::has_depth && detail::has_registered_raw<Engine>::value)
            engine_.process_raw_registered(in, fp, *registration_, result_);
        else
            engine_.process(FrameInputs{in.colour, register_raw_depth(in.depth)}, fp, result_);
        ++frames_seen_;
        return result_;
    }

    void process_registering_foreground(const FrameInputs& in, const FrameParams& fp)
    {
        if constexpr (detail::has_registered_foreground<Engine>::value && P::depth_mixture) {
            engine_.process_registered(in, fp, *registration_, result_);
        } else if constexpr (detail::has_split_stages<Engine>::value && P::depth_mixture) {
            engine_.mixtures(in, fp, result_);
            depth_mm_.resize(static_cast<std::size_t>(depth_width_) * depth_height_);
            depth_to_mm<typename P::depth_layout>(in.depth, depth_mm_.data());
            registration_->run(depth_mm_.data(), result_.depth_mask.data.data(), result_.depth_margin.data.data(),
                               result_.registered_depth_mm.data.data(), result_.registered_depth_mask.data.data(),
                               result_.registered_depth_margin.data.data());
            engine_.fuse(in, fp, result_);
        }
    }

    /// The depth frame registered into the colour grid, in the policy's own
    /// depth layout (its from_mm: whole millimetres for Depth16).
    ImageView register_raw_depth(const ImageView& depth)
    {
        if constexpr (P::has_depth) {
            depth_mm_.resize(static_cast<std::size_t>(depth_width_) * depth_height_);
            registered_depth_.resize(static_cast<std::size_t>(width_) * height_);
            depth_to_mm<typename P::depth_layout>(depth, depth_mm_.data());
            registration_->register_depth(depth_mm_.data(), registered_depth_.mm.data());
            registered_depth_.convert(0, width_ * height_);
            return registered_depth_.view(width_, height_);
        }
        return depth;
    }

    int width_;
    int height_;
    int depth_width_;
    int depth_height_;
    Params params_;
    RegistrationOrder order_ = RegistrationOrder::foreground;
    std::optional<Registration> registration_;
    Engine engine_;
    Result result_;
    std::uint64_t frames_seen_ = 0;
    detail::ExclusiveUse in_use_;                 ///< one call at a time (exclusive_use.hpp)
    std::vector<float> depth_mm_;                 ///< the depth frame as float mm, for registration
    RegisteredDepth<typename P::depth_layout> registered_depth_;  ///< raw_depth order: the registered depth frame
};

}  // namespace rgbdgmm
