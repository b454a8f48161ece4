// rgbdgmm evaluate: scores a folder of bin%06d.png masks against a
// sequence's ground truth; rgbdgmm params: prints the parameter file format.
#include "cli.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "params_file.hpp"
#include "pictures.hpp"

#include <rgbdgmm/eval/metrics.hpp>
#include <rgbdgmm/io/sequence.hpp>
#include <rgbdgmm/io/writer.hpp>
#include <rgbdgmm/opencv/calibration.hpp>

#include <cstdio>
#include <optional>

namespace rgbdgmm_tool {

namespace io = rgbdgmm::io;
namespace eval = rgbdgmm::eval;

int run_evaluate(int argc, char** argv)
{
    for (int i = 2; i < argc; ++i)
        if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
            std::fputs(evaluate_help(), stdout);
            return 0;
        }
    const Args a("evaluate", argc, argv, 2, {{"input", true}, {"masks", true}, {"out", true}, {"quiet", false}, {"ground-truth", true}});
    const fs::path input = a.required("input");
    const fs::path masks = a.required("masks");
    const fs::path out = a.str("out", masks.string());
    std::error_code ec;
    if (!fs::exists(input, ec)) throw UsageError("evaluate: --input " + input.string() + ": no such file or folder");
    if (!fs::is_directory(masks, ec)) throw UsageError("evaluate: --masks " + masks.string() + ": no such folder");
    std::unique_ptr<io::Sequence> seq;
    try {
        seq = io::open_sequence(input);
    } catch (const std::exception& e) {
        throw UsageError(std::string("evaluate: ") + e.what());
    }
    if (seq->ground_truth_count() == 0)
        throw UsageError("evaluate: " + input.string() + " has no ground truth to compare with");
    eval::EvalOptions options;
    options.ground_truth = ground_truth_rule(a.str("ground-truth", "auto"), *seq);
    // A frame or mask that cannot be read is bad input (exit 2), as at opening.
    std::optional<eval::SequenceEvaluator> scored;
    try {
        scored.emplace(io::evaluate_mask_folder(*seq, masks, options));
    } catch (const std::exception& e) {
        throw UsageError(std::string("evaluate: ") + e.what());
    }
    const eval::SequenceEvaluator& ev = *scored;
    make_dir(out);
    Series s{"masks", series_colour(2), {}};
    for (const eval::FrameResult& f : ev.frames()) s.points.emplace_back(f.frame, eval::ratios(f.counts).f1);
    write_png(out / "f1.png", f1_plot("F1 per frame: " + masks.string(), {s}));
    eval::write_metrics(out, ev, input.filename().string());
    if (!a.has("quiet")) {
        const eval::Ratios r = ev.summary();
        std::printf("%s: %zu frames evaluated: F1 %s, precision %s, recall %s, PWC %s\n", masks.c_str(), ev.frames().size(),
                    fixed3(r.f1).c_str(), fixed3(r.precision).c_str(), fixed3(r.recall).c_str(), fixed3(r.pwc).c_str());
        std::printf("  metrics: %s, %s; plot: %s\n", (out / "metrics.json").c_str(), (out / "metrics.csv").c_str(),
                    (out / "f1.png").c_str());
    }
    return 0;
}

int run_params(int argc, char** argv)
{
    const Args a("params", argc, argv, 2, {{"check", true}});
    if (a.has("check")) {
        const rgbdgmm::Params p = read_params_file(a.required("check"));
        std::fputs(params_yaml(p).c_str(), stdout);
        return 0;
    }
    std::fputs(params_yaml(rgbdgmm::Params{}).c_str(), stdout);
    return 0;
}

int run_calibration(int argc, char** argv)
{
    const std::string usage = "expected 'calibration --kinect-v1 [FILE]' or 'calibration --check FILE'";
    const std::string option = argc > 2 ? argv[2] : "";
    if (option == "--kinect-v1" && argc <= 4) {
        const rgbdgmm::Calibration c = rgbdgmm::kinect_v1_calibration();
        if (argc == 4)
            rgbdgmm::write_calibration(argv[3], c);
        else
            std::fputs(rgbdgmm::calibration_yaml(c).c_str(), stdout);
        return 0;
    }
    if (option == "--check" && argc == 4) {
        std::fputs(rgbdgmm::calibration_yaml(rgbdgmm::read_calibration(argv[3])).c_str(), stdout);
        return 0;
    }
    throw UsageError("calibration: " + usage);
}

}  // namespace rgbdgmm_tool
