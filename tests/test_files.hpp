// tests/test_files.hpp - files for test programs: a scratch folder of their
// own, and a file's text.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace xcheck {

/// <temp>/<prefix><pid>, made empty on first use and removed when the
/// program ends; the same folder on every call.
inline const std::filesystem::path& scratch_dir(const std::string& prefix)
{
    struct Folder {
        std::filesystem::path path;
        explicit Folder(std::filesystem::path p) : path(std::move(p))
        {
            std::filesystem::remove_all(path);
            std::filesystem::create_directories(path);
        }
        ~Folder()
        {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Folder folder(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid())));
    return folder.path;
}

/// The whole of a file's bytes ("" where it cannot be read).
inline std::string read_text(const std::filesystem::path& p)
{
    std::ifstream f(p, std::ios::binary);
    std::ostringstream os;
    os << f.rdbuf();
    return os.str();
}

}  // namespace xcheck
