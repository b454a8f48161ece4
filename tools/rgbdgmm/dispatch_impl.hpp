// Template half of the dispatch: included only by the translation units CMake
// generates from dispatch_backend.cpp.in, each instantiating make_on for its
// one backend.
#pragma once

#include "dispatch.hpp"

#include <rgbdgmm/backend_list.hpp>
#include <rgbdgmm/fusion_list.hpp>
#include <rgbdgmm/opencv.hpp>
#include <rgbdgmm/segmenter.hpp>

#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace rgbdgmm_tool {

template <class P, class Backend>
class SegmenterAdapter final : public AnySegmenter {
public:
    SegmenterAdapter(const SegmenterSpec& spec, const typename Backend::Options& options)
    {
        if constexpr (P::has_colour && P::has_depth) {
            if (spec.calibration) {
                const rgbdgmm::RegistrationOrder order =
                    P::augmented ? rgbdgmm::RegistrationOrder::raw_depth : rgbdgmm::RegistrationOrder::foreground;
                seg_.emplace(*spec.calibration, spec.params, order, rgbdgmm::RegistrationOptions{}, options);
                return;
            }
        }
        if (spec.calibration && !spec.calibration->is_identity())
            throw std::invalid_argument("a calibration registers depth into colour; this modality has only one stream");
        seg_.emplace(spec.width, spec.height, spec.params, options);
    }
    const rgbdgmm::Result& apply(const cv::Mat& colour, const cv::Mat& depth) override
    {
        if constexpr (P::has_colour && P::has_depth)
            return seg_->apply(rgbdgmm::view(colour), rgbdgmm::view(depth));
        else if constexpr (P::has_colour)
            return seg_->apply(rgbdgmm::view(colour));
        else
            return seg_->apply(rgbdgmm::view(depth));
    }
    rgbdgmm::State state() const override { return seg_->state(); }
    std::string description() const override
    {
        std::string s = "Policy<Mixtures<" + std::to_string(P::modes) + ">, " +
                        P::colour_layout::name + ", " + P::depth_layout::name;
        if constexpr (P::fuses) s += std::string(", ") + P::fusion::name;
        return s + "> on " + Backend::name;
    }

private:
    std::optional<rgbdgmm::Segmenter<P, Backend>> seg_;
};

template <class P, class Backend>
std::unique_ptr<AnySegmenter> make_adapter(const SegmenterSpec& spec, const typename Backend::Options& options)
{
    return std::make_unique<SegmenterAdapter<P, Backend>>(spec, options);
}

/// The fused policy whose rule is named spec.fusion (or the default), from
/// the library's list of built-in rules.
template <int M, class Backend>
std::unique_ptr<AnySegmenter> make_fused(const SegmenterSpec& spec, const typename Backend::Options& options)
{
    const std::string wanted = spec.fusion.empty() ? std::string(rgbdgmm::DefaultFusionRule::name) : spec.fusion;
    return rgbdgmm::with_fusion_rule<rgbdgmm::BuiltInFusionRules>(wanted, [&](auto tag) {
        using Rule = typename decltype(tag)::type;
        return make_adapter<rgbdgmm::Policy<rgbdgmm::Mixtures<M>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, Rule>, Backend>(
            spec, options);
    });
}

template <int M, class Backend>
std::unique_ptr<AnySegmenter> make_modality(const SegmenterSpec& spec, const typename Backend::Options& options)
{
    using rgbdgmm::Mixtures;
    using rgbdgmm::Policy;
    switch (spec.modality) {
    case Modality::rgb:
        return make_adapter<Policy<Mixtures<M>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>, Backend>(spec, options);
    case Modality::depth:
        return make_adapter<Policy<Mixtures<M>, rgbdgmm::NoColour, rgbdgmm::Depth16>, Backend>(spec, options);
    case Modality::augmented:
        return make_adapter<Policy<Mixtures<M>, rgbdgmm::AugmentedBgrd, rgbdgmm::Depth16>, Backend>(spec, options);
    case Modality::fused:
        return make_fused<M, Backend>(spec, options);
    }
    throw std::invalid_argument("unknown modality");
}

/// The backend's options from the command line: --threads for a backend
/// whose Options have a thread count, the defaults otherwise.
template <class Backend>
typename Backend::Options options_for(const SegmenterSpec& spec)
{
    typename Backend::Options options{};
    (void)spec;
    if constexpr (rgbdgmm::has_thread_count<Backend>::value) options.threads = spec.threads;
    return options;
}

template <class Backend>
std::unique_ptr<AnySegmenter> make_on(const SegmenterSpec& spec)
{
    const typename Backend::Options options = options_for<Backend>(spec);
    switch (spec.mixtures) {
    case 3: return make_modality<3, Backend>(spec, options);
    case 5: return make_modality<5, Backend>(spec, options);
    default:
        throw std::invalid_argument("--mixtures " + std::to_string(spec.mixtures) + ": this tool is built for 3 or 5");
    }
}

}  // namespace rgbdgmm_tool
