// rgbdgmm/backends/opencl.hpp - the OpenCL backend: work-items running the
// shared kernel/*.h text (Options::lanes pixels each in the mixture stages,
// as OpenCL vectors; one elsewhere), the model kept on the device.
//
//   rgbdgmm::Segmenter<P, rgbdgmm::OpenCLBackend> seg(640, 480);   // synchronous
//
//   rgbdgmm::opencl::PipelinedSegmenter<P> pipe(640, 480);          // overlapped: the same
//                                                                    // Segmenter, submit/receive
//   for (each frame) {
//       if (pipe.full()) use(pipe.receive());   // oldest frame's result, in order
//       pipe.submit(colour, depth);
//   }
//   while (pipe.in_flight()) use(pipe.receive());
//
// Bit-exact. The kernel text is embedded at build time (nothing is read
// from disk at run time). The source starts with `#pragma OPENCL FP_CONTRACT OFF`;
// the program is built with -cl-fp32-correctly-rounded-divide-sqrt where the
// device supports it; never with fast/relaxed math. A device whose
// CL_DEVICE_SINGLE_FP_CONFIG lacks round-to-nearest, denormals or correctly
// rounded divide/sqrt is refused (std::runtime_error naming what is missing)
// unless Options::require_bit_exact is false; then Engine::bit_exact() and
// DeviceInfo::bit_exact say false, and its results must not be compared.
//
// Device choice (Options::platform / Options::device, else the environment):
//   RGBDGMM_OPENCL_DEVICE="P:D"   platform P, device D (indices as list_devices() gives)
//   RGBDGMM_OPENCL_DEVICE="N"     the N-th device of list_devices()
//   RGBDGMM_OPENCL_DEVICE="text"  the first device whose "platform / name" contains text
//   default: the first GPU, else the first device.
// opencl::list_devices() (or `rgbdgmm::opencl::print_devices(std::cout)`) lists them.
//
// Pipeline (Fig. 4(a) of the paper). submit() enqueues a frame's upload,
// stages and download and returns at once, so while frame i computes, frame
// i+1 uploads and frame i-1's masks download; receive() waits for the oldest
// frame and hands its result over. At most Options::pipeline_depth frames
// are in flight. Frames run in the order submitted and the model is updated
// by each in turn, so the results are those of the synchronous path (which
// is submit + receive). Registered frames (a calibrated Segmenter) are
// registered on the device too, synchronously; the pipelined path takes
// frames on one grid only. state() / set_state() move the model in
// state.hpp's layout, so it moves between backends unchanged.
//
// Streams. Each engine (each Segmenter / PipelinedSegmenter) has its own
// queues, buffers and kernel objects and only shares the context and the
// compiled program, so several cameras on one device never wait on each
// other's frames. One engine is used by one thread at a time; different
// engines may be made and used from different threads (device discovery,
// the ICD loader's first call, runs one thread at a time).
//
// Tuning, none of which changes a result (Options): lanes (pixels per
// work-item of the mixture stages), work_group_size (64 on a CPU device, the
// driver's on a GPU), outputs (Outputs::masks: the masks alone come back)
// and nearest_sample (registration's nearest-sample passes in bands of
// colour rows on a CPU device, with atomics on a GPU).
//
// The parts, in rgbdgmm/backends/opencl/: error.hpp (opencl::Error, check),
// handle.hpp (owning cl_* handles), device.hpp (DeviceInfo, list_devices,
// choose_device), context.hpp (one context per device, the program cache),
// staging.hpp (pinned staging buffers), kernel_args.hpp (set_args),
// stage_list.h and stages.hpp (the entry points and their parameters, listed
// once for the kernels and the host), engine_buffers.hpp (an engine's model,
// frame slots and registration buffers), engine.hpp (OpenCLBackend); this
// header adds PipelinedSegmenter.
#pragma once

#include "rgbdgmm/backends/opencl/context.hpp"
#include "rgbdgmm/backends/opencl/device.hpp"
#include "rgbdgmm/backends/opencl/engine.hpp"
#include "rgbdgmm/backends/opencl/error.hpp"
#include "rgbdgmm/segmenter.hpp"

namespace rgbdgmm {
namespace opencl {

/// The overlapped front end: Segmenter's submit() / receive() on this
/// backend (segmenter.hpp). Results come back in submission order, each equal
/// to what apply() on any backend gives for that frame; at most
/// pipeline_depth frames are in flight.
template <class P>
using PipelinedSegmenter = Segmenter<P, OpenCLBackend>;

}  // namespace opencl
}  // namespace rgbdgmm
