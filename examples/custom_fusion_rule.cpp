// A fusion rule of your own, written once with RGBDGMM_FUSION_RULE and run on
// every backend built in (scalar, threaded, OpenCL): the fused masks and the
// whole model agree byte for byte after every frame.
//
//   build/examples/custom_fusion_rule [frames]   (default 150; exit 1 on any difference)
#include <rgbdgmm/backends/all.hpp>
#include <rgbdgmm/fusion_rule.hpp>
#include <rgbdgmm/rgbdgmm.hpp>
#include <rgbdgmm/synth/scene.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

/// Depth decides where it has a reading, unless colour is sure of itself
/// (margin at least `colour_sure` background thresholds away); where depth
/// has none, colour decides. A pixel turns foreground after two frames of
/// evidence and back at the first frame without (the counter).
struct DepthUnlessColourIsSure {
    static constexpr const char* name = "depth_unless_colour_is_sure";
    static constexpr int counter_limit = 2;
    static constexpr bool uses_frame_context = false;
    static constexpr float colour_sure = 6.5f;

    RGBDGMM_FUSION_RULE((colour_sure),
        const int sure = in->colour && !(in->colour_margin < colour_sure);
        const int evidence = in->depth_valid ? (in->depth || sure) : in->colour;
        state->counter = evidence ? rgbdgmm_mini(rgbdgmm_maxi(state->counter, 0) + 1, 2) : 0;
        state->output = state->counter == 2;
        return state->output;
    )
};

using Policy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, DepthUnlessColourIsSure>;

/// One segmenter on any backend, behind one interface.
struct AnySegmenter {
    virtual ~AnySegmenter() = default;
    virtual const rgbdgmm::Result& apply(const rgbdgmm::ImageView& colour, const rgbdgmm::ImageView& depth) = 0;
    virtual rgbdgmm::State state() const = 0;
    std::string name;
};

template <class Backend>
struct SegmenterOn final : AnySegmenter {
    SegmenterOn(int w, int h) : seg(w, h) { name = Backend::name; }
    const rgbdgmm::Result& apply(const rgbdgmm::ImageView& colour, const rgbdgmm::ImageView& depth) override
    {
        return seg.apply(colour, depth);
    }
    rgbdgmm::State state() const override { return seg.state(); }
    rgbdgmm::Segmenter<Policy, Backend> seg;
};

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b)
{
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_model(const rgbdgmm::State& a, const rgbdgmm::State& b)
{
    auto mixture = [](const rgbdgmm::MixtureState& x, const rgbdgmm::MixtureState& y) {
        return same_bytes(x.weight, y.weight) && same_bytes(x.variance, y.variance) && same_bytes(x.mean, y.mean) &&
               same_bytes(x.modes_used, y.modes_used);
    };
    return mixture(a.colour, b.colour) && mixture(a.depth, b.depth) && same_bytes(a.fusion_counter, b.fusion_counter) &&
           same_bytes(a.fusion_output, b.fusion_output);
}

int main(int argc, char** argv)
{
    const int frames = argc > 1 ? std::atoi(argv[1]) : 150;
    constexpr int width = 160, height = 120;
    try {
        std::vector<std::unique_ptr<AnySegmenter>> backends;
        rgbdgmm::for_each_backend<rgbdgmm::BuiltBackends>([&](auto tag) {
            using Backend = typename decltype(tag)::type;
            backends.push_back(std::make_unique<SegmenterOn<Backend>>(width, height));
        });
        // A built-in scene where colour alone is fooled, depth on the colour grid.
        rgbdgmm::synth::SceneConfig config;
        config.preset = "colour_camouflage";
        config.width = width;
        config.height = height;
        config.registered = true;
        const rgbdgmm::synth::Scene scene(config);
        long foreground = 0;
        for (int t = 0; t < frames; ++t) {
            const rgbdgmm::synth::SyntheticFrame f = scene.render(t);
            const rgbdgmm::ImageView colour = rgbdgmm::ImageView::bgr8(f.bgr.data(), width, height);
            const rgbdgmm::ImageView depth = rgbdgmm::ImageView::depth16(f.depth_mm.data(), width, height);
            const rgbdgmm::Result& first = backends.front()->apply(colour, depth);
            for (std::size_t b = 1; b < backends.size(); ++b) {
                const rgbdgmm::Result& r = backends[b]->apply(colour, depth);
                if (!same_bytes(r.fused_mask.data, first.fused_mask.data) ||
                    !same_model(backends[b]->state(), backends.front()->state())) {
                    std::fprintf(stderr, "frame %d: %s differs from %s\n", t, backends[b]->name.c_str(),
                                 backends.front()->name.c_str());
                    return 1;
                }
            }
            for (std::uint8_t v : first.fused_mask.data) foreground += v != 0;
        }
        std::printf("%s on", DepthUnlessColourIsSure::name);
        for (const auto& b : backends) std::printf(" %s", b->name.c_str());
        std::printf(": %d frames, %ld foreground pixels, masks and models equal byte for byte\n", frames, foreground);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "custom_fusion_rule: %s\n", e.what());
        return 1;
    }
    return 0;
}
