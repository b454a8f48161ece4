// rgbdgmm/fusion_list.hpp - the built-in fusion rules as one compile-time
// list, and the choice of one by its run-time name (a rule's static `name`),
// as backend_list.hpp does for backends.
//
//   rgbdgmm::with_fusion_rule<rgbdgmm::BuiltInFusionRules>("chroma", [&](auto tag) {
//       using Rule = typename decltype(tag)::type;  ...
//   });
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "fusion.hpp"
#include "policy.hpp"

namespace rgbdgmm {

template <class... Rules>
struct FusionRuleList {
    static constexpr std::size_t size = sizeof...(Rules);
};

/// List 1 of the paper and the rules of fusion.hpp.
using BuiltInFusionRules = FusionRuleList<Hysteresis<3>,  // "list1"
                                          DepthVeto,      // "veto"
                                          MarginFusion,   // "margin"
                                          ChromaFusion>;  // "chroma"

/// The rule fusion.hpp names best over the built-in scenes and the
/// randomised family (README, "Accuracy on the built-in scenes").
using DefaultFusionRule = ChromaFusion;

/// Stands for the rule type T in a generic lambda's argument: decltype(tag)::type.
template <class T>
struct fusion_rule_tag {
    using type = T;
};

template <class... Rules>
std::vector<std::string> fusion_rule_names(FusionRuleList<Rules...>)
{
    return {std::string(Rules::name)...};
}
template <class List>
std::vector<std::string> fusion_rule_names()
{
    return fusion_rule_names(List{});
}

namespace detail {
template <class R, class F>
R with_fusion_rule_named(const std::string& name, F&, const std::string& listed, FusionRuleList<>)
{
    throw std::invalid_argument("rgbdgmm: no fusion rule named '" + name + "'; the rules offered are " + listed);
}
template <class R, class F, class Rule, class... Rest>
R with_fusion_rule_named(const std::string& name, F& f, const std::string& listed, FusionRuleList<Rule, Rest...>)
{
    if (name == Rule::name) return f(fusion_rule_tag<Rule>{});
    return with_fusion_rule_named<R>(name, f, listed, FusionRuleList<Rest...>{});
}
template <class Rule, class... Rest>
Rule first_fusion_rule(FusionRuleList<Rule, Rest...>);
}  // namespace detail

/// Returns f(fusion_rule_tag<Rule>{}) for the rule of List named `name`
/// (every rule's f must return the same type); throws std::invalid_argument
/// naming the rules of List where none is called so.
template <class List, class F>
auto with_fusion_rule(const std::string& name, F&& f)
    -> decltype(f(fusion_rule_tag<decltype(detail::first_fusion_rule(List{}))>{}))
{
    using R = decltype(f(fusion_rule_tag<decltype(detail::first_fusion_rule(List{}))>{}));
    std::string listed;
    for (const std::string& n : fusion_rule_names<List>()) listed += (listed.empty() ? "" : ", ") + n;
    return detail::with_fusion_rule_named<R>(name, f, listed, List{});
}

}  // namespace rgbdgmm
