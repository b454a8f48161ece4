// Pictures drawn with OpenCV alone: per-frame mosaics (colour | depth |
// colour mask | depth mask | fused mask | ground truth) with true/false
// positives and negatives coloured, and an F1-over-time plot like the
// paper's Fig. 7.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rgbdgmm_tool {

/// Mask colours (BGR) where ground truth decides.
inline const cv::Scalar colour_tp(255, 255, 255);
inline const cv::Scalar colour_fp(40, 40, 230);   ///< red: detected, not moving
inline const cv::Scalar colour_fn(235, 160, 0);   ///< blue: moving, missed

/// Depth in millimetres as a colour map (near red, far blue; black = no reading).
cv::Mat colourise_depth(const cv::Mat& depth_mm, int max_mm = 5000);

/// A CV_8UC1 mask as BGR: with ground truth (CDnet labels) true positives
/// white, false positives red, false negatives blue, true negatives black,
/// unevaluated pixels (85, 170, outside the ROI) grey where detected;
/// without, 255 white, shadow (127) grey, 0 black. An empty mask gives a
/// grey "n/a" panel of `size`.
cv::Mat mask_panel(const cv::Mat& mask, const cv::Mat& ground_truth, const cv::Mat& roi, cv::Size size);

/// Ground truth labels as a picture (255 white, 170 grey, 85 dark, 50 dim, 0 black).
cv::Mat ground_truth_panel(const cv::Mat& ground_truth, cv::Size size);

struct MosaicInputs {
    std::string title;       ///< drawn above the panels, e.g. "ordinary  frame 120"
    cv::Mat colour;          ///< CV_8UC3
    cv::Mat depth;           ///< CV_16UC1 mm or empty
    cv::Mat colour_mask;     ///< CV_8UC1 or empty
    cv::Mat depth_mask;
    cv::Mat fused_mask;
    cv::Mat ground_truth;    ///< CV_8UC1 labels or empty
    cv::Mat roi;             ///< CV_8UC1 or empty
    std::string fused_label = "fused mask";
};

/// 3 x 2 labelled panels with a title and a colour legend.
cv::Mat mosaic(const MosaicInputs& in);

struct Series {
    std::string name;
    cv::Scalar colour;
    std::vector<std::pair<int, double>> points;  ///< (frame number, F1); NaN breaks the line
};

/// F1 (0..1) over frame numbers: axes, ticks, grid, legend.
cv::Mat f1_plot(const std::string& title, const std::vector<Series>& series, cv::Size size = {900, 420});

/// Series colours used for rgb, depth, fused, augmented.
cv::Scalar series_colour(int index);

/// PNG through a temporary name and a rename.
void write_png(const std::filesystem::path& path, const cv::Mat& image);

/// An MJPG .avi written under a temporary name and renamed by close().
class MosaicVideo {
public:
    explicit MosaicVideo(std::filesystem::path path, double fps = 15.0) : path_(std::move(path)), fps_(fps) {}
    ~MosaicVideo();
    void write(const cv::Mat& frame);
    /// Finishes the file; throws std::runtime_error when nothing could be written.
    void close();

private:
    std::filesystem::path path_;
    std::filesystem::path tmp_;
    double fps_;
    cv::Size size_;
    cv::VideoWriter writer_;
};

}  // namespace rgbdgmm_tool
