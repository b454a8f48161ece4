// rgbdgmm/file_check.hpp - what is wrong with a path given as a file to read
// or write, in the words every reader and writer uses: an empty path, no such
// file, or something that is not a regular file (a folder, a device, a pipe).
// A folder or /dev/null would otherwise surface as "no such file", a parser's
// assertion or a failed rename.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace rgbdgmm::detail {

/// What a path that is not a regular file is, for a message.
inline const char* file_kind(const std::filesystem::file_status& st)
{
    namespace fs = std::filesystem;
    switch (st.type()) {
    case fs::file_type::directory: return "a folder";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::fifo: return "a pipe";
    case fs::file_type::socket: return "a socket";
    default: return "not a file";
    }
}

inline const char* empty_path_problem() { return "is an empty path; expected a file name"; }

/// Why `path` cannot be read as a file, or "" where it is a regular file
/// (links followed): "is an empty path; ...", "does not exist (no such
/// file)", or "is not a regular file (a folder)" and the like, worded to
/// follow the path.
inline std::string input_file_problem(const std::string& path)
{
    if (path.empty()) return empty_path_problem();
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (st.type() == std::filesystem::file_type::none) return "cannot be examined (" + ec.message() + ")";
    if (!std::filesystem::exists(st)) return "does not exist (no such file)";
    if (std::filesystem::is_regular_file(st)) return "";
    return std::string("is not a regular file (") + file_kind(st) + ")";
}

/// Why `path` cannot be written as a regular file, or "": an empty path, or
/// something that exists and is not a regular file (a rename or truncation
/// would replace the folder or device itself, or write nowhere).
inline std::string output_file_problem(const std::string& path)
{
    if (path.empty()) return empty_path_problem();
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(st) || std::filesystem::is_regular_file(st)) return "";
    return std::string("exists and is not a regular file (") + file_kind(st) + ")";
}

}  // namespace rgbdgmm::detail
