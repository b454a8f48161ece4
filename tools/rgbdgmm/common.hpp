// Small helpers the commands share: progress bar, timing.json, atomic text
// files, mask binarisation.
#pragma once

#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/frame.hpp>
#include <rgbdgmm/io/sequence.hpp>

#include <opencv2/core.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

namespace rgbdgmm_tool {

namespace fs = std::filesystem;

/// A one-line progress bar on stdout, drawn only when stdout is a terminal
/// and `enabled`; finish() clears it.
class Progress {
public:
    Progress(std::string label, int total, bool enabled);
    ~Progress() { finish(); }
    void update(int done);
    void finish();

private:
    std::string label_;
    int total_;
    bool active_;
    int last_percent_ = -1;
};

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// A mask as CDnet wants it: 255 where the byte is foreground (> 127), else 0
/// (the colour mixture's shadow value counts as background).
cv::Mat binary_mask(const rgbdgmm::Plane<std::uint8_t>& mask);

/// Writes `text` to `path` through a temporary file and a rename.
void write_text(const fs::path& path, const std::string& text);

/// Creates `dir` (and parents); throws std::runtime_error naming it.
void make_dir(const fs::path& dir);

std::string json_string(const std::string& s);
std::string json_number(double v);
/// "0.845" or "n/a" for NaN.
std::string fixed3(double v);

/// --ground-truth cdnet|binary|auto: auto takes CDnet's labels when the first
/// ground-truth frame holds only 0, 50, 85, 170 and 255, else binary (> 127).
/// Throws UsageError for another word.
rgbdgmm::eval::GroundTruthRule ground_truth_rule(const std::string& option, rgbdgmm::io::Sequence& seq);

struct Timing {
    std::string backend, modality, fusion;
    int mixtures = 0, width = 0, height = 0, frames = 0;
    int spatial_window = 1, spatial_keep = 0;  ///< the spatial stage as run (window 1: off)
    double seconds = 0.0;
    double fps() const { return seconds > 0.0 ? frames / seconds : 0.0; }
};

/// timing.json: {"backend", "modality", "fusion", "mixtures",
/// "spatial_window", "spatial_keep", "width", "height", "frames", "seconds",
/// "fps"} (seconds: segmentation only).
void write_timing(const fs::path& path, const Timing& t);

}  // namespace rgbdgmm_tool
