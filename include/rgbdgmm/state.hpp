// rgbdgmm/state.hpp - the model, in the one layout every backend shares.
//
//  State
//  ├─ colour : MixtureState  (plane = width x height of the colour frame)
//  │    weight   [M][plane]      float
//  │    variance [M][plane]      float
//  │    mean     [M][C][plane]   float     C = 3 (B,G,R) or 4 (B,G,R,D augmented)
//  │    modes    [plane]         uint8     modes in use, sorted by weight
//  ├─ depth  : MixtureState  (plane = width x height of the depth frame, C = 1, mm)
//  ├─ fusion_counter [plane]     int8      fusion rule's counter (colour frame)
//  ├─ fusion_output  [plane]     uint8     previous fused output, 0 or 1
//  ├─ frames_seen                frames learned since the model was empty
//  └─ policy                     which policy the model belongs to (not
//                                compared by ==; empty in a hand-made state)
//
// Index functions: kernel/state.h. Planes hold no padding and unused mode
// slots hold zeros, so two states are equal exactly when their bytes are.
// state_problem() says what in a state no model can hold; set_state and
// load_state refuse such states.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "file_check.hpp"
#include "kernel/state.h"
#include "policy.hpp"

namespace rgbdgmm {

/// The policy a state belongs to, as save_state records it: a model is only
/// meaningful to a segmenter of the same policy.
struct StatePolicy {
    int modes = 0;          ///< M; 0 = not recorded (a hand-made state)
    std::string colour;     ///< colour layout's name (layout.hpp), e.g. "ColourBgr8", "NoColour"
    std::string depth;      ///< depth layout: "Depth16", "DepthMetres32", "NoDepth"
    std::string fusion;     ///< the fusion rule's name; "none" where nothing is fused
    int counter_limit = 127;  ///< the rule's counter range [-limit, limit]

    bool empty() const { return modes == 0; }
    std::string describe() const
    {
        if (empty()) return "(no policy recorded)";
        return "Mixtures<" + std::to_string(modes) + ">, " + colour + ", " + depth + ", fusion " + fusion +
               " (counter limit " + std::to_string(counter_limit) + ")";
    }
    bool operator==(const StatePolicy& o) const
    {
        return modes == o.modes && colour == o.colour && depth == o.depth && fusion == o.fusion &&
               counter_limit == o.counter_limit;
    }
    bool operator!=(const StatePolicy& o) const { return !(*this == o); }
};


template <class P>
StatePolicy state_policy()
{
    StatePolicy s;
    s.modes = P::modes;
    s.colour = P::colour_layout::name;
    s.depth = P::depth_layout::name;
    // A policy that fuses nothing keeps no fusion planes: its rule is moot.
    s.fusion = P::fuses ? P::fusion::name : "none";
    s.counter_limit = P::fuses ? fusion_counter_limit<typename P::fusion>::value : 0;
    return s;
}

struct MixtureState {
    int modes = 0;     ///< M, slots per pixel
    int channels = 0;  ///< C
    int width = 0;
    int height = 0;
    std::vector<float> weight;
    std::vector<float> variance;
    std::vector<float> mean;
    std::vector<std::uint8_t> modes_used;

    MixtureState() = default;
    MixtureState(int m, int c, int w, int h)
        : modes(m), channels(c), width(w), height(h),
          weight(static_cast<std::size_t>(m) * w * h), variance(weight.size()),
          mean(static_cast<std::size_t>(m) * c * w * h), modes_used(static_cast<std::size_t>(w) * h)
    {
    }
    int plane() const { return width * height; }
    bool empty() const { return modes_used.empty(); }
    bool same_shape(const MixtureState& o) const
    {
        return modes == o.modes && channels == o.channels && width == o.width && height == o.height;
    }
    void clear()
    {
        std::fill(weight.begin(), weight.end(), 0.0f);
        std::fill(variance.begin(), variance.end(), 0.0f);
        std::fill(mean.begin(), mean.end(), 0.0f);
        std::fill(modes_used.begin(), modes_used.end(), std::uint8_t{0});
    }
    bool operator==(const MixtureState& o) const
    {
        return same_shape(o) && weight == o.weight && variance == o.variance && mean == o.mean && modes_used == o.modes_used;
    }
};

struct State {
    MixtureState colour;  ///< empty when the policy has no colour stream
    MixtureState depth;   ///< empty without a separate depth mixture
    std::vector<std::int8_t> fusion_counter;  ///< empty when nothing is fused
    std::vector<std::uint8_t> fusion_output;
    std::uint64_t frames_seen = 0;
    StatePolicy policy;

    /// The state a policy needs for a colour frame of width x height and a
    /// depth frame of depth_width x depth_height.
    template <class P>
    static State for_policy(int width, int height, int depth_width, int depth_height)
    {
        State s;
        s.policy = state_policy<P>();
        if (P::has_colour) s.colour = MixtureState(P::modes, P::colour_channels, width, height);
        if (P::depth_mixture) s.depth = MixtureState(P::modes, 1, depth_width, depth_height);
        if (P::fuses) {
            s.fusion_counter.assign(static_cast<std::size_t>(width) * height, 0);
            s.fusion_output.assign(static_cast<std::size_t>(width) * height, 0);
        }
        return s;
    }

    void clear()
    {
        colour.clear();
        depth.clear();
        std::fill(fusion_counter.begin(), fusion_counter.end(), std::int8_t{0});
        std::fill(fusion_output.begin(), fusion_output.end(), std::uint8_t{0});
        frames_seen = 0;
    }
    bool same_shape(const State& o) const
    {
        return colour.same_shape(o.colour) && depth.same_shape(o.depth) && fusion_counter.size() == o.fusion_counter.size();
    }
    bool operator==(const State& o) const
    {
        return colour == o.colour && depth == o.depth && fusion_counter == o.fusion_counter &&
               fusion_output == o.fusion_output && frames_seen == o.frames_seen;
    }
    bool operator!=(const State& o) const { return !(*this == o); }
};

/// The largest frames_seen a state may hold: far beyond any stream, and far
/// enough below 2^64 that counting on can never wrap.
constexpr std::uint64_t max_frames_seen = std::uint64_t{1} << 62;
/// The largest plane (width x height) a stored mixture may have.
constexpr std::int64_t max_state_plane = std::int64_t{1} << 26;

namespace detail {
inline std::string pixel_name(const MixtureState& m, std::size_t p)
{
    const std::size_t w = static_cast<std::size_t>(m.width);
    return "pixel " + std::to_string(p) + " (x " + std::to_string(p % w) + ", y " + std::to_string(p / w) + ")";
}
/// A float slot's bits are zero (not -0.0), as unused slots must be.
inline bool zero_bits(float v) { return v == 0.0f && !std::signbit(v); }

inline std::string mixture_problem(const MixtureState& m, const std::string& name)
{
    const bool absent = m.modes == 0 && m.channels == 0 && m.width == 0 && m.height == 0;
    if (absent) {
        if (m.weight.empty() && m.variance.empty() && m.mean.empty() && m.modes_used.empty()) return "";
        return name + " mixture has no shape but holds data";
    }
    if (m.modes < 1 || m.modes > RGBDGMM_MAX_MODES || m.channels < 1 || m.channels > RGBDGMM_MAX_CHANNELS ||
        m.width < 1 || m.height < 1 || static_cast<std::int64_t>(m.width) * m.height > max_state_plane)
        return name + " mixture has an impossible shape: " + std::to_string(m.modes) + " modes, " +
               std::to_string(m.channels) + " channels, " + std::to_string(m.width) + "x" + std::to_string(m.height) +
               " (expected 1.." + std::to_string(RGBDGMM_MAX_MODES) + " modes, 1.." +
               std::to_string(RGBDGMM_MAX_CHANNELS) + " channels, at most 2^26 pixels)";
    const std::size_t plane = static_cast<std::size_t>(m.plane());
    const std::size_t slots = plane * static_cast<std::size_t>(m.modes);
    if (m.weight.size() != slots || m.variance.size() != slots ||
        m.mean.size() != slots * static_cast<std::size_t>(m.channels) || m.modes_used.size() != plane)
        return name + " mixture's planes do not have the sizes its shape gives";
    for (std::size_t p = 0; p < plane; ++p) {
        const int used = m.modes_used[p];
        if (used > m.modes)
            return name + ".modes_used at " + pixel_name(m, p) + " = " + std::to_string(used) + "; expected 0.." +
                   std::to_string(m.modes);
        for (int k = 0; k < m.modes; ++k) {
            const std::size_t i = static_cast<std::size_t>(rgbdgmm_mode_index(k, static_cast<int>(p), static_cast<int>(plane)));
            const float w = m.weight[i], v = m.variance[i];
            const std::string where = " at " + pixel_name(m, p) + ", mode " + std::to_string(k);
            if (k >= used) {
                bool zero = zero_bits(w) && zero_bits(v);
                for (int c = 0; c < m.channels; ++c)
                    zero = zero && zero_bits(m.mean[rgbdgmm_mean_index(k, c, m.channels, static_cast<int>(p), static_cast<int>(plane))]);
                if (!zero) return name + " mixture" + where + ": an unused slot holds non-zero values";
                continue;
            }
            // Weights are normalised after every update: each is in [0, 1],
            // allowing for the rounding of that division.
            if (!(w >= 0.0f && w <= 1.0001f))
                return name + ".weight" + where + " = " + std::to_string(static_cast<double>(w)) + "; expected a value in [0, 1]";
            if (!(v > 0.0f && std::isfinite(v)))
                return name + ".variance" + where + " = " + std::to_string(static_cast<double>(v)) + "; expected a finite value > 0";
            for (int c = 0; c < m.channels; ++c) {
                const float mu = m.mean[rgbdgmm_mean_index(k, c, m.channels, static_cast<int>(p), static_cast<int>(plane))];
                if (!std::isfinite(mu))
                    return name + ".mean" + where + ", channel " + std::to_string(c) + " = " + std::to_string(static_cast<double>(mu)) +
                           "; expected a finite value";
            }
        }
    }
    return "";
}
}  // namespace detail

/// What in `s` no model can hold, or "" when nothing: a mixture whose planes
/// do not fit its shape, modes_used above M, a NaN, infinite or negative
/// weight or variance, non-zero unused slots, fusion planes not of the colour
/// frame's size, a fused output other than 0 or 1, a counter outside
/// [-counter_limit, counter_limit], frames_seen >= max_frames_seen. Messages
/// name the field and the pixel.
inline std::string state_problem(const State& s, int counter_limit)
{
    const std::pair<const MixtureState*, const char*> mixtures[2] = {{&s.colour, "colour"}, {&s.depth, "depth"}};
    for (const auto& [m, name] : mixtures) {
        const std::string problem = detail::mixture_problem(*m, name);
        if (!problem.empty()) return problem;
        if (!s.policy.empty() && !m->empty() && m->modes != s.policy.modes)
            return std::string(name) + " mixture has " + std::to_string(m->modes) + " modes; its policy " +
                   s.policy.describe() + " has " + std::to_string(s.policy.modes);
    }
    const std::size_t n = s.fusion_counter.size();
    if (s.fusion_output.size() != n || (n != 0 && n != static_cast<std::size_t>(s.colour.plane())))
        return "fusion planes have " + std::to_string(n) + " and " + std::to_string(s.fusion_output.size()) +
               " entries; expected none or one per colour pixel (" + std::to_string(s.colour.plane()) + ")";
    for (std::size_t p = 0; p < n; ++p) {
        if (s.fusion_output[p] > 1)
            return "fusion_output at " + detail::pixel_name(s.colour, p) + " = " + std::to_string(s.fusion_output[p]) +
                   "; expected 0 or 1";
        const int c = s.fusion_counter[p];
        if (c < -counter_limit || c > counter_limit)
            return "fusion_counter at " + detail::pixel_name(s.colour, p) + " = " + std::to_string(c) + "; expected " +
                   std::to_string(-counter_limit) + ".." + std::to_string(counter_limit) + " for this fusion rule";
    }
    if (s.frames_seen >= max_frames_seen)
        return "frames_seen = " + std::to_string(s.frames_seen) + "; expected below 2^62";
    return "";
}

// ---------------------------------------------------------------------------
// Binary format 2 (little-endian), as written by save_state:
//   char[8]  "RGBDGMM2"
//   policy:  int32 modes, int32 counter_limit (modes 0: none recorded), then
//            three strings, each uint8 length + that many chars (no NUL):
//            colour layout, depth layout, fusion rule name (StatePolicy)
//   uint64   frames_seen
//   2 x mixture, colour then depth:
//     int32 modes, channels, width, height      (all 0 for an absent mixture)
//     float weight[modes*w*h], variance[modes*w*h], mean[modes*channels*w*h]
//     uint8 modes_used[w*h]
//   uint32   n = fusion plane size (0 when nothing is fused)
//   int8     fusion_counter[n]; uint8 fusion_output[n]
//   uint64   FNV-1a 64 of every byte above, magic included
// and nothing after it. Planes in the order and layout of kernel/state.h.
// load_state checks each block's size against what is left of the file
// before allocating it, the checksum, and then state_problem(). Format 1
// ("RGBDGMM1": no policy, no checksum) is refused.
// ---------------------------------------------------------------------------
namespace detail {
inline bool host_is_little_endian()
{
    const std::uint32_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    return b == 1;
}

/// FNV-1a, 64 bits (Fowler, Noll, Vo): h = (h ^ byte) * prime, per byte. The
/// project's one hash: the state file's checksum, the OpenCL program cache
/// key and the tests' digests of whole runs.
constexpr std::uint64_t fnv1a_start = 14695981039346656037ull;
inline std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n)
{
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

constexpr char state_magic[8] = {'R', 'G', 'B', 'D', 'G', 'M', 'M', '2'};
constexpr char state_magic_v1[8] = {'R', 'G', 'B', 'D', 'G', 'M', 'M', '1'};

/// Writes and sums what it writes.
struct StateWriter {
    std::ostream& out;
    std::uint64_t sum = fnv1a_start;
    template <class T>
    void put(const T* p, std::size_t n)
    {
        sum = fnv1a(sum, p, n * sizeof(T));
        out.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n * sizeof(T)));
    }
    template <class T>
    void put(const T& v) { put(&v, 1); }
    void put_string(const std::string& s)  // at most 255 chars: checked before the file is opened
    {
        put(static_cast<std::uint8_t>(s.size()));
        put(s.data(), s.size());
    }
};

/// Reads from a file of known length and sums what it reads; every read and
/// every allocation is checked against the bytes left first.
struct StateReader {
    std::ifstream in;
    const std::string& path;
    std::uint64_t left;
    std::uint64_t sum = fnv1a_start;

    [[noreturn]] void fail(const std::string& what) const
    {
        throw std::runtime_error("rgbdgmm: state file " + path + " " + what);
    }
    void need(std::uint64_t bytes, const std::string& what) const
    {
        if (bytes > left)
            fail("is truncated: " + what + " needs " + std::to_string(bytes) + " bytes, " + std::to_string(left) +
                 " are left");
    }
    template <class T>
    void get(T* p, std::size_t n, const std::string& what)
    {
        const std::uint64_t bytes = static_cast<std::uint64_t>(n) * sizeof(T);
        need(bytes, what);
        in.read(reinterpret_cast<char*>(p), static_cast<std::streamsize>(bytes));
        if (!in) fail("could not be read (" + what + ")");
        left -= bytes;
        sum = fnv1a(sum, p, static_cast<std::size_t>(bytes));
    }
    template <class T>
    T get(const std::string& what)
    {
        T v;
        get(&v, 1, what);
        return v;
    }
    std::string get_string(const std::string& what)
    {
        std::string s(get<std::uint8_t>(what), '\0');
        get(s.data(), s.size(), what);
        return s;
    }
};

inline void read_mixture(StateReader& r, MixtureState& m, const std::string& name)
{
    std::int32_t d[4];
    r.get(d, 4, name + " mixture's shape");
    if (d[0] == 0 && d[1] == 0 && d[2] == 0 && d[3] == 0) return;
    if (d[0] < 1 || d[0] > RGBDGMM_MAX_MODES || d[1] < 1 || d[1] > RGBDGMM_MAX_CHANNELS || d[2] < 1 || d[3] < 1 ||
        static_cast<std::int64_t>(d[2]) * d[3] > max_state_plane)
        r.fail("has an impossible " + name + " mixture shape: " + std::to_string(d[0]) + " modes, " + std::to_string(d[1]) +
               " channels, " + std::to_string(d[2]) + "x" + std::to_string(d[3]));
    const std::uint64_t plane = static_cast<std::uint64_t>(d[2]) * static_cast<std::uint64_t>(d[3]);
    const std::uint64_t floats = plane * static_cast<std::uint64_t>(d[0]) * (2 + static_cast<std::uint64_t>(d[1]));
    // Before allocating: the file must hold every byte of this mixture.
    r.need(floats * sizeof(float) + plane, name + " mixture (" + std::to_string(d[2]) + "x" + std::to_string(d[3]) + ")");
    m = MixtureState(d[0], d[1], d[2], d[3]);
    r.get(m.weight.data(), m.weight.size(), name + " weights");
    r.get(m.variance.data(), m.variance.size(), name + " variances");
    r.get(m.mean.data(), m.mean.size(), name + " means");
    r.get(m.modes_used.data(), m.modes_used.size(), name + " modes_used");
}
}  // namespace detail

/// Writes `s` in the format above, through a temporary file renamed into
/// place. Throws std::invalid_argument for an empty path or a state state_problem() refuses,
/// std::runtime_error where the file cannot be written or `path` names
/// something other than a regular file (a device such as /dev/null, a pipe,
/// a folder): the rename would put the file in its place.
inline void save_state(const State& s, const std::string& path)
{
    // Before anything else: "" would become a file named ".partial" and a failed rename.
    if (path.empty()) throw std::invalid_argument("rgbdgmm: save_state: an empty path; expected a file name");
    if (!detail::host_is_little_endian()) throw std::runtime_error("rgbdgmm: save_state supports little-endian hosts only");
    const std::string problem = state_problem(s, s.policy.counter_limit);
    if (!problem.empty()) throw std::invalid_argument("rgbdgmm: save_state: " + problem);
    for (const std::string* name : {&s.policy.colour, &s.policy.depth, &s.policy.fusion})
        if (name->size() > 255)
            throw std::invalid_argument("rgbdgmm: save_state: policy name '" + *name + "' is longer than 255 characters");
    const std::string unwritable = detail::output_file_problem(path);
    if (!unwritable.empty()) throw std::runtime_error("rgbdgmm: cannot write state file " + path + ": it " + unwritable);
    const std::string tmp = path + ".partial";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("rgbdgmm: cannot write state file " + path);
        detail::StateWriter w{out};
        w.put(detail::state_magic, 8);
        w.put(static_cast<std::int32_t>(s.policy.modes));
        w.put(static_cast<std::int32_t>(s.policy.counter_limit));
        for (const std::string* name : {&s.policy.colour, &s.policy.depth, &s.policy.fusion}) w.put_string(*name);
        w.put(s.frames_seen);
        for (const MixtureState* m : {&s.colour, &s.depth}) {
            const std::int32_t dims[4] = {m->modes, m->channels, m->width, m->height};
            w.put(dims, 4);
            w.put(m->weight.data(), m->weight.size());
            w.put(m->variance.data(), m->variance.size());
            w.put(m->mean.data(), m->mean.size());
            w.put(m->modes_used.data(), m->modes_used.size());
        }
        const std::uint32_t n = static_cast<std::uint32_t>(s.fusion_counter.size());
        w.put(n);
        w.put(s.fusion_counter.data(), n);
        w.put(s.fusion_output.data(), n);
        const std::uint64_t sum = w.sum;
        w.put(sum);
        if (!out.flush()) {
            out.close();
            std::remove(tmp.c_str());  // a failed save leaves no partial file behind
            throw std::runtime_error("rgbdgmm: failed writing state file " + path + " (disk full?)");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error("rgbdgmm: cannot rename " + tmp + " to " + path);
    }
}

/// Reads a file written by save_state. Throws std::runtime_error naming the
/// file and what is wrong: not a regular file, not a state, truncated, a
/// checksum mismatch, trailing bytes, or a value no model can hold
/// (std::invalid_argument for an empty path).
inline State load_state(const std::string& path)
{
    if (path.empty()) throw std::invalid_argument("rgbdgmm: load_state: an empty path; expected a file name");
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) throw std::runtime_error("rgbdgmm: cannot open state file " + path);
    if (std::filesystem::is_directory(st))
        throw std::runtime_error("rgbdgmm: state file " + path + " is a directory, not a regular file");
    if (!std::filesystem::is_regular_file(st)) throw std::runtime_error("rgbdgmm: state file " + path + " is not a regular file");
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) throw std::runtime_error("rgbdgmm: cannot open state file " + path);
    detail::StateReader r{std::ifstream(path, std::ios::binary), path, static_cast<std::uint64_t>(size)};
    if (!r.in) throw std::runtime_error("rgbdgmm: cannot open state file " + path);

    char magic[8];
    r.get(magic, 8, "the magic");
    if (std::memcmp(magic, detail::state_magic_v1, 8) == 0)
        r.fail("is in format 1 (no policy, no checksum), written by an older rgbdgmm; this one reads format 2 (RGBDGMM2)");
    if (std::memcmp(magic, detail::state_magic, 8) != 0)
        r.fail("is not an rgbdgmm state file (expected magic RGBDGMM2)");
    State s;
    s.policy.modes = r.get<std::int32_t>("the policy");
    s.policy.counter_limit = r.get<std::int32_t>("the policy");
    s.policy.colour = r.get_string("the policy");
    s.policy.depth = r.get_string("the policy");
    s.policy.fusion = r.get_string("the policy");
    if (s.policy.modes < 0 || s.policy.modes > RGBDGMM_MAX_MODES || s.policy.counter_limit < 0 || s.policy.counter_limit > 127)
        r.fail("records an impossible policy: " + std::to_string(s.policy.modes) + " modes, counter limit " +
               std::to_string(s.policy.counter_limit) + " (expected 0..8 and 0..127)");
    s.frames_seen = r.get<std::uint64_t>("frames_seen");
    detail::read_mixture(r, s.colour, "colour");
    detail::read_mixture(r, s.depth, "depth");
    const std::uint32_t n = r.get<std::uint32_t>("the fusion plane size");
    if (n != 0 && n != static_cast<std::uint32_t>(s.colour.plane()))
        r.fail("has fusion planes of " + std::to_string(n) + " pixels; the colour frame has " +
               std::to_string(s.colour.plane()));
    r.need(2 * static_cast<std::uint64_t>(n), "the fusion planes");
    s.fusion_counter.resize(n);
    s.fusion_output.resize(n);
    r.get(s.fusion_counter.data(), n, "fusion_counter");
    r.get(s.fusion_output.data(), n, "fusion_output");
    const std::uint64_t expected = r.sum;
    const std::uint64_t recorded = r.get<std::uint64_t>("the checksum");
    if (r.left != 0) r.fail("has " + std::to_string(r.left) + " bytes after the end of the state");
    if (recorded != expected) r.fail("is corrupt: its checksum does not match its contents");
    const std::string problem = state_problem(s, s.policy.counter_limit);
    if (!problem.empty()) r.fail("holds a value no model can: " + problem);
    return s;
}

}  // namespace rgbdgmm
