// Frames per second at 640x480 for each backend and stream combination, on
// the cross-check scene (tests/cross_check.hpp: a walking box, noise,
// illumination steps, depth holes), M = 5, default parameters. Each run
// first learns 60 frames, then times frames from a ring of 64 pre-rendered
// ones. items_per_second is frames per second. OpenCV's MOG2 (default
// parameters and threads) runs on the same colour frames. The
// *_kinect_* cases register depth with the Kinect v1 default calibration
// (foreground or raw-depth order); minus <backend>/fused they give the cost
// of registration on that backend. host_registration/* times the scalar
// reference passes alone.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "frame_ring.hpp"
#include "rgbdgmm/backends/all.hpp"
#ifdef RGBDGMM_BENCH_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>
#endif

namespace {

using namespace rgbdgmm;

using bench::frames;
using bench::H;
using bench::W;
using bench::Warmup;

using bench::Colour;
using bench::Depth;
using bench::Fused;
using bench::FusedChroma;

template <class P, class Seg>
void apply(Seg& seg, int i)
{
    const bench::FrameRing& f = frames();
    if constexpr (P::has_colour && P::has_depth)
        seg.apply(f.colour(i), f.depth(i));
    else if constexpr (P::has_colour)
        seg.apply(f.colour(i));
    else
        seg.apply(f.depth(i));
}

/// Learns the warm-up frames, then times one frame per iteration.
template <class P, class Seg>
void time_frames(benchmark::State& st, Seg& seg)
{
    int i = 0;
    for (; i < Warmup; ++i) apply<P>(seg, i);
    for (auto _ : st) {
        apply<P>(seg, i++);
        benchmark::DoNotOptimize(seg.result().fused_mask.data.data());
    }
    st.SetItemsProcessed(st.iterations());
}

template <class P, class Backend>
void BM_Segmenter(benchmark::State& st, typename Backend::Options options)
{
    frames();
    Segmenter<P, Backend> seg(W, H, Params{}, options);
    time_frames<P>(st, seg);
}

/// A calibrated segmenter: Kinect v1 default calibration (640x480 depth ->
/// 640x480 colour), the scene's depth frames taken as the depth camera's.
/// Against <backend>/fused (same stages on one grid) the difference is the
/// cost of registration; against <backend>/depth, that of the depth mixture.
template <class P, class Backend>
void BM_Registered(benchmark::State& st, RegistrationOrder order, typename Backend::Options options)
{
    frames();
    Segmenter<P, Backend> seg(kinect_v1_calibration(), Params{}, order, RegistrationOptions{}, options);
    time_frames<P>(st, seg);
}

/// The cost of registration against that of the depth mixture, on one
/// backend: each iteration runs one frame through a depth-only segmenter,
/// a fused one (one grid) and a fused one registering with the Kinect
/// calibration in the given order, interleaved so that the load of a shared
/// machine falls on all three alike. Counters (medians over iterations, ms):
/// depth_ms, fused_ms, registered_ms, registration_ms = registered - fused,
/// and ratio = registration_ms / depth_ms.
template <class Backend>
void BM_RegistrationCost(benchmark::State& st, RegistrationOrder order, typename Backend::Options options)
{
    const bench::FrameRing& f = frames();
    Segmenter<Depth, Backend> depth(W, H, Params{}, options);
    Segmenter<Fused, Backend> fused(W, H, Params{}, options);
    Segmenter<Fused, Backend> registered(kinect_v1_calibration(), Params{}, order, RegistrationOptions{}, options);
    int i = 0;
    for (; i < Warmup; ++i) {
        depth.apply(f.depth(i));
        fused.apply(f.colour(i), f.depth(i));
        registered.apply(f.colour(i), f.depth(i));
    }
    std::vector<double> t_depth, t_fused, t_registered;
    auto timed = [](std::vector<double>& into, auto&& run) {
        const auto t0 = std::chrono::steady_clock::now();
        run();
        into.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    };
    for (auto _ : st) {
        timed(t_depth, [&] { depth.apply(f.depth(i)); });
        timed(t_fused, [&] { fused.apply(f.colour(i), f.depth(i)); });
        timed(t_registered, [&] { registered.apply(f.colour(i), f.depth(i)); });
        ++i;
    }
    auto median = [](std::vector<double> v) {
        if (v.empty()) return 0.0;
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    const double d = median(t_depth), fu = median(t_fused), r = median(t_registered);
    st.counters["depth_ms"] = d;
    st.counters["fused_ms"] = fu;
    st.counters["registered_ms"] = r;
    st.counters["registration_ms"] = r - fu;
    st.counters["ratio"] = d > 0.0 ? (r - fu) / d : 0.0;
}

/// The host reference passes alone (Registration::run, one thread), on the
/// depth mixture's output of a warmed-up model.
void BM_HostRegistration(benchmark::State& st, bool foreground)
{
    const bench::FrameRing& f = frames();
    Registration reg(kinect_v1_calibration());
    Segmenter<Policy<Mixtures<5>, NoColour, Depth16>, ScalarBackend> seg(W, H);
    for (int i = 0; i < Warmup; ++i) seg.apply(f.depth(i));
    std::vector<float> mm(static_cast<std::size_t>(W) * H), out_mm(mm.size()), out_margin(mm.size());
    std::vector<std::uint8_t> out_label(mm.size());
    int i = 0;
    for (auto _ : st) {
        depth_to_mm<Depth16>(f.depth(i++), mm.data());
        if (foreground)
            reg.run(mm.data(), seg.result().depth_mask.data.data(), seg.result().depth_margin.data.data(), out_mm.data(),
                    out_label.data(), out_margin.data());
        else
            reg.register_depth(mm.data(), out_mm.data());
        benchmark::DoNotOptimize(out_mm.data());
    }
    st.SetItemsProcessed(st.iterations());
}

/// Frames in flight, for a backend with a pipeline (Segmenter::submit /
/// receive): one submitted per iteration, results taken as the pipeline fills.
template <class P, class Backend>
void BM_Pipelined(benchmark::State& st)
{
    const bench::FrameRing& f = frames();
    Segmenter<P, Backend> pipe(W, H);
    auto submit = [&](int i) {
        if constexpr (P::has_colour && P::has_depth)
            pipe.submit(f.colour(i), f.depth(i));
        else if constexpr (P::has_colour)
            pipe.submit(f.colour(i));
        else
            pipe.submit(f.depth(i));
    };
    int i = 0;
    for (; i < Warmup; ++i) {
        if (pipe.full()) pipe.receive();
        submit(i);
    }
    for (auto _ : st) {
        if (pipe.full()) benchmark::DoNotOptimize(pipe.receive().fused_mask.data.data());
        submit(i++);
    }
    while (pipe.in_flight()) pipe.receive();
    st.SetItemsProcessed(st.iterations());
}

#ifdef RGBDGMM_BENCH_OPENCV
void BM_OpenCV_MOG2_colour(benchmark::State& st)
{
    const bench::FrameRing& f = frames();
    cv::Ptr<cv::BackgroundSubtractorMOG2> mog = cv::createBackgroundSubtractorMOG2();
    cv::Mat mask;
    int i = 0;
    auto one = [&] {
        const ImageView v = f.colour(static_cast<std::uint64_t>(i));
        cv::Mat frame(H, W, CV_8UC3, const_cast<void*>(v.data));
        mog->apply(frame, mask);
        ++i;
    };
    for (int k = 0; k < Warmup; ++k) one();
    for (auto _ : st) {
        one();
        benchmark::DoNotOptimize(mask.data);
    }
    st.SetItemsProcessed(st.iterations());
    st.counters["threads"] = cv::getNumThreads();
}
BENCHMARK(BM_OpenCV_MOG2_colour)->Name("opencv_mog2/colour")->UseRealTime()->Unit(benchmark::kMillisecond);
#endif

template <class Backend>
void register_all(const std::string& name, const typename Backend::Options& options)
{
    benchmark::RegisterBenchmark((name + "/colour").c_str(), BM_Segmenter<Colour, Backend>, options)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/depth").c_str(), BM_Segmenter<Depth, Backend>, options)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/fused").c_str(), BM_Segmenter<Fused, Backend>, options)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/fused_chroma").c_str(), BM_Segmenter<FusedChroma, Backend>, options)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/fused_kinect_foreground").c_str(), BM_Registered<Fused, Backend>,
                                 RegistrationOrder::foreground, options)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/fused_kinect_raw_depth").c_str(), BM_Registered<Fused, Backend>,
                                 RegistrationOrder::raw_depth, options)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/registration_cost_foreground").c_str(), BM_RegistrationCost<Backend>,
                                 RegistrationOrder::foreground, options)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/registration_cost_raw_depth").c_str(), BM_RegistrationCost<Backend>,
                                 RegistrationOrder::raw_depth, options)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv)
{
    benchmark::RegisterBenchmark("host_registration/run", BM_HostRegistration, true)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("host_registration/register_depth", BM_HostRegistration, false)
        ->Unit(benchmark::kMillisecond);
    // Every backend built: one and two threads where the backend takes a
    // count; a backend with a pipeline also overlapped (its apply() rows are
    // then <name>_sync).
    for_each_backend<BuiltBackends>([](auto tag) {
        using Backend = typename decltype(tag)::type;
        const std::string name = Backend::name;
        constexpr bool pipelined = detail::has_pipeline<typename Backend::template Engine<Colour>>::value;
        if constexpr (has_thread_count<Backend>::value) {
            for (int n : {1, 2}) {
                typename Backend::Options options{};
                options.threads = n;
                register_all<Backend>(name + std::to_string(n), options);
            }
        } else {
            register_all<Backend>(pipelined ? name + "_sync" : name, typename Backend::Options{});
        }
        if constexpr (pipelined) {
            benchmark::RegisterBenchmark((name + "_pipelined/colour").c_str(), BM_Pipelined<Colour, Backend>)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
            benchmark::RegisterBenchmark((name + "_pipelined/depth").c_str(), BM_Pipelined<Depth, Backend>)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
            benchmark::RegisterBenchmark((name + "_pipelined/fused").c_str(), BM_Pipelined<Fused, Backend>)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
        }
    });
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
