// Segmenter::apply allocates nothing per frame once the first frames have
// sized its buffers, on every backend, for colour, depth, fused and fused
// with registration (both orders), nor does StreamBatch::apply: a stream at
// 30 fps should not touch the heap. Every form of the global operator new and delete is replaced below
// by a counting one, counted on every thread (the threaded backend's
// workers included).
//
// Only operator new is counted: allocations of C code through malloc (the
// OpenCL runtime's own work inside clEnqueue*, PoCL's threads) are not
// visible here and are not this library's to avoid.
#include <doctest/doctest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "backend_cases.hpp"
#include "rgbdgmm/fusion_list.hpp"

namespace {

std::atomic<long> allocations{0};

void* counted_alloc(std::size_t size, std::size_t alignment, bool throws)
{
    allocations.fetch_add(1, std::memory_order_relaxed);
    if (size == 0) size = 1;
    void* p = nullptr;
    if (alignment <= alignof(std::max_align_t))
        p = std::malloc(size);
    else
        p = std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
    if (!p && throws) throw std::bad_alloc();
    return p;
}

}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n, 0, true); }
void* operator new[](std::size_t n) { return counted_alloc(n, 0, true); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n, 0, false); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n, 0, false); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<std::size_t>(a), true); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<std::size_t>(a), true); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept
{
    return counted_alloc(n, static_cast<std::size_t>(a), false);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept
{
    return counted_alloc(n, static_cast<std::size_t>(a), false);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace {

using namespace xcheck;

constexpr int W = 40;
constexpr int H = 30;
/// Frames that may allocate (buffers sized on first use), then frames that must not.
constexpr int first_frames = 3;
constexpr int counted_frames = 12;

using Colour = Policy<Mixtures<5>, ColourBgr8, NoDepth>;
using Depth = Policy<Mixtures<5>, NoColour, Depth16>;
using FusedList1 = Policy<Mixtures<5>, ColourBgr8, Depth16, Hysteresis<3>>;
using FusedDefault = Policy<Mixtures<5>, ColourBgr8, Depth16, DefaultFusionRule>;

template <class P, class Seg>
void apply(Seg& seg, const Scene& scene)
{
    const FrameInputs in = scene.inputs<P>();
    if constexpr (P::has_colour && P::has_depth)
        seg.apply(in.colour, in.depth);
    else if constexpr (P::has_colour)
        seg.apply(in.colour);
    else
        seg.apply(in.depth);
}

/// Operator-new calls over counted_frames frames after first_frames ones
/// (scene rendering outside the count).
template <class P, class Seg>
long allocations_per_run(Seg& seg)
{
    Scene scene(W, H);
    long counted = 0;
    for (int n = 0; n < first_frames + counted_frames; ++n) {
        scene.render(n);
        (void)scene.inputs<P>();  // the scene's own encoding buffer, sized before counting
        const long before = allocations.load();
        apply<P>(seg, scene);
        const long after = allocations.load();
        if (n >= first_frames) counted += after - before;
    }
    return counted;
}

template <class P, class Case>
long unregistered()
{
    Segmenter<P, typename Case::backend> seg(W, H, Params{}, Case::options());
    return allocations_per_run<P>(seg);
}

template <class P, class Case>
long registered(RegistrationOrder order)
{
    Segmenter<P, typename Case::backend> seg(kinect_v1_scaled(W, H), Params{}, order, RegistrationOptions{},
                                             Case::options());
    return allocations_per_run<P>(seg);
}

/// A StreamBatch of three cameras fed one scene, with apply(colour, depth)
/// as a Segmenter's (its views' vectors made once, as a caller would).
template <class P, class Backend>
struct BatchOfThree {
    StreamBatch<P, Backend> batch;
    std::vector<ImageView> colour = std::vector<ImageView>(3), depth = std::vector<ImageView>(3);
    void apply(const ImageView& c, const ImageView& d)
    {
        for (std::size_t s = 0; s < 3; ++s) colour[s] = c, depth[s] = d;
        batch.apply(colour, depth);
    }
};

template <class P, class Case>
long batched()
{
    BatchOfThree<P, typename Case::backend> three{StreamBatch<P, typename Case::backend>(3, W, H, Params{}, Case::options())};
    return allocations_per_run<P>(three);
}

/// The same for a backend's pipeline (Segmenter::submit / receive), up to
/// its depth of frames in flight.
template <class P, class Case, class Engine = typename Case::backend::template Engine<P>>
std::enable_if_t<rgbdgmm::detail::has_pipeline<Engine>::value, long> pipelined()
{
    Segmenter<P, typename Case::backend> seg(W, H, Params{}, Case::options());
    Scene scene(W, H);
    long counted = 0;
    for (int n = 0; n < first_frames + counted_frames; ++n) {
        scene.render(n);
        const FrameInputs in = scene.inputs<P>();
        const long before = allocations.load();
        if (seg.full()) seg.receive();
        seg.submit(in.colour, in.depth);
        const long after = allocations.load();
        if (n >= first_frames) counted += after - before;
    }
    while (seg.in_flight() != 0) seg.receive();
    return counted;
}

}  // namespace

TEST_CASE("the counting operator new sees allocations")
{
    const long before = allocations.load();
    std::string* s = new std::string(64, 'x');
    delete s;
    CHECK(allocations.load() - before >= 2);  // the string object and its characters
}

TEST_CASE_TEMPLATE_DEFINE("Segmenter::apply allocates nothing per frame", Case, no_allocation_id)
{
    CAPTURE(Case::name());
    const long colour = unregistered<Colour, Case>();
    const long depth = unregistered<Depth, Case>();
    const long fused_list1 = unregistered<FusedList1, Case>();
    const long fused_default = unregistered<FusedDefault, Case>();
    const long kinect_foreground = registered<FusedDefault, Case>(RegistrationOrder::foreground);
    const long kinect_raw_depth = registered<FusedDefault, Case>(RegistrationOrder::raw_depth);
    CHECK(colour == 0);
    CHECK(depth == 0);
    CHECK(fused_list1 == 0);
    CHECK(fused_default == 0);
    CHECK(kinect_foreground == 0);
    CHECK(kinect_raw_depth == 0);
    const long stream_batch = batched<FusedDefault, Case>();
    CHECK(stream_batch == 0);
    using Engine = typename Case::backend::template Engine<FusedDefault>;
    if constexpr (rgbdgmm::detail::has_pipeline<Engine>::value) {
        const long fused_pipelined = pipelined<FusedDefault, Case>();
        CHECK(fused_pipelined == 0);
    }
}

TEST_CASE_TEMPLATE_APPLY(no_allocation_id, EveryBackend);
