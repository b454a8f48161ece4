// Robustness: state files and set_state refuse what no model can
// hold, sizes are checked before anything is allocated, parameters are
// checked as the floats the kernels read, and the learning rate cannot
// overflow.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "address_space_cap.hpp"
#include "rgbdgmm/fusion.hpp"
#include "rgbdgmm/rgbdgmm.hpp"

using namespace rgbdgmm;
namespace fs = std::filesystem;

namespace {

constexpr int W = 16, H = 12;
using P3 = Policy<Mixtures<3>, ColourBgr8, Depth16, Hysteresis<3>>;

/// Frames that keep creating and dropping modes: a noisy background whose
/// pixels now and then jump to a new value for a while.
struct Scene {
    std::vector<std::uint8_t> bgr = std::vector<std::uint8_t>(W * H * 3);
    std::vector<std::uint16_t> mm = std::vector<std::uint16_t>(W * H);
    std::vector<float> metres = std::vector<float>(W * H);
    std::uint32_t seed = 12345;
    std::uint32_t next()
    {
        seed = seed * 1664525u + 1013904223u;
        return seed >> 8;
    }
    void frame(int t)
    {
        for (int p = 0; p < W * H; ++p) {
            const bool jump = (next() % 7) == 0 || ((p + t / 9) % 5) == 0;
            for (int c = 0; c < 3; ++c)
                bgr[static_cast<std::size_t>(p) * 3 + c] = static_cast<std::uint8_t>((jump ? 200 : 50 + 20 * c) + next() % 9);
            const bool hole = (next() % 11) == 0;
            mm[p] = hole ? 0 : static_cast<std::uint16_t>((jump ? 1200 : 2400) + next() % 40);
            metres[p] = static_cast<float>(mm[p]) * 0.001f;
        }
    }
    ImageView colour() const { return ImageView::bgr8(bgr.data(), W, H); }
    ImageView depth16() const { return ImageView::depth16(mm.data(), W, H); }
    ImageView depth32() const { return ImageView::depth32f(metres.data(), W, H); }
};

template <class P>
Segmenter<P, ScalarBackend> learned(int frames = 40)
{
    Segmenter<P, ScalarBackend> seg(W, H);
    Scene s;
    for (int t = 0; t < frames; ++t) {
        s.frame(t);
        if constexpr (P::has_colour && P::has_depth) {
            if constexpr (std::is_same_v<typename P::depth_layout, Depth16>)
                seg.apply(s.colour(), s.depth16());
            else
                seg.apply(s.colour(), s.depth32());
        } else if constexpr (P::has_colour) {
            seg.apply(s.colour());
        } else {
            seg.apply(s.depth16());
        }
    }
    return seg;
}

std::string scratch(const std::string& name) { return (fs::temp_directory_path() / ("rgbdgmm_robustness_" + name)).string(); }

std::vector<unsigned char> read_bytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& b)
{
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

/// Rewrites the trailing checksum so that the file's other bytes are judged.
void reseal(std::vector<unsigned char>& b)
{
    const std::uint64_t sum = detail::fnv1a(detail::fnv1a_start, b.data(), b.size() - 8);
    std::memcpy(b.data() + b.size() - 8, &sum, 8);
}

template <class T>
void poke(std::vector<unsigned char>& b, std::size_t offset, T v)
{
    REQUIRE(offset + sizeof(T) <= b.size());
    std::memcpy(b.data() + offset, &v, sizeof(T));
}

/// Byte offsets of a format-2 file's fields, for a state of policy P3.
struct Offsets {
    std::size_t frames_seen, colour_weight, colour_variance, colour_modes_used, fusion_counter, fusion_output;
    explicit Offsets(const State& s)
    {
        const std::size_t plane = static_cast<std::size_t>(s.colour.plane());
        frames_seen = 8 + 8 + 3 + s.policy.colour.size() + s.policy.depth.size() + s.policy.fusion.size();
        colour_weight = frames_seen + 8 + 16;
        colour_variance = colour_weight + 4 * s.colour.weight.size();
        colour_modes_used = colour_variance + 4 * (s.colour.variance.size() + s.colour.mean.size());
        const std::size_t depth = colour_modes_used + plane;
        fusion_counter = depth + 16 + 4 * (s.depth.weight.size() + s.depth.variance.size() + s.depth.mean.size()) +
                         s.depth.modes_used.size() + 4;
        fusion_output = fusion_counter + plane;
    }
};

std::string load_error(const std::vector<unsigned char>& b)
{
    const std::string path = scratch("patched.bin");
    write_bytes(path, b);
    std::string what;
    try {
        load_state(path);
    } catch (const std::runtime_error& e) {
        what = e.what();
    }
    std::remove(path.c_str());
    return what;
}

/// A rule that does not declare its counter range.
struct NoLimit {
    [[maybe_unused]] static constexpr const char* name = "nolimit";  // every rule has one; unread here
    static int fuse(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state*) { return in->colour; }
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("load_state: a declared size beyond the file is refused before anything is allocated")
{
    // 8 modes x 4 channels x 8192^2 pixels: about 12 GB if believed.
    std::vector<unsigned char> b(detail::state_magic, detail::state_magic + 8);
    const std::int32_t policy[2] = {0, 127};
    b.insert(b.end(), reinterpret_cast<const unsigned char*>(policy), reinterpret_cast<const unsigned char*>(policy) + 8);
    b.insert(b.end(), 3, 0);  // three empty names
    b.insert(b.end(), 8, 0);  // frames_seen
    const std::int32_t dims[4] = {8, 4, 8192, 8192};
    b.insert(b.end(), reinterpret_cast<const unsigned char*>(dims), reinterpret_cast<const unsigned char*>(dims) + 16);
    b.insert(b.end(), 8, 0);
    const rgbdgmm_test::AddressSpaceCap cap(std::size_t{512} << 20);
    const std::string e = load_error(b);
    CHECK(contains(e, "is truncated: colour mixture (8192x8192) needs"));

    // Beyond the plane limit the shape itself is impossible.
    const std::int32_t huge[4] = {8, 4, 65536, 65536};
    std::memcpy(b.data() + 27, huge, 16);
    CHECK(contains(load_error(b), "impossible colour mixture shape"));
}

TEST_CASE("load_state: a directory or another non-file is named as such")
{
    const std::string dir = scratch("dir");
    fs::create_directories(dir);
    CHECK_THROWS_WITH_AS(load_state(dir), doctest::Contains("is a directory, not a regular file"), std::runtime_error);
    fs::remove(dir);
    CHECK_THROWS_WITH_AS(load_state("/dev/null"), doctest::Contains("is not a regular file"), std::runtime_error);
}

TEST_CASE("save_state refuses a path that is not a regular file, and leaves it as it was")
{
    auto seg = learned<P3>();
    const std::string dir = scratch("save_dir");
    fs::create_directories(dir);
    CHECK_THROWS_WITH_AS(save_state(seg.state(), dir), doctest::Contains("exists and is not a regular file"),
                         std::runtime_error);
    CHECK(fs::is_directory(dir));
    fs::remove(dir);
    // A device (the rename would replace the device node itself).
    if (fs::is_character_file("/dev/null")) {
        CHECK_THROWS_WITH_AS(save_state(seg.state(), "/dev/null"), doctest::Contains("exists and is not a regular file"),
                             std::runtime_error);
        CHECK(fs::is_character_file("/dev/null"));
        CHECK_FALSE(fs::exists("/dev/null.partial"));
    }
}

TEST_CASE("state files record the policy and a checksum; trailing bytes, changed bytes and format 1 are refused")
{
    auto seg = learned<P3>();
    const std::string path = scratch("roundtrip.bin");
    save_state(seg.state(), path);
    const State loaded = load_state(path);
    CHECK(loaded == seg.state());
    CHECK(loaded.policy == state_policy<P3>());
    CHECK(loaded.policy.describe() == "Mixtures<3>, ColourBgr8, Depth16, fusion list1 (counter limit 3)");
    std::vector<unsigned char> b = read_bytes(path);
    std::remove(path.c_str());
    REQUIRE(std::memcmp(b.data(), "RGBDGMM2", 8) == 0);

    std::vector<unsigned char> longer = b;
    longer.push_back(0);
    CHECK(contains(load_error(longer), "has 1 bytes after the end of the state"));
    std::vector<unsigned char> shorter(b.begin(), b.end() - 1);
    CHECK(contains(load_error(shorter), "is truncated"));
    std::vector<unsigned char> flipped = b;
    flipped[Offsets(loaded).colour_weight + 17] ^= 0x10;
    CHECK(contains(load_error(flipped), "checksum does not match"));
    std::vector<unsigned char> v1 = b;
    v1[7] = '1';
    CHECK(contains(load_error(v1), "is in format 1"));
}

TEST_CASE("load_state refuses a well-sealed file holding values no model can, naming the field and the pixel")
{
    const State good = learned<P3>().state();
    const Offsets at(good);
    const std::string path = scratch("good.bin");
    save_state(good, path);
    const std::vector<unsigned char> b = read_bytes(path);
    std::remove(path.c_str());
    const std::size_t plane = W * H;
    REQUIRE(good.colour.modes_used[5] >= 1);

    struct Case {
        const char* expect;
        std::function<void(std::vector<unsigned char>&)> patch;
    };
    const Case cases[] = {
        {"colour.weight at pixel 5 (x 5, y 0), mode 0 = nan",
         [&](auto& x) { poke(x, at.colour_weight + 4 * 5, std::numeric_limits<float>::quiet_NaN()); }},
        {"colour.weight at pixel 5 (x 5, y 0), mode 0 = -0.5",
         [&](auto& x) { poke(x, at.colour_weight + 4 * 5, -0.5f); }},
        {"colour.variance at pixel 5 (x 5, y 0), mode 0 = inf",
         [&](auto& x) { poke(x, at.colour_variance + 4 * 5, std::numeric_limits<float>::infinity()); }},
        {"colour.variance at pixel 5 (x 5, y 0), mode 0 = -1",
         [&](auto& x) { poke(x, at.colour_variance + 4 * 5, -1.0f); }},
        {"colour.modes_used at pixel 17 (x 1, y 1) = 4; expected 0..3",
         [&](auto& x) { poke(x, at.colour_modes_used + 17, std::uint8_t{4}); }},
        {"fusion_output at pixel 20 (x 4, y 1) = 2; expected 0 or 1",
         [&](auto& x) { poke(x, at.fusion_output + 20, std::uint8_t{2}); }},
        {"fusion_counter at pixel 21 (x 5, y 1) = 4; expected -3..3",
         [&](auto& x) { poke(x, at.fusion_counter + 21, std::int8_t{4}); }},
        {"fusion_counter at pixel 21 (x 5, y 1) = -4; expected -3..3",
         [&](auto& x) { poke(x, at.fusion_counter + 21, std::int8_t{-4}); }},
        {"frames_seen = 18446744073709551615; expected below 2^62",
         [&](auto& x) { poke(x, at.frames_seen, std::numeric_limits<std::uint64_t>::max()); }},
    };
    (void)plane;
    for (const Case& c : cases) {
        std::vector<unsigned char> x = b;
        c.patch(x);
        reseal(x);
        const std::string e = load_error(x);
        INFO(c.expect, " -> ", e);
        CHECK(contains(e, c.expect));
        CHECK(contains(e, "holds a value no model can"));
    }
}

TEST_CASE("set_state refuses values no model can hold and leaves the model untouched")
{
    auto seg = learned<P3>();
    const State before = seg.state();
    REQUIRE(before.colour.modes_used[7] >= 1);
    REQUIRE(before.colour.modes_used[7] < 3);
    const std::size_t plane = W * H;
    const std::size_t unused = static_cast<std::size_t>(before.colour.modes_used[7]) * plane + 7;

    struct Case {
        const char* expect;
        std::function<void(State&)> change;
    };
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const Case cases[] = {
        {"colour.weight at pixel 7 (x 7, y 0), mode 0 = nan", [&](State& s) { s.colour.weight[7] = nan; }},
        {"colour.weight at pixel 7 (x 7, y 0), mode 0 = -inf", [&](State& s) { s.colour.weight[7] = -inf; }},
        {"colour.weight at pixel 7 (x 7, y 0), mode 0 = 3", [&](State& s) { s.colour.weight[7] = 3.0f; }},
        {"depth.variance at pixel 7 (x 7, y 0), mode 0 = 0", [&](State& s) { s.depth.variance[7] = 0.0f; }},
        {"depth.variance at pixel 7 (x 7, y 0), mode 0 = inf", [&](State& s) { s.depth.variance[7] = inf; }},
        {"colour.mean at pixel 7 (x 7, y 0), mode 0, channel 2 = nan",
         [&](State& s) { s.colour.mean[2 * plane + 7] = nan; }},
        {"colour.modes_used at pixel 7 (x 7, y 0) = 9; expected 0..3", [&](State& s) { s.colour.modes_used[7] = 9; }},
        {"an unused slot holds non-zero values", [&](State& s) { s.colour.variance[unused] = 1.0f; }},
        {"fusion_output at pixel 7 (x 7, y 0) = 255; expected 0 or 1", [&](State& s) { s.fusion_output[7] = 255; }},
        {"fusion_counter at pixel 7 (x 7, y 0) = 127; expected -3..3", [&](State& s) { s.fusion_counter[7] = 127; }},
        {"frames_seen = 9223372036854775808", [&](State& s) { s.frames_seen = std::uint64_t{1} << 63; }},
        {"colour mixture's planes do not have the sizes its shape gives", [&](State& s) { s.colour.mean.pop_back(); }},
    };
    for (const Case& c : cases) {
        State s = before;
        c.change(s);
        std::string e;
        try {
            seg.set_state(s);
        } catch (const std::invalid_argument& x) {
            e = x.what();
        }
        INFO(c.expect, " -> ", e);
        CHECK(contains(e, c.expect));
        CHECK(seg.state() == before);
        CHECK(seg.frames_seen() == before.frames_seen);
    }
    // A state built by hand records no policy and is judged on its values.
    State hand = State::for_policy<P3>(W, H, W, H);
    hand.policy = StatePolicy{};
    CHECK_NOTHROW(seg.set_state(hand));
}

TEST_CASE("fusion rules declare their counter range; a state from another policy is refused naming both")
{
    CHECK(fusion_counter_limit<Hysteresis<5>>::value == 5);
    CHECK(fusion_counter_limit<MarginFusion>::value == 0);
    CHECK(fusion_counter_limit<VetoFusion>::value == 0);
    CHECK(fusion_counter_limit<NoLimit>::value == 127);

    using PM = Policy<Mixtures<3>, ColourBgr8, Depth16, MarginFusion>;
    auto margin = learned<PM>();
    State s = margin.state();
    s.fusion_counter[3] = 1;  // a rule without memory keeps 0
    CHECK_THROWS_WITH_AS(margin.set_state(s), doctest::Contains("fusion_counter at pixel 3 (x 3, y 0) = 1; expected 0..0"),
                         std::invalid_argument);

    const std::string path = scratch("policy.bin");
    save_state(learned<P3>().state(), path);
    const State list1 = load_state(path);
    std::remove(path.c_str());
    CHECK_THROWS_WITH_AS(margin.set_state(list1),
                         doctest::Contains("belongs to policy Mixtures<3>, ColourBgr8, Depth16, fusion list1 (counter "
                                           "limit 3); this segmenter's is Mixtures<3>, ColourBgr8, Depth16, fusion margin "
                                           "(counter limit 0)"),
                         std::invalid_argument);
    Segmenter<Policy<Mixtures<3>, ColourBgr8, DepthMetres32>, ScalarBackend> metres(W, H);
    CHECK_THROWS_WITH_AS(metres.set_state(list1), doctest::Contains("Depth16, fusion list1 (counter limit 3); this segmenter's is Mixtures<3>, ColourBgr8, DepthMetres32"),
                         std::invalid_argument);
    Segmenter<Policy<Mixtures<3>, ColourBgr8, Depth16, Hysteresis<5>>, ScalarBackend> k5(W, H);
    CHECK_THROWS_WITH_AS(k5.set_state(list1), doctest::Contains("(counter limit 5)"), std::invalid_argument);
    Segmenter<P3, ScalarBackend> same(W, H);
    CHECK_NOTHROW(same.set_state(list1));
}

TEST_CASE("states every policy learns pass the checks that refuse impossible ones")
{
    const auto check = [](const State& s, int limit) {
        CHECK(state_problem(s, limit) == "");
        const std::string path = scratch("learned.bin");
        save_state(s, path);
        CHECK(load_state(path) == s);
        std::remove(path.c_str());
    };
    check(learned<Policy<Mixtures<1>, ColourBgr8, Depth16>>(80).state(), 3);
    check(learned<P3>(80).state(), 3);
    check(learned<Policy<Mixtures<8>, ColourBgr8, DepthMetres32, VetoFusion>>(80).state(), 0);
    check(learned<Policy<Mixtures<5>, AugmentedBgrd, Depth16>>(80).state(), 0);
    check(learned<Policy<Mixtures<5>, NoColour, Depth16>>(80).state(), 0);
    check(learned<Policy<Mixtures<5>, ColourBgr8, NoDepth>>(80).state(), 0);
}

TEST_CASE("the automatic learning rate cannot overflow, however many frames were seen")
{
    CHECK(effective_learning_rate(-1.0, 1, 500) == 1.0 / 2);
    CHECK(effective_learning_rate(-1.0, 100, 500) == 1.0 / 200);
    CHECK(effective_learning_rate(-1.0, 249, 500) == 1.0 / 498);
    CHECK(effective_learning_rate(-1.0, 250, 500) == 1.0 / 500);
    CHECK(effective_learning_rate(-1.0, 2, 3) == 1.0 / 3);
    CHECK(effective_learning_rate(-1.0, 1, 1) == 1.0);
    CHECK(effective_learning_rate(0.25, 1, 500) == 1.0 / 2);
    CHECK(effective_learning_rate(0.25, 7, 500) == 0.25);
    // 2 * frame wraps from 2^63 on: to 0 (a rate of inf) or to a small number.
    for (const std::uint64_t frame : {std::uint64_t{1} << 63, (std::uint64_t{1} << 63) + 1,
                                      std::numeric_limits<std::uint64_t>::max(), std::uint64_t{0}}) {
        INFO(frame);
        CHECK(effective_learning_rate(-1.0, frame, 500) == 1.0 / 500);
        CHECK(std::isfinite(derive(colour_defaults(), -1.0, frame).alpha));
    }
}

TEST_CASE("a frame too large is refused before the model is allocated")
{
    using P5 = Policy<Mixtures<5>, ColourBgr8, Depth16>;
    const rgbdgmm_test::AddressSpaceCap cap(std::size_t{512} << 20);
    CHECK_THROWS_WITH_AS((Segmenter<P5, ScalarBackend>(9000, 9000)), doctest::Contains("frame of 9000x9000 is too large"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS((Segmenter<P5, ScalarBackend>(identity_calibration(9000, 9000))),
                         doctest::Contains("frame of 9000x9000 is too large"), std::invalid_argument);
    Calibration c = kinect_v1_calibration();
    c.depth.width = c.depth.height = 9000;
    CHECK_THROWS_WITH_AS((Segmenter<P5, ScalarBackend>(c)), doctest::Contains("frame of 9000x9000 is too large"),
                         std::invalid_argument);
}

TEST_CASE("parameters are checked as the floats the kernels read")
{
    using P = Policy<Mixtures<3>, ColourBgr8, Depth16>;
    const auto refused = [](void (*change)(Params&), const char* name) {
        Params p;
        change(p);
        std::string e;
        try {
            validate(p);
        } catch (const std::invalid_argument& x) {
            e = x.what();
        }
        INFO(name, " -> ", e);
        CHECK(contains(e, std::string("parameter ") + name + " = "));
    };
    refused([](Params& p) { p.colour.varInit = p.colour.varMax = 1e300; }, "colour.varMax");
    refused([](Params& p) { p.colour.varThreshold = 1e300; }, "colour.varThreshold");
    refused([](Params& p) { p.depth.varThresholdGen = 1e39; }, "depth.varThresholdGen");
    refused([](Params& p) { p.colour.varThreshold = 2e6; }, "colour.varThreshold");
    refused([](Params& p) { p.depth.varMin = 1e-50; }, "depth.varMin");
    refused([](Params& p) { p.colour.backgroundRatio = 1e-300; }, "colour.backgroundRatio");
    refused([](Params& p) { p.colour.complexityReductionThreshold = 0.99999999999; }, "colour.complexityReductionThreshold");
    refused([](Params& p) { p.depth.noiseCoefficient = 1e300; }, "depth.noiseCoefficient");
    refused([](Params& p) { p.augmentedDepthScale = 1e300; }, "augmentedDepthScale");
    refused([](Params& p) { p.colour.shadowThreshold = std::nan(""); }, "colour.shadowThreshold");

    // The largest accepted values keep every number of the model finite,
    // with depth at the far end of Depth16's range.
    Params p;
    for (MixtureParams* m : {&p.colour, &p.depth}) {
        m->varThreshold = m->varThresholdGen = max_var_threshold;
        m->varMax = m->varInit = max_variance;
    }
    p.depth.noiseCoefficient = max_noise_coefficient;
    Segmenter<P, ScalarBackend> seg(W, H, p);
    Scene s;
    for (int t = 0; t < 20; ++t) {
        s.frame(t);
        for (auto& v : s.mm) v = static_cast<std::uint16_t>(v == 0 ? 0 : 65535 - (v & 7));
        const Result& r = seg.apply(s.colour(), s.depth16());
        for (float m : r.colour_margin.data) REQUIRE(std::isfinite(m));
        for (float m : r.depth_margin.data) REQUIRE((std::isfinite(m) || m == RGBDGMM_MARGIN_NO_READING));
    }
    CHECK(state_problem(seg.state(), 3) == "");
}
