// rgbdgmm/backends/threaded.hpp - the CPU backend: a persistent pool of
// worker threads running the host's stage functions (host/rows.hpp) on row
// bands.
//
//   rgbdgmm::Segmenter<P, rgbdgmm::ThreadedBackend> seg(640, 480, params, {/*threads=*/4});
//
// Why its bytes equal the scalar backend's, whatever the thread count: every
// pixel's update reads and writes only that pixel's planes, and the host's
// stage functions take a row range, so how the rows are cut into bands and
// which thread runs a band cannot change a result. tests/test_backends.cpp
// compares it with the scalar backend byte for byte after every frame.
//
// The per-pixel arithmetic exists once, in kernel/mixture.h, written over
// lane vectors: each band's rows run RGBDGMM_LANES pixels side by side in
// SIMD registers (kernel/compat.h); the lane count never changes a byte.
// Bands are whole rows and a row's last, partial batch goes through a padded
// copy (host::update_batch), so no thread touches another band's pixels.
//
// Registration (engine_contract.hpp: process_registered and
// process_raw_registered) runs the passes of kernel/registration.h on bands
// too, each pass joined before the next:
//   foreground order: [colour rows | depth rows | projection of depth rows]
//     -> nearest sample per colour pixel (colour bands) -> resolve + fusion
//     (colour bands);
//   raw-depth order: projection -> nearest -> resolve_depth + layout
//     conversion + every stage of process() (colour bands).
// Each band runs the members of RegistrationPasses (registration.hpp), the
// very loops of the scalar reference, which runs them as one band over all
// rows. The per-sample arithmetic is rgbdgmm_reg_project and the
// resolve/crack fill rgbdgmm_reg_resolve(_depth), the functions the OpenCL
// kernels run. The nearest samples are found per colour band
// (rgbdgmm_reg_nearest_band, as the OpenCL backend does on a CPU device):
// plain loads and stores that leave the bits of the atomic scatter + claim.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "rgbdgmm/depth.hpp"
#include "rgbdgmm/host/rows.hpp"
#include "rgbdgmm/kernel/registration.h"
#include "rgbdgmm/registration.hpp"

namespace rgbdgmm {

namespace threaded {

/// What WorkerPool::run calls for each band: a reference to the caller's
/// callable (a pointer to it and a function that calls it), which lives
/// until run() returns. std::function would copy the callable, onto the heap
/// when its captures outgrow the small buffer: every frame, for the
/// backend's lambdas.
class BandJob {
public:
    template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, BandJob>>>
    BandJob(const F& f) : callable_(&f), call_([](const void* c, int band) { (*static_cast<const F*>(c))(band); })
    {
    }
    void operator()(int band) const { call_(callable_, band); }

private:
    const void* callable_;
    void (*call_)(const void*, int);
};

/// A fixed set of threads that run band jobs; created once, reused for every
/// frame. run() hands out bands [0, bands) to the workers and the calling
/// thread, and returns when every band is done.
///
/// If a worker cannot be started (the system's thread limit), the pool stops
/// and joins the ones already running and throws std::runtime_error saying
/// how many threads were asked for and how many could be started: running
/// with fewer would hide the shortfall from a caller who chose the count.
class WorkerPool {
public:
    /// Starts a thread running its argument; replaceable so that tests can
    /// make the n-th start fail.
    using ThreadStarter = std::function<std::thread(std::function<void()>)>;

    explicit WorkerPool(int threads) : WorkerPool(threads, [](std::function<void()> f) { return std::thread(std::move(f)); })
    {
    }
    WorkerPool(int threads, const ThreadStarter& start) : threads_(threads < 1 ? 1 : threads)
    {
        workers_.reserve(static_cast<std::size_t>(threads_ - 1));
        try {
            for (int i = 1; i < threads_; ++i) workers_.push_back(start([this] { work(); }));
        } catch (const std::exception& e) {
            // Without this the members would be destroyed under the started
            // threads, which wait on wake_ for ever.
            const std::size_t started = workers_.size();
            stop_workers();
            throw std::runtime_error("rgbdgmm: ThreadedBackend: asked for " + std::to_string(threads_) +
                                     " threads (the caller and " + std::to_string(threads_ - 1) +
                                     " workers) but only " + std::to_string(started + 1) +
                                     " could be started: " + e.what() + "; ask for fewer threads");
        }
    }
    ~WorkerPool() { stop_workers(); }
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int threads() const { return threads_; }

    /// Calls job(b) once for every b in [0, bands), spread over the threads.
    /// job must not throw.
    void run(int bands, BandJob job)
    {
        if (bands <= 0) return;
        if (threads_ == 1 || bands == 1) {
            for (int b = 0; b < bands; ++b) job(b);
            return;
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            job_ = &job;
            bands_ = bands;
            next_.store(0);
            busy_ = static_cast<int>(workers_.size());
            ++generation_;
        }
        wake_.notify_all();
        take_bands(job, bands);
        std::unique_lock<std::mutex> lock(mutex_);
        done_.wait(lock, [this] { return busy_ == 0; });
        job_ = nullptr;
    }

private:
    void stop_workers()
    {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : workers_) t.join();
    }
    void take_bands(const BandJob& job, int bands)
    {
        for (int b = next_.fetch_add(1); b < bands; b = next_.fetch_add(1)) job(b);
    }
    void work()
    {
        std::uint64_t seen = 0;
        for (;;) {
            const BandJob* job;
            int bands;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
                if (stop_) return;
                seen = generation_;
                job = job_;
                bands = bands_;
            }
            take_bands(*job, bands);
            {
                std::lock_guard<std::mutex> lock(mutex_);
                if (--busy_ == 0) done_.notify_one();
            }
        }
    }

    int threads_;
    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable done_;
    const BandJob* job_ = nullptr;
    int bands_ = 0;
    int busy_ = 0;
    std::uint64_t generation_ = 0;
    bool stop_ = false;
    std::atomic<int> next_{0};
};

/// ThreadedBackend::Options. Declared outside the tag: a nested struct with
/// default member initialisers cannot be the default argument `= {}` of a
/// constructor inside the same enclosing class (clang refuses it).
struct Options {
    /// Worker threads including the caller; 0 = std::thread::hardware_concurrency().
    int threads = 0;
    /// Bands per thread (handed out dynamically, which evens out uneven rows).
    int bands_per_thread = 4;
};

}  // namespace threaded

// The engine runs the host's stage functions, whose code depends on the lane
// count: like them it is in the lane namespace (kernel/compat.h).
inline namespace RGBDGMM_LANE_ABI {

/// Backend tag: worker threads on row bands, running the host's stage functions.
struct ThreadedBackend {
    static constexpr const char* name = "threaded";
    using Options = threaded::Options;

    template <class P>
    class Engine {
    public:
        Engine(int width, int height, int depth_width, int depth_height, const Options& options = {})
            : state_(State::for_policy<P>(width, height, depth_width, depth_height)), width_(width), height_(height),
              options_(options), pool_(resolve_threads(options.threads))
        {
        }
        /// Every stage, colour and depth on one grid.
        void process(const FrameInputs& in, const FrameParams& fp, Result& out)
        {
            on_bands(height_, [&](int y0, int y1) { host::mixture_rows<P>(state_, in, fp, out, y0, y1); });
            fuse(in, fp, out, host::FusionDepth::own_grid);
        }
        /// Foreground order (engine_contract.hpp): mixtures, the
        /// registration passes, fusion on the registered planes.
        void process_registered(const FrameInputs& in, const FrameParams& fp, const Registration& reg, Result& out)
        {
            static_assert(P::depth_mixture, "ThreadedBackend::process_registered: the policy has no depth mixture");
            prepare(reg);
            const int dh = state_.depth.height;
            const int colour_bands = band_count(height_);
            const int depth_bands = band_count(dh);
            const int project_bands = band_count(reg.depth_height());
            pool_.run(colour_bands + depth_bands + project_bands, [&](int b) {
                if (b < colour_bands) {
                    if constexpr (P::has_colour) host::colour_rows<P>(state_, in, fp, out, cut(height_, colour_bands, b),
                                                                        cut(height_, colour_bands, b + 1));
                } else if (b < colour_bands + depth_bands) {
                    const int k = b - colour_bands;
                    host::depth_rows<P>(state_, in, fp, out, cut(dh, depth_bands, k), cut(dh, depth_bands, k + 1));
                } else {
                    const int k = b - colour_bands - depth_bands;
                    project_rows(reg, in.depth, cut(reg.depth_height(), project_bands, k),
                                 cut(reg.depth_height(), project_bands, k + 1));
                }
            });
            on_bands(reg.colour_height(), [&](int y0, int y1) { passes_.nearest_rows(reg, y0, y1, true); });
            on_bands(reg.colour_height(), [&](int y0, int y1) {
                passes_.resolve_rows(reg, out.depth_mask.data.data(), out.depth_margin.data.data(),
                                     out.registered_depth_mm.data.data(), out.registered_depth_mask.data.data(),
                                     out.registered_depth_margin.data.data(), y0, y1);
            });
            fuse(in, fp, out, host::FusionDepth::registered);
        }
        /// Raw-depth order (engine_contract.hpp): registers
        /// in.depth into the colour grid, then every stage of process().
        void process_raw_registered(const FrameInputs& in, const FrameParams& fp, const Registration& reg, Result& out)
        {
            static_assert(P::has_depth, "ThreadedBackend::process_raw_registered: the policy has no depth stream");
            prepare(reg);
            on_bands(reg.depth_height(), [&](int y0, int y1) { project_rows(reg, in.depth, y0, y1); });
            on_bands(reg.colour_height(), [&](int y0, int y1) { passes_.nearest_rows(reg, y0, y1, false); });
            const FrameInputs registered{in.colour, registered_.view(width_, height_)};
            on_bands(reg.colour_height(), [&](int y0, int y1) {
                passes_.resolve_depth_rows(reg, registered_.mm.data(), y0, y1);
                registered_.convert(y0 * width_, y1 * width_);
                host::mixture_rows<P>(state_, registered, fp, out, y0, y1);
            });
            fuse(registered, fp, out, host::FusionDepth::own_grid);
        }
        const State& state() const { return state_; }
        void set_state(const State& s) { state_ = s; }
        void clear() { state_.clear(); }
        int threads() const { return pool_.threads(); }
        /// engine_contract.hpp: the rows as `streams` cameras' frames.
        void set_streams(int streams)
        {
            streams_ = streams;
            counts_ = std::vector<std::atomic<unsigned>>(2 * static_cast<std::size_t>(streams));
            shares_.assign(static_cast<std::size_t>(streams), 0.0f);
        }

    private:
        /// Fusion on the colour grid's bands, after each stream's counts are
        /// summed over its bands (integers: the sum has no order to keep);
        /// then the spatial stage, once every band's answer is in (a band
        /// reads its neighbours' rows).
        void fuse(const FrameInputs& in, const FrameParams& fp, Result& out, host::FusionDepth from)
        {
            answer_.prepare(out, fp.spatial_radius > 0, streams_ * bands_per_stream());
            if constexpr (P::counts_frame) {
                for (std::atomic<unsigned>& c : counts_) c.store(0);
                const rgbdgmm_fusion_planes planes = host::fusion_planes(state_, out, from);
                on_stream_bands([&](int s, int y0, int y1, int) {
                    const host::FusionCounts c = host::fusion_counts(planes, width_, y0, y1);
                    counts_[2 * static_cast<std::size_t>(s)] += c.colour_only;
                    counts_[2 * static_cast<std::size_t>(s) + 1] += c.readings;
                });
                for (std::size_t s = 0; s < shares_.size(); ++s)
                    shares_[s] = rgbdgmm_fusion_share(counts_[2 * s].load(), counts_[2 * s + 1].load());
            }
            on_stream_bands([&](int s, int y0, int y1, int) {
                host::output_rows<P>(state_, in, out, from, shares_[static_cast<std::size_t>(s)], answer_, y0, y1);
            });
            if (answer_.spatial()) {
                const int rows = height_ / streams_;
                on_stream_bands([&](int s, int y0, int y1, int band) {
                    host::spatial_rows<P>(answer_, out, fp, s * rows, (s + 1) * rows, y0, y1, band);
                });
            }
        }
        /// Bands per stream of on_stream_bands.
        int bands_per_stream() const { return std::max(1, std::min(height_ / streams_, band_count(height_) / streams_)); }
        /// Runs f(stream, y0, y1, band) on bands of the colour grid that each
        /// lie within one stream's rows (band: 0 .. streams * bands_per_stream
        /// - 1), all threads, and joins.
        template <class F>
        void on_stream_bands(const F& f)
        {
            const int rows = height_ / streams_;
            const int per_stream = bands_per_stream();
            pool_.run(streams_ * per_stream, [&](int b) {
                const int s = b / per_stream;
                const int k = b % per_stream;
                f(s, s * rows + cut(rows, per_stream, k), s * rows + cut(rows, per_stream, k + 1), b);
            });
        }
        static int resolve_threads(int requested)
        {
            if (requested < 0) throw std::invalid_argument("rgbdgmm: ThreadedBackend: threads = " + std::to_string(requested) +
                                                           "; expected >= 0 (0 = hardware threads)");
            if (requested > 0) return requested;
            const unsigned hw = std::thread::hardware_concurrency();
            return hw == 0 ? 1 : static_cast<int>(hw);
        }
        int band_count(int rows) const
        {
            return std::max(1, std::min(rows, pool_.threads() * std::max(1, options_.bands_per_thread)));
        }
        /// First row of band b of `bands` over `rows` rows.
        static int cut(int rows, int bands, int b)
        {
            return static_cast<int>(static_cast<std::int64_t>(rows) * b / bands);
        }
        /// Runs f(y0, y1) on the bands of `rows` rows, all threads, and joins.
        template <class F>
        void on_bands(int rows, const F& f)
        {
            const int bands = band_count(rows);
            pool_.run(bands, [&](int b) { f(cut(rows, bands, b), cut(rows, bands, b + 1)); });
        }

        /// Scratch planes for a registration (kept while its sizes stay the same).
        void prepare(const Registration& reg)
        {
            if (reg.is_identity())
                throw std::invalid_argument("rgbdgmm: ThreadedBackend: an identity registration needs no passes "
                                            "(the Segmenter runs such data unregistered)");
            if (reg.colour_width() != width_ || reg.colour_height() != height_)
                throw std::invalid_argument("rgbdgmm: ThreadedBackend: the registration's colour size does not match "
                                            "the engine's");
            passes_.prepare(reg);
            registered_.resize(reg.colour_pixels());
        }
        /// Depth rows [y0, y1) of the frame as millimetres, then pass 1's
        /// projection of those rows.
        void project_rows(const Registration& reg, const ImageView& depth, int y0, int y1)
        {
            float* mm = passes_.depth_mm();
            depth_rows_to_mm<typename P::depth_layout>(depth, y0, y1, mm);
            passes_.project_rows(reg, mm, y0, y1);
        }

        State state_;
        int width_;
        int height_;
        Options options_;
        threaded::WorkerPool pool_;
        int streams_ = 1;
        std::vector<std::atomic<unsigned>> counts_ = std::vector<std::atomic<unsigned>>(2);  ///< per stream: colour only, readings
        std::vector<float> shares_ = std::vector<float>(1, 0.0f);                           ///< per stream: the frame's share
        RegistrationPasses passes_;    // registration scratch
        RegisteredDepth<typename P::depth_layout> registered_;  // raw-depth order: the registered frame
        host::Answer<P> answer_;  // the per-pixel answer, for the spatial stage
    };
};

}  // namespace RGBDGMM_LANE_ABI
}  // namespace rgbdgmm
