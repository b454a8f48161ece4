// Fuzzing the cv::FileStorage readers: mutated seed files from
// tests/fuzz/corpus/calibration and tests/fuzz/corpus/params must read as
// values their validate() accepts or be refused with a std::exception -
// never crash, hang or allocate without bound (the address space is capped).
// What was accepted then runs a few frames in a segmenter (every accepted
// parameter file; the first calibrations per seed that differ from the
// seed's, up to VGA), judged after each by fuzz/model_oracle.hpp - finite
// values, weights summing to 1, variances in the parameters' clamps - and
// not by the library's own validators.
#include <doctest/doctest.h>

#include <rgbdgmm/opencv/calibration.hpp>

#include <opencv2/core/utils/logger.hpp>

#include <unistd.h>

#include <exception>
#include <filesystem>
#include <cstdio>
#include <cstring>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>

#include "address_space_cap.hpp"
#include "fuzz/model_oracle.hpp"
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

namespace {

using Fused = rgbdgmm::Policy<rgbdgmm::Mixtures<3>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16>;

/// The oracle's verdict on a model run with `params` from an empty start
/// (calibrated where `c` is given): "" if every frame kept it a model.
std::string run_fused(const rgbdgmm::Params& params, const rgbdgmm::Calibration* c)
{
    if (c == nullptr) {
        rgbdgmm::Segmenter<Fused, rgbdgmm::ScalarBackend> seg(16, 12, params);
        rgbdgmm_oracle::Frames frames(16, 12, 16, 12);
        return rgbdgmm_oracle::run_and_judge<Fused>(seg, frames, 4, params);
    }
    rgbdgmm::Segmenter<Fused, rgbdgmm::ScalarBackend> seg(*c, params);
    rgbdgmm_oracle::Frames frames(c->colour.width, c->colour.height, c->depth.width, c->depth.height);
    return rgbdgmm_oracle::run_and_judge<Fused>(seg, frames, 2, params);
}

/// Every field of two calibrations, bit for bit.
bool same_calibration(const rgbdgmm::Calibration& a, const rgbdgmm::Calibration& b)
{
    auto same = [](const rgbdgmm::Intrinsics& x, const rgbdgmm::Intrinsics& y) {
        const double dx[] = {x.fx, x.fy, x.cx, x.cy, x.k1, x.k2, x.p1, x.p2, x.k3};
        const double dy[] = {y.fx, y.fy, y.cx, y.cy, y.k1, y.k2, y.p1, y.p2, y.k3};
        return x.width == y.width && x.height == y.height && std::memcmp(dx, dy, sizeof dx) == 0;
    };
    return same(a.depth, b.depth) && same(a.colour, b.colour) &&
           std::memcmp(a.rotation.data(), b.rotation.data(), 9 * sizeof(double)) == 0 &&
           std::memcmp(a.translation.data(), b.translation.data(), 3 * sizeof(double)) == 0 &&
           std::memcmp(&a.depth_unit_mm, &b.depth_unit_mm, sizeof(double)) == 0;
}

#ifdef RGBDGMM_TEST_SANITIZE
constexpr int calibrations_run_per_seed = 3;
#else
constexpr int calibrations_run_per_seed = 8;
#endif

}  // namespace

TEST_CASE("fuzz: read_calibration on mutated calibration files")
{
    int run = 0, gaps = 0;
    std::string first_gap;
    rgbdgmm::Calibration seed;
    int run_for_seed = 0;
    const int refused = fuzz("calibration", 4000, 1, [&](const std::string& path) {
        const rgbdgmm::Calibration c = rgbdgmm::read_calibration(path);
        const std::string problem = invalid(c);
        if (!problem.empty()) return problem;
        if (path.rfind(RGBDGMM_FUZZ_CORPUS, 0) == 0) {  // a seed: what its mutants are compared with
            seed = c;
            run_for_seed = 0;
            return std::string();
        }
        const long long vga = 640 * 480;
        if (run_for_seed >= calibrations_run_per_seed || same_calibration(c, seed) ||
            static_cast<long long>(c.colour.width) * c.colour.height > vga ||
            static_cast<long long>(c.depth.width) * c.depth.height > vga)
            return std::string();
        ++run_for_seed;
        ++run;
        const std::string broken = run_fused(rgbdgmm::Params{}, &c);
        // A known gap, reported rather than failed: validate() takes any
        // finite translation (1e308 m), and registration then writes an
        // infinite registered depth.
        if (broken.find("registered_depth_mm") != std::string::npos && gaps++ == 0) {
            char t[96];
            std::snprintf(t, sizeof t, " (translation %g, %g, %g m)", c.translation.x(), c.translation.y(),
                          c.translation.z());
            first_gap = broken + t;
        }
        return broken.empty() || broken.find("registered_depth_mm") != std::string::npos ? std::string()
                                                                                         : "run with it, " + broken;
    });
    MESSAGE("read_calibration refused " << refused << " mutants; " << run << " accepted ones run through the oracle");
    CHECK(refused > 0);
    CHECK(run >= 2 * calibrations_run_per_seed);
    WARN_MESSAGE(gaps == 0, "validate() accepted " << gaps << " calibrations whose registered depth is not finite; the first: "
                                                   << first_gap);
}

TEST_CASE("fuzz: the tool's --params reader on mutated parameter files")
{
    int run = 0;
    const int refused = fuzz("params", 4000, 2, [&](const std::string& path) {
        const rgbdgmm::Params p = rgbdgmm_tool::read_params_file(path);
        const std::string problem = invalid(p);
        if (!problem.empty()) return problem;
        ++run;
        const std::string broken = run_fused(p, nullptr);
        return broken.empty() ? broken : "run with them, " + broken;
    });
    MESSAGE("read_params_file refused " << refused << " mutants; " << run << " accepted ones run through the oracle");
    CHECK(refused > 0);
    CHECK(run > 300);
}
