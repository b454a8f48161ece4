// rgbdgmm/policy.hpp - what is fixed at compile time: the number of Gaussians
// per pixel, the input layouts, and the fusion rule.
//
//   using P = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8,
//                             rgbdgmm::Depth16, rgbdgmm::Hysteresis<3>>;
//
// Layouts (layout.hpp) say what the frames are and carry their own loaders:
// colour ColourBgr8 (OpenCV's order), ColourRgb8, ColourBgra8, Gray8,
// AugmentedBgrd (one 4-channel B,G,R,D mixture instead of two: the
// alternative the paper compares against; it reads the depth stream given by
// the depth layout) or NoColour; depth Depth16 (millimetres, 0 = no
// reading), DepthMetres32 (float metres, 0/NaN = no reading) or NoDepth.
// Fusion: the rules of fusion.hpp - Hysteresis<K> (List 1 of the paper, the
// default here: a C++ policy spells the paper's pipeline unless it names
// another rule), VetoFusion, MarginFusion, ChromaFusion (the tool's and the
// bindings' default, DefaultFusionRule in fusion_list.hpp) - or a rule of
// your own: fusion_rule.hpp says what a rule is and how to write one.
#pragma once

#include <string>
#include <type_traits>

#include "config.hpp"
#include "frame.hpp"
#include "fusion.hpp"
#include "fusion_rule.hpp"
#include "layout.hpp"
#include "kernel/fusion.h"
#include "kernel/mixture.h"

namespace rgbdgmm {

/// M Gaussians per pixel and stream.
template <int M>
struct Mixtures {
    static_assert(M >= 1 && M <= RGBDGMM_MAX_MODES, "rgbdgmm::Mixtures<M>: M must be between 1 and 8");
    static constexpr int count = M;
};

namespace detail {
template <class T>
struct is_mixtures : std::false_type {};
template <int M>
struct is_mixtures<Mixtures<M>> : std::true_type {};

template <class L, class = void>
struct augmented_layout : std::false_type {};
template <class L>
struct augmented_layout<L, std::void_t<decltype(L::augmented)>> : std::bool_constant<L::augmented> {};
template <class L, class = void>
struct colour_channels_of : std::integral_constant<int, 0> {};
template <class L>
struct colour_channels_of<L, std::void_t<decltype(L::channels)>> : std::integral_constant<int, L::channels> {};

template <class T, class = void>
struct is_fusion_rule : std::false_type {};
template <class T>
struct is_fusion_rule<T, std::void_t<decltype(T::name), decltype(T::fuse(static_cast<const rgbdgmm_fusion_input*>(nullptr),
                                                                          static_cast<rgbdgmm_fusion_state*>(nullptr)))>>
    : std::is_convertible<decltype(T::fuse(static_cast<const rgbdgmm_fusion_input*>(nullptr),
                                           static_cast<rgbdgmm_fusion_state*>(nullptr))),
                          int> {};
}  // namespace detail

/// The compile-time bundle every front end and backend is parameterised on.
template <class MixturesT, class ColourT = ColourBgr8, class DepthT = Depth16, class FusionT = Hysteresis<3>>
struct Policy {
    static_assert(detail::is_mixtures<MixturesT>::value,
                  "rgbdgmm::Policy: the first parameter must be rgbdgmm::Mixtures<M>");
    static_assert(is_colour_layout<ColourT>,
                  "rgbdgmm::Policy: the second parameter must be a colour layout (layout.hpp: ColourBgr8, ColourRgb8, "
                  "ColourBgra8, Gray8, AugmentedBgrd) or NoColour");
    static_assert(is_depth_layout<DepthT>,
                  "rgbdgmm::Policy: the third parameter must be a depth layout (layout.hpp: Depth16, DepthMetres32) "
                  "or NoDepth");
    static_assert(detail::is_fusion_rule<FusionT>::value,
                  "rgbdgmm::Policy: the fourth parameter must be a fusion rule: Hysteresis<K>, or a type with "
                  "static `name` and static `int fuse(const rgbdgmm_fusion_input*, rgbdgmm_fusion_state*)`");
    static_assert(ColourT::kind != LayoutKind::none || DepthT::kind != LayoutKind::none,
                  "rgbdgmm::Policy: NoColour and NoDepth together leave nothing to segment");
    static constexpr bool has_colour = ColourT::kind == LayoutKind::colour;
    static constexpr bool has_depth = DepthT::kind == LayoutKind::depth;
    static constexpr bool augmented = detail::augmented_layout<ColourT>::value;
    static_assert(!augmented || has_depth,
                  "rgbdgmm::Policy: an augmented colour layout takes its 4th channel from a depth layout (Depth16 or "
                  "DepthMetres32)");

    using mixtures = MixturesT;
    using colour_layout = ColourT;
    using depth_layout = DepthT;
    using fusion = FusionT;

    static constexpr int modes = MixturesT::count;
    /// A separate depth mixture (not folded into an augmented colour one).
    static constexpr bool depth_mixture = has_depth && !augmented;
    /// Both mixtures exist, so their masks are fused.
    static constexpr bool fuses = has_colour && depth_mixture;
    /// Fusion reads the frame context, so backends count it first.
    static constexpr bool counts_frame = fuses && fusion_uses_frame_context<FusionT>::value;
    /// Observations per colour-mixture pixel: the layout's, plus depth when augmented.
    static constexpr int colour_channels = detail::colour_channels_of<ColourT>::value + (augmented ? 1 : 0);
};

}  // namespace rgbdgmm
