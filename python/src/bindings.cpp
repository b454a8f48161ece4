// python/src/bindings.cpp - the module rgbdgmm: its parameters, the saved
// state, the scene generator and the CDnet metrics (the subtractors are in
// subtractors.cpp).
#include "arrays.hpp"
#include "module.hpp"

#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/io/synth.hpp>
#include <rgbdgmm/params.hpp>
#include <rgbdgmm/state.hpp>
#include <rgbdgmm/synth/presets.hpp>
#include <rgbdgmm/synth/scene.hpp>

#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace rgbdgmm_python {

namespace {

namespace eval = rgbdgmm::eval;
namespace synth = rgbdgmm::synth;

/// A copy of `v` as a numpy array of `shape` (C order).
template <class T>
py::array array_of(const std::vector<T>& v, std::vector<py::ssize_t> shape)
{
    return py::array_t<T>(shape, v.data());
}

/// The fusion planes' shape: the colour frame's, or flat without a colour mixture.
std::vector<py::ssize_t> fusion_shape(const rgbdgmm::State& s)
{
    if (static_cast<std::size_t>(s.colour.plane()) == s.fusion_counter.size() && !s.colour.empty())
        return {s.colour.height, s.colour.width};
    return {static_cast<py::ssize_t>(s.fusion_counter.size())};
}

std::string number(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

}  // namespace

void bind_params(py::module_& m)
{
    using rgbdgmm::MixtureParams;
    using rgbdgmm::Params;
    py::class_<MixtureParams>(m, "MixtureParams", "One mixture's parameters, with OpenCV MOG2's names.")
        .def(py::init<>())
        .def_readwrite("history", &MixtureParams::history)
        .def_readwrite("varThreshold", &MixtureParams::varThreshold)
        .def_readwrite("varThresholdGen", &MixtureParams::varThresholdGen)
        .def_readwrite("backgroundRatio", &MixtureParams::backgroundRatio)
        .def_readwrite("varInit", &MixtureParams::varInit)
        .def_readwrite("varMin", &MixtureParams::varMin)
        .def_readwrite("varMax", &MixtureParams::varMax)
        .def_readwrite("complexityReductionThreshold", &MixtureParams::complexityReductionThreshold)
        .def_readwrite("detectShadows", &MixtureParams::detectShadows)
        .def_readwrite("shadowValue", &MixtureParams::shadowValue)
        .def_readwrite("shadowThreshold", &MixtureParams::shadowThreshold)
        .def_readwrite("noiseCoefficient", &MixtureParams::noiseCoefficient)
        .def("__repr__", [](const MixtureParams& p) {
            return "MixtureParams(history=" + std::to_string(p.history) + ", varThreshold=" + number(p.varThreshold) +
                   ", varThresholdGen=" + number(p.varThresholdGen) + ", backgroundRatio=" + number(p.backgroundRatio) +
                   ", varInit=" + number(p.varInit) + ", varMin=" + number(p.varMin) + ", varMax=" + number(p.varMax) +
                   ", complexityReductionThreshold=" + number(p.complexityReductionThreshold) +
                   ", detectShadows=" + (p.detectShadows ? "True" : "False") +
                   ", shadowValue=" + std::to_string(p.shadowValue) + ", shadowThreshold=" + number(p.shadowThreshold) +
                   ", noiseCoefficient=" + number(p.noiseCoefficient) + ")";
        });
    py::class_<Params>(m, "Params", R"doc(
The RGB-D subtractor's parameters: colour (MOG2's defaults), depth (the depth
defaults: varInit 400, varMax 2500, no shadows, the Kinect noise model),
learningRate, augmentedDepthScale, spatialWindow and spatialKeep (the
spatial-coherence stage: a vote over each mask pixel's spatialWindow x
spatialWindow window, odd up to 15, 1 = off; foreground stays while more than
spatialKeep eighths of it are foreground, anything becomes foreground above
half: 4 is a binary median, 1 keeps one-pixel lines and corners; 0, the
defaults: window 5, keep 1 for the RGB-D subtractor's fused masks, off for
the MOG2 drop-in, whose masks equal OpenCV's). Edit in place:
p.colour.varThreshold = 25.
)doc")
        .def(py::init<>())
        .def_readwrite("colour", &Params::colour)
        .def_readwrite("depth", &Params::depth)
        .def_readwrite("learningRate", &Params::learningRate)
        .def_readwrite("augmentedDepthScale", &Params::augmentedDepthScale)
        .def_readwrite("spatialWindow", &Params::spatialWindow)
        .def_readwrite("spatialKeep", &Params::spatialKeep)
        .def("validate", [](const Params& p) { rgbdgmm::validate(p); },
             "ValueError naming the first parameter out of its range.")
        .def("__repr__", [](const Params& p) {
            return "Params(colour=" + py::repr(py::cast(p.colour)).cast<std::string>() +
                   ", depth=" + py::repr(py::cast(p.depth)).cast<std::string>() +
                   ", learningRate=" + number(p.learningRate) + ", augmentedDepthScale=" + number(p.augmentedDepthScale) +
                   ", spatialWindow=" + std::to_string(p.spatialWindow) +
                   ", spatialKeep=" + std::to_string(p.spatialKeep) + ")";
        });
}

void bind_state(py::module_& m)
{
    using rgbdgmm::MixtureState;
    using rgbdgmm::State;
    using rgbdgmm::StatePolicy;
    py::class_<StatePolicy>(m, "StatePolicy", "The policy a saved model belongs to.")
        .def_readonly("modes", &StatePolicy::modes)
        .def_readonly("colour", &StatePolicy::colour)
        .def_readonly("depth", &StatePolicy::depth)
        .def_readonly("fusion", &StatePolicy::fusion)
        .def_readonly("counter_limit", &StatePolicy::counter_limit)
        .def("describe", &StatePolicy::describe)
        .def("__repr__", [](const StatePolicy& p) { return "StatePolicy(" + p.describe() + ")"; });
    py::class_<MixtureState>(m, "MixtureState", "One mixture's planes (copies, C order).")
        .def_readonly("modes", &MixtureState::modes)
        .def_readonly("channels", &MixtureState::channels)
        .def_readonly("width", &MixtureState::width)
        .def_readonly("height", &MixtureState::height)
        .def_property_readonly("weight",
                               [](const MixtureState& s) { return array_of(s.weight, {s.modes, s.height, s.width}); },
                               "float32 (M, H, W)")
        .def_property_readonly("variance",
                               [](const MixtureState& s) { return array_of(s.variance, {s.modes, s.height, s.width}); },
                               "float32 (M, H, W)")
        .def_property_readonly(
            "mean", [](const MixtureState& s) { return array_of(s.mean, {s.modes, s.channels, s.height, s.width}); },
            "float32 (M, C, H, W)")
        .def_property_readonly("modes_used",
                               [](const MixtureState& s) { return array_of(s.modes_used, {s.height, s.width}); },
                               "uint8 (H, W): modes in use")
        .def("empty", &MixtureState::empty);
    py::class_<State>(m, "State", R"doc(
A trained model as load_state reads it (the same bytes on every backend):
colour and depth MixtureStates, the fusion rule's planes, frames_seen, policy.
)doc")
        .def_readonly("colour", &State::colour)
        .def_readonly("depth", &State::depth)
        .def_property_readonly(
            "fusion_counter", [](const State& s) { return array_of(s.fusion_counter, fusion_shape(s)); },
            "int8 (H, W) of the colour frame: the fusion rule's counter; empty where nothing is fused")
        .def_property_readonly(
            "fusion_output", [](const State& s) { return array_of(s.fusion_output, fusion_shape(s)); },
            "uint8 (H, W): the previous fused output, 0 or 1")
        .def_readonly("frames_seen", &State::frames_seen)
        .def_readonly("policy", &State::policy)
        .def(py::self == py::self)
        .def(py::self != py::self);
    m.def(
        "load_state", [](const py::object& path) { return rgbdgmm::load_state(path_text(path, "load_state")); },
        py::arg("path"),
        "Reads a saved model (saveModel, 'rgbdgmm segment --dump-state', rgbdgmm::save_state), checking its "
        "checksum and values: ValueError for a damaged file, RuntimeError for one that cannot be read.");
    m.def(
        "save_state",
        [](const State& s, const py::object& path) { rgbdgmm::save_state(s, path_text(path, "save_state")); },
        py::arg("state"), py::arg("path"), "Writes a State in rgbdgmm::save_state's format (loadModel reads it).");
}

namespace {

/// One rendered frame as numpy arrays.
struct PyFrame {
    int index = 0;
    py::array colour, depth, ground_truth, roi;
    double exposure_gain = 1.0;
    bool registered = false;
};

PyFrame to_python(const synth::SyntheticFrame& f)
{
    PyFrame p;
    p.index = f.index;
    p.colour = array_of(f.bgr, {f.height, f.width, 3});
    p.depth = array_of(f.depth_mm, {f.depth_height, f.depth_width});
    p.ground_truth = array_of(f.ground_truth, {f.height, f.width});
    p.roi = array_of(f.roi, {f.height, f.width});
    p.exposure_gain = f.exposure_gain;
    p.registered = f.registered;
    return p;
}

void check_preset(const std::string& preset)
{
    const std::vector<std::string> names = synth::preset_names();
    for (const std::string& n : names)
        if (n == preset) return;
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw py::value_error("rgbdgmm: no scene preset named '" + preset + "'; the presets are " + list);
}

}  // namespace

void bind_synth(py::module_& m)
{
    m.def("scene_presets", &synth::preset_names, "The scene generator's presets.");
    py::class_<PyFrame>(m, "SyntheticFrame", "One rendered frame; arrays are copies the caller owns.")
        .def_readonly("index", &PyFrame::index)
        .def_readonly("colour", &PyFrame::colour, "uint8 (H, W, 3) BGR")
        .def_readonly("depth", &PyFrame::depth, "uint16 (H, W) millimetres, 0 = no reading")
        .def_readonly("ground_truth", &PyFrame::ground_truth, "uint8 (H, W), CDnet labels 0/50/85/170/255")
        .def_readonly("roi", &PyFrame::roi, "uint8 (H, W), 255 inside the region of interest")
        .def_readonly("exposure_gain", &PyFrame::exposure_gain)
        .def_readonly("registered", &PyFrame::registered);
    py::class_<synth::Scene>(m, "Scene", R"doc(
A synthetic RGB-D scene (rgbdgmm/synth/scene.hpp): Scene(preset, width, height,
frames, seed, registered). frames 0 = the preset's length; registered=True
renders depth in the colour camera's geometry (as the tool's demo does, what
createBackgroundSubtractorRGBD() without a calibration takes). Each frame is a
pure function of the arguments and its index: scene[i] or scene.render(i);
iterating gives every frame.
)doc")
        .def(py::init([](const std::string& preset, int width, int height, int frames, std::uint64_t seed,
                         bool registered) {
                 check_preset(preset);
                 if (width < 1 || height < 1 || width > 8192 || height > 8192)
                     throw py::value_error("rgbdgmm: scene size " + std::to_string(width) + "x" + std::to_string(height) +
                                           "; expected 1..8192 on each side");
                 if (frames < 0) throw py::value_error("rgbdgmm: frames = " + std::to_string(frames) + "; expected >= 0");
                 synth::SceneConfig cfg;
                 cfg.preset = preset;
                 cfg.width = width;
                 cfg.height = height;
                 cfg.frames = frames;
                 cfg.seed = seed;
                 cfg.registered = registered;
                 return synth::Scene(cfg);
             }),
             py::arg("preset") = "ordinary", py::arg("width") = 320, py::arg("height") = 240, py::arg("frames") = 0,
             py::arg("seed") = 1, py::arg("registered") = true)
        .def_property_readonly("preset", [](const synth::Scene& s) { return s.config().preset; })
        .def_property_readonly("width", &synth::Scene::width)
        .def_property_readonly("height", &synth::Scene::height)
        .def_property_readonly("depth_width", &synth::Scene::depth_width)
        .def_property_readonly("depth_height", &synth::Scene::depth_height)
        .def_property_readonly("frame_count", &synth::Scene::frame_count)
        .def_property_readonly("registered", [](const synth::Scene& s) { return s.config().registered; })
        .def("__len__", &synth::Scene::frame_count)
        .def(
            "render",
            [](const synth::Scene& s, int i) {
                synth::SyntheticFrame f;
                {
                    py::gil_scoped_release unlocked;
                    f = s.render(i);
                }
                return to_python(f);
            },
            py::arg("index"), "Frame `index` (IndexError outside 0..frame_count-1).")
        .def("__getitem__",
             [](const synth::Scene& s, int i) {
                 if (i < 0) i += s.frame_count();
                 synth::SyntheticFrame f;
                 {
                     py::gil_scoped_release unlocked;
                     f = s.render(i);
                 }
                 return to_python(f);
             })
        .def(
            "write",
            [](const synth::Scene& s, const py::object& path) {
                const std::string root = path_text(path, "Scene.write");
                py::gil_scoped_release unlocked;
                rgbdgmm::io::write_scene(s, root);
            },
            py::arg("path"),
            "Renders every frame into an SBM-RGBD folder (input/, depth/, groundtruth/, ROI.bmp), which "
            "'rgbdgmm segment --input' reads.");
}

namespace {

eval::GroundTruthRule rule_of(const std::string& name)
{
    if (name == "cdnet") return eval::GroundTruthRule::cdnet;
    if (name == "binary") return eval::GroundTruthRule::binary;
    throw py::value_error("rgbdgmm: ground_truth_rule '" + name + "'; expected 'cdnet' or 'binary'");
}

eval::EvalOptions options_of(int mask_threshold, const std::string& rule)
{
    if (mask_threshold < 0 || mask_threshold > 255)
        throw py::value_error("rgbdgmm: mask_threshold = " + std::to_string(mask_threshold) + "; expected 0..255");
    eval::EvalOptions o;
    o.mask_threshold = static_cast<std::uint8_t>(mask_threshold);
    o.ground_truth = rule_of(rule);
    return o;
}

/// A uint8 (H, W) plane in one piece (what the metrics read), of `shape` where given.
py::array_t<std::uint8_t, py::array::c_style> plane_of(const py::array& a, const char* what, const py::array* like)
{
    byte_plane(a, what);
    if (like && (a.shape(0) != like->shape(0) || a.shape(1) != like->shape(1)))
        throw py::value_error(std::string("rgbdgmm: ") + what + " of shape " + shape_text(a) + "; expected the mask's " +
                              shape_text(*like));
    return py::array_t<std::uint8_t, py::array::c_style>(a);
}

std::vector<std::uint8_t> bytes_of(const py::array_t<std::uint8_t, py::array::c_style>& a)
{
    return std::vector<std::uint8_t>(a.data(), a.data() + a.size());
}

}  // namespace

void bind_metrics(py::module_& m)
{
    using eval::Counts;
    using eval::Ratios;
    py::class_<Counts>(m, "Counts", "Confusion counts (rgbdgmm/eval/metrics.hpp): tp, fp, tn, fn, shadow_fp, not_evaluated.")
        .def(py::init<>())
        .def_readwrite("tp", &Counts::tp)
        .def_readwrite("fp", &Counts::fp)
        .def_readwrite("tn", &Counts::tn)
        .def_readwrite("fn", &Counts::fn)
        .def_readwrite("shadow_fp", &Counts::shadow_fp)
        .def_readwrite("not_evaluated", &Counts::not_evaluated)
        .def("evaluated", &Counts::evaluated)
        .def("ratios", [](const Counts& c) { return eval::ratios(c); })
        .def(py::self + py::self)
        .def(py::self += py::self)
        .def(py::self == py::self)
        .def(py::self != py::self)
        .def("__repr__", [](const Counts& c) {
            return "Counts(tp=" + std::to_string(c.tp) + ", fp=" + std::to_string(c.fp) + ", tn=" + std::to_string(c.tn) +
                   ", fn=" + std::to_string(c.fn) + ", shadow_fp=" + std::to_string(c.shadow_fp) +
                   ", not_evaluated=" + std::to_string(c.not_evaluated) + ")";
        });
    py::class_<Ratios>(m, "Ratios", "CDnet's seven ratios; NaN where the denominator is 0.")
        .def_readonly("recall", &Ratios::recall)
        .def_readonly("specificity", &Ratios::specificity)
        .def_readonly("fpr", &Ratios::fpr)
        .def_readonly("fnr", &Ratios::fnr)
        .def_readonly("pwc", &Ratios::pwc)
        .def_readonly("precision", &Ratios::precision)
        .def_readonly("f1", &Ratios::f1)
        .def("__repr__", [](const Ratios& r) {
            return "Ratios(recall=" + number(r.recall) + ", specificity=" + number(r.specificity) + ", fpr=" +
                   number(r.fpr) + ", fnr=" + number(r.fnr) + ", pwc=" + number(r.pwc) + ", precision=" +
                   number(r.precision) + ", f1=" + number(r.f1) + ")";
        });
    m.def("ratios", &eval::ratios, py::arg("counts"));
    m.def("mean_of", &eval::mean_of, py::arg("ratios"),
          "CDnet's category figure: each ratio's mean over the items where it is defined.");
    m.def(
        "count_frame",
        [](const py::array& mask, const py::array& ground_truth, const std::optional<py::array>& roi,
           int mask_threshold, const std::string& ground_truth_rule) {
            const auto mk = plane_of(mask, "mask", nullptr);
            const auto gt = plane_of(ground_truth, "ground truth", &mask);
            std::optional<py::array_t<std::uint8_t, py::array::c_style>> r;
            if (roi) r = plane_of(*roi, "roi", &mask);
            return eval::count_frame(mk.data(), gt.data(), static_cast<int>(mask.shape(1)), static_cast<int>(mask.shape(0)),
                                     r ? r->data() : nullptr, options_of(mask_threshold, ground_truth_rule));
        },
        py::arg("mask"), py::arg("ground_truth"), py::arg("roi") = py::none(), py::arg("mask_threshold") = 127,
        py::arg("ground_truth_rule") = "cdnet",
        "Counts of one frame: mask bytes > mask_threshold are foreground; ground truth read by the rule "
        "('cdnet': 0/50 background, 85/170 not evaluated, 255 foreground; 'binary': > 127 foreground); "
        "roi: nonzero = evaluated.");
    py::class_<eval::SequenceEvaluator>(m, "SequenceEvaluator", R"doc(
A sequence's evaluation as CDnet computes it: add(frame, mask, ground_truth)
per frame; total (summed counts), summary() (their ratios), frames,
to_json(name) and to_csv() (the tool's metrics.json / metrics.csv).
)doc")
        .def(py::init([](int width, int height, int mask_threshold, const std::string& ground_truth_rule,
                         const std::optional<py::array>& roi, const std::optional<std::pair<int, int>>& temporal_roi) {
                 eval::SequenceEvaluator ev(width, height, options_of(mask_threshold, ground_truth_rule));
                 if (roi) {
                     const auto r = plane_of(*roi, "roi", nullptr);
                     ev.set_roi(bytes_of(r));
                 }
                 if (temporal_roi) ev.set_temporal_roi(eval::TemporalRoi{temporal_roi->first, temporal_roi->second});
                 return ev;
             }),
             py::arg("width"), py::arg("height"), py::arg("mask_threshold") = 127, py::arg("ground_truth_rule") = "cdnet",
             py::arg("roi") = py::none(), py::arg("temporal_roi") = py::none())
        .def(
            "add",
            [](eval::SequenceEvaluator& ev, int frame, const py::array& mask, const py::array& ground_truth) {
                const auto mk = plane_of(mask, "mask", nullptr);
                const auto gt = plane_of(ground_truth, "ground truth", &mask);
                return ev.add(frame, bytes_of(mk), bytes_of(gt));
            },
            py::arg("frame"), py::arg("mask"), py::arg("ground_truth"),
            "Counts the frame when it lies in the temporal ROI (returns whether it did).")
        .def_property_readonly("total", &eval::SequenceEvaluator::total)
        .def("summary", &eval::SequenceEvaluator::summary)
        .def_property_readonly("frames",
                               [](const eval::SequenceEvaluator& ev) {
                                   std::vector<std::pair<int, Counts>> out;
                                   for (const eval::FrameResult& r : ev.frames()) out.emplace_back(r.frame, r.counts);
                                   return out;
                               })
        .def(
            "to_json", [](const eval::SequenceEvaluator& ev, const std::string& name) { return eval::to_json(ev, name); },
            py::arg("sequence_name") = "")
        .def("to_csv", [](const eval::SequenceEvaluator& ev) { return eval::to_csv(ev); });
}

}  // namespace rgbdgmm_python

PYBIND11_MODULE(rgbdgmm, m)
{
    m.doc() = R"doc(
rgbdgmm: RGB-D background subtraction with per-pixel Gaussian mixtures, bit-exact
across backends. createBackgroundSubtractorMOG2() is cv2's drop-in (the same masks);
createBackgroundSubtractorRGBD() segments colour + depth. Frames are numpy arrays:
uint8 (H, W, 3) BGR, uint8 (H, W) grey (MOG2), depth uint16 (H, W) millimetres or
float32 (H, W) metres. Arrays whose rows are contiguous are read in place; others
are copied first. A wrong dtype raises TypeError, a wrong shape or value ValueError,
before the model is touched. Paths may be str, bytes or os.PathLike.

Threads: the subtractors release the GIL while they work. One subtractor may be
shared by threads: its calls (apply, the getters and setters, saveModel,
loadModel, ...) are serialised, one at a time, each frame learned once. Separate
subtractors run in parallel. Scene.render and Scene.write release the GIL too
(a Scene does not change); State, Params and SequenceEvaluator keep the GIL.
)doc";
    m.attr("__version__") = RGBDGMM_VERSION;
    rgbdgmm_python::bind_params(m);
    rgbdgmm_python::bind_subtractors(m);
    rgbdgmm_python::bind_state(m);
    rgbdgmm_python::bind_synth(m);
    rgbdgmm_python::bind_metrics(m);
}
