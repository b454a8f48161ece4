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
struct Result {
    Plane<std::uint8_t> colour_mask;
    Plane<std::uint8_t> depth_mask;  ///< 0 also where depth has no reading (see depth_margin)
    Plane<std::uint8_t> fused_mask;
    Plane<float> colour_margin;      ///< kernel/mixture.h: distance to the background in units of its threshold
    Plane<float> colour_chroma;      ///< what no change of brightness explains, in noise variances (rgbdgmm_colour_evidence)
    Plane<float> colour_hue;         ///< squared tangent of the angle between the pixel's and the background's colour
    Plane<float> depth_margin;       ///< same for depth; RGBDGMM_MARGIN_NO_READING (-1) where no reading
    Plane<std::uint8_t> registered_depth_mask;  ///< colour grid; 0 where no depth sample landed
    Plane<float> registered_depth_margin;       ///< colour grid; -1 where no depth sample landed
    Plane<float> registered_depth_mm;           ///< colour grid; the sample's depth in the colour camera, 0 = none

    const Plane<std::uint8_t>& depth_mask_in_colour_frame() const
    {
        return registered_depth_mask.empty() ? depth_mask : registered_depth_mask;
    }
};

}  // namespace rgbdgmm
