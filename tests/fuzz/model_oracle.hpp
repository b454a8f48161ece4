// tests/fuzz/model_oracle.hpp - an oracle for the fuzz tests that does not
// ask the library: a model accepted from a fuzzed file runs a few frames,
// and after each its state is judged from the model's definition (MOG2's
// update, README "Parameters"), not by state_problem() or validate():
//   - every weight, variance and mean is finite;
//   - each pixel's weights sum to 1, within (M + 2) float epsilons (the
//     normalisation's roundings), but for MOG2's one exception: a full
//     pixel whose weakest mode was replaced by a new one of weight alpha,
//     the others scaled by 1 - alpha and not renormalised, sums to
//     1 - (1 - alpha) * w_weakest, in [alpha, 1];
//   - each variance lies in its clamps, [max(varMin, floor), max(varMax,
//     max(varMin, floor))] with the depth noise floor floor = (noiseCoefficient
//     * mean^2)^2, unless the frame left that mode as it was (the same
//     variance and mean bits in some mode of the model before the frame: an
//     update that does not reach a mode does not clamp it);
//   - every float plane of the Result is finite and every mask 0, 255 or
//     the shadow value.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "rgbdgmm/rgbdgmm.hpp"

namespace rgbdgmm_oracle {

/// A mixture's clamps as the kernel holds them (floats).
struct Bounds {
    float var_min = 0.0f, var_max = 0.0f, noise_coefficient = 0.0f;
    int history = 1;
};

inline Bounds bounds_of(const rgbdgmm::MixtureParams& p)
{
    return {static_cast<float>(p.varMin), static_cast<float>(p.varMax), static_cast<float>(p.noiseCoefficient),
            p.history};
}

/// The learning rate of the frame that makes frames_seen = n, as MOG2 sets
/// it: `rate` where it is >= 0 after the first frame, else automatic,
/// 1 / min(2n, history).
inline float frame_alpha(std::uint64_t n, int history, double rate)
{
    if (rate >= 0.0 && n > 1) return static_cast<float>(rate);
    const double two_n = 2.0 * static_cast<double>(n);
    return static_cast<float>(1.0 / std::fmin(two_n, static_cast<double>(history)));
}

inline bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// What is wrong with mixture `after` (the model after a frame at rate
/// `alpha`), given `before` (the model that frame started from); "" if
/// nothing. Planes in kernel/state.h's layout: slot k of pixel p at
/// k * plane + p, mean channel c of slot k at (k * C + c) * plane + p.
inline std::string mixture_problem(const rgbdgmm::MixtureState& before, const rgbdgmm::MixtureState& after,
                                   const Bounds& b, float alpha, const char* name, bool sums = true)
{
    if (after.empty()) return "";
    const int plane = after.width * after.height, M = after.modes, C = after.channels;
    const bool comparable = before.modes == M && before.channels == C && before.width == after.width &&
                            before.height == after.height && !before.empty();
    const double tol = (M + 2) * static_cast<double>(std::numeric_limits<float>::epsilon());
    auto at = [&](int p, const std::string& what) {
        return std::string(name) + " pixel " + std::to_string(p) + " (x " + std::to_string(p % after.width) + ", y " +
               std::to_string(p / after.width) + "): " + what;
    };
    for (int p = 0; p < plane; ++p) {
        const int used = after.modes_used[static_cast<std::size_t>(p)];
        if (used > M) return at(p, "modes_used " + std::to_string(used) + " > M = " + std::to_string(M));
        double sum = 0.0;
        bool holds_alpha = false;
        for (int k = 0; k < M; ++k) {
            const std::size_t i = static_cast<std::size_t>(k) * plane + p;
            const float w = after.weight[i], v = after.variance[i];
            bool finite = std::isfinite(w) && std::isfinite(v);
            for (int c = 0; c < C; ++c) finite = finite && std::isfinite(after.mean[static_cast<std::size_t>(k * C + c) * plane + p]);
            if (!finite) return at(p, "mode " + std::to_string(k) + " holds a NaN or an infinity");
            if (k >= used) continue;
            if (!(w >= 0.0f)) return at(p, "mode " + std::to_string(k) + " weight " + std::to_string(w) + " < 0");
            sum += static_cast<double>(w);
            holds_alpha = holds_alpha || w == alpha;
            const float mu0 = after.mean[static_cast<std::size_t>(k * C) * plane + p];
            const float sigma = b.noise_coefficient * mu0 * mu0;
            const float lo = std::fmax(b.var_min, sigma * sigma);
            const float hi = std::fmax(b.var_max, lo);
            if (v >= lo && v <= hi) continue;
            // Outside the clamps: only a mode this frame did not touch may be.
            bool carried = false;
            for (int j = 0; comparable && !carried && j < before.modes_used[static_cast<std::size_t>(p)]; ++j) {
                const std::size_t bi = static_cast<std::size_t>(j) * plane + p;
                bool same = same_bits(before.variance[bi], v);
                for (int c = 0; c < C && same; ++c)
                    same = same_bits(before.mean[static_cast<std::size_t>(j * C + c) * plane + p],
                                     after.mean[static_cast<std::size_t>(k * C + c) * plane + p]);
                carried = same;
            }
            if (!carried)
                return at(p, "mode " + std::to_string(k) + " variance " + std::to_string(v) + " outside its clamps [" +
                                 std::to_string(lo) + ", " + std::to_string(hi) + "] and not carried from the model before");
        }
        if (used == 0 || !sums) continue;
        if (std::fabs(sum - 1.0) <= tol) continue;
        const bool replaced = used == M && M >= 2 && holds_alpha && sum >= static_cast<double>(alpha) - tol && sum <= 1.0 + tol;
        if (!replaced)
            return at(p, "weights of " + std::to_string(used) + " modes sum to " + std::to_string(sum) + " (alpha " +
                             std::to_string(alpha) + ")");
    }
    return "";
}

/// What keeps `m` from being a model the update can reach, "" if nothing:
/// the update keeps each pixel's weights in decreasing order (a fitted or
/// new mode bubbles up past lighter ones; ageing scales all alike) and
/// their sum at 1, or at 1 - (1 - alpha) * w_weakest >= 1 - 1/M after a
/// replacement. A state without that shape is not one MOG2 could have left.
inline std::string unreachable(const rgbdgmm::MixtureState& m)
{
    if (m.empty()) return "";
    const int plane = m.width * m.height, M = m.modes;
    const double tol = (M + 2) * static_cast<double>(std::numeric_limits<float>::epsilon());
    for (int p = 0; p < plane; ++p) {
        const int used = m.modes_used[static_cast<std::size_t>(p)];
        double sum = 0.0;
        for (int k = 0; k < used && k < M; ++k) {
            const float w = m.weight[static_cast<std::size_t>(k) * plane + p];
            if (k > 0 && w > m.weight[static_cast<std::size_t>(k - 1) * plane + p])
                return "pixel " + std::to_string(p) + ": weights not in decreasing order";
            sum += static_cast<double>(w);
        }
        if (used > 0 && !(sum <= 1.0 + tol && sum >= 1.0 - 1.0 / M - tol))
            return "pixel " + std::to_string(p) + ": weights sum to " + std::to_string(sum);
    }
    return "";
}

/// What is wrong with a frame's Result: a float plane's NaN or infinity, a
/// mask value other than 0, 255 or the shadow value.
inline std::string result_problem(const rgbdgmm::Result& r, int shadow_value)
{
    const std::pair<const rgbdgmm::Plane<float>*, const char*> floats[] = {
        {&r.colour_margin, "colour_margin"}, {&r.colour_chroma, "colour_chroma"}, {&r.colour_hue, "colour_hue"},
        {&r.depth_margin, "depth_margin"}, {&r.registered_depth_margin, "registered_depth_margin"},
        {&r.registered_depth_mm, "registered_depth_mm"}};
    for (const auto& [plane, name] : floats)
        for (std::size_t i = 0; i < plane->data.size(); ++i)
            if (!std::isfinite(plane->data[i]))
                return std::string(name) + " entry " + std::to_string(i) + " is " + std::to_string(plane->data[i]);
    const std::pair<const rgbdgmm::Plane<std::uint8_t>*, const char*> masks[] = {
        {&r.colour_mask, "colour_mask"}, {&r.depth_mask, "depth_mask"}, {&r.fused_mask, "fused_mask"},
        {&r.registered_depth_mask, "registered_depth_mask"}};
    for (const auto& [plane, name] : masks)
        for (std::size_t i = 0; i < plane->data.size(); ++i) {
            const int v = plane->data[i];
            if (v != 0 && v != 255 && v != shadow_value)
                return std::string(name) + " entry " + std::to_string(i) + " is " + std::to_string(v);
        }
    return "";
}

/// Deterministic frames for an oracle run: a static background with noise,
/// a square that appears and moves, depth with holes (xorshift32).
class Frames {
public:
    Frames(int colour_w, int colour_h, int depth_w, int depth_h)
        : cw_(colour_w), ch_(colour_h), dw_(depth_w), dh_(depth_h),
          bgr_(static_cast<std::size_t>(colour_w) * colour_h * 3), mm_(static_cast<std::size_t>(depth_w) * depth_h)
    {
    }
    void render(int n)
    {
        for (int y = 0; y < ch_; ++y)
            for (int x = 0; x < cw_; ++x) {
                const bool square = n >= 2 && x >= n % 4 && x < n % 4 + 3 && y < 3;
                for (int c = 0; c < 3; ++c) {
                    const int base = square ? 220 - 60 * c : 40 + 30 * c + (x * 7 + y * 3) % 40;
                    bgr_[(static_cast<std::size_t>(y) * cw_ + x) * 3 + c] =
                        static_cast<std::uint8_t>(std::min(255, base + static_cast<int>(next() % 7u)));
                }
            }
        for (int y = 0; y < dh_; ++y)
            for (int x = 0; x < dw_; ++x) {
                const std::uint32_t r = next() % 100u;
                const bool square = n >= 2 && x >= n % 4 && x < n % 4 + 3 && y < 3;
                mm_[static_cast<std::size_t>(y) * dw_ + x] =
                    r < 8u ? std::uint16_t{0}
                           : static_cast<std::uint16_t>((square ? 1500 : 3000 + 10 * x) + static_cast<int>(r % 9u));
            }
    }
    rgbdgmm::ImageView colour() const { return rgbdgmm::ImageView::bgr8(bgr_.data(), cw_, ch_); }
    rgbdgmm::ImageView depth() const { return rgbdgmm::ImageView::depth16(mm_.data(), dw_, dh_); }

private:
    std::uint32_t next()
    {
        state_ ^= state_ << 13;
        state_ ^= state_ >> 17;
        state_ ^= state_ << 5;
        return state_;
    }
    int cw_, ch_, dw_, dh_;
    std::uint32_t state_ = 2463534242u;
    std::vector<std::uint8_t> bgr_;
    std::vector<std::uint16_t> mm_;
};

/// Runs `count` frames through `seg` (a Segmenter of policy P holding the
/// accepted model, with `params`) at params.learningRate, judging state and
/// result after each (the weights' sums too where `sums`); "" if all held,
/// else the first problem and its frame.
template <class P, class Seg>
std::string run_and_judge(Seg& seg, Frames& frames, int count, const rgbdgmm::Params& params, bool sums = true)
{
    rgbdgmm::State before = seg.state();
    for (int n = 0; n < count; ++n) {
        frames.render(n);
        const rgbdgmm::Result* r = nullptr;
        if constexpr (P::has_colour && P::has_depth)
            r = &seg.apply(frames.colour(), frames.depth());
        else if constexpr (P::has_colour)
            r = &seg.apply(frames.colour());
        else
            r = &seg.apply(frames.depth());
        const rgbdgmm::State after = seg.state();
        const std::string frame = "frame " + std::to_string(n) + ": ";
        if (after.frames_seen != before.frames_seen + 1)
            return frame + "frames_seen went from " + std::to_string(before.frames_seen) + " to " +
                   std::to_string(after.frames_seen);
        std::string problem = result_problem(*r, params.colour.shadowValue);
        if (problem.empty()) {
            const float ac = frame_alpha(after.frames_seen, params.colour.history, params.learningRate);
            problem = mixture_problem(before.colour, after.colour, bounds_of(params.colour), ac, "colour", sums);
        }
        if (problem.empty()) {
            const float ad = frame_alpha(after.frames_seen, params.depth.history, params.learningRate);
            problem = mixture_problem(before.depth, after.depth, bounds_of(params.depth), ad, "depth", sums);
        }
        if (!problem.empty()) return frame + problem;
        before = after;
    }
    return "";
}

}  // namespace rgbdgmm_oracle
