// rgbdgmm/opencv/calibration.hpp - read and write a Calibration as YAML (or
// XML/JSON: cv::FileStorage picks the format from the file name) through
// OpenCV's cv::FileStorage.
//
// File layout (what write_calibration produces; read_calibration also
// accepts "color" for "colour" and plain number lists for the matrices):
//
//   %YAML:1.0
//   ---
//   depth_unit_mm: 1.
//   depth:
//      width: 640
//      height: 480
//      fx: 5.9421434211923247e+02
//      fy: ...   cx: ...   cy: ...
//      k1: ...   k2: ...   p1: ...   p2: ...   k3: ...
//   colour:
//      (same fields)
//   rotation: !!opencv-matrix          # depth -> colour, P_c = R P_d + t
//      rows: 3
//      cols: 3
//      dt: d
//      data: [ r00, r01, r02, r10, r11, r12, r20, r21, r22 ]
//   translation: !!opencv-matrix       # metres
//      rows: 3
//      cols: 1
//      dt: d
//      data: [ tx, ty, tz ]
//
// Errors: std::runtime_error for a path that is not a regular file (a folder,
// a device: "... is not a regular file (a folder)"), a file that cannot be
// opened or parsed, an empty one, a key given twice, a missing field, a field
// of the wrong type/shape, or an integer literal that cv::FileStorage would
// misread (see misread_integer); std::invalid_argument for well-formed values
// that fail rgbdgmm::validate (say a negative focal length). Every message
// names the file and the field.
#pragma once

#include <rgbdgmm/calibration.hpp>
#include <rgbdgmm/file_check.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rgbdgmm {

namespace detail {

/// An integer literal cv::FileStorage reads as another number.
struct MisreadInteger {
    int line = 0;         ///< 1-based
    std::string key;      ///< the key it is the value of, "" where none is on its line
    std::string literal;  ///< as written
    bool octal = false;   ///< within int's range, but a leading 0 makes it octal
};

inline bool fs_separator(char c) { return c != '\0' && (std::isspace(static_cast<unsigned char>(c)) || std::strchr(",:[]{}<>#", c)); }

/// The key a value at `pos` belongs to, from its line: the XML tag open
/// before it, else the name before the last ':' (YAML, JSON).
inline std::string fs_key_before(const std::string& text, std::size_t line_start, std::size_t pos)
{
    const std::string line = text.substr(line_start, pos - line_start);
    const std::size_t lt = line.rfind('<');
    if (lt != std::string::npos && lt + 1 < line.size() && line[lt + 1] != '/') {
        std::size_t end = lt + 1;
        while (end < line.size() && line[end] != '>' && !std::isspace(static_cast<unsigned char>(line[end]))) ++end;
        return line.substr(lt + 1, end - lt - 1);
    }
    const std::size_t colon = line.rfind(':');
    if (colon == std::string::npos) return "";
    const std::size_t open = line.find_last_of(",{[", colon);
    std::string key = line.substr(open == std::string::npos ? 0 : open + 1, colon - (open == std::string::npos ? 0 : open + 1));
    const std::size_t a = key.find_first_not_of(" \t\"'-"), b = key.find_last_not_of(" \t\"'");
    return a == std::string::npos ? "" : key.substr(a, b - a + 1);
}

/// Whether cv::FileStorage reads token `t` as another integer: it keeps
/// integers as int, wrapping larger literals (4294967796 reads as 500,
/// 0x1FFFFFFFF as -1), and reads a leading 0 as octal (0500 is 320).
inline std::optional<bool> fs_misread(const std::string& t)
{
    const std::size_t k = (t[0] == '+' || t[0] == '-') ? 1 : 0;
    const bool negative = t[0] == '-';
    const bool hex = t.size() > k + 2 && t[k] == '0' && (t[k + 1] == 'x' || t[k + 1] == 'X');
    const std::size_t first = hex ? k + 2 : k;
    if (first >= t.size()) return std::nullopt;
    for (std::size_t i = first; i < t.size(); ++i)
        if (!(hex ? std::isxdigit(static_cast<unsigned char>(t[i])) : std::isdigit(static_cast<unsigned char>(t[i]))))
            return std::nullopt;
    const std::size_t nonzero = std::min(t.find_first_not_of('0', first), t.size());
    const std::string digits = t.substr(nonzero);
    const std::uint64_t limit = negative ? 2147483648u : 2147483647u;
    if (digits.size() > (hex ? 8u : 10u) || std::stoull("0" + digits, nullptr, hex ? 16 : 10) > limit) return false;
    if (!hex && nonzero > first && digits.find_first_of("89") == std::string::npos &&
        std::stoull("0" + digits, nullptr, 8) != std::stoull("0" + digits, nullptr, 10))
        return true;
    return std::nullopt;
}

/// The first integer literal in a cv::FileStorage text (YAML, JSON or XML)
/// that would be read as another number, outside quotes and comments.
inline std::optional<MisreadInteger> misread_integer(const std::string& text)
{
    int line = 1;
    std::size_t line_start = 0;
    const auto skip_to = [&](std::size_t end, std::size_t from) {
        for (std::size_t j = from; j < end && j < text.size(); ++j)
            if (text[j] == '\n') {
                ++line;
                line_start = j + 1;
            }
        return std::min(end, text.size());
    };
    for (std::size_t i = 0; i < text.size();) {
        const char c = text[i];
        if (c == '"' || c == '\'') {
            std::size_t end = i + 1;
            while (end < text.size() && text[end] != c) end += (c == '"' && text[end] == '\\') ? 2 : 1;
            i = skip_to(end + 1, i);
        } else if (c == '#' && (i == line_start || std::isspace(static_cast<unsigned char>(text[i - 1])))) {
            i = skip_to(text.find('\n', i), i);
        } else if (text.compare(i, 4, "<!--") == 0) {
            const std::size_t end = text.find("-->", i);
            i = skip_to(end == std::string::npos ? text.size() : end + 3, i);
        } else if (fs_separator(c)) {
            i = skip_to(i + 1, i);
        } else {
            std::size_t end = i;
            while (end < text.size() && !fs_separator(text[end])) ++end;
            const std::string token = text.substr(i, end - i);
            if (const std::optional<bool> octal = fs_misread(token))
                return MisreadInteger{line, fs_key_before(text, line_start, i), token, *octal};
            i = end;
        }
    }
    return std::nullopt;
}

/// What is wrong with a misread literal, for a message; `range` is the
/// key's allowed range where it is an integer key, else "".
inline std::string misread_message(const MisreadInteger& m, const std::string& range)
{
    std::string what = (m.key.empty() ? std::string("a value") : "'" + m.key + "'") + " on line " +
                       std::to_string(m.line) + " = " + m.literal;
    if (m.octal) return what + ": a leading 0 makes cv::FileStorage read it as octal; write it without one";
    if (!range.empty()) return what + " is out of range: expected an integer in " + range;
    return what + " is beyond the integers cv::FileStorage holds ([-2147483648, 2147483647]); write a real "
                  "value with a decimal point";
}

/// Why a text must not reach cv::FileStorage, or "": OpenCV 4.6's XML
/// parser reads past the end of a text that stops right after an
/// attribute's '=' (found by tests/test_fuzz_yaml.cpp) and treats a NUL byte
/// as that end.
inline std::string filestorage_hazard(const std::string& text)
{
    if (text.find('\0') != std::string::npos) return "contains a NUL byte: it is not a text file";
    const std::size_t last = text.find_last_not_of(" \t\r\n");
    if (last != std::string::npos && text[last] == '=')
        return "ends right after '=' (an unfinished attribute, which OpenCV's parser cannot read safely)";
    return "";
}

/// The text of a cv::FileStorage file, for the checks above; empty for a
/// compressed one (".gz"), which only OpenCV can read.
inline std::string file_text(const std::string& path)
{
    if (path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0) return "";
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

/// Whether a cv::FileStorage text holds nothing: only blank lines, '#'
/// comments, a "%YAML" directive and document markers. OpenCV answers such a
/// file with an assertion ("buf") or "Input file is invalid".
inline bool filestorage_text_is_blank(const std::string& text)
{
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::size_t a = text.find_first_not_of(" \t\r", start);
        if (a < end) {
            const std::size_t b = text.find_last_not_of(" \t\r", end - 1);
            const std::string line = text.substr(a, b - a + 1);
            if (line[0] != '#' && line.compare(0, 5, "%YAML") != 0 && line != "---" && line != "...") return false;
        }
        start = end + 1;
    }
    return true;
}

/// The first key of a mapping (at any depth) that appears twice in it, as a
/// dotted path ("depth.fx"; "rotation.data[2].x" inside lists), or "".
/// cv::FileStorage keeps both and looks up the first, so a file that says
/// two things about one key would be read silently as one of them.
inline std::string repeated_key(const cv::FileNode& node, const std::string& where = "")
{
    if (!node.isMap() && !node.isSeq()) return "";
    std::vector<std::string> seen;
    std::size_t index = 0;
    for (cv::FileNodeIterator it = node.begin(); it != node.end(); ++it, ++index) {
        const cv::FileNode n = *it;
        std::string at;
        if (node.isMap()) {
            const std::string name = n.name();
            at = where.empty() ? name : where + "." + name;
            if (std::find(seen.begin(), seen.end(), name) != seen.end()) return at;
            seen.push_back(name);
        } else {
            at = where + "[" + std::to_string(index) + "]";
        }
        const std::string inner = repeated_key(n, at);
        if (!inner.empty()) return inner;
    }
    return "";
}

struct YamlReader {
    const std::string& path;

    [[noreturn]] void fail(const std::string& field, const std::string& what) const
    {
        throw std::runtime_error("rgbdgmm: calibration file '" + path + "': field '" + field + "' " + what);
    }

    cv::FileNode require(const cv::FileNode& parent, const std::string& prefix, const char* name) const
    {
        const std::string field = prefix.empty() ? std::string(name) : prefix + "." + name;
        if (!parent.isMap()) fail(prefix, "must be a mapping");
        cv::FileNode n = parent[name];
        if (n.empty() || n.isNone()) fail(field, "is missing");
        return n;
    }

    double number(const cv::FileNode& n, const std::string& field) const
    {
        if (!n.isInt() && !n.isReal()) fail(field, "must be a number");
        return n.isInt() ? static_cast<double>(static_cast<int>(n)) : static_cast<double>(n);
    }

    double number(const cv::FileNode& parent, const std::string& prefix, const char* name) const
    {
        return number(require(parent, prefix, name), prefix.empty() ? std::string(name) : prefix + "." + name);
    }

    int integer(const cv::FileNode& parent, const std::string& prefix, const char* name) const
    {
        const std::string field = prefix + "." + name;
        cv::FileNode n = require(parent, prefix, name);
        if (!n.isInt()) fail(field, "must be an integer");
        return static_cast<int>(n);
    }

    // An !!opencv-matrix of the given shape, or a flat list of rows*cols numbers.
    cv::Mat matrix(const cv::FileNode& root, const char* name, int rows, int cols) const
    {
        cv::FileNode n = require(root, "", name);
        const std::string shape = std::to_string(rows) + "x" + std::to_string(cols);
        cv::Mat m;
        if (n.isSeq()) {
            if (static_cast<int>(n.size()) != rows * cols)
                fail(name, "must list " + std::to_string(rows * cols) + " numbers, has " + std::to_string(n.size()));
            m.create(rows, cols, CV_64F);
            for (int k = 0; k < rows * cols; ++k)
                m.at<double>(k / cols, k % cols) = number(n[k], std::string(name) + "[" + std::to_string(k) + "]");
            return m;
        }
        if (!n.isMap()) fail(name, "must be a " + shape + " matrix");
        try {
            n >> m;
        } catch (const cv::Exception& e) {
            fail(name, "is not a valid matrix (" + e.msg + ")");
        }
        if (m.empty() || m.channels() != 1) fail(name, "must be a " + shape + " matrix");
        if (m.rows * m.cols == rows * cols && (m.rows == 1 || m.cols == 1) && (rows == 1 || cols == 1))
            m = m.reshape(1, rows);  // accept a 1x3 translation as well as 3x1
        if (m.rows != rows || m.cols != cols)
            fail(name, "must be a " + shape + " matrix, is " + std::to_string(m.rows) + "x" + std::to_string(m.cols));
        cv::Mat d;
        m.convertTo(d, CV_64F);
        return d;
    }

    Intrinsics intrinsics(const cv::FileNode& n, const std::string& prefix) const
    {
        if (!n.isMap()) fail(prefix, "must be a mapping of width, height, fx, fy, cx, cy, k1, k2, p1, p2, k3");
        Intrinsics in;
        in.width = integer(n, prefix, "width");
        in.height = integer(n, prefix, "height");
        in.fx = number(n, prefix, "fx");
        in.fy = number(n, prefix, "fy");
        in.cx = number(n, prefix, "cx");
        in.cy = number(n, prefix, "cy");
        in.k1 = number(n, prefix, "k1");
        in.k2 = number(n, prefix, "k2");
        in.p1 = number(n, prefix, "p1");
        in.p2 = number(n, prefix, "p2");
        in.k3 = number(n, prefix, "k3");
        return in;
    }
};

inline void write_intrinsics(cv::FileStorage& fs, const char* name, const Intrinsics& in)
{
    fs << name << "{";
    fs << "width" << in.width << "height" << in.height;
    fs << "fx" << in.fx << "fy" << in.fy << "cx" << in.cx << "cy" << in.cy;
    fs << "k1" << in.k1 << "k2" << in.k2 << "p1" << in.p1 << "p2" << in.p2 << "k3" << in.k3;
    fs << "}";
}

}  // namespace detail

/// Reads a calibration file written by write_calibration (or by hand in the
/// same layout) and validates it. See the header comment for the errors.
inline Calibration read_calibration(const std::string& path)
{
    const std::string in = "rgbdgmm: calibration file '" + path + "'";
    const char* expected = "expected depth_unit_mm, depth, colour, rotation and translation";
    const std::string problem = detail::input_file_problem(path);
    if (!problem.empty()) throw std::runtime_error(in + " " + problem);
    std::error_code size_ec;  // also a compressed file, whose text only OpenCV reads
    const bool no_bytes = std::filesystem::file_size(path, size_ec) == 0 && !size_ec;
    const std::string text = detail::file_text(path);
    if (no_bytes || (!text.empty() && detail::filestorage_text_is_blank(text)))
        throw std::runtime_error(in + " is empty; " + expected);
    const std::string hazard = detail::filestorage_hazard(text);
    if (!hazard.empty()) throw std::runtime_error("rgbdgmm: calibration file '" + path + "' " + hazard);
    if (const std::optional<detail::MisreadInteger> bad = detail::misread_integer(text)) {
        const bool side = bad->key == "width" || bad->key == "height";
        throw std::runtime_error("rgbdgmm: calibration file '" + path + "': " +
                                 detail::misread_message(*bad, side ? "[1, " + std::to_string(max_image_side) + "]" : ""));
    }
    cv::FileStorage fs;
    try {
        if (!fs.open(path, cv::FileStorage::READ))
            throw std::runtime_error("rgbdgmm: cannot open calibration file '" + path + "'");
    } catch (const cv::Exception& e) {
        throw std::runtime_error("rgbdgmm: cannot parse calibration file '" + path + "': " + e.msg);
    }
    const detail::YamlReader r{path};
    const cv::FileNode root = fs.root();
    if (root.isNone() || (root.isMap() && root.size() == 0)) throw std::runtime_error(in + " is empty; " + expected);
    if (!root.isMap()) throw std::runtime_error(in + " has no top-level mapping; " + expected);
    const std::string twice = detail::repeated_key(root);
    if (!twice.empty()) throw std::runtime_error(in + ": key '" + twice + "' is given twice");
    const auto given = [&](const char* key) { return !root[key].empty() && !root[key].isNone(); };
    if (given("colour") && given("color"))
        throw std::runtime_error(in + ": both colour and color are given; expected one of them");

    Calibration c;
    c.depth = r.intrinsics(r.require(root, "", "depth"), "depth");
    const cv::FileNode colour = root["colour"];
    if (!colour.empty() && !colour.isNone())
        c.colour = r.intrinsics(colour, "colour");
    else if (!root["color"].empty() && !root["color"].isNone())
        c.colour = r.intrinsics(root["color"], "color");
    else
        r.fail("colour", "is missing");

    const cv::Mat R = r.matrix(root, "rotation", 3, 3);
    const cv::Mat t = r.matrix(root, "translation", 3, 1);
    for (int k = 0; k < 9; ++k) c.rotation(k / 3, k % 3) = R.at<double>(k / 3, k % 3);
    for (int k = 0; k < 3; ++k) c.translation(k) = t.at<double>(k, 0);
    c.depth_unit_mm = r.number(root, "", "depth_unit_mm");

    try {
        validate(c);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(e.what()) + " (in calibration file '" + path + "')");
    }
    return c;
}

namespace detail {
/// A calibration's fields into an open FileStorage.
inline void write_calibration_fields(cv::FileStorage& fs, const Calibration& c)
{
    fs << "depth_unit_mm" << c.depth_unit_mm;
    write_intrinsics(fs, "depth", c.depth);
    write_intrinsics(fs, "colour", c.colour);
    cv::Mat R(3, 3, CV_64F), t(3, 1, CV_64F);
    for (int k = 0; k < 9; ++k) R.at<double>(k / 3, k % 3) = c.rotation(k / 3, k % 3);
    for (int k = 0; k < 3; ++k) t.at<double>(k, 0) = c.translation(k);
    fs << "rotation" << R << "translation" << t;
}
}  // namespace detail

/// Writes a calibration (validated first) so that read_calibration returns
/// the same numbers: doubles are printed with 17 significant digits.
inline void write_calibration(const std::string& path, const Calibration& c)
{
    validate(c);
    cv::FileStorage fs;
    try {
        if (!fs.open(path, cv::FileStorage::WRITE))
            throw std::runtime_error("rgbdgmm: cannot write calibration file '" + path + "'");
    } catch (const cv::Exception& e) {
        throw std::runtime_error("rgbdgmm: cannot write calibration file '" + path + "': " + e.msg);
    }
    detail::write_calibration_fields(fs, c);
    fs.release();
}

/// The text write_calibration writes, as YAML.
inline std::string calibration_yaml(const Calibration& c)
{
    validate(c);
    cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    detail::write_calibration_fields(fs, c);
    return fs.releaseAndGetString();
}

}  // namespace rgbdgmm
