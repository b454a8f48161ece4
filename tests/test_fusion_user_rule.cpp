// A fusion rule written outside the library with RGBDGMM_FUSION_RULE
// (tests/user_rule/my_rule.hpp): what it decides on hand-made inputs, the
// kernel text the macro makes of it, and the same fused masks and states on
// the scalar, threaded and OpenCL backends after every frame.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "backend_cases.hpp"
#include "user_rule/my_rule.hpp"

using namespace xcheck;

namespace {

using Rule = user_rule::Confirmed<3>;

rgbdgmm_fusion_input observed(int colour, int depth)
{
    rgbdgmm_fusion_input in{};
    in.colour = colour;
    in.colour_margin = colour ? 5.0f : 0.2f;
    in.depth = depth;
    in.depth_valid = 1;
    in.depth_margin = depth ? 5.0f : 0.2f;
    in.depth_mm = 2000.0f;
    return in;
}

rgbdgmm_fusion_input no_reading(int colour, float colour_margin)
{
    rgbdgmm_fusion_input in = observed(colour, 0);
    in.colour_margin = colour_margin;
    in.depth_valid = 0;
    in.depth_margin = RGBDGMM_MARGIN_NO_READING;
    in.depth_mm = 0.0f;
    return in;
}

template <class R>
using RuleWithDepth16 = Policy<Mixtures<3>, ColourBgr8, Depth16, R>;
template <class R>
using RuleWithDepth32 = Policy<Mixtures<5>, ColourBgr8, DepthMetres32, R>;

}  // namespace

TEST_CASE("user rule: foreground after three frames of evidence, background at the first without")
{
    rgbdgmm_fusion_state s{0, 0};
    const rgbdgmm_fusion_input both = observed(1, 1), colour_only = observed(1, 0), depth_only = observed(0, 1);
    CHECK(Rule::fuse(&both, &s) == 0);
    CHECK(s.counter == 1);
    CHECK(Rule::fuse(&both, &s) == 0);
    CHECK(Rule::fuse(&both, &s) == 1);
    CHECK(s.counter == 3);
    CHECK(Rule::fuse(&both, &s) == 1);
    CHECK(s.counter == 3);  // held at Frames, the rule's counter_limit
    CHECK(s.output == 1);
    CHECK(Rule::fuse(&colour_only, &s) == 0);
    CHECK(s.counter == 0);
    CHECK(s.output == 0);
    s = {2, 0};
    CHECK(Rule::fuse(&depth_only, &s) == 0);
    CHECK(s.counter == 0);
    // Without a depth reading a colour claim counts from margin 2.7 on.
    s = {2, 0};
    const rgbdgmm_fusion_input weak = no_reading(1, std::nextafter(2.7f, 0.0f)), strong = no_reading(1, 2.7f);
    CHECK(Rule::fuse(&weak, &s) == 0);
    CHECK(s.counter == 0);
    s = {2, 0};
    CHECK(Rule::fuse(&strong, &s) == 1);
    CHECK(s.counter == 3);
    const rgbdgmm_fusion_input background = no_reading(0, 100.0f);
    CHECK(Rule::fuse(&background, &s) == 0);
    // A counter another rule left below zero starts over.
    s = {-5, 1};
    CHECK(Rule::fuse(&both, &s) == 0);
    CHECK(s.counter == 1);
    CHECK(fusion_counter_limit<Rule>::value == 3);
    CHECK_FALSE(fusion_uses_frame_context<Rule>::value);
}

TEST_CASE("user rule: its kernel text is its body with this instantiation's constants")
{
    const std::string src = Rule::kernel_source();
    CHECK(src.find("const int Frames = 3;") != std::string::npos);
    CHECK(src.find("state->counter = evidence ? rgbdgmm_mini(rgbdgmm_maxi(state->counter, 0) + 1, Frames) : 0;") !=
          std::string::npos);
    CHECK(src.find("This frame's evidence") == std::string::npos);  // comments stay out of the text
    const std::string decl = "const float colour_strong = ";
    const std::size_t at = src.find(decl);
    REQUIRE(at != std::string::npos);
    const float strong = std::strtof(src.c_str() + at + decl.size(), nullptr);
    CHECK(std::memcmp(&strong, &Rule::colour_strong, sizeof strong) == 0);
    CHECK(user_rule::Confirmed<7>::kernel_source().find("const int Frames = 7;") != std::string::npos);
}

TEST_CASE("user rule: the scene tells it apart from List 1 and from the masks' plain agreement")
{
    using P = RuleWithDepth16<Rule>;
    Scene scene(37, 19);
    Params per_pixel;  // the rules' own answers: the spatial stage off
    per_pixel.spatialWindow = 1;
    Runner<P, ScalarBackend> run(37, 19, {}, per_pixel);
    Runner<RuleWithDepth16<Hysteresis<3>>, ScalarBackend> list1(37, 19, {}, per_pixel);
    long foreground = 0, unlike_list1 = 0, held_back = 0;
    for (int n = 0; n < 300; ++n) {
        scene.render(n);
        const Result& r = run.apply(scene.inputs<P>(), schedule_rate(n));
        const Result& l = list1.apply(scene.inputs<P>(), schedule_rate(n));
        for (std::size_t p = 0; p < r.fused_mask.data.size(); ++p) {
            const bool fused = r.fused_mask.data[p] == RGBDGMM_LABEL_FOREGROUND;
            const bool agree = r.colour_mask.data[p] == RGBDGMM_LABEL_FOREGROUND &&
                               r.depth_mask.data[p] == RGBDGMM_LABEL_FOREGROUND;
            foreground += fused;
            unlike_list1 += r.fused_mask.data[p] != l.fused_mask.data[p];
            held_back += agree && !fused;
            // Foreground only where depth, if it has a reading, says so too.
            if (fused && r.depth_margin.data[p] >= 0.0f) CHECK(agree);
        }
    }
    MESSAGE("confirmed: " << foreground << " foreground pixels, " << unlike_list1 << " unlike list1, " << held_back
                          << " held back");
    CHECK(foreground > 0);
    CHECK(unlike_list1 > 0);
    CHECK(held_back > 0);
}

TEST_CASE_TEMPLATE_DEFINE("user rule: every frame and adversarial model equals the scalar backend", Case, user_rule_id)
{
    int runs = 0;
    for (const auto& s : {std::make_pair(1, 1), std::make_pair(7, 3), std::make_pair(37, 19)}) {
        runs += cross_check_scene<Case, RuleWithDepth16<Rule>>(s.first, s.second, 300);
        if constexpr (!sanitizing) runs += cross_check_scene<Case, RuleWithDepth32<Rule>>(s.first, s.second, 300);
    }
    runs += adversarial_run<Case, RuleWithDepth16<Rule>>(37, 5);
    CHECK(runs == (sanitizing ? 4 : 7));
}

TEST_CASE_TEMPLATE_APPLY(user_rule_id, CheckedConfigurations);
