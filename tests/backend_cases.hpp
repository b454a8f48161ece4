// tests/backend_cases.hpp - the backend configurations the cross-checks
// run (threaded with several thread counts, OpenCL where built) and the runs
// they share: the moving-object scene and the adversarial models, each
// compared with the scalar backend after every frame.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "cross_check.hpp"
#include "rgbdgmm/backends/threaded.hpp"
#ifdef RGBDGMM_TEST_OPENCL
#include "rgbdgmm/backends/opencl.hpp"
#endif

namespace xcheck {

template <int Threads>
struct ThreadedCase {
    using backend = ThreadedBackend;
    static ThreadedBackend::Options options()
    {
        ThreadedBackend::Options o;
        o.threads = Threads;
        return o;
    }
    static std::string name()
    {
        return std::string("threaded(") + std::to_string(Threads) + ")";
    }
    /// Frames of the large (640x480, 641x479) runs.
    static constexpr int large_frames = Threads == 2 ? 130 : 40;
};

struct ScalarCanaryCase {
    using backend = ScalarBackend;
    static ScalarBackend::Options options() { return {}; }
    static std::string name() { return "scalar"; }
    static constexpr int large_frames = 0;
};

#ifdef RGBDGMM_TEST_OPENCL
struct OpenCLCase {
    using backend = OpenCLBackend;
    static OpenCLBackend::Options options() { return OpenCLBackend::Options{}; }
    static std::string name() { return "opencl"; }
    static constexpr int large_frames = 60;
};
#endif

/// What differs between two runners after a frame, result and state; empty
/// where nothing does.
template <class Ref, class Got>
std::string frame_difference(const Ref& ref, const Got& got)
{
    std::string report;
    const bool same_result = compare_result(ref.result(), got.result(), report);
    const bool same_state = compare_state(ref.state(), got.state(), report);
    return same_result && same_state ? std::string() : report;
}

/// Runs `frames` frames of the scene through the scalar backend and Case's,
/// comparing everything after each frame; gives the first difference, or
/// nothing where every frame agreed.
template <class Case, class P>
std::string scene_difference(int w, int h, int frames)
{
    Scene scene(w, h);
    Runner<P, ScalarBackend> ref(w, h);
    Runner<P, typename Case::backend> got(w, h, Case::options());
    for (int n = 0; n < frames; ++n) {
        scene.render(n);
        const FrameInputs in = scene.inputs<P>();
        const double lr = schedule_rate(n);
        ref.apply(in, lr);
        got.apply(in, lr);
        const std::string report = frame_difference(ref, got);
        if (!report.empty())
            return Case::name() + " " + policy_name<P>() + " " + std::to_string(w) + "x" + std::to_string(h) +
                   " frame " + std::to_string(n) + " differs from the scalar backend:\n" + report;
    }
    return {};
}

/// scene_difference as a check: fails the test case with the report.
template <class Case, class P>
bool cross_check_scene(int w, int h, int frames)
{
    const std::string difference = scene_difference<Case, P>(w, h, frames);
    if (!difference.empty()) FAIL_CHECK(difference);
    return difference.empty();
}

/// A model with the corners the scene rarely reaches: equal weights (ties in
/// the ordering), variances at both clamps, near-denormal and denormal
/// weights, empty pixels. Sorted by decreasing weight, unused slots zero.
template <class P>
State crafted_state(int w, int h)
{
    State s = State::for_policy<P>(w, h, w, h);
    auto fill = [](MixtureState& m, float base, float spread, float var_lo, float var_hi) {
        const int plane = m.plane();
        const int M = m.modes;
        for (int p = 0; p < plane; ++p) {
            const int kind = p % 7;
            int used = 0;
            float wt[RGBDGMM_MAX_MODES] = {};
            float vr[RGBDGMM_MAX_MODES] = {};
            switch (kind) {
            case 0:  // ties: every mode the same weight, smallest variance
                used = M;
                for (int k = 0; k < M; ++k) wt[k] = 1.0f / static_cast<float>(M), vr[k] = var_lo;
                break;
            case 1:  // ties at the largest variance
                used = M;
                for (int k = 0; k < M; ++k) wt[k] = 1.0f / static_cast<float>(M), vr[k] = var_hi;
                break;
            case 2:  // near-denormal and denormal weights
                used = M < 2 ? M : 2;
                wt[0] = 1.1754944e-38f;
                wt[1] = 1.0e-40f;
                vr[0] = vr[1] = var_lo;
                break;
            case 3:  // one mode at the smallest normal weight
                used = 1;
                wt[0] = 1.17549435e-38f;
                vr[0] = var_hi;
                break;
            case 4:  // a heavy mode, then a tie in the tail
                used = M;
                wt[0] = 0.5f;
                for (int k = 1; k < M; ++k) wt[k] = 0.5f / static_cast<float>(M - 1), vr[k] = var_hi;
                vr[0] = var_lo;
                break;
            case 5:  // empty
                used = 0;
                break;
            default:  // weights summing to more than 1 (a hand-edited model)
                used = M;
                for (int k = 0; k < M; ++k) wt[k] = 0.9f, vr[k] = 0.5f * (var_lo + var_hi);
                break;
            }
            m.modes_used[p] = static_cast<std::uint8_t>(used);
            for (int k = 0; k < used; ++k) {
                m.weight[static_cast<std::size_t>(k) * plane + p] = wt[k];
                m.variance[static_cast<std::size_t>(k) * plane + p] = vr[k];
                for (int c = 0; c < m.channels; ++c)
                    m.mean[static_cast<std::size_t>(k * m.channels + c) * plane + p] =
                        base + spread * static_cast<float>((p * 3 + k * 5 + c) % 11);
            }
        }
    };
    if constexpr (P::has_colour) fill(s.colour, 40.0f, 15.0f, 4.0f, 75.0f);
    if constexpr (P::depth_mixture) fill(s.depth, 1800.0f, 150.0f, 4.0f, 2500.0f);
    if constexpr (P::fuses) {
        // Counters -3..3, within what the rule may keep (0 for a memoryless one).
        const int limit = std::min(3, fusion_counter_limit<typename P::fusion>::value);
        for (std::size_t p = 0; p < s.fusion_counter.size(); ++p) {
            const int c = static_cast<int>(p % 7) - 3;
            s.fusion_counter[p] = static_cast<std::int8_t>(std::max(-limit, std::min(limit, c)));
            s.fusion_output[p] = static_cast<std::uint8_t>(p % 2);
        }
    }
    return s;
}

/// Frame constants with extreme values, cycling with the frame number.
inline FrameParams adversarial_params(int n)
{
    FrameParams fp = derive_frame_params(Params{}, -1.0, static_cast<std::uint64_t>(n) + 1);
    auto both = [&](auto&& f) {
        f(fp.colour);
        f(fp.depth);
    };
    switch (n % 6) {
    case 0:  // learning rate 1: oma = 0
        both([](rgbdgmm_mixture_params& p) {
            p.alpha = 1.0f;
            p.one_minus_alpha = 0.0f;
            p.prune = -0.05f;
        });
        break;
    case 1:  // learning rate 0: classify only
        both([](rgbdgmm_mixture_params& p) {
            p.alpha = 0.0f;
            p.one_minus_alpha = 1.0f;
            p.prune = -0.0f;
        });
        break;
    case 2:  // both clamps at once
        both([](rgbdgmm_mixture_params& p) { p.var_min = p.var_max = p.var_init; });
        break;
    case 3:  // a tiny learning rate: weights decay towards the denormals
        both([](rgbdgmm_mixture_params& p) {
            p.alpha = 1.0e-30f;
            p.one_minus_alpha = 1.0f;
            p.prune = -5.0e-32f;
        });
        break;
    case 4:  // no pruning prior, a generous fit
        both([](rgbdgmm_mixture_params& p) {
            p.prune = 0.0f;
            p.var_threshold_gen = 64.0f;
        });
        break;
    default:
        break;
    }
    return fp;
}

template <class Case, class P>
bool adversarial_run(int w, int h)
{
    Scene scene(w, h, 777u);
    Runner<P, ScalarBackend> ref(w, h);
    Runner<P, typename Case::backend> got(w, h, Case::options());
    const State start = crafted_state<P>(w, h);
    ref.set_state(start, 10);
    got.set_state(start, 10);
    for (int n = 0; n < 36; ++n) {
        scene.render(n * 9);
        const FrameInputs in = scene.inputs<P>();
        const FrameParams fp = adversarial_params(n);
        ref.apply_raw(in, fp);
        got.apply_raw(in, fp);
        const std::string report = frame_difference(ref, got);
        if (!report.empty()) {
            FAIL_CHECK(Case::name() << " " << policy_name<P>() << " " << w << "x" << h << " adversarial frame " << n
                                    << " differs from the scalar backend:\n"
                                    << report);
            return false;
        }
        if (n == 17) {  // start over from the crafted model once more
            ref.set_state(start, 10);
            got.set_state(start, 10);
        }
    }
    return true;
}

inline double seconds_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace xcheck
