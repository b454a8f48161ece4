// Writes the seed states of the load_state fuzz test into a folder (usually
// tests/fuzz/corpus/state): a few small models of different policies, learned
// from a few frames so that every kind of field holds real values. Run it
// again whenever the state format changes:
//   cmake --build build --target fuzz_make_state_corpus
//   build/tests/fuzz_make_state_corpus tests/fuzz/corpus/state
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "rgbdgmm/rgbdgmm.hpp"

using namespace rgbdgmm;

namespace {

template <class P>
void write_learned(const std::string& path, int w, int h, int frames)
{
    Segmenter<P, ScalarBackend> seg(w, h);
    std::vector<std::uint8_t> bgr(static_cast<std::size_t>(w) * h * 3);
    std::vector<std::uint16_t> mm(static_cast<std::size_t>(w) * h);
    for (int t = 0; t < frames; ++t) {
        for (std::size_t p = 0; p < mm.size(); ++p) {
            const bool moved = (p + static_cast<std::size_t>(t)) % 3 == 0;  // a second mode at some pixels
            for (int c = 0; c < 3; ++c) bgr[p * 3 + c] = static_cast<std::uint8_t>(moved ? 200 : 40 + 30 * c);
            mm[p] = static_cast<std::uint16_t>(p == 0 ? 0 : (moved ? 1500 : 3000));
        }
        if constexpr (P::has_colour && P::has_depth)
            seg.apply(ImageView::bgr8(bgr.data(), w, h), ImageView::depth16(mm.data(), w, h));
        else if constexpr (P::has_colour)
            seg.apply(ImageView::bgr8(bgr.data(), w, h));
        else
            seg.apply(ImageView::depth16(mm.data(), w, h));
    }
    save_state(seg.state(), path);
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::cerr << "usage: fuzz_make_state_corpus FOLDER\n";
        return 2;
    }
    const std::string dir = std::string(argv[1]) + "/";
    write_learned<Policy<Mixtures<2>, ColourBgr8, Depth16, Hysteresis<3>>>(dir + "fused_m2.bin", 3, 2, 6);
    write_learned<Policy<Mixtures<3>, AugmentedBgrd, Depth16>>(dir + "augmented_m3.bin", 2, 2, 5);
    write_learned<Policy<Mixtures<1>, NoColour, Depth16>>(dir + "depth_only_m1.bin", 2, 1, 3);
    // A hand-made state: no policy recorded, no frames seen.
    State hand = State::for_policy<Policy<Mixtures<2>, ColourBgr8, NoDepth>>(2, 1, 0, 0);
    hand.policy = StatePolicy{};
    save_state(hand, dir + "empty_colour.bin");
    return 0;
}
