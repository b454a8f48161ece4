// One side of the lane_abi test: compiled twice into one program, once for the
// x86-64 baseline one lane wide and once for this CPU with its own lane count
// (tests/CMakeLists.txt), each side under its own entry point's name. Every
// run digests its whole state and result after every frame, so the program's
// main can require both sides to give the bytes of the one-lane scalar run.
#include "side.hpp"

#include <cstdint>
#include <vector>

#include "cross_check.hpp"
#include "rgbdgmm/backends/threaded.hpp"
#include "rgbdgmm/state.hpp"
#include "rgbdgmm/stream_batch.hpp"

#ifndef RGBDGMM_LANE_ABI_SIDE
#error "tests/CMakeLists.txt names the side (RGBDGMM_LANE_ABI_SIDE)"
#endif

namespace {

using namespace xcheck;

/// The state file's FNV-1a (state.hpp) over the planes of a state and a result.
struct Digest {
    std::uint64_t h = rgbdgmm::detail::fnv1a_start;
    template <class T>
    void add(const std::vector<T>& v)
    {
        h = rgbdgmm::detail::fnv1a(h, v.data(), v.size() * sizeof(T));
    }
    void add(const State& s, const Result& r)
    {
        for (const MixtureState* m : {&s.colour, &s.depth}) {
            add(m->weight);
            add(m->variance);
            add(m->mean);
            add(m->modes_used);
        }
        add(s.fusion_counter);
        add(s.fusion_output);
        add(r.colour_mask.data);
        add(r.colour_margin.data);
        add(r.depth_mask.data);
        add(r.depth_margin.data);
        add(r.registered_depth_mask.data);
        add(r.fused_mask.data);
    }
};

constexpr int frames = 40;

/// Runs seg on the scene's frames (width x height), digesting every frame.
template <class P, class Seg>
std::uint64_t run(Seg& seg, int w, int h)
{
    Scene scene(w, h);
    Digest d;
    for (int n = 0; n < frames; ++n) {
        scene.render(n);
        const FrameInputs in = scene.inputs<P>();
        const Result* r;
        if constexpr (P::has_colour && P::has_depth)
            r = &seg.apply(in.colour, in.depth, schedule_rate(n));
        else if constexpr (P::has_colour)
            r = &seg.apply(in.colour, schedule_rate(n));
        else
            r = &seg.apply(in.depth, schedule_rate(n));
        d.add(seg.state(), *r);
    }
    return d.h;
}

template <class P, class Backend>
std::uint64_t one_grid(int w, int h)
{
    Segmenter<P, Backend> seg(w, h);
    return run<P>(seg, w, h);
}

/// Depth registered into the colour frame (the scene's depth frame is the
/// depth camera's: the same size here).
template <class P, class Backend>
std::uint64_t registered(int w, int h)
{
    Segmenter<P, Backend> seg(kinect_v1_scaled(w, h));
    return run<P>(seg, w, h);
}

/// Two cameras of one scene in one StreamBatch: the digest of stream 1's masks.
template <class P, class Backend>
std::uint64_t batch(int w, int h)
{
    StreamBatch<P, Backend> b(2, w, h);
    Scene scene(w, h);
    Digest d;
    for (int n = 0; n < frames; ++n) {
        scene.render(n);
        const FrameInputs in = scene.inputs<P>();
        b.apply({in.colour, in.colour}, {in.depth, in.depth});
        const ImageView mask = b.fused_mask(1);
        std::vector<std::uint8_t> bytes(static_cast<std::size_t>(w) * h);
        for (int y = 0; y < h; ++y)
            std::memcpy(bytes.data() + static_cast<std::size_t>(y) * w, mask.row<std::uint8_t>(y), static_cast<std::size_t>(w));
        d.add(bytes);
    }
    return d.h;
}

using Fused = Policy<Mixtures<5>, ColourBgr8, Depth16>;
using Colour = Policy<Mixtures<3>, ColourBgr8, NoDepth>;
using Depth = Policy<Mixtures<3>, NoColour, DepthMetres32>;
using Augmented = Policy<Mixtures<3>, AugmentedBgrd, Depth16>;

}  // namespace

// The engines' members and the front ends' apply as out-of-line weak
// functions, as a program's own calls may leave them, for lane_abi_symbols to
// read (inlined into this file's local functions they would be no symbols).
template class rgbdgmm::ScalarBackend::Engine<Fused>;
template class rgbdgmm::ThreadedBackend::Engine<Fused>;

namespace {

template <class Seg>
using ApplyBoth = const Result& (Seg::*)(const ImageView&, const ImageView&, double);
template <class Batch>
using ApplyBatch = const Result& (Batch::*)(const std::vector<ImageView>&, const std::vector<ImageView>&);

volatile ApplyBoth<Segmenter<Fused, ScalarBackend>> scalar_apply = &Segmenter<Fused, ScalarBackend>::apply;
volatile ApplyBoth<Segmenter<Fused, ThreadedBackend>> threaded_apply = &Segmenter<Fused, ThreadedBackend>::apply;
volatile ApplyBatch<StreamBatch<Fused, ThreadedBackend>> batch_apply = &StreamBatch<Fused, ThreadedBackend>::apply;

}  // namespace

// Sizes with partial lane batches at every lane count (37 = 2 * 16 + 5).
std::vector<std::uint64_t> RGBDGMM_LANE_ABI_SIDE(int* lanes)
{
    *lanes = RGBDGMM_LANES;
    // Read (volatile), so the pointers and the functions they hold stay.
    (void)scalar_apply;
    (void)threaded_apply;
    (void)batch_apply;
    std::vector<std::uint64_t> digests;
    auto each_backend = [&](auto backend) {
        using B = typename decltype(backend)::type;
        digests.push_back(one_grid<Fused, B>(37, 11));
        digests.push_back(one_grid<Colour, B>(37, 11));
        digests.push_back(one_grid<Depth, B>(37, 11));
        digests.push_back(one_grid<Augmented, B>(37, 11));
        digests.push_back(registered<Fused, B>(37, 19));
        digests.push_back(batch<Fused, B>(37, 11));
    };
    each_backend(type_tag<ScalarBackend>{});
    each_backend(type_tag<ThreadedBackend>{});
    return digests;
}
