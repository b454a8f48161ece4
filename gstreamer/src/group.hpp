// Elements of one `group` name in one process run their frames as one
// StreamBatch apply per frame cycle (gstreamer/README.md, "Many elements in
// one process"). Each member submits its frame and waits; the last of the
// cohort to submit runs the batch and copies every member's mask into the
// member's own buffer. Membership changes (end of stream, PAUSED -> READY,
// flush, a member late by group-timeout, live properties that differ from
// the cohort's) rebuild the batch with the others, each stream carrying its
// model; a member that leaves this way continues on its own model from its
// stream's state, so every stream's masks stay those of an element alone.
#pragma once

#include "settings.hpp"

#include <rgbdgmm/opencv.hpp>
#include <rgbdgmm/stream_batch.hpp>

#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rgbdgmm_gst {

/// One StreamBatch of the policy and backend an element's settings pick.
class AnyBatch {
public:
    virtual ~AnyBatch() = default;
    /// One frame of every stream, in stream order (depth ignored by colour-only policies).
    virtual void apply(const std::vector<cv::Mat>& colour, const std::vector<cv::Mat>& depth,
                       const rgbdgmm::Params& params, double learning_rate) = 0;
    /// Stream s's fused mask of the last apply: width * height bytes, rows packed.
    virtual void copy_fused_mask(int s, std::uint8_t* to) const = 0;
    virtual rgbdgmm::State state(int s) const = 0;
    virtual void set_states(const std::vector<rgbdgmm::State>& states) = 0;
    virtual int streams() const = 0;
};

template <class P, class Backend>
class Batch final : public AnyBatch {
public:
    Batch(int streams, int width, int height, const rgbdgmm::Params& params) : batch_(streams, width, height, params) {}
    void apply(const std::vector<cv::Mat>& colour, const std::vector<cv::Mat>& depth, const rgbdgmm::Params& params,
               double learning_rate) override
    {
        // As AnySegmenter::apply(colour, depth, params, rate): the live
        // parameters replace the batch's from this frame on.
        rgbdgmm::validate_learning_rate(learning_rate);
        batch_.set_params(params);
        if constexpr (P::has_colour && P::has_depth)
            batch_.apply(views(colour), views(depth), learning_rate);
        else
            batch_.apply(views(colour), learning_rate);
    }
    void copy_fused_mask(int s, std::uint8_t* to) const override
    {
        const rgbdgmm::ImageView m = batch_.fused_mask(s);
        for (int y = 0; y < m.height; ++y)
            std::copy_n(m.row<std::uint8_t>(y), m.width, to + static_cast<std::size_t>(y) * m.width);
    }
    rgbdgmm::State state(int s) const override { return batch_.state(s); }
    void set_states(const std::vector<rgbdgmm::State>& states) override { batch_.set_states(states); }
    int streams() const override { return batch_.streams(); }

private:
    static std::vector<rgbdgmm::ImageView> views(const std::vector<cv::Mat>& mats)
    {
        std::vector<rgbdgmm::ImageView> out;
        out.reserve(mats.size());
        for (const cv::Mat& m : mats) out.push_back(rgbdgmm::view(m));
        return out;
    }
    rgbdgmm::StreamBatch<P, Backend> batch_;
};

/// A batch of `streams` streams of width x height frames, of the group's policy.
using BatchFactory = std::function<std::unique_ptr<AnyBatch>(int streams, int width, int height)>;

/// One frame as a member hands it to its group.
struct GroupFrame {
    cv::Mat colour;
    cv::Mat depth;  ///< rgbdgmmrgbd only
    Settings live;  ///< the properties now: history, var-threshold, detect-shadows and learning-rate count
};

struct GroupResult {
    enum Outcome {
        masks,     ///< the batch ran: the mask is in the member's buffer
        alone,     ///< run this frame, and every later one, on the element's own model (take_state, take_notice)
        flushing,  ///< the member left while it waited (PAUSED -> READY, flush): drop the frame
    };
    Outcome outcome = alone;
    int streams = 1;  ///< the batch's streams for `masks`
};

struct Group;
struct MemberRecord;

/// An element's membership in its group, from start() to stop(). Every
/// method may be called from any thread; all waits end within group-timeout.
class GroupMember {
public:
    /// Joins running.group. ElementError(settings) where the group is of the
    /// other element type (`element_type`) or its backend, mixtures, fusion or
    /// group-size differ. `initial`: the state file's model, if any.
    GroupMember(GstElement* element, const std::string& element_type, const Settings& running,
                std::optional<rgbdgmm::State> initial, BatchFactory factory);
    ~GroupMember();
    GroupMember(const GroupMember&) = delete;
    GroupMember& operator=(const GroupMember&) = delete;

    /// Hands one frame to the cycle and waits for its mask (into `mask`,
    /// width * height bytes). ElementError where the frame size differs from
    /// the group's or the batch failed.
    GroupResult submit(const GroupFrame& frame, std::vector<std::uint8_t>& mask);
    /// Leaves the group (idempotent): the stream's model comes back for
    /// take_state, a blocked submit() returns `flushing`, and the others go on.
    void leave();
    /// The model the group hands back (after leave() or an `alone` outcome): the
    /// stream's state, or the initial one where the stream never ran in the batch.
    std::optional<rgbdgmm::State> take_state();
    /// Why the member runs alone, for a warning; empty when there is nothing new to say.
    std::string take_notice();

private:
    std::shared_ptr<Group> group_;
    std::shared_ptr<MemberRecord> record_;
};

/// member.submit(), and where the member goes on alone from this frame: the
/// group's notice posted on `element` as a warning of `element_type`, and the
/// stream's model moved into `pending`, which the element's own model starts from.
GroupResult submit_or_go_alone(GroupMember& member, GstElement* element, const std::string& element_type,
                               const GroupFrame& frame, std::vector<std::uint8_t>& mask,
                               std::optional<rgbdgmm::State>& pending);

/// End of stream: leaves the group (if `member`) and gives the stream's model
/// it hands back, also kept in `pending` where the element has no model of its
/// own (frames after a seek run alone on it). Nothing without a group.
std::optional<rgbdgmm::State> leave_at_end_of_stream(GroupMember* member, bool has_own_model,
                                                     std::optional<rgbdgmm::State>& pending);

}  // namespace rgbdgmm_gst
