// rgbdgmm/synth/description.hpp - the data that describes a synthetic scene:
// room, furniture, foreground walkers and props, lights, camera rig. Presets
// (presets.hpp) fill one in; users may build or edit one themselves and hand
// it to synth::Scene.
//
// World frame: metres, x to the right, y up (floor at room.min.y), z away from
// the camera. Time is the frame index at 30 frames/s.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rgbdgmm/synth/math.hpp"

namespace rgbdgmm {
namespace synth {

/// Ground-truth labels, as in CDnet 2014 / SBM-RGBD.
namespace label {
constexpr std::uint8_t background = 0;
constexpr std::uint8_t shadow = 50;        ///< background darkened by a foreground cast shadow
constexpr std::uint8_t outside_roi = 85;   ///< not evaluated
constexpr std::uint8_t unknown = 170;      ///< one-pixel band just outside foreground boundaries
constexpr std::uint8_t foreground = 255;   ///< a foreground surface is nearest along the colour ray
}  // namespace label

/// Procedural solid textures, evaluated at the hit point in the object's own
/// coordinates (so a texture moves with its object).
enum class Pattern {
    plain,    ///< base colour with a faint grain
    plaster,  ///< base..alt mottled by two octaves of value noise of period 1/scale m
    wood,     ///< growth rings around the x axis, ring spacing 1/scale m, base..alt
    tiles,    ///< square tiles of side `scale` m on the x-z plane, alt-coloured grout
    stripes,  ///< vertical stripes along x, period 1/scale m, base / alt
    checker   ///< 3-D cells 1/scale m wide, 4/scale m tall, each a random mix of base and alt (book spines)
};

/// A Lambertian material. Colours are linear reflectances in [0, 1] (R, G, B).
struct Material {
    Pattern pattern = Pattern::plain;
    Vec3 base{0.5, 0.5, 0.5};
    Vec3 alt{0.4, 0.4, 0.4};
    double scale = 1.0;
    /// Probability that the depth sensor gets no reading on this material:
    /// the IR speckle is lost on dark (absorbing) and shiny (specular) surfaces.
    double ir_dropout = 0.0;
    std::uint64_t salt = 1;  ///< texture noise seed (fixed per material, not per scene seed)
};

enum class Shape { sphere, capsule, box };

/// One analytic solid. sphere: centre a, radius. capsule: segment a-b, radius.
/// box: centre a, half extents `half`, turned by `yaw` radians about the vertical.
struct Solid {
    Shape shape = Shape::sphere;
    Vec3 a{};
    Vec3 b{};
    double radius = 0.1;
    Vec3 half{0.1, 0.1, 0.1};
    double yaw = 0.0;
    int material = 0;
};

/// Position offset of a prop at a frame; linear between keys, held before the
/// first and after the last.
struct Keyframe {
    int frame = 0;
    Vec3 offset{};
};

/// A rigid object: static furniture (foreground = false, empty path) or a
/// moving / placed object. A foreground prop exists from `appear` to `vanish`
/// (inclusive, -1 = always) and is labelled foreground for all of that time,
/// including after it has stopped (SBM-RGBD "intermittent motion").
struct Prop {
    Solid solid;
    bool foreground = false;
    std::vector<Keyframe> path;
    int appear = -1;
    int vanish = -1;
};

/// Where a walker's feet are at a frame (x, z on the floor). A walker exists
/// from its first key's frame to its last key's frame; it walks in straight
/// lines between keys and stands where consecutive keys coincide.
struct WalkKey {
    int frame = 0;
    double x = 0.0;
    double z = 0.0;
};

/// An articulated person (about 1.75 m tall with scale 1): head, hair,
/// neck, torso, pelvis, upper arms, forearms, thighs, shins, feet as spheres
/// and capsules, animated by a walking cycle whose phase follows the
/// distance walked (stride 1.4 m per cycle) and whose amplitude follows speed.
struct Walker {
    std::vector<WalkKey> path;
    int shirt = 0, trousers = 0, skin = 0, hair = 0, shoes = 0;  ///< material indices
    double scale = 1.0;
    /// Facing (radians about the vertical, 0 = towards +x) while standing
    /// with no walking direction known; NaN-free default faces the camera.
    double standing_yaw = -0.5 * kPi;
};

/// A curtain: vertical folds (overlapping capsules) hung at the top and
/// swaying gently at the bottom. Background in the ground truth.
struct Curtain {
    double x0 = 1.0, x1 = 2.0;  ///< horizontal extent
    double z = 4.0;             ///< plane it hangs in
    double y0 = 0.2, y1 = 2.5;  ///< bottom and top
    int folds = 8;
    double sway = 0.03;         ///< bottom amplitude, metres
    double period = 90.0;       ///< frames per sway cycle
    int material = 0;
};

/// A brightness schedule: piecewise-linear (or stepped) keys times a slow
/// sinusoid, plus a per-frame flicker.
struct Schedule {
    std::vector<std::pair<int, double>> keys;  ///< (frame, level); empty = 1
    bool steps = false;                        ///< hold each key's level until the next (switching)
    double wave_amplitude = 0.0;               ///< relative: level *= 1 + a sin(2 pi f/period + phase)
    double wave_period = 100.0;
    double wave_phase = 0.0;
    double flicker = 0.0;  ///< relative per-frame random jitter (uniform +-flicker)
    std::uint64_t salt = 7;

    double level(int frame) const
    {
        double v = 1.0;
        if (!keys.empty()) {
            if (frame <= keys.front().first) {
                v = keys.front().second;
            } else if (frame >= keys.back().first) {
                v = keys.back().second;
            } else {
                for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
                    if (frame >= keys[k].first && frame < keys[k + 1].first) {
                        if (steps) {
                            v = keys[k].second;
                        } else {
                            const double s = static_cast<double>(frame - keys[k].first) /
                                             static_cast<double>(keys[k + 1].first - keys[k].first);
                            v = keys[k].second + (keys[k + 1].second - keys[k].second) * s;
                        }
                        break;
                    }
                }
            }
        }
        if (wave_amplitude != 0.0)
            v *= 1.0 + wave_amplitude * dsin(2.0 * kPi * static_cast<double>(frame) / wave_period + wave_phase);
        if (flicker != 0.0)
            v *= 1.0 + flicker * (2.0 * uniform53(hash4(salt, static_cast<std::uint64_t>(frame), 3, 5)) - 1.0);
        return v < 0.0 ? 0.0 : v;
    }
};

/// A point light: irradiance colour * level / distance^2 * cos(incidence),
/// with cast shadows.
struct Light {
    Vec3 position{0.0, 2.4, 2.0};
    Vec3 colour{1.0, 1.0, 1.0};
    Schedule schedule;
};

/// The room is the inside of an axis-aligned box; its six faces are floor,
/// ceiling and walls, each with a material.
struct Room {
    Vec3 min{-2.6, 0.0, -0.6};
    Vec3 max{2.6, 2.6, 4.3};
    int floor = 0, ceiling = 0, left = 0, right = 0, back = 0, front = 0;
};

/// Pose of the depth (IR) camera in the world; the colour camera and the IR
/// projector are placed relative to it by the calibration.
struct Rig {
    Vec3 position{0.0, 1.25, 0.0};
    double pitch = 10.0 * kPi / 180.0;  ///< downwards tilt, radians
    double yaw = 0.0;                   ///< turn to the right, radians
};

/// Region of interest as fractions of the colour image [x0, x1) x [y0, y1).
struct RoiRect {
    double x0 = 0.0, y0 = 0.0, x1 = 1.0, y1 = 1.0;
};

struct SceneDescription {
    std::string name;
    std::string summary;
    int default_frames = 200;
    int warmup_frames = 0;  ///< frames with no foreground at the start (documentation, checked by tests)
    std::vector<Material> materials;
    Room room;
    std::vector<Prop> props;
    std::vector<Walker> walkers;
    std::vector<Curtain> curtains;
    std::vector<Light> lights;
    Vec3 ambient{0.08, 0.08, 0.08};  ///< irradiance from all directions, no shadows
    Schedule ambient_schedule;
    Rig rig;
    bool auto_exposure = true;
    double exposure = 1.0;  ///< fixed gain when auto_exposure is off
    /// Scales the colour sensor's shot and read noise together: 1 gives
    /// about 2.6 grey levels at mid-grey (colour_noise_at_mid_grey).
    double colour_noise = 1.0;
    /// Adds the noise in grey levels after the encoding, the same at every
    /// brightness (colour_noise_at_mid_grey levels), instead of in linear
    /// light before it: a simpler camera model some renderers use.
    bool colour_noise_in_levels = false;
    RoiRect roi;

    int add_material(const Material& m)
    {
        materials.push_back(m);
        return static_cast<int>(materials.size()) - 1;
    }
};

}  // namespace synth
}  // namespace rgbdgmm
