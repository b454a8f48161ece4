// rgbdgmm/any_segmenter.hpp - a Segmenter whose policy and backend are chosen
// at run time: the number of Gaussians, the layouts, the fusion rule and the
// backend by value, behind one virtual interface. What the tool, the OpenCV
// subtractors (and through them Python) and the GStreamer elements run.
//
//   using Offered = rgbdgmm::StreamList<rgbdgmm::Streams<rgbdgmm::ColourBgr8, rgbdgmm::Depth16>>;
//   rgbdgmm::AnySegmenterSpec spec;            // backend, mixtures, layouts, fusion, size, ...
//   spec.depth = rgbdgmm::Depth16::name;
//   std::unique_ptr<rgbdgmm::AnySegmenter> seg =
//       rgbdgmm::make_any_segmenter<Offered, rgbdgmm::BuiltBackends>(spec);   // <rgbdgmm/backends/all.hpp>
//   seg->apply(colour, depth);
//
// Every combination a program may pick is compiled into it, so each program
// names the layout pairs it offers (StreamList) and the backends (a
// BackendList: BuiltBackends, or one backend per translation unit), and may
// name the rules; the fused pairs are built for every rule. The models
// are templates on the backend tags, which sit in the lane namespace
// (kernel/compat.h), so they keep apart across lane counts too.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "backend_list.hpp"
#include "fusion_list.hpp"
#include "named_types.hpp"
#include "segmenter.hpp"

namespace rgbdgmm {

/// One segmenter of a policy and backend chosen at run time.
class AnySegmenter {
public:
    virtual ~AnySegmenter() = default;
    /// The frames the policy takes (the one it lacks is ignored, and may be
    /// empty), at the parameters' learning rate or at learning_rate.
    virtual const Result& apply(const ImageView& colour, const ImageView& depth) = 0;
    virtual const Result& apply(const ImageView& colour, const ImageView& depth, double learning_rate) = 0;
    /// `params` replace the model's from this frame on, then the frames at
    /// learning_rate; both are checked before the model is touched.
    const Result& apply(const ImageView& colour, const ImageView& depth, const Params& params, double learning_rate)
    {
        validate_learning_rate(learning_rate);
        set_params(params);
        return apply(colour, depth, learning_rate);
    }
    virtual const Params& params() const = 0;
    virtual void set_params(const Params& params) = 0;
    /// The colour background; empty for a policy without colour.
    virtual Plane<std::uint8_t> background_colour() const = 0;
    /// The depth background in mm; empty for a policy without a depth mixture.
    virtual Plane<std::uint16_t> background_depth() const = 0;
    virtual State state() const = 0;
    virtual void set_state(const State& s) = 0;
    virtual int width() const = 0;
    virtual int height() const = 0;
    /// e.g. "Policy<Mixtures<5>, ColourBgr8, Depth16, chroma> on scalar".
    virtual std::string description() const = 0;
};

/// A colour and a depth layout (NoColour / NoDepth for none) a program offers.
template <class Colour, class Depth>
struct Streams {
    using colour = Colour;
    using depth = Depth;
    static inline const std::string name = std::string(Colour::name) + " with " + Depth::name;
};

template <class... S>
struct StreamList {};

/// What make_any_segmenter builds.
struct AnySegmenterSpec {
    std::string backend = "scalar";  ///< a backend's name
    int mixtures = 5;                ///< one of any_mixture_counts
    std::string colour = ColourBgr8::name;  ///< a layout's name (NoColour::name: none)
    std::string depth = NoDepth::name;      ///< a layout's name (NoDepth::name: none)
    std::string fusion;  ///< colour and depth: a rule's name, empty for DefaultFusionRule
    int width = 0;       ///< the frames' size; a calibration gives both cameras' sizes itself
    int height = 0;
    Params params;
    int threads = 0;  ///< backends whose Options have a thread count: 0 = all hardware threads
    /// Depth from its own camera, registered into the colour frame in `order`.
    std::optional<Calibration> calibration;
    RegistrationOrder order = RegistrationOrder::foreground;
};

/// The mixture counts the run-time choice is built for, the one list of them:
/// with_mixture_count instantiates each, and the tool, the OpenCV
/// subtractors, Python and GStreamer check and name them from here.
using AnyMixtureCounts = std::integer_sequence<int, 3, 5>;

namespace detail {
template <int... M>
std::vector<int> int_list(std::integer_sequence<int, M...>)
{
    return {M...};
}
template <int First, int... Rest, class F>
auto with_int_in(std::integer_sequence<int, First, Rest...>, int value, F& f, const std::string& refusal)
{
    // The return type comes from this call, not a trailing decltype (see with_named_as_first).
    if (value == First) return f(std::integral_constant<int, First>{});
    using R = std::decay_t<decltype(f(std::integral_constant<int, First>{}))>;
    if constexpr (sizeof...(Rest) > 0)
        return static_cast<R>(with_int_in(std::integer_sequence<int, Rest...>{}, value, f, refusal));
    else
        throw std::invalid_argument(refusal);
}
}  // namespace detail

inline std::vector<int> any_mixture_counts() { return detail::int_list(AnyMixtureCounts{}); }
inline bool is_any_mixture_count(int modes)
{
    for (const int m : any_mixture_counts())
        if (m == modes) return true;
    return false;
}
/// "3 or 5": the counts for a message.
inline std::string any_mixture_counts_text()
{
    const std::vector<int> counts = any_mixture_counts();
    std::string s;
    for (std::size_t i = 0; i < counts.size(); ++i)
        s += (i == 0 ? "" : i + 1 == counts.size() ? " or " : ", ") + std::to_string(counts[i]);
    return s;
}

/// f(std::integral_constant<int, M>{}) for M = modes; std::invalid_argument(refusal)
/// where modes is not one of the counts.
template <class F>
decltype(auto) with_mixture_count(int modes, F&& f, const std::string& refusal)
{
    return detail::with_int_in(AnyMixtureCounts{}, modes, f, refusal);
}

/// The AnySegmenter of Segmenter<P, Backend>.
template <class P, class Backend>
class AnySegmenterOf final : public AnySegmenter {
public:
    using AnySegmenter::apply;
    explicit AnySegmenterOf(const AnySegmenterSpec& spec)
    {
        typename Backend::Options options{};
        if constexpr (has_thread_count<Backend>::value) options.threads = spec.threads;
        if constexpr (P::has_colour && P::has_depth) {
            if (spec.calibration) {
                seg_.emplace(*spec.calibration, spec.params, spec.order, RegistrationOptions{}, options);
                return;
            }
        }
        if (spec.calibration && !spec.calibration->is_identity())
            throw std::invalid_argument("a calibration registers depth into colour; this modality has only one stream");
        seg_.emplace(spec.width, spec.height, spec.params, options);
    }
    const Result& apply(const ImageView& colour, const ImageView& depth) override
    {
        return apply(colour, depth, seg_->params().learningRate);
    }
    const Result& apply(const ImageView& colour, const ImageView& depth, double learning_rate) override
    {
        if constexpr (P::has_colour && P::has_depth)
            return seg_->apply(colour, depth, learning_rate);
        else if constexpr (P::has_colour)
            return seg_->apply(colour, learning_rate);
        else
            return seg_->apply(depth, learning_rate);
    }
    const Params& params() const override { return seg_->params(); }
    void set_params(const Params& params) override { seg_->set_params(params); }
    Plane<std::uint8_t> background_colour() const override
    {
        if constexpr (P::has_colour)
            return seg_->background_colour();
        else
            return {};
    }
    Plane<std::uint16_t> background_depth() const override
    {
        if constexpr (P::depth_mixture)
            return seg_->background_depth();
        else
            return {};
    }
    State state() const override { return seg_->state(); }
    void set_state(const State& s) override { seg_->set_state(s); }
    int width() const override { return seg_->width(); }
    int height() const override { return seg_->height(); }
    std::string description() const override
    {
        std::string s = "Policy<Mixtures<" + std::to_string(P::modes) + ">, " + P::colour_layout::name + ", " +
                        P::depth_layout::name;
        if constexpr (P::fuses) s += std::string(", ") + P::fusion::name;
        return s + "> on " + Backend::name;
    }

private:
    std::optional<Segmenter<P, Backend>> seg_;
};

namespace detail {

/// Makes the AnySegmenter of a pair S (a Streams) on Backend with Modes
/// Gaussians: the pair's policy, or with both streams the one of spec's rule.
template <class Backend, int Modes, class Rules>
struct AnySegmenterMaker {
    const AnySegmenterSpec& spec;
    template <class S>
    std::unique_ptr<AnySegmenter> operator()(type_tag<S>) const
    {
        using Plain = Policy<Mixtures<Modes>, typename S::colour, typename S::depth>;
        if constexpr (!Plain::fuses) {
            return std::make_unique<AnySegmenterOf<Plain, Backend>>(spec);
        } else {
            const std::string rule = spec.fusion.empty() ? std::string(DefaultFusionRule::name) : spec.fusion;
            return with_fusion_rule<Rules>(rule, [this](auto tag) -> std::unique_ptr<AnySegmenter> {
                using P = Policy<Mixtures<Modes>, typename S::colour, typename S::depth, typename decltype(tag)::type>;
                return std::make_unique<AnySegmenterOf<P, Backend>>(spec);
            });
        }
    }
};

template <class Backend, class Offered, class Rules>
std::unique_ptr<AnySegmenter> make_any_segmenter_on(const AnySegmenterSpec& spec)
{
    const std::string refusal =
        "rgbdgmm: " + std::to_string(spec.mixtures) + " mixtures; built for " + any_mixture_counts_text();
    return with_mixture_count(spec.mixtures, [&](auto modes) -> std::unique_ptr<AnySegmenter> {
        AnySegmenterMaker<Backend, decltype(modes)::value, Rules> make{spec};
        const std::string pair = spec.colour + " with " + spec.depth;
        return with_named<std::unique_ptr<AnySegmenter>>(
            pair, make, "rgbdgmm: no segmenter of " + pair + " here; offered: " + names_text(type_names(Offered{}), ", "),
            Offered{});
    }, refusal);
}

}  // namespace detail

/// The segmenter spec names, from the pairs Offered (a StreamList) on the
/// backends Backends (a BackendList) with the rules Rules. Throws
/// std::invalid_argument for what is not offered (the backend, mixture count,
/// layout pair or rule), or what the Segmenter refuses (sizes, parameters,
/// calibration); std::runtime_error where a backend cannot start (no OpenCL
/// device, ...).
template <class Offered, class Backends, class Rules = BuiltInFusionRules>
std::unique_ptr<AnySegmenter> make_any_segmenter(const AnySegmenterSpec& spec)
{
    return with_backend<Backends>(spec.backend, [&](auto backend) -> std::unique_ptr<AnySegmenter> {
        return detail::make_any_segmenter_on<typename decltype(backend)::type, Offered, Rules>(spec);
    });
}

}  // namespace rgbdgmm
