// rgbdgmmrgbd: colour (BGR) and depth (GRAY16_LE, mm) frames matched by
// running time, one fused 0/255 mask per colour frame (GstAggregator). The
// model is Segmenter<Policy<Mixtures<M>, ColourBgr8, Depth16, Rule>, Backend>
// behind rgbdgmm::AnySegmenter, or with a group a stream of StreamBatch<P, Backend>
// of the same policies (group.hpp); this translation unit instantiates those only.
//
// Matching (see gstreamer/README.md): a depth frame matches the colour frame
// whose running time is within half a colour frame's duration of its own
// (equal times where the colour buffers carry no duration). Older depth
// frames are kept as "the last depth frame" and dropped; a colour frame with
// no matching depth frame is fused with the last depth frame (before any, a
// frame of no readings, all 0). The output follows the colour stream: it ends
// with it, and depth after the last colour frame is dropped.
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
auto with_rgbd_policy(const Settings& s, F&& f)
{
    return rgbdgmm::with_backend<rgbdgmm::BuiltBackends>(s.backend, [&](auto backend) {
        return rgbdgmm::with_mixture_count(s.mixtures, [&](auto modes) {
            using M = rgbdgmm::Mixtures<decltype(modes)::value>;
            return rgbdgmm::with_fusion_rule<rgbdgmm::BuiltInFusionRules>(s.fusion, [&](auto rule) {
                using P = rgbdgmm::Policy<M, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, typename decltype(rule)::type>;
                return f(rgbdgmm::type_tag<P>{}, backend);
            });
        }, mixtures_refusal(s));
    });
}

std::unique_ptr<AnySegmenter> make_rgbd_model(const Settings& s, const std::optional<rgbdgmm::Calibration>& calibration,
                                              int width, int height)
{
    rgbdgmm::AnySegmenterSpec spec;
    spec.backend = s.backend;
    spec.mixtures = s.mixtures;
    spec.depth = rgbdgmm::Depth16::name;
    spec.fusion = s.fusion;
    spec.width = width;
    spec.height = height;
    spec.params = s.params();
    spec.calibration = calibration;
    return rgbdgmm::make_any_segmenter<rgbdgmm::StreamList<rgbdgmm::Streams<rgbdgmm::ColourBgr8, rgbdgmm::Depth16>>,
                                       rgbdgmm::BuiltBackends>(spec);
}

BatchFactory rgbd_batch_factory(const Settings& s)
{
    return [s](int streams, int width, int height) {
        return with_rgbd_policy(s, [&](auto policy, auto backend) -> std::unique_ptr<AnyBatch> {
            return std::make_unique<Batch<typename decltype(policy)::type, typename decltype(backend)::type>>(
                streams, width, height, s.params());
        });
    };
}

/// A buffer reference released with its scope.
struct BufferRef {
    GstBuffer* buffer = nullptr;
    BufferRef() = default;
    explicit BufferRef(GstBuffer* b) : buffer(b) {}
    BufferRef(const BufferRef&) = delete;
    BufferRef& operator=(const BufferRef&) = delete;
    ~BufferRef() { reset(); }
    void reset(GstBuffer* b = nullptr)
    {
        if (buffer) gst_buffer_unref(buffer);
        buffer = b;
    }
    GstBuffer* release()
    {
        GstBuffer* b = buffer;
        buffer = nullptr;
        return b;
    }
};

/// A mapped video frame, unmapped with its scope.
class MappedFrame {
public:
    MappedFrame(const GstVideoInfo& info, GstBuffer* buffer, GstMapFlags flags, const char* what)
    {
        GstVideoInfo i = info;
        if (!gst_video_frame_map(&frame_, &i, buffer, flags))
            throw ElementError(ErrorKind::format,
                               unmappable_frame_text(info, buffer, "rgbdgmmrgbd", std::string("the ") + what));
    }
    MappedFrame(const MappedFrame&) = delete;
    MappedFrame& operator=(const MappedFrame&) = delete;
    ~MappedFrame() { gst_video_frame_unmap(&frame_); }
    /// Plane 0 as a cv::Mat over the buffer, rows at the buffer's stride.
    cv::Mat mat(int type) const
    {
        return cv::Mat(GST_VIDEO_FRAME_HEIGHT(&frame_), GST_VIDEO_FRAME_WIDTH(&frame_), type,
                       GST_VIDEO_FRAME_PLANE_DATA(&frame_, 0),
                       static_cast<std::size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(&frame_, 0)));
    }

private:
    GstVideoFrame frame_;
};

struct RgbdState {
    Settings settings;  ///< the properties (object lock)
    // The aggregator's thread only (its events and aggregate), from start() to stop():
    Settings running;
    std::optional<rgbdgmm::Calibration> calibration;
    std::optional<rgbdgmm::State> pending_state;
    std::unique_ptr<AnySegmenter> model;  ///< the element's own model: without a group, or alone
    std::unique_ptr<GroupMember> member;  ///< with a group (its methods take the group's lock: any thread)
    std::vector<std::uint8_t> group_mask;  ///< the group's mask of this element's last frame
    bool had_frame = false;  ///< the state file is saved only for a stream that ran
    std::optional<GstVideoInfo> colour_info, depth_info, out_info;
    BufferRef held_depth;  ///< the last depth frame, with the caps it came with
    GstVideoInfo held_info{};
    bool finished = false;  ///< end of stream reached (state saved)
    ErrorLatch errors;  ///< the stream's one error (any thread)
};

}  // namespace

struct _RgbdgmmRgbd {
    GstAggregator parent;
    GstAggregatorPad* colour_pad;
    GstAggregatorPad* depth_pad;
    RgbdState* state;
};

G_DEFINE_TYPE(RgbdgmmRgbd, rgbdgmm_rgbd, GST_TYPE_AGGREGATOR)

namespace {

GstStaticPadTemplate colour_template =
    GST_STATIC_PAD_TEMPLATE("colour", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(GST_VIDEO_CAPS_MAKE("BGR")));
GstStaticPadTemplate depth_template =
    GST_STATIC_PAD_TEMPLATE("depth", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(GST_VIDEO_CAPS_MAKE("GRAY16_LE")));
GstStaticPadTemplate src_template =
    GST_STATIC_PAD_TEMPLATE("src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS(GST_VIDEO_CAPS_MAKE("GRAY8")));

RgbdgmmRgbd* self_of(gpointer p) { return reinterpret_cast<RgbdgmmRgbd*>(p); }
GstElement* element_of(RgbdgmmRgbd* self) { return GST_ELEMENT(self); }

Settings settings_now(RgbdgmmRgbd* self)
{
    GST_OBJECT_LOCK(self);
    Settings s = self->state->settings;
    GST_OBJECT_UNLOCK(self);
    return s;
}

void set_property(GObject* object, guint id, const GValue* value, GParamSpec* pspec)
{
    RgbdgmmRgbd* self = self_of(object);
    guarded(element_of(self), [&] { rgbdgmm_gst::set_property(object, self->state->settings, id, value, pspec); });
}

void get_property(GObject* object, guint id, GValue* value, GParamSpec* pspec)
{
    RgbdgmmRgbd* self = self_of(object);
    guarded(element_of(self), [&] { rgbdgmm_gst::get_property(object, self->state->settings, id, value, pspec); });
}

void finalize(GObject* object)
{
    RgbdgmmRgbd* self = self_of(object);
    delete self->state;
    self->state = nullptr;
    G_OBJECT_CLASS(rgbdgmm_rgbd_parent_class)->finalize(object);
}

void forget_stream(RgbdState& st)
{
    st.model.reset();
    st.held_depth.reset();
    st.colour_info.reset();
    st.depth_info.reset();
    st.out_info.reset();
    st.finished = false;
}

gboolean start(GstAggregator* agg)
{
    RgbdgmmRgbd* self = self_of(agg);
    self->state->errors.reset();
    return guarded(element_of(self), self->state->errors, [&] {
        RgbdState& st = *self->state;
        forget_stream(st);
        // The base class waits for data on every sink pad: an unlinked one
        // would stall the pipeline, so it is refused here.
        for (GstAggregatorPad* pad : {self->colour_pad, self->depth_pad})
            if (!gst_pad_is_linked(GST_PAD(pad)))
                throw ElementError(ErrorKind::settings,
                                   std::string("rgbdgmmrgbd: the ") + GST_PAD_NAME(pad) +
                                       " pad is not linked; link both colour and depth (for colour alone, use "
                                       "rgbdgmmsegment)");
        st.running = settings_now(self);
        check(st.running, true);
        st.calibration = load_calibration(st.running.calibration);
        st.pending_state = load_state_if_present(st.running.state_file);
        st.member.reset();
        st.had_frame = false;
        if (!st.running.group.empty()) {
            if (st.calibration)
                throw ElementError(ErrorKind::settings,
                                   "rgbdgmmrgbd: property calibration = '" + st.running.calibration + "' with group '" +
                                       st.running.group +
                                       "': a group's batch takes depth on the colour grid; register depth upstream or "
                                       "leave group empty");
            st.member = std::make_unique<GroupMember>(element_of(self), "rgbdgmmrgbd", st.running,
                                                      std::exchange(st.pending_state, std::nullopt),
                                                      rgbd_batch_factory(st.running));
        }
    });
}

gboolean stop(GstAggregator* agg)
{
    RgbdgmmRgbd* self = self_of(agg);
    return guarded(element_of(self), [&] {
        self->state->member.reset();
        forget_stream(*self->state);
        self->state->pending_state.reset();
    });
}

GstFlowReturn flush(GstAggregator* agg)
{
    RgbdgmmRgbd* self = self_of(agg);
    self->state->held_depth.reset();
    self->state->finished = false;
    return GST_FLOW_OK;
}

/// Caps come in order with the buffers (the base class queues them): the
/// pad's frame layout from here on. New colour caps renegotiate the output.
/// Caps this element cannot use are the stream's error, but the event goes
/// on: a refused one would have upstream post a not-negotiated error too.
gboolean sink_event(GstAggregator* agg, GstAggregatorPad* pad, GstEvent* event)
{
    RgbdgmmRgbd* self = self_of(agg);
    ErrorLatch& errors = self->state->errors;
    if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_START) {
        // A blocked aggregate() returns; the model comes back at the next frame.
        if (!guarded(element_of(self), errors, [&] {
                if (self->state->member) self->state->member->leave();
            })) {
            gst_event_unref(event);
            return FALSE;
        }
    }
    if (GST_EVENT_TYPE(event) == GST_EVENT_CAPS && !errors.posted()) {
        guarded(element_of(self), errors, [&] {
            GstCaps* caps = nullptr;
            gst_event_parse_caps(event, &caps);
            GstVideoInfo info;
            const bool colour = pad == self->colour_pad;
            if (!gst_video_info_from_caps(&info, caps))
                throw ElementError(ErrorKind::format, std::string("rgbdgmmrgbd: ") + (colour ? "colour" : "depth") +
                                                          " caps that describe no video frame");
            (colour ? self->state->colour_info : self->state->depth_info) = info;
            if (colour) gst_pad_mark_reconfigure(GST_AGGREGATOR_SRC_PAD(agg));
        });
    }
    return GST_AGGREGATOR_CLASS(rgbdgmm_rgbd_parent_class)->sink_event(agg, pad, event);
}

/// The mask: GRAY8 of the colour frame's size and rate.
GstFlowReturn update_src_caps(GstAggregator* agg, GstCaps* downstream, GstCaps** result)
{
    RgbdgmmRgbd* self = self_of(agg);
    GstFlowReturn ret = GST_FLOW_NOT_NEGOTIATED;
    // After the stream's error, no caps: aggregate() then ends the stream quietly.
    if (self->state->errors.posted()) return GST_AGGREGATOR_FLOW_NEED_DATA;
    guarded(element_of(self), self->state->errors, [&] {
        const std::optional<GstVideoInfo>& colour = self->state->colour_info;
        if (!colour) {
            // The colour caps are still queued ahead of its first buffer: ask again.
            gst_pad_mark_reconfigure(GST_AGGREGATOR_SRC_PAD(agg));
            ret = GST_AGGREGATOR_FLOW_NEED_DATA;
            return;
        }
        GstVideoInfo out;
        gst_video_info_set_format(&out, GST_VIDEO_FORMAT_GRAY8, static_cast<guint>(GST_VIDEO_INFO_WIDTH(&*colour)),
                                  static_cast<guint>(GST_VIDEO_INFO_HEIGHT(&*colour)));
        GST_VIDEO_INFO_FPS_N(&out) = GST_VIDEO_INFO_FPS_N(&*colour);
        GST_VIDEO_INFO_FPS_D(&out) = GST_VIDEO_INFO_FPS_D(&*colour);
        GST_VIDEO_INFO_PAR_N(&out) = GST_VIDEO_INFO_PAR_N(&*colour);
        GST_VIDEO_INFO_PAR_D(&out) = GST_VIDEO_INFO_PAR_D(&*colour);
        GstCaps* caps = gst_video_info_to_caps(&out);
        *result = gst_caps_intersect_full(caps, downstream, GST_CAPS_INTERSECT_FIRST);
        gst_caps_unref(caps);
        ret = GST_FLOW_OK;
    });
    return ret;
}

gboolean negotiated_src_caps(GstAggregator* agg, GstCaps* caps)
{
    RgbdgmmRgbd* self = self_of(agg);
    GstVideoInfo info;
    if (!gst_video_info_from_caps(&info, caps)) return FALSE;
    self->state->out_info = info;
    return TRUE;
}

GstClockTime running_time(GstAggregatorPad* pad, GstBuffer* buffer)
{
    const GstClockTime pts = GST_BUFFER_PTS(buffer);
    if (!GST_CLOCK_TIME_IS_VALID(pts)) return GST_CLOCK_TIME_NONE;
    GST_OBJECT_LOCK(pad);
    const GstClockTime t = gst_segment_to_running_time(&pad->segment, GST_FORMAT_TIME, pts);
    GST_OBJECT_UNLOCK(pad);
    return t;
}

/// Live pipelines: a colour frame waits for its depth frame until its own
/// running time (plus the latency, which the base class adds); without a
/// colour frame there is nothing to time out for.
GstClockTime get_next_time(GstAggregator* agg)
{
    RgbdgmmRgbd* self = self_of(agg);
    BufferRef colour(gst_aggregator_pad_peek_buffer(self->colour_pad));
    if (!colour.buffer) return GST_CLOCK_TIME_NONE;
    return running_time(self->colour_pad, colour.buffer);
}

/// Colour frames of width x height and depth frames of depth_width x
/// depth_height fit the calibration, or are one size without one.
void check_sizes(RgbdgmmRgbd* self, int width, int height, int depth_width, int depth_height)
{
    RgbdState& st = *self->state;
    if (st.calibration) {
        const rgbdgmm::Calibration& c = *st.calibration;
        if (c.colour.width != width || c.colour.height != height || c.depth.width != depth_width ||
            c.depth.height != depth_height)
            throw ElementError(ErrorKind::format, "rgbdgmmrgbd: calibration '" + st.running.calibration +
                                                      "' is for colour " + size_text(c.colour.width, c.colour.height) +
                                                      " and depth " + size_text(c.depth.width, c.depth.height) +
                                                      " frames; the streams are colour " + size_text(width, height) +
                                                      " and depth " + size_text(depth_width, depth_height));
    } else if (depth_width != width || depth_height != height) {
        throw ElementError(ErrorKind::format, "rgbdgmmrgbd: depth frames of " + size_text(depth_width, depth_height) +
                                                  " and colour frames of " + size_text(width, height) +
                                                  "; without a calibration, depth must be registered to colour "
                                                  "(the same size); set calibration to register it");
    }
}

/// The element's own model for colour frames of width x height; a new size
/// starts a new one, with a warning; the first one starts from pending_state.
AnySegmenter& model_for(RgbdgmmRgbd* self, int width, int height)
{
    RgbdState& st = *self->state;
    if (st.model && st.model->width() == width && st.model->height() == height) return *st.model;
    if (st.model)
        post_warning(element_of(self), "rgbdgmmrgbd: frame size changed from " +
                                           size_text(st.model->width(), st.model->height()) + " to " +
                                           size_text(width, height) + "; the model starts again");
    st.model.reset();
    std::unique_ptr<AnySegmenter> m = make_rgbd_model(st.running, st.calibration, width, height);
    if (st.pending_state) {
        try {
            m->set_state(*st.pending_state);
        } catch (const std::exception& e) {
            throw ElementError(ErrorKind::format, "rgbdgmmrgbd: state-file '" + st.running.state_file +
                                                      "' does not fit this stream (colour " + size_text(width, height) +
                                                      ", mixtures " + std::to_string(st.running.mixtures) +
                                                      ", fusion " + st.running.fusion + "): " + e.what());
        }
        st.pending_state.reset();
    }
    st.model = std::move(m);
    return *st.model;
}

/// One colour frame with the last depth frame (or none): the mask, pushed.
GstFlowReturn segment_frame(RgbdgmmRgbd* self, GstBuffer* colour_buffer, GstClockTime colour_time)
{
    GstAggregator* agg = GST_AGGREGATOR(self);
    RgbdState& st = *self->state;
    const GstVideoInfo& ci = *st.colour_info;
    const int width = GST_VIDEO_INFO_WIDTH(&ci), height = GST_VIDEO_INFO_HEIGHT(&ci);
    int depth_width = st.calibration ? st.calibration->depth.width : width;
    int depth_height = st.calibration ? st.calibration->depth.height : height;
    if (st.held_depth.buffer) {
        depth_width = GST_VIDEO_INFO_WIDTH(&st.held_info);
        depth_height = GST_VIDEO_INFO_HEIGHT(&st.held_info);
    }
    check_sizes(self, width, height, depth_width, depth_height);

    const Settings now = settings_now(self);
    check_live(now);
    const MappedFrame colour(ci, colour_buffer, GST_MAP_READ, "colour");
    std::optional<MappedFrame> depth;
    cv::Mat depth_mat;
    if (st.held_depth.buffer) {
        depth.emplace(st.held_info, st.held_depth.buffer, GST_MAP_READ, "depth");
        depth_mat = depth->mat(CV_16UC1);
    } else {
        depth_mat = cv::Mat::zeros(depth_height, depth_width, CV_16UC1);  // no readings yet
    }
    const std::uint8_t* mask = nullptr;
    int streams = 1;
    if (st.member && !st.model) {
        const GroupResult r = submit_or_go_alone(*st.member, element_of(self), "rgbdgmmrgbd",
                                                 GroupFrame{colour.mat(CV_8UC3), depth_mat, now}, st.group_mask,
                                                 st.pending_state);
        if (r.outcome == GroupResult::flushing) return GST_FLOW_FLUSHING;
        if (r.outcome == GroupResult::masks) {
            mask = st.group_mask.data();
            streams = r.streams;
        }
    }
    if (!mask)
        mask = model_for(self, width, height)
                   .apply(rgbdgmm::view(colour.mat(CV_8UC3)), rgbdgmm::view(depth_mat), now.params(), now.learning_rate)
                   .fused_mask.data.data();
    st.had_frame = true;
    GST_OBJECT_LOCK(self);
    st.settings.group_streams = static_cast<guint>(streams);
    GST_OBJECT_UNLOCK(self);

    const GstVideoInfo& oi = *st.out_info;
    if (GST_VIDEO_INFO_WIDTH(&oi) != width || GST_VIDEO_INFO_HEIGHT(&oi) != height)
        throw ElementError(ErrorKind::format, "rgbdgmmrgbd: output negotiated for " +
                                                  size_text(GST_VIDEO_INFO_WIDTH(&oi), GST_VIDEO_INFO_HEIGHT(&oi)) +
                                                  " frames, colour frames are " + size_text(width, height));
    BufferRef out(gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&oi), nullptr));
    if (!out.buffer) throw ElementError(ErrorKind::failed, "rgbdgmmrgbd: cannot allocate an output buffer");
    {
        GstVideoInfo info = oi;
        GstVideoFrame frame;
        if (!gst_video_frame_map(&frame, &info, out.buffer, GST_MAP_WRITE))
            throw ElementError(ErrorKind::failed, "rgbdgmmrgbd: cannot map the output buffer");
        rgbdgmm::write_binary_mask(mask, width, height,
                                   static_cast<std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 0)),
                                   GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0));
        gst_video_frame_unmap(&frame);
    }
    // The output segment is the base class's (time from 0): running times.
    const GstClockTime pts = GST_CLOCK_TIME_IS_VALID(colour_time) ? colour_time : GST_BUFFER_PTS(colour_buffer);
    const GstClockTime duration = GST_BUFFER_DURATION(colour_buffer);
    GST_BUFFER_PTS(out.buffer) = pts;
    GST_BUFFER_DTS(out.buffer) = GST_CLOCK_TIME_NONE;
    GST_BUFFER_DURATION(out.buffer) = duration;
    if (GST_CLOCK_TIME_IS_VALID(pts)) {
        GstAggregatorPad* src = GST_AGGREGATOR_PAD(GST_AGGREGATOR_SRC_PAD(agg));
        GST_OBJECT_LOCK(src);
        src->segment.position = GST_CLOCK_TIME_IS_VALID(duration) ? pts + duration : pts;
        GST_OBJECT_UNLOCK(src);
    }
    return gst_aggregator_finish_buffer(agg, out.release());
}

GstFlowReturn aggregate_step(RgbdgmmRgbd* self, bool timeout)
{
    (void)timeout;  // an empty depth queue means the same with or without it: use the last depth frame
    RgbdState& st = *self->state;
    BufferRef colour(gst_aggregator_pad_peek_buffer(self->colour_pad));
    // Caps queued ahead of the buffers are handled before the next call.
    if (colour.buffer && !(st.colour_info && st.out_info)) return GST_AGGREGATOR_FLOW_NEED_DATA;
    if (!colour.buffer) {
        if (!gst_aggregator_pad_is_eos(self->colour_pad)) return GST_AGGREGATOR_FLOW_NEED_DATA;
        if (!st.finished) {
            st.finished = true;
            std::optional<rgbdgmm::State> s =
                leave_at_end_of_stream(st.member.get(), st.model != nullptr, st.pending_state);
            if (!s && st.model) s = st.model->state();
            if (!st.running.state_file.empty() && st.had_frame && s) save_state_file(*s, st.running.state_file);
        }
        return GST_FLOW_EOS;
    }
    const GstClockTime colour_time = running_time(self->colour_pad, colour.buffer);
    BufferRef depth(gst_aggregator_pad_peek_buffer(self->depth_pad));
    bool take_depth = false;
    if (depth.buffer) {
        const GstClockTime depth_time = running_time(self->depth_pad, depth.buffer);
        if (GST_CLOCK_TIME_IS_VALID(colour_time) && GST_CLOCK_TIME_IS_VALID(depth_time)) {
            const GstClockTime half =
                GST_BUFFER_DURATION_IS_VALID(colour.buffer) ? GST_BUFFER_DURATION(colour.buffer) / 2 : 0;
            if (depth_time + half < colour_time) {
                // Older than this colour frame: the last depth frame so far; look at the next.
                if (!st.depth_info) return GST_AGGREGATOR_FLOW_NEED_DATA;
                st.held_depth.reset(gst_aggregator_pad_pop_buffer(self->depth_pad));
                st.held_info = *st.depth_info;
                return GST_AGGREGATOR_FLOW_NEED_DATA;
            }
            take_depth = depth_time <= colour_time + half;  // else it is ahead: it waits for its colour frame
        } else {
            take_depth = true;  // no timestamps: frames pair in arrival order
        }
    }
    if (take_depth) {
        if (!st.depth_info) return GST_AGGREGATOR_FLOW_NEED_DATA;
        st.held_depth.reset(gst_aggregator_pad_pop_buffer(self->depth_pad));
        st.held_info = *st.depth_info;
    }
    depth.reset();
    gst_aggregator_selected_samples(GST_AGGREGATOR(self), GST_BUFFER_PTS(colour.buffer), GST_BUFFER_DTS(colour.buffer),
                                    GST_BUFFER_DURATION(colour.buffer), nullptr);
    BufferRef popped(gst_aggregator_pad_pop_buffer(self->colour_pad));
    return segment_frame(self, colour.buffer, colour_time);
}

/// After the stream's error FLUSHING, not ERROR: the base class then stops
/// the sink pads with it, and upstream pauses without posting an error of
/// its own (ErrorLatch), where ERROR would also push EOS downstream.
GstFlowReturn aggregate(GstAggregator* agg, gboolean timeout)
{
    RgbdgmmRgbd* self = self_of(agg);
    RgbdState& st = *self->state;
    if (st.errors.posted()) return GST_FLOW_FLUSHING;
    GstFlowReturn ret = GST_FLOW_FLUSHING;
    guarded(element_of(self), st.errors, [&] { ret = aggregate_step(self, timeout != FALSE); });
    return ret;
}

GstAggregatorPad* add_sink_pad(RgbdgmmRgbd* self, const char* name)
{
    GstPadTemplate* templ = gst_element_class_get_pad_template(GST_ELEMENT_GET_CLASS(self), name);
    gpointer pad = g_object_new(GST_TYPE_AGGREGATOR_PAD, "name", name, "direction", GST_PAD_SINK, "template", templ,
                                nullptr);
    gst_element_add_pad(GST_ELEMENT(self), GST_PAD(pad));
    return GST_AGGREGATOR_PAD(pad);
}

/// PAUSED -> READY leaves the group before the base class stops the
/// aggregating thread, which a group's cycle may be holding.
GstStateChangeReturn change_state(GstElement* element, GstStateChange transition)
{
    RgbdgmmRgbd* self = self_of(element);
    if (transition == GST_STATE_CHANGE_PAUSED_TO_READY &&
        !guarded(element, [&] {
            if (self->state->member) self->state->member->leave();
        }))
        return GST_STATE_CHANGE_FAILURE;
    return GST_ELEMENT_CLASS(rgbdgmm_rgbd_parent_class)->change_state(element, transition);
}

}  // namespace

static void rgbdgmm_rgbd_class_init(RgbdgmmRgbdClass* klass)
{
    GObjectClass* object_class = G_OBJECT_CLASS(klass);
    GstElementClass* element_class = GST_ELEMENT_CLASS(klass);
    GstAggregatorClass* agg_class = GST_AGGREGATOR_CLASS(klass);

    object_class->set_property = set_property;
    object_class->get_property = get_property;
    object_class->finalize = finalize;
    install_properties(object_class, true);
    element_class->change_state = change_state;

    gst_element_class_set_static_metadata(
        element_class, "rgbdgmm RGB-D segmentation", "Filter/Analyzer/Video",
        "Background subtraction on colour and depth with per-pixel Gaussian mixtures (rgbdgmm): BGR on 'colour', "
        "GRAY16_LE millimetres on 'depth' (0 = no reading), the fused GRAY8 mask out (255 foreground, 0 background)",
        "The rgbdgmm developers");
    gst_element_class_add_static_pad_template_with_gtype(element_class, &colour_template, GST_TYPE_AGGREGATOR_PAD);
    gst_element_class_add_static_pad_template_with_gtype(element_class, &depth_template, GST_TYPE_AGGREGATOR_PAD);
    gst_element_class_add_static_pad_template_with_gtype(element_class, &src_template, GST_TYPE_AGGREGATOR_PAD);

    agg_class->start = start;
    agg_class->stop = stop;
    agg_class->flush = flush;
    agg_class->sink_event = sink_event;
    agg_class->update_src_caps = update_src_caps;
    agg_class->negotiated_src_caps = negotiated_src_caps;
    agg_class->get_next_time = get_next_time;
    agg_class->aggregate = aggregate;
}

static void rgbdgmm_rgbd_init(RgbdgmmRgbd* self)
{
    try {
        self->state = new RgbdState();
    } catch (...) {
        g_error("rgbdgmmrgbd: out of memory");
    }
    self->colour_pad = add_sink_pad(self, "colour");
    self->depth_pad = add_sink_pad(self, "depth");
}
