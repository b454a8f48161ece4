// What the two elements share: their properties (one list, installed on
// both classes), the checks start() makes, the state and calibration files,
// and the one way an exception becomes a GStreamer error on the bus.
#pragma once

#include "gst_headers.hpp"

#include <rgbdgmm/calibration.hpp>
#include <rgbdgmm/params.hpp>
#include <rgbdgmm/state.hpp>

#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace rgbdgmm_gst {

/// The property values, as set by the application (read under the object lock).
struct Settings {
    std::string backend = "scalar";
    int mixtures = 5;
    int history = 500;
    double var_threshold = 16.0;
    bool detect_shadows = true;
    double learning_rate = -1.0;
    int spatial_window = 0;   ///< Params::spatialWindow: 0 = the element's default (5 for rgbdgmmrgbd, off for rgbdgmmsegment)
    int spatial_keep = 0;     ///< Params::spatialKeep: 0 = the element's default (1 for rgbdgmmrgbd, 4 for rgbdgmmsegment)
    std::string state_file;
    std::string fusion;       ///< rgbdgmmrgbd only; set to the default rule by the constructor
    std::string calibration;  ///< rgbdgmmrgbd only; empty = depth already registered to colour
    std::string group;        ///< empty: no group, the element's own model
    guint group_size = 0;     ///< members the first batch waits for; 0 = those in PAUSED at the first frame
    guint group_timeout = 1000;  ///< ms a member waits for the others in one frame cycle
    guint group_streams = 1;  ///< read-only: the streams the last frame ran with (set by the element)

    Settings();
    /// The library's parameters: the defaults (the tool's, without --params)
    /// with history for both mixtures, the colour mixture's varThreshold
    /// and detectShadows, and the spatial stage's window and rule from the
    /// properties.
    rgbdgmm::Params params() const;
};

enum PropertyId : guint {
    PROP_0,
    PROP_BACKEND,
    PROP_MIXTURES,
    PROP_HISTORY,
    PROP_VAR_THRESHOLD,
    PROP_DETECT_SHADOWS,
    PROP_LEARNING_RATE,
    PROP_STATE_FILE,
    PROP_GROUP,
    PROP_GROUP_SIZE,
    PROP_GROUP_TIMEOUT,
    PROP_GROUP_STREAMS,  // read-only
    PROP_SPATIAL_WINDOW,
    PROP_SPATIAL_KEEP,
    PROP_FUSION,       // rgbdgmmrgbd only
    PROP_CALIBRATION,  // rgbdgmmrgbd only
};

/// Installs the properties on an element class; `rgbd` adds fusion and calibration.
void install_properties(GObjectClass* klass, bool rgbd);
/// GObject's set/get_property for the ids above (under the object lock).
void set_property(GObject* object, Settings& s, guint id, const GValue* value, GParamSpec* pspec);
void get_property(GObject* object, const Settings& s, guint id, GValue* value, GParamSpec* pspec);

/// What went wrong, as GStreamer's error domains see it.
enum class ErrorKind { settings, read, write, format, failed };

/// An error with its kind; any other std::exception posts as `failed`.
class ElementError : public std::runtime_error {
public:
    ElementError(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
    ErrorKind kind() const { return kind_; }

private:
    ErrorKind kind_;
};

/// GST_ELEMENT_ERROR on the bus with `text` as the message.
void post_error(GstElement* element, ErrorKind kind, const std::string& text);
void post_warning(GstElement* element, const std::string& text);

/// A stream's first error ends it. Posted once: the base classes call back
/// again after a failure (a refused caps event is sent again with the next
/// buffer and with EOS, and the base class renegotiates after it), and each
/// call would post the same error again. The element then returns FLUSHING, not
/// ERROR or NOT_NEGOTIATED, so that upstream stops without an error of its
/// own ("Internal data stream error"): the bus holds one ERROR, the cause.
class ErrorLatch {
public:
    /// A new stream (start()).
    void reset() noexcept { posted_.store(false); }
    bool posted() const noexcept { return posted_.load(); }
    /// Posts the error unless one was posted since reset().
    void post(GstElement* element, ErrorKind kind, const std::string& text) noexcept;

private:
    std::atomic<bool> posted_{false};
};

namespace detail {
/// Runs f; an exception goes to post(kind, text) and the result is false.
template <class F, class Post>
bool run_guarded(F&& f, Post&& post) noexcept
{
    try {
        f();
        return true;
    } catch (const ElementError& e) {
        post(e.kind(), e.what());
    } catch (const std::exception& e) {
        post(ErrorKind::failed, e.what());
    } catch (...) {
        post(ErrorKind::failed, "rgbdgmm: unknown error");
    }
    return false;
}
}  // namespace detail

/// Runs f; an exception becomes an error on the bus and the result false.
/// Every entry from GStreamer into C++ goes through here: nothing escapes into C.
template <class F>
bool guarded(GstElement* element, F&& f) noexcept
{
    return detail::run_guarded(std::forward<F>(f), [&](ErrorKind kind, const std::string& text) {
        post_error(element, kind, text);
    });
}

/// The same for the streaming thread's entries: the stream's first error
/// only is posted (ErrorLatch).
template <class F>
bool guarded(GstElement* element, ErrorLatch& latch, F&& f) noexcept
{
    return detail::run_guarded(std::forward<F>(f), [&](ErrorKind kind, const std::string& text) {
        latch.post(element, kind, text);
    });
}

/// What a mixtures property outside the built counts is refused with.
std::string mixtures_refusal(const Settings& s);
/// Throws ElementError(settings) naming the first bad property value:
/// backend not built in, mixtures not 3 or 5, a parameter out of range,
/// group-timeout out of range, (rgbd) an unknown fusion rule.
void check(const Settings& s, bool rgbd);
/// Only the properties that may change while playing (history,
/// var-threshold, detect-shadows, learning-rate).
void check_live(const Settings& s);

/// The state in `path` when the file exists; nothing for an empty path or a
/// missing file. A file that exists but cannot be read throws ElementError(read).
std::optional<rgbdgmm::State> load_state_if_present(const std::string& path);
/// Writes `s` to `path`; ElementError(write) on failure.
void save_state_file(const rgbdgmm::State& s, const std::string& path);
/// The calibration in `path` (read_calibration's YAML); nothing for an empty
/// path. Unreadable or invalid, or depth not in millimetres: ElementError(read).
std::optional<rgbdgmm::Calibration> load_calibration(const std::string& path);

/// The first of the live properties (history, var-threshold, detect-shadows,
/// learning-rate) where `s` differs from `other`, as "property NAME = A; the
/// group's is B"; empty where they agree.
std::string live_difference(const Settings& s, const Settings& other);

/// Throws ElementError(format) where `buffer` cannot be mapped as the frame
/// `info` describes (too short for it, mostly), naming both sizes; `what`
/// names the buffer ("the", "the colour", ...).
void check_frame_fits(const GstVideoInfo& info, GstBuffer* buffer, const std::string& element, const std::string& what);
/// Its message: "ELEMENT: WHAT buffer holds N bytes, but its caps (FORMAT WxH) describe frames of M bytes".
std::string unmappable_frame_text(const GstVideoInfo& info, GstBuffer* buffer, const std::string& element,
                                  const std::string& what);

/// "WxH".
std::string size_text(int width, int height);

}  // namespace rgbdgmm_gst
