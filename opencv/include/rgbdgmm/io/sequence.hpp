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
// Input images in the input/ folders may be .png, .jpg, .jpeg or .bmp (the two
// datasets differ); ground truth .png or .bmp. The number in a file name may
// have any count of digits; %06d is what the datasets and our writer use.
//
// Frame numbering: every frame keeps the number its input file carries
// (CDnet starts at 1, SBM-RGBD sequences at 0 or 1, whatever is on disk);
// FrameData::index is its position 0..frame_count()-1. Input numbers must be
// contiguous in the sbm/cdnet layouts (a gap means a missing file). Video
// frames are numbered 0, 1, 2, ...
//
// Pixel formats returned:
//   colour        CV_8UC3, BGR. 8-bit grey or BGRA files are converted; any
//                 other bit depth or channel count is an error.
//   depth         CV_16UC1, millimetres, 0 = no reading; empty when the sequence
//                 has none. 16-bit single-channel files are taken as they are.
//                 8-bit depth (single channel, or three equal channels) is read
//                 as a linear quantisation: mm = value * ReadOptions::
//                 depth_mm_per_8bit_unit (default 16 mm, so 255 -> 4080 mm,
//                 about a Kinect v1's range; 0 stays 0 = no reading).
//                 Anything else (float, 16-bit multi-channel) is an error.
//   ground truth  CV_8UC1 labels (see rgbdgmm/eval/metrics.hpp), empty when the
//                 frame has none; 3- or 4-channel 8-bit files are converted to grey.
//   roi()         CV_8UC1, 255 inside, 0 outside; empty when there is no ROI file.
//
// Errors: std::runtime_error whose message names the path, what was wrong and
// what was expected - missing folder or file, unreadable image, sizes that
// differ between frames or between colour and depth (unless allowed), 8-bit and
// 16-bit depth files mixed in one sequence, depth and
// input counts that differ, wrong bit depth or channel count, a ground-truth
// frame with no input frame, a malformed temporalROI.txt, a folder with ROI.bmp
// or temporalROI.txt but no input/, an image header (PNG, BMP, JPEG) declaring
// a size other than the sequence's or, for a PNG, more than its bytes can hold
// (refused before OpenCV allocates it). open_*() checks the file listing and
// decodes the first frame; read(i) checks frame i as it loads it.
#pragma once

#include <rgbdgmm/eval/metrics.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace rgbdgmm::io {

namespace fs = std::filesystem;

/// One frame as read from disk.
struct FrameData {
    int index = 0;         ///< position in the sequence, 0 .. frame_count() - 1
    int number = 0;        ///< the frame number the input carries (file name / video position)
    cv::Mat colour;        ///< CV_8UC3 BGR
    cv::Mat depth;         ///< CV_16UC1 millimetres, 0 = no reading; empty if none
    cv::Mat ground_truth;  ///< CV_8UC1 labels; empty if this frame has none
};

/// Options shared by the readers.
struct ReadOptions {
    /// Millimetres per unit of an 8-bit depth image.
    double depth_mm_per_8bit_unit = 16.0;
    /// Accept depth images whose size differs from the colour images' (the
    /// depth camera has its own resolution; registration maps between them).
    bool allow_depth_size_mismatch = false;
};

/// A sequence of frames on disk. Not thread-safe (a video reader keeps a position).
class Sequence {
public:
    virtual ~Sequence() = default;

    /// "sbm", "cdnet", "folder" or "video".
    virtual std::string kind() const = 0;
    /// Reads frame `index` (0-based position); throws std::out_of_range or
    /// std::runtime_error (see the header comment).
    virtual FrameData read(int index) = 0;
    virtual bool has_ground_truth(int index) const = 0;

    const fs::path& path() const { return path_; }
    int frame_count() const { return static_cast<int>(numbers_.size()); }
    /// The input's own number of frame `index`.
    int frame_number(int index) const { return numbers_.at(check_index(index)); }
    const std::vector<int>& frame_numbers() const { return numbers_; }
    /// Position of the frame numbered `number`, or -1.
    int index_of(int number) const
    {
        const auto it = std::lower_bound(sorted_numbers_.begin(), sorted_numbers_.end(), std::make_pair(number, -1));
        return it != sorted_numbers_.end() && it->first == number ? it->second : -1;
    }
    bool has_depth() const { return has_depth_; }
    /// Size of the colour frames.
    cv::Size size() const { return size_; }
    /// Size of the depth frames (0x0 when there is no depth).
    cv::Size depth_size() const { return depth_size_; }
    /// CV_8UC1 0/255 spatial ROI, empty when the sequence has none.
    const cv::Mat& roi() const { return roi_; }
    /// Frames to evaluate, from temporalROI.txt; empty when there is no such file.
    const std::optional<eval::TemporalRoi>& temporal_roi() const { return troi_; }
    /// Number of frames that carry ground truth.
    int ground_truth_count() const
    {
        int n = 0;
        for (int i = 0; i < frame_count(); ++i) n += has_ground_truth(i) ? 1 : 0;
        return n;
    }

protected:
    int check_index(int index) const
    {
        if (index < 0 || index >= frame_count())
            throw std::out_of_range("rgbdgmm::io: frame index " + std::to_string(index) + " is outside 0.." +
                                    std::to_string(frame_count() - 1) + " of " + path_.string());
        return index;
    }
    void set_numbers(std::vector<int> numbers)
    {
        numbers_ = std::move(numbers);
        sorted_numbers_.clear();
        for (int i = 0; i < static_cast<int>(numbers_.size()); ++i) sorted_numbers_.emplace_back(numbers_[i], i);
        std::sort(sorted_numbers_.begin(), sorted_numbers_.end());
    }

    fs::path path_;
    std::vector<int> numbers_;
    std::vector<std::pair<int, int>> sorted_numbers_;
    bool has_depth_ = false;
    cv::Size size_;
    cv::Size depth_size_;
    cv::Mat roi_;
    std::optional<eval::TemporalRoi> troi_;
};

// ---------------------------------------------------------------------------
// Helpers: decoding and checking single files
// ---------------------------------------------------------------------------
namespace detail {

[[noreturn]] inline void fail(const std::string& what) { throw std::runtime_error("rgbdgmm::io: " + what); }

inline std::string lower(std::string s)
{
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

inline std::string size_text(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

inline std::string type_text(const cv::Mat& m)
{
    const int d = m.depth();
    const char* name = d == CV_8U    ? "8-bit unsigned"
                       : d == CV_8S  ? "8-bit signed"
                       : d == CV_16U ? "16-bit unsigned"
                       : d == CV_16S ? "16-bit signed"
                       : d == CV_32S ? "32-bit integer"
                       : d == CV_32F ? "32-bit float"
                       : d == CV_64F ? "64-bit float"
                                     : "16-bit float";
    return std::string(name) + ", " + std::to_string(m.channels()) + " channel(s)";
}

/// The size a PNG, BMP or JPEG file's header declares; nothing for other
/// formats or a header that does not tell.
struct ImageHeader {
    cv::Size size;
    bool png = false;
};

inline std::optional<ImageHeader> read_image_header(const fs::path& p)
{
    std::ifstream f(p, std::ios::binary);
    std::vector<unsigned char> h(64 * 1024);  // a JPEG's frame header may follow EXIF and ICC segments
    f.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
    h.resize(static_cast<std::size_t>(f.gcount()));
    const auto be = [&](std::size_t at, int bytes) {
        std::int64_t v = 0;
        for (int k = 0; k < bytes; ++k) v = v << 8 | h[at + static_cast<std::size_t>(k)];
        return v;
    };
    const auto le = [&](std::size_t at, int bytes) {
        std::int64_t v = 0;
        for (int k = bytes - 1; k >= 0; --k) v = v << 8 | h[at + static_cast<std::size_t>(k)];
        return bytes == 4 ? static_cast<std::int64_t>(static_cast<std::int32_t>(v)) : v;
    };
    const auto header = [](std::int64_t w, std::int64_t ht, bool png) -> std::optional<ImageHeader> {
        if (w <= 0 || ht <= 0 || w > 2147483647 || ht > 2147483647) return std::nullopt;
        return ImageHeader{cv::Size(static_cast<int>(w), static_cast<int>(ht)), png};
    };
    static const unsigned char png_signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (h.size() >= 24 && std::equal(png_signature, png_signature + 8, h.begin()))
        return header(be(16, 4), be(20, 4), true);
    if (h.size() >= 26 && h[0] == 'B' && h[1] == 'M') {
        if (le(14, 4) == 12) return header(le(18, 2), le(20, 2), false);  // OS/2 header, 16-bit fields
        return header(le(18, 4), std::abs(le(22, 4)), false);              // negative height: top-down rows
    }
    if (h.size() >= 4 && h[0] == 0xFF && h[1] == 0xD8) {
        for (std::size_t at = 2; at + 9 < h.size() && h[at] == 0xFF;) {
            const unsigned m = h[at + 1];
            if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC)  // a start of frame
                return header(be(at + 7, 2), be(at + 5, 2), false);
            if (m == 0xFF) at += 1;                                   // fill byte
            else if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) at += 2;  // markers without a length
            else at += 2 + static_cast<std::size_t>(be(at + 2, 2));
        }
    }
    return std::nullopt;
}

/// Decodes an image file. OpenCV allocates the size a header declares (up to
/// 2^30 pixels) before it finds that the file holds far less, so the header
/// is checked first: against `expected` where the sequence fixes the size,
/// and for a PNG against what its bytes can hold.
inline cv::Mat imread_checked(const fs::path& p, const char* what, cv::Size expected = {},
                              const char* expected_what = "")
{
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) fail(std::string(what) + " file " + p.string() + " does not exist");
    if (const auto header = read_image_header(p)) {
        const std::string declares = std::string(what) + " file " + p.string() + " declares " +
                                     size_text(header->size) + " in its header";
        if (!expected.empty() && header->size != expected)
            fail(declares + ", but " + expected_what + " are " + size_text(expected));
        // Deflate expands at most 1032:1, and a PNG row holds a filter byte and at least a bit a pixel.
        const auto file_bytes = static_cast<double>(fs::file_size(p, ec));
        const double least_raw = static_cast<double>(header->size.height) * (1.0 + std::ceil(header->size.width / 8.0));
        if (header->png && !ec && least_raw > 1032.0 * file_bytes)
            fail(declares + ", more than its " + std::to_string(static_cast<long long>(file_bytes)) +
                 " bytes can hold; expected a complete PNG file");
    }
    cv::Mat m = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
    if (m.empty())
        fail("cannot decode " + std::string(what) + " file " + p.string() +
             " (unreadable or not an image format OpenCV reads)");
    return m;
}

/// Colour as CV_8UC3 BGR.
inline cv::Mat to_colour(cv::Mat m, const fs::path& p)
{
    if (m.depth() != CV_8U)
        fail("colour image " + p.string() + " is " + type_text(m) + "; expected 8-bit BGR (or 8-bit grey)");
    cv::Mat out;
    switch (m.channels()) {
    case 3: return m;
    case 1: cv::cvtColor(m, out, cv::COLOR_GRAY2BGR); return out;
    case 4: cv::cvtColor(m, out, cv::COLOR_BGRA2BGR); return out;
    default: fail("colour image " + p.string() + " is " + type_text(m) + "; expected 1, 3 or 4 channels");
    }
}

/// Depth as CV_16UC1 millimetres.
inline cv::Mat to_depth(cv::Mat m, const fs::path& p, const ReadOptions& opt)
{
    if (m.depth() == CV_16U && m.channels() == 1) return m;
    if (m.depth() == CV_8U && (m.channels() == 1 || m.channels() == 3)) {
        cv::Mat one = m;
        if (m.channels() == 3) {
            std::vector<cv::Mat> ch;
            cv::split(m, ch);
            if (cv::countNonZero(ch[0] != ch[1]) != 0 || cv::countNonZero(ch[0] != ch[2]) != 0)
                fail("depth image " + p.string() +
                     " is 8-bit colour with differing channels; expected 16-bit single-channel millimetres "
                     "or 8-bit grey depth");
            one = ch[0];
        }
        cv::Mat out;
        one.convertTo(out, CV_16U, opt.depth_mm_per_8bit_unit);
        return out;
    }
    fail("depth image " + p.string() + " is " + type_text(m) +
         "; expected 16-bit single-channel millimetres or 8-bit grey depth");
}

/// Ground truth / ROI as CV_8UC1.
inline cv::Mat to_labels(cv::Mat m, const fs::path& p, const char* what)
{
    if (m.depth() != CV_8U)
        fail(std::string(what) + " image " + p.string() + " is " + type_text(m) + "; expected 8-bit grey labels");
    cv::Mat out;
    switch (m.channels()) {
    case 1: return m;
    case 3: cv::cvtColor(m, out, cv::COLOR_BGR2GRAY); return out;
    case 4: cv::cvtColor(m, out, cv::COLOR_BGRA2GRAY); return out;
    default:
        fail(std::string(what) + " image " + p.string() + " is " + type_text(m) + "; expected 1, 3 or 4 channels");
    }
}

/// Parses temporalROI.txt: two integers "first last", first <= last.
inline eval::TemporalRoi read_temporal_roi(const fs::path& p)
{
    std::ifstream f(p);
    if (!f) fail("cannot open " + p.string());
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    std::istringstream in(text);
    long long a = 0, b = 0;
    std::string extra;
    const bool ok = static_cast<bool>(in >> a >> b) && !(in >> extra);
    if (!ok || a < 0 || b < a || b > 2147483647LL) {
        std::string shown = text.substr(0, 60);
        for (char& c : shown)
            if (c == '\n' || c == '\r') c = ' ';
        fail("malformed " + p.string() + ": \"" + shown +
             "\"; expected two frame numbers \"first last\" with 0 <= first <= last");
    }
    eval::TemporalRoi r;
    r.first = static_cast<int>(a);
    r.last = static_cast<int>(b);
    return r;
}

/// If `name` is <prefix><digits>.<ext> with ext in `exts` (case-insensitive),
/// the number; otherwise nothing.
inline std::optional<int> numbered_name(const std::string& name, const std::string& prefix,
                                        const std::vector<std::string>& exts)
{
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    const std::size_t dot = name.rfind('.');
    if (dot == std::string::npos || dot <= prefix.size()) return std::nullopt;
    const std::string ext = lower(name.substr(dot + 1));
    if (std::find(exts.begin(), exts.end(), ext) == exts.end()) return std::nullopt;
    const char* first = name.data() + prefix.size();
    const char* last = name.data() + dot;
    for (const char* c = first; c != last; ++c)
        if (!std::isdigit(static_cast<unsigned char>(*c))) return std::nullopt;
    int n = 0;
    const auto res = std::from_chars(first, last, n);
    if (res.ec != std::errc() || res.ptr != last) return std::nullopt;
    return n;
}

/// number -> file for the files <prefix><digits>.<ext> in `dir`; throws on two
/// files with the same number.
inline std::map<int, fs::path> list_numbered(const fs::path& dir, const std::string& prefix,
                                             const std::vector<std::string>& exts)
{
    std::map<int, fs::path> out;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const auto n = numbered_name(name, prefix, exts);
        if (!n) continue;
        const auto [pos, inserted] = out.emplace(*n, it->path());
        if (!inserted)
            fail("two files in " + dir.string() + " carry frame number " + std::to_string(*n) + ": " +
                 pos->second.filename().string() + " and " + name);
    }
    if (ec) fail("cannot list folder " + dir.string() + ": " + ec.message());
    return out;
}

inline bool is_dir(const fs::path& p)
{
    std::error_code ec;
    return fs::is_directory(p, ec);
}
inline bool is_file(const fs::path& p)
{
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

inline const std::vector<std::string>& image_exts()
{
    static const std::vector<std::string> e = {"png", "jpg", "jpeg", "bmp", "tif", "tiff", "ppm", "pgm", "pnm", "webp"};
    return e;
}

/// The number at the end of a file's stem ("b00247" -> 247, "hand_segmented_00247" -> 247).
inline std::optional<int> trailing_number(const fs::path& p)
{
    const std::string stem = p.stem().string();
    std::size_t b = stem.size();
    while (b > 0 && std::isdigit(static_cast<unsigned char>(stem[b - 1]))) --b;
    if (b == stem.size()) return std::nullopt;
    int n = 0;
    const auto res = std::from_chars(stem.data() + b, stem.data() + stem.size(), n);
    if (res.ec != std::errc()) return std::nullopt;
    return n;
}

/// Image files of a folder (hidden files skipped), sorted by name.
inline std::vector<fs::path> list_images(const fs::path& dir)
{
    std::vector<fs::path> out;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        if (!is_file(it->path())) continue;
        const std::string ext = lower(it->path().extension().string());
        if (ext.size() < 2) continue;
        const auto& exts = image_exts();
        if (std::find(exts.begin(), exts.end(), ext.substr(1)) == exts.end()) continue;
        out.push_back(it->path());
    }
    if (ec) fail("cannot list folder " + dir.string() + ": " + ec.message());
    std::sort(out.begin(), out.end());
    return out;
}

/// number -> image of a folder, by trailing number; throws on duplicates or unnumbered files.
inline std::map<int, fs::path> list_by_trailing_number(const fs::path& dir, const char* what)
{
    std::map<int, fs::path> out;
    for (const fs::path& p : list_images(dir)) {
        const auto n = trailing_number(p);
        if (!n)
            fail(std::string(what) + " file " + p.string() +
                 " has no frame number at the end of its name; expected names like name000123.png");
        const auto [pos, inserted] = out.emplace(*n, p);
        if (!inserted)
            fail("two " + std::string(what) + " files in " + dir.string() + " carry frame number " +
                 std::to_string(*n) + ": " + pos->second.filename().string() + " and " + p.filename().string());
    }
    return out;
}

}  // namespace detail

// ---------------------------------------------------------------------------
// Sequences of image files (sbm, cdnet, folder)
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// Video files
// ---------------------------------------------------------------------------

/// A video file through cv::VideoCapture; frames numbered from 0. Reading in
/// order is cheap; reading backwards reopens the file and skips forward.
class VideoSequence : public Sequence {
public:
    explicit VideoSequence(const fs::path& file) : file_(file)
    {
        path_ = file;
        if (!detail::is_file(file)) detail::fail("video file " + file.string() + " does not exist");
        open();
        double declared = cap_.get(cv::CAP_PROP_FRAME_COUNT);
        int count = 0;
        if (std::isfinite(declared) && declared >= 1.0 && declared < 2147483647.0) {
            count = static_cast<int>(std::lround(declared));
        } else {
            while (cap_.grab()) ++count;
            open();
        }
        if (count == 0) detail::fail("video file " + file.string() + " holds no frames");
        std::vector<int> numbers(static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i) numbers[static_cast<std::size_t>(i)] = i;
        set_numbers(std::move(numbers));
        const FrameData first = read(0);
        size_ = first.colour.size();
        fps_ = cap_.get(cv::CAP_PROP_FPS);
    }

    std::string kind() const override { return "video"; }
    bool has_ground_truth(int) const override { return false; }
    /// Frames per second the file declares (0 if unknown).
    double fps() const { return fps_; }

    FrameData read(int index) override
    {
        check_index(index);
        if (index < next_) open();
        while (next_ < index) {
            if (!cap_.grab()) ended_early();
            ++next_;
        }
        cv::Mat m;
        if (!cap_.read(m) || m.empty()) ended_early();
        ++next_;
        FrameData d;
        d.index = index;
        d.number = index;
        d.colour = detail::to_colour(m, file_);
        if (!size_.empty() && d.colour.size() != size_)
            detail::fail("frame " + std::to_string(index) + " of video " + file_.string() + " is " +
                         detail::size_text(d.colour.size()) + ", but its first frame is " + detail::size_text(size_));
        return d;
    }

private:
    void open()
    {
        cap_.release();
        // FFmpeg first, for the same decoder on every machine that has it; then
        // whatever other backend OpenCV offers.
        bool opened = false;
        if (cv::videoio_registry::hasBackend(cv::CAP_FFMPEG)) opened = cap_.open(file_.string(), cv::CAP_FFMPEG);
        if (!opened) opened = cap_.open(file_.string(), cv::CAP_ANY);
        if (!opened)
            detail::fail("cannot open " + file_.string() + " as a video (cv::VideoCapture refused it)");
        next_ = 0;
    }
    [[noreturn]] void ended_early() const
    {
        detail::fail("video " + file_.string() + " ended after " + std::to_string(next_) + " frames, but declares " +
                     std::to_string(frame_count()));
    }

    fs::path file_;
    cv::VideoCapture cap_;
    int next_ = 0;
    double fps_ = 0.0;
};

inline std::unique_ptr<Sequence> open_video(const fs::path& file)
{
    return std::make_unique<VideoSequence>(file);
}

// ---------------------------------------------------------------------------
// Auto-detection
// ---------------------------------------------------------------------------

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
