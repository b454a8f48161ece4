// The colour mixture against cv::BackgroundSubtractorMOG2 on a second real
// clip, Wallflower's WavingTrees (287 frames; the workplace's shared data
// only): identical masks and background images. SKIPs when absent.
#include "mog2_agreement.hpp"

#include <opencv2/imgcodecs.hpp>

TEST_CASE("identical to cv::BackgroundSubtractorMOG2 on Wallflower WavingTrees, shadows on and off")
{
    const std::string dir = std::string(RGBDGMM_SHARED_DATA) + "/wallflower/WavingTrees/rgb/";
    if (mog2::find_or_skip({dir + "b00000.bmp"}, "the Wallflower WavingTrees clip").empty()) return;
    for (bool shadows : {true, false}) {
        int i = 0;
        const int frames = mog2::require_identical(
            [&](cv::Mat& f) {
                char name[32];
                std::snprintf(name, sizeof name, "b%05d.bmp", i++);
                if (!mog2::exists(dir + name)) return false;  // the clip's end
                f = cv::imread(dir + name, cv::IMREAD_COLOR);
                REQUIRE_MESSAGE(!f.empty(), (dir + name));
                return true;
            },
            shadows, 1, "WavingTrees");
        CHECK(frames == 287);
    }
}
