// fusion_study: F1 per built-in scene and modality for each fusion policy.
//
//   fusion_study [--width 320] [--height 240] [--frames N] [--scenes a,b,...]
//                [--seeds N [--first-seed K] [--categories a,b,...] [--per-seed]]
//                [--per-frame]
//                [--depth-tb X] [--depth-var-init X] [--depth-var-min X]
//                [--depth-var-max X] [--depth-noise X] [--spatial K]
//
// Without --seeds it runs the built-in presets; with --seeds N, the
// randomised family (synth/family.hpp) instead: every category from seeds
// K..K+N-1 (K = 1 unless given), reported per category as the mean and the worst case over seeds,
// with each rule's gap to the better modality (F1 - max(RGB, D));
// --per-seed also lists every seed's F1 on stderr.
// Each scene is rendered with depth registered to the colour camera and run
// through the scalar backend: one Segmenter per fused policy (List 1, veto,
// margin, chroma) and one with the 4-channel augmented mixture. RGB and D are the
// colour and depth masks (the same in every fused segmenter). F1 comes from
// confusion counts summed over the frames after the preset's warm-up, against
// the ground truth in the colour frame (CDnet labels: shadow counts as
// background, the unknown band and outside the ROI are not counted).
// --per-frame adds, for the paper's two scenes, how per-frame F1 is spread
// (the paper plots F1 frame by frame). The --depth-* options override the
// depth mixture's defaults, to check them. The fused columns are the rules'
// per-pixel answers: the spatial stage is off unless --spatial K gives its
// window (examples/spatial_study measures the stage itself).
#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/fusion.hpp>
#include <rgbdgmm/rgbdgmm.hpp>
#include <rgbdgmm/synth/synth.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using List1Policy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::Hysteresis<3>>;
using VetoPolicy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::VetoFusion>;
using MarginPolicy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::MarginFusion>;
using ChromaPolicy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::ChromaFusion>;
using AugmentedPolicy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::AugmentedBgrd, rgbdgmm::Depth16>;

// Column order of every table.
const char* const columns[] = {"RGB", "D", "4-ch", "list1", "veto", "margin", "chroma"};
constexpr int column_count = 7;
constexpr int first_rule = 3;  // columns from here on are fusion rules

struct Options {
    int width = 320;
    int height = 240;
    int frames = 0;
    bool per_frame = false;
    std::vector<std::string> scenes = rgbdgmm::synth::preset_names();
    int seeds = 0;  // > 0: the randomised family
    int first_seed = 1;
    bool per_seed = false;
    std::vector<std::string> categories = rgbdgmm::synth::family_categories();
    rgbdgmm::Params params = per_pixel();
    static rgbdgmm::Params per_pixel()
    {
        rgbdgmm::Params p;
        p.spatialWindow = 1;
        return p;
    }
};

std::vector<std::string> split(const std::string& s)
{
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

Options parse(int argc, char** argv)
{
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
            return argv[++i];
        };
        if (a == "--width") o.width = std::stoi(value());
        else if (a == "--height") o.height = std::stoi(value());
        else if (a == "--frames") o.frames = std::stoi(value());
        else if (a == "--scenes") o.scenes = split(value());
        else if (a == "--per-frame") o.per_frame = true;
        else if (a == "--seeds") o.seeds = std::stoi(value());
        else if (a == "--per-seed") o.per_seed = true;
        else if (a == "--first-seed") o.first_seed = std::stoi(value());
        else if (a == "--categories") o.categories = split(value());
        else if (a == "--depth-tb") o.params.depth.varThreshold = std::stod(value());
        else if (a == "--depth-var-init") o.params.depth.varInit = std::stod(value());
        else if (a == "--depth-var-min") o.params.depth.varMin = std::stod(value());
        else if (a == "--depth-var-max") o.params.depth.varMax = std::stod(value());
        else if (a == "--depth-noise") o.params.depth.noiseCoefficient = std::stod(value());
        else if (a == "--spatial") o.params.spatialWindow = std::stoi(value());
        else throw std::invalid_argument("unknown option " + a);
    }
    return o;
}

// Per-frame F1 of an evaluator, leaving out frames where it is undefined.
std::vector<double> frame_f1(const rgbdgmm::eval::SequenceEvaluator& e)
{
    std::vector<double> out;
    for (const rgbdgmm::eval::FrameResult& f : e.frames()) {
        const double v = rgbdgmm::eval::ratios(f.counts).f1;
        if (!std::isnan(v)) out.push_back(v);
    }
    return out;
}

double share_at_least(const std::vector<double>& v, double t)
{
    if (v.empty()) return std::nan("");
    const auto n = std::count_if(v.begin(), v.end(), [t](double x) { return x >= t; });
    return static_cast<double>(n) / static_cast<double>(v.size());
}

double median(std::vector<double> v)
{
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct SceneResult {
    std::string name;
    int frames = 0, first = 0;
    std::vector<rgbdgmm::eval::SequenceEvaluator> eval;  // one per column
};

SceneResult run_scene(const std::string& name, rgbdgmm::synth::SceneDescription description, std::uint64_t seed,
                      const Options& o)
{
    rgbdgmm::synth::SceneConfig cfg;
    cfg.preset = name;
    cfg.width = o.width;
    cfg.height = o.height;
    cfg.frames = o.frames;
    cfg.registered = true;
    cfg.seed = seed;
    rgbdgmm::synth::Scene scene(cfg, std::move(description));
    const int w = scene.width(), h = scene.height();

    rgbdgmm::Segmenter<List1Policy, rgbdgmm::ScalarBackend> list1(w, h, o.params);
    rgbdgmm::Segmenter<VetoPolicy, rgbdgmm::ScalarBackend> veto(w, h, o.params);
    rgbdgmm::Segmenter<MarginPolicy, rgbdgmm::ScalarBackend> margin(w, h, o.params);
    rgbdgmm::Segmenter<ChromaPolicy, rgbdgmm::ScalarBackend> chroma(w, h, o.params);
    rgbdgmm::Segmenter<AugmentedPolicy, rgbdgmm::ScalarBackend> augmented(w, h, o.params);

    SceneResult r;
    r.name = name;
    r.frames = scene.frame_count();
    r.first = scene.description().warmup_frames;
    rgbdgmm::eval::TemporalRoi troi;
    troi.first = r.first;
    for (int c = 0; c < column_count; ++c) {
        r.eval.emplace_back(w, h);
        r.eval.back().set_temporal_roi(troi);
    }
    for (int i = 0; i < scene.frame_count(); ++i) {
        const rgbdgmm::synth::SyntheticFrame f = scene.render(i);
        if (i == 0)
            for (auto& e : r.eval) e.set_roi(f.roi);
        const rgbdgmm::ImageView colour = rgbdgmm::ImageView::bgr8(f.bgr.data(), w, h);
        const rgbdgmm::ImageView depth = rgbdgmm::ImageView::depth16(f.depth_mm.data(), w, h);
        const rgbdgmm::Result& a = list1.apply(colour, depth);
        r.eval[0].add(i, a.colour_mask.data, f.ground_truth);
        r.eval[1].add(i, a.depth_mask.data, f.ground_truth);
        r.eval[3].add(i, a.fused_mask.data, f.ground_truth);
        r.eval[2].add(i, augmented.apply(colour, depth).fused_mask.data, f.ground_truth);
        r.eval[4].add(i, veto.apply(colour, depth).fused_mask.data, f.ground_truth);
        r.eval[5].add(i, margin.apply(colour, depth).fused_mask.data, f.ground_truth);
        r.eval[6].add(i, chroma.apply(colour, depth).fused_mask.data, f.ground_truth);
    }
    return r;
}

// F1 as 2 TP / (2 TP + FP + FN): 0 for a detector that finds nothing of
// foreground there is (where precision is undefined), 1 where there was
// nothing to find and nothing was claimed.
std::vector<double> scores(const SceneResult& r)
{
    std::vector<double> f1;
    for (const auto& e : r.eval) {
        const rgbdgmm::eval::Counts& c = e.total();
        const double denominator = static_cast<double>(2 * c.tp + c.fp + c.fn);
        f1.push_back(denominator == 0.0 ? 1.0 : static_cast<double>(2 * c.tp) / denominator);
    }
    return f1;
}

void print_cell(double v, bool bold)
{
    if (bold) std::printf(" **%.3f** |", v);
    else std::printf(" %.3f |", v);
}

void print_header(const Options& o, const char* counted)
{
    const rgbdgmm::MixtureParams& d = o.params.depth;
    std::printf("F1 at %dx%d, scalar backend, depth registered; %s.\nDepth mixture: Tb %g, varInit %g, varMin %g, "
                "varMax %g, noiseCoefficient %g.\n\n",
                o.width, o.height, counted, d.varThreshold, d.varInit, d.varMin, d.varMax, d.noiseCoefficient);
}

// The randomised family: per category, each column's mean and worst case
// over the seeds, then each rule's gap to the better modality: the mean's
// (mean F1 - max(mean RGB, mean D)) and the worst seed's (min over seeds of
// F1 - max(RGB, D) on that seed).
int run_family(const Options& o, std::chrono::steady_clock::time_point start)
{
    struct Category {
        std::string name;
        std::vector<std::vector<double>> f1;  // per seed, per column
    };
    std::vector<Category> cats;
    for (const std::string& c : o.categories) {
        Category cat{c, {}};
        for (int seed = o.first_seed; seed < o.first_seed + o.seeds; ++seed) {
            try {
                const auto s = static_cast<std::uint64_t>(seed);
                cat.f1.push_back(scores(run_scene(c, rgbdgmm::synth::make_family_scene(c, s), s, o)));
                if (o.per_seed) {
                    std::fprintf(stderr, "%s#%d", c.c_str(), seed);
                    for (double v : cat.f1.back()) std::fprintf(stderr, " %.3f", v);
                    std::fprintf(stderr, "\n");
                }
            } catch (const std::exception& e) {
                std::fprintf(stderr, "fusion_study: %s: %s\n", c.c_str(), e.what());
                return 1;
            }
        }
        std::fprintf(stderr, "%s done\n", c.c_str());
        cats.push_back(std::move(cat));
    }
    char counted[160];
    std::snprintf(counted, sizeof counted, "randomised family, seeds %d-%d per category; mean / worst seed",
                  o.first_seed, o.first_seed + o.seeds - 1);
    print_header(o, counted);
    std::printf("| category |");
    for (const char* c : columns) std::printf(" %s |", c);
    for (int c = first_rule; c < column_count; ++c) std::printf(" %s gap mean / worst |", columns[c]);
    std::printf("\n|---|");
    for (int c = 0; c < column_count + (column_count - first_rule); ++c) std::printf("---|");
    std::printf("\n");
    double total[column_count] = {};
    for (const Category& cat : cats) {
        std::printf("| %s |", cat.name.c_str());
        double mean[column_count] = {};
        for (int c = 0; c < column_count; ++c) {
            double worst = 1.0;
            for (const auto& seed : cat.f1) {
                mean[c] += seed[static_cast<std::size_t>(c)] / static_cast<double>(cat.f1.size());
                worst = std::min(worst, seed[static_cast<std::size_t>(c)]);
            }
            total[c] += mean[c] / static_cast<double>(cats.size());
            std::printf(" %.3f / %.3f |", mean[c], worst);
        }
        for (int c = first_rule; c < column_count; ++c) {
            double worst_gap = 1.0;
            for (const auto& seed : cat.f1)
                worst_gap = std::min(worst_gap, seed[static_cast<std::size_t>(c)] - std::max(seed[0], seed[1]));
            std::printf(" %+.3f / %+.3f |", mean[c] - std::max(mean[0], mean[1]), worst_gap);
        }
        std::printf("\n");
    }
    std::printf("| mean |");
    for (int c = 0; c < column_count; ++c) std::printf(" %.3f |", total[c]);
    std::printf("\n");
    std::fprintf(stderr, "%.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    Options o;
    try {
        o = parse(argc, argv);
        rgbdgmm::validate(o.params);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fusion_study: %s\n", e.what());
        return 2;
    }
    const auto start = std::chrono::steady_clock::now();
    if (o.seeds > 0) return run_family(o, start);
    std::vector<SceneResult> results;
    for (const std::string& s : o.scenes) {
        try {
            results.push_back(run_scene(s, rgbdgmm::synth::make_preset(s), 1, o));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "fusion_study: %s: %s\n", s.c_str(), e.what());
            return 1;
        }
        std::fprintf(stderr, "%s done\n", s.c_str());
    }
    print_header(o, "counts summed over the frames after each preset's warm-up");
    std::printf("| scene | frames (evaluated) |");
    for (const char* c : columns) std::printf(" %s |", c);
    std::printf("\n|---|---|");
    for (int c = 0; c < column_count; ++c) std::printf("---|");
    std::printf("\n");
    double sum[column_count] = {};
    for (const SceneResult& r : results) {
        std::printf("| %s | %d (%d-%d) |", r.name.c_str(), r.frames, r.first, r.frames - 1);
        const std::vector<double> f1 = scores(r);
        const double best = *std::max_element(f1.begin() + first_rule, f1.end());
        for (int c = 0; c < column_count; ++c) {
            sum[c] += f1[static_cast<std::size_t>(c)];
            print_cell(f1[static_cast<std::size_t>(c)], c >= first_rule && f1[static_cast<std::size_t>(c)] == best);
        }
        std::printf("\n");
    }
    std::printf("| mean | |");
    for (int c = 0; c < column_count; ++c) std::printf(" %.3f |", sum[c] / static_cast<double>(results.size()));
    std::printf("\n");

    if (o.per_frame) {
        std::printf("\nPer-frame F1 (frames where it is defined): median; share of frames >= 0.97 / 0.90 / 0.80; "
                    "minimum.\n\n| scene | modality | median | >= 0.97 | >= 0.90 | >= 0.80 | min |\n|---|---|---|---|---|---|---|\n");
        for (const SceneResult& r : results) {
            if (r.name != "ordinary" && r.name != "challenging") continue;
            for (int c = 0; c < column_count; ++c) {
                const std::vector<double> v = frame_f1(r.eval[static_cast<std::size_t>(c)]);
                std::printf("| %s | %s | %.3f | %.2f | %.2f | %.2f | %.3f |\n", r.name.c_str(), columns[c], median(v),
                            share_at_least(v, 0.97), share_at_least(v, 0.90), share_at_least(v, 0.80),
                            v.empty() ? std::nan("") : *std::min_element(v.begin(), v.end()));
            }
        }
    }
    std::fprintf(stderr, "%.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return 0;
}
