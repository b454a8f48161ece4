// Registration on every backend: calibrated Segmenters (depth from its own
// camera, registered into the colour frame) on the scalar reference, the
// threaded backend (1, 2 and 7 threads) and OpenCL, in both orders, with the
// crack fill on and off, and with every fusion rule. After every frame the whole state, every mask and
// margin and the registered planes must equal the scalar backend's byte for
// byte.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "backend_cases.hpp"
#include "cross_check.hpp"
#include "fusion_rules.hpp"

using namespace xcheck;

namespace {

/// The colour frames come from a scene of the colour size, the depth frames
/// from one of the depth size (the same motion, scaled to each).
template <class P>
FrameInputs inputs(const Scene& colour, const Scene& depth)
{
    FrameInputs in = depth.inputs<P>();
    in.colour = colour.colour();
    return in;
}

template <class P, class Backend>
using Seg = Segmenter<P, Backend>;

/// One candidate backend configuration, type-erased for the lock-step loop.
struct Candidate {
    virtual ~Candidate() = default;
    virtual const Result& apply(const FrameInputs& in) = 0;
    virtual State state() const = 0;
    std::string name;
};

template <class P, class Backend>
struct CandidateOf : Candidate {
    CandidateOf(const std::string& n, const Calibration& c, RegistrationOrder order, const RegistrationOptions& ro,
                const typename Backend::Options& o)
        : seg(c, Params{}, order, ro, o)
    {
        name = n;
    }
    const Result& apply(const FrameInputs& in) override
    {
        if constexpr (P::has_colour && P::has_depth) return seg.apply(in.colour, in.depth);
    }
    State state() const override { return seg.state(); }
    Seg<P, Backend> seg;
};

/// Runs `frames` frames through the scalar reference and every candidate
/// (each configuration of Cases, by default every backend's); returns false
/// at the first difference (reported with FAIL_CHECK).
template <class P, class Cases = CheckedConfigurations>
bool cross_check(const Calibration& c, RegistrationOrder order, bool fill, int frames, const char* what)
{
    RegistrationOptions ro;
    ro.fill_cracks = fill;
    Seg<P, Reference> ref(c, Params{}, order, ro);
    std::vector<std::unique_ptr<Candidate>> got;
    for_each_case<Cases>([&](auto tag) {
        using Case = typename decltype(tag)::type;
        got.push_back(std::make_unique<CandidateOf<P, typename Case::backend>>(Case::name(), c, order, ro, Case::options()));
    });
    // One scene when both cameras have one size (rendering is not free).
    const bool one_size = c.colour.width == c.depth.width && c.colour.height == c.depth.height;
    Scene colour_scene(c.colour.width, c.colour.height);
    Scene depth_scene(one_size ? 1 : c.depth.width, one_size ? 1 : c.depth.height);
    const Scene& depth_source = one_size ? colour_scene : depth_scene;
    const std::string where = std::string(what) + " " + policy_name<P>() + " order " +
                              (order == RegistrationOrder::foreground ? "foreground" : "raw_depth") + " crack fill " +
                              (fill ? "on" : "off");
    bool registered_something = false;
    for (int n = 0; n < frames; ++n) {
        colour_scene.render(n);
        if (!one_size) depth_scene.render(n);
        const FrameInputs in = inputs<P>(colour_scene, depth_source);
        const Result& r = ref.apply(in.colour, in.depth);
        const State s = ref.state();
        if (!r.registered_depth_mm.empty())
            for (float v : r.registered_depth_mm.data) registered_something |= v > 0.0f;
        for (auto& g : got) {
            std::string report;
            const bool same_result = compare_result(r, g->apply(in), report);
            const bool same_state = compare_state(s, g->state(), report);
            if (!same_result || !same_state) {
                FAIL_CHECK(g->name << " " << where << " frame " << n << " differs from the scalar backend:\n" << report);
                return false;
            }
        }
    }
    if (order == RegistrationOrder::foreground) CHECK_MESSAGE(registered_something, where << ": nothing was registered");
    return true;
}

template <class P, class Cases = CheckedConfigurations>
void both_orders_both_fills(const Calibration& c, int frames, const char* what)
{
    for (RegistrationOrder order : {RegistrationOrder::foreground, RegistrationOrder::raw_depth})
        for (bool fill : {true, false}) CHECK(cross_check<P, Cases>(c, order, fill, frames, what));
}

using Fused16 = Policy<Mixtures<3>, ColourBgr8, Depth16>;
using Fused32 = Policy<Mixtures<3>, ColourBgr8, DepthMetres32>;
using Augmented16 = Policy<Mixtures<3>, AugmentedBgrd, Depth16>;

}  // namespace

TEST_CASE("registration, 37x19 depth -> 41x23 colour: every backend equals the scalar reference")
{
    const auto t0 = std::chrono::steady_clock::now();
    const Calibration c = odd_calibration();
    both_orders_both_fills<Fused16>(c, 80, "odd");
    both_orders_both_fills<Fused32>(c, 80, "odd");
    for (bool fill : {true, false}) CHECK(cross_check<Augmented16>(c, RegistrationOrder::raw_depth, fill, 80, "odd"));
    MESSAGE("odd calibration: " << seconds_since(t0) << " s");
}

TEST_CASE("registration, every fusion rule: every backend equals the scalar reference")
{
    const Calibration c = odd_calibration();
    AllFusionRules::for_each([&](auto tag) {
        using P = Policy<Mixtures<2>, ColourBgr8, DepthMetres32, typename decltype(tag)::type>;
        for (RegistrationOrder order : {RegistrationOrder::foreground, RegistrationOrder::raw_depth})
            CHECK(cross_check<P>(c, order, true, 80, "odd"));
    });
}

TEST_CASE("registration, Kinect v1 default 640x480: every backend equals the scalar reference")
{
    const auto t0 = std::chrono::steady_clock::now();
    both_orders_both_fills<Fused16>(kinect_v1_calibration(), sanitizing ? 4 : 60, "kinect");
    MESSAGE("Kinect v1: " << seconds_since(t0) << " s");
}

#ifdef RGBDGMM_HAVE_BACKEND_OPENCL
namespace {

/// The OpenCL backend with the nearest-sample passes run one way.
template <OpenCLBackend::NearestSample How>
struct OpenCLNearest : BackendCase<OpenCLBackend> {
    static OpenCLBackend::Options options()
    {
        OpenCLBackend::Options o{};
        o.nearest_sample = How;
        return o;
    }
    static std::string name()
    {
        return How == OpenCLBackend::NearestSample::atomic ? "opencl(atomic nearest)" : "opencl(banded nearest)";
    }
};
/// What the OpenCL backend's defaults are on a GPU, asked for on any device:
/// one pixel per work-item and atomic nearest-sample passes (the driver's
/// work-group size, a GPU's third default, no option asks for on a CPU
/// device).
struct OpenCLGpuDefaults : BackendCase<OpenCLBackend> {
    static OpenCLBackend::Options options()
    {
        OpenCLBackend::Options o{};
        o.lanes = 1;
        o.nearest_sample = OpenCLBackend::NearestSample::atomic;
        return o;
    }
    static std::string name() { return "opencl(GPU defaults: 1 lane, atomic nearest)"; }
};
using BothNearestPasses = std::tuple<OpenCLNearest<OpenCLBackend::NearestSample::atomic>,
                                     OpenCLNearest<OpenCLBackend::NearestSample::banded>>;

}  // namespace

// The other checks run the device's choice (banded on a CPU device such as
// PoCL, atomic on a GPU): here both, whatever the device, and a GPU's
// defaults (one lane too: the Kinect size would take 16 on PoCL).
TEST_CASE("registration on OpenCL, atomic and banded nearest-sample passes, GPU defaults: each equals the scalar reference")
{
    both_orders_both_fills<Fused16, BothNearestPasses>(odd_calibration(), 80, "odd");
    both_orders_both_fills<Fused16, BothNearestPasses>(kinect_v1_calibration(), sanitizing ? 4 : 30, "kinect");
    // One lane at 640x480 is PoCL's slowest: fewer Kinect frames for it.
    both_orders_both_fills<Fused16, std::tuple<OpenCLGpuDefaults>>(odd_calibration(), 80, "odd");
    both_orders_both_fills<Fused16, std::tuple<OpenCLGpuDefaults>>(kinect_v1_calibration(), sanitizing ? 2 : 8, "kinect");
    const opencl::DeviceInfo device = opencl::choose_device(-1, -1);
    OpenCLBackend::Engine<Fused16> chosen(8, 6, 8, 6);
    CHECK(chosen.nearest_sample() ==
          (device.gpu ? OpenCLBackend::NearestSample::atomic : OpenCLBackend::NearestSample::banded));
}
#endif

TEST_CASE("registration: a backend refuses an identity registration it was never meant to get")
{
    const Registration reg(identity_calibration(8, 6));
    ThreadedBackend::Engine<Fused16> engine(8, 6, 8, 6, BackendCase<ThreadedBackend, 2>::options());
    std::vector<std::uint8_t> bgr(8 * 6 * 3, 0);
    std::vector<std::uint16_t> mm(8 * 6, 1000);
    FrameInputs in{ImageView::bgr8(bgr.data(), 8, 6), ImageView::depth16(mm.data(), 8, 6)};
    Result r = make_result<Fused16>(8, 6);
    const FrameParams fp = derive_frame_params(Params{}, -1.0, 1, false);
    CHECK_THROWS_AS(engine.process_registered(in, fp, reg, r), std::invalid_argument);
}
