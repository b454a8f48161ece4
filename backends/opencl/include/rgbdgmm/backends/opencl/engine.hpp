// rgbdgmm/backends/opencl/engine.hpp - OpenCLBackend and its Engine:
// work-items running the shared kernel/*.h text (lanes() pixels each in the
// mixture stages, one elsewhere), the model kept in device buffers
// (engine_buffers.hpp).
//
// Program (program.hpp). The kernels (backends/opencl/kernels/rgbdgmm.cl)
// only index and call include/rgbdgmm/kernel/, embedded with it into a
// generated header at build time (cmake/embed_kernels.cmake), so nothing is
// read from disk at run time; the policy reaches them as -D options and its
// fusion rule as kernel text. Each stage is a kernel of its own, as
// stage_list.h lists them; run<Stage> sets its arguments through that list
// (stages.hpp) and enqueues it.
//
// Pipeline (Fig. 4(a) of the paper). Each engine owns three in-order queues
// (upload, compute, download) and `pipeline_depth` slots of pinned input and
// output staging plus device frame buffers. enqueue() packs the frame into a
// free slot's staging and enqueues upload -> colour stage -> depth stage ->
// fusion -> download, linked by events, and returns at once: a kernel waits
// for the uploads it reads, the compute queue orders the kernels, the
// downloads wait for the frame's last kernel.
//
// Registration (engine_contract.hpp: process_registered and
// process_raw_registered) runs the passes of kernel/registration.h as
// kernels of their own (rgbdgmm_reg_params by value, its layout being 19
// four-byte members in both languages), enqueued on the compute queue between
// the depth mixture and fusion (foreground order) or before the mixtures
// (raw-depth order): on a GPU scatter and claim, with atomic minima, after
// zkey/winner are filled with RGBDGMM_REG_NONE; on a CPU device the samples,
// each depth row's reach and the nearest sample per band of colour rows, with
// plain loads and stores (Options::nearest_sample); then resolve. The lookup
// table is uploaded once per engine and Registration. The registered planes
// download with the masks.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rgbdgmm/backends/opencl/context.hpp"
#include "rgbdgmm/backends/opencl/device.hpp"
#include "rgbdgmm/backends/opencl/engine_buffers.hpp"
#include "rgbdgmm/backends/opencl/error.hpp"
#include "rgbdgmm/backends/opencl/handle.hpp"
#include "rgbdgmm/backends/opencl/kernel_args.hpp"
#include "rgbdgmm/backends/opencl/options.hpp"
#include "rgbdgmm/backends/opencl/program.hpp"
#include "rgbdgmm/backends/opencl/stages.hpp"
#include "rgbdgmm/backends/opencl/staging.hpp"
#include "rgbdgmm/frame.hpp"
#include "rgbdgmm/kernel/registration.h"
#include "rgbdgmm/params.hpp"
#include "rgbdgmm/policy.hpp"
#include "rgbdgmm/registration.hpp"
#include "rgbdgmm/state.hpp"

namespace rgbdgmm {

/// Backend tag: OpenCL device (see rgbdgmm/backends/opencl.hpp).
struct OpenCLBackend {
    static constexpr const char* name = "opencl";
    using Outputs = opencl::Outputs;
    using NearestSample = opencl::NearestSample;
    using Options = opencl::Options;

    template <class P>
    class Engine {
    public:
        Engine(int width, int height, int depth_width, int depth_height, const Options& options = {})
            : width_(width), height_(height), plane_(width * height), depth_width_(depth_width),
              depth_height_(depth_height), depth_plane_(depth_width * depth_height), options_(options)
        {
            if (P::augmented && (depth_width != width || depth_height != height))
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: the augmented B,G,R,D mixture needs depth on the "
                                            "colour grid (register raw depth first)");
            if (options.pipeline_depth < 1)
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: pipeline_depth = " +
                                            std::to_string(options.pipeline_depth) + "; expected >= 1");
            if (options.lanes < 0 || options.lanes > 16)
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: lanes = " + std::to_string(options.lanes) +
                                            "; expected 0 (the device's choice) to 16");
            const opencl::DeviceInfo info = opencl::choose_device(options.platform, options.device);
            if (!info.bit_exact && options.require_bit_exact)
                throw std::runtime_error("rgbdgmm: OpenCL device " + info.platform_name + " / " + info.name +
                                         " cannot reproduce the host's float results (CL_DEVICE_SINGLE_FP_CONFIG lacks " +
                                         info.missing +
                                         "); choose another device or set Options::require_bit_exact = false");
            const int wg = options.work_group_size;
            if (wg < 0 || wg > 64 || (wg & (wg - 1)) != 0)
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: work_group_size = " + std::to_string(wg) +
                                            "; expected 0 (the engine's choice) or a power of two from 1 to 64");
            ctx_ = opencl::context_for(info);
            lanes_ = choose_lanes(options.lanes > 0 ? options.lanes : info.gpu ? 1 : info.preferred_float_width);
            if (static_cast<std::size_t>(wg) > info.max_work_group_size)
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: work_group_size = " + std::to_string(wg) +
                                            "; the device takes at most " + std::to_string(info.max_work_group_size));
            work_group_size_ = static_cast<std::size_t>(wg);
            banded_ = options.nearest_sample == NearestSample::banded ||
                      (options.nearest_sample == NearestSample::device_choice && !info.gpu);
            if (wg == 0 && !info.gpu)
                for (work_group_size_ = 64; work_group_size_ > info.max_work_group_size;) work_group_size_ /= 2;
            build();
            allocate();
        }
        ~Engine()
        {
            if (compute_) clFinish(compute_.get());
            if (upload_) clFinish(upload_.get());
            if (download_) clFinish(download_.get());
            for (Slot& s : slots_) s.release();
        }
        static_assert(sizeof(rgbdgmm_reg_params) == 19 * 4 && std::is_trivially_copyable_v<rgbdgmm_reg_params>,
                      "rgbdgmm_reg_params must be 19 four-byte members, as OpenCL C lays it out");
        Engine(const Engine&) = delete;
        Engine& operator=(const Engine&) = delete;

        /// Synchronous: one frame in, its result out (no frame may be in flight).
        void process(const FrameInputs& in, const FrameParams& fp, Result& out)
        {
            if (in_flight() != 0)
                throw std::logic_error("rgbdgmm: OpenCLBackend: process() while pipelined frames are in flight; "
                                       "receive them first");
            if (P::has_depth && (depth_width_ != width_ || depth_height_ != height_))
                throw std::logic_error("rgbdgmm: OpenCLBackend: depth and colour grids differ; call process_registered");
            enqueue(in, fp, Mode::none, nullptr, &out);
            receive(out);
        }

        /// Foreground order (engine_contract.hpp): the mixtures,
        /// the registration passes and fusion on the registered planes, all
        /// on the device; out.registered_* must be allocated (colour grid).
        void process_registered(const FrameInputs& in, const FrameParams& fp, const Registration& reg, Result& out)
        {
            static_assert(P::depth_mixture, "OpenCLBackend::process_registered: the policy has no depth mixture");
            synchronous_only();
            prepare(reg, depth_width_, depth_height_);
            enqueue(in, fp, Mode::foreground, &reg, &out);
            receive(out);
        }
        /// Raw-depth order (engine_contract.hpp): in.depth in the
        /// depth grid is registered on the device, converted to the policy's
        /// depth layout there, and fed to every stage of process().
        void process_raw_registered(const FrameInputs& in, const FrameParams& fp, const Registration& reg, Result& out)
        {
            static_assert(P::has_depth, "OpenCLBackend::process_raw_registered: the policy has no depth stream");
            synchronous_only();
            prepare(reg, reg.depth_width(), reg.depth_height());
            enqueue(in, fp, Mode::raw_depth, &reg, &out);
            receive(out);
        }

        /// Enqueues one frame and returns without waiting. Throws
        /// std::logic_error when pipeline_depth frames are already in flight.
        void submit(const FrameInputs& in, const FrameParams& fp)
        {
            if (P::has_depth && (depth_width_ != width_ || depth_height_ != height_))
                throw std::logic_error("rgbdgmm: OpenCLBackend: submit() takes frames on one grid; registered frames "
                                       "go through process_registered");
            enqueue(in, fp, Mode::none, nullptr);
        }

    private:
        using MixtureBuffers = opencl::detail::MixtureBuffers;
        using Slot = opencl::detail::Slot;
        using RegBuffers = opencl::detail::RegBuffers;
        enum class Mode { none, foreground, raw_depth };

        void synchronous_only() const
        {
            if (in_flight() != 0)
                throw std::logic_error("rgbdgmm: OpenCLBackend: a registered frame while pipelined frames are in "
                                       "flight; receive them first");
        }

        /// Enqueues the frame's uploads, stages and downloads; `direct`: the
        /// synchronous caller's Result, downloaded into without staging.
        void enqueue(const FrameInputs& in, const FrameParams& fp, Mode mode, const Registration* reg,
                     Result* direct = nullptr)
        {
            if (full())
                throw std::logic_error("rgbdgmm: OpenCLBackend: " + std::to_string(slots_.size()) +
                                       " frames in flight; receive() one before submitting more");
            Slot& s = slots_[head_ % slots_.size()];
            upload(in, s);
            s.registered = mode == Mode::foreground;
            s.spatial = fp.spatial_radius > 0;
            s.direct = direct;
            cl_mem depth_in = P::has_depth ? s.depth.device.get() : dummy_.get();
            if constexpr (P::has_depth) {
                if (mode == Mode::raw_depth) depth_in = register_raw_depth(*reg, s);
            }
            if constexpr (P::has_colour) colour_stage(fp, s, depth_in);
            if constexpr (P::depth_mixture) {
                depth_stage(fp, s, depth_in);
                if (mode == Mode::foreground) register_depth_foreground(*reg, s);
            }
            if constexpr (P::counts_frame) count_stage(s);
            if constexpr (P::fuses) fuse_stage(s, depth_in);
            if (s.spatial) spatial_stage(fp, s);
            clFlush(compute_.get());
            download(s);
            ++head_;
        }

        /// Packs the frame into the slot's pinned staging and enqueues its uploads.
        void upload(const FrameInputs& in, Slot& s)
        {
            auto write = [&](opencl::detail::Staged& to, opencl::detail::Event& done) {
                cl_event ev = nullptr;
                opencl::check(clEnqueueWriteBuffer(upload_.get(), to.device.get(), CL_FALSE, 0, to.bytes, to.host, 0,
                                                   nullptr, &ev),
                              "clEnqueueWriteBuffer");
                done.reset(ev);
            };
            if constexpr (P::has_colour) {
                pack(in.colour, static_cast<std::uint8_t*>(s.colour.host), bytes_per_pixel(P::colour_layout::format));
                write(s.colour, s.ev_up_colour);
            }
            if constexpr (P::has_depth) {
                pack(in.depth, static_cast<std::uint8_t*>(s.depth.host), bytes_per_pixel(P::depth_layout::format));
                write(s.depth, s.ev_up_depth);
            }
            clFlush(upload_.get());
        }
        /// Raw-depth order: registers the uploaded depth frame into the colour
        /// grid (same layout) and returns it; every stage then reads it.
        cl_mem register_raw_depth(const Registration& reg, Slot& s)
        {
            nearest_samples(reg, s.depth.device.get(), s.ev_up_depth.get(), false);
            run<opencl::stage::reg_resolve_depth_stage>({reg_.colour_global, &s.ev_compute}, reg.params(), fills(reg),
                                                reg_.zkey.get(), reg_.registered_mm.get(), reg_.registered_depth.get(),
                                                cl_int(reg_.colour_pixels));
            return reg_.registered_depth.get();
        }
        /// A plane group's device buffers in slot s, as arguments (kernel/planes.h).
#define RGBDGMM_SLOT_DEVICE(type, name) s.device(plane::name),
#define RGBDGMM_SLOT_PLANES(group) group(RGBDGMM_SLOT_DEVICE, RGBDGMM_PLANE_TYPE)
        /// Stage 1: the colour (or augmented B,G,R,D) mixture.
        void colour_stage(const FrameParams& fp, Slot& s, cl_mem depth_in)
        {
            run<opencl::stage::colour_stage>({mixture_global(plane_), &s.ev_compute,
                                      {s.ev_up_colour.get(), P::augmented ? s.ev_up_depth.get() : nullptr}},
                                     colour_.weight.get(), colour_.variance.get(), colour_.mean.get(), colour_.modes.get(),
                                     s.colour.device.get(), depth_in, fp.colour, fp.augmented_depth_scale,
                                     RGBDGMM_SLOT_PLANES(RGBDGMM_COLOUR_PLANES) cl_int(plane_));
        }
        /// Stage 2: the depth mixture, on the depth grid.
        void depth_stage(const FrameParams& fp, Slot& s, cl_mem depth_in)
        {
            run<opencl::stage::depth_stage>({mixture_global(depth_plane_), &s.ev_compute, {s.ev_up_depth.get()}},
                                    depth_.weight.get(), depth_.variance.get(), depth_.mean.get(), depth_.modes.get(),
                                    depth_in, fp.depth, RGBDGMM_SLOT_PLANES(RGBDGMM_DEPTH_PLANES) cl_int(depth_plane_));
        }
#undef RGBDGMM_SLOT_PLANES
#undef RGBDGMM_SLOT_DEVICE
        /// Foreground order: the depth foreground into the colour grid (the
        /// depth frame as uploaded, the masks the depth stage wrote).
        void register_depth_foreground(const Registration& reg, Slot& s)
        {
            nearest_samples(reg, s.depth.device.get(), nullptr, true);
            run<opencl::stage::reg_resolve_stage>({reg_.colour_global, &s.ev_compute}, reg.params(), fills(reg), reg_.zkey.get(),
                                          reg_.winner.get(), s.device(plane::depth_mask), s.device(plane::depth_margin),
                                          s.device(plane::registered_depth_mm), s.device(plane::registered_depth_mask),
                                          s.device(plane::registered_depth_margin), cl_int(reg_.colour_pixels));
        }
        /// The frame's two counts for the fusion rule's frame context, from
        /// zero. Rules that do not count keep the zeros clear() left: a share of 0.
        void count_stage(Slot& s)
        {
            const cl_uint zero = 0;
            opencl::check(clEnqueueFillBuffer(compute_.get(), fusion_counts_.get(), &zero, sizeof zero, 0,
                                              2 * static_cast<std::size_t>(streams_) * sizeof zero, 0, nullptr, nullptr),
                          "clEnqueueFillBuffer(fusion counts)");
            const std::size_t items = count_stride_ * static_cast<std::size_t>(streams_);
            run<opencl::stage::fusion_count_stage>({items, &s.ev_compute}, s.device(plane::colour_mask), s.fusion_depth_margin(),
                                           fusion_counts_.get(), cl_int(plane_ / streams_), cl_int(count_stride_),
                                           cl_int(items));
        }
        /// Stage 3: fusion (on the registered planes in the foreground order).
        void fuse_stage(Slot& s, cl_mem depth_in)
        {
            run<opencl::stage::fuse_stage>({round_up(static_cast<std::size_t>(plane_), 64), &s.ev_compute},
                                   s.device(plane::colour_mask), s.device(plane::colour_margin), s.device(plane::colour_chroma),
                                   s.device(plane::colour_hue), s.fusion_depth_mask(), s.fusion_depth_margin(),
                                   fusion_counter_.get(), fusion_output_.get(),
                                   s.spatial ? decided_.get() : s.device(plane::fused_mask),
                                   fusion_counts_.get(), cl_int(plane_ / streams_), cl_int(s.registered ? 1 : 0),
                                   s.registered ? s.device(plane::registered_depth_mm) : dummy_.get(), depth_in, cl_int(plane_));
        }
        /// The spatial stage, from the per-pixel answer (fusion's, or the one
        /// mask) into the slot's fused_mask.
        void spatial_stage(const FrameParams& fp, Slot& s)
        {
            const cl_mem answer = P::fuses ? decided_.get() : s.device(P::has_colour ? plane::colour_mask : plane::depth_mask);
            const int bands = streams_ * spatial_per_stream_;
            run<opencl::stage::spatial_stage>({round_up(static_cast<std::size_t>(bands), 64), &s.ev_compute}, answer,
                                              s.device(plane::fused_mask), spatial_column_.get(), cl_int(width_),
                                              cl_int(height_ / streams_), cl_int(spatial_per_stream_),
                                              cl_int(fp.spatial_radius), cl_int(fp.spatial_keep), cl_int(bands));
        }
        /// Downloads every output of the slot once the frame is computed,
        /// into its staging or straight into s.direct's planes.
        void download(Slot& s)
        {
            cl_event computed = s.ev_compute.get();
            opencl::detail::Event last;
            std::array<std::pair<void*, std::size_t>, plane::count> direct{};
            if (s.direct) direct = Slot::planes_of(*s.direct);
            for (int k = 0; k < plane::count; ++k) {
                opencl::detail::Staged& o = s.out[static_cast<std::size_t>(k)];
                if (o.bytes == 0 || !downloads(s, k)) continue;
                if (s.direct && direct[static_cast<std::size_t>(k)].second != o.bytes)
                    throw std::logic_error(std::string("rgbdgmm: OpenCLBackend: Result::") + plane::name(k) +
                                           " has another size than the engine's");
                cl_event e = nullptr;
                opencl::check(clEnqueueReadBuffer(download_.get(), o.device.get(), CL_FALSE, 0, o.bytes,
                                                  s.direct ? direct[static_cast<std::size_t>(k)].first : o.host, 1,
                                                  &computed, &e),
                              "clEnqueueReadBuffer");
                last.reset(e);
            }
            s.ev_download = std::move(last);
            clFlush(download_.get());
        }

        /// Whether the frame in `s` downloads plane k: the registered planes
        /// only for a registered frame, the float planes only with
        /// Outputs::all, fused_mask where fusion or the spatial stage wrote it
        /// (else receive() copies the one mask).
        bool downloads(const Slot& s, int k) const
        {
            if (!keeps(k, s.registered)) return false;
            if (k == plane::fused_mask) return P::fuses || s.spatial;
            return options_.outputs == Outputs::all || plane::is_mask(k);
        }

        using Launch = opencl::Launch;
        /// Stage's kernel with these arguments, as `how` says (stages.hpp).
        template <class Stage, class... Args>
        void run(const Launch& how, const Args&... args)
        {
            opencl::enqueue_stage<Stage>(compute_.get(), kernels_[Stage::index].get(), how, work_group_size_, args...);
        }
        static cl_int fills(const Registration& reg) { return reg.fills_cracks() ? 1 : 0; }
        /// Passes 1-2 over the depth frame `depth` (after the upload `after`,
        /// if any): zkey, and with_winner the winner, of every colour pixel.
        void nearest_samples(const Registration& reg, cl_mem depth, cl_event after, bool with_winner)
        {
            const int scatter = banded_ ? 0 : 1;
            if (scatter) reset_keys(with_winner);
            const int per_item = banded_ ? RGBDGMM_REG_SAMPLES : 1;
            const cl_int depth_pixels = cl_int(reg_.depth_pixels);
            run<opencl::stage::reg_sample_stage>({round_up((reg_.depth_pixels + per_item - 1) / per_item, 64), nullptr, {after}},
                                         reg.params(), cl_int(per_item), cl_int(scatter), reg_.dir_x.get(),
                                         reg_.dir_y.get(), reg_.dir_z.get(), depth, reg_.mm.get(), reg_.target.get(),
                                         reg_.zbits.get(), reg_.zkey.get(), depth_pixels);
            if (scatter) {
                if (with_winner)
                    run<opencl::stage::reg_claim_stage>({reg_.depth_global}, reg_.target.get(), reg_.zbits.get(),
                                                reg_.zkey.get(), reg_.winner.get(), depth_pixels);
                return;
            }
            run<opencl::stage::reg_row_range_stage>({round_up(static_cast<std::size_t>(reg.depth_height()), 64)},
                                            reg_.target.get(), cl_int(reg.depth_width()), reg_.row_first.get(),
                                            reg_.row_end.get(), cl_int(reg.depth_height()));
            // A band is a large piece of work: one per work-group, so that
            // the device spreads them over all its cores.
            run<opencl::stage::reg_nearest_stage>({static_cast<std::size_t>(reg_.bands), nullptr, {}, 1}, reg.params(),
                                          cl_int(reg_.band_rows), cl_int(with_winner ? 1 : 0), reg_.row_first.get(),
                                          reg_.row_end.get(), reg_.target.get(), reg_.zbits.get(), reg_.zkey.get(),
                                          reg_.winner.get(), cl_int(reg_.bands));
        }
        /// Pass 0 on the compute queue: no sample yet.
        void reset_keys(bool with_winner)
        {
            const cl_uint none = RGBDGMM_REG_NONE;
            const std::size_t bytes = reg_.colour_pixels * sizeof(cl_uint);
            opencl::check(clEnqueueFillBuffer(compute_.get(), reg_.zkey.get(), &none, sizeof none, 0, bytes, 0, nullptr,
                                              nullptr),
                          "clEnqueueFillBuffer(zkey)");
            if (with_winner)
                opencl::check(clEnqueueFillBuffer(compute_.get(), reg_.winner.get(), &none, sizeof none, 0, bytes, 0,
                                                  nullptr, nullptr),
                              "clEnqueueFillBuffer(winner)");
        }
        /// Device buffers for `reg` (built on its first use, kept while the
        /// same Registration comes back), the registered output planes, and
        /// depth upload staging of depth_w x depth_h.
        void prepare(const Registration& reg, int depth_w, int depth_h)
        {
            if (reg.is_identity())
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: an identity registration needs no passes "
                                            "(the Segmenter runs such data unregistered)");
            if (reg.colour_width() != width_ || reg.colour_height() != height_ || reg.depth_width() != depth_w ||
                reg.depth_height() != depth_h)
                throw std::invalid_argument("rgbdgmm: OpenCLBackend: the registration's sizes do not match the engine's");
            if (reg_.owner == &reg) return;
            cl_context c = ctx_->get();
            reg_.create(c, compute_.get(), reg, banded_, bytes_per_pixel(P::depth_layout::format));
            const std::size_t nc = reg.colour_pixels();
            const std::size_t depth_bytes = reg.depth_pixels() * bytes_per_pixel(P::depth_layout::format);
            for (Slot& s : slots_) {
                if (s.depth.bytes != depth_bytes) {
                    s.depth.release();
                    s.depth.create(c, upload_.get(), depth_bytes, true);
                }
                for (int k = 0; k < plane::count; ++k) {
                    opencl::detail::Staged& o = s.out[static_cast<std::size_t>(k)];
                    if (plane::source(k) == PlaneSource::registration && keeps(k, true) && o.bytes == 0)
                        o.create(c, download_.get(), nc * plane::element_bytes[k], false);
                }
            }
            reg_.owner = &reg;
        }

    public:
        /// Waits for the oldest frame in flight and copies its result into out
        /// (planes allocated as Segmenter allocates them).
        void receive(Result& out)
        {
            if (in_flight() == 0) throw std::logic_error("rgbdgmm: OpenCLBackend: receive() with no frame in flight");
            Slot& s = slots_[tail_ % slots_.size()];
            cl_event e = s.ev_download.get();
            opencl::check(clWaitForEvents(1, &e), "clWaitForEvents");
            // A synchronous frame was downloaded into `out` itself.
            for_each_plane(out, [&](int k, PlaneSource, auto& plane) {
                const opencl::detail::Staged& from = s.out[static_cast<std::size_t>(k)];
                if (!keeps(k, s.registered) || (k == plane::fused_mask && !downloads(s, k))) return;
                if (!downloads(s, k))
                    plane = std::decay_t<decltype(plane)>{};  // Outputs::masks: empty, nothing stale (freed once)
                else if (from.bytes && !s.direct)
                    std::memcpy(plane.data.data(), from.host, from.bytes);
            });
            if (!P::fuses && !s.spatial) out.fused_mask.data = P::has_colour ? out.colour_mask.data : out.depth_mask.data;
            s.direct = nullptr;
            s.ev_up_colour.reset();
            s.ev_up_depth.reset();
            s.ev_compute.reset();
            s.ev_download.reset();
            ++tail_;
        }

        int in_flight() const { return static_cast<int>(head_ - tail_); }
        bool full() const { return in_flight() == static_cast<int>(slots_.size()); }
        int pipeline_depth() const { return static_cast<int>(slots_.size()); }

        /// The model after every frame submitted so far (waits for them to be
        /// computed, not received).
        const State& state() const
        {
            opencl::check(clFinish(compute_.get()), "clFinish");
            State& s = host_state_;
            colour_.read(compute_.get(), s.colour);
            depth_.read(compute_.get(), s.depth);
            opencl::detail::read_buffer(compute_.get(), fusion_counter_, s.fusion_counter);
            opencl::detail::read_buffer(compute_.get(), fusion_output_, s.fusion_output);
            return s;
        }
        /// Replaces the model; later frames continue from it.
        void set_state(const State& s)
        {
            opencl::check(clFinish(compute_.get()), "clFinish");
            colour_.write(compute_.get(), s.colour);
            depth_.write(compute_.get(), s.depth);
            opencl::detail::write_buffer(compute_.get(), fusion_counter_, s.fusion_counter);
            opencl::detail::write_buffer(compute_.get(), fusion_output_, s.fusion_output);
        }
        /// Empties the model (ordered after the frames already submitted).
        void clear()
        {
            for (cl_mem m : {colour_.weight.get(), colour_.variance.get(), colour_.mean.get(), colour_.modes.get(),
                             depth_.weight.get(), depth_.variance.get(), depth_.mean.get(), depth_.modes.get(),
                             fusion_counter_.get(), fusion_output_.get(), fusion_counts_.get()}) {
                std::size_t bytes = 0;
                opencl::check(clGetMemObjectInfo(m, CL_MEM_SIZE, sizeof bytes, &bytes, nullptr), "clGetMemObjectInfo");
                const cl_uchar zero = 0;
                opencl::check(clEnqueueFillBuffer(compute_.get(), m, &zero, 1, 0, bytes, 0, nullptr, nullptr),
                              "clEnqueueFillBuffer");
            }
        }

        /// False only on a device accepted with require_bit_exact = false
        /// that lacks what bit-exact results need.
        bool bit_exact() const { return ctx_->info().bit_exact; }
        const opencl::DeviceInfo& device() const { return ctx_->info(); }
        const std::shared_ptr<opencl::Context>& context() const { return ctx_; }
        /// The program's build options (the policy's -D defines, the lane count and the rounding option).
        const std::string& build_options() const { return build_options_; }
        /// Pixels per work-item of the mixture stages (Options::lanes).
        int lanes() const { return lanes_; }
        /// Work-items per work-group of every launch; 0 = the driver's choice
        /// (Options::work_group_size).
        int work_group_size() const { return static_cast<int>(work_group_size_); }
        /// How registration finds the nearest samples here (atomic or banded).
        NearestSample nearest_sample() const { return banded_ ? NearestSample::banded : NearestSample::atomic; }
        /// engine_contract.hpp: the rows as `streams` cameras' frames.
        void set_streams(int streams)
        {
            if (in_flight() != 0)
                throw std::logic_error("rgbdgmm: OpenCLBackend: set_streams() with frames in flight");
            streams_ = streams;
            make_stream_buffers();
            clear();
        }

    private:
        static std::size_t round_up(std::size_t n, std::size_t m) { return opencl::detail::round_up(n, m); }

        /// The largest power of two, at most `wanted` and 16, that divides
        /// both grids' pixel counts, so every work-item's batch is whole.
        int choose_lanes(int wanted) const
        {
            int lanes = 1;
            while (lanes * 2 <= wanted && lanes * 2 <= 16 && plane_ % (lanes * 2) == 0 && depth_plane_ % (lanes * 2) == 0)
                lanes *= 2;
            return lanes;
        }
        /// Work-items of a mixture stage over `pixels`: one per batch, in whole groups of 64.
        std::size_t mixture_global(int pixels) const
        {
            return round_up(static_cast<std::size_t>(pixels / lanes_), 64);
        }

        void build()
        {
            build_options_ = opencl::policy_defines<P>() + " -DRGBDGMM_LANES=" + std::to_string(lanes_);
            cl_device_fp_config fp = 0;
            opencl::check(clGetDeviceInfo(ctx_->device(), CL_DEVICE_SINGLE_FP_CONFIG, sizeof fp, &fp, nullptr),
                          "clGetDeviceInfo");
            if (fp & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) build_options_ += " -cl-fp32-correctly-rounded-divide-sqrt";
            cl_program program = ctx_->program(opencl::program_source<P>(), build_options_);
            // The program holds the stages this policy has (the -D defines);
            // the others stay empty.
            for (int i = 0; i < opencl::stage::count; ++i) {
                cl_int st = CL_SUCCESS;
                opencl::detail::Kernel k(clCreateKernel(program, opencl::stage::kernel_names[i], &st));
                if (st == CL_INVALID_KERNEL_NAME) continue;
                opencl::check(st, opencl::stage::kernel_names[i]);
                kernels_[static_cast<std::size_t>(i)] = std::move(k);
            }
        }

        void allocate()
        {
            using opencl::detail::make_buffer;
            cl_context c = ctx_->get();
            auto queue = [&] {
                cl_int st = CL_SUCCESS;
                opencl::detail::Queue q(clCreateCommandQueue(c, ctx_->device(), 0, &st));
                opencl::check(st, "clCreateCommandQueue");
                return q;
            };
            upload_ = queue();
            compute_ = queue();
            download_ = queue();
            host_state_ = State::for_policy<P>(width_, height_, depth_width_, depth_height_);
            auto mixture = [&](MixtureBuffers& b, const MixtureState& m) {
                b.weight = make_buffer(c, CL_MEM_READ_WRITE, m.weight.size() * sizeof(float));
                b.variance = make_buffer(c, CL_MEM_READ_WRITE, m.variance.size() * sizeof(float));
                b.mean = make_buffer(c, CL_MEM_READ_WRITE, m.mean.size() * sizeof(float));
                b.modes = make_buffer(c, CL_MEM_READ_WRITE, m.modes_used.size());
            };
            mixture(colour_, host_state_.colour);
            mixture(depth_, host_state_.depth);
            fusion_counter_ = make_buffer(c, CL_MEM_READ_WRITE, host_state_.fusion_counter.size());
            fusion_output_ = make_buffer(c, CL_MEM_READ_WRITE, host_state_.fusion_output.size());
            dummy_ = make_buffer(c, CL_MEM_READ_ONLY, 4);
            if constexpr (P::fuses) decided_ = make_buffer(c, CL_MEM_READ_WRITE, static_cast<std::size_t>(plane_));
            make_stream_buffers();
            clear();
            const std::size_t n = static_cast<std::size_t>(plane_);
            const std::size_t nd = static_cast<std::size_t>(depth_plane_);
            slots_.resize(static_cast<std::size_t>(options_.pipeline_depth));
            for (Slot& s : slots_) {
                if constexpr (P::has_colour) s.colour.create(c, upload_.get(), n * bytes_per_pixel(P::colour_layout::format), true);
                if constexpr (P::has_depth) s.depth.create(c, upload_.get(), nd * bytes_per_pixel(P::depth_layout::format), true);
                // Registration's planes come with the Registration (prepare()).
                for (int k = 0; k < plane::count; ++k) {
                    if (!keeps(k, false)) continue;
                    s.out[static_cast<std::size_t>(k)].create(
                        c, download_.get(), (plane::source(k) == PlaneSource::depth ? nd : n) * plane::element_bytes[k], false);
                }
            }
            opencl::check(clFinish(compute_.get()), "clFinish");
        }

        /// What depends on the stream count: the frame context's counts, two
        /// per stream, the counting work-items per stream (about 256 pixels
        /// each, in whole groups of 64), and the spatial stage's bands.
        void make_stream_buffers()
        {
            fusion_counts_ = opencl::detail::make_buffer(ctx_->get(), CL_MEM_READ_WRITE,
                                                         2 * static_cast<std::size_t>(streams_) * sizeof(cl_uint));
            count_stride_ = round_up((static_cast<std::size_t>(plane_ / streams_) + 255) / 256, 64);
            // The spatial stage: bands of 16 rows on a CPU device, rows on a GPU.
            const int stream_rows = height_ / streams_;
            spatial_per_stream_ = ctx_->info().gpu ? stream_rows : (stream_rows + 15) / 16;
            spatial_column_ = opencl::detail::make_buffer(
                ctx_->get(), CL_MEM_READ_WRITE,
                static_cast<std::size_t>(streams_) * spatial_per_stream_ * width_ * sizeof(cl_ushort));
        }
        /// Whether the engine keeps plane k (device buffers, downloads) for a
        /// frame registered or not: every plane of the policy's results
        /// (has_plane), fused_mask too where it is the spatial stage's output.
        static constexpr bool keeps(int k, bool registered) { return has_plane<P>(plane::source(k), registered); }

        /// Copies a frame row by row into packed staging (stride = width).
        static void pack(const ImageView& v, std::uint8_t* to, std::size_t bpp)
        {
            const std::size_t row = static_cast<std::size_t>(v.width) * bpp;
            for (int y = 0; y < v.height; ++y) std::memcpy(to + row * static_cast<std::size_t>(y), v.row<std::uint8_t>(y), row);
        }

        int width_, height_, plane_;
        int depth_width_, depth_height_, depth_plane_;  ///< the depth mixture's grid
        Options options_;
        int lanes_ = 1;
        std::shared_ptr<opencl::Context> ctx_;
        std::string build_options_;
        std::array<opencl::detail::Kernel, opencl::stage::count> kernels_;  ///< by stage_list.h's order; empty where absent
        RegBuffers reg_;
        opencl::detail::Queue upload_, compute_, download_;
        MixtureBuffers colour_, depth_;
        opencl::detail::Mem fusion_counter_, fusion_output_, dummy_;
        opencl::detail::Mem decided_;         ///< a fusion's per-pixel answer, the spatial stage's input
        opencl::detail::Mem spatial_column_;  ///< the spatial stage's column counts, one row per band
        int spatial_per_stream_ = 1;          ///< the spatial stage's bands per stream
        int streams_ = 1;
        opencl::detail::Mem fusion_counts_;  ///< the frame context's two counts per stream (rgbdgmm_fusion_count_stage)
        std::size_t count_stride_ = 64;      ///< counting work-items per stream
        std::size_t work_group_size_ = 0;    ///< every launch's local size; 0 = the driver's
        bool banded_ = false;                ///< NearestSample::banded, as chosen for the device
        std::vector<Slot> slots_;
        std::uint64_t head_ = 0;
        std::uint64_t tail_ = 0;
        mutable State host_state_;
    };
};

}  // namespace rgbdgmm
