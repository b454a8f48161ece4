// rgbdgmmsegment: BGR video in, the colour mixture's 0/255 mask out
// (GstVideoFilter). The model is the library's Segmenter<Policy<Mixtures<M>,
// ColourBgr8, NoDepth>, Backend> behind rgbdgmm::AnySegmenter, or with a group a
// stream of StreamBatch<P, Backend> of the same policies (group.hpp); this
// translation unit instantiates those policies only.
#include "elements.hpp"
#include "group.hpp"
#include "settings.hpp"

#include <rgbdgmm/any_segmenter.hpp>
#include <rgbdgmm/backends/all.hpp>
#include <rgbdgmm/opencv.hpp>

#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace {

using namespace rgbdgmm_gst;
using rgbdgmm::AnySegmenter;

/// f(type_tag<P>, backend_tag<Backend>) for the policy and backend the settings pick.
template <class F>
auto with_colour_policy(const Settings& s, F&& f)
{
    return rgbdgmm::with_backend<rgbdgmm::BuiltBackends>(s.backend, [&](auto backend) {
        return rgbdgmm::with_mixture_count(s.mixtures, [&](auto modes) {
            using P = rgbdgmm::Policy<rgbdgmm::Mixtures<decltype(modes)::value>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>;
            return f(rgbdgmm::type_tag<P>{}, backend);
        }, mixtures_refusal(s));
    });
}

std::unique_ptr<AnySegmenter> make_colour_model(const Settings& s, int width, int height)
{
    rgbdgmm::AnySegmenterSpec spec;
    spec.backend = s.backend;
    spec.mixtures = s.mixtures;
    spec.width = width;
    spec.height = height;
    spec.params = s.params();
    return rgbdgmm::make_any_segmenter<rgbdgmm::StreamList<rgbdgmm::Streams<rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>>,
                                       rgbdgmm::BuiltBackends>(spec);
}

BatchFactory colour_batch_factory(const Settings& s)
{
    return [s](int streams, int width, int height) {
        return with_colour_policy(s, [&](auto policy, auto backend) -> std::unique_ptr<AnyBatch> {
            return std::make_unique<Batch<typename decltype(policy)::type, typename decltype(backend)::type>>(
                streams, width, height, s.params());
        });
    };
}

/// The C++ half of the element; the GObject holds a pointer to it.
struct SegmentState {
    Settings settings;  ///< the properties (object lock)
    // Streaming thread only, from start() to stop():
    Settings running;  ///< the properties fixed at start()
    std::optional<rgbdgmm::State> pending_state;  ///< the state file's model, for the first frame size
    std::unique_ptr<AnySegmenter> model;  ///< the element's own model: without a group, or alone
    std::unique_ptr<GroupMember> member;  ///< with a group (its methods take the group's lock: any thread)
    std::vector<std::uint8_t> group_mask;  ///< the group's mask of this element's last frame
    bool had_frame = false;  ///< the state file is saved only for a stream that ran
    ErrorLatch errors;  ///< the stream's one error (any thread)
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
    self->state->errors.reset();
    return guarded(element_of(self), self->state->errors, [&] {
        SegmentState& st = *self->state;
        st.running = settings_now(self);
        check(st.running, false);
        st.pending_state = load_state_if_present(st.running.state_file);
        st.model.reset();
        st.member.reset();
        st.had_frame = false;
        if (!st.running.group.empty())
            st.member = std::make_unique<GroupMember>(element_of(self), "rgbdgmmsegment", st.running,
                                                      std::exchange(st.pending_state, std::nullopt),
                                                      colour_batch_factory(st.running));
    });
}

gboolean stop(GstBaseTransform* trans)
{
    RgbdgmmSegment* self = self_of(trans);
    return guarded(element_of(self), [&] {
        self->state->member.reset();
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

/// The element's own model for width x height frames: a new frame size
/// starts a new one (with a warning), the same size keeps it; the first one
/// starts from pending_state.
void ensure_model(RgbdgmmSegment* self, int width, int height)
{
    SegmentState& st = *self->state;
    if (st.model && st.model->width() == width && st.model->height() == height) return;
    if (st.model)
        post_warning(element_of(self), "rgbdgmmsegment: frame size changed from " +
                                           size_text(st.model->width(), st.model->height()) + " to " +
                                           size_text(width, height) + "; the model starts again");
    st.model.reset();
    const Settings& s = st.running;
    std::unique_ptr<AnySegmenter> m = make_colour_model(s, width, height);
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
}

/// Grouped: the model is the group's until the element runs alone. A model
/// that cannot start (a state file of another stream, ...) is the stream's
/// error, but the caps are accepted: refused caps would have the base class
/// and upstream retry, and each post an error of their own (ErrorLatch);
/// the frames then return FLUSHING.
gboolean set_info(GstVideoFilter* filter, GstCaps*, GstVideoInfo* in_info, GstCaps*, GstVideoInfo*)
{
    RgbdgmmSegment* self = self_of(filter);
    SegmentState& st = *self->state;
    if (st.errors.posted()) return TRUE;
    guarded(element_of(self), st.errors, [&] {
        if (st.member && !st.model) return;
        ensure_model(self, GST_VIDEO_INFO_WIDTH(in_info), GST_VIDEO_INFO_HEIGHT(in_info));
    });
    return TRUE;
}

void set_group_streams(RgbdgmmSegment* self, int streams)
{
    GST_OBJECT_LOCK(self);
    self->state->settings.group_streams = static_cast<guint>(streams);
    GST_OBJECT_UNLOCK(self);
}

GstFlowReturn transform_frame(GstVideoFilter* filter, GstVideoFrame* in, GstVideoFrame* out)
{
    RgbdgmmSegment* self = self_of(filter);
    SegmentState& st = *self->state;
    if (st.errors.posted()) return GST_FLOW_FLUSHING;
    GstFlowReturn ret = GST_FLOW_OK;
    const bool ok = guarded(element_of(self), st.errors, [&] {
        const Settings now = settings_now(self);
        check_live(now);
        const int width = GST_VIDEO_FRAME_WIDTH(in), height = GST_VIDEO_FRAME_HEIGHT(in);
        // The buffer as it is, rows padded or not: the view carries the stride.
        const cv::Mat colour(height, width, CV_8UC3, GST_VIDEO_FRAME_PLANE_DATA(in, 0),
                             static_cast<std::size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(in, 0)));
        const std::uint8_t* mask = nullptr;
        int streams = 1;
        if (st.member && !st.model) {
            const GroupResult r = submit_or_go_alone(*st.member, element_of(self), "rgbdgmmsegment",
                                                     GroupFrame{colour, cv::Mat(), now}, st.group_mask,
                                                     st.pending_state);
            if (r.outcome == GroupResult::flushing) {
                ret = GST_FLOW_FLUSHING;
                return;
            }
            if (r.outcome == GroupResult::masks) {
                mask = st.group_mask.data();
                streams = r.streams;
            } else {
                ensure_model(self, width, height);
            }
        }
        if (!mask) {
            if (!st.model) throw ElementError(ErrorKind::format, "rgbdgmmsegment: a frame before its caps");
            mask = st.model->apply(rgbdgmm::view(colour), rgbdgmm::ImageView{}, now.params(), now.learning_rate)
                       .fused_mask.data.data();
        }
        rgbdgmm::write_binary_mask(mask, width, height, static_cast<std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(out, 0)),
                                   GST_VIDEO_FRAME_PLANE_STRIDE(out, 0));
        st.had_frame = true;
        set_group_streams(self, streams);
    });
    return ok ? ret : GST_FLOW_FLUSHING;  // the error is posted: upstream stops without one of its own
}

/// The base class maps a buffer shorter than its caps say into no frame and
/// passes on an unwritten mask with a warning: here it is the stream's error.
GstFlowReturn transform(GstBaseTransform* trans, GstBuffer* in, GstBuffer* out)
{
    RgbdgmmSegment* self = self_of(trans);
    SegmentState& st = *self->state;
    if (st.errors.posted()) return GST_FLOW_FLUSHING;
    if (!guarded(element_of(self), st.errors,
                 [&] { check_frame_fits(GST_VIDEO_FILTER(trans)->in_info, in, "rgbdgmmsegment", "the"); }))
        return GST_FLOW_FLUSHING;
    return GST_BASE_TRANSFORM_CLASS(rgbdgmm_segment_parent_class)->transform(trans, in, out);
}

/// End of stream: the model goes to the state file before EOS goes on. A
/// flush leaves the group first, so that a blocked frame returns.
gboolean sink_event(GstBaseTransform* trans, GstEvent* event)
{
    RgbdgmmSegment* self = self_of(trans);
    SegmentState& st = *self->state;
    if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_START) {
        // Only leave(): the streaming thread takes the model back at its next frame.
        if (!guarded(element_of(self), st.errors, [&] {
                if (self->state->member) self->state->member->leave();
            })) {
            gst_event_unref(event);
            return FALSE;
        }
    }
    if (GST_EVENT_TYPE(event) == GST_EVENT_EOS) {
        const bool saved = guarded(element_of(self), st.errors, [&] {
            std::optional<rgbdgmm::State> s =
                leave_at_end_of_stream(st.member.get(), st.model != nullptr, st.pending_state);
            if (st.errors.posted()) return;  // a stream that failed saves nothing
            if (!s && st.model) s = st.model->state();
            if (!st.running.state_file.empty() && st.had_frame && s) save_state_file(*s, st.running.state_file);
        });
        if (!saved) {
            gst_event_unref(event);
            return FALSE;
        }
    }
    return GST_BASE_TRANSFORM_CLASS(rgbdgmm_segment_parent_class)->sink_event(trans, event);
}

/// PAUSED -> READY leaves the group before the base class waits for the
/// streaming thread, which a group's cycle may be holding.
GstStateChangeReturn change_state(GstElement* element, GstStateChange transition)
{
    RgbdgmmSegment* self = self_of(element);
    if (transition == GST_STATE_CHANGE_PAUSED_TO_READY &&
        !guarded(element, [&] {
            if (self->state->member) self->state->member->leave();
        }))
        return GST_STATE_CHANGE_FAILURE;
    return GST_ELEMENT_CLASS(rgbdgmm_segment_parent_class)->change_state(element, transition);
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
    element_class->change_state = change_state;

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
    trans_class->transform = transform;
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
