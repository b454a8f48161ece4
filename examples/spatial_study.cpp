// spatial_study: what the spatial-coherence stage (Params::spatialWindow,
// kernel/spatial.h) gains, against the clean-up practitioners apply to MOG2's
// masks by hand: cv::medianBlur of the same size.
//
//   spatial_study [--seeds 8] [--first-seed 1] [--width 160] [--height 120]
//                 [--categories a,b,...] [--windows] | --wallflower DIR
//
// Every category of the randomised family (synth/family.hpp) from each seed
// runs once through the scalar backend with the default fusion rule and the
// stage off; the stage has no feedback into the model, so each window's
// masks are the vote (rgbdgmm_spatial_rows, what the backends run) over
// those per-pixel masks, by each rule (Params::spatialKeep 4, the median,
// and 1, the fused default). Columns: the colour mask (the colour mixture
// is MOG2's arithmetic), the same with cv::medianBlur, the same with the
// stage, and the fused mask without and with the stage. Colour masks are
// made binary first (shadows count as background, as in the evaluation),
// so the median and the vote see the same masks. F1 from counts summed
// over the frames after each scene's warm-up (CDnet labels). One table:
// per category (default), or with --windows per window over the categories.
// --wallflower DIR (../shared/data/wallflower/WavingTrees): real video, its
// own protocol (learn on frames 0-199, run to 247, score frame 247).
#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/fusion_list.hpp>
#include <rgbdgmm/kernel/spatial.h>
#include <rgbdgmm/rgbdgmm.hpp>
#include <rgbdgmm/synth/synth.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Fused = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::DefaultFusionRule>;
using Colour = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>;
using Mask = std::vector<std::uint8_t>;

const int windows[] = {3, 5, 7, 9, 11, 13, 15};
constexpr int window_count = 7;

struct Options {
    int width = 160, height = 120, seeds = 8, first_seed = 1;
    std::vector<std::string> categories = rgbdgmm::synth::family_categories();
    std::string wallflower;
    bool per_window = false;
};

Options parse(int argc, char** argv)
{
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--windows") {
            o.per_window = true;
            continue;
        }
        if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
        const std::string v = argv[++i];
        if (a == "--width") o.width = std::stoi(v);
        else if (a == "--height") o.height = std::stoi(v);
        else if (a == "--seeds") o.seeds = std::stoi(v);
        else if (a == "--first-seed") o.first_seed = std::stoi(v);
        else if (a == "--wallflower") o.wallflower = v;
        else if (a == "--categories") {
            o.categories.clear();
            std::stringstream in(v);
            for (std::string c; std::getline(in, c, ',');) o.categories.push_back(c);
        } else
            throw std::invalid_argument("unknown option " + a);
    }
    return o;
}

Mask binary(const Mask& m)
{
    Mask out(m.size());
    std::transform(m.begin(), m.end(), out.begin(), [](std::uint8_t v) { return v > 127 ? 255 : 0; });
    return out;
}

Mask vote(const Mask& m, int width, int height, int window, int keep)
{
    Mask out(m.size());
    std::vector<std::uint16_t> column(static_cast<std::size_t>(width));
    rgbdgmm_spatial_rows(m.data(), out.data(), width, 0, height, 0, height, window / 2, keep, column.data());
    return out;
}

Mask median(const Mask& m, int width, int height, int window)
{
    Mask out(m.size());
    cv::medianBlur(cv::Mat(height, width, CV_8UC1, const_cast<std::uint8_t*>(m.data())),
                   cv::Mat(height, width, CV_8UC1, out.data()), window);
    return out;
}

// The vote's two rules (Params::spatialKeep): the median's and the fused default's.
const int keeps[] = {rgbdgmm::median_spatial_keep, rgbdgmm::rgbd_spatial_keep};
constexpr int keep_count = 2;
// Columns: colour; per window cv::medianBlur and the vote by each rule;
// fused; per window the fused vote by each rule.
constexpr int colour_col = 0;
int median_col(int k) { return 1 + k; }
int vote_col(int k, int rule) { return 1 + window_count * (1 + rule) + k; }
constexpr int fused_col = 1 + window_count * (1 + keep_count);
int fused_vote_col(int k, int rule) { return fused_col + 1 + window_count * rule + k; }
constexpr int column_count = fused_col + 1 + window_count * keep_count;

double f1_of(const rgbdgmm::eval::Counts& c)
{
    const double d = static_cast<double>(2 * c.tp + c.fp + c.fn);
    return d == 0.0 ? 1.0 : static_cast<double>(2 * c.tp) / d;
}

std::vector<double> run_scene(const std::string& category, std::uint64_t seed, const Options& o)
{
    rgbdgmm::synth::SceneConfig cfg;
    cfg.preset = category;
    cfg.width = o.width;
    cfg.height = o.height;
    cfg.registered = true;
    cfg.seed = seed;
    rgbdgmm::synth::Scene scene(cfg, rgbdgmm::synth::make_family_scene(category, seed));
    const int w = scene.width(), h = scene.height();
    rgbdgmm::Params per_pixel;
    per_pixel.spatialWindow = 1;
    rgbdgmm::Segmenter<Fused, rgbdgmm::ScalarBackend> seg(w, h, per_pixel);
    rgbdgmm::eval::TemporalRoi troi;
    troi.first = scene.description().warmup_frames;
    std::vector<rgbdgmm::eval::SequenceEvaluator> eval;
    for (int c = 0; c < column_count; ++c) {
        eval.emplace_back(w, h);
        eval.back().set_temporal_roi(troi);
    }
    for (int i = 0; i < scene.frame_count(); ++i) {
        const rgbdgmm::synth::SyntheticFrame f = scene.render(i);
        if (i == 0)
            for (auto& e : eval) e.set_roi(f.roi);
        const rgbdgmm::Result& r =
            seg.apply(rgbdgmm::ImageView::bgr8(f.bgr.data(), w, h), rgbdgmm::ImageView::depth16(f.depth_mm.data(), w, h));
        const Mask colour = binary(r.colour_mask.data);
        eval[colour_col].add(i, colour, f.ground_truth);
        eval[fused_col].add(i, r.fused_mask.data, f.ground_truth);
        for (int k = 0; k < window_count; ++k) {
            eval[static_cast<std::size_t>(median_col(k))].add(i, median(colour, w, h, windows[k]), f.ground_truth);
            for (int rule = 0; rule < keep_count; ++rule) {
                eval[static_cast<std::size_t>(vote_col(k, rule))].add(i, vote(colour, w, h, windows[k], keeps[rule]),
                                                                      f.ground_truth);
                eval[static_cast<std::size_t>(fused_vote_col(k, rule))].add(
                    i, vote(r.fused_mask.data, w, h, windows[k], keeps[rule]), f.ground_truth);
            }
        }
    }
    std::vector<double> f1;
    for (const auto& e : eval) f1.push_back(f1_of(e.total()));
    return f1;
}

/// Wallflower's WavingTrees by its own protocol: F1 of frame 247, per column
/// of the colour table (the colour mask, then per window median and vote).
std::vector<double> run_wallflower(const std::string& dir)
{
    rgbdgmm::Params per_pixel;
    per_pixel.spatialWindow = 1;
    std::unique_ptr<rgbdgmm::Segmenter<Colour, rgbdgmm::ScalarBackend>> seg;
    Mask mask;
    int w = 0, h = 0;
    for (int i = 0; i <= 247; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "/rgb/b%05d.bmp", i);
        const cv::Mat frame = cv::imread(dir + name, cv::IMREAD_COLOR);
        if (frame.empty()) throw std::runtime_error("cannot read " + dir + name);
        if (!seg) {
            w = frame.cols;
            h = frame.rows;
            seg = std::make_unique<rgbdgmm::Segmenter<Colour, rgbdgmm::ScalarBackend>>(w, h, per_pixel);
        }
        mask = binary(seg->apply(rgbdgmm::ImageView::bgr8(frame.data, w, h, static_cast<std::ptrdiff_t>(frame.step))).fused_mask.data);
    }
    const cv::Mat gt = cv::imread(dir + "/gt/hand_segmented_00247.BMP", cv::IMREAD_GRAYSCALE);
    if (gt.cols != w || gt.rows != h) throw std::runtime_error("cannot read " + dir + "/gt/hand_segmented_00247.BMP");
    rgbdgmm::eval::EvalOptions binary;
    binary.ground_truth = rgbdgmm::eval::GroundTruthRule::binary;  // 255 / 0, its stray greys > 127 foreground
    auto f1 = [&](const Mask& m) { return f1_of(rgbdgmm::eval::count_frame(m.data(), gt.data, w, h, nullptr, binary)); };
    std::vector<double> out{f1(mask)};
    for (int k = 0; k < window_count; ++k) out.push_back(f1(median(mask, w, h, windows[k])));
    for (int rule = 0; rule < keep_count; ++rule)
        for (int k = 0; k < window_count; ++k) out.push_back(f1(vote(mask, w, h, windows[k], keeps[rule])));
    return out;
}

}  // namespace

int main(int argc, char** argv)
{
    Options o;
    try {
        o = parse(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spatial_study: %s\n", e.what());
        return 2;
    }
    if (!o.wallflower.empty()) {
        try {
            const std::vector<double> wf = run_wallflower(o.wallflower);
            std::printf("Wallflower WavingTrees (real video), frame 247, scalar backend.\n\n"
                        "| window | colour | colour + cv::medianBlur | colour + vote, keep 4 | colour + vote, keep 1 |\n"
                        "|---|---|---|---|---|\n");
            for (int k = 0; k < window_count; ++k)
                std::printf("| %dx%d | %.3f | %.3f | %.3f | %.3f |\n", windows[k], windows[k], wf[0],
                            wf[static_cast<std::size_t>(1 + k)], wf[static_cast<std::size_t>(1 + window_count + k)],
                            wf[static_cast<std::size_t>(1 + 2 * window_count + k)]);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spatial_study: --wallflower: %s\n", e.what());
            return 1;
        }
        return 0;
    }
    std::vector<std::vector<std::vector<double>>> f1;  // per category, per seed, per column
    try {
        for (const std::string& c : o.categories) {
            f1.emplace_back();
            for (int s = o.first_seed; s < o.first_seed + o.seeds; ++s)
                f1.back().push_back(run_scene(c, static_cast<std::uint64_t>(s), o));
            std::fprintf(stderr, "%s done\n", c.c_str());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spatial_study: %s\n", e.what());
        return 1;
    }
    auto mean = [&](std::size_t cat, int col) {
        double m = 0.0;
        for (const auto& seed : f1[cat]) m += seed[static_cast<std::size_t>(col)] / static_cast<double>(f1[cat].size());
        return m;
    };
    auto worst = [&](std::size_t cat, int col, int base) {
        double m = 1.0;
        for (const auto& seed : f1[cat])
            m = std::min(m, seed[static_cast<std::size_t>(col)] - seed[static_cast<std::size_t>(base)]);
        return m;
    };
    std::printf("F1 at %dx%d, randomised family, seeds %d-%d per category, scalar backend, default fusion rule.\n\n",
                o.width, o.height, o.first_seed, o.first_seed + o.seeds - 1);
    const int five = 1;  // windows[1]: the default window
    if (!o.per_window) {
        std::printf("| category | fused | fused + vote 5x5, keep 4 | fused + vote 5x5, keep 1 (default) | default gain mean / "
                    "worst seed | colour | colour + cv::medianBlur 5x5 | colour + vote 5x5, keep 4 | colour + vote 5x5, keep 1 "
                    "|\n|---|---|---|---|---|---|---|---|---|\n");
        for (std::size_t c = 0; c < f1.size(); ++c)
            std::printf("| %s | %.3f | %.3f | %.3f | %+.3f / %+.3f | %.3f | %.3f | %.3f | %.3f |\n", o.categories[c].c_str(),
                        mean(c, fused_col), mean(c, fused_vote_col(five, 0)), mean(c, fused_vote_col(five, 1)),
                        mean(c, fused_vote_col(five, 1)) - mean(c, fused_col), worst(c, fused_vote_col(five, 1), fused_col),
                        mean(c, colour_col), mean(c, median_col(five)), mean(c, vote_col(five, 0)),
                        mean(c, vote_col(five, 1)));
        return 0;
    }
    std::printf("Every window, mean over the categories; the fused default rule's gain, with the category whose mean "
                "gains least:\n\n| window | colour | colour + cv::medianBlur | colour + vote, keep 4 | colour + vote, keep 1 "
                "| fused | fused + vote, keep 4 | fused + vote, keep 1 | keep 1's gain (least) |\n"
                "|---|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < window_count; ++k) {
        std::vector<double> m(column_count, 0.0);
        double least = 1.0;
        std::size_t least_at = 0;
        for (std::size_t c = 0; c < f1.size(); ++c) {
            for (int col = 0; col < column_count; ++col)
                m[static_cast<std::size_t>(col)] += mean(c, col) / static_cast<double>(f1.size());
            const double gain = mean(c, fused_vote_col(k, 1)) - mean(c, fused_col);
            if (gain < least) least = gain, least_at = c;
        }
        auto at = [&](int col) { return m[static_cast<std::size_t>(col)]; };
        std::printf("| %dx%d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %+.3f (%s %+.3f) |\n", windows[k], windows[k],
                    at(colour_col), at(median_col(k)), at(vote_col(k, 0)), at(vote_col(k, 1)), at(fused_col),
                    at(fused_vote_col(k, 0)), at(fused_vote_col(k, 1)), at(fused_vote_col(k, 1)) - at(fused_col),
                    o.categories[least_at].c_str(), least);
    }
    return 0;
}
