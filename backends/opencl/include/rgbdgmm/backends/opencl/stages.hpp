// rgbdgmm/backends/opencl/stages.hpp - the host's view of stage_list.h: one
// type per OpenCL entry point, naming its kernel and the host types of its
// parameters in order, and set_stage_args, which refuses at compile time
// arguments that differ from the list; enqueue_stage launches one.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <type_traits>

#include "rgbdgmm/backends/opencl/error.hpp"
#include "rgbdgmm/backends/opencl/handle.hpp"
#include "rgbdgmm/backends/opencl/kernel_args.hpp"
#include "rgbdgmm/backends/opencl/stage_list.h"
#include "rgbdgmm/kernel/params.h"
#include "rgbdgmm/kernel/registration.h"

namespace rgbdgmm {
namespace opencl {
namespace stage {

/// A stage's parameter types, host side.
template <class... T>
struct Params {};

// stage_list.h read on the host: a __global pointer is a cl_mem, a value its
// own type; every kernel's last parameter is `int items`.
#define RGBDGMM_HOST_G(t) cl_mem
#define RGBDGMM_HOST_V(t) t
#define RGBDGMM_HOST_P(type, name) type,
#define RGBDGMM_HOST_INDEX(stage, list) stage##_index,
#define RGBDGMM_HOST_STAGE(stage, list)                                                      \
    struct stage {                                                                           \
        static constexpr const char* kernel = "rgbdgmm_" #stage;                             \
        static constexpr int index = stage##_index;                                         \
        using params = Params<list(RGBDGMM_HOST_P, RGBDGMM_HOST_G, RGBDGMM_HOST_V) cl_int>; \
    };
enum : int { RGBDGMM_STAGES(RGBDGMM_HOST_INDEX) count };
RGBDGMM_STAGES(RGBDGMM_HOST_STAGE)
#undef RGBDGMM_HOST_G
#undef RGBDGMM_HOST_V
#undef RGBDGMM_HOST_P
#undef RGBDGMM_HOST_INDEX
#undef RGBDGMM_HOST_STAGE

/// Every stage's kernel name, in the list's order.
inline constexpr const char* kernel_names[] = {
#define RGBDGMM_HOST_NAME(stage, list) stage::kernel,
    RGBDGMM_STAGES(RGBDGMM_HOST_NAME)
#undef RGBDGMM_HOST_NAME
};
static_assert(sizeof kernel_names / sizeof kernel_names[0] == count, "rgbdgmm: one kernel name per stage");

}  // namespace stage

/// Sets the arguments of Stage's kernel `k`: exactly the types stage_list.h
/// lists for it, in its order, then the item count.
template <class Stage, class... Args>
void set_stage_args(cl_kernel k, const Args&... args)
{
    static_assert(std::is_same_v<stage::Params<Args...>, typename Stage::params>,
                  "rgbdgmm: these kernel arguments differ from stage_list.h's parameters for this stage (in number, "
                  "order or type: a __global pointer is a cl_mem, every stage ends with cl_int items)");
    set_args(k, args...);
}

/// How a stage runs: `global` work-items; the event of its end into `done`
/// (if given); up to two events it waits for (null: none); work-items per
/// group (0: the caller's default).
struct Launch {
    std::size_t global;
    detail::Event* done = nullptr;
    std::array<cl_event, 2> after{};
    std::size_t group = 0;
};

/// Sets the arguments of Stage's kernel `k` (set_stage_args) and enqueues it
/// on `queue` as `how` says; `default_group` 0: the driver's group size.
template <class Stage, class... Args>
void enqueue_stage(cl_command_queue queue, cl_kernel k, const Launch& how, std::size_t default_group, const Args&... args)
{
    set_stage_args<Stage>(k, args...);
    cl_event waits[2];
    cl_uint count = 0;
    for (cl_event e : how.after)
        if (e) waits[count++] = e;
    cl_event ev = nullptr;
    const std::size_t group = how.group != 0 ? how.group : default_group;
    const std::size_t* local = group > 0 ? &group : nullptr;
    const cl_int st = clEnqueueNDRangeKernel(queue, k, 1, nullptr, &how.global, local, count, count ? waits : nullptr,
                                             how.done ? &ev : nullptr);
    if (st != CL_SUCCESS) check(st, (std::string("clEnqueueNDRangeKernel(") + Stage::kernel + ")").c_str());
    if (how.done) how.done->reset(ev);
}

}  // namespace opencl
}  // namespace rgbdgmm
