// Writes the built-in scenes that tests/digests/run.sh segments: three
// presets at 160x120, 40 frames, depth in the depth camera's geometry, each
// as an SBM-RGBD folder with its calibration (rescaled to that size) beside
// it as <preset>.yaml.
#include <iostream>
#include <string>

#include <rgbdgmm/io/synth.hpp>
#include <rgbdgmm/opencv/calibration.hpp>

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::cerr << "usage: " << argv[0] << " DIR\n";
        return 2;
    }
    const std::string root = argv[1];
    for (const char* preset : {"ordinary", "challenging", "illumination"}) {
        rgbdgmm::synth::SceneConfig cfg;
        cfg.preset = preset;
        cfg.width = 160;
        cfg.height = 120;
        cfg.frames = 40;
        const rgbdgmm::synth::Scene scene(cfg);
        rgbdgmm::io::write_scene(scene, root + "/" + preset);
        rgbdgmm::write_calibration(root + "/" + preset + ".yaml", scene.calibration());
    }
    return 0;
}
