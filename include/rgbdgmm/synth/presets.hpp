// rgbdgmm/synth/presets.hpp - ready-made scenes: one per SBM-RGBD challenge
// category plus the paper's "ordinary" and "challenging" sequences.
//
// All share one living room (tiled floor, plaster walls, cabinet with a TV,
// bookshelf, standing lamp, curtain), two ceiling lights and a lamp; the rig
// stands 1.25 m high, 10 deg down. Walkers walk at 1.2 m/s (0.04 m/frame)
// and enter and leave through the side walls. Every preset except
// "bootstrapping" begins with 60 background-only frames.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rgbdgmm/synth/description.hpp"

namespace rgbdgmm {
namespace synth {

namespace detail {

struct RoomMaterials {
    int floor, wall, back, ceiling, wood, tv, books, curtain, metal, shade;
    int skin, hair, shoes, jeans, shirt_blue, shirt_red, shirt_green, shirt_stripes;
};

inline Material mat(Pattern p, Vec3 base, Vec3 alt, double scale, double dropout, std::uint64_t salt)
{
    Material m;
    m.pattern = p;
    m.base = base;
    m.alt = alt;
    m.scale = scale;
    m.ir_dropout = dropout;
    m.salt = salt;
    return m;
}

inline Solid box(Vec3 centre, Vec3 half, int material, double yaw = 0.0)
{
    Solid s;
    s.shape = Shape::box;
    s.a = centre;
    s.half = half;
    s.material = material;
    s.yaw = yaw;
    return s;
}

inline Solid capsule(Vec3 a, Vec3 b, double r, int material)
{
    Solid s;
    s.shape = Shape::capsule;
    s.a = a;
    s.b = b;
    s.radius = r;
    s.material = material;
    return s;
}

inline Solid sphere(Vec3 c, double r, int material)
{
    Solid s;
    s.shape = Shape::sphere;
    s.a = c;
    s.radius = r;
    s.material = material;
    return s;
}

inline void add_static(SceneDescription& d, const Solid& s)
{
    Prop p;
    p.solid = s;
    d.props.push_back(p);
}

/// The shared room. `back` is the back wall's distance from the rig;
/// `furnished` = false leaves the back wall bare (camouflage presets).
inline RoomMaterials base_room(SceneDescription& d, double back = 4.3, bool furnished = true)
{
    RoomMaterials m{};
    // Linear reflectances of everyday materials: beige ceramic ~0.45,
    // painted plaster ~0.6, dark wood ~0.3, black plastic ~0.02.
    m.floor = d.add_material(mat(Pattern::tiles, {0.45, 0.40, 0.33}, {0.22, 0.21, 0.19}, 0.4, 0.0, 11));
    m.wall = d.add_material(mat(Pattern::plaster, {0.62, 0.58, 0.50}, {0.54, 0.51, 0.45}, 3.0, 0.0, 12));
    m.back = d.add_material(mat(Pattern::plaster, {0.42, 0.48, 0.55}, {0.36, 0.42, 0.50}, 2.5, 0.0, 13));
    m.ceiling = d.add_material(mat(Pattern::plain, {0.75, 0.75, 0.72}, {0.75, 0.75, 0.72}, 1.0, 0.0, 14));
    m.wood = d.add_material(mat(Pattern::wood, {0.42, 0.25, 0.12}, {0.28, 0.16, 0.07}, 30.0, 0.0, 15));
    m.tv = d.add_material(mat(Pattern::plain, {0.02, 0.02, 0.025}, {0.02, 0.02, 0.025}, 1.0, 0.95, 16));  // shiny black
    m.books = d.add_material(mat(Pattern::checker, {0.55, 0.12, 0.10}, {0.10, 0.22, 0.50}, 14.0, 0.0, 17));
    m.curtain = d.add_material(mat(Pattern::stripes, {0.58, 0.46, 0.20}, {0.46, 0.34, 0.14}, 8.0, 0.0, 18));
    m.metal = d.add_material(mat(Pattern::plain, {0.30, 0.30, 0.30}, {0.3, 0.3, 0.3}, 1.0, 0.3, 19));
    m.shade = d.add_material(mat(Pattern::plain, {0.80, 0.75, 0.60}, {0.8, 0.75, 0.6}, 1.0, 0.0, 20));
    m.skin = d.add_material(mat(Pattern::plain, {0.55, 0.38, 0.30}, {0.55, 0.38, 0.30}, 1.0, 0.0, 21));
    m.hair = d.add_material(mat(Pattern::plaster, {0.05, 0.035, 0.02}, {0.08, 0.06, 0.04}, 40.0, 0.4, 22));  // dark: IR lost
    m.shoes = d.add_material(mat(Pattern::plain, {0.04, 0.04, 0.04}, {0.04, 0.04, 0.04}, 1.0, 0.5, 23));
    m.jeans = d.add_material(mat(Pattern::plaster, {0.08, 0.10, 0.18}, {0.12, 0.14, 0.24}, 50.0, 0.05, 24));
    m.shirt_blue = d.add_material(mat(Pattern::plaster, {0.10, 0.20, 0.50}, {0.08, 0.16, 0.42}, 20.0, 0.0, 25));
    m.shirt_red = d.add_material(mat(Pattern::plaster, {0.52, 0.10, 0.09}, {0.44, 0.08, 0.08}, 20.0, 0.0, 26));
    m.shirt_green = d.add_material(mat(Pattern::plaster, {0.16, 0.36, 0.15}, {0.12, 0.30, 0.12}, 20.0, 0.0, 27));
    m.shirt_stripes = d.add_material(mat(Pattern::stripes, {0.70, 0.68, 0.62}, {0.15, 0.15, 0.30}, 12.0, 0.0, 28));

    d.room.min = Vec3(-2.2, 0.0, -0.6);
    d.room.max = Vec3(2.4, 2.6, back);
    d.room.floor = m.floor;
    d.room.ceiling = m.ceiling;
    d.room.left = m.wall;
    d.room.right = m.wall;
    d.room.front = m.wall;
    d.room.back = m.back;

    // Standing lamp in the back-right corner: pole and shade; its bulb hangs
    // under the shade.
    add_static(d, capsule({2.1, 0.02, back - 0.4}, {2.1, 1.3, back - 0.4}, 0.02, m.metal));
    add_static(d, sphere({2.1, 1.62, back - 0.4}, 0.16, m.shade));
    if (furnished) {
        add_static(d, box({-1.2, 0.45, back - 0.23}, {0.6, 0.45, 0.22}, m.wood));   // cabinet
        add_static(d, box({-1.2, 1.2, back - 0.1}, {0.45, 0.28, 0.04}, m.tv));      // TV on it
        add_static(d, box({1.55, 0.9, back - 0.21}, {0.35, 0.9, 0.2}, m.books));    // bookshelf
        Curtain c;  // over a window between cabinet and bookshelf
        c.x0 = -0.45;
        c.x1 = 1.1;
        c.z = back - 0.09;
        c.y0 = 0.55;
        c.y1 = 2.5;
        c.folds = 9;
        c.sway = 0.03;
        c.period = 110.0;
        c.material = m.curtain;
        d.curtains.push_back(c);
    }

    // Two ceiling lights (~100 W bulbs) and the lamp's warm bulb.
    Light l1;
    l1.position = Vec3(-0.8, 2.45, 2.0);
    l1.colour = Vec3(1.60, 1.55, 1.44);
    Light l2;
    l2.position = Vec3(0.9, 2.45, back - 1.2);
    l2.colour = Vec3(1.60, 1.55, 1.44);
    Light lamp;
    lamp.position = Vec3(2.1, 1.38, back - 0.4);
    lamp.colour = Vec3(0.40, 0.30, 0.18);
    d.lights = {l1, l2, lamp};
    d.ambient = Vec3(0.06, 0.065, 0.075);
    return m;
}

/// A walker crossing the room along constant z from x0 to x1, starting at
/// frame f0 at `speed` m/frame. Returns the frame it arrives.
inline int add_crossing(SceneDescription& d, const RoomMaterials& m, int shirt, double z, double x0, double x1, int f0,
                        double speed = 0.04)
{
    Walker w;
    const int f1 = f0 + static_cast<int>(std::fabs(x1 - x0) / speed + 0.5);
    w.path = {{f0, x0, z}, {f1, x1, z}};
    w.shirt = shirt;
    w.trousers = m.jeans;
    w.skin = m.skin;
    w.hair = m.hair;
    w.shoes = m.shoes;
    d.walkers.push_back(w);
    return f1;
}

inline Walker walker_with(const RoomMaterials& m, int shirt, std::vector<WalkKey> path)
{
    Walker w;
    w.path = std::move(path);
    w.shirt = shirt;
    w.trousers = m.jeans;
    w.skin = m.skin;
    w.hair = m.hair;
    w.shoes = m.shoes;
    return w;
}

inline Schedule steps(std::vector<std::pair<int, double>> keys)
{
    Schedule s;
    s.keys = std::move(keys);
    s.steps = true;
    return s;
}

/// A flat panel (poster, board) sliding along the back wall at z = `back`:
/// its front face `offset` metres in front of the wall, half that thick.
struct WallPanel {
    double width = 0.7, height = 0.5;
    double centre_y = 1.1;
    double offset = 0.02;
    double x0 = -2.0, x1 = 2.0;  ///< centre's path from frame f0 to f1
    int f0 = 60, f1 = 160;
    int material = 0;
};

inline void add_wall_panel(SceneDescription& d, double back, const WallPanel& w)
{
    Prop p;
    p.solid = box({0.0, 0.0, 0.0}, {0.5 * w.width, 0.5 * w.height, 0.25 * w.offset}, w.material);
    p.foreground = true;
    p.appear = w.f0;
    const double z = back - 0.75 * w.offset;
    p.path = {{w.f0, Vec3(w.x0, w.centre_y, z)}, {w.f1, Vec3(w.x1, w.centre_y, z)}};
    d.props.push_back(p);
}

/// The same plaster as the back wall (base_room's `back` material) with
/// another texture seed: the wall's own colours on another object.
inline int wall_paint(SceneDescription& d, const RoomMaterials& m, std::uint64_t salt)
{
    Material paint = d.materials[static_cast<std::size_t>(m.back)];
    paint.salt = salt;
    return d.add_material(paint);
}

}  // namespace detail

/// Names of all presets, in a fixed order.
inline std::vector<std::string> preset_names()
{
    return {"ordinary",     "challenging",  "illumination", "colour_camouflage", "depth_camouflage",
            "intermittent", "out_of_range", "shadows",      "bootstrapping",     "wall_panel",
            "double_camouflage", "panel_light_switch"};
}

/// Builds a preset's description; throws std::invalid_argument for an unknown name.
inline SceneDescription make_preset(const std::string& name)
{
    using namespace detail;
    SceneDescription d;
    d.name = name;
    d.warmup_frames = 60;
    d.default_frames = 200;
    if (name == "ordinary") {
        // The paper's ordinary scene: two major illumination changes (both
        // ceiling lights off at 110, on again at 200), a gently moving
        // curtain, people crossing at 1.5, 2.6 and 3.6 m.
        d.summary = "two major illumination changes, swaying curtain, three walkers at 1.5-3.6 m";
        d.default_frames = 300;
        const RoomMaterials m = base_room(d);
        d.lights[0].schedule = steps({{0, 1.0}, {110, 0.0}, {200, 1.0}});
        d.lights[1].schedule = steps({{0, 1.0}, {110, 0.0}, {200, 1.0}});
        add_crossing(d, m, m.shirt_blue, 2.6, -2.6, 2.8, 60);
        add_crossing(d, m, m.shirt_red, 1.5, 1.4, -1.4, 150);
        add_crossing(d, m, m.shirt_stripes, 3.5, -2.6, 1.4, 205);
    } else if (name == "challenging") {
        // The paper's challenging scene: illumination never settles. One
        // ceiling light switches every 45 frames, the other dims and
        // brightens, the lamp flickers, daylight drifts; the curtain moves
        // more; walkers at 1.2-3.9 m, one pausing mid-room.
        d.summary = "illumination that keeps changing, flicker, swaying curtain, three walkers at 1.2-3.9 m";
        d.default_frames = 300;
        const RoomMaterials m = base_room(d);
        d.lights[0].schedule = steps({{0, 1.0}, {60, 0.0}, {105, 1.0}, {150, 0.0}, {195, 1.0}, {240, 0.0}, {285, 1.0}});
        d.lights[1].schedule.wave_amplitude = 0.6;
        d.lights[1].schedule.wave_period = 130.0;
        d.lights[2].schedule.flicker = 0.15;
        d.lights[2].schedule.wave_amplitude = 0.5;
        d.lights[2].schedule.wave_period = 70.0;
        d.ambient_schedule.wave_amplitude = 0.4;
        d.ambient_schedule.wave_period = 210.0;
        d.curtains[0].sway = 0.06;
        d.curtains[0].period = 70.0;
        add_crossing(d, m, m.shirt_green, 3.9, 2.5, -2.4, 60);
        d.walkers.push_back(walker_with(m, m.shirt_red, {{90, -2.5, 2.2}, {145, -0.3, 2.2}, {185, -0.3, 2.2}, {257, 2.6, 2.2}}));
        add_crossing(d, m, m.shirt_stripes, 1.2, -1.3, 1.3, 200, 0.035);
    } else if (name == "illumination") {
        d.summary = "sudden light switch-off/on, gradual dimming, lamp switched on; one walker at 2.4 m";
        const RoomMaterials m = base_room(d);
        d.lights[0].schedule = steps({{0, 1.0}, {80, 0.0}, {150, 1.0}});
        d.lights[1].schedule.keys = {{0, 1.0}, {100, 1.0}, {140, 0.3}};
        d.lights[2].schedule = steps({{0, 0.0}, {120, 1.6}});
        add_crossing(d, m, m.shirt_blue, 2.4, -2.6, 2.8, 60);
    } else if (name == "colour_camouflage") {
        // The walker wears the back wall's paint and passes in front of the
        // bare back wall; only shading, skin and hair tell them apart.
        d.summary = "walker dressed in the back wall's colour, in front of that wall, at 3.1 m";
        const RoomMaterials m = base_room(d, 4.3, false);
        Walker w = walker_with(m, m.back, {{60, -2.6, 3.1}, {0, 2.8, 3.1}});
        w.path[1].frame = 60 + static_cast<int>(5.4 / 0.04 + 0.5);
        w.trousers = m.back;
        d.walkers.push_back(w);
    } else if (name == "depth_camouflage") {
        // The walker brushes along the bare back wall: the torso's back is
        // 5 cm from the wall, its front 35 cm, arms and hands in between.
        d.summary = "walker moving along the back wall at nearly its depth (3.4 m)";
        const RoomMaterials m = base_room(d, 3.6, false);
        add_crossing(d, m, m.shirt_green, 3.6 - 0.2, -2.6, 2.8, 60);
    } else if (name == "intermittent") {
        // A walker carries a suitcase in, sets it down mid-room at frame 130
        // and leaves; the suitcase stays (still foreground) to the end.
        d.summary = "suitcase carried in, set down at frame 130 and left there; walker at 2.6 m";
        d.default_frames = 250;
        const RoomMaterials m = base_room(d);
        const int suit = d.add_material(mat(Pattern::plain, {0.12, 0.20, 0.30}, {0.1, 0.2, 0.3}, 1.0, 0.0, 40));
        const double z = 2.6;
        d.walkers.push_back(walker_with(m, m.shirt_red, {{60, -2.6, z}, {125, 0.0, z}, {140, 0.0, z}, {210, 2.8, z}}));
        Prop p;
        p.solid = box({0.0, 0.0, 0.0}, {0.22, 0.17, 0.09}, suit);
        p.foreground = true;
        p.appear = 60;
        const Vec3 carry(0.0, 0.47, z - 0.3);  // hanging from the near hand
        p.path = {{60, carry + Vec3(-2.6, 0, 0)}, {125, carry}, {130, Vec3(0.0, 0.17, z - 0.3)}};
        d.props.push_back(p);
    } else if (name == "out_of_range") {
        // The room is 6.5 m deep: its back lies beyond the 4.5 m range and
        // has no depth at all; one walker crosses there, another passes so
        // close that its chest is nearer than 0.5 m.
        d.summary = "walker beyond 4.5 m (no depth) and one closer than 0.5 m";
        const RoomMaterials m = base_room(d, 6.5, true);
        add_crossing(d, m, m.shirt_blue, 5.4, -2.6, 2.8, 60);
        add_crossing(d, m, m.shirt_red, 0.6, 0.9, -0.9, 110, 0.03);
    } else if (name == "shadows") {
        // A bright low light on the left throws long, hard shadows of the
        // walkers onto the floor and the back wall; the ceiling lights are dim.
        d.summary = "strong low side light: hard cast shadows on floor and back wall; walkers at 3.3 and 2.2 m";
        const RoomMaterials m = base_room(d);
        d.lights[0].colour = d.lights[0].colour * 0.25;
        d.lights[1].colour = d.lights[1].colour * 0.25;
        Light spot;
        spot.position = Vec3(-1.9, 1.7, 0.8);
        spot.colour = Vec3(4.0, 3.9, 3.7);
        d.lights.push_back(spot);
        d.ambient = d.ambient * 0.5;
        add_crossing(d, m, m.shirt_blue, 3.3, -2.6, 2.8, 60);
        add_crossing(d, m, m.shirt_stripes, 2.2, 2.6, -2.6, 120);
    } else if (name == "bootstrapping") {
        // Foreground from the first frame: one person stands mid-room (facing
        // the camera) for 70 frames, another is already walking out; a third
        // crosses later.
        d.summary = "foreground present from frame 0: a person standing then leaving, another walking out";
        d.warmup_frames = 0;
        const RoomMaterials m = base_room(d);
        d.walkers.push_back(walker_with(m, m.shirt_green, {{0, 0.3, 2.8}, {70, 0.3, 2.8}, {130, 2.7, 2.8}}));
        d.walkers.push_back(walker_with(m, m.shirt_red, {{0, -0.5, 1.9}, {48, -2.4, 1.9}}));
        add_crossing(d, m, m.shirt_stripes, 3.5, 2.6, -2.6, 120);
    } else if (name == "wall_panel" || name == "double_camouflage" || name == "panel_light_switch") {
        // True depth camouflage (SBM-RGBD's sense): a striped red poster board
        // slides along the bare back wall at 3.5 m, its face 2 cm (one
        // sigma_z there) in front of the wall, so depth cannot see it; in
        // double_camouflage it wears the wall's own paint; in
        // panel_light_switch both ceiling lights go off while it moves.
        const double back = 3.5;
        const RoomMaterials m = base_room(d, back, false);
        WallPanel w;
        w.width = 0.7;
        w.height = 0.5;
        w.centre_y = 1.1;
        w.offset = 0.02;
        w.x0 = -2.0;
        w.x1 = 2.0;
        w.f0 = 60;
        w.f1 = 180;
        if (name == "double_camouflage") {
            d.summary = "a board in the back wall's paint sliding 2 cm (1 sigma_z) in front of it, at 3.5 m";
            w.material = wall_paint(d, m, 41);
        } else {
            w.material = d.add_material(mat(Pattern::stripes, {0.55, 0.14, 0.10}, {0.45, 0.40, 0.12}, 6.0, 0.0, 42));
            d.summary = "a red poster board sliding 2 cm (1 sigma_z) in front of the back wall at 3.5 m";
        }
        if (name == "panel_light_switch") {
            d.summary += "; both ceiling lights off at 100, on at 150";
            d.lights[0].schedule = steps({{0, 1.0}, {100, 0.0}, {150, 1.0}});
            d.lights[1].schedule = steps({{0, 1.0}, {100, 0.0}, {150, 1.0}});
        }
        add_wall_panel(d, back, w);
    } else {
        throw std::invalid_argument("synth::make_preset: unknown preset '" + name + "'");
    }
    return d;
}

}  // namespace synth
}  // namespace rgbdgmm
