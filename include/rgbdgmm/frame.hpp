// rgbdgmm/frame.hpp - frames in and masks out, without any image library.
//
// An ImageView borrows caller memory: a pointer, a size, the distance in bytes
// between rows (stride; 0 = tightly packed), and what a pixel is. Views are
// checked before a frame touches the model (check_view), so a bad frame throws
// and leaves the model as it was.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/planes.h"
#include "layout.hpp"
#include "pixel_format.hpp"

namespace rgbdgmm {

struct ImageView {
    const void* data = nullptr;
    int width = 0;
    int height = 0;
    std::ptrdiff_t stride = 0;  ///< bytes from one row to the next; 0 = width * bytes per pixel
    PixelFormat format;

    /// A view of frames in layout L (its element type and pixel format).
    template <class L>
    static ImageView of(const typename L::element* p, int w, int h, std::ptrdiff_t stride = 0)
    {
        return {p, w, h, stride, L::format};
    }
    static ImageView bgr8(const std::uint8_t* p, int w, int h, std::ptrdiff_t stride = 0) { return of<ColourBgr8>(p, w, h, stride); }
    static ImageView rgb8(const std::uint8_t* p, int w, int h, std::ptrdiff_t stride = 0) { return of<ColourRgb8>(p, w, h, stride); }
    static ImageView bgra8(const std::uint8_t* p, int w, int h, std::ptrdiff_t stride = 0) { return of<ColourBgra8>(p, w, h, stride); }
    static ImageView gray8(const std::uint8_t* p, int w, int h, std::ptrdiff_t stride = 0) { return of<Gray8>(p, w, h, stride); }
    static ImageView depth16(const std::uint16_t* p, int w, int h, std::ptrdiff_t stride = 0) { return of<Depth16>(p, w, h, stride); }
    static ImageView depth32f(const float* p, int w, int h, std::ptrdiff_t stride = 0) { return of<DepthMetres32>(p, w, h, stride); }

    bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
    std::ptrdiff_t row_bytes() const
    {
        return stride != 0 ? stride : static_cast<std::ptrdiff_t>(width) * static_cast<std::ptrdiff_t>(bytes_per_pixel(format));
    }
    template <class T>
    const T* row(int y) const
    {
        return reinterpret_cast<const T*>(static_cast<const unsigned char*>(data) + row_bytes() * y);
    }
};

/// Throws std::invalid_argument, naming `what`, unless `v` is a non-empty
/// view of `expected` pixels, `width` x `height`, with a possible stride.
inline void check_view(const ImageView& v, const PixelFormat& expected, int width, int height, const char* what)
{
    // Checked every frame: the message's text is made only when it is thrown.
    const auto prefix = [&] { return std::string("rgbdgmm: ") + what + " frame: "; };
    const auto wanted = [&] {
        return std::string(to_string(expected)) + ", " + std::to_string(width) + "x" + std::to_string(height);
    };
    if (v.data == nullptr) throw std::invalid_argument(prefix() + "null data pointer; expected " + wanted());
    if (v.width <= 0 || v.height <= 0)
        throw std::invalid_argument(prefix() + "empty (" + std::to_string(v.width) + "x" + std::to_string(v.height) +
                                    "); expected " + wanted());
    if (v.format != expected)
        throw std::invalid_argument(prefix() + "got " + to_string(v.format) + "; expected " + wanted());
    if (v.width != width || v.height != height)
        throw std::invalid_argument(prefix() + "got " + std::to_string(v.width) + "x" + std::to_string(v.height) +
                                    "; expected " + wanted() + " (the size the model was built with)");
    const std::ptrdiff_t packed = static_cast<std::ptrdiff_t>(width) * static_cast<std::ptrdiff_t>(bytes_per_pixel(expected));
    if (v.stride != 0 && v.stride < packed)
        throw std::invalid_argument(prefix() + "row stride " + std::to_string(v.stride) + " bytes is shorter than a row (" +
                                    std::to_string(packed) + " bytes)");
    if (v.stride % static_cast<std::ptrdiff_t>(element_size(expected)) != 0 ||
        reinterpret_cast<std::uintptr_t>(v.data) % element_size(expected) != 0)
        throw std::invalid_argument(prefix() + "data or row stride (" + std::to_string(v.stride) +
                                    " bytes) not aligned to its " + std::to_string(element_size(expected)) +
                                    "-byte elements");
}

/// The inputs of one frame, as the front end hands them to a backend.
struct FrameInputs {
    ImageView colour;  ///< empty when the policy has no colour stream
    ImageView depth;   ///< empty when the policy has no depth stream
};

/// A dense image owned by the library (masks, margins, background images).
template <class T>
struct Plane {
    int width = 0;
    int height = 0;
    int channels = 1;
    std::vector<T> data;

    Plane() = default;
    Plane(int w, int h, int c = 1) : width(w), height(h), channels(c), data(static_cast<std::size_t>(w) * h * c) {}
    bool empty() const { return data.empty(); }
    T& at(int x, int y, int c = 0) { return data[(static_cast<std::size_t>(y) * width + x) * channels + c]; }
    const T& at(int x, int y, int c = 0) const { return data[(static_cast<std::size_t>(y) * width + x) * channels + c]; }
};

/// A mask as two values, 255 foreground and 0 background, shadows (127)
/// counted as background: what the tool writes and the GStreamer elements
/// send. Rows of `width` bytes from `mask` into `out`, `out_stride` bytes apart.
inline void write_binary_mask(const std::uint8_t* mask, int width, int height, std::uint8_t* out, std::ptrdiff_t out_stride)
{
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* in = mask + static_cast<std::ptrdiff_t>(y) * width;
        std::uint8_t* o = out + static_cast<std::ptrdiff_t>(y) * out_stride;
        for (int x = 0; x < width; ++x) o[x] = in[x] > 127 ? 255 : 0;
    }
}

/// What one apply() gives. Masks are 0 = background, 255 = foreground, and in
/// the colour mask the shadow value (127) where shadow detection is on.
/// Streams the policy lacks leave their planes empty. fused_mask is the final
/// answer whatever the policy: the fusion of both masks, or the one mask there is.
///
/// With a calibration that maps depth into the colour camera (Segmenter's
/// calibrated constructor, registering the depth foreground), depth_mask and
/// depth_margin are in the depth camera's grid and the registered_* planes
/// hold the depth evidence in the colour grid, which is what fusion reads;
/// otherwise the registered_* planes are empty and depth_mask is already in
/// the colour grid. depth_mask_in_colour_frame() gives the right one.
/// The stage that writes a Result plane, which says whether a policy has
/// it and on which grid (has_plane).
enum class PlaneSource {
    colour,        ///< the colour mixture: colour grid
    depth,         ///< the depth mixture: depth grid (the colour grid unless the foreground is registered)
    fusion,        ///< the fused output: colour grid (the depth grid of a depth-only policy, the same)
    registration,  ///< registering the depth foreground: colour grid
};

/// The plane groups of kernel/planes.h with their sources: M(group, source).
#define RGBDGMM_PLANE_GROUPS(M)                                                                   \
    M(RGBDGMM_COLOUR_PLANES, colour) M(RGBDGMM_DEPTH_PLANES, depth) M(RGBDGMM_FUSION_PLANES, fusion) \
    M(RGBDGMM_REGISTRATION_PLANES, registration)
#define RGBDGMM_PLANE_TYPE(t) t

/// Each plane's index in the table, its source and its element size.
namespace plane {
#define RGBDGMM_PLANE_INDEX(type, name) name,
#define RGBDGMM_GROUP_INDICES(group, source) group(RGBDGMM_PLANE_INDEX, RGBDGMM_PLANE_TYPE)
enum Index : int { RGBDGMM_PLANE_GROUPS(RGBDGMM_GROUP_INDICES) count };
#undef RGBDGMM_GROUP_INDICES
#undef RGBDGMM_PLANE_INDEX

#define RGBDGMM_PLANE_ONE(type, name) +1
#define RGBDGMM_GROUP_SOURCES(group, source) \
    for (int n = 0 group(RGBDGMM_PLANE_ONE, RGBDGMM_PLANE_TYPE); n > 0; --n) s.of[k++] = PlaneSource::source;
struct Sources {
    PlaneSource of[count] = {};
};
inline constexpr Sources sources = [] {
    Sources s;
    int k = 0;
    RGBDGMM_PLANE_GROUPS(RGBDGMM_GROUP_SOURCES)
    return s;
}();
#undef RGBDGMM_GROUP_SOURCES
#undef RGBDGMM_PLANE_ONE
/// The stage that writes plane k.
constexpr PlaneSource source(int k) { return sources.of[k]; }

#define RGBDGMM_PLANE_BYTES(type, name) sizeof(type),
#define RGBDGMM_GROUP_BYTES(group, source) group(RGBDGMM_PLANE_BYTES, RGBDGMM_PLANE_TYPE)
inline constexpr std::size_t element_bytes[count] = {RGBDGMM_PLANE_GROUPS(RGBDGMM_GROUP_BYTES)};
#undef RGBDGMM_GROUP_BYTES
#undef RGBDGMM_PLANE_BYTES
/// Masks are bytes; margins, colour evidence and depth are floats.
constexpr bool is_mask(int k) { return element_bytes[k] == 1; }

#define RGBDGMM_PLANE_NAME(type, name) #name,
#define RGBDGMM_GROUP_NAMES(group, source) group(RGBDGMM_PLANE_NAME, RGBDGMM_PLANE_TYPE)
inline constexpr const char* names[count] = {RGBDGMM_PLANE_GROUPS(RGBDGMM_GROUP_NAMES)};
#undef RGBDGMM_GROUP_NAMES
#undef RGBDGMM_PLANE_NAME
/// Plane k's name, as Result spells its member.
constexpr const char* name(int k) { return names[k]; }
}  // namespace plane

struct Result {
#define RGBDGMM_PLANE_MEMBER(type, name) Plane<type> name;
#define RGBDGMM_GROUP_MEMBERS(group, source) group(RGBDGMM_PLANE_MEMBER, RGBDGMM_PLANE_TYPE)
    RGBDGMM_PLANE_GROUPS(RGBDGMM_GROUP_MEMBERS)  // kernel/planes.h says what each is
#undef RGBDGMM_GROUP_MEMBERS
#undef RGBDGMM_PLANE_MEMBER

    const Plane<std::uint8_t>& depth_mask_in_colour_frame() const
    {
        return registered_depth_mask.empty() ? depth_mask : registered_depth_mask;
    }
};

/// Calls f(index, source, plane) for every plane of r (a Result, const or
/// not), in the table's order.
template <class R, class F>
void for_each_plane(R& r, F&& f)
{
#define RGBDGMM_PLANE_VISIT(type, name) f(plane::name, plane::source(plane::name), r.name);
#define RGBDGMM_GROUP_VISIT(group, source) group(RGBDGMM_PLANE_VISIT, RGBDGMM_PLANE_TYPE)
    RGBDGMM_PLANE_GROUPS(RGBDGMM_GROUP_VISIT)
#undef RGBDGMM_GROUP_VISIT
#undef RGBDGMM_PLANE_VISIT
}

/// Whether policy P's results have the planes of `source`; `registering`:
/// the depth foreground is registered into the colour grid.
template <class P>
constexpr bool has_plane(PlaneSource source, bool registering)
{
    switch (source) {
    case PlaneSource::colour: return P::has_colour;
    case PlaneSource::depth: return P::depth_mixture;
    case PlaneSource::fusion: return true;
    case PlaneSource::registration: return registering && P::depth_mixture;
    }
    return false;
}

}  // namespace rgbdgmm
