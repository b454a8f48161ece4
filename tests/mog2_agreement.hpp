// The colour mixture against OpenCV's own cv::BackgroundSubtractorMOG2 on a
// real clip, both with MOG2's defaults (shadows on) and with shadows off:
// every mask byte of every frame, and getBackgroundImage() against
// background_colour() (after every frame for the README's claim), must be
// equal. A case whose clip is absent reports
// SKIP (tests/skip.hpp); the program's other cases still run.
#pragma once

#include <doctest/doctest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "rgbdgmm/opencv.hpp"
#include "rgbdgmm/rgbdgmm.hpp"
#include "skip.hpp"

namespace mog2 {

inline bool exists(const std::string& path) { return std::ifstream(path).good(); }

using rgbdgmm_test::find_or_skip;
using rgbdgmm_test::vtest_or_skip;

/// Where the first mismatch of two same-sized images lies, or "" if none.
inline std::string first_difference(const cv::Mat& ours, const cv::Mat& theirs)
{
    if (ours.size() != theirs.size() || ours.type() != theirs.type())
        return "type or size differ: ours " + std::to_string(ours.cols) + "x" + std::to_string(ours.rows) + " type " +
               std::to_string(ours.type()) + ", theirs " + std::to_string(theirs.cols) + "x" +
               std::to_string(theirs.rows) + " type " + std::to_string(theirs.type());
    const std::size_t row_bytes = ours.cols * ours.elemSize();
    for (int y = 0; y < ours.rows; ++y)
        for (std::size_t b = 0; b < row_bytes && std::memcmp(ours.ptr(y), theirs.ptr(y), row_bytes) != 0; ++b)
            if (ours.ptr(y)[b] != theirs.ptr(y)[b])
                return "pixel (" + std::to_string(b / ours.elemSize()) + ", " + std::to_string(y) + ") byte " +
                       std::to_string(b % ours.elemSize()) + ": ours " + std::to_string(ours.ptr(y)[b]) + ", theirs " +
                       std::to_string(theirs.ptr(y)[b]);
    return {};
}

/// What each side is given of a BGR frame for a colour layout: MOG2 the
/// frame itself (grey for Gray8, which MOG2 then models in one channel), the
/// segmenter the same pixels in its layout.
template <class Colour>
void layout_frames(const cv::Mat& bgr, cv::Mat& theirs, cv::Mat& ours)
{
    if constexpr (std::is_same_v<Colour, rgbdgmm::Gray8>) {
        cv::cvtColor(bgr, theirs, cv::COLOR_BGR2GRAY);
        ours = theirs;
    } else {
        theirs = bgr;
        if constexpr (std::is_same_v<Colour, rgbdgmm::ColourRgb8>)
            cv::cvtColor(bgr, ours, cv::COLOR_BGR2RGB);
        else if constexpr (std::is_same_v<Colour, rgbdgmm::ColourBgra8>)
            cv::cvtColor(bgr, ours, cv::COLOR_BGR2BGRA);
        else
            ours = bgr;
    }
}

/// Runs both subtractors over every frame `next` gives (false = no more) and
/// requires equal masks on every frame and equal background images (in
/// place, row by row with memcmp) after every `background_every`-th frame
/// and after the last. OpenCV's side runs on a second thread beside ours
/// (the background images cost more than the frames). Returns the frame
/// count. Colour: the layout the segmenter reads (layout_frames).
template <class Colour = rgbdgmm::ColourBgr8>
int require_identical(const std::function<bool(cv::Mat&)>& next, bool shadows, int background_every, const char* name)
{
    using P = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, Colour, rgbdgmm::NoDepth>;
    cv::Ptr<cv::BackgroundSubtractorMOG2> theirs = cv::createBackgroundSubtractorMOG2();  // MOG2's defaults
    theirs->setDetectShadows(shadows);
    rgbdgmm::Params params;  // the same defaults, by name
    params.colour.detectShadows = shadows;
    std::unique_ptr<rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend>> ours;
    cv::Mat frame, next_frame, their_frame, our_frame, their_mask, their_background;
    rgbdgmm::Plane<std::uint8_t> our_background;
    long foreground = 0, shadow = 0;
    int n = 0;
    bool more = next(frame);
    for (; more; ++n) {
        if (!ours) ours = std::make_unique<rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend>>(frame.cols, frame.rows, params);
        layout_frames<Colour>(frame, their_frame, our_frame);
        more = next(next_frame);  // the last frame's background is always compared
        const bool background = (n + 1) % background_every == 0 || !more;
        std::thread opencv([&] {
            theirs->apply(their_frame, their_mask);
            if (background) theirs->getBackgroundImage(their_background);
        });
        const rgbdgmm::ImageView view = rgbdgmm::ImageView::of<Colour>(our_frame.ptr(), our_frame.cols, our_frame.rows,
                                                                       static_cast<std::ptrdiff_t>(our_frame.step[0]));
        const cv::Mat mask = rgbdgmm::to_mat(ours->apply(view).fused_mask);
        if (background) our_background = ours->background_colour();
        opencv.join();
        const std::string diff = first_difference(mask, their_mask);
        INFO(name << (shadows ? ", shadows on" : ", shadows off") << ", mask of frame " << n << ": " << diff);
        REQUIRE(diff.empty());
        foreground += cv::countNonZero(their_mask == 255);
        shadow += cv::countNonZero(their_mask == 127);
        if (background) {
            const std::string bg_diff = first_difference(rgbdgmm::to_mat(our_background), their_background);
            INFO(name << (shadows ? ", shadows on" : ", shadows off") << ", background after frame " << n << ": " << bg_diff);
            REQUIRE(bg_diff.empty());
        }
        std::swap(frame, next_frame);
    }
    REQUIRE(n > 0);
    std::printf("OpenCV MOG2 on %s, %s, shadows %s: %d frames, masks identical, background images identical %s "
                "(%ld foreground, %ld shadow pixels)\n",
                name, Colour::name, shadows ? "on" : "off", n,
                background_every == 1 ? "after every frame" : ("every " + std::to_string(background_every) + " frames").c_str(),
                foreground, shadow);
    // A clip where nothing moves would agree trivially.
    CHECK(foreground > 0);
    if (shadows) CHECK(shadow > 0);
    return n;
}

}  // namespace mog2
