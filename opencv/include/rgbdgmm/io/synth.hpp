// rgbdgmm/io/synth.hpp - writing the synthetic scene generator's frames to
// disk in the SBM-RGBD layout (see rgbdgmm/io/writer.hpp), so a rendered scene
// can be read back by open_sequence() like a recorded one.
//
//   synth::Scene scene(cfg);
//   io::write_scene(scene, "out/ordinary");    // input/ depth/ groundtruth/ ROI.bmp
//
// Frame numbers are the generator's frame indices. Its labels are the CDnet
// values (0, 50, 85, 170, 255), so the written ground truth evaluates as is.
#pragma once

#include <rgbdgmm/io/writer.hpp>
#include <rgbdgmm/synth/scene.hpp>

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace rgbdgmm::io {

/// cv::Mat views of a SyntheticFrame's planes (no copy; valid while `f` lives).
struct SyntheticMats {
    cv::Mat colour;        ///< CV_8UC3 BGR
    cv::Mat depth;         ///< CV_16UC1 mm (depth grid), empty if the frame has none
    cv::Mat ground_truth;  ///< CV_8UC1, empty if none
    cv::Mat roi;           ///< CV_8UC1, empty if none
};

inline SyntheticMats to_mats(const synth::SyntheticFrame& f)
{
    auto fail = [&](const std::string& what) {
        throw std::invalid_argument("rgbdgmm::io::to_mats: synthetic frame " + std::to_string(f.index) + ": " + what);
    };
    const std::size_t n = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
    if (f.width <= 0 || f.height <= 0) fail("empty colour size");
    if (f.bgr.size() != n * 3) fail("bgr holds " + std::to_string(f.bgr.size()) + " bytes, expected width*height*3");
    SyntheticMats m;
    m.colour = cv::Mat(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.bgr.data()));
    if (!f.depth_mm.empty()) {
        const std::size_t nd = static_cast<std::size_t>(f.depth_width) * static_cast<std::size_t>(f.depth_height);
        if (f.depth_width <= 0 || f.depth_height <= 0 || f.depth_mm.size() != nd)
            fail("depth_mm holds " + std::to_string(f.depth_mm.size()) + " values, expected depth_width*depth_height");
        m.depth = cv::Mat(f.depth_height, f.depth_width, CV_16UC1, const_cast<std::uint16_t*>(f.depth_mm.data()));
    }
    if (!f.ground_truth.empty()) {
        if (f.ground_truth.size() != n) fail("ground_truth does not hold width*height bytes");
        m.ground_truth = cv::Mat(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.ground_truth.data()));
    }
    if (!f.roi.empty()) {
        if (f.roi.size() != n) fail("roi does not hold width*height bytes");
        m.roi = cv::Mat(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.roi.data()));
    }
    return m;
}

/// Writes one synthetic frame as frame number `f.index`; writes ROI.bmp too
/// when `with_roi` and the frame carries one. The writer must allow differing
/// depth sizes when the frame's depth grid is not the colour grid.
inline void write(SbmWriter& w, const synth::SyntheticFrame& f, bool with_roi = false)
{
    const SyntheticMats m = to_mats(f);
    w.write(f.index, m.colour, m.depth, m.ground_truth);
    if (with_roi && !m.roi.empty()) w.write_roi(m.roi);
}

/// Renders every frame of `scene` and writes it under `root` (SBM-RGBD layout),
/// with ROI.bmp from the first frame.
inline void write_scene(const synth::Scene& scene, const fs::path& root)
{
    std::unique_ptr<SbmWriter> writer;
    for (int i = 0; i < scene.frame_count(); ++i) {
        const synth::SyntheticFrame f = scene.render(i);
        if (!writer) {
            const bool differ = !f.depth_mm.empty() && (f.depth_width != f.width || f.depth_height != f.height);
            writer = std::make_unique<SbmWriter>(root, differ);
        }
        write(*writer, f, i == 0);
    }
}

}  // namespace rgbdgmm::io
