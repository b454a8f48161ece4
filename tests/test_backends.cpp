// Cross-checks: every backend against the reference (scalar), byte for byte,
// the whole state and every mask and margin after every frame. One test body
// per check, instantiated for each backend configuration of backend_cases.hpp
// (doctest templates).
// test_backends_matrix.cpp, built into the same program, adds the other M and
// every fusion rule.
#include <doctest/doctest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "backend_cases.hpp"
#include "canary.hpp"

using namespace xcheck;

TEST_CASE_TEMPLATE_DEFINE("every frame of a moving-object scene equals the scalar backend", Case, cross_check_scene_id)
{
    const auto t0 = std::chrono::steady_clock::now();
    const int sizes[][2] = {{1, 1}, {7, 3}, {37, 19}};
    int runs = 0;
    for (const auto& s : sizes) {
        auto one = [&](auto tag) {
            using P = typename decltype(tag)::type;
            CAPTURE(policy_name<P>());
            runs += cross_check_scene<Case, P>(s[0], s[1], 300);
        };
        for_each_layout<3>(one);
        if constexpr (!sanitizing) for_each_layout<5>(one);
    }
    CHECK(runs == 3 * (sanitizing ? 7 : 14));
    // Full-size frames: two combinations between them covering both M, both
    // depth layouts, fused and augmented.
    const int large = sanitizing ? 4 : Case::large_frames;
    CHECK(cross_check_scene<Case, Policy<Mixtures<5>, ColourBgr8, Depth16>>(640, 480, large));
    CHECK(cross_check_scene<Case, Policy<Mixtures<3>, AugmentedBgrd, DepthMetres32>>(641, 479, large / 2));
    CHECK(cross_check_scene<Case, Policy<Mixtures<3>, ColourBgr8, DepthMetres32>>(641, 479, large / 2));
    MESSAGE(Case::name() << ": scene cross-check " << seconds_since(t0) << " s");
}

TEST_CASE_TEMPLATE_DEFINE("adversarial models and constants give the scalar backend's bytes", Case, adversarial_id)
{
    int runs = 0;
    for (const auto& s : {std::make_pair(1, 1), std::make_pair(37, 5)}) {
        auto one = [&](auto tag) {
            using P = typename decltype(tag)::type;
            runs += adversarial_run<Case, P>(s.first, s.second);
        };
        for_each_layout<3>(one);
        if constexpr (!sanitizing) for_each_layout<5>(one);
    }
    CHECK(runs == 2 * (sanitizing ? 7 : 14));
}

TEST_CASE_TEMPLATE_DEFINE("fused multiply-add canary: margins carry the unfused bits", Case, canary_id)
{
    const CanaryValues v = find_canary();
    float first = 0.0f;
    const int bad = canary_mismatches<typename Case::backend>(Case::options(), &first);
    CHECK_MESSAGE(bad == 0, Case::name() << ": margin " << value_text(first) << ", unfused " << value_text(v.unfused)
                                         << ", fused " << value_text(v.fused));
}

TEST_CASE_TEMPLATE_DEFINE("Segmenter runs on the backend tag and matches the reference one", Case, segmenter_id)
{
    using P = Policy<Mixtures<4>, ColourBgr8, Depth16>;
    Scene scene(33, 9);
    Segmenter<P, Reference> ref(33, 9);
    Segmenter<P, typename Case::backend> got(33, 9, Params{}, Case::options());
    for (int n = 0; n < 30; ++n) {
        scene.render(n);
        ref.apply(scene.colour(), scene.depth16());
        got.apply(scene.colour(), scene.depth16());
        std::string report;
        REQUIRE_MESSAGE(compare_result(ref.result(), got.result(), report), report);
    }
    std::string report;
    CHECK_MESSAGE(compare_state(ref.state(), got.state(), report), report);
    CHECK(got.state().frames_seen == 30);
}

TEST_CASE_TEMPLATE_APPLY(cross_check_scene_id, CheckedConfigurations);
TEST_CASE_TEMPLATE_APPLY(adversarial_id, CheckedConfigurations);
TEST_CASE_TEMPLATE_APPLY(canary_id, EveryBackend);
TEST_CASE_TEMPLATE_APPLY(segmenter_id, CheckedBackends);

#ifdef RGBDGMM_HAVE_BACKEND_OPENCL
namespace {

/// A user-written rule: the depth mask where depth has a reading, else colour.
struct DepthFirst {
    static constexpr const char* name = "depth_first";
    static int fuse(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* s)
    {
        s->output = in->depth_valid ? in->depth : in->colour;
        return s->output;
    }
    static std::string kernel_source()
    {
        return "RGBDGMM_INLINE int depth_first(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* s)\n"
               "{ s->output = in->depth_valid ? in->depth : in->colour; return s->output; }\n"
               "#define RGBDGMM_FUSE(in, state) depth_first((in), (state))\n";
    }
};

/// A rule whose OpenCL text does not compile.
struct Broken {
    static constexpr const char* name = "broken";
    static int fuse(const rgbdgmm_fusion_input*, rgbdgmm_fusion_state*) { return 0; }
    static std::string kernel_source() { return "#define RGBDGMM_FUSE(in, state) no_such_function(in)\n"; }
};

}  // namespace

/// Each layout's scene (w x h, `frames` frames) and adversarial models
/// through Case, at M = 3 and, with AlsoFive, M = 5: the runs that agreed.
template <class Case, bool AlsoFive>
int every_layout_agrees(int w, int h, int frames)
{
    int runs = 0;
    auto one = [&](auto tag) {
        using P = typename decltype(tag)::type;
        runs += cross_check_scene<Case, P>(w, h, frames);
        runs += adversarial_run<Case, P>(16, 7);
    };
    for_each_layout<3>(one);
    if constexpr (AlsoFive) for_each_layout<5>(one);
    return runs;
}

/// The OpenCL backend with the mixture stages at `Lanes` pixels per work-item.
template <int Lanes>
struct OpenCLLanes : BackendCase<OpenCLBackend> {
    static OpenCLBackend::Options options()
    {
        OpenCLBackend::Options o{};
        o.lanes = Lanes;
        return o;
    }
    static std::string name() { return "opencl(lanes " + std::to_string(Lanes) + ")"; }
};

// One lane runs in every other OpenCL check (their odd sizes); 2 and 16,
// the narrowest vectors and PoCL's choice, bound the widths between.
TEST_CASE_TEMPLATE("opencl: lane vectors in the mixture stages give the scalar backend's bytes", Case, OpenCLLanes<2>,
                   OpenCLLanes<16>)
{
    // 32x6 and 16x7 divide by 16, so each count runs as asked; every
    // layout, the adversarial models (ties, clamps, denormals) included.
    CHECK(every_layout_agrees<Case, !sanitizing>(32, 6, 120) == 2 * (sanitizing ? 7 : 14));
}

/// The OpenCL backend with every launch in work-groups of `Size` work-items.
template <int Size>
struct OpenCLWorkGroup : BackendCase<OpenCLBackend> {
    static OpenCLBackend::Options options()
    {
        OpenCLBackend::Options o{};
        o.work_group_size = Size;
        return o;
    }
    static std::string name() { return "opencl(work-group " + std::to_string(Size) + ")"; }
};

// The other OpenCL checks run the engine's choice (64 on a CPU device such as
// PoCL, the driver's on a GPU); one work-item per group is the other end.
TEST_CASE_TEMPLATE("opencl: the work-group size gives the scalar backend's bytes", Case, OpenCLWorkGroup<1>)
{
    CHECK(every_layout_agrees<Case, false>(37, 19, 60) == 2 * 7);
}

/// What the OpenCL backend's defaults are on a GPU, asked for on any device:
/// one pixel per work-item and atomic nearest-sample passes. (The driver's
/// work-group size, a GPU's third default, no option asks for on a CPU
/// device: work_group_size = 0 there is the engine's 64.)
struct OpenCLGpuDefaults : BackendCase<OpenCLBackend> {
    static OpenCLBackend::Options options()
    {
        OpenCLBackend::Options o{};
        o.lanes = 1;
        o.work_group_size = 0;
        o.nearest_sample = OpenCLBackend::NearestSample::atomic;
        return o;
    }
    static std::string name() { return "opencl(GPU defaults: 1 lane, atomic nearest)"; }
};

// PoCL's own defaults run everywhere else; here the ones a GPU gets, so that
// they run on this project's CPU device too (registration with them:
// test_registration_backends). 32x6 and 16x7 would take 16 and 8 lanes.
TEST_CASE_TEMPLATE("opencl: the GPU defaults give the scalar backend's bytes", Case, OpenCLGpuDefaults)
{
    const auto t0 = std::chrono::steady_clock::now();
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    OpenCLBackend::Engine<P> engine(32, 6, 32, 6, Case::options());
    CHECK(engine.lanes() == 1);
    CHECK(engine.nearest_sample() == OpenCLBackend::NearestSample::atomic);
    CHECK(every_layout_agrees<Case, !sanitizing>(32, 6, 120) == 2 * (sanitizing ? 7 : 14));
    CHECK(cross_check_scene<Case, Policy<Mixtures<5>, ColourBgr8, Depth16>>(640, 480, sanitizing ? 4 : 20));
    MESSAGE(Case::name() << ": " << seconds_since(t0) << " s");
}

TEST_CASE("opencl: the work-group size is 64 on a CPU device, the driver's on a GPU, or as asked")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    auto size = [](int wanted) {
        OpenCLBackend::Options o{};
        o.work_group_size = wanted;
        return OpenCLBackend::Engine<P>(32, 6, 32, 6, o).work_group_size();
    };
    const opencl::DeviceInfo device = opencl::choose_device(-1, -1);
    int cpu_choice = 64;
    while (static_cast<std::size_t>(cpu_choice) > device.max_work_group_size) cpu_choice /= 2;
    CHECK(size(0) == (device.gpu ? 0 : cpu_choice));
    CHECK(size(8) == 8);
    CHECK(size(1) == 1);
    CHECK_THROWS_WITH_AS(size(3), doctest::Contains("work_group_size = 3; expected 0"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(size(128), doctest::Contains("a power of two from 1 to 64"), std::invalid_argument);
    CHECK_THROWS_AS(size(-1), std::invalid_argument);
}

TEST_CASE("opencl: the lane count is the largest power of two that divides both grids, 1 when asked")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    auto lanes = [](int wanted, int w, int h, int dw, int dh) {
        OpenCLBackend::Options o{};
        o.lanes = wanted;
        return OpenCLBackend::Engine<P>(w, h, dw, dh, o).lanes();
    };
    CHECK(lanes(16, 32, 6, 32, 6) == 16);
    CHECK(lanes(16, 36, 2, 36, 2) == 8);
    CHECK(lanes(16, 37, 19, 37, 19) == 1);
    CHECK(lanes(16, 32, 6, 30, 6) == 4);  // the depth grid's 180 pixels
    CHECK(lanes(8, 64, 4, 64, 4) == 8);
    CHECK(lanes(1, 64, 4, 64, 4) == 1);
    const opencl::DeviceInfo device = opencl::choose_device(-1, -1);
    const int preferred = device.gpu ? 1 : std::min(16, device.preferred_float_width);
    CHECK(lanes(0, 64, 4, 64, 4) <= preferred);
    CHECK(lanes(0, 64, 4, 64, 4) * 2 > preferred);
    CHECK_THROWS_WITH_AS(lanes(17, 32, 6, 32, 6), doctest::Contains("lanes = 17; expected 0"), std::invalid_argument);
    CHECK_THROWS_AS(lanes(-1, 32, 6, 32, 6), std::invalid_argument);
}

namespace {

/// Every mask of `got` equals `ref`'s, and its float planes are empty (what
/// OpenCLBackend::Outputs::masks promises).
bool masks_alone_equal(const Result& ref, const Result& got, std::string& report)
{
    bool ok = compare_result_plane(ref.colour_mask, got.colour_mask, "colour_mask", report);
    ok &= compare_result_plane(ref.depth_mask, got.depth_mask, "depth_mask", report);
    ok &= compare_result_plane(ref.fused_mask, got.fused_mask, "fused_mask", report);
    ok &= compare_result_plane(ref.registered_depth_mask, got.registered_depth_mask, "registered_depth_mask", report);
    for (const Plane<float>* p : {&got.colour_margin, &got.colour_chroma, &got.colour_hue, &got.depth_margin,
                                  &got.registered_depth_margin, &got.registered_depth_mm})
        if (!p->empty() || p->width != 0) {
            report += "a float plane was downloaded\n";
            ok = false;
        }
    return ok;
}

OpenCLBackend::Options masks_only(int pipeline_depth = 3)
{
    OpenCLBackend::Options o;
    o.outputs = OpenCLBackend::Outputs::masks;
    o.pipeline_depth = pipeline_depth;
    return o;
}

}  // namespace

TEST_CASE("opencl: Outputs::masks brings back the masks alone, with the scalar backend's bytes")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    const int frames = 60;
    auto each_frame = [&](auto& ref, auto& got, auto&& apply, const char* what) {
        for (int n = 0; n < frames; ++n) {
            const Result& r = apply(ref, n);
            const Result& g = apply(got, n);
            std::string report;
            REQUIRE_MESSAGE(masks_alone_equal(r, g, report), what << ", frame " << n << ":\n" << report);
            REQUIRE_MESSAGE(compare_state(ref.state(), got.state(), report), what << ", frame " << n << ":\n" << report);
        }
    };
    SUBCASE("one grid, apply()")
    {
        Scene scene(41, 23);
        Segmenter<P, Reference> ref(41, 23);
        Segmenter<P, OpenCLBackend> got(41, 23, Params{}, masks_only());
        each_frame(ref, got, [&](auto& seg, int n) -> const Result& {
            scene.render(n);
            return seg.apply(scene.colour(), scene.depth16(), schedule_rate(n));
        }, "apply");
    }
    SUBCASE("calibrated, both orders")
    {
        const Calibration c = odd_calibration();
        Scene colour(c.colour.width, c.colour.height);
        Scene depth(c.depth.width, c.depth.height);
        for (RegistrationOrder order : {RegistrationOrder::foreground, RegistrationOrder::raw_depth}) {
            Segmenter<P, Reference> ref(c, Params{}, order);
            Segmenter<P, OpenCLBackend> got(c, Params{}, order, RegistrationOptions{}, masks_only());
            each_frame(ref, got, [&](auto& seg, int n) -> const Result& {
                colour.render(n);
                depth.render(n);
                return seg.apply(colour.colour(), depth.depth16());
            }, order == RegistrationOrder::foreground ? "foreground order" : "raw-depth order");
        }
    }
    SUBCASE("pipelined, two frames in flight")
    {
        Scene scene(41, 23);
        Segmenter<P, Reference> ref(41, 23);
        Segmenter<P, OpenCLBackend> got(41, 23, Params{}, masks_only(2));
        std::vector<Result> expected;
        for (int n = 0; n < frames; ++n) {
            scene.render(n);
            expected.push_back(ref.apply(scene.colour(), scene.depth16()));
            got.submit(scene.colour(), scene.depth16());
            if (got.full() || n + 1 == frames)
                while (got.in_flight() > 0) {
                    const std::size_t k = expected.size() - static_cast<std::size_t>(got.in_flight());
                    std::string report;
                    REQUIRE_MESSAGE(masks_alone_equal(expected[k], got.receive(), report), "frame " << k << ":\n" << report);
                }
        }
        std::string report;
        CHECK_MESSAGE(compare_state(ref.state(), got.state(), report), report);
    }
}

TEST_CASE("opencl: devices are listed and the chosen one is bit-exact")
{
    const auto devices = opencl::list_devices();
    REQUIRE(!devices.empty());
    std::ostringstream listing;
    opencl::print_devices(listing);
    MESSAGE(listing.str());
    OpenCLBackend::Engine<Policy<Mixtures<3>, ColourBgr8, NoDepth>> e(4, 4, 4, 4);
    CHECK(e.bit_exact());
    CHECK(e.build_options().find("-cl-fp32-correctly-rounded-divide-sqrt") != std::string::npos);
    CHECK(opencl::choose_device(devices.front().platform, devices.front().device).id == devices.front().id);
    CHECK_THROWS_WITH_AS(opencl::choose_device(99, 0), doctest::Contains("does not exist"), std::runtime_error);
}

TEST_CASE("opencl: RGBDGMM_OPENCL_DEVICE picks by P:D, index or name, and says what exists")
{
    const auto devices = opencl::list_devices();
    REQUIRE(!devices.empty());
    const char* old = std::getenv("RGBDGMM_OPENCL_DEVICE");
    const std::string saved = old ? old : "";
    const std::string pd = std::to_string(devices.back().platform) + ":" + std::to_string(devices.back().device);
    setenv("RGBDGMM_OPENCL_DEVICE", pd.c_str(), 1);
    CHECK(opencl::choose_device(-1, -1).id == devices.back().id);
    setenv("RGBDGMM_OPENCL_DEVICE", std::to_string(devices.back().index).c_str(), 1);
    CHECK(opencl::choose_device(-1, -1).id == devices.back().id);
    // By part of its name, in any case: the first device (list order) whose
    // "platform / name" holds it, as the README says; an engine made then
    // runs on that device and gives the scalar backend's bytes.
    auto lower = [](std::string t) {
        for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return t;
    };
    auto first_holding = [&](const std::string& part) {
        for (const opencl::DeviceInfo& d : devices)
            if (lower(d.platform_name + " / " + d.name).find(lower(part)) != std::string::npos) return d;
        FAIL("no device's name holds '" << part << "'");
        return devices.front();
    };
    auto upper = [](std::string t) {
        for (char& c : t) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        return t;
    };
    for (const std::string& part : {devices.back().name.substr(0, 6), upper(devices.back().name),
                                    devices.back().platform_name + " / " + devices.back().name}) {
        CAPTURE(part);
        const opencl::DeviceInfo named = first_holding(part);
        setenv("RGBDGMM_OPENCL_DEVICE", part.c_str(), 1);
        const opencl::DeviceInfo chosen = opencl::choose_device(-1, -1);
        CHECK(chosen.id == named.id);
        CHECK(chosen.index == named.index);
        CHECK(lower(chosen.platform_name + " / " + chosen.name).find(lower(part)) != std::string::npos);
        using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
        OpenCLBackend::Engine<P> on_named(16, 7, 16, 7);
        CHECK(on_named.device().id == named.id);
        EngineRunner<P, ScalarBackend> ref(16, 7);
        Result got = make_result<P>(16, 7);
        Scene scene(16, 7);
        scene.render(3);
        const FrameParams fp = derive_frame_params(Params{}, -1.0, 1, false);
        ref.apply(scene.inputs<P>(), fp);
        on_named.process(scene.inputs<P>(), fp, got);
        std::string report;
        CHECK_MESSAGE(compare_result(ref.result(), got, report), report);
        CHECK_MESSAGE(compare_state(ref.state(), on_named.state(), report), report);
    }
    // The full name of the last device picks it (where no earlier device has that name too).
    setenv("RGBDGMM_OPENCL_DEVICE", (devices.back().platform_name + " / " + devices.back().name).c_str(), 1);
    const opencl::DeviceInfo by_full_name = opencl::choose_device(-1, -1);
    CHECK(by_full_name.name == devices.back().name);
    CHECK(by_full_name.platform_name == devices.back().platform_name);
    setenv("RGBDGMM_OPENCL_DEVICE", "no such device anywhere", 1);
    CHECK_THROWS_WITH_AS(opencl::choose_device(-1, -1), doctest::Contains("matches no OpenCL device"), std::runtime_error);
    if (old)
        setenv("RGBDGMM_OPENCL_DEVICE", saved.c_str(), 1);
    else
        unsetenv("RGBDGMM_OPENCL_DEVICE");
}

TEST_CASE("opencl: programs are built once per context and a failed build throws with its log")
{
    using P = Policy<Mixtures<2>, ColourBgr8, Depth16>;
    OpenCLBackend::Engine<P> first(8, 8, 8, 8);
    const int builds = first.context()->builds();
    OpenCLBackend::Engine<P> second(16, 4, 16, 4);
    CHECK(second.context() == first.context());
    CHECK(second.context()->builds() == builds);
    using Bad = Policy<Mixtures<2>, ColourBgr8, Depth16, Broken>;
    CHECK_THROWS_WITH_AS(OpenCLBackend::Engine<Bad>(8, 8, 8, 8), doctest::Contains("build log"), opencl::Error);
}

TEST_CASE("opencl: a user-written fusion rule runs the same on the device")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16, DepthFirst>;
    for_each_case<CheckedBackends>([](auto tag) { CHECK(cross_check_scene<typename decltype(tag)::type, P>(23, 11, 100)); });
}

TEST_CASE("opencl: pipelined frames come back in order, equal to the synchronous path")
{
    using P = Policy<Mixtures<5>, ColourBgr8, Depth16>;
    const int w = 61, h = 37, frames = 300;
    Scene scene(w, h, 99u);
    Segmenter<P, OpenCLBackend> sync(w, h);
    std::vector<Result> expected;
    std::vector<State> expected_state;
    for (int n = 0; n < frames; ++n) {
        scene.render(n);
        expected.push_back(sync.apply(scene.colour(), scene.depth16(), schedule_rate(n)));
    }
    for (int depth : {1, 2, 4}) {
        OpenCLBackend::Options o;
        o.pipeline_depth = depth;
        opencl::PipelinedSegmenter<P> pipe(w, h, Params{}, o);
        CHECK_THROWS_AS(pipe.receive(), std::logic_error);
        int received = 0;
        auto take = [&] {
            const Result& r = pipe.receive();
            std::string report;
            REQUIRE_MESSAGE(compare_result(expected[static_cast<std::size_t>(received)], r, report),
                            "depth " << depth << " frame " << received << ":\n" << report);
            ++received;
        };
        for (int n = 0; n < frames; ++n) {
            scene.render(n);
            if (pipe.full()) {
                CHECK_THROWS_AS(pipe.submit(scene.colour(), scene.depth16()), std::logic_error);
                take();
            }
            pipe.submit(scene.colour(), scene.depth16(), schedule_rate(n));
            if (n == 1) CHECK_THROWS_AS(pipe.apply(scene.colour(), scene.depth16()), std::logic_error);
        }
        while (pipe.in_flight() > 0) take();
        CHECK(received == frames);
        std::string report;
        CHECK_MESSAGE(compare_state(sync.state(), pipe.state(), report), report);
        CHECK(pipe.state().frames_seen == sync.state().frames_seen);
    }
}

TEST_CASE("opencl: a model moved OpenCL -> scalar -> threaded mid-sequence equals one never moved")
{
    using P = Policy<Mixtures<5>, ColourBgr8, DepthMetres32>;
    const int w = 45, h = 29;
    Scene scene(w, h, 5u);
    Segmenter<P, ScalarBackend> stay(w, h);
    Segmenter<P, OpenCLBackend> device(w, h);
    Segmenter<P, ScalarBackend> host(w, h);
    ThreadedBackend::Options t;
    t.threads = 2;
    Segmenter<P, ThreadedBackend> threads(w, h, Params{}, t);
    for (int n = 0; n < 300; ++n) {
        scene.render(n);
        const double lr = schedule_rate(n == 230 ? 0 : n);  // no restart: the move must carry the model
        const Result& want = stay.apply(scene.colour(), scene.depth32(), lr);
        const Result* got = nullptr;
        if (n < 100) {
            got = &device.apply(scene.colour(), scene.depth32(), lr);
        } else if (n < 200) {
            if (n == 100) host.set_state(device.state());
            got = &host.apply(scene.colour(), scene.depth32(), lr);
        } else {
            if (n == 200) threads.set_state(host.state());
            got = &threads.apply(scene.colour(), scene.depth32(), lr);
        }
        std::string report;
        REQUIRE_MESSAGE(compare_result(want, *got, report), "frame " << n << ":\n" << report);
    }
    std::string report;
    CHECK_MESSAGE(compare_state(stay.state(), threads.state(), report), report);
    CHECK(threads.frames_seen() == stay.frames_seen());
    // And back onto the device.
    device.set_state(threads.state());
    scene.render(300);
    std::string r2;
    CHECK_MESSAGE(compare_result(stay.apply(scene.colour(), scene.depth32()), device.apply(scene.colour(), scene.depth32()), r2),
                  r2);
}

TEST_CASE("opencl: several streams on one device, each with its own model, run concurrently")
{
    using A = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    using B = Policy<Mixtures<5>, NoColour, DepthMetres32>;
    bool ok_a = true, ok_b = true;
    std::string report_a, report_b;
    auto run_a = [&] {
        Scene scene(40, 30, 1u);
        opencl::PipelinedSegmenter<A> pipe(40, 30);
        Segmenter<A, ScalarBackend> ref(40, 30);
        std::vector<Result> want;
        std::size_t next = 0;
        for (int n = 0; n < 150; ++n) {
            scene.render(n);
            want.push_back(ref.apply(scene.colour(), scene.depth16()));
            if (pipe.full()) ok_a = ok_a && compare_result(want[next++], pipe.receive(), report_a);
            pipe.submit(scene.colour(), scene.depth16());
        }
        while (pipe.in_flight()) ok_a = ok_a && compare_result(want[next++], pipe.receive(), report_a);
        ok_a = ok_a && compare_state(ref.state(), pipe.state(), report_a);
    };
    auto run_b = [&] {
        Scene scene(33, 17, 2u);
        opencl::PipelinedSegmenter<B> pipe(33, 17);
        Segmenter<B, ScalarBackend> ref(33, 17);
        std::vector<Result> want;
        std::size_t next = 0;
        for (int n = 0; n < 150; ++n) {
            scene.render(n);
            want.push_back(ref.apply(scene.depth32()));
            if (pipe.full()) ok_b = ok_b && compare_result(want[next++], pipe.receive(), report_b);
            pipe.submit(scene.depth32());
        }
        while (pipe.in_flight()) ok_b = ok_b && compare_result(want[next++], pipe.receive(), report_b);
        ok_b = ok_b && compare_state(ref.state(), pipe.state(), report_b);
    };
    std::thread ta(run_a);
    std::thread tb(run_b);
    ta.join();
    tb.join();
    CHECK_MESSAGE(ok_a, report_a);
    CHECK_MESSAGE(ok_b, report_b);
}
#endif
