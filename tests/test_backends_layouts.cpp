// The colour layouts besides ColourBgr8 (ColourRgb8, ColourBgra8, ColourRgba8, Gray8):
// every backend equals the scalar backend after every frame, on their own and
// with each depth layout; the three-channel layouts observe B,G,R, so one
// scene gives the ColourBgr8 model and masks bit for bit from any of them;
// and a frame of another layout is refused. A translation unit of the
// test_backends program.
#include <doctest/doctest.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "backend_cases.hpp"

using namespace xcheck;

namespace {

const int layout_sizes[][2] = {{1, 1}, {7, 3}, {37, 19}};
constexpr int layouts_per_m = 6;  // for_each_other_colour_layout

/// Runs the scene through two policies that differ only in the colour
/// layout, on the scalar backend; the first difference of state or result.
template <class A, class B>
std::string layout_difference(int w, int h, int frames)
{
    Scene scene(w, h);
    Runner<A, ScalarBackend> a(w, h);
    Runner<B, ScalarBackend> b(w, h);
    for (int n = 0; n < frames; ++n) {
        scene.render(n);
        a.apply(scene.inputs<A>(), schedule_rate(n));
        b.apply(scene.inputs<B>(), schedule_rate(n));
        std::string report;
        const bool same_result = compare_result(a.result(), b.result(), report);
        // The same model bytes and clock; the policy records name different layouts.
        const bool same_state = compare_state(a.state(), b.state(), report, PolicyRecord::not_compared);
        if (!same_result || !same_state)
            return policy_name<A>() + " and " + policy_name<B>() + " differ at frame " + std::to_string(n) + ":\n" + report;
    }
    return {};
}

}  // namespace

TEST_CASE_TEMPLATE_DEFINE("ColourRgb8, ColourBgra8, ColourRgba8, Gray8: every frame of the scene equals the scalar backend", Case,
                          other_layouts_id)
{
    const auto t0 = std::chrono::steady_clock::now();
    int runs = 0;
    for (const auto& s : layout_sizes) {
        auto check = [&](auto tag) { runs += cross_check_scene<Case, typename decltype(tag)::type>(s[0], s[1], 300); };
        for_each_other_colour_layout<3>(check);
        if constexpr (!sanitizing) for_each_other_colour_layout<5>(check);
    }
    CHECK(runs == 3 * layouts_per_m * (sanitizing ? 1 : 2));
    MESSAGE(Case::name() << ": other colour layouts " << seconds_since(t0) << " s");
}

TEST_CASE_TEMPLATE_APPLY(other_layouts_id, CheckedBackends);

TEST_CASE("ColourRgb8, ColourBgra8 and ColourRgba8 give ColourBgr8's model and masks, bit for bit, on the same scene")
{
    using Bgr5 = Policy<Mixtures<5>, ColourBgr8, Depth16>;
    using Rgb5 = Policy<Mixtures<5>, ColourRgb8, Depth16>;
    using Bgr3 = Policy<Mixtures<3>, ColourBgr8, DepthMetres32>;
    using Bgra3 = Policy<Mixtures<3>, ColourBgra8, DepthMetres32>;
    using Rgba5 = Policy<Mixtures<5>, ColourRgba8, Depth16>;
    for (const auto& s : layout_sizes) {
        CHECK(layout_difference<Bgr5, Rgb5>(s[0], s[1], 300) == "");
        CHECK(layout_difference<Bgr3, Bgra3>(s[0], s[1], 300) == "");
        CHECK(layout_difference<Bgr5, Rgba5>(s[0], s[1], 300) == "");
    }
    // A control that can fail: grey is another model.
    using BgrOnly = Policy<Mixtures<3>, ColourBgr8, NoDepth>;
    using GreyOnly = Policy<Mixtures<3>, Gray8, NoDepth>;
    CHECK(layout_difference<BgrOnly, GreyOnly>(7, 3, 5) != "");
}

TEST_CASE("a frame of another layout is refused, naming both, and leaves the model untouched")
{
    using P = Policy<Mixtures<3>, ColourRgb8, NoDepth>;
    Scene scene(8, 4);
    scene.render(0);
    Segmenter<P, ScalarBackend> seg(8, 4);
    seg.apply(scene.colour_as<ColourRgb8>());
    const State before = seg.state();
    std::string message;
    try {
        seg.apply(scene.colour());  // BGR
    } catch (const std::invalid_argument& e) {
        message = e.what();
    }
    CHECK(message.find("got 8-bit BGR") != std::string::npos);
    CHECK(message.find("expected 8-bit RGB") != std::string::npos);
    std::string report;
    CHECK(compare_state(before, seg.state(), report));
    CHECK(seg.frames_seen() == 1);

    Segmenter<Policy<Mixtures<3>, Gray8, NoDepth>, ScalarBackend> grey(8, 4);
    CHECK_THROWS_AS(grey.apply(scene.colour_as<ColourBgra8>()), std::invalid_argument);
    CHECK(grey.background_colour().channels == 1);
    CHECK(seg.background_colour().channels == 3);
}

TEST_CASE("a saved state records its colour layout, and another layout's segmenter refuses it")
{
    Scene scene(6, 5);
    Segmenter<Policy<Mixtures<3>, Gray8, Depth16>, ScalarBackend> grey(6, 5);
    scene.render(0);
    grey.apply(scene.colour_as<Gray8>(), scene.depth16());
    const State s = grey.state();
    CHECK(s.policy.colour == "Gray8");
    Segmenter<Policy<Mixtures<3>, ColourBgr8, Depth16>, ScalarBackend> bgr(6, 5);
    CHECK_THROWS_AS(bgr.set_state(s), std::invalid_argument);  // one channel, not three
}
