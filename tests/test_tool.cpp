// End-to-end tests of the rgbdgmm command-line tool: the built program is run
// through std::system on tiny generated scenes (demo; segment and evaluate on
// an SBM folder written by io::write_scene), and on its error paths.
#include <doctest/doctest.h>

#include <rgbdgmm/io/io.hpp>
#include <rgbdgmm/io/synth.hpp>
#include <rgbdgmm/opencv/calibration.hpp>
#include <rgbdgmm/state.hpp>
#include <rgbdgmm/synth/scene.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef RGBDGMM_TOOL
#error "RGBDGMM_TOOL must name the built rgbdgmm program"
#endif

#include "skip.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch() { return xcheck::scratch_dir("rgbdgmm_test_tool_"); }

using xcheck::read_text;

struct Run {
    int status = -1;
    std::string out, err;
};

/// Runs the tool with `args` (already shell-quoted where needed), after the
/// shell's NAME=value assignments in `env`, if any.
Run tool(const std::string& args, const std::string& env = "")
{
    static int counter = 0;
    const fs::path out = scratch() / ("stdout" + std::to_string(counter) + ".txt");
    const fs::path err = scratch() / ("stderr" + std::to_string(counter) + ".txt");
    ++counter;
    const std::string cmd = env + " '" + RGBDGMM_TOOL + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
    const int raw = std::system(cmd.c_str());
    Run r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
}

int lines(const std::string& s)
{
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

/// A JSON file as cv::FileStorage reads it (it parses JSON by content).
cv::FileStorage json(const fs::path& p)
{
    cv::FileStorage fs(p.string(), cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
    REQUIRE_MESSAGE(fs.isOpened(), p.string());
    return fs;
}

/// A 64x48 SBM folder, 24 frames, depth registered to colour (written once).
fs::path sbm_scene()
{
    static const fs::path dir = [] {
        rgbdgmm::synth::SceneConfig cfg;
        cfg.preset = "ordinary";
        cfg.width = 64;
        cfg.height = 48;
        cfg.frames = 24;
        cfg.registered = true;
        const fs::path d = scratch() / "sbm";
        rgbdgmm::io::write_scene(rgbdgmm::synth::Scene(cfg), d);
        return d;
    }();
    return dir;
}

/// Whether the tool was built with `backend` (it answers "not built" otherwise).
bool tool_has_backend(const std::string& backend)
{
    const Run r = tool("segment --quiet --frames 1 --no-write --backend " + backend + " --input '" + sbm_scene().string() +
                       "' --out '" + (scratch() / ("has_" + backend)).string() + "'");
    return r.err.find("not built into this tool") == std::string::npos;
}

/// A copy of sbm_scene() in scratch()/name, to be damaged by a test.
fs::path sbm_copy(const std::string& name)
{
    const fs::path d = scratch() / name;
    fs::remove_all(d);
    fs::copy(sbm_scene(), d, fs::copy_options::recursive);
    return d;
}

/// The input's depth/d%06d.png or input/in%06d.png file of frame n.
fs::path frame_file(const fs::path& seq, const char* folder, const char* prefix, int n)
{
    char name[32];
    std::snprintf(name, sizeof name, "%s%06d.png", prefix, n);
    return seq / folder / name;
}

}  // namespace

TEST_CASE("tool: demo on a tiny size writes tables, plots and mosaics, backends agree")
{
    const fs::path out = scratch() / "demo";
    const Run r = tool("demo --width 64 --height 48 --frames 12 --scenes ordinary,shadows --mosaics 1 --quiet --out '" +
                       out.string() + "'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("Pictures: " + out.string()) != std::string::npos);
    CHECK(r.out.find("| ordinary") != std::string::npos);
    CHECK(r.out.find("| scalar") != std::string::npos);
    for (const char* scene : {"ordinary", "shadows"}) {
        CHECK(fs::is_regular_file(out / scene / "f1.png"));
        CHECK(!cv::imread((out / scene / "f1.png").string()).empty());
        int mosaics = 0;
        for (const auto& e : fs::directory_iterator(out / scene))
            mosaics += e.path().filename().string().rfind("mosaic", 0) == 0 && e.path().extension() == ".png";
        CHECK(mosaics == 1);
        for (const char* m : {"rgb", "depth", "fused", "augmented"}) {
            CHECK(fs::is_regular_file(out / scene / m / "metrics.json"));
            CHECK(fs::is_regular_file(out / scene / m / "metrics.csv"));
        }
    }
    CHECK(fs::is_regular_file(out / "results.md"));
    const std::string results = read_text(out / "results.json");
    CHECK(results.find("\"schema\": \"rgbdgmm.demo/1\"") != std::string::npos);
    CHECK(results.find("\"backends_agree\": true") != std::string::npos);
    CHECK(results.find("\"scalar\": {\"rgb\": ") != std::string::npos);
}

TEST_CASE("tool: segment an SBM folder, then evaluate its masks")
{
    const fs::path in = sbm_scene();
    const fs::path out = scratch() / "seg";
    const fs::path state = scratch() / "state.bin";
    const Run r = tool("segment --input '" + in.string() + "' --out '" + out.string() + "' --mixtures 3 --mosaics 10 --dump-state '" +
                       state.string() + "'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("frames/s") != std::string::npos);
    CHECK(r.out.find("[") == std::string::npos);  // no progress bar without a terminal

    // bin%06d.png with the input's numbers (the generator's indices 0..23), 0/255 only.
    for (int n = 0; n < 24; ++n) {
        char name[32];
        std::snprintf(name, sizeof name, "bin%06d.png", n);
        const cv::Mat m = cv::imread((out / name).string(), cv::IMREAD_UNCHANGED);
        REQUIRE_MESSAGE(!m.empty(), name);
        CHECK(m.type() == CV_8UC1);
        CHECK(m.size() == cv::Size(64, 48));
        CHECK(cv::countNonZero((m != 0) & (m != 255)) == 0);
    }
    CHECK(!fs::exists(out / "bin000024.png"));
    CHECK(fs::is_regular_file(out / "mosaics" / "mosaic000000.png"));
    CHECK(fs::is_regular_file(out / "mosaics" / "mosaic000010.png"));
    CHECK(fs::is_regular_file(out / "f1.png"));

    cv::FileStorage t = json(out / "timing.json");
    CHECK(static_cast<std::string>(t["backend"]) == "scalar");
    CHECK(static_cast<std::string>(t["modality"]) == "fused");
    CHECK(static_cast<int>(t["mixtures"]) == 3);
    CHECK(static_cast<int>(t["width"]) == 64);
    CHECK(static_cast<int>(t["height"]) == 48);
    CHECK(static_cast<int>(t["frames"]) == 24);
    CHECK(static_cast<double>(t["seconds"]) > 0.0);
    CHECK(static_cast<double>(t["fps"]) > 0.0);

    const std::string metrics = read_text(out / "metrics.json");
    CHECK(metrics.find("\"schema\": \"rgbdgmm.metrics/1\"") != std::string::npos);
    CHECK(read_text(out / "metrics.csv").rfind("frame,tp,fp,tn,fn", 0) == 0);

    const rgbdgmm::State s = rgbdgmm::load_state(state.string());
    CHECK(s.frames_seen == 24);
    CHECK(s.colour.modes == 3);

    // evaluate scores the same masks to the same metrics.
    const fs::path ev = scratch() / "eval";
    const Run e = tool("evaluate --input '" + in.string() + "' --masks '" + out.string() + "' --out '" + ev.string() + "'");
    INFO(e.err);
    REQUIRE(e.status == 0);
    CHECK(read_text(ev / "metrics.json") == metrics);
    CHECK(read_text(ev / "metrics.csv") == read_text(out / "metrics.csv"));
}

TEST_CASE("tool: segment --no-write times in memory and writes no masks; other backends give the same masks")
{
    const fs::path in = sbm_scene();
    const fs::path out = scratch() / "nowrite";
    const Run r = tool("segment --input '" + in.string() + "' --out '" + out.string() +
                       "' --modality rgb --frames 7 --no-write --quiet");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.empty());
    CHECK(!fs::exists(out / "bin000000.png"));
    cv::FileStorage t = json(out / "timing.json");
    CHECK(static_cast<int>(t["frames"]) == 7);
    CHECK(static_cast<std::string>(t["modality"]) == "rgb");

    const fs::path a = scratch() / "scalar_depth", b = scratch() / "threaded_depth";
    REQUIRE(tool("segment --quiet --modality augmented --input '" + in.string() + "' --out '" + a.string() + "'").status == 0);
    const Run th = tool("segment --quiet --modality augmented --backend threaded --input '" + in.string() + "' --out '" +
                        b.string() + "'");
    // Only the tool's own "not built" answer excuses a failure: a built
    // backend that fails is an error.
    if (th.status == 2 && th.err.find("not built into this tool") != std::string::npos) {
        rgbdgmm_test::skip("threaded backend not built into the tool: " + th.err);
        return;
    }
    INFO(th.err);
    REQUIRE(th.status == 0);
    for (int n = 0; n < 24; ++n) {
        char name[32];
        std::snprintf(name, sizeof name, "bin%06d.png", n);
        CHECK(read_text(a / name) == read_text(b / name));
    }
}

TEST_CASE("tool: errors give one line on stderr and a non-zero status")
{
    const fs::path in = sbm_scene();
    const std::string seg = "segment --input '" + in.string() + "' --out '" + (scratch() / "err").string() + "' ";
    auto check_error = [](const Run& r, const std::string& words) {
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.rfind("rgbdgmm: ", 0) == 0);
        CHECK(r.err.find(words) != std::string::npos);
    };
    check_error(tool("frobnicate"), "unknown command");
    check_error(tool(seg + "--bogus 1"), "unknown option --bogus");
    check_error(tool("demo --width"), "needs a value");
    check_error(tool("segment --out x"), "--input is required");
    check_error(tool("segment --input '" + (scratch() / "nothing").string() + "' --out x"), "no such file");
    check_error(tool(seg + "--mixtures 4"), "--mixtures 4");
    check_error(tool(seg + "--mixtures five"), "--mixtures 'five'");
    check_error(tool(seg + "--modality thermal"), "--modality 'thermal'");
    check_error(tool(seg + "--backend cuda"), "--backend 'cuda'");
    check_error(tool(seg + "--fusion vote"), "--fusion 'vote'");
    check_error(tool(seg + "--params '" + (scratch() / "missing.yml").string() + "'"), "no such file");
    check_error(tool("demo --scenes nowhere"), "unknown scene 'nowhere'");

    const fs::path garbage = scratch() / "garbage.yml";
    std::ofstream(garbage) << "%YAML:1.0\n---\ncolour: [1, 2\n";
    check_error(tool(seg + "--params '" + garbage.string() + "'"), "--params");
    const fs::path unknown = scratch() / "unknown.yml";
    std::ofstream(unknown) << "%YAML:1.0\n---\ncolour:\n   varThreshhold: 12\n";
    check_error(tool(seg + "--params '" + unknown.string() + "'"), "colour.varThreshhold");
    const fs::path bad_value = scratch() / "bad_value.yml";
    std::ofstream(bad_value) << "%YAML:1.0\n---\ndepth:\n   varMin: -1\n";
    check_error(tool(seg + "--params '" + bad_value.string() + "'"), "depth.varMin");

    const fs::path kinect = scratch() / "kinect.yml";
    rgbdgmm::write_calibration(kinect.string(), rgbdgmm::kinect_v1_calibration());
    check_error(tool(seg + "--calibration '" + kinect.string() + "'"),
                "colour camera calibrated for 640x480 but the input's colour frames are 64x48");
    const fs::path broken = scratch() / "broken.yml";
    std::ofstream(broken) << "%YAML:1.0\n---\nnothing: 1\n";
    check_error(tool(seg + "--calibration '" + broken.string() + "'"), "--calibration");
    CHECK(!fs::exists(scratch() / "err" / "timing.json"));
}

TEST_CASE("tool: --spatial and --spatial-keep, and their params keys; the fused default is 5x5, keep 1, rgb's off")
{
    const fs::path in = sbm_scene();
    auto masks = [&](const std::string& name, const std::string& options) {
        const fs::path out = scratch() / ("spatial_" + name);
        const Run r = tool("segment --quiet --input '" + in.string() + "' --out '" + out.string() + "' " + options);
        INFO(r.err);
        REQUIRE(r.status == 0);
        std::string all;
        for (int n = 0; n < 24; ++n) {
            char file[32];
            std::snprintf(file, sizeof file, "bin%06d.png", n);
            all += read_text(out / file);
        }
        return all;
    };
    const fs::path keys = scratch() / "spatial.yml";
    std::ofstream(keys) << "%YAML:1.0\n---\nspatialWindow: 7\nspatialKeep: 4\n";
    CHECK(masks("default", "") == masks("explicit", "--spatial 5 --spatial-keep 1"));
    CHECK(masks("default", "") != masks("off", "--spatial 1"));
    CHECK(masks("keys", "--params '" + keys.string() + "'") == masks("flags", "--spatial 7 --spatial-keep 4"));
    CHECK(masks("keys", "--params '" + keys.string() + "'") != masks("default", ""));
    CHECK(masks("rgb", "--modality rgb") == masks("rgb_off", "--modality rgb --spatial 1"));
    CHECK(masks("rgb", "--modality rgb") != masks("rgb_on", "--modality rgb --spatial 5"));
    // timing.json records the stage as run.
    auto timing = [&](const std::string& name) {
        cv::FileStorage t = json(scratch() / ("spatial_" + name) / "timing.json");
        return std::make_pair(static_cast<int>(t["spatial_window"]), static_cast<int>(t["spatial_keep"]));
    };
    CHECK(timing("default") == std::make_pair(5, 1));
    CHECK(timing("keys") == std::make_pair(7, 4));
    CHECK(timing("rgb").first == 1);
    CHECK(timing("rgb_on") == std::make_pair(5, 4));

    const std::string seg = "segment --input '" + in.string() + "' --out '" + (scratch() / "err").string() + "' ";
    for (const std::string bad : {"--spatial 4", "--spatial 17", "--spatial-keep 0", "--spatial-keep 8"}) {
        const Run r = tool(seg + bad);
        INFO(bad << ": " << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find(bad.substr(0, bad.find(' '))) != std::string::npos);
    }
    const fs::path even = scratch() / "even.yml";
    std::ofstream(even) << "%YAML:1.0\n---\nspatialWindow: 6\n";
    const Run r = tool(seg + "--params '" + even.string() + "'");
    CHECK(r.status == 2);
    CHECK(r.err.find("spatialWindow") != std::string::npos);
}

TEST_CASE("tool: a good params file and an identity calibration are accepted")
{
    const fs::path in = sbm_scene();
    const fs::path params = scratch() / "params.yml";
    std::ofstream(params) << "%YAML:1.0\n---\nlearningRate: -1\ncolour:\n   varThreshold: 20\n   detectShadows: 0\n"
                             "depth:\n   history: 300\n";
    const fs::path calib = scratch() / "identity.yml";
    rgbdgmm::write_calibration(calib.string(), rgbdgmm::identity_calibration(64, 48));
    const fs::path out = scratch() / "good";
    const Run r = tool("segment --quiet --frames 3 --input '" + in.string() + "' --out '" + out.string() + "' --params '" +
                       params.string() + "' --calibration '" + calib.string() + "'");
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(fs::is_regular_file(out / "timing.json"));
    const Run p = tool("params --check '" + params.string() + "'");
    CHECK(p.status == 0);
    CHECK(p.out.find("varThreshold: 20") != std::string::npos);
}

TEST_CASE("tool: calibration --kinect-v1 writes the built-in calibration, which reads back the same")
{
    const std::string expected = rgbdgmm::calibration_yaml(rgbdgmm::kinect_v1_calibration());
    const Run printed = tool("calibration --kinect-v1");
    CHECK(printed.status == 0);
    CHECK(printed.out == expected);
    const fs::path file = scratch() / "kinect_v1.yml";
    fs::remove(file);
    CHECK(tool("calibration --kinect-v1 '" + file.string() + "'").status == 0);
    CHECK(rgbdgmm::calibration_yaml(rgbdgmm::read_calibration(file.string())) == expected);
    const Run checked = tool("calibration --check '" + file.string() + "'");
    CHECK(checked.status == 0);
    CHECK(checked.out == expected);
    for (const char* bad : {"calibration", "calibration --kinect-v2", "calibration --check"}) {
        const Run r = tool(bad);
        INFO(bad << ": " << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find("expected 'calibration --kinect-v1 [FILE]'") != std::string::npos);
    }
    const Run missing = tool("calibration --check '" + (scratch() / "missing.yml").string() + "'");
    CHECK(missing.status != 0);
    CHECK(missing.err.find("missing.yml") != std::string::npos);
}

TEST_CASE("tool: depth from its own camera is registered with --calibration")
{
    rgbdgmm::synth::SceneConfig cfg;
    cfg.preset = "ordinary";
    cfg.width = 64;
    cfg.height = 48;
    cfg.frames = 12;
    cfg.registered = false;
    const rgbdgmm::synth::Scene scene(cfg);
    const fs::path in = scratch() / "sbm_unregistered";
    rgbdgmm::io::write_scene(scene, in);
    const fs::path calib = scratch() / "scene_calibration.yml";
    rgbdgmm::write_calibration(calib.string(), scene.calibration());
    REQUIRE(!scene.calibration().is_identity());
    for (const char* modality : {"fused", "augmented"}) {
        const fs::path out = scratch() / (std::string("registered_") + modality);
        const Run r = tool("segment --quiet --modality " + std::string(modality) + " --input '" + in.string() +
                           "' --out '" + out.string() + "' --calibration '" + calib.string() + "'");
        INFO(r.err);
        CHECK(r.status == 0);
        CHECK(fs::is_regular_file(out / "bin000011.png"));
        CHECK(fs::is_regular_file(out / "metrics.json"));
    }
}

TEST_CASE("tool: a colour-only video is segmented as rgb, numbered from 0; depth modalities are refused")
{
    const fs::path video = scratch() / "tiny.avi";
    {
        cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(32, 24), true);
        REQUIRE(w.isOpened());
        for (int i = 0; i < 6; ++i) {
            cv::Mat f(24, 32, CV_8UC3, cv::Scalar(90, 120, 140));
            cv::rectangle(f, cv::Rect(i * 4, 6, 8, 10), cv::Scalar(20, 200, 40), cv::FILLED);
            w.write(f);
        }
    }
    const fs::path out = scratch() / "video";
    const Run r = tool("segment --quiet --input '" + video.string() + "' --out '" + out.string() + "'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(fs::is_regular_file(out / "bin000000.png"));
    CHECK(fs::is_regular_file(out / "bin000005.png"));
    CHECK(!fs::exists(out / "metrics.json"));  // no ground truth
    cv::FileStorage t = json(out / "timing.json");
    CHECK(static_cast<std::string>(t["modality"]) == "rgb");
    CHECK(static_cast<int>(t["frames"]) == 6);

    const Run d = tool("segment --quiet --modality depth --input '" + video.string() + "' --out '" + out.string() + "'");
    CHECK(d.status == 2);
    CHECK(d.err.find("needs depth") != std::string::npos);
}

TEST_CASE("tool: demo with a built backend that cannot start fails and says so")
{
    if (!tool_has_backend("opencl")) {
        rgbdgmm_test::skip("the tool has no OpenCL backend: nothing to make fail");
        return;
    }
    const fs::path out = scratch() / "demo_no_device";
    const Run r = tool("demo --width 32 --height 24 --frames 4 --scenes ordinary --mosaics 0 --quiet --out '" +
                       out.string() + "'", "RGBDGMM_OPENCL_DEVICE=nosuch");
    CHECK(r.status == 1);
    CHECK(r.err.find("backend opencl is built in but cannot start") != std::string::npos);
    CHECK(r.err.find("nosuch") != std::string::npos);
    const std::string results = read_text(out / "results.json");
    CHECK(results.find("\"backends_agree\": false") != std::string::npos);
    CHECK(results.find("\"failed_backends\": [\"opencl") != std::string::npos);
}

TEST_CASE("tool: --dump-state is checked before the first frame")
{
    const fs::path in = sbm_scene();
    const fs::path out = scratch() / "dump_checked";
    auto refused = [&](const fs::path& state, const std::string& words) {
        fs::remove_all(out);
        const Run r = tool("segment --quiet --input '" + in.string() + "' --out '" + out.string() + "' --dump-state '" +
                           state.string() + "'");
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find(words) != std::string::npos);
        CHECK(!fs::exists(out / "bin000000.png"));  // refused before any work
        CHECK(!fs::exists(out / "timing.json"));
    };
    refused(scratch(), "is a folder");
    refused(scratch() / "no_such_folder" / "state.bin", "does not exist");
    for (const auto& e : fs::directory_iterator(scratch()))
        CHECK_MESSAGE(e.path().filename().string().find(".probe") == std::string::npos, e.path());
}

TEST_CASE("tool: a --dump-state that fails to write loses neither timing nor metrics, and leaves no partial file")
{
    const fs::path full("/dev/full");
    if (!fs::exists(full)) {
        rgbdgmm_test::skip("no /dev/full here: cannot simulate a full disk");
        return;
    }
    // save_state writes <state>.partial and renames it: a link from there to
    // /dev/full makes every write fail as on a full disk.
    const fs::path state = scratch() / "full_disk_state.bin";
    const fs::path partial = scratch() / "full_disk_state.bin.partial";
    fs::remove(partial);
    fs::create_symlink(full, partial);
    const fs::path out = scratch() / "full_disk";
    const Run r = tool("segment --quiet --input '" + sbm_scene().string() + "' --out '" + out.string() + "' --dump-state '" +
                       state.string() + "'");
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK(r.err.find("state file " + state.string()) != std::string::npos);
    CHECK(r.err.find("timing.json are written") != std::string::npos);
    CHECK(fs::is_regular_file(out / "timing.json"));
    CHECK(fs::is_regular_file(out / "metrics.json"));
    CHECK(!fs::exists(fs::symlink_status(partial)));
    CHECK(!fs::exists(state));
}

TEST_CASE("tool: bad input part-way through is exit 2 like bad input at the start")
{
    const std::string rest = "' --quiet --out '" + (scratch() / "bad_late").string() + "'";
    auto bad = [&](const fs::path& in, const std::string& words, const std::string& extra = "") {
        const Run r = tool("segment " + extra + " --input '" + in.string() + rest);
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(words) != std::string::npos);
    };
    const fs::path corrupt = sbm_copy("corrupt_colour");
    std::ofstream(frame_file(corrupt, "input", "in", 10), std::ios::binary | std::ios::trunc) << "not a png";
    bad(corrupt, frame_file(corrupt, "input", "in", 10).string());
    bad(corrupt, "cannot decode", "--no-write");

    const fs::path small = sbm_copy("small_depth");
    cv::imwrite(frame_file(small, "depth", "d", 10).string(), cv::Mat(24, 32, CV_16UC1, cv::Scalar(1500)));
    bad(small, "32x24");

    // 8-bit depth among 16-bit files would be scaled by an assumed unit: refused.
    const fs::path mixed = sbm_copy("mixed_depth");
    cv::imwrite(frame_file(mixed, "depth", "d", 10).string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(100)));
    bad(mixed, "one format");

    // evaluate: a mask that cannot be read.
    const fs::path masks = scratch() / "bad_masks";
    REQUIRE(tool("segment --quiet --input '" + sbm_scene().string() + "' --out '" + masks.string() + "'").status == 0);
    std::ofstream(masks / "bin000012.png", std::ios::binary | std::ios::trunc) << "not a png";
    const Run e = tool("evaluate --quiet --input '" + sbm_scene().string() + "' --masks '" + masks.string() + "'");
    INFO(e.err);
    CHECK(e.status == 2);
    CHECK(e.err.find("bin000012.png") != std::string::npos);
}

TEST_CASE("tool: --fusion with a modality that fuses nothing is refused")
{
    const std::string seg = "segment --quiet --input '" + sbm_scene().string() + "' --out '" +
                            (scratch() / "fusion_unused").string() + "' --fusion list1 ";
    for (const char* modality : {"rgb", "depth", "augmented"}) {
        const Run r = tool(seg + "--modality " + modality);
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find("--fusion applies to --modality fused only") != std::string::npos);
    }
    CHECK(tool(seg + "--modality fused --frames 2").status == 0);
}
