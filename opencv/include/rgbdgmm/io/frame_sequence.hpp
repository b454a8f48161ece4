// rgbdgmm/io/frame_sequence.hpp - Sequence, the one interface every reader of
// test sequences implements (image files: image_sequence.hpp; videos:
// video_sequence.hpp; which one a path is: sequence.hpp), and the frames it
// returns.
//
// Frame numbering: every frame keeps the number its input file carries
// (CDnet starts at 1, SBM-RGBD sequences at 0 or 1, whatever is on disk);
// FrameData::index is its position 0..frame_count()-1. Input numbers must be
// contiguous in the sbm/cdnet layouts (a gap means a missing file). Video
// frames are numbered 0, 1, 2, ...
//
// Pixel formats returned:
//   colour        CV_8UC3, BGR. 8-bit grey or BGRA files are converted; any
//                 other bit depth or channel count is an error.
//   depth         CV_16UC1, millimetres, 0 = no reading; empty when the sequence
//                 has none. 16-bit single-channel files are taken as they are.
//                 8-bit depth (single channel, or three equal channels) is read
//                 as a linear quantisation: mm = value * ReadOptions::
//                 depth_mm_per_8bit_unit (default 16 mm, so 255 -> 4080 mm,
//                 about a Kinect v1's range; 0 stays 0 = no reading).
//                 Anything else (float, 16-bit multi-channel) is an error.
//   ground truth  CV_8UC1 labels (see rgbdgmm/eval/metrics.hpp), empty when the
//                 frame has none; 3- or 4-channel 8-bit files are converted to grey.
//   roi()         CV_8UC1, 255 inside, 0 outside; empty when there is no ROI file.
//
// Errors: std::runtime_error whose message names the path, what was wrong and
// what was expected - missing folder or file, unreadable image, sizes that
// differ between frames or between colour and depth (unless allowed), 8-bit and
// 16-bit depth files mixed in one sequence, depth and
// input counts that differ, wrong bit depth or channel count, a ground-truth
// frame with no input frame, a malformed temporalROI.txt, a folder with ROI.bmp
// or temporalROI.txt but no input/, an image header (PNG, BMP, JPEG) declaring
// a size other than the sequence's or, for a PNG, more than its bytes can hold
// (refused before OpenCV allocates it). open_*() checks the file listing and
// decodes the first frame; read(i) checks frame i as it loads it.
#pragma once

#include <rgbdgmm/eval/metrics.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace rgbdgmm::io {

namespace fs = std::filesystem;

/// One frame as read from disk.
struct FrameData {
    int index = 0;         ///< position in the sequence, 0 .. frame_count() - 1
    int number = 0;        ///< the frame number the input carries (file name / video position)
    cv::Mat colour;        ///< CV_8UC3 BGR
    cv::Mat depth;         ///< CV_16UC1 millimetres, 0 = no reading; empty if none
    cv::Mat ground_truth;  ///< CV_8UC1 labels; empty if this frame has none
};

/// Options shared by the readers.
struct ReadOptions {
    /// Millimetres per unit of an 8-bit depth image.
    double depth_mm_per_8bit_unit = 16.0;
    /// Accept depth images whose size differs from the colour images' (the
    /// depth camera has its own resolution; registration maps between them).
    bool allow_depth_size_mismatch = false;
};

/// A sequence of frames on disk. Not thread-safe (a video reader keeps a position).
class Sequence {
public:
    virtual ~Sequence() = default;

    /// "sbm", "cdnet", "folder" or "video".
    virtual std::string kind() const = 0;
    /// Reads frame `index` (0-based position); throws std::out_of_range or
    /// std::runtime_error (see the header comment).
    virtual FrameData read(int index) = 0;
    virtual bool has_ground_truth(int index) const = 0;

    const fs::path& path() const { return path_; }
    int frame_count() const { return static_cast<int>(numbers_.size()); }
    /// The input's own number of frame `index`.
    int frame_number(int index) const { return numbers_.at(check_index(index)); }
    const std::vector<int>& frame_numbers() const { return numbers_; }
    /// Position of the frame numbered `number`, or -1.
    int index_of(int number) const
    {
        const auto it = std::lower_bound(sorted_numbers_.begin(), sorted_numbers_.end(), std::make_pair(number, -1));
        return it != sorted_numbers_.end() && it->first == number ? it->second : -1;
    }
    bool has_depth() const { return has_depth_; }
    /// Size of the colour frames.
    cv::Size size() const { return size_; }
    /// Size of the depth frames (0x0 when there is no depth).
    cv::Size depth_size() const { return depth_size_; }
    /// CV_8UC1 0/255 spatial ROI, empty when the sequence has none.
    const cv::Mat& roi() const { return roi_; }
    /// Frames to evaluate, from temporalROI.txt; empty when there is no such file.
    const std::optional<eval::TemporalRoi>& temporal_roi() const { return troi_; }
    /// Number of frames that carry ground truth.
    int ground_truth_count() const
    {
        int n = 0;
        for (int i = 0; i < frame_count(); ++i) n += has_ground_truth(i) ? 1 : 0;
        return n;
    }

protected:
    int check_index(int index) const
    {
        if (index < 0 || index >= frame_count())
            throw std::out_of_range("rgbdgmm::io: frame index " + std::to_string(index) + " is outside 0.." +
                                    std::to_string(frame_count() - 1) + " of " + path_.string());
        return index;
    }
    void set_numbers(std::vector<int> numbers)
    {
        numbers_ = std::move(numbers);
        sorted_numbers_.clear();
        for (int i = 0; i < static_cast<int>(numbers_.size()); ++i) sorted_numbers_.emplace_back(numbers_[i], i);
        std::sort(sorted_numbers_.begin(), sorted_numbers_.end());
    }

    fs::path path_;
    std::vector<int> numbers_;
    std::vector<std::pair<int, int>> sorted_numbers_;
    bool has_depth_ = false;
    cv::Size size_;
    cv::Size depth_size_;
    cv::Mat roi_;
    std::optional<eval::TemporalRoi> troi_;
};

}  // namespace rgbdgmm::io
