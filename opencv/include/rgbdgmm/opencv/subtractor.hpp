// rgbdgmm/opencv/subtractor.hpp - OpenCV drop-in subtractors (target rgbdgmm::opencv).
//
//   cv::Ptr<cv::BackgroundSubtractorMOG2> mog2 = rgbdgmm::createBackgroundSubtractorMOG2();  // was cv::
//   mog2->apply(frame, mask);   // the same masks and background images as OpenCV's MOG2
//
//   cv::Ptr<rgbdgmm::BackgroundSubtractorRGBD> rgbd = rgbdgmm::createBackgroundSubtractorRGBD();
//   rgbd->apply(colour, depth, mask);   // fused; getColourMask(), getDepthMask()
//
// MOG2Subtractor implements all of cv::BackgroundSubtractorMOG2 on the colour
// mixture (frames CV_8UC3 BGR or CV_8UC1 grey; a change of frame size or type
// starts a new model, as MOG2 does), on any backend built in, and adds
// saveModel / loadModel (the trained state, rgbdgmm::save_state's format).
// createBackgroundSubtractorMOG2 returns a MOG2Subtractor: createMOG2Subtractor
// gives the same object typed, or dynamic_cast the cv::Ptr's pointee to it.
//
// Where MOG2 behaves otherwise:
//  - nmixtures is 3 or 5 (the compiled-in counts): setNMixtures / read of
//    another value throws std::invalid_argument and keeps the model; a new
//    count starts a new model (MOG2 would keep a model of the old shape).
//  - Setters check their value at once, against the other current values
//    (rgbdgmm::validate): a bad one throws std::invalid_argument naming the
//    setter, the parameter and the rule, and is not stored, so the
//    subtractor goes on exactly as before. The order varMin <= varInit <=
//    varMax holds after every setter: to move the range, widen it first.
//    shadowValue must be 1..254. Values are rounded to float where MOG2
//    stores a float, so the getters return what MOG2's return. read() takes
//    a file's values all or none, by the same checks.
//  - learningRate must be negative (automatic), in [0, 1], and 1 restarts the
//    model, as in MOG2; an empty frame or one of another type is refused.
//  - clear() forgets the model (the next frame starts a new one).
// Every error is std::invalid_argument (std::runtime_error where a file
// cannot be read or a backend cannot start), never a half-changed model.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <rgbdgmm/any_segmenter.hpp>
#include <rgbdgmm/backends/all.hpp>
#include <rgbdgmm/opencv.hpp>
#include <rgbdgmm/state.hpp>

namespace rgbdgmm {

namespace detail {

/// The layout pairs the subtractors offer: MOG2's BGR or grey frames, and BGR
/// with either depth layout (each with every fusion rule).
using SubtractorStreams = StreamList<Streams<ColourBgr8, NoDepth>, Streams<Gray8, NoDepth>, Streams<ColourBgr8, Depth16>,
                                     Streams<ColourBgr8, DepthMetres32>>;

inline void check_mixtures(int modes)
{
    if (!is_any_mixture_count(modes))
        throw std::invalid_argument("rgbdgmm: nmixtures = " + std::to_string(modes) + "; the subtractor is built for " +
                                    any_mixture_counts_text());
}

/// The colour layout of a frame type: CV_8UC3 BGR like MOG2's frames, CV_8UC1
/// grey (MOG2's one-channel model).
inline const char* colour_types_text() { return "CV_8UC3 (BGR) or CV_8UC1 (grey)"; }
inline bool colour_type_ok(int type) { return type == CV_8UC3 || type == CV_8UC1; }
inline std::string colour_layout_of(int type)
{
    if (type == CV_8UC3) return ColourBgr8::name;
    if (type == CV_8UC1) return Gray8::name;
    throw std::invalid_argument("rgbdgmm: colour frame of type " + cv::typeToString(type) + "; expected " +
                                colour_types_text());
}

/// The depth layout of a frame type: CV_16UC1 millimetres, CV_32FC1 metres.
inline const char* depth_types_text() { return "CV_16UC1 (millimetres) or CV_32FC1 (metres)"; }
inline bool depth_type_ok(int type) { return type == CV_16UC1 || type == CV_32FC1; }
inline std::string depth_layout_of(int type)
{
    if (type == CV_16UC1) return Depth16::name;
    if (type == CV_32FC1) return DepthMetres32::name;
    throw std::invalid_argument("rgbdgmm: depth frame of type " + cv::typeToString(type) + "; expected " +
                                depth_types_text());
}

/// The frame type of a layout a saved state names; -1 for none of ours.
inline int cv_type_of_layout(const std::string& name)
{
    if (name == ColourBgr8::name) return CV_8UC3;
    if (name == Gray8::name) return CV_8UC1;
    if (name == Depth16::name) return CV_16UC1;
    if (name == DepthMetres32::name) return CV_32FC1;
    return -1;
}

/// What a subtractor's model is made of, by frame types.
struct ModelSpec {
    std::string backend = "scalar";
    int modes = 5;
    int colour_type = CV_8UC3;
    int depth_type = -1;  ///< -1: colour only (MOG2)
    std::string fusion;   ///< RGB-D only: a rule of BuiltInFusionRules
    std::optional<Calibration> calibration;
    RegistrationOrder order = RegistrationOrder::foreground;
};

/// The model of spec's policy for frames of width x height (colour frame
/// size; a calibration fixes both sizes itself). A template, so that only a
/// program that makes a model compiles the policies.
template <class Backends = BuiltBackends>
std::unique_ptr<AnySegmenter> make_model(const ModelSpec& spec, int width, int height, const Params& params)
{
    check_mixtures(spec.modes);  // a saved state's count, in this message
    AnySegmenterSpec s;
    s.backend = spec.backend;
    s.mixtures = spec.modes;
    s.width = width;
    s.height = height;
    s.params = params;
    if (spec.depth_type < 0) {
        s.colour = colour_layout_of(spec.colour_type);
    } else {
        if (spec.colour_type != CV_8UC3)
            throw std::invalid_argument("rgbdgmm: colour frame of type " + cv::typeToString(spec.colour_type) +
                                        "; the RGB-D subtractor expects CV_8UC3 (BGR)");
        s.depth = depth_layout_of(spec.depth_type);
        s.fusion = spec.fusion;
        s.calibration = spec.calibration;
        s.order = spec.order;
    }
    return make_any_segmenter<SubtractorStreams, Backends>(s);
}

inline void copy_plane(const Plane<std::uint8_t>& p, cv::OutputArray out)
{
    if (p.empty()) {
        out.release();
        return;
    }
    to_mat(p).copyTo(out);
}

inline cv::Mat frame_of(cv::InputArray in, const char* what, const char* expected)
{
    cv::Mat m = in.getMat();
    if (m.empty()) throw std::invalid_argument(std::string("rgbdgmm: empty ") + what + " frame; expected " + expected);
    if (m.dims != 2)
        throw std::invalid_argument(std::string("rgbdgmm: ") + what + " frame with " + std::to_string(m.dims) +
                                    " dimensions; expected a 2-D image");
    return m;
}

}  // namespace detail

// The subtractors make their models on the backends, whose code depends on
// the lane count: they are in the lane namespace too (kernel/compat.h).
inline namespace RGBDGMM_LANE_ABI {

/// What both subtractors share: the parameters, the model (made on the
/// first frame, when its size is known) and its file.
class SubtractorCore {
public:
    using ModelSpec = detail::ModelSpec;

    explicit SubtractorCore(ModelSpec spec) : spec_(std::move(spec))
    {
        with_backend<BuiltBackends>(spec_.backend, [](auto) { return 0; });  // its message where not built
        detail::check_mixtures(spec_.modes);
    }

    /// The model for frames of this size and these types: the current one,
    /// or a new one where the size or a type changed (MOG2's re-initialisation).
    /// Checks everything first; on an error the current model stays.
    AnySegmenter& model_for(int width, int height, int colour_type, int depth_type, double learning_rate)
    {
        validate(params_);
        validate_learning_rate(learning_rate);
        if (!model_ || model_->width() != width || model_->height() != height || spec_.colour_type != colour_type ||
            spec_.depth_type != depth_type) {
            ModelSpec spec = spec_;
            spec.colour_type = colour_type;
            spec.depth_type = depth_type;
            model_ = detail::make_model(spec, width, height, params_);
            spec_ = spec;
        }
        return *model_;
    }

    /// Frames through the model, under this subtractor's parameters.
    const Result& apply(AnySegmenter& m, const cv::Mat& colour, const cv::Mat& depth, double learning_rate)
    {
        return m.apply(view(colour), view(depth), params_, learning_rate);
    }
    /// The model's backgrounds under this subtractor's parameters (MOG2 reads
    /// backgroundRatio when asked).
    Plane<std::uint8_t> background_colour() const
    {
        model_->set_params(params_);
        return model_->background_colour();
    }
    Plane<std::uint16_t> background_depth() const
    {
        model_->set_params(params_);
        return model_->background_depth();
    }

    void set_modes(int modes)
    {
        detail::check_mixtures(modes);
        if (modes == spec_.modes) return;
        spec_.modes = modes;
        model_.reset();
    }

    void save(const std::string& path) const
    {
        if (path.empty()) throw std::invalid_argument(std::string("rgbdgmm: saveModel: ") + file_problem_empty());
        if (!model_) throw std::invalid_argument("rgbdgmm: saveModel: there is no model yet; apply() a frame first");
        save_state(model_->state(), path);
    }

    /// A model of the file's policy and size, for frames of the layouts it
    /// names; the parameters stay this subtractor's own.
    void load(const std::string& path)
    {
        if (path.empty()) throw std::invalid_argument(std::string("rgbdgmm: loadModel: ") + file_problem_empty());
        const State s = load_state(path);
        const StatePolicy& p = s.policy;
        const bool rgbd = spec_.depth_type >= 0 || !spec_.fusion.empty();
        const int colour_type = detail::cv_type_of_layout(p.colour);
        const int depth_type = p.depth == NoDepth::name ? -1 : detail::cv_type_of_layout(p.depth);
        const bool fits = rgbd ? (colour_type == CV_8UC3 && depth_type >= 0 && p.fusion == spec_.fusion)
                               : (colour_type >= 0 && p.depth == NoDepth::name);
        if (!fits)
            throw std::invalid_argument("rgbdgmm: loadModel: " + path + " holds a model of " + p.describe() +
                                        "; this subtractor takes " +
                                        (rgbd ? "ColourBgr8 with Depth16 or DepthMetres32, fusion " + spec_.fusion
                                              : std::string("ColourBgr8 or Gray8 without depth")));
        ModelSpec spec = spec_;
        spec.modes = p.modes;
        spec.colour_type = colour_type;
        spec.depth_type = depth_type;
        std::unique_ptr<AnySegmenter> m = detail::make_model(spec, s.colour.width, s.colour.height, params_);
        m->set_state(s);
        model_ = std::move(m);
        spec_ = spec;
    }

    Params params_;
    ModelSpec spec_;
    std::unique_ptr<AnySegmenter> model_;

private:
    static const char* file_problem_empty() { return "an empty path; expected a file name"; }
};

/// cv::BackgroundSubtractorMOG2 on rgbdgmm's colour mixture (see the top of this file).
class MOG2Subtractor : public cv::BackgroundSubtractorMOG2 {
public:
    /// The name and key set MOG2's write() uses, so that files are interchangeable.
    static constexpr const char* file_name = "BackgroundSubtractor.MOG2";

    explicit MOG2Subtractor(int history = 500, double varThreshold = 16, bool detectShadows = true,
                            const std::string& backend = "scalar")
        : core_(spec(backend))
    {
        round_as_mog2(colour());
        setHistory(history);
        setVarThreshold(varThreshold);
        setDetectShadows(detectShadows);
    }

    void apply(cv::InputArray image, cv::OutputArray fgmask, double learningRate = -1) override
    {
        const cv::Mat frame = detail::frame_of(image, "colour", detail::colour_types_text());
        if (!detail::colour_type_ok(frame.type()))
            throw std::invalid_argument("rgbdgmm: colour frame of type " + cv::typeToString(frame.type()) + "; expected " +
                                        detail::colour_types_text());
        AnySegmenter& m = core_.model_for(frame.cols, frame.rows, frame.type(), -1, learningRate);
        detail::copy_plane(core_.apply(m, frame, cv::Mat(), learningRate).fused_mask, fgmask);
    }

    /// Empty before the first frame, as MOG2's.
    void getBackgroundImage(cv::OutputArray backgroundImage) const override
    {
        if (!core_.model_) {
            backgroundImage.release();
            return;
        }
        detail::copy_plane(core_.background_colour(), backgroundImage);
    }

    // Each setter checks its value first (set_checked): see the top of this file.
    int getHistory() const override { return colour().history; }
    void setHistory(int v) override { set_checked("setHistory", &MixtureParams::history, v, v); }
    int getNMixtures() const override { return core_.spec_.modes; }
    /// 3 or 5; another count starts a new model, an unbuilt one throws.
    void setNMixtures(int nmixtures) override { core_.set_modes(nmixtures); }
    double getBackgroundRatio() const override { return colour().backgroundRatio; }
    void setBackgroundRatio(double v) override
    {
        set_checked("setBackgroundRatio", &MixtureParams::backgroundRatio, as_float(v), v);
    }
    double getVarThreshold() const override { return colour().varThreshold; }
    void setVarThreshold(double v) override { set_checked("setVarThreshold", &MixtureParams::varThreshold, v, v); }
    double getVarThresholdGen() const override { return colour().varThresholdGen; }
    void setVarThresholdGen(double v) override
    {
        set_checked("setVarThresholdGen", &MixtureParams::varThresholdGen, as_float(v), v);
    }
    double getVarInit() const override { return colour().varInit; }
    void setVarInit(double v) override { set_checked("setVarInit", &MixtureParams::varInit, as_float(v), v); }
    double getVarMin() const override { return colour().varMin; }
    void setVarMin(double v) override { set_checked("setVarMin", &MixtureParams::varMin, as_float(v), v); }
    double getVarMax() const override { return colour().varMax; }
    void setVarMax(double v) override { set_checked("setVarMax", &MixtureParams::varMax, as_float(v), v); }
    double getComplexityReductionThreshold() const override { return colour().complexityReductionThreshold; }
    void setComplexityReductionThreshold(double v) override
    {
        set_checked("setComplexityReductionThreshold", &MixtureParams::complexityReductionThreshold, as_float(v), v);
    }
    bool getDetectShadows() const override { return colour().detectShadows; }
    void setDetectShadows(bool detectShadows) override { colour().detectShadows = detectShadows; }
    /// rgbdgmm's own, not MOG2's: the spatial-coherence stage's window
    /// (Params::spatialWindow), voting by the median (spatialKeep 4). 1, the
    /// default: off, MOG2's masks.
    int getSpatialWindow() const { return spatial_window(core_.params_, false); }
    void setSpatialWindow(int window)
    {
        Params p = core_.params_;
        p.spatialWindow = window;
        try {
            validate(p);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument("rgbdgmm: setSpatialWindow(" + std::to_string(window) +
                                        ") refused, nothing changed: " + without_prefix(e.what()));
        }
        core_.params_ = p;
    }
    int getShadowValue() const override { return colour().shadowValue; }
    void setShadowValue(int v) override { set_checked("setShadowValue", &MixtureParams::shadowValue, v, v); }
    double getShadowThreshold() const override { return colour().shadowThreshold; }
    void setShadowThreshold(double v) override
    {
        set_checked("setShadowThreshold", &MixtureParams::shadowThreshold, as_float(v), v);
    }

    using cv::Algorithm::write;
    /// The keys, order and number types of MOG2's write().
    void write(cv::FileStorage& fs) const override
    {
        const MixtureParams& p = colour();
        writeFormat(fs);
        fs << "name" << file_name << "history" << p.history << "nmixtures" << core_.spec_.modes << "backgroundRatio"
           << p.backgroundRatio << "varThreshold" << p.varThreshold << "varThresholdGen" << p.varThresholdGen
           << "varInit" << p.varInit << "varMin" << p.varMin << "varMax" << p.varMax << "complexityReductionThreshold"
           << p.complexityReductionThreshold << "detectShadows" << static_cast<int>(p.detectShadows) << "shadowValue"
           << p.shadowValue << "shadowThreshold" << p.shadowThreshold;
    }

    /// Reads what write() or MOG2's write() wrote. A node of another name or
    /// an nmixtures not built in throws std::invalid_argument and changes
    /// nothing; a key that is absent keeps its current value.
    void read(const cv::FileNode& fn) override
    {
        const std::string name = fn["name"].empty() ? std::string() : static_cast<std::string>(fn["name"]);
        if (name != file_name)
            throw std::invalid_argument("rgbdgmm: MOG2Subtractor::read: node named '" + name + "'; expected '" +
                                        file_name + "'");
        MixtureParams p = colour();
        auto take = [&](const char* key, auto& field) {
            const cv::FileNode n = fn[key];
            if (n.empty()) return;
            using T = std::remove_reference_t<decltype(field)>;
            if constexpr (std::is_same_v<T, bool>)
                field = static_cast<int>(n) != 0;
            else if constexpr (std::is_same_v<T, int>)
                field = static_cast<int>(n);
            else
                field = static_cast<double>(n);
        };
        int modes = core_.spec_.modes;
        take("history", p.history);
        take("nmixtures", modes);
        take("backgroundRatio", p.backgroundRatio);
        take("varThreshold", p.varThreshold);
        take("varThresholdGen", p.varThresholdGen);
        take("varInit", p.varInit);
        take("varMin", p.varMin);
        take("varMax", p.varMax);
        take("complexityReductionThreshold", p.complexityReductionThreshold);
        take("detectShadows", p.detectShadows);
        take("shadowValue", p.shadowValue);
        take("shadowThreshold", p.shadowThreshold);
        round_as_mog2(p);
        try {
            validate(p, "colour");
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("rgbdgmm: MOG2Subtractor::read: ") + without_prefix(e.what()) +
                                        "; nothing was read");
        }
        core_.set_modes(modes);  // throws before anything changed
        colour() = p;
    }

    /// Forgets the model: the next frame starts a new one.
    void clear() override { core_.model_.reset(); }
    /// MOG2's: what cv::Algorithm::save names the node.
    cv::String getDefaultName() const override { return "BackgroundSubtractor_MOG2"; }

    /// The trained model (rgbdgmm::save_state's format; the parameters are
    /// write()'s). Throws std::invalid_argument before the first frame.
    void saveModel(const std::string& path) const { core_.save(path); }
    /// Continues from a saveModel file: its mixture count and frame type
    /// become this subtractor's, the parameters stay. A file of another
    /// policy (a depth model, a count not built in) or a damaged one throws,
    /// the model untouched.
    void loadModel(const std::string& path) { core_.load(path); }
    const std::string& getBackendName() const { return core_.spec_.backend; }
    /// Frames learned since the model started (0 before the first).
    std::uint64_t getFramesSeen() const { return core_.model_ ? core_.model_->state().frames_seen : 0; }

private:
    static detail::ModelSpec spec(const std::string& backend)
    {
        detail::ModelSpec s;
        s.backend = backend;
        return s;
    }
    static double as_float(double v) { return static_cast<double>(static_cast<float>(v)); }
    static std::string without_prefix(const std::string& message)
    {
        const std::string prefix = "rgbdgmm: ";
        return message.compare(0, prefix.size(), prefix) == 0 ? message.substr(prefix.size()) : message;
    }
    /// Stores `value` only where the colour set stays valid with it; else
    /// throws naming the setter and what broke, every value kept (a stored
    /// bad value would make every later call fail).
    template <class T>
    void set_checked(const char* setter, T MixtureParams::*field, T value, double given)
    {
        MixtureParams p = colour();
        p.*field = value;
        try {
            validate(p, "colour");
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("rgbdgmm: ") + setter + "(" + detail::number_text(given) +
                                        ") refused, nothing changed: " + without_prefix(e.what()));
        }
        colour() = p;
    }
    /// MOG2 keeps these as float: so do its getters and its files. The
    /// kernels read floats anyway, so no mask changes.
    static void round_as_mog2(MixtureParams& p)
    {
        for (double* v : {&p.backgroundRatio, &p.varThresholdGen, &p.varInit, &p.varMin, &p.varMax,
                          &p.complexityReductionThreshold, &p.shadowThreshold})
            *v = as_float(*v);
    }
    MixtureParams& colour() { return core_.params_.colour; }
    const MixtureParams& colour() const { return core_.params_.colour; }

    SubtractorCore core_;
};

/// The drop-in for cv::createBackgroundSubtractorMOG2, on the backend named
/// (a name of rgbdgmm::BuiltBackends; another throws std::invalid_argument
/// listing them). The object is a MOG2Subtractor.
inline cv::Ptr<MOG2Subtractor> createMOG2Subtractor(int history = 500, double varThreshold = 16,
                                                    bool detectShadows = true, const std::string& backend = "scalar")
{
    return cv::makePtr<MOG2Subtractor>(history, varThreshold, detectShadows, backend);
}
inline cv::Ptr<cv::BackgroundSubtractorMOG2> createBackgroundSubtractorMOG2(int history = 500, double varThreshold = 16,
                                                                            bool detectShadows = true,
                                                                            const std::string& backend = "scalar")
{
    return createMOG2Subtractor(history, varThreshold, detectShadows, backend);
}

/// Colour and depth, fused by a rule of BuiltInFusionRules: a
/// Segmenter<Policy<Mixtures<M>, ColourBgr8, Depth16 or DepthMetres32, Rule>>.
/// Depth frames CV_16UC1 (mm) or CV_32FC1 (metres); without a calibration
/// they are registered already (the colour frame's size; a size or type
/// change starts a new model), with one they have the depth camera's size
/// and are registered into the colour frame.
class BackgroundSubtractorRGBD : public cv::BackgroundSubtractor {
public:
    BackgroundSubtractorRGBD(const std::string& fusion, const std::string& backend,
                             const std::optional<Calibration>& calibration, const Params& params, int nmixtures)
        : core_(spec(fusion, backend, calibration, nmixtures))
    {
        validate(params);
        core_.params_ = params;
        if (calibration) {
            validate(*calibration);
            if (calibration->is_identity()) core_.spec_.calibration.reset();
        }
    }

    /// Refused: this subtractor needs the depth frame too.
    void apply(cv::InputArray, cv::OutputArray, double = -1) override
    {
        throw std::invalid_argument("rgbdgmm: BackgroundSubtractorRGBD needs a depth frame: call "
                                    "apply(colour, depth, fgmask[, learningRate])");
    }

    /// fgmask: the fused mask (0 / 255). learningRate as MOG2's.
    void apply(cv::InputArray colour, cv::InputArray depth, cv::OutputArray fgmask, double learningRate = -1)
    {
        const cv::Mat c = detail::frame_of(colour, "colour", "CV_8UC3 (BGR)");
        const cv::Mat d = detail::frame_of(depth, "depth", detail::depth_types_text());
        if (c.type() != CV_8UC3)
            throw std::invalid_argument("rgbdgmm: colour frame of type " + cv::typeToString(c.type()) +
                                        "; expected CV_8UC3 (BGR)");
        if (!detail::depth_type_ok(d.type()))
            throw std::invalid_argument("rgbdgmm: depth frame of type " + cv::typeToString(d.type()) + "; expected " +
                                        detail::depth_types_text());
        if (!core_.spec_.calibration && c.size() != d.size())
            throw std::invalid_argument("rgbdgmm: depth frame of " + std::to_string(d.cols) + "x" + std::to_string(d.rows) +
                                        "; without a calibration it must be registered to the colour frame, " +
                                        std::to_string(c.cols) + "x" + std::to_string(c.rows));
        int width = c.cols, height = c.rows;
        if (core_.spec_.calibration) {  // the calibration fixes the sizes; the Segmenter checks the frames
            width = core_.spec_.calibration->colour.width;
            height = core_.spec_.calibration->colour.height;
        }
        AnySegmenter& m = core_.model_for(width, height, CV_8UC3, d.type(), learningRate);
        const Result& r = core_.apply(m, c, d, learningRate);
        colour_mask_ = to_mat(r.colour_mask).clone();
        depth_mask_ = to_mat(r.depth_mask_in_colour_frame()).clone();
        detail::copy_plane(r.fused_mask, fgmask);
    }

    /// The colour background (CV_8UC3); empty before the first frame.
    void getBackgroundImage(cv::OutputArray backgroundImage) const override
    {
        if (!core_.model_) return backgroundImage.release();
        detail::copy_plane(core_.background_colour(), backgroundImage);
    }
    /// The depth background in mm (CV_16UC1, the depth model's grid); empty before the first frame.
    void getDepthBackgroundImage(cv::OutputArray backgroundImage) const
    {
        if (!core_.model_) return backgroundImage.release();
        to_mat(core_.background_depth()).copyTo(backgroundImage);
    }
    /// The last frame's colour mask (0 / 255, 127 = shadow) and depth mask in
    /// the colour frame (registered where there is a calibration).
    void getColourMask(cv::OutputArray mask) const { colour_mask_.copyTo(mask); }
    void getDepthMask(cv::OutputArray mask) const { depth_mask_.copyTo(mask); }

    const Params& getParams() const { return core_.params_; }
    /// Checked at once; applies from the next frame, the model kept.
    void setParams(const Params& params)
    {
        validate(params);
        core_.params_ = params;
    }
    int getNMixtures() const { return core_.spec_.modes; }
    const std::string& getFusionName() const { return core_.spec_.fusion; }
    const std::string& getBackendName() const { return core_.spec_.backend; }

    void clear() override
    {
        core_.model_.reset();
        colour_mask_.release();
        depth_mask_.release();
    }
    cv::String getDefaultName() const override { return "rgbdgmm.BackgroundSubtractorRGBD"; }
    void saveModel(const std::string& path) const { core_.save(path); }
    /// A file of this subtractor's fusion rule (any depth layout, mixture count 3 or 5).
    void loadModel(const std::string& path) { core_.load(path); }

private:
    static detail::ModelSpec spec(const std::string& fusion, const std::string& backend,
                                  const std::optional<Calibration>& calibration, int nmixtures)
    {
        with_fusion_rule<BuiltInFusionRules>(fusion, [](auto) { return 0; });
        detail::ModelSpec s;
        s.backend = backend;
        s.modes = nmixtures;
        s.fusion = fusion;
        s.depth_type = CV_16UC1;
        s.calibration = calibration;
        return s;
    }

    SubtractorCore core_;
    cv::Mat colour_mask_, depth_mask_;
};

/// fusion: a name of BuiltInFusionRules ("list1", "veto", "margin", "chroma";
/// default DefaultFusionRule, the tool's); backend: a name of BuiltBackends;
/// calibration: none = depth already registered to colour; nmixtures 3 or 5.
inline cv::Ptr<BackgroundSubtractorRGBD> createBackgroundSubtractorRGBD(
    const std::string& fusion = DefaultFusionRule::name, const std::string& backend = "scalar",
    const std::optional<Calibration>& calibration = std::nullopt, const Params& params = Params{}, int nmixtures = 5)
{
    return cv::makePtr<BackgroundSubtractorRGBD>(fusion, backend, calibration, params, nmixtures);
}

}  // namespace RGBDGMM_LANE_ABI
}  // namespace rgbdgmm
