// python/src/subtractors.cpp - the OpenCV drop-in subtractors
// (rgbdgmm/opencv/subtractor.hpp) for Python: the translation unit that
// compiles every policy and backend, kept apart from the light bindings
// (bindings.cpp) so that the two compile in parallel.
#include "arrays.hpp"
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

/// cv2's output convention: `fgmask`, when it is a writable C-contiguous
/// uint8 array of the mask's shape, receives the mask and is returned;
/// otherwise a new array is returned (cv2 reallocates an unfit output too).
py::object deliver(cv::Mat mask, const py::object& fgmask)
{
    if (fgmask.is_none()) return to_array(std::move(mask));
    if (!py::isinstance<py::array>(fgmask))
        throw py::type_error("rgbdgmm: fgmask of type " + py::str(py::type::of(fgmask)).cast<std::string>() +
                             "; expected None or a numpy uint8 array (learningRate is the argument after it)");
    py::array out = py::reinterpret_borrow<py::array>(fgmask);
    const bool fits = py::isinstance<py::array_t<std::uint8_t>>(out) && out.ndim() == 2 && out.writeable() &&
                      (out.flags() & py::array::c_style) && out.shape(0) == mask.rows && out.shape(1) == mask.cols;
    if (!fits || mask.empty()) return to_array(std::move(mask));
    mask.copyTo(cv::Mat(mask.rows, mask.cols, CV_8UC1, out.mutable_data()));
    return std::move(out);
}

/// None: depth registered already; "kinect-v1": the built-in Kinect v1
/// calibration; any other str or os.PathLike: a calibration YAML file.
std::optional<rgbdgmm::Calibration> calibration_of(const py::object& calibration)
{
    if (calibration.is_none()) return std::nullopt;
    if (py::isinstance<py::str>(calibration) && calibration.cast<std::string>() == kinect_v1_name)
        return rgbdgmm::kinect_v1_calibration();
    if (!py::isinstance<py::str>(calibration) && !py::hasattr(calibration, "__fspath__"))
        throw py::type_error("rgbdgmm: calibration of type " + py::str(py::type::of(calibration)).cast<std::string>() +
                             "; expected None, \"" + kinect_v1_name + "\" or the path of a calibration YAML file");
    return rgbdgmm::read_calibration(path_text(calibration));
}

void bind_mog2(py::module_& m)
{
    py::class_<MOG2Subtractor, std::shared_ptr<MOG2Subtractor>> c(m, "BackgroundSubtractorMOG2", R"doc(
cv2.BackgroundSubtractorMOG2 on rgbdgmm's colour mixture: the same masks and
background images as OpenCV's, on any backend. Made by
createBackgroundSubtractorMOG2(). Frames: uint8 (H, W, 3) BGR or (H, W) grey.
)doc");
    c.def(
         "apply",
         [](MOG2Subtractor& s, const py::array& image, const py::object& fgmask, double learningRate) {
             const Frame f = colour_frame(image, true);
             cv::Mat mask;
             {
                 py::gil_scoped_release unlocked;
                 s.apply(f.mat, mask, learningRate);
             }
             return deliver(std::move(mask), fgmask);
         },
         py::arg("image"), py::arg("fgmask") = py::none(), py::arg("learningRate") = -1.0,
         "The foreground mask of `image` (uint8 (H, W): 0, 255, shadows 127), learning from it at "
         "`learningRate` (negative = automatic, 0 = not at all, 1 = restart from this frame).")
        .def(
            "getBackgroundImage",
            [](const MOG2Subtractor& s) {
                cv::Mat b;
                s.getBackgroundImage(b);
                return to_array(std::move(b));
            },
            "The background image (the frames' layout), None before the first frame.")
        .def("getHistory", &MOG2Subtractor::getHistory)
        .def("setHistory", &MOG2Subtractor::setHistory, py::arg("history"))
        .def("getNMixtures", &MOG2Subtractor::getNMixtures)
        .def("setNMixtures", &MOG2Subtractor::setNMixtures, py::arg("nmixtures"),
             "3 or 5 (ValueError otherwise); another count starts a new model.")
        .def("getBackgroundRatio", &MOG2Subtractor::getBackgroundRatio)
        .def("setBackgroundRatio", &MOG2Subtractor::setBackgroundRatio, py::arg("ratio"))
        .def("getVarThreshold", &MOG2Subtractor::getVarThreshold)
        .def("setVarThreshold", &MOG2Subtractor::setVarThreshold, py::arg("varThreshold"))
        .def("getVarThresholdGen", &MOG2Subtractor::getVarThresholdGen)
        .def("setVarThresholdGen", &MOG2Subtractor::setVarThresholdGen, py::arg("varThresholdGen"))
        .def("getVarInit", &MOG2Subtractor::getVarInit)
        .def("setVarInit", &MOG2Subtractor::setVarInit, py::arg("varInit"))
        .def("getVarMin", &MOG2Subtractor::getVarMin)
        .def("setVarMin", &MOG2Subtractor::setVarMin, py::arg("varMin"))
        .def("getVarMax", &MOG2Subtractor::getVarMax)
        .def("setVarMax", &MOG2Subtractor::setVarMax, py::arg("varMax"))
        .def("getComplexityReductionThreshold", &MOG2Subtractor::getComplexityReductionThreshold)
        .def("setComplexityReductionThreshold", &MOG2Subtractor::setComplexityReductionThreshold, py::arg("ct"))
        .def("getDetectShadows", &MOG2Subtractor::getDetectShadows)
        .def("setDetectShadows", &MOG2Subtractor::setDetectShadows, py::arg("detectShadows"))
        .def("getShadowValue", &MOG2Subtractor::getShadowValue)
        .def("setShadowValue", &MOG2Subtractor::setShadowValue, py::arg("value"))
        .def("getShadowThreshold", &MOG2Subtractor::getShadowThreshold)
        .def("setShadowThreshold", &MOG2Subtractor::setShadowThreshold, py::arg("threshold"))
        .def("clear", &MOG2Subtractor::clear, "Forgets the model: the next frame starts a new one.")
        .def("empty", &MOG2Subtractor::empty)
        .def("getDefaultName", [](const MOG2Subtractor& s) { return std::string(s.getDefaultName()); })
        .def(
            "save", [](const MOG2Subtractor& s, const py::object& path) { s.save(path_text(path)); },
            py::arg("filename"), "The parameters, in MOG2's file format (cv2's save()).")
        .def(
            "saveModel", [](const MOG2Subtractor& s, const py::object& path) { s.saveModel(path_text(path)); },
            py::arg("path"), "The trained model (save_state's format); ValueError before the first frame.")
        .def(
            "loadModel", [](MOG2Subtractor& s, const py::object& path) { s.loadModel(path_text(path)); },
            py::arg("path"), "Continues from a saveModel file; the parameters stay this subtractor's.")
        .def("getBackendName", &MOG2Subtractor::getBackendName)
        .def("getFramesSeen", &MOG2Subtractor::getFramesSeen, "Frames learned since the model started.");

    m.def(
        "createBackgroundSubtractorMOG2",
        [](int history, double varThreshold, bool detectShadows, const std::string& backend) {
            // cv::Ptr derives from std::shared_ptr, the holder pybind11 knows.
            return std::shared_ptr<MOG2Subtractor>(
                rgbdgmm::createMOG2Subtractor(history, varThreshold, detectShadows, backend));
        },
        py::arg("history") = 500, py::arg("varThreshold") = 16.0, py::arg("detectShadows") = true,
        py::arg("backend") = "scalar",
        "cv2.createBackgroundSubtractorMOG2's drop-in; backend: a name of backends().");
}

void bind_rgbd(py::module_& m)
{
    py::class_<BackgroundSubtractorRGBD, std::shared_ptr<BackgroundSubtractorRGBD>> c(m, "BackgroundSubtractorRGBD", R"doc(
Colour and depth mixtures fused by a rule. Made by createBackgroundSubtractorRGBD().
Colour uint8 (H, W, 3) BGR; depth uint16 (H, W) millimetres or float32 (H, W) metres
(0, and NaN for float, = no reading), of the colour frame's size without a
calibration, of the depth camera's with one.
)doc");
    c.def(
         "apply",
         [](BackgroundSubtractorRGBD& s, const py::array& colour, const py::array& depth, const py::object& fgmask,
            double learningRate) {
             const Frame cf = colour_frame(colour, false);
             const Frame df = depth_frame(depth);
             cv::Mat mask;
             {
                 py::gil_scoped_release unlocked;
                 s.apply(cf.mat, df.mat, mask, learningRate);
             }
             return deliver(std::move(mask), fgmask);
         },
         py::arg("colour"), py::arg("depth"), py::arg("fgmask") = py::none(), py::arg("learningRate") = -1.0,
         "The fused mask (uint8 (H, W), 0 / 255) of the colour frame's size.")
        .def(
            "getColourMask",
            [](const BackgroundSubtractorRGBD& s) {
                cv::Mat mask;
                s.getColourMask(mask);
                return to_array(std::move(mask));
            },
            "The last frame's colour mask (0 / 255, shadows 127); None before the first frame.")
        .def(
            "getDepthMask",
            [](const BackgroundSubtractorRGBD& s) {
                cv::Mat mask;
                s.getDepthMask(mask);
                return to_array(std::move(mask));
            },
            "The last frame's depth mask in the colour frame (registered where there is a calibration).")
        .def(
            "getBackgroundImage",
            [](const BackgroundSubtractorRGBD& s) {
                cv::Mat b;
                s.getBackgroundImage(b);
                return to_array(std::move(b));
            },
            "The colour background (uint8 (H, W, 3)); None before the first frame.")
        .def(
            "getDepthBackgroundImage",
            [](const BackgroundSubtractorRGBD& s) {
                cv::Mat b;
                s.getDepthBackgroundImage(b);
                return to_array(std::move(b));
            },
            "The depth background in millimetres (uint16, the depth model's grid); None before the first frame.")
        .def("getParams", &BackgroundSubtractorRGBD::getParams, "A copy of the parameters.")
        .def("setParams", &BackgroundSubtractorRGBD::setParams, py::arg("params"),
             "Checked at once (ValueError); used from the next frame, the model kept.")
        .def("getNMixtures", &BackgroundSubtractorRGBD::getNMixtures)
        .def("getFusionName", &BackgroundSubtractorRGBD::getFusionName)
        .def("getBackendName", &BackgroundSubtractorRGBD::getBackendName)
        .def("clear", &BackgroundSubtractorRGBD::clear, "Forgets the model: the next frame starts a new one.")
        .def("getDefaultName", [](const BackgroundSubtractorRGBD& s) { return std::string(s.getDefaultName()); })
        .def(
            "saveModel", [](const BackgroundSubtractorRGBD& s, const py::object& path) { s.saveModel(path_text(path)); },
            py::arg("path"), "The trained model (save_state's format); ValueError before the first frame.")
        .def(
            "loadModel", [](BackgroundSubtractorRGBD& s, const py::object& path) { s.loadModel(path_text(path)); },
            py::arg("path"), "Continues from a saveModel file of this fusion rule.");

    m.def(
        "createBackgroundSubtractorRGBD",
        [](const std::string& fusion, const py::object& calibration, const std::string& backend,
           const std::optional<rgbdgmm::Params>& params, int nmixtures) {
            return std::shared_ptr<BackgroundSubtractorRGBD>(rgbdgmm::createBackgroundSubtractorRGBD(
                fusion, backend, calibration_of(calibration), params.value_or(rgbdgmm::Params{}), nmixtures));
        },
        py::arg("fusion") = rgbdgmm::DefaultFusionRule::name, py::arg("calibration") = py::none(),
        py::arg("backend") = "scalar", py::arg("params") = py::none(), py::arg("nmixtures") = 5,
        "fusion: a name of fusion_rules() (default the tool's); calibration: None (depth registered to "
        "colour already), \"kinect-v1\" (the built-in Kinect v1 calibration) or a calibration YAML path "
        "('rgbdgmm calibration' writes one); backend: a name of backends(); params: Params() (the default); "
        "nmixtures: 3 or 5.");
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
