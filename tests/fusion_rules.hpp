// tests/fusion_rules.hpp - the fusion rules the backend cross-checks run:
// the library's built-in ones (BuiltInFusionRules, rgbdgmm/fusion_list.hpp),
// so a new built-in rule runs in every cross-check over the list
// (test_backends, test_registration_backends) on every backend.
#pragma once

#include "cross_check.hpp"
#include "rgbdgmm/fusion_list.hpp"

namespace xcheck {

template <class List>
struct FusionRulesOf;
template <class... Rules>
struct FusionRulesOf<FusionRuleList<Rules...>> {
    /// Calls f(type_tag<Rule>{}) for each rule.
    template <class F>
    static void for_each(F&& f)
    {
        for_each_type<Rules...>(f);
    }
    static constexpr int count = static_cast<int>(sizeof...(Rules));
};

using AllFusionRules = FusionRulesOf<BuiltInFusionRules>;

}  // namespace xcheck
