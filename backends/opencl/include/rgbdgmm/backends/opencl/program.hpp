// rgbdgmm/backends/opencl/program.hpp - a policy's OpenCL program: the
// embedded kernel text, the policy's fusion rule, and the -D defines that
// tell the kernels the policy (backends/opencl/kernels/rgbdgmm.cl's header
// lists them). Each define comes from the policy or from what its layouts
// say of themselves (layout.hpp), so no layout is named here.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>

#include "rgbdgmm/backends/opencl_program.hpp"  // generated: kernels/rgbdgmm.cl with kernel/*.h
#include "rgbdgmm/policy.hpp"

namespace rgbdgmm {
namespace opencl {

/// The program text: the embedded kernels, then the policy's fusion rule,
/// OpenCL C's name for a layout's element type (layouts name none).
template <class T>
constexpr const char* element_type()
{
    if constexpr (std::is_same_v<T, std::uint8_t>)
        return "uchar";
    else if constexpr (std::is_same_v<T, std::uint16_t>)
        return "ushort";
    else {
        static_assert(std::is_same_v<T, float>, "rgbdgmm: OpenCLBackend: a layout element type with no OpenCL C name here");
        return "float";
    }
}

/// which defines RGBDGMM_FUSE for the kernels' rgbdgmm_fuse_by_rule.
template <class P>
std::string program_source()
{
    std::string s = embedded::program;
    if constexpr (P::fuses) {
        static_assert(std::is_same_v<decltype(P::fusion::kernel_source()), std::string>,
                      "rgbdgmm::OpenCLBackend: the fusion rule needs `static std::string kernel_source()` defining "
                      "RGBDGMM_FUSE(in, state) (see fusion_rule.hpp)");
        s += "\n/* ---- fusion rule " + std::string(P::fusion::name) + " ---- */\n";
        s += P::fusion::kernel_source();
        s += "\nint rgbdgmm_fuse_by_rule(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state)\n"
             "{\n    return RGBDGMM_FUSE(in, state);\n}\n";
    }
    return s;
}

/// The policy as the kernels' -D defines.
template <class P>
std::string policy_defines()
{
    using Colour = typename P::colour_layout;
    using Depth = typename P::depth_layout;
    auto flag = [](bool b) { return std::string(b ? "1" : "0"); };
    std::string d = "-DRGBDGMM_MODES=" + std::to_string(P::modes) + " -DRGBDGMM_HAS_COLOUR=" + flag(P::has_colour) +
                    " -DRGBDGMM_HAS_DEPTH=" + flag(P::has_depth) + " -DRGBDGMM_AUGMENTED=" + flag(P::augmented) +
                    " -DRGBDGMM_FUSES=" + flag(P::fuses);
    if constexpr (P::has_colour)
        d += std::string(" -DRGBDGMM_COLOUR_T=") + element_type<typename Colour::element>() + " -DRGBDGMM_LOAD_COLOUR=" +
             Colour::kernel_load + " -DRGBDGMM_COLOUR_CHANNELS=" + std::to_string(P::colour_channels);
    if constexpr (P::has_depth)
        d += std::string(" -DRGBDGMM_DEPTH_T=") + element_type<typename Depth::element>() +
             " -DRGBDGMM_DEPTH_TO_MM=" + Depth::kernel_to_mm +
             " -DRGBDGMM_DEPTH_FROM_MM=" + Depth::kernel_from_mm;
    else
        d += " -DRGBDGMM_DEPTH_T=float";  // the colour stage's unused depth argument
    return d;
}

}  // namespace opencl
}  // namespace rgbdgmm
