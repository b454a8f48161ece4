#include "common.hpp"

#include "cli.hpp"

#include <rgbdgmm/eval/metrics.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rgbdgmm_tool {

Progress::Progress(std::string label, int total, bool enabled)
    : label_(std::move(label)), total_(total), active_(enabled && total > 0 && isatty(STDOUT_FILENO) == 1)
{
}

void Progress::update(int done)
{
    if (!active_) return;
    const int percent = static_cast<int>(100LL * done / total_);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    constexpr int width = 30;
    const int filled = width * percent / 100;
    std::printf("\r%s [%.*s%*s] %3d%% %d/%d", label_.c_str(), filled, "##############################",
                width - filled, "", percent, done, total_);
    std::fflush(stdout);
}

void Progress::finish()
{
    if (!active_) return;
    std::printf("\r\033[K");
    std::fflush(stdout);
    active_ = false;
}

cv::Mat binary_mask(const rgbdgmm::Plane<std::uint8_t>& mask)
{
    cv::Mat out(mask.height, mask.width, CV_8UC1);
    rgbdgmm::write_binary_mask(mask.data.data(), mask.width, mask.height, out.ptr<std::uint8_t>(0),
                               static_cast<std::ptrdiff_t>(out.step));
    return out;
}

void write_text(const fs::path& path, const std::string& text)
{
    rgbdgmm::eval::detail::write_file_atomically(path, text);
}

void make_dir(const fs::path& dir)
{
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw std::runtime_error("cannot create folder " + dir.string() + (ec ? ": " + ec.message() : std::string()));
}

std::string json_string(const std::string& s) { return rgbdgmm::eval::detail::json_string(s); }
std::string json_number(double v) { return rgbdgmm::eval::detail::json_number(v); }

std::string fixed3(double v)
{
    if (!std::isfinite(v)) return "n/a";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    return buf;
}

rgbdgmm::eval::GroundTruthRule ground_truth_rule(const std::string& option, rgbdgmm::io::Sequence& seq)
{
    using rgbdgmm::eval::GroundTruthRule;
    if (option == "cdnet") return GroundTruthRule::cdnet;
    if (option == "binary") return GroundTruthRule::binary;
    if (option != "auto") throw UsageError("--ground-truth '" + option + "': expected cdnet, binary or auto");
    for (int i = 0; i < seq.frame_count(); ++i) {
        if (!seq.has_ground_truth(i)) continue;
        const cv::Mat g = seq.read(i).ground_truth;
        for (int y = 0; y < g.rows; ++y) {
            const std::uint8_t* row = g.ptr<std::uint8_t>(y);
            for (int x = 0; x < g.cols; ++x)
                if (row[x] != 0 && row[x] != 50 && row[x] != 85 && row[x] != 170 && row[x] != 255)
                    return GroundTruthRule::binary;
        }
        return GroundTruthRule::cdnet;
    }
    return GroundTruthRule::cdnet;
}

void write_timing(const fs::path& path, const Timing& t)
{
    std::string s = "{\n";
    s += "  \"backend\": " + json_string(t.backend) + ",\n";
    s += "  \"modality\": " + json_string(t.modality) + ",\n";
    s += "  \"fusion\": " + json_string(t.fusion) + ",\n";
    s += "  \"mixtures\": " + std::to_string(t.mixtures) + ",\n";
    s += "  \"spatial_window\": " + std::to_string(t.spatial_window) + ",\n";
    s += "  \"spatial_keep\": " + std::to_string(t.spatial_keep) + ",\n";
    s += "  \"width\": " + std::to_string(t.width) + ",\n";
    s += "  \"height\": " + std::to_string(t.height) + ",\n";
    s += "  \"frames\": " + std::to_string(t.frames) + ",\n";
    s += "  \"seconds\": " + json_number(t.seconds) + ",\n";
    s += "  \"fps\": " + json_number(t.fps()) + "\n}\n";
    write_text(path, s);
}

}  // namespace rgbdgmm_tool
