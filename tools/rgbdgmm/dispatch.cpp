// The run-time half of the dispatch: names, and the choice of the backend
// from rgbdgmm::BuiltBackends.
#include "dispatch.hpp"

#include <rgbdgmm/backend_list.hpp>
#include <rgbdgmm/backends/all.hpp>
#include <rgbdgmm/fusion_list.hpp>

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

Modality parse_modality(const std::string& s)
{
    for (Modality m : {Modality::rgb, Modality::depth, Modality::fused, Modality::augmented})
        if (s == to_string(m)) return m;
    throw std::invalid_argument("--modality '" + s + "': expected rgb, depth, fused or augmented");
}

std::vector<std::string> built_backends() { return rgbdgmm::backend_names<rgbdgmm::BuiltBackends>(); }

std::vector<std::string> backends_taking_threads()
{
    std::vector<std::string> out;
    rgbdgmm::for_each_backend<rgbdgmm::BuiltBackends>([&](auto tag) {
        using Backend = typename decltype(tag)::type;
        if (rgbdgmm::has_thread_count<Backend>::value) out.push_back(Backend::name);
    });
    return out;
}

std::string parse_backend(const std::string& s)
{
    if (!rgbdgmm::has_backend<rgbdgmm::BuiltBackends>(s))
        throw std::invalid_argument("--backend '" + s + "': not built into this tool (built: " +
                                    rgbdgmm::backend_names_text<rgbdgmm::BuiltBackends>() + ")");
    return s;
}

bool needs_depth(Modality m) { return m != Modality::rgb; }
bool needs_colour(Modality m) { return m != Modality::depth; }

std::vector<std::string> fusion_names() { return rgbdgmm::fusion_rule_names<rgbdgmm::BuiltInFusionRules>(); }

std::string default_fusion_name() { return rgbdgmm::DefaultFusionRule::name; }

std::unique_ptr<AnySegmenter> make_segmenter(const SegmenterSpec& spec)
{
    return rgbdgmm::with_backend<rgbdgmm::BuiltBackends>(spec.backend, [&](auto tag) {
        return make_on<typename decltype(tag)::type>(spec);
    });
}

}  // namespace rgbdgmm_tool
