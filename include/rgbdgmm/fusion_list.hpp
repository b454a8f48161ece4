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
#include "named_types.hpp"
#include "policy.hpp"

namespace rgbdgmm {

template <class... Rules>
struct FusionRuleList {
    static constexpr std::size_t size = sizeof...(Rules);
};

/// List 1 of the paper and the rules of fusion.hpp.
using BuiltInFusionRules = FusionRuleList<Hysteresis<3>,  // "list1"
                                          VetoFusion,      // "veto"
                                          MarginFusion,   // "margin"
                                          ChromaFusion>;  // "chroma"

/// The rule fusion.hpp names best over the built-in scenes and the
/// randomised family (README, "Accuracy on the built-in scenes").
using DefaultFusionRule = ChromaFusion;

/// Stands for the rule type T in a generic lambda's argument: decltype(tag)::type.
template <class T>
using fusion_rule_tag = type_tag<T>;

/// The rules' names (their static `name`), in list order.
template <class List>
std::vector<std::string> fusion_rule_names()
{
    return detail::type_names(List{});
}

/// Returns f(fusion_rule_tag<Rule>{}) for the rule of List named `name`
/// (every rule's f must return the same type); throws std::invalid_argument
/// naming the rules of List where none is called so.
template <class List, class F>
auto with_fusion_rule(const std::string& name, F&& f)
{
    return detail::with_named_as_first(name, f,
                                       "rgbdgmm: no fusion rule named '" + name + "'; the rules offered are " +
                                           detail::names_text(fusion_rule_names<List>(), ", "),
                                       List{});
}

}  // namespace rgbdgmm
