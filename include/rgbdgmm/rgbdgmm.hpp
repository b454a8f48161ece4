// rgbdgmm/rgbdgmm.hpp - everything that needs no third-party library beyond
// Eigen: policies, parameters, state, the front end and the scalar backend.
// The OpenCV adapter is <rgbdgmm/opencv.hpp>; other backends have their own
// headers under <rgbdgmm/backends/>.
#pragma once

#include "rgbdgmm/config.hpp"
#include "rgbdgmm/calibration.hpp"
#include "rgbdgmm/depth.hpp"
#include "rgbdgmm/registration.hpp"
#include "rgbdgmm/frame.hpp"
#include "rgbdgmm/params.hpp"
#include "rgbdgmm/policy.hpp"
#include "rgbdgmm/state.hpp"
#include "rgbdgmm/segmenter.hpp"
#include "rgbdgmm/stream_batch.hpp"
#include "rgbdgmm/backends/scalar.hpp"
