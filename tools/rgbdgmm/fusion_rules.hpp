// The fusion rules the tool can run, and its default. Adding a rule is one
// entry in FusionRules (plus its #include); `--fusion NAME` selects it by the
// policy's static `name` (list new ones in help.cpp's --fusion line too).
#pragma once

#include <rgbdgmm/fusion.hpp>
#include <rgbdgmm/policy.hpp>

namespace rgbdgmm_tool {

template <class... Rules>
struct RuleList {};

using FusionRules = RuleList<rgbdgmm::Hysteresis<3>,  // "list1": List 1 of the paper, K = 3
                             rgbdgmm::DepthVeto,     // "veto": depth decides where sure, colour elsewhere
                             rgbdgmm::MarginFusion,  // "margin": veto, and a strong colour claim without depth
                             rgbdgmm::ChromaFusion   // "chroma": depth vetoes only what a change of light explains
                             >;

/// The rule `--fusion` defaults to: the one rgbdgmm/fusion.hpp declares best
/// over the built-in scenes and the randomised family (ChromaFusion).
inline constexpr const char* default_fusion = rgbdgmm::ChromaFusion::name;

}  // namespace rgbdgmm_tool
