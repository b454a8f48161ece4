// The run-time half of the dispatch: names, and the switch on the backend.
#include "dispatch.hpp"

#include "fusion_rules.hpp"

#include <stdexcept>

namespace rgbdgmm_tool {

const char* to_string(Modality m)
{
    switch (m) {
    case Modality::rgb: return "rgb";
    case Modality::depth: return "depth";
    case Modality::fused: return "fused";
    case Modality::augmented: return "augmented";
    }
    return "?";
}

const char* to_string(BackendKind b)
{
    switch (b) {
    case BackendKind::scalar: return "scalar";
    case BackendKind::threaded: return "threaded";
    case BackendKind::opencl: return "opencl";
    }
    return "?";
}

Modality parse_modality(const std::string& s)
{
    for (Modality m : {Modality::rgb, Modality::depth, Modality::fused, Modality::augmented})
        if (s == to_string(m)) return m;
    throw std::invalid_argument("--modality '" + s + "': expected rgb, depth, fused or augmented");
}

std::vector<BackendKind> built_backends()
{
    std::vector<BackendKind> out{BackendKind::scalar};
#ifdef RGBDGMM_TOOL_HAVE_THREADED
    out.push_back(BackendKind::threaded);
#endif
#ifdef RGBDGMM_TOOL_HAVE_OPENCL
    out.push_back(BackendKind::opencl);
#endif
    return out;
}

BackendKind parse_backend(const std::string& s)
{
    std::string names;
    for (BackendKind b : built_backends()) {
        if (s == to_string(b)) return b;
        names += (names.empty() ? "" : ", ") + std::string(to_string(b));
    }
    for (BackendKind b : {BackendKind::scalar, BackendKind::threaded, BackendKind::opencl})
        if (s == to_string(b))
            throw std::invalid_argument("--backend " + s + ": not built into this tool (built: " + names + ")");
    throw std::invalid_argument("--backend '" + s + "': expected one of " + names);
}

bool needs_depth(Modality m) { return m != Modality::rgb; }
bool needs_colour(Modality m) { return m != Modality::depth; }

std::vector<int> mixture_counts() { return {3, 5}; }

namespace {
template <class... Rules>
std::vector<std::string> names_of(RuleList<Rules...>)
{
    return {std::string(Rules::name)...};
}
}  // namespace

std::vector<std::string> fusion_names() { return names_of(FusionRules{}); }

std::string default_fusion_name() { return default_fusion; }

std::unique_ptr<AnySegmenter> make_segmenter(const SegmenterSpec& spec)
{
    switch (spec.backend) {
    case BackendKind::scalar: return make_scalar(spec);
#ifdef RGBDGMM_TOOL_HAVE_THREADED
    case BackendKind::threaded: return make_threaded(spec);
#endif
#ifdef RGBDGMM_TOOL_HAVE_OPENCL
    case BackendKind::opencl: return make_opencl(spec);
#endif
    default: break;
    }
    throw std::invalid_argument(std::string("backend ") + to_string(spec.backend) + " is not built into this tool");
}

}  // namespace rgbdgmm_tool
