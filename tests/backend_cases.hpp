// tests/backend_cases.hpp - the backend configurations the cross-checks
// run, derived from rgbdgmm::BuiltBackends (every backend but the reference,
// each with several thread counts where its Options take one), and the runs
// they share: the moving-object scene and the adversarial models, each
// compared with the reference backend after every frame.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <tuple>

#include "cross_check.hpp"
#include "rgbdgmm/backends/all.hpp"

namespace xcheck {

/// The backend every other one must equal byte for byte.
using Reference = first_backend<BuiltBackends>;

/// One configuration of a backend: its default Options, with `Threads`
/// threads where they take a count (0: the default count).
template <class Backend, int Threads = 0>
struct BackendCase {
    using backend = Backend;
    static typename Backend::Options options()
    {
        typename Backend::Options o{};
        if constexpr (Threads > 0) o.threads = Threads;
        return o;
    }
    static std::string name()
    {
        return Threads > 0 ? std::string(Backend::name) + "(" + std::to_string(Threads) + ")" : std::string(Backend::name);
    }
    /// Frames of the large (640x480, 641x479) runs: the most for the
    /// configuration that runs everywhere (two threads), fewer for the others.
    static constexpr int large_frames = Threads == 2 ? 130 : Threads > 0 ? 40 : 60;
};

// The one place that says how each backend is tested.
/// Every configuration a backend is cross-checked in: one, two and seven
/// threads (one band, an even split, more threads than some frames have
/// rows) where its Options take a count, else its defaults.
template <class Backend>
using configurations_of =
    std::conditional_t<has_thread_count<Backend>::value,
                       std::tuple<BackendCase<Backend, 1>, BackendCase<Backend, 2>, BackendCase<Backend, 7>>,
                       std::tuple<BackendCase<Backend>>>;
/// The configuration of a backend the single-configuration checks use.
template <class Backend>
using main_configuration = std::conditional_t<has_thread_count<Backend>::value, BackendCase<Backend, 2>, BackendCase<Backend>>;

namespace detail {
template <class... Tuples>
using tuple_cat_t = decltype(std::tuple_cat(std::declval<Tuples>()...));

template <class Reference, class... Backends>
auto checked_configurations(BackendList<Reference, Backends...>) -> tuple_cat_t<configurations_of<Backends>...>;
template <class Reference, class... Backends>
auto checked_main(BackendList<Reference, Backends...>) -> std::tuple<main_configuration<Backends>...>;
template <class... Backends>
auto every_main(BackendList<Backends...>) -> std::tuple<main_configuration<Backends>...>;
}  // namespace detail

/// Every configuration of every backend but the reference (doctest's
/// TEST_CASE_TEMPLATE_APPLY takes these tuples).
using CheckedConfigurations = decltype(detail::checked_configurations(BuiltBackends{}));
/// The main configuration of every backend but the reference.
using CheckedBackends = decltype(detail::checked_main(BuiltBackends{}));
/// The main configuration of every backend, the reference included.
using EveryBackend = decltype(detail::every_main(BuiltBackends{}));

/// Calls f(type_tag<Case>{}) for each Case of a tuple of them.
template <class... Cases, class F>
void for_each_case(std::tuple<Cases...>*, F&& f)
{
    (f(type_tag<Cases>{}), ...);
}
template <class Tuple, class F>
void for_each_case(F&& f)
{
    for_each_case(static_cast<Tuple*>(nullptr), f);
}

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

/// Runs `frames` frames of the scene through the reference backend and Case's,
/// comparing everything after each frame; gives the first difference, or
/// nothing where every frame agreed.
template <class Case, class P>
std::string scene_difference(int w, int h, int frames)
{
    Scene scene(w, h);
    Runner<P, Reference> ref(w, h);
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
                   " frame " + std::to_string(n) + " differs from the reference backend:\n" + report;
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

/// Frame constants with extreme values, cycling with the frame number; the
/// spatial stage off, 3x3, 5x5, 7x7 and at its largest window in turn, with
/// every rule from 1 to 7 eighths.
inline FrameParams adversarial_params(int n)
{
    FrameParams fp = derive_frame_params(Params{}, -1.0, static_cast<std::uint64_t>(n) + 1, false);
    const int radii[] = {0, 1, 2, 3, RGBDGMM_SPATIAL_MAX_WINDOW / 2};
    fp.spatial_radius = radii[n % 5];
    fp.spatial_keep = 1 + n % 7;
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
    EngineRunner<P, Reference> ref(w, h);
    EngineRunner<P, typename Case::backend> got(w, h, Case::options());
    const State start = crafted_state<P>(w, h);
    ref.set_state(start);
    got.set_state(start);
    for (int n = 0; n < 36; ++n) {
        scene.render(n * 9);
        const FrameInputs in = scene.inputs<P>();
        const FrameParams fp = adversarial_params(n);
        ref.apply(in, fp);
        got.apply(in, fp);
        const std::string report = frame_difference(ref, got);
        if (!report.empty()) {
            FAIL_CHECK(Case::name() << " " << policy_name<P>() << " " << w << "x" << h << " adversarial frame " << n
                                    << " differs from the reference backend:\n"
                                    << report);
            return false;
        }
        if (n == 17) {  // start over from the crafted model once more
            ref.set_state(start);
            got.set_state(start);
        }
    }
    return true;
}

inline double seconds_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace xcheck
