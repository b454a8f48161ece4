// Skipping a test case that cannot run here (its data, device or tool is
// absent): rgbdgmm_test::skip() says why, and the program then exits 77
// (tests/test_main.cpp), which ctest reports as SKIP (rgbdgmm_add_test sets
// SKIP_RETURN_CODE), never as a pass. A failed check elsewhere in the same
// program still fails it. The other cases of the program run as usual, so
// only what needs the missing thing skips.
#pragma once

#include <doctest/doctest.h>

#include <atomic>
#include <fstream>
#include <string>
#include <vector>

namespace rgbdgmm_test {

/// Test cases of this program that called skip().
inline std::atomic<int> skipped_cases{0};

/// Reports the current test case as skipped, saying why; the caller returns.
inline void skip(const std::string& reason)
{
    ++skipped_cases;
    MESSAGE("SKIP: " << reason);
}

/// The first of `paths` that can be read; none: reports the case as
/// skipped, naming what was looked for and where, and returns "".
inline std::string find_or_skip(const std::vector<std::string>& paths, const std::string& what)
{
    for (const std::string& p : paths)
        if (std::ifstream(p).good()) return p;
    std::string tried;
    for (const std::string& p : paths) tried += "\n  " + p;
    skip(what + " not found; looked for:" + tried);
    return {};
}

#ifdef RGBDGMM_SHARED_DATA
/// OpenCV's sample clip vtest.avi: beside the project (../shared/data) or
/// where Debian's opencv-doc installs it; "" (the case skipped) without either.
inline std::string vtest_or_skip()
{
    return find_or_skip({std::string(RGBDGMM_SHARED_DATA) + "/opencv-samples/vtest.avi",
                         "/usr/share/doc/opencv-doc/examples/data/vtest.avi"},
                        "vtest.avi (apt-get install opencv-doc)");
}
#endif

}  // namespace rgbdgmm_test
