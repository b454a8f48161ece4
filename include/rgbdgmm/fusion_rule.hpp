// rgbdgmm/fusion_rule.hpp - RGBDGMM_FUSION_RULE: a fusion rule written once,
// for every backend.
//
//   template <int Frames>
//   struct Confirmed {
//       static constexpr const char* name = "confirmed";
//       static constexpr int counter_limit = Frames;
//       static constexpr bool uses_frame_context = false;
//       RGBDGMM_FUSION_RULE((Frames),
//           const int both = in->colour && in->depth;
//           state->counter = both ? rgbdgmm_mini(state->counter + 1, Frames) : 0;
//           state->output = state->counter == Frames;
//           return state->output;
//       )
//   };
//
// A rule is a type with a static `name` (what reports and the tool call it),
// `static int fuse(const rgbdgmm_fusion_input*, rgbdgmm_fusion_state*)` for
// the CPU backends and `static std::string kernel_source()` for those that
// compile rules from source: kernel-dialect text, compiled after the whole
// program (the kernel headers, whose functions it may call), defining
// RGBDGMM_FUSE(in, state) to give the fused output, 0 or 1, exactly as
// `fuse` does (its text is part of the OpenCL program's cache key);
// kernel/fusion.h says what a rule is given. Two traits, both optional,
// below: counter_limit and uses_frame_context. Written inside a class, the
// macro gives it the two members from one body:
//   static int fuse(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state)
//       the body as C++, which the scalar and threaded backends call;
//   static std::string kernel_source()
//       the body's tokens as text, which backends that compile rules from
//       source (OpenCL) compile after the kernel headers.
// Both compile the same tokens in the kernel dialect, so every backend gets
// the same bits (contraction is off on both sides, kernel/compat.h).
//
// The first argument lists, in parentheses, the constants the body reads
// besides `in` and `state`: the class's static constexpr members or template
// parameters, of type float or int - (Frames), (depth_veto, colour_alone),
// or () for none. C++ reads them where they are; the kernel text declares
// each at the top of the body with the value it has in this instantiation
// (a float as a hexadecimal literal: exactly its bits), so each set of
// template arguments gives its own text, and thresholds may be any finite
// float (kernel_source() throws std::invalid_argument for others).
//
// The rest is the body: kernel-dialect statements (compat.h) that return
// the fused output, 0 or 1, and leave the pixel's memory in *state. It may
// call the kernel headers' functions and use their macros (fusion.h,
// mixture.h, pixel.h, ...; the text keeps macro names, which the device
// compiler expands from the same headers), and contain commas and comments,
// but no preprocessor directives, no macros of its own, and no names of the
// class beyond the listed constants: the kernel text has no class.
// The name and the traits are ordinary members beside the macro.
#pragma once

#include <array>
#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "kernel/fusion.h"

/// Declares a fusion rule's `fuse` and `kernel_source` from one body; see
/// the header comment. Must be written inside the rule's class.
#define RGBDGMM_FUSION_RULE(constants, ...)                                                                         \
    static int fuse([[maybe_unused]] const rgbdgmm_fusion_input* in, [[maybe_unused]] rgbdgmm_fusion_state* state)  \
    {                                                                                                               \
        static_assert(::rgbdgmm::detail::fusion_constant_names(#constants) >= 0,                                    \
                      "RGBDGMM_FUSION_RULE: the first argument must list the constants the body reads by name, "    \
                      "in parentheses: (a, b) or (); `in` and `state` are the rule's arguments");                   \
        static_assert(::rgbdgmm::detail::fusion_constant_types constants,                                           \
                      "RGBDGMM_FUSION_RULE: the listed constants must be float or int constant expressions");       \
        __VA_ARGS__                                                                                                 \
    }                                                                                                               \
    static std::string kernel_source()                                                                              \
    {                                                                                                               \
        return ::rgbdgmm::detail::fusion_rule_text(#constants, ::rgbdgmm::detail::fusion_constants constants,       \
                                                   #__VA_ARGS__);                                                   \
    }

namespace rgbdgmm {
namespace detail {

/// One constant of a rule, as RGBDGMM_FUSION_RULE's kernel text declares it.
struct FusionConstant {
    bool is_float;
    float f;
    int i;
};

template <class T>
constexpr bool is_fusion_constant_type = std::is_same_v<T, float> || std::is_same_v<T, int>;

/// Whether every listed constant has a type both dialects spell alike.
/// Called with the constants' values, so it is a constant expression only
/// where they are: a rule cannot read a value that changes after its kernel
/// text was made.
template <class... T>
constexpr bool fusion_constant_types(T...)
{
    return (is_fusion_constant_type<T> && ...);
}

template <class T>
FusionConstant fusion_constant(T value)
{
    static_assert(is_fusion_constant_type<T>, "RGBDGMM_FUSION_RULE: the listed constants must be float or int");
    if constexpr (std::is_same_v<T, float>)
        return {true, value, 0};
    else
        return {false, 0.0f, value};
}

/// The listed constants' values, in their order.
template <class... T>
std::array<FusionConstant, sizeof...(T)> fusion_constants(T... values)
{
    return {{fusion_constant(values)...}};
}

constexpr bool fusion_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
constexpr bool fusion_name_char(char c) { return fusion_name_start(c) || (c >= '0' && c <= '9'); }

/// Reads "(a, b, c)" - a parenthesised list of names as the preprocessor
/// spells it - and gives how many names it holds, storing each in names[]
/// where names is given; -1 where the text is anything else or names `in`
/// or `state` (the rule's own arguments).
constexpr int fusion_constant_names(const char* text, std::string_view* names = nullptr)
{
    int p = 0;
    auto skip_spaces = [&] {
        while (text[p] == ' ') ++p;
    };
    skip_spaces();
    if (text[p++] != '(') return -1;
    skip_spaces();
    int count = 0;
    if (text[p] == ')') {
        ++p;
    } else {
        for (;;) {
            const int begin = p;
            if (!fusion_name_start(text[p])) return -1;
            while (fusion_name_char(text[p])) ++p;
            const std::string_view name(text + begin, static_cast<std::size_t>(p - begin));
            if (name == "in" || name == "state") return -1;
            if (names) names[count] = name;
            ++count;
            skip_spaces();
            const char c = text[p++];
            if (c == ')') break;
            if (c != ',') return -1;
            skip_spaces();
        }
    }
    skip_spaces();
    return text[p] == '\0' ? count : -1;
}

/// `value` as an OpenCL C float literal with exactly its bits: hexadecimal,
/// so no decimal rounding and no locale come in between.
inline std::string fusion_float_literal(float value, std::string_view name)
{
    if (!std::isfinite(value))
        throw std::invalid_argument("RGBDGMM_FUSION_RULE: the rule's constant `" + std::string(name) +
                                    "` is not finite; the kernel text takes finite floats only");
    std::ostringstream o;
    o.imbue(std::locale::classic());
    o << std::hexfloat << static_cast<double>(value) << 'f';
    return o.str();
}

/// The kernel text of a rule: one function holding the listed constants and
/// the body, and RGBDGMM_FUSE calling it (what OpenCL's fusion stage calls).
template <std::size_t N>
std::string fusion_rule_text(const char* constant_list, const std::array<FusionConstant, N>& values, const char* body)
{
    std::string_view names[N > 0 ? N : 1];
    fusion_constant_names(constant_list, names);
    std::string s =
        "RGBDGMM_INLINE int rgbdgmm_fusion_rule(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state)\n{\n";
    for (std::size_t k = 0; k < N; ++k) {
        const FusionConstant& c = values[k];
        s += c.is_float ? "    const float " : "    const int ";
        s += names[k];
        s += " = ";
        s += c.is_float ? fusion_float_literal(c.f, names[k]) : std::to_string(c.i);
        s += ";\n";
    }
    s += "    ";
    s += body;
    s += "\n}\n#define RGBDGMM_FUSE(in, state) rgbdgmm_fusion_rule((in), (state))\n";
    return s;
}

}  // namespace detail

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

}  // namespace rgbdgmm
