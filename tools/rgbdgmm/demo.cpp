// rgbdgmm demo: the built-in synthetic scenes through every backend and
// modality; backend agreement, an F1 table, frames/s, mosaics, F1 plots.
#include "cli.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "dispatch.hpp"
#include "pictures.hpp"

#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/io/synth.hpp>
#include <rgbdgmm/io/writer.hpp>
#include <rgbdgmm/opencv.hpp>
#include <rgbdgmm/synth/presets.hpp>
#include <rgbdgmm/synth/scene.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

namespace rgbdgmm_tool {

namespace io = rgbdgmm::io;
namespace eval = rgbdgmm::eval;
namespace synth = rgbdgmm::synth;

namespace {

/// One column of the tables: a modality, and for fused ones the rule.
struct Variant {
    Modality modality;
    std::string fusion;  ///< fused only
    std::string title;   ///< table and plot label
    std::string key;     ///< JSON key and folder name
};

/// RGB, D, RGB&D with the default rule, RGB&D with List 1 (the paper's rule)
/// when that is not the default, and the 4-channel mixture.
std::vector<Variant> demo_variants()
{
    const std::string best = default_fusion_name();
    std::vector<Variant> v{{Modality::rgb, "", "RGB", "rgb"},
                           {Modality::depth, "", "D", "depth"},
                           {Modality::fused, best, "RGB&D " + best, "fused"}};
    if (best != "list1") v.push_back({Modality::fused, "list1", "RGB&D list1", "fused_list1"});
    v.push_back({Modality::augmented, "", "RGB+D 4ch", "augmented"});
    return v;
}

struct DemoOptions {
    fs::path out = "rgbdgmm-demo";
    int width = 320, height = 240, frames = -1, mixtures = 5, mosaics = 4, threads = 0;
    std::vector<std::string> scenes;
    bool video = false, quiet = false;
};

std::vector<std::string> split(const std::string& s)
{
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

DemoOptions parse(int argc, char** argv)
{
    const Args a("demo", argc, argv, 2,
                 {{"out", true}, {"width", true}, {"height", true}, {"frames", true}, {"scenes", true},
                  {"mixtures", true}, {"mosaics", true}, {"threads", true}, {"video", false}, {"quiet", false}});
    DemoOptions o;
    o.out = a.str("out", o.out.string());
    if (o.out.empty()) throw UsageError("demo: --out needs a folder");
    o.width = a.integer("width", o.width, 16, 4096);
    o.height = a.integer("height", o.height, 16, 4096);
    o.frames = a.integer("frames", -1, 0, 100000);
    o.mixtures = a.integer("mixtures", 5, 1, 8);
    if (!rgbdgmm::is_any_mixture_count(o.mixtures))
        throw UsageError("demo: --mixtures " + std::to_string(o.mixtures) + ": this tool is built for " +
                         rgbdgmm::any_mixture_counts_text());
    o.mosaics = a.integer("mosaics", o.mosaics, 0, 1000);
    o.threads = a.integer("threads", 0, 0, 256);
    o.video = a.has("video");
    o.quiet = a.has("quiet");
    const std::vector<std::string> presets = synth::preset_names();
    const std::string scenes = a.str("scenes", "all");
    if (scenes == "all") {
        o.scenes = presets;
    } else {
        o.scenes = split(scenes);
        std::string names;
        for (const std::string& p : presets) names += (names.empty() ? "" : ", ") + p;
        for (const std::string& s : o.scenes)
            if (std::find(presets.begin(), presets.end(), s) == presets.end())
                throw UsageError("demo: --scenes: unknown scene '" + s + "' (scenes: all, " + names + ")");
        if (o.scenes.empty()) throw UsageError("demo: --scenes is empty");
    }
    return o;
}

struct SceneResult {
    std::string name;
    int frames = 0;
    int evaluated = 0;
    std::vector<double> f1;
};

bool same(const rgbdgmm::Plane<std::uint8_t>& a, const rgbdgmm::Plane<std::uint8_t>& b)
{
    return a.data.size() == b.data.size() &&
           (a.data.empty() || std::memcmp(a.data.data(), b.data.data(), a.data.size()) == 0);
}

}  // namespace

int run_demo(int argc, char** argv)
{
    for (int i = 2; i < argc; ++i)
        if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
            std::fputs(demo_help(), stdout);
            return 0;
        }
    const DemoOptions o = parse(argc, argv);
    const std::vector<Variant> variants = demo_variants();
    const int modality_count = static_cast<int>(variants.size());
    const Clock::time_point start = Clock::now();
    make_dir(o.out);

    // Backends: every one built in. One that cannot start here (no OpenCL
    // device, too many threads) is an error, reported at the end: the others
    // still run, but their agreement says nothing about the missing one.
    std::vector<std::string> backends;
    std::vector<std::string> failed;
    for (const std::string& b : built_backends()) {
        SegmenterSpec probe;
        probe.backend = b;
        probe.width = 16;
        probe.height = 16;
        probe.threads = o.threads;
        try {
            make_segmenter(probe);
            backends.push_back(b);
        } catch (const std::exception& e) {
            if (b == built_backends().front()) throw;  // the reference must run
            failed.push_back(b + " is built in but cannot start: " + e.what());
            std::fprintf(stderr, "rgbdgmm: demo: backend %s\n", failed.back().c_str());
        }
    }
    if (!o.quiet) {
        std::printf("rgbdgmm demo: %zu scenes at %dx%d, M = %d, fusion %s; backends:", o.scenes.size(), o.width,
                    o.height, o.mixtures, default_fusion_name().c_str());
        for (const std::string& b : backends) std::printf(" %s", b.c_str());
        std::printf("\n");
        std::fflush(stdout);
    }

    const std::size_t nb = backends.size();
    std::vector<std::vector<double>> seconds(nb, std::vector<double>(modality_count, 0.0));
    std::vector<std::vector<long long>> timed_frames(nb, std::vector<long long>(modality_count, 0));
    std::vector<std::string> disagreements;
    std::vector<SceneResult> results;
    double render_seconds = 0.0;

    for (const std::string& scene_name : o.scenes) {
        synth::SceneConfig cfg;
        cfg.preset = scene_name;
        cfg.width = o.width;
        cfg.height = o.height;
        cfg.registered = true;  // the front end takes registered depth
        const synth::SceneDescription desc = synth::make_preset(scene_name);
        // Each scene's whole script by default ("ordinary" switches its lights at 110 and 200).
        cfg.frames = o.frames > 0 ? o.frames : desc.default_frames;
        const synth::Scene scene(cfg, desc);
        const int n = scene.frame_count();
        const int first_scored = std::min(desc.warmup_frames, n / 2);
        const fs::path dir = o.out / scene_name;
        make_dir(dir);

        // segs[m][b]
        std::vector<std::vector<std::unique_ptr<AnySegmenter>>> segs(modality_count);
        for (int m = 0; m < modality_count; ++m)
            for (const std::string& b : backends) {
                SegmenterSpec spec;
                spec.backend = b;
                spec.modality = variants[static_cast<std::size_t>(m)].modality;
                spec.fusion = variants[static_cast<std::size_t>(m)].fusion;
                spec.mixtures = o.mixtures;
                spec.width = o.width;
                spec.height = o.height;
                spec.threads = o.threads;
                segs[static_cast<std::size_t>(m)].push_back(make_segmenter(spec));
            }
        std::vector<eval::SequenceEvaluator> evs;
        std::vector<Series> series;
        for (int m = 0; m < modality_count; ++m) {
            evs.emplace_back(o.width, o.height);
            evs.back().set_temporal_roi({first_scored, n - 1});
            series.push_back({variants[static_cast<std::size_t>(m)].title, series_colour(m), {}});
        }
        std::set<int> mosaic_frames;
        for (int k = 0; k < o.mosaics; ++k)
            mosaic_frames.insert(first_scored + static_cast<int>(static_cast<long long>(n - 1 - first_scored) * (k + 1) /
                                                                 (o.mosaics + 1)));
        std::unique_ptr<MosaicVideo> video;
        if (o.video) video = std::make_unique<MosaicVideo>(dir / "mosaic.avi");
        std::vector<long long> mismatched_frames(modality_count * nb, 0);

        Progress progress(scene_name, n, !o.quiet);
        for (int i = 0; i < n; ++i) {
            const Clock::time_point r0 = Clock::now();
            const synth::SyntheticFrame frame = scene.render(i);
            render_seconds += seconds_since(r0);
            const io::SyntheticMats mats = io::to_mats(frame);
            if (i == 0)
                for (eval::SequenceEvaluator& ev : evs) ev.set_roi(frame.roi);
            const rgbdgmm::Result* fused_result = nullptr;
            for (int m = 0; m < modality_count; ++m) {
                const rgbdgmm::Result* ref = nullptr;
                for (std::size_t b = 0; b < nb; ++b) {
                    const Clock::time_point t0 = Clock::now();
                    const rgbdgmm::Result& r = segs[static_cast<std::size_t>(m)][b]->apply(rgbdgmm::view(mats.colour), rgbdgmm::view(mats.depth));
                    seconds[b][static_cast<std::size_t>(m)] += seconds_since(t0);
                    ++timed_frames[b][static_cast<std::size_t>(m)];
                    if (b == 0) {
                        ref = &r;
                    } else if (!same(r.fused_mask, ref->fused_mask) || !same(r.colour_mask, ref->colour_mask) ||
                               !same(r.depth_mask, ref->depth_mask)) {
                        ++mismatched_frames[static_cast<std::size_t>(m) * nb + b];
                    }
                }
                const cv::Mat mask = binary_mask(ref->fused_mask);
                eval::SequenceEvaluator& ev = evs[static_cast<std::size_t>(m)];
                if (ev.add(i, mask.data, frame.ground_truth.data()))
                    series[static_cast<std::size_t>(m)].points.emplace_back(i, eval::ratios(ev.frames().back().counts).f1);
                if (variants[static_cast<std::size_t>(m)].modality == Modality::fused && !fused_result) fused_result = ref;
            }
            if (mosaic_frames.count(i) || video) {
                MosaicInputs mi;
                mi.title = scene_name + "  frame " + std::to_string(i) + "  (M = " + std::to_string(o.mixtures) +
                           ", fusion " + default_fusion_name() + ")";
                mi.colour = mats.colour;
                mi.depth = mats.depth;
                mi.colour_mask = rgbdgmm::to_mat(fused_result->colour_mask);
                mi.depth_mask = rgbdgmm::to_mat(fused_result->depth_mask);
                mi.fused_mask = rgbdgmm::to_mat(fused_result->fused_mask);
                mi.fused_label = "fused mask (" + default_fusion_name() + ")";
                mi.ground_truth = mats.ground_truth;
                mi.roi = mats.roi;
                const cv::Mat img = mosaic(mi);
                if (mosaic_frames.count(i)) write_png(dir / io::detail::numbered("mosaic", i, ".png"), img);
                if (video) video->write(img);
            }
            progress.update(i + 1);
        }
        progress.finish();
        if (video) video->close();

        // Agreement: masks on every frame, and the whole model at the end.
        for (int m = 0; m < modality_count; ++m)
            for (std::size_t b = 1; b < nb; ++b) {
                const long long bad = mismatched_frames[static_cast<std::size_t>(m) * nb + b];
                const bool state_same = segs[static_cast<std::size_t>(m)][b]->state() == segs[static_cast<std::size_t>(m)][0]->state();
                if (bad > 0 || !state_same)
                    disagreements.push_back(scene_name + " " + variants[static_cast<std::size_t>(m)].title + ": " +
                                            backends[b] + " differs from " + backends[0] + " on " +
                                            std::to_string(bad) + " of " + std::to_string(n) + " frames' masks" +
                                            (state_same ? "" : ", and in the final model state"));
            }

        SceneResult sr;
        sr.name = scene_name;
        sr.frames = n;
        sr.evaluated = static_cast<int>(evs[0].frames().size());
        for (int m = 0; m < modality_count; ++m) {
            const Variant& v = variants[static_cast<std::size_t>(m)];
            sr.f1.push_back(evs[static_cast<std::size_t>(m)].summary().f1);
            eval::write_metrics(dir / v.key, evs[static_cast<std::size_t>(m)], scene_name + " " + v.title);
        }
        write_png(dir / "f1.png", f1_plot("F1 per frame: " + scene_name + " (" + std::to_string(o.width) + "x" +
                                              std::to_string(o.height) + ", M = " + std::to_string(o.mixtures) + ")",
                                          series));
        results.push_back(sr);
        if (!o.quiet) {
            std::printf("%-18s %4d frames  F1", scene_name.c_str(), n);
            for (int m = 0; m < modality_count; ++m)
                std::printf("  %s %s", variants[static_cast<std::size_t>(m)].title.c_str(), fixed3(sr.f1[static_cast<std::size_t>(m)]).c_str());
            std::printf("\n");
            std::fflush(stdout);
        }
    }

    // The tables: printed, and written as results.md and results.json.
    std::ostringstream md;
    md << "F1 per scene and modality (" << o.width << "x" << o.height << ", M = " << o.mixtures << ", fusion "
       << default_fusion_name() << "; frames from each scene's warm-up on):\n\n";
    auto column_width = [](const Variant& v) { return std::max<std::size_t>(v.title.size(), 6); };
    auto header = [&](const char* first, int first_width, bool frames_column) {
        md << "| " << std::string(first) << std::string(static_cast<std::size_t>(first_width) - std::strlen(first), ' ')
           << (frames_column ? " | frames" : "");
        for (const Variant& v : variants)
            md << " | " << std::string(column_width(v) - v.title.size(), ' ') << v.title;
        md << " |\n|" << std::string(static_cast<std::size_t>(first_width) + 2, '-') << (frames_column ? "|-------:" : "");
        for (const Variant& v : variants) md << "|" << std::string(column_width(v) + 1, '-') << ":";
        md << "|\n";
    };
    auto cell = [&](const std::string& text, const Variant& v) {
        const std::size_t w = std::max(column_width(v), text.size());
        md << " | " << std::string(w - text.size(), ' ') << text;
    };
    auto pad = [](const std::string& t, std::size_t w) { return t + std::string(w > t.size() ? w - t.size() : 0, ' '); };
    header("scene", 18, true);
    for (const SceneResult& r : results) {
        md << "| " << pad(r.name, 18) << " | " << std::string(6 - std::min<std::size_t>(6, std::to_string(r.frames).size()), ' ')
           << r.frames;
        for (int m = 0; m < modality_count; ++m) cell(fixed3(r.f1[static_cast<std::size_t>(m)]), variants[static_cast<std::size_t>(m)]);
        md << " |\n";
    }
    if (results.size() > 1) {
        md << "| " << pad("mean", 18) << " |       ";
        for (int m = 0; m < modality_count; ++m) {
            std::vector<eval::Ratios> rs;
            for (const SceneResult& r : results) {
                eval::Ratios x;
                x.f1 = r.f1[static_cast<std::size_t>(m)];
                rs.push_back(x);
            }
            cell(fixed3(eval::mean_of(rs).f1), variants[static_cast<std::size_t>(m)]);
        }
        md << " |\n";
    }
    md << "\nFrames per second (segmentation only, " << o.width << "x" << o.height << "):\n\n";
    header("backend", 8, false);
    std::ostringstream js;
    js << "{\n  \"schema\": \"rgbdgmm.demo/1\",\n  \"width\": " << o.width << ",\n  \"height\": " << o.height
       << ",\n  \"mixtures\": " << o.mixtures << ",\n  \"fusion\": " << json_string(default_fusion_name())
       << ",\n  \"columns\": {";
    for (int m = 0; m < modality_count; ++m) {
        const Variant& v = variants[static_cast<std::size_t>(m)];
        js << (m ? ", " : "") << json_string(v.key) << ": {\"modality\": " << json_string(to_string(v.modality))
           << ", \"fusion\": " << json_string(v.fusion) << "}";
    }
    js << "},\n  \"scenes\": [";
    for (std::size_t i = 0; i < results.size(); ++i) {
        const SceneResult& r = results[i];
        js << (i ? "," : "") << "\n    {\"scene\": " << json_string(r.name) << ", \"frames\": " << r.frames
           << ", \"frames_evaluated\": " << r.evaluated << ", \"f1\": {";
        for (int m = 0; m < modality_count; ++m)
            js << (m ? ", " : "") << json_string(variants[static_cast<std::size_t>(m)].key) << ": "
               << json_number(r.f1[static_cast<std::size_t>(m)]);
        js << "}}";
    }
    js << "\n  ],\n  \"fps\": {";
    for (std::size_t b = 0; b < nb; ++b) {
        js << (b ? "," : "") << "\n    " << json_string(backends[b]) << ": {";
        md << "| " << pad(backends[b], 8);
        for (int m = 0; m < modality_count; ++m) {
            const double sec = seconds[b][static_cast<std::size_t>(m)];
            const double fps = sec > 0.0 ? static_cast<double>(timed_frames[b][static_cast<std::size_t>(m)]) / sec : 0.0;
            js << (m ? ", " : "") << json_string(variants[static_cast<std::size_t>(m)].key) << ": " << json_number(fps);
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.0f", fps);
            cell(buf, variants[static_cast<std::size_t>(m)]);
        }
        js << "}";
        md << " |\n";
    }
    const bool agree = disagreements.empty() && failed.empty();
    js << "\n  },\n  \"backends_agree\": " << (agree ? "true" : "false") << ",\n  \"disagreements\": [";
    for (std::size_t i = 0; i < disagreements.size(); ++i) js << (i ? ", " : "") << json_string(disagreements[i]);
    js << "],\n  \"failed_backends\": [";
    for (std::size_t i = 0; i < failed.size(); ++i) js << (i ? ", " : "") << json_string(failed[i]);
    js << "]\n}\n";
    if (nb > 1 || !failed.empty()) {
        md << "\nBackends agree (masks memcmp-equal on every frame, equal final state): " << (agree ? "yes" : "NO") << "\n";
        for (const std::string& d : disagreements) md << "  - " << d << "\n";
        for (const std::string& f : failed) md << "  - " << f << "\n";
    } else {
        md << "\nOnly the scalar backend is built: no agreement to check.\n";
    }
    write_text(o.out / "results.md", md.str());
    write_text(o.out / "results.json", js.str());

    const double total = seconds_since(start);
    std::printf("\n%s\n", md.str().c_str());
    std::printf("Total %.1f s (scene rendering %.1f s).\n", total, render_seconds);
    std::printf("Pictures: %s/<scene>/mosaic%%06d.png (%d per scene) and %s/<scene>/f1.png%s\n", o.out.c_str(), o.mosaics,
                o.out.c_str(), o.video ? ", videos <scene>/mosaic.avi" : "");
    std::printf("Tables: %s/results.md, %s/results.json; metrics: %s/<scene>/<modality>/metrics.json\n", o.out.c_str(),
                o.out.c_str(), o.out.c_str());
    for (const std::string& d : disagreements) std::fprintf(stderr, "rgbdgmm: demo: backends disagree: %s\n", d.c_str());
    for (const std::string& f : failed) std::fprintf(stderr, "rgbdgmm: demo: backend %s\n", f.c_str());
    if (!disagreements.empty()) return 3;
    return failed.empty() ? 0 : 1;
}

}  // namespace rgbdgmm_tool
