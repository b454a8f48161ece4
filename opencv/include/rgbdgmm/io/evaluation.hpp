// rgbdgmm/io/evaluation.hpp - scoring masks against a sequence's ground truth:
// an eval::SequenceEvaluator set up from the sequence's size and ROIs, and a
// frame's cv::Mat mask added to it.
#pragma once

#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/io/decode.hpp>
#include <rgbdgmm/io/frame_sequence.hpp>

#include <opencv2/core.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rgbdgmm::io {

/// Copies a Sequence's ROI into a width * height byte vector (empty if none),
/// as rgbdgmm::eval::SequenceEvaluator::set_roi takes it.
inline std::vector<std::uint8_t> roi_vector(const Sequence& s)
{
    std::vector<std::uint8_t> out;
    if (s.roi().empty()) return out;
    const cv::Mat roi = s.roi().isContinuous() ? s.roi() : s.roi().clone();
    out.assign(roi.data, roi.data + roi.total());
    return out;
}

/// An evaluator set up with the sequence's size, spatial ROI and temporal ROI.
inline eval::SequenceEvaluator make_evaluator(const Sequence& s, const eval::EvalOptions& options = {})
{
    eval::SequenceEvaluator ev(s.size().width, s.size().height, options);
    ev.set_roi(roi_vector(s));
    if (s.temporal_roi()) ev.set_temporal_roi(*s.temporal_roi());
    return ev;
}

/// Adds a frame's mask (CV_8UC1, the colour frames' size) to `ev`. Returns
/// false, counting nothing, when the frame has no ground truth or lies outside
/// the temporal ROI.
inline bool evaluate_frame(eval::SequenceEvaluator& ev, const FrameData& frame, const cv::Mat& mask)
{
    if (frame.ground_truth.empty()) return false;
    if (mask.type() != CV_8UC1 || mask.cols != ev.width() || mask.rows != ev.height())
        throw std::invalid_argument("rgbdgmm::io::evaluate_frame: mask of frame " + std::to_string(frame.number) +
                                    " is " + detail::type_text(mask) + " " + detail::size_text(mask.size()) +
                                    "; expected 8-bit single-channel " + std::to_string(ev.width()) + "x" +
                                    std::to_string(ev.height()));
    const cv::Mat m = mask.isContinuous() ? mask : mask.clone();
    const cv::Mat g = frame.ground_truth.isContinuous() ? frame.ground_truth : frame.ground_truth.clone();
    return ev.add(frame.number, m.data, g.data);
}

}  // namespace rgbdgmm::io
