// rgbdgmm/fusion.hpp - the built-in fusion rules, as policy types.
//
//   using P = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8,
//                             rgbdgmm::Depth16, rgbdgmm::MarginFusion>;
//
// Each is written as any user's rule is (fusion_rule.hpp): a static `name`, its
// traits, and its decision written once with RGBDGMM_FUSION_RULE
// (fusion_rule.hpp), which gives every backend the same rule - `fuse` for
// the CPU backends, `kernel_source()` for OpenCL - with the thresholds of
// each instantiation.
//
//   VetoFusion     ("veto")   MarginRule with colour alone counting fully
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

namespace rgbdgmm {

/// List 1 of the paper with hysteresis length K (the paper uses 3).
template <int K>
struct Hysteresis {
    static_assert(K >= 1 && K <= 127, "rgbdgmm::Hysteresis<K>: K must be between 1 and 127 (the counter is 8-bit)");
    static constexpr int counter_limit = K;
    static constexpr bool uses_frame_context = false;
    static constexpr const char* name = "list1";
    RGBDGMM_FUSION_RULE((K), return rgbdgmm_fuse_list1(in, state, K);)
};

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
struct VetoFusion : MarginRule<16, 8, 0> {
    static constexpr const char* name = "veto";
};

/// VetoFusion, and without a depth reading only a strong colour claim counts.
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
/// stands against a depth background only where it is a change of colour
/// that the sensor's noise does not explain (kernel/mixture.h's
/// rgbdgmm_colour_evidence: colour_chroma is a chi-square with 2 degrees of
/// freedom where only the brightness changed):
///
///   hue change = colour says foreground, and
///     still frame:  colour_chroma >= still_chi2
///     being relit:  the hue turn beyond what noise explains at this
///                   brightness, hue (1 - relit_chi2 / colour_chroma),
///                   is at least hue_min (a squared tangent)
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
/// Each chi-square threshold q is a false-alarm rate: noise alone exceeds it
/// at a pixel with probability exp(-q / 2). In a relit frame the noise's
/// share of the hue, relit_chi2 (noise variance) / (brightness)^2, is taken
/// off before the turn is compared with hue_min: on a dark surface, noise of
/// a few grey levels turns the hue by more than any tint does. The turn
/// itself stands for the change of the light's colour: a light going off
/// tints what it leaves lit (the lamp's warm light, the ambient's blue) by
/// a few degrees, so only a larger turn counts as an object.
///
/// "Being relit" is the frame context (kernel/fusion.h): colour claims more
/// than relight_share of the depth readings while depth sees them unmoved,
/// more than objects that depth cannot see usually cover.
///
/// The depth and colour-alone thresholds are in sixteenths of a margin (as
/// MarginRule's), the chi-square thresholds in sixteenths too, hue_min and
/// relight_share (a share of the frame) in 1024ths. The rule keeps no
/// memory: it stores its output and a zero counter.
template <int DepthForeground16, int DepthVeto16, int ColourAlone16, int StillChi2_16, int RelitChi2_16,
          int HueMin1024, int RelightShare1024>
struct ChromaRule {
    static_assert(DepthVeto16 >= 0 && DepthVeto16 <= DepthForeground16,
                  "rgbdgmm::ChromaRule: need 0 <= DepthVeto16 <= DepthForeground16");
    static_assert(ColourAlone16 >= 0 && HueMin1024 >= 0, "rgbdgmm::ChromaRule: thresholds must be >= 0");
    static_assert(StillChi2_16 > 0 && RelitChi2_16 > 0, "rgbdgmm::ChromaRule: chi-square thresholds must be > 0");
    static_assert(RelightShare1024 >= 0 && RelightShare1024 <= 1024,
                  "rgbdgmm::ChromaRule: RelightShare1024 is a share: 0 ... 1024");
    static constexpr float depth_foreground = static_cast<float>(DepthForeground16) / 16.0f;
    static constexpr float depth_veto = static_cast<float>(DepthVeto16) / 16.0f;
    static constexpr float colour_alone = static_cast<float>(ColourAlone16) / 16.0f;
    static constexpr float still_chi2 = static_cast<float>(StillChi2_16) / 16.0f;
    static constexpr float relit_chi2 = static_cast<float>(RelitChi2_16) / 16.0f;
    static constexpr float hue_min = static_cast<float>(HueMin1024) / 1024.0f;
    static constexpr float relight_share = static_cast<float>(RelightShare1024) / 1024.0f;
    static constexpr int counter_limit = 0;  // no memory: the counter stays 0
    static constexpr bool uses_frame_context = true;

    RGBDGMM_FUSION_RULE((depth_foreground, depth_veto, colour_alone, still_chi2, relit_chi2, hue_min, relight_share),
        const int relit = in->colour_only_share > relight_share;
        const float chi2 = relit ? relit_chi2 : still_chi2;
        /* colour_chroma >= chi2 > 0 before the division */
        const int hue_change = in->colour && !(in->colour_chroma < chi2) &&
                               (!relit || !(in->colour_hue * (1.0f - chi2 / in->colour_chroma) < hue_min));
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

/// Depth as MarginFusion reads it; against a depth background, colour
/// counts in a still frame where noise alone would reach its chroma at
/// fewer than 5 % of pixels (chi-square 6), and while more than 1/16 of the
/// frame is being relit, where its hue turns by 10 degrees (tan^2 >=
/// 32/1024) beyond what noise explains at 0.1 % (chi-square 13.8). README,
/// "Thresholds from the noise", derives them.
struct ChromaFusion : ChromaRule<16, 8, 64, 96, 221, 32, 64> {
    static constexpr const char* name = "chroma";
};

}  // namespace rgbdgmm
