// The entry points of the lane_abi test's two sides (side.cpp): each runs the
// same segmenters and returns their digests, its lane count in *lanes.
#pragma once

#include <cstdint>
#include <vector>

std::vector<std::uint64_t> lane_abi_baseline(int* lanes);
std::vector<std::uint64_t> lane_abi_native(int* lanes);
