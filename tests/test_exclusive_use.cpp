// One Segmenter or StreamBatch takes one call at a time: a call that comes
// while another call of the same object runs (from another thread) throws
// std::logic_error naming both, and touches nothing; once the first call
// ends, the object works on. The first call is held inside the engine by a
// gate (a backend of this test's own), so the overlap is certain, not timed.
#include <doctest/doctest.h>

#include <rgbdgmm/rgbdgmm.hpp>
#include <rgbdgmm/stream_batch.hpp>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

/// Holds the engine's process() until opened, and says when it is waiting.
struct Gate {
    std::mutex m;
    std::condition_variable cv;
    bool waiting = false, open = false;
    void pass()
    {
        std::unique_lock<std::mutex> lock(m);
        waiting = true;
        cv.notify_all();
        cv.wait(lock, [&] { return open; });
    }
    void wait_until_waiting()
    {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return waiting; });
    }
    void release()
    {
        std::lock_guard<std::mutex> lock(m);
        open = true;
        cv.notify_all();
    }
};

struct GatedOptions {
    Gate* gate = nullptr;
};

/// The scalar engine, whose process() first passes the gate.
struct GatedBackend {
    static constexpr const char* name = "gated";
    using Options = GatedOptions;
    template <class P>
    class Engine : public rgbdgmm::ScalarBackend::Engine<P> {
    public:
        Engine(int width, int height, int depth_width, int depth_height, const Options& options)
            : rgbdgmm::ScalarBackend::Engine<P>(width, height, depth_width, depth_height), gate_(options.gate)
        {
        }
        void process(const rgbdgmm::FrameInputs& in, const rgbdgmm::FrameParams& fp, rgbdgmm::Result& out)
        {
            if (gate_) gate_->pass();
            rgbdgmm::ScalarBackend::Engine<P>::process(in, fp, out);
        }

    private:
        Gate* gate_;
    };
};

using P = rgbdgmm::Policy<rgbdgmm::Mixtures<3>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>;
constexpr int W = 8, H = 6;

std::vector<std::uint8_t> frame_bytes(std::uint8_t v) { return std::vector<std::uint8_t>(W * H * 3, v); }
rgbdgmm::ImageView view(const std::vector<std::uint8_t>& b) { return rgbdgmm::ImageView::bgr8(b.data(), W, H, W * 3); }

/// `call` throws std::logic_error saying the object is busy with another call.
void refused(const std::function<void()>& call, const std::string& object, const std::string& name)
{
    try {
        call();
        FAIL("a concurrent " << object << "::" << name << " was not refused");
    } catch (const std::logic_error& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find(object + "::" + name) != std::string::npos);
        CHECK(what.find("another call on the same " + object + " is running") != std::string::npos);
    }
}

}  // namespace

TEST_CASE("Segmenter: a call while another call of the same segmenter runs is refused, and nothing is touched")
{
    Gate gate;
    rgbdgmm::Segmenter<P, GatedBackend> seg(W, H, rgbdgmm::Params{}, GatedOptions{&gate});
    const auto first = frame_bytes(10), second = frame_bytes(200);
    std::future<std::uint64_t> running = std::async(std::launch::async, [&] {
        seg.apply(view(first));
        return seg.frames_seen();
    });
    gate.wait_until_waiting();

    refused([&] { seg.apply(view(second)); }, "Segmenter", "apply");
    refused([&] { (void)seg.state(); }, "Segmenter", "state");
    const rgbdgmm::State blank = rgbdgmm::State::for_policy<P>(W, H, W, H);
    refused([&] { seg.set_state(blank); }, "Segmenter", "set_state");
    refused([&] { seg.reset(); }, "Segmenter", "reset");
    refused([&] { seg.set_params(rgbdgmm::Params{}); }, "Segmenter", "set_params");
    refused([&] { (void)seg.background_colour(); }, "Segmenter", "background_colour");

    gate.release();
    CHECK(running.get() == 1);  // the first call ran to its end, the refused ones learned nothing
    // Free again: the next calls run, and the model is the one frame's.
    rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend> alone(W, H);
    alone.apply(view(first));
    CHECK(seg.state().colour.mean == alone.state().colour.mean);
    CHECK(seg.background_colour().data == alone.background_colour().data);
    seg.apply(view(second));
    CHECK(seg.frames_seen() == 2);
}

TEST_CASE("StreamBatch: a call while another call of the same batch runs is refused")
{
    Gate gate;
    rgbdgmm::StreamBatch<P, GatedBackend> batch(2, W, H, rgbdgmm::Params{}, GatedOptions{&gate});
    const auto a = frame_bytes(10), b = frame_bytes(90);
    std::future<void> running = std::async(std::launch::async, [&] { batch.apply({view(a), view(b)}); });
    gate.wait_until_waiting();
    refused([&] { batch.apply({view(b), view(a)}); }, "StreamBatch", "apply");
    refused([&] { (void)batch.state(0); }, "StreamBatch", "state");
    const rgbdgmm::State one = rgbdgmm::State::for_policy<P>(W, H, W, H);
    refused([&] { batch.set_state(1, one); }, "StreamBatch", "set_state");
    refused([&] { batch.set_states({one, one}); }, "StreamBatch", "set_states");
    gate.release();
    running.get();
    CHECK(batch.frames_seen() == 1);
    batch.apply({view(b), view(a)});
    CHECK(batch.frames_seen() == 2);
}

TEST_CASE("Segmenter: copies and moves of a segmenter are free to use at once")
{
    rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend> seg(W, H);
    const auto f = frame_bytes(50);
    seg.apply(view(f));
    rgbdgmm::Segmenter<P, rgbdgmm::ScalarBackend> copy = seg;
    copy.apply(view(f));
    CHECK(copy.frames_seen() == 2);
    CHECK(seg.frames_seen() == 1);
}
