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
//  └─ frames_seen                frames learned since the model was empty
//
// Index functions: kernel/state.h. Planes hold no padding and unused mode
// slots hold zeros, so two states are equal exactly when their bytes are.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/state.h"

namespace rgbdgmm {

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

    /// The state a policy needs for a colour frame of width x height and a
    /// depth frame of depth_width x depth_height.
    template <class P>
    static State for_policy(int width, int height, int depth_width, int depth_height)
    {
        State s;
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

// ---------------------------------------------------------------------------
// Binary format (little-endian), as written by save_state:
//   char[8]  "RGBDGMM1"
//   uint64   frames_seen
//   2 x mixture, colour then depth:
//     int32 modes, channels, width, height      (all 0 for an absent mixture)
//     float weight[modes*w*h], variance[modes*w*h], mean[modes*channels*w*h]
//     uint8 modes_used[w*h]
//   uint32   n = fusion plane size (0 when nothing is fused)
//   int8     fusion_counter[n]; uint8 fusion_output[n]
// Planes in the order and layout of kernel/state.h.
// ---------------------------------------------------------------------------
namespace detail {
inline bool host_is_little_endian()
{
    const std::uint32_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    return b == 1;
}
template <class T>
void write_raw(std::ostream& out, const T* p, std::size_t n)
{
    out.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void read_raw(std::istream& in, T* p, std::size_t n, const std::string& path)
{
    in.read(reinterpret_cast<char*>(p), static_cast<std::streamsize>(n * sizeof(T)));
    if (!in) throw std::runtime_error("rgbdgmm: state file " + path + " is truncated");
}
constexpr char state_magic[8] = {'R', 'G', 'B', 'D', 'G', 'M', 'M', '1'};
}  // namespace detail

inline void save_state(const State& s, const std::string& path)
{
    if (!detail::host_is_little_endian()) throw std::runtime_error("rgbdgmm: save_state supports little-endian hosts only");
    const std::string tmp = path + ".partial";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("rgbdgmm: cannot write state file " + path);
        detail::write_raw(out, detail::state_magic, 8);
        detail::write_raw(out, &s.frames_seen, 1);
        for (const MixtureState* m : {&s.colour, &s.depth}) {
            const std::int32_t dims[4] = {m->modes, m->channels, m->width, m->height};
            detail::write_raw(out, dims, 4);
            detail::write_raw(out, m->weight.data(), m->weight.size());
            detail::write_raw(out, m->variance.data(), m->variance.size());
            detail::write_raw(out, m->mean.data(), m->mean.size());
            detail::write_raw(out, m->modes_used.data(), m->modes_used.size());
        }
        const std::uint32_t n = static_cast<std::uint32_t>(s.fusion_counter.size());
        detail::write_raw(out, &n, 1);
        detail::write_raw(out, s.fusion_counter.data(), n);
        detail::write_raw(out, s.fusion_output.data(), n);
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

inline State load_state(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("rgbdgmm: cannot open state file " + path);
    char magic[8];
    detail::read_raw(in, magic, 8, path);
    if (std::memcmp(magic, detail::state_magic, 8) != 0)
        throw std::runtime_error("rgbdgmm: " + path + " is not an rgbdgmm state file (expected magic RGBDGMM1)");
    State s;
    detail::read_raw(in, &s.frames_seen, 1, path);
    for (MixtureState* m : {&s.colour, &s.depth}) {
        std::int32_t d[4];
        detail::read_raw(in, d, 4, path);
        const bool absent = d[0] == 0 && d[1] == 0 && d[2] == 0 && d[3] == 0;
        if (!absent && (d[0] < 1 || d[0] > RGBDGMM_MAX_MODES || d[1] < 1 || d[1] > RGBDGMM_MAX_CHANNELS || d[2] < 1 || d[3] < 1 ||
                        static_cast<std::int64_t>(d[2]) * d[3] > (std::int64_t{1} << 26)))
            throw std::runtime_error("rgbdgmm: state file " + path + " has an impossible mixture shape");
        if (!absent) *m = MixtureState(d[0], d[1], d[2], d[3]);
        detail::read_raw(in, m->weight.data(), m->weight.size(), path);
        detail::read_raw(in, m->variance.data(), m->variance.size(), path);
        detail::read_raw(in, m->mean.data(), m->mean.size(), path);
        detail::read_raw(in, m->modes_used.data(), m->modes_used.size(), path);
    }
    std::uint32_t n = 0;
    detail::read_raw(in, &n, 1, path);
    if (n != 0 && n != static_cast<std::uint32_t>(s.colour.plane()))
        throw std::runtime_error("rgbdgmm: state file " + path + ": fusion planes do not match the colour frame");
    s.fusion_counter.resize(n);
    s.fusion_output.resize(n);
    detail::read_raw(in, s.fusion_counter.data(), n, path);
    detail::read_raw(in, s.fusion_output.data(), n, path);
    return s;
}

}  // namespace rgbdgmm
