#include "settings.hpp"

#include <rgbdgmm/backend_list.hpp>
#include <rgbdgmm/backends/all.hpp>
#include <rgbdgmm/file_check.hpp>
#include <rgbdgmm/fusion_list.hpp>
#include <rgbdgmm/opencv/calibration.hpp>
#include <rgbdgmm/any_segmenter.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace rgbdgmm_gst {

namespace {

namespace fs = std::filesystem;

std::string backends_text() { return rgbdgmm::backend_names_text<rgbdgmm::BuiltBackends>(); }

std::string fusions_text()
{
    std::string s;
    for (const std::string& n : rgbdgmm::fusion_rule_names<rgbdgmm::BuiltInFusionRules>()) s += (s.empty() ? "" : ", ") + n;
    return s;
}

constexpr guint max_group_timeout_ms = 3600000;  // an hour: far beyond any frame interval

std::string number_text(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

}  // namespace

Settings::Settings() : fusion(rgbdgmm::DefaultFusionRule::name) {}

rgbdgmm::Params Settings::params() const
{
    rgbdgmm::Params p;
    p.colour.history = history;
    p.depth.history = history;
    p.colour.varThreshold = var_threshold;
    p.colour.detectShadows = detect_shadows;
    p.learningRate = learning_rate;
    p.spatialWindow = spatial_window;
    p.spatialKeep = spatial_keep;
    return p;
}

void install_properties(GObjectClass* klass, bool rgbd)
{
    // Not G_PARAM_STATIC_STRINGS: GLib copies the blurbs built here. The
    // numeric ranges are wide on purpose: a value GLib refused would only
    // print a warning and keep the old one, so the checks are start()'s,
    // which posts an error on the bus.
    const GParamFlags plain = static_cast<GParamFlags>(G_PARAM_READWRITE | GST_PARAM_MUTABLE_READY);
    const GParamFlags live = static_cast<GParamFlags>(G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING);
    g_object_class_install_property(
        klass, PROP_BACKEND,
        g_param_spec_string("backend", "Backend",
                            ("Where the mixture runs: one of " + backends_text() +
                                            " (every one gives the same masks)").c_str(),
                            "scalar", plain));
    g_object_class_install_property(
        klass, PROP_MIXTURES,
        g_param_spec_int("mixtures", "Mixtures", ("Gaussians per pixel: " + rgbdgmm::any_mixture_counts_text()).c_str(), 0,
                         G_MAXINT, 5, plain));
    g_object_class_install_property(
        klass, PROP_HISTORY,
        g_param_spec_int("history", "History",
                         "Frames of history (>= 1); the automatic learning rate is 1/history. Both mixtures",
                         G_MININT, G_MAXINT, 500, live));
    g_object_class_install_property(
        klass, PROP_VAR_THRESHOLD,
        g_param_spec_double("var-threshold", "Variance threshold",
                            "Colour mixture: a pixel is background if its squared distance < var-threshold * variance "
                            "(0 < value <= 1e6; MOG2's varThreshold)",
                            -G_MAXDOUBLE, G_MAXDOUBLE, 16.0, live));
    g_object_class_install_property(
        klass, PROP_DETECT_SHADOWS,
        g_param_spec_boolean("detect-shadows", "Detect shadows",
                             "Colour mixture: recognise shadows, which then count as background in the mask", TRUE, live));
    g_object_class_install_property(
        klass, PROP_SPATIAL_WINDOW,
        g_param_spec_int("spatial-window", "Spatial window",
                         ("The spatial-coherence stage: a vote over each mask pixel's K x K window (K odd, up to "
                          "15; 1 = off). 0: the element's default, " +
                          std::to_string(rgbdgmm::rgbd_spatial_window) +
                          " for rgbdgmmrgbd's fused masks, off for rgbdgmmsegment (whose masks equal OpenCV MOG2's)")
                             .c_str(),
                         G_MININT, G_MAXINT, 0, plain));
    g_object_class_install_property(
        klass, PROP_SPATIAL_KEEP,
        g_param_spec_int("spatial-keep", "Spatial keep",
                         "The vote's rule: foreground stays while more than N eighths of its window are foreground "
                         "(anything becomes foreground above half); 4: a binary median, 1: one-pixel lines and "
                         "corners stay; 1 to 7. 0: the element's default, 1 for rgbdgmmrgbd, 4 for rgbdgmmsegment",
                         G_MININT, G_MAXINT, 0, plain));
    g_object_class_install_property(
        klass, PROP_LEARNING_RATE,
        g_param_spec_double("learning-rate", "Learning rate",
                            "Negative: automatic (1/min(2n, history)); 0: classify only; up to 1 (1 restarts the model)",
                            -G_MAXDOUBLE, G_MAXDOUBLE, -1.0, live));
    g_object_class_install_property(
        klass, PROP_STATE_FILE,
        g_param_spec_string("state-file", "State file",
                            "A trained model: loaded at start when the file exists, saved at end of stream "
                            "(rgbdgmm's state format, as the tool's --dump-state)",
                            nullptr, plain));
    g_object_class_install_property(
        klass, PROP_GROUP,
        g_param_spec_string("group", "Group",
                            "Elements of one group name (and kind) in this process run their frames as one batch, "
                            "one engine pass per frame cycle, each stream's mask the same as alone; empty: no group",
                            nullptr, plain));
    g_object_class_install_property(
        klass, PROP_GROUP_SIZE,
        g_param_spec_uint("group-size", "Group size",
                          "Members the group's first batch waits for (at most group-timeout); 0: the members in "
                          "PAUSED or above when the first frame arrives",
                          0, G_MAXUINT, 0, plain));
    g_object_class_install_property(
        klass, PROP_GROUP_TIMEOUT,
        g_param_spec_uint("group-timeout", "Group timeout",
                          "Milliseconds a member waits for the others' frames in one cycle (1 to 3600000); a member "
                          "that sends none in time leaves the group and continues on its own model",
                          0, G_MAXUINT, 1000, plain));
    g_object_class_install_property(
        klass, PROP_GROUP_STREAMS,
        g_param_spec_uint("group-streams", "Group streams",
                          "Streams the element's last frame ran with: the group's batch, or 1 alone or without a group",
                          0, G_MAXUINT, 1, G_PARAM_READABLE));
    if (!rgbd) return;
    g_object_class_install_property(
        klass, PROP_FUSION,
        g_param_spec_string("fusion", "Fusion rule",
                            ("How the colour and depth masks are fused: one of " + fusions_text()).c_str(),
                            rgbdgmm::DefaultFusionRule::name, plain));
    g_object_class_install_property(
        klass, PROP_CALIBRATION,
        g_param_spec_string("calibration", "Calibration",
                            "A calibration YAML (the tool's --calibration) registering depth into the colour frame; "
                            "none: depth frames are registered already (the colour frame's size)",
                            nullptr, plain));
}

void set_property(GObject* object, Settings& s, guint id, const GValue* value, GParamSpec* pspec)
{
    auto text = [&] {
        const gchar* v = g_value_get_string(value);
        return v ? std::string(v) : std::string();
    };
    GST_OBJECT_LOCK(object);
    switch (id) {
    case PROP_BACKEND: s.backend = text(); break;
    case PROP_MIXTURES: s.mixtures = g_value_get_int(value); break;
    case PROP_HISTORY: s.history = g_value_get_int(value); break;
    case PROP_VAR_THRESHOLD: s.var_threshold = g_value_get_double(value); break;
    case PROP_DETECT_SHADOWS: s.detect_shadows = g_value_get_boolean(value) != FALSE; break;
    case PROP_LEARNING_RATE: s.learning_rate = g_value_get_double(value); break;
    case PROP_SPATIAL_WINDOW: s.spatial_window = g_value_get_int(value); break;
    case PROP_SPATIAL_KEEP: s.spatial_keep = g_value_get_int(value); break;
    case PROP_STATE_FILE: s.state_file = text(); break;
    case PROP_FUSION: s.fusion = text(); break;
    case PROP_CALIBRATION: s.calibration = text(); break;
    case PROP_GROUP: s.group = text(); break;
    case PROP_GROUP_SIZE: s.group_size = g_value_get_uint(value); break;
    case PROP_GROUP_TIMEOUT: s.group_timeout = g_value_get_uint(value); break;
    default: G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec); break;
    }
    GST_OBJECT_UNLOCK(object);
}

void get_property(GObject* object, const Settings& s, guint id, GValue* value, GParamSpec* pspec)
{
    auto text = [&](const std::string& v) { g_value_set_string(value, v.empty() ? nullptr : v.c_str()); };
    GST_OBJECT_LOCK(object);
    switch (id) {
    case PROP_BACKEND: text(s.backend); break;
    case PROP_MIXTURES: g_value_set_int(value, s.mixtures); break;
    case PROP_HISTORY: g_value_set_int(value, s.history); break;
    case PROP_VAR_THRESHOLD: g_value_set_double(value, s.var_threshold); break;
    case PROP_DETECT_SHADOWS: g_value_set_boolean(value, s.detect_shadows); break;
    case PROP_LEARNING_RATE: g_value_set_double(value, s.learning_rate); break;
    case PROP_SPATIAL_WINDOW: g_value_set_int(value, s.spatial_window); break;
    case PROP_SPATIAL_KEEP: g_value_set_int(value, s.spatial_keep); break;
    case PROP_STATE_FILE: text(s.state_file); break;
    case PROP_FUSION: text(s.fusion); break;
    case PROP_CALIBRATION: text(s.calibration); break;
    case PROP_GROUP: text(s.group); break;
    case PROP_GROUP_SIZE: g_value_set_uint(value, s.group_size); break;
    case PROP_GROUP_TIMEOUT: g_value_set_uint(value, s.group_timeout); break;
    case PROP_GROUP_STREAMS: g_value_set_uint(value, s.group_streams); break;
    default: G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec); break;
    }
    GST_OBJECT_UNLOCK(object);
}

void post_error(GstElement* element, ErrorKind kind, const std::string& text)
{
    const char* t = text.c_str();
    switch (kind) {
    case ErrorKind::settings: GST_ELEMENT_ERROR(element, RESOURCE, SETTINGS, ("%s", t), (nullptr)); break;
    case ErrorKind::read: GST_ELEMENT_ERROR(element, RESOURCE, OPEN_READ, ("%s", t), (nullptr)); break;
    case ErrorKind::write: GST_ELEMENT_ERROR(element, RESOURCE, OPEN_WRITE, ("%s", t), (nullptr)); break;
    case ErrorKind::format: GST_ELEMENT_ERROR(element, STREAM, FORMAT, ("%s", t), (nullptr)); break;
    case ErrorKind::failed: GST_ELEMENT_ERROR(element, LIBRARY, FAILED, ("%s", t), (nullptr)); break;
    }
}

void ErrorLatch::post(GstElement* element, ErrorKind kind, const std::string& text) noexcept
{
    if (!posted_.exchange(true)) post_error(element, kind, text);
}

void post_warning(GstElement* element, const std::string& text)
{
    GST_ELEMENT_WARNING(element, STREAM, FORMAT, ("%s", text.c_str()), (nullptr));
}

void check_live(const Settings& s)
{
    auto fail = [](const std::string& what) { throw ElementError(ErrorKind::settings, "rgbdgmm: property " + what); };
    if (s.history < 1) fail("history = " + std::to_string(s.history) + "; expected >= 1");
    if (!(std::isfinite(s.var_threshold) && s.var_threshold > 0.0 && s.var_threshold <= rgbdgmm::max_var_threshold))
        fail("var-threshold = " + number_text(s.var_threshold) + "; expected a value in (0, 1e6]");
    if (!(std::isfinite(s.learning_rate) && s.learning_rate <= 1.0))
        fail("learning-rate = " + number_text(s.learning_rate) + "; expected negative (automatic) or in [0, 1]");
    try {
        rgbdgmm::validate(s.params());
    } catch (const std::invalid_argument& e) {
        fail(std::string("values refused: ") + e.what());
    }
}

std::string mixtures_refusal(const Settings& s)
{
    return "rgbdgmm: property mixtures = " + std::to_string(s.mixtures) + "; expected " + rgbdgmm::any_mixture_counts_text();
}

void check(const Settings& s, bool rgbd)
{
    const std::vector<std::string> backends = rgbdgmm::backend_names<rgbdgmm::BuiltBackends>();
    if (std::find(backends.begin(), backends.end(), s.backend) == backends.end())
        throw ElementError(ErrorKind::settings,
                           "rgbdgmm: property backend = '" + s.backend + "'; expected one of " + backends_text());
    if (!rgbdgmm::is_any_mixture_count(s.mixtures)) throw ElementError(ErrorKind::settings, mixtures_refusal(s));
    if (rgbd) {
        const std::vector<std::string> rules = rgbdgmm::fusion_rule_names<rgbdgmm::BuiltInFusionRules>();
        if (std::find(rules.begin(), rules.end(), s.fusion) == rules.end())
            throw ElementError(ErrorKind::settings,
                               "rgbdgmm: property fusion = '" + s.fusion + "'; expected one of " + fusions_text());
    }
    if (s.group_timeout < 1 || s.group_timeout > max_group_timeout_ms)
        throw ElementError(ErrorKind::settings, "rgbdgmm: property group-timeout = " + std::to_string(s.group_timeout) +
                                                    "; expected 1 to " + std::to_string(max_group_timeout_ms) + " (ms)");
    check_live(s);
}

std::string live_difference(const Settings& s, const Settings& other)
{
    auto differs = [](const char* name, const std::string& mine, const std::string& theirs) {
        return std::string("property ") + name + " = " + mine + "; the group's is " + theirs;
    };
    auto yes_no = [](bool b) { return std::string(b ? "true" : "false"); };
    if (s.history != other.history)
        return differs("history", std::to_string(s.history), std::to_string(other.history));
    if (s.var_threshold != other.var_threshold)
        return differs("var-threshold", number_text(s.var_threshold), number_text(other.var_threshold));
    if (s.detect_shadows != other.detect_shadows)
        return differs("detect-shadows", yes_no(s.detect_shadows), yes_no(other.detect_shadows));
    if (s.learning_rate != other.learning_rate)
        return differs("learning-rate", number_text(s.learning_rate), number_text(other.learning_rate));
    if (s.spatial_window != other.spatial_window)
        return differs("spatial-window", std::to_string(s.spatial_window), std::to_string(other.spatial_window));
    if (s.spatial_keep != other.spatial_keep)
        return differs("spatial-keep", std::to_string(s.spatial_keep), std::to_string(other.spatial_keep));
    return {};
}

std::optional<rgbdgmm::State> load_state_if_present(const std::string& path)
{
    if (path.empty()) return std::nullopt;
    std::error_code ec;
    if (!fs::exists(path, ec)) return std::nullopt;
    try {
        return rgbdgmm::load_state(path);
    } catch (const std::exception& e) {
        throw ElementError(ErrorKind::read, "rgbdgmm: property state-file '" + path + "': " + e.what());
    }
}

void save_state_file(const rgbdgmm::State& s, const std::string& path)
{
    try {
        rgbdgmm::save_state(s, path);
    } catch (const std::exception& e) {
        throw ElementError(ErrorKind::write, "rgbdgmm: property state-file '" + path + "': cannot save: " + e.what());
    }
}

std::optional<rgbdgmm::Calibration> load_calibration(const std::string& path)
{
    if (path.empty()) return std::nullopt;
    // In the words of the library's readers: a folder or a device is no missing file.
    const std::string problem = rgbdgmm::detail::input_file_problem(path);
    if (!problem.empty())
        throw ElementError(ErrorKind::read, "rgbdgmm: property calibration '" + path + "': " + problem +
                                                "; expected a calibration YAML file");
    rgbdgmm::Calibration c;
    try {
        c = rgbdgmm::read_calibration(path);
    } catch (const std::exception& e) {
        throw ElementError(ErrorKind::read, "rgbdgmm: property calibration '" + path + "': " + e.what());
    }
    if (c.depth_unit_mm != 1.0)
        throw ElementError(ErrorKind::read, "rgbdgmm: property calibration '" + path + "': depth_unit_mm is " +
                                                number_text(c.depth_unit_mm) +
                                                "; depth frames (GRAY16_LE) are millimetres, so it must be 1");
    return c;
}

std::string unmappable_frame_text(const GstVideoInfo& info, GstBuffer* buffer, const std::string& element,
                                  const std::string& what)
{
    return element + ": " + what + " buffer holds " + std::to_string(gst_buffer_get_size(buffer)) +
           " bytes, but its caps (" + GST_VIDEO_INFO_NAME(&info) + " " +
           size_text(GST_VIDEO_INFO_WIDTH(&info), GST_VIDEO_INFO_HEIGHT(&info)) + ") describe frames of " +
           std::to_string(GST_VIDEO_INFO_SIZE(&info)) + " bytes";
}

void check_frame_fits(const GstVideoInfo& info, GstBuffer* buffer, const std::string& element, const std::string& what)
{
    GstVideoInfo i = info;
    GstVideoFrame frame;
    if (!gst_video_frame_map(&frame, &i, buffer, GST_MAP_READ))
        throw ElementError(ErrorKind::format, unmappable_frame_text(info, buffer, element, what));
    gst_video_frame_unmap(&frame);
}

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

}  // namespace rgbdgmm_gst
