// RGBDGMM_FUSION_RULE with constants it must refuse at compile time
// (tests/CMakeLists.txt picks the case): an expression where a name belongs
// (CASE 1), which the kernel text could not declare, and a double (CASE 2),
// which the two dialects do not compute alike.
#include "rgbdgmm/fusion_rule.hpp"

struct Refused {
    static constexpr const char* name = "refused";
    static constexpr float threshold = 1.0f;
    static constexpr double wide = 1.0;
#if CASE == 1
    RGBDGMM_FUSION_RULE((threshold * 2.0f), return in->colour_margin < threshold;)
#else
    RGBDGMM_FUSION_RULE((wide), return in->colour_margin < wide;)
#endif
};

int refused(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state) { return Refused::fuse(in, state); }
