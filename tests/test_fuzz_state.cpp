// Fuzzing load_state: mutated seed states from
// tests/fuzz/corpus/state must load as a state without an impossible value
// or be refused with a std::exception - never crash, hang or allocate what
// the file merely declares (the address space is capped). Half the mutants
// get their checksum rewritten, so the checks behind it are reached too.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

#include <unistd.h>

#include "address_space_cap.hpp"
#include "fuzz/mutate.hpp"
#include "rgbdgmm/state.hpp"

namespace fs = std::filesystem;
using namespace rgbdgmm_fuzz;

TEST_CASE("fuzz: load_state on mutated states")
{
    const auto seeds = corpus("state");
    REQUIRE(seeds.size() >= 3);
    const fs::path mutant = scratch_dir() / ("rgbdgmm_fuzz_state_" + std::to_string(::getpid()) + ".bin");
    Random r(20261216);
    int loaded = 0, refused = 0, resealed_refused_late = 0;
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
    MESSAGE("load_state: " << loaded << " mutants loaded, " << refused << " refused (" << resealed_refused_late
                           << " resealed ones refused past the checksum)");
    CHECK(refused > 0);
    CHECK(resealed_refused_late > 0);  // the checks behind the checksum were reached
}
