// python/src/module.hpp - what each translation unit of the Python module adds.
#pragma once

#include <pybind11/pybind11.h>

namespace rgbdgmm_python {

/// The calibration argument that names rgbdgmm::kinect_v1_calibration().
inline constexpr const char* kinect_v1_name = "kinect-v1";

/// Params, MixtureParams (bindings.cpp): before the subtractors, whose signatures name them.
void bind_params(pybind11::module_& m);
/// backends(), fusion_rules(), the two subtractors and their factories (subtractors.cpp).
void bind_subtractors(pybind11::module_& m);
/// State, save_state, load_state; the scene generator; the CDnet metrics (bindings.cpp).
void bind_state(pybind11::module_& m);
void bind_synth(pybind11::module_& m);
void bind_metrics(pybind11::module_& m);

}  // namespace rgbdgmm_python
