// tests/user_rule/my_rule.hpp - a fusion rule as a user writes one, in a
// header of their own: RGBDGMM_FUSION_RULE and the fusion input's fields,
// nothing else of the library's.
#pragma once

#include <rgbdgmm/fusion_rule.hpp>

namespace user_rule {

/// Foreground once the evidence has held for Frames frames running,
/// background at the first frame without it: a debounce against flicker.
/// Evidence is both masks saying foreground where depth has a reading, and
/// a colour claim of margin >= colour_strong where it has none. The counter
/// is how many frames the evidence has held, at most Frames.
template <int Frames>
struct Confirmed {
    static_assert(Frames >= 1 && Frames <= 127,
                  "user_rule::Confirmed<Frames>: Frames must be between 1 and 127 (the counter is 8-bit)");
    static constexpr const char* name = "confirmed";
    static constexpr int counter_limit = Frames;
    static constexpr bool uses_frame_context = false;
    static constexpr float colour_strong = 2.7f;  // no short binary fraction: its bits must still reach the kernel

    RGBDGMM_FUSION_RULE((Frames, colour_strong),
        // This frame's evidence; a counter another rule left below 0 starts over.
        const int evidence = in->depth_valid ? (in->colour && in->depth)
                                             : (in->colour && !(in->colour_margin < colour_strong));
        state->counter = evidence ? rgbdgmm_mini(rgbdgmm_maxi(state->counter, 0) + 1, Frames) : 0;
        state->output = state->counter == Frames;
        return state->output;
    )
};

}  // namespace user_rule
