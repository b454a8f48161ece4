// rgbdgmm/fusion.hpp - fusion rules beyond List 1, as policy types.
//
//   using P = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8,
//                             rgbdgmm::Depth16, rgbdgmm::MarginFusion>;
//
// Each type is what a user's own rule would be (policy.hpp): a static `name`,
// a static `fuse` written in the kernel dialect, and `kernel_source()` giving
// the same rule's text to backends that compile it. The rules themselves live
// in kernel/fusion_*.h.
//
//   DepthVeto     ("veto")   kernel/fusion_margin.h with colour alone counting
//                            fully where depth has no reading.
//   MarginFusion  ("margin") the same, but without a depth reading colour must
//                            claim foreground with margin >= 4 (twice its
//                            threshold distance).
//   ChromaFusion  ("chroma") kernel/fusion_chroma.h: depth vetoes only what a
//                            change of light explains, so objects that depth
//                            cannot resolve still show; the tool's default
//                            (README, "Accuracy on the built-in scenes").
#pragma once

#include <string>

#include "kernel/fusion.h"
#include "kernel/fusion_chroma.h"
#include "kernel/fusion_margin.h"
#include "policy.hpp"

/// The text of a kernel-dialect definition, unexpanded, as a string literal.
#define RGBDGMM_FUSION_STRINGIFY(...) #__VA_ARGS__

namespace rgbdgmm {

namespace detail {
/// kernel/fusion_margin.h's function as source text, for OpenCL.
inline std::string fusion_margin_source()
{
    return std::string(RGBDGMM_FUSION_MARGIN_TEXT(RGBDGMM_FUSION_STRINGIFY)) + "\n";
}
/// kernel/fusion_chroma.h's function as source text, for OpenCL.
inline std::string fusion_chroma_source()
{
    return std::string(RGBDGMM_FUSION_CHROMA_TEXT(RGBDGMM_FUSION_STRINGIFY)) + "\n";
}
/// num / den as an OpenCL C float expression; with den a power of two the
/// quotient is exact, so it has the same bits as the host's constant.
inline std::string fraction_literal(int num, int den)
{
    return "(" + std::to_string(num) + ".0f / " + std::to_string(den) + ".0f)";
}
}  // namespace detail

/// The margin rule with its three thresholds fixed (kernel/fusion_margin.h):
/// depth margin >= DepthForeground -> foreground; < DepthVeto ->
/// background; otherwise, or with no depth reading, colour, which without a
/// reading must have a margin >= ColourAlone. The thresholds are given as
/// sixteenths (Tb = 16 makes a sixteenth of a margin one variance:
/// D^2 / var = 16 * margin), so the type stays a plain compile-time constant.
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

    static int fuse(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state)
    {
        return rgbdgmm_fuse_margin(in, state, depth_foreground, depth_veto, colour_alone);
    }
    /// The rule's definition and a call with these thresholds. A sixteenth has
    /// at most four decimals, so the printed literals are exact: the same
    /// float bits as here.
    static std::string kernel_source()
    {
        return detail::fusion_margin_source() + "#define RGBDGMM_FUSE(in, state) rgbdgmm_fuse_margin((in), (state), " +
               literal(DepthForeground16) + ", " + literal(DepthVeto16) + ", " + literal(ColourAlone16) + ")\n";
    }

private:
    static std::string literal(int sixteenths) { return std::to_string(static_cast<double>(sixteenths) / 16.0) + "f"; }
};

/// Depth decides where it is sure either way, colour elsewhere.
struct DepthVeto : MarginRule<16, 8, 0> {
    static constexpr const char* name = "veto";
};

/// DepthVeto, and without a depth reading only a strong colour claim counts.
struct MarginFusion : MarginRule<16, 8, 64> {
    static constexpr const char* name = "margin";
};

/// The chroma rule with its thresholds fixed (kernel/fusion_chroma.h). The
/// depth and colour-alone thresholds are in sixteenths of a margin (as
/// MarginRule's), chroma_min too; hue_min (a squared tangent) and
/// relight_share (a share of the frame) in 1024ths: plain compile-time
/// constants whose floats every backend spells the same.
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

    static int fuse(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state)
    {
        return rgbdgmm_fuse_chroma(in, state, depth_foreground, depth_veto, colour_alone, chroma_min, hue_min,
                                   relight_share);
    }
    static std::string kernel_source()
    {
        using detail::fraction_literal;
        return detail::fusion_chroma_source() + "#define RGBDGMM_FUSE(in, state) rgbdgmm_fuse_chroma((in), (state), " +
               fraction_literal(DepthForeground16, 16) + ", " + fraction_literal(DepthVeto16, 16) + ", " +
               fraction_literal(ColourAlone16, 16) + ", " + fraction_literal(ChromaMin16, 16) + ", " +
               fraction_literal(HueMin1024, 1024) + ", " + fraction_literal(RelightShare1024, 1024) + ")\n";
    }
};

/// Depth as MarginFusion reads it; against a depth background colour counts
/// where its chroma is at least half its threshold distance, and while more
/// than 10 % of the frame is being relit, only where its hue turns by about
/// 10 degrees or more (tan^2 >= 32/1024).
struct ChromaFusion : ChromaRule<16, 8, 64, 8, 32, 102> {
    static constexpr const char* name = "chroma";
};

}  // namespace rgbdgmm
