// python/src/subtractors.cpp - the OpenCV drop-in subtractors
// (rgbdgmm/opencv/subtractor.hpp) for Python: the translation unit that
// compiles every policy and backend, kept apart from the light bindings
// (bindings.cpp) so that the two compile in parallel.
#include "arrays.hpp"
#include "guarded.hpp"
#include "module.hpp"

#include <rgbdgmm/opencv/calibration.hpp>
#include <rgbdgmm/opencv/subtractor.hpp>

#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

namespace rgbdgmm_python {

namespace {

using rgbdgmm::BackgroundSubtractorRGBD;
using rgbdgmm::MOG2Subtractor;

/// The learningRate-in-fgmask's-place mistake (s.apply(frame, 0.5)) and any
/// other fgmask that is neither None nor an array: refused before the model
/// learns from the frame.
void check_fgmask(const py::object& fgmask)
{
    if (!fgmask.is_none() && !py::isinstance<py::array>(fgmask))
        throw py::type_error("rgbdgmm: fgmask of type " + py::str(py::type::of(fgmask)).cast<std::string>() +
                             "; expected None or a numpy uint8 array (learningRate is the argument after it)");
}

/// cv2's output convention: `fgmask` (checked by check_fgmask), when it is a
/// writable C-contiguous uint8 array of the mask's shape, receives the mask
/// and is returned; otherwise a new array is returned (cv2 reallocates an
/// unfit output too).
py::object deliver(cv::Mat mask, const py::object& fgmask)
{
    if (fgmask.is_none()) return to_array(std::move(mask));
    py::array out = py::reinterpret_borrow<py::array>(fgmask);
    const bool fits = py::isinstance<py::array_t<std::uint8_t>>(out) && out.ndim() == 2 && out.writeable() &&
                      (out.flags() & py::array::c_style) && out.shape(0) == mask.rows && out.shape(1) == mask.cols;
    if (!fits || mask.empty()) return to_array(std::move(mask));
    mask.copyTo(cv::Mat(mask.rows, mask.cols, CV_8UC1, out.mutable_data()));
    return std::move(out);
}

/// None: depth registered already; the str "kinect-v1": the built-in Kinect
/// v1 calibration; any other str, bytes or os.PathLike: a calibration YAML file.
std::optional<rgbdgmm::Calibration> calibration_of(const py::object& calibration)
{
    if (calibration.is_none()) return std::nullopt;
    // Compared as Python strings: a str path need not encode as UTF-8 (os.fsdecode's surrogates).
    if (py::isinstance<py::str>(calibration) && calibration.equal(py::str(kinect_v1_name)))
        return rgbdgmm::kinect_v1_calibration();
    if (!is_path(calibration))
        throw py::type_error("rgbdgmm: calibration of type " + py::str(py::type::of(calibration)).cast<std::string>() +
                             "; expected None, \"" + kinect_v1_name +
                             "\" or the path of a calibration YAML file (str, bytes or os.PathLike)");
    return rgbdgmm::read_calibration(path_text(calibration, "calibration"));
}

/// What the classes' docstrings say about threads.
constexpr const char* thread_note = R"doc(
Threads: one object may be shared by Python threads. Its calls are serialised
(a call waits, the GIL released, for the one before to finish), so each frame
is learned once and whole, in the order the calls reach the object; the
getters, setters, saveModel and loadModel wait their turn the same way.
Different objects run in parallel.
)doc";

void bind_mog2(py::module_& m)
{
    using S = MOG2Subtractor;
    using G = Guarded<S>;
    py::class_<G, std::shared_ptr<G>> c(m, "BackgroundSubtractorMOG2",
                                        (std::string(R"doc(
cv2.BackgroundSubtractorMOG2 on rgbdgmm's colour mixture: the same masks and
background images as OpenCV's, on any backend. Made by
createBackgroundSubtractorMOG2(). Frames: uint8 (H, W, 3) BGR or (H, W) grey.
A refused call (TypeError, ValueError) leaves the model as it was.
)doc") + thread_note).c_str());
    c.def(
         "apply",
         [](G& g, const py::array& image, const py::object& fgmask, double learningRate) {
             // Every check that Python can make comes first; the C++ ones
             // (learningRate, the parameters) come before its model update.
             const Frame f = colour_frame(image, true);
             check_fgmask(fgmask);
             cv::Mat mask = g.with([&](S& s) {
                 cv::Mat out;
                 s.apply(f.mat, out, learningRate);
                 return out;
             });
             return deliver(std::move(mask), fgmask);
         },
         py::arg("image"), py::arg("fgmask") = py::none(), py::arg("learningRate") = -1.0,
         "The foreground mask of `image` (uint8 (H, W): 0, 255, shadows 127), learning from it at "
         "`learningRate` (negative = automatic, 0 = not at all, 1 = restart from this frame).")
        .def(
            "getBackgroundImage",
            [](G& g) {
                return to_array(g.with([](S& s) {
                    cv::Mat b;
                    s.getBackgroundImage(b);
                    return b;
                }));
            },
            "The background image (the frames' layout), None before the first frame.")
        .def("getHistory", locked<S>(&S::getHistory))
        .def("setHistory", locked<S>(&S::setHistory), py::arg("history"))
        .def("getNMixtures", locked<S>(&S::getNMixtures))
        .def("setNMixtures", locked<S>(&S::setNMixtures), py::arg("nmixtures"),
             (rgbdgmm::any_mixture_counts_text() + " (ValueError otherwise); another count starts a new model.").c_str())
        .def("getBackgroundRatio", locked<S>(&S::getBackgroundRatio))
        .def("setBackgroundRatio", locked<S>(&S::setBackgroundRatio), py::arg("ratio"))
        .def("getVarThreshold", locked<S>(&S::getVarThreshold))
        .def("setVarThreshold", locked<S>(&S::setVarThreshold), py::arg("varThreshold"))
        .def("getVarThresholdGen", locked<S>(&S::getVarThresholdGen))
        .def("setVarThresholdGen", locked<S>(&S::setVarThresholdGen), py::arg("varThresholdGen"))
        .def("getVarInit", locked<S>(&S::getVarInit))
        .def("setVarInit", locked<S>(&S::setVarInit), py::arg("varInit"))
        .def("getVarMin", locked<S>(&S::getVarMin))
        .def("setVarMin", locked<S>(&S::setVarMin), py::arg("varMin"))
        .def("getVarMax", locked<S>(&S::getVarMax))
        .def("setVarMax", locked<S>(&S::setVarMax), py::arg("varMax"))
        .def("getComplexityReductionThreshold", locked<S>(&S::getComplexityReductionThreshold))
        .def("setComplexityReductionThreshold", locked<S>(&S::setComplexityReductionThreshold), py::arg("ct"))
        .def("getDetectShadows", locked<S>(&S::getDetectShadows))
        .def("setDetectShadows", locked<S>(&S::setDetectShadows), py::arg("detectShadows"))
        .def("getShadowValue", locked<S>(&S::getShadowValue))
        .def("setShadowValue", locked<S>(&S::setShadowValue), py::arg("value"))
        .def("getSpatialWindow", locked<S>(&S::getSpatialWindow))
        .def("setSpatialWindow", locked<S>(&S::setSpatialWindow), py::arg("window"),
             "rgbdgmm's own: each mask pixel takes the median of its window x window neighbourhood (odd, up to "
             "15; ValueError otherwise). 1, the default: off, cv2's masks.")
        .def("getShadowThreshold", locked<S>(&S::getShadowThreshold))
        .def("setShadowThreshold", locked<S>(&S::setShadowThreshold), py::arg("threshold"))
        .def("clear", locked<S>(&S::clear), "Forgets the model: the next frame starts a new one.")
        .def("empty", locked<S>(&S::empty))
        .def("getDefaultName", locked<S>(&S::getDefaultName))
        .def(
            "save",
            [](G& g, const py::object& path) {
                const std::string p = path_text(path, "save");
                g.with([&](S& s) { s.save(p); });
            },
            py::arg("filename"), "The parameters, in MOG2's file format (cv2's save()).")
        .def(
            "saveModel",
            [](G& g, const py::object& path) {
                const std::string p = path_text(path, "saveModel");
                g.with([&](S& s) { s.saveModel(p); });
            },
            py::arg("path"), "The trained model (save_state's format); ValueError before the first frame.")
        .def(
            "loadModel",
            [](G& g, const py::object& path) {
                const std::string p = path_text(path, "loadModel");
                g.with([&](S& s) { s.loadModel(p); });
            },
            py::arg("path"), "Continues from a saveModel file; the parameters stay this subtractor's.")
        .def("getBackendName", locked<S>(&S::getBackendName))
        .def("getFramesSeen", locked<S>(&S::getFramesSeen), "Frames learned since the model started.");

    m.def(
        "createBackgroundSubtractorMOG2",
        [](int history, double varThreshold, bool detectShadows, const std::string& backend) {
            // cv::Ptr derives from std::shared_ptr.
            return std::make_shared<G>(rgbdgmm::createMOG2Subtractor(history, varThreshold, detectShadows, backend));
        },
        py::arg("history") = 500, py::arg("varThreshold") = 16.0, py::arg("detectShadows") = true,
        py::arg("backend") = "scalar",
        "cv2.createBackgroundSubtractorMOG2's drop-in; backend: a name of backends().");
}

/// The RGB-D subtractor and the frame sizes its calibration fixes, which the
/// binding checks itself: the C++ subtractor builds its model for those
/// sizes before the frames' own check, so a refused first frame would leave
/// a model behind (saveModel and getBackgroundImage would then answer).
struct Rgbd {
    std::shared_ptr<BackgroundSubtractorRGBD> subtractor;
    std::optional<rgbdgmm::Calibration> calibration;  ///< a mapping one; none where depth is registered already
};

void check_calibrated_size(const cv::Mat& m, const rgbdgmm::Intrinsics& camera, const char* what)
{
    if (m.cols != camera.width || m.rows != camera.height)
        throw std::invalid_argument(std::string("rgbdgmm: ") + what + " frame of " + std::to_string(m.cols) + "x" +
                              std::to_string(m.rows) + "; the calibration's " + what + " camera is " +
                              std::to_string(camera.width) + "x" + std::to_string(camera.height));
}

void bind_rgbd(py::module_& m)
{
    using S = BackgroundSubtractorRGBD;
    using G = Guarded<Rgbd>;
    // Rgbd's methods are its subtractor's.
    const auto call = [](auto method) {
        return [method](G& g) { return g.with([&](Rgbd& r) { return ((*r.subtractor).*method)(); }); };
    };
    py::class_<G, std::shared_ptr<G>> c(m, "BackgroundSubtractorRGBD", (std::string(R"doc(
Colour and depth mixtures fused by a rule. Made by createBackgroundSubtractorRGBD().
Colour uint8 (H, W, 3) BGR; depth uint16 (H, W) millimetres or float32 (H, W) metres
(0, and NaN for float, = no reading), of the colour frame's size without a
calibration, of the depth camera's with one. A refused call (TypeError,
ValueError) leaves the model as it was.
)doc") + thread_note + R"doc(getColourMask() and getDepthMask() give the last
frame's, whichever thread applied it.
)doc").c_str());
    c.def(
         "apply",
         [](G& g, const py::array& colour, const py::array& depth, const py::object& fgmask, double learningRate) {
             const Frame cf = colour_frame(colour, false);
             const Frame df = depth_frame(depth);
             check_fgmask(fgmask);
             cv::Mat mask = g.with([&](Rgbd& r) {
                 if (r.calibration) {
                     check_calibrated_size(cf.mat, r.calibration->colour, "colour");
                     check_calibrated_size(df.mat, r.calibration->depth, "depth");
                 }
                 cv::Mat out;
                 r.subtractor->apply(cf.mat, df.mat, out, learningRate);
                 return out;
             });
             return deliver(std::move(mask), fgmask);
         },
         py::arg("colour"), py::arg("depth"), py::arg("fgmask") = py::none(), py::arg("learningRate") = -1.0,
         "The fused mask (uint8 (H, W), 0 / 255) of the colour frame's size.")
        .def(
            "getColourMask",
            [](G& g) {
                return to_array(g.with([](Rgbd& r) {
                    cv::Mat mask;
                    r.subtractor->getColourMask(mask);
                    return mask;
                }));
            },
            "The last frame's colour mask (0 / 255, shadows 127); None before the first frame.")
        .def(
            "getDepthMask",
            [](G& g) {
                return to_array(g.with([](Rgbd& r) {
                    cv::Mat mask;
                    r.subtractor->getDepthMask(mask);
                    return mask;
                }));
            },
            "The last frame's depth mask in the colour frame (registered where there is a calibration).")
        .def(
            "getBackgroundImage",
            [](G& g) {
                return to_array(g.with([](Rgbd& r) {
                    cv::Mat b;
                    r.subtractor->getBackgroundImage(b);
                    return b;
                }));
            },
            "The colour background (uint8 (H, W, 3)); None before the first frame.")
        .def(
            "getDepthBackgroundImage",
            [](G& g) {
                return to_array(g.with([](Rgbd& r) {
                    cv::Mat b;
                    r.subtractor->getDepthBackgroundImage(b);
                    return b;
                }));
            },
            "The depth background in millimetres (uint16, the depth model's grid); None before the first frame.")
        .def("getParams", call(&S::getParams), "A copy of the parameters.")
        .def(
            "setParams",
            [](G& g, rgbdgmm::Params params) {  // a copy, made with the GIL held
                g.with([&](Rgbd& r) { r.subtractor->setParams(params); });
            },
            py::arg("params"), "Checked at once (ValueError); used from the next frame, the model kept.")
        .def("getNMixtures", call(&S::getNMixtures))
        .def("getFusionName", call(&S::getFusionName))
        .def("getBackendName", call(&S::getBackendName))
        .def("clear", call(&S::clear), "Forgets the model: the next frame starts a new one.")
        .def("getDefaultName", call(&S::getDefaultName))
        .def(
            "saveModel",
            [](G& g, const py::object& path) {
                const std::string p = path_text(path, "saveModel");
                g.with([&](Rgbd& r) { r.subtractor->saveModel(p); });
            },
            py::arg("path"), "The trained model (save_state's format); ValueError before the first frame.")
        .def(
            "loadModel",
            [](G& g, const py::object& path) {
                const std::string p = path_text(path, "loadModel");
                g.with([&](Rgbd& r) { r.subtractor->loadModel(p); });
            },
            py::arg("path"), "Continues from a saveModel file of this fusion rule.");

    m.def(
        "createBackgroundSubtractorRGBD",
        [](const std::string& fusion, const py::object& calibration, const std::string& backend,
           const std::optional<rgbdgmm::Params>& params, int nmixtures) {
            Rgbd r;
            r.calibration = calibration_of(calibration);
            r.subtractor = rgbdgmm::createBackgroundSubtractorRGBD(fusion, backend, r.calibration,
                                                                   params.value_or(rgbdgmm::Params{}), nmixtures);
            if (r.calibration && r.calibration->is_identity()) r.calibration.reset();  // as the subtractor does
            return std::make_shared<G>(std::make_shared<Rgbd>(std::move(r)));
        },
        py::arg("fusion") = rgbdgmm::DefaultFusionRule::name, py::arg("calibration") = py::none(),
        py::arg("backend") = "scalar", py::arg("params") = py::none(), py::arg("nmixtures") = 5,
        (std::string("fusion: a name of fusion_rules() (default the tool's); calibration: None (depth registered to "
                     "colour already), \"kinect-v1\" (the built-in Kinect v1 calibration) or a calibration YAML path "
                     "(str, bytes or os.PathLike; 'rgbdgmm calibration' writes one); backend: a name of backends(); "
                     "params: Params() (the default); nmixtures: ") +
         rgbdgmm::any_mixture_counts_text() + ".")
            .c_str());
}

}  // namespace

void bind_subtractors(py::module_& m)
{
    m.def("backends", [] { return rgbdgmm::backend_names<rgbdgmm::BuiltBackends>(); },
          "The backends built in, the reference first.");
    m.def("fusion_rules", [] { return rgbdgmm::fusion_rule_names<rgbdgmm::BuiltInFusionRules>(); },
          "The fusion rules createBackgroundSubtractorRGBD takes.");
    m.attr("default_fusion_rule") = std::string(rgbdgmm::DefaultFusionRule::name);
    m.attr("kinect_v1") = std::string(kinect_v1_name);
    bind_mog2(m);
    bind_rgbd(m);
}

}  // namespace rgbdgmm_python
