// Skipping a test case that cannot run here (its data, device or tool is
// absent): rgbdgmm_test::skip() says why, and the program then exits 77
// (tests/test_main.cpp), which ctest reports as SKIP (rgbdgmm_add_test sets
// SKIP_RETURN_CODE), never as a pass. A failed check elsewhere in the same
// program still fails it. The other cases of the program run as usual, so
// only what needs the missing thing skips.
#pragma once

#include <doctest/doctest.h>

#include <atomic>
#include <string>

namespace rgbdgmm_test {

/// Test cases of this program that called skip().
inline std::atomic<int> skipped_cases{0};

/// Reports the current test case as skipped, saying why; the caller returns.
inline void skip(const std::string& reason)
{
    ++skipped_cases;
    MESSAGE("SKIP: " << reason);
}

}  // namespace rgbdgmm_test
