// lane_abi: two translation units built for different lane counts and targets
// (side.cpp, as lane_abi_baseline and lane_abi_native) linked into one
// program. Each must give the bytes of the other, backend for backend, and
// the one-lane scalar runs are the reference. Their object files are also
// compared symbol by symbol (lane_abi_symbols.sh, the lane_abi_symbols test).
#include <doctest/doctest.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "side.hpp"

TEST_CASE("two lane counts in one program give the reference bytes")
{
    int baseline_lanes = 0;
    int native_lanes = 0;
    const std::vector<std::uint64_t> baseline = lane_abi_baseline(&baseline_lanes);
    const std::vector<std::uint64_t> native = lane_abi_native(&native_lanes);
    MESSAGE("baseline side: " << baseline_lanes << " lane(s); native side: " << native_lanes << " lanes");
    REQUIRE(baseline_lanes != native_lanes);
    REQUIRE(baseline.size() == native.size());
    REQUIRE(baseline.size() % 2 == 0);
    // Each side runs every case on the scalar backend, then on the threaded
    // one; the baseline side's scalar runs are the oracle's bytes.
    const std::size_t cases = baseline.size() / 2;
    for (std::size_t i = 0; i < baseline.size(); ++i) {
        CAPTURE(i);
        CHECK(baseline[i] == baseline[i % cases]);
        CHECK(native[i] == baseline[i % cases]);
    }
}
