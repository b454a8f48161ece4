// rgbdgmm/io/decode.hpp - decoding and checking single files for the readers:
// images converted to the formats FrameData promises (frame_sequence.hpp), an
// image header's size checked before OpenCV allocates it, and temporalROI.txt.
// Every failure throws std::runtime_error through detail::fail.
#pragma once

#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/io/frame_sequence.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace rgbdgmm::io::detail {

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

}  // namespace rgbdgmm::io::detail
