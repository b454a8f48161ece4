// The tool's run-time choice of a compile-time policy: (backend, modality,
// mixtures, fusion rule) -> the library's rgbdgmm::AnySegmenter
// (any_segmenter.hpp), so the commands need no templates.
//
// Offered: for each backend built in (rgbdgmm::BuiltBackends), mixtures 3
// and 5, and the modalities rgb (ColourBgr8 + NoDepth), depth (NoColour +
// Depth16), fused (ColourBgr8 + Depth16 + each fusion rule) and augmented
// (AugmentedBgrd + Depth16). The readers hand depth over as 16-bit
// millimetres, so Depth16 is the only depth layout the tool instantiates.
// Each backend's instantiations live in their own translation unit, which
// CMake generates from dispatch_backend.cpp.in, so they build in parallel.
#pragma once

#include <rgbdgmm/any_segmenter.hpp>
#include <rgbdgmm/calibration.hpp>
#include <rgbdgmm/params.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rgbdgmm_tool {

enum class Modality { rgb, depth, fused, augmented };

const char* to_string(Modality m);
/// Parses "rgb", "depth", "fused", "augmented"; throws std::invalid_argument.
Modality parse_modality(const std::string& s);
/// Checks a backend name (a backend tag's `name`); throws
/// std::invalid_argument naming the ones built in.
std::string parse_backend(const std::string& s);
bool needs_depth(Modality m);
bool needs_colour(Modality m);

/// Names of the backends this build carries, the reference (scalar) first.
std::vector<std::string> built_backends();
/// The backends whose Options have a thread count (SegmenterSpec::threads).
std::vector<std::string> backends_taking_threads();
/// Names of the fusion rules the tool offers (their policies' static `name`).
std::vector<std::string> fusion_names();
/// The default rule's name (rgbdgmm::DefaultFusionRule, fusion_list.hpp).
std::string default_fusion_name();

struct SegmenterSpec {
    std::string backend = "scalar";  ///< a name of built_backends()
    Modality modality = Modality::fused;
    int mixtures = 5;
    std::string fusion;  ///< empty = the default rule
    int width = 0;
    int height = 0;
    rgbdgmm::Params params;
    int threads = 0;  ///< backends whose Options have `threads`: 0 = all hardware threads
    /// Depth from its own camera: registered into the colour frame (the
    /// foreground for fused, the raw depth for augmented). Unset = one grid.
    std::optional<rgbdgmm::Calibration> calibration;
};

/// One segmenter of any offered policy and backend; apply() takes
/// rgbdgmm::view(colour) CV_8UC3 and view(depth) CV_16UC1 mm, the one a
/// modality lacks ignored.
using AnySegmenter = rgbdgmm::AnySegmenter;

/// Throws std::invalid_argument for a combination that is not instantiated
/// (bad mixtures, unknown fusion, backend not built), std::runtime_error when
/// a backend cannot start (e.g. no OpenCL device).
std::unique_ptr<AnySegmenter> make_segmenter(const SegmenterSpec& spec);

/// Every policy on one backend; instantiated once per backend, each in its
/// own generated translation unit (dispatch_backend.cpp.in).
template <class Backend>
std::unique_ptr<AnySegmenter> make_on(const SegmenterSpec& spec);

}  // namespace rgbdgmm_tool
