// OpenCL engines started on several threads at once, as the first OpenCL
// calls of the process (this program makes no other): each must find the
// device and equal the scalar backend byte for byte. The first call of
// clGetPlatformIDs loads the ICD's platforms, which two threads entering
// together could see half done (no device, or a crash); GStreamer pipelines
// start their elements exactly so.
#include <doctest/doctest.h>

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cross_check.hpp"
#include "rgbdgmm/backends/opencl.hpp"

using namespace xcheck;

TEST_CASE("opencl: engines made on several threads at once, as the process's first OpenCL calls, all work")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    constexpr int threads = 4, frames = 20, w = 24, h = 9;
    std::mutex m;
    std::condition_variable go;
    int waiting = 0;
    std::vector<std::string> failures(threads);
    auto run = [&](int t) {
        {
            // Every thread constructs its engine only once all are here.
            std::unique_lock<std::mutex> lock(m);
            if (++waiting == threads) go.notify_all();
            go.wait(lock, [&] { return waiting == threads; });
        }
        try {
            Segmenter<P, OpenCLBackend> got(w, h);
            Segmenter<P, ScalarBackend> ref(w, h);
            Scene scene(w, h, 7u + static_cast<unsigned>(t));
            for (int n = 0; n < frames; ++n) {
                scene.render(n);
                std::string report;
                if (!compare_result(ref.apply(scene.colour(), scene.depth16()), got.apply(scene.colour(), scene.depth16()),
                                    report)) {
                    failures[static_cast<std::size_t>(t)] = "frame " + std::to_string(n) + ":\n" + report;
                    return;
                }
            }
        } catch (const std::exception& e) {
            failures[static_cast<std::size_t>(t)] = e.what();
        }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(run, t);
    for (std::thread& t : pool) t.join();
    for (int t = 0; t < threads; ++t) {
        const std::string& failure = failures[static_cast<std::size_t>(t)];
        CHECK_MESSAGE(failure.empty(), "thread " << t << ": " << failure);
    }
}
