// rgbdgmm::AnySegmenter (any_segmenter.hpp): the segmenter it makes is the
// Segmenter of the policy its spec names, byte for byte, on each backend; what
// it does not offer is refused by name.
#include <doctest/doctest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "cross_check.hpp"
#include "rgbdgmm/any_segmenter.hpp"
#include "rgbdgmm/backends/threaded.hpp"

using namespace xcheck;

namespace {

using Offered = StreamList<Streams<ColourBgr8, NoDepth>, Streams<NoColour, Depth16>, Streams<ColourBgr8, Depth16>>;
using Backends = BackendList<ScalarBackend, ThreadedBackend>;
using Rules = FusionRuleList<Hysteresis<3>, ChromaFusion>;

std::unique_ptr<AnySegmenter> make(const AnySegmenterSpec& spec) { return make_any_segmenter<Offered, Backends, Rules>(spec); }

AnySegmenterSpec spec_of(const std::string& backend, int mixtures, const std::string& colour, const std::string& depth,
                         const std::string& fusion = "")
{
    AnySegmenterSpec s;
    s.backend = backend;
    s.mixtures = mixtures;
    s.colour = colour;
    s.depth = depth;
    s.fusion = fusion;
    s.width = 37;
    s.height = 11;
    return s;
}

/// The AnySegmenter of spec against Segmenter<P, Backend> over frames of the
/// cross-check scene: every frame's state and result, byte for byte.
template <class P, class Backend>
void same_as_segmenter(const AnySegmenterSpec& spec, const std::string& description)
{
    CAPTURE(description);
    const std::unique_ptr<AnySegmenter> any = make(spec);
    CHECK(any->description() == description);
    Runner<P, Backend> direct(spec.width, spec.height);
    Scene scene(spec.width, spec.height);
    for (int n = 0; n < 60; ++n) {
        scene.render(n);
        const FrameInputs in = scene.inputs<P>();
        const Result& a = any->apply(in.colour, in.depth, schedule_rate(n));
        const Result& b = direct.apply(in, schedule_rate(n));
        std::string report;
        REQUIRE_MESSAGE(compare_result(a, b, report), "frame " << n << ": " << report);
        REQUIRE_MESSAGE(compare_state(any->state(), direct.state(), report), "frame " << n << ": " << report);
    }
}

void refused(const AnySegmenterSpec& spec, const std::string& expected)
{
    try {
        make(spec);
        FAIL("made a segmenter; expected the refusal: " << expected);
    } catch (const std::invalid_argument& e) {
        CHECK_MESSAGE(std::string(e.what()).find(expected) != std::string::npos, e.what());
    }
}

}  // namespace

TEST_CASE("the segmenter made is the spec's policy on the spec's backend")
{
    same_as_segmenter<Policy<Mixtures<5>, ColourBgr8, Depth16, ChromaFusion>, ScalarBackend>(
        spec_of("scalar", 5, "ColourBgr8", "Depth16"), "Policy<Mixtures<5>, ColourBgr8, Depth16, chroma> on scalar");
    same_as_segmenter<Policy<Mixtures<3>, ColourBgr8, Depth16, Hysteresis<3>>, ThreadedBackend>(
        spec_of("threaded", 3, "ColourBgr8", "Depth16", "list1"),
        "Policy<Mixtures<3>, ColourBgr8, Depth16, list1> on threaded");
    same_as_segmenter<Policy<Mixtures<3>, ColourBgr8, NoDepth>, ThreadedBackend>(
        spec_of("threaded", 3, "ColourBgr8", "NoDepth"), "Policy<Mixtures<3>, ColourBgr8, NoDepth> on threaded");
    same_as_segmenter<Policy<Mixtures<5>, NoColour, Depth16>, ScalarBackend>(spec_of("scalar", 5, "NoColour", "Depth16"),
                                                                            "Policy<Mixtures<5>, NoColour, Depth16> on scalar");
}

TEST_CASE("parameters, backgrounds and state through the interface")
{
    const std::unique_ptr<AnySegmenter> depth_only = make(spec_of("scalar", 3, "NoColour", "Depth16"));
    CHECK(depth_only->background_colour().empty());
    CHECK(depth_only->background_depth().width == 37);
    const std::unique_ptr<AnySegmenter> colour_only = make(spec_of("scalar", 3, "ColourBgr8", "NoDepth"));
    CHECK(colour_only->background_depth().empty());
    CHECK(colour_only->width() == 37);
    CHECK(colour_only->height() == 11);
    Params p;
    p.colour.varThreshold = 25.0;
    p.learningRate = 0.5;
    Scene scene(37, 11);
    scene.render(0);
    const FrameInputs in = scene.inputs<Policy<Mixtures<3>, ColourBgr8, NoDepth>>();
    // A bad learning rate is refused before the parameters are taken.
    CHECK_THROWS_AS(colour_only->apply(in.colour, ImageView{}, p, 2.0), std::invalid_argument);
    CHECK(colour_only->params().colour.varThreshold == Params{}.colour.varThreshold);
    colour_only->apply(in.colour, ImageView{}, p, -1.0);
    CHECK(colour_only->params().colour.varThreshold == 25.0);
    // Without a rate, the parameters' own.
    colour_only->apply(in.colour, ImageView{});
    CHECK(colour_only->state().frames_seen == 2);
    const State s = colour_only->state();
    const std::unique_ptr<AnySegmenter> copy = make(spec_of("threaded", 3, "ColourBgr8", "NoDepth"));
    copy->set_state(s);
    CHECK(copy->state() == s);
}

TEST_CASE("what is not offered is refused by name")
{
    refused(spec_of("nope", 5, "ColourBgr8", "Depth16"), "no backend named 'nope'; the backends built are scalar, threaded");
    refused(spec_of("scalar", 4, "ColourBgr8", "Depth16"), "rgbdgmm: 4 mixtures; built for 3 or 5");
    refused(spec_of("scalar", 5, "Gray8", "Depth16"),
            "no segmenter of Gray8 with Depth16 here; offered: ColourBgr8 with NoDepth, NoColour with Depth16, "
            "ColourBgr8 with Depth16");
    refused(spec_of("scalar", 5, "ColourBgr8", "Depth16", "veto"), "no fusion rule named 'veto'; the rules offered are list1, chroma");
    AnySegmenterSpec one_stream = spec_of("scalar", 5, "ColourBgr8", "NoDepth");
    one_stream.calibration = kinect_v1_calibration();
    refused(one_stream, "a calibration registers depth into colour; this modality has only one stream");
}

namespace {

/// A polymorphic class template, as AnySegmenterOf and the GStreamer
/// plugin's Batch are: its virtual members exist only where a vtable use
/// instantiates them.
struct Chosen {
    virtual ~Chosen() = default;
    virtual std::string what() const = 0;
};
template <class Backend, int Modes, class Rule>
struct ChosenOf final : Chosen {
    std::string what() const override
    {
        return std::string(Backend::name) + " " + std::to_string(Modes) + " " + Rule::name;
    }
};

/// The three dispatchers nested, the outer lambdas' return types deduced: the
/// shape whose innermost class lost its virtual members to clang 14 (an
/// undefined symbol, so this file failed to link) while the dispatchers took
/// their return type from a trailing decltype(f(...)).
std::unique_ptr<Chosen> choose(const std::string& backend, int modes, const std::string& rule)
{
    return with_backend<Backends>(backend, [&](auto b) {
        return with_mixture_count(modes, [&](auto m) {
            return with_fusion_rule<Rules>(rule, [&](auto r) -> std::unique_ptr<Chosen> {
                return std::make_unique<ChosenOf<typename decltype(b)::type, decltype(m)::value, typename decltype(r)::type>>();
            });
        }, "no such count");
    });
}

}  // namespace

TEST_CASE("the dispatchers make class templates with virtual members from lambdas of deduced type")
{
    // The first of each list is the case clang dropped; the others as well.
    CHECK(choose(ScalarBackend::name, 3, Hysteresis<3>::name)->what() ==
          std::string(ScalarBackend::name) + " 3 " + Hysteresis<3>::name);
    CHECK(choose(ThreadedBackend::name, 5, ChromaFusion::name)->what() ==
          std::string(ThreadedBackend::name) + " 5 " + ChromaFusion::name);
    CHECK_THROWS_WITH_AS(choose(ScalarBackend::name, 4, ChromaFusion::name), "no such count", std::invalid_argument);
}
