// The README's claim: the colour mixture gives OpenCV's
// cv::BackgroundSubtractorMOG2's masks and background images exactly, after
// every frame, with MOG2's defaults, on
// OpenCV's own sample video (vtest.avi, 795 frames, from Debian's opencv-doc,
// which .ci/setup installs). SKIPs when the clip is absent.
#include "mog2_agreement.hpp"

#include <opencv2/videoio.hpp>

TEST_CASE("identical to cv::BackgroundSubtractorMOG2 on all of vtest.avi, shadows on and off")
{
    const std::string path = mog2::vtest_or_skip();
    if (path.empty()) return;
    for (bool shadows : {true, false}) {
        cv::VideoCapture video(path);
        REQUIRE(video.isOpened());
        const int frames = mog2::require_identical([&](cv::Mat& f) { return video.read(f); }, shadows, 1, "vtest.avi");
        CHECK(frames == 795);
    }
}

// The other colour layouts observe the same pixels: RGB and BGRA frames give
// MOG2's masks on the BGR frame, grey frames MOG2's one-channel masks (the
// background images every 200 frames: background_colour() costs more than a
// frame; test_backends proves the RGB and BGRA models the BGR one's bytes).
TEST_CASE_TEMPLATE("ColourRgb8, ColourBgra8 and Gray8: identical to cv::BackgroundSubtractorMOG2 on vtest.avi", Colour,
                   rgbdgmm::ColourRgb8, rgbdgmm::ColourBgra8, rgbdgmm::Gray8)
{
    const std::string path = mog2::vtest_or_skip();
    if (path.empty()) return;
    cv::VideoCapture video(path);
    REQUIRE(video.isOpened());
    const int frames = mog2::require_identical<Colour>([&](cv::Mat& f) { return video.read(f); }, true, 200, "vtest.avi");
    CHECK(frames == 795);
}
