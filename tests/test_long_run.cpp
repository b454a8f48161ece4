// A long run: 10^5 frames of a small synthetic RGB-D sequence through the
// scalar backend, at the automatic and at a fixed learning rate, with the
// model's invariants checked after every frame: every value finite, weights
// in [0, 1], sorted, summing to 1 (see sum_is_right for MOG2's one
// exception), variances inside their clamps (the depth noise floor
// included), modes_used <= M, unused slots zero.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "cross_check.hpp"

using namespace xcheck;

namespace {

// Sanitized (cross_check.hpp), a fifth of the frames: still every episode of
// the stress sequence.
constexpr int W = 8, H = 8, Frames = sanitizing ? 20000 : 100000;
using P = Policy<Mixtures<3>, ColourBgr8, DepthMetres32>;

/// Inputs meant to reach the model's corners over a long run: lighting
/// episodes (saturating at 0 and 255), a wandering foreground blob, frozen
/// stretches without noise (variances fall to their minimum), stretches of
/// random frames (variances reach their maximum), depth from 0.5 m to 9.5 m
/// (beyond about 6 m the noise floor exceeds varMax), and holes of every
/// kind float depth has (0, NaN, +inf, negative).
class Stress {
public:
    Stress() : bgr_(W * H * 3), metres_(W * H) {}

    void render(int n)
    {
        const int episode = n / 2000;
        static const float lights[] = {1.0f, 0.5f, 1.3f, 0.8f, 2.0f, 0.0f};
        const float light = lights[episode % 6];
        const bool frozen = n % 10000 >= 9000;            // no noise at all
        const bool chaos = n % 7000 >= 6950;              // random frames
        const bool blob_on = (n / 300) % 3 != 0;
        const int bx = static_cast<int>((n / 40) % (W - 2)), by = static_cast<int>((n / 170) % (H - 2));
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const int i = y * W + x;
                const bool in_blob = blob_on && x >= bx && x < bx + 3 && y >= by && y < by + 3;
                for (int c = 0; c < 3; ++c) {
                    float v = in_blob ? static_cast<float>((episode * 97 + c * 120) % 256)
                                      : light * static_cast<float>(20 + (x * 29 + y * 13 + c * 71) % 200);
                    if (chaos) v = static_cast<float>(next() % 256u);
                    else if (!frozen) v += static_cast<float>(next() % 9u) - 4.0f;
                    bgr_[3 * i + c] = static_cast<std::uint8_t>(std::fmin(255.0f, std::fmax(0.0f, v)));
                }
                float m = in_blob ? 0.8f : 0.5f + 0.14f * static_cast<float>(i) + 0.01f * static_cast<float>(episode % 3);
                if (chaos) m = 0.4f + 0.001f * static_cast<float>(next() % 9000u);
                else if (!frozen) m *= 1.0f + 0.002f * (static_cast<float>(next() % 11u) - 5.0f);
                const std::uint32_t r = frozen ? 100u : next() % 100u;
                static const float holes[] = {0.0f, std::numeric_limits<float>::quiet_NaN(),
                                              std::numeric_limits<float>::infinity(), -1.0f};
                metres_[i] = r < 6u ? holes[r % 4u] : m;
            }
    }

    FrameInputs inputs() const
    {
        return {ImageView::bgr8(bgr_.data(), W, H), ImageView::depth32f(metres_.data(), W, H)};
    }

private:
    std::uint32_t next() { return rng_.next(); }
    XorShift32 rng_{2463534242u};
    std::vector<std::uint8_t> bgr_;
    std::vector<float> metres_;
};

/// What the run saw: the first broken invariant, how many, and how often
/// each bound was reached (so a check that never bites shows up).
struct Tally {
    long problems = 0;
    std::string first;
    long at_var_min = 0, at_var_max = 0, at_noise_floor = 0, above_var_max = 0, replaced = 0, empty = 0;

    void problem(int frame, const char* mixture, int pixel, const std::string& what)
    {
        if (problems++ == 0)
            first = "frame " + std::to_string(frame) + " " + mixture + " pixel " + std::to_string(pixel) + ": " + what;
    }
};

/// The kernel's noise floor, the same float operations (mixture.h).
float noise_floor(float mean, const rgbdgmm_mixture_params& p)
{
    const float sigma = p.noise_coeff * mean * mean;
    return sigma * sigma;
}

/// A pixel's weights sum to 1 within float rounding after every update but
/// one: when no mode fits a full pixel, MOG2 replaces its weakest mode with
/// weight alpha and scales the others by 1 - alpha without renormalising,
/// leaving 1 - (1 - alpha) * w_weakest, at least 1 - (1 - alpha) / M. The
/// next update normalises again.
bool sum_is_right(double sum, int used, bool holds_alpha, const rgbdgmm_mixture_params& p, Tally& t)
{
    const double tol = (P::modes + 2) * static_cast<double>(std::numeric_limits<float>::epsilon());
    if (std::fabs(sum - 1.0) <= tol) return true;
    const double lowest = 1.0 - (1.0 - static_cast<double>(p.alpha)) / P::modes - tol;
    if (used == P::modes && holds_alpha && sum >= lowest && sum <= 1.0 + tol) {
        ++t.replaced;
        return true;
    }
    return false;
}

void check_mixture(const MixtureState& m, const rgbdgmm_mixture_params& p, int frame, const char* name, Tally& t)
{
    const int plane = m.plane();
    for (int px = 0; px < plane; ++px) {
        const int used = m.modes_used[static_cast<std::size_t>(px)];
        if (used > m.modes) t.problem(frame, name, px, "modes_used " + std::to_string(used) + " > M");
        if (used == 0) ++t.empty;
        double sum = 0.0;
        bool holds_alpha = false;
        float previous = 1.0f;
        for (int k = 0; k < m.modes; ++k) {
            const std::size_t at = static_cast<std::size_t>(k) * plane + px;
            const float w = m.weight[at], v = m.variance[at];
            bool finite = std::isfinite(w) && std::isfinite(v);
            bool zero = w == 0.0f && v == 0.0f;
            for (int c = 0; c < m.channels; ++c) {
                const float mu = m.mean[static_cast<std::size_t>(k * m.channels + c) * plane + px];
                finite = finite && std::isfinite(mu);
                zero = zero && mu == 0.0f;
            }
            const std::string slot = "mode " + std::to_string(k) + " ";
            if (!finite) t.problem(frame, name, px, slot + "holds a NaN or an infinity");
            if (k >= used) {
                if (!zero) t.problem(frame, name, px, slot + "is unused but not zero");
                continue;
            }
            if (!(w >= 0.0f && w <= previous))
                t.problem(frame, name, px, slot + "weight " + std::to_string(w) + " outside [0, previous weight]");
            previous = w;
            sum += static_cast<double>(w);
            holds_alpha = holds_alpha || w == p.alpha;
            const float floor = noise_floor(m.mean[static_cast<std::size_t>(k * m.channels) * plane + px], p);
            const float lo = std::fmax(p.var_min, floor);
            const float hi = std::fmax(p.var_max, lo);
            if (!(v >= lo && v <= hi))
                t.problem(frame, name, px,
                          slot + "variance " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
                              std::to_string(hi) + "]");
            t.at_var_min += v == p.var_min;
            t.at_var_max += v == p.var_max;
            t.at_noise_floor += floor > p.var_min && v == lo;
            t.above_var_max += v > p.var_max;
        }
        if (used > 0 && !sum_is_right(sum, used, holds_alpha, p, t))
            t.problem(frame, name, px, "weights sum to " + std::to_string(sum));
    }
}

void check_result(const Result& r, int frame, Tally& t)
{
    for (std::size_t i = 0; i < r.fused_mask.data.size(); ++i) {
        const int px = static_cast<int>(i);
        const int c = r.colour_mask.data[i], d = r.depth_mask.data[i], f = r.fused_mask.data[i];
        if ((c != 0 && c != 127 && c != 255) || (d != 0 && d != 255) || (f != 0 && f != 255))
            t.problem(frame, "result", px, "a mask value outside 0 / 127 / 255");
        if (std::isnan(r.colour_margin.data[i]) || std::isnan(r.depth_margin.data[i]))
            t.problem(frame, "result", px, "a NaN margin");
    }
}

/// 10^5 frames at `rate` (negative = automatic); returns the tally.
Tally long_run(double rate)
{
    Stress scene;
    Runner<P, ScalarBackend> run(W, H);
    const Params params;
    Tally t;
    for (int n = 0; n < Frames; ++n) {
        scene.render(n);
        const Result& r = run.apply(scene.inputs(), rate);
        // The constants the front end derived for this frame: the bounds to check.
        const FrameParams fp = derive_frame_params(params, rate, static_cast<std::uint64_t>(n) + 1, false);
        check_mixture(run.state().colour, fp.colour, n, "colour", t);
        check_mixture(run.state().depth, fp.depth, n, "depth", t);
        check_result(r, n, t);
    }
    return t;
}

void check_tally(const Tally& t)
{
    CHECK_MESSAGE(t.problems == 0, t.problems << " broken invariants; the first: " << t.first);
    // Each bound was reached, so each check above had something to check.
    CHECK(t.at_var_min > 0);
    CHECK(t.at_var_max > 0);
    CHECK(t.at_noise_floor > 0);
    CHECK(t.above_var_max > 0);
    CHECK(t.replaced > 0);
    MESSAGE("variance at varMin " << t.at_var_min << ", at varMax " << t.at_var_max << ", at the noise floor "
                                  << t.at_noise_floor << ", above varMax " << t.above_var_max
                                  << "; replaced-mode sums " << t.replaced << "; empty pixels " << t.empty);
}

}  // namespace

TEST_CASE("long run, automatic learning rate: 10^5 frames keep the model finite, normalised and clamped")
{
    check_tally(long_run(-1.0));
}

TEST_CASE("long run, fixed learning rate 0.05: 10^5 frames keep the model finite, normalised and clamped")
{
    check_tally(long_run(0.05));
}
