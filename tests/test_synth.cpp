// Tests of the synthetic RGB-D scene generator (rgbdgmm/synth).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rgbdgmm/synth/synth.hpp"

using namespace rgbdgmm::synth;

namespace {

SceneConfig small(const std::string& preset, int w, int h)
{
    SceneConfig c;
    c.preset = preset;
    c.width = w;
    c.height = h;
    return c;
}

/// A bare room with one foreground sphere hanging in front of the back wall.
SceneDescription sphere_scene(Vec3 centre, double radius, double back = 3.0)
{
    SceneDescription d;
    d.name = "sphere";
    d.default_frames = 4;
    const int wall = d.add_material(Material{});
    d.room.min = Vec3(-2.0, 0.0, -0.5);
    d.room.max = Vec3(2.0, 2.6, back);
    d.room.floor = d.room.ceiling = d.room.left = d.room.right = d.room.back = d.room.front = wall;
    d.rig.pitch = 0.0;
    Prop p;
    p.foreground = true;
    p.solid.shape = Shape::sphere;
    p.solid.a = centre;
    p.solid.radius = radius;
    p.solid.material = wall;
    d.props.push_back(p);
    Light l;
    l.position = Vec3(0.5, 2.4, 1.0);
    d.lights.push_back(l);
    return d;
}

/// Distance along a unit ray to a sphere, or -1 when it misses.
double ray_sphere(Vec3 o, Vec3 d, Vec3 c, double r, double& clearance)
{
    const Vec3 oc = c - o;
    const double along = dot(oc, d);
    const Vec3 closest = o + d * along;
    const double miss = length(closest - c);
    clearance = miss - r;
    if (along <= 0.0 || miss >= r) return -1.0;
    return along - std::sqrt(r * r - miss * miss);
}

}  // namespace

TEST_CASE("synth: presets are listed and unknown names are refused")
{
    const auto names = preset_names();
    CHECK(names.size() == 12);
    for (const char* n : {"ordinary", "challenging", "illumination", "colour_camouflage", "depth_camouflage",
                          "intermittent", "out_of_range", "shadows", "bootstrapping", "wall_panel",
                          "double_camouflage", "panel_light_switch"}) {
        bool found = false;
        for (const auto& s : names) found = found || s == n;
        CHECK_MESSAGE(found, n);
    }
    CHECK_THROWS_AS(make_preset("no_such_scene"), std::invalid_argument);
}

TEST_CASE("synth: render is a pure function of (config, frame), independent of threads")
{
    SceneConfig c = small("ordinary", 96, 72);
    c.threads = 1;
    const Scene a(c);
    c.threads = 3;
    const Scene b(c);
    const SyntheticFrame f1 = a.render(120);
    const SyntheticFrame f2 = b.render(120);
    (void)a.render(7);  // random access does not disturb later frames
    const SyntheticFrame f3 = a.render(120);
    CHECK(f1.bgr == f2.bgr);
    CHECK(f1.depth_mm == f2.depth_mm);
    CHECK(f1.ground_truth == f2.ground_truth);
    CHECK(f1.bgr == f3.bgr);
    CHECK(f1.depth_mm == f3.depth_mm);

    c.seed = 2;
    const Scene other(c);
    const SyntheticFrame g = other.render(120);
    CHECK(g.bgr != f1.bgr);
    CHECK(g.depth_mm != f1.depth_mm);
    CHECK(g.ground_truth == f1.ground_truth);  // the scene is the same, only sensor noise differs

    // Consecutive frames of a static scene differ by noise only.
    const SyntheticFrame h0 = a.render(10), h1 = a.render(11);
    CHECK(h0.bgr != h1.bgr);
}

TEST_CASE("synth: foreground label is exactly where the foreground is nearest; 170 band is one pixel")
{
    SceneConfig c = small("", 161, 119);
    const Vec3 centre(0.2, 1.1, 2.2);
    const double r = 0.35;
    const Scene s(c, sphere_scene(centre, r));
    const SyntheticFrame f = s.render(1);
    const Vec3 o = s.colour_camera_position();
    int fg = 0, checked = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            double clearance;
            const double t = ray_sphere(o, s.colour_ray(x, y), centre, r, clearance);
            if (std::fabs(clearance) < 1e-9) continue;  // grazing ray: either answer is right
            const bool expect = t > 0.0;
            const std::uint8_t lab = f.ground_truth[static_cast<std::size_t>(y * f.width + x)];
            ++checked;
            if (expect) {
                ++fg;
                CHECK(lab == label::foreground);
            } else {
                CHECK(lab != label::foreground);
            }
        }
    CHECK(fg > 500);
    CHECK(checked > f.width * f.height - 10);

    auto at = [&](int x, int y) { return f.ground_truth[static_cast<std::size_t>(y * f.width + x)]; };
    int band = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            bool next_to_fg = false;
            if (x > 0 && at(x - 1, y) == label::foreground) next_to_fg = true;
            if (x + 1 < f.width && at(x + 1, y) == label::foreground) next_to_fg = true;
            if (y > 0 && at(x, y - 1) == label::foreground) next_to_fg = true;
            if (y + 1 < f.height && at(x, y + 1) == label::foreground) next_to_fg = true;
            const std::uint8_t lab = at(x, y);
            if (lab == label::unknown) {
                ++band;
                CHECK(next_to_fg);
            }
            if (lab != label::foreground && next_to_fg) CHECK(lab == label::unknown);
            CHECK((lab == 0 || lab == 50 || lab == 85 || lab == 170 || lab == 255));
        }
    CHECK(band > 50);
    for (std::uint8_t v : f.roi) CHECK(v == 255);
}

TEST_CASE("synth: no depth reading out of range or in the projector's shadow")
{
    SceneConfig c = small("", 160, 120);
    // Back wall at 6 m (beyond range), a sphere near the camera (0.3-0.6 m)
    // and one in front of ... nothing: far wall readings must all be zero.
    {
        SceneDescription d = sphere_scene(Vec3(0.0, 1.25, 0.45), 0.12, 6.0);
        const Scene s(c, d);
        const SyntheticFrame f = s.render(0);
        int tested = 0;
        for (int y = 0; y < f.depth_height; ++y)
            for (int x = 0; x < f.depth_width; ++x) {
                const RayQuery q = s.trace_depth(0, x, y);
                REQUIRE(q.hit);
                const double z = s.ir_z(q.point);
                if (z < 0.5 || z > 4.5) {
                    ++tested;
                    CHECK(f.depth_mm[static_cast<std::size_t>(y * f.depth_width + x)] == 0);
                }
            }
        CHECK(tested > 1000);
    }
    // Projector shadow of a sphere on the back wall at 3 m.
    {
        const Vec3 centre(0.0, 1.25, 2.0);
        const double r = 0.25;
        const Scene s(c, sphere_scene(centre, r, 3.0));
        const SyntheticFrame f = s.render(0);
        const Vec3 proj = s.projector_position();
        int shadowed = 0, lit = 0, lit_valid = 0;
        for (int y = 0; y < f.depth_height; ++y)
            for (int x = 0; x < f.depth_width; ++x) {
                const RayQuery q = s.trace_depth(0, x, y);
                if (!q.hit || q.foreground || std::fabs(q.point.z - 3.0) > 1e-9) continue;  // back wall only
                const Vec3 to = q.point - proj;
                const double len = length(to);
                double clearance;
                const double t = ray_sphere(proj, to * (1.0 / len), centre, r, clearance);
                const std::uint16_t mm = f.depth_mm[static_cast<std::size_t>(y * f.depth_width + x)];
                if (t > 0.0 && t < len && clearance < -1e-3) {
                    ++shadowed;
                    CHECK(mm == 0);
                } else if (clearance > 0.02) {
                    ++lit;
                    if (mm != 0) ++lit_valid;
                }
            }
        CHECK(shadowed > 20);
        CHECK(lit_valid > lit * 9 / 10);
    }
}

TEST_CASE("synth: depth noise grows as z squared, with Kinect v1 magnitude")
{
    // A bare wall straight ahead at two distances; per-pixel spread over time.
    auto spread = [](double wall) {
        SceneDescription d = sphere_scene(Vec3(0.0, -5.0, 0.0), 0.01, wall);  // sphere out of sight
        d.props.clear();
        d.default_frames = 48;
        SceneConfig c = small("", 24, 18);
        const Scene s(c, d);
        const int n = s.frame_count();
        const std::size_t px = 24 * 18;
        std::vector<double> sum(px, 0.0), sum2(px, 0.0);
        std::vector<int> cnt(px, 0);
        for (int i = 0; i < n; ++i) {
            const SyntheticFrame f = s.render(i);
            for (std::size_t k = 0; k < px; ++k) {
                if (f.depth_mm[k] == 0) continue;
                const double v = f.depth_mm[k];
                sum[k] += v;
                sum2[k] += v * v;
                ++cnt[k];
            }
        }
        double var = 0.0;
        int used = 0;
        for (int y = 6; y < 12; ++y)
            for (int x = 8; x < 16; ++x) {
                const std::size_t k = static_cast<std::size_t>(y * 24 + x);
                if (cnt[k] < n - 2) continue;
                const double m = sum[k] / cnt[k];
                var += sum2[k] / cnt[k] - m * m;
                ++used;
            }
        REQUIRE(used > 20);
        return std::sqrt(var / used);
    };
    const double s1 = spread(1.5), s2 = spread(3.0);
    MESSAGE("sigma at 1.5 m: " << s1 << " mm, at 3 m: " << s2 << " mm");
    CHECK(s2 / s1 == doctest::Approx(4.0).epsilon(0.3));
    CHECK(s2 == doctest::Approx(1.6e-3 * 9.0 * 1000.0).epsilon(0.3));  // Khoshelham & Elberink
}

TEST_CASE("synth: registered output is in the colour camera's geometry")
{
    const Vec3 centre(0.1, 1.2, 1.8);
    const double r = 0.3;
    SceneConfig c = small("", 80, 60);
    const Scene raw(c, sphere_scene(centre, r));
    CHECK_FALSE(raw.calibration().is_identity());
    CHECK(raw.calibration().depth.width == 80);
    c.registered = true;
    const Scene reg(c, sphere_scene(centre, r));
    CHECK(reg.calibration().is_identity());
    const SyntheticFrame f = reg.render(0);
    CHECK(f.registered);
    CHECK(f.depth_width == f.width);
    CHECK(f.depth_height == f.height);
    int compared = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const std::size_t k = static_cast<std::size_t>(y * f.width + x);
            if (f.ground_truth[k] != label::foreground || f.depth_mm[k] == 0) continue;
            const RayQuery q = reg.trace_colour(0, x, y);
            REQUIRE(q.foreground);
            const double z = reg.colour_z(q.point) * 1000.0;
            CHECK(std::fabs(f.depth_mm[k] - z) < 25.0);  // about 5 sigma at 1.6 m
            ++compared;
        }
    CHECK(compared > 100);
}

TEST_CASE("synth: every preset renders, foreground appears where expected")
{
    for (const std::string& name : preset_names()) {
        CAPTURE(name);
        const Scene s(small(name, 64, 48));
        const SceneDescription& d = s.description();
        CHECK(s.frame_count() == d.default_frames);
        CHECK(s.frame_count() >= 150);
        auto fg_count = [&](const SyntheticFrame& f) {
            int n = 0;
            for (std::uint8_t v : f.ground_truth) n += v == label::foreground;
            return n;
        };
        if (name == "bootstrapping") {
            CHECK(d.warmup_frames == 0);
            CHECK(fg_count(s.render(0)) > 20);
        } else {
            CHECK(d.warmup_frames >= 50);
            for (int i = 0; i < d.warmup_frames; i += 6) CHECK(fg_count(s.render(i)) == 0);
        }
        int with_fg = 0;
        for (int i = d.warmup_frames; i < s.frame_count(); i += 10) with_fg += fg_count(s.render(i)) > 0;
        CHECK(with_fg >= 5);
        const SyntheticFrame last = s.render(s.frame_count() - 1);
        CHECK(last.bgr.size() == 64u * 48u * 3u);
        CHECK(last.depth_mm.size() == 64u * 48u);
    }
}

TEST_CASE("synth: challenges carry their signature")
{
    SUBCASE("shadows preset labels cast shadows")
    {
        const Scene s(small("shadows", 96, 72));
        const SyntheticFrame f = s.render(130);
        int shadow = 0;
        for (std::uint8_t v : f.ground_truth) shadow += v == label::shadow;
        CHECK(shadow > 30);
    }
    SUBCASE("out_of_range: the far walker has no depth")
    {
        const Scene s(small("out_of_range", 96, 72));
        const SyntheticFrame f = s.render(100);
        int fg = 0, fg_depth = 0;
        for (std::size_t k = 0; k < f.ground_truth.size(); ++k)
            if (f.ground_truth[k] == label::foreground) {
                ++fg;
                const RayQuery q = s.trace_depth(100, static_cast<double>(k % 96), static_cast<double>(k / 96));
                if (q.foreground && f.depth_mm[k] != 0) ++fg_depth;
            }
        CHECK(fg > 5);
        CHECK(fg_depth == 0);
    }
    SUBCASE("illumination changes move the exposure and the image")
    {
        const Scene s(small("illumination", 64, 48));
        CHECK(s.exposure_gain(140) > s.exposure_gain(70) * 1.2);  // ceiling light off at 80
    }
    SUBCASE("intermittent: the suitcase stays foreground after it is set down")
    {
        const Scene s(small("intermittent", 96, 72));
        const SyntheticFrame a = s.render(180), b = s.render(249);
        int fa = 0, fb = 0;
        for (std::size_t k = 0; k < a.ground_truth.size(); ++k) {
            fa += a.ground_truth[k] == label::foreground;
            fb += b.ground_truth[k] == label::foreground;
        }
        CHECK(fb > 10);
        CHECK(fa > fb);  // the walker is still in view at 180
    }
}

TEST_CASE("synth: odd resolutions")
{
    for (const auto& wh : {std::pair<int, int>{7, 3}, {161, 119}, {1, 1}}) {
        for (bool reg : {false, true}) {
            SceneConfig c = small("ordinary", wh.first, wh.second);
            c.registered = reg;
            const Scene s(c);
            const SyntheticFrame f = s.render(100);
            const std::size_t n = static_cast<std::size_t>(wh.first * wh.second);
            CHECK(f.width == wh.first);
            CHECK(f.height == wh.second);
            CHECK(f.bgr.size() == n * 3);
            CHECK(f.ground_truth.size() == n);
            CHECK(f.roi.size() == n);
            CHECK(f.depth_mm.size() == static_cast<std::size_t>(f.depth_width * f.depth_height));
            CHECK(s.calibration().colour.width == wh.first);
        }
    }
    CHECK_THROWS_AS(Scene(small("ordinary", 0, 5)), std::invalid_argument);
    CHECK_THROWS_AS(Scene(small("ordinary", 8, 8)).render(100000), std::out_of_range);
}

namespace {

/// The scene without its foreground props: what lies behind them.
SceneDescription without_foreground_props(SceneDescription d)
{
    std::vector<Prop> kept;
    for (const Prop& p : d.props)
        if (!p.foreground) kept.push_back(p);
    d.props = kept;
    return d;
}

/// Checks that wherever the depth camera sees the moving panel, its depth
/// lies 0.5-2 sigma_z(wall) in front of the wall behind it, at 2.5-4.5 m;
/// returns how many pixels it checked.
int check_panel_band(const SceneDescription& d)
{
    SceneConfig cfg;
    cfg.width = 64;
    cfg.height = 48;
    const Scene scene(cfg, d);
    const Scene behind(cfg, without_foreground_props(d));
    int checked = 0;
    for (int f = 70; f < scene.frame_count(); f += 15)
        for (int y = 0; y < cfg.height; y += 2)
            for (int x = 0; x < cfg.width; x += 2) {
                const RayQuery panel = scene.trace_depth(f, x, y);
                if (!panel.hit || !panel.foreground) continue;
                const RayQuery wall = behind.trace_depth(f, x, y);
                REQUIRE(wall.hit);
                const double z_wall = scene.ir_z(wall.point);
                const double sigma = family_sigma_coefficient * z_wall * z_wall;
                const double gap = (z_wall - scene.ir_z(panel.point)) / sigma;
                CAPTURE(f);
                CAPTURE(x);
                CAPTURE(y);
                CHECK(z_wall >= 2.5);
                CHECK(z_wall <= 4.5);
                CHECK(gap >= 0.5);
                CHECK(gap <= 2.0);
                ++checked;
            }
    return checked;
}

}  // namespace

TEST_CASE("synth: true depth camouflage puts its panel 0.5-2 sigma_z in front of the wall")
{
    for (const char* name : {"wall_panel", "double_camouflage", "panel_light_switch"}) {
        CAPTURE(name);
        CHECK(check_panel_band(make_preset(name)) > 30);
    }
    for (const char* name : {"wall_panel", "double_camouflage", "panel_light_switch", "near_colour_panel"}) {
        CAPTURE(name);
        for (std::uint64_t seed = 1; seed <= 6; ++seed) {
            CAPTURE(seed);
            CHECK(check_panel_band(make_family_scene(name, seed)) > 5);
        }
    }
}

TEST_CASE("synth: panels differ from the wall in hue, or wear its paint where camouflaged in both")
{
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        CAPTURE(seed);
        for (const char* name : {"wall_panel", "double_camouflage", "panel_light_switch", "near_colour_panel"}) {
            const SceneDescription d = make_family_scene(name, seed);
            const Vec3 wall = d.materials[static_cast<std::size_t>(d.room.back)].base;
            const Prop& panel = d.props.back();
            REQUIRE(panel.foreground);
            const Material& m = d.materials[static_cast<std::size_t>(panel.solid.material)];
            if (std::string(name) == "double_camouflage") {
                CHECK(m.base.x == wall.x);
                CHECK(m.base.y == wall.y);
                CHECK(m.base.z == wall.z);
            } else if (std::string(name) == "near_colour_panel") {
                CHECK(detail::seen_hue_angle(m.base, wall) >= 0.05);
                CHECK(detail::seen_hue_angle(m.base, wall) < 0.14);
            } else {
                CHECK(detail::seen_hue_angle(m.base, wall) >= 0.14);
            }
        }
    }
}

TEST_CASE("synth: the randomised family is a pure function of (category, seed)")
{
    SceneConfig cfg;
    cfg.width = 40;
    cfg.height = 30;
    for (const std::string& c : family_categories()) {
        CAPTURE(c);
        const Scene a(cfg, make_family_scene(c, 3));
        const Scene b(cfg, make_family_scene(c, 3));
        const Scene other(cfg, make_family_scene(c, 4));
        const SceneDescription& d = a.description();
        CHECK(d.warmup_frames == 60);
        const bool dims = c == "dimming" || c == "tinted_dimming" || c == "dim_shadows";
        CHECK(a.frame_count() == (dims ? 230 : 160));
        const SyntheticFrame fa = a.render(120), fb = b.render(120), fo = other.render(120);
        CHECK(fa.bgr == fb.bgr);
        CHECK(fa.depth_mm == fb.depth_mm);
        CHECK(fa.ground_truth == fb.ground_truth);
        CHECK(fa.bgr != fo.bgr);  // another seed, another scene
        for (int i : {0, 30, 59}) {
            int fg = 0;
            for (std::uint8_t v : a.render(i).ground_truth) fg += v == label::foreground;
            CHECK(fg == 0);
        }
    }
    CHECK_THROWS_AS(make_family_scene("no_such_category", 1), std::invalid_argument);
}

TEST_CASE("synth: colour_noise sets the sensor's grey-level noise")
{
    // A bare room (no curtain to sway) before its panel appears, at a fixed
    // exposure: two frames differ by their noise alone. Measured where the image is near mid-grey (the
    // level colour_noise_at_mid_grey speaks of), in both noise models.
    CHECK(colour_noise_at_mid_grey() == doctest::Approx(2.62).epsilon(0.01));
    auto spread = [](double levels, bool in_levels) {
        SceneDescription d = make_family_scene("near_colour_panel", 1);
        d.colour_noise = levels / colour_noise_at_mid_grey();
        d.colour_noise_in_levels = in_levels;
        d.auto_exposure = false;
        SceneConfig cfg;
        cfg.width = 64;
        cfg.height = 48;
        const Scene scene(cfg, d);
        const SyntheticFrame a = scene.render(10), b = scene.render(11);
        double sum = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < a.bgr.size(); ++i) {
            if (a.bgr[i] < 70 || a.bgr[i] > 150) continue;
            const double diff = static_cast<double>(a.bgr[i]) - static_cast<double>(b.bgr[i]);
            sum += diff * diff;
            ++n;
        }
        REQUIRE(n > 500);
        return std::sqrt(sum / (2.0 * n));  // two frames' independent noise
    };
    for (bool in_levels : {false, true}) {
        CAPTURE(in_levels);
        // 1 level, plus the 8-bit rounding's 1/12 level^2
        CHECK(spread(1.0, in_levels) == doctest::Approx(std::sqrt(1.0 + 1.0 / 12.0)).epsilon(0.2));
        CHECK(spread(4.0, in_levels) == doctest::Approx(std::sqrt(16.0 + 1.0 / 12.0)).epsilon(0.2));
    }
}

TEST_CASE("synth: the dimming categories dim to 0.3-0.7 twice, the tinted one with the warm lamp on meanwhile")
{
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        CAPTURE(seed);
        for (const char* name : {"dimming", "tinted_dimming", "dim_shadows"}) {
            CAPTURE(name);
            const SceneDescription d = make_family_scene(name, seed);
            const Light& dimmed = d.lights[std::string(name) == "dim_shadows" ? 3 : 0];
            int dims = 0;
            double previous = 1.0;
            for (int f = 0; f < d.default_frames; ++f) {
                const double v = dimmed.schedule.level(f);
                if (v < 1.0 && previous == 1.0) {
                    CHECK(v >= 0.3);
                    CHECK(v <= 0.7);
                    ++dims;
                }
                const double lamp = d.lights[2].schedule.level(f);
                if (std::string(name) == "tinted_dimming")
                    CHECK((lamp > 0.0) == (v < 1.0));
                else
                    CHECK(lamp == d.lights[2].schedule.level(0));  // the lamp as it always is
                previous = v;
            }
            CHECK(dims == 2);
            CHECK(dimmed.schedule.level(d.default_frames - 1) == 1.0);
            CHECK(d.colour_noise * colour_noise_at_mid_grey() >= 1.0);
            CHECK(d.colour_noise * colour_noise_at_mid_grey() <= 4.0);
        }
    }
}
