// rgbdgmm/synth/scene.hpp - renders a synthetic scene into what a Kinect v1
// delivers: an 8-bit BGR colour image, a 16-bit depth image in millimetres
// (0 = no reading), plus exact ground truth in the colour frame.
//
//   synth::SceneConfig cfg;             // preset "ordinary", 320x240, seed 1
//   synth::Scene scene(cfg);
//   for (int i = 0; i < scene.frame_count(); ++i) {
//       synth::SyntheticFrame f = scene.render(i);   // pure function of (cfg, i)
//   }
//
// Physics, in the order it is applied:
//  * Geometry: analytic ray casting through each pixel centre (no
//    supersampling); colour and depth cameras placed by the calibration (about
//    2 cm apart for the Kinect v1 default), IR projector 7.5 cm beside the IR
//    camera on the colour camera's side.
//  * Colour: Lambertian reflectance x (ambient + point lights with 1/d^2 and
//    cos falloff and hard cast shadows), times an auto-exposure gain that
//    moves in 1/8-stop steps, plus shot + read noise, then gamma 2 (sqrt);
//    or, where the description asks, the noise added in grey levels after
//    the encoding (SceneDescription::colour_noise, colour_noise_in_levels).
//  * Depth: the Kinect v1 measures disparity d = f b / z (f the IR camera's
//    focal length at 640 px, b = 7.5 cm projector baseline) in steps of 1/8
//    px, so z steps grow as z^2 / (8 f b) (2.8 mm at 1 m, 7 cm at 5 m).
//    Disparity noise is chosen so that, with the quantisation, sigma_z =
//    1.6e-3 z^2 m (Khoshelham & Elberink 2012: ~4 cm at 5 m). No reading
//    where the projector cannot see the point (its shadow), where neighbours
//    jump in depth (edges), on dark or shiny materials, at grazing incidence,
//    and outside [0.5, 4.5] m.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rgbdgmm/calibration.hpp"
#include "rgbdgmm/synth/animate.hpp"
#include "rgbdgmm/synth/description.hpp"
#include "rgbdgmm/synth/geometry.hpp"
#include "rgbdgmm/synth/math.hpp"
#include "rgbdgmm/synth/presets.hpp"

namespace rgbdgmm {
namespace synth {

/// rgbdgmm::kinect_v1_calibration() (published Kinect v1 figures at 640x480:
/// depth fx 594.2, colour fx 529.2, colour camera ~2 cm to the side, a
/// one-degree rotation) with the distortion set to zero: the generator
/// renders ideal pinhole images.
inline Calibration kinect_v1_reference_calibration()
{
    Calibration c = kinect_v1_calibration();
    c.depth.k1 = c.depth.k2 = c.depth.p1 = c.depth.p2 = c.depth.k3 = 0.0;
    c.colour.k1 = c.colour.k2 = c.colour.p1 = c.colour.p2 = c.colour.k3 = 0.0;
    return c;
}

/// The colour sensor's noise in linear units at colour_noise 1: variance =
/// colour_shot_noise * signal + colour_read_noise^2.
constexpr double colour_shot_noise = 4e-4;
constexpr double colour_read_noise = 2e-3;

/// The colour noise, in 8-bit grey levels after the gamma-2 encoding, at
/// mid-grey (0.18 linear) for a description's colour_noise: what a family
/// scene's "sensor noise of s levels" means.
inline double colour_noise_at_mid_grey(double colour_noise = 1.0)
{
    const double v = 0.18;
    const double sigma = colour_noise * std::sqrt(colour_shot_noise * v + colour_read_noise * colour_read_noise);
    return 255.0 * sigma / (2.0 * std::sqrt(v));
}

struct SceneConfig {
    std::string preset = "ordinary";  ///< see preset_names()
    int width = 320;                  ///< colour (and depth) image size
    int height = 240;
    std::uint64_t seed = 1;  ///< sensor noise and dropouts; the scene itself does not change with it
    int frames = 0;          ///< 0 = the preset's default
    /// Depth rendered in the colour camera's geometry (as OpenNI's
    /// registration mode delivers it) instead of the depth camera's.
    bool registered = false;
    /// Calibration at its own resolution; intrinsics are rescaled to
    /// width x height, distortion is ignored.
    Calibration calibration = kinect_v1_reference_calibration();
    int threads = 0;  ///< 0 = hardware threads (at most 8); never changes the output
    double min_range_m = 0.5;
    double max_range_m = 4.5;
    double projector_baseline_m = 0.075;
    /// sigma_z = depth_noise_coefficient * z^2 (metres), quantisation included.
    double depth_noise_coefficient = 1.6e-3;
};

struct SyntheticFrame {
    int index = 0;
    int width = 0, height = 0;
    std::vector<std::uint8_t> bgr;  ///< width*height*3, B G R
    int depth_width = 0, depth_height = 0;
    std::vector<std::uint16_t> depth_mm;  ///< depth grid (colour grid when registered); 0 = no reading
    std::vector<std::uint8_t> ground_truth;  ///< colour grid, synth::label values
    std::vector<std::uint8_t> roi;           ///< colour grid, 255 inside the region of interest
    double exposure_gain = 1.0;
    bool registered = false;
};

/// What the colour camera's ray through a pixel meets (for tests and tools).
struct RayQuery {
    bool hit = false;
    double distance = 0.0;  ///< metres along the ray
    Vec3 point{};
    Vec3 normal{};
    int material = 0;
    bool foreground = false;
};

class Scene {
public:
    explicit Scene(const SceneConfig& config) : Scene(config, make_preset(config.preset)) {}

    Scene(const SceneConfig& config, SceneDescription description)
        : cfg_(config), desc_(std::move(description))
    {
        if (cfg_.width < 1 || cfg_.height < 1) throw std::invalid_argument("synth::Scene: empty image size");
        frames_ = cfg_.frames > 0 ? cfg_.frames : desc_.default_frames;
        if (frames_ < 1) frames_ = 1;
        setup_cameras();
        compute_exposure();
    }

    int frame_count() const { return frames_; }
    int width() const { return cfg_.width; }
    int height() const { return cfg_.height; }
    int depth_width() const { return cfg_.width; }
    int depth_height() const { return cfg_.height; }
    const SceneConfig& config() const { return cfg_; }
    const SceneDescription& description() const { return desc_; }

    /// The calibration at the output resolution, distortion zero, depth in
    /// millimetres. When registered, depth intrinsics equal the colour ones
    /// and the depth->colour motion is the identity.
    const Calibration& calibration() const { return calib_; }

    /// The auto-exposure gain applied to frame i.
    double exposure_gain(int i) const { return gains_.at(static_cast<std::size_t>(i)); }

    /// Colour camera ray through colour pixel (x, y) (pixel centres at integers).
    RayQuery trace_colour(int frame, double x, double y) const
    {
        return trace(frame, detail::Ray(colour_.centre, ray_dir(colour_, x, y)));
    }

    /// What the depth grid's ray through pixel (x, y) meets; `distance` is
    /// along the ray, `point` in the world (noise-free truth).
    RayQuery trace_depth(int frame, double x, double y) const
    {
        return trace(frame, detail::Ray(depth_ray_origin(), depth_ray(x, y)));
    }

    /// What ray r meets in frame `frame`.
    RayQuery trace(int frame, const detail::Ray& r) const
    {
        detail::FrameGeometry g;
        detail::build_frame(g, desc_, frame);
        detail::Hit h;
        RayQuery q;
        if (!g.closest(r, h)) return q;
        q.hit = true;
        q.distance = h.t;
        q.point = r.o + r.d * h.t;
        q.normal = h.normal;
        q.material = h.material;
        q.foreground = h.foreground;
        return q;
    }

    /// Distance of a world point in front of the IR camera along its axis
    /// (what the sensor measures), and the same for the colour camera.
    double ir_z(Vec3 p) const { return dot(p - ir_.centre, ir_.cz); }
    double colour_z(Vec3 p) const { return dot(p - colour_.centre, colour_.cz); }
    Vec3 colour_ray(double x, double y) const { return ray_dir(colour_, x, y); }

    /// World positions of the three devices (for tests and tools).
    Vec3 ir_camera_position() const { return ir_.centre; }
    Vec3 colour_camera_position() const { return colour_.centre; }
    Vec3 projector_position() const { return projector_; }
    /// Depth-grid pixel (x, y) ray direction in the world (depth camera, or
    /// colour camera when registered).
    Vec3 depth_ray(double x, double y) const { return ray_dir(cfg_.registered ? colour_ : ir_, x, y); }
    Vec3 depth_ray_origin() const { return cfg_.registered ? colour_.centre : ir_.centre; }

    SyntheticFrame render(int i) const
    {
        if (i < 0 || i >= frames_) throw std::out_of_range("synth::Scene::render: frame index out of range");
        detail::FrameGeometry g;
        detail::build_frame(g, desc_, i);
        const Lighting light = lighting(i);

        SyntheticFrame f;
        f.index = i;
        f.width = cfg_.width;
        f.height = cfg_.height;
        f.depth_width = depth_width();
        f.depth_height = depth_height();
        f.registered = cfg_.registered;
        f.exposure_gain = gains_[static_cast<std::size_t>(i)];
        const std::size_t n = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
        const std::size_t nd = static_cast<std::size_t>(f.depth_width) * static_cast<std::size_t>(f.depth_height);
        f.bgr.assign(n * 3, 0);
        f.ground_truth.assign(n, label::background);
        f.roi.assign(n, 0);
        f.depth_mm.assign(nd, 0);

        std::vector<std::uint8_t> fg(n, 0), shadow(n, 0);
        std::vector<double> true_z(nd, 0.0), ir_z(nd, 0.0), out_scale(nd, 0.0);
        std::vector<std::uint8_t> valid(nd, 0);

        parallel_rows(f.height, [&](int y0, int y1) { colour_rows(g, light, i, y0, y1, f, fg, shadow); });
        parallel_rows(f.depth_height,
                      [&](int y0, int y1) { depth_rows(g, i, y0, y1, true_z, ir_z, out_scale, valid); });
        parallel_rows(f.depth_height,
                      [&](int y0, int y1) { depth_finish(i, y0, y1, true_z, ir_z, out_scale, valid, f.depth_mm); });
        label_rows(f, fg, shadow);
        return f;
    }

private:
    struct Camera {
        Vec3 centre{};
        Vec3 cx{}, cy{}, cz{};  ///< camera axes in the world (right, down, forward)
        Intrinsics in;
    };
    struct Lighting {
        Vec3 ambient{};
        std::vector<Vec3> position;
        std::vector<Vec3> irradiance;  ///< colour * level, at 1 m
    };

    static Intrinsics scaled(const Intrinsics& in, int w, int h)
    {
        Intrinsics o = in;
        const double sx = static_cast<double>(w) / static_cast<double>(in.width);
        const double sy = static_cast<double>(h) / static_cast<double>(in.height);
        o.width = w;
        o.height = h;
        o.fx = in.fx * sx;
        o.fy = in.fy * sy;
        o.cx = (in.cx + 0.5) * sx - 0.5;  // pixel centres at integers: scale pixel edges
        o.cy = (in.cy + 0.5) * sy - 0.5;
        o.k1 = o.k2 = o.p1 = o.p2 = o.k3 = 0.0;
        return o;
    }

    static Vec3 ray_dir(const Camera& c, double x, double y)
    {
        const double u = (x - c.in.cx) / c.in.fx, v = (y - c.in.cy) / c.in.fy;
        return normalize(c.cx * u + c.cy * v + c.cz);
    }

    void setup_cameras()
    {
        const Calibration& nat = cfg_.calibration;
        // Disparity is measured on the IR sensor at its native resolution,
        // whatever size the output images have.
        sensor_focal_ = nat.depth.fx * 640.0 / static_cast<double>(nat.depth.width > 0 ? nat.depth.width : 640);
        const double p = desc_.rig.pitch, yw = desc_.rig.yaw;
        ir_.centre = desc_.rig.position;
        ir_.cz = Vec3(dsin(yw) * dcos(p), -dsin(p), dcos(yw) * dcos(p));
        ir_.cx = Vec3(dcos(yw), 0.0, -dsin(yw));
        ir_.cy = cross(ir_.cx, ir_.cz);
        ir_.in = scaled(nat.depth, cfg_.width, cfg_.height);
        // P_colour = R P_depth + t  =>  colour centre at -R^T t in the depth
        // frame, colour axes (columns of R^T) = rows of R.
        const Eigen::Matrix3d& R = nat.rotation;
        const Eigen::Vector3d& t = nat.translation;
        auto to_world = [&](double a, double b, double c) { return ir_.cx * a + ir_.cy * b + ir_.cz * c; };
        const Eigen::Vector3d cc = -(R.transpose() * t);
        colour_.centre = ir_.centre + to_world(cc.x(), cc.y(), cc.z());
        colour_.cx = to_world(R(0, 0), R(0, 1), R(0, 2));
        colour_.cy = to_world(R(1, 0), R(1, 1), R(1, 2));
        colour_.cz = to_world(R(2, 0), R(2, 1), R(2, 2));
        colour_.in = scaled(nat.colour, cfg_.width, cfg_.height);
        const double side = cc.x() > 0.0 ? 1.0 : -1.0;
        projector_ = ir_.centre + ir_.cx * (side * cfg_.projector_baseline_m);

        calib_ = nat;
        calib_.colour = colour_.in;
        calib_.depth_unit_mm = 1.0;
        if (cfg_.registered) {
            calib_.depth = colour_.in;
            calib_.rotation = Eigen::Matrix3d::Identity();
            calib_.translation = Eigen::Vector3d::Zero();
        } else {
            calib_.depth = ir_.in;
        }
        // Disparity noise: total disparity sigma is coefficient * f * b
        // (sigma_z = z^2 sigma_d / (f b)); the 1/8 px quantisation supplies
        // (1/8)^2/12 of its variance, the rest is random.
        const double total = cfg_.depth_noise_coefficient * sensor_focal_ * cfg_.projector_baseline_m;
        const double quant = (1.0 / 8.0) * (1.0 / 8.0) / 12.0;
        disparity_sigma_ = total * total > quant ? std::sqrt(total * total - quant) : 0.0;
    }

    Lighting lighting(int frame) const
    {
        Lighting l;
        l.ambient = desc_.ambient * desc_.ambient_schedule.level(frame);
        for (const Light& s : desc_.lights) {
            const double v = s.schedule.level(frame);
            if (v <= 0.0) continue;
            l.position.push_back(s.position);
            l.irradiance.push_back(s.colour * v);
        }
        return l;
    }

    /// Reflectance of a material at a point in its object's coordinates.
    static Vec3 albedo(const Material& m, Vec3 q)
    {
        switch (m.pattern) {
        case Pattern::plain:
            return m.base * (0.96 + 0.08 * value_noise(q * 40.0, m.salt));
        case Pattern::plaster:
            return lerp(m.base, m.alt, fbm2(q * m.scale, m.salt)) * (0.97 + 0.06 * value_noise(q * 60.0, m.salt + 9));
        case Pattern::wood: {
            const double r = std::sqrt(q.y * q.y + q.z * q.z) * m.scale +
                             1.5 * value_noise(Vec3(q.x * 1.2, q.y * 4.0, q.z * 4.0), m.salt);
            const double ring = fract(r);
            return lerp(m.base, m.alt, ring * ring) * (0.94 + 0.12 * value_noise(Vec3(q.x * 3.0, q.y * 80.0, q.z * 80.0), m.salt + 3));
        }
        case Pattern::tiles: {
            const double u = q.x / m.scale, v = q.z / m.scale;
            const double fu = fract(u), fv = fract(v), grout = 0.012 / m.scale;
            if (fu < grout || fv < grout) return m.alt;
            const double tile = lattice(static_cast<std::int64_t>(std::floor(u)), static_cast<std::int64_t>(std::floor(v)), 0, m.salt);
            return m.base * ((0.88 + 0.24 * tile) * (0.95 + 0.1 * value_noise(q * 12.0, m.salt + 5)));
        }
        case Pattern::stripes: {
            const Vec3 c = fract(q.x * m.scale) < 0.5 ? m.base : m.alt;
            return c * (0.95 + 0.1 * value_noise(q * 30.0, m.salt));
        }
        case Pattern::checker: {
            const double s = m.scale;
            const auto i = static_cast<std::int64_t>(std::floor(q.x * s));
            const auto j = static_cast<std::int64_t>(std::floor(q.y * s * 0.25));  // cells 4x taller
            const auto k = static_cast<std::int64_t>(std::floor(q.z * s));
            return lerp(m.base, m.alt, lattice(i, j, k, m.salt)) * (0.95 + 0.1 * value_noise(q * 25.0, m.salt + 1));
        }
        }
        return m.base;
    }

    static double luminance(Vec3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

    /// Shades a colour-camera hit: linear radiance, and whether foreground
    /// solids darken it by more than 20 % (the ground truth's shadow label).
    Vec3 shade(const detail::FrameGeometry& g, const Lighting& l, const detail::Ray& r, const detail::Hit& h,
               bool& in_fg_shadow) const
    {
        const Vec3 p = r.o + r.d * h.t;
        Vec3 n = h.normal;
        if (dot(n, r.d) > 0.0) n = -n;
        const Vec3 lifted = p + n * 2e-4;
        Vec3 e = l.ambient, e_free = l.ambient;
        for (std::size_t k = 0; k < l.position.size(); ++k) {
            const Vec3 to = l.position[k] - lifted;
            const double d2 = dot(to, to), d = std::sqrt(d2);
            const double c = dot(n, to) / d;
            if (c <= 0.0) continue;
            const detail::Ray s(lifted, to * (1.0 / d));
            bool bg, fg;
            g.occlusion(s, 1e-9, d, bg, fg);
            if (bg) continue;
            const Vec3 add = l.irradiance[k] * (c / d2);
            e_free = e_free + add;
            if (!fg) e = e + add;
        }
        in_fg_shadow = !h.foreground && luminance(e) < 0.8 * luminance(e_free);
        const Material& m = desc_.materials[static_cast<std::size_t>(h.material)];
        return mul(albedo(m, p - h.anchor), e);
    }

    /// Mean luminance of a noise-free 16x12 thumbnail at gain 1, per frame;
    /// the auto-exposure meters it with one frame of latency, re-evaluating
    /// every second frame and moving one 1/8 stop per step when the metered
    /// value is off target (0.18 linear) by more than 1/4 stop.
    void compute_exposure()
    {
        gains_.assign(static_cast<std::size_t>(frames_), desc_.exposure);
        if (!desc_.auto_exposure) return;
        const int tw = 16, th = 12;
        Camera c = colour_;
        c.in = scaled(cfg_.calibration.colour, tw, th);
        std::vector<double> meter(static_cast<std::size_t>(frames_), 0.0);
        for (int i = 0; i < frames_; ++i) {
            detail::FrameGeometry g;
            detail::build_frame(g, desc_, i);
            const Lighting l = lighting(i);
            double sum = 0.0;
            for (int y = 0; y < th; ++y)
                for (int x = 0; x < tw; ++x) {
                    const detail::Ray r(c.centre, ray_dir(c, x, y));
                    detail::Hit h;
                    if (!g.closest(r, h)) continue;
                    bool sh;
                    sum += luminance(shade(g, l, r, h, sh));
                }
            meter[static_cast<std::size_t>(i)] = sum / static_cast<double>(tw * th);
        }
        const double step = std::sqrt(std::sqrt(std::sqrt(2.0)));  // 2^(1/8)
        const double band = std::sqrt(std::sqrt(2.0));              // 2^(1/4)
        const double target = 0.18;
        auto gain_of = [&](int e) {
            double gg = 1.0;
            for (int k = 0; k < (e < 0 ? -e : e); ++k) gg = e < 0 ? gg / step : gg * step;
            return gg;
        };
        // Start settled: the index whose gain brings frame 0 nearest the target.
        int ev = 0;
        const double m0 = meter[0] > 1e-6 ? meter[0] : 1e-6;
        while (ev < 40 && m0 * gain_of(ev + 1) < target) ++ev;
        while (ev > -24 && m0 * gain_of(ev) > target) --ev;
        for (int i = 0; i < frames_; ++i) {
            if (i >= 1 && i % 2 == 0) {
                const double metered = meter[static_cast<std::size_t>(i - 1)] * gain_of(ev);
                if (metered > target * band && ev > -24) --ev;
                else if (metered < target / band && ev < 40) ++ev;
            }
            gains_[static_cast<std::size_t>(i)] = desc_.exposure * gain_of(ev);
        }
    }

    template <class F>
    void parallel_rows(int rows, F&& fn) const
    {
        int t = cfg_.threads;
        if (t <= 0) t = static_cast<int>(std::thread::hardware_concurrency());
        t = std::max(1, std::min({t, 8, rows}));
        if (t == 1) {
            fn(0, rows);
            return;
        }
        std::vector<std::thread> pool;
        for (int k = 0; k < t; ++k) {
            const int y0 = rows * k / t, y1 = rows * (k + 1) / t;
            pool.emplace_back([&fn, y0, y1] { fn(y0, y1); });
        }
        for (auto& th : pool) th.join();
    }

    std::uint64_t key(int frame) const { return mix64(cfg_.seed ^ 0x5EEDu) ^ static_cast<std::uint64_t>(frame); }

    void colour_rows(const detail::FrameGeometry& g, const Lighting& l, int frame, int y0, int y1, SyntheticFrame& f,
                     std::vector<std::uint8_t>& fg, std::vector<std::uint8_t>& shadow) const
    {
        const double gain = gains_[static_cast<std::size_t>(frame)];
        const std::uint64_t fk = key(frame);
        // Sensor noise in linear units: variance = shot * signal + read^2,
        // about 2.5 grey levels at mid-grey after gamma.
        const double shot = colour_shot_noise * desc_.colour_noise * desc_.colour_noise;
        const double read = colour_read_noise * desc_.colour_noise;
        const double levels_sigma = colour_noise_at_mid_grey(desc_.colour_noise);
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < f.width; ++x) {
                const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(f.width) + static_cast<std::size_t>(x);
                const detail::Ray r(colour_.centre, ray_dir(colour_, x, y));
                detail::Hit h;
                Vec3 rad;
                bool sh = false;
                if (g.closest(r, h)) {
                    rad = shade(g, l, r, h, sh);
                    fg[idx] = h.foreground ? 1 : 0;
                }
                shadow[idx] = sh ? 1 : 0;
                const double ch[3] = {rad.z, rad.y, rad.x};  // B, G, R
                const std::uint64_t ph = hash4(fk, idx, 1, 0);
                for (int c = 0; c < 3; ++c) {
                    const double v = ch[c] * gain;
                    const double g = gauss4(mix64(ph + static_cast<std::uint64_t>(c)));
                    double enc;
                    if (desc_.colour_noise_in_levels) {
                        enc = std::sqrt(clamp01(v)) * 255.0 + levels_sigma * g + 0.5;
                        enc = enc < 0.0 ? 0.0 : enc;
                    } else {
                        const double sigma = std::sqrt(shot * (v > 0.0 ? v : 0.0) + read * read);
                        enc = std::sqrt(clamp01(v + sigma * g)) * 255.0 + 0.5;
                    }
                    f.bgr[idx * 3 + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(enc >= 255.0 ? 255.0 : enc);
                }
            }
    }

    void depth_rows(const detail::FrameGeometry& g, int frame, int y0, int y1, std::vector<double>& true_z,
                    std::vector<double>& ir_z, std::vector<double>& out_scale, std::vector<std::uint8_t>& valid) const
    {
        const Camera& cam = cfg_.registered ? colour_ : ir_;
        const int w = cfg_.width;
        const std::uint64_t fk = key(frame);
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
                const detail::Ray r(cam.centre, ray_dir(cam, x, y));
                detail::Hit h;
                if (!g.closest(r, h)) continue;
                const Vec3 p = r.o + r.d * h.t;
                const double zc = dot(p - cam.centre, cam.cz);
                const double zi = dot(p - ir_.centre, ir_.cz);
                true_z[idx] = zc;
                ir_z[idx] = zi;
                out_scale[idx] = zi > 0.0 ? zc / zi : 0.0;
                bool ok = zi >= cfg_.min_range_m && zi <= cfg_.max_range_m;
                // Grazing incidence (beyond ~84 deg): the speckle smears out.
                Vec3 n = h.normal;
                const Vec3 to_ir = normalize(ir_.centre - p);
                if (ok && std::fabs(dot(n, to_ir)) < 0.1) ok = false;
                if (dot(n, to_ir) < 0.0) n = -n;
                const Material& m = desc_.materials[static_cast<std::size_t>(h.material)];
                if (ok && m.ir_dropout > 0.0 && uniform53(hash4(fk, idx, 11, 0)) < m.ir_dropout) ok = false;
                const Vec3 lifted = p + n * 2e-4;
                auto visible_from = [&](Vec3 from) {
                    const Vec3 to = from - lifted;
                    const double d = length(to);
                    const detail::Ray s(lifted, to * (1.0 / d));
                    bool bg, fg;
                    g.occlusion(s, 1e-9, d, bg, fg);
                    return !bg && !fg;
                };
                // The projector must light the point (else: projector shadow);
                // registered output also needs the IR camera to see it.
                if (ok && !visible_from(projector_)) ok = false;
                if (ok && cfg_.registered && !visible_from(ir_.centre)) ok = false;
                valid[idx] = ok ? 1 : 0;
            }
    }

    void depth_finish(int frame, int y0, int y1, const std::vector<double>& true_z, const std::vector<double>& ir_z,
                      const std::vector<double>& out_scale, const std::vector<std::uint8_t>& valid,
                      std::vector<std::uint16_t>& out) const
    {
        const int w = cfg_.width, h = cfg_.height;
        const std::uint64_t fk = key(frame);
        const double fb = sensor_focal_ * cfg_.projector_baseline_m;
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
                if (!valid[idx]) continue;
                // Depth edges: the correlation window straddles two surfaces;
                // a jump over 4 % to a 4-neighbour loses the reading with
                // probability 0.85 (ragged, as on the device).
                const double z = true_z[idx];
                bool edge = false;
                const int nx[4] = {x - 1, x + 1, x, x};
                const int ny[4] = {y, y, y - 1, y + 1};
                for (int k = 0; k < 4 && !edge; ++k) {
                    if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
                    const double zn = true_z[static_cast<std::size_t>(ny[k]) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx[k])];
                    if (zn <= 0.0 || std::fabs(zn - z) > 0.04 * z) edge = true;
                }
                if (edge && uniform53(hash4(fk, idx, 12, 0)) < 0.85) continue;
                const double disparity = fb / ir_z[idx] + disparity_sigma_ * gauss4(hash4(fk, idx, 13, 0));
                const double q = std::floor(disparity * 8.0 + 0.5) / 8.0;
                if (q <= 0.0) continue;
                const double zm = fb / q * out_scale[idx];
                const double mm = std::floor(zm * 1000.0 + 0.5);
                out[idx] = static_cast<std::uint16_t>(mm > 65535.0 ? 65535.0 : (mm < 0.0 ? 0.0 : mm));
            }
    }

    void label_rows(SyntheticFrame& f, const std::vector<std::uint8_t>& fg, const std::vector<std::uint8_t>& shadow) const
    {
        const int w = f.width, h = f.height;
        const RoiRect& roi = desc_.roi;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
                const double u = (x + 0.5) / w, v = (y + 0.5) / h;
                const bool inside = u >= roi.x0 && u < roi.x1 && v >= roi.y0 && v < roi.y1;
                f.roi[idx] = inside ? 255 : 0;
                std::uint8_t lab = label::background;
                if (!inside) {
                    lab = label::outside_roi;
                } else if (fg[idx]) {
                    lab = label::foreground;
                } else {
                    bool near_fg = false;
                    if (x > 0 && fg[idx - 1]) near_fg = true;
                    if (x + 1 < w && fg[idx + 1]) near_fg = true;
                    if (y > 0 && fg[idx - static_cast<std::size_t>(w)]) near_fg = true;
                    if (y + 1 < h && fg[idx + static_cast<std::size_t>(w)]) near_fg = true;
                    if (near_fg) lab = label::unknown;
                    else if (shadow[idx]) lab = label::shadow;
                }
                f.ground_truth[idx] = lab;
            }
    }

    SceneConfig cfg_;
    SceneDescription desc_;
    int frames_ = 0;
    Camera ir_, colour_;
    Vec3 projector_{};
    Calibration calib_;
    double sensor_focal_ = 594.2;
    double disparity_sigma_ = 0.0;
    std::vector<double> gains_;
};

}  // namespace synth
}  // namespace rgbdgmm
