// rgbdgmm/io/listing.hpp - finding a sequence's frames in a folder: files named
// <prefix><digits>.<ext> (the SBM-RGBD and CDnet layouts) or any image files
// matched by the number at the end of their names (plain folders).
#pragma once

#include <rgbdgmm/io/decode.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

namespace rgbdgmm::io::detail {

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

}  // namespace rgbdgmm::io::detail
