// rgbdgmm segment: a dataset folder or video through one segmenter; masks,
// pictures, metrics and timing.
#include "cli.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "dispatch.hpp"
#include "params_file.hpp"
#include "pictures.hpp"

#include <rgbdgmm/calibration.hpp>
#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/file_check.hpp>
#include <rgbdgmm/io/sequence.hpp>
#include <rgbdgmm/io/writer.hpp>
#include <rgbdgmm/opencv.hpp>
#include <rgbdgmm/opencv/calibration.hpp>
#include <rgbdgmm/state.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <vector>

namespace rgbdgmm_tool {

namespace io = rgbdgmm::io;
namespace eval = rgbdgmm::eval;

namespace {

struct SegmentOptions {
    fs::path input, out;
    SegmenterSpec spec;
    int max_frames = 0;
    std::string calibration, params_file, dump_state, video;
    int mosaic_every = 0;
    bool no_write = false, quiet = false;
    bool modality_given = false, fusion_given = false;
    int spatial = 0;       ///< --spatial, 0 = not given (the parameters' spatialWindow)
    int spatial_keep = 0;  ///< --spatial-keep, 0 = not given (the parameters' spatialKeep)
    std::string ground_truth = "auto";
};

SegmentOptions parse(int argc, char** argv)
{
    const Args a("segment", argc, argv, 2,
                 {{"input", true}, {"out", true}, {"backend", true}, {"modality", true}, {"mixtures", true},
                  {"fusion", true}, {"calibration", true}, {"params", true}, {"frames", true}, {"dump-state", true},
                  {"no-write", false}, {"quiet", false}, {"mosaics", true}, {"video", true}, {"threads", true}, {"ground-truth", true},
                  {"spatial", true}, {"spatial-keep", true}});
    SegmentOptions o;
    o.input = a.required("input");
    o.out = a.required("out");
    try {
        o.spec.backend = parse_backend(a.str("backend", "scalar"));
        o.spec.modality = parse_modality(a.str("modality", "fused"));
        o.modality_given = a.has("modality");
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("segment: ") + e.what());
    }
    o.spec.mixtures = a.integer("mixtures", 5, 1, 8);
    if (!rgbdgmm::is_any_mixture_count(o.spec.mixtures))
        throw UsageError("segment: --mixtures " + std::to_string(o.spec.mixtures) + ": this tool is built for " +
                         rgbdgmm::any_mixture_counts_text());
    o.spec.fusion = a.str("fusion", default_fusion_name());
    o.fusion_given = a.has("fusion");
    const std::vector<std::string> rules = fusion_names();
    if (std::find(rules.begin(), rules.end(), o.spec.fusion) == rules.end()) {
        std::string names;
        for (const std::string& r : rules) names += (names.empty() ? "" : ", ") + r;
        throw UsageError("segment: --fusion '" + o.spec.fusion + "': expected one of " + names);
    }
    o.spec.threads = a.integer("threads", 0, 0, 256);
    if (a.has("spatial")) {
        o.spatial = a.integer("spatial", 1, 1, RGBDGMM_SPATIAL_MAX_WINDOW);
        if (o.spatial % 2 == 0)
            throw UsageError("segment: --spatial " + std::to_string(o.spatial) + ": expected an odd window size (1 = off)");
    }
    o.spatial_keep = a.integer("spatial-keep", 0, 1, 7);
    o.max_frames = a.integer("frames", 0, 1, 1 << 30);
    o.calibration = a.str("calibration");
    o.params_file = a.str("params");
    o.dump_state = a.str("dump-state");
    o.video = a.str("video");
    o.mosaic_every = a.integer("mosaics", 0, 0, 1 << 30);
    o.no_write = a.has("no-write");
    o.quiet = a.has("quiet");
    o.ground_truth = a.str("ground-truth", "auto");
    // An empty value would otherwise read as the option left out.
    for (const char* option : {"calibration", "params", "dump-state"})
        if (a.has(option) && a.str(option).empty()) throw UsageError(std::string("segment: --") + option + " needs a file");
    return o;
}

/// The calibration in `path`, checked against the input's frame sizes.
rgbdgmm::Calibration load_calibration(const std::string& path, const io::Sequence& seq)
{
    rgbdgmm::Calibration c;  // read_calibration names a folder, a device or a missing file itself
    try {
        c = rgbdgmm::read_calibration(path);
    } catch (const std::exception& e) {
        throw UsageError("segment: --calibration " + path + ": " + e.what());
    }
    if (c.depth_unit_mm != 1.0)
        throw UsageError("segment: --calibration " + path + ": depth_unit_mm is " + std::to_string(c.depth_unit_mm) +
                         "; the readers deliver millimetres, so it must be 1");
    auto check = [&](const rgbdgmm::Intrinsics& in, cv::Size size, const char* what) {
        if (in.width != size.width || in.height != size.height)
            throw UsageError("segment: --calibration " + path + ": " + what + " camera calibrated for " +
                             std::to_string(in.width) + "x" + std::to_string(in.height) + " but the input's " + what +
                             " frames are " + std::to_string(size.width) + "x" + std::to_string(size.height));
    };
    check(c.colour, seq.size(), "colour");
    if (seq.has_depth()) check(c.depth, seq.depth_size(), "depth");
    return c;
}

/// Refuses a --dump-state path that cannot be written before any work is
/// done: a folder or device, a missing folder, or one where no file can be
/// created (checked by creating and removing a probe next to it).
void check_dump_path(const fs::path& path)
{
    const std::string what = "segment: --dump-state " + path.string() + ": ";
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (fs::is_directory(st)) throw UsageError(what + "is a folder; expected a file name");
    if (fs::exists(st) && !fs::is_regular_file(st))
        throw UsageError(what + "exists and is not a regular file (" + rgbdgmm::detail::file_kind(st) + ")");
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec)) throw UsageError(what + "folder " + dir.string() + " does not exist");
    fs::path probe = path;
    probe += ".probe" + std::to_string(::getpid());
    bool ok;
    {
        std::ofstream f(probe, std::ios::binary);
        ok = f && f.put('\0') && f.flush();
    }
    fs::remove(probe, ec);
    if (!ok) throw UsageError(what + "cannot create a file in " + dir.string());
}

/// Frame i; a frame that cannot be read is bad input (exit 2) wherever it is.
io::FrameData read_frame(io::Sequence& seq, int i)
{
    try {
        return seq.read(i);
    } catch (const std::exception& e) {
        throw UsageError(std::string("segment: ") + e.what());
    }
}

struct F1Track {
    std::optional<eval::SequenceEvaluator> ev;
    Series series;
};

}  // namespace

int run_segment(int argc, char** argv)
{
    for (int i = 2; i < argc; ++i)
        if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
            std::fputs(segment_help(), stdout);
            return 0;
        }
    SegmentOptions o = parse(argc, argv);
    if (!o.params_file.empty()) o.spec.params = read_params_file(o.params_file);
    if (o.spatial != 0) o.spec.params.spatialWindow = o.spatial;
    if (o.spatial_keep != 0) o.spec.params.spatialKeep = o.spatial_keep;

    std::error_code ec;
    if (!fs::exists(o.input, ec)) throw UsageError("segment: --input " + o.input.string() + ": no such file or folder");
    std::unique_ptr<io::Sequence> seq;
    try {
        io::ReadOptions read_options;
        read_options.allow_depth_size_mismatch = !o.calibration.empty();  // the calibration says how they relate
        seq = io::open_sequence(o.input, read_options);
    } catch (const std::exception& e) {
        throw UsageError(std::string("segment: ") + e.what());
    }
    if (!o.modality_given && !seq->has_depth()) o.spec.modality = Modality::rgb;
    if (needs_depth(o.spec.modality) && !seq->has_depth())
        throw UsageError("segment: --modality " + std::string(to_string(o.spec.modality)) + " needs depth, and " +
                         o.input.string() + " (" + seq->kind() + ") has none; use --modality rgb");
    if (o.fusion_given && o.spec.modality != Modality::fused)
        throw UsageError("segment: --fusion applies to --modality fused only, and the modality is " +
                         std::string(to_string(o.spec.modality)) +
                         (o.modality_given ? "" : " (the input has no depth)") + "; drop --fusion or use --modality fused");
    if (!o.dump_state.empty()) check_dump_path(o.dump_state);
    if (!o.calibration.empty()) o.spec.calibration = load_calibration(o.calibration, *seq);

    const int frames = o.max_frames > 0 ? std::min(o.max_frames, seq->frame_count()) : seq->frame_count();
    o.spec.width = seq->size().width;
    o.spec.height = seq->size().height;
    std::unique_ptr<AnySegmenter> seg = make_segmenter(o.spec);
    make_dir(o.out);

    // Ground truth: the final mask, and in fused mode each stream's own.
    const bool with_gt = seq->ground_truth_count() > 0;
    eval::EvalOptions eval_options;
    if (with_gt) eval_options.ground_truth = ground_truth_rule(o.ground_truth, *seq);
    const bool fused = o.spec.modality == Modality::fused;
    const cv::Mat roi = seq->roi();
    std::vector<F1Track> tracks;
    auto add_track = [&](const std::string& name, int colour_index) {
        F1Track t;
        if (with_gt) t.ev.emplace(io::make_evaluator(*seq, eval_options));
        t.series = Series{name, series_colour(colour_index), {}};
        tracks.push_back(std::move(t));
    };
    // tracks[0] is always the written mask.
    switch (o.spec.modality) {
    case Modality::rgb: add_track("RGB", 0); break;
    case Modality::depth: add_track("D", 1); break;
    case Modality::fused: add_track("RGB&D (" + o.spec.fusion + ")", 2); add_track("RGB", 0); add_track("D", 1); break;
    case Modality::augmented: add_track("RGB+D 4-channel", 3); break;
    }
    auto score = [&](const io::FrameData& f, const rgbdgmm::Result& r) {
        if (!with_gt || f.ground_truth.empty()) return;
        const rgbdgmm::Plane<std::uint8_t>* masks[3] = {&r.fused_mask, &r.colour_mask, &r.depth_mask_in_colour_frame()};
        for (std::size_t k = 0; k < tracks.size(); ++k) {
            const cv::Mat m = binary_mask(*masks[k]);
            if (io::evaluate_frame(*tracks[k].ev, f, m))
                tracks[k].series.points.emplace_back(f.number, eval::ratios(tracks[k].ev->frames().back().counts).f1);
        }
    };

    const fs::path mosaic_dir = o.out / "mosaics";
    std::unique_ptr<MosaicVideo> video;
    if (!o.video.empty()) video = std::make_unique<MosaicVideo>(o.video);
    auto pictures = [&](const io::FrameData& f, const rgbdgmm::Result& r) {
        const bool this_mosaic = o.mosaic_every > 0 && f.index % o.mosaic_every == 0;
        if (!this_mosaic && !video) return;
        MosaicInputs m;
        m.title = o.input.filename().string() + "  frame " + std::to_string(f.number) + "  " + seg->description();
        m.colour = f.colour;
        m.depth = f.depth;
        if (!r.colour_mask.empty()) m.colour_mask = rgbdgmm::to_mat(r.colour_mask);
        if (!r.depth_mask.empty()) m.depth_mask = rgbdgmm::to_mat(r.depth_mask_in_colour_frame());
        m.fused_mask = rgbdgmm::to_mat(r.fused_mask);
        m.fused_label = fused ? "fused mask (" + o.spec.fusion + ")" : "output mask";
        m.ground_truth = f.ground_truth;
        m.roi = roi;
        const cv::Mat img = mosaic(m);
        if (this_mosaic) {
            make_dir(mosaic_dir);
            write_png(mosaic_dir / io::detail::numbered("mosaic", f.number, ".png"), img);
        }
        if (video) video->write(img);
    };

    double seconds = 0.0;
    Progress progress("segment", frames, !o.quiet);
    if (o.no_write) {
        // Everything in memory first, so the timed loop touches no disk.
        std::vector<io::FrameData> all;
        all.reserve(static_cast<std::size_t>(frames));
        for (int i = 0; i < frames; ++i) all.push_back(read_frame(*seq, i));
        for (int i = 0; i < frames; ++i) {
            const Clock::time_point t0 = Clock::now();
            const rgbdgmm::Result& r = seg->apply(rgbdgmm::view(all[static_cast<std::size_t>(i)].colour),
                                                  rgbdgmm::view(all[static_cast<std::size_t>(i)].depth));
            seconds += seconds_since(t0);
            score(all[static_cast<std::size_t>(i)], r);
            pictures(all[static_cast<std::size_t>(i)], r);
            progress.update(i + 1);
        }
    } else {
        for (int i = 0; i < frames; ++i) {
            const io::FrameData f = read_frame(*seq, i);
            const Clock::time_point t0 = Clock::now();
            const rgbdgmm::Result& r = seg->apply(rgbdgmm::view(f.colour), rgbdgmm::view(f.depth));
            seconds += seconds_since(t0);
            io::write_mask(o.out, f.number, binary_mask(r.fused_mask));
            score(f, r);
            pictures(f, r);
            progress.update(i + 1);
        }
    }
    progress.finish();
    if (video) video->close();

    if (with_gt) {
        std::vector<Series> series;
        for (const F1Track& t : tracks) series.push_back(t.series);
        write_png(o.out / "f1.png", f1_plot("F1 per frame: " + o.input.filename().string(), series));
        eval::write_metrics(o.out, *tracks[0].ev, o.input.filename().string());
    }
    Timing t;
    t.backend = o.spec.backend;
    t.modality = to_string(o.spec.modality);
    t.fusion = fused ? o.spec.fusion : "";
    t.mixtures = o.spec.mixtures;
    t.spatial_window = rgbdgmm::spatial_window(o.spec.params, fused);
    t.spatial_keep = rgbdgmm::spatial_keep(o.spec.params, fused);
    t.width = o.spec.width;
    t.height = o.spec.height;
    t.frames = frames;
    t.seconds = seconds;
    write_timing(o.out / "timing.json", t);
    // Last, so that a failed save (a full disk) loses none of the above;
    // save_state writes through a temporary file it removes on failure.
    if (!o.dump_state.empty()) {
        try {
            rgbdgmm::save_state(seg->state(), o.dump_state);
        } catch (const std::exception& e) {
            throw std::runtime_error("--dump-state: " + std::string(e.what()) + "; the masks, metrics and " +
                                     (o.out / "timing.json").string() + " are written");
        }
    }

    if (!o.quiet) {
        std::printf("%s: %d frames %dx%d, %s, segmentation %.3f s = %.1f frames/s\n", o.input.string().c_str(), frames,
                    t.width, t.height, seg->description().c_str(), seconds, t.fps());
        if (with_gt) {
            for (const F1Track& tr : tracks)
                std::printf("  F1 %-18s %s (%zu frames with ground truth)\n", tr.series.name.c_str(),
                            fixed3(tr.ev->summary().f1).c_str(), tr.ev->frames().size());
            std::printf("  metrics: %s, %s; plot: %s\n", (o.out / "metrics.json").c_str(), (o.out / "metrics.csv").c_str(),
                        (o.out / "f1.png").c_str());
        }
        if (!o.no_write) std::printf("  masks: %s/bin%%06d.png\n", o.out.c_str());
        if (o.mosaic_every > 0) std::printf("  mosaics: %s/\n", mosaic_dir.c_str());
        if (video) std::printf("  video: %s\n", o.video.c_str());
        std::printf("  timing: %s\n", (o.out / "timing.json").c_str());
        if (!o.dump_state.empty()) std::printf("  state: %s\n", o.dump_state.c_str());
    }
    return 0;
}

}  // namespace rgbdgmm_tool
