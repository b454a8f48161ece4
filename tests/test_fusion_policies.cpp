// The fusion policies of rgbdgmm/fusion.hpp: each rule's decisions on
// hand-made inputs, the per-pixel state they leave, their kernel text (and
// how RGBDGMM_FUSION_RULE writes it), and accuracy checks on short
// built-in scenes: margin must beat List 1 on both camouflage presets,
// chroma keep the boards that depth cannot resolve, and chroma stay within
// 0.01 of the better modality on every preset. Every backend's equality on every rule is test_backends' rule
// cross-check (tests/fusion_rules.hpp).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "rgbdgmm/eval/metrics.hpp"
#include "rgbdgmm/fusion.hpp"
#include "rgbdgmm/rgbdgmm.hpp"
#include "rgbdgmm/synth/synth.hpp"

namespace {

// A pixel with a depth reading at 2 m whose mixtures report these margins.
rgbdgmm_fusion_input seen(int colour, float colour_margin, float depth_margin)
{
    rgbdgmm_fusion_input in{};
    in.colour = colour;
    in.colour_shadow = 0;
    in.colour_margin = colour_margin;
    in.depth_valid = 1;
    in.depth_margin = depth_margin;
    in.depth = depth_margin >= 1.0f;
    in.depth_mm = 2000.0f;
    return in;
}

// A pixel where depth has no reading.
rgbdgmm_fusion_input no_reading(int colour, float colour_margin)
{
    rgbdgmm_fusion_input in = seen(colour, colour_margin, RGBDGMM_MARGIN_NO_READING);
    in.depth_valid = 0;
    in.depth = 0;
    in.depth_mm = 0.0f;
    return in;
}

// The value a rule's kernel text gives the float constant `name`.
float kernel_float(const std::string& src, const std::string& name)
{
    const std::string decl = "const float " + name + " = ";
    const std::size_t at = src.find(decl);
    REQUIRE_MESSAGE(at != std::string::npos, decl << " not in:\n" << src);
    return std::strtof(src.c_str() + at + decl.size(), nullptr);
}

template <class Rule>
int fuse_once(const rgbdgmm_fusion_input& in, rgbdgmm_fusion_state start = {0, 0})
{
    return Rule::fuse(&in, &start);
}

template <class Rule>
void check_shared_rules()
{
    // A clear depth foreground wins over colour camouflage, whatever the
    // previous state, and so does a reading where depth had no background.
    CHECK(fuse_once<Rule>(seen(0, 0.2f, 9.0f)) == 1);
    CHECK(fuse_once<Rule>(seen(0, 0.0f, 1.0f)) == 1);
    CHECK(fuse_once<Rule>(seen(0, 0.2f, RGBDGMM_FLT_MAX)) == 1);
    CHECK(fuse_once<Rule>(seen(0, 0.2f, 9.0f), {-3, 0}) == 1);
    // A depth reading that matches the background vetoes colour-only
    // foreground: an illumination change, however far off colour says it is.
    CHECK(fuse_once<Rule>(seen(1, 400.0f, 0.1f)) == 0);
    CHECK(fuse_once<Rule>(seen(1, 400.0f, 0.0f), {3, 1}) == 0);
    CHECK(fuse_once<Rule>(seen(1, 2.0f, 0.4999f)) == 0);
    // Depth within its noise of the background, not clearly either: colour.
    CHECK(fuse_once<Rule>(seen(1, 2.0f, 0.5f)) == 1);
    CHECK(fuse_once<Rule>(seen(1, 2.0f, 0.9f)) == 1);
    CHECK(fuse_once<Rule>(seen(0, 0.5f, 0.9f), {0, 1}) == 0);
    // A shadow is colour background; depth at the background keeps it so.
    rgbdgmm_fusion_input shadow = seen(0, 3.0f, 0.05f);
    shadow.colour_shadow = 1;
    CHECK(fuse_once<Rule>(shadow) == 0);
    // Without a reading colour decides; a colour background stays background.
    CHECK(fuse_once<Rule>(no_reading(1, 100.0f)) == 1);
    CHECK(fuse_once<Rule>(no_reading(0, 0.3f), {0, 1}) == 0);
    CHECK(fuse_once<Rule>(no_reading(1, RGBDGMM_FLT_MAX)) == 1);
}

}  // namespace

TEST_CASE("VetoFusion: depth decides where sure, colour elsewhere")
{
    check_shared_rules<rgbdgmm::VetoFusion>();
    // Any colour foreground counts where depth has no reading.
    CHECK(fuse_once<rgbdgmm::VetoFusion>(no_reading(1, 1.0f)) == 1);
    CHECK(fuse_once<rgbdgmm::VetoFusion>(no_reading(1, 3.9f)) == 1);
}

TEST_CASE("MarginFusion: without a depth reading only a strong colour claim counts")
{
    check_shared_rules<rgbdgmm::MarginFusion>();
    CHECK(fuse_once<rgbdgmm::MarginFusion>(no_reading(1, 1.0f)) == 0);
    CHECK(fuse_once<rgbdgmm::MarginFusion>(no_reading(1, 3.9f)) == 0);
    CHECK(fuse_once<rgbdgmm::MarginFusion>(no_reading(1, 4.0f)) == 1);
    // The margin test does not create a foreground colour never claimed.
    CHECK(fuse_once<rgbdgmm::MarginFusion>(no_reading(0, 50.0f)) == 0);
}

namespace {
// The same pixel with the colour evidence and the frame context set.
rgbdgmm_fusion_input tinted(rgbdgmm_fusion_input in, float chroma, float hue, float share)
{
    in.colour_chroma = chroma;
    in.colour_hue = hue;
    in.colour_only_share = share;
    return in;
}
}  // namespace

TEST_CASE("ChromaFusion: depth vetoes only what a change of light explains")
{
    using R = rgbdgmm::ChromaFusion;
    const float still = R::still_chi2, relit_chi2 = R::relit_chi2, hue_min = R::hue_min;
    // With no colour evidence and a still frame it decides as the margin rule.
    check_shared_rules<R>();
    CHECK(fuse_once<R>(no_reading(1, 3.9f)) == 0);
    CHECK(fuse_once<R>(no_reading(1, 4.0f)) == 1);
    // Against a depth background a change of colour beyond the noise stands
    // (an object depth cannot resolve), a change of brightness alone does not.
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), still, 0.0f, 0.0f)) == 1);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), std::nextafter(still, 0.0f), 1.0f, 0.0f)) == 0);
    CHECK(fuse_once<R>(tinted(seen(1, 40.0f, 0.1f), 0.0f, 0.0f, 0.0f)) == 0);
    // Colour evidence never creates a foreground colour did not claim.
    CHECK(fuse_once<R>(tinted(seen(0, 2.0f, 0.1f), 500.0f, 1.0f, 0.0f)) == 0);
    CHECK(fuse_once<R>(tinted(no_reading(0, 2.0f), 500.0f, 1.0f, 0.0f)) == 0);
    // Without a reading a change of colour counts even when the margin is small.
    CHECK(fuse_once<R>(tinted(no_reading(1, 1.0f), still, 0.0f, 0.0f)) == 1);
    // While the frame is being relit (share above 64/1024) the hue turn
    // beyond the noise, hue (1 - relit_chi2 / chroma), must reach hue_min,
    // in the noise band and without a reading too. A bright pixel (chroma
    // 100 relit_chi2: the noise's share is 1 %) needs hue_min / 0.99 ...
    const float relit = 0.2f;
    const float bright = 100.0f * relit_chi2;
    const float bright_hue = hue_min / (1.0f - relit_chi2 / bright);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), bright, bright_hue * 1.001f, relit)) == 1);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), bright, bright_hue * 0.999f, relit)) == 0);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), bright, hue_min, relit)) == 0);
    // ... a dark one with the same hue turn but chroma 2 relit_chi2 (the
    // noise explains half of it) twice as much: noise turns dark hues more.
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), 2.0f * relit_chi2, 1.5f * hue_min, relit)) == 0);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), 2.0f * relit_chi2, 2.001f * hue_min, relit)) == 1);
    // Chroma at or below relit_chi2 is noise, whatever the hue.
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), relit_chi2, 1.0f, relit)) == 0);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.7f), 0.0f, 0.0f, 0.0f)) == 1);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.7f), 0.0f, 0.0f, relit)) == 0);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.7f), bright, 0.5f, relit)) == 1);
    CHECK(fuse_once<R>(tinted(no_reading(1, 100.0f), 0.0f, 0.0f, relit)) == 0);
    CHECK(fuse_once<R>(tinted(no_reading(1, 100.0f), bright, 0.1f, relit)) == 1);
    // The share must exceed the limit: at it, the frame counts as still.
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), still, 0.0f, 64.0f / 1024.0f)) == 1);
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), still, 0.0f, std::nextafter(64.0f / 1024.0f, 1.0f))) == 0);
    // A clear depth foreground wins however relit the frame.
    CHECK(fuse_once<R>(tinted(seen(0, 0.0f, 1.0f), 0.0f, 0.0f, 1.0f)) == 1);
    // Before colour has a background mode nothing is known (FLT_MAX): its claim counts.
    CHECK(fuse_once<R>(tinted(seen(1, RGBDGMM_FLT_MAX, 0.1f), RGBDGMM_FLT_MAX, RGBDGMM_FLT_MAX, relit)) == 1);
    // A black background (hue unknown, FLT_MAX) with chroma beyond the noise counts.
    CHECK(fuse_once<R>(tinted(seen(1, 2.0f, 0.1f), bright, RGBDGMM_FLT_MAX, relit)) == 1);
    // No memory: a zero counter and the output stored.
    rgbdgmm_fusion_state st{-3, 1};
    const rgbdgmm_fusion_input in = tinted(seen(1, 2.0f, 0.1f), 0.0f, 0.0f, 0.0f);
    CHECK(R::fuse(&in, &st) == 0);
    CHECK(st.counter == 0);
    CHECK(st.output == 0);
    // The kernel text: its body and exactly these thresholds.
    const std::string src = R::kernel_source();
    CHECK(src.find("const int relit = in->colour_only_share > relight_share;") != std::string::npos);
    CHECK(kernel_float(src, "depth_foreground") == 1.0f);
    CHECK(kernel_float(src, "depth_veto") == 0.5f);
    CHECK(kernel_float(src, "colour_alone") == 4.0f);
    CHECK(kernel_float(src, "still_chi2") == 6.0f);
    CHECK(kernel_float(src, "relit_chi2") == 221.0f / 16.0f);
    CHECK(kernel_float(src, "hue_min") == 32.0f / 1024.0f);
    CHECK(kernel_float(src, "relight_share") == 64.0f / 1024.0f);
    CHECK(std::string(R::name) == "chroma");
}

TEST_CASE("Fusion rules keep the per-pixel state within its stored range")
{
    // Every combination of inputs, from start states another rule may have
    // left behind (the counter is stored as int8, the output as 0/1).
    const float depth_margins[] = {RGBDGMM_MARGIN_NO_READING, 0.0f, 0.3f, 0.5f, 0.8f, 1.0f, 7.0f, RGBDGMM_FLT_MAX};
    const float colour_margins[] = {0.0f, 0.9f, 1.0f, 5.0f, RGBDGMM_FLT_MAX};
    const rgbdgmm_fusion_state starts[] = {{0, 0}, {0, 1}, {-128, 0}, {127, 1}, {3, 0}, {-3, 1}};
    int cases = 0;
    for (float dm : depth_margins)
        for (float cm : colour_margins)
            for (int colour = 0; colour <= 1; ++colour)
                for (const rgbdgmm_fusion_state& start : starts) {
                    const rgbdgmm_fusion_input in = dm < 0.0f ? no_reading(colour, cm) : seen(colour, cm, dm);
                    rgbdgmm_fusion_state a = start, b = start;
                    const int va = rgbdgmm::VetoFusion::fuse(&in, &a);
                    const int vb = rgbdgmm::MarginFusion::fuse(&in, &b);
                    for (const rgbdgmm_fusion_state* s : {&a, &b}) {
                        CHECK(s->counter >= -128);
                        CHECK(s->counter <= 127);
                        CHECK((s->output == 0 || s->output == 1));
                    }
                    CHECK((va == 0 || va == 1));
                    CHECK(va == a.output);
                    CHECK(vb == b.output);
                    ++cases;
                }
    CHECK(cases == 8 * 5 * 2 * 6);
    // List 1, the rule a pixel may switch to next, stays within +-K from there.
    rgbdgmm_fusion_state s{0, 0};
    for (int i = 0; i < 300; ++i) {
        const rgbdgmm_fusion_input in = seen(i % 7 < 4, 2.0f, (i % 5 < 2) ? 3.0f : 0.1f);
        rgbdgmm::Hysteresis<3>::fuse(&in, &s);
        CHECK(s.counter >= -3);
        CHECK(s.counter <= 3);
    }
}

TEST_CASE("Fusion rules give OpenCL their own definition and exact thresholds")
{
    const std::string veto = rgbdgmm::VetoFusion::kernel_source();
    const std::string margin = rgbdgmm::MarginFusion::kernel_source();
    const std::string list1 = rgbdgmm::Hysteresis<5>::kernel_source();
    for (const std::string* s : {&veto, &margin, &list1}) {
        CHECK(s->find("RGBDGMM_INLINE int rgbdgmm_fusion_rule(const rgbdgmm_fusion_input* in, "
                      "rgbdgmm_fusion_state* state)") != std::string::npos);
        CHECK(s->find("#define RGBDGMM_FUSE(in, state) rgbdgmm_fusion_rule((in), (state))") != std::string::npos);
        CHECK(s->find("static inline") == std::string::npos);  // the dialect's macro, not its C++ expansion
        CHECK(s->find("std::") == std::string::npos);
    }
    CHECK(margin.find("out = in->colour && !(in->colour_margin < colour_alone);") != std::string::npos);
    CHECK(kernel_float(veto, "depth_foreground") == 1.0f);
    CHECK(kernel_float(veto, "depth_veto") == 0.5f);
    CHECK(kernel_float(veto, "colour_alone") == 0.0f);
    CHECK(kernel_float(margin, "colour_alone") == 4.0f);
    CHECK(list1.find("const int K = 5;\n    return rgbdgmm_fuse_list1(in, state, K);") != std::string::npos);
    CHECK(rgbdgmm::MarginFusion::depth_veto == 0.5f);
    CHECK(rgbdgmm::MarginFusion::colour_alone == 4.0f);
    CHECK(std::string(rgbdgmm::VetoFusion::name) == "veto");
    CHECK(std::string(rgbdgmm::MarginFusion::name) == "margin");
}

TEST_CASE("RGBDGMM_FUSION_RULE: constants by name, floats with their exact bits")
{
    using rgbdgmm::detail::fusion_constant_names;
    static_assert(fusion_constant_names("()") == 0);
    static_assert(fusion_constant_names("(K)") == 1);
    static_assert(fusion_constant_names("( a , b_2,_c )") == 3);
    static_assert(fusion_constant_names("(a b)") == -1);
    static_assert(fusion_constant_names("(a + 1)") == -1);
    static_assert(fusion_constant_names("(2a)") == -1);
    static_assert(fusion_constant_names("(a,)") == -1);
    static_assert(fusion_constant_names("a") == -1);
    static_assert(fusion_constant_names("(a) b") == -1);
    static_assert(fusion_constant_names("(in)") == -1);
    static_assert(fusion_constant_names("(a, state)") == -1);
    std::string_view names[2];
    CHECK(fusion_constant_names("(depth_veto, K)", names) == 2);
    CHECK(names[0] == "depth_veto");
    CHECK(names[1] == "K");
    // Any finite float, not only sixteenths: the literal has its bits.
    for (const float v : {0.1f, -2.7f, 1.0e-40f, RGBDGMM_FLT_MAX, -0.0f, 3.0f}) {
        CAPTURE(v);
        const std::string text = rgbdgmm::detail::fusion_float_literal(v, "v");
        REQUIRE(text.back() == 'f');
        const float back = std::strtof(text.c_str(), nullptr);
        CHECK(std::memcmp(&back, &v, sizeof v) == 0);
    }
    CHECK_THROWS_WITH_AS(rgbdgmm::detail::fusion_float_literal(std::nanf(""), "threshold"),
                         doctest::Contains("`threshold` is not finite"), std::invalid_argument);
    CHECK_THROWS_AS(rgbdgmm::detail::fusion_float_literal(HUGE_VALF, "threshold"), std::invalid_argument);
}

namespace {

using MarginPolicy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::MarginFusion>;
using List1Policy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::Hysteresis<3>>;

rgbdgmm::synth::Scene short_scene(const std::string& preset, int frames)
{
    rgbdgmm::synth::SceneConfig cfg;
    cfg.preset = preset;
    cfg.width = 160;
    cfg.height = 120;
    cfg.frames = frames;
    cfg.registered = true;
    return rgbdgmm::synth::Scene(cfg);
}

/// Calls f(index, frame, colour, depth) for every frame of the scene in turn.
template <class F>
void for_each_frame(const rgbdgmm::synth::Scene& scene, F&& f)
{
    for (int i = 0; i < scene.frame_count(); ++i) {
        const rgbdgmm::synth::SyntheticFrame frame = scene.render(i);
        f(i, frame, rgbdgmm::ImageView::bgr8(frame.bgr.data(), scene.width(), scene.height()),
          rgbdgmm::ImageView::depth16(frame.depth_mm.data(), scene.width(), scene.height()));
    }
}

/// An evaluator that scores the frames after the scene's warm-up.
rgbdgmm::eval::SequenceEvaluator after_warmup(const rgbdgmm::synth::Scene& scene)
{
    rgbdgmm::eval::SequenceEvaluator e(scene.width(), scene.height());
    rgbdgmm::eval::TemporalRoi troi;
    troi.first = scene.description().warmup_frames;
    e.set_temporal_roi(troi);
    return e;
}

}  // namespace

TEST_CASE("MarginFusion beats List 1 on the camouflage scenes")
{
    // 160x120, the preset's 60 warm-up frames and 60 evaluated ones.
    for (const std::string preset : {"colour_camouflage", "depth_camouflage"}) {
        CAPTURE(preset);
        const rgbdgmm::synth::Scene scene = short_scene(preset, 120);
        const int w = scene.width(), h = scene.height();
        rgbdgmm::Segmenter<List1Policy, rgbdgmm::ScalarBackend> list1(w, h);
        rgbdgmm::Segmenter<MarginPolicy, rgbdgmm::ScalarBackend> margin(w, h);
        rgbdgmm::eval::SequenceEvaluator e_list1 = after_warmup(scene), e_margin = after_warmup(scene),
                                         e_colour = after_warmup(scene), e_depth = after_warmup(scene);
        for_each_frame(scene, [&](int i, const rgbdgmm::synth::SyntheticFrame& f, const rgbdgmm::ImageView& colour,
                                  const rgbdgmm::ImageView& depth) {
            const rgbdgmm::Result& r = list1.apply(colour, depth);
            e_list1.add(i, r.fused_mask.data, f.ground_truth);
            e_colour.add(i, r.colour_mask.data, f.ground_truth);
            e_depth.add(i, r.depth_mask.data, f.ground_truth);
            e_margin.add(i, margin.apply(colour, depth).fused_mask.data, f.ground_truth);
        });
        const double list1_f1 = e_list1.summary().f1, margin_f1 = e_margin.summary().f1;
        MESSAGE(preset << ": F1 RGB " << e_colour.summary().f1 << ", D " << e_depth.summary().f1 << ", list1 " << list1_f1
                       << ", margin " << margin_f1);
        CHECK(e_list1.frames().size() == 60);
        CHECK(margin_f1 > list1_f1 + 0.02);
        // Fusion must not lose to either modality alone here.
        CHECK(margin_f1 >= e_colour.summary().f1);
        CHECK(margin_f1 >= e_depth.summary().f1);
    }
}

TEST_CASE("ChromaFusion keeps what depth cannot resolve, where margin vetoes it")
{
    // True depth camouflage, alone and under a light switch: a board one
    // sigma_z in front of the wall (the headline case).
    using ChromaPolicy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::ChromaFusion>;
    for (const std::string preset : {"wall_panel", "panel_light_switch"}) {
        CAPTURE(preset);
        const rgbdgmm::synth::Scene scene = short_scene(preset, 130);
        const int w = scene.width(), h = scene.height();
        rgbdgmm::Segmenter<ChromaPolicy, rgbdgmm::ScalarBackend> chroma(w, h);
        rgbdgmm::Segmenter<MarginPolicy, rgbdgmm::ScalarBackend> margin(w, h);
        rgbdgmm::eval::SequenceEvaluator e_chroma = after_warmup(scene), e_margin = after_warmup(scene),
                                         e_colour = after_warmup(scene);
        for_each_frame(scene, [&](int i, const rgbdgmm::synth::SyntheticFrame& f, const rgbdgmm::ImageView& colour,
                                  const rgbdgmm::ImageView& depth) {
            const rgbdgmm::Result& r = chroma.apply(colour, depth);
            e_chroma.add(i, r.fused_mask.data, f.ground_truth);
            e_colour.add(i, r.colour_mask.data, f.ground_truth);
            e_margin.add(i, margin.apply(colour, depth).fused_mask.data, f.ground_truth);
        });
        const double chroma_f1 = e_chroma.summary().f1, colour_f1 = e_colour.summary().f1;
        MESSAGE(preset << ": F1 RGB " << colour_f1 << ", margin " << e_margin.summary().f1 << ", chroma " << chroma_f1);
        CHECK(e_margin.summary().f1 < 0.1);
        CHECK(chroma_f1 >= colour_f1 - 0.01);
        CHECK(chroma_f1 > 0.5);
    }
}

namespace {

/// Renders a scene's frames `ahead` at a time on a second thread while the
/// caller runs its segmenters on the previous ones (rendering costs more
/// than segmenting); calls f(index, frame) in order.
template <class F>
void for_each_frame_rendered_ahead(const rgbdgmm::synth::Scene& scene, F&& f)
{
    const int n = scene.frame_count();
    const int ahead = 16;
    std::vector<rgbdgmm::synth::SyntheticFrame> now, next;
    auto render = [&](std::vector<rgbdgmm::synth::SyntheticFrame>& into, int first) {
        into.clear();
        for (int i = first; i < std::min(n, first + ahead); ++i) into.push_back(scene.render(i));
    };
    render(now, 0);
    for (int first = 0; first < n; first += ahead) {
        std::thread t([&] { render(next, first + ahead); });
        for (std::size_t k = 0; k < now.size(); ++k) f(first + static_cast<int>(k), now[k]);
        t.join();
        std::swap(now, next);
    }
}

}  // namespace

// The README's claim: chroma's F1 is at least the better modality's less
// 0.01 on every preset (synth::preset_names()). The table runs 320x240 and
// each preset's own length (200-300 frames); here, to fit CI's time, 160x120
// and 130 frames of each, scored from its warm-up on as the table's.
// Sanitized builds (.ci/sanitize) run two presets for a few frames and judge
// nothing: the code paths are the same.
TEST_CASE("ChromaFusion is within 0.01 of the better modality on every preset")
{
    using ChromaPolicy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::ChromaFusion>;
#ifdef RGBDGMM_TEST_SANITIZE
    constexpr bool judged = false;
#else
    constexpr bool judged = true;
#endif
    std::vector<std::string> presets = rgbdgmm::synth::preset_names();
    CHECK(presets.size() == 12);
    if (!judged) presets.resize(2);
    for (const std::string& preset : presets) {
        CAPTURE(preset);
        const rgbdgmm::synth::Scene scene =
            short_scene(preset, judged ? 130 : rgbdgmm::synth::make_preset(preset).warmup_frames + 10);
        const int w = scene.width(), h = scene.height();
        rgbdgmm::Segmenter<ChromaPolicy, rgbdgmm::ScalarBackend> chroma(w, h);
        rgbdgmm::eval::SequenceEvaluator e_chroma = after_warmup(scene), e_colour = after_warmup(scene),
                                         e_depth = after_warmup(scene);
        for_each_frame_rendered_ahead(scene, [&](int i, const rgbdgmm::synth::SyntheticFrame& f) {
            const rgbdgmm::Result& r = chroma.apply(rgbdgmm::ImageView::bgr8(f.bgr.data(), w, h),
                                                    rgbdgmm::ImageView::depth16(f.depth_mm.data(), w, h));
            e_chroma.add(i, r.fused_mask.data, f.ground_truth);
            e_colour.add(i, r.colour_mask.data, f.ground_truth);
            e_depth.add(i, r.depth_mask.data, f.ground_truth);
        });
        // F1 is 0/0 where a mask claims nothing (colour on double_camouflage):
        // counted as 0, as CDnet's F1 of no true positive.
        auto f1 = [](const rgbdgmm::eval::SequenceEvaluator& e) {
            const double v = e.summary().f1;
            return std::isnan(v) ? 0.0 : v;
        };
        const double rgb = f1(e_colour), d = f1(e_depth), c = f1(e_chroma);
        MESSAGE(preset << " (" << scene.frame_count() << " frames, " << e_chroma.frames().size() << " scored): F1 RGB "
                       << rgb << ", D " << d << ", chroma " << c << ", chroma - max(RGB, D) " << c - std::max(rgb, d));
        CHECK(e_chroma.frames().size() > 0);
        if (judged) CHECK(c >= std::max(rgb, d) - 0.01);
    }
}
