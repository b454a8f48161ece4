// rgbdgmm/backends/opencl/options.hpp - OpenCLBackend::Options and the
// enums its fields take. Declared at namespace scope and aliased in the tag
// (engine.hpp): a nested struct with default member initialisers cannot be
// the default argument `= {}` of a constructor inside the same enclosing
// class (clang refuses it).
#pragma once

namespace rgbdgmm::opencl {

/// What a frame brings back from the device into its Result.
enum class Outputs {
    all,    ///< every plane
    /// The masks alone (colour, depth, fused, registered depth mask). The
    /// float planes (margins, colour evidence, registered depth) are
    /// computed and used on the device but not downloaded, and the
    /// Result's are empty: a quarter of the bytes for a colour frame, for
    /// callers that read masks only (as OpenCV's MOG2 returns).
    masks,
};
/// How registration finds each colour pixel's nearest depth sample
/// (kernel/registration.h, passes 1-2). Never changes a result.
enum class NearestSample {
    device_choice,  ///< banded on a CPU device, atomic on a GPU
    atomic,         ///< one work-item per depth sample, atomic minima (scatter + claim)
    /// One work-item per band of colour rows visiting the samples that
    /// land there, with plain loads and stores: a CPU runs locked atomics
    /// slowly, a GPU has too few bands to fill it.
    banded,
};
struct Options {
    int platform = -1;  ///< with device: an explicit choice; -1 = environment / default
    int device = -1;
    /// Refuse a device that cannot round like the host (see rgbdgmm/backends/opencl.hpp).
    bool require_bit_exact = true;
    /// Frames that may be in flight in a pipelined engine (at least 1).
    int pipeline_depth = 3;
    /// Pixels per work-item in the mixture stages, run side by side as
    /// OpenCL vectors (kernel/compat.h): 0 = the device's choice (its
    /// preferred float vector width on a CPU device, where work-items
    /// would otherwise run one pixel at a time; 1 on a GPU), else at most
    /// 16. The engine takes the largest power of two not above it that
    /// divides both grids' pixel counts (Engine::lanes()). Never changes
    /// a result.
    int lanes = 0;
    /// What each frame downloads (Outputs). Never changes a mask or the model.
    Outputs outputs = Outputs::all;
    /// Work-items per work-group of every launch: 0 = the engine's choice
    /// (64 on a CPU device, whose runtime may otherwise make a few large
    /// groups that leave cores idle; the driver's on a GPU), else a power
    /// of two from 1 to 64 (every launch's size is a multiple of 64).
    /// Never changes a result.
    int work_group_size = 0;
    NearestSample nearest_sample = NearestSample::device_choice;
};

}  // namespace rgbdgmm::opencl
