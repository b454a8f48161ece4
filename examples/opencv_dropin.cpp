// An OpenCV MOG2 loop where one line swaps in rgbdgmm's drop-in: the same
// masks and background, on any backend built in (here the threaded one).
//
//   build/examples/opencv_dropin [video] [frames]   (default: OpenCV's vtest.avi, 100 frames)
//
// Exits 77 when the video cannot be opened (the tests' code for "skipped").
#include <rgbdgmm/opencv/subtractor.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv)
{
    const std::string path = argc > 1 ? argv[1] : "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
    const int frames = argc > 2 ? std::atoi(argv[2]) : 100;
    cv::VideoCapture video(path);
    if (!video.isOpened()) {
        std::fprintf(stderr, "cannot open %s\n", path.c_str());
        return 77;
    }
    try {
        // Was: cv::Ptr<cv::BackgroundSubtractorMOG2> mog2 = cv::createBackgroundSubtractorMOG2();
        cv::Ptr<cv::BackgroundSubtractorMOG2> mog2 = rgbdgmm::createBackgroundSubtractorMOG2(500, 16, true, "threaded");
        mog2->setVarThreshold(20);
        cv::Mat frame, mask, background;
        long foreground = 0;
        int n = 0;
        for (; n < frames && video.read(frame); ++n) {
            mog2->apply(frame, mask);
            foreground += cv::countNonZero(mask == 255);
        }
        mog2->getBackgroundImage(background);
        cv::imwrite("opencv_dropin_background.png", background);
        std::printf("%d frames, %ld foreground pixels; background in opencv_dropin_background.png\n", n, foreground);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
