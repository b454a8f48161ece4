// rgbdgmm/registration.hpp - depth-to-colour registration on the host: the
// derived float constants, the undistortion lookup table, the host loops of
// the kernel passes of kernel/registration.h on row bands
// (RegistrationPasses), and the scalar reference that runs them over whole
// images.
//
// What it does. Every depth pixel with a reading is back-projected along its
// undistorted ray (a lookup table computed once here), moved into the colour
// camera by R, t, projected with the colour camera's distortion and rounded
// to a colour pixel by rgbdgmm_reg_round_pixel. Where several samples land on
// one colour pixel the nearest wins (smallest depth in the colour camera; on
// an exact tie, the smallest depth-pixel index), decided by integer minima,
// so every processing order and every backend gives the same bytes. Colour
// pixels that receive no sample are "no reading": depth 0, label 0, margin
// -1. Optionally the resolve pass fills one-pixel cracks from two opposite
// neighbours at similar depth, reading only the scatter's output (see
// rgbdgmm_reg_crack_source); it is skipped for identity calibrations.
//
// Two orders of work, and their trade-off:
//  (a) model depth in the depth camera's grid, then register the depth
//      foreground (run(), the paper's order, section III.C). The depth
//      mixture sees every depth pixel exactly as the sensor measured it, at
//      the same place every frame, so its per-pixel history is as stable as
//      the sensor; registration runs on its output each frame (cost below)
//      and the foreground inherits the mapping's holes (occlusion shadows
//      behind near objects, cracks where the colour camera magnifies).
//  (b) register raw depth first (register_depth()), then model depth in the
//      colour frame. Then colour and depth mixtures share one grid, state and
//      fusion are a single per-pixel pass, and the depth margin is available
//      per colour pixel without a scatter of labels. But a colour pixel's
//      depth sample can come from a different depth pixel from frame to frame
//      (depth noise moves the projection across a pixel boundary, occlusion
//      order changes), and holes/cracks change with the scene, so the depth
//      model learns a noisier, partly mixed signal and sees more "no reading"
//      pixels near depth edges. Registration costs the same per frame in both
//      orders; (b) skips the label/margin gather.
// With a calibration where is_identity() holds (already-registered data) the
// two orders coincide and the mapping is an exact copy.
//
// What a frame costs, and why. The per-sample work (rotation, perspective
// divide, a 5-coefficient distortion, two roundings) is of the order of a
// mixture's per-pixel work, so registering a frame costs about one
// depth-mixture update, shared between the projection (vectorised), the
// nearest-wins minima (a scatter: not vectorisable) and the resolve with its
// crack fill (a gather). Every pass is per pixel and independent within the
// pass, so the threaded and OpenCL backends divide it; with already-
// registered data (identity_calibration) it is a copy. Construction builds
// the lookup table (one iterative undistortion per depth pixel): build a
// Registration once per calibration. bench/bench_backends.cpp
// (host_registration) and tests/test_registration.cpp measure it.
#pragma once

#include "calibration.hpp"
#include "kernel/registration.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace rgbdgmm {

// ---------------------------------------------------------------------------
// Distortion helpers (double precision, host only).

/// Brown-Conrady distortion of a normalised point (X/Z, Y/Z) -> pixel (u, v).
inline Eigen::Vector2d distort(const Intrinsics& in, const Eigen::Vector2d& normalised)
{
    const double x = normalised.x(), y = normalised.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (in.k1 + r2 * (in.k2 + r2 * in.k3));
    const double xd = x * radial + 2.0 * in.p1 * x * y + in.p2 * (r2 + 2.0 * x * x);
    const double yd = y * radial + in.p1 * (r2 + 2.0 * y * y) + 2.0 * in.p2 * x * y;
    return {in.fx * xd + in.cx, in.fy * yd + in.cy};
}

/// Inverse of distort: pixel (u, v) -> normalised point, by a fixed number of
/// fixed-point iterations x <- (xd - tangential(x)) / radial(x) (the scheme
/// OpenCV's undistortPoints uses), stopping early only at an exact fixed
/// point, so the result is a pure function of its inputs. Convergence is slowest in the corners of strongly
/// distorted lenses: for the Kinect v1 default the depth camera's corners
/// re-distort to within 2e-4 px after 20 iterations, 1e-6 px after 30 and
/// 1e-10 px after 50 (the default); its colour camera needs 20.
inline Eigen::Vector2d undistort(const Intrinsics& in, const Eigen::Vector2d& pixel, int iterations = 50)
{
    const double xd = (pixel.x() - in.cx) / in.fx;
    const double yd = (pixel.y() - in.cy) / in.fy;
    double x = xd, y = yd;
    if (!in.has_distortion()) return {x, y};
    for (int it = 0; it < iterations; ++it) {
        const double r2 = x * x + y * y;
        const double radial = 1.0 + r2 * (in.k1 + r2 * (in.k2 + r2 * in.k3));
        const double dx = 2.0 * in.p1 * x * y + in.p2 * (r2 + 2.0 * x * x);
        const double dy = in.p1 * (r2 + 2.0 * y * y) + 2.0 * in.p2 * x * y;
        const double nx = (xd - dx) / radial, ny = (yd - dy) / radial;
        if (nx == x && ny == y) break;  // a fixed point: further steps change nothing
        x = nx;
        y = ny;
    }
    return {x, y};
}

// ---------------------------------------------------------------------------

struct RegistrationOptions {
    /// Fill one-pixel cracks in the resolve pass (pass 3).
    bool fill_cracks = true;
    /// Crack fill bridges neighbours a, b when |a - b| <= abs + rel * min(a, b).
    /// Defaults: 3 % of the depth (a Kinect's quantisation at 3 m is ~1.5 %)
    /// plus 10 mm.
    double crack_abs_mm = 10.0;
    double crack_rel = 0.03;
    /// Iterations of the host undistortion that builds the ray table.
    int undistort_iterations = 50;
    /// A ray whose re-distortion misses its pixel by more than this (pixels)
    /// did not converge; the pixel is then never mapped.
    double ray_tolerance_px = 1e-3;
    /// Samples are kept out to this factor beyond the colour image's
    /// (undistorted) field radius; see rgbdgmm_reg_params::max_r2.
    double field_margin = 1.25;
    /// With an identity calibration, copy instead of scattering (same bytes).
    bool identity_shortcut = true;
};

class Registration;

/// The registration passes of kernel/registration.h on the host, one band of
/// rows at a time, over scratch planes this object owns: the one place the
/// host loops live. Registration::run() and register_depth() run each pass as
/// one band over all rows; the threaded backend runs the same members on its
/// bands, each pass joined before the next starts (a pass reads what the
/// previous one wrote for every row). Within a pass, bands must be disjoint
/// row ranges; they may run on different threads at once, in any order.
///
/// Why any cut into bands gives the same bytes: the projection and the
/// resolve are pure functions of one pixel; the nearest pass is a minimum per
/// colour pixel, which a band takes alone over the colour rows it owns (no
/// other band writes them), so it needs no locked operations and its result
/// does not depend on how the rows were cut.
///
/// Usage per frame: prepare(reg) once, then project_rows over every depth
/// row, nearest_rows over every colour row, then resolve_rows (or
/// resolve_depth_rows, when nearest_rows ran without winners) over every
/// colour row. Rows are [y0, y1) with 0 <= y0 <= y1 <= the grid's height.
class RegistrationPasses {
public:
    /// Sizes the planes for reg's two grids; keeps them (and their contents)
    /// while the sizes stay the same.
    void prepare(const Registration& reg);

    /// A depth-grid plane for the frame as millimetres (0 = no reading), for
    /// a caller that converts its frame row by row before project_rows.
    float* depth_mm() { return depth_mm_.data(); }

    /// Pass 1's per-sample half on depth rows [y0, y1): rgbdgmm_reg_sample
    /// for each pixel of depth_mm (the whole depth-grid plane; only these rows
    /// are read) into target (RGBDGMM_REG_NONE where it lands nowhere) and
    /// zbits, and for each row the range of colour indices its samples reach.
    void project_rows(const Registration& reg, const float* depth_mm, int y0, int y1);

    /// Pass 1's minima (and pass 2's, with_winner) for the colour pixels of
    /// rows [y0, y1): every depth pixel landing there, in ascending index,
    /// lowers zkey when strictly nearer and then names itself the winner.
    /// That is the minimum key and, among equal keys, the smallest index:
    /// what the atomic scatter and claim of kernel/registration.h leave, in
    /// any order. Depth rows whose samples all land elsewhere are skipped.
    void nearest_rows(const Registration& reg, int y0, int y1, bool with_winner);

    /// Pass 3 on colour rows [y0, y1): the registered depth, label and
    /// margin, as rgbdgmm_reg_resolve gives them. label and margin are the
    /// depth grid's; the outputs are whole colour-grid planes, of which these
    /// rows are written. Needs nearest_rows with_winner.
    void resolve_rows(const Registration& reg, const std::uint8_t* label, const float* margin, float* out_depth_mm,
                      std::uint8_t* out_label, float* out_margin, int y0, int y1);

    /// Pass 3 without labels on colour rows [y0, y1), as
    /// rgbdgmm_reg_resolve_depth gives it, into the colour-grid plane
    /// out_depth_mm.
    void resolve_depth_rows(const Registration& reg, float* out_depth_mm, int y0, int y1);

    /// The colour-grid results of the nearest pass: zkey, and winner where
    /// zkey is not RGBDGMM_REG_NONE.
    const rgbdgmm_u32* zkey() const { return zkey_.data(); }
    const rgbdgmm_u32* winner() const { return winner_.data(); }

private:
    bool sized_for(const Registration& reg) const;
    void check_rows(const Registration& reg, int y0, int y1, bool colour_grid, const char* pass) const;
    /// zkey and winner have one spare slot per colour row past the image: the
    /// band starting at row y0 sends the samples it does not own there, so
    /// no two bands write one slot; a cache line apart, so that bands on
    /// different threads do not contend for one line either.
    static constexpr std::size_t spare_stride = RGBDGMM_REG_SPARE_STRIDE;
    std::size_t spare_slot(int y0) const { return row_spare_ + spare_stride * static_cast<std::size_t>(y0); }

    std::vector<float> depth_mm_;                   // depth grid
    std::vector<rgbdgmm_u32> target_, zbits_;       // depth grid
    std::vector<rgbdgmm_u32> row_first_, row_end_;  // per depth row: the colour indices [first, end) it reaches
    std::vector<rgbdgmm_u32> zkey_, winner_;        // colour grid, then the spare slots
    std::size_t row_spare_ = 0;                     // index of the first spare slot
    std::vector<int> empty_;                        // colour grid: each band lists its pixels without a sample
};

/// The scalar reference of registration, and the holder of what every
/// backend needs: params() (float constants) and dir_x()/dir_y()/dir_z()
/// (lookup table). An object keeps scratch buffers, so one object must not
/// run on two threads at once; make one per thread (copying one copies its
/// table, ~5 MB at 640x480, instead of rebuilding it).
///
/// Buffers are planar, row-major, without padding: depth-grid planes have
/// depth_width*depth_height elements, colour-grid planes
/// colour_width*colour_height.
class Registration {
public:
    explicit Registration(const Calibration& calibration, const RegistrationOptions& options = {})
        : calib_(calibration), options_(options)
    {
        validate(calib_);
        if (!(options_.crack_abs_mm >= 0.0) || !(options_.crack_rel >= 0.0) || !std::isfinite(options_.crack_abs_mm) ||
            !std::isfinite(options_.crack_rel))
            throw std::invalid_argument("rgbdgmm::Registration: crack tolerances must be finite and >= 0");
        if (options_.undistort_iterations < 0)
            throw std::invalid_argument("rgbdgmm::Registration: undistort_iterations must be >= 0");
        identity_ = calib_.is_identity() && options_.identity_shortcut;
        fill_ = options_.fill_cracks && !calib_.is_identity();
        build_params();
        build_rays();
        passes_.prepare(*this);
    }

    const Calibration& calibration() const { return calib_; }
    const RegistrationOptions& options() const { return options_; }
    /// The float constants every backend passes to the kernels.
    const rgbdgmm_reg_params& params() const { return params_; }
    /// The lookup table, depth grid: R * (rx, ry, 1) for each depth pixel's
    /// undistorted normalised ray (rx, ry); NaN where it never maps.
    const std::vector<float>& dir_x() const { return dir_x_; }
    const std::vector<float>& dir_y() const { return dir_y_; }
    const std::vector<float>& dir_z() const { return dir_z_; }
    /// Whether the resolve pass fills cracks (options().fill_cracks, except
    /// for an identity calibration, which has no cracks to fill).
    bool fills_cracks() const { return fill_; }
    int depth_width() const { return calib_.depth.width; }
    int depth_height() const { return calib_.depth.height; }
    int colour_width() const { return calib_.colour.width; }
    int colour_height() const { return calib_.colour.height; }
    std::size_t depth_pixels() const { return std::size_t(depth_width()) * std::size_t(depth_height()); }
    std::size_t colour_pixels() const { return std::size_t(colour_width()) * std::size_t(colour_height()); }
    /// True when run() copies (identity calibration and identity_shortcut).
    bool is_identity() const { return identity_; }
    /// depth_unit_mm as the float that register_depth(uint16) multiplies by.
    float depth_unit_mm() const { return static_cast<float>(calib_.depth_unit_mm); }

    /// Order (a): registers the depth mixture's output. Inputs in the depth
    /// grid (depth_mm: 0 = no reading; label 0/255; margin), outputs in the
    /// colour grid (depth mm 0 = none; label 0 where none; margin
    /// RGBDGMM_MARGIN_NO_READING where none).
    void run(const float* depth_mm, const std::uint8_t* label, const float* margin, float* out_depth_mm,
             std::uint8_t* out_label, float* out_margin)
    {
        if (identity_) {
            const std::size_t nc = colour_pixels();
            for (std::size_t j = 0; j < nc; ++j) {
                const bool ok = rgbdgmm_reg_has_depth(depth_mm[j]);
                out_depth_mm[j] = ok ? depth_mm[j] : 0.0f;
                out_label[j] = ok ? label[j] : std::uint8_t(0);
                out_margin[j] = ok ? margin[j] : RGBDGMM_MARGIN_NO_READING;
            }
            return;
        }
        passes_.project_rows(*this, depth_mm, 0, depth_height());
        passes_.nearest_rows(*this, 0, colour_height(), true);
        passes_.resolve_rows(*this, label, margin, out_depth_mm, out_label, out_margin, 0, colour_height());
    }

    /// Order (b): registers a raw depth image (float mm; 0 = no reading).
    void register_depth(const float* depth_mm, float* out_depth_mm)
    {
        if (identity_) {
            const std::size_t nc = colour_pixels();
            for (std::size_t j = 0; j < nc; ++j)
                out_depth_mm[j] = rgbdgmm_reg_has_depth(depth_mm[j]) ? depth_mm[j] : 0.0f;
            return;
        }
        passes_.project_rows(*this, depth_mm, 0, depth_height());
        passes_.nearest_rows(*this, 0, colour_height(), false);
        passes_.resolve_depth_rows(*this, out_depth_mm, 0, colour_height());
    }

    /// Order (b) from a 16-bit image: depth_mm = raw * float(depth_unit_mm).
    void register_depth(const std::uint16_t* raw, float* out_depth_mm)
    {
        const std::size_t nd = depth_pixels();
        float* mm = passes_.depth_mm();
        const float unit = depth_unit_mm();
        for (std::size_t i = 0; i < nd; ++i) mm[i] = static_cast<float>(raw[i]) * unit;
        register_depth(mm, out_depth_mm);
    }

    std::vector<float> register_depth(const std::vector<float>& depth_mm)
    {
        check_size(depth_mm.size(), depth_pixels(), "depth_mm");
        std::vector<float> out(colour_pixels());
        register_depth(depth_mm.data(), out.data());
        return out;
    }

    /// The pass buffers of the last call (zkey, and winner where zkey is not
    /// RGBDGMM_REG_NONE), for comparing a backend's intermediate results.
    /// colour_pixels() elements each.
    const rgbdgmm_u32* zkey() const { return passes_.zkey(); }
    const rgbdgmm_u32* winner() const { return passes_.winner(); }

private:
    static void check_size(std::size_t got, std::size_t want, const char* what)
    {
        if (got != want)
            throw std::invalid_argument(std::string("rgbdgmm::Registration: ") + what + " has " + std::to_string(got) +
                                        " elements, expected " + std::to_string(want));
    }

    void build_params()
    {
        rgbdgmm_reg_params& p = params_;
        p.depth_width = calib_.depth.width;
        p.depth_height = calib_.depth.height;
        p.colour_width = calib_.colour.width;
        p.colour_height = calib_.colour.height;
        p.tx_mm = static_cast<float>(calib_.translation.x() * 1000.0);
        p.ty_mm = static_cast<float>(calib_.translation.y() * 1000.0);
        p.tz_mm = static_cast<float>(calib_.translation.z() * 1000.0);
        const Intrinsics& c = calib_.colour;
        p.fx = static_cast<float>(c.fx);
        p.fy = static_cast<float>(c.fy);
        p.cx = static_cast<float>(c.cx);
        p.cy = static_cast<float>(c.cy);
        p.k1 = static_cast<float>(c.k1);
        p.k2 = static_cast<float>(c.k2);
        p.p1 = static_cast<float>(c.p1);
        p.p2 = static_cast<float>(c.p2);
        p.k3 = static_cast<float>(c.k3);
        // Field radius: the largest undistorted r^2 along the colour image's
        // outer border (pixel edges, every half pixel), enlarged by
        // field_margin in radius.
        double max_r2 = 0.0;
        auto visit = [&](double u, double v) {
            const Eigen::Vector2d n = undistort(c, {u, v}, options_.undistort_iterations);
            const double r2 = n.squaredNorm();
            if (std::isfinite(r2)) max_r2 = std::max(max_r2, r2);
        };
        const double u0 = -0.5, u1 = c.width - 0.5, v0 = -0.5, v1 = c.height - 0.5;
        for (double u = u0; u <= u1; u += 0.5) {
            visit(u, v0);
            visit(u, v1);
        }
        for (double v = v0; v <= v1; v += 0.5) {
            visit(u0, v);
            visit(u1, v);
        }
        p.max_r2 = static_cast<float>(max_r2 * options_.field_margin * options_.field_margin);
        p.crack_abs_mm = static_cast<float>(options_.crack_abs_mm);
        p.crack_rel = static_cast<float>(options_.crack_rel);
    }

    // The lookup table: each depth pixel's ray, undistorted and rotated in
    // double, rounded to float once.
    void build_rays()
    {
        const Intrinsics& d = calib_.depth;
        const std::size_t nd = depth_pixels();
        dir_x_.resize(nd);
        dir_y_.resize(nd);
        dir_z_.resize(nd);
        const float nan = std::numeric_limits<float>::quiet_NaN();
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x) {
                const Eigen::Vector2d px(x, y);
                const Eigen::Vector2d n = undistort(d, px, options_.undistort_iterations);
                const std::size_t i = std::size_t(y) * std::size_t(d.width) + std::size_t(x);
                const bool ok = n.allFinite() && (distort(d, n) - px).norm() <= options_.ray_tolerance_px;
                const Eigen::Vector3d dir = calib_.rotation * Eigen::Vector3d(n.x(), n.y(), 1.0);
                dir_x_[i] = ok ? static_cast<float>(dir.x()) : nan;
                dir_y_[i] = ok ? static_cast<float>(dir.y()) : nan;
                dir_z_[i] = ok ? static_cast<float>(dir.z()) : nan;
            }
    }

    Calibration calib_;
    RegistrationOptions options_;
    bool identity_ = false;
    bool fill_ = false;
    rgbdgmm_reg_params params_{};
    std::vector<float> dir_x_, dir_y_, dir_z_;
    RegistrationPasses passes_;
};

// ---------------------------------------------------------------------------
// RegistrationPasses: the definitions (they need Registration complete).

inline void RegistrationPasses::prepare(const Registration& reg)
{
    if (sized_for(reg)) return;
    const std::size_t nd = reg.depth_pixels(), nc = reg.colour_pixels();
    const std::size_t rows = static_cast<std::size_t>(reg.depth_height());
    const std::size_t slots = nc + spare_stride * static_cast<std::size_t>(reg.colour_height());
    depth_mm_.assign(nd, 0.0f);
    target_.assign(nd, RGBDGMM_REG_NONE);
    zbits_.assign(nd, RGBDGMM_REG_NONE);
    row_first_.assign(rows, RGBDGMM_REG_NONE);
    row_end_.assign(rows, 0);
    zkey_.assign(slots, RGBDGMM_REG_NONE);
    // Always some valid depth index, even where no sample won: resolve_rows
    // gathers through it without a branch and drops the result there.
    winner_.assign(slots, 0);
    row_spare_ = nc;
    empty_.assign(nc, 0);
}

inline bool RegistrationPasses::sized_for(const Registration& reg) const
{
    const std::size_t nc = reg.colour_pixels();
    return target_.size() == reg.depth_pixels() && row_first_.size() == std::size_t(reg.depth_height()) &&
           row_spare_ == nc && zkey_.size() == nc + spare_stride * std::size_t(reg.colour_height());
}

inline void RegistrationPasses::check_rows(const Registration& reg, int y0, int y1, bool colour_grid,
                                           const char* pass) const
{
    const int rows = colour_grid ? reg.colour_height() : reg.depth_height();
    if (!(0 <= y0 && y0 <= y1 && y1 <= rows))
        throw std::invalid_argument(std::string("rgbdgmm::RegistrationPasses::") + pass + ": rows [" +
                                    std::to_string(y0) + ", " + std::to_string(y1) + "), expected 0 <= y0 <= y1 <= " +
                                    std::to_string(rows));
    if (!sized_for(reg))
        throw std::invalid_argument(std::string("rgbdgmm::RegistrationPasses::") + pass +
                                    ": the planes are not sized for this registration; call prepare(reg) first");
}

inline void RegistrationPasses::project_rows(const Registration& reg, const float* depth_mm, int y0, int y1)
{
    check_rows(reg, y0, y1, false, "project_rows");
    const int w = reg.depth_width();
    const rgbdgmm_reg_params p = reg.params();
    rgbdgmm_reg_sample_range(&p, y0 * w, y1 * w, reg.dir_x().data(), reg.dir_y().data(), reg.dir_z().data(), depth_mm,
                             target_.data(), zbits_.data());
    for (int y = y0; y < y1; ++y)
        rgbdgmm_reg_row_range(target_.data() + static_cast<std::ptrdiff_t>(y) * w, w,
                              &row_first_[static_cast<std::size_t>(y)], &row_end_[static_cast<std::size_t>(y)]);
}

inline void RegistrationPasses::nearest_rows(const Registration& reg, int y0, int y1, bool with_winner)
{
    check_rows(reg, y0, y1, true, "nearest_rows");
    const rgbdgmm_reg_params p = reg.params();
    const rgbdgmm_u32 spare = static_cast<rgbdgmm_u32>(spare_slot(y0));
    // with_winner is a constant in each call, once the function is inlined.
    if (with_winner)
        rgbdgmm_reg_nearest_rows(&p, y0, y1, spare, row_first_.data(), row_end_.data(), target_.data(), zbits_.data(),
                                 zkey_.data(), winner_.data(), 1);
    else
        rgbdgmm_reg_nearest_rows(&p, y0, y1, spare, row_first_.data(), row_end_.data(), target_.data(), zbits_.data(),
                                 zkey_.data(), winner_.data(), 0);
}

// Pixels with a sample take it without branches (winner always holds a valid
// depth index, so the gather is safe where its result is dropped); the empty
// ones, listed on the way, go through rgbdgmm_reg_resolve itself, which fills
// cracks.
inline void RegistrationPasses::resolve_rows(const Registration& reg, const std::uint8_t* label, const float* margin,
                                             float* out_depth_mm, std::uint8_t* out_label, float* out_margin, int y0,
                                             int y1)
{
    check_rows(reg, y0, y1, true, "resolve_rows");
    const rgbdgmm_reg_params p = reg.params();
    const int w = p.colour_width;
    const rgbdgmm_u32* zk = zkey_.data();
    const rgbdgmm_u32* wn = winner_.data();
    int* empty = empty_.data() + static_cast<std::ptrdiff_t>(y0) * w;
    int n_empty = 0;
    for (int j = y0 * w; j < y1 * w; ++j) {
        const int has = zk[j] != RGBDGMM_REG_NONE;
        rgbdgmm_reg_store(j, has, zk[j], wn[j], label, margin, out_depth_mm, out_label, out_margin);
        empty[n_empty] = j;
        n_empty += has ? 0 : 1;
    }
    if (!reg.fills_cracks()) return;
    for (int e = 0; e < n_empty; ++e)
        rgbdgmm_reg_resolve(&p, empty[e] % w, empty[e] / w, 1, zk, wn, label, margin, out_depth_mm, out_label,
                            out_margin);
}

// The same split as resolve_rows: a branch-free copy, then the crack fill for
// the listed empty pixels.
inline void RegistrationPasses::resolve_depth_rows(const Registration& reg, float* out_depth_mm, int y0, int y1)
{
    check_rows(reg, y0, y1, true, "resolve_depth_rows");
    const rgbdgmm_reg_params p = reg.params();
    const int w = p.colour_width;
    const rgbdgmm_u32* zk = zkey_.data();
    int* empty = empty_.data() + static_cast<std::ptrdiff_t>(y0) * w;
    int n_empty = 0;
    for (int j = y0 * w; j < y1 * w; ++j) {
        const int has = zk[j] != RGBDGMM_REG_NONE;
        rgbdgmm_reg_store_depth(j, has, zk[j], out_depth_mm);
        empty[n_empty] = j;
        n_empty += has ? 0 : 1;
    }
    if (!reg.fills_cracks()) return;
    for (int e = 0; e < n_empty; ++e) rgbdgmm_reg_resolve_depth(&p, empty[e] % w, empty[e] / w, 1, zk, out_depth_mm);
}

}  // namespace rgbdgmm
