// The front end with a calibration: depth frames from their own camera,
// registered into the colour frame in both orders, against geometry worked
// out by hand.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "rgbdgmm/rgbdgmm.hpp"

using namespace rgbdgmm;

namespace {

constexpr int W = 40, H = 30;
constexpr double kFocal = 40.0;

// Two identical pinhole cameras 10 cm apart along x: a point at depth Z mm
// moves fx * 100 / Z pixels to the right, 1 px for the wall at 4 m and 4 px
// for the box at 1 m.
Calibration side_by_side()
{
    Calibration c;
    for (Intrinsics* in : {&c.depth, &c.colour}) {
        in->width = W;
        in->height = H;
        in->fx = in->fy = kFocal;
        in->cx = (W - 1) / 2.0;
        in->cy = (H - 1) / 2.0;
    }
    c.translation = Eigen::Vector3d(0.1, 0.0, 0.0);
    return c;
}

bool in_box(int x, int y, int x0) { return x >= x0 && x < x0 + 10 && y >= 10 && y < 20; }

// Frame t: the wall; from frame 30 on, a box at 1 m, seen by the depth camera
// at x in [10, 20) and so by the colour camera at x in [14, 24).
void frame(int t, std::vector<std::uint8_t>& bgr, std::vector<std::uint16_t>& mm)
{
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int p = y * W + x;
            const int grain = (x * 3 + y * 5 + t) % 3;
            const bool colour_box = t >= 30 && in_box(x, y, 14);
            for (int c = 0; c < 3; ++c) bgr[3 * p + c] = static_cast<std::uint8_t>(colour_box ? 230 : 50 + 20 * c + grain);
            mm[p] = static_cast<std::uint16_t>(t >= 30 && in_box(x, y, 10) ? 1000 : 4000);
        }
}

using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;

Params quiet()
{
    Params p;
    p.colour.detectShadows = false;
    return p;
}

}  // namespace

TEST_CASE("registering the depth foreground: the box lands 4 px right, the wall 1 px, occlusion leaves a gap")
{
    RegistrationOptions exact;
    exact.fill_cracks = false;  // the gaps below are the geometry's own
    Segmenter<P, ScalarBackend> seg(side_by_side(), quiet(), RegistrationOrder::foreground, exact);
    REQUIRE(seg.registration() != nullptr);
    std::vector<std::uint8_t> bgr(W * H * 3);
    std::vector<std::uint16_t> mm(W * H);
    for (int t = 0; t <= 30; ++t) {
        frame(t, bgr, mm);
        seg.apply(ImageView::bgr8(bgr.data(), W, H), ImageView::depth16(mm.data(), W, H));
    }
    const Result& r = seg.result();
    REQUIRE(r.registered_depth_mask.width == W);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            CAPTURE(x);
            CAPTURE(y);
            // depth mask in the depth grid: the box where the depth camera sees it
            CHECK((r.depth_mask.at(x, y) == 255) == in_box(x, y, 10));
            // in the colour grid: shifted by 4 px
            CHECK((r.depth_mask_in_colour_frame().at(x, y) == 255) == in_box(x, y, 14));
            // no sample: column 0 (the wall moved right) and the box's occlusion shadow x in [11, 14)
            const bool gap = x == 0 || (y >= 10 && y < 20 && x >= 11 && x < 14);
            CHECK((r.registered_depth_margin.at(x, y) == RGBDGMM_MARGIN_NO_READING) == gap);
            CHECK(r.registered_depth_mm.at(x, y) == doctest::Approx(gap ? 0.0 : (in_box(x, y, 14) ? 1000.0 : 4000.0)));
            // colour and registered depth agree on the box: fused foreground exactly there
            CHECK((r.fused_mask.at(x, y) == 255) == in_box(x, y, 14));
        }
}

TEST_CASE("registering raw depth: one grid, and the same fused answer on this scene")
{
    Segmenter<P, ScalarBackend> seg(side_by_side(), quiet(), RegistrationOrder::raw_depth);
    std::vector<std::uint8_t> bgr(W * H * 3);
    std::vector<std::uint16_t> mm(W * H);
    for (int t = 0; t <= 30; ++t) {
        frame(t, bgr, mm);
        seg.apply(ImageView::bgr8(bgr.data(), W, H), ImageView::depth16(mm.data(), W, H));
    }
    const Result& r = seg.result();
    CHECK(r.registered_depth_mask.empty());
    CHECK(seg.state().depth.width == W);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            CAPTURE(x);
            CAPTURE(y);
            CHECK((r.depth_mask.at(x, y) == 255) == in_box(x, y, 14));
            CHECK((r.fused_mask.at(x, y) == 255) == in_box(x, y, 14));
        }
}

TEST_CASE("an identity calibration is the plain one-grid segmenter")
{
    Segmenter<P, ScalarBackend> calibrated(identity_calibration(W, H), quiet());
    Segmenter<P, ScalarBackend> plain(W, H, quiet());
    CHECK(calibrated.registration() == nullptr);
    std::vector<std::uint8_t> bgr(W * H * 3);
    std::vector<std::uint16_t> mm(W * H);
    for (int t = 0; t <= 31; ++t) {
        frame(t, bgr, mm);
        calibrated.apply(ImageView::bgr8(bgr.data(), W, H), ImageView::depth16(mm.data(), W, H));
        plain.apply(ImageView::bgr8(bgr.data(), W, H), ImageView::depth16(mm.data(), W, H));
        REQUIRE(calibrated.result().fused_mask.data == plain.result().fused_mask.data);
    }
    CHECK(calibrated.state() == plain.state());
}

TEST_CASE("calibrated segmenters check the depth camera's frame size and what can be registered")
{
    Calibration c = side_by_side();
    c.depth.width = 32;
    c.depth.height = 24;
    Segmenter<P, ScalarBackend> seg(c, quiet());
    CHECK(seg.depth_width() == 32);
    CHECK(seg.state().depth.width == 32);
    std::vector<std::uint8_t> bgr(W * H * 3);
    std::vector<std::uint16_t> mm(W * H, 2000);
    CHECK_THROWS_WITH_AS(seg.apply(ImageView::bgr8(bgr.data(), W, H), ImageView::depth16(mm.data(), W, H)),
                         doctest::Contains("depth frame: got 40x30; expected 16-bit depth in millimetres (1 channel), 32x24"),
                         std::invalid_argument);
    seg.apply(ImageView::bgr8(bgr.data(), W, H), ImageView::depth16(mm.data(), 32, 24));
    CHECK(seg.frames_seen() == 1);
    using Augmented = Policy<Mixtures<3>, AugmentedBgrd, Depth16>;
    CHECK_THROWS_WITH_AS((Segmenter<Augmented, ScalarBackend>(c)), doctest::Contains("RegistrationOrder::raw_depth"),
                         std::invalid_argument);
    Segmenter<Augmented, ScalarBackend> augmented(c, Params{}, RegistrationOrder::raw_depth);
    augmented.apply(ImageView::bgr8(bgr.data(), W, H), ImageView::depth16(mm.data(), 32, 24));
    c.colour.fx = -1.0;
    CHECK_THROWS_AS((Segmenter<P, ScalarBackend>(c)), std::invalid_argument);
}
