// Many cameras on one machine: N VGA RGB-D streams (the Fused policy of
// frame_ring.hpp: colour and depth M = 5, the default fusion rule) on the
// threaded and OpenCL backends, either in one StreamBatch (one pass of the
// engine per frame of every stream) or as N Segmenters of their own, one
// after the other. Each stream starts at its own frame of the ring.
//
// Rows <backend>/<batch|separate>/<N>, N = 1, 4, 16. Each iteration is one
// frame of every stream; counters:
//   aggregate_fps    frames of all streams per second
//   cameras_at_30fps aggregate_fps / 30: how many 30 fps cameras it keeps up with
// Batching costs nothing where <backend>/batch/16's aggregate_fps is that of
// <backend>/batch/1; it pays where batch/N beats separate/N.
//
//   cmake --build build --target bench_streams && build/bench/bench_streams
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "frame_ring.hpp"
#include "rgbdgmm/backends/all.hpp"
#include "rgbdgmm/stream_batch.hpp"

namespace {

using namespace rgbdgmm;
using bench::Fused;

/// Frame i of stream s: streams start 7 frames apart in the ring.
ImageView colour(int s, std::uint64_t i) { return bench::frames().colour(i + 7u * static_cast<std::uint64_t>(s)); }
ImageView depth(int s, std::uint64_t i) { return bench::frames().depth(i + 7u * static_cast<std::uint64_t>(s)); }

void set_counters(benchmark::State& st, int streams)
{
    st.counters["aggregate_fps"] =
        benchmark::Counter(static_cast<double>(st.iterations()) * streams, benchmark::Counter::kIsRate);
    st.counters["cameras_at_30fps"] =
        benchmark::Counter(static_cast<double>(st.iterations()) * streams / 30.0, benchmark::Counter::kIsRate);
}

template <class Backend>
void BM_Batch(benchmark::State& st, int streams, typename Backend::Options options)
{
    StreamBatch<Fused, Backend> batch(streams, bench::W, bench::H, Params{}, options);
    std::vector<ImageView> c(static_cast<std::size_t>(streams)), d(c.size());
    std::uint64_t i = 0;
    auto one = [&] {
        for (int s = 0; s < streams; ++s) {
            c[static_cast<std::size_t>(s)] = colour(s, i);
            d[static_cast<std::size_t>(s)] = depth(s, i);
        }
        batch.apply(c, d);
        ++i;
    };
    for (int k = 0; k < bench::Warmup; ++k) one();
    for (auto _ : st) {
        one();
        benchmark::DoNotOptimize(batch.stacked_result().fused_mask.data.data());
    }
    set_counters(st, streams);
}

template <class Backend>
void BM_Separate(benchmark::State& st, int streams, typename Backend::Options options)
{
    std::vector<std::unique_ptr<Segmenter<Fused, Backend>>> segs;
    for (int s = 0; s < streams; ++s)
        segs.push_back(std::make_unique<Segmenter<Fused, Backend>>(bench::W, bench::H, Params{}, options));
    std::uint64_t i = 0;
    auto one = [&] {
        for (int s = 0; s < streams; ++s) segs[static_cast<std::size_t>(s)]->apply(colour(s, i), depth(s, i));
        ++i;
    };
    for (int k = 0; k < bench::Warmup; ++k) one();
    for (auto _ : st) {
        one();
        benchmark::DoNotOptimize(segs.back()->result().fused_mask.data.data());
    }
    set_counters(st, streams);
}

template <class Backend>
void register_backend(const std::string& name, const typename Backend::Options& options)
{
    for (int n : {1, 4, 16}) {
        benchmark::RegisterBenchmark((name + "/batch/" + std::to_string(n)).c_str(), BM_Batch<Backend>, n, options)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark((name + "/separate/" + std::to_string(n)).c_str(), BM_Separate<Backend>, n, options)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    }
}

}  // namespace

int main(int argc, char** argv)
{
#ifdef RGBDGMM_HAVE_BACKEND_THREADED
    register_backend<ThreadedBackend>("threaded", ThreadedBackend::Options{});
#endif
#ifdef RGBDGMM_HAVE_BACKEND_OPENCL
    register_backend<OpenCLBackend>("opencl", OpenCLBackend::Options{});
#endif
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
