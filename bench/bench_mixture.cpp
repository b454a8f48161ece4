// Milliseconds per frame of the per-pixel mixture update alone
// (kernel/mixture.h through the scalar backend's row loops), one thread,
// 640x480, M = 5, on the cross-check scene (tests/cross_check.hpp), default
// parameters: colour with shadows (MOG2's defaults), colour without shadows,
// and depth. Each run first learns 60 frames, then times frames from a ring
// of 64 pre-rendered ones, as bench_backends does. Built for tuning the
// kernel: it leaves out the front end, fusion and every thread pool.
//   cmake --build <build> --target bench_mixture && <build>/bench/bench_mixture
#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

#include "frame_ring.hpp"
#include "rgbdgmm/backends/scalar.hpp"

namespace {

using namespace rgbdgmm;

using bench::frames;
using bench::H;
using bench::W;
using bench::Warmup;

using bench::Colour;
using bench::Depth;

template <class P>
void one_frame(State& s, const FrameInputs& in, const FrameParams& fp, Result& out)
{
    if constexpr (P::has_colour) host::colour_rows<P>(s, in, fp, out, 0, H);
    if constexpr (P::depth_mixture) host::depth_rows<P>(s, in, fp, out, 0, H);
}

template <class P>
void BM_Mixture(benchmark::State& st, bool shadows)
{
    const bench::FrameRing& f = frames();
    Params params;
    params.colour.detectShadows = shadows;
    State s = State::for_policy<P>(W, H, W, H);
    Result out = xcheck::make_result<P>(W, H);
    std::uint64_t n = 0;
    auto step = [&] {
        const FrameParams fp = derive_frame_params(params, -1.0, n + 1, false);
        one_frame<P>(s, FrameInputs{f.colour(n), f.depth(n)}, fp, out);
        ++n;
    };
    for (int k = 0; k < Warmup; ++k) step();
    for (auto _ : st) {
        step();
        benchmark::ClobberMemory();
    }
    st.SetItemsProcessed(st.iterations());
}

}  // namespace

int main(int argc, char** argv)
{
    benchmark::RegisterBenchmark("mixture/colour", BM_Mixture<Colour>, true)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("mixture/colour_no_shadows", BM_Mixture<Colour>, false)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("mixture/depth", BM_Mixture<Depth>, false)->Unit(benchmark::kMillisecond);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
