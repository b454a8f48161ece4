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
// Fusion: Hysteresis<K> (List 1 of the paper), the rules of fusion.hpp, or
// a rule of your own: a type with a static `name` (what reports and the
// tool call it) whose decision RGBDGMM_FUSION_RULE (fusion_rule.hpp) writes
// once, in the kernel dialect (kernel/compat.h), for every backend: it gives
// the type `static int fuse(const rgbdgmm_fusion_input*,
// rgbdgmm_fusion_state*)` for the CPU backends and `static std::string
// kernel_source()` for those that compile rules from source (OpenCL); see
// kernel/fusion.h for what a rule is given. Hysteresis<K> below is the
// example, tests/user_rule/ one outside the library. Two traits, both
// optional: `static constexpr int counter_limit`: the counter stays in
// [-limit, limit], which a loaded state must respect (fusion_counter_limit
// below; 127 when absent); and `static constexpr bool uses_frame_context =
// false` when the rule never reads the frame context (colour_only_share),
// which spares the backends a counting pass.
//
// What the macro gives kernel_source() (written by hand it would repeat the
// decision): kernel-dialect text, compiled after the whole program
// (backends/opencl/kernels/rgbdgmm.cl and the kernel headers it includes,
// whose functions it may call), that defines RGBDGMM_FUSE(in, state) - a
// function-like macro (or a function of that name) taking `const
// rgbdgmm_fusion_input*` and `rgbdgmm_fusion_state*` (both in private
// memory) and giving the fused output, 0 or 1, exactly as `fuse` does. Its
// text is part of the OpenCL program's cache key.
#pragma once

#include <string>
#include <type_traits>

#include "config.hpp"
#include "frame.hpp"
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

/// List 1 of the paper with hysteresis length K (the paper uses 3).
template <int K>
struct Hysteresis {
    static_assert(K >= 1 && K <= 127, "rgbdgmm::Hysteresis<K>: K must be between 1 and 127 (the counter is 8-bit)");
    static constexpr int counter_limit = K;
    static constexpr bool uses_frame_context = false;
    static constexpr const char* name = "list1";
    RGBDGMM_FUSION_RULE((K), return rgbdgmm_fuse_list1(in, state, K);)
};

/// The range [-value, value] a rule's counter stays in: its `counter_limit`,
/// or the whole int8 range for a rule that does not declare one.
template <class Rule, class = void>
struct fusion_counter_limit : std::integral_constant<int, 127> {};
template <class Rule>
struct fusion_counter_limit<Rule, std::void_t<decltype(Rule::counter_limit)>>
    : std::integral_constant<int, Rule::counter_limit> {};

/// Whether a rule reads the frame context (rgbdgmm_fusion_input's
/// colour_only_share): its `uses_frame_context`, or true for a rule that
/// does not say. Backends count the frame only for rules that read it; the
/// others see a share of 0.
template <class Rule, class = void>
struct fusion_uses_frame_context : std::true_type {};
template <class Rule>
struct fusion_uses_frame_context<Rule, std::void_t<decltype(Rule::uses_frame_context)>>
    : std::bool_constant<Rule::uses_frame_context> {};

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
