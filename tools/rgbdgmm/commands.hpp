// The tool's commands; each returns the process exit status and throws
// UsageError / std::exception for main() to report in one line.
#pragma once

namespace rgbdgmm_tool {

int run_demo(int argc, char** argv);
int run_segment(int argc, char** argv);
int run_evaluate(int argc, char** argv);
int run_params(int argc, char** argv);
int run_calibration(int argc, char** argv);

/// Help texts (printed by --help and `rgbdgmm help`).
const char* main_help();
const char* demo_help();
const char* segment_help();
const char* evaluate_help();

}  // namespace rgbdgmm_tool
