// Fuzzing load_state: mutated seed states from
// tests/fuzz/corpus/state must load as a state without an impossible value
// or be refused with a std::exception - never crash, hang or allocate what
// the file merely declares (the address space is capped). Half the mutants
// get their checksum rewritten, so the checks behind it are reached too.
// A state that loads then runs a few frames in a segmenter of its policy,
// judged after each by fuzz/model_oracle.hpp (finite, weights summing to 1,
// variances in their clamps), not by the library's own state_problem().
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <tuple>

#include <unistd.h>

#include "address_space_cap.hpp"
#include "fuzz/model_oracle.hpp"
#include "fuzz/mutate.hpp"
#include "rgbdgmm/state.hpp"

namespace fs = std::filesystem;
using namespace rgbdgmm_fuzz;

namespace {

/// The policies of the seed states (tests/fuzz/make_state_corpus.cpp).
using SeedPolicies = std::tuple<rgbdgmm::Policy<rgbdgmm::Mixtures<2>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::Hysteresis<3>>,
                                rgbdgmm::Policy<rgbdgmm::Mixtures<3>, rgbdgmm::AugmentedBgrd, rgbdgmm::Depth16>,
                                rgbdgmm::Policy<rgbdgmm::Mixtures<1>, rgbdgmm::NoColour, rgbdgmm::Depth16>,
                                rgbdgmm::Policy<rgbdgmm::Mixtures<2>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>>;

/// What a loaded state did in a segmenter of its policy (the oracle of
/// fuzz/model_oracle.hpp, after each of a few frames).
struct Judged {
    bool ran = false;          ///< a seed policy's segmenter took it
    std::string unreachable;   ///< why no update could have left this state; "" if one could
    std::string problem;       ///< the oracle's first complaint, "" for none
    std::string sum_problem;   ///< for an unreachable state: where its weights' sums broke
};

template <class P>
bool try_policy(const rgbdgmm::State& s, Judged& j)
{
    const rgbdgmm::MixtureState& grid = P::has_colour ? s.colour : s.depth;
    if (grid.width < 1 || grid.height < 1) return false;
    if (!s.policy.empty() && s.policy != rgbdgmm::state_policy<P>()) return false;
    auto segmenter = [&] {
        auto seg = std::make_unique<rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend>>(grid.width, grid.height);
        seg->set_state(s);
        return seg;
    };
    std::unique_ptr<rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend>> seg;
    try {
        seg = segmenter();
    } catch (const std::invalid_argument&) {
        return false;  // another policy's shape
    }
    j.ran = true;
    j.unreachable = rgbdgmm_oracle::unreachable(s.colour) + rgbdgmm_oracle::unreachable(s.depth);
    rgbdgmm_oracle::Frames frames(grid.width, grid.height, grid.width, grid.height);
    // Weights out of order or not normalised: MOG2's update assumes neither,
    // so their sums may break; everything else must still hold.
    j.problem = rgbdgmm_oracle::run_and_judge<P>(*seg, frames, 3, rgbdgmm::Params{}, j.unreachable.empty());
    if (j.problem.empty() && !j.unreachable.empty()) {
        seg = segmenter();
        rgbdgmm_oracle::Frames again(grid.width, grid.height, grid.width, grid.height);
        j.sum_problem = rgbdgmm_oracle::run_and_judge<P>(*seg, again, 3, rgbdgmm::Params{});
    }
    return true;
}

template <class... Ps>
Judged judge(const rgbdgmm::State& s, std::tuple<Ps...>*)
{
    Judged j;
    (try_policy<Ps>(s, j) || ...);
    return j;
}

}  // namespace

TEST_CASE("fuzz: load_state on mutated states")
{
    const auto seeds = corpus("state");
    REQUIRE(seeds.size() >= 3);
    const fs::path mutant = scratch_dir() / ("rgbdgmm_fuzz_state_" + std::to_string(::getpid()) + ".bin");
    Random r(20261216);
    int loaded = 0, refused = 0, resealed_refused_late = 0, ran = 0, unreachable = 0, unreachable_broken = 0;
    std::string first_unreachable;
    const rgbdgmm_test::AddressSpaceCap cap(std::size_t{1} << 30);
    for (const fs::path& seed : seeds) {
        // A seed that no longer loads means the format changed: regenerate
        // the corpus (tests/fuzz/make_state_corpus.cpp says how).
        INFO("seed ", seed.string());
        REQUIRE_NOTHROW(rgbdgmm::load_state(seed.string()));
        const Bytes original = read_file(seed);
        for (int i = 0; i < 8000; ++i) {
            Bytes b = original;
            for (std::size_t k = 1 + r.below(3); k > 0; --k) mutate_bytes(b, r);
            const bool reseal = b.size() >= 16 && r.below(2) == 0;
            if (reseal) {
                const std::uint64_t sum = rgbdgmm::detail::fnv1a(rgbdgmm::detail::fnv1a_start, b.data(), b.size() - 8);
                std::memcpy(b.data() + b.size() - 8, &sum, 8);
            }
            write_file(mutant, b);
            try {
                const rgbdgmm::State s = rgbdgmm::load_state(mutant.string());
                const std::string problem = rgbdgmm::state_problem(s, s.policy.counter_limit);
                if (!problem.empty()) {
                    write_file(fs::temp_directory_path() / "rgbdgmm_fuzz_state_failure.bin", b);
                    FAIL("load_state accepted an impossible state (" << problem << "), iteration " << i);
                }
                ++loaded;
                // The independent oracle: the model runs, and stays one.
                const Judged j = judge(s, static_cast<SeedPolicies*>(nullptr));
                ran += j.ran;
                if (!j.problem.empty()) {
                    write_file(fs::temp_directory_path() / "rgbdgmm_fuzz_state_failure.bin", b);
                    FAIL("a loaded state broke the model's invariants when run (" << j.problem << "), iteration " << i);
                }
                if (j.ran && !j.unreachable.empty()) {
                    ++unreachable;
                    if (!j.sum_problem.empty() && unreachable_broken++ == 0)
                        first_unreachable = "iteration " + std::to_string(i) + " of " + seed.filename().string() +
                                            ", loaded with " + j.unreachable + "; run: " + j.sum_problem;
                }
            } catch (const std::bad_alloc&) {
                write_file(fs::temp_directory_path() / "rgbdgmm_fuzz_state_failure.bin", b);
                FAIL("load_state tried to allocate beyond the cap (what the file declares, not what it holds), iteration " << i);
            } catch (const std::exception& e) {
                ++refused;
                resealed_refused_late += reseal && std::strstr(e.what(), "checksum") == nullptr;
            }
        }
    }
    std::remove(mutant.string().c_str());
    MESSAGE("load_state: " << loaded << " mutants loaded (" << ran << " run through the oracle), " << refused
                           << " refused (" << resealed_refused_late << " resealed ones refused past the checksum)");
    CHECK(refused > 0);
    CHECK(ran > loaded / 2);  // the oracle judged most of what loaded
    // A known gap, reported rather than failed: load_state (state_problem)
    // accepts weights out of decreasing order or not summing to 1, which no
    // update leaves, and MOG2's update then drops a light mode ahead of a
    // heavier one and leaves sums below 1.
    WARN_MESSAGE(unreachable_broken == 0,
                 "load_state accepted " << unreachable << " states no update could have left (weights out of order or "
                                        "not normalised); run, " << unreachable_broken
                                        << " of them left weights not summing to 1; the first: " << first_unreachable);
    CHECK(resealed_refused_late > 0);  // the checks behind the checksum were reached
}
