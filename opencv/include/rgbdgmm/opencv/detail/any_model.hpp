// rgbdgmm/opencv/detail/any_model.hpp - run-time choice of a compile-time
// policy for the OpenCV subtractors (subtractor.hpp): one abstract model over
// cv::Mat frames, one template implementation Model<P, Backend> wrapping a
// Segmenter, and the factories that pick M, the layouts, the fusion rule and
// the backend by run-time value. The backends come from rgbdgmm::BuiltBackends
// (backend_list.hpp) and the rules from BuiltInFusionRules (fusion_list.hpp),
// so neither is listed here.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <rgbdgmm/backend_list.hpp>
#include <rgbdgmm/backends/all.hpp>
#include <rgbdgmm/fusion_list.hpp>
#include <rgbdgmm/opencv.hpp>
#include <rgbdgmm/segmenter.hpp>

namespace rgbdgmm::detail {

/// One segmenter of any compiled-in policy and backend, fed cv::Mats.
class AnyModel {
public:
    virtual ~AnyModel() = default;
    /// colour and/or depth as the policy takes them (the one it lacks is
    /// ignored). `params` replace the model's from this frame on; every input
    /// is checked before the model is touched.
    virtual const Result& apply(const cv::Mat& colour, const cv::Mat& depth, const Params& params, double learning_rate) = 0;
    /// The colour background under `params` (MOG2 reads backgroundRatio when asked).
    virtual Plane<std::uint8_t> background_colour(const Params& params) = 0;
    /// The depth background in mm; empty for a policy without depth.
    virtual Plane<std::uint16_t> background_depth(const Params& params) = 0;
    virtual State state() const = 0;
    virtual void set_state(const State& s) = 0;
    virtual int width() const = 0;
    virtual int height() const = 0;
};

template <class P, class Backend>
class Model final : public AnyModel {
public:
    Model(int width, int height, const Params& params, const std::optional<Calibration>& calibration,
          RegistrationOrder order)
    {
        if constexpr (P::has_colour && P::has_depth) {
            if (calibration) {
                seg_.emplace(*calibration, params, order);
                return;
            }
        }
        (void)calibration;
        (void)order;
        seg_.emplace(width, height, params);
    }
    const Result& apply(const cv::Mat& colour, const cv::Mat& depth, const Params& params, double learning_rate) override
    {
        validate_learning_rate(learning_rate);
        seg_->set_params(params);
        if constexpr (P::has_colour && P::has_depth)
            return seg_->apply(view(colour), view(depth), learning_rate);
        else if constexpr (P::has_colour)
            return seg_->apply(view(colour), learning_rate);
        else
            return seg_->apply(view(depth), learning_rate);
    }
    Plane<std::uint8_t> background_colour(const Params& params) override
    {
        seg_->set_params(params);
        if constexpr (P::has_colour)
            return seg_->background_colour();
        else
            return {};
    }
    Plane<std::uint16_t> background_depth(const Params& params) override
    {
        seg_->set_params(params);
        if constexpr (P::depth_mixture)
            return seg_->background_depth();
        else
            return {};
    }
    State state() const override { return seg_->state(); }
    void set_state(const State& s) override { seg_->set_state(s); }
    int width() const override { return seg_->width(); }
    int height() const override { return seg_->height(); }

private:
    std::optional<Segmenter<P, Backend>> seg_;
};

/// The mixture counts compiled in; nmixtures must be one of them.
inline constexpr int mixture_counts[] = {3, 5};
inline std::string mixture_counts_text() { return "3 or 5"; }

template <class F>
auto with_mixtures(int modes, F&& f) -> decltype(f(std::integral_constant<int, 3>{}))
{
    switch (modes) {
    case 3: return f(std::integral_constant<int, 3>{});
    case 5: return f(std::integral_constant<int, 5>{});
    default:
        throw std::invalid_argument("rgbdgmm: nmixtures = " + std::to_string(modes) + "; the subtractor is built for " +
                                    mixture_counts_text());
    }
}

template <class T>
struct layout_tag {
    using type = T;
};

/// The colour layout of a frame type: CV_8UC3 BGR like MOG2's frames, CV_8UC1
/// grey (MOG2's one-channel model).
inline const char* colour_types_text() { return "CV_8UC3 (BGR) or CV_8UC1 (grey)"; }
inline bool colour_type_ok(int type) { return type == CV_8UC3 || type == CV_8UC1; }
template <class F>
auto with_colour_layout(int type, F&& f) -> decltype(f(layout_tag<ColourBgr8>{}))
{
    if (type == CV_8UC3) return f(layout_tag<ColourBgr8>{});
    if (type == CV_8UC1) return f(layout_tag<Gray8>{});
    throw std::invalid_argument("rgbdgmm: colour frame of type " + cv::typeToString(type) + "; expected " +
                                colour_types_text());
}

/// The depth layout of a frame type: CV_16UC1 millimetres, CV_32FC1 metres.
inline const char* depth_types_text() { return "CV_16UC1 (millimetres) or CV_32FC1 (metres)"; }
inline bool depth_type_ok(int type) { return type == CV_16UC1 || type == CV_32FC1; }
template <class F>
auto with_depth_layout(int type, F&& f) -> decltype(f(layout_tag<Depth16>{}))
{
    if (type == CV_16UC1) return f(layout_tag<Depth16>{});
    if (type == CV_32FC1) return f(layout_tag<DepthMetres32>{});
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

/// Throws the backend list's message where `backend` is not built in.
inline void check_backend_name(const std::string& backend)
{
    with_backend<BuiltBackends>(backend, [](auto) { return 0; });
}

/// What a model is made of; the factories below pick the policy from it.
struct ModelSpec {
    std::string backend = "scalar";
    int modes = 5;
    int colour_type = CV_8UC3;
    int depth_type = -1;  ///< -1: colour only (MOG2)
    std::string fusion;   ///< RGB-D only: a rule of BuiltInFusionRules
    std::optional<Calibration> calibration;
    RegistrationOrder order = RegistrationOrder::foreground;
};

/// A model of spec's policy for frames of width x height (colour frame size;
/// a calibration fixes both sizes itself). Templates, so that only a program
/// that makes a model compiles the policies.
template <class Backends = BuiltBackends>
std::unique_ptr<AnyModel> make_model(const ModelSpec& spec, int width, int height, const Params& params)
{
    return with_backend<Backends>(spec.backend, [&](auto backend) -> std::unique_ptr<AnyModel> {
        using Backend = typename decltype(backend)::type;
        return with_mixtures(spec.modes, [&](auto modes) -> std::unique_ptr<AnyModel> {
            using M = Mixtures<decltype(modes)::value>;
            if (spec.depth_type < 0) {
                return with_colour_layout(spec.colour_type, [&](auto colour) -> std::unique_ptr<AnyModel> {
                    using P = Policy<M, typename decltype(colour)::type, NoDepth>;
                    return std::make_unique<Model<P, Backend>>(width, height, params, spec.calibration, spec.order);
                });
            }
            if (spec.colour_type != CV_8UC3)
                throw std::invalid_argument("rgbdgmm: colour frame of type " + cv::typeToString(spec.colour_type) +
                                            "; the RGB-D subtractor expects CV_8UC3 (BGR)");
            return with_depth_layout(spec.depth_type, [&](auto depth) -> std::unique_ptr<AnyModel> {
                return with_fusion_rule<BuiltInFusionRules>(spec.fusion, [&](auto rule) -> std::unique_ptr<AnyModel> {
                    using P = Policy<M, ColourBgr8, typename decltype(depth)::type, typename decltype(rule)::type>;
                    return std::make_unique<Model<P, Backend>>(width, height, params, spec.calibration, spec.order);
                });
            });
        });
    });
}

}  // namespace rgbdgmm::detail
