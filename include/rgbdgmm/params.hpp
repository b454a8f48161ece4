// rgbdgmm/params.hpp - run-time parameters, with OpenCV MOG2's names and
// defaults for colour, and the one function that turns them into the float
// constants every backend's arithmetic reads.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "kernel/params.h"
#include "kernel/spatial.h"

namespace rgbdgmm {

/// One mixture's parameters; the names and meanings of
/// cv::BackgroundSubtractorMOG2's setters.
struct MixtureParams {
    int history = 500;                          ///< frames; the automatic learning rate is 1/history
    double varThreshold = 16.0;                 ///< Tb: background if D^2 < Tb * var
    double varThresholdGen = 9.0;               ///< Tg: a sample fits a mode if D^2 < Tg * var
    double backgroundRatio = 0.9;               ///< TB: weight share of the modes that make the background
    double varInit = 15.0;                      ///< variance of a new mode
    double varMin = 4.0;                        ///< variance clamps
    double varMax = 75.0;
    double complexityReductionThreshold = 0.05; ///< cT: prior that prunes unsupported modes
    bool detectShadows = true;                  ///< colour only: mark shadows with shadowValue
    int shadowValue = 127;
    double shadowThreshold = 0.5;               ///< tau: a shadow is at most this much darker
    /// Depth only: the sensor noise model sigma_z = noiseCoefficient * z^2
    /// (z and sigma in mm); no mode's variance falls below sigma_z^2. 0 = off.
    double noiseCoefficient = 0.0;
};

/// OpenCV MOG2's defaults (units: 8-bit intensity, variances in intensity^2).
inline MixtureParams colour_defaults() { return MixtureParams{}; }

/// Defaults for the depth mixture; depth is modelled in millimetres, so
/// variances are in mm^2.
///  - noiseCoefficient 1.6e-6 / mm: Khoshelham & Oude Elberink, "Accuracy and
///    resolution of Kinect depth data for indoor mapping applications",
///    Sensors 12(2), 2012: the random error of the Kinect v1 grows with the
///    square of the distance and reaches about 4 cm at 5 m, so
///    sigma_z = 0.04 m / (5 m)^2 * z^2 = 1.6e-6 mm^-1 * z^2 (6.4 mm at 2 m).
///  - varMin 4 mm^2 (sigma 2 mm, the sensor's noise at about 1 m) and
///    varInit 400 mm^2 (sigma 20 mm, a few quantisation steps at 2-3 m).
///  - varMax 2500 mm^2 (sigma 50 mm): caps how far a mode may widen while
///    mixing; the noise floor wins where the sensor itself is noisier.
///  - no shadows: a shadow is a colour notion, depth does not change under one.
inline MixtureParams depth_defaults()
{
    MixtureParams p;
    p.varInit = 400.0;
    p.varMin = 4.0;
    p.varMax = 2500.0;
    p.detectShadows = false;
    p.noiseCoefficient = 1.6e-6;
    return p;
}

struct Params {
    MixtureParams colour = colour_defaults();
    MixtureParams depth = depth_defaults();
    /// Both mixtures' learning rate: negative = automatic (1/min(2n, history)
    /// at frame n, as MOG2), 0 = classify only (the mixtures are not updated;
    /// the frame is still counted in frames_seen, as MOG2 counts it), 1 =
    /// forget the model and start again from this frame (as MOG2).
    double learningRate = -1.0;
    /// AugmentedBgrd: millimetres -> 4th channel; 255/8000 maps the Kinect's
    /// range onto one byte, like the paper's 4-byte pixels.
    double augmentedDepthScale = 255.0 / 8000.0;
    /// The spatial-coherence stage (kernel/spatial.h) on the final mask: a
    /// vote over each pixel's spatialWindow x spatialWindow window. 1 = off
    /// (each pixel decided alone, as MOG2); odd sizes up to 15; 0 = the
    /// policy's default: rgbd_spatial_window where colour and depth are
    /// fused, off where there is one mixture (so a colour policy's masks
    /// equal MOG2's).
    int spatialWindow = 0;
    /// The vote's rule: foreground stays foreground while more than
    /// spatialKeep eighths of its window are foreground (anything else
    /// becomes foreground above half). 4: the strict majority both ways, a
    /// binary median; 1: lines one pixel wide and corners stay. 1 to 7; 0 =
    /// the policy's default: 1 where colour and depth are fused, else 4.
    int spatialKeep = 0;
};

/// The spatial stage's window and rule for fused RGB-D results by default
/// (examples/spatial_study: on the synthetic family the lenient rule gains
/// most where objects are thin; a median erodes them).
inline constexpr int rgbd_spatial_window = 5;
inline constexpr int rgbd_spatial_keep = 1;
/// The rule where there is one mixture: the median, which real video with
/// moving background (waving trees) favours.
inline constexpr int median_spatial_keep = 4;

/// The spatial window and rule `p` asks for, for a policy that fuses
/// (`fuses`) or not.
inline int spatial_window(const Params& p, bool fuses)
{
    if (p.spatialWindow != 0) return p.spatialWindow;
    return fuses ? rgbd_spatial_window : 1;
}
inline int spatial_keep(const Params& p, bool fuses)
{
    if (p.spatialKeep != 0) return p.spatialKeep;
    return fuses ? rgbd_spatial_keep : median_spatial_keep;
}

/// Upper bounds of the accepted parameters: far beyond any real use, and low
/// enough that no product the kernels form (Tb * var, sigma_z^2 at 65535 mm,
/// squared distances of scaled depth) leaves the float range.
inline constexpr double max_var_threshold = 1e6;  ///< varThreshold, varThresholdGen
inline constexpr double max_variance = 1e12;      ///< varMin, varInit, varMax
inline constexpr double max_noise_coefficient = 1.0;
inline constexpr double max_augmented_depth_scale = 1e3;

namespace detail {
/// Shortest faithful text of a number (1e+300, not 300 digits).
inline std::string number_text(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

inline void require(bool ok, const std::string& what, const std::string& expected, double got)
{
    if (!ok)
        throw std::invalid_argument("rgbdgmm: parameter " + what + " = " + number_text(got) + "; expected " + expected);
}

/// The kernels read parameters as float: the value must lie in the range both
/// as given and once rounded to float (1e300 becomes inf, 1e-50 becomes 0).
/// `open_low`: the low bound itself is excluded.
inline void require_float_in(double v, double lo, double hi, bool open_low, const std::string& what)
{
    const auto in = [&](double x) { return (open_low ? x > lo : x >= lo) && x <= hi; };
    const std::string range = (open_low ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + "]";
    require(std::isfinite(v) && in(v) && in(static_cast<double>(static_cast<float>(v))), what,
            "a value in " + range + " (as a float)", v);
}
}  // namespace detail

/// Throws std::invalid_argument naming the first bad parameter.
inline void validate(const MixtureParams& p, const std::string& stream)
{
    using detail::require;
    using detail::require_float_in;
    const std::string s = stream + ".";
    require(p.history >= 1, s + "history", ">= 1", p.history);
    require_float_in(p.varThreshold, 0.0, max_var_threshold, true, s + "varThreshold");
    require_float_in(p.varThresholdGen, 0.0, max_var_threshold, true, s + "varThresholdGen");
    require_float_in(p.backgroundRatio, 0.0, 1.0, true, s + "backgroundRatio");
    // Each variance on its own first, then their order, naming both ends of
    // the pair that breaks it (varMin above varMax is varMin's fault as much).
    require_float_in(p.varMin, 0.0, max_variance, true, s + "varMin");
    require_float_in(p.varMax, 0.0, max_variance, true, s + "varMax");
    require_float_in(p.varInit, 0.0, max_variance, true, s + "varInit");
    const std::string order = "; expected " + s + "varMin <= " + s + "varInit <= " + s + "varMax";
    const auto ordered = [&](double lo, const char* lo_name, double hi, const char* hi_name) {
        // Rounding to float keeps the order of values that are ordered as doubles.
        if (!(lo <= hi))
            throw std::invalid_argument("rgbdgmm: parameter " + s + lo_name + " = " + detail::number_text(lo) +
                                        " is above " + s + hi_name + " = " + detail::number_text(hi) + order);
    };
    ordered(p.varMin, "varMin", p.varMax, "varMax");
    ordered(p.varMin, "varMin", p.varInit, "varInit");
    ordered(p.varInit, "varInit", p.varMax, "varMax");
    // [0, 1): 1 would prune every mode; a value just below 1 rounds to 1.0f.
    require_float_in(p.complexityReductionThreshold, 0.0, 1.0, false, s + "complexityReductionThreshold");
    require(static_cast<float>(p.complexityReductionThreshold) < 1.0f, s + "complexityReductionThreshold",
            "in [0, 1) (as a float)", p.complexityReductionThreshold);
    require(p.shadowValue >= 1 && p.shadowValue <= 254, s + "shadowValue", "1..254 (0 and 255 are the mask's own values)",
            p.shadowValue);
    require_float_in(p.shadowThreshold, 0.0, 1.0, false, s + "shadowThreshold");
    require_float_in(p.noiseCoefficient, 0.0, max_noise_coefficient, false, s + "noiseCoefficient");
}

inline void validate_learning_rate(double lr)
{
    // Checked every frame: the message's strings are made only on failure.
    if (!std::isnan(lr) && lr <= 1.0) return;
    detail::require(false, "learningRate", "negative (automatic) or in [0, 1]", lr);
}

inline void validate(const Params& p)
{
    validate(p.colour, "colour");
    validate(p.depth, "depth");
    detail::require(!p.depth.detectShadows, "depth.detectShadows", "false (shadows are a colour notion)", 1.0);
    validate_learning_rate(p.learningRate);
    detail::require_float_in(p.augmentedDepthScale, 0.0, max_augmented_depth_scale, true, "augmentedDepthScale");
    detail::require(p.spatialWindow == 0 || (p.spatialWindow % 2 == 1 && p.spatialWindow <= RGBDGMM_SPATIAL_MAX_WINDOW),
                    "spatialWindow", "0 (the policy's default), 1 (off) or an odd size up to 15", p.spatialWindow);
    detail::require(p.spatialKeep >= 0 && p.spatialKeep <= 7, "spatialKeep", "0 (the policy's default) or 1 to 7 eighths",
                    p.spatialKeep);
}

/// Everything the per-pixel arithmetic reads for one frame.
struct FrameParams {
    rgbdgmm_mixture_params colour;
    rgbdgmm_mixture_params depth;
    float augmented_depth_scale;
    int spatial_radius;  ///< the spatial stage's window is 2 r + 1 pixels wide; 0 = no stage
    int spatial_keep;    ///< its rule: foreground stays above this many eighths of the window
};

/// The learning rate of frame number `frame` (1 for the first frame since the
/// model was empty): `learning_rate` itself when >= 0 and past the first frame,
/// else MOG2's warm-up 1 / min(2 frame, history).
/// Frame 0 (the count wrapped) counts as long past the warm-up; 2 * frame is
/// never formed where it could overflow.
inline double effective_learning_rate(double learning_rate, std::uint64_t frame, int history)
{
    if (learning_rate >= 0.0 && frame != 1) return learning_rate;
    const std::uint64_t h = static_cast<std::uint64_t>(std::max(history, 1));
    const std::uint64_t n = (frame == 0 || frame >= h / 2 + 1) ? h : std::min(2 * frame, h);
    return 1.0 / static_cast<double>(n);
}

/// The one place derived values are computed: in double where MOG2 does, then
/// rounded to float once, so every backend reads the same bits.
inline rgbdgmm_mixture_params derive(const MixtureParams& p, double learning_rate, std::uint64_t frame)
{
    const double lr = effective_learning_rate(learning_rate, frame, p.history);
    const float cT = static_cast<float>(p.complexityReductionThreshold);
    rgbdgmm_mixture_params k{};
    k.alpha = static_cast<float>(lr);
    k.one_minus_alpha = 1.0f - k.alpha;
    k.prune = static_cast<float>(-lr * static_cast<double>(cT));
    k.var_threshold = static_cast<float>(p.varThreshold);
    k.var_threshold_gen = static_cast<float>(p.varThresholdGen);
    k.background_ratio = static_cast<float>(p.backgroundRatio);
    k.var_init = static_cast<float>(p.varInit);
    k.var_min = static_cast<float>(p.varMin);
    k.var_max = static_cast<float>(p.varMax);
    k.shadow_threshold = static_cast<float>(p.shadowThreshold);
    k.noise_coeff = static_cast<float>(p.noiseCoefficient);
    k.detect_shadows = p.detectShadows ? 1 : 0;
    k.shadow_value = p.shadowValue;
    return k;
}

/// `fuses`: the policy fuses colour and depth (spatial_window's default).
inline FrameParams derive_frame_params(const Params& p, double learning_rate, std::uint64_t frame, bool fuses)
{
    FrameParams f{};
    f.colour = derive(p.colour, learning_rate, frame);
    f.depth = derive(p.depth, learning_rate, frame);
    f.augmented_depth_scale = static_cast<float>(p.augmentedDepthScale);
    f.spatial_radius = spatial_window(p, fuses) / 2;
    f.spatial_keep = spatial_keep(p, fuses);
    return f;
}

}  // namespace rgbdgmm
