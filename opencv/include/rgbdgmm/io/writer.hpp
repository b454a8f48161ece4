// rgbdgmm/io/writer.hpp - writing sequences in the SBM-RGBD layout and
// segmentation masks in CDnet's bin%06d.png convention.
//
// SbmWriter writes, under a root folder:
//   input/in%06d.png        colour, 8-bit BGR
//   depth/d%06d.png         depth, 16-bit single-channel millimetres (0 = no reading)
//   groundtruth/gt%06d.png  ground truth, 8-bit labels (only the frames given one)
//   ROI.bmp                 8-bit, 255 inside / 0 outside
// with the caller's frame numbers, so open_sbm() / open_sequence() read it back.
//
// Masks: write_mask(dir, number, mask) writes <dir>/bin%06d.png (8-bit, one
// channel), number = the input's frame number, as CDnet expects results;
// evaluate_mask_folder() scores such a folder against a sequence's ground truth.
//
// Every file is first encoded in memory, written to a hidden temporary name in
// the same folder (".<name>.tmp") and then renamed onto its final name, so a
// crash leaves either no file or a complete one; the readers ignore the
// temporary names. Errors throw std::runtime_error naming the path.
#pragma once

#include <rgbdgmm/io/sequence.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace rgbdgmm::io {

namespace detail {

inline std::string numbered(const char* prefix, int number, const char* ext)
{
    if (number < 0) fail("frame number " + std::to_string(number) + " is negative; the file names need n >= 0");
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%06d%s", prefix, number, ext);
    return buf;
}

inline void ensure_dir(const fs::path& dir)
{
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !is_dir(dir)) fail("cannot create folder " + dir.string() + (ec ? ": " + ec.message() : std::string()));
}

/// Encodes `image` in the format of `path`'s extension and puts it at `path`
/// through a temporary file and a rename.
inline void write_image_atomically(const fs::path& path, const cv::Mat& image)
{
    std::vector<std::uint8_t> bytes;
    bool ok = false;
    try {
        ok = cv::imencode(path.extension().string(), image, bytes);
    } catch (const cv::Exception& e) {
        fail("cannot encode " + path.string() + " (" + type_text(image) + "): " + e.what());
    }
    if (!ok) fail("cannot encode " + path.string() + " (" + type_text(image) + ")");
    std::error_code status_error;
    const fs::file_status there = fs::status(path, status_error);
    if (fs::exists(there) && !fs::is_regular_file(there))  // the rename would replace it
        fail("cannot write " + path.string() + ": it exists and is not a regular file");
    const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp");
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) fail("cannot open " + tmp.string() + " for writing");
        f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        f.flush();
        if (!f) {
            f.close();
            std::error_code ec;
            fs::remove(tmp, ec);
            fail("writing " + tmp.string() + " failed (disk full?)");
        }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ec2;
        fs::remove(tmp, ec2);
        fail("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
    }
}

}  // namespace detail

/// Writes frames in the SBM-RGBD layout (see the header comment).
class SbmWriter {
public:
    /// Creates `root` and its input/ folder; depth/ and groundtruth/ appear with
    /// the first frame that has them. With `allow_depth_size_mismatch` false,
    /// depth must have the colour frames' size.
    explicit SbmWriter(fs::path root, bool allow_depth_size_mismatch = false)
        : root_(std::move(root)), allow_depth_size_mismatch_(allow_depth_size_mismatch)
    {
        detail::ensure_dir(root_ / "input");
    }

    const fs::path& root() const { return root_; }

    /// One frame. `colour` CV_8UC3 BGR (CV_8UC1 grey is accepted and written as
    /// BGR); `depth_mm` CV_16UC1 millimetres or empty; `ground_truth` CV_8UC1 or
    /// empty. All frames must share sizes; throws std::invalid_argument otherwise.
    void write(int number, const cv::Mat& colour, const cv::Mat& depth_mm = cv::Mat(),
               const cv::Mat& ground_truth = cv::Mat())
    {
        check(colour, depth_mm, ground_truth, number);
        cv::Mat bgr = colour;
        if (colour.type() == CV_8UC1) cv::cvtColor(colour, bgr, cv::COLOR_GRAY2BGR);
        detail::write_image_atomically(root_ / "input" / detail::numbered("in", number, ".png"), bgr);
        if (!depth_mm.empty()) {
            if (!depth_dir_made_) {
                detail::ensure_dir(root_ / "depth");
                depth_dir_made_ = true;
            }
            detail::write_image_atomically(root_ / "depth" / detail::numbered("d", number, ".png"), depth_mm);
        }
        if (!ground_truth.empty()) {
            if (!gt_dir_made_) {
                detail::ensure_dir(root_ / "groundtruth");
                gt_dir_made_ = true;
            }
            detail::write_image_atomically(root_ / "groundtruth" / detail::numbered("gt", number, ".png"),
                                           ground_truth);
        }
    }

    /// A frame as a reader returns it (its number, colour, depth, ground truth).
    void write(const FrameData& frame) { write(frame.number, frame.colour, frame.depth, frame.ground_truth); }

    /// ROI.bmp from a CV_8UC1 mask (nonzero = inside), written as 0 / 255.
    void write_roi(const cv::Mat& roi)
    {
        if (roi.type() != CV_8UC1)
            throw std::invalid_argument("rgbdgmm::io::SbmWriter::write_roi: ROI is " + detail::type_text(roi) +
                                        "; expected 8-bit single channel");
        if (!size_.empty() && roi.size() != size_)
            throw std::invalid_argument("rgbdgmm::io::SbmWriter::write_roi: ROI is " + detail::size_text(roi.size()) +
                                        ", the frames are " + detail::size_text(size_));
        const cv::Mat binary = roi != 0;
        detail::write_image_atomically(root_ / "ROI.bmp", binary);
    }

private:
    void check(const cv::Mat& colour, const cv::Mat& depth, const cv::Mat& gt, int number)
    {
        const std::string where = "rgbdgmm::io::SbmWriter: frame " + std::to_string(number) + ": ";
        if (colour.type() != CV_8UC3 && colour.type() != CV_8UC1)
            throw std::invalid_argument(where + "colour is " + detail::type_text(colour) + "; expected 8-bit BGR");
        if (!size_.empty() && colour.size() != size_)
            throw std::invalid_argument(where + "colour is " + detail::size_text(colour.size()) +
                                        ", earlier frames are " + detail::size_text(size_));
        if (!depth.empty()) {
            if (depth.type() != CV_16UC1)
                throw std::invalid_argument(where + "depth is " + detail::type_text(depth) +
                                            "; expected 16-bit single-channel millimetres");
            if (!allow_depth_size_mismatch_ && depth.size() != colour.size())
                throw std::invalid_argument(where + "depth is " + detail::size_text(depth.size()) + ", colour is " +
                                            detail::size_text(colour.size()));
            if (!depth_size_.empty() && depth.size() != depth_size_)
                throw std::invalid_argument(where + "depth is " + detail::size_text(depth.size()) +
                                            ", earlier depth frames are " + detail::size_text(depth_size_));
        }
        if (!gt.empty()) {
            if (gt.type() != CV_8UC1)
                throw std::invalid_argument(where + "ground truth is " + detail::type_text(gt) +
                                            "; expected 8-bit single channel");
            if (gt.size() != colour.size())
                throw std::invalid_argument(where + "ground truth is " + detail::size_text(gt.size()) +
                                            ", colour is " + detail::size_text(colour.size()));
        }
        size_ = colour.size();
        if (!depth.empty()) depth_size_ = depth.size();
    }

    fs::path root_;
    bool allow_depth_size_mismatch_;
    bool depth_dir_made_ = false;
    bool gt_dir_made_ = false;
    cv::Size size_;
    cv::Size depth_size_;
};

/// Copies every frame of `in` (and its ROI) to `root` in the SBM-RGBD layout.
inline void write_sbm(Sequence& in, const fs::path& root)
{
    SbmWriter w(root, in.depth_size() != in.size() && in.has_depth());
    for (int i = 0; i < in.frame_count(); ++i) w.write(in.read(i));
    if (!in.roi().empty()) w.write_roi(in.roi());
}

/// Path of the mask of frame `number`: <dir>/bin%06d.png.
inline fs::path mask_path(const fs::path& dir, int number) { return dir / detail::numbered("bin", number, ".png"); }

/// Writes a CV_8UC1 mask as <dir>/bin%06d.png (creating `dir`).
inline void write_mask(const fs::path& dir, int number, const cv::Mat& mask)
{
    if (mask.type() != CV_8UC1 || mask.empty())
        throw std::invalid_argument("rgbdgmm::io::write_mask: mask of frame " + std::to_string(number) + " is " +
                                    detail::type_text(mask) + "; expected a non-empty 8-bit single-channel image");
    detail::ensure_dir(dir);
    detail::write_image_atomically(mask_path(dir, number), mask);
}

/// Raw form: `width * height` bytes, row-major.
inline void write_mask(const fs::path& dir, int number, const std::uint8_t* mask, int width, int height)
{
    if (mask == nullptr || width <= 0 || height <= 0)
        throw std::invalid_argument("rgbdgmm::io::write_mask: null mask or non-positive size");
    const cv::Mat m(height, width, CV_8UC1, const_cast<std::uint8_t*>(mask));
    write_mask(dir, number, m);
}

inline void write_mask(const fs::path& dir, int number, const std::vector<std::uint8_t>& mask, int width, int height)
{
    if (mask.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) || width <= 0 || height <= 0)
        throw std::invalid_argument("rgbdgmm::io::write_mask: mask holds " + std::to_string(mask.size()) +
                                    " bytes, expected " + std::to_string(width) + " * " + std::to_string(height));
    write_mask(dir, number, mask.data(), width, height);
}

/// Reads <dir>/bin%06d.png back as CV_8UC1.
inline cv::Mat read_mask(const fs::path& dir, int number)
{
    const fs::path p = mask_path(dir, number);
    return detail::to_labels(detail::imread_checked(p, "mask"), p, "mask");
}

/// Scores a folder of bin%06d.png masks against a sequence's ground truth:
/// every frame that has ground truth and lies in the temporal ROI must have its
/// mask (missing -> std::runtime_error naming it); ROI and temporal ROI come
/// from the sequence.
inline eval::SequenceEvaluator evaluate_mask_folder(Sequence& seq, const fs::path& masks_dir,
                                                    const eval::EvalOptions& options = {})
{
    eval::SequenceEvaluator ev = make_evaluator(seq, options);
    for (int i = 0; i < seq.frame_count(); ++i) {
        if (!seq.has_ground_truth(i) || !ev.temporal_roi().contains(seq.frame_number(i))) continue;
        const FrameData f = seq.read(i);
        const cv::Mat mask = read_mask(masks_dir, f.number);
        if (mask.size() != seq.size())
            detail::fail("mask " + mask_path(masks_dir, f.number).string() + " is " + detail::size_text(mask.size()) +
                         ", the sequence's frames are " + detail::size_text(seq.size()));
        evaluate_frame(ev, f, mask);
    }
    return ev;
}

}  // namespace rgbdgmm::io
