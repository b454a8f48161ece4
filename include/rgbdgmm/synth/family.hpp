// rgbdgmm/synth/family.hpp - a randomised family of scenes: every category
// rendered from many seeds, with random placement, paths, materials,
// distances and light schedules, so that a fusion rule is judged on a
// distribution of scenes rather than on one script.
//
//   for (const std::string& c : synth::family_categories())
//       for (std::uint64_t seed = 1; seed <= 8; ++seed) {
//           synth::Scene scene(cfg, synth::make_family_scene(c, seed));
//           ...
//       }
//
// A description is a pure function of (category, seed). Every scene starts
// with 60 background-only frames, then 100 frames with foreground (170 in
// the categories whose lights dim twice).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rgbdgmm/synth/description.hpp"
#include "rgbdgmm/synth/presets.hpp"
#include "rgbdgmm/synth/scene.hpp"

namespace rgbdgmm {
namespace synth {

/// The categories, in a fixed order. What each holds:
///   ordinary            1-3 walkers in random clothes at 1.3 m to the back
///   illumination        a walker, and 1-2 light events (switch, dimming, lamp)
///   colour_camouflage   a walker dressed in the bare back wall's paint
///   near_wall           a walker brushing the back wall: 3-19 sigma_z from
///                       it, so depth still sees the walker
///   wall_panel          true depth camouflage: a flat panel of another colour
///                       sliding 0.5-2 sigma_z in front of a wall at 2.5-4.4 m
///   double_camouflage   the same panel in the wall's own paint: camouflaged
///                       in colour and depth at once
///   panel_light_switch  wall_panel while the lights change, so that no rule
///                       can trust colour wherever depth is within its noise
///   shadows             a bright low side light throwing hard shadows of 1-2
///                       walkers
/// and, each with a colour sensor noise of 1-4 grey levels at mid-grey (in
/// linear light or in grey levels, with or without auto-exposure) and the
/// room's surfaces dark, mid or bright (reflectances scaled by 0.2-1.5):
///   dimming             1-2 walkers while the ceiling lights dim twice, to
///                       0.3-0.7 of their level for 40-55 frames each
///   tinted_dimming      the same under cool ceiling lights, with the warm
///                       lamp switched on while they are dimmed
///   dim_shadows         shadows, with the side light dimming twice
///   near_colour_panel   wall_panel with the panel's hue 3-8 degrees from
///                       the wall's: depth camouflage, colour nearly so
inline std::vector<std::string> family_categories()
{
    return {"ordinary",          "illumination",       "colour_camouflage", "near_wall",
            "wall_panel",        "double_camouflage",  "panel_light_switch", "shadows",
            "dimming",           "tinted_dimming",     "dim_shadows",        "near_colour_panel"};
}

namespace detail {

/// Deterministic draws from a seed: the n-th draw of a stream is a pure
/// function of (seed, stream, n).
class Draws {
public:
    Draws(std::uint64_t seed, std::uint64_t stream) : seed_(seed), stream_(stream) {}
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform53(hash4(seed_, stream_, next_++, 0x5EED)); }
    int integer(int lo, int hi)  ///< in [lo, hi]
    {
        const int v = lo + static_cast<int>(uniform(0.0, 1.0) * static_cast<double>(hi - lo + 1));
        return v > hi ? hi : v;
    }
    bool chance(double p) { return uniform(0.0, 1.0) < p; }

private:
    std::uint64_t seed_, stream_, next_ = 0;
};

/// Angle (radians) between two linear reflectances as the camera sees them
/// (after its gamma 2, a square root per channel).
inline double seen_hue_angle(Vec3 a, Vec3 b)
{
    const Vec3 sa(std::sqrt(a.x), std::sqrt(a.y), std::sqrt(a.z));
    const Vec3 sb(std::sqrt(b.x), std::sqrt(b.y), std::sqrt(b.z));
    const double c = dot(sa, sb) / (length(sa) * length(sb));
    return std::acos(c > 1.0 ? 1.0 : c);
}

/// A random reflectance whose hue, as the camera sees it, differs from
/// `avoid`'s by at least `min_angle` radians.
inline Vec3 random_colour(Draws& r, Vec3 avoid, double min_angle)
{
    for (;;) {
        // One draw per statement: argument order is unspecified, and
        // compilers differ (these are drawn z, y, x, as GCC evaluates).
        const double z = r.uniform(0.04, 0.65), y = r.uniform(0.04, 0.65), x = r.uniform(0.04, 0.65);
        const Vec3 c(x, y, z);
        if (seen_hue_angle(c, avoid) >= min_angle) return c;
    }
}

/// A random reflectance near `near` (each channel within +-25 %, then the
/// whole scaled by 0.8-1.2) whose seen hue is lo..hi radians from it.
inline Vec3 random_colour_near(Draws& r, Vec3 near, double lo, double hi)
{
    for (;;) {
        const double k = r.uniform(0.8, 1.2);
        const double kz = r.uniform(0.75, 1.25), ky = r.uniform(0.75, 1.25), kx = r.uniform(0.75, 1.25);
        Vec3 c(near.x * kx, near.y * ky, near.z * kz);
        c = c * k;
        const double angle = seen_hue_angle(c, near);
        if (angle >= lo && angle < hi) return c;
    }
}

/// The colour camera: noise of 1-4 grey levels at mid-grey, added in linear
/// light or in grey levels, with or without auto-exposure.
inline void random_colour_camera(SceneDescription& d, Draws& r)
{
    d.colour_noise = r.uniform(1.0, 4.0) / colour_noise_at_mid_grey();
    d.colour_noise_in_levels = r.chance(0.5);
    d.auto_exposure = r.chance(0.5);
}

/// Dark, mid or bright surfaces: every material so far (the room's) scaled
/// by 0.2-0.35, 0.6-1.0 or 1.2-1.5, no reflectance above 0.9.
inline void random_surfaces(SceneDescription& d, Draws& r)
{
    static const double lo[] = {0.2, 0.6, 1.2}, hi[] = {0.35, 1.0, 1.5};
    const int tier = r.integer(0, 2);
    const double k = r.uniform(lo[tier], hi[tier]);
    auto scale = [k](Vec3 c) {
        return Vec3(std::min(c.x * k, 0.9), std::min(c.y * k, 0.9), std::min(c.z * k, 0.9));
    };
    for (Material& m : d.materials) {
        m.base = scale(m.base);
        m.alt = scale(m.alt);
    }
}

/// Two dimmings of the lights `which`: to 0.3-0.7 of their level from a
/// frame in 70-85 for 40-55 frames, back to full for 15-25 frames, then
/// again. Where `lamp` is set, the lamp (lights[2]) is switched on at
/// 1-2 while they are dimmed. Ends by frame 220.
inline void random_dimming(SceneDescription& d, Draws& r, std::vector<std::size_t> which, bool lamp)
{
    const int a0 = r.integer(70, 85), a1 = a0 + r.integer(40, 55);
    const int b0 = a1 + r.integer(15, 25), b1 = b0 + r.integer(40, 55);
    const double da = r.uniform(0.3, 0.7), db = r.uniform(0.3, 0.7);
    for (std::size_t i : which) d.lights[i].schedule = steps({{0, 1.0}, {a0, da}, {a1, 1.0}, {b0, db}, {b1, 1.0}});
    if (lamp) {
        const double la = r.uniform(1.0, 2.0), lb = r.uniform(1.0, 2.0);
        d.lights[2].schedule = steps({{0, 0.0}, {a0, la}, {a1, 0.0}, {b0, lb}, {b1, 0.0}});
    }
}

/// A shirt of a random colour, mottled like cloth.
inline int random_shirt(SceneDescription& d, Draws& r, Vec3 avoid)
{
    const Vec3 c = random_colour(r, avoid, 0.0);
    return d.add_material(mat(Pattern::plaster, c, c * 0.85, 20.0, 0.0, 100 + d.materials.size()));
}

/// A walker crossing at depth z, entering from a random side at a random
/// frame in [f_min, f_max], at 0.025-0.05 m/frame.
inline void random_crossing(SceneDescription& d, const RoomMaterials& m, Draws& r, int shirt, double z, int f_min,
                            int f_max)
{
    const bool rightwards = r.chance(0.5);
    const double x_far = 2.8, x_near = -2.6;
    const double speed = r.uniform(0.025, 0.05);  // drawn before the start, as GCC evaluated them
    const int start = r.integer(f_min, f_max);
    add_crossing(d, m, shirt, z, rightwards ? x_near : x_far, rightwards ? x_far : x_near, start, speed);
}

/// One random light event between frames f_min and f_max: both ceiling lights
/// off and on again, one of them switching, one dimming, or the lamp
/// switched on.
inline void random_light_event(SceneDescription& d, Draws& r, int f_min, int f_max)
{
    const int t0 = r.integer(f_min, f_max - 20);
    const int t1 = t0 + r.integer(15, 60);
    switch (r.integer(0, 3)) {
    case 0:
        d.lights[0].schedule = steps({{0, 1.0}, {t0, 0.0}, {t1, 1.0}});
        d.lights[1].schedule = steps({{0, 1.0}, {t0, 0.0}, {t1, 1.0}});
        break;
    case 1: {
        Light& l = d.lights[static_cast<std::size_t>(r.integer(0, 1))];
        l.schedule = steps({{0, 1.0}, {t0, r.uniform(0.0, 0.3)}, {t1, 1.0}});
        break;
    }
    case 2:
        d.lights[1].schedule.steps = false;
        d.lights[1].schedule.keys = {{0, 1.0}, {t0, 1.0}, {t1, r.uniform(0.2, 0.5)}};
        break;
    default:
        d.lights[2].schedule = steps({{0, 0.0}, {t0, r.uniform(1.0, 2.0)}});
        break;
    }
}

/// The panel of the wall_panel, double_camouflage and panel_light_switch
/// categories: random size, height, direction, speed and depth band.
inline WallPanel random_wall_panel(Draws& r, double back, double sigma_coefficient, int material)
{
    WallPanel w;
    w.width = r.uniform(0.35, 0.9);
    w.height = r.uniform(0.3, 0.8);
    w.centre_y = r.uniform(0.3 + 0.5 * w.height, 1.9 - 0.5 * w.height);
    // Camera depth differences are the offset stretched by up to ~1.3 at the
    // image's corners (the rig looks 10 degrees down): stay inside 0.5-2.
    w.offset = r.uniform(0.95, 1.5) * sigma_coefficient * back * back;
    const bool rightwards = r.chance(0.5);
    const double reach = 0.45 * back;  // about the half-width the camera sees
    w.x0 = rightwards ? -reach - 0.5 * w.width : reach + 0.5 * w.width;
    w.x1 = -w.x0;
    w.f0 = 60;
    w.f1 = w.f0 + static_cast<int>(2.0 * (reach + 0.5 * w.width) / r.uniform(0.012, 0.03));
    w.material = material;
    return w;
}

}  // namespace detail

/// The depth noise the renderer draws by default (SceneConfig's
/// depth_noise_coefficient): sigma_z = 1.6e-3 z^2, metres.
constexpr double family_sigma_coefficient = 1.6e-3;

/// Builds scene `seed` of a category; throws std::invalid_argument for an
/// unknown category. Pure function of its arguments.
inline SceneDescription make_family_scene(const std::string& category, std::uint64_t seed)
{
    using namespace detail;
    const std::vector<std::string> names = family_categories();
    std::uint64_t index = 0;
    while (index < names.size() && names[index] != category) ++index;
    if (index == names.size()) throw std::invalid_argument("synth::make_family_scene: unknown category '" + category + "'");
    Draws r(seed, index + 1);

    SceneDescription d;
    d.name = category + "#" + std::to_string(seed);
    d.warmup_frames = 60;
    d.default_frames = 160;
    const bool dims = category == "dimming" || category == "tinted_dimming" || category == "dim_shadows";
    const bool varied = dims || category == "near_colour_panel";  // random sensor noise and surfaces
    const bool panel = category == "wall_panel" || category == "double_camouflage" ||
                       category == "panel_light_switch" || category == "near_colour_panel";
    const bool bare = panel || category == "colour_camouflage" || category == "near_wall";
    // Panels: the wall's camera depth (the rig looks 10 degrees down) stays in 2.5-4.5 m.
    const double back = panel ? r.uniform(2.65, 4.3) : r.uniform(2.8, 4.4);
    const RoomMaterials m = base_room(d, back, !bare);
    if (varied) {
        random_colour_camera(d, r);
        random_surfaces(d, r);
    }
    if (dims) d.default_frames = 230;
    const Vec3 wall = d.materials[static_cast<std::size_t>(m.back)].base;

    if (category == "ordinary") {
        d.summary = "walkers in random clothes";
        const int n = r.integer(1, 3);
        for (int i = 0; i < n; ++i) {
            const double z = r.uniform(1.3, back - 0.6);  // drawn before the shirt (one draw per statement)
            random_crossing(d, m, r, random_shirt(d, r, wall), z, 60, 60 + 20 * i);
        }
    } else if (category == "illumination") {
        d.summary = "a walker while the lights change";
        {
            const double z = r.uniform(1.5, back - 0.6);  // drawn before the shirt (one draw per statement)
            random_crossing(d, m, r, random_shirt(d, r, wall), z, 60, 80);
        }
        const int events = r.integer(1, 2);
        for (int i = 0; i < events; ++i) random_light_event(d, r, 70, 150);
    } else if (category == "colour_camouflage") {
        d.summary = "a walker dressed in the back wall's paint, in front of it";
        const int paint = wall_paint(d, m, seed);
        Walker w = walker_with(m, paint, {});
        const double z = back - r.uniform(0.5, 1.2);
        const bool rightwards = r.chance(0.5);
        const int f0 = r.integer(60, 75);
        const double speed = r.uniform(0.025, 0.05);
        w.path = {{f0, rightwards ? -2.6 : 2.8, z}, {f0 + static_cast<int>(5.4 / speed), rightwards ? 2.8 : -2.6, z}};
        w.trousers = paint;
        d.walkers.push_back(w);
    } else if (category == "near_wall") {
        d.summary = "a walker brushing the back wall (depth still sees it)";
        {
            const double z = back - r.uniform(0.2, 0.35);  // drawn before the shirt (one draw per statement)
            random_crossing(d, m, r, random_shirt(d, r, wall), z, 60, 75);
        }
    } else if (category == "dimming" || category == "tinted_dimming") {
        const bool tinted = category == "tinted_dimming";
        d.summary = tinted ? "walkers while cool ceiling lights dim twice and a warm lamp comes on"
                           : "walkers while the ceiling lights dim twice";
        if (tinted) d.lights[0].colour = d.lights[1].colour = Vec3(1.40, 1.55, 1.75);
        const int n = r.integer(1, 2);
        for (int i = 0; i < n; ++i) {
            const double z = r.uniform(1.4, back - 0.6);  // drawn before the shirt (one draw per statement)
            random_crossing(d, m, r, random_shirt(d, r, wall), z, 60, 70 + 40 * i);
        }
        random_dimming(d, r, {0, 1}, tinted);
    } else if (panel) {
        const bool camouflaged = category == "double_camouflage";
        int material;
        if (camouflaged) {
            material = wall_paint(d, m, seed);
        } else if (category == "near_colour_panel") {
            const Vec3 base = random_colour_near(r, wall, 0.05, 0.14);
            material = d.add_material(mat(Pattern::plaster, base, base * 0.92, r.uniform(2.0, 6.0), 0.0, 300 + seed));
        } else {
            static const Pattern patterns[] = {Pattern::plain, Pattern::stripes, Pattern::checker, Pattern::plaster};
            const Vec3 base = random_colour(r, wall, 0.14);
            const Vec3 alt = r.chance(0.5) ? base * r.uniform(0.6, 0.9) : random_colour(r, wall, 0.14);
            const double scale = r.uniform(4.0, 20.0);
            const int pattern = r.integer(0, 3);
            material = d.add_material(mat(patterns[pattern], base, alt, scale, 0.0, 200 + seed));
        }
        add_wall_panel(d, back, random_wall_panel(r, back, family_sigma_coefficient, material));
        if (category == "panel_light_switch") {
            random_light_event(d, r, 70, 130);
            d.summary = "a panel 0.5-2 sigma_z in front of the wall while the lights change";
        } else if (category == "near_colour_panel") {
            d.summary = "a panel 3-8 degrees of hue from the wall's, 0.5-2 sigma_z in front of it";
        } else {
            d.summary = camouflaged ? "a panel in the wall's paint, 0.5-2 sigma_z in front of it"
                                    : "a panel of another colour, 0.5-2 sigma_z in front of the wall";
        }
    } else {  // shadows, dim_shadows
        d.summary = dims ? "a low side light throwing hard shadows, dimming twice"
                         : "a bright low side light: hard cast shadows of the walkers";
        d.lights[0].colour = d.lights[0].colour * 0.25;
        d.lights[1].colour = d.lights[1].colour * 0.25;
        Light spot;
        const bool left = r.chance(0.5);
        const double spot_z = r.uniform(0.4, 1.5), spot_y = r.uniform(1.2, 2.0);
        spot.position = Vec3(left ? -1.9 : 2.1, spot_y, spot_z);
        spot.colour = Vec3(4.0, 3.9, 3.7) * r.uniform(0.7, 1.2);
        d.lights.push_back(spot);
        d.ambient = d.ambient * 0.5;
        const int n = r.integer(1, 2);
        for (int i = 0; i < n; ++i) {
            const double z = r.uniform(1.8, back - 0.6);  // drawn before the shirt (one draw per statement)
            random_crossing(d, m, r, random_shirt(d, r, wall), z, 60, 60 + 40 * i);
        }
        if (dims) random_dimming(d, r, {3}, false);
    }
    return d;
}

}  // namespace synth
}  // namespace rgbdgmm
