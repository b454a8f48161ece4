// Tests of rgbdgmm/io: every reader on small fixture folders written here,
// auto-detection, a tiny video, every error path, the SBM-RGBD writer read back
// through the SBM reader, and the bin%06d.png mask writer.
#include <doctest/doctest.h>

#include <rgbdgmm/io/io.hpp>

#include "skip.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace rgbdgmm;

namespace {

/// A fresh folder under the system's temp folder, removed at the end.
struct TempDir {
    fs::path path;
    TempDir()
    {
        std::random_device rd;
        const auto t = std::chrono::steady_clock::now().time_since_epoch().count();
        path = fs::temp_directory_path() /
               ("rgbdgmm_test_io_" + std::to_string(static_cast<unsigned long long>(t)) + "_" + std::to_string(rd()));
        fs::create_directories(path);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
};

std::string name(const char* prefix, int n, const char* ext)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%06d%s", prefix, n, ext);
    return buf;
}

cv::Mat colour_frame(int w, int h, int seed)
{
    cv::Mat m(h, w, CV_8UC3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>((x * 7 + seed * 31) & 255),
                                              static_cast<std::uint8_t>((y * 13 + seed) & 255),
                                              static_cast<std::uint8_t>((x + y + seed * 5) & 255));
    return m;
}

cv::Mat depth_frame(int w, int h, int seed)
{
    cv::Mat m(h, w, CV_16UC1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<std::uint16_t>(y, x) =
                static_cast<std::uint16_t>((x + y) % 5 == 0 ? 0 : 500 + x * 37 + y * 101 + seed * 1000);
    return m;
}

cv::Mat gt_frame(int w, int h, int seed)
{
    cv::Mat m(h, w, CV_8UC1, cv::Scalar(0));
    const std::uint8_t labels[5] = {0, 50, 85, 170, 255};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) m.at<std::uint8_t>(y, x) = labels[(x + 2 * y + seed) % 5];
    return m;
}

bool same(const cv::Mat& a, const cv::Mat& b)
{
    return a.size() == b.size() && a.type() == b.type() && (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0.0);
}

void write_text(const fs::path& p, const std::string& text)
{
    std::ofstream f(p, std::ios::binary);
    f << text;
}

/// Writes an SBM-RGBD fixture: frames first..first+count-1, 16-bit depth,
/// ground truth for the frames listed in `gt_frames`, and an ROI.
void make_sbm(const fs::path& root, int first, int count, const std::vector<int>& gt_frames, int w = 8, int h = 6)
{
    fs::create_directories(root / "input");
    fs::create_directories(root / "depth");
    fs::create_directories(root / "groundtruth");
    for (int n = first; n < first + count; ++n) {
        cv::imwrite((root / "input" / name("in", n, ".png")).string(), colour_frame(w, h, n));
        cv::imwrite((root / "depth" / name("d", n, ".png")).string(), depth_frame(w, h, n));
    }
    for (int n : gt_frames) cv::imwrite((root / "groundtruth" / name("gt", n, ".png")).string(), gt_frame(w, h, n));
    cv::Mat roi(h, w, CV_8UC1, cv::Scalar(255));
    roi.at<std::uint8_t>(0, 0) = 0;
    cv::imwrite((root / "ROI.bmp").string(), roi);
}

void make_cdnet(const fs::path& root, int count, const std::string& troi, int w = 16, int h = 8)
{
    fs::create_directories(root / "input");
    fs::create_directories(root / "groundtruth");
    for (int n = 1; n <= count; ++n) {
        cv::imwrite((root / "input" / name("in", n, ".jpg")).string(), colour_frame(w, h, n));
        cv::imwrite((root / "groundtruth" / name("gt", n, ".png")).string(), gt_frame(w, h, n));
    }
    cv::Mat roi(h, w, CV_8UC1, cv::Scalar(0));
    roi(cv::Rect(0, 0, w / 2, h)) = 255;
    cv::imwrite((root / "ROI.bmp").string(), roi);
    write_text(root / "temporalROI.txt", troi);
}

/// Runs `f`, which must throw std::runtime_error whose message holds each of `parts`.
void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts)
{
    bool threw = false;
    try {
        f();
    } catch (const std::runtime_error& e) {
        threw = true;
        const std::string what = e.what();
        for (const std::string& p : parts) {
            INFO("message: ", what);
            INFO("expected to contain: ", p);
            CHECK(what.find(p) != std::string::npos);
        }
    }
    CHECK_MESSAGE(threw, "no std::runtime_error thrown");
}

}  // namespace

TEST_CASE("SBM reader: 16-bit depth, ground truth on some frames, ROI, numbering from 0")
{
    TempDir t;
    const fs::path root = t.path / "seq";
    make_sbm(root, 0, 4, {1, 3});
    auto s = io::open_sbm(root);
    CHECK(s->kind() == "sbm");
    CHECK(s->frame_count() == 4);
    CHECK(s->frame_number(0) == 0);
    CHECK(s->frame_number(3) == 3);
    CHECK(s->has_depth());
    CHECK(s->size() == cv::Size(8, 6));
    CHECK(s->depth_size() == cv::Size(8, 6));
    CHECK_FALSE(s->has_ground_truth(0));
    CHECK(s->has_ground_truth(1));
    CHECK_FALSE(s->has_ground_truth(2));
    CHECK(s->has_ground_truth(3));
    CHECK(s->ground_truth_count() == 2);
    CHECK_FALSE(s->temporal_roi().has_value());
    REQUIRE_FALSE(s->roi().empty());
    CHECK(s->roi().type() == CV_8UC1);
    CHECK(s->roi().at<std::uint8_t>(0, 0) == 0);
    CHECK(s->roi().at<std::uint8_t>(1, 1) == 255);
    for (int i = 0; i < 4; ++i) {
        const io::FrameData f = s->read(i);
        CHECK(f.index == i);
        CHECK(f.number == i);
        CHECK(same(f.colour, colour_frame(8, 6, i)));
        CHECK(same(f.depth, depth_frame(8, 6, i)));
        CHECK(f.ground_truth.empty() == !s->has_ground_truth(i));
        if (!f.ground_truth.empty()) CHECK(same(f.ground_truth, gt_frame(8, 6, i)));
    }
    CHECK_THROWS_AS(s->read(4), std::out_of_range);
    CHECK_THROWS_AS(s->read(-1), std::out_of_range);
}

TEST_CASE("SBM reader: numbering from 1 kept; index_of maps numbers back")
{
    TempDir t;
    make_sbm(t.path, 1, 3, {2});
    auto s = io::open_sequence(t.path);
    CHECK(s->kind() == "sbm");
    CHECK(s->frame_numbers() == std::vector<int>{1, 2, 3});
    CHECK(s->index_of(1) == 0);
    CHECK(s->index_of(3) == 2);
    CHECK(s->index_of(0) == -1);
    CHECK(s->index_of(4) == -1);
    const io::FrameData f = s->read(1);
    CHECK(f.number == 2);
    CHECK(same(f.colour, colour_frame(8, 6, 2)));
    CHECK(same(f.ground_truth, gt_frame(8, 6, 2)));
}

TEST_CASE("SBM reader: 8-bit depth is scaled to millimetres")
{
    TempDir t;
    make_sbm(t.path, 0, 2, {});
    cv::Mat d8(6, 8, CV_8UC1);
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 8; ++x) d8.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(x * 30 + y);
    cv::imwrite((t.path / "depth" / name("d", 0, ".png")).string(), d8);
    // Frame 1: 8-bit depth stored as three equal channels.
    cv::Mat d8c;
    cv::cvtColor(d8, d8c, cv::COLOR_GRAY2BGR);
    cv::imwrite((t.path / "depth" / name("d", 1, ".png")).string(), d8c);

    auto s = io::open_sbm(t.path);
    for (int i = 0; i < 2; ++i) {
        const io::FrameData f = s->read(i);
        REQUIRE(f.depth.type() == CV_16UC1);
        CHECK(f.depth.at<std::uint16_t>(0, 0) == 0);  // no reading stays no reading
        CHECK(f.depth.at<std::uint16_t>(2, 3) == (3 * 30 + 2) * 16);
        CHECK(f.depth.at<std::uint16_t>(5, 7) == (7 * 30 + 5) * 16);
    }
    io::ReadOptions opt;
    opt.depth_mm_per_8bit_unit = 10.0;
    auto s10 = io::open_sbm(t.path, opt);
    CHECK(s10->read(0).depth.at<std::uint16_t>(2, 3) == (3 * 30 + 2) * 10);

    // Three differing channels are not depth.
    cv::imwrite((t.path / "depth" / name("d", 1, ".png")).string(), colour_frame(8, 6, 1));
    expect_error([&] { s->read(1); }, {name("d", 1, ".png"), "differing channels"});
}

TEST_CASE("CDnet reader: jpg input from 1, temporalROI.txt, ROI.bmp, ground truth labels")
{
    TempDir t;
    make_cdnet(t.path, 4, "2 3\n");
    auto s = io::open_sequence(t.path);
    CHECK(s->kind() == "cdnet");
    CHECK(s->frame_count() == 4);
    CHECK(s->frame_number(0) == 1);
    CHECK_FALSE(s->has_depth());
    REQUIRE(s->temporal_roi().has_value());
    CHECK(s->temporal_roi()->first == 2);
    CHECK(s->temporal_roi()->last == 3);
    CHECK(cv::countNonZero(s->roi()) == 8 * 8);
    const io::FrameData f = s->read(2);
    CHECK(f.number == 3);
    CHECK(f.colour.type() == CV_8UC3);
    CHECK(f.depth.empty());
    CHECK(cv::norm(f.colour, colour_frame(16, 8, 3), cv::NORM_L1) / (16.0 * 8.0 * 3.0) < 40.0);  // lossy jpg
    CHECK(same(f.ground_truth, gt_frame(16, 8, 3)));

    // Evaluating through the sequence: ROI and temporal ROI come along.
    eval::SequenceEvaluator ev = io::make_evaluator(*s);
    for (int i = 0; i < s->frame_count(); ++i) {
        const io::FrameData fr = s->read(i);
        cv::Mat mask = fr.ground_truth == 255;  // a perfect detector
        io::evaluate_frame(ev, fr, mask);
    }
    REQUIRE(ev.frames().size() == 2);
    CHECK(ev.frames()[0].frame == 2);
    CHECK(ev.total().fp == 0);
    CHECK(ev.total().fn == 0);
    CHECK(ev.total().tp > 0);
    CHECK(ev.summary().f1 == 1.0);
    CHECK(ev.total().evaluated() + ev.total().not_evaluated == 2u * 16u * 8u);
}

TEST_CASE("CDnet reader: open_cdnet accepts a layout without temporalROI.txt")
{
    TempDir t;
    make_cdnet(t.path, 2, "1 2");
    fs::remove(t.path / "temporalROI.txt");
    auto s = io::open_cdnet(t.path);
    CHECK_FALSE(s->temporal_roi().has_value());
    CHECK(s->frame_count() == 2);
}

TEST_CASE("folder reader: numbered images, matched ground truth, auto-detection through rgb/")
{
    TempDir t;
    fs::create_directories(t.path / "rgb");
    fs::create_directories(t.path / "gt");
    for (int n = 0; n < 3; ++n)
        cv::imwrite((t.path / "rgb" / ("b0000" + std::to_string(n) + ".bmp")).string(), colour_frame(10, 4, n));
    cv::Mat gt3;
    cv::cvtColor(gt_frame(10, 4, 0) == 255, gt3, cv::COLOR_GRAY2BGR);  // 24-bit ground truth
    cv::imwrite((t.path / "gt" / "hand_segmented_00002.BMP").string(), gt3);

    auto s = io::open_sequence(t.path);
    CHECK(s->kind() == "folder");
    CHECK(s->frame_numbers() == std::vector<int>{0, 1, 2});
    CHECK_FALSE(s->has_depth());
    CHECK_FALSE(s->has_ground_truth(0));
    CHECK(s->has_ground_truth(2));
    const io::FrameData f = s->read(2);
    CHECK(same(f.colour, colour_frame(10, 4, 2)));
    REQUIRE(f.ground_truth.type() == CV_8UC1);
    CHECK(same(f.ground_truth, gt_frame(10, 4, 0) == 255));

    // The rgb folder alone, and a folder of unnumbered names sorted by name.
    auto plain = io::open_sequence(t.path / "rgb");
    CHECK(plain->kind() == "folder");
    CHECK(plain->frame_count() == 3);
    fs::create_directories(t.path / "loose");
    cv::imwrite((t.path / "loose" / "zeta.png").string(), colour_frame(10, 4, 1));
    cv::imwrite((t.path / "loose" / "alpha.png").string(), colour_frame(10, 4, 0));
    write_text(t.path / "loose" / "notes.txt", "not an image");
    auto loose = io::open_sequence(t.path / "loose");
    CHECK(loose->frame_numbers() == std::vector<int>{0, 1});
    CHECK(same(loose->read(0).colour, colour_frame(10, 4, 0)));
    expect_error([&] { io::open_image_folder(t.path / "loose", {}, t.path / "gt"); }, {"cannot be matched"});
}

TEST_CASE("folder reader: depth folder matched by number")
{
    TempDir t;
    fs::create_directories(t.path / "colour");
    fs::create_directories(t.path / "depth");
    for (int n = 5; n < 7; ++n) {
        cv::imwrite((t.path / "colour" / ("c" + std::to_string(n) + ".png")).string(), colour_frame(6, 6, n));
        cv::imwrite((t.path / "depth" / ("depth_" + std::to_string(n) + ".png")).string(), depth_frame(6, 6, n));
    }
    auto s = io::open_sequence(t.path);
    CHECK(s->has_depth());
    CHECK(s->frame_numbers() == std::vector<int>{5, 6});
    CHECK(same(s->read(1).depth, depth_frame(6, 6, 6)));
    fs::remove(t.path / "depth" / "depth_6.png");
    expect_error([&] { io::open_sequence(t.path); }, {(t.path / "depth").string(), "1 images", "holds 2"});
}

TEST_CASE("video reader: MJPG avi, count, forward and backward reads")
{
    TempDir t;
    const fs::path file = t.path / "clip.avi";
    {
        cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(32, 24));
        REQUIRE(w.isOpened());
        for (int n = 0; n < 5; ++n) {
            cv::Mat m(24, 32, CV_8UC3, cv::Scalar(n * 50, 100, 200 - n * 40));
            w.write(m);
        }
    }
    auto s = io::open_sequence(file);
    CHECK(s->kind() == "video");
    CHECK(s->frame_count() == 5);
    CHECK(s->size() == cv::Size(32, 24));
    CHECK_FALSE(s->has_depth());
    CHECK_FALSE(s->has_ground_truth(0));
    const io::FrameData f3 = s->read(3);
    CHECK(f3.number == 3);
    CHECK(std::abs(f3.colour.at<cv::Vec3b>(10, 10)[0] - 150) <= 6);
    const io::FrameData f1 = s->read(1);  // backwards: reopens
    CHECK(std::abs(f1.colour.at<cv::Vec3b>(10, 10)[0] - 50) <= 6);
    const io::FrameData f2 = s->read(2);
    CHECK(std::abs(f2.colour.at<cv::Vec3b>(10, 10)[2] - 120) <= 6);
    CHECK_THROWS_AS(s->read(5), std::out_of_range);
    // A file that is no video.
    write_text(t.path / "junk.avi", "this is not a video");
    expect_error([&] { io::open_sequence(t.path / "junk.avi"); }, {(t.path / "junk.avi").string(), "video"});
}

TEST_CASE("errors: missing folders and files")
{
    TempDir t;
    expect_error([&] { io::open_sequence(t.path / "nowhere"); }, {"no such file or folder", "nowhere"});
    expect_error([&] { io::open_sbm(t.path / "nowhere"); }, {"does not exist", "nowhere"});
    // An empty folder has no recognisable layout.
    expect_error([&] { io::open_sequence(t.path); }, {"cannot tell the layout", t.path.string()});

    make_sbm(t.path / "a", 0, 3, {});
    fs::remove(t.path / "a" / "depth" / name("d", 1, ".png"));
    expect_error([&] { io::open_sbm(t.path / "a"); },
                 {"missing depth frame", (t.path / "a" / "depth" / name("d", 1, ".png")).string()});

    make_sbm(t.path / "b", 0, 3, {});
    fs::remove_all(t.path / "b" / "depth");
    expect_error([&] { io::open_sbm(t.path / "b"); }, {"no depth/ folder", (t.path / "b").string()});
    // Auto-detection then reads it as colour-only.
    CHECK(io::open_sequence(t.path / "b")->kind() == "cdnet");

    make_sbm(t.path / "c", 0, 3, {});
    fs::remove(t.path / "c" / "input" / name("in", 1, ".png"));
    fs::remove(t.path / "c" / "depth" / name("d", 1, ".png"));
    expect_error([&] { io::open_sbm(t.path / "c"); }, {"jump from 0 to 2", name("in", 1, "")});

    fs::create_directories(t.path / "d" / "input");
    expect_error([&] { io::open_cdnet(t.path / "d"); }, {"holds no in%06d", (t.path / "d" / "input").string()});
    expect_error([&] { io::open_cdnet(t.path / "e"); }, {"does not exist"});
    fs::create_directories(t.path / "f");
    expect_error([&] { io::open_cdnet(t.path / "f"); }, {"no input/ folder"});
}

TEST_CASE("errors: counts that differ and ground truth without input")
{
    TempDir t;
    make_sbm(t.path, 0, 3, {});
    cv::imwrite((t.path / "depth" / name("d", 3, ".png")).string(), depth_frame(8, 6, 3));
    expect_error([&] { io::open_sbm(t.path); }, {name("d", 3, ".png"), "has no input frame", "4 depth frames for 3"});
    fs::remove(t.path / "depth" / name("d", 3, ".png"));
    cv::imwrite((t.path / "groundtruth" / name("gt", 9, ".png")).string(), gt_frame(8, 6, 9));
    expect_error([&] { io::open_sbm(t.path); }, {name("gt", 9, ".png"), "has no input frame"});
    fs::remove(t.path / "groundtruth" / name("gt", 9, ".png"));
    // Two files with one number.
    cv::imwrite((t.path / "input" / "in1.png").string(), colour_frame(8, 6, 1));
    expect_error([&] { io::open_sbm(t.path); }, {"carry frame number 1"});
}

TEST_CASE("errors: size mismatches")
{
    TempDir t;
    // Between frames (found when the frame is read).
    make_sbm(t.path / "a", 0, 3, {});
    cv::imwrite((t.path / "a" / "input" / name("in", 2, ".png")).string(), colour_frame(9, 6, 2));
    auto a = io::open_sbm(t.path / "a");
    CHECK_NOTHROW(a->read(1));
    expect_error([&] { a->read(2); }, {name("in", 2, ".png"), "9x6", "8x6"});
    // Depth between frames.
    make_sbm(t.path / "b", 0, 3, {});
    cv::imwrite((t.path / "b" / "depth" / name("d", 1, ".png")).string(), depth_frame(8, 5, 1));
    auto b = io::open_sbm(t.path / "b");
    expect_error([&] { b->read(1); }, {name("d", 1, ".png"), "8x5", "8x6"});
    // Between colour and depth (found at open), unless allowed.
    make_sbm(t.path / "c", 0, 2, {});
    for (int n = 0; n < 2; ++n)
        cv::imwrite((t.path / "c" / "depth" / name("d", n, ".png")).string(), depth_frame(4, 3, n));
    expect_error([&] { io::open_sbm(t.path / "c"); }, {name("d", 0, ".png"), "4x3", "8x6"});
    io::ReadOptions opt;
    opt.allow_depth_size_mismatch = true;
    auto c = io::open_sbm(t.path / "c", opt);
    CHECK(c->depth_size() == cv::Size(4, 3));
    CHECK(same(c->read(1).depth, depth_frame(4, 3, 1)));
    // Ground truth and ROI against colour.
    make_sbm(t.path / "d", 0, 2, {1});
    cv::imwrite((t.path / "d" / "groundtruth" / name("gt", 1, ".png")).string(), gt_frame(7, 6, 1));
    auto d = io::open_sbm(t.path / "d");
    expect_error([&] { d->read(1); }, {name("gt", 1, ".png"), "7x6"});
    cv::imwrite((t.path / "d" / "ROI.bmp").string(), cv::Mat(2, 2, CV_8UC1, cv::Scalar(255)));
    expect_error([&] { io::open_sbm(t.path / "d"); }, {"ROI.bmp", "2x2", "8x6"});
}

TEST_CASE("errors: wrong bit depth or channel count")
{
    TempDir t;
    make_sbm(t.path, 0, 3, {0, 1});
    // 16-bit colour.
    cv::Mat c16;
    colour_frame(8, 6, 1).convertTo(c16, CV_16U, 256.0);
    cv::imwrite((t.path / "input" / name("in", 1, ".png")).string(), c16);
    // 16-bit three-channel depth.
    cv::Mat d16c3(6, 8, CV_16UC3, cv::Scalar(1000, 1000, 1000));
    cv::imwrite((t.path / "depth" / name("d", 2, ".png")).string(), d16c3);
    // 16-bit ground truth.
    cv::Mat g16(6, 8, CV_16UC1, cv::Scalar(255));
    cv::imwrite((t.path / "groundtruth" / name("gt", 0, ".png")).string(), g16);
    auto s = io::open_sbm(t.path);
    expect_error([&] { s->read(1); }, {name("in", 1, ".png"), "16-bit unsigned", "expected 8-bit"});
    expect_error([&] { s->read(2); }, {name("d", 2, ".png"), "3 channel", "16-bit single-channel millimetres"});
    expect_error([&] { s->read(0); }, {name("gt", 0, ".png"), "16-bit unsigned", "8-bit"});
}

TEST_CASE("errors: unreadable files")
{
    TempDir t;
    make_sbm(t.path, 0, 3, {});
    write_text(t.path / "depth" / name("d", 2, ".png"), "garbage, not a png");
    auto s = io::open_sbm(t.path);
    expect_error([&] { s->read(2); }, {"cannot decode", name("d", 2, ".png")});
    write_text(t.path / "input" / name("in", 0, ".png"), "garbage");
    expect_error([&] { io::open_sbm(t.path); }, {"cannot decode colour", name("in", 0, ".png")});
    // A file deleted after opening.
    make_sbm(t.path / "b", 0, 2, {});
    auto b = io::open_sbm(t.path / "b");
    fs::remove(t.path / "b" / "input" / name("in", 1, ".png"));
    expect_error([&] { b->read(1); }, {"does not exist", name("in", 1, ".png")});
}

TEST_CASE("errors: malformed temporalROI.txt")
{
    for (const char* text : {"", "12", "a b", "5 3", "1 2 3", "-1 4", "1.5 9"}) {
        TempDir t;
        make_cdnet(t.path, 2, text);
        INFO("temporalROI.txt: \"", text, "\"");
        expect_error([&] { io::open_sequence(t.path); }, {"malformed", "temporalROI.txt", "first last"});
    }
    TempDir t;
    make_cdnet(t.path, 2, "  1\t2 \r\n");
    CHECK(io::open_sequence(t.path)->temporal_roi()->last == 2);
}

TEST_CASE("SbmWriter: round trip through the SBM reader, no temporary files left")
{
    TempDir t;
    const fs::path root = t.path / "out";
    {
        io::SbmWriter w(root);
        for (int n = 1; n <= 3; ++n)
            w.write(n, colour_frame(12, 5, n), depth_frame(12, 5, n), n == 2 ? gt_frame(12, 5, n) : cv::Mat());
        cv::Mat roi(5, 12, CV_8UC1, cv::Scalar(0));
        roi(cv::Rect(2, 1, 5, 3)) = 1;
        w.write_roi(roi);
    }
    for (const auto& e : fs::recursive_directory_iterator(root))
        CHECK_MESSAGE(e.path().filename().string()[0] != '.', "leftover temporary file ", e.path().string());
    auto s = io::open_sequence(root);
    CHECK(s->kind() == "sbm");
    CHECK(s->frame_numbers() == std::vector<int>{1, 2, 3});
    CHECK(s->ground_truth_count() == 1);
    CHECK(s->has_ground_truth(1));
    CHECK(cv::countNonZero(s->roi()) == 15);
    CHECK(s->roi().at<std::uint8_t>(1, 2) == 255);
    for (int i = 0; i < 3; ++i) {
        const io::FrameData f = s->read(i);
        CHECK(same(f.colour, colour_frame(12, 5, i + 1)));
        CHECK(same(f.depth, depth_frame(12, 5, i + 1)));
    }
    CHECK(same(s->read(1).ground_truth, gt_frame(12, 5, 2)));

    // Copying a sequence in SBM layout reproduces it.
    io::write_sbm(*s, t.path / "copy");
    auto c = io::open_sbm(t.path / "copy");
    CHECK(c->frame_numbers() == s->frame_numbers());
    CHECK(same(c->read(2).depth, s->read(2).depth));
    CHECK(same(c->roi(), s->roi()));
}

TEST_CASE("SbmWriter: refuses wrong types and sizes")
{
    TempDir t;
    io::SbmWriter w(t.path);
    cv::Mat d8(5, 12, CV_8UC1, cv::Scalar(3));
    CHECK_THROWS_AS(w.write(0, colour_frame(12, 5, 0), d8), std::invalid_argument);
    CHECK_THROWS_AS(w.write(0, colour_frame(12, 5, 0), depth_frame(11, 5, 0)), std::invalid_argument);
    CHECK_THROWS_AS(w.write(0, cv::Mat(5, 12, CV_16UC3)), std::invalid_argument);
    CHECK_THROWS_AS(w.write(0, colour_frame(12, 5, 0), cv::Mat(), cv::Mat(5, 12, CV_8UC3)), std::invalid_argument);
    w.write(0, colour_frame(12, 5, 0));
    CHECK_THROWS_AS(w.write(1, colour_frame(13, 5, 1)), std::invalid_argument);
    CHECK_THROWS_AS(w.write_roi(cv::Mat(4, 4, CV_8UC1, cv::Scalar(1))), std::invalid_argument);
    expect_error([&] { w.write(-1, colour_frame(12, 5, 0)); }, {"negative"});
    io::SbmWriter wide(t.path / "wide", true);
    CHECK_NOTHROW(wide.write(0, colour_frame(12, 5, 0), depth_frame(6, 4, 0)));
}

TEST_CASE("masks: bin%06d.png with the input's frame numbers")
{
    TempDir t;
    cv::Mat m(4, 6, CV_8UC1, cv::Scalar(0));
    m.at<std::uint8_t>(1, 2) = 255;
    m.at<std::uint8_t>(2, 3) = 127;
    io::write_mask(t.path / "results", 7, m);
    CHECK(fs::is_regular_file(t.path / "results" / "bin000007.png"));
    CHECK(io::mask_path(t.path, 123) == t.path / "bin000123.png");
    CHECK(same(io::read_mask(t.path / "results", 7), m));
    const std::vector<std::uint8_t> raw(24, 255);
    io::write_mask(t.path / "results", 8, raw, 6, 4);
    CHECK(cv::countNonZero(io::read_mask(t.path / "results", 8)) == 24);
    CHECK_THROWS_AS(io::write_mask(t.path / "results", 9, raw, 5, 4), std::invalid_argument);
    CHECK_THROWS_AS(io::write_mask(t.path / "results", 9, cv::Mat(4, 6, CV_16UC1)), std::invalid_argument);
    expect_error([&] { io::read_mask(t.path / "results", 9); }, {"bin000009.png", "does not exist"});
    for (const auto& e : fs::directory_iterator(t.path / "results"))
        CHECK(e.path().filename().string().rfind("bin", 0) == 0);
}

// ---------------------------------------------------------------------------
// Real data beside the project (skipped, saying so, when absent)
// ---------------------------------------------------------------------------
TEST_CASE("real data: Wallflower WavingTrees opens as a folder with one ground-truth frame")
{
    const fs::path root = fs::path(RGBDGMM_SHARED_DATA) / "wallflower" / "WavingTrees";
    if (!fs::is_directory(root)) {
        rgbdgmm_test::skip("no Wallflower data at " + root.string());
        return;
    }
    auto s = io::open_sequence(root);
    CHECK(s->kind() == "folder");
    CHECK(s->frame_count() == 287);
    CHECK(s->frame_number(0) == 0);
    CHECK(s->frame_number(286) == 286);
    CHECK(s->size() == cv::Size(160, 120));
    CHECK(s->ground_truth_count() == 1);
    const int i = s->index_of(247);
    REQUIRE(i >= 0);
    CHECK(s->has_ground_truth(i));
    const io::FrameData f = s->read(i);
    REQUIRE(f.ground_truth.type() == CV_8UC1);
    // The hand segmentation is 0/255 with a few stray greys: the binary rule reads it.
    eval::EvalOptions opt;
    opt.ground_truth = eval::GroundTruthRule::binary;
    eval::SequenceEvaluator ev = io::make_evaluator(*s, opt);
    CHECK(io::evaluate_frame(ev, f, f.ground_truth));
    CHECK(ev.total().fp + ev.total().fn <= 3u);
    CHECK(ev.total().tp > 1000u);
}

TEST_CASE("real data: OpenCV's vtest.avi opens as a video")
{
    const std::string file = rgbdgmm_test::vtest_or_skip();
    if (file.empty()) return;
    auto s = io::open_sequence(file);
    CHECK(s->kind() == "video");
    CHECK(s->frame_count() == 795);
    CHECK(s->size() == cv::Size(768, 576));
    CHECK(s->read(2).colour.type() == CV_8UC3);
}

TEST_CASE("evaluate_mask_folder: bin%06d.png results scored against a CDnet sequence")
{
    TempDir t;
    make_cdnet(t.path / "seq", 4, "2 4");
    auto s = io::open_sequence(t.path / "seq");
    // Frames 2 and 3 perfect; frame 4 all foreground; frame 1 outside the temporal ROI needs no mask.
    for (int n = 2; n <= 4; ++n) {
        const cv::Mat gt = s->read(s->index_of(n)).ground_truth;
        io::write_mask(t.path / "results", n, n == 4 ? cv::Mat(gt.size(), CV_8UC1, cv::Scalar(255)) : cv::Mat(gt == 255));
    }
    const eval::SequenceEvaluator ev = io::evaluate_mask_folder(*s, t.path / "results");
    REQUIRE(ev.frames().size() == 3);
    CHECK(ev.frames()[0].counts.fp == 0);
    CHECK(ev.frames()[2].counts.fn == 0);
    CHECK(ev.frames()[2].counts.fp > 0);
    CHECK(ev.frames()[2].counts.tn == 0);
    fs::remove(io::mask_path(t.path / "results", 3));
    expect_error([&] { io::evaluate_mask_folder(*s, t.path / "results"); }, {"bin000003.png", "does not exist"});
}

// ---------------------------------------------------------------------------
// The synthetic generator's frames through the SBM writer
// ---------------------------------------------------------------------------
#if __has_include(<rgbdgmm/synth/scene.hpp>)
#include <rgbdgmm/io/synth.hpp>

TEST_CASE("synthetic frames: written in SBM layout and read back unchanged")
{
    TempDir t;
    io::SbmWriter w(t.path);
    std::vector<synth::SyntheticFrame> frames;
    for (int i = 0; i < 2; ++i) {
        synth::SyntheticFrame f;
        f.index = i;
        f.width = 5;
        f.height = 3;
        f.depth_width = 5;
        f.depth_height = 3;
        for (int p = 0; p < 15; ++p) {
            f.bgr.push_back(static_cast<std::uint8_t>(p * 3 + i));
            f.bgr.push_back(static_cast<std::uint8_t>(p * 5));
            f.bgr.push_back(static_cast<std::uint8_t>(200 - p));
            f.depth_mm.push_back(static_cast<std::uint16_t>(p % 4 == 0 ? 0 : 1000 + 17 * p + i));
            f.ground_truth.push_back(p < 5 ? 255 : (p < 10 ? 50 : 0));
            f.roi.push_back(p == 14 ? 0 : 255);
        }
        io::write(w, f, i == 0);
        frames.push_back(f);
    }
    auto s = io::open_sequence(t.path);
    CHECK(s->kind() == "sbm");
    CHECK(s->frame_numbers() == std::vector<int>{0, 1});
    CHECK(cv::countNonZero(s->roi()) == 14);
    for (int i = 0; i < 2; ++i) {
        const io::FrameData d = s->read(i);
        const io::SyntheticMats m = io::to_mats(frames[static_cast<std::size_t>(i)]);
        CHECK(same(d.colour, m.colour));
        CHECK(same(d.depth, m.depth));
        CHECK(same(d.ground_truth, m.ground_truth));
    }
    synth::SyntheticFrame bad = frames[0];
    bad.bgr.pop_back();
    CHECK_THROWS_AS(io::to_mats(bad), std::invalid_argument);
}
TEST_CASE("write_scene: a small rendered scene reads back as an SBM-RGBD sequence")
{
    TempDir t;
    synth::SceneConfig cfg;
    cfg.width = 40;
    cfg.height = 30;
    cfg.frames = 3;
    cfg.threads = 1;
    const synth::Scene scene(cfg);
    io::write_scene(scene, t.path / "scene");
    auto s = io::open_sequence(t.path / "scene");
    CHECK(s->kind() == "sbm");
    REQUIRE(s->frame_count() == 3);
    CHECK(s->size() == cv::Size(40, 30));
    const synth::SyntheticFrame f = scene.render(2);
    const io::FrameData d = s->read(2);
    CHECK(d.number == 2);
    const io::SyntheticMats m = io::to_mats(f);
    CHECK(same(d.colour, m.colour));
    CHECK(same(d.depth, m.depth));
    if (!f.ground_truth.empty()) CHECK(same(d.ground_truth, m.ground_truth));
    if (!f.roi.empty()) CHECK(same(s->roi(), cv::Mat(m.roi != 0)));
}
#endif
