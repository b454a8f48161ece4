// The front end: every layout, M = 3 and 5, frames with no depth reading,
// background images, state round trips and every validation error.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "rgbdgmm/rgbdgmm.hpp"

using namespace rgbdgmm;

namespace {

constexpr int W = 16, H = 12;

// A still background with a bright block that appears from frame `enter` on,
// nearer in depth; a few pixels with no depth reading throughout.
struct Scene {
    std::vector<std::uint8_t> bgr = std::vector<std::uint8_t>(W * H * 3);
    std::vector<std::uint16_t> mm = std::vector<std::uint16_t>(W * H);
    std::vector<float> metres = std::vector<float>(W * H);
    void frame(int t, int enter = 30)
    {
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const int p = y * W + x;
                const bool object = t >= enter && x >= 4 && x < 9 && y >= 3 && y < 8;
                const int noise = ((x * 7 + y * 13 + t * 5) % 5) - 2;
                for (int c = 0; c < 3; ++c)
                    bgr[p * 3 + c] = static_cast<std::uint8_t>((object ? 220 : 60 + 10 * c) + noise);
                const bool hole = x == 0 && y < 4;
                mm[p] = hole ? 0 : static_cast<std::uint16_t>(object ? 1250 : 2500);
                metres[p] = hole ? std::numeric_limits<float>::quiet_NaN() : (object ? 1.25f : 2.5f);
            }
    }
    ImageView colour() const { return ImageView::bgr8(bgr.data(), W, H); }
    ImageView depth16() const { return ImageView::depth16(mm.data(), W, H); }
    ImageView depth32() const { return ImageView::depth32f(metres.data(), W, H); }
};

int count(const Plane<std::uint8_t>& m, std::uint8_t v)
{
    int n = 0;
    for (std::uint8_t x : m.data) n += x == v;
    return n;
}

Params no_shadows()
{
    Params p;
    p.colour.detectShadows = false;
    return p;
}

template <class S>
std::string error_of(S&& f)
{
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "no exception";
}

}  // namespace

TEST_CASE_TEMPLATE("colour + depth: the block is foreground in both and fused", P,
                   Policy<Mixtures<3>, ColourBgr8, Depth16>, Policy<Mixtures<5>, ColourBgr8, Depth16>)
{
    Segmenter<P, ScalarBackend> seg(W, H, no_shadows());
    Scene s;
    for (int t = 0; t < 30; ++t) {
        s.frame(t);
        seg.apply(s.colour(), s.depth16());
    }
    CHECK(count(seg.result().fused_mask, 255) == 0);
    s.frame(30);
    const Result& r = seg.apply(s.colour(), s.depth16());
    CHECK(count(r.colour_mask, 255) == 25);
    CHECK(count(r.depth_mask, 255) == 25);
    CHECK(count(r.fused_mask, 255) == 25);
    CHECK(r.fused_mask.at(5, 4) == 255);
    CHECK(r.depth_margin.at(0, 0) == RGBDGMM_MARGIN_NO_READING);
    CHECK(r.depth_margin.at(5, 4) > 1.0f);
    CHECK(r.colour_margin.at(12, 10) < 1.0f);
    CHECK(seg.state().colour.modes == P::modes);
}

TEST_CASE("float metres and 16-bit millimetres give the same depth model")
{
    using P16 = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    using P32 = Policy<Mixtures<3>, ColourBgr8, DepthMetres32>;
    Segmenter<P16, ScalarBackend> a(W, H);
    Segmenter<P32, ScalarBackend> b(W, H);
    Scene s;
    for (int t = 0; t < 40; ++t) {
        s.frame(t);
        a.apply(s.colour(), s.depth16());
        b.apply(s.colour(), s.depth32());
        REQUIRE(a.result().depth_mask.data == b.result().depth_mask.data);
        REQUIRE(a.result().fused_mask.data == b.result().fused_mask.data);
    }
    CHECK(a.state() == b.state());
}

TEST_CASE("a pixel with no depth reading keeps its depth model, is not depth foreground, and fuses as colour")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    Params per_pixel = no_shadows();
    per_pixel.spatialWindow = 1;  // the fusion of one pixel, which the spatial stage would vote away
    Segmenter<P, ScalarBackend> seg(W, H, per_pixel);
    Scene s;
    for (int t = 0; t < 30; ++t) {
        s.frame(t);
        seg.apply(s.colour(), s.depth16());
    }
    const State before = seg.state();
    // Pixel (0,0) has never had a reading: no modes. Now paint it as colour foreground.
    CHECK(before.depth.modes_used[0] == 0);
    s.frame(30);
    for (int c = 0; c < 3; ++c) s.bgr[c] = 255;
    const Result& r = seg.apply(s.colour(), s.depth16());
    const State after = seg.state();
    CHECK(after.depth.modes_used[0] == 0);
    CHECK(after.depth.weight[0] == 0.0f);
    CHECK(r.depth_mask.at(0, 0) == 0);
    CHECK(r.colour_mask.at(0, 0) == 255);
    CHECK(r.fused_mask.at(0, 0) == 255);
}

TEST_CASE("colour-only and depth-only policies")
{
    Scene s;
    Segmenter<Policy<Mixtures<5>, ColourBgr8, NoDepth>, ScalarBackend> colour(W, H, no_shadows());
    Segmenter<Policy<Mixtures<5>, NoColour, Depth16>, ScalarBackend> depth(W, H);
    for (int t = 0; t <= 30; ++t) {
        s.frame(t);
        colour.apply(s.colour());
        depth.apply(s.depth16());
    }
    CHECK(count(colour.result().fused_mask, 255) == 25);
    CHECK(colour.result().fused_mask.data == colour.result().colour_mask.data);
    CHECK(colour.result().depth_mask.empty());
    CHECK(count(depth.result().fused_mask, 255) == 25);
    CHECK(depth.result().colour_mask.empty());
    CHECK(depth.state().colour.empty());
    CHECK(depth.state().fusion_counter.empty());
}

TEST_CASE("augmented B,G,R,D: one 4-channel mixture, depth as a 4th channel")
{
    using P = Policy<Mixtures<5>, AugmentedBgrd, Depth16>;
    Segmenter<P, ScalarBackend> seg(W, H, no_shadows());
    Scene s;
    for (int t = 0; t < 30; ++t) {
        s.frame(t);
        seg.apply(s.colour(), s.depth16());
    }
    const State st = seg.state();
    CHECK(st.colour.channels == 4);
    CHECK(st.depth.empty());
    // The 4th channel's mean is the scaled depth: 2500 mm * 255 / 8000.
    const int p = 5 * W + 12;
    CHECK(st.colour.mean[static_cast<std::size_t>(rgbdgmm_mean_index(0, 3, 4, p, W * H))] == doctest::Approx(2500.0 * 255.0 / 8000.0));
    // A hole gives 0 in the 4th channel.
    CHECK(st.colour.mean[static_cast<std::size_t>(rgbdgmm_mean_index(0, 3, 4, 0, W * H))] == 0.0f);
    s.frame(30);
    CHECK(count(seg.apply(s.colour(), s.depth16()).fused_mask, 255) == 25);
}

TEST_CASE("background images reproduce a learned still scene")
{
    using P = Policy<Mixtures<5>, ColourBgr8, Depth16>;
    Segmenter<P, ScalarBackend> seg(W, H);
    std::vector<std::uint8_t> bgr(W * H * 3);
    std::vector<std::uint16_t> mm(W * H);
    for (int p = 0; p < W * H; ++p) {
        bgr[p * 3] = static_cast<std::uint8_t>(p % 251);
        bgr[p * 3 + 1] = 17;
        bgr[p * 3 + 2] = 250;
        mm[p] = static_cast<std::uint16_t>(p == 3 ? 0 : 1000 + p);
    }
    for (int t = 0; t < 10; ++t) seg.apply(ImageView::bgr8(bgr.data(), W, H), ImageView::depth16(mm.data(), W, H));
    CHECK(seg.background_colour().data == bgr);
    CHECK(seg.background_depth().data == mm);  // 0 where never seen
}

TEST_CASE("state: copy, restore, save and load give identical continuations")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    Segmenter<P, ScalarBackend> a(W, H), b(W, H);
    Scene s;
    for (int t = 0; t < 20; ++t) {
        s.frame(t, 15);
        a.apply(s.colour(), s.depth16());
    }
    const std::string path = "test_segmenter_state.bin";
    save_state(a.state(), path);
    const State loaded = load_state(path);
    std::remove(path.c_str());
    CHECK(loaded == a.state());
    b.set_state(loaded);
    CHECK(b.frames_seen() == 20);
    for (int t = 20; t < 40; ++t) {
        s.frame(t, 15);
        a.apply(s.colour(), s.depth16());
        b.apply(s.colour(), s.depth16());
        REQUIRE(a.result().fused_mask.data == b.result().fused_mask.data);
    }
    CHECK(a.state() == b.state());
    a.reset();
    CHECK(a.frames_seen() == 0);
    CHECK(a.state() == State::for_policy<P>(W, H, W, H));
}

// The README's words: "0 = classify only: the mixtures are not updated; the
// frame is still counted, as MOG2 does".
TEST_CASE("learning rate 0 classifies only: the mixtures keep their bytes, the frame is counted; 1 restarts")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    Segmenter<P, ScalarBackend> seg(W, H);
    Scene s;
    for (int t = 0; t < 20; ++t) {
        s.frame(t, 10);
        seg.apply(s.colour(), s.depth16());
    }
    const State before = seg.state();
    s.frame(40);
    seg.apply(s.colour(), s.depth16(), 0.0);
    State after = seg.state();
    CHECK(after.colour == before.colour);
    CHECK(after.depth == before.depth);
    for (const auto* m : {&before.colour, &before.depth}) {
        const MixtureState& a = m == &before.colour ? after.colour : after.depth;
        CHECK(std::memcmp(a.weight.data(), m->weight.data(), m->weight.size() * sizeof(float)) == 0);
        CHECK(std::memcmp(a.variance.data(), m->variance.data(), m->variance.size() * sizeof(float)) == 0);
        CHECK(std::memcmp(a.mean.data(), m->mean.data(), m->mean.size() * sizeof(float)) == 0);
        CHECK(a.modes_used == m->modes_used);
    }
    CHECK(after.frames_seen == before.frames_seen + 1);
    CHECK(seg.frames_seen() == 21);
    seg.apply(s.colour(), s.depth16(), 1.0);
    CHECK(seg.frames_seen() == 1);
    Segmenter<P, ScalarBackend> fresh(W, H);
    fresh.apply(s.colour(), s.depth16());
    CHECK(seg.state() == fresh.state());
}

TEST_CASE("bad input throws a message that says what was wrong and expected, and the model is untouched")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    Segmenter<P, ScalarBackend> seg(W, H);
    Scene s;
    s.frame(0);
    seg.apply(s.colour(), s.depth16());
    const State before = seg.state();
    std::vector<std::uint8_t> small(8 * 8 * 3);
    std::vector<std::uint8_t> wide(W * H * 4 + 1);

    CHECK(error_of([&] { seg.apply(ImageView{}, s.depth16()); }).find("colour frame: null data pointer") != std::string::npos);
    CHECK(error_of([&] { seg.apply(ImageView::bgr8(s.bgr.data(), 0, H), s.depth16()); }).find("empty") != std::string::npos);
    CHECK(error_of([&] { seg.apply(ImageView::bgr8(small.data(), 8, 8), s.depth16()); })
              .find("got 8x8; expected 8-bit BGR (3 channels), 16x12") != std::string::npos);
    CHECK(error_of([&] { seg.apply(s.colour(), s.depth32()); }).find("depth frame: got 32-bit float depth") != std::string::npos);
    CHECK(error_of([&] { seg.apply(s.depth16(), s.depth16()); }).find("colour frame: got 16-bit") != std::string::npos);
    CHECK(error_of([&] { seg.apply(ImageView::bgr8(s.bgr.data(), W, H, W * 3 - 1), s.depth16()); })
              .find("row stride 47 bytes is shorter than a row (48 bytes)") != std::string::npos);
    CHECK(error_of([&] { seg.apply(s.colour(), ImageView::depth16(s.mm.data(), W, H, W * 2 + 1)); })
              .find("not aligned") != std::string::npos);
    CHECK(error_of([&] { seg.apply(s.colour(), s.depth16(), 1.5); }).find("learningRate") != std::string::npos);
    CHECK(error_of([&] { seg.apply(s.colour(), s.depth16(), std::nan("")); }).find("learningRate") != std::string::npos);
    // A padded stride is fine.
    for (int y = 0; y < H; ++y) std::memcpy(&wide[static_cast<std::size_t>(y) * W * 4], &s.bgr[static_cast<std::size_t>(y) * W * 3], W * 3);
    Segmenter<P, ScalarBackend> copy(W, H);
    copy.set_state(before);
    copy.apply(ImageView::bgr8(wide.data(), W, H, W * 4), s.depth16());
    CHECK(seg.state() == before);
    CHECK(seg.frames_seen() == 1);
    seg.apply(s.colour(), s.depth16());
    CHECK(seg.state() == copy.state());
}

TEST_CASE("bad parameters and states are refused with the parameter's name")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    Params p;
    p.colour.varMin = 0.0;
    CHECK(error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); }).find("colour.varMin") != std::string::npos);
    p = Params{};
    p.depth.varInit = 1.0;
    CHECK(error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); }).find("depth.varInit") != std::string::npos);
    p = Params{};
    p.colour.backgroundRatio = 1.5;
    CHECK(error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); }).find("backgroundRatio") != std::string::npos);
    p = Params{};
    p.colour.history = 0;
    CHECK(error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); }).find("history") != std::string::npos);
    p = Params{};
    p.colour.shadowValue = 255;
    CHECK(error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); }).find("shadowValue") != std::string::npos);
    p = Params{};
    p.depth.detectShadows = true;
    CHECK(error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); }).find("depth.detectShadows") != std::string::npos);
    CHECK(error_of([&] { Segmenter<P, ScalarBackend>(0, H); }).find("width = 0") != std::string::npos);

    Segmenter<P, ScalarBackend> seg(W, H);
    p = Params{};
    p.colour.varThreshold = -1.0;
    CHECK(error_of([&] { seg.set_params(p); }).find("colour.varThreshold") != std::string::npos);
    CHECK(seg.params().colour.varThreshold == 16.0);
    CHECK(error_of([&] { seg.set_state(State::for_policy<P>(W + 1, H, W + 1, H)); }).find("does not match") !=
          std::string::npos);
    CHECK(error_of([&] { seg.set_state(State::for_policy<Policy<Mixtures<5>, ColourBgr8, Depth16>>(W, H, W, H)); })
              .find("does not match") != std::string::npos);
}

TEST_CASE("load_state refuses files that are not states")
{
    const std::string path = "test_segmenter_not_a_state.bin";
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        std::fputs("hello, world", f);
        std::fclose(f);
    }
    CHECK_THROWS_WITH_AS(load_state(path), doctest::Contains("not an rgbdgmm state file"), std::runtime_error);
    std::remove(path.c_str());
    CHECK_THROWS_WITH_AS(load_state("does-not-exist.bin"), doctest::Contains("cannot open"), std::runtime_error);
}

TEST_CASE("varMin <= varInit <= varMax broken: the message names both ends and the constraint")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    Params p;
    p.colour.varMin = 100.0;  // above varMax 75: it is varMin that is wrong here, not varMax
    std::string e = error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); });
    CHECK(e.find("colour.varMin = 100 is above colour.varMax = 75") != std::string::npos);
    CHECK(e.find("expected colour.varMin <= colour.varInit <= colour.varMax") != std::string::npos);
    p = Params{};
    p.colour.varMin = 20.0;  // above varInit 15
    e = error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); });
    CHECK(e.find("colour.varMin = 20 is above colour.varInit = 15") != std::string::npos);
    p = Params{};
    p.depth.varMax = 100.0;  // below varInit 400
    e = error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); });
    CHECK(e.find("depth.varInit = 400 is above depth.varMax = 100") != std::string::npos);
    p = Params{};
    p.colour.varMax = -1.0;  // out of range on its own: named alone, as before
    e = error_of([&] { Segmenter<P, ScalarBackend>(W, H, p); });
    CHECK(e.find("parameter colour.varMax = -1; expected a value in (0, 1e+12]") != std::string::npos);
}

TEST_CASE("save_state and load_state: an empty path is refused as such")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    Segmenter<P, ScalarBackend> seg(W, H);
    Scene s;
    s.frame(0);
    seg.apply(s.colour(), s.depth16());
    CHECK_THROWS_WITH_AS(save_state(seg.state(), ""), doctest::Contains("save_state: an empty path; expected a file name"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(load_state(""), doctest::Contains("load_state: an empty path; expected a file name"),
                         std::invalid_argument);
    std::FILE* partial = std::fopen(".partial", "rb");
    CHECK(partial == nullptr);  // nothing written on the way
    if (partial) std::fclose(partial);
}

TEST_CASE("float metres below 1 mm (a denormal, say) are no reading, like 0 and NaN")
{
    float mm = -1.0f;
    for (float tiny : {1e-42f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(), 1e-20f,
                       0.0009f, -0.0f}) {
        INFO("metres " << tiny);
        CHECK(DepthMetres32::to_mm(tiny, &mm) == 0);
        CHECK(mm == 0.0f);
    }
    CHECK(DepthMetres32::to_mm(0.001f, &mm) == 1);  // 1 mm, Depth16's smallest reading
    CHECK(mm == 1.0f);
    CHECK(DepthMetres32::to_mm(2.5f, &mm) == 1);
    CHECK(mm == 2500.0f);

    // In a segmenter they learn and classify as Depth16's 0: one pixel always,
    // another from frame 20 on, after it had readings.
    using P16 = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    using P32 = Policy<Mixtures<3>, ColourBgr8, DepthMetres32>;
    Segmenter<P16, ScalarBackend> a(W, H);
    Segmenter<P32, ScalarBackend> b(W, H);
    Scene s;
    const int always = 5 * W + 12, later = 9 * W + 2;
    for (int t = 0; t < 40; ++t) {
        s.frame(t);
        s.mm[always] = 0;
        s.metres[always] = t % 2 ? 1e-42f : 0.0004f;
        if (t >= 20) {
            s.mm[later] = 0;
            s.metres[later] = std::numeric_limits<float>::denorm_min();
        }
        a.apply(s.colour(), s.depth16());
        b.apply(s.colour(), s.depth32());
        REQUIRE(a.result().depth_mask.data == b.result().depth_mask.data);
        REQUIRE(a.result().fused_mask.data == b.result().fused_mask.data);
        REQUIRE(a.result().depth_margin.data == b.result().depth_margin.data);
    }
    CHECK(b.state().depth.modes_used[always] == 0);
    CHECK(b.state() == a.state());
}
