// Frames per second of every backend built, per stream combination and frame
// size, on the cross-check scene (bench/frame_ring.hpp), M = 5, default
// parameters; OpenCV's MOG2 on the same frames; a memcpy row for the
// machine's memory bandwidth; and a summary mode that sets our rows beside
// OpenCV's. bench/README.md lists the rows and counters and holds the
// summary's table.
//
// Rows <backend>/<stream>/<W>x<H>, sizes 320x240, 640x480, 1280x720, 1920x1080:
//   colour, depth        one mixture (Colour / Depth of frame_ring.hpp)
//   fused                both mixtures on one grid, the default fusion rule
//   full                 the full pipeline: colour and depth mixtures (M = 5),
//                        depth registered from the Kinect v1 calibration
//                        (scaled to the size) in the foreground order, the
//                        default fusion rule, then the spatial stage
//                        (5x5, the default where colour and depth are fused)
//   full_per_pixel       full with the spatial stage off (its cost: full / this)
//   full_raw_depth       the same in the raw-depth order
//   fused_list1          fused with List 1 (Hysteresis<3>), 640x480 only
// Threaded rows run with 1, 2 and all hardware threads (threaded1, threaded2,
// threaded); OpenCL's apply() rows are opencl_sync, its pipelined
// (submit/receive) rows opencl_pipelined, and opencl_one_lane its apply()
// rows at one pixel per work-item (what the mixture stages' lanes gain),
// opencl_masks its apply() rows downloading the masks alone
// (OpenCLBackend::Outputs::masks, as the summary's OpenCL pairs run).
// Each run learns warmup_frames() frames (60 up to 640x480), then times one
// frame per iteration.
//
// OpenCV rows on the same frames, nmixtures = 5, MOG2's defaults otherwise
// (shadows on, as ours), default threads:
//   opencv_mog2/colour, /colour_no_shadows, /depth, /colour_depth (two instances)
//   opencv_mog2_ocl/colour, /colour_depth: cv::UMat in and out (OpenCL, PoCL
//   here), the mask downloaded each frame as ours are; skipped with a message
//   where cv::ocl::haveOpenCL() is false.
// MOG2 takes 8U or 32F images only: its depth is the 16-bit frame converted to
// CV_32FC1 millimetres each frame (that conversion is timed: a MOG2 user pays it).
//
// Counters (per row):
//   fps                frames per second (wall clock)
//   ns_per_pixel       wall time per frame / pixels: constant across sizes
//                      where cost grows linearly in pixels
//   MB_per_frame       bytes moved per frame, read plus written, an upper
//                      bound from the layout: every plane of the model
//                      (kernel/state.h: weight, variance, mean per mode and
//                      channel, modes in use; fusion counter and output) read
//                      and written once, the input frames read once, every
//                      Result plane written once. All M slots count, used or
//                      not; registration's own scratch and table do not.
//                      MOG2's model has the same planes (weight, variance,
//                      mean per mode, modes in use) and counts alike.
//   GB_per_s           MB_per_frame x fps
//   fraction_of_memcpy GB_per_s / the memcpy bandwidth measured first in the
//                      same process (memcpy_gbps: read plus written, one
//                      thread, buffers larger than the last-level cache)
//
// --summary[=WxH|=all] (default 640x480) runs interleaved pairs instead: each
// iteration one frame of ours and one of OpenCV's counterpart, so a shared
// machine's load falls on both alike, and prints ours fps / OpenCV fps with
// our GB/s and memcpy fraction (per-frame medians).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "frame_ring.hpp"
#include "rgbdgmm/backends/all.hpp"
#ifdef RGBDGMM_BENCH_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/core/ocl.hpp>
#include <opencv2/video/background_segm.hpp>
#endif

namespace {

using namespace rgbdgmm;

using bench::Colour;
using bench::Depth;
using bench::Fused;
using bench::FusedList1;

/// Frames learned before timing: Warmup up to 640x480, fewer above (at
/// least 10), enough for every pixel's modes to fill while a run at
/// 1920x1080 on the scalar backend stays within seconds.
std::uint64_t warmup_frames(double pixels)
{
    const double frames = bench::Warmup * 640.0 * 480.0 / pixels;
    return static_cast<std::uint64_t>(std::clamp(frames, 10.0, static_cast<double>(bench::Warmup)));
}

struct Size {
    int w, h;
    std::string name() const { return std::to_string(w) + "x" + std::to_string(h); }
    double pixels() const { return static_cast<double>(w) * h; }
};
const Size sizes[] = {{320, 240}, {640, 480}, {1280, 720}, {1920, 1080}};

using Clock = std::chrono::steady_clock;
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// ---------------------------------------------------------------------------
// Memory bandwidth: a plain memcpy between two buffers larger than the
// last-level cache, counted as bytes read plus bytes written.

std::size_t memcpy_buffer_bytes()
{
    const long l3 = sysconf(_SC_LEVEL3_CACHE_SIZE);
    const std::size_t llc = l3 > 0 ? static_cast<std::size_t>(l3) : std::size_t{32} << 20;
    return std::max(std::size_t{64} << 20, llc + llc / 16);
}

/// GB/s of one copy, the median of five, after one that faults the pages in.
double measure_memcpy()
{
    const std::size_t n = memcpy_buffer_bytes();
    std::vector<unsigned char> from(n, 1), to(n, 0);
    std::vector<double> t;
    for (int k = 0; k < 6; ++k) {
        const auto t0 = Clock::now();
        std::memcpy(to.data(), from.data(), n);
        benchmark::DoNotOptimize(to.data());
        if (k > 0) t.push_back(seconds(Clock::now() - t0));
    }
    std::nth_element(t.begin(), t.begin() + 2, t.end());
    return 2.0 * static_cast<double>(n) / t[2] / 1e9;
}

/// Measured once, on first use, and reused by every row of the process.
double memcpy_gbps()
{
    static const double gbps = measure_memcpy();
    return gbps;
}

void BM_Memcpy(benchmark::State& st)
{
    const double reference = memcpy_gbps();
    const std::size_t n = memcpy_buffer_bytes();
    std::vector<unsigned char> from(n, 1), to(n, 0);
    std::memcpy(to.data(), from.data(), n);
    const auto t0 = Clock::now();
    for (auto _ : st) {
        std::memcpy(to.data(), from.data(), n);
        benchmark::DoNotOptimize(to.data());
    }
    const double s = seconds(Clock::now() - t0);
    st.counters["MB_per_copy"] = 2.0 * static_cast<double>(n) / 1e6;
    st.counters["GB_per_s"] = 2.0 * static_cast<double>(n) * static_cast<double>(st.iterations()) / s / 1e9;
    st.counters["reference_GB_per_s"] = reference;
}

// ---------------------------------------------------------------------------
// What a row runs, type-erased so that rows and summary pairs share it.

struct FrameRunner {
    virtual ~FrameRunner() = default;
    virtual void frame(std::uint64_t i) = 0;
    /// Bytes read plus written per frame (the counters' model above).
    virtual double bytes_per_frame() const = 0;
};
using RunnerFactory = std::function<std::unique_ptr<FrameRunner>(Size)>;

template <class T>
double plane_bytes(const Plane<T>& p)
{
    return static_cast<double>(p.data.size() * sizeof(T));
}
double model_bytes(const MixtureState& m)
{
    return static_cast<double>((m.weight.size() + m.variance.size() + m.mean.size()) * sizeof(float) + m.modes_used.size());
}

template <class P, class Backend>
class OurRunner : public FrameRunner {
public:
    /// registration: nullptr for one grid, else the order.
    OurRunner(Size s, const RegistrationOrder* registration, const typename Backend::Options& options,
              const Params& params)
        : f_(bench::frames(s.w, s.h)), seg_(make_segmenter(s, registration, options, params))
    {
        const State model = State::for_policy<P>(s.w, s.h, seg_->depth_width(), seg_->depth_height());
        const double state = model_bytes(model.colour) + model_bytes(model.depth) +
                             static_cast<double>(model.fusion_counter.size() + model.fusion_output.size());
        double frames = 0.0;
        if (P::has_colour) frames += s.pixels() * 3;
        if (P::has_depth) frames += static_cast<double>(seg_->depth_width()) * seg_->depth_height() * 2;
        bytes_ = 2.0 * state + frames;
    }
    void frame(std::uint64_t i) override
    {
        if constexpr (P::has_colour && P::has_depth)
            seg_->apply(f_.colour(i), f_.depth(i));
        else if constexpr (P::has_colour)
            seg_->apply(f_.colour(i));
        else
            seg_->apply(f_.depth(i));
        benchmark::DoNotOptimize(seg_->result().fused_mask.data.data());
    }
    /// The Result's planes as the last frame left them (a backend may
    /// bring back fewer: OpenCLBackend::Outputs::masks).
    double bytes_per_frame() const override
    {
        const Result& r = seg_->result();
        return bytes_ + plane_bytes(r.colour_mask) + plane_bytes(r.depth_mask) + plane_bytes(r.fused_mask) +
               plane_bytes(r.colour_margin) + plane_bytes(r.colour_chroma) + plane_bytes(r.colour_hue) +
               plane_bytes(r.depth_margin) + plane_bytes(r.registered_depth_mask) +
               plane_bytes(r.registered_depth_margin) + plane_bytes(r.registered_depth_mm);
    }

protected:
    static std::unique_ptr<Segmenter<P, Backend>> make_segmenter(Size s, const RegistrationOrder* registration,
                                                                 const typename Backend::Options& options,
                                                                 const Params& params)
    {
        if constexpr (P::has_colour && P::has_depth) {
            if (registration)
                return std::make_unique<Segmenter<P, Backend>>(xcheck::kinect_v1_scaled(s.w, s.h), params, *registration,
                                                               RegistrationOptions{}, options);
        }
        return std::make_unique<Segmenter<P, Backend>>(s.w, s.h, params, options);
    }
    const bench::FrameRing& f_;
    std::unique_ptr<Segmenter<P, Backend>> seg_;
    double bytes_ = 0.0;  ///< the model read and written, the frames read
};

/// Frames in flight (Segmenter::submit / receive): one submitted per frame,
/// results taken as the pipeline fills.
template <class P, class Backend>
class PipelinedRunner : public OurRunner<P, Backend> {
public:
    explicit PipelinedRunner(Size s) : OurRunner<P, Backend>(s, nullptr, typename Backend::Options{}, Params{}) {}
    ~PipelinedRunner() override
    {
        while (this->seg_->in_flight()) this->seg_->receive();
    }
    void frame(std::uint64_t i) override
    {
        auto& seg = *this->seg_;
        if (seg.full()) benchmark::DoNotOptimize(seg.receive().fused_mask.data.data());
        if constexpr (P::has_colour && P::has_depth)
            seg.submit(this->f_.colour(i), this->f_.depth(i));
        else if constexpr (P::has_colour)
            seg.submit(this->f_.colour(i));
        else
            seg.submit(this->f_.depth(i));
    }
};

#ifdef RGBDGMM_BENCH_OPENCV
/// MOG2's model, counted as ours: per pixel M weights, variances and means
/// per channel, and the modes in use.
double mog2_bytes(Size s, int channels, int input_bytes_per_pixel)
{
    const double model = s.pixels() * (5.0 * (2 + channels) * sizeof(float) + 1.0);
    return 2.0 * model + s.pixels() * input_bytes_per_pixel + s.pixels();  // + the mask written
}

cv::Ptr<cv::BackgroundSubtractorMOG2> make_mog2(bool shadows)
{
    cv::Ptr<cv::BackgroundSubtractorMOG2> mog = cv::createBackgroundSubtractorMOG2();
    mog->setNMixtures(5);
    mog->setDetectShadows(shadows);
    return mog;
}

/// OpenCV's MOG2 on the host (cv::Mat), colour and/or depth.
class Mog2Runner : public FrameRunner {
public:
    Mog2Runner(Size s, bool colour, bool depth, bool shadows)
        : f_(bench::frames(s.w, s.h)), s_(s), colour_(colour ? make_mog2(shadows) : nullptr),
          depth_(depth ? make_mog2(false) : nullptr)
    {
        bytes_ = (colour ? mog2_bytes(s, 3, 3) : 0.0) + (depth ? mog2_bytes(s, 1, 2 + 4 + 4) : 0.0);
    }
    void frame(std::uint64_t i) override
    {
        if (colour_) {
            const ImageView v = f_.colour(i);
            colour_->apply(cv::Mat(s_.h, s_.w, CV_8UC3, const_cast<void*>(v.data)), colour_mask_);
        }
        if (depth_) {
            const ImageView v = f_.depth(i);
            cv::Mat(s_.h, s_.w, CV_16UC1, const_cast<void*>(v.data)).convertTo(depth_mm_, CV_32F);
            depth_->apply(depth_mm_, depth_mask_);
        }
        benchmark::DoNotOptimize(colour_mask_.data);
        benchmark::DoNotOptimize(depth_mask_.data);
    }
    double bytes_per_frame() const override { return bytes_; }

private:
    const bench::FrameRing& f_;
    Size s_;
    cv::Ptr<cv::BackgroundSubtractorMOG2> colour_, depth_;
    cv::Mat colour_mask_, depth_mask_, depth_mm_;
    double bytes_ = 0.0;
};

/// OpenCV's MOG2 through OpenCL (cv::UMat): frames uploaded, the depth frame
/// converted to float millimetres on the device, masks downloaded.
class Mog2OclRunner : public FrameRunner {
public:
    Mog2OclRunner(Size s, bool depth)
        : f_(bench::frames(s.w, s.h)), s_(s), colour_(make_mog2(true)), depth_(depth ? make_mog2(false) : nullptr)
    {
        bytes_ = mog2_bytes(s, 3, 3) + (depth ? mog2_bytes(s, 1, 2 + 4 + 4) : 0.0);
    }
    void frame(std::uint64_t i) override
    {
        const ImageView c = f_.colour(i);
        cv::Mat(s_.h, s_.w, CV_8UC3, const_cast<void*>(c.data)).copyTo(colour_in_);
        colour_->apply(colour_in_, colour_mask_);
        if (depth_) {
            const ImageView d = f_.depth(i);
            cv::Mat(s_.h, s_.w, CV_16UC1, const_cast<void*>(d.data)).copyTo(depth_in_);
            depth_in_.convertTo(depth_mm_, CV_32F);
            depth_->apply(depth_mm_, depth_mask_);
            depth_mask_.copyTo(depth_mask_host_);
        }
        colour_mask_.copyTo(colour_mask_host_);
        benchmark::DoNotOptimize(colour_mask_host_.data);
    }
    double bytes_per_frame() const override { return bytes_; }

private:
    const bench::FrameRing& f_;
    Size s_;
    cv::Ptr<cv::BackgroundSubtractorMOG2> colour_, depth_;
    cv::UMat colour_in_, depth_in_, depth_mm_, colour_mask_, depth_mask_;
    cv::Mat colour_mask_host_, depth_mask_host_;
    double bytes_ = 0.0;
};

/// Points OpenCV's OpenCL at the device our OpenCL backend chooses
/// (OPENCV_OPENCL_DEVICE, unless already set): OpenCV's default takes GPUs
/// only, and the comparison needs one device for both.
void point_opencv_at_our_device()
{
    if (std::getenv("OPENCV_OPENCL_DEVICE")) return;
    std::string device = "::";  // OpenCV's syntax: any platform, any type, any device
#ifdef RGBDGMM_HAVE_BACKEND_OPENCL
    try {
        const opencl::DeviceInfo info = opencl::choose_device(-1, -1);
        device = info.platform_name + "::" + info.name;
    } catch (const std::exception&) {
        // No device for ours: OpenCV looks for one of its own.
    }
#endif
    setenv("OPENCV_OPENCL_DEVICE", device.c_str(), 0);
}

/// Where OpenCV has no OpenCL device, the reason; else empty.
std::string opencv_ocl_missing()
{
    if (!cv::ocl::haveOpenCL()) return "OpenCV finds no OpenCL runtime (cv::ocl::haveOpenCL() is false)";
    cv::ocl::setUseOpenCL(true);
    if (!cv::ocl::useOpenCL())
    {
        const char* device = std::getenv("OPENCV_OPENCL_DEVICE");
        return std::string("OpenCV cannot use OpenCL on OPENCV_OPENCL_DEVICE=") + (device ? device : "(unset)") +
               " (cv::ocl::useOpenCL() is false)";
    }
    return "";
}
#endif

// ---------------------------------------------------------------------------
// Rows and summary pairs.

void set_counters(benchmark::State& st, Size s, const FrameRunner& r, double seconds_per_frame)
{
    const double fps = seconds_per_frame > 0.0 ? 1.0 / seconds_per_frame : 0.0;
    const double gbps = r.bytes_per_frame() * fps / 1e9;
    st.counters["fps"] = fps;
    st.counters["ns_per_pixel"] = seconds_per_frame * 1e9 / s.pixels();
    st.counters["MB_per_frame"] = r.bytes_per_frame() / 1e6;
    st.counters["GB_per_s"] = gbps;
    st.counters["fraction_of_memcpy"] = gbps / memcpy_gbps();
}

/// One row: warmup_frames() learned, then one frame per iteration.
void BM_Row(benchmark::State& st, Size s, const RunnerFactory& make)
{
    memcpy_gbps();
    std::unique_ptr<FrameRunner> r;
    try {
        r = make(s);
    } catch (const std::exception& e) {
        st.SkipWithError(e.what());
        return;
    }
    std::uint64_t i = 0;
    for (; i < warmup_frames(s.pixels()); ++i) r->frame(i);
    const auto t0 = Clock::now();
    for (auto _ : st) r->frame(i++);
    const double elapsed = seconds(Clock::now() - t0);
    set_counters(st, s, *r, st.iterations() ? elapsed / static_cast<double>(st.iterations()) : 0.0);
}

double median(std::vector<double> v)
{
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

/// A summary pair: each iteration one frame of ours, then one of theirs.
/// Counters: ours_fps, theirs_fps (from per-frame medians), ratio = ours /
/// theirs, and ours' GB_per_s and fraction_of_memcpy.
void BM_Pair(benchmark::State& st, Size s, const RunnerFactory& ours, const RunnerFactory& theirs)
{
    memcpy_gbps();
    std::unique_ptr<FrameRunner> a, b;
    try {
        a = ours(s);
        b = theirs(s);
    } catch (const std::exception& e) {
        st.SkipWithError(e.what());
        return;
    }
    std::uint64_t i = 0;
    for (; i < warmup_frames(s.pixels()); ++i) {
        a->frame(i);
        b->frame(i);
    }
    std::vector<double> ta, tb;
    for (auto _ : st) {
        const auto t0 = Clock::now();
        a->frame(i);
        const auto t1 = Clock::now();
        b->frame(i);
        const auto t2 = Clock::now();
        ta.push_back(seconds(t1 - t0));
        tb.push_back(seconds(t2 - t1));
        ++i;
    }
    const double sa = median(ta), sb = median(tb);
    set_counters(st, s, *a, sa);
    st.counters["theirs_fps"] = sb > 0.0 ? 1.0 / sb : 0.0;
    st.counters["ratio"] = sa > 0.0 ? sb / sa : 0.0;
}

benchmark::internal::Benchmark* add_row(const std::string& name, Size s, RunnerFactory make)
{
    return benchmark::RegisterBenchmark((name + "/" + s.name()).c_str(),
                                        [s, make](benchmark::State& st) { BM_Row(st, s, make); })
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
}

const RegistrationOrder foreground = RegistrationOrder::foreground;
const RegistrationOrder raw_depth = RegistrationOrder::raw_depth;

/// The default parameters (the spatial stage on where a policy fuses).
template <class P, class Backend>
RunnerFactory ours(const typename Backend::Options& options, const RegistrationOrder* registration = nullptr,
                   const Params& params = Params{})
{
    return [options, registration, params](Size s) -> std::unique_ptr<FrameRunner> {
        return std::make_unique<OurRunner<P, Backend>>(s, registration, options, params);
    };
}

/// The defaults with the spatial stage off: each pixel's answer alone.
Params per_pixel()
{
    Params p;
    p.spatialWindow = 1;
    return p;
}

/// The cost of registration against that of the depth mixture, on one
/// backend at 640x480: each iteration runs one frame through a depth-only
/// segmenter, a fused one (one grid) and a fused one registering with the
/// Kinect calibration in the given order, interleaved so that the load of a
/// shared machine falls on all three alike. Counters (medians over
/// iterations, ms): depth_ms, fused_ms, registered_ms, registration_ms =
/// registered - fused, and ratio = registration_ms / depth_ms.
template <class Backend>
void BM_RegistrationCost(benchmark::State& st, RegistrationOrder order, typename Backend::Options options)
{
    const Size s{bench::W, bench::H};
    OurRunner<Depth, Backend> depth(s, nullptr, options, per_pixel());
    OurRunner<Fused, Backend> fused(s, nullptr, options, per_pixel());
    OurRunner<Fused, Backend> registered(s, &order, options, per_pixel());
    std::uint64_t i = 0;
    for (; i < warmup_frames(s.pixels()); ++i) {
        depth.frame(i);
        fused.frame(i);
        registered.frame(i);
    }
    std::vector<double> t_depth, t_fused, t_registered;
    auto timed = [&i](std::vector<double>& into, FrameRunner& r) {
        const auto t0 = Clock::now();
        r.frame(i);
        into.push_back(seconds(Clock::now() - t0) * 1e3);
    };
    for (auto _ : st) {
        timed(t_depth, depth);
        timed(t_fused, fused);
        timed(t_registered, registered);
        ++i;
    }
    const double d = median(t_depth), fu = median(t_fused), r = median(t_registered);
    st.counters["depth_ms"] = d;
    st.counters["fused_ms"] = fu;
    st.counters["registered_ms"] = r;
    st.counters["registration_ms"] = r - fu;
    st.counters["ratio"] = d > 0.0 ? (r - fu) / d : 0.0;
}

/// The host reference passes alone (Registration::run, one thread), on the
/// depth mixture's output of a warmed-up model, at 640x480.
void BM_HostRegistration(benchmark::State& st, bool foreground_order)
{
    const bench::FrameRing& f = bench::frames();
    const int w = f.width(), h = f.height();
    Registration reg(kinect_v1_calibration());
    Segmenter<Depth, ScalarBackend> seg(w, h);
    for (std::uint64_t i = 0; i < warmup_frames(static_cast<double>(w) * h); ++i) seg.apply(f.depth(i));
    std::vector<float> mm(static_cast<std::size_t>(w) * h), out_mm(mm.size()), out_margin(mm.size());
    std::vector<std::uint8_t> out_label(mm.size());
    std::uint64_t i = 0;
    for (auto _ : st) {
        depth_to_mm<Depth16>(f.depth(i++), mm.data());
        if (foreground_order)
            reg.run(mm.data(), seg.result().depth_mask.data.data(), seg.result().depth_margin.data.data(), out_mm.data(),
                    out_label.data(), out_margin.data());
        else
            reg.register_depth(mm.data(), out_mm.data());
        benchmark::DoNotOptimize(out_mm.data());
    }
    st.SetItemsProcessed(st.iterations());
}

/// Every row of one backend configuration named `name`.
template <class Backend>
void register_backend(const std::string& name, const typename Backend::Options& options)
{
    for (const Size& s : sizes) {
        add_row(name + "/colour", s, ours<Colour, Backend>(options));
        add_row(name + "/depth", s, ours<Depth, Backend>(options));
        add_row(name + "/fused", s, ours<Fused, Backend>(options));
        add_row(name + "/full", s, ours<Fused, Backend>(options, &foreground));
        add_row(name + "/full_per_pixel", s, ours<Fused, Backend>(options, &foreground, per_pixel()));
        add_row(name + "/full_raw_depth", s, ours<Fused, Backend>(options, &raw_depth));
    }
    add_row(name + "/fused_list1", Size{bench::W, bench::H}, ours<FusedList1, Backend>(options));
    benchmark::RegisterBenchmark((name + "/registration_cost_foreground").c_str(), BM_RegistrationCost<Backend>,
                                 RegistrationOrder::foreground, options)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((name + "/registration_cost_raw_depth").c_str(), BM_RegistrationCost<Backend>,
                                 RegistrationOrder::raw_depth, options)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
}

/// Backends whose Options take a lane count (OpenCLBackend::Options::lanes).
template <class O, class = void>
struct has_lane_count : std::false_type {};
template <class O>
struct has_lane_count<O, std::void_t<decltype(std::declval<O&>().lanes)>> : std::true_type {};

/// Backends whose Options choose what is downloaded (OpenCLBackend::Options::outputs).
template <class O, class = void>
struct has_output_choice : std::false_type {};
template <class O>
struct has_output_choice<O, std::void_t<decltype(std::declval<O&>().outputs)>> : std::true_type {};

/// Options that bring back the masks alone, where a backend can.
template <class Backend>
typename Backend::Options masks_only()
{
    typename Backend::Options options{};
    if constexpr (has_output_choice<typename Backend::Options>::value) options.outputs = Backend::Outputs::masks;
    return options;
}

/// The configurations benchmarked: every backend built; one, two and all
/// hardware threads where it takes a count; a backend with a pipeline also
/// overlapped (its apply() rows are then <name>_sync); one with a lane count
/// also one pixel per work-item (<name>_one_lane: what the lanes gain); one
/// that can download the masks alone also so (<name>_masks).
/// f(tag, name, options, main): main for the backend's default configuration.
template <class F>
void for_each_configuration(F&& f)
{
    for_each_backend<BuiltBackends>([&](auto tag) {
        using Backend = typename decltype(tag)::type;
        const std::string name = Backend::name;
        constexpr bool pipelined = detail::has_pipeline<typename Backend::template Engine<Colour>>::value;
        if constexpr (has_thread_count<Backend>::value) {
            for (int n : {1, 2, 0}) {
                typename Backend::Options options{};
                options.threads = n;
                f(tag, n > 0 ? name + std::to_string(n) : name, options, n == 0);
            }
        } else {
            f(tag, pipelined ? name + "_sync" : name, typename Backend::Options{}, true);
        }
        if constexpr (has_lane_count<typename Backend::Options>::value) {
            typename Backend::Options options{};
            options.lanes = 1;
            f(tag, name + "_one_lane", options, false);
        }
        if constexpr (has_output_choice<typename Backend::Options>::value) f(tag, name + "_masks", masks_only<Backend>(), false);
    });
}

void register_rows()
{
    benchmark::RegisterBenchmark("memcpy/larger_than_llc", BM_Memcpy)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("host_registration/run", BM_HostRegistration, true)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("host_registration/register_depth", BM_HostRegistration, false)
        ->Unit(benchmark::kMillisecond);
    for_each_configuration([](auto tag, const std::string& name, const auto& options, bool main) {
        using Backend = typename decltype(tag)::type;
        register_backend<Backend>(name, options);
        if (!main) return;
        if constexpr (detail::has_pipeline<typename Backend::template Engine<Colour>>::value) {
            const std::string pipe = std::string(Backend::name) + "_pipelined";
            for (const Size& s : sizes) {
                add_row(pipe + "/colour", s, [](Size z) -> std::unique_ptr<FrameRunner> {
                    return std::make_unique<PipelinedRunner<Colour, Backend>>(z);
                });
                add_row(pipe + "/fused", s, [](Size z) -> std::unique_ptr<FrameRunner> {
                    return std::make_unique<PipelinedRunner<Fused, Backend>>(z);
                });
            }
        }
    });
#ifdef RGBDGMM_BENCH_OPENCV
    for (const Size& s : sizes) {
        add_row("opencv_mog2/colour", s, [](Size z) { return std::make_unique<Mog2Runner>(z, true, false, true); });
        add_row("opencv_mog2/colour_no_shadows", s,
                [](Size z) { return std::make_unique<Mog2Runner>(z, true, false, false); });
        add_row("opencv_mog2/depth", s, [](Size z) { return std::make_unique<Mog2Runner>(z, false, true, false); });
        add_row("opencv_mog2/colour_depth", s, [](Size z) { return std::make_unique<Mog2Runner>(z, true, true, true); });
        for (bool depth : {false, true})
            add_row(depth ? "opencv_mog2_ocl/colour_depth" : "opencv_mog2_ocl/colour", s,
                    [depth](Size z) -> std::unique_ptr<FrameRunner> {
                        const std::string missing = opencv_ocl_missing();
                        if (!missing.empty()) throw std::runtime_error(missing);
                        return std::make_unique<Mog2OclRunner>(z, depth);
                    });
    }
#endif
}

// ---------------------------------------------------------------------------
// Summary mode.

struct PairSpec {
    std::string ours, theirs, target;
};

#ifdef RGBDGMM_BENCH_OPENCV
/// The pairs of the summary, at each size chosen; returns their specs by row name.
std::vector<std::pair<std::string, PairSpec>> register_pairs(const std::vector<Size>& chosen)
{
    std::vector<std::pair<std::string, PairSpec>> specs;
    auto add = [&](Size s, const std::string& key, const PairSpec& spec, RunnerFactory a, RunnerFactory b) {
        const std::string name = "summary/" + key + "/" + s.name();
        benchmark::RegisterBenchmark(name.c_str(), [s, a, b](benchmark::State& st) { BM_Pair(st, s, a, b); })
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
        specs.emplace_back(name, spec);
    };
    auto mog2 = [](bool colour, bool depth) -> RunnerFactory {
        return [colour, depth](Size z) { return std::make_unique<Mog2Runner>(z, colour, depth, true); };
    };
    auto mog2_ocl = [](bool depth) -> RunnerFactory {
        return [depth](Size z) -> std::unique_ptr<FrameRunner> {
            const std::string missing = opencv_ocl_missing();
            if (!missing.empty()) throw std::runtime_error(missing);
            return std::make_unique<Mog2OclRunner>(z, depth);
        };
    };
    for (const Size& s : chosen) {
#ifdef RGBDGMM_HAVE_BACKEND_THREADED
        const ThreadedBackend::Options all_threads{};
        add(s, "threaded_colour_vs_mog2_colour", {"threaded colour", "MOG2 colour", ""},
            ours<Colour, ThreadedBackend>(all_threads), mog2(true, false));
        add(s, "threaded_full_vs_mog2_colour", {"threaded full pipeline", "MOG2 colour", ">= 1.0"},
            ours<Fused, ThreadedBackend>(all_threads, &foreground), mog2(true, false));
        add(s, "threaded_full_vs_mog2_colour_depth", {"threaded full pipeline", "MOG2 colour + depth", ""},
            ours<Fused, ThreadedBackend>(all_threads, &foreground), mog2(true, true));
        // The spatial stage's cost: at most 15 % (issue 23), so >= 1 / 1.15.
        add(s, "threaded_full_vs_full_per_pixel", {"threaded full pipeline", "the same, spatial stage off", ">= 0.87"},
            ours<Fused, ThreadedBackend>(all_threads, &foreground),
            ours<Fused, ThreadedBackend>(all_threads, &foreground, per_pixel()));
#endif
#ifdef RGBDGMM_HAVE_BACKEND_OPENCL
        // Masks alone, as MOG2 gives: each side downloads its masks only.
        const OpenCLBackend::Options masks = masks_only<OpenCLBackend>();
        add(s, "opencl_colour_vs_mog2_ocl_colour", {"OpenCL colour", "MOG2 OpenCL colour", ">= 1.5"},
            ours<Colour, OpenCLBackend>(masks), mog2_ocl(false));
        add(s, "opencl_fused_vs_mog2_ocl_colour_depth", {"OpenCL colour + depth", "MOG2 OpenCL colour + depth", ">= 1.5"},
            ours<Fused, OpenCLBackend>(masks), mog2_ocl(true));
        add(s, "opencl_full_vs_mog2_ocl_colour_depth", {"OpenCL full pipeline", "MOG2 OpenCL colour + depth", ""},
            ours<Fused, OpenCLBackend>(masks, &foreground), mog2_ocl(true));
#endif
    }
    return specs;
}

/// Collects the pairs' results as they come, printing the usual console
/// output too.
class SummaryReporter : public benchmark::ConsoleReporter {
public:
    struct Row {
        std::string name, error;
        benchmark::UserCounters counters;
    };
    void ReportRuns(const std::vector<Run>& runs) override
    {
        for (const Run& r : runs) rows.push_back({r.benchmark_name(), r.error_occurred ? r.error_message : "", r.counters});
        ConsoleReporter::ReportRuns(runs);
    }
    std::vector<Row> rows;
};

void print_summary(const std::vector<std::pair<std::string, PairSpec>>& specs, const SummaryReporter& reporter)
{
    std::printf("\nSummary: ours fps / OpenCV fps, per-frame medians of interleaved frames; memcpy %.2f GB/s "
                "(read + written, one thread)\n\n",
                memcpy_gbps());
    std::printf("| size | ours | OpenCV | ours fps | OpenCV fps | ratio | target | ours ns/px | ours GB/s | of memcpy |\n");
    std::printf("|---|---|---|---:|---:|---:|---|---:|---:|---:|\n");
    for (const auto& [name, spec] : specs) {
        const std::string size = name.substr(name.rfind('/') + 1);
        for (const SummaryReporter::Row& r : reporter.rows) {
            if (r.name != name && r.name != name + "/real_time") continue;
            if (!r.error.empty()) {
                std::printf("| %s | %s | %s | skipped: %s |||||||\n", size.c_str(), spec.ours.c_str(), spec.theirs.c_str(),
                            r.error.c_str());
                continue;
            }
            auto c = [&](const char* k) {
                const auto it = r.counters.find(k);
                return it == r.counters.end() ? 0.0 : it->second.value;
            };
            std::printf("| %s | %s | %s | %.1f | %.1f | %.2f | %s | %.2f | %.2f | %.2f |\n", size.c_str(), spec.ours.c_str(),
                        spec.theirs.c_str(), c("fps"), c("theirs_fps"), c("ratio"), spec.target.c_str(), c("ns_per_pixel"),
                        c("GB_per_s"), c("fraction_of_memcpy"));
        }
    }
}
#endif

/// Removes --summary[=...] from argv; gives the sizes it asks for (none when absent).
std::vector<Size> take_summary_flag(int& argc, char** argv, bool& bad)
{
    std::vector<Size> chosen;
    int out = 1;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--summary") {
            chosen = {Size{bench::W, bench::H}};
        } else if (a.rfind("--summary=", 0) == 0) {
            const std::string v = a.substr(10);
            if (v == "all") {
                chosen.assign(std::begin(sizes), std::end(sizes));
            } else {
                int w = 0, h = 0;
                char tail = 0;
                if (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0) {
                    std::fprintf(stderr, "bench_backends: --summary=%s: expected WxH (e.g. 640x480) or all\n", v.c_str());
                    bad = true;
                }
                chosen = {Size{w, h}};
            }
        } else {
            argv[out++] = argv[k];
        }
    }
    argc = out;
    return chosen;
}

}  // namespace

int main(int argc, char** argv)
{
    bool bad = false;
    const std::vector<Size> summary = take_summary_flag(argc, argv, bad);
    if (bad) return 1;
#ifdef RGBDGMM_BENCH_OPENCV
    point_opencv_at_our_device();
#endif
    if (summary.empty()) {
        register_rows();
        benchmark::Initialize(&argc, argv);
        if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
        benchmark::RunSpecifiedBenchmarks();
        benchmark::Shutdown();
        return 0;
    }
#ifdef RGBDGMM_BENCH_OPENCV
    const auto specs = register_pairs(summary);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    SummaryReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    print_summary(specs, reporter);
    benchmark::Shutdown();
    return 0;
#else
    std::fprintf(stderr, "bench_backends: --summary compares with OpenCV, which this build lacks\n");
    return 1;
#endif
}
