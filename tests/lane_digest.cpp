// Prints a digest of every state and every result of the scalar backend over
// the cross-check scenes (every layout, M = 3 and 5, sizes with partial lane
// batches), one line per run. tests/CMakeLists.txt builds it for several lane
// counts (RGBDGMM_LANES), target ISAs and compilers, and the lane_widths test
// requires all of them to print the same lines: neither the lane count nor
// the compiler may change a byte. On a mismatch the first differing line
// names the run.
#include <cstdint>
#include <cstdio>
#include <string>

#include "cross_check.hpp"
#include "rgbdgmm/state.hpp"

namespace {

using namespace xcheck;

/// The state file's FNV-1a (state.hpp) over byte ranges.
struct Digest {
    std::uint64_t h = rgbdgmm::detail::fnv1a_start;
    void add(const void* p, std::size_t n) { h = rgbdgmm::detail::fnv1a(h, p, n); }
    template <class T>
    void add(const std::vector<T>& v)
    {
        add(v.data(), v.size() * sizeof(T));
    }
    void add(const MixtureState& m)
    {
        add(m.weight);
        add(m.variance);
        add(m.mean);
        add(m.modes_used);
    }
};

template <class P>
void run(int w, int h, int frames)
{
    Runner<P, ScalarBackend> runner(w, h);
    Scene scene(w, h);
    Digest d;
    for (int n = 0; n < frames; ++n) {
        scene.render(n);
        const Result& r = runner.apply(scene.inputs<P>(), schedule_rate(n));
        const State& s = runner.state();
        d.add(s.colour);
        d.add(s.depth);
        d.add(s.fusion_counter);
        d.add(s.fusion_output);
        d.add(r.colour_mask.data);
        d.add(r.colour_margin.data);
        d.add(r.colour_chroma.data);
        d.add(r.colour_hue.data);
        d.add(r.depth_mask.data);
        d.add(r.depth_margin.data);
        d.add(r.fused_mask.data);
    }
    std::printf("%s %dx%d %d frames: %016llx\n", policy_name<P>().c_str(), w, h, frames,
                static_cast<unsigned long long>(d.h));
}

}  // namespace

int main()
{
#ifdef __clang__
    const char* compiler = "clang " __clang_version__;
#else
    const char* compiler = "g++ " __VERSION__;
#endif
    std::printf("# RGBDGMM_LANES = %d, %s\n", RGBDGMM_LANES, compiler);
    const int sizes[][2] = {{1, 1}, {7, 3}, {37, 11}};
    for (const auto& size : sizes) {
        auto each = [&](auto tag) { run<typename decltype(tag)::type>(size[0], size[1], 300); };
        for_each_layout<3>(each);
        for_each_layout<5>(each);
    }
    for (const auto& size : sizes) {
        auto each = [&](auto tag) { run<typename decltype(tag)::type>(size[0], size[1], 300); };
        for_each_other_colour_layout<3>(each);
        for_each_other_colour_layout<5>(each);
    }
    return 0;
}
