// rgbdgmm/io/image_sequence.hpp - sequences stored as image files, one or more
// per frame: FileSequence, and the readers of the "sbm", "cdnet" and "folder"
// layouts (sequence.hpp describes them) that build one.
//
// Input images in the input/ folders may be .png, .jpg, .jpeg or .bmp (the two
// datasets differ); ground truth .png or .bmp. The number in a file name may
// have any count of digits; %06d is what the datasets and our writer use.
#pragma once

#include <rgbdgmm/io/decode.hpp>
#include <rgbdgmm/io/frame_sequence.hpp>
#include <rgbdgmm/io/listing.hpp>

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rgbdgmm::io {

/// One frame's files; depth and ground_truth may be empty paths.
struct FrameFiles {
    int number = 0;
    fs::path colour;
    fs::path depth;
    fs::path ground_truth;
};

/// A sequence given as a list of files per frame. The layout readers build
/// one; it can also be built directly from a caller's own list.
class FileSequence : public Sequence {
public:
    /// `files` in play order; `has_depth` requires a depth path on every frame.
    /// `roi_file` and `temporal_roi_file` may be empty paths.
    FileSequence(std::string kind, fs::path root, std::vector<FrameFiles> files, bool has_depth,
                 const fs::path& roi_file = {}, const fs::path& temporal_roi_file = {}, ReadOptions options = {})
        : kind_(std::move(kind)), files_(std::move(files)), options_(options)
    {
        path_ = std::move(root);
        has_depth_ = has_depth;
        if (files_.empty()) detail::fail("sequence " + path_.string() + " has no frames");
        std::vector<int> numbers;
        for (const FrameFiles& f : files_) {
            if (has_depth_ && f.depth.empty())
                detail::fail("frame " + std::to_string(f.number) + " of " + path_.string() + " has no depth file");
            numbers.push_back(f.number);
        }
        set_numbers(std::move(numbers));
        // The first frame fixes the sizes the others must have.
        const FrameFiles& f0 = files_.front();
        size_ = detail::to_colour(detail::imread_checked(f0.colour, "colour"), f0.colour).size();
        if (has_depth_) {
            const cv::Mat raw = detail::imread_checked(f0.depth, "depth");
            depth_file_type_ = raw.depth();
            depth_size_ = detail::to_depth(raw, f0.depth, options_).size();
            check_depth_size(depth_size_, f0.depth);
        }
        if (!roi_file.empty()) {
            cv::Mat roi = detail::to_labels(detail::imread_checked(roi_file, "ROI", size_, "the colour frames"),
                                           roi_file, "ROI");
            if (roi.size() != size_)
                detail::fail("ROI " + roi_file.string() + " is " + detail::size_text(roi.size()) +
                             ", but the colour frames are " + detail::size_text(size_) + " (" + f0.colour.string() +
                             ")");
            roi_ = roi != 0;  // 255 inside, 0 outside
        }
        if (!temporal_roi_file.empty()) troi_ = detail::read_temporal_roi(temporal_roi_file);
    }

    std::string kind() const override { return kind_; }
    bool has_ground_truth(int index) const override { return !files_.at(check_index(index)).ground_truth.empty(); }
    const FrameFiles& files(int index) const { return files_.at(check_index(index)); }

    FrameData read(int index) override
    {
        const FrameFiles& f = files_.at(check_index(index));
        FrameData d;
        d.index = index;
        d.number = f.number;
        d.colour = detail::to_colour(
            detail::imread_checked(f.colour, "colour", size_, "the sequence's colour frames"), f.colour);
        if (d.colour.size() != size_)
            detail::fail("colour frame " + f.colour.string() + " is " + detail::size_text(d.colour.size()) +
                         ", but the sequence's colour frames are " + detail::size_text(size_) + " (" +
                         files_.front().colour.string() + ")");
        if (has_depth_) {
            const cv::Mat raw = detail::imread_checked(f.depth, "depth", depth_size_, "the sequence's depth frames");
            // 8-bit depth is scaled by depth_mm_per_8bit_unit and 16-bit is
            // taken as millimetres: a mix of the two is almost surely a mistake.
            if (raw.depth() != depth_file_type_)
                detail::fail("depth frame " + f.depth.string() + " is " + detail::type_text(raw) +
                             ", but the sequence's first depth frame " + files_.front().depth.string() + " is " +
                             (depth_file_type_ == CV_8U ? "8-bit" : "16-bit") +
                             "; expected every depth frame in one format (all 16-bit millimetres or all 8-bit)");
            d.depth = detail::to_depth(raw, f.depth, options_);
            if (d.depth.size() != depth_size_)
                detail::fail("depth frame " + f.depth.string() + " is " + detail::size_text(d.depth.size()) +
                             ", but the sequence's depth frames are " + detail::size_text(depth_size_) + " (" +
                             files_.front().depth.string() + ")");
        }
        if (!f.ground_truth.empty()) {
            d.ground_truth = detail::to_labels(
                detail::imread_checked(f.ground_truth, "ground-truth", size_, "the colour frames"), f.ground_truth,
                "ground-truth");
            if (d.ground_truth.size() != size_)
                detail::fail("ground truth " + f.ground_truth.string() + " is " +
                             detail::size_text(d.ground_truth.size()) + ", but the colour frames are " +
                             detail::size_text(size_));
        }
        return d;
    }

private:
    void check_depth_size(const cv::Size& s, const fs::path& p) const
    {
        if (!options_.allow_depth_size_mismatch && s != size_)
            detail::fail("depth frame " + p.string() + " is " + detail::size_text(s) + ", but the colour frames are " +
                         detail::size_text(size_) +
                         " (set ReadOptions::allow_depth_size_mismatch if the depth camera's resolution differs)");
    }

    std::string kind_;
    std::vector<FrameFiles> files_;
    ReadOptions options_;
    int depth_file_type_ = -1;  ///< CV_8U or CV_16U, as the first depth file is stored
};

namespace detail {

/// The sbm and cdnet layouts: input/in*, [depth/d*], [groundtruth/gt*], ROI, temporalROI.txt.
inline std::unique_ptr<FileSequence> open_layout(const fs::path& root, bool with_depth, const char* kind,
                                                 const ReadOptions& options)
{
    const std::string layout = std::string(kind) == "sbm" ? "SBM-RGBD" : "CDnet";
    if (!is_dir(root))
        fail(layout + " sequence folder " + root.string() + " does not exist (or is not a folder)");
    const fs::path input_dir = root / "input";
    if (!is_dir(input_dir))
        fail(layout + " sequence " + root.string() + " has no input/ folder; expected " +
             (input_dir / "in%06d.png").string());
    const auto inputs = list_numbered(input_dir, "in", {"png", "jpg", "jpeg", "bmp"});
    if (inputs.empty())
        fail("input folder " + input_dir.string() + " holds no in%06d.png / in%06d.jpg files");
    // Contiguous numbering: a gap is a missing file.
    int expected = inputs.begin()->first;
    for (const auto& [n, p] : inputs) {
        if (n != expected) {
            char name[32];
            std::snprintf(name, sizeof name, "in%06d", expected);
            fail("input frames of " + input_dir.string() + " jump from " + std::to_string(expected - 1) + " to " +
                 std::to_string(n) + ": " + (input_dir / name).string() + ".* is missing");
        }
        ++expected;
    }

    std::map<int, fs::path> depths;
    if (with_depth) {
        const fs::path depth_dir = root / "depth";
        if (!is_dir(depth_dir))
            fail(layout + " sequence " + root.string() + " has no depth/ folder; expected " +
                 (depth_dir / "d%06d.png").string());
        depths = list_numbered(depth_dir, "d", {"png"});
        for (const auto& [n, p] : inputs) {
            if (depths.find(n) == depths.end()) {
                char name[32];
                std::snprintf(name, sizeof name, "d%06d.png", n);
                fail("missing depth frame " + (depth_dir / name).string() + " for input " + p.string() + " (" +
                     std::to_string(depths.size()) + " depth frames for " + std::to_string(inputs.size()) +
                     " input frames)");
            }
        }
        for (const auto& [n, p] : depths)
            if (inputs.find(n) == inputs.end())
                fail("depth frame " + p.string() + " has no input frame in " + input_dir.string() + " (" +
                     std::to_string(depths.size()) + " depth frames for " + std::to_string(inputs.size()) +
                     " input frames)");
    }

    std::map<int, fs::path> gts;
    const fs::path gt_dir = root / "groundtruth";
    if (is_dir(gt_dir)) {
        gts = list_numbered(gt_dir, "gt", {"png", "bmp"});
        for (const auto& [n, p] : gts)
            if (inputs.find(n) == inputs.end())
                fail("ground truth " + p.string() + " has no input frame in " + input_dir.string() +
                     " (input numbers run " + std::to_string(inputs.begin()->first) + ".." +
                     std::to_string(inputs.rbegin()->first) + ")");
    }

    std::vector<FrameFiles> files;
    files.reserve(inputs.size());
    for (const auto& [n, p] : inputs) {
        FrameFiles f;
        f.number = n;
        f.colour = p;
        if (with_depth) f.depth = depths.at(n);
        const auto g = gts.find(n);
        if (g != gts.end()) f.ground_truth = g->second;
        files.push_back(std::move(f));
    }
    fs::path roi;
    for (const char* name : {"ROI.bmp", "ROI.png", "roi.bmp", "roi.png"})
        if (is_file(root / name)) {
            roi = root / name;
            break;
        }
    const fs::path troi = is_file(root / "temporalROI.txt") ? root / "temporalROI.txt" : fs::path();
    return std::make_unique<FileSequence>(kind, root, std::move(files), with_depth, roi, troi, options);
}

}  // namespace detail

/// SBM-RGBD / GSM layout; the depth/ folder is required.
inline std::unique_ptr<Sequence> open_sbm(const fs::path& root, const ReadOptions& options = {})
{
    return detail::open_layout(root, true, "sbm", options);
}

/// CDnet 2014 layout (colour only; a depth/ folder, if any, is not read).
inline std::unique_ptr<Sequence> open_cdnet(const fs::path& root, const ReadOptions& options = {})
{
    return detail::open_layout(root, false, "cdnet", options);
}

/// A plain folder of colour images, with optional depth and ground-truth folders
/// whose files are matched to the colour files by the number at the end of
/// their names. Colour frames are ordered by that number when every file has a
/// distinct one (and numbered by it); otherwise by file name and numbered 0, 1, ...
/// (depth and ground truth then cannot be matched and are refused).
inline std::unique_ptr<Sequence> open_image_folder(const fs::path& colour_dir, const fs::path& depth_dir = {},
                                                   const fs::path& ground_truth_dir = {},
                                                   const ReadOptions& options = {})
{
    using namespace detail;
    if (!is_dir(colour_dir)) fail("image folder " + colour_dir.string() + " does not exist (or is not a folder)");
    const std::vector<fs::path> images = list_images(colour_dir);
    if (images.empty())
        fail("image folder " + colour_dir.string() + " holds no image files (png, jpg, bmp, tif, ppm, pgm, webp)");
    std::map<int, fs::path> by_number;
    bool numbered = true;
    for (const fs::path& p : images) {
        const auto n = trailing_number(p);
        if (!n || !by_number.emplace(*n, p).second) {
            numbered = false;
            break;
        }
    }
    std::vector<FrameFiles> files;
    if (numbered) {
        for (const auto& [n, p] : by_number) files.push_back(FrameFiles{n, p, {}, {}});
    } else {
        if (!depth_dir.empty() || !ground_truth_dir.empty())
            fail("image folder " + colour_dir.string() +
                 " has files without distinct frame numbers at the end of their names, so depth and ground "
                 "truth cannot be matched to them");
        for (std::size_t i = 0; i < images.size(); ++i)
            files.push_back(FrameFiles{static_cast<int>(i), images[i], {}, {}});
    }
    if (!depth_dir.empty()) {
        if (!is_dir(depth_dir)) fail("depth folder " + depth_dir.string() + " does not exist (or is not a folder)");
        const auto depths = list_by_trailing_number(depth_dir, "depth");
        if (depths.size() != files.size())
            fail("depth folder " + depth_dir.string() + " holds " + std::to_string(depths.size()) +
                 " images but colour folder " + colour_dir.string() + " holds " + std::to_string(files.size()) +
                 "; expected one depth image per colour image");
        for (FrameFiles& f : files) {
            const auto it = depths.find(f.number);
            if (it == depths.end())
                fail("missing depth frame number " + std::to_string(f.number) + " in " + depth_dir.string() +
                     " for colour frame " + f.colour.string());
            f.depth = it->second;
        }
    }
    if (!ground_truth_dir.empty()) {
        if (!is_dir(ground_truth_dir))
            fail("ground-truth folder " + ground_truth_dir.string() + " does not exist (or is not a folder)");
        std::map<int, std::size_t> index;
        for (std::size_t i = 0; i < files.size(); ++i) index.emplace(files[i].number, i);
        for (const auto& [n, p] : list_by_trailing_number(ground_truth_dir, "ground-truth")) {
            const auto it = index.find(n);
            if (it == index.end())
                fail("ground truth " + p.string() + " (frame number " + std::to_string(n) +
                     ") has no colour frame in " + colour_dir.string());
            files[it->second].ground_truth = p;
        }
    }
    return std::make_unique<FileSequence>("folder", colour_dir, std::move(files), !depth_dir.empty(), fs::path(),
                                          fs::path(), options);
}

}  // namespace rgbdgmm::io
