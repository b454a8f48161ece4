// The GStreamer plugin against the tool: the README's gst-launch-1.0
// pipelines on a synthetic SBM sequence, their masks compared pixel for pixel
// with `rgbdgmm segment`'s on the same frames, on every backend; the
// missing-depth policy, the state file and size changes; and the errors, in
// process through gst_parse_launch and the bus.
#include <doctest/doctest.h>

#include <rgbdgmm/any_segmenter.hpp>
#include <rgbdgmm/fusion_list.hpp>
#include <rgbdgmm/io/synth.hpp>
#include <rgbdgmm/io/writer.hpp>
#include <rgbdgmm/opencv/calibration.hpp>
#include <rgbdgmm/synth/scene.hpp>

#include <gst/gst.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

#if !defined(RGBDGMM_TOOL) || !defined(RGBDGMM_GST_PLUGIN_DIR) || !defined(RGBDGMM_GST_LAUNCH) || \
    !defined(RGBDGMM_BACKEND_NAMES)
#error "the test needs the tool, the plugin folder, gst-launch-1.0 and the backend names"
#endif

#include "test_files.hpp"

namespace fs = std::filesystem;

namespace {

// 62 columns: BGR rows of 186 bytes, which GStreamer pads to 188, and GRAY8
// rows of 62, padded to 64; the strides are exercised on every frame.
constexpr int width = 62, height = 46, frames = 16;

fs::path scratch() { return xcheck::scratch_dir("rgbdgmm_test_gstreamer_"); }

/// The plugin from the build tree and a registry of this test's own.
const std::string& gst_env()
{
    static const std::string env = [] {
        const std::string registry = (scratch() / "registry.bin").string();
        ::setenv("GST_PLUGIN_PATH", RGBDGMM_GST_PLUGIN_DIR, 1);
        ::setenv("GST_REGISTRY", registry.c_str(), 1);
        gst_init(nullptr, nullptr);
        return "GST_PLUGIN_PATH='" + std::string(RGBDGMM_GST_PLUGIN_DIR) + "' GST_REGISTRY='" + registry + "'";
    }();
    return env;
}

std::vector<std::string> backends()
{
    std::vector<std::string> out;
    std::stringstream ss(RGBDGMM_BACKEND_NAMES);
    for (std::string b; std::getline(ss, b, ',');) out.push_back(b);
    return out;
}

const std::vector<std::string> fusion_rules = rgbdgmm::fusion_rule_names<rgbdgmm::BuiltInFusionRules>();

using xcheck::read_text;

struct Run {
    int status = -1;
    std::string err;
};

Run shell(const std::string& cmd)
{
    static int counter = 0;
    const fs::path err = scratch() / ("stderr" + std::to_string(counter++) + ".txt");
    const int raw = std::system((cmd + " >/dev/null 2>'" + err.string() + "'").c_str());
    return Run{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_text(err)};
}

Run gst_launch(const std::string& pipeline)
{
    return shell(gst_env() + " '" + RGBDGMM_GST_LAUNCH + "' -q " + pipeline);
}

Run tool(const std::string& args) { return shell("'" + std::string(RGBDGMM_TOOL) + "' " + args); }

/// An SBM folder (input/in%06d.png, depth/d%06d.png), frames numbered from 1
/// as the README's multifilesrc index=1 reads them. The depth frames are
/// what rgbdgmmrgbd fuses when the depth stream is `delay` frames late (no
/// readings before its first frame) or, with `hold_after` > 0, ends after
/// that many frames (the last one repeats).
fs::path write_sequence(const std::string& name, int hold_after = 0, int delay = 0)
{
    const fs::path dir = scratch() / name;
    rgbdgmm::synth::SceneConfig cfg;
    cfg.preset = "ordinary";
    cfg.width = width;
    cfg.height = height;
    cfg.frames = frames;
    cfg.registered = true;
    const rgbdgmm::synth::Scene scene(cfg);
    rgbdgmm::io::SbmWriter writer(dir);
    const cv::Mat no_readings = cv::Mat::zeros(height, width, CV_16UC1);
    for (int i = 0; i < frames; ++i) {
        const int d = std::min(i - delay, hold_after > 0 ? hold_after - 1 : frames);
        const rgbdgmm::synth::SyntheticFrame f = scene.render(i);
        const rgbdgmm::synth::SyntheticFrame depth = scene.render(std::max(d, 0));
        writer.write(i + 1, rgbdgmm::io::to_mats(f).colour, d < 0 ? no_readings : rgbdgmm::io::to_mats(depth).depth);
    }
    return dir;
}

/// Depth from its own camera (not registered) and the scene's calibration
/// YAML beside it (calibration.yml).
fs::path write_unregistered_sequence(const std::string& name)
{
    const fs::path dir = scratch() / name;
    rgbdgmm::synth::SceneConfig cfg;
    cfg.preset = "ordinary";
    cfg.width = width;
    cfg.height = height;
    cfg.frames = frames;
    cfg.registered = false;
    const rgbdgmm::synth::Scene scene(cfg);
    rgbdgmm::io::SbmWriter writer(dir, true);
    for (int i = 0; i < frames; ++i) {
        const rgbdgmm::synth::SyntheticFrame f = scene.render(i);
        writer.write(i + 1, rgbdgmm::io::to_mats(f).colour, rgbdgmm::io::to_mats(f).depth);
    }
    REQUIRE(!scene.calibration().is_identity());
    rgbdgmm::write_calibration((dir / "calibration.yml").string(), scene.calibration());
    return dir;
}

const fs::path& sequence()
{
    static const fs::path dir = write_sequence("seq");
    return dir;
}

/// The fusion rules' sequence: frames 0..5 of `ordinary` (the empty room),
/// then 104..115, where a walker crosses and both ceiling lights go off at
/// 110. Colour then sees a changed room that depth does not, so every rule
/// fuses other masks, and 3 mixtures give other masks than 5 (the test
/// checks both; the first 16 frames alone give veto's masks for chroma's).
constexpr int rule_frames = 18;

const fs::path& rules_sequence()
{
    static const fs::path dir = [] {
        const fs::path d = scratch() / "seq_rules";
        rgbdgmm::synth::SceneConfig cfg;
        cfg.preset = "ordinary";
        cfg.width = width;
        cfg.height = height;
        cfg.registered = true;
        const rgbdgmm::synth::Scene scene(cfg);
        rgbdgmm::io::SbmWriter writer(d);
        for (int n = 0; n < rule_frames; ++n) {
            const rgbdgmm::synth::SyntheticFrame f = scene.render(n < 6 ? n : 104 + (n - 6));
            const rgbdgmm::io::SyntheticMats m = rgbdgmm::io::to_mats(f);
            writer.write(n + 1, m.colour, m.depth);
        }
        return d;
    }();
    return dir;
}

/// A path as a pipeline description names it: the shell and gst_parse_launch
/// both take it bare, so it must hold no blank or quote (the scratch folder's do not).
std::string q(const fs::path& p)
{
    const std::string s = p.string();
    REQUIRE_MESSAGE(s.find_first_of(" \t'\"\\") == std::string::npos, s);
    return s;
}

std::string colour_branch(const fs::path& seq, const std::string& extra = "")
{
    return "multifilesrc location=" + q(seq / "input" / "in%06d.png") + " index=1 " + extra +
           " caps=image/png,framerate=30/1 ! pngdec ! videoconvert ! video/x-raw,format=BGR";
}

std::string depth_branch(const fs::path& seq, const std::string& extra = "")
{
    return "multifilesrc location=" + q(seq / "depth" / "d%06d.png") + " index=1 " + extra +
           " caps=image/png,framerate=30/1 ! pngdec ! videoconvert ! video/x-raw,format=GRAY16_LE";
}

/// Writes masks into `out` (created here: multifilesink makes no folders).
std::string mask_sink(const fs::path& out, int first = 1, const std::string& sink_props = "")
{
    fs::create_directories(out);
    return "videoconvert ! video/x-raw,format=GRAY8 ! pngenc ! multifilesink location=" + q(out / "bin%06d.png") +
           " index=" + std::to_string(first) + " " + sink_props;
}

/// The README's two pipelines.
std::string segment_pipeline(const fs::path& seq, const fs::path& out, const std::string& props)
{
    return colour_branch(seq) + " ! rgbdgmmsegment " + props + " ! " + mask_sink(out);
}

std::string rgbd_pipeline(const fs::path& seq, const fs::path& out, const std::string& props,
                          const std::string& depth_extra = "")
{
    return "rgbdgmmrgbd name=m " + props + " ! " + mask_sink(out) + "  " + colour_branch(seq) + " ! m.colour  " +
           depth_branch(seq, depth_extra) + " ! m.depth";
}

/// Masks first..last of two folders: each present, 8-bit one channel, equal pixel for pixel.
void check_same_masks(const fs::path& expected, const fs::path& got, int first = 1, int last = frames)
{
    int foreground = 0;
    for (int n = first; n <= last; ++n) {
        char name[32];
        std::snprintf(name, sizeof name, "bin%06d.png", n);
        const cv::Mat e = cv::imread((expected / name).string(), cv::IMREAD_UNCHANGED);
        const cv::Mat g = cv::imread((got / name).string(), cv::IMREAD_UNCHANGED);
        INFO("mask ", name, " of ", got.string());
        REQUIRE(!e.empty());
        REQUIRE(!g.empty());
        REQUIRE(g.type() == CV_8UC1);
        REQUIRE(g.size() == e.size());
        CHECK(cv::countNonZero(e != g) == 0);
        CHECK(cv::countNonZero((g != 0) & (g != 255)) == 0);
        foreground += cv::countNonZero(g);
    }
    CHECK(foreground > 0);  // the scene moves: masks of all background would prove little
    char after[32];
    std::snprintf(after, sizeof after, "bin%06d.png", last + 1);
    CHECK(!fs::exists(got / after));
}

/// Whether some mask of `a` differs from the same-numbered mask of `b` (masks 1..count).
bool masks_differ(const fs::path& a, const fs::path& b, int count = frames)
{
    for (int n = 1; n <= count; ++n) {
        char name[32];
        std::snprintf(name, sizeof name, "bin%06d.png", n);
        const cv::Mat ma = cv::imread((a / name).string(), cv::IMREAD_UNCHANGED);
        const cv::Mat mb = cv::imread((b / name).string(), cv::IMREAD_UNCHANGED);
        if (ma.empty() || mb.empty() || ma.size() != mb.size() || cv::countNonZero(ma != mb) > 0) return true;
    }
    return false;
}

/// The tool's masks for the sequence: modality rgb, or fused with `fusion`.
fs::path tool_masks(const fs::path& seq, const std::string& backend, const std::string& modality,
                    const std::string& fusion = "")
{
    const fs::path out = scratch() / ("tool_" + seq.filename().string() + "_" + backend + "_" + modality + fusion);
    if (fs::exists(out)) return out;
    const Run r = tool("segment --quiet --input " + q(seq) + " --out " + q(out) + " --backend " + backend +
                       " --modality " + modality + (fusion.empty() ? "" : " --fusion " + fusion));
    INFO(r.err);
    REQUIRE(r.status == 0);
    return out;
}

/// What a pipeline run in process posted: its first error or warning texts, and whether it ended.
struct BusLog {
    bool parsed = false, eos = false, error = false;
    std::string errors, warnings;
};

/// `prepare` runs before PLAYING, `finished` after the end (before NULL).
BusLog run_in_process(const std::string& description, const std::function<void(GstElement*)>& prepare = {},
                      const std::function<void(GstElement*)>& finished = {})
{
    gst_env();
    BusLog log;
    GError* parse_error = nullptr;
    GstElement* pipeline = gst_parse_launch(description.c_str(), &parse_error);
    if (parse_error) {
        log.errors = parse_error->message;
        g_error_free(parse_error);
        if (pipeline) gst_object_unref(pipeline);
        return log;
    }
    log.parsed = true;
    if (prepare) prepare(pipeline);
    GstBus* bus = gst_element_get_bus(pipeline);
    gst_element_set_state(pipeline, GST_STATE_PLAYING);
    for (;;) {
        GstMessage* m = gst_bus_timed_pop_filtered(bus, 60 * GST_SECOND,
                                                   static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_EOS |
                                                                               GST_MESSAGE_WARNING));
        if (!m) {
            log.errors += "(timed out: the pipeline stalled)";
            log.error = true;
            break;
        }
        const GstMessageType type = GST_MESSAGE_TYPE(m);
        if (type == GST_MESSAGE_WARNING || type == GST_MESSAGE_ERROR) {
            GError* e = nullptr;
            gchar* debug = nullptr;
            if (type == GST_MESSAGE_WARNING)
                gst_message_parse_warning(m, &e, &debug);
            else
                gst_message_parse_error(m, &e, &debug);
            (type == GST_MESSAGE_WARNING ? log.warnings : log.errors) += std::string(e->message) + "\n";
            g_error_free(e);
            g_free(debug);
        }
        const bool done = type != GST_MESSAGE_WARNING;
        log.eos = type == GST_MESSAGE_EOS;
        log.error = log.error || type == GST_MESSAGE_ERROR;
        gst_message_unref(m);
        if (done) break;
    }
    if (finished) finished(pipeline);
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(pipeline);
    return log;
}

/// The pipeline fails with an error whose text holds `text`, and nothing hangs.
void check_refused(const std::string& description, const std::string& text)
{
    const BusLog log = run_in_process(description);
    INFO(description);
    INFO("errors: ", log.errors);
    CHECK(!log.eos);
    CHECK(log.errors.find(text) != std::string::npos);
}

int count_files(const fs::path& dir)
{
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
    return n;
}

/// How an in-process run ended, every ERROR on its bus counted.
struct Ending {
    bool ended = false;  ///< an ERROR or EOS within the limit, and the NULL state reached within it
    bool eos = false;
    int errors = 0;
    std::string first_error, first_error_source;  ///< its text and the name of the element that posted it
};

/// Runs `description` to its first ERROR or EOS, then to NULL, each within
/// `limit`; a run that overruns is left running (and reported as not ended)
/// rather than waited for, so that a stall is a failure, not a stuck test.
Ending run_to_end(const std::string& description, std::chrono::milliseconds limit)
{
    gst_env();
    Ending end;
    GError* parse_error = nullptr;
    GstElement* pipeline = gst_parse_launch(description.c_str(), &parse_error);
    if (parse_error) {
        const std::string text = parse_error->message;
        g_error_free(parse_error);
        if (pipeline) gst_object_unref(pipeline);
        FAIL("cannot parse ", description, ": ", text);
    }
    GstBus* bus = gst_element_get_bus(pipeline);
    auto count = [&](GstMessage* m) {
        if (GST_MESSAGE_TYPE(m) != GST_MESSAGE_ERROR) return;
        if (end.errors++ > 0) return;
        GError* e = nullptr;
        gchar* debug = nullptr;
        gst_message_parse_error(m, &e, &debug);
        end.first_error = e->message;
        end.first_error_source = GST_MESSAGE_SRC_NAME(m) ? GST_MESSAGE_SRC_NAME(m) : "";
        g_error_free(e);
        g_free(debug);
    };
    const auto errors_or_eos = static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_EOS);
    gst_element_set_state(pipeline, GST_STATE_PLAYING);
    GstMessage* first = gst_bus_timed_pop_filtered(
        bus, static_cast<GstClockTime>(std::chrono::nanoseconds(limit).count()), errors_or_eos);
    if (!first) return end;  // stalled: the pipeline and its threads are left as they are
    end.eos = GST_MESSAGE_TYPE(first) == GST_MESSAGE_EOS;
    count(first);
    gst_message_unref(first);
    // Errors that follow the first one come within moments, from the same
    // streaming threads: give them a chance before NULL stops those threads.
    while (GstMessage* m = gst_bus_timed_pop_filtered(bus, 20 * GST_MSECOND, GST_MESSAGE_ERROR)) {
        count(m);
        gst_message_unref(m);
    }
    // NULL on a thread of its own: a deadlock there must not hold up the test.
    auto stopped = std::make_shared<std::promise<void>>();
    std::future<void> done = stopped->get_future();
    std::thread([pipeline, stopped] {
        gst_element_set_state(pipeline, GST_STATE_NULL);
        stopped->set_value();
    }).detach();
    if (done.wait_for(limit) != std::future_status::ready) return end;
    // Stopped: whatever the streaming threads posted is on the bus now.
    while (GstMessage* m = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR)) {
        count(m);
        gst_message_unref(m);
    }
    gst_object_unref(bus);
    gst_object_unref(pipeline);
    end.ended = true;
    return end;
}

/// The pipeline ends with exactly one ERROR, posted by `element` and holding `text`.
void check_one_error(const std::string& description, const std::string& element, const std::string& text)
{
    const Ending end = run_to_end(description, std::chrono::seconds(20));
    INFO(description);
    INFO("first error (", end.first_error_source, "): ", end.first_error);
    CHECK(end.ended);
    CHECK(!end.eos);
    CHECK(end.errors == 1);
    CHECK(end.first_error_source == element);
    CHECK(end.first_error.find(text) != std::string::npos);
}

}  // namespace

TEST_CASE("gstreamer: rgbdgmmsegment gives the tool's masks on every backend")
{
    for (const std::string& backend : backends()) {
        CAPTURE(backend);
        const fs::path out = scratch() / ("gst_segment_" + backend);
        const Run r = gst_launch(segment_pipeline(sequence(), out, "backend=" + backend));
        INFO(r.err);
        REQUIRE(r.status == 0);
        check_same_masks(tool_masks(sequence(), backend, "rgb"), out);
    }
}

TEST_CASE("gstreamer: rgbdgmmrgbd gives the tool's fused masks, default fusion on every backend, every rule and "
          "mixture count on scalar")
{
    for (const std::string& backend : backends()) {
        CAPTURE(backend);
        const fs::path out = scratch() / ("gst_rgbd_" + backend);
        const Run r = gst_launch(rgbd_pipeline(sequence(), out, "backend=" + backend));
        INFO(r.err);
        REQUIRE(r.status == 0);
        check_same_masks(tool_masks(sequence(), backend, "fused"), out);
    }
    // Each rule with each mixture count against the tool, on frames where
    // they all differ: an element that ignored fusion= or mixtures= fails.
    std::map<std::string, fs::path> got;  // "rule/M" -> the element's masks
    for (const int mixtures : rgbdgmm::any_mixture_counts()) {
        for (const std::string& rule : fusion_rules) {
            const std::string m = std::to_string(mixtures);
            CAPTURE(rule);
            CAPTURE(mixtures);
            const fs::path out = scratch() / ("gst_rules_" + rule + "_m" + m);
            const Run r = gst_launch(rgbd_pipeline(rules_sequence(), out, "fusion=" + rule + " mixtures=" + m));
            INFO(r.err);
            REQUIRE(r.status == 0);
            const fs::path expected = scratch() / ("tool_rules_" + rule + "_m" + m);
            const Run t = tool("segment --quiet --input " + q(rules_sequence()) + " --out " + q(expected) +
                               " --mixtures " + m + " --fusion " + rule);
            INFO(t.err);
            REQUIRE(t.status == 0);
            check_same_masks(expected, out, 1, rule_frames);
            got[rule + "/" + m] = out;
        }
    }
    // The controls: the comparisons above tell every rule and both counts apart.
    for (const std::string m : {"3", "5"})
        for (std::size_t a = 0; a < fusion_rules.size(); ++a)
            for (std::size_t b = a + 1; b < fusion_rules.size(); ++b) {
                INFO(fusion_rules[a], " and ", fusion_rules[b], " with ", m, " mixtures");
                CHECK(masks_differ(got[fusion_rules[a] + "/" + m], got[fusion_rules[b] + "/" + m], rule_frames));
            }
    for (const std::string& rule : fusion_rules) {
        INFO(rule, " with 3 and 5 mixtures");
        CHECK(masks_differ(got[rule + "/3"], got[rule + "/5"], rule_frames));
    }
}

TEST_CASE("gstreamer: spatial-window and spatial-keep give the tool's --spatial and --spatial-keep masks")
{
    const struct {
        std::string properties, options;
    } cases[] = {{"spatial-window=1", "--spatial 1"}, {"spatial-window=7 spatial-keep=4", "--spatial 7 --spatial-keep 4"}};
    std::vector<fs::path> outs;
    for (const auto& c : cases) {
        CAPTURE(c.properties);
        const fs::path out = scratch() / ("gst_spatial_" + std::to_string(outs.size()));
        const Run r = gst_launch(rgbd_pipeline(sequence(), out, c.properties));
        INFO(r.err);
        REQUIRE(r.status == 0);
        const fs::path expected = scratch() / ("tool_spatial_" + std::to_string(outs.size()));
        const Run t = tool("segment --quiet --input " + q(sequence()) + " --out " + q(expected) + " " + c.options);
        INFO(t.err);
        REQUIRE(t.status == 0);
        check_same_masks(expected, out);
        outs.push_back(out);
    }
    // The control: each differs from the default (5x5, keep 1), so neither property was ignored.
    const fs::path defaults = tool_masks(sequence(), "scalar", "fused");
    for (const fs::path& out : outs) CHECK(masks_differ(defaults, out));
}

TEST_CASE("gstreamer: rgbdgmmrgbd with a calibration registers depth as the tool does")
{
    const fs::path seq = write_unregistered_sequence("seq_unregistered");
    const fs::path calib = seq / "calibration.yml";
    for (const std::string& backend : backends()) {
        CAPTURE(backend);
        const fs::path out = scratch() / ("gst_rgbd_calibrated_" + backend);
        const Run r = gst_launch(rgbd_pipeline(seq, out, "backend=" + backend + " calibration=" + q(calib)));
        INFO(r.err);
        REQUIRE(r.status == 0);
        const fs::path expected = scratch() / ("tool_calibrated_" + backend);
        const Run t = tool("segment --quiet --input " + q(seq) + " --out " + q(expected) + " --backend " + backend +
                           " --calibration " + q(calib));
        INFO(t.err);
        REQUIRE(t.status == 0);
        check_same_masks(expected, out);
    }
    // A calibration for other frame sizes is refused with both sizes named.
    const fs::path other = scratch() / "other_size.yml";
    rgbdgmm::write_calibration(other.string(), rgbdgmm::kinect_v1_calibration());
    check_refused(rgbd_pipeline(seq, scratch() / "gst_rgbd_other_size", "calibration=" + q(other)),
                  "is for colour 640x480 and depth 640x480 frames; the streams are colour 62x46");
}

TEST_CASE("gstreamer: a depth stream that ends early: the last depth frame is held, one mask per colour frame")
{
    // Depth frames 1..6 only; the tool's sequence repeats depth frame 6 after it.
    const fs::path held = write_sequence("seq_held", 6);
    const fs::path out = scratch() / "gst_rgbd_held";
    const Run r = gst_launch(rgbd_pipeline(sequence(), out, "", "stop-index=6"));
    INFO(r.err);
    REQUIRE(r.status == 0);
    check_same_masks(tool_masks(held, "scalar", "fused"), out);
    // Holding changes the masks, so the comparison tells the policy apart.
    CHECK(masks_differ(tool_masks(held, "scalar", "fused"), tool_masks(sequence(), "scalar", "fused")));
}

TEST_CASE("gstreamer: frames matched by timestamp; colour before the first depth frame is fused with no readings")
{
    // The depth stream 3 frames late (a pad offset): colour frames 1..3 have
    // no depth yet, colour frame k > 3 meets depth frame k - 3, and the last
    // 3 depth frames, after the colour stream ended, are dropped.
    const fs::path late = write_sequence("seq_late", 0, 3);
    const fs::path out = scratch() / "gst_rgbd_late";
    const BusLog log = run_in_process(rgbd_pipeline(sequence(), out, ""), [](GstElement* pipeline) {
        GstElement* m = gst_bin_get_by_name(GST_BIN(pipeline), "m");
        REQUIRE(m);
        GstPad* depth = gst_element_get_static_pad(m, "depth");
        REQUIRE(depth);
        gst_pad_set_offset(depth, 3 * GST_SECOND / 30);
        gst_object_unref(depth);
        gst_object_unref(m);
    });
    INFO(log.errors);
    REQUIRE(log.eos);
    check_same_masks(tool_masks(late, "scalar", "fused"), out);
    CHECK(masks_differ(tool_masks(late, "scalar", "fused"), tool_masks(sequence(), "scalar", "fused")));
}

TEST_CASE("gstreamer: state-file saved at end of stream and loaded at start continues the model")
{
    const fs::path state = scratch() / "segment.state";
    const fs::path out = scratch() / "gst_state";
    // Frames 1..8 save the model; frames 9..16 start from it.
    Run r = gst_launch(colour_branch(sequence(), "stop-index=8") + " ! rgbdgmmsegment state-file=" + q(state) + " ! " +
                       mask_sink(out));
    INFO(r.err);
    REQUIRE(r.status == 0);
    REQUIRE(fs::is_regular_file(state));
    fs::remove_all(out);
    r = gst_launch("multifilesrc location=" + q(sequence() / "input" / "in%06d.png") +
                   " index=9 caps=image/png,framerate=30/1 ! pngdec ! videoconvert ! video/x-raw,format=BGR ! "
                   "rgbdgmmsegment state-file=" + q(state) + " ! " + mask_sink(out, 9));
    INFO(r.err);
    REQUIRE(r.status == 0);
    check_same_masks(tool_masks(sequence(), "scalar", "rgb"), out, 9, frames);

    // The same for the RGB-D element.
    const fs::path rgbd_state = scratch() / "rgbd.state";
    const fs::path rgbd_out = scratch() / "gst_rgbd_state";
    r = gst_launch("rgbdgmmrgbd name=m state-file=" + q(rgbd_state) + " ! fakesink  " +
                   colour_branch(sequence(), "stop-index=8") + " ! m.colour  " + depth_branch(sequence(), "stop-index=8") +
                   " ! m.depth");
    INFO(r.err);
    REQUIRE(r.status == 0);
    REQUIRE(fs::is_regular_file(rgbd_state));
    auto from9 = [&](const char* folder, const char* prefix, const char* format) {
        return "multifilesrc location=" + q(sequence() / folder / (std::string(prefix) + "%06d.png")) +
               " index=9 caps=image/png,framerate=30/1 ! pngdec ! videoconvert ! video/x-raw,format=" + format;
    };
    r = gst_launch("rgbdgmmrgbd name=m state-file=" + q(rgbd_state) + " ! " + mask_sink(rgbd_out, 9) + "  " +
                   from9("input", "in", "BGR") + " ! m.colour  " + from9("depth", "d", "GRAY16_LE") + " ! m.depth");
    INFO(r.err);
    REQUIRE(r.status == 0);
    check_same_masks(tool_masks(sequence(), "scalar", "fused"), rgbd_out, 9, frames);

    // A state of the other element's policy is refused with its reason.
    check_refused(colour_branch(sequence()) + " ! rgbdgmmsegment state-file=" + q(rgbd_state) + " ! fakesink",
                  "does not fit this stream");
}

TEST_CASE("gstreamer: a frame size change mid-stream starts a new model with a warning")
{
    auto source = [](int w, int h) {
        return "videotestsrc num-buffers=4 pattern=ball ! video/x-raw,format=BGR,width=" + std::to_string(w) +
               ",height=" + std::to_string(h) + ",framerate=30/1";
    };
    BusLog log = run_in_process("concat name=c ! rgbdgmmsegment ! videoconvert ! fakesink  " + source(64, 48) + " ! c.  " +
                                source(40, 30) + " ! c.");
    INFO(log.errors);
    CHECK(log.eos);
    CHECK(log.warnings.find("frame size changed from 64x48 to 40x30") != std::string::npos);

    auto depth = [](int w, int h) {
        return "videotestsrc num-buffers=4 pattern=gradient ! video/x-raw,format=GRAY16_LE,width=" + std::to_string(w) +
               ",height=" + std::to_string(h) + ",framerate=30/1";
    };
    log = run_in_process("rgbdgmmrgbd name=m ! videoconvert ! fakesink  concat name=cc ! m.colour  concat name=cd ! "
                         "m.depth  " +
                         source(64, 48) + " ! cc.  " + source(40, 30) + " ! cc.  " + depth(64, 48) + " ! cd.  " +
                         depth(40, 30) + " ! cd.");
    INFO(log.errors);
    CHECK(log.eos);
    CHECK(log.warnings.find("frame size changed from 64x48 to 40x30") != std::string::npos);
}

TEST_CASE("gstreamer: bad properties, caps, files and sizes are errors on the bus, never a crash or a stall")
{
    const std::string colour = colour_branch(sequence());
    const std::string segment_to = " ! fakesink";
    check_refused(colour + " ! rgbdgmmsegment mixtures=4" + segment_to, "mixtures = 4; expected 3 or 5");
    check_refused(colour + " ! rgbdgmmsegment backend=cuda" + segment_to, "backend = 'cuda'; expected one of scalar");
    check_refused(colour + " ! rgbdgmmsegment history=0" + segment_to, "history = 0");
    check_refused(colour + " ! rgbdgmmsegment var-threshold=-1" + segment_to, "var-threshold = -1");
    check_refused(colour + " ! rgbdgmmsegment learning-rate=2" + segment_to, "learning-rate = 2");
    check_refused(colour + " ! rgbdgmmsegment spatial-window=4" + segment_to, "spatialWindow = 4");
    check_refused(colour + " ! rgbdgmmsegment spatial-keep=8" + segment_to, "spatialKeep = 8");
    const fs::path junk = scratch() / "junk.bin";
    std::ofstream(junk) << "not a state";
    check_refused(colour + " ! rgbdgmmsegment state-file=" + q(junk) + segment_to, "state-file");

    // Caps: RGB into the BGR element.
    const BusLog rgb = run_in_process("videotestsrc num-buffers=2 ! video/x-raw,format=RGB ! rgbdgmmsegment ! fakesink");
    CHECK(!rgb.eos);
    CHECK((!rgb.parsed || rgb.error));

    auto rgbd = [&](const std::string& props, const std::string& depth = "") {
        return "rgbdgmmrgbd name=m " + props + " ! fakesink  " + colour + " ! m.colour  " +
               (depth.empty() ? depth_branch(sequence()) : depth) + " ! m.depth";
    };
    check_refused(rgbd("fusion=nope"), "fusion = 'nope'; expected one of list1, veto, margin, chroma");
    check_refused(rgbd("mixtures=4"), "mixtures = 4");
    check_refused(rgbd("calibration=" + q(scratch() / "absent.yaml")), "no such file");
    const fs::path bad_yaml = scratch() / "bad.yaml";
    std::ofstream(bad_yaml) << "%YAML:1.0\n---\ndepth: 3\n";
    check_refused(rgbd("calibration=" + q(bad_yaml)), "calibration");
    // Depth of another size without a calibration.
    check_refused(rgbd("", "videotestsrc num-buffers=3 ! video/x-raw,format=GRAY16_LE,width=20,height=10,framerate=30/1"),
                  "without a calibration, depth must be registered");
    // An unlinked pad would leave the aggregator waiting for ever.
    check_refused("rgbdgmmrgbd name=m ! fakesink  " + colour + " ! m.colour", "the depth pad is not linked");
    // Depth caps on the colour pad: refused by negotiation.
    const BusLog swapped = run_in_process("rgbdgmmrgbd name=m ! fakesink  " + depth_branch(sequence()) + " ! m.colour  " +
                                          depth_branch(sequence()) + " ! m.depth");
    CHECK(!swapped.eos);
    CHECK((!swapped.parsed || swapped.error));
}

TEST_CASE("gstreamer: a state file that does not fit the stream is one error at negotiation, and the pipeline ends, "
          "every time")
{
    // A colour + depth state of 32x24 (rule chroma), refused by
    // rgbdgmmsegment (another policy) and by rgbdgmmrgbd fusion=list1 (another rule).
    const fs::path state = scratch() / "negotiation_chroma.state";
    fs::remove(state);
    auto source = [](const std::string& format) {
        return "videotestsrc num-buffers=10 ! video/x-raw,format=" + format + ",width=32,height=24,framerate=30/1";
    };
    const std::string rgbd_tail = " ! fakesink  " + source("BGR") + " ! m.colour  " + source("GRAY16_LE") + " ! m.depth";
    REQUIRE(run_in_process("rgbdgmmrgbd name=m state-file=" + q(state) + rgbd_tail).eos);
    REQUIRE(fs::is_regular_file(state));
    const std::string saved = read_text(state);
    const struct {
        std::string element, description;
    } cases[] = {
        {"s", source("BGR") + " ! rgbdgmmsegment name=s state-file=" + q(state) + " ! fakesink"},
        {"m", "rgbdgmmrgbd name=m fusion=list1 state-file=" + q(state) + rgbd_tail},
    };
    // The error came 2 to 7 times, and about 1 run in 30 never ended: 100
    // runs each (each bounded) miss a 1-in-30 stall with odds of 3 in 100.
    constexpr int runs = 100;
    const auto budget = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    for (const auto& c : cases) {
        CAPTURE(c.description);
        int ran = 0;
        for (; ran < runs && std::chrono::steady_clock::now() < budget; ++ran) {
            const Ending end = run_to_end(c.description, std::chrono::seconds(20));
            CAPTURE(ran);
            INFO("first error (", end.first_error_source, "): ", end.first_error);
            REQUIRE(end.ended);
            REQUIRE(end.errors == 1);
            REQUIRE(!end.eos);
            REQUIRE(end.first_error_source == c.element);
            REQUIRE(end.first_error.find("does not fit this stream") != std::string::npos);
        }
        MESSAGE(ran, " runs of ", c.description);
        CHECK(ran >= 30);  // a machine too slow for the budget still runs enough to mean something
    }
    // The failed streams saved nothing over the state file.
    CHECK(read_text(state) == saved);
}

TEST_CASE("gstreamer: a buffer shorter than its caps say is one error naming both sizes")
{
    // 3 buffers of 2000 bytes (filesrc blocksize), caps of 40x30 frames.
    const fs::path raw = scratch() / "short_frames.raw";
    std::ofstream(raw, std::ios::binary) << std::string(6000, '\x40');
    auto short_frames = [&](const std::string& format, int block) {
        return "filesrc location=" + q(raw) + " blocksize=" + std::to_string(block) + " ! video/x-raw,format=" + format +
               ",width=40,height=30,framerate=30/1";
    };
    auto frames = [](const std::string& format) {
        return "videotestsrc num-buffers=3 ! video/x-raw,format=" + format + ",width=40,height=30,framerate=30/1";
    };
    check_one_error(short_frames("BGR", 2000) + " ! rgbdgmmsegment name=s ! fakesink", "s",
                    "rgbdgmmsegment: the buffer holds 2000 bytes, but its caps (BGR 40x30) describe frames of 3600 bytes");
    check_one_error("rgbdgmmrgbd name=m ! fakesink  " + short_frames("BGR", 2000) + " ! m.colour  " + frames("GRAY16_LE") +
                        " ! m.depth",
                    "m", "rgbdgmmrgbd: the colour buffer holds 2000 bytes, but its caps (BGR 40x30) describe frames of "
                         "3600 bytes");
    check_one_error("rgbdgmmrgbd name=m ! fakesink  " + frames("BGR") + " ! m.colour  " + short_frames("GRAY16_LE", 1000) +
                        " ! m.depth",
                    "m", "rgbdgmmrgbd: the depth buffer holds 1000 bytes, but its caps (GRAY16_LE 40x30) describe "
                         "frames of 2400 bytes");
}

TEST_CASE("gstreamer: calibration naming a folder is one error saying it is not a regular file")
{
    const fs::path folder = scratch() / "calibration_folder.yml";
    fs::create_directories(folder);
    check_one_error("rgbdgmmrgbd name=m calibration=" + q(folder) + " ! fakesink  " + colour_branch(sequence()) +
                        " ! m.colour  " + depth_branch(sequence()) + " ! m.depth",
                    "m", "property calibration '" + folder.string() + "': is not a regular file (a folder)");
}

TEST_CASE("gstreamer: the outputs have one mask per colour frame when depth has more frames than colour")
{
    const fs::path out = scratch() / "gst_rgbd_short_colour";
    const Run r = gst_launch("rgbdgmmrgbd name=m ! " + mask_sink(out) + "  " + colour_branch(sequence(), "stop-index=5") +
                             " ! m.colour  " + depth_branch(sequence()) + " ! m.depth");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(count_files(out) == 5);
    check_same_masks(tool_masks(sequence(), "scalar", "fused"), out, 1, 5);
}

namespace {

/// Frames first..last of the sequence's colour (or, `depth`, depth) stream,
/// as BGR (GRAY16_LE), their own source and streaming thread.
std::string frames_of(int first, int last, bool depth = false)
{
    return "multifilesrc location=" + q(sequence() / (depth ? "depth" : "input") / (depth ? "d%06d.png" : "in%06d.png")) +
           " index=" + std::to_string(first) + " stop-index=" + std::to_string(last) +
           " caps=image/png,framerate=30/1 ! pngdec ! videoconvert ! video/x-raw,format=" +
           (depth ? "GRAY16_LE" : "BGR");
}

/// A branch of the group tests: frames first..last, its masks in `out`, the element named `name`.
struct Branch {
    std::string name;
    int first, last;
    std::string props;  ///< the element's own, beside the group's
};

fs::path branch_out(const std::string& test, const Branch& b, bool grouped)
{
    return scratch() / (test + "_" + b.name + (grouped ? "_grouped" : "_alone"));
}

/// The branch's masks, written into a folder emptied first. Not synchronised
/// and without preroll: only the group's cycle couples the branches' threads.
std::string branch_sink(const std::string& test, const Branch& b, bool grouped)
{
    fs::remove_all(branch_out(test, b, grouped));
    return mask_sink(branch_out(test, b, grouped), 1, "sync=false async=false");
}

std::string segment_branches(const std::string& test, const std::vector<Branch>& branches, const std::string& group)
{
    std::string d;
    for (const Branch& b : branches)
        d += frames_of(b.first, b.last) + " ! rgbdgmmsegment name=" + b.name + " " + b.props + " " + group + " ! " +
             branch_sink(test, b, !group.empty()) + "  ";
    return d;
}

guint group_streams(GstElement* pipeline, const std::string& name)
{
    GstElement* e = gst_bin_get_by_name(GST_BIN(pipeline), name.c_str());
    REQUIRE(e);
    guint n = 0;
    g_object_get(e, "group-streams", &n, nullptr);
    gst_object_unref(e);
    return n;
}

/// Runs each branch without a group (the reference, one pipeline each) and
/// all with `group`; every branch's masks equal; the grouped run's bus log.
BusLog check_group_masks(const std::string& test, const std::vector<Branch>& branches, const std::string& group,
                         const std::function<void(GstElement*)>& finished = {},
                         const std::function<void(GstElement*)>& prepare = {})
{
    for (const Branch& b : branches) {
        const BusLog alone = run_in_process(segment_branches(test, {b}, ""));
        INFO(alone.errors);
        REQUIRE(alone.eos);
    }
    const BusLog grouped = run_in_process(segment_branches(test, branches, group), prepare, finished);
    INFO(grouped.errors);
    REQUIRE(grouped.eos);
    for (const Branch& b : branches) {
        CAPTURE(b.name);
        check_same_masks(branch_out(test, b, false), branch_out(test, b, true), 1, b.last - b.first + 1);
    }
    return grouped;
}

}  // namespace

TEST_CASE("gstreamer: grouped rgbdgmmsegment elements run as one batch, each stream's masks those of an element alone")
{
    // Three sources (different frames of the sequence), each its own streaming thread.
    for (const std::string& backend : backends()) {
        CAPTURE(backend);
        const std::string on = "backend=" + backend;
        const std::vector<Branch> branches = {{"a", 1, 12, on}, {"b", 3, 14, on}, {"c", 5, 16, on}};
        std::vector<guint> streams;
        const BusLog log = check_group_masks("group3_" + backend, branches, "group=g group-size=3",
                                             [&](GstElement* pipeline) {
                                                 for (const Branch& b : branches)
                                                     streams.push_back(group_streams(pipeline, b.name));
                                             });
        CHECK(log.warnings.empty());
        CHECK(streams == std::vector<guint>{3, 3, 3});
        // The branches see different frames: equal masks would not tell one stream's mask from another's.
        CHECK(masks_differ(branch_out("group3_" + backend, branches[0], true),
                           branch_out("group3_" + backend, branches[1], true)));
    }

    // Without a group, or with one member of its own, the element runs one stream.
    const BusLog one = run_in_process(frames_of(1, 4) + " ! rgbdgmmsegment name=x group=solo ! fakesink", {},
                                      [&](GstElement* pipeline) { CHECK(group_streams(pipeline, "x") == 1); });
    CHECK(one.eos);
}

TEST_CASE("gstreamer: a grouped branch that ends first leaves the group; every stream's masks and state file equal")
{
    std::vector<Branch> branches = {{"a", 1, 16, ""}, {"b", 2, 11, ""}, {"c", 3, 9, ""}};
    auto with_state = [&](bool grouped) {
        std::vector<Branch> out = branches;
        for (Branch& b : out) {
            const fs::path state = scratch() / ("ends_" + b.name + (grouped ? "_grouped" : "_alone") + ".state");
            fs::remove(state);
            b.props = "state-file=" + q(state);
        }
        return out;
    };
    // The reference and the grouped run each with state files of their own.
    const std::vector<Branch> alone = with_state(false), grouped = with_state(true);
    const BusLog ref = run_in_process(segment_branches("ends", alone, ""));
    INFO(ref.errors);
    REQUIRE(ref.eos);
    std::vector<guint> streams;
    const BusLog log = run_in_process(segment_branches("ends", grouped, "group=e group-size=3"), {},
                                      [&](GstElement* pipeline) {
                                          for (const Branch& b : grouped) streams.push_back(group_streams(pipeline, b.name));
                                      });
    INFO(log.errors);
    REQUIRE(log.eos);
    CHECK(log.warnings.empty());
    for (const Branch& b : branches) {
        CAPTURE(b.name);
        check_same_masks(branch_out("ends", b, false), branch_out("ends", b, true), 1, b.last - b.first + 1);
        const std::string a = read_text(scratch() / ("ends_" + b.name + "_alone.state"));
        const std::string g = read_text(scratch() / ("ends_" + b.name + "_grouped.state"));
        CHECK(!a.empty());
        CHECK(a == g);
    }
    // The long branch ran its last frames alone in the batch; the others left with 3 and 2 streams.
    CHECK(streams == std::vector<guint>{1, 2, 3});
}

TEST_CASE("gstreamer: a grouped member that stalls or whose properties differ runs alone with a warning, masks equal")
{
    // Two branches of one tee without queues: one streaming thread, so the
    // first branch waits for the second's frame until group-timeout, runs
    // without it, and the second continues on its own model.
    const fs::path out_a = scratch() / "stall_a", out_b = scratch() / "stall_b";
    fs::remove_all(out_a);
    fs::remove_all(out_b);
    // Without queues both sinks must not wait for preroll (async=false), or the tee would stall before any group.
    const BusLog stall = run_in_process(
        colour_branch(sequence()) + " ! tee name=t  t. ! rgbdgmmsegment group=stall group-timeout=100 ! " +
        mask_sink(out_a, 1, "async=false") + "  t. ! rgbdgmmsegment group=stall group-timeout=100 ! " +
        mask_sink(out_b, 1, "async=false"));
    INFO(stall.errors);
    REQUIRE(stall.eos);
    CHECK(stall.warnings.find("left group 'stall': no frame within 100 ms; continues on its own model") !=
          std::string::npos);
    check_same_masks(tool_masks(sequence(), "scalar", "rgb"), out_a);
    check_same_masks(tool_masks(sequence(), "scalar", "rgb"), out_b);

    // A branch that stalls mid-stream (its 6th frame held 400 ms before the
    // element): it leaves with its stream's model of 5 frames and continues on it.
    const std::vector<Branch> slow = {{"a", 1, 12, ""}, {"b", 3, 14, ""}, {"c", 5, 16, ""}};
    std::vector<guint> slow_streams;
    const BusLog late = check_group_masks(
        "slow", slow, "group=slow group-size=3 group-timeout=100",
        [&](GstElement* pipeline) {
            for (const Branch& b : slow) slow_streams.push_back(group_streams(pipeline, b.name));
        },
        [](GstElement* pipeline) {
            GstElement* b = gst_bin_get_by_name(GST_BIN(pipeline), "b");
            REQUIRE(b);
            GstPad* pad = gst_element_get_static_pad(b, "sink");
            REQUIRE(pad);
            static int buffers = 0;
            buffers = 0;
            gst_pad_add_probe(
                pad, GST_PAD_PROBE_TYPE_BUFFER,
                [](GstPad*, GstPadProbeInfo*, gpointer) {
                    if (++buffers == 6) g_usleep(400 * 1000);
                    return GST_PAD_PROBE_OK;
                },
                nullptr, nullptr);
            gst_object_unref(pad);
            gst_object_unref(b);
        });
    CHECK(late.warnings.find("left group 'slow': no frame within 100 ms; continues on its own model") !=
          std::string::npos);
    CHECK(slow_streams == std::vector<guint>{2, 1, 2});

    // One of three with another history: the two that agree keep the batch.
    const std::vector<Branch> branches = {{"a", 1, 12, ""}, {"b", 3, 14, "history=50"}, {"c", 5, 16, ""}};
    std::vector<guint> streams;
    const BusLog differ = check_group_masks("differ", branches, "group=d group-size=3", [&](GstElement* pipeline) {
        for (const Branch& b : branches) streams.push_back(group_streams(pipeline, b.name));
    });
    CHECK(differ.warnings.find("left group 'd': property history = 50; the group's is 500; continues on its own model") !=
          std::string::npos);
    CHECK(streams == std::vector<guint>{2, 1, 2});
}

TEST_CASE("gstreamer: group members whose fixed settings differ, or a calibration with a group, are errors")
{
    const std::string a = frames_of(1, 4), b = frames_of(2, 5);
    check_refused(a + " ! rgbdgmmsegment group=m ! fakesink  " + b + " ! rgbdgmmsegment group=m mixtures=3 ! fakesink",
                  "differs from the group's");
    const BusLog mixtures = run_in_process(a + " ! rgbdgmmsegment group=m ! fakesink  " + b +
                                           " ! rgbdgmmsegment group=m mixtures=3 ! fakesink");
    INFO(mixtures.errors);
    CHECK((mixtures.errors.find("property mixtures = 3 differs from the group's 5") != std::string::npos ||
           mixtures.errors.find("property mixtures = 5 differs from the group's 3") != std::string::npos));
    check_refused(a + " ! rgbdgmmsegment group=m backend=scalar ! fakesink  " + b +
                      " ! rgbdgmmsegment group=m group-size=2 ! fakesink",
                  "property group-size = ");
    // One group name for both element types.
    check_refused(a + " ! rgbdgmmsegment group=k ! fakesink  rgbdgmmrgbd name=m group=k ! fakesink  " + b +
                      " ! m.colour  " + frames_of(2, 5, true) + " ! m.depth",
                  "needs a group name of its own");
    check_refused(a + " ! rgbdgmmsegment group=t group-timeout=0 ! fakesink", "group-timeout = 0; expected 1 to");
    auto sized = [](int w, int h) {
        return "videotestsrc num-buffers=5 pattern=ball ! video/x-raw,format=BGR,width=" + std::to_string(w) +
               ",height=" + std::to_string(h) + ",framerate=30/1 ! rgbdgmmsegment group=z group-size=2 ! fakesink  ";
    };
    const BusLog sizes = run_in_process(sized(64, 48) + sized(40, 30));
    INFO(sizes.errors);
    CHECK(!sizes.eos);
    CHECK((sizes.errors.find("group 'z': frames of 40x30; the group's are 64x48") != std::string::npos ||
           sizes.errors.find("group 'z': frames of 64x48; the group's are 40x30") != std::string::npos));
    const fs::path calib = write_unregistered_sequence("seq_group_calibration") / "calibration.yml";
    check_refused("rgbdgmmrgbd name=m group=c calibration=" + q(calib) + " ! fakesink  " + a + " ! m.colour  " +
                      frames_of(1, 4, true) + " ! m.depth",
                  "with group 'c': a group's batch takes depth on the colour grid");
}

TEST_CASE("gstreamer: grouped rgbdgmmrgbd elements run as one batch, each stream's fused masks those of an element alone")
{
    const std::vector<Branch> branches = {{"a", 1, 12, ""}, {"b", 3, 14, ""}, {"c", 5, 16, ""}};
    auto pipeline = [&](const std::string& group) {
        std::string d;
        for (const Branch& b : branches) {
            d += "rgbdgmmrgbd name=" + b.name + " " + group + " ! " +
                 branch_sink("rgbdgroup", b, !group.empty()) + "  " + frames_of(b.first, b.last) + " ! " +
                 b.name + ".colour  " + frames_of(b.first, b.last, true) + " ! " + b.name + ".depth  ";
        }
        return d;
    };
    const BusLog alone = run_in_process(pipeline(""));
    INFO(alone.errors);
    REQUIRE(alone.eos);
    std::vector<guint> streams;
    const BusLog grouped = run_in_process(pipeline("group=r group-size=3"), {}, [&](GstElement* p) {
        for (const Branch& b : branches) streams.push_back(group_streams(p, b.name));
    });
    INFO(grouped.errors);
    REQUIRE(grouped.eos);
    CHECK(grouped.warnings.empty());
    CHECK(streams == std::vector<guint>{3, 3, 3});
    for (const Branch& b : branches) {
        CAPTURE(b.name);
        check_same_masks(branch_out("rgbdgroup", b, false), branch_out("rgbdgroup", b, true), 1, b.last - b.first + 1);
    }
}

TEST_CASE("gstreamer: a member that joins after the group's first frame, or whose state file's clock differs, runs alone")
{
    // A state file of 8 frames, and a copy for each run (each run writes its own at end of stream).
    const fs::path trained = scratch() / "clock8.state";
    fs::remove(trained);
    const BusLog train = run_in_process(frames_of(1, 8) + " ! rgbdgmmsegment state-file=" + q(trained) + " ! fakesink");
    REQUIRE(train.eos);
    auto branches = [&](const std::string& run) {
        const fs::path copy = scratch() / ("clock8_" + run + ".state");
        fs::copy_file(trained, copy, fs::copy_options::overwrite_existing);
        return std::vector<Branch>{{"a", 9, 16, "state-file=" + q(copy)}, {"b", 1, 8, ""}};
    };
    const BusLog ref = run_in_process(segment_branches("clock", branches("alone"), ""));
    REQUIRE(ref.eos);
    const std::vector<Branch> grouped = branches("grouped");
    std::vector<guint> streams;
    const BusLog log = run_in_process(segment_branches("clock", grouped, "group=clock group-size=2"), {},
                                      [&](GstElement* pipeline) {
                                          for (const Branch& b : grouped) streams.push_back(group_streams(pipeline, b.name));
                                      });
    INFO(log.errors);
    REQUIRE(log.eos);
    // Whichever sends the first frame sets the group's clock; the other runs alone.
    INFO(log.warnings);
    CHECK((log.warnings.find("its state-file model has seen 8 frames, the group's 0") != std::string::npos ||
           log.warnings.find("its state-file model has seen 0 frames, the group's 8") != std::string::npos));
    CHECK(streams == std::vector<guint>{1, 1});
    for (const Branch& b : grouped) {
        CAPTURE(b.name);
        check_same_masks(branch_out("clock", b, false), branch_out("clock", b, true), 1, 8);
    }

    // A second pipeline joins the group while the first one's frames run (each frame held 40 ms).
    const Branch first{"a", 1, 16, ""}, second{"b", 3, 14, ""};
    for (const Branch& b : {first, second}) REQUIRE(run_in_process(segment_branches("join", {b}, "")).eos);
    BusLog first_log;
    std::thread running([&] {
        first_log = run_in_process(segment_branches("join", {first}, "group=join"), [](GstElement* pipeline) {
            GstElement* a = gst_bin_get_by_name(GST_BIN(pipeline), "a");
            GstPad* pad = a ? gst_element_get_static_pad(a, "sink") : nullptr;
            if (pad)
                gst_pad_add_probe(
                    pad, GST_PAD_PROBE_TYPE_BUFFER,
                    [](GstPad*, GstPadProbeInfo*, gpointer) {
                        g_usleep(40 * 1000);
                        return GST_PAD_PROBE_OK;
                    },
                    nullptr, nullptr);
            if (pad) gst_object_unref(pad);
            if (a) gst_object_unref(a);
        });
    });
    g_usleep(300 * 1000);
    const BusLog second_log = run_in_process(segment_branches("join", {second}, "group=join"));
    running.join();
    INFO(first_log.errors, second_log.errors);
    REQUIRE(first_log.eos);
    REQUIRE(second_log.eos);
    CHECK(second_log.warnings.find("runs alone, not in group 'join': it joined after the group's first frame") !=
          std::string::npos);
    check_same_masks(branch_out("join", first, false), branch_out("join", first, true), 1, 16);
    check_same_masks(branch_out("join", second, false), branch_out("join", second, true), 1, 12);
}
