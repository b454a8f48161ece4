// Fuzzing the cv::FileStorage readers: mutated seed files from
// tests/fuzz/corpus/calibration and tests/fuzz/corpus/params must read as
// values their validate() accepts or be refused with a std::exception -
// never crash, hang or allocate without bound (the address space is capped).
#include <doctest/doctest.h>

#include <rgbdgmm/opencv/calibration.hpp>

#include <opencv2/core/utils/logger.hpp>

#include <unistd.h>

#include <exception>
#include <filesystem>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>

#include "address_space_cap.hpp"
#include "fuzz/mutate.hpp"
#include "params_file.hpp"

namespace fs = std::filesystem;
using namespace rgbdgmm_fuzz;

namespace {

/// Runs `read` on `iterations` mutants of each seed of `target`; it reads
/// the file and returns what is wrong with what it read ("" for nothing).
/// Returns how many mutants were refused.
int fuzz(const std::string& target, int iterations, std::uint64_t seed,
         const std::function<std::string(const std::string&)>& read)
{
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // OpenCV logs each unreadable file
    const auto seeds = corpus(target);
    REQUIRE(seeds.size() >= 2);
    Random r(seed);
    int refused = 0;
    const rgbdgmm_test::AddressSpaceCap cap(std::size_t{1} << 30);
    for (const fs::path& s : seeds) {
        INFO("seed ", s.string());
        REQUIRE(read(s.string()) == "");
        const Bytes original = read_file(s);
        // The extension picks cv::FileStorage's format.
        const fs::path mutant = scratch_dir() / ("rgbdgmm_fuzz_" + std::to_string(::getpid()) + s.extension().string());
        for (int i = 0; i < iterations; ++i) {
            Bytes b = original;
            for (std::size_t k = 1 + r.below(3); k > 0; --k) mutate_text(b, r);
            write_file(mutant, b);
            std::string problem;
            try {
                problem = read(mutant.string());
            } catch (const std::bad_alloc&) {
                write_file(scratch_dir() / ("rgbdgmm_fuzz_failure" + s.extension().string()), b);
                FAIL(target << ": the reader allocated beyond the cap, iteration " << i);
            } catch (const std::exception&) {
                ++refused;
            }
            if (!problem.empty()) {
                write_file(scratch_dir() / ("rgbdgmm_fuzz_failure" + s.extension().string()), b);
                FAIL(target << ": the reader returned an invalid result (" << problem << "), iteration " << i);
            }
        }
        fs::remove(mutant);
    }
    return refused;
}

}  // namespace

/// What validate() says of a value a reader returned; "" when it is valid.
template <class T>
std::string invalid(const T& value)
{
    try {
        rgbdgmm::validate(value);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST_CASE("fuzz: read_calibration on mutated calibration files")
{
    const int refused =
        fuzz("calibration", 4000, 1, [](const std::string& path) { return invalid(rgbdgmm::read_calibration(path)); });
    MESSAGE("read_calibration refused " << refused << " mutants");
    CHECK(refused > 0);
}

TEST_CASE("fuzz: the tool's --params reader on mutated parameter files")
{
    const int refused =
        fuzz("params", 4000, 2, [](const std::string& path) { return invalid(rgbdgmm_tool::read_params_file(path)); });
    MESSAGE("read_params_file refused " << refused << " mutants");
    CHECK(refused > 0);
}
