/* rgbdgmm/kernel/mixture.h - the per-pixel Gaussian-mixture update (MOG2
 * rule), for RGBDGMM_LANES pixels side by side (compat.h's lane vectors).
 *
 * Zivkovic's adaptive mixture (2004, 2006) step for step as OpenCV's CPU
 * implementation of BackgroundSubtractorMOG2 performs it, operation for
 * operation in the same order, so its masks are reproduced, plus:
 *   - alpha == 0 classifies without writing anything back: the model is left
 *     bit for bit untouched (OpenCV still re-sorts ties and renormalises);
 *   - a per-mode variance floor that grows with the mean (noise_coeff, used by
 *     the depth mixture: the sensor's noise grows with distance);
 *   - the pixel's margin: the smallest D^2 / (Tb * var) over the background
 *     modes, i.e. how far, in units of the background threshold, the pixel
 *     lies from its background (< 1 usually means background; RGBDGMM_FLT_MAX
 *     when the mixture has no background mode yet);
 *   - for colour, where it is not background, the nearest background mode's
 *     chroma and hue evidence (rgbdgmm_colour_evidence): what of the
 *     difference no change of illumination explains (0 where background).
 *
 * Per mode, in order of decreasing weight:
 *   w <- (1 - alpha) w - alpha cT
 *   the first mode with D^2 < Tg var "fits": w += alpha, rho = alpha / w,
 *   mean -= rho (mean - x), var <- clamp(var + rho (D^2 - var)), and the mode
 *   bubbles up past lighter predecessors;
 *   the pixel is background if a mode met before the weight share TB fits
 *   with D^2 < Tb var; a weight that falls below zero drops its mode.
 * Weights are renormalised (guarded against a zero sum); with no fit and
 * alpha > 0 a new mode (w = alpha, mean = x, var = var_init) replaces the
 * weakest.
 *
 * Written as masked lane operations so that the host compiler runs it in
 * SIMD registers (bench/: bench_mixture against bench_mixture_one_lane
 * measures what that gains).
 */
#ifndef RGBDGMM_KERNEL_MIXTURE_H
#define RGBDGMM_KERNEL_MIXTURE_H

#include "compat.h"
#include "params.h"
#include "state.h"

#define RGBDGMM_LABEL_BACKGROUND 0
#define RGBDGMM_LABEL_FOREGROUND 255

/* The sensor's own variance at this mean: (noise_coeff * mean^2)^2 for depth,
 * whose noise grows with the square of the distance; 0 for colour. No mode's
 * variance is allowed below it. */
RGBDGMM_INLINE RGBDGMM_HOT rgbdgmm_vf rgbdgmm_noise_variance(rgbdgmm_vf mean, rgbdgmm_mixture_params p)
{
    rgbdgmm_vf sigma = p.noise_coeff * mean * mean;
    return sigma * sigma;
}

/* In the lanes of `swap`, exchange modes i and i-1 of the private copy. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_swap_down(rgbdgmm_vf* w, rgbdgmm_vf* var, rgbdgmm_vf* mu, int channels, int i,
                                                  rgbdgmm_vi swap)
{
    rgbdgmm_vf a = w[i];
    rgbdgmm_vf b = w[i - 1];
    w[i] = swap ? b : a;
    w[i - 1] = swap ? a : b;
    a = var[i];
    b = var[i - 1];
    var[i] = swap ? b : a;
    var[i - 1] = swap ? a : b;
    for (int c = 0; c < channels; ++c) {
        a = mu[i * channels + c];
        b = mu[(i - 1) * channels + c];
        mu[i * channels + c] = swap ? b : a;
        mu[(i - 1) * channels + c] = swap ? a : b;
    }
}

/* Bubble one mode per lane up from slot pos while its weight `key` is not
 * below the weight in the slot above (the lanes of `moving`); returns the
 * slots they end in. Slots are visited bottom-up, so each lane's chain of
 * swaps runs in the order a loop over its own pixel would run it. */
RGBDGMM_INLINE RGBDGMM_HOT rgbdgmm_vi rgbdgmm_bubble_up(rgbdgmm_vf* w, rgbdgmm_vf* var, rgbdgmm_vf* mu, int channels,
                                                        int slots, rgbdgmm_vi moving, rgbdgmm_vi pos, rgbdgmm_vf key)
{
    for (int i = slots - 1; i > 0; --i) {
        rgbdgmm_vi swap = moving & (pos == i) & ((key < w[i - 1]) == 0);
        if (!rgbdgmm_any(swap)) continue;
        rgbdgmm_swap_down(w, var, mu, channels, i, swap);
        pos = swap ? rgbdgmm_splati(i - 1) : pos;
    }
    return pos;
}

/* Shadow test of OpenCV's MOG2 (Prati et al.'s brightness/colour distortion)
 * in the lanes of `test`: the pixel is a darker copy of a background mode,
 * scaled by a in [tau, 1], within the background threshold. Run on the
 * updated model; the modes are visited heaviest first until their weight
 * share passes TB, and a mode with an all-zero mean ends the search. */
RGBDGMM_INLINE RGBDGMM_HOT rgbdgmm_vi rgbdgmm_is_shadow(const rgbdgmm_vf* x, int channels, int max_modes, rgbdgmm_vi test,
                                                        rgbdgmm_vi modes, const rgbdgmm_vf* w, const rgbdgmm_vf* var,
                                                        const rgbdgmm_vf* mu, rgbdgmm_mixture_params p)
{
    rgbdgmm_vi searching = test;
    rgbdgmm_vi shadow = rgbdgmm_splati(0);
    rgbdgmm_vf total = rgbdgmm_splatf(0.0f);
    for (int m = 0; m < max_modes; ++m) {
        searching = searching & (m < modes);
        if (!rgbdgmm_any(searching)) break;
        const rgbdgmm_vf* mean = mu + m * channels;
        rgbdgmm_vf num = rgbdgmm_splatf(0.0f);
        rgbdgmm_vf den = rgbdgmm_splatf(0.0f);
        for (int c = 0; c < channels; ++c) {
            num += x[c] * mean[c];
            den += mean[c] * mean[c];
        }
        searching = searching & ((den == 0.0f) == 0);
        rgbdgmm_vi scaled = searching & (num <= den) & (num >= p.shadow_threshold * den);
        rgbdgmm_vf a = num / den;
        rgbdgmm_vf dist2a = rgbdgmm_splatf(0.0f);
        for (int c = 0; c < channels; ++c) {
            rgbdgmm_vf d = a * mean[c] - x[c];
            dist2a += d * d;
        }
        rgbdgmm_vi hit = scaled & (dist2a < p.var_threshold * var[m] * a * a);
        shadow = shadow | hit;
        searching = searching & (hit == 0);
        total = searching ? total + w[m] : total;
        searching = searching & ((total > p.background_ratio) == 0);
    }
    return shadow;
}

/* Colour evidence against the nearest background mode (mean mu, variance
 * var): x splits into a * mu (a = x.mu / mu.mu, the brightness ratio) and
 * the chromatic distortion CD = x - a mu, so that
 * |x - mu|^2 = CD^2 + (1 - a)^2 mu.mu. A change of illumination scales the
 * background's colour and leaves CD to the sensor's noise; an object of
 * another colour does not. Sets, in the lanes of `wanted`:
 *   *chroma = channels CD^2 / var: CD^2 in units of one channel's noise
 *     variance (a mode's var, like MOG2's, tracks the squared distance
 *     summed over the channels). Where only the brightness changed, CD is
 *     the noise across mu, 2 of the 3 dimensions, so *chroma is a
 *     chi-square with 2 degrees of freedom: above q with probability
 *     exp(-q / 2) (README, "Thresholds from the noise");
 *   *hue = CD^2 / (a mu)^2, the squared tangent of the angle between x and
 *     mu (free of scale); chroma / hue is the pixel's brightness over its
 *     noise, (a mu)^2 / (var / channels);
 * FLT_MAX where there is no background mode (nothing is known) and, for
 * hue, where a mu is black. Other lanes get 0. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_colour_evidence(const rgbdgmm_vf* x, const rgbdgmm_vf* mu, int channels,
                                                        rgbdgmm_vf var, rgbdgmm_vi wanted, rgbdgmm_vf* chroma,
                                                        rgbdgmm_vf* hue)
{
    const rgbdgmm_vf zero = rgbdgmm_splatf(0.0f);
    const rgbdgmm_vf one = rgbdgmm_splatf(1.0f);
    const rgbdgmm_vf none = rgbdgmm_splatf(RGBDGMM_FLT_MAX);
    rgbdgmm_vf xm = zero;
    rgbdgmm_vf mm = zero;
    rgbdgmm_vf x2 = zero;
    for (int c = 0; c < channels; ++c) {
        xm += x[c] * mu[c];
        mm += mu[c] * mu[c];
        x2 += x[c] * x[c];
    }
    const rgbdgmm_vf noise = var / rgbdgmm_splatf((float)channels); /* one channel's */
    const rgbdgmm_vi known = noise > 0.0f;
    const rgbdgmm_vi lit = mm > 0.0f;
    const rgbdgmm_vf a = lit ? xm / (lit ? mm : one) : zero;
    /* |x|^2 - a x.mu, clamped: rounding may take it a hair below zero */
    const rgbdgmm_vf cd2 = rgbdgmm_vmaxf(x2 - a * xm, zero);
    const rgbdgmm_vf scaled = a * a * mm;
    const rgbdgmm_vi hue_known = known & (scaled > 0.0f);
    *chroma = wanted ? (known ? cd2 / (known ? noise : one) : none) : zero;
    *hue = wanted ? (hue_known ? cd2 / (hue_known ? scaled : one) : none) : zero;
}

/* Update RGBDGMM_LANES neighbouring pixels, first .. first + RGBDGMM_LANES - 1,
 * of a mixture with `max_modes` modes of `channels` channels whose planes are
 * `plane` values apart, with the observations x[c] (one lane vector per
 * channel). Only the lanes of `update` learn; the others are left untouched
 * (pixels with no reading, or padding). Sets *label (0 background, 255
 * foreground, shadow_value for a shadow), *margin, *chroma and *hue per lane.
 *
 * Each lane runs the rule of the header comment on its own pixel, as a
 * straight line of masked operations; lanes only share control flow, which
 * moves on once no lane needs a step (rgbdgmm_any), so a lane computes, and
 * then discards, what another lane needs. It reads and writes no more than
 * the lanes need, without changing a stored byte:
 *   - a mode's variance and mean are read only while some lane still looks
 *     for its fitting mode; modes after that only age, which needs their
 *     weights alone. A new mode or the shadow test first reads the rest of
 *     the slots in use, and the next free one for a new mode (`loaded`:
 *     slots 0 .. loaded-1 hold their variances and means);
 *   - a variance and a mean are written back only where they changed: a
 *     lane's fitted mode and the slots it bubbled past, or its new mode and
 *     the slots it moved down (lo .. hi), and slots that fell out of use,
 *     which are zeroed. Every other lane of such a store keeps its bytes.
 * Loops run to the constant max_modes with early exits, so the compiler can
 * unroll them once the row loop has inlined this function. */
/* Every read of w, var and mu is of a slot below `aged` or `loaded`, which
 * were written first; GCC cannot see that with one mode and warns. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
RGBDGMM_INLINE RGBDGMM_HOT_HOST void rgbdgmm_mixture_update(RGBDGMM_GLOBAL float* weight, RGBDGMM_GLOBAL float* variance,
                                                       RGBDGMM_GLOBAL float* mean, RGBDGMM_GLOBAL rgbdgmm_u8* modes_used,
                                                       int first, int plane, int max_modes, int channels,
                                                       const rgbdgmm_vf* x, rgbdgmm_vi update, rgbdgmm_mixture_params p,
                                                       rgbdgmm_vi* label, rgbdgmm_vf* margin, rgbdgmm_vf* chroma,
                                                       rgbdgmm_vf* hue)
{
    rgbdgmm_vf w[RGBDGMM_MAX_MODES];
    rgbdgmm_vf var[RGBDGMM_MAX_MODES];
    rgbdgmm_vf mu[RGBDGMM_MAX_MODES * RGBDGMM_MAX_CHANNELS];
    const rgbdgmm_vi zero = rgbdgmm_splati(0);
    const rgbdgmm_vf zero_f = rgbdgmm_splatf(0.0f);
    const rgbdgmm_vi modes_before = update ? rgbdgmm_vload_u8(modes_used + first) : zero;
    rgbdgmm_vi modes = modes_before;
    rgbdgmm_vi fitted = zero;
    rgbdgmm_vi background = zero;
    rgbdgmm_vi pos = zero;                       /* the fitted or new mode's slot */
    rgbdgmm_vi lo = rgbdgmm_splati(max_modes);   /* slots whose variance and mean changed */
    rgbdgmm_vi hi = rgbdgmm_splati(-1);
    rgbdgmm_vf key = rgbdgmm_splatf(0.0f);       /* the fitted mode's weight, before pruning */
    rgbdgmm_vf total = rgbdgmm_splatf(0.0f);
    rgbdgmm_vf nearest = rgbdgmm_splatf(RGBDGMM_FLT_MAX);
    /* the nearest background mode's mean and variance (colour evidence) */
    rgbdgmm_vf near_mu[RGBDGMM_MAX_CHANNELS];
    for (int c = 0; c < RGBDGMM_MAX_CHANNELS; ++c) near_mu[c] = zero_f;
    rgbdgmm_vf near_var = zero_f;
    int loaded = 0; /* slots 0 .. loaded-1 hold their variances and means */
    int aged = 0;   /* slots 0 .. aged-1 hold their new weights */

    /* Every mode in use ages; until a lane's first fitting mode, each is
     * compared with x and the fitting one updated. Pruning a mode shortens
     * the loop for that lane, as in MOG2. */
    for (int m = 0; m < max_modes; ++m) {
        const rgbdgmm_vi active = m < modes;
        if (!rgbdgmm_any(active)) break;
        const rgbdgmm_vi searching = active & (fitted == 0);
        rgbdgmm_vf wm = p.one_minus_alpha * rgbdgmm_vload(weight + rgbdgmm_mode_index(m, first, plane)) + p.prune;
        if (rgbdgmm_any(searching)) {
            loaded = m + 1;
            const rgbdgmm_vf v = rgbdgmm_vload(variance + rgbdgmm_mode_index(m, first, plane));
            rgbdgmm_vf d[RGBDGMM_MAX_CHANNELS];
            rgbdgmm_vf dist2 = rgbdgmm_splatf(0.0f);
            for (int c = 0; c < channels; ++c) {
                mu[m * channels + c] = rgbdgmm_vload(mean + rgbdgmm_mean_index(m, c, channels, first, plane));
                d[c] = mu[m * channels + c] - x[c];
                dist2 += d[c] * d[c];
            }
            var[m] = v;
            const rgbdgmm_vf tb = p.var_threshold * v;
            const rgbdgmm_vi in_background = searching & (total < p.background_ratio);
            background = background | (in_background & (dist2 < tb));
            const rgbdgmm_vf distance = dist2 / tb;
            const rgbdgmm_vi nearer = in_background & (distance < nearest);
            nearest = nearer ? distance : nearest;
            if (channels >= 3) {
                for (int c = 0; c < channels; ++c) near_mu[c] = nearer ? mu[m * channels + c] : near_mu[c];
                near_var = nearer ? v : near_var;
            }
            const rgbdgmm_vi fits = searching & (dist2 < p.var_threshold_gen * v);
            if (rgbdgmm_any(fits)) {
                const rgbdgmm_vf wf = wm + p.alpha;
                const rgbdgmm_vf rho = p.alpha / wf;
                for (int c = 0; c < channels; ++c)
                    mu[m * channels + c] = fits ? mu[m * channels + c] - rho * d[c] : mu[m * channels + c];
                const rgbdgmm_vf vmin = rgbdgmm_vmaxf(rgbdgmm_splatf(p.var_min), rgbdgmm_noise_variance(mu[m * channels], p));
                rgbdgmm_vf vnew = v + rho * (dist2 - v);
                vnew = rgbdgmm_vmaxf(vnew, vmin);
                vnew = rgbdgmm_vminf(vnew, rgbdgmm_vmaxf(rgbdgmm_splatf(p.var_max), vmin));
                var[m] = fits ? vnew : v;
                wm = fits ? wf : wm;
                key = fits ? wf : key;
                pos = fits ? rgbdgmm_splati(m) : pos;
                fitted = fitted | fits;
            }
        }
        const rgbdgmm_vi drop = active & (wm < -p.prune);
        wm = drop ? rgbdgmm_splatf(0.0f) : wm;
        modes = drop ? modes - 1 : modes;
        w[m] = wm;
        total = active ? total + wm : total;
        aged = m + 1;
    }

    /* The fitted mode bubbles up past lighter predecessors (their new,
     * unnormalised weights), then the weights are normalised, guarded
     * against a zero sum. */
    hi = fitted ? pos : hi;
    pos = rgbdgmm_bubble_up(w, var, mu, channels, loaded, fitted, pos, key);
    lo = fitted ? pos : lo;
    const rgbdgmm_vi nonzero = (total > RGBDGMM_FLT_EPSILON) | (total < -RGBDGMM_FLT_EPSILON);
    const rgbdgmm_vf inv_total = nonzero ? 1.0f / total : rgbdgmm_splatf(0.0f);
    for (int m = 0; m < aged; ++m) w[m] *= inv_total;

    const rgbdgmm_vi creates = update & (fitted == 0);
    const int any_creates = p.alpha > 0.0f && rgbdgmm_any(creates);
    const int any_shadow_test = p.detect_shadows && rgbdgmm_any(update & (background == 0));
    if (any_creates || any_shadow_test) {
        /* Both read every slot in use; a new mode also takes the next one. */
        const rgbdgmm_vi next = any_creates ? creates : zero;
        int m = loaded;
        for (; m < max_modes; ++m) {
            if (!rgbdgmm_any((m < modes) | (next & (m == modes)))) break;
            var[m] = rgbdgmm_vload(variance + rgbdgmm_mode_index(m, first, plane));
            for (int c = 0; c < channels; ++c)
                mu[m * channels + c] = rgbdgmm_vload(mean + rgbdgmm_mean_index(m, c, channels, first, plane));
            if (m >= aged) w[m] = rgbdgmm_splatf(0.0f);
        }
        loaded = m;
        aged = rgbdgmm_maxi(aged, m);
    }

    /* With no fit (and alpha > 0) a new mode w = alpha, mean = x,
     * var = var_init replaces the weakest or takes the next free slot; the
     * others are scaled by 1 - alpha, and it bubbles up past the modes
     * lighter than alpha. */
    if (any_creates) {
        const rgbdgmm_vi full = modes == max_modes;
        const rgbdgmm_vi slot = full ? rgbdgmm_splati(max_modes - 1) : modes;
        modes = (creates & (full == 0)) ? modes + 1 : modes;
        const rgbdgmm_vf var_new = rgbdgmm_vmaxf(rgbdgmm_splatf(p.var_init), rgbdgmm_noise_variance(x[0], p));
        const rgbdgmm_vf w_new = slot == 0 ? rgbdgmm_splatf(1.0f) : rgbdgmm_splatf(p.alpha);
        for (int m = 0; m < loaded; ++m) {
            const rgbdgmm_vi here = creates & (slot == m);
            const rgbdgmm_vi older = creates & (m < slot);
            w[m] = here ? w_new : (older ? w[m] * p.one_minus_alpha : w[m]);
            var[m] = here ? var_new : var[m];
            for (int c = 0; c < channels; ++c) mu[m * channels + c] = here ? x[c] : mu[m * channels + c];
        }
        hi = creates ? slot : hi;
        pos = rgbdgmm_bubble_up(w, var, mu, channels, loaded, creates, slot, rgbdgmm_splatf(p.alpha));
        lo = creates ? pos : lo;
    }

    *label = background ? rgbdgmm_splati(RGBDGMM_LABEL_BACKGROUND) : rgbdgmm_splati(RGBDGMM_LABEL_FOREGROUND);
    if (any_shadow_test) {
        const rgbdgmm_vi shadow =
            rgbdgmm_is_shadow(x, channels, max_modes, update & (background == 0), modes, w, var, mu, p);
        *label = shadow ? rgbdgmm_splati(p.shadow_value) : *label;
    }
    *margin = nearest;
    /* Only a foreground (or shadow) claim has a use for the evidence. */
    *chroma = zero_f;
    *hue = zero_f;
    const rgbdgmm_vi claims = update & (background == 0);
    if (channels < 3) {
        *chroma = rgbdgmm_splatf(RGBDGMM_FLT_MAX);
        *hue = *chroma;
    } else if (rgbdgmm_any(claims)) {
        rgbdgmm_colour_evidence(x, near_mu, channels, near_var, claims, chroma, hue);
    }

    if (p.alpha > 0.0f) {
        for (int m = 0; m < max_modes; ++m) {
            const rgbdgmm_vi in_use = m < modes;
            const rgbdgmm_vi dropped = (in_use == 0) & (m < modes_before);
            const rgbdgmm_vi store_weight = update & (in_use | dropped);
            if (!rgbdgmm_any(store_weight)) break;
            /* Slots beyond `aged` or `loaded` are only ever stored as zeros
             * (uniform tests, so those registers are never read). */
            rgbdgmm_vstore_masked(weight + rgbdgmm_mode_index(m, first, plane), store_weight,
                                  m < aged ? (in_use ? w[m] : zero_f) : zero_f);
            const rgbdgmm_vi store_rest = update & ((in_use & (m >= lo) & (m <= hi)) | dropped);
            if (!rgbdgmm_any(store_rest)) continue;
            rgbdgmm_vstore_masked(variance + rgbdgmm_mode_index(m, first, plane), store_rest,
                                  m < loaded ? (in_use ? var[m] : zero_f) : zero_f);
            for (int c = 0; c < channels; ++c)
                rgbdgmm_vstore_masked(mean + rgbdgmm_mean_index(m, c, channels, first, plane), store_rest,
                                      m < loaded ? (in_use ? mu[m * channels + c] : zero_f) : zero_f);
        }
        rgbdgmm_vstore_u8_masked(modes_used + first, update, modes);
    }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/* The background value of a pixel: the weighted mean of its heaviest modes
 * up to the weight share TB (OpenCV's getBackgroundImage). Writes `channels`
 * floats to out; zeros where the mixture is empty. */
RGBDGMM_INLINE void rgbdgmm_mixture_background(RGBDGMM_GLOBAL const float* weight, RGBDGMM_GLOBAL const float* mean,
                                               RGBDGMM_GLOBAL const rgbdgmm_u8* modes_used, int pixel, int plane,
                                               int channels, float background_ratio, float* out)
{
    float total = 0.0f;
    for (int c = 0; c < channels; ++c) out[c] = 0.0f;
    const int modes = modes_used[pixel];
    for (int m = 0; m < modes; ++m) {
        float wm = weight[rgbdgmm_mode_index(m, pixel, plane)];
        for (int c = 0; c < channels; ++c) out[c] += wm * mean[rgbdgmm_mean_index(m, c, channels, pixel, plane)];
        total += wm;
        if (total > background_ratio) break;
    }
    float inv_total = 0.0f;
    if (rgbdgmm_absf(total) > RGBDGMM_FLT_EPSILON) inv_total = 1.0f / total;
    for (int c = 0; c < channels; ++c) out[c] *= inv_total;
}

#endif /* RGBDGMM_KERNEL_MIXTURE_H */
