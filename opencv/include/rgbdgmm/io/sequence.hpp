// rgbdgmm/io/sequence.hpp - reading RGB-D and RGB test sequences from disk
// through one interface, Sequence, with OpenCV doing the image decoding.
//
// Layouts read (open_sequence() picks one by looking at what is on disk):
//
//   "sbm"    SBM-RGBD / GSM:  <seq>/input/in%06d.png         colour
//                             <seq>/depth/d%06d.png          depth, one per input frame
//                             <seq>/groundtruth/gt%06d.png   for some frames (optional)
//                             <seq>/ROI.bmp                  optional
//                             <seq>/temporalROI.txt          optional
//   "cdnet"  CDnet 2014:      <seq>/input/in%06d.jpg, <seq>/groundtruth/gt%06d.png,
//                             <seq>/ROI.bmp, <seq>/temporalROI.txt ("first last")
//   "folder" plain folders:   image files sorted by the number at the end of their
//                             names (else by name), optionally with a depth folder
//                             and a ground-truth folder matched by that number
//                             (<seq>/rgb|color|colour|images/ + depth/ + gt|groundtruth/,
//                             e.g. Wallflower's rgb/b00247.bmp + gt/hand_segmented_00247.BMP)
//   "video"  any file cv::VideoCapture opens (colour only).
//
// This header opens a path in the layout its contents show (open_sequence) and
// includes every reader:
//   frame_sequence.hpp  Sequence, FrameData, ReadOptions: what read() returns,
//                       frame numbering, errors
//   image_sequence.hpp  FileSequence; open_sbm, open_cdnet, open_image_folder
//   video_sequence.hpp  VideoSequence; open_video
//   evaluation.hpp      make_evaluator, evaluate_frame: masks against ground truth
//   decode.hpp, listing.hpp  the readers' checks of single files and folders
#pragma once

#include <rgbdgmm/io/decode.hpp>
#include <rgbdgmm/io/evaluation.hpp>
#include <rgbdgmm/io/frame_sequence.hpp>
#include <rgbdgmm/io/image_sequence.hpp>
#include <rgbdgmm/io/listing.hpp>
#include <rgbdgmm/io/video_sequence.hpp>

#include <filesystem>
#include <memory>
#include <system_error>

namespace rgbdgmm::io {

/// Opens `path` in the layout its contents show:
///   a file                                          -> video
///   a folder with input/ and depth/                 -> sbm
///   a folder with input/ and no depth/              -> cdnet
///   a folder holding images                         -> folder
///   a folder with rgb/, color/, colour/ or images/  -> folder, with depth/ and
///                                                      gt/ or groundtruth/ if present
inline std::unique_ptr<Sequence> open_sequence(const fs::path& path, const ReadOptions& options = {})
{
    using namespace detail;
    std::error_code ec;
    if (!fs::exists(path, ec)) fail("no such file or folder: " + path.string());
    if (!is_dir(path)) return open_video(path);
    if (is_dir(path / "input")) {
        if (is_dir(path / "depth")) return open_sbm(path, options);
        return open_cdnet(path, options);
    }
    // These lie beside input/ in the sbm and cdnet layouts: without input/ the
    // folder is an incomplete sequence, whose ROI would otherwise be read as
    // its one and only frame.
    for (const char* marker : {"temporalROI.txt", "ROI.bmp", "ROI.png", "roi.bmp", "roi.png"})
        if (is_file(path / marker))
            fail(path.string() + " holds " + marker +
                 " but no input/ folder; expected the SBM-RGBD or CDnet layout, with input/in%06d.png or "
                 "input/in%06d.jpg beside it");
    if (!list_images(path).empty()) return open_image_folder(path, {}, {}, options);
    for (const char* name : {"rgb", "color", "colour", "images"}) {
        const fs::path colour = path / name;
        if (!is_dir(colour)) continue;
        const fs::path depth = is_dir(path / "depth") ? path / "depth" : fs::path();
        fs::path gt;
        for (const char* g : {"gt", "groundtruth"})
            if (is_dir(path / g)) {
                gt = path / g;
                break;
            }
        return open_image_folder(colour, depth, gt, options);
    }
    fail("cannot tell the layout of " + path.string() +
         ": expected input/ (+ depth/) with in%06d images (SBM-RGBD or CDnet), image files, an rgb/ folder, or a "
         "video file");
}

}  // namespace rgbdgmm::io
