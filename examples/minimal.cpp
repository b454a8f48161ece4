// The smallest use of rgbdgmm: a box walks in front of a still background, in your own colour + depth buffers.
#include <rgbdgmm/rgbdgmm.hpp>
#include <cstdio>
#include <vector>

int main()
{
    using Policy = rgbdgmm::Policy<rgbdgmm::Mixtures<5>, rgbdgmm::ColourBgr8, rgbdgmm::Depth16>;  // default fusion
    const int w = 160, h = 120;
    rgbdgmm::Segmenter<Policy, rgbdgmm::ScalarBackend> segmenter(w, h);  // or ThreadedBackend, OpenCLBackend
    std::vector<std::uint8_t> bgr(w * h * 3);  std::vector<std::uint16_t> depth_mm(w * h);  // mm, 0 = no reading
    for (int t = 0; t < 120; ++t) {
        const int box_x = t < 60 ? -100 : (t - 60) * 2;  // enters at frame 60
        for (int p = 0; p < w * h; ++p) {
            const bool box = p % w >= box_x && p % w < box_x + 30 && p / w >= 40 && p / w < 100;
            for (int c = 0; c < 3; ++c) bgr[3 * p + c] = box ? 40 + 80 * c : 90 + 25 * c + (p * 31 + t * 7) % 5;
            depth_mm[p] = box ? 1500 : 3000;
        }
        int foreground = 0;
        for (std::uint8_t v : segmenter.apply(rgbdgmm::ImageView::bgr8(bgr.data(), w, h),
                                              rgbdgmm::ImageView::depth16(depth_mm.data(), w, h)).fused_mask.data)
            foreground += v != 0;
        if (t % 20 == 19) std::printf("frame %3d: %5d foreground pixels (box: %d)\n", t, foreground, box_x >= 0 ? 1800 : 0);
    }
}
