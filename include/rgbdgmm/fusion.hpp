// rgbdgmm/fusion.hpp - fusion rules beyond List 1, as policy types.
//
//   using P = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8,
//                             rgbdgmm::Depth16, rgbdgmm::MarginFusion>;
//
// Each is written as any user's rule is (policy.hpp): a static `name`, its
// traits, and its decision written once with RGBDGMM_FUSION_RULE
// (fusion_rule.hpp), which gives every backend the same rule - `fuse` for
// the CPU backends, `kernel_source()` for OpenCL - with the thresholds of
// each instantiation.
//
//   DepthVeto     ("veto")   MarginRule with colour alone counting fully
//                            where depth has no reading.
//   MarginFusion  ("margin") the same, but without a depth reading colour must
//                            claim foreground with margin >= 4 (twice its
//                            threshold distance).
//   ChromaFusion  ("chroma") ChromaRule: depth vetoes only what a change of
//                            light explains, so objects that depth cannot
//                            resolve still show; the tool's default
//                            (README, "Accuracy on the built-in scenes").
#pragma once

#include "fusion_rule.hpp"
#include "kernel/fusion.h"
#include "policy.hpp"

namespace rgbdgmm {

/// Fusion by the mixtures' margins: depth speaks where it is sure, colour
/// everywhere else.
///
/// List 1 keeps a pixel's state through any one-directional disagreement, so
/// it cannot tell a light switch (colour alone says foreground, depth sees
/// the background it always saw) from a person in colour camouflage (depth
/// alone says foreground). This rule reads how far each observation lies
/// from its background instead of the two binary masks:
///
///   no depth reading here          -> colour decides, but only a colour claim
///                                     of margin >= colour_alone counts
///   depth margin >= depth_foreground
///     (or no depth background yet) -> foreground: a clear depth foreground
///                                     wins over colour camouflage
///   depth margin <  depth_veto     -> background: depth clearly matches its
///                                     background and vetoes colour-only
///                                     shadows and illumination changes
///   otherwise                      -> colour decides: depth lies within its
///                                     noise of the background, too close to
///                                     say (an object brushing a wall)
///
/// The depth margin is D^2 / (Tb var) to the nearest background mode, and
/// the depth mixture never lets a mode's variance fall below the sensor's
/// own (sigma_z = noise_coeff z^2, kernel/mixture.h): it is already measured
/// in units of the depth noise at that pixel's distance. So depth_veto = 0.5
/// with Tb = 16 vetoes where the reading is within sqrt(8) = 2.8 sigma of the
/// background, and leaves the band from 2.8 to 4 sigma to colour.
///
/// The thresholds are given as sixteenths (Tb = 16 makes a sixteenth of a
/// margin one variance: D^2 / var = 16 * margin), so the type stays a plain
/// compile-time constant. The rule keeps no memory: it stores its output
/// and a zero counter, so the per-pixel state stays valid for any other rule
/// that takes over.
template <int DepthForeground16, int DepthVeto16, int ColourAlone16>
struct MarginRule {
    static_assert(DepthVeto16 >= 0 && DepthVeto16 <= DepthForeground16,
                  "rgbdgmm::MarginRule: need 0 <= DepthVeto16 <= DepthForeground16");
    static_assert(ColourAlone16 >= 0, "rgbdgmm::MarginRule: ColourAlone16 must be >= 0");
    static constexpr float depth_foreground = static_cast<float>(DepthForeground16) / 16.0f;
    static constexpr float depth_veto = static_cast<float>(DepthVeto16) / 16.0f;
    static constexpr float colour_alone = static_cast<float>(ColourAlone16) / 16.0f;
    static constexpr int counter_limit = 0;  // no memory: the counter stays 0
    static constexpr bool uses_frame_context = false;

    RGBDGMM_FUSION_RULE((depth_foreground, depth_veto, colour_alone),
        int out;
        if (!in->depth_valid)
            out = in->colour && !(in->colour_margin < colour_alone);
        else if (!(in->depth_margin < depth_foreground))
            out = 1;
        else if (in->depth_margin < depth_veto)
            out = 0;
        else
            out = in->colour;
        state->counter = 0;
        state->output = out;
        return out;
    )
};

/// Depth decides where it is sure either way, colour elsewhere.
struct DepthVeto : MarginRule<16, 8, 0> {
    static constexpr const char* name = "veto";
};

/// DepthVeto, and without a depth reading only a strong colour claim counts.
struct MarginFusion : MarginRule<16, 8, 64> {
    static constexpr const char* name = "margin";
};

/// Fusion that knows what depth cannot see: depth vetoes only the colour
/// changes that a change of light explains.
///
/// A reading within its noise of the background (depth margin below
/// depth_veto) is no evidence against an object thinner than a few sigma_z:
/// a poster on a wall, a book on a table. What such a reading does rule out
/// is a change of the scene's light, which darkens or brightens the
/// background's own colour without moving anything. So colour's claim
/// stands against a depth background only where it is a change of colour,
/// not of brightness (kernel/mixture.h's rgbdgmm_colour_evidence):
///
///   hue change = colour says foreground
///                and colour_chroma >= chroma_min   (beyond the noise)
///                and, while the frame is being relit, colour_hue >= hue_min
///
///   a reading with depth margin
///     >= depth_foreground            -> foreground (colour camouflage)
///   the frame is being relit         -> a hue change, whatever else depth says
///   depth margin <  depth_veto       -> a hue change (a light switch, a cast
///                                       shadow: background)
///   no depth reading                 -> colour with margin >= colour_alone,
///                                       or a hue change
///   otherwise                        -> colour decides (too close to say)
///
/// "Being relit" is the frame context (kernel/fusion.h): colour claims more
/// than relight_share of the depth readings while depth sees them unmoved. A
/// light going off tints what it leaves lit (the lamp's warm light, the
/// ambient's blue), so each pixel's colour turns by a few degrees; then only
/// a larger turn (hue_min, a squared tangent) counts as an object, and
/// colour alone no longer decides where depth is unsure or has no reading.
/// Outside such frames any significant chroma counts, so faint colours on a
/// wall show.
///
/// The depth and colour-alone thresholds are in sixteenths of a margin (as
/// MarginRule's), chroma_min too; hue_min and relight_share (a share of the
/// frame) in 1024ths. The rule keeps no memory: it stores its output and a
/// zero counter.
template <int DepthForeground16, int DepthVeto16, int ColourAlone16, int ChromaMin16, int HueMin1024,
          int RelightShare1024>
struct ChromaRule {
    static_assert(DepthVeto16 >= 0 && DepthVeto16 <= DepthForeground16,
                  "rgbdgmm::ChromaRule: need 0 <= DepthVeto16 <= DepthForeground16");
    static_assert(ColourAlone16 >= 0 && ChromaMin16 >= 0 && HueMin1024 >= 0,
                  "rgbdgmm::ChromaRule: thresholds must be >= 0");
    static_assert(RelightShare1024 >= 0 && RelightShare1024 <= 1024,
                  "rgbdgmm::ChromaRule: RelightShare1024 is a share: 0 ... 1024");
    static constexpr float depth_foreground = static_cast<float>(DepthForeground16) / 16.0f;
    static constexpr float depth_veto = static_cast<float>(DepthVeto16) / 16.0f;
    static constexpr float colour_alone = static_cast<float>(ColourAlone16) / 16.0f;
    static constexpr float chroma_min = static_cast<float>(ChromaMin16) / 16.0f;
    static constexpr float hue_min = static_cast<float>(HueMin1024) / 1024.0f;
    static constexpr float relight_share = static_cast<float>(RelightShare1024) / 1024.0f;
    static constexpr int counter_limit = 0;  // no memory: the counter stays 0
    static constexpr bool uses_frame_context = true;

    RGBDGMM_FUSION_RULE((depth_foreground, depth_veto, colour_alone, chroma_min, hue_min, relight_share),
        const int relit = in->colour_only_share > relight_share;
        const int hue_change = in->colour && !(in->colour_chroma < chroma_min) &&
                               (!relit || !(in->colour_hue < hue_min));
        int out;
        if (in->depth_valid && !(in->depth_margin < depth_foreground))
            out = 1;
        else if (relit || (in->depth_valid && in->depth_margin < depth_veto))
            out = hue_change;
        else if (!in->depth_valid)
            out = (in->colour && !(in->colour_margin < colour_alone)) || hue_change;
        else
            out = in->colour;
        state->counter = 0;
        state->output = out;
        return out;
    )
};

/// Depth as MarginFusion reads it; against a depth background colour counts
/// where its chroma is at least half its threshold distance, and while more
/// than 10 % of the frame is being relit, only where its hue turns by about
/// 10 degrees or more (tan^2 >= 32/1024).
struct ChromaFusion : ChromaRule<16, 8, 64, 8, 32, 102> {
    static constexpr const char* name = "chroma";
};

}  // namespace rgbdgmm
