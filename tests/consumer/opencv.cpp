// The installed rgbdgmm::opencv target: its headers (the cv::Mat adapter and
// the dataset readers) are found and OpenCV is linked. Exits non-zero unless
// the object that appears in the last frame is found, and only it, and the
// readers refuse a missing path.
#include <rgbdgmm/io/sequence.hpp>
#include <rgbdgmm/opencv.hpp>
#include <rgbdgmm/rgbdgmm.hpp>

#include <cstdio>
#include <stdexcept>

int main()
{
    using P = rgbdgmm::Policy<rgbdgmm::Mixtures<3>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16>;
    rgbdgmm::Params params;
    params.colour.detectShadows = false;
    rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend> seg(32, 24, params);
    cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar(80, 80, 80));
    cv::Mat mm(24, 32, CV_16UC1, cv::Scalar(2000));
    for (int t = 0; t < 20; ++t) seg.apply(rgbdgmm::view(bgr), rgbdgmm::view(mm));
    bgr(cv::Rect(5, 5, 10, 10)).setTo(cv::Scalar(220, 220, 220));
    mm(cv::Rect(5, 5, 10, 10)).setTo(cv::Scalar(1000));
    const rgbdgmm::Result& r = seg.apply(rgbdgmm::view(bgr), rgbdgmm::view(mm));
    const int found = cv::countNonZero(rgbdgmm::to_mat(r.fused_mask) == 255);
    std::printf("consumer_opencv: %d foreground pixels (expected 100)\n", found);
    bool refused = false;
    try {
        rgbdgmm::io::open_sequence("/nonexistent/rgbdgmm-consumer-sequence");
    } catch (const std::runtime_error&) {
        refused = true;
    }
    if (!refused) std::printf("consumer_opencv: open_sequence accepted a missing path\n");
    return found == 100 && refused ? 0 : 1;
}
