#include "group.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <utility>

namespace rgbdgmm_gst {

using Clock = std::chrono::steady_clock;

/// One member as its group sees it; every field under Group::mutex.
struct MemberRecord {
    enum class Status {
        waiting,  ///< joined, the cohort not started yet
        cohort,   ///< a stream of the batch
        alone,    ///< on the element's own model (late, ejected or left)
    };
    std::string name;  ///< the element's, for messages
    std::chrono::milliseconds timeout{1000};
    bool joined = true;  ///< false once it left
    Status status = Status::waiting;
    std::optional<rgbdgmm::State> model;  ///< the initial model, or the stream's model handed back
    std::string notice;                   ///< why it runs alone, not yet posted
    // The cycle:
    bool in_submit = false;       ///< its thread is inside submit()
    bool wake_flushing = false;   ///< it left while inside submit(): return `flushing`
    const GroupFrame* frame = nullptr;  ///< submitted this cycle, not yet run
    std::vector<std::uint8_t>* mask = nullptr;
    std::uint64_t order = 0;  ///< submission order: the earliest submitter's properties win ties
    bool done = false;        ///< the cycle ran for it: result (or error) below
    GroupResult result;
    std::string error;
};

struct Group {
    std::string name;
    std::string element_type;  ///< rgbdgmmsegment or rgbdgmmrgbd
    Settings fixed;            ///< the first member's: backend, mixtures, fusion, group-size count
    BatchFactory factory;

    std::mutex mutex;
    std::condition_variable changed;
    std::vector<std::shared_ptr<MemberRecord>> members;  ///< joined, in join order
    std::vector<MemberRecord*> cohort;                   ///< the batch's streams, in stream order
    std::unique_ptr<AnyBatch> batch;
    bool started = false;  ///< the cohort was formed: later members run alone
    int width = 0, height = 0;
    std::optional<Clock::time_point> cycle_start;  ///< the current cycle's first submission
    std::uint64_t next_order = 0;
    std::string failed;  ///< a rebuild failed: every later submit is an error

    std::string quoted() const { return "group '" + name + "'"; }
    /// "rgbdgmmsegment: group 'g': what", as the elements' own errors read.
    std::string message(const std::string& what) const { return element_type + ": " + quoted() + ": " + what; }

    bool all_submitted() const
    {
        return !cohort.empty() &&
               std::all_of(cohort.begin(), cohort.end(), [](const MemberRecord* r) { return r->frame != nullptr; });
    }

    /// The first submission starts the cohort: every member joined so far
    /// whose model has seen as many frames as the starter's.
    void start_cohort(const MemberRecord& starter, int w, int h)
    {
        started = true;
        width = w;
        height = h;
        auto seen = [](const MemberRecord& r) { return r.model ? r.model->frames_seen : std::uint64_t{0}; };
        const std::uint64_t clock = seen(starter);
        for (const std::shared_ptr<MemberRecord>& r : members) {
            if (r->status != MemberRecord::Status::waiting) continue;
            if (seen(*r) != clock) {
                r->status = MemberRecord::Status::alone;
                r->notice = "runs alone, not in " + quoted() + ": its state-file model has seen " +
                            std::to_string(seen(*r)) + " frames, the group's " + std::to_string(clock) +
                            " (a group's streams advance together)";
                continue;
            }
            r->status = MemberRecord::Status::cohort;
            cohort.push_back(r.get());
        }
        try {
            batch = factory(static_cast<int>(cohort.size()), w, h);
            const bool any_model =
                std::any_of(cohort.begin(), cohort.end(), [](const MemberRecord* r) { return r->model.has_value(); });
            if (any_model) {
                std::vector<rgbdgmm::State> states;
                for (std::size_t s = 0; s < cohort.size(); ++s)
                    states.push_back(cohort[s]->model ? *cohort[s]->model : batch->state(static_cast<int>(s)));
                batch->set_states(states);
            }
            for (MemberRecord* r : cohort) r->model.reset();
        } catch (const std::exception& e) {
            fail(std::string("the members' models (state-file) do not fit one batch of ") + size_text(w, h) +
                 " frames: " + e.what() + " (streams in order: " + cohort_names() + ")");
        }
    }

    std::string cohort_names() const
    {
        std::string s;
        for (const MemberRecord* r : cohort) s += (s.empty() ? "" : ", ") + r->name;
        return s;
    }

    /// No batch from here on: members waiting in the cycle get the error.
    void fail(const std::string& what)
    {
        failed = message(what);
        for (MemberRecord* r : cohort) {
            if (!r->frame) continue;
            r->frame = nullptr;
            r->done = true;
            r->error = failed;
        }
        batch.reset();
        changed.notify_all();
    }

    /// `gone` leave the cohort, each with its stream's model; the others go
    /// on in a batch rebuilt from theirs.
    void remove_from_cohort(const std::vector<MemberRecord*>& gone)
    {
        if (!failed.empty()) return;
        std::vector<MemberRecord*> kept;
        std::vector<rgbdgmm::State> states;
        try {
            for (std::size_t s = 0; s < cohort.size(); ++s) {
                MemberRecord* r = cohort[s];
                const bool leaves = std::find(gone.begin(), gone.end(), r) != gone.end();
                rgbdgmm::State state = batch->state(static_cast<int>(s));
                if (leaves) {
                    r->model = std::move(state);
                    r->status = MemberRecord::Status::alone;
                } else {
                    kept.push_back(r);
                    states.push_back(std::move(state));
                }
            }
            cohort = kept;
            batch.reset();
            if (!cohort.empty()) {
                batch = factory(static_cast<int>(cohort.size()), width, height);
                batch->set_states(states);
            }
        } catch (const std::exception& e) {
            fail(std::string("cannot rebuild the batch: ") + e.what());
        }
    }

    /// Members of the cohort with no frame in this cycle leave it.
    void eject_missing(std::chrono::milliseconds waited)
    {
        std::vector<MemberRecord*> late;
        for (MemberRecord* r : cohort)
            if (!r->frame) late.push_back(r);
        for (MemberRecord* r : late)
            r->notice = "left " + quoted() + ": no frame within " + std::to_string(waited.count()) +
                        " ms; continues on its own model";
        remove_from_cohort(late);
    }

    /// Every cohort member has submitted: one batch apply, each mask copied
    /// into its member's buffer, everyone woken.
    void run_cycle()
    {
        // The live properties most members share (the earliest submitter's on a tie) are the cycle's.
        const MemberRecord* rule = nullptr;
        std::size_t best = 0;
        for (const MemberRecord* r : cohort) {
            std::size_t same = 0;
            for (const MemberRecord* o : cohort) same += live_difference(o->frame->live, r->frame->live).empty();
            if (same > best || (same == best && r->order < rule->order)) {
                best = same;
                rule = r;
            }
        }
        const Settings live = rule->frame->live;
        std::vector<MemberRecord*> differing;
        for (MemberRecord* r : cohort) {
            const std::string why = live_difference(r->frame->live, live);
            if (why.empty()) continue;
            r->notice = "left " + quoted() + ": " + why + "; continues on its own model";
            differing.push_back(r);
        }
        if (!differing.empty()) {
            remove_from_cohort(differing);
            for (MemberRecord* r : differing) {
                r->frame = nullptr;
                r->done = true;
                r->result = GroupResult{GroupResult::alone, 1};
            }
        }
        if (failed.empty() && !cohort.empty()) {
            try {
                std::vector<cv::Mat> colour, depth;
                for (const MemberRecord* r : cohort) {
                    colour.push_back(r->frame->colour);
                    depth.push_back(r->frame->depth);
                }
                batch->apply(colour, depth, live.params(), live.learning_rate);
                const std::size_t bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
                for (std::size_t s = 0; s < cohort.size(); ++s) {
                    cohort[s]->mask->resize(bytes);
                    batch->copy_fused_mask(static_cast<int>(s), cohort[s]->mask->data());
                    cohort[s]->result = GroupResult{GroupResult::masks, static_cast<int>(cohort.size())};
                }
            } catch (const std::exception& e) {
                // The batch checks every view before it learns: the models are untouched.
                for (MemberRecord* r : cohort) r->error = message(e.what());
            }
            for (MemberRecord* r : cohort) {
                r->frame = nullptr;
                r->done = true;
            }
        }
        cycle_start.reset();
        changed.notify_all();
    }
};

namespace {

/// name -> group, for the groups with members.
std::mutex registry_mutex;
std::map<std::string, std::shared_ptr<Group>>& registry()
{
    static std::map<std::string, std::shared_ptr<Group>> groups;
    return groups;
}

std::string element_name(GstElement* element)
{
    gchar* n = gst_object_get_name(GST_OBJECT(element));
    std::string s = n ? n : "";
    g_free(n);
    return s;
}

}  // namespace

GroupMember::GroupMember(GstElement* element, const std::string& element_type, const Settings& running,
                         std::optional<rgbdgmm::State> initial, BatchFactory factory)
{
    auto record = std::make_shared<MemberRecord>();
    record->name = element_name(element);
    record->timeout = std::chrono::milliseconds(running.group_timeout);
    record->model = std::move(initial);

    const std::lock_guard<std::mutex> registry_lock(registry_mutex);
    std::shared_ptr<Group>& slot = registry()[running.group];
    if (!slot) {
        slot = std::make_shared<Group>();
        slot->name = running.group;
        slot->element_type = element_type;
        slot->fixed = running;
        slot->factory = std::move(factory);
    }
    Group& g = *slot;
    const std::lock_guard<std::mutex> lock(g.mutex);
    auto refuse = [&](const std::string& what) {
        throw ElementError(ErrorKind::settings, element_type + ": " + g.quoted() + ": " + what +
                                                    " (a group's members share element type, backend, mixtures, "
                                                    "fusion and group-size)");
    };
    if (g.element_type != element_type)
        refuse("a group of " + g.element_type + " elements; " + element_type + " needs a group name of its own");
    auto differs = [&](const char* property, const std::string& mine, const std::string& theirs) {
        refuse(std::string("property ") + property + " = " + mine + " differs from the group's " + theirs);
    };
    if (running.backend != g.fixed.backend) differs("backend", "'" + running.backend + "'", "'" + g.fixed.backend + "'");
    if (running.mixtures != g.fixed.mixtures)
        differs("mixtures", std::to_string(running.mixtures), std::to_string(g.fixed.mixtures));
    if (running.fusion != g.fixed.fusion) differs("fusion", "'" + running.fusion + "'", "'" + g.fixed.fusion + "'");
    if (running.group_size != g.fixed.group_size)
        differs("group-size", std::to_string(running.group_size), std::to_string(g.fixed.group_size));
    if (g.started) {
        record->status = MemberRecord::Status::alone;
        record->notice = "runs alone, not in " + g.quoted() + ": it joined after the group's first frame";
    }
    g.members.push_back(record);
    group_ = slot;
    record_ = std::move(record);
    g.changed.notify_all();  // a first batch may be waiting for group-size members
}

GroupMember::~GroupMember() { leave(); }

GroupResult GroupMember::submit(const GroupFrame& frame, std::vector<std::uint8_t>& mask)
{
    Group& g = *group_;
    MemberRecord& r = *record_;
    std::unique_lock<std::mutex> lock(g.mutex);
    if (r.status == MemberRecord::Status::alone) return GroupResult{GroupResult::alone, 1};
    if (!g.failed.empty()) throw ElementError(ErrorKind::failed, g.failed);
    struct InSubmit {
        MemberRecord& r;
        explicit InSubmit(MemberRecord& m) : r(m) { r.in_submit = true; }
        ~InSubmit()
        {
            r.in_submit = false;
            r.wake_flushing = false;
        }
    } in_submit(r);
    const int w = frame.colour.cols, h = frame.colour.rows;
    if (!g.started) {
        const Clock::time_point deadline = Clock::now() + r.timeout;
        g.changed.wait_until(lock, deadline, [&] {
            return r.wake_flushing || g.started || g.members.size() >= g.fixed.group_size;
        });
        if (r.wake_flushing) return GroupResult{GroupResult::flushing, 1};
        if (!g.started) g.start_cohort(r, w, h);
        if (!g.failed.empty()) throw ElementError(ErrorKind::failed, g.failed);
        if (r.status != MemberRecord::Status::cohort) return GroupResult{GroupResult::alone, 1};
    }
    if (w != g.width || h != g.height) {
        g.remove_from_cohort({&r});
        g.changed.notify_all();
        throw ElementError(ErrorKind::format, g.message("frames of " + size_text(w, h) + "; the group's are " +
                                                        size_text(g.width, g.height) +
                                                        " (a group's members have one frame size)"));
    }
    r.frame = &frame;
    r.mask = &mask;
    r.order = g.next_order++;
    if (!g.cycle_start) g.cycle_start = Clock::now();
    g.changed.notify_all();
    for (;;) {
        // A cycle that ran for it counts even where it left since: its model has learned the frame.
        if (r.done) {
            r.done = false;
            if (!r.error.empty()) throw ElementError(ErrorKind::failed, std::exchange(r.error, std::string()));
            return r.result;
        }
        if (r.wake_flushing) return GroupResult{GroupResult::flushing, 1};
        if (g.all_submitted()) {
            g.run_cycle();
            continue;
        }
        if (!g.cycle_start) g.cycle_start = Clock::now();
        const Clock::time_point deadline = *g.cycle_start + r.timeout;
        if (g.changed.wait_until(lock, deadline) == std::cv_status::timeout && !r.done && !r.wake_flushing &&
            g.cycle_start && Clock::now() >= *g.cycle_start + r.timeout) {
            g.eject_missing(r.timeout);
            if (g.all_submitted()) g.run_cycle();
        }
    }
}

void GroupMember::leave()
{
    if (!group_) return;
    Group& g = *group_;
    MemberRecord& r = *record_;
    const std::lock_guard<std::mutex> registry_lock(registry_mutex);
    const std::lock_guard<std::mutex> lock(g.mutex);
    if (!r.joined) return;
    r.joined = false;
    if (r.in_submit) r.wake_flushing = true;
    // Its frame of this cycle, if any, is dropped with it: the model goes back as it was before the cycle.
    r.frame = nullptr;
    if (r.status == MemberRecord::Status::cohort) g.remove_from_cohort({&r});
    r.status = MemberRecord::Status::alone;
    g.members.erase(std::remove_if(g.members.begin(), g.members.end(),
                                   [&](const std::shared_ptr<MemberRecord>& m) { return m.get() == &r; }),
                    g.members.end());
    if (g.members.empty()) {
        auto it = registry().find(g.name);
        if (it != registry().end() && it->second == group_) registry().erase(it);
    } else if (g.all_submitted()) {
        g.run_cycle();  // the others were waiting for this member only
    }
    g.changed.notify_all();
}

std::optional<rgbdgmm::State> GroupMember::take_state()
{
    const std::lock_guard<std::mutex> lock(group_->mutex);
    return std::exchange(record_->model, std::nullopt);
}

std::string GroupMember::take_notice()
{
    const std::lock_guard<std::mutex> lock(group_->mutex);
    return std::exchange(record_->notice, std::string());
}

GroupResult submit_or_go_alone(GroupMember& member, GstElement* element, const std::string& element_type,
                               const GroupFrame& frame, std::vector<std::uint8_t>& mask,
                               std::optional<rgbdgmm::State>& pending)
{
    const GroupResult r = member.submit(frame, mask);
    if (r.outcome == GroupResult::alone) {
        const std::string notice = member.take_notice();
        if (!notice.empty()) post_warning(element, element_type + ": " + notice);
        if (std::optional<rgbdgmm::State> s = member.take_state()) pending = std::move(s);
    }
    return r;
}

std::optional<rgbdgmm::State> leave_at_end_of_stream(GroupMember* member, bool has_own_model,
                                                     std::optional<rgbdgmm::State>& pending)
{
    if (!member) return std::nullopt;
    member->leave();
    std::optional<rgbdgmm::State> s = member->take_state();
    if (s && !has_own_model) pending = s;
    return s;
}

}  // namespace rgbdgmm_gst
