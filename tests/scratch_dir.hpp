// tests/scratch_dir.hpp - a test program's own scratch folder.
#pragma once

#include <unistd.h>

#include <filesystem>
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

}  // namespace xcheck
