// --params FILE: rgbdgmm::Params from a cv::FileStorage file (YAML, or JSON/XML
// by extension). Layout, every key optional, names as in params.hpp (OpenCV
// MOG2's setter names):
//
//   %YAML:1.0
//   ---
//   learningRate: -1            # negative = automatic, 0 = no learning, 1 = restart
//   augmentedDepthScale: 0.031875
//   colour:                     # "color" is accepted too
//     history: 500
//     varThreshold: 16
//     varThresholdGen: 9
//     backgroundRatio: 0.9
//     varInit: 15
//     varMin: 4
//     varMax: 75
//     complexityReductionThreshold: 0.05
//     detectShadows: 1          # 0/1 or true/false
//     shadowValue: 127
//     shadowThreshold: 0.5
//     noiseCoefficient: 0
//   depth:                      # same keys; variances in mm^2
//     varInit: 400
//     ...
//
// Unknown keys, keys given twice, values of the wrong type and values
// rgbdgmm::validate rejects are errors naming the key; so are an empty file
// and a path that is not a regular file (a folder, a device).
#pragma once

#include <rgbdgmm/params.hpp>

#include <string>

namespace rgbdgmm_tool {

/// Reads and validates; throws UsageError with a one-line message.
rgbdgmm::Params read_params_file(const std::string& path);

/// The defaults in the file format above (what `rgbdgmm params` prints).
std::string params_yaml(const rgbdgmm::Params& p);

}  // namespace rgbdgmm_tool
