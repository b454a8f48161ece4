// rgbdgmm - the command-line tool: demo, segment, evaluate, params, calibration.
#include "cli.hpp"
#include "commands.hpp"

#include <opencv2/core.hpp>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace {

/// One line: the message with its newlines turned into spaces.
void report(const std::string& what)
{
    std::string line = what;
    for (char& c : line)
        if (c == '\n' || c == '\r') c = ' ';
    std::fprintf(stderr, "rgbdgmm: %s\n", line.c_str());
}

}  // namespace

int main(int argc, char** argv)
{
    using namespace rgbdgmm_tool;
    cv::setNumThreads(1);  // keep OpenCV's own pools off the timed cores
    if (argc < 2) {
        std::fputs(main_help(), stderr);
        return 2;
    }
    const std::string command = argv[1];
    try {
        if (command == "--help" || command == "-h" || command == "help") {
            const std::string topic = argc > 2 ? argv[2] : "";
            if (topic == "demo") std::fputs(demo_help(), stdout);
            else if (topic == "segment") std::fputs(segment_help(), stdout);
            else if (topic == "evaluate") std::fputs(evaluate_help(), stdout);
            else std::fputs(main_help(), stdout);
            return 0;
        }
        if (command == "demo") return run_demo(argc, argv);
        if (command == "segment") return run_segment(argc, argv);
        if (command == "evaluate") return run_evaluate(argc, argv);
        if (command == "params") return run_params(argc, argv);
        if (command == "calibration") return run_calibration(argc, argv);
        throw UsageError("unknown command '" + command +
                         "' (expected demo, segment, evaluate, params, calibration or help)");
    } catch (const UsageError& e) {
        report(e.what());
        return 2;
    } catch (const cv::Exception& e) {
        report(command + ": OpenCV: " + (e.err.empty() ? std::string(e.what()) : e.err));
        return 1;
    } catch (const std::exception& e) {
        report(command + ": " + e.what());
        return 1;
    }
}
