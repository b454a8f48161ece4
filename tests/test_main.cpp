// The doctest main every test program shares. Exit status: doctest's own when
// a check failed (or only options were asked for), else 77 when a case was
// skipped (tests/skip.hpp: ctest's SKIP), else 0.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>

#include "skip.hpp"

int main(int argc, char** argv)
{
    doctest::Context context(argc, argv);
    const int status = context.run();
    if (context.shouldExit() || status != 0) return status;
    if (rgbdgmm_test::skipped_cases > 0) {
        std::printf("SKIP: %d test case(s) could not run here (see the SKIP messages above)\n",
                    rgbdgmm_test::skipped_cases.load());
        return 77;
    }
    return 0;
}
