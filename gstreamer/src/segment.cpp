// rgbdgmmsegment: BGR video in, the colour mixture's 0/255 mask out
// (GstVideoFilter). The model is the library's Segmenter<Policy<Mixtures<M>,
// ColourBgr8, NoDepth>, Backend> behind detail::AnyModel; this translation
// unit instantiates those policies only.
#include "elements.hpp"
#include "settings.hpp"

#include <rgbdgmm/opencv/detail/any_model.hpp>

#include <memory>
#include <optional>

namespace {

using namespace rgbdgmm_gst;
using rgbdgmm::detail::AnyModel;

std::unique_ptr<AnyModel> make_colour_model(const Settings& s, int width, int height)
{
    return rgbdgmm::with_backend<rgbdgmm::BuiltBackends>(s.backend, [&](auto backend) -> std::unique_ptr<AnyModel> {
        using Backend = typename decltype(backend)::type;
        return rgbdgmm::detail::with_mixtures(s.mixtures, [&](auto modes) -> std::unique_ptr<AnyModel> {
            using P = rgbdgmm::Policy<rgbdgmm::Mixtures<decltype(modes)::value>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>;
            return std::make_unique<rgbdgmm::detail::Model<P, Backend>>(width, height, s.params(), std::nullopt,
                                                                          rgbdgmm::RegistrationOrder::foreground);
        });
    });
}

/// The C++ half of the element; the GObject holds a pointer to it.
struct SegmentState {
    Settings settings;  ///< the properties (object lock)
    // Streaming thread only, from start() to stop():
    Settings running;  ///< the properties fixed at start()
    std::optional<rgbdgmm::State> pending_state;  ///< the state file's model, for the first frame size
    std::unique_ptr<AnyModel> model;
};

}  // namespace

struct _RgbdgmmSegment {
    GstVideoFilter parent;
    SegmentState* state;
};

G_DEFINE_TYPE(RgbdgmmSegment, rgbdgmm_segment, GST_TYPE_VIDEO_FILTER)

namespace {

GstStaticPadTemplate sink_template =
    GST_STATIC_PAD_TEMPLATE("sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(GST_VIDEO_CAPS_MAKE("BGR")));
GstStaticPadTemplate src_template =
    GST_STATIC_PAD_TEMPLATE("src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS(GST_VIDEO_CAPS_MAKE("GRAY8")));

RgbdgmmSegment* self_of(gpointer p) { return reinterpret_cast<RgbdgmmSegment*>(p); }
GstElement* element_of(RgbdgmmSegment* self) { return GST_ELEMENT(self); }

Settings settings_now(RgbdgmmSegment* self)
{
    GST_OBJECT_LOCK(self);
    Settings s = self->state->settings;
    GST_OBJECT_UNLOCK(self);
    return s;
}

void set_property(GObject* object, guint id, const GValue* value, GParamSpec* pspec)
{
    RgbdgmmSegment* self = self_of(object);
    guarded(element_of(self), [&] { rgbdgmm_gst::set_property(object, self->state->settings, id, value, pspec); });
}

void get_property(GObject* object, guint id, GValue* value, GParamSpec* pspec)
{
    RgbdgmmSegment* self = self_of(object);
    guarded(element_of(self), [&] { rgbdgmm_gst::get_property(object, self->state->settings, id, value, pspec); });
}

void finalize(GObject* object)
{
    RgbdgmmSegment* self = self_of(object);
    delete self->state;
    self->state = nullptr;
    G_OBJECT_CLASS(rgbdgmm_segment_parent_class)->finalize(object);
}

gboolean start(GstBaseTransform* trans)
{
    RgbdgmmSegment* self = self_of(trans);
    return guarded(element_of(self), [&] {
        SegmentState& st = *self->state;
        st.running = settings_now(self);
        check(st.running, false);
        st.pending_state = load_state_if_present(st.running.state_file);
        st.model.reset();
    });
}

gboolean stop(GstBaseTransform* trans)
{
    RgbdgmmSegment* self = self_of(trans);
    return guarded(element_of(self), [&] {
        self->state->model.reset();
        self->state->pending_state.reset();
    });
}

/// BGR <-> GRAY8, every other field kept: the mask has the frame's size and rate.
GstCaps* transform_caps(GstBaseTransform* trans, GstPadDirection direction, GstCaps* caps, GstCaps* filter)
{
    (void)trans;
    const char* format = direction == GST_PAD_SINK ? "GRAY8" : "BGR";
    GstCaps* out = gst_caps_copy(caps);
    for (guint i = 0; i < gst_caps_get_size(out); ++i) {
        GstStructure* s = gst_caps_get_structure(out, i);
        gst_structure_set(s, "format", G_TYPE_STRING, format, nullptr);
        gst_structure_remove_fields(s, "colorimetry", "chroma-site", nullptr);
    }
    if (filter) {
        GstCaps* both = gst_caps_intersect_full(filter, out, GST_CAPS_INTERSECT_FIRST);
        gst_caps_unref(out);
        out = both;
    }
    return out;
}

/// A new frame size starts a new model (with a warning); the same size keeps it.
gboolean set_info(GstVideoFilter* filter, GstCaps*, GstVideoInfo* in_info, GstCaps*, GstVideoInfo*)
{
    RgbdgmmSegment* self = self_of(filter);
    return guarded(element_of(self), [&] {
        SegmentState& st = *self->state;
        const int width = GST_VIDEO_INFO_WIDTH(in_info), height = GST_VIDEO_INFO_HEIGHT(in_info);
        if (st.model && st.model->width() == width && st.model->height() == height) return;
        if (st.model)
            post_warning(element_of(self), "rgbdgmmsegment: frame size changed from " +
                                               size_text(st.model->width(), st.model->height()) + " to " +
                                               size_text(width, height) + "; the model starts again");
        st.model.reset();
        const Settings& s = st.running;
        std::unique_ptr<AnyModel> m = make_colour_model(s, width, height);
        if (st.pending_state) {
            try {
                m->set_state(*st.pending_state);
            } catch (const std::exception& e) {
                throw ElementError(ErrorKind::format, "rgbdgmmsegment: state-file '" + s.state_file +
                                                          "' does not fit this stream (BGR " + size_text(width, height) +
                                                          ", mixtures " + std::to_string(s.mixtures) + "): " + e.what());
            }
            st.pending_state.reset();
        }
        st.model = std::move(m);
    });
}

GstFlowReturn transform_frame(GstVideoFilter* filter, GstVideoFrame* in, GstVideoFrame* out)
{
    RgbdgmmSegment* self = self_of(filter);
    const bool ok = guarded(element_of(self), [&] {
        SegmentState& st = *self->state;
        if (!st.model) throw ElementError(ErrorKind::format, "rgbdgmmsegment: a frame before its caps");
        const Settings now = settings_now(self);
        check_live(now);
        const int width = GST_VIDEO_FRAME_WIDTH(in), height = GST_VIDEO_FRAME_HEIGHT(in);
        // The buffer as it is, rows padded or not: the view carries the stride.
        const cv::Mat colour(height, width, CV_8UC3, GST_VIDEO_FRAME_PLANE_DATA(in, 0),
                             static_cast<std::size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(in, 0)));
        const rgbdgmm::Result& r = st.model->apply(colour, cv::Mat(), now.params(), now.learning_rate);
        rgbdgmm::write_binary_mask(r.fused_mask.data.data(), width, height,
                                   static_cast<std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(out, 0)),
                                   GST_VIDEO_FRAME_PLANE_STRIDE(out, 0));
    });
    return ok ? GST_FLOW_OK : GST_FLOW_ERROR;
}

/// End of stream: the model goes to the state file before EOS goes on.
gboolean sink_event(GstBaseTransform* trans, GstEvent* event)
{
    RgbdgmmSegment* self = self_of(trans);
    if (GST_EVENT_TYPE(event) == GST_EVENT_EOS) {
        const bool saved = guarded(element_of(self), [&] {
            SegmentState& st = *self->state;
            if (!st.running.state_file.empty() && st.model) save_state_file(st.model->state(), st.running.state_file);
        });
        if (!saved) {
            gst_event_unref(event);
            return FALSE;
        }
    }
    return GST_BASE_TRANSFORM_CLASS(rgbdgmm_segment_parent_class)->sink_event(trans, event);
}

}  // namespace

static void rgbdgmm_segment_class_init(RgbdgmmSegmentClass* klass)
{
    GObjectClass* object_class = G_OBJECT_CLASS(klass);
    GstElementClass* element_class = GST_ELEMENT_CLASS(klass);
    GstBaseTransformClass* trans_class = GST_BASE_TRANSFORM_CLASS(klass);
    GstVideoFilterClass* filter_class = GST_VIDEO_FILTER_CLASS(klass);

    object_class->set_property = set_property;
    object_class->get_property = get_property;
    object_class->finalize = finalize;
    install_properties(object_class, false);

    gst_element_class_set_static_metadata(
        element_class, "rgbdgmm colour segmentation", "Filter/Analyzer/Video",
        "Background subtraction with per-pixel Gaussian mixtures (rgbdgmm): BGR frames in, a GRAY8 mask out "
        "(255 foreground, 0 background; shadows count as background)",
        "The rgbdgmm developers");
    gst_element_class_add_static_pad_template(element_class, &sink_template);
    gst_element_class_add_static_pad_template(element_class, &src_template);

    trans_class->start = start;
    trans_class->stop = stop;
    trans_class->transform_caps = transform_caps;
    trans_class->sink_event = sink_event;
    trans_class->passthrough_on_same_caps = FALSE;
    trans_class->transform_ip_on_passthrough = FALSE;
    filter_class->set_info = set_info;
    filter_class->transform_frame = transform_frame;
}

static void rgbdgmm_segment_init(RgbdgmmSegment* self)
{
    try {
        self->state = new SegmentState();
    } catch (...) {
        g_error("rgbdgmmsegment: out of memory");
    }
    // Every frame must reach the model, late or not: QoS would drop some.
    gst_base_transform_set_qos_enabled(GST_BASE_TRANSFORM(self), FALSE);
}
