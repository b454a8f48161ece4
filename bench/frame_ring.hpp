// bench/frame_ring.hpp - what every benchmark times on: a ring of
// pre-rendered frames of the cross-check scene (tests/cross_check.hpp: a
// walking box, noise, illumination steps, depth holes), packed, one ring per
// frame size, rendered on first use (only the sizes a run selects), after a
// warm-up of Warmup frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cross_check.hpp"
#include "rgbdgmm/fusion.hpp"
#include "rgbdgmm/fusion_list.hpp"

namespace bench {

/// The size of the single-size benchmarks (bench_mixture) and of the summary's default.
constexpr int W = 640;
constexpr int H = 480;
constexpr int Warmup = 60;

/// The policies benchmarked: M = 5, one stream or both.
using Colour = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>;
using Depth = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::NoColour, rgbdgmm::Depth16>;
/// Both streams fused by the library's default rule (its frame-context pass included).
using Fused = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::DefaultFusionRule>;
/// List 1 of the paper, beside the default rule.
using FusedList1 = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::Hysteresis<3>>;

/// Frames in a ring of width x height: 64 up to 640x480, fewer above (at
/// least 8), so that a ring (5 bytes a pixel) stays near 100 MB.
inline int ring_length(int width, int height)
{
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    const std::size_t frames = std::size_t{64} * 640 * 480 / pixels;
    return static_cast<int>(frames < 8 ? 8 : frames > 64 ? 64 : frames);
}

class FrameRing {
public:
    FrameRing(int width, int height) : width_(width), height_(height)
    {
        xcheck::Scene scene(width, height);
        const std::size_t w = static_cast<std::size_t>(width);
        for (int n = 0; n < ring_length(width, height); ++n) {
            scene.render(n * 2);
            const rgbdgmm::ImageView c = scene.colour();
            const rgbdgmm::ImageView d = scene.depth16();
            std::vector<std::uint8_t> cc(w * static_cast<std::size_t>(height) * 3);
            std::vector<std::uint16_t> dd(w * static_cast<std::size_t>(height));
            for (int y = 0; y < height; ++y) {
                std::memcpy(cc.data() + static_cast<std::size_t>(y) * w * 3, c.row<std::uint8_t>(y), w * 3);
                std::memcpy(dd.data() + static_cast<std::size_t>(y) * w, d.row<std::uint16_t>(y), w * 2);
            }
            colour_.push_back(std::move(cc));
            depth_.push_back(std::move(dd));
        }
    }
    int width() const { return width_; }
    int height() const { return height_; }
    /// Frame i of the endless sequence (the ring repeats).
    rgbdgmm::ImageView colour(std::uint64_t i) const
    {
        return rgbdgmm::ImageView::bgr8(colour_[slot(i)].data(), width_, height_);
    }
    rgbdgmm::ImageView depth(std::uint64_t i) const
    {
        return rgbdgmm::ImageView::depth16(depth_[slot(i)].data(), width_, height_);
    }

private:
    std::size_t slot(std::uint64_t i) const { return static_cast<std::size_t>(i % colour_.size()); }
    int width_, height_;
    std::vector<std::vector<std::uint8_t>> colour_;
    std::vector<std::vector<std::uint16_t>> depth_;
};

/// The ring of one size, rendered on first use and kept for the process.
inline const FrameRing& frames(int width, int height)
{
    static std::map<std::pair<int, int>, std::unique_ptr<FrameRing>> rings;
    std::unique_ptr<FrameRing>& ring = rings[{width, height}];
    if (!ring) ring = std::make_unique<FrameRing>(width, height);
    return *ring;
}

/// The ring at W x H.
inline const FrameRing& frames() { return frames(W, H); }

}  // namespace bench
