#include "params_file.hpp"

#include "cli.hpp"

#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/file_check.hpp>
#include <rgbdgmm/opencv/calibration.hpp>

#include <opencv2/core.hpp>

#include <climits>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

namespace rgbdgmm_tool {

namespace {

[[noreturn]] void bad(const std::string& path, const std::string& what)
{
    throw UsageError("--params " + path + ": " + what);
}

double number(const cv::FileNode& n, const std::string& path, const std::string& key)
{
    if (!n.isReal() && !n.isInt()) bad(path, key + " must be a number");
    return static_cast<double>(n);
}

/// The allowed range of an integer key (its name without the stream); none
/// for the other keys.
struct IntRange {
    int lo, hi;
    std::string text() const { return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]"; }
};
std::optional<IntRange> integer_range(const std::string& name)
{
    if (name == "history") return IntRange{1, INT_MAX};
    if (name == "shadowValue") return IntRange{1, 254};
    if (name == "spatialWindow") return IntRange{0, RGBDGMM_SPATIAL_MAX_WINDOW};
    if (name == "spatialKeep") return IntRange{0, 7};
    return std::nullopt;
}

/// A whole number in its key's range, checked as a double before it becomes
/// an int (history: 1e20 must not wrap). Literals beyond int's range never
/// get here: read_params_file refuses them from the text first.
int integer(const cv::FileNode& n, const std::string& path, const std::string& key)
{
    const double v = number(n, path, key);
    const IntRange r = *integer_range(n.name());
    if (!(v == std::floor(v) && v >= r.lo && v <= r.hi))
        bad(path, key + " = " + rgbdgmm::detail::number_text(v) + "; expected a whole number in " + r.text());
    return static_cast<int>(v);
}

bool boolean(const cv::FileNode& n, const std::string& path, const std::string& key)
{
    if (n.isInt()) {
        const int v = static_cast<int>(n);
        if (v == 0 || v == 1) return v == 1;
    } else if (n.isString()) {
        const std::string s = static_cast<std::string>(n);
        if (s == "true" || s == "True") return true;
        if (s == "false" || s == "False") return false;
    }
    bad(path, key + " must be 0, 1, true or false");
}

void read_mixture(const cv::FileNode& node, const std::string& path, const std::string& stream,
                  rgbdgmm::MixtureParams& p)
{
    if (!node.isMap()) bad(path, stream + " must be a mapping of parameter names to values");
    for (cv::FileNodeIterator it = node.begin(); it != node.end(); ++it) {
        const cv::FileNode n = *it;
        const std::string name = n.name();
        const std::string key = stream + "." + name;
        if (name == "history") p.history = integer(n, path, key);
        else if (name == "varThreshold") p.varThreshold = number(n, path, key);
        else if (name == "varThresholdGen") p.varThresholdGen = number(n, path, key);
        else if (name == "backgroundRatio") p.backgroundRatio = number(n, path, key);
        else if (name == "varInit") p.varInit = number(n, path, key);
        else if (name == "varMin") p.varMin = number(n, path, key);
        else if (name == "varMax") p.varMax = number(n, path, key);
        else if (name == "complexityReductionThreshold") p.complexityReductionThreshold = number(n, path, key);
        else if (name == "detectShadows") p.detectShadows = boolean(n, path, key);
        else if (name == "shadowValue") p.shadowValue = integer(n, path, key);
        else if (name == "shadowThreshold") p.shadowThreshold = number(n, path, key);
        else if (name == "noiseCoefficient") p.noiseCoefficient = number(n, path, key);
        else bad(path, "unknown key " + key + " (see 'rgbdgmm params')");
    }
}

}  // namespace

rgbdgmm::Params read_params_file(const std::string& path)
{
    const std::string in = "--params '" + path + "'";
    const std::string problem = rgbdgmm::detail::input_file_problem(path);
    if (!problem.empty()) throw UsageError(in + " " + problem);
    // An empty file is a mistake more likely than a wish for the defaults.
    const std::string empty =
        in + " is empty; expected a mapping of some of learningRate, augmentedDepthScale, spatialWindow, spatialKeep, colour, depth "
             "(see 'rgbdgmm params')";
    std::error_code ec;
    const bool no_bytes = std::filesystem::file_size(path, ec) == 0 && !ec;
    const std::string text = rgbdgmm::detail::file_text(path);
    if (no_bytes || (!text.empty() && rgbdgmm::detail::filestorage_text_is_blank(text))) throw UsageError(empty);
    const std::string hazard = rgbdgmm::detail::filestorage_hazard(text);
    if (!hazard.empty()) bad(path, hazard);
    if (const auto wrapped = rgbdgmm::detail::misread_integer(text)) {
        const std::optional<IntRange> r = integer_range(wrapped->key);
        bad(path, rgbdgmm::detail::misread_message(*wrapped, r ? r->text() : ""));
    }
    rgbdgmm::Params p;
    try {
        cv::FileStorage fs(path, cv::FileStorage::READ);
        if (!fs.isOpened()) bad(path, "cannot be read as a YAML/JSON/XML cv::FileStorage file");
        const cv::FileNode root = fs.root();
        if (root.isNone() || (root.isMap() && root.size() == 0)) throw UsageError(empty);
        if (!root.isMap()) bad(path, "the top level must be a mapping (see 'rgbdgmm params')");
        const std::string twice = rgbdgmm::detail::repeated_key(root);
        if (!twice.empty()) bad(path, twice + " is given twice");
        if (!root["colour"].empty() && !root["color"].empty())
            bad(path, "both colour and color are given (two names of one mapping); expected one of them");
        for (cv::FileNodeIterator it = root.begin(); it != root.end(); ++it) {
            const cv::FileNode n = *it;
            const std::string name = n.name();
            if (name == "learningRate") p.learningRate = number(n, path, name);
            else if (name == "augmentedDepthScale") p.augmentedDepthScale = number(n, path, name);
            else if (name == "spatialWindow") p.spatialWindow = integer(n, path, name);
            else if (name == "spatialKeep") p.spatialKeep = integer(n, path, name);
            else if (name == "colour" || name == "color") read_mixture(n, path, "colour", p.colour);
            else if (name == "depth") read_mixture(n, path, "depth", p.depth);
            else bad(path, "unknown key " + name + " (see 'rgbdgmm params')");
        }
    } catch (const cv::Exception& e) {
        std::string msg = e.err.empty() ? std::string(e.what()) : e.err;
        for (char& c : msg)
            if (c == '\n') c = ' ';
        bad(path, "cannot be parsed: " + msg);
    }
    try {
        rgbdgmm::validate(p);
    } catch (const std::invalid_argument& e) {
        bad(path, e.what());
    }
    return p;
}

namespace {
std::string num(double v) { return rgbdgmm::eval::detail::json_number(v); }

void mixture_yaml(std::ostringstream& os, const char* stream, const rgbdgmm::MixtureParams& m)
{
    os << stream << ":\n"
       << "   history: " << m.history << "\n"
       << "   varThreshold: " << num(m.varThreshold) << "\n"
       << "   varThresholdGen: " << num(m.varThresholdGen) << "\n"
       << "   backgroundRatio: " << num(m.backgroundRatio) << "\n"
       << "   varInit: " << num(m.varInit) << "\n"
       << "   varMin: " << num(m.varMin) << "\n"
       << "   varMax: " << num(m.varMax) << "\n"
       << "   complexityReductionThreshold: " << num(m.complexityReductionThreshold) << "\n"
       << "   detectShadows: " << (m.detectShadows ? 1 : 0) << "\n"
       << "   shadowValue: " << m.shadowValue << "\n"
       << "   shadowThreshold: " << num(m.shadowThreshold) << "\n"
       << "   noiseCoefficient: " << num(m.noiseCoefficient) << "\n";
}
}  // namespace

std::string params_yaml(const rgbdgmm::Params& p)
{
    std::ostringstream os;
    os << "%YAML:1.0\n---\n"
       << "# rgbdgmm parameters (--params FILE); every key is optional, missing ones keep these defaults.\n"
       << "learningRate: " << num(p.learningRate) << "\n"
       << "augmentedDepthScale: " << num(p.augmentedDepthScale) << "\n"
       << "# 0: the default (" << rgbdgmm::rgbd_spatial_window << " for --modality fused, else 1 = off)\n"
       << "spatialWindow: " << p.spatialWindow << "\n"
       << "# 0: the default (" << rgbdgmm::rgbd_spatial_keep << " for --modality fused, else " << rgbdgmm::median_spatial_keep
       << ", the median)\n"
       << "spatialKeep: " << p.spatialKeep << "\n";
    mixture_yaml(os, "colour", p.colour);
    mixture_yaml(os, "depth", p.depth);
    return os.str();
}

}  // namespace rgbdgmm_tool
