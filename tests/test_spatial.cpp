// tests/test_spatial.cpp - the spatial-coherence stage (kernel/spatial.h):
// the box count against a direct count of every window (and the rule: keep
// foreground above an eighth of the window, make it above a half), bands cut at every
// row, the stream edges, k = 1, constant frames, and the stage through the
// front end (its defaults and its refusals), constant frames on every
// backend. The backends' byte equality with it on is in the cross-checks
// (backend_cases.hpp's adversarial frames, every window and rule).
#include <doctest/doctest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "cross_check.hpp"
#include "rgbdgmm/backends/all.hpp"

namespace {

using namespace rgbdgmm;

using Mask = std::vector<std::uint8_t>;

/// A mask of foreground, background and shadow pixels, with runs, so that
/// the windows see every count.
Mask random_mask(int width, int height, std::uint32_t seed, int foreground_percent)
{
    xcheck::XorShift32 rng{seed};
    Mask m(static_cast<std::size_t>(width) * height);
    for (std::uint8_t& v : m) {
        const std::uint32_t r = rng.next() % 100u;
        v = r < static_cast<std::uint32_t>(foreground_percent) ? 255 : r < 90u ? 0 : 127;
    }
    return m;
}

/// The vote counted window by window: what the box count must give.
Mask direct_vote(const Mask& src, int width, int top, int bottom, int r, int keep)
{
    Mask out = src;
    for (int y = top; y < bottom; ++y)
        for (int x = 0; x < width; ++x) {
            int count = 0;
            int area = 0;
            for (int yy = y - r; yy <= y + r; ++yy)
                for (int xx = x - r; xx <= x + r; ++xx) {
                    if (yy < top || yy >= bottom || xx < 0 || xx >= width) continue;
                    ++area;
                    count += src[static_cast<std::size_t>(yy) * width + xx] == 255;
                }
            const std::uint8_t centre = src[static_cast<std::size_t>(y) * width + x];
            std::uint8_t v = centre;
            if (centre == 255) v = count * 8 > keep * area ? 255 : 0;
            else if (count * 2 > area) v = 255;
            out[static_cast<std::size_t>(y) * width + x] = v;
        }
    return out;
}

/// The stage over rows [y0, y1) of the image [top, bottom), into `dst`.
void box_vote(const Mask& src, Mask& dst, int width, int top, int bottom, int y0, int y1, int r, int keep = 1)
{
    std::vector<std::uint16_t> column(static_cast<std::size_t>(width), 0xffff);  // scratch: any content
    rgbdgmm_spatial_rows(src.data(), dst.data(), width, top, bottom, y0, y1, r, keep, column.data());
}

}  // namespace

TEST_CASE("the spatial stage's box count equals a direct count of every window, at the image's edges too")
{
    const int sizes[][2] = {{1, 1}, {1, 9}, {9, 1}, {2, 3}, {13, 9}, {33, 17}, {16, 40}};
    std::uint32_t seed = 11u;
    for (const auto& size : sizes)
        for (int r = 0; r <= RGBDGMM_SPATIAL_MAX_WINDOW / 2; ++r)
            for (int percent : {0, 15, 30, 50, 70, 100})
                for (int keep : {1, 2, 4, 7}) {
                    const int w = size[0], h = size[1];
                    const Mask src = random_mask(w, h, ++seed, percent);
                    Mask got(src.size(), 1);
                    box_vote(src, got, w, 0, h, 0, h, r, keep);
                    INFO(w << "x" << h << " radius " << r << " keep " << keep << " foreground " << percent << "%");
                    CHECK(got == direct_vote(src, w, 0, h, r, keep));
                }
}

TEST_CASE("the spatial stage gives the same bytes for bands cut at every row")
{
    const int w = 23, h = 31;
    for (int r : {1, 2, 4, 7}) {
        const Mask src = random_mask(w, h, 99u + static_cast<std::uint32_t>(r), 50);
        Mask whole(src.size());
        box_vote(src, whole, w, 0, h, 0, h, r);
        for (int cut = 0; cut <= h; ++cut) {
            Mask banded(src.size(), 1);
            box_vote(src, banded, w, 0, h, 0, cut, r);
            box_vote(src, banded, w, 0, h, cut, h, r);
            INFO("radius " << r << ", bands [0, " << cut << ") and [" << cut << ", " << h << ")");
            CHECK(std::memcmp(banded.data(), whole.data(), whole.size()) == 0);
        }
        // Every row a band of its own.
        Mask rows(src.size(), 1);
        for (int y = 0; y < h; ++y) box_vote(src, rows, w, 0, h, y, y + 1, r);
        CHECK(rows == whole);
    }
}

TEST_CASE("the spatial stage's windows stop at a stream's rows")
{
    const int w = 17, h = 12;
    const Mask a = random_mask(w, h, 5u, 20);
    const Mask b = random_mask(w, h, 6u, 80);
    Mask stacked = a;
    stacked.insert(stacked.end(), b.begin(), b.end());
    Mask got(stacked.size());
    box_vote(stacked, got, w, 0, h, 0, h, 3);
    box_vote(stacked, got, w, h, 2 * h, h, 2 * h, 3);
    Mask alone_a(a.size()), alone_b(b.size());
    box_vote(a, alone_a, w, 0, h, 0, h, 3);
    box_vote(b, alone_b, w, 0, h, 0, h, 3);
    CHECK(std::memcmp(got.data(), alone_a.data(), alone_a.size()) == 0);
    CHECK(std::memcmp(got.data() + alone_a.size(), alone_b.data(), alone_b.size()) == 0);
}

TEST_CASE("a 1x1 window is no stage; constant frames stay as they are")
{
    const int w = 19, h = 14;
    const Mask src = random_mask(w, h, 7u, 50);
    Mask got(src.size());
    box_vote(src, got, w, 0, h, 0, h, 0);
    CHECK(got == src);
    for (int keep = 1; keep <= 7; ++keep) {
        box_vote(src, got, w, 0, h, 0, h, 0, keep);
        CHECK(got == src);
    }
    for (std::uint8_t value : {0, 255, 127})
        for (int keep : {1, 4, 7}) {
            const Mask flat(static_cast<std::size_t>(w) * h, value);
            for (int r : {1, 3, 7}) {
                Mask out(flat.size(), 1);
                box_vote(flat, out, w, 0, h, 0, h, r, keep);
                INFO("value " << int(value) << " radius " << r << " keep " << keep);
                CHECK(out == flat);
            }
        }
}

TEST_CASE("keep = 1: specks vanish, a pinhole closes; a corner and a one-pixel line stay, which a median erodes")
{
    const int w = 11, h = 11;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    auto at = [&](Mask& m, int x, int y) -> std::uint8_t& { return m[static_cast<std::size_t>(y) * w + x]; };
    Mask out(n);
    Mask speck(n, 0);
    at(speck, 5, 5) = at(speck, 6, 5) = at(speck, 5, 6) = 255;  // 3 of 25: not more than an eighth of 5x5
    box_vote(speck, out, w, 0, h, 0, h, 2);
    CHECK(out == Mask(n, 0));
    Mask pinhole(n, 255);
    at(pinhole, 5, 5) = 0;
    box_vote(pinhole, out, w, 0, h, 0, h, 1);
    CHECK(out == Mask(n, 255));
    Mask line(n, 0);
    for (int y = 0; y < h; ++y) at(line, 5, y) = 255;
    for (int r : {1, 2, 3}) {
        box_vote(line, out, w, 0, h, 0, h, r);
        INFO("radius " << r);
        CHECK(out == line);
    }
    Mask corner(n, 0);  // a square object, its corner at (5, 5)
    for (int y = 0; y <= 5; ++y)
        for (int x = 0; x <= 5; ++x) at(corner, x, y) = 255;
    box_vote(corner, out, w, 0, h, 0, h, 2);
    CHECK(out == corner);
    // keep = 4, the median: the line goes, and the corner loses its tip.
    box_vote(line, out, w, 0, h, 0, h, 2, 4);
    CHECK(out == Mask(n, 0));
    box_vote(corner, out, w, 0, h, 0, h, 2, 4);
    CHECK(at(out, 5, 5) == 0);
    CHECK(at(out, 4, 4) == 255);
}

namespace {
using RgbdPolicy = Policy<Mixtures<3>, ColourBgr8, Depth16, ChromaFusion>;
using ColourPolicy = Policy<Mixtures<3>, ColourBgr8, NoDepth>;

template <class P>
std::vector<Mask> run_masks(const Params& params, int frames = 12)
{
    const int w = 48, h = 36;
    xcheck::Scene scene(w, h, 4242u);
    xcheck::Runner<P, ScalarBackend> runner(w, h, {}, params);
    std::vector<Mask> masks;
    for (int n = 0; n < frames; ++n) {
        scene.render(n * 3);
        masks.push_back(runner.apply(scene.inputs<P>(), -1.0).fused_mask.data);
    }
    return masks;
}

Params with_window(int window)
{
    Params p;
    p.spatialWindow = window;
    return p;
}
}  // namespace

TEST_CASE("spatialWindow's default: the RGB-D window where colour and depth are fused, off for one mixture")
{
    CHECK(spatial_window(Params{}, true) == rgbd_spatial_window);
    CHECK(spatial_window(Params{}, false) == 1);
    CHECK(spatial_keep(Params{}, true) == rgbd_spatial_keep);
    CHECK(spatial_keep(Params{}, false) == median_spatial_keep);
    CHECK(run_masks<RgbdPolicy>(Params{}) == run_masks<RgbdPolicy>(with_window(rgbd_spatial_window)));
    CHECK(run_masks<ColourPolicy>(Params{}) == run_masks<ColourPolicy>(with_window(1)));
    // The stage changes something on this scene (else the two checks above prove nothing).
    CHECK(run_masks<RgbdPolicy>(with_window(1)) != run_masks<RgbdPolicy>(with_window(rgbd_spatial_window)));
    CHECK(run_masks<ColourPolicy>(with_window(1)) != run_masks<ColourPolicy>(with_window(5)));
}

TEST_CASE("the front end's spatial stage is the vote over the per-pixel answer of each frame")
{
    const std::vector<Mask> plain = run_masks<RgbdPolicy>(with_window(1));
    const std::vector<Mask> voted = run_masks<RgbdPolicy>(with_window(7));
    REQUIRE(plain.size() == voted.size());
    for (std::size_t n = 0; n < plain.size(); ++n) {
        INFO("frame " << n);
        CHECK(voted[n] == direct_vote(plain[n], 48, 0, 36, 3, rgbd_spatial_keep));
    }
}

TEST_CASE("spatialWindow other than 0 or an odd size up to 15 is refused, naming it")
{
    for (int bad : {-1, 2, 4, 16, 17, 1001}) {
        INFO("spatialWindow = " << bad);
        CHECK_THROWS_WITH_AS((Segmenter<RgbdPolicy, ScalarBackend>(8, 8, with_window(bad))),
                             doctest::Contains("spatialWindow"), std::invalid_argument);
    }
    for (int good : {0, 1, 3, 15}) CHECK_NOTHROW((Segmenter<RgbdPolicy, ScalarBackend>(8, 8, with_window(good))));
    for (int bad : {-1, 8, 100}) {
        Params p;
        p.spatialKeep = bad;
        INFO("spatialKeep = " << bad);
        CHECK_THROWS_WITH_AS((Segmenter<RgbdPolicy, ScalarBackend>(8, 8, p)), doctest::Contains("spatialKeep"),
                             std::invalid_argument);
    }
}

TEST_CASE("a colour policy with the stage switched on votes by the median rule unless told otherwise")
{
    const std::vector<Mask> plain = run_masks<ColourPolicy>(with_window(1));
    Params thin = with_window(5);
    thin.spatialKeep = 1;
    const std::vector<Mask> median = run_masks<ColourPolicy>(with_window(5));
    const std::vector<Mask> lenient = run_masks<ColourPolicy>(thin);
    for (std::size_t n = 0; n < plain.size(); ++n) {
        INFO("frame " << n);
        CHECK(median[n] == direct_vote(plain[n], 48, 0, 36, 2, median_spatial_keep));
        CHECK(lenient[n] == direct_vote(plain[n], 48, 0, 36, 2, 1));
    }
}

TEST_CASE("every backend: all-background and all-foreground frames stay so through every window and rule")
{
    const int w = 40, h = 30;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    const std::vector<std::uint8_t> dark(n * 3, 20), bright(n * 3, 235);
    const std::vector<std::uint16_t> far(n, 2000), near(n, 1000);
    const auto dark_view = ImageView::bgr8(dark.data(), w, h), bright_view = ImageView::bgr8(bright.data(), w, h);
    const auto far_view = ImageView::depth16(far.data(), w, h), near_view = ImageView::depth16(near.data(), w, h);
    for_each_backend<BuiltBackends>([&](auto tag) {
        using Backend = typename decltype(tag)::type;
        for (int window : {3, 5, 15})
            for (int keep : {1, 4, 7}) {
                CAPTURE(Backend::name);
                CAPTURE(window);
                CAPTURE(keep);
                Params p = with_window(window);
                p.spatialKeep = keep;
                Segmenter<ColourPolicy, Backend> colour(w, h, p);
                Segmenter<RgbdPolicy, Backend> rgbd(w, h, p);
                for (int f = 0; f < 10; ++f) {
                    const Mask& c = colour.apply(dark_view).fused_mask.data;
                    const Mask& d = rgbd.apply(dark_view, far_view).fused_mask.data;
                    if (f < 2) continue;  // the models' first frames
                    CHECK(c == Mask(n, 0));
                    CHECK(d == Mask(n, 0));
                }
                CHECK(colour.apply(bright_view).fused_mask.data == Mask(n, 255));
                CHECK(rgbd.apply(bright_view, near_view).fused_mask.data == Mask(n, 255));
            }
    });
}
