// Cross-checks over what test_backends.cpp leaves out: M = 1, 2, 4, 6, 7 and
// 8 (it runs 3 and 5 on every layout) and every fusion rule of
// fusion_rules.hpp, on every backend, state, margins and masks after every
// frame. A second translation unit of the test_backends program, so the two
// halves of the instantiations compile in parallel.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "backend_cases.hpp"
#include "fusion_rules.hpp"

using namespace xcheck;

namespace {

/// Each M besides 3 and 5 on two or three layouts, so every M runs on every
/// backend and every layout meets two more M; M = 1 with a depth mixture
/// (once a compile error), M = 8 with the most channels.
template <class F>
void for_each_other_mode(F&& f)
{
    if constexpr (sanitizing)
        for_each_type<Policy<Mixtures<1>, NoColour, Depth16>, Policy<Mixtures<1>, ColourBgr8, Depth16>,
                      Policy<Mixtures<8>, AugmentedBgrd, Depth16>>(f);
    else
        for_each_type<Policy<Mixtures<1>, NoColour, Depth16>, Policy<Mixtures<1>, ColourBgr8, Depth16>,
                      Policy<Mixtures<1>, AugmentedBgrd, DepthMetres32>, Policy<Mixtures<2>, ColourBgr8, NoDepth>,
                      Policy<Mixtures<2>, ColourBgr8, DepthMetres32>, Policy<Mixtures<4>, NoColour, DepthMetres32>,
                      Policy<Mixtures<4>, AugmentedBgrd, Depth16>, Policy<Mixtures<6>, ColourBgr8, Depth16>,
                      Policy<Mixtures<6>, AugmentedBgrd, DepthMetres32>, Policy<Mixtures<7>, ColourBgr8, NoDepth>,
                      Policy<Mixtures<7>, NoColour, Depth16>, Policy<Mixtures<8>, AugmentedBgrd, Depth16>,
                      Policy<Mixtures<8>, ColourBgr8, DepthMetres32>, Policy<Mixtures<8>, NoColour, DepthMetres32>>(f);
}
constexpr int other_mode_policies = sanitizing ? 3 : 14;

/// The policies a rule is checked in: both depth layouts that fuse, at two M.
template <class Rule>
using RuleWithDepth16 = Policy<Mixtures<3>, ColourBgr8, Depth16, Rule>;
template <class Rule>
using RuleWithDepth32 = Policy<Mixtures<5>, ColourBgr8, DepthMetres32, Rule>;

const int scene_sizes[][2] = {{1, 1}, {7, 3}, {37, 19}};

}  // namespace

TEST_CASE_TEMPLATE_DEFINE("M = 1, 2, 4, 6, 7, 8: every frame of the scene equals the scalar backend", Case, modes_id)
{
    const auto t0 = std::chrono::steady_clock::now();
    int runs = 0;
    for (const auto& s : scene_sizes)
        for_each_other_mode([&](auto tag) { runs += cross_check_scene<Case, typename decltype(tag)::type>(s[0], s[1], 300); });
    CHECK(runs == 3 * other_mode_policies);
    MESSAGE(Case::name() << ": other M, scene " << seconds_since(t0) << " s");
}

TEST_CASE_TEMPLATE_DEFINE("M = 1, 2, 4, 6, 7, 8: adversarial models give the scalar backend's bytes", Case,
                          modes_adversarial_id)
{
    int runs = 0;
    for (const auto& s : {std::make_pair(1, 1), std::make_pair(37, 5)})
        for_each_other_mode([&](auto tag) { runs += adversarial_run<Case, typename decltype(tag)::type>(s.first, s.second); });
    CHECK(runs == 2 * other_mode_policies);
}

TEST_CASE_TEMPLATE_DEFINE("every fusion rule: every frame and adversarial model equals the scalar backend", Case,
                          fusion_rules_id)
{
    const auto t0 = std::chrono::steady_clock::now();
    int runs = 0;
    AllFusionRules::for_each([&](auto tag) {
        using Rule = typename decltype(tag)::type;
        for (const auto& s : scene_sizes) {
            runs += cross_check_scene<Case, RuleWithDepth16<Rule>>(s[0], s[1], 300);
            if constexpr (!sanitizing) runs += cross_check_scene<Case, RuleWithDepth32<Rule>>(s[0], s[1], 300);
        }
        runs += adversarial_run<Case, RuleWithDepth16<Rule>>(37, 5);
        if constexpr (!sanitizing) runs += adversarial_run<Case, RuleWithDepth32<Rule>>(37, 5);
    });
    CHECK(runs == AllFusionRules::count * (sanitizing ? 4 : 8));
    MESSAGE(Case::name() << ": fusion rules " << seconds_since(t0) << " s");
}

TEST_CASE_TEMPLATE_APPLY(modes_id, CheckedConfigurations);
TEST_CASE_TEMPLATE_APPLY(modes_adversarial_id, CheckedConfigurations);
TEST_CASE_TEMPLATE_APPLY(fusion_rules_id, CheckedConfigurations);

TEST_CASE("the scene tells every fusion rule apart, so the rule cross-checks see each one's own masks")
{
    // Scalar fused masks of every rule over the 37x19 scene, frame by frame.
    std::vector<std::vector<std::uint8_t>> masks;
    std::vector<std::string> names;
    AllFusionRules::for_each([&](auto tag) {
        using P = RuleWithDepth16<typename decltype(tag)::type>;
        Scene scene(37, 19);
        Runner<P, ScalarBackend> run(37, 19);
        std::vector<std::uint8_t> all;
        for (int n = 0; n < 300; ++n) {
            scene.render(n);
            const Result& r = run.apply(scene.inputs<P>(), schedule_rate(n));
            all.insert(all.end(), r.fused_mask.data.begin(), r.fused_mask.data.end());
        }
        masks.push_back(all);
        names.push_back(policy_name<P>());
    });
    for (std::size_t i = 0; i < masks.size(); ++i)
        for (std::size_t j = i + 1; j < masks.size(); ++j)
            CHECK_MESSAGE(masks[i] != masks[j], names[i] << " and " << names[j] << " give the same masks");
}

namespace {

/// Whether compare_result notices one entry of member I changed, and names it.
template <std::size_t I>
bool caught_when_changed(const Result& base)
{
    Result changed = base;
    auto& plane = std::get<I>(xcheck::detail::members_of(changed));
    plane.data[4] = static_cast<std::decay_t<decltype(plane.data[4])>>(plane.data[4] + 1);
    std::string report;
    const bool caught = !compare_result(base, changed, report);
    const std::string name = xcheck::detail::member_name(base, &std::get<I>(xcheck::detail::members_of(base)), I);
    CHECK_MESSAGE(report.find(name + ": 1 of 6 entries differ") != std::string::npos, name << ": " << report);
    return caught;
}

template <std::size_t... I>
int planes_caught(const Result& base, std::index_sequence<I...>)
{
    return (0 + ... + static_cast<int>(caught_when_changed<I>(base)));
}

}  // namespace

TEST_CASE("compare_result compares every plane of Result, whatever planes it has")
{
    Result base;
    std::apply([](auto&... plane) { ((plane = std::decay_t<decltype(plane)>(3, 2)), ...); }, xcheck::detail::members_of(base));
    std::string report;
    CHECK(compare_result(base, base, report));
    CHECK(report.empty());
    CHECK(planes_caught(base, std::make_index_sequence<static_cast<std::size_t>(result_planes)>{}) == result_planes);
}

#ifdef RGBDGMM_HAVE_BACKEND_OPENCL
namespace {

/// The margin rule on the host, the veto rule's text on the device: the rule
/// cross-check must tell them apart.
struct MarginOnHostVetoOnDevice : MarginFusion {
    static constexpr const char* name = "margin_vs_veto";
    static std::string kernel_source() { return VetoFusion::kernel_source(); }
};

}  // namespace

TEST_CASE("opencl: a rule whose device text differs from its host code fails the rule cross-check")
{
    const std::string difference =
        scene_difference<BackendCase<OpenCLBackend>, RuleWithDepth16<MarginOnHostVetoOnDevice>>(37, 19, 300);
    CHECK_MESSAGE(difference.find("fused_mask") != std::string::npos, difference);
}
#endif
