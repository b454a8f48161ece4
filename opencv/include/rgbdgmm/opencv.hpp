// rgbdgmm/opencv.hpp - the thin cv::Mat adapter. The rest of the library needs
// no OpenCV; this header maps cv::Mat to views and planes to cv::Mat.
#pragma once

#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>

#include <rgbdgmm/frame.hpp>

namespace rgbdgmm {

/// A view of a cv::Mat (no copy): CV_8UC3 -> ColourBgr8 (OpenCV's order),
/// CV_8UC4 -> ColourBgra8, CV_8UC1 -> Gray8, CV_16UC1 -> Depth16, CV_32FC1 ->
/// DepthMetres32. An empty Mat gives an empty view, which apply() rejects
/// with a message; any other type throws here.
inline ImageView view(const cv::Mat& m)
{
    if (m.empty()) return ImageView{};
    if (m.dims != 2) throw std::invalid_argument("rgbdgmm: cv::Mat with " + std::to_string(m.dims) + " dimensions; expected a 2-D image");
    PixelFormat f;
    switch (m.type()) {
    case CV_8UC3: f = ColourBgr8::format; break;
    case CV_8UC4: f = ColourBgra8::format; break;
    case CV_8UC1: f = Gray8::format; break;
    case CV_16UC1: f = Depth16::format; break;
    case CV_32FC1: f = DepthMetres32::format; break;
    default:
        throw std::invalid_argument("rgbdgmm: cv::Mat of type " + cv::typeToString(m.type()) +
                                    "; expected CV_8UC3 (BGR colour), CV_8UC4 (BGRA), CV_8UC1 (grey), CV_16UC1 (depth "
                                    "in mm) or CV_32FC1 (depth in metres)");
    }
    return ImageView{m.data, m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step[0]), f};
}

/// A cv::Mat header over a plane (no copy; valid while the plane lives).
inline cv::Mat to_mat(const Plane<std::uint8_t>& p)
{
    return cv::Mat(p.height, p.width, CV_8UC(p.channels), const_cast<std::uint8_t*>(p.data.data()));
}
inline cv::Mat to_mat(const Plane<std::uint16_t>& p)
{
    return cv::Mat(p.height, p.width, CV_16UC(p.channels), const_cast<std::uint16_t*>(p.data.data()));
}
inline cv::Mat to_mat(const Plane<float>& p)
{
    return cv::Mat(p.height, p.width, CV_32FC(p.channels), const_cast<float*>(p.data.data()));
}

}  // namespace rgbdgmm
