// The tool's --help texts.
#include "commands.hpp"
#include "dispatch.hpp"

#include <string>
#include <vector>

namespace rgbdgmm_tool {

namespace {
/// The backends built in, joined by `separator` ("scalar|threaded|opencl").
std::string backend_names(const char* separator)
{
    std::string text;
    for (const std::string& b : built_backends()) text += (text.empty() ? "" : separator) + b;
    return text;
}
/// "the threaded backend": those whose Options take --threads.
std::string threaded_backends_text()
{
    std::string names;
    const std::vector<std::string> taking = backends_taking_threads();
    for (const std::string& b : taking) names += (names.empty() ? "" : " / ") + b;
    return taking.empty() ? "no backend built in" : "the " + names + " backend";
}
}  // namespace

const char* main_help()
{
    return "usage: rgbdgmm <command> [options]   (rgbdgmm help <command> for its options)\n"
           "\n"
           "  demo       generated RGB-D scenes through every backend and modality: F1 table, frames/s,\n"
           "             backend agreement, mosaics and F1 plots (needs no data)\n"
           "  segment    segment a dataset folder or a video: bin%06d.png masks, timing.json, and\n"
           "             metrics.json / metrics.csv / f1.png when the input has ground truth\n"
           "  evaluate   score a folder of bin%06d.png masks against a sequence's ground truth\n"
           "  params     print the --params file format with the default values\n"
           "             (params --check FILE: read FILE and print what it amounts to)\n"
           "  calibration --kinect-v1 [FILE]: write the built-in Kinect v1 calibration as YAML (to\n"
           "             FILE, else standard output), the template for --calibration; --check FILE:\n"
           "             read and validate FILE and print what it amounts to\n"
           "\n"
           "Exit status: 0 done, 1 failed (demo: also a backend built in that cannot start), 2 bad\n"
           "command line or input (wherever in the input it is found), 3 backends disagree (demo).\n";
}

const char* demo_help()
{
    static const std::string text = "usage: rgbdgmm demo [--out DIR] [--width W] [--height H] [--frames N] [--scenes LIST]\n"
           "                    [--mixtures 3|5] [--mosaics K] [--threads N] [--video] [--quiet]\n"
           "\n"
           "Renders the built-in synthetic scenes (depth registered to colour) and segments each with\n"
           "every backend built in, for the modalities RGB, D, RGB&D (fused with the default rule and,\n"
           "for comparison, with List 1) and RGB+D (one 4-channel mixture). Checks that the backends'\n"
           "masks are byte-equal on every frame and their final states equal (exit 3 if not), and\n"
           "prints F1 per scene and modality and frames/s per backend. A backend built in that cannot\n"
           "start (e.g. no OpenCL device) is an error: the others run, then exit 1.\n"
           "Backends built in: " + backend_names(", ") + ".\n"
           "\n"
           "  --out DIR        output folder (default rgbdgmm-demo)\n"
           "  --width/--height frame size (default 320x240)\n"
           "  --frames N       frames per scene (default, or 0: each scene's full length, 200-300)\n"
           "  --scenes LIST    comma-separated scene names, or all (default): ordinary, challenging,\n"
           "                   illumination, colour_camouflage, depth_camouflage, intermittent,\n"
           "                   out_of_range, shadows, bootstrapping\n"
           "  --mixtures 3|5   Gaussians per pixel (default 5)\n"
           "  --mosaics K      mosaics per scene (default 4), evenly spaced after the warm-up\n"
           "  --threads N      threads of " + threaded_backends_text() + " (default: all)\n"
           "  --video          also an MJPG video of every frame's mosaic per scene\n"
           "  --quiet          print only the final tables\n"
           "\n"
           "Writes DIR/results.md and DIR/results.json (schema rgbdgmm.demo/1: scenes[].f1.<modality>,\n"
           "fps.<backend>.<modality>, backends_agree, disagreements, failed_backends), and per scene\n"
           "DIR/<scene>/f1.png, DIR/<scene>/mosaic%06d.png and DIR/<scene>/<modality>/metrics.{json,csv}.\n"
           "F1 counts frames from the scene's warm-up on (CDnet's temporal ROI) inside its ROI.\n";
    return text.c_str();
}

const char* segment_help()
{
    static const std::string text =
        "usage: rgbdgmm segment --input PATH --out DIR [--backend " + backend_names("|") + "]\n"
           "          [--modality rgb|depth|fused|augmented] [--mixtures 3|5] [--fusion NAME]\n"
           "          [--calibration FILE] [--params FILE] [--frames N] [--dump-state FILE]\n"
           "          [--mosaics EVERY] [--video FILE] [--threads N] [--spatial K]\n"
           "          [--spatial-keep N] [--no-write] [--quiet]\n"
           "\n"
           "  --input PATH     an SBM-RGBD or CDnet folder, a folder of images (rgb/ + depth/ + gt/),\n"
           "                   or a video file (colour only)\n"
           "  --out DIR        DIR/bin%06d.png: 0 background, 255 foreground (shadows count as\n"
           "                   background), numbered with the input's frame numbers\n"
           "  --backend        one of the backends built in: " + backend_names(", ") + " (default " +
           built_backends().front() + ")\n"
           "  --modality       rgb, depth, fused (colour and depth mixtures fused; the default when the\n"
           "                   input has depth, rgb otherwise) or augmented (one 4-channel B,G,R,D mixture)\n"
           "  --mixtures 3|5   Gaussians per pixel (default 5)\n"
           "  --fusion NAME    fusion rule of --modality fused: list1 (List 1 of the paper, K = 3),\n"
           "                   veto, margin, chroma (rgbdgmm/fusion.hpp; default chroma, the best there);\n"
           "                   refused with any other modality\n"
           "  --calibration F  calibration YAML (rgbdgmm/opencv/calibration.hpp) relating the depth\n"
           "                   camera to the colour camera: depth is registered into the colour frame\n"
           "                   (its foreground for fused, the raw depth for augmented); without it\n"
           "                   depth pixel (x, y) is colour pixel (x, y)\n"
           "  --params FILE    parameters as cv::FileStorage YAML with MOG2's names, e.g.\n"
           "                     %YAML:1.0\n"
           "                     ---\n"
           "                     learningRate: -1\n"
           "                     colour:\n"
           "                        varThreshold: 16\n"
           "                        detectShadows: 0\n"
           "                     depth:\n"
           "                        varInit: 400\n"
           "                   keys: learningRate, augmentedDepthScale, spatialWindow, spatialKeep,\n"
           "                   and under colour: / depth:\n"
           "                   history, varThreshold, varThresholdGen, backgroundRatio, varInit, varMin,\n"
           "                   varMax, complexityReductionThreshold, detectShadows, shadowValue,\n"
           "                   shadowThreshold, noiseCoefficient ('rgbdgmm params' prints them all)\n"
           "  --spatial K      the spatial-coherence stage: a vote over each final mask pixel's K x K\n"
           "                   window (K odd, up to 15; 1 = off). Default: " + std::to_string(rgbdgmm::rgbd_spatial_window) + " for --modality fused,\n"
           "                   off otherwise, so rgb masks equal OpenCV MOG2's; overrides spatialWindow\n"
           "  --spatial-keep N the vote's rule: foreground stays while more than N eighths of its\n"
           "                   window are foreground (anything becomes foreground above half): 4 is a\n"
           "                   binary median, 1 keeps one-pixel lines and corners. Default " + std::to_string(rgbdgmm::rgbd_spatial_keep) + " for\n"
           "                   --modality fused, " + std::to_string(rgbdgmm::median_spatial_keep) + " otherwise; overrides spatialKeep\n"
           "  --frames N       the first N frames only\n"
           "  --dump-state F   the model after the last frame, rgbdgmm::save_state's binary format;\n"
           "                   F is checked before the first frame (a folder or an unwritable place\n"
           "                   is refused) and written after everything else\n"
           "  --mosaics EVERY  DIR/mosaics/mosaic%06d.png for every EVERY-th frame (default 0 = none)\n"
           "  --video FILE     an MJPG .avi of every frame's mosaic\n"
           "  --threads N      threads of " + threaded_backends_text() + " (default: all)\n"
           "  --ground-truth R cdnet (labels 0/50/85/170/255), binary (> 127 = moving) or auto\n"
           "                   (default: cdnet when the first ground-truth frame has only those labels)\n"
           "  --no-write       read every frame first, write no masks (timing without disk)\n"
           "  --quiet          no progress bar, no summary\n"
           "\n"
           "Always writes DIR/timing.json, after the masks and metrics: {\"backend\", \"modality\",\n"
           "\"fusion\", \"mixtures\", \"spatial_window\", \"spatial_keep\" (the spatial stage as run;\n"
           "window 1: off), \"width\", \"height\", \"frames\", \"seconds\", \"fps\"}, seconds =\n"
           "segmentation only (no I/O).\n"
           "With ground truth also DIR/metrics.json, DIR/metrics.csv (see 'rgbdgmm help evaluate')\n"
           "and DIR/f1.png (per-frame F1; in fused mode of RGB, D and RGB&D).\n";
    return text.c_str();
}

const char* evaluate_help()
{
    return "usage: rgbdgmm evaluate --input DIR --masks DIR [--out DIR] [--ground-truth cdnet|binary|auto] [--quiet]\n"
           "\n"
           "Scores MASKS/bin%06d.png (foreground > 127) against the ground truth of the sequence at\n"
           "--input, inside its ROI and temporal ROI (CDnet labels: 255 motion, 0 and 50 background,\n"
           "85 and 170 not evaluated). Writes OUT/metrics.json, OUT/metrics.csv and OUT/f1.png\n"
           "(OUT defaults to the masks folder). --ground-truth binary reads ground truth as > 127 =\n"
           "moving (e.g. Wallflower); auto (default) picks it when the labels are not CDnet's.\n"
           "\n"
           "metrics.json (schema rgbdgmm.metrics/1): {\"schema\", \"sequence\", \"width\", \"height\",\n"
           "\"mask_threshold\", \"ground_truth_rule\", \"roi_pixels\", \"temporal_roi\",\n"
           "\"summary\": {frames_evaluated, tp, fp, tn, fn, shadow_fp, not_evaluated, recall,\n"
           "specificity, fpr, fnr, pwc, precision, f1}, \"frames\": [{\"frame\", tp, ... f1}, ...]};\n"
           "undefined ratios are null. metrics.csv: frame,tp,fp,tn,fn,shadow_fp,not_evaluated,recall,\n"
           "specificity,fpr,fnr,pwc,precision,f1 - one line per frame, then a 'total' line.\n";
}

}  // namespace rgbdgmm_tool
