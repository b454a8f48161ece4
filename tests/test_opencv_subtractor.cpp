// The OpenCV drop-ins (<rgbdgmm/opencv/subtractor.hpp>): MOG2Subtractor
// against cv::BackgroundSubtractorMOG2 on vtest.avi on every backend built
// (masks and background images), its parameters and files against OpenCV's,
// its saved models, its refusals; BackgroundSubtractorRGBD against the
// Segmenter of the same policy. Only the cases that read vtest.avi SKIP without it.
#include "cross_check.hpp"
#include "mog2_agreement.hpp"

#include <rgbdgmm/opencv/subtractor.hpp>

#include <opencv2/videoio.hpp>

#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace {

using Configure = std::function<void(cv::BackgroundSubtractorMOG2&)>;

std::vector<std::string> built() { return rgbdgmm::backend_names<rgbdgmm::BuiltBackends>(); }

void require_same(const cv::Mat& ours, const cv::Mat& theirs, const std::string& what)
{
    const std::string diff = mog2::first_difference(ours, theirs);
    INFO(what << ": " << diff);
    REQUIRE(diff.empty());
}

/// OpenCV's MOG2 and the drop-in on every backend, configured alike, over
/// the first `frames` frames of vtest.avi (all 795 where `frames` is
/// whole_clip; grey: converted to CV_8UC1): every mask and, after every
/// frame, every background image, compared row by row with memcmp.
constexpr int whole_clip = -1;
void agree_on_vtest(const char* name, const Configure& configure, int frames, double learning_rate = -1,
                    bool grey = false)
{
    const std::string clip = mog2::vtest_or_skip();
    if (clip.empty()) return;
    cv::VideoCapture video(clip);
    REQUIRE(video.isOpened());
    cv::Ptr<cv::BackgroundSubtractorMOG2> theirs = cv::createBackgroundSubtractorMOG2();
    configure(*theirs);
    const std::vector<std::string> backends = built();
    std::vector<cv::Ptr<cv::BackgroundSubtractorMOG2>> ours;
    for (const std::string& b : backends) {
        ours.push_back(rgbdgmm::createBackgroundSubtractorMOG2(500, 16, true, b));
        configure(*ours.back());
    }
    cv::Mat frame, their_mask, their_bg;
    std::vector<cv::Mat> our_mask(ours.size()), our_bg(ours.size());
    long foreground = 0;
    int n = 0;
    for (; (frames == whole_clip || n < frames) && video.read(frame); ++n) {
        if (grey) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
        // Each subtractor on a thread of its own: the background images cost
        // more than the frames, and the objects share nothing.
        std::vector<std::thread> running;
        running.emplace_back([&] {
            theirs->apply(frame, their_mask, learning_rate);
            theirs->getBackgroundImage(their_bg);
        });
        for (std::size_t b = 0; b < ours.size(); ++b)
            running.emplace_back([&, b] {
                ours[b]->apply(frame, our_mask[b], learning_rate);
                ours[b]->getBackgroundImage(our_bg[b]);
            });
        for (std::thread& t : running) t.join();
        foreground += cv::countNonZero(their_mask == 255);
        for (std::size_t b = 0; b < ours.size(); ++b) {
            const std::string diff = mog2::first_difference(our_mask[b], their_mask);
            const std::string bg_diff = diff.empty() ? mog2::first_difference(our_bg[b], their_bg) : std::string();
            if (!diff.empty() || !bg_diff.empty())
                FAIL(name << " on " << backends[b] << ", " << (diff.empty() ? "background after" : "mask of")
                          << " frame " << n << ": " << (diff.empty() ? bg_diff : diff));
        }
    }
    CHECK(n == (frames == whole_clip ? 795 : frames));
    CHECK(foreground > 0);
    std::printf("%s: %d frames of vtest.avi, masks and background images after every frame identical to OpenCV's "
                "MOG2 on %zu backends\n",
                name, n, ours.size());
}

/// A cv::Mat over a cross-check scene's current frame (no copy).
cv::Mat colour_mat(const xcheck::Scene& s)
{
    const rgbdgmm::ImageView v = s.colour();
    return cv::Mat(v.height, v.width, CV_8UC3, const_cast<void*>(v.data), static_cast<std::size_t>(v.stride));
}
cv::Mat depth_mat(const rgbdgmm::ImageView& v, int type)
{
    return cv::Mat(v.height, v.width, type, const_cast<void*>(v.data), static_cast<std::size_t>(v.stride));
}

std::string written(const cv::Algorithm& a)
{
    cv::FileStorage fs("params.yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    a.write(fs);
    return fs.releaseAndGetString();
}

void set_unusual(cv::BackgroundSubtractorMOG2& m)
{
    m.setHistory(321);
    m.setNMixtures(3);
    m.setBackgroundRatio(0.7);
    m.setVarThreshold(0.1 + 20);
    m.setVarThresholdGen(7.3);
    m.setVarInit(11.1);
    m.setVarMin(2.2);
    m.setVarMax(60.6);
    m.setComplexityReductionThreshold(0.07);
    m.setDetectShadows(false);
    m.setShadowValue(100);
    m.setShadowThreshold(0.6);
}

void require_same_getters(const cv::BackgroundSubtractorMOG2& a, const cv::BackgroundSubtractorMOG2& b)
{
    CHECK(a.getHistory() == b.getHistory());
    CHECK(a.getNMixtures() == b.getNMixtures());
    CHECK(a.getBackgroundRatio() == b.getBackgroundRatio());
    CHECK(a.getVarThreshold() == b.getVarThreshold());
    CHECK(a.getVarThresholdGen() == b.getVarThresholdGen());
    CHECK(a.getVarInit() == b.getVarInit());
    CHECK(a.getVarMin() == b.getVarMin());
    CHECK(a.getVarMax() == b.getVarMax());
    CHECK(a.getComplexityReductionThreshold() == b.getComplexityReductionThreshold());
    CHECK(a.getDetectShadows() == b.getDetectShadows());
    CHECK(a.getShadowValue() == b.getShadowValue());
    CHECK(a.getShadowThreshold() == b.getShadowThreshold());
}

}  // namespace

TEST_CASE("MOG2Subtractor: identical to OpenCV's MOG2 on vtest.avi on every backend")
{
    agree_on_vtest("defaults", [](cv::BackgroundSubtractorMOG2&) {}, whole_clip);
    agree_on_vtest("history 50", [](cv::BackgroundSubtractorMOG2& m) { m.setHistory(50); }, 80);
    agree_on_vtest("varThreshold 25", [](cv::BackgroundSubtractorMOG2& m) { m.setVarThreshold(25); }, 80);
    agree_on_vtest("shadows off", [](cv::BackgroundSubtractorMOG2& m) { m.setDetectShadows(false); }, 80);
    agree_on_vtest("nmixtures 3", [](cv::BackgroundSubtractorMOG2& m) { m.setNMixtures(3); }, 80);
    agree_on_vtest("learningRate 0.01", [](cv::BackgroundSubtractorMOG2&) {}, 80, 0.01);
    agree_on_vtest("grey frames", [](cv::BackgroundSubtractorMOG2&) {}, 80, -1, true);
    agree_on_vtest("every parameter changed", set_unusual, 80);
}

TEST_CASE("MOG2Subtractor: a change of frame size or type starts a new model, as in MOG2")
{
    cv::Ptr<cv::BackgroundSubtractorMOG2> theirs = cv::createBackgroundSubtractorMOG2();
    cv::Ptr<cv::BackgroundSubtractorMOG2> ours = rgbdgmm::createBackgroundSubtractorMOG2();
    cv::Mat theirs_bg, ours_bg;
    theirs->getBackgroundImage(theirs_bg);
    ours->getBackgroundImage(ours_bg);
    CHECK(ours_bg.empty());
    CHECK(theirs_bg.empty());
    xcheck::Scene small(48, 32, 7u), large(64, 40, 9u);
    cv::Mat mask_theirs, mask_ours, grey;
    for (int n = 0; n < 60; ++n) {
        xcheck::Scene& s = n < 20 || n >= 40 ? small : large;
        s.render(n);
        cv::Mat frame = colour_mat(s);
        if (n >= 40) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
        const cv::Mat& in = n >= 40 ? grey : frame;
        theirs->apply(in, mask_theirs);
        ours->apply(in, mask_ours);
        require_same(mask_ours, mask_theirs, "mask of frame " + std::to_string(n));
        theirs->getBackgroundImage(theirs_bg);
        ours->getBackgroundImage(ours_bg);
        require_same(ours_bg, theirs_bg, "background after frame " + std::to_string(n));
    }
}

TEST_CASE("MOG2Subtractor: getters start at OpenCV's defaults and round-trip as OpenCV's do")
{
    cv::Ptr<cv::BackgroundSubtractorMOG2> theirs = cv::createBackgroundSubtractorMOG2();
    cv::Ptr<rgbdgmm::MOG2Subtractor> ours = rgbdgmm::createMOG2Subtractor();
    require_same_getters(*ours, *theirs);
    CHECK(ours->getDefaultName() == theirs->getDefaultName());
    set_unusual(*theirs);
    set_unusual(*ours);
    require_same_getters(*ours, *theirs);
    CHECK(ours->getHistory() == 321);
    CHECK(ours->getNMixtures() == 3);
    CHECK(ours->getVarThreshold() == 20.1);
    CHECK(ours->getVarInit() == static_cast<double>(11.1f));
    CHECK(!ours->getDetectShadows());
    CHECK(ours->getShadowValue() == 100);
    // The constructor's arguments, like cv::createBackgroundSubtractorMOG2's.
    cv::Ptr<cv::BackgroundSubtractorMOG2> a = cv::createBackgroundSubtractorMOG2(200, 30, false);
    cv::Ptr<cv::BackgroundSubtractorMOG2> b = rgbdgmm::createBackgroundSubtractorMOG2(200, 30, false);
    require_same_getters(*b, *a);
    CHECK(dynamic_cast<rgbdgmm::MOG2Subtractor*>(b.get()) != nullptr);
}

TEST_CASE("MOG2Subtractor: write() equals MOG2's, read() takes MOG2's file")
{
    cv::Ptr<cv::BackgroundSubtractorMOG2> theirs = cv::createBackgroundSubtractorMOG2();
    cv::Ptr<rgbdgmm::MOG2Subtractor> ours = rgbdgmm::createMOG2Subtractor();
    CHECK(written(*ours) == written(*theirs));
    set_unusual(*theirs);
    set_unusual(*ours);
    const std::string text = written(*theirs);
    CHECK(written(*ours) == text);

    cv::Ptr<rgbdgmm::MOG2Subtractor> back = rgbdgmm::createMOG2Subtractor();
    cv::FileStorage in(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    back->read(in.root());
    require_same_getters(*back, *theirs);
    CHECK(written(*back) == text);

    // Another algorithm's node, or a mixture count not built in: refused, nothing changed.
    cv::Ptr<rgbdgmm::MOG2Subtractor> fresh = rgbdgmm::createMOG2Subtractor();
    const std::string before = written(*fresh);
    cv::FileStorage other("%YAML:1.0\nname: \"BackgroundSubtractor.KNN\"\nhistory: 3\n",
                          cv::FileStorage::READ | cv::FileStorage::MEMORY);
    CHECK_THROWS_WITH_AS(fresh->read(other.root()), doctest::Contains("expected 'BackgroundSubtractor.MOG2'"),
                         std::invalid_argument);
    cv::FileStorage four("%YAML:1.0\nname: \"BackgroundSubtractor.MOG2\"\nhistory: 3\nnmixtures: 4\n",
                         cv::FileStorage::READ | cv::FileStorage::MEMORY);
    CHECK_THROWS_WITH_AS(fresh->read(four.root()), doctest::Contains("3 or 5"), std::invalid_argument);
    CHECK(written(*fresh) == before);
}

TEST_CASE("MOG2Subtractor: saveModel / loadModel continue bit for bit, on every backend")
{
    for (const std::string& backend : built()) {
        for (bool grey : {false, true}) {
            INFO(backend << (grey ? ", grey" : ", BGR"));
            cv::Ptr<rgbdgmm::MOG2Subtractor> whole = rgbdgmm::createMOG2Subtractor(500, 16, true, backend);
            whole->setNMixtures(3);
            xcheck::Scene scene(40, 30, 3u);
            cv::Mat mask, mask_loaded, bg, bg_loaded, frame;
            auto next = [&](int n) {
                scene.render(n);
                frame = colour_mat(scene);
                if (grey) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
                return frame;
            };
            for (int n = 0; n < 30; ++n) whole->apply(next(n), mask);
            const std::string path = "subtractor_model_" + backend + (grey ? "_grey" : "") + ".bin";
            whole->saveModel(path);
            cv::Ptr<rgbdgmm::MOG2Subtractor> loaded = rgbdgmm::createMOG2Subtractor(500, 16, true, backend);
            loaded->loadModel(path);
            CHECK(loaded->getNMixtures() == 3);
            CHECK(loaded->getFramesSeen() == 30);
            for (int n = 30; n < 60; ++n) {
                whole->apply(next(n), mask);
                loaded->apply(frame, mask_loaded);
                require_same(mask_loaded, mask, "mask of frame " + std::to_string(n));
            }
            whole->getBackgroundImage(bg);
            loaded->getBackgroundImage(bg_loaded);
            require_same(bg_loaded, bg, "background");
            std::remove(path.c_str());
        }
    }
    cv::Ptr<rgbdgmm::MOG2Subtractor> empty = rgbdgmm::createMOG2Subtractor();
    CHECK_THROWS_WITH_AS(empty->saveModel("never.bin"), doctest::Contains("apply() a frame first"), std::invalid_argument);
}

TEST_CASE("MOG2Subtractor: bad frames, learning rates, parameters and counts are refused, the model untouched")
{
    cv::Ptr<rgbdgmm::MOG2Subtractor> ours = rgbdgmm::createMOG2Subtractor();
    cv::Ptr<rgbdgmm::MOG2Subtractor> reference = rgbdgmm::createMOG2Subtractor();
    xcheck::Scene scene(40, 30, 5u);
    cv::Mat mask, mask_ref, bg, bg_ref;
    int n = 0;
    auto step = [&] {
        scene.render(n++);
        ours->apply(colour_mat(scene), mask);
        reference->apply(colour_mat(scene), mask_ref);
        require_same(mask, mask_ref, "mask of frame " + std::to_string(n - 1));
        ours->getBackgroundImage(bg);
        reference->getBackgroundImage(bg_ref);
        require_same(bg, bg_ref, "background after frame " + std::to_string(n - 1));
    };
    for (int i = 0; i < 10; ++i) step();
    const cv::Mat kept = mask.clone();

    for (int type : {CV_8UC4, CV_16UC1, CV_32FC3, CV_8UC2}) {
        const cv::Mat wrong(30, 40, type, cv::Scalar::all(9));
        CHECK_THROWS_WITH_AS(ours->apply(wrong, mask), doctest::Contains("expected CV_8UC3 (BGR) or CV_8UC1 (grey)"),
                             std::invalid_argument);
    }
    CHECK_THROWS_WITH_AS(ours->apply(cv::Mat(), mask), doctest::Contains("empty colour frame"), std::invalid_argument);
    scene.render(n);
    CHECK_THROWS_WITH_AS(ours->apply(colour_mat(scene), mask, 1.5), doctest::Contains("learningRate"),
                         std::invalid_argument);
    CHECK_THROWS_AS(ours->apply(colour_mat(scene), mask, std::nan("")), std::invalid_argument);
    CHECK(mog2::first_difference(mask, kept).empty());  // a refused call leaves the caller's mask too
    CHECK_THROWS_WITH_AS(ours->setNMixtures(4), doctest::Contains("3 or 5"), std::invalid_argument);
    CHECK(ours->getNMixtures() == 5);
    // Bad setters are refused at once, the value not stored (more in the case below).
    CHECK_THROWS_WITH_AS(ours->setVarMin(100), doctest::Contains("setVarMin(100)"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(ours->setShadowValue(300), doctest::Contains("shadowValue"), std::invalid_argument);
    CHECK(ours->getFramesSeen() == 10);
    for (int i = 0; i < 10; ++i) step();

    CHECK_THROWS_WITH_AS(rgbdgmm::createBackgroundSubtractorMOG2(500, 16, true, "cuda"),
                         doctest::Contains("the backends built are scalar"), std::invalid_argument);
    // A file of another policy: refused, the model kept.
    const std::string path = "subtractor_rgbd_model.bin";
    cv::Ptr<rgbdgmm::BackgroundSubtractorRGBD> rgbd = rgbdgmm::createBackgroundSubtractorRGBD();
    xcheck::Scene s(40, 30);
    s.render(0);
    rgbd->apply(colour_mat(s), depth_mat(s.depth16(), CV_16UC1), mask);
    rgbd->saveModel(path);
    CHECK_THROWS_WITH_AS(ours->loadModel(path), doctest::Contains("without depth"), std::invalid_argument);
    CHECK_THROWS_AS(ours->loadModel("no_such_model.bin"), std::runtime_error);
    std::remove(path.c_str());
    for (int i = 0; i < 5; ++i) step();

    // nmixtures changed: a new model, as from the first frame.
    ours->setNMixtures(3);
    cv::Ptr<rgbdgmm::MOG2Subtractor> three = rgbdgmm::createMOG2Subtractor();
    three->setNMixtures(3);
    for (int i = 0; i < 5; ++i) {
        scene.render(n + i);
        ours->apply(colour_mat(scene), mask);
        three->apply(colour_mat(scene), mask_ref);
        require_same(mask, mask_ref, "after nmixtures 3, frame " + std::to_string(i));
    }
    ours->clear();
    ours->getBackgroundImage(bg);
    CHECK(bg.empty());
}

namespace {

/// The RGB-D subtractor against Segmenter<P, Backend> on the cross-check
/// scene: fused, colour and depth masks, and the backgrounds, every frame.
template <class P, class Backend>
void rgbd_agrees(const std::string& fusion, int modes, bool metres, const std::optional<rgbdgmm::Calibration>& calibration,
                 int width, int height, int frames)
{
    INFO(fusion << ", M = " << modes << (metres ? ", metres" : ", mm") << " on " << Backend::name);
    rgbdgmm::Params params;
    cv::Ptr<rgbdgmm::BackgroundSubtractorRGBD> ours =
        rgbdgmm::createBackgroundSubtractorRGBD(fusion, Backend::name, calibration, params, modes);
    std::optional<rgbdgmm::Segmenter<P, Backend>> seg;
    if (calibration)
        seg.emplace(*calibration, params);
    else
        seg.emplace(width, height, params);
    xcheck::Scene scene(width, height, 11u);
    cv::Mat fused, colour, depth, bg;
    long foreground = 0;
    for (int n = 0; n < frames; ++n) {
        scene.render(n);
        const rgbdgmm::ImageView dv = metres ? scene.depth32() : scene.depth16();
        ours->apply(colour_mat(scene), depth_mat(dv, metres ? CV_32FC1 : CV_16UC1), fused);
        const rgbdgmm::Result& r = seg->apply(scene.colour(), dv);
        const std::string at = " of frame " + std::to_string(n);
        require_same(fused, rgbdgmm::to_mat(r.fused_mask), "fused mask" + at);
        ours->getColourMask(colour);
        ours->getDepthMask(depth);
        require_same(colour, rgbdgmm::to_mat(r.colour_mask), "colour mask" + at);
        require_same(depth, rgbdgmm::to_mat(r.depth_mask_in_colour_frame()), "depth mask" + at);
        foreground += cv::countNonZero(fused);
    }
    ours->getBackgroundImage(bg);
    require_same(bg, rgbdgmm::to_mat(seg->background_colour()), "colour background");
    ours->getDepthBackgroundImage(bg);
    require_same(bg, rgbdgmm::to_mat(seg->background_depth()), "depth background");
    CHECK(foreground > 0);
}

}  // namespace

TEST_CASE("BackgroundSubtractorRGBD: the masks of Segmenter with the same policy, on every backend")
{
    using namespace rgbdgmm;
    for_each_backend<BuiltBackends>([](auto tag) {
        using B = typename decltype(tag)::type;
        rgbd_agrees<Policy<Mixtures<5>, ColourBgr8, Depth16, DefaultFusionRule>, B>(DefaultFusionRule::name, 5, false,
                                                                                     std::nullopt, 64, 48, 60);
        rgbd_agrees<Policy<Mixtures<3>, ColourBgr8, DepthMetres32, Hysteresis<3>>, B>("list1", 3, true, std::nullopt, 64,
                                                                                      48, 40);
    });
    // Registered through a calibration (the Kinect's own, at its 640x480).
    rgbd_agrees<Policy<Mixtures<5>, ColourBgr8, Depth16, MarginFusion>, ScalarBackend>("margin", 5, false,
                                                                                       kinect_v1_calibration(), 640, 480, 4);
}

TEST_CASE("BackgroundSubtractorRGBD: what it refuses")
{
    cv::Ptr<rgbdgmm::BackgroundSubtractorRGBD> rgbd = rgbdgmm::createBackgroundSubtractorRGBD();
    CHECK(rgbd->getFusionName() == std::string(rgbdgmm::ChromaFusion::name));
    xcheck::Scene s(40, 30);
    s.render(0);
    cv::Mat mask;
    const cv::Mat colour = colour_mat(s), depth = depth_mat(s.depth16(), CV_16UC1);
    CHECK_THROWS_WITH_AS(rgbd->apply(colour, mask), doctest::Contains("needs a depth frame"), std::invalid_argument);
    rgbd->apply(colour, depth, mask);
    CHECK_THROWS_WITH_AS(rgbd->apply(colour, cv::Mat(30, 40, CV_8UC1, cv::Scalar(1)), mask),
                         doctest::Contains("CV_16UC1 (millimetres) or CV_32FC1 (metres)"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(rgbd->apply(depth, depth, mask), doctest::Contains("expected CV_8UC3"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(rgbd->apply(colour, cv::Mat(depth, cv::Rect(0, 0, 20, 30)), mask),
                         doctest::Contains("registered to the colour frame"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(rgbdgmm::createBackgroundSubtractorRGBD("average"), doctest::Contains("list1, veto, margin, chroma"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(rgbdgmm::createBackgroundSubtractorRGBD("chroma", "scalar", std::nullopt, rgbdgmm::Params{}, 4),
                         doctest::Contains("3 or 5"), std::invalid_argument);
    // With a calibration the depth camera's size is required.
    cv::Ptr<rgbdgmm::BackgroundSubtractorRGBD> kinect =
        rgbdgmm::createBackgroundSubtractorRGBD("chroma", "scalar", rgbdgmm::kinect_v1_calibration());
    CHECK_THROWS_WITH_AS(kinect->apply(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(5)), depth, mask),
                         doctest::Contains("depth"), std::invalid_argument);
}

TEST_CASE("saveModel / loadModel: an empty path is refused as such, not as a failed rename")
{
    cv::Ptr<rgbdgmm::MOG2Subtractor> mog2 = rgbdgmm::createMOG2Subtractor();
    xcheck::Scene scene(40, 30, 5u);
    scene.render(0);
    cv::Mat mask;
    mog2->apply(colour_mat(scene), mask);
    CHECK_THROWS_WITH_AS(mog2->saveModel(""), doctest::Contains("saveModel: an empty path; expected a file name"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(mog2->loadModel(""), doctest::Contains("loadModel: an empty path; expected a file name"),
                         std::invalid_argument);
    CHECK(mog2->getFramesSeen() == 1);
    cv::Ptr<rgbdgmm::BackgroundSubtractorRGBD> rgbd = rgbdgmm::createBackgroundSubtractorRGBD();
    rgbd->apply(colour_mat(scene), depth_mat(scene.depth16(), CV_16UC1), mask);
    CHECK_THROWS_WITH_AS(rgbd->saveModel(""), doctest::Contains("saveModel: an empty path"), std::invalid_argument);
}

TEST_CASE("MOG2Subtractor: a bad setter is refused at once, naming the parameter and the constraint, and changes nothing")
{
    cv::Ptr<rgbdgmm::MOG2Subtractor> ours = rgbdgmm::createMOG2Subtractor();
    cv::Ptr<rgbdgmm::MOG2Subtractor> reference = rgbdgmm::createMOG2Subtractor();
    xcheck::Scene scene(40, 30, 5u);
    cv::Mat mask, mask_ref, bg, bg_ref;
    int n = 0;
    auto step = [&](const std::string& after) {
        scene.render(n++);
        ours->apply(colour_mat(scene), mask);
        reference->apply(colour_mat(scene), mask_ref);
        require_same(mask, mask_ref, "mask after " + after);
        ours->getBackgroundImage(bg);
        reference->getBackgroundImage(bg_ref);
        require_same(bg, bg_ref, "background after " + after);
    };
    for (int i = 0; i < 5; ++i) step("the first frames");
    const std::string params = written(*ours);
    struct Bad {
        const char* what;
        std::function<void(cv::BackgroundSubtractorMOG2&)> set;
        std::vector<const char*> words;
    };
    const std::vector<Bad> bad = {
        {"setShadowValue(300)", [](auto& m) { m.setShadowValue(300); }, {"setShadowValue(300)", "colour.shadowValue = 300", "1..254"}},
        {"setVarMin(100)", [](auto& m) { m.setVarMin(100); },
         {"setVarMin(100)", "colour.varMin = 100 is above colour.varMax = 75", "colour.varMin <= colour.varInit <= colour.varMax"}},
        {"setVarMax(10)", [](auto& m) { m.setVarMax(10); }, {"setVarMax(10)", "colour.varInit = 15 is above colour.varMax = 10"}},
        {"setVarInit(1000)", [](auto& m) { m.setVarInit(1000); }, {"setVarInit(1000)", "colour.varInit = 1000 is above"}},
        {"setVarMin(0)", [](auto& m) { m.setVarMin(0); }, {"setVarMin(0)", "colour.varMin = 0; expected a value in (0,"}},
        {"setHistory(0)", [](auto& m) { m.setHistory(0); }, {"setHistory(0)", "colour.history = 0; expected >= 1"}},
        {"setVarThreshold(-1)", [](auto& m) { m.setVarThreshold(-1); }, {"setVarThreshold(-1)", "colour.varThreshold = -1"}},
        {"setVarThresholdGen(nan)", [](auto& m) { m.setVarThresholdGen(std::nan("")); }, {"colour.varThresholdGen = nan"}},
        {"setBackgroundRatio(2)", [](auto& m) { m.setBackgroundRatio(2); }, {"colour.backgroundRatio = 2"}},
        {"setComplexityReductionThreshold(1)", [](auto& m) { m.setComplexityReductionThreshold(1); },
         {"colour.complexityReductionThreshold = 1"}},
        {"setShadowThreshold(-0.5)", [](auto& m) { m.setShadowThreshold(-0.5); }, {"colour.shadowThreshold = -0.5"}},
    };
    for (const Bad& b : bad) {
        std::string error = "no exception";
        try {
            b.set(*ours);
        } catch (const std::invalid_argument& e) {
            error = e.what();
        }
        INFO(b.what << ": " << error);
        for (const char* w : b.words) CHECK(error.find(w) != std::string::npos);
        CHECK(written(*ours) == params);  // the value was not stored
        ours->getBackgroundImage(bg);      // and the model still answers
        reference->getBackgroundImage(bg_ref);
        require_same(bg, bg_ref, std::string("background right after ") + b.what);
        step(b.what);
    }
    // read() of a file with a bad value: refused whole, nothing taken from it.
    cv::FileStorage fs("bad.yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "name" << rgbdgmm::MOG2Subtractor::file_name << "history" << 77 << "shadowValue" << 300;
    cv::FileStorage in(fs.releaseAndGetString(), cv::FileStorage::READ | cv::FileStorage::MEMORY);
    CHECK_THROWS_WITH_AS(ours->read(in.root()), doctest::Contains("colour.shadowValue = 300"), std::invalid_argument);
    CHECK(written(*ours) == params);
    step("a refused read()");
    // Pairs are checked against the current values: widen first, then narrow.
    ours->setVarMax(200);
    ours->setVarInit(150);
    ours->setVarMin(100);
    CHECK(ours->getVarMin() == 100.0);
}

TEST_CASE("BackgroundSubtractorRGBD: float depth below 1 mm is no reading on every backend, exactly as 0")
{
    for (const std::string& backend : built()) {
        INFO(backend);
        cv::Ptr<rgbdgmm::BackgroundSubtractorRGBD> tiny = rgbdgmm::createBackgroundSubtractorRGBD("list1", backend);
        cv::Ptr<rgbdgmm::BackgroundSubtractorRGBD> zero = rgbdgmm::createBackgroundSubtractorRGBD("list1", backend);
        xcheck::Scene scene(48, 32, 3u);
        cv::Mat fused_t, fused_z, depth_t, depth_z, bg_t, bg_z;
        const float values[] = {1e-42f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(),
                                0.0009f};
        for (int n = 0; n < 30; ++n) {
            scene.render(n);
            cv::Mat d_tiny = depth_mat(scene.depth32(), CV_32FC1).clone();
            cv::Mat d_zero = d_tiny.clone();
            for (int y = 0; y < d_tiny.rows; y += 3)  // a sparse grid, moving from frame 10 on
                for (int x = (n >= 10 ? n % 3 : 0); x < d_tiny.cols; x += 3) {
                    d_tiny.at<float>(y, x) = values[(x + y + n) % 4];
                    d_zero.at<float>(y, x) = 0.0f;
                }
            tiny->apply(colour_mat(scene), d_tiny, fused_t);
            zero->apply(colour_mat(scene), d_zero, fused_z);
            require_same(fused_t, fused_z, "fused mask of frame " + std::to_string(n));
            tiny->getDepthMask(depth_t);
            zero->getDepthMask(depth_z);
            require_same(depth_t, depth_z, "depth mask of frame " + std::to_string(n));
        }
        tiny->getDepthBackgroundImage(bg_t);
        zero->getDepthBackgroundImage(bg_z);
        require_same(bg_t, bg_z, "depth background");
    }
}
