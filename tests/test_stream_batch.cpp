// StreamBatch: N cameras in one engine equal, byte for byte and every frame,
// N Segmenters of the reference backend (every Result plane, margins
// included, and the whole state), on every backend (the reference's own
// batch included), for rules with and without a frame context.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "backend_cases.hpp"
#include "rgbdgmm/fusion_rule.hpp"

using namespace xcheck;

namespace {

/// Whether a batch's mask view holds the bytes of a reference plane.
bool same_mask(const ImageView& got, const Plane<std::uint8_t>& want)
{
    return got.width == want.width && got.height == want.height &&
           std::memcmp(got.data, want.data.data(), want.data.size()) == 0;
}

/// Stream s's rows [s * h, (s + 1) * h) of one stacked plane (an empty plane
/// stays empty).
template <class T>
Plane<T> stream_rows(const Plane<T>& stacked, int s, int h)
{
    if (stacked.empty()) return Plane<T>();
    Plane<T> one(stacked.width, h, stacked.channels);
    const std::size_t n = one.data.size();
    std::memcpy(one.data.data(), stacked.data.data() + n * static_cast<std::size_t>(s), n * sizeof(T));
    return one;
}

/// Stream s's Result out of the batch's stacked one: every plane Result has
/// (masks, margins, colour evidence, the registered planes), so that
/// compare_result compares them all.
Result stream_result(const Result& stacked, int s, int h)
{
    Result one;
    std::apply([&](auto&... to) {
        std::apply([&](const auto&... from) { ((to = stream_rows(from, s, h)), ...); },
                   xcheck::detail::members_of(stacked));
    }, xcheck::detail::members_of(one));
    return one;
}

/// Stream 0's colour from frame 40 on: the top 40 % of its rows lit 1.5
/// times brighter, which colour alone claims while depth sees nothing move -
/// a share of its depth readings well above the chroma rule's relight share,
/// but far below it over the whole stacked grid. A batch that shared one
/// frame context between its streams would fuse this stream (or the others)
/// otherwise.
class Relit {
public:
    ImageView colour(const ImageView& v, int n)
    {
        if (n < 40 || v.format != ColourBgr8::format) return v;
        const std::size_t row = static_cast<std::size_t>(v.width) * 3;
        bytes_.resize(row * static_cast<std::size_t>(v.height));
        for (int y = 0; y < v.height; ++y) {
            const std::uint8_t* from = v.row<std::uint8_t>(y);
            std::uint8_t* to = bytes_.data() + row * static_cast<std::size_t>(y);
            for (std::size_t i = 0; i < row; ++i)
                to[i] = y < v.height * 2 / 5 ? static_cast<std::uint8_t>(std::min(255, from[i] * 3 / 2)) : from[i];
        }
        return ImageView::bgr8(bytes_.data(), v.width, v.height);
    }

private:
    std::vector<std::uint8_t> bytes_;
};

/// Runs `frames` frames of `streams` scenes (each its own seed, stream 0
/// Relit) through a batch of Case's backend and one reference Segmenter per
/// scene; the first difference, or nothing.
template <class Case, class P>
std::string batch_difference(int streams, int w, int h, int frames)
{
    Relit relit;
    std::vector<std::unique_ptr<Scene>> scenes;
    std::vector<std::unique_ptr<Segmenter<P, Reference>>> refs;
    for (int s = 0; s < streams; ++s) {
        scenes.push_back(std::make_unique<Scene>(w, h, 1000u + 17u * static_cast<std::uint32_t>(s)));
        refs.push_back(std::make_unique<Segmenter<P, Reference>>(w, h));
    }
    StreamBatch<P, typename Case::backend> batch(streams, w, h, Params{}, Case::options());
    std::vector<ImageView> colour(static_cast<std::size_t>(streams)), depth(colour.size());
    for (int n = 0; n < frames; ++n) {
        const double lr = schedule_rate(n);
        for (int s = 0; s < streams; ++s) {
            // Streams start at different frames of their scenes, so their
            // frame contexts differ.
            scenes[static_cast<std::size_t>(s)]->render(n + 40 * s);
            FrameInputs in = scenes[static_cast<std::size_t>(s)]->template inputs<P>();
            if (s == 0) in.colour = relit.colour(in.colour, n);
            colour[static_cast<std::size_t>(s)] = in.colour;
            depth[static_cast<std::size_t>(s)] = in.depth;
            if constexpr (P::has_colour && P::has_depth)
                refs[static_cast<std::size_t>(s)]->apply(in.colour, in.depth, lr);
            else
                refs[static_cast<std::size_t>(s)]->apply(P::has_colour ? in.colour : in.depth, lr);
        }
        if constexpr (P::has_colour && P::has_depth)
            batch.apply(colour, depth, lr);
        else
            batch.apply(P::has_colour ? colour : depth, lr);
        for (int s = 0; s < streams; ++s) {
            const Segmenter<P, Reference>& ref = *refs[static_cast<std::size_t>(s)];
            // Every plane of the result (masks, margins, colour evidence) and
            // the whole state, frames_seen and policy included, every frame;
            // the mask views the batch hands out too.
            std::string report;
            compare_result(ref.result(), stream_result(batch.stacked_result(), s, h), report);
            bool same = same_mask(batch.fused_mask(s), ref.result().fused_mask);
            if constexpr (P::has_colour) same = same && same_mask(batch.colour_mask(s), ref.result().colour_mask);
            if constexpr (P::depth_mixture) same = same && same_mask(batch.depth_mask(s), ref.result().depth_mask);
            if (!same) report += "mask views differ\n";
            compare_state(ref.state(), batch.state(s), report);
            if (!report.empty())
                return Case::name() + " " + policy_name<P>() + " batch of " + std::to_string(streams) + " " +
                       std::to_string(w) + "x" + std::to_string(h) + " stream " + std::to_string(s) + " frame " +
                       std::to_string(n) + " differs from its own reference segmenter:\n" + report;
        }
    }
    return {};
}

/// A rule that shows the frame context itself: foreground everywhere while
/// colour alone claims more than a tenth of the depth readings.
struct ContextShown {
    static constexpr const char* name = "context_shown";
    static constexpr int counter_limit = 0;
    static constexpr bool uses_frame_context = true;
    static constexpr float share = 0.1f;
    RGBDGMM_FUSION_RULE((share),
        state->output = in->colour_only_share > share;
        return state->output;
    )
};

}  // namespace

TEST_CASE_TEMPLATE_DEFINE("a batch of streams equals one reference segmenter per stream", Case, batch_id)
{
    auto check = [](auto tag, int streams, int w, int h, int frames) {
        using P = typename decltype(tag)::type;
        const std::string difference = batch_difference<Case, P>(streams, w, h, frames);
        CHECK_MESSAGE(difference.empty(), difference);
    };
    // Each stream's frame context, then the default rule (which reads it) and list1 (which does not).
    check(type_tag<Policy<Mixtures<3>, ColourBgr8, Depth16, ContextShown>>{}, 4, 37, 19, 70);
    check(type_tag<Policy<Mixtures<5>, ColourBgr8, Depth16>>{}, 3, 37, 19, 90);
    check(type_tag<Policy<Mixtures<3>, ColourBgr8, DepthMetres32, Hysteresis<3>>>{}, 4, 32, 6, 90);
    check(type_tag<Policy<Mixtures<3>, AugmentedBgrd, Depth16>>{}, 2, 16, 7, 60);
    check(type_tag<Policy<Mixtures<5>, Gray8, NoDepth>>{}, 3, 9, 5, 60);
    check(type_tag<Policy<Mixtures<3>, NoColour, Depth16>>{}, 3, 9, 5, 60);
    check(type_tag<Policy<Mixtures<5>, ColourBgr8, Depth16>>{}, 1, 33, 9, 40);
}

TEST_CASE_TEMPLATE_APPLY(batch_id, EveryBackend);

TEST_CASE("a batch refuses bad frames naming the stream, and keeps every model")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    Scene a(12, 8, 1u), b(12, 8, 2u), wrong(13, 8, 3u);
    StreamBatch<P, ScalarBackend> batch(2, 12, 8);
    a.render(0);
    b.render(0);
    batch.apply({a.colour(), b.colour()}, {a.depth16(), b.depth16()});
    const State before0 = batch.state(0), before1 = batch.state(1);
    wrong.render(1);
    CHECK_THROWS_WITH_AS(batch.apply({a.colour(), wrong.colour()}, {a.depth16(), b.depth16()}),
                         doctest::Contains("colour (stream 1) frame: got 13x8; expected"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(batch.apply({a.colour(), b.colour()}, {a.depth16(), ImageView{}}),
                         doctest::Contains("depth (stream 1) frame: null data pointer"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(batch.apply({a.colour()}, {a.depth16()}),
                         doctest::Contains("1 frames; expected one per stream, 2"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(batch.apply({a.colour(), b.colour()}, {a.depth16(), b.depth16()}, 2.0),
                         doctest::Contains("learningRate"), std::invalid_argument);
    CHECK(batch.frames_seen() == 1);
    CHECK(batch.state(0) == before0);
    CHECK(batch.state(1) == before1);
    CHECK_THROWS_WITH_AS(batch.fused_mask(2), doctest::Contains("stream 2; expected 0 to 1"), std::invalid_argument);
    using Batch = StreamBatch<P, ScalarBackend>;
    CHECK_THROWS_WITH_AS(Batch(0, 12, 8), doctest::Contains("streams = 0; expected >= 1"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(Batch(1 << 20, 4096, 4096), doctest::Contains("too large"), std::invalid_argument);
}

TEST_CASE("a stream's model moves between a batch and a segmenter of its own, the others kept")
{
    using P = Policy<Mixtures<5>, ColourBgr8, Depth16>;
    const int w = 20, h = 10;
    Scene s0(w, h, 5u), s1(w, h, 6u), s2(w, h, 7u);
    StreamBatch<P, ScalarBackend> batch(3, w, h);
    Segmenter<P, ScalarBackend> alone(w, h), ref1(w, h);
    auto step = [&](int n) {
        s0.render(n);
        s1.render(n + 50);
        s2.render(n + 90);
        batch.apply({s0.colour(), s1.colour(), s2.colour()}, {s0.depth16(), s1.depth16(), s2.depth16()});
        alone.apply(s2.colour(), s2.depth16());  // learns stream 2's frames on its own
        ref1.apply(s1.colour(), s1.depth16());
    };
    for (int n = 0; n < 30; ++n) step(n);
    // Stream 0 takes the model learned alone on stream 2's frames: from then
    // on stream 0 sees stream 2's frames too and must equal `alone`.
    batch.set_state(0, alone.state());
    for (int n = 30; n < 60; ++n) {
        s1.render(n + 50);
        s2.render(n + 90);
        batch.apply({s2.colour(), s1.colour(), s2.colour()}, {s2.depth16(), s1.depth16(), s2.depth16()});
        alone.apply(s2.colour(), s2.depth16());
        ref1.apply(s1.colour(), s1.depth16());
    }
    std::string report;
    CHECK_MESSAGE(compare_state(alone.state(), batch.state(0), report), report);
    CHECK_MESSAGE(compare_state(ref1.state(), batch.state(1), report), report);
    CHECK_MESSAGE(compare_state(alone.state(), batch.state(2), report), report);
    CHECK(same_mask(batch.fused_mask(0), alone.result().fused_mask));
    // A model that has seen another number of frames would break the common clock.
    Segmenter<P, ScalarBackend> younger(w, h);
    younger.apply(s0.colour(), s0.depth16());
    CHECK_THROWS_WITH_AS(batch.set_state(1, younger.state()), doctest::Contains("the streams advance together"),
                         std::invalid_argument);
    Segmenter<P, ScalarBackend> other_size(w + 1, h);
    CHECK_THROWS_WITH_AS(batch.set_state(1, other_size.state()), doctest::Contains("does not match one stream"),
                         std::invalid_argument);
}

TEST_CASE("set_states rebuilds a batch with other streams, each carrying its model")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    const int w = 18, h = 9;
    Scene s0(w, h, 11u), s1(w, h, 12u), s2(w, h, 13u);
    StreamBatch<P, ScalarBackend> three(3, w, h);
    Segmenter<P, ScalarBackend> ref0(w, h), ref2(w, h);
    for (int n = 0; n < 25; ++n) {
        s0.render(n);
        s1.render(n + 40);
        s2.render(n + 80);
        three.apply({s0.colour(), s1.colour(), s2.colour()}, {s0.depth16(), s1.depth16(), s2.depth16()});
        ref0.apply(s0.colour(), s0.depth16());
        ref2.apply(s2.colour(), s2.depth16());
    }
    // Stream 1 leaves: streams 0 and 2 go on in a batch of two, from the models of the three.
    StreamBatch<P, ScalarBackend> two(2, w, h);
    two.set_states({three.state(0), three.state(2)});
    CHECK(two.frames_seen() == 25);
    for (int n = 25; n < 50; ++n) {
        s0.render(n);
        s2.render(n + 80);
        two.apply({s0.colour(), s2.colour()}, {s0.depth16(), s2.depth16()});
        ref0.apply(s0.colour(), s0.depth16());
        ref2.apply(s2.colour(), s2.depth16());
        REQUIRE(same_mask(two.fused_mask(0), ref0.result().fused_mask));
        REQUIRE(same_mask(two.fused_mask(1), ref2.result().fused_mask));
    }
    std::string report;
    CHECK_MESSAGE(compare_state(ref0.state(), two.state(0), report), report);
    CHECK_MESSAGE(compare_state(ref2.state(), two.state(1), report), report);

    // Refused, the batch untouched: a count other than one per stream, another
    // clock, another shape.
    Segmenter<P, ScalarBackend> younger(w, h), other_size(w + 1, h);
    CHECK_THROWS_WITH_AS(two.set_states({ref0.state()}), doctest::Contains("1 states; expected one per stream, 2"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(two.set_states({ref0.state(), younger.state()}),
                         doctest::Contains("stream 1 has seen 0 frames, stream 0 50"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(two.set_states({other_size.state(), ref2.state()}),
                         doctest::Contains("stream 0: the state's shape"), std::invalid_argument);
    CHECK_MESSAGE(compare_state(ref0.state(), two.state(0), report), report);
}
