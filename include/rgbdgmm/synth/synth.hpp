// rgbdgmm/synth/synth.hpp - umbrella header of the synthetic RGB-D scene
// generator (no OpenCV): descriptions, presets, the randomised family, and the Kinect v1-like renderer.
#pragma once

#include "rgbdgmm/synth/description.hpp"
#include "rgbdgmm/synth/family.hpp"
#include "rgbdgmm/synth/presets.hpp"
#include "rgbdgmm/synth/scene.hpp"
