// tests/fusion_rules.hpp - the fusion rules the backend cross-checks run.
// A new rule goes on one line of AllFusionRules, and every cross-check over
// the list (test_backends, test_registration_backends) runs it on every
// backend.
#pragma once

#include "cross_check.hpp"
#include "rgbdgmm/fusion.hpp"

namespace xcheck {

template <class... Rules>
struct FusionRules {
    /// Calls f(type_tag<Rule>{}) for each rule.
    template <class F>
    static void for_each(F&& f)
    {
        for_each_type<Rules...>(f);
    }
    static constexpr int count = static_cast<int>(sizeof...(Rules));
};

using AllFusionRules = FusionRules<
    Hysteresis<3>,  // List 1 as the paper runs it
    DepthVeto,
    MarginFusion,
    ChromaFusion>;

}  // namespace xcheck
