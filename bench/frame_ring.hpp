// bench/frame_ring.hpp - what every benchmark times on: a ring of 64
// pre-rendered 640x480 frames of the cross-check scene (tests/cross_check.hpp:
// a walking box, noise, illumination steps, depth holes), packed, after a
// warm-up of 60 frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "cross_check.hpp"
#include "rgbdgmm/fusion.hpp"

namespace bench {

constexpr int W = 640;
constexpr int H = 480;
constexpr int Ring = 64;
constexpr int Warmup = 60;

/// The policies benchmarked: M = 5, one stream or both.
using Colour = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>;
using Depth = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::NoColour, rgbdgmm::Depth16>;
using Fused = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16>;
/// The tool's default rule (its frame-context pass included), next to List 1.
using FusedChroma = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16, rgbdgmm::ChromaFusion>;

class FrameRing {
public:
    FrameRing()
    {
        xcheck::Scene scene(W, H);
        for (int n = 0; n < Ring; ++n) {
            scene.render(n * 2);
            const rgbdgmm::ImageView c = scene.colour();
            const rgbdgmm::ImageView d = scene.depth16();
            std::vector<std::uint8_t> cc(static_cast<std::size_t>(W) * H * 3);
            std::vector<std::uint16_t> dd(static_cast<std::size_t>(W) * H);
            for (int y = 0; y < H; ++y) {
                std::memcpy(cc.data() + static_cast<std::size_t>(y) * W * 3, c.row<std::uint8_t>(y), static_cast<std::size_t>(W) * 3);
                std::memcpy(dd.data() + static_cast<std::size_t>(y) * W, d.row<std::uint16_t>(y), static_cast<std::size_t>(W) * 2);
            }
            colour_.push_back(std::move(cc));
            depth_.push_back(std::move(dd));
        }
    }
    /// Frame i of the endless sequence (the ring repeats).
    rgbdgmm::ImageView colour(std::uint64_t i) const { return rgbdgmm::ImageView::bgr8(colour_[slot(i)].data(), W, H); }
    rgbdgmm::ImageView depth(std::uint64_t i) const { return rgbdgmm::ImageView::depth16(depth_[slot(i)].data(), W, H); }

private:
    static std::size_t slot(std::uint64_t i) { return static_cast<std::size_t>(i % Ring); }
    std::vector<std::vector<std::uint8_t>> colour_;
    std::vector<std::vector<std::uint16_t>> depth_;
};

/// One ring per process, rendered on first use.
inline const FrameRing& frames()
{
    static const FrameRing ring;
    return ring;
}

}  // namespace bench
