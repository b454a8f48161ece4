// Depth-to-colour registration: geometry with answers known independently
// of the code under test (hand-computed pixels, a plane's predictable shift),
// occlusion resolved identically whatever the processing order, dropped
// samples, the identity mapping, crack fill, the distortion round trip, the
// passes on any cut into row bands (what a frame costs: bench_backends'
// host_registration rows).
#include <doctest/doctest.h>

#include <rgbdgmm/calibration.hpp>
#include <rgbdgmm/kernel/registration.h>
#include <rgbdgmm/registration.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace {

using rgbdgmm::Calibration;
using rgbdgmm::Intrinsics;
using rgbdgmm::Registration;
using rgbdgmm::RegistrationOptions;

Intrinsics pinhole(int w, int h, double f, double cx, double cy)
{
    Intrinsics in;
    in.width = w;
    in.height = h;
    in.fx = in.fy = f;
    in.cx = cx;
    in.cy = cy;
    return in;
}

Calibration make(const Intrinsics& d, const Intrinsics& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& t_m)
{
    Calibration k;
    k.depth = d;
    k.colour = c;
    k.rotation = R;
    k.translation = t_m;
    return k;
}

RegistrationOptions no_fill()
{
    RegistrationOptions o;
    o.fill_cracks = false;
    return o;
}

// Inputs in the depth grid. Labels and margins differ from pixel to pixel so
// that a test can tell which depth pixel supplied an output.
struct Frame {
    int w, h;
    std::vector<float> depth;
    std::vector<std::uint8_t> label;
    std::vector<float> margin;
    Frame(int w_, int h_) : w(w_), h(h_), depth(std::size_t(w_) * h_, 0.0f), label(depth.size()), margin(depth.size())
    {
        for (std::size_t i = 0; i < depth.size(); ++i) {
            label[i] = std::uint8_t(i % 2 ? 255 : 0);
            margin[i] = static_cast<float>(i);  // identifies the source pixel
        }
    }
    float& at(int x, int y) { return depth[std::size_t(y) * w + x]; }
};

struct Out {
    std::vector<float> depth;
    std::vector<std::uint8_t> label;
    std::vector<float> margin;
    explicit Out(std::size_t n = 0) : depth(n), label(n), margin(n) {}
};

Out run(Registration& r, const Frame& f)
{
    Out o(r.colour_pixels());
    r.run(f.depth.data(), f.label.data(), f.margin.data(), o.depth.data(), o.label.data(), o.margin.data());
    return o;
}

// The passes of kernel/registration.h driven the way a parallel backend
// would (atomic minima, separate scatter and claim), visiting pixels in the
// given orders.
Out run_kernels(const Registration& r, const Frame& f, const std::vector<int>& depth_order,
                const std::vector<int>& colour_order, bool fill)
{
    const rgbdgmm_reg_params p = r.params();
    const std::size_t nd = r.depth_pixels(), nc = r.colour_pixels();
    std::vector<rgbdgmm_u32> target(nd), zbits(nd), zkey(nc, RGBDGMM_REG_NONE), winner(nc, RGBDGMM_REG_NONE);
    for (int i : depth_order) {
        rgbdgmm_reg_sample(&p, i, r.dir_x().data(), r.dir_y().data(), r.dir_z().data(), f.depth.data(), target.data(),
                           zbits.data());
        rgbdgmm_reg_lower(i, target.data(), zbits.data(), zkey.data());
    }
    for (int i : depth_order) rgbdgmm_reg_claim(i, target.data(), zbits.data(), zkey.data(), winner.data());
    Out o(nc);
    for (int j : colour_order)
        rgbdgmm_reg_resolve(&p, j % p.colour_width, j / p.colour_width, fill ? 1 : 0, zkey.data(), winner.data(),
                            f.label.data(), f.margin.data(), o.depth.data(), o.label.data(), o.margin.data());
    return o;
}

// Band boundaries for `rows` rows: 0, then `bands` - 1 random cuts (repeats
// make empty bands), then rows.
std::vector<int> random_cuts(int rows, int bands, unsigned seed)
{
    std::mt19937 g(seed);
    std::uniform_int_distribution<int> row(0, rows);
    std::vector<int> cuts{0, rows};
    for (int b = 1; b < bands; ++b) cuts.push_back(row(g));
    std::sort(cuts.begin(), cuts.end());
    return cuts;
}

std::vector<int> every_row(int rows)
{
    std::vector<int> cuts(std::size_t(rows) + 1);
    std::iota(cuts.begin(), cuts.end(), 0);
    return cuts;
}

// The passes as a threaded backend runs them: each pass on the bands between
// the cuts (depth rows for the projection, colour rows for the rest), the
// bands last to first, one pass after the other. depth_only: register_depth's
// passes, whose result is in Out::depth alone.
Out run_bands(const Registration& r, const Frame& f, const std::vector<int>& depth_cuts,
              const std::vector<int>& colour_cuts, bool depth_only, rgbdgmm::RegistrationPasses& p)
{
    p.prepare(r);
    for (std::size_t b = depth_cuts.size() - 1; b-- > 0;)
        p.project_rows(r, f.depth.data(), depth_cuts[b], depth_cuts[b + 1]);
    for (std::size_t b = colour_cuts.size() - 1; b-- > 0;)
        p.nearest_rows(r, colour_cuts[b], colour_cuts[b + 1], !depth_only);
    Out o(r.colour_pixels());
    for (std::size_t b = colour_cuts.size() - 1; b-- > 0;) {
        if (depth_only)
            p.resolve_depth_rows(r, o.depth.data(), colour_cuts[b], colour_cuts[b + 1]);
        else
            p.resolve_rows(r, f.label.data(), f.margin.data(), o.depth.data(), o.label.data(), o.margin.data(),
                           colour_cuts[b], colour_cuts[b + 1]);
    }
    return o;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b)
{
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool same_bytes(const Out& a, const Out& b)
{
    return same_bytes(a.depth, b.depth) && same_bytes(a.label, b.label) && same_bytes(a.margin, b.margin);
}

std::vector<int> iota(std::size_t n)
{
    std::vector<int> v(n);
    std::iota(v.begin(), v.end(), 0);
    return v;
}

std::vector<int> reversed(std::size_t n)
{
    std::vector<int> v = iota(n);
    std::reverse(v.begin(), v.end());
    return v;
}

std::vector<int> shuffled(std::size_t n, unsigned seed)
{
    std::vector<int> v = iota(n);
    std::mt19937 g(seed);
    std::shuffle(v.begin(), v.end(), g);
    return v;
}

// A room seen by a Kinect: back wall at ~3.5 m (slightly tilted), floor in
// the lower third, a person-sized box at 1.8 m and a table edge at 1.2 m,
// +-1 % noise, and about 6 % of pixels without a reading (sensor holes and
// the IR shadow left of the near objects).
Frame room(int w, int h, unsigned seed)
{
    Frame f(w, h);
    std::mt19937 g(seed);
    std::uniform_real_distribution<float> noise(-0.01f, 0.01f), coin(0.0f, 1.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float z = 3500.0f + 0.6f * static_cast<float>(x - w / 2);
            if (y > 2 * h / 3) z = std::min(z, 3500.0f * static_cast<float>(h / 3) / static_cast<float>(y - h / 2));
            if (x > w / 3 && x < w / 3 + w / 6 && y > h / 6) z = 1800.0f;
            if (x > 2 * w / 3 && y > h / 2 && y < h / 2 + h / 10) z = 1200.0f;
            bool hole = coin(g) < 0.04f || (x > w / 3 - 12 && x <= w / 3 && y > h / 6);
            f.at(x, y) = hole ? 0.0f : z * (1.0f + noise(g));
        }
    return f;
}

}  // namespace

TEST_CASE("a fronto-parallel plane under a pure x translation shifts by fx*tx/Z")
{
    // f = 500 px, tx = 50 mm, Z = 2500 mm: shift = 500 * 50 / 2500 = 10 px.
    const Intrinsics cam = pinhole(640, 480, 500.0, 319.5, 239.5);
    Registration r(make(cam, cam, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.05, 0.0, 0.0)), no_fill());
    Frame f(640, 480);
    for (int y = 50; y < 200; ++y)
        for (int x = 100; x < 300; ++x) f.at(x, y) = 2500.0f;
    const Out o = run(r, f);
    int filled = 0;
    for (int v = 0; v < 480; ++v)
        for (int u = 0; u < 640; ++u) {
            const std::size_t j = std::size_t(v) * 640 + u;
            const bool inside = u >= 110 && u < 310 && v >= 50 && v < 200;
            if (inside) {
                const std::size_t i = std::size_t(v) * 640 + (u - 10);
                REQUIRE(o.depth[j] == 2500.0f);
                REQUIRE(o.label[j] == f.label[i]);
                REQUIRE(o.margin[j] == f.margin[i]);
                ++filled;
            } else {
                REQUIRE(o.depth[j] == 0.0f);
                REQUIRE(o.label[j] == 0);
                REQUIRE(o.margin[j] == RGBDGMM_MARGIN_NO_READING);
            }
        }
    CHECK(filled == 200 * 150);

    // Crack fill has nothing to bridge on a full rectangle.
    Registration rf(r.calibration());
    CHECK(same_bytes(run(rf, f), o));

    // A plane twice as far shifts half as much: 5 px.
    for (float& z : f.depth) z = z > 0.0f ? 5000.0f : 0.0f;
    const Out o2 = run(r, f);
    CHECK(o2.depth[std::size_t(100) * 640 + 105] == 5000.0f);
    CHECK(o2.depth[std::size_t(100) * 640 + 104] == 0.0f);
    CHECK(o2.depth[std::size_t(100) * 640 + 304] == 5000.0f);
    CHECK(o2.depth[std::size_t(100) * 640 + 305] == 0.0f);
}

TEST_CASE("single points land on hand-computed pixels")
{
    // Depth camera f = 500, c = (320, 240); colour camera f = 600, c = (310, 250).
    const Intrinsics d = pinhole(640, 480, 500.0, 320.0, 240.0);
    const Intrinsics c = pinhole(640, 480, 600.0, 310.0, 250.0);
    const Eigen::Vector3d t(0.025, -0.010, 0.005);  // 25, -10, 5 mm

    auto only = [](int x, int y, float z) {
        Frame f(640, 480);
        f.at(x, y) = z;
        return f;
    };
    auto where = [](const Out& o) {
        std::vector<int> hits;
        for (std::size_t j = 0; j < o.depth.size(); ++j)
            if (o.depth[j] != 0.0f) hits.push_back(int(j));
        return hits;
    };

    SUBCASE("R = I")
    {
        Registration r(make(d, c, Eigen::Matrix3d::Identity(), t), no_fill());
        // Depth pixel (400, 300), z = 2000: ray (0.16, 0.12), P = (320, 240, 2000) mm,
        // in the colour camera (345, 230, 2005): u = 600*345/2005 + 310 = 413.24,
        // v = 600*230/2005 + 250 = 318.83 -> pixel (413, 319), depth 2005.
        const Frame f = only(400, 300, 2000.0f);
        const Out o = run(r, f);
        const std::vector<int> hits = where(o);
        REQUIRE(hits.size() == 1);
        CHECK(hits[0] == 319 * 640 + 413);
        CHECK(o.depth[hits[0]] == 2005.0f);
        CHECK(o.margin[hits[0]] == f.margin[300 * 640 + 400]);
        CHECK(o.label[hits[0]] == f.label[300 * 640 + 400]);

        // Depth pixel (0, 0), z = 1000: ray (-0.64, -0.48), P = (-640, -480, 1000),
        // colour (-615, -490, 1005): u = 600*-615/1005 + 310 = -57.2 -> outside.
        CHECK(where(run(r, only(0, 0, 1000.0f))).empty());

        // Depth pixel (639, 0), z = 1000: P = (638, -480, 1000), colour (663, -490, 1005):
        // u = 600*663/1005 + 310 = 705.8 -> outside.
        CHECK(where(run(r, only(639, 0, 1000.0f))).empty());
    }

    SUBCASE("R = 90 degrees about the optical axis")
    {
        Eigen::Matrix3d R;
        R << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // (x, y, z) -> (-y, x, z)
        Registration r(make(d, c, R, t), no_fill());
        // P = (320, 240, 2000) -> (-240, 320, 2000) + t = (-215, 310, 2005):
        // u = 600*-215/2005 + 310 = 245.66, v = 600*310/2005 + 250 = 342.77 -> (246, 343).
        const std::vector<int> hits = where(run(r, only(400, 300, 2000.0f)));
        REQUIRE(hits.size() == 1);
        CHECK(hits[0] == 343 * 640 + 246);
    }

    SUBCASE("behind the colour camera")
    {
        // t_z = -3 m: a point 2 m in front of the depth camera is 1 m behind the colour one.
        Registration r(make(d, c, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, -3.0)), no_fill());
        CHECK(where(run(r, only(320, 240, 2000.0f))).empty());
    }

    SUBCASE("with the Kinect's distortion, against a double-precision projection")
    {
        const Calibration k = rgbdgmm::kinect_v1_calibration();
        Registration r(k, no_fill());
        const int pts[][2] = {{320, 240}, {10, 10}, {600, 50}, {100, 400}, {500, 470}};
        for (const auto& pt : pts) {
            const Eigen::Vector2d n = rgbdgmm::undistort(k.depth, Eigen::Vector2d(pt[0], pt[1]), 50);
            const Eigen::Vector3d P = Eigen::Vector3d(n.x(), n.y(), 1.0) * 1.5;  // 1.5 m
            const Eigen::Vector3d Q = k.rotation * P + k.translation;
            const Eigen::Vector2d uv = rgbdgmm::distort(k.colour, Eigen::Vector2d(Q.x() / Q.z(), Q.y() / Q.z()));
            const std::vector<int> hits = where(run(r, only(pt[0], pt[1], 1500.0f)));
            const bool in = uv.x() >= -0.5 && uv.x() < 639.5 && uv.y() >= -0.5 && uv.y() < 479.5;
            INFO("depth pixel " << pt[0] << "," << pt[1] << " -> " << uv.x() << "," << uv.y());
            if (!in) {
                CHECK(hits.empty());
                continue;
            }
            REQUIRE(hits.size() == 1);
            // The float kernel agrees with the double projection to the pixel
            // (none of these points lies within 1e-3 px of a pixel boundary).
            CHECK(hits[0] % 640 == int(std::floor(uv.x() + 0.5)));
            CHECK(hits[0] / 640 == int(std::floor(uv.y() + 0.5)));
        }
    }
}

TEST_CASE("the nearest sample wins, whatever the processing order")
{
    // A wall at 3 m and a box at 1 m in front of it; the colour camera 50 mm
    // to the right, f = 500: the box shifts by 25 px, the wall by 8.33 px, so
    // wall samples land on colour pixels the box also covers.
    const Intrinsics cam = pinhole(320, 240, 500.0, 159.5, 119.5);
    Registration r(make(cam, cam, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.05, 0.0, 0.0)), no_fill());
    Frame f(320, 240);
    for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x) f.at(x, y) = (x >= 100 && x < 160 && y >= 80 && y < 160) ? 1000.0f : 3000.0f;
    const Out o = run(r, f);
    // Every colour pixel the box reaches shows the box: u = x + 25.
    for (int y = 80; y < 160; ++y)
        for (int u = 125; u < 185; ++u) {
            const std::size_t j = std::size_t(y) * 320 + u;
            REQUIRE(o.depth[j] == 1000.0f);
            REQUIRE(o.margin[j] == f.margin[std::size_t(y) * 320 + (u - 25)]);
        }
    // Right of the box the wall reappears; left of it, the wall the box hid
    // from the colour camera... and the occlusion shadow to its left: wall
    // pixels x in [100, 160) would land at x + 8.33, but the box covers them
    // in depth, so colour columns [109, 125) get no sample at all.
    for (int y = 80; y < 160; ++y) {
        for (int u = 110; u < 125; ++u) REQUIRE(o.depth[std::size_t(y) * 320 + u] == 0.0f);
        REQUIRE(o.depth[std::size_t(y) * 320 + 190] == 3000.0f);
    }

    // The same bytes from the kernel passes in three different orders, with
    // and without crack fill.
    const std::size_t nd = r.depth_pixels(), nc = r.colour_pixels();
    const Out fwd = run_kernels(r, f, iota(nd), iota(nc), false);
    CHECK(same_bytes(fwd, o));
    CHECK(same_bytes(run_kernels(r, f, reversed(nd), reversed(nc), false), o));
    CHECK(same_bytes(run_kernels(r, f, shuffled(nd, 1), shuffled(nc, 2), false), o));

    Registration rf(r.calibration());
    const Out filled = run(rf, f);
    CHECK(same_bytes(run_kernels(rf, f, iota(nd), iota(nc), true), filled));
    CHECK(same_bytes(run_kernels(rf, f, reversed(nd), shuffled(nc, 3), true), filled));
    CHECK(same_bytes(run_kernels(rf, f, shuffled(nd, 4), reversed(nc), true), filled));
}

TEST_CASE("exact depth ties go to the smallest depth-pixel index, in every order")
{
    // The colour camera has half the depth camera's focal length and size:
    // each colour pixel receives a 2x2 block of depth samples of a plane, all
    // at exactly the same depth. The winner must be the block's first pixel.
    const Intrinsics d = pinhole(320, 240, 400.0, 159.5, 119.5);
    const Intrinsics c = pinhole(160, 120, 200.0, 79.5, 59.5);
    Registration r(make(d, c, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), no_fill());
    Frame f(320, 240);
    for (float& z : f.depth) z = 2000.0f;
    const Out o = run(r, f);
    const std::size_t nd = r.depth_pixels(), nc = r.colour_pixels();
    // Independent check: among the depth pixels landing on colour pixel j,
    // the smallest index supplies the margin.
    std::vector<float> expect(nc, RGBDGMM_MARGIN_NO_READING);
    for (std::size_t i = 0; i < nd; ++i) {
        float zc = 0.0f;
        const rgbdgmm_reg_params p = r.params();
        const int j = rgbdgmm_reg_project(&p, r.dir_x()[i], r.dir_y()[i], r.dir_z()[i], 2000.0f, &zc);
        if (j >= 0 && expect[j] < 0.0f) expect[j] = float(i);
    }
    CHECK(same_bytes(o.margin, expect));
    int multi = 0;  // confirm the test does exercise ties
    for (std::size_t j = 0; j < nc; ++j) multi += o.margin[j] >= 0.0f;
    CHECK(multi == int(nc));
    CHECK(same_bytes(run_kernels(r, f, reversed(nd), iota(nc), false), o));
    CHECK(same_bytes(run_kernels(r, f, shuffled(nd, 7), shuffled(nc, 8), false), o));
}

TEST_CASE("samples outside the colour image are dropped, without wrapping rows")
{
    // Shift 10 px to the right: depth columns 630..639 fall off the right edge;
    // colour columns 0..9 get nothing (and not the previous row's overflow).
    const Intrinsics cam = pinhole(640, 480, 500.0, 319.5, 239.5);
    Registration r(make(cam, cam, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.05, 0.0, 0.0)), no_fill());
    Frame f(640, 480);
    for (float& z : f.depth) z = 2500.0f;
    const Out o = run(r, f);
    int n = 0;
    for (int v = 0; v < 480; ++v)
        for (int u = 0; u < 640; ++u) {
            const bool has = o.depth[std::size_t(v) * 640 + u] != 0.0f;
            REQUIRE(has == (u >= 10));
            n += has;
        }
    CHECK(n == 630 * 480);
}

TEST_CASE("depth pixels without a reading send nothing")
{
    const Intrinsics cam = pinhole(64, 48, 50.0, 31.5, 23.5);
    for (bool shortcut : {false, true}) {
        RegistrationOptions opt;
        opt.identity_shortcut = shortcut;
        Registration r(make(cam, cam, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), opt);
        CHECK(r.is_identity() == shortcut);
        Frame f(64, 48);
        for (float& z : f.depth) z = 1000.0f;
        const float bad[] = {0.0f, -5.0f, std::numeric_limits<float>::quiet_NaN(),
                             std::numeric_limits<float>::infinity()};
        for (int k = 0; k < 4; ++k) f.at(10 + k, 10) = bad[k];
        for (auto& l : f.label) l = 255;
        const Out o = run(r, f);
        for (int k = 0; k < 4; ++k) {
            const std::size_t j = std::size_t(10) * 64 + 10 + k;
            CHECK(o.depth[j] == 0.0f);
            CHECK(o.label[j] == 0);
            CHECK(o.margin[j] == RGBDGMM_MARGIN_NO_READING);
        }
        CHECK(o.depth[std::size_t(10) * 64 + 14] == 1000.0f);
        CHECK(o.label[std::size_t(10) * 64 + 14] == 255);
    }
}

TEST_CASE("identity calibration is the identity mapping, with or without the shortcut")
{
    const Calibration id = rgbdgmm::identity_calibration(640, 480);
    RegistrationOptions general;
    general.identity_shortcut = false;
    Registration slow(id, general), fast(id);
    CHECK(fast.is_identity());
    CHECK_FALSE(slow.is_identity());
    Frame f = room(640, 480, 11);
    f.at(5, 5) = std::numeric_limits<float>::quiet_NaN();
    const Out a = run(slow, f), b = run(fast, f);
    CHECK(same_bytes(a, b));
    for (std::size_t i = 0; i < f.depth.size(); ++i) {
        const bool ok = f.depth[i] > 0.0f && std::isfinite(f.depth[i]);
        REQUIRE(a.depth[i] == (ok ? f.depth[i] : 0.0f));
        REQUIRE(a.label[i] == (ok ? f.label[i] : 0));
        REQUIRE(a.margin[i] == (ok ? f.margin[i] : RGBDGMM_MARGIN_NO_READING));
    }
    std::vector<float> da(slow.colour_pixels()), db(fast.colour_pixels());
    slow.register_depth(f.depth.data(), da.data());
    fast.register_depth(f.depth.data(), db.data());
    CHECK(same_bytes(da, db));
    CHECK(same_bytes(da, a.depth));
}

TEST_CASE("crack fill closes one-pixel cracks and only those")
{
    SUBCASE("magnification: colour f = 1.2 x depth f")
    {
        // Every ~6th colour row and column receives no sample; crack fill
        // must close them all inside the plane's image.
        const Intrinsics d = pinhole(320, 240, 250.0, 159.5, 119.5);
        const Intrinsics c = pinhole(320, 240, 300.0, 159.5, 119.5);
        const Calibration k = make(d, c, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
        Registration raw(k, no_fill()), filled(k);
        Frame f(320, 240);
        for (float& z : f.depth) z = 2000.0f;
        const Out a = run(raw, f), b = run(filled, f);
        int holes_before = 0, holes_after = 0, changed = 0;
        for (int v = 1; v < 239; ++v)
            for (int u = 1; u < 319; ++u) {
                const std::size_t j = std::size_t(v) * 320 + u;
                holes_before += a.depth[j] == 0.0f;
                holes_after += b.depth[j] == 0.0f;
                if (a.depth[j] != 0.0f) {
                    REQUIRE(b.margin[j] == a.margin[j]);  // samples are kept as they are
                } else if (b.depth[j] != 0.0f) {
                    ++changed;
                    REQUIRE(b.depth[j] == 2000.0f);
                    // The filled pixel carries some neighbour's sample whole.
                    bool from_neighbour = false;
                    for (int dv = -1; dv <= 1; ++dv)
                        for (int du = -1; du <= 1; ++du) {
                            const std::size_t n = std::size_t(v + dv) * 320 + (u + du);
                            from_neighbour |= a.margin[n] == b.margin[j] && a.label[n] == b.label[j];
                        }
                    REQUIRE(from_neighbour);
                }
            }
        CHECK(holes_before > 1000);
        CHECK(holes_after == 0);
        CHECK(changed == holes_before);
        // register_depth fills the same way.
        std::vector<float> dd(filled.colour_pixels());
        filled.register_depth(f.depth.data(), dd.data());
        CHECK(same_bytes(dd, b.depth));
    }

    SUBCASE("the kernel's choice on hand-made rows")
    {
        // A 5x3 colour image; only the middle row matters.
        const Intrinsics cam = pinhole(5, 3, 5.0, 2.0, 1.0);
        Registration r(make(cam, cam, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()));
        const rgbdgmm_reg_params p = r.params();  // tolerance 10 mm + 3 %
        const rgbdgmm_u32 N = RGBDGMM_REG_NONE;
        auto key = [](float z) { return rgbdgmm_reg_float_bits(z); };
        // The crack fill's choice for each pixel of the middle row, as the
        // winner (100 + x) it would take; N for none.
        auto fill_mid = [&](std::vector<rgbdgmm_u32> row) {
            std::vector<rgbdgmm_u32> zk(15, N), wn(15, N);
            for (int x = 0; x < 5; ++x) {
                zk[5 + x] = row[x];
                wn[5 + x] = row[x] == N ? N : rgbdgmm_u32(100 + x);
            }
            std::vector<rgbdgmm_u32> got;
            for (int x = 0; x < 5; ++x) {
                const int s = rgbdgmm_reg_crack_source(&p, x, 1, 1, zk.data());
                got.push_back(s < 0 ? N : wn[s]);
                CHECK(rgbdgmm_reg_crack_source(&p, x, 1, 0, zk.data()) == (row[x] == N ? -1 : 5 + x));
            }
            return got;
        };
        // A one-pixel crack in a surface: filled from the nearer side.
        CHECK(fill_mid({key(2000.0f), N, key(2010.0f), N, N}) == std::vector<rgbdgmm_u32>{100, 100, 102, N, N});
        CHECK(fill_mid({key(2010.0f), N, key(2000.0f), N, N}) == std::vector<rgbdgmm_u32>{100, 102, 102, N, N});
        // Equal depths: the left one.
        CHECK(fill_mid({key(2000.0f), N, key(2000.0f), N, N}) == std::vector<rgbdgmm_u32>{100, 100, 102, N, N});
        // A depth edge (occlusion) is not bridged: 1000 vs 3000 mm.
        CHECK(fill_mid({key(1000.0f), N, key(3000.0f), N, N}) == std::vector<rgbdgmm_u32>{100, N, 102, N, N});
        // A two-pixel gap stays open: the pass reads only the first pass's output.
        CHECK(fill_mid({key(2000.0f), N, N, key(2000.0f), N}) == std::vector<rgbdgmm_u32>{100, N, N, 103, N});
    }
}

TEST_CASE("distortion round trip")
{
    const Calibration k = rgbdgmm::kinect_v1_calibration();
    for (const Intrinsics* in : {&k.depth, &k.colour}) {
        double worst_px = 0.0, worst_n = 0.0;
        for (int y = 0; y < in->height; y += 7)
            for (int x = 0; x < in->width; x += 7) {
                const Eigen::Vector2d px(x, y);
                const Eigen::Vector2d n = rgbdgmm::undistort(*in, px);
                worst_px = std::max(worst_px, (rgbdgmm::distort(*in, n) - px).norm());
                const Eigen::Vector2d back = rgbdgmm::undistort(*in, rgbdgmm::distort(*in, n));
                worst_n = std::max(worst_n, (back - n).norm());
            }
        CHECK(worst_px < 1e-6);
        CHECK(worst_n < 1e-9);
    }
    // The kernel's float distortion agrees with the double one to ~1e-4 px.
    Registration r(k);
    const rgbdgmm_reg_params p = r.params();
    double worst = 0.0;
    for (int y = 0; y < 480; y += 16)
        for (int x = 0; x < 640; x += 16) {
            const Eigen::Vector2d n = rgbdgmm::undistort(k.colour, Eigen::Vector2d(x, y), 20);
            float xd, yd;
            rgbdgmm_reg_distort(&p, float(n.x()), float(n.y()), &xd, &yd);
            const double u = double(p.fx) * double(xd) + double(p.cx), v = double(p.fy) * double(yd) + double(p.cy);
            worst = std::max(worst, std::hypot(u - x, v - y));
        }
    CHECK(worst < 1e-3);
    // No distortion: undistort is the plain pinhole inverse.
    const Intrinsics plain = pinhole(640, 480, 500.0, 320.0, 240.0);
    CHECK(rgbdgmm::undistort(plain, Eigen::Vector2d(420.0, 140.0)).isApprox(Eigen::Vector2d(0.2, -0.2)));
}

TEST_CASE("the rounding to a pixel")
{
    CHECK(rgbdgmm_reg_round_pixel(0.0f, 10) == 0);
    CHECK(rgbdgmm_reg_round_pixel(-0.5f, 10) == 0);
    CHECK(rgbdgmm_reg_round_pixel(-0.51f, 10) == -1);
    CHECK(rgbdgmm_reg_round_pixel(0.49f, 10) == 0);
    CHECK(rgbdgmm_reg_round_pixel(0.5f, 10) == 1);
    CHECK(rgbdgmm_reg_round_pixel(9.49f, 10) == 9);
    CHECK(rgbdgmm_reg_round_pixel(9.5f, 10) == -1);
    CHECK(rgbdgmm_reg_round_pixel(std::numeric_limits<float>::quiet_NaN(), 10) == -1);
    CHECK(rgbdgmm_reg_round_pixel(std::numeric_limits<float>::infinity(), 10) == -1);
    CHECK(rgbdgmm_reg_round_pixel(-std::numeric_limits<float>::infinity(), 10) == -1);
}

TEST_CASE("Kinect v1 default: a room registers")
{
    const Calibration k = rgbdgmm::kinect_v1_calibration();
    Registration r(k);
    const Frame f = room(640, 480, 5);
    Out o = run(r, f);
    int valid_in = 0, valid_out = 0;
    for (float z : f.depth) valid_in += z > 0.0f;
    for (float z : o.depth) valid_out += z > 0.0f;
    // Most of the depth image lands in the colour image (the cameras overlap
    // almost entirely).
    CHECK(valid_out > valid_in * 8 / 10);
    CHECK(valid_out <= int(r.colour_pixels()));
    // The kernel passes agree with the reference on a real calibration too.
    CHECK(same_bytes(run_kernels(r, f, shuffled(r.depth_pixels(), 9), iota(r.colour_pixels()), true), o));

    // What a frame costs is bench/'s: bench_backends' host_registration/run
    // and host_registration/register_depth rows (640x480, Kinect v1, crack
    // fill on, one thread).
}

TEST_CASE("the passes on any cut into bands give the reference's bytes")
{
    // The Kinect's mapping (rows bend and overlap, so a depth row reaches
    // several colour bands) and a 2x magnification (every colour row gets
    // samples from several depth rows, cracks to fill), crack fill on and off.
    const Intrinsics d = pinhole(160, 120, 100.0, 79.5, 59.5);
    const Intrinsics c = pinhole(320, 240, 200.0, 159.5, 119.5);
    const Calibration magnified = make(d, c, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.03, 0.01, 0.0));
    for (const Calibration& k : {rgbdgmm::kinect_v1_calibration(), magnified})
        for (bool fill : {true, false}) {
            RegistrationOptions o;
            o.fill_cracks = fill;
            Registration r(k, o);
            const Frame f = room(k.depth.width, k.depth.height, 21);
            const Out whole = run(r, f);
            std::vector<float> whole_depth(r.colour_pixels());
            r.register_depth(f.depth.data(), whole_depth.data());
            const int dh = r.depth_height(), ch = r.colour_height();
            const std::vector<std::vector<int>> depth_cuts{{0, dh}, every_row(dh), random_cuts(dh, 7, 1),
                                                           random_cuts(dh, 40, 2)};
            const std::vector<std::vector<int>> colour_cuts{{0, ch}, random_cuts(ch, 3, 3), every_row(ch),
                                                            random_cuts(ch, 40, 4)};
            rgbdgmm::RegistrationPasses p;
            for (std::size_t a = 0; a < depth_cuts.size(); ++a) {
                INFO("calibration " << k.colour.width << "x" << k.colour.height << ", fill " << fill << ", cuts " << a);
                const Out banded = run_bands(r, f, depth_cuts[a], colour_cuts[a], false, p);
                CHECK(same_bytes(banded, whole));
                const std::size_t nc = r.colour_pixels();
                CHECK(std::memcmp(p.zkey(), r.zkey(), nc * sizeof(rgbdgmm_u32)) == 0);
                CHECK(same_bytes(run_bands(r, f, depth_cuts[a], colour_cuts[a], true, p).depth, whole_depth));
            }
        }

    // Rows outside the grid, and planes never sized, are refused.
    const Registration r(magnified);
    const Frame f(160, 120);
    rgbdgmm::RegistrationPasses unprepared;
    CHECK_THROWS_AS(unprepared.project_rows(r, f.depth.data(), 0, 1), std::invalid_argument);
    rgbdgmm::RegistrationPasses p;
    p.prepare(r);
    CHECK_THROWS_AS(p.project_rows(r, f.depth.data(), 0, 121), std::invalid_argument);
    CHECK_THROWS_AS(p.nearest_rows(r, 5, 4, true), std::invalid_argument);
    CHECK_THROWS_AS(p.nearest_rows(r, -1, 4, true), std::invalid_argument);
    Out o(r.colour_pixels());
    CHECK_THROWS_AS(p.resolve_depth_rows(r, o.depth.data(), 0, 241), std::invalid_argument);
    CHECK_NOTHROW(p.resolve_depth_rows(r, o.depth.data(), 0, 240));
}

TEST_CASE("16-bit depth uses depth_unit_mm, and bad input is refused")
{
    const Intrinsics cam = pinhole(64, 48, 50.0, 31.5, 23.5);
    Calibration k = make(cam, cam, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.01, 0.0, 0.0));
    k.depth_unit_mm = 0.5;  // e.g. a sensor reporting half-millimetres
    Registration r(k, no_fill());
    std::vector<std::uint16_t> raw(r.depth_pixels(), 4000);  // 2000 mm
    raw[5] = 0;
    std::vector<float> mm(r.depth_pixels());
    for (std::size_t i = 0; i < raw.size(); ++i) mm[i] = float(raw[i]) * 0.5f;
    std::vector<float> a(r.colour_pixels()), b(r.colour_pixels());
    r.register_depth(raw.data(), a.data());
    r.register_depth(mm.data(), b.data());
    CHECK(same_bytes(a, b));
    // Shift 50 * 10 / 2000 = 0.25 px: every sample stays in its column.
    CHECK(a[10] == 2000.0f);
    CHECK(a[5] == 0.0f);
    CHECK(r.register_depth(mm) == b);
    CHECK_THROWS_AS(r.register_depth(std::vector<float>(3)), std::invalid_argument);

    Calibration bad = k;
    bad.colour.fx = -1.0;
    CHECK_THROWS_AS(Registration{bad}, std::invalid_argument);
    RegistrationOptions o;
    o.crack_rel = -0.1;
    CHECK_THROWS_AS(Registration(k, o), std::invalid_argument);
}
