// The threaded backend's WorkerPool when a worker thread cannot be started
// (a low `ulimit -u`, a container's pids limit): it must stop the threads it
// did start and throw, never hang. ctest gives this test a TIMEOUT, so a pool
// that hangs fails instead of blocking the suite.
#include <doctest/doctest.h>

#include <atomic>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "rgbdgmm/backends/threaded.hpp"

namespace {

// Starts threads normally until `allowed` have started, then fails as
// std::thread does when the system refuses a thread.
rgbdgmm::threaded::WorkerPool::ThreadStarter fail_after(int allowed, int* started)
{
    return [allowed, started](std::function<void()> f) {
        if (*started == allowed) throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
        ++*started;
        return std::thread(std::move(f));
    };
}

} // namespace

TEST_CASE("a worker that cannot be started: the pool joins the started ones and says how many it got")
{
    for (int allowed : {0, 1, 5}) {
        CAPTURE(allowed);
        int started = 0;
        std::string what;
        try {
            rgbdgmm::threaded::WorkerPool pool(8, fail_after(allowed, &started));
            FAIL("the pool was built although only " << allowed << " of 7 workers started");
        } catch (const std::runtime_error& e) {
            what = e.what();
        }
        CHECK(started == allowed);
        CHECK(what.find("asked for 8 threads") != std::string::npos);
        CHECK(what.find("only " + std::to_string(allowed + 1) + " could be started") != std::string::npos);
    }
}

TEST_CASE("the pool built with a starter that never fails runs every band once")
{
    int started = 0;
    rgbdgmm::threaded::WorkerPool pool(4, fail_after(3, &started));
    CHECK(started == 3);
    std::vector<std::atomic<int>> runs(40);
    pool.run(40, [&](int b) { runs[static_cast<std::size_t>(b)].fetch_add(1); });
    for (const std::atomic<int>& r : runs) CHECK(r.load() == 1);
}
