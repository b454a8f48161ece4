// tests/cross_check.hpp - what the backend cross-checks share: a synthetic
// RGB-D scene, a runner that drives any backend through the front end
// (Segmenter), and byte comparisons that say where two states or results
// differ.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "rgbdgmm/named_types.hpp"
#include "rgbdgmm/rgbdgmm.hpp"

namespace xcheck {

using namespace rgbdgmm;

/// .ci/sanitize builds the tests with RGBDGMM_TEST_SANITIZE: the
/// cross-checks then instantiate one M of the main matrix instead of two and
/// M = 1 and 8 of the others, and run fewer full-size frames, so a sanitized
/// build and run fit in CI.
#ifdef RGBDGMM_TEST_SANITIZE
constexpr bool sanitizing = true;
#else
constexpr bool sanitizing = false;
#endif

/// Marsaglia's xorshift32: cheap, deterministic noise for the test scenes.
struct XorShift32 {
    std::uint32_t state = 1u;  // never 0
    std::uint32_t next()
    {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    }
};

/// A deterministic scene: a textured static background at 2-3 m, a box
/// walking and bouncing across it at 1.2 m, Gaussian-ish sensor noise on
/// colour and depth, global illumination steps, and depth holes (random
/// pixels, a block that opens for a while, and the box's rim).
class Scene {
public:
    Scene(int width, int height, std::uint32_t seed = 12345u)
        : w_(width), h_(height), seed_(seed),
          colour_stride_(width * 3 + 5), depth16_stride_(width * 2 + 6), depth32_stride_(width * 4 + 8),
          colour_(static_cast<std::size_t>(colour_stride_) * height),
          depth16_(static_cast<std::size_t>(depth16_stride_ / 2) * height),
          depth32_(static_cast<std::size_t>(depth32_stride_ / 4) * height)
    {
    }

    /// Renders frame n (0-based) into the buffers; the same n always gives
    /// the same frame.
    void render(int n)
    {
        rng_.state = (seed_ ^ (static_cast<std::uint32_t>(n) * 2654435761u)) | 1u;
        const int bw = std::max(1, w_ / 4);
        const int bh = std::max(1, h_ / 3);
        const int travel = std::max(1, w_ - bw);
        const int phase = (n * 3) % (2 * travel);
        const int bx = phase < travel ? phase : 2 * travel - phase;
        const int by = std::max(0, (h_ - bh) / 2 + static_cast<int>(std::lround(2.0 * std::sin(n * 0.1))));
        const float light = n < 100 ? 1.0f : (n < 200 ? 1.25f : 0.8f);
        const bool block_hole = n >= 150 && n < 180;
        for (int y = 0; y < h_; ++y) {
            std::uint8_t* c = colour_.data() + static_cast<std::size_t>(y) * colour_stride_;
            std::uint16_t* d16 = depth16_.data() + static_cast<std::size_t>(y) * (depth16_stride_ / 2);
            float* d32 = depth32_.data() + static_cast<std::size_t>(y) * (depth32_stride_ / 4);
            for (int x = 0; x < w_; ++x) {
                const bool in_box = x >= bx && x < bx + bw && y >= by && y < by + bh;
                float bgr[3];
                float mm;
                if (in_box) {
                    bgr[0] = 60.0f;
                    bgr[1] = 90.0f + static_cast<float>((x - bx) % 7);
                    bgr[2] = 190.0f;
                    mm = 1200.0f + static_cast<float>(y - by);
                } else {
                    bgr[0] = static_cast<float>(30 + (x * 7 + y * 3) % 150);
                    bgr[1] = static_cast<float>(40 + (x * 2 + y * 11) % 120);
                    bgr[2] = static_cast<float>(50 + ((x / 4) * 13 + (y / 4) * 5) % 140);
                    mm = 2000.0f + 3.0f * static_cast<float>(x % 300) + 2.0f * static_cast<float>(y % 300);
                }
                for (int k = 0; k < 3; ++k) {
                    const float v = bgr[k] * light + noise(3.0f);
                    c[3 * x + k] = static_cast<std::uint8_t>(std::min(255.0f, std::max(0.0f, std::round(v))));
                }
                mm += noise(4.0f);
                const std::uint32_t r = next() % 1000u;
                const bool rim = in_box && (x == bx || x == bx + bw - 1);
                const bool hole = r < 30u || (block_hole && x < w_ / 3 && y < h_ / 2) || (rim && r < 500u);
                d16[x] = hole ? std::uint16_t{0} : static_cast<std::uint16_t>(std::lround(mm));
                if (!hole)
                    d32[x] = mm * 0.001f;
                else if (r % 6u == 0u)
                    d32[x] = std::numeric_limits<float>::quiet_NaN();
                else if (r % 6u == 1u)
                    d32[x] = -1.0f;
                else if (r % 6u == 2u)
                    d32[x] = std::numeric_limits<float>::infinity();
                else if (r % 6u == 3u)
                    d32[x] = 1e-42f;  // a denormal: below 1 mm once converted, no reading
                else if (r % 6u == 4u)
                    d32[x] = 0.0004f;  // 0.4 mm, likewise
                else
                    d32[x] = 0.0f;
            }
        }
    }

    ImageView colour() const { return ImageView::bgr8(colour_.data(), w_, h_, colour_stride_); }
    ImageView depth16() const { return ImageView::depth16(depth16_.data(), w_, h_, depth16_stride_); }
    ImageView depth32() const { return ImageView::depth32f(depth32_.data(), w_, h_, depth32_stride_); }

    /// The colour frame in colour layout L, encoded from the B,G,R render by
    /// the layout's encode_bgr8 (rows padded, so strides are exercised).
    template <class L>
    ImageView colour_as() const
    {
        const int bpp = L::format.bytes_per_pixel;
        const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(w_) * bpp + 3;
        encoded_.resize(static_cast<std::size_t>(stride) * h_);
        for (int y = 0; y < h_; ++y)
            for (int x = 0; x < w_; ++x)
                L::encode_bgr8(colour_.data() + static_cast<std::size_t>(y) * colour_stride_ + 3 * x,
                               encoded_.data() + static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x) * bpp);
        return ImageView::of<L>(encoded_.data(), w_, h_, stride);
    }

    /// The inputs a policy P takes.
    template <class P>
    FrameInputs inputs() const
    {
        FrameInputs in;
        if constexpr (P::has_colour) in.colour = colour_as<typename P::colour_layout>();
        if constexpr (std::is_same_v<typename P::depth_layout, Depth16>) in.depth = depth16();
        if constexpr (std::is_same_v<typename P::depth_layout, DepthMetres32>) in.depth = depth32();
        return in;
    }

private:
    std::uint32_t next() { return rng_.next(); }
    /// Sum of three uniforms: bell-shaped, spread about `sigma`.
    float noise(float sigma)
    {
        float s = 0.0f;
        for (int i = 0; i < 3; ++i) s += static_cast<float>(next() % 2001u) / 1000.0f - 1.0f;
        return s * sigma;
    }

    int w_, h_;
    std::uint32_t seed_;
    XorShift32 rng_;
    int colour_stride_, depth16_stride_, depth32_stride_;
    std::vector<std::uint8_t> colour_;
    mutable std::vector<std::uint8_t> encoded_;  ///< colour_as's frame
    std::vector<std::uint16_t> depth16_;
    std::vector<float> depth32_;
};

/// The Kinect v1 default calibration (calibration.hpp) with both cameras'
/// intrinsics scaled to width x height (focal lengths and principal points
/// per axis; distortion, rotation and translation unchanged): the same rig
/// at another frame size, for runs of registration at any size.
inline Calibration kinect_v1_scaled(int width, int height)
{
    Calibration c = kinect_v1_calibration();
    for (Intrinsics* cam : {&c.colour, &c.depth}) {
        const double sx = static_cast<double>(width) / cam->width;
        const double sy = static_cast<double>(height) / cam->height;
        cam->width = width;
        cam->height = height;
        cam->fx *= sx;
        cam->cx *= sx;
        cam->fy *= sy;
        cam->cy *= sy;
    }
    validate(c);
    return c;
}

/// Result planes for a policy, allocated as the front end does (depth on
/// the colour grid).
template <class P>
Result make_result(int w, int h)
{
    Result r;
    for_each_plane(r, [&](int, PlaneSource source, auto& plane) {
        if (has_plane<P>(source, false)) plane = std::decay_t<decltype(plane)>(w, h);
    });
    return r;
}

/// Runs a backend through the front end, rgbdgmm::Segmenter, the inputs
/// of any policy given as one FrameInputs: the cross-checks test what a
/// program runs, checks and frame counting included.
template <class P, class Backend>
class Runner {
public:
    Runner(int w, int h, const typename Backend::Options& options = {}, const Params& params = Params{})
        : seg_(w, h, params, options)
    {
    }
    /// One frame at learning rate lr (negative = automatic, 1 = restart).
    const Result& apply(const FrameInputs& in, double lr)
    {
        if constexpr (P::has_colour && P::has_depth)
            return seg_.apply(in.colour, in.depth, lr);
        else if constexpr (P::has_colour)
            return seg_.apply(in.colour, lr);
        else
            return seg_.apply(in.depth, lr);
    }
    /// The model, frames_seen included.
    State state() const { return seg_.state(); }
    void set_state(const State& s) { seg_.set_state(s); }
    const Result& result() const { return seg_.result(); }

private:
    Segmenter<P, Backend> seg_;
};

/// The one path around the front end: a backend's engine given each
/// frame's constants directly, for the values no Params derive (a learning
/// rate of 1e-30, both variance clamps equal, no pruning prior) and for
/// models the front end would refuse (weights summing past 1, denormals).
/// Nothing else in the tests drives an engine frame by frame.
template <class P, class Backend>
class EngineRunner {
public:
    EngineRunner(int w, int h, const typename Backend::Options& options = {})
        : engine_(w, h, w, h, options), result_(make_result<P>(w, h))
    {
    }
    const Result& apply(const FrameInputs& in, const FrameParams& fp)
    {
        engine_.process(in, fp, result_);
        return result_;
    }
    const State& state() const { return engine_.state(); }
    void set_state(const State& s) { engine_.set_state(s); }
    const Result& result() const { return result_; }

private:
    typename Backend::template Engine<P> engine_;
    Result result_;
};

inline std::string hex_of(const void* p, std::size_t n)
{
    static const char* digits = "0123456789abcdef";
    std::string s = "0x";
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = n; i-- > 0;) {  // little-endian: most significant byte last
        s += digits[b[i] >> 4];
        s += digits[b[i] & 15];
    }
    return s;
}

template <class T>
std::string value_text(const T& v)
{
    std::ostringstream o;
    o << hex_of(&v, sizeof(T));
    if constexpr (std::is_floating_point_v<T>) {
        o.precision(9);
        o << " (" << v << ")";
    } else {
        o << " (" << static_cast<long long>(v) << ")";
    }
    return o.str();
}

/// Compares two planes byte for byte; on a difference appends to `report`
/// the first `show` differing entries (field, mode, channel, x, y, both
/// values in hex) and how many differ. `channels` = entries per mode (1 for
/// weight/variance/masks, C for means); `per_pixel` = 0 for a plane of one
/// value per pixel (no mode).
template <class T>
bool compare_plane(const std::vector<T>& ref, const std::vector<T>& got, const char* field, int width, int plane,
                   int channels, bool per_mode, std::string& report, int show = 5)
{
    if (ref.size() != got.size()) {
        report += std::string(field) + ": sizes differ (" + std::to_string(ref.size()) + " vs " +
                  std::to_string(got.size()) + ")\n";
        return false;
    }
    if (ref.empty() || std::memcmp(ref.data(), got.data(), ref.size() * sizeof(T)) == 0) return true;
    std::size_t count = 0;
    std::ostringstream o;
    for (std::size_t i = 0; i < ref.size(); ++i) {
        if (std::memcmp(&ref[i], &got[i], sizeof(T)) == 0) continue;
        if (static_cast<int>(count) < show) {
            const int pixel = static_cast<int>(i % static_cast<std::size_t>(plane));
            const int mc = static_cast<int>(i / static_cast<std::size_t>(plane));
            o << "  " << field;
            if (per_mode) o << " mode " << mc / channels;
            if (channels > 1) o << " channel " << mc % channels;
            o << " x " << pixel % width << " y " << pixel / width << ": expected " << value_text(ref[i]) << ", got "
              << value_text(got[i]) << "\n";
        }
        ++count;
    }
    report += o.str() + "  " + field + ": " + std::to_string(count) + " of " + std::to_string(ref.size()) +
              " entries differ\n";
    return false;
}

inline bool compare_mixture(const MixtureState& a, const MixtureState& b, const char* name, std::string& report)
{
    if (!a.same_shape(b)) {
        report += std::string(name) + ": shapes differ\n";
        return false;
    }
    const int plane = a.plane();
    const std::string n(name);
    bool ok = true;
    ok &= compare_plane(a.weight, b.weight, (n + ".weight").c_str(), a.width, plane, 1, true, report);
    ok &= compare_plane(a.variance, b.variance, (n + ".variance").c_str(), a.width, plane, 1, true, report);
    ok &= compare_plane(a.mean, b.mean, (n + ".mean").c_str(), a.width, plane, a.channels, true, report);
    ok &= compare_plane(a.modes_used, b.modes_used, (n + ".modes_used").c_str(), a.width, plane, 1, false, report);
    return ok;
}

/// What compare_state compares besides the planes: the policy record too,
/// or not (two policies that differ only in their colour layout, whose
/// models must hold the same bytes, record different layouts).
enum class PolicyRecord { compared, not_compared };

/// Whole model, field by field: every plane, frames_seen (the clock of the
/// automatic learning rate) and, unless told otherwise, the policy record.
inline bool compare_state(const State& a, const State& b, std::string& report,
                          PolicyRecord policy = PolicyRecord::compared)
{
    bool ok = true;
    if (a.frames_seen != b.frames_seen) {
        report += "frames_seen: expected " + std::to_string(a.frames_seen) + ", got " + std::to_string(b.frames_seen) + "\n";
        ok = false;
    }
    if (policy == PolicyRecord::compared && a.policy != b.policy) {
        report += "policy: expected " + a.policy.describe() + ", got " + b.policy.describe() + "\n";
        ok = false;
    }
    ok &= compare_mixture(a.colour, b.colour, "colour", report);
    ok &= compare_mixture(a.depth, b.depth, "depth", report);
    const int w = a.colour.width > 0 ? a.colour.width : 1;
    const int plane = static_cast<int>(a.fusion_counter.size());
    ok &= compare_plane(a.fusion_counter, b.fusion_counter, "fusion_counter", w, plane > 0 ? plane : 1, 1, false, report);
    ok &= compare_plane(a.fusion_output, b.fusion_output, "fusion_output", w, plane > 0 ? plane : 1, 1, false, report);
    return ok;
}

template <class T>
bool compare_result_plane(const Plane<T>& a, const Plane<T>& b, const char* name, std::string& report)
{
    if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
        report += std::string(name) + ": shapes differ\n";
        return false;
    }
    return compare_plane(a.data, b.data, name, a.width > 0 ? a.width : 1, a.width * a.height > 0 ? a.width * a.height : 1,
                         1, false, report);
}

namespace detail {

/// Converts to anything: an aggregate can be initialised from as many of
/// these as it has members, and not from more.
struct any_field {
    template <class T>
    operator T() const;
};

template <class T, std::size_t... I>
constexpr auto initialisable(std::index_sequence<I...>, int) -> decltype(T{(static_cast<void>(I), any_field{})...}, true)
{
    return true;
}
template <class T, std::size_t... I>
constexpr bool initialisable(std::index_sequence<I...>, ...)
{
    return false;
}

/// The largest n <= N that initialises T: counting down, so no partial
/// initialisation is ever formed (Clang warns of missing initialisers).
template <class T, std::size_t N = 16>
constexpr int member_count()
{
    if constexpr (N == 0 || initialisable<T>(std::make_index_sequence<N>{}, 0))
        return static_cast<int>(N);
    else
        return member_count<T, N - 1>();
}

/// An aggregate's members as a tuple of references (const for a const one),
/// in declaration order; a template, so only the branch for its count is
/// compiled.
template <class R>
auto members_of(R& r)
{
    constexpr int n = member_count<R>();
    static_assert(n >= 8 && n <= 12, "xcheck::members_of: give this count of members its line");
    if constexpr (n == 8) {
        auto& [a, b, c, d, e, f, g, h] = r;
        return std::tie(a, b, c, d, e, f, g, h);
    } else if constexpr (n == 9) {
        auto& [a, b, c, d, e, f, g, h, i] = r;
        return std::tie(a, b, c, d, e, f, g, h, i);
    } else if constexpr (n == 10) {
        auto& [a, b, c, d, e, f, g, h, i, j] = r;
        return std::tie(a, b, c, d, e, f, g, h, i, j);
    } else if constexpr (n == 11) {
        auto& [a, b, c, d, e, f, g, h, i, j, k] = r;
        return std::tie(a, b, c, d, e, f, g, h, i, j, k);
    } else {
        auto& [a, b, c, d, e, f, g, h, i, j, k, l] = r;
        return std::tie(a, b, c, d, e, f, g, h, i, j, k, l);
    }
}

template <class T>
struct is_plane : std::false_type {};
template <class T>
struct is_plane<Plane<T>> : std::true_type {};

/// The member's name where it is a plane of the table (frame.hpp), else
/// its position.
inline std::string member_name(const Result& r, const void* member, std::size_t index)
{
    std::string found;
    for_each_plane(r, [&](int k, PlaneSource, const auto& plane) {
        if (&plane == member) found = plane::name(k);
    });
    return found.empty() ? "Result member " + std::to_string(index) : found;
}

template <class Tuple, std::size_t... I>
int compare_members(const Result& a, const Result& b, std::string& report, std::index_sequence<I...>)
{
    const auto ta = members_of(a);
    const auto tb = members_of(b);
    static_assert((is_plane<std::decay_t<std::tuple_element_t<I, Tuple>>>::value && ...),
                  "xcheck::compare_result compares Plane members only; compare this new member by hand");
    int differing = 0;
    ((differing += !compare_result_plane(std::get<I>(ta), std::get<I>(tb),
                                         member_name(a, &std::get<I>(ta), I).c_str(), report)),
     ...);
    return differing;
}

}  // namespace detail

/// How many members Result has; every one is a plane that compare_result
/// compares.
constexpr int result_planes = detail::member_count<Result>();

/// Every plane of the results, whatever planes Result has (masks, margins,
/// the registered planes, which are empty unless depth was registered).
/// Returns false and appends to `report` where any differs.
inline bool compare_result(const Result& a, const Result& b, std::string& report)
{
    using Members = decltype(detail::members_of(a));
    return detail::compare_members<Members>(a, b, report,
                                            std::make_index_sequence<std::tuple_size_v<Members>>{}) == 0;
}

/// Calls f(type_tag<P>{}) (named_types.hpp) for each P.
template <class... Ps, class F>
void for_each_type(F&& f)
{
    (f(type_tag<Ps>{}), ...);
}

/// The layouts every cross-check covers, for M Gaussians.
template <int M, class F>
void for_each_layout(F&& f)
{
    for_each_type<Policy<Mixtures<M>, ColourBgr8, NoDepth>, Policy<Mixtures<M>, NoColour, Depth16>,
                  Policy<Mixtures<M>, NoColour, DepthMetres32>, Policy<Mixtures<M>, ColourBgr8, Depth16>,
                  Policy<Mixtures<M>, ColourBgr8, DepthMetres32>, Policy<Mixtures<M>, AugmentedBgrd, Depth16>,
                  Policy<Mixtures<M>, AugmentedBgrd, DepthMetres32>>(f);
}

/// The colour layouts besides ColourBgr8, for M Gaussians: alone and with
/// each depth layout.
template <int M, class F>
void for_each_other_colour_layout(F&& f)
{
    for_each_type<Policy<Mixtures<M>, ColourRgb8, NoDepth>, Policy<Mixtures<M>, ColourRgb8, Depth16>,
                  Policy<Mixtures<M>, ColourBgra8, DepthMetres32>, Policy<Mixtures<M>, ColourRgba8, Depth16>,
                  Policy<Mixtures<M>, Gray8, NoDepth>,
                  Policy<Mixtures<M>, Gray8, Depth16>>(f);
}

/// What a rule's name leaves out: Hysteresis<K>'s K.
template <class Rule>
struct rule_suffix {
    static std::string text() { return ""; }
};
template <int K>
struct rule_suffix<Hysteresis<K>> {
    static std::string text() { return "<" + std::to_string(K) + ">"; }
};

template <class P>
std::string policy_name()
{
    std::string s = "M=" + std::to_string(P::modes) + " " + P::colour_layout::name + "+" + P::depth_layout::name;
    if constexpr (P::fuses) s += std::string(" fusion ") + P::fusion::name + rule_suffix<typename P::fusion>::text();
    return s;
}

/// The learning rate of frame n of a cross-check run: automatic, with a few
/// frames of 0 (classify only) and a restart at 1 in the middle.
inline double schedule_rate(int n)
{
    if (n >= 120 && n < 125) return 0.0;
    if (n == 230) return 1.0;
    if (n >= 260 && n < 263) return 0.02;
    return -1.0;
}

/// 37x19 depth -> 41x23 colour: different focal lengths and principal
/// points, distortion on both cameras, a rotation of a few degrees and a
/// 6 cm baseline, so samples collide, cracks open and occlusions appear.
inline Calibration odd_calibration()
{
    Calibration c;
    c.depth.width = 37;
    c.depth.height = 19;
    c.depth.fx = 33.0;
    c.depth.fy = 31.5;
    c.depth.cx = 17.8;
    c.depth.cy = 9.3;
    c.depth.k1 = -0.12;
    c.depth.k2 = 0.05;
    c.depth.p1 = 0.002;
    c.depth.p2 = -0.001;
    c.colour.width = 41;
    c.colour.height = 23;
    c.colour.fx = 40.5;
    c.colour.fy = 39.0;
    c.colour.cx = 20.2;
    c.colour.cy = 11.6;
    c.colour.k1 = 0.08;
    c.colour.k2 = -0.03;
    c.colour.p2 = 0.0015;
    c.colour.k3 = 0.01;
    const double a = 0.05, b = -0.03;  // radians about y, then x
    Eigen::Matrix3d ry, rx;
    ry << std::cos(a), 0.0, std::sin(a), 0.0, 1.0, 0.0, -std::sin(a), 0.0, std::cos(a);
    rx << 1.0, 0.0, 0.0, 0.0, std::cos(b), -std::sin(b), 0.0, std::sin(b), std::cos(b);
    c.rotation = rx * ry;
    c.translation = Eigen::Vector3d(0.06, 0.004, -0.01);
    return c;
}

}  // namespace xcheck
