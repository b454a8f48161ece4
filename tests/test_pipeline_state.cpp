// The OpenCL backend's submit/receive pipeline against the scalar backend
// run in lockstep: the model after every frame (state() waits for the
// submitted frames' computation, not for their results) and every frame's
// result when it comes back, at each pipeline depth. A pipeline that
// corrupted the model for a while and recovered would pass a comparison made
// only at the end.
#include <doctest/doctest.h>

#include <deque>
#include <string>

#include "cross_check.hpp"
#include "rgbdgmm/backends/opencl.hpp"

using namespace xcheck;

TEST_CASE("opencl: the pipelined model equals the scalar one after every frame, at depths 1, 2 and 4")
{
    using P = Policy<Mixtures<5>, ColourBgr8, Depth16>;
    const int w = 61, h = 37, frames = 240;
    for (int depth : {1, 2, 4}) {
        CAPTURE(depth);
        Scene scene(w, h, 99u);
        OpenCLBackend::Options o;
        o.pipeline_depth = depth;
        Segmenter<P, OpenCLBackend> pipe(w, h, Params{}, o);
        Segmenter<P, ScalarBackend> lockstep(w, h);
        std::deque<Result> pending;  // the scalar results of the frames in flight
        int received = 0;
        auto take = [&] {
            std::string report;
            REQUIRE_MESSAGE(compare_result(pending.front(), pipe.receive(), report),
                            "the result of frame " << received << ":\n" << report);
            pending.pop_front();
            ++received;
        };
        for (int n = 0; n < frames; ++n) {
            scene.render(n);
            if (pipe.full()) take();
            pipe.submit(scene.colour(), scene.depth16(), schedule_rate(n));
            pending.push_back(lockstep.apply(scene.colour(), scene.depth16(), schedule_rate(n)));
            std::string report;
            REQUIRE_MESSAGE(compare_state(lockstep.state(), pipe.state(), report),
                            "the model after frame " << n << " (" << pipe.in_flight() << " in flight):\n" << report);
        }
        while (pipe.in_flight() > 0) take();
        CHECK(received == frames);
        CHECK(pipe.state().frames_seen == lockstep.state().frames_seen);
    }
}
