// tests/canary.hpp - a check that fails when the compiler fuses a*b+c.
//
// A pixel's margin is dist2 / (Tb var) with dist2 = ((0 + d0 d0) + d1 d1) + d2 d2
// (kernel/mixture.h). With Tb = var = 1 the margin is dist2 itself, and means
// are chosen so that a fused multiply-add (fma(d2, d2, fma(d1, d1, d0 d0)))
// rounds differently from the separately rounded sum. Built as the project
// builds it (-ffp-contract=off) every backend gives the unfused bits; built
// with -ffp-contract=fast on a machine with FMA (the test_backends_canary
// target, registered as expected to fail) the host backends give the fused
// ones and this check fails - the reason the CMake targets carry the flag.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "cross_check.hpp"

namespace xcheck {

struct CanaryValues {
    float mean[3];
    float unfused;
    float fused;
};

/// Deterministic search for means whose fused and unfused dist2 differ.
inline CanaryValues find_canary()
{
    std::uint32_t r = 2463534242u;
    for (;;) {
        CanaryValues v{};
        for (float& m : v.mean) {
            r ^= r << 13;
            r ^= r >> 17;
            r ^= r << 5;
            m = 1.0f + static_cast<float>(r % 8388608u) / 8388608.0f;  // [1, 2), all mantissa bits
        }
        // volatile stores force rounding after every operation, whatever
        // the contraction setting of this translation unit.
        volatile float s0 = v.mean[0] * v.mean[0];
        volatile float p1 = v.mean[1] * v.mean[1];
        volatile float s1 = s0 + p1;
        volatile float p2 = v.mean[2] * v.mean[2];
        volatile float s2 = s1 + p2;
        v.unfused = s2;
        v.fused = std::fma(v.mean[2], v.mean[2], std::fma(v.mean[1], v.mean[1], v.mean[0] * v.mean[0]));
        if (std::memcmp(&v.unfused, &v.fused, sizeof(float)) != 0) return v;
    }
}

using CanaryPolicy = Policy<Mixtures<1>, ColourBgr8, NoDepth>;

/// Runs the canary pixel, 17 copies in a row (enough for any vector width the
/// compiler might choose, plus a tail), through Backend; returns how many margins differ from the
/// unfused bits, and stores the first margin seen in *first.
template <class Backend>
int canary_mismatches(const typename Backend::Options& options, float* first)
{
    const CanaryValues v = find_canary();
    const int w = 17;
    EngineRunner<CanaryPolicy, Backend> engine(w, 1, options);
    State s = State::for_policy<CanaryPolicy>(w, 1, w, 1);
    for (int p = 0; p < w; ++p) {
        s.colour.modes_used[p] = 1;
        s.colour.weight[p] = 1.0f;
        s.colour.variance[p] = 1.0f;
        for (int c = 0; c < 3; ++c) s.colour.mean[static_cast<std::size_t>(c) * w + p] = v.mean[c];
    }
    engine.set_state(s);
    FrameParams fp = derive_frame_params(Params{}, 0.0, 1, false);
    fp.colour.var_threshold = 1.0f;
    fp.colour.var_threshold_gen = 1.0f;
    fp.colour.detect_shadows = 0;
    const std::vector<std::uint8_t> black(static_cast<std::size_t>(w) * 3, 0);
    FrameInputs in;
    in.colour = ImageView::bgr8(black.data(), w, 1);
    const Result& r = engine.apply(in, fp);
    int bad = 0;
    for (int p = 0; p < w; ++p) bad += std::memcmp(&r.colour_margin.data[p], &v.unfused, sizeof(float)) != 0;
    *first = r.colour_margin.data[0];
    return bad;
}

}  // namespace xcheck
