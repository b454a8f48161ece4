// The cross-checks are only as good as their comparator: one flipped bit in
// any plane of a state or a result must be reported, at the place it was
// flipped. The place is computed here from kernel/state.h's index functions,
// not from the comparator's own arithmetic.
#include <doctest/doctest.h>

#include <cstring>
#include <string>

#include "cross_check.hpp"
#include "rgbdgmm/kernel/state.h"

using namespace xcheck;

namespace {

using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
constexpr int W = 23, H = 11;

/// A segmenter's state and last result after some frames of the test scene.
struct Sample {
    State state;
    Result result;
};

Sample sample()
{
    Scene scene(W, H, 7u);
    Segmenter<P, ScalarBackend> seg(W, H);
    Sample s;
    for (int n = 0; n < 40; ++n) {
        scene.render(n);
        s.result = seg.apply(scene.colour(), scene.depth16());
    }
    s.state = seg.state();
    return s;
}

template <class T>
void flip_bit(T& value, int bit)
{
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    bytes[bit / 8] = static_cast<unsigned char>(bytes[bit / 8] ^ (1u << (bit % 8)));
    std::memcpy(&value, bytes, sizeof(T));
}

bool has(const std::string& report, const std::string& words) { return report.find(words) != std::string::npos; }

}  // namespace

TEST_CASE("comparator: equal states and results compare equal")
{
    const Sample a = sample();
    const Sample b = sample();
    std::string report;
    CHECK(compare_state(a.state, b.state, report));
    CHECK(compare_result(a.result, b.result, report));
    CHECK(report.empty());
}

TEST_CASE("comparator: one flipped bit in a state plane is reported with its field, mode, channel and pixel")
{
    const Sample base = sample();
    const int plane = W * H;
    const int x = 17, y = 6, pixel = y * W + x;
    // Each bit class: the lowest mantissa bit (one ulp), an exponent bit, the sign.
    for (int bit : {0, 23, 31}) {
        CAPTURE(bit);
        State s = base.state;
        flip_bit(s.colour.mean[static_cast<std::size_t>(rgbdgmm_mean_index(1, 2, 3, pixel, plane))], bit);
        std::string report;
        CHECK_FALSE(compare_state(base.state, s, report));
        INFO(report);
        CHECK(has(report, "colour.mean mode 1 channel 2 x 17 y 6"));
        CHECK(has(report, "colour.mean: 1 of " + std::to_string(base.state.colour.mean.size()) + " entries differ"));
    }
    {
        State s = base.state;
        flip_bit(s.depth.variance[static_cast<std::size_t>(rgbdgmm_mode_index(2, pixel, plane))], 0);
        std::string report;
        CHECK_FALSE(compare_state(base.state, s, report));
        INFO(report);
        CHECK(has(report, "depth.variance mode 2 x 17 y 6"));
        CHECK_FALSE(has(report, "colour."));
    }
    {
        State s = base.state;
        flip_bit(s.colour.modes_used[static_cast<std::size_t>(pixel)], 0);
        std::string report;
        CHECK_FALSE(compare_state(base.state, s, report));
        INFO(report);
        CHECK(has(report, "colour.modes_used x 17 y 6"));
    }
    {
        State s = base.state;
        REQUIRE(s.fusion_output.size() == static_cast<std::size_t>(plane));
        flip_bit(s.fusion_output[static_cast<std::size_t>(pixel)], 7);
        std::string report;
        CHECK_FALSE(compare_state(base.state, s, report));
        INFO(report);
        CHECK(has(report, "fusion_output x 17 y 6"));
    }
}

TEST_CASE("comparator: +0 and -0 differ in their bytes, and the comparator says so")
{
    const Sample base = sample();
    State a = base.state, b = base.state;
    a.colour.weight[5] = 0.0f;
    b.colour.weight[5] = -0.0f;
    std::string report;
    CHECK_FALSE(compare_state(a, b, report));
    INFO(report);
    CHECK(has(report, "colour.weight mode 0 x 5 y 0"));
}

TEST_CASE("comparator: one flipped bit in any plane a result carries is reported with the plane's name and pixel")
{
    const Sample base = sample();
    const std::size_t i = static_cast<std::size_t>(9 * W + 4);
    auto flipped_is_reported = [&](auto member, const char* name) {
        Result r = base.result;
        auto& plane = r.*member;
        REQUIRE_MESSAGE(!plane.data.empty(), name);
        flip_bit(plane.data[i], 0);
        std::string report;
        CHECK_MESSAGE(!compare_result(base.result, r, report), (std::string(name) + " is not compared"));
        INFO(report);
        CHECK(has(report, std::string(name) + " x 4 y 9"));
        CHECK(has(report, std::string(name) + ": 1 of " + std::to_string(W * H) + " entries differ"));
        CHECK(report.find(" x ") == report.rfind(" x "));  // that plane only
    };
    flipped_is_reported(&Result::colour_mask, "colour_mask");
    flipped_is_reported(&Result::depth_mask, "depth_mask");
    flipped_is_reported(&Result::fused_mask, "fused_mask");
    flipped_is_reported(&Result::colour_margin, "colour_margin");
    flipped_is_reported(&Result::colour_chroma, "colour_chroma");
    flipped_is_reported(&Result::colour_hue, "colour_hue");
    flipped_is_reported(&Result::depth_margin, "depth_margin");
}
