// Single-pixel updates of the mixture kernel, each against values worked out
// by hand from the MOG2 rule (kernel/mixture.h's header comment), step by step
// in float as the rule states them.
#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "rgbdgmm/backends/scalar.hpp"
#include "rgbdgmm/kernel/mixture.h"
#include "rgbdgmm/params.hpp"

namespace {

// One pixel's mixture (plane = 1), M modes of C channels, updated through
// the scalar backend's entry for a run of pixels shorter than a lane batch.
struct Pixel {
    int M, C;
    std::vector<float> weight, variance, mean;
    rgbdgmm_u8 modes = 0;
    float chroma = 0.0f, hue = 0.0f;  ///< the last update's colour evidence
    Pixel(int m, int c) : M(m), C(c), weight(m), variance(m), mean(m * c) {}
    void set(int mode, float w, float var, std::vector<float> mu)
    {
        weight[mode] = w;
        variance[mode] = var;
        for (int c = 0; c < C; ++c) mean[mode * C + c] = mu[c];
    }
    int update(std::vector<float> x, const rgbdgmm_mixture_params& p, float* margin)
    {
        rgbdgmm::MixtureState s(M, C, 1, 1);
        s.weight = weight;
        s.variance = variance;
        s.mean = mean;
        s.modes_used[0] = modes;
        rgbdgmm_lane_batch b{};
        for (int c = 0; c < C; ++c) b.x[c][0] = x[c];
        b.learn[0] = -1;
        if (M == 3 && C == 1)
            rgbdgmm::host::update_batch<3, 1>(s, 0, 1, p, b);
        else if (M == 5 && C == 1)
            rgbdgmm::host::update_batch<5, 1>(s, 0, 1, p, b);
        else if (M == 5 && C == 3)
            rgbdgmm::host::update_batch<5, 3>(s, 0, 1, p, b);
        else
            FAIL("no instantiation for M = " << M << ", C = " << C);
        weight = s.weight;
        variance = s.variance;
        mean = s.mean;
        modes = s.modes_used[0];
        float margins[RGBDGMM_LANES], chromas[RGBDGMM_LANES], hues[RGBDGMM_LANES];
        int labels[RGBDGMM_LANES];
        rgbdgmm_vstore(margins, b.margin);
        rgbdgmm_vstore(chromas, b.chroma);
        rgbdgmm_vstore(hues, b.hue);
        rgbdgmm_vstore_i(labels, b.label);
        *margin = margins[0];
        chroma = chromas[0];
        hue = hues[0];
        return labels[0];
    }
};

rgbdgmm_mixture_params colour_params(double lr)
{
    return rgbdgmm::derive(rgbdgmm::colour_defaults(), lr, 2);
}

}  // namespace

TEST_CASE("first sample of an empty pixel makes one mode of weight 1, and is foreground")
{
    Pixel px(5, 3);
    float margin = 0.0f;
    rgbdgmm_mixture_params p = colour_params(0.5);
    p.detect_shadows = 0;
    CHECK(px.update({10.0f, 20.0f, 30.0f}, p, &margin) == 255);
    CHECK(px.modes == 1);
    CHECK(px.weight[0] == 1.0f);
    CHECK(px.variance[0] == 15.0f);
    CHECK(px.mean[0] == 10.0f);
    CHECK(px.mean[1] == 20.0f);
    CHECK(px.mean[2] == 30.0f);
    CHECK(margin == RGBDGMM_FLT_MAX);
    // As in MOG2, the shadow test runs on the updated model, where the new
    // mode equals the sample: with shadows on, a first frame is all shadow.
    Pixel again(5, 3);
    p.detect_shadows = 1;
    CHECK(again.update({10.0f, 20.0f, 30.0f}, p, &margin) == 127);
}

TEST_CASE("a fitting sample moves the mean and variance by rho = alpha / w and is background")
{
    Pixel px(5, 3);
    px.modes = 1;
    px.set(0, 1.0f, 15.0f, {100.0f, 100.0f, 100.0f});
    const rgbdgmm_mixture_params p = colour_params(0.002);
    float margin = 0.0f;
    CHECK(px.update({102.0f, 101.0f, 100.0f}, p, &margin) == 0);

    // By hand: D^2 = 2^2 + 1^2 + 0 = 5 < Tg * var = 135: fits; 5 < Tb * var = 240: background.
    const float alpha = 0.002f;
    const float prune = static_cast<float>(-0.002 * static_cast<double>(0.05f));
    float w = (1.0f - alpha) * 1.0f + prune;
    w += alpha;
    const float rho = alpha / w;
    CHECK(px.mean[0] == 100.0f - rho * (100.0f - 102.0f));
    CHECK(px.mean[1] == 100.0f - rho * (100.0f - 101.0f));
    CHECK(px.mean[2] == 100.0f);
    CHECK(px.variance[0] == 15.0f + rho * (5.0f - 15.0f));
    CHECK(px.weight[0] == w * (1.0f / w));
    CHECK(margin == 5.0f / (16.0f * 15.0f));
    CHECK(px.modes == 1);
}

TEST_CASE("a sample that fits no mode adds one of weight alpha behind the others")
{
    Pixel px(5, 3);
    px.modes = 1;
    px.set(0, 1.0f, 15.0f, {100.0f, 100.0f, 100.0f});
    const rgbdgmm_mixture_params p = colour_params(0.01);
    float margin = 0.0f;
    CHECK(px.update({160.0f, 100.0f, 100.0f}, p, &margin) == 255);
    const float alpha = 0.01f;
    const float prune = static_cast<float>(-0.01 * static_cast<double>(0.05f));
    const float w0 = (1.0f - alpha) * 1.0f + prune;  // decayed, no fit
    CHECK(px.modes == 2);
    CHECK(px.weight[0] == w0 * (1.0f / w0) * (1.0f - alpha));
    CHECK(px.weight[1] == alpha);
    CHECK(px.mean[3] == 160.0f);
    CHECK(px.variance[1] == 15.0f);
    CHECK(margin == 3600.0f / (16.0f * 15.0f));
}

TEST_CASE("when all M modes are in use the new mode replaces the weakest")
{
    Pixel px(3, 1);
    px.modes = 3;
    px.set(0, 0.6f, 15.0f, {10.0f});
    px.set(1, 0.3f, 15.0f, {50.0f});
    px.set(2, 0.1f, 15.0f, {90.0f});
    float margin;
    px.update({200.0f}, colour_params(0.01), &margin);
    CHECK(px.modes == 3);
    CHECK(px.mean[0] == 10.0f);
    CHECK(px.mean[1] == 50.0f);
    CHECK(px.mean[2] == 200.0f);
    CHECK(px.weight[2] == 0.01f);
}

TEST_CASE("a mode whose weight falls below zero is pruned and its slot zeroed")
{
    Pixel px(5, 1);
    px.modes = 2;
    px.set(0, 0.99999f, 15.0f, {50.0f});
    px.set(1, 0.00001f, 15.0f, {200.0f});
    float margin;
    // alpha 0.01: w1 = 0.99 * 1e-5 - 5e-4 < 0 -> dropped; the sample fits mode 0.
    CHECK(px.update({50.0f}, colour_params(0.01), &margin) == 0);
    CHECK(px.modes == 1);
    CHECK(px.weight[0] == 1.0f);
    CHECK(px.weight[1] == 0.0f);
    CHECK(px.variance[1] == 0.0f);
    CHECK(px.mean[1] == 0.0f);
}

TEST_CASE("a fitted mode that becomes heavier than its predecessor moves up (re-sorting)")
{
    Pixel px(5, 1);
    px.modes = 2;
    px.set(0, 0.5f, 15.0f, {20.0f});
    px.set(1, 0.5f, 20.0f, {80.0f});
    float margin;
    px.update({80.0f}, colour_params(0.01), &margin);
    CHECK(px.modes == 2);
    CHECK(px.mean[0] == 80.0f);  // the fitted mode is first now
    CHECK(px.mean[1] == 20.0f);
    const float alpha = 0.01f;
    const float prune = static_cast<float>(-0.01 * static_cast<double>(0.05f));
    const float w_other = 0.99f * 0.5f + prune;
    const float w_fit = 0.99f * 0.5f + prune + alpha;
    const float inv = 1.0f / (w_other + w_fit);
    CHECK(px.weight[0] == w_fit * inv);
    CHECK(px.weight[1] == w_other * inv);
    // Its variance went with it: 20 + rho (0 - 20), clamped to >= 4.
    const float rho = alpha / w_fit;
    CHECK(px.variance[0] == 20.0f + rho * (0.0f - 20.0f));
    CHECK(px.variance[1] == 15.0f);
}

TEST_CASE("weights are renormalised to the decayed total")
{
    Pixel px(5, 1);
    px.modes = 2;
    px.set(0, 0.7f, 15.0f, {20.0f});
    px.set(1, 0.2f, 15.0f, {80.0f});  // sums to 0.9, not 1
    float margin;
    px.update({20.0f}, colour_params(0.01), &margin);
    const float prune = static_cast<float>(-0.01 * static_cast<double>(0.05f));
    const float w0 = 0.99f * 0.7f + prune + 0.01f;
    const float w1 = 0.99f * 0.2f + prune;
    const float inv = 1.0f / (w0 + w1);
    CHECK(px.weight[0] == w0 * inv);
    CHECK(px.weight[1] == w1 * inv);
}

TEST_CASE("variance is clamped at varMin and at varMax")
{
    const rgbdgmm_mixture_params p = colour_params(0.5);
    float margin;
    SUBCASE("lower clamp")
    {
        Pixel px(5, 1);
        px.modes = 1;
        px.set(0, 1.0f, 4.0f, {30.0f});
        px.update({30.0f}, p, &margin);  // var + rho (0 - var) < 4
        CHECK(px.variance[0] == 4.0f);
    }
    SUBCASE("upper clamp")
    {
        Pixel px(5, 1);
        px.modes = 1;
        px.set(0, 1.0f, 75.0f, {30.0f});
        px.update({30.0f + 25.0f}, p, &margin);  // D^2 = 625 < 9 * 75; var -> 75 + rho * 550 > 75
        CHECK(px.variance[0] == 75.0f);
    }
}

TEST_CASE("learning rate 0 classifies but leaves every byte of the model untouched")
{
    Pixel px(5, 3);
    px.modes = 2;
    px.set(0, 0.5f, 15.0f, {20.0f, 20.0f, 20.0f});
    px.set(1, 0.5f, 15.0f, {80.0f, 80.0f, 80.0f});  // a tie OpenCV would re-sort
    const Pixel before = px;
    const rgbdgmm_mixture_params p = colour_params(0.0);
    REQUIRE(p.alpha == 0.0f);
    float margin;
    CHECK(px.update({80.0f, 80.0f, 80.0f}, p, &margin) == 0);
    CHECK(px.update({200.0f, 0.0f, 0.0f}, p, &margin) == 255);
    CHECK(px.modes == before.modes);
    CHECK(std::memcmp(px.weight.data(), before.weight.data(), sizeof(float) * 5) == 0);
    CHECK(std::memcmp(px.variance.data(), before.variance.data(), sizeof(float) * 5) == 0);
    CHECK(std::memcmp(px.mean.data(), before.mean.data(), sizeof(float) * 15) == 0);
}

TEST_CASE("warm-up learning rate is 1 / min(2n, history), then the given rate")
{
    CHECK(rgbdgmm::effective_learning_rate(-1.0, 1, 500) == 0.5);
    CHECK(rgbdgmm::effective_learning_rate(-1.0, 100, 500) == 1.0 / 200.0);
    CHECK(rgbdgmm::effective_learning_rate(-1.0, 250, 500) == 1.0 / 500.0);
    CHECK(rgbdgmm::effective_learning_rate(-1.0, 10000, 500) == 1.0 / 500.0);
    CHECK(rgbdgmm::effective_learning_rate(0.01, 5, 500) == 0.01);
    // MOG2 uses the warm-up rate on the very first frame whatever was asked.
    CHECK(rgbdgmm::effective_learning_rate(0.01, 1, 500) == 0.5);
    const rgbdgmm_mixture_params k = rgbdgmm::derive(rgbdgmm::colour_defaults(), -1.0, 100);
    CHECK(k.alpha == 0.005f);
    CHECK(k.one_minus_alpha == 1.0f - 0.005f);
    CHECK(k.prune == static_cast<float>(-0.005 * static_cast<double>(0.05f)));
}

TEST_CASE("shadow: a darker copy of the background is labelled with the shadow value")
{
    Pixel px(5, 3);
    px.modes = 1;
    px.set(0, 1.0f, 15.0f, {100.0f, 120.0f, 140.0f});
    float margin;
    rgbdgmm_mixture_params p = colour_params(0.002);
    CHECK(px.update({70.0f, 84.0f, 98.0f}, p, &margin) == 127);  // 0.7 x the background
    p.detect_shadows = 0;
    CHECK(px.update({70.0f, 84.0f, 98.0f}, p, &margin) == 255);
    p.detect_shadows = 1;
    CHECK(px.update({30.0f, 36.0f, 42.0f}, p, &margin) == 255);  // 0.3 x: darker than tau allows
}

TEST_CASE("depth: the variance floor follows the Kinect noise model sigma = c z^2")
{
    rgbdgmm::MixtureParams d = rgbdgmm::depth_defaults();
    const rgbdgmm_mixture_params p = rgbdgmm::derive(d, 0.5, 2);
    Pixel px(3, 1);
    float margin;
    px.update({3000.0f}, p, &margin);
    // sigma at 3 m: 1.6e-6 * 3000^2 = 14.4 mm; the new mode's variance is max(varInit = 400, 14.4^2).
    CHECK(px.variance[0] == 400.0f);
    px.modes = 1;
    px.set(0, 1.0f, 4.0f, {3000.0f});
    px.update({3000.0f}, p, &margin);
    const float sigma = p.noise_coeff * 3000.0f * 3000.0f;
    CHECK(px.variance[0] == sigma * sigma);
    CHECK(px.variance[0] == doctest::Approx(207.36));
}

TEST_CASE("margin is the smallest D^2 / (Tb var) over the background modes only")
{
    Pixel px(5, 1);
    px.modes = 2;
    px.set(0, 0.95f, 10.0f, {100.0f});
    px.set(1, 0.05f, 10.0f, {130.0f});  // beyond TB = 0.9: not background
    float margin;
    CHECK(px.update({128.0f}, colour_params(0.0), &margin) == 255);
    CHECK(margin == 784.0f / (16.0f * 10.0f));
}

TEST_CASE("background value is the weighted mean of the modes within TB")
{
    Pixel px(5, 1);
    px.modes = 3;
    px.set(0, 0.6f, 15.0f, {100.0f});
    px.set(1, 0.35f, 15.0f, {50.0f});
    px.set(2, 0.05f, 15.0f, {0.0f});
    float out;
    rgbdgmm_mixture_background(px.weight.data(), px.mean.data(), &px.modes, 0, 1, 1, 0.9f, &out);
    const float acc = 0.6f * 100.0f + 0.35f * 50.0f;
    CHECK(out == acc * (1.0f / (0.6f + 0.35f)));
}

TEST_CASE("rounding helper rounds half to even and clamps")
{
    CHECK(rgbdgmm_round_clamp(2.5f, 0, 255) == 2);
    CHECK(rgbdgmm_round_clamp(3.5f, 0, 255) == 4);
    CHECK(rgbdgmm_round_clamp(3.49f, 0, 255) == 3);
    CHECK(rgbdgmm_round_clamp(-3.0f, 0, 255) == 0);
    CHECK(rgbdgmm_round_clamp(254.6f, 0, 255) == 255);
    CHECK(rgbdgmm_round_clamp(1000.0f, 0, 255) == 255);
    CHECK(rgbdgmm_round_clamp(0.0f / 1.0f, 0, 255) == 0);
}

TEST_CASE("colour evidence: a change of brightness has no chroma, a change of hue has")
{
    // One grey background mode, var 10; classify only (rate 0).
    const rgbdgmm_mixture_params p = colour_params(0.0);
    Pixel px(5, 3);
    px.modes = 1;
    px.set(0, 1.0f, 10.0f, {100.0f, 100.0f, 100.0f});
    float margin = 0.0f;
    // Half as bright: far from the background (D^2 = 7500, margin 7500 / 160),
    // yet exactly the background's colour scaled by a = 0.5 (MOG2's shadow test agrees).
    CHECK(px.update({50.0f, 50.0f, 50.0f}, p, &margin) == p.shadow_value);
    CHECK(margin == 7500.0f / 160.0f);
    CHECK(px.chroma == 0.0f);
    CHECK(px.hue == 0.0f);
    // (100, 100, 130): a = 33000 / 30000 = 1.1, CD = (-10, -10, 20), CD^2 = 600:
    // chroma 600 / (10 / 3) = 180 (one channel's noise variance is var / 3),
    // hue 600 / (1.1^2 * 30000) = tan^2 of the angle.
    px.update({100.0f, 100.0f, 130.0f}, p, &margin);
    CHECK(margin == 900.0f / 160.0f);
    CHECK(px.chroma == 600.0f / (10.0f / 3.0f));
    CHECK(px.hue == doctest::Approx(600.0 / (1.21 * 30000.0)).epsilon(1e-4));
    // chroma / hue is the brightness over one channel's noise: (a mu)^2 / (var / 3).
    CHECK(px.chroma / px.hue == doctest::Approx(1.21 * 30000.0 * 3.0 / 10.0).epsilon(1e-4));
    // The chroma is part of the margin: |x - mu|^2 = CD^2 + (1 - a)^2 mu.mu.
    CHECK(px.chroma <= 3.0f * 16.0f * margin);
    // The nearest background mode is the one measured: a red second mode.
    px.set(0, 0.6f, 10.0f, {100.0f, 100.0f, 100.0f});
    px.set(1, 0.4f, 10.0f, {0.0f, 0.0f, 200.0f});
    px.modes = 2;
    px.update({0.0f, 0.0f, 100.0f}, p, &margin);
    CHECK(margin == 10000.0f / 160.0f);  // (0,0,100) is nearer the red mode than the grey one
    CHECK(px.chroma == 0.0f);             // and is that red at half brightness
    // No background mode yet: nothing is known.
    Pixel empty(5, 3);
    empty.update({10.0f, 20.0f, 30.0f}, p, &margin);
    CHECK(empty.chroma == RGBDGMM_FLT_MAX);
    CHECK(empty.hue == RGBDGMM_FLT_MAX);
    // A black background: a = 0, so every colour is all chroma and the hue unknown.
    Pixel black(5, 3);
    black.modes = 1;
    black.set(0, 1.0f, 10.0f, {0.0f, 0.0f, 0.0f});
    black.update({30.0f, 40.0f, 0.0f}, p, &margin);
    CHECK(black.chroma == 2500.0f / (10.0f / 3.0f));
    CHECK(black.hue == RGBDGMM_FLT_MAX);
    // A background pixel claims nothing: its evidence is 0.
    CHECK(black.update({1.0f, 2.0f, 0.0f}, p, &margin) == RGBDGMM_LABEL_BACKGROUND);
    CHECK(black.chroma == 0.0f);
    CHECK(black.hue == 0.0f);
    // Depth (one channel) has no colour evidence.
    Pixel depth(5, 1);
    depth.modes = 1;
    depth.set(0, 1.0f, 100.0f, {2000.0f});
    depth.update({2010.0f}, rgbdgmm::derive(rgbdgmm::depth_defaults(), 0.0, 1), &margin);
    CHECK(depth.chroma == RGBDGMM_FLT_MAX);
    CHECK(depth.hue == RGBDGMM_FLT_MAX);
}
