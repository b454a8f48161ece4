// rgbdgmm/io/video_sequence.hpp - the "video" layout: any file cv::VideoCapture
// opens, colour only.
#pragma once

#include <rgbdgmm/io/decode.hpp>
#include <rgbdgmm/io/frame_sequence.hpp>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rgbdgmm::io {

/// A video file through cv::VideoCapture; frames numbered from 0. Reading in
/// order is cheap; reading backwards reopens the file and skips forward.
class VideoSequence : public Sequence {
public:
    explicit VideoSequence(const fs::path& file) : file_(file)
    {
        path_ = file;
        if (!detail::is_file(file)) detail::fail("video file " + file.string() + " does not exist");
        open();
        double declared = cap_.get(cv::CAP_PROP_FRAME_COUNT);
        int count = 0;
        if (std::isfinite(declared) && declared >= 1.0 && declared < 2147483647.0) {
            count = static_cast<int>(std::lround(declared));
        } else {
            while (cap_.grab()) ++count;
            open();
        }
        if (count == 0) detail::fail("video file " + file.string() + " holds no frames");
        std::vector<int> numbers(static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i) numbers[static_cast<std::size_t>(i)] = i;
        set_numbers(std::move(numbers));
        const FrameData first = read(0);
        size_ = first.colour.size();
        fps_ = cap_.get(cv::CAP_PROP_FPS);
    }

    std::string kind() const override { return "video"; }
    bool has_ground_truth(int) const override { return false; }
    /// Frames per second the file declares (0 if unknown).
    double fps() const { return fps_; }

    FrameData read(int index) override
    {
        check_index(index);
        if (index < next_) open();
        while (next_ < index) {
            if (!cap_.grab()) ended_early();
            ++next_;
        }
        cv::Mat m;
        if (!cap_.read(m) || m.empty()) ended_early();
        ++next_;
        FrameData d;
        d.index = index;
        d.number = index;
        d.colour = detail::to_colour(m, file_);
        if (!size_.empty() && d.colour.size() != size_)
            detail::fail("frame " + std::to_string(index) + " of video " + file_.string() + " is " +
                         detail::size_text(d.colour.size()) + ", but its first frame is " + detail::size_text(size_));
        return d;
    }

private:
    void open()
    {
        cap_.release();
        // FFmpeg first, for the same decoder on every machine that has it; then
        // whatever other backend OpenCV offers.
        bool opened = false;
        if (cv::videoio_registry::hasBackend(cv::CAP_FFMPEG)) opened = cap_.open(file_.string(), cv::CAP_FFMPEG);
        if (!opened) opened = cap_.open(file_.string(), cv::CAP_ANY);
        if (!opened)
            detail::fail("cannot open " + file_.string() + " as a video (cv::VideoCapture refused it)");
        next_ = 0;
    }
    [[noreturn]] void ended_early() const
    {
        detail::fail("video " + file_.string() + " ended after " + std::to_string(next_) + " frames, but declares " +
                     std::to_string(frame_count()));
    }

    fs::path file_;
    cv::VideoCapture cap_;
    int next_ = 0;
    double fps_ = 0.0;
};

inline std::unique_ptr<Sequence> open_video(const fs::path& file)
{
    return std::make_unique<VideoSequence>(file);
}

}  // namespace rgbdgmm::io
