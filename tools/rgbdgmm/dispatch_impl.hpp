// Template half of the dispatch: included only by the translation units CMake
// generates from dispatch_backend.cpp.in, each instantiating make_on for its
// one backend.
#pragma once

#include "dispatch.hpp"

#include <rgbdgmm/any_segmenter.hpp>
#include <rgbdgmm/backend_list.hpp>

#include <memory>
#include <stdexcept>
#include <string>

namespace rgbdgmm_tool {

/// The layout pairs of the modalities (the fused one with every rule).
using ToolStreams =
    rgbdgmm::StreamList<rgbdgmm::Streams<rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>, rgbdgmm::Streams<rgbdgmm::NoColour, rgbdgmm::Depth16>,
                        rgbdgmm::Streams<rgbdgmm::ColourBgr8, rgbdgmm::Depth16>,
                        rgbdgmm::Streams<rgbdgmm::AugmentedBgrd, rgbdgmm::Depth16>>;

/// The library's spec of the command line's: the modality's layouts, and the
/// registration order its calibration takes (raw depth for augmented, whose
/// mixture has no depth foreground).
inline rgbdgmm::AnySegmenterSpec any_spec(const SegmenterSpec& spec)
{
    rgbdgmm::AnySegmenterSpec s;
    s.backend = spec.backend;
    s.mixtures = spec.mixtures;
    s.width = spec.width;
    s.height = spec.height;
    s.params = spec.params;
    s.threads = spec.threads;
    s.calibration = spec.calibration;
    switch (spec.modality) {
    case Modality::rgb: break;
    case Modality::depth:
        s.colour = rgbdgmm::NoColour::name;
        s.depth = rgbdgmm::Depth16::name;
        break;
    case Modality::fused:
        s.depth = rgbdgmm::Depth16::name;
        s.fusion = spec.fusion;
        break;
    case Modality::augmented:
        s.colour = rgbdgmm::AugmentedBgrd::name;
        s.depth = rgbdgmm::Depth16::name;
        s.order = rgbdgmm::RegistrationOrder::raw_depth;
        break;
    }
    return s;
}

template <class Backend>
std::unique_ptr<AnySegmenter> make_on(const SegmenterSpec& spec)
{
    if (!rgbdgmm::is_any_mixture_count(spec.mixtures))
        throw std::invalid_argument("--mixtures " + std::to_string(spec.mixtures) + ": this tool is built for " +
                                    rgbdgmm::any_mixture_counts_text());
    return rgbdgmm::make_any_segmenter<ToolStreams, rgbdgmm::BackendList<Backend>>(any_spec(spec));
}

}  // namespace rgbdgmm_tool
