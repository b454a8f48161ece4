// rgbdgmm/layout.hpp - input layouts: what a frame's pixels are, and how they
// become the model's observations. A layout carries its own behaviour, so
// backends and the front end only ask it (element type, format, loader) and
// never test which layout they have.
//
// A colour layout has
//   kind = LayoutKind::colour, name (recorded in saved states), element (one
//   stored value), format (PixelFormat: checks frames, sizes staging),
//   channels (observations per pixel, 3 or 1), augmented (false),
//   load(row, x, obs) on the host and kernel_load, the same loader's name in
//   kernel/pixel.h for a device backend to compile, and
//   encode_bgr8(bgr, px): a blue-green-red pixel written in this layout (for
//   scenes and tests that render B,G,R).
// A depth layout has
//   kind = LayoutKind::depth, name, element, format, to_mm(v, &mm) (returns 0
//   where there is no reading), from_mm(mm) (registered depth back into the
//   layout) and kernel_to_mm / kernel_from_mm. No layout spells a device
//   language's types: a device backend names `element` itself.
// NoColour and NoDepth are a policy's missing stream.
//
// The loaders observe colour in B,G,R order (grey alone for Gray8), so the
// same scene gives the same model, bit for bit, from BGR, RGB or BGRA frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "kernel/pixel.h"
#include "pixel_format.hpp"

namespace rgbdgmm {

enum class LayoutKind { colour, depth, none };

/// A colour layout's loader, once for both languages: the host function and
/// its name, which a device backend compiles (kernel/pixel.h); a device
/// backend spells the element type in its own language.
#define RGBDGMM_COLOUR_LOADER(loader)                                           \
    static constexpr const char* kernel_load = #loader;                         \
    static void load(const element* row, int x, float* obs) { loader(row, x, obs); }

/// A depth layout's conversions, likewise.
#define RGBDGMM_DEPTH_CONVERSIONS(to_mm_fn, from_mm_fn)                        \
    static constexpr const char* kernel_to_mm = #to_mm_fn;                      \
    static constexpr const char* kernel_from_mm = #from_mm_fn;                  \
    static int to_mm(element v, float* mm) { return to_mm_fn(v, mm); }          \
    static element from_mm(float mm) { return from_mm_fn(mm); }

/// 8-bit colour, blue-green-red interleaved (cv::Mat CV_8UC3, OpenCV's order).
struct ColourBgr8 {
    static constexpr LayoutKind kind = LayoutKind::colour;
    static constexpr const char* name = "ColourBgr8";
    using element = std::uint8_t;
    static constexpr PixelFormat format{"bgr8", "8-bit BGR (3 channels)", 3, 1};
    static constexpr int channels = 3;
    static constexpr bool augmented = false;
    RGBDGMM_COLOUR_LOADER(rgbdgmm_load_bgr8)
    static void encode_bgr8(const std::uint8_t* bgr, element* px)
    {
        for (int c = 0; c < 3; ++c) px[c] = bgr[c];
    }
};

/// 8-bit colour, red-green-blue interleaved: ROS `rgb8`, PIL, most Python code.
struct ColourRgb8 {
    static constexpr LayoutKind kind = LayoutKind::colour;
    static constexpr const char* name = "ColourRgb8";
    using element = std::uint8_t;
    static constexpr PixelFormat format{"rgb8", "8-bit RGB (3 channels)", 3, 1};
    static constexpr int channels = 3;
    static constexpr bool augmented = false;
    RGBDGMM_COLOUR_LOADER(rgbdgmm_load_rgb8)
    static void encode_bgr8(const std::uint8_t* bgr, element* px)
    {
        for (int c = 0; c < 3; ++c) px[c] = bgr[2 - c];
    }
};

/// 8-bit blue-green-red plus a fourth byte that is not observed (alpha or
/// padding; cv::Mat CV_8UC4, GStreamer's BGRx/BGRA).
struct ColourBgra8 {
    static constexpr LayoutKind kind = LayoutKind::colour;
    static constexpr const char* name = "ColourBgra8";
    using element = std::uint8_t;
    static constexpr PixelFormat format{"bgra8", "8-bit BGRA (4 channels, the 4th ignored)", 4, 1};
    static constexpr int channels = 3;
    static constexpr bool augmented = false;
    RGBDGMM_COLOUR_LOADER(rgbdgmm_load_bgra8)
    static void encode_bgr8(const std::uint8_t* bgr, element* px)
    {
        for (int c = 0; c < 3; ++c) px[c] = bgr[c];
        px[3] = 255;
    }
};

/// 8-bit red-green-blue plus a fourth byte that is not observed (PIL's and
/// the web's RGBA, Android's RGBA_8888).
struct ColourRgba8 {
    static constexpr LayoutKind kind = LayoutKind::colour;
    static constexpr const char* name = "ColourRgba8";
    using element = std::uint8_t;
    static constexpr PixelFormat format{"rgba8", "8-bit RGBA (4 channels, the 4th ignored)", 4, 1};
    static constexpr int channels = 3;
    static constexpr bool augmented = false;
    RGBDGMM_COLOUR_LOADER(rgbdgmm_load_rgba8)
    static void encode_bgr8(const std::uint8_t* bgr, element* px)
    {
        for (int c = 0; c < 3; ++c) px[c] = bgr[2 - c];
        px[3] = 255;
    }
};

/// 8-bit grey (cv::Mat CV_8UC1): a one-channel colour mixture.
struct Gray8 {
    static constexpr LayoutKind kind = LayoutKind::colour;
    static constexpr const char* name = "Gray8";
    using element = std::uint8_t;
    static constexpr PixelFormat format{"gray8", "8-bit grey (1 channel)", 1, 1};
    static constexpr int channels = 1;
    static constexpr bool augmented = false;
    RGBDGMM_COLOUR_LOADER(rgbdgmm_load_gray8)
    /// ITU-R BT.601 luma in 14-bit fixed point, rounded (OpenCV's BGR2GRAY weights).
    static void encode_bgr8(const std::uint8_t* bgr, element* px)
    {
        px[0] = static_cast<element>((bgr[0] * 1868u + bgr[1] * 9617u + bgr[2] * 4899u + 8192u) >> 14);
    }
};

/// One joint mixture over (B, G, R, D): colour as ColourBgr8 and the depth
/// stream's millimetres scaled by Params::augmentedDepthScale as a 4th
/// observation (0 where depth has no reading); the alternative the paper
/// compares against.
struct AugmentedBgrd : ColourBgr8 {
    static constexpr const char* name = "AugmentedBgrd";
    static constexpr bool augmented = true;
};

struct NoColour {
    static constexpr LayoutKind kind = LayoutKind::none;
    static constexpr const char* name = "NoColour";
};

/// 16-bit depth in millimetres, 0 = no reading (cv::Mat CV_16UC1).
struct Depth16 {
    static constexpr LayoutKind kind = LayoutKind::depth;
    static constexpr const char* name = "Depth16";
    using element = std::uint16_t;
    static constexpr PixelFormat format{"depth16", "16-bit depth in millimetres (1 channel)", 2, 2};
    RGBDGMM_DEPTH_CONVERSIONS(rgbdgmm_depth16_to_mm, rgbdgmm_depth16_from_mm)
};

/// 32-bit float depth in metres (cv::Mat CV_32FC1), modelled in millimetres
/// like Depth16. No reading: 0, NaN, negative, infinite, above 1e6 m, or
/// below 1 mm once converted (metres * 1000 < 1, Depth16's smallest reading:
/// a denormal such as 1e-42 is no distance, not a surface at 0 mm).
struct DepthMetres32 {
    static constexpr LayoutKind kind = LayoutKind::depth;
    static constexpr const char* name = "DepthMetres32";
    using element = float;
    static constexpr PixelFormat format{"depth32f", "32-bit float depth in metres (1 channel)", 4, 4};
    RGBDGMM_DEPTH_CONVERSIONS(rgbdgmm_depth_metres_to_mm, rgbdgmm_depth_metres_from_mm)
};

struct NoDepth {
    static constexpr LayoutKind kind = LayoutKind::none;
    static constexpr const char* name = "NoDepth";
};

namespace detail {
template <class T, class = void>
struct layout_kind_of {
    static constexpr bool known = false;
};
template <class T>
struct layout_kind_of<T, std::void_t<decltype(T::kind), decltype(T::name)>> {
    static constexpr bool known = true;
    static constexpr LayoutKind value = T::kind;
};
}  // namespace detail

/// L::element, or unsigned char for NoColour and NoDepth (which have no frames).
template <class L, class = void>
struct layout_element {
    using type = unsigned char;
};
template <class L>
struct layout_element<L, std::void_t<typename L::element>> {
    using type = typename L::element;
};
template <class L>
using layout_element_t = typename layout_element<L>::type;

/// A colour layout, or NoColour.
template <class T>
constexpr bool is_colour_layout = detail::layout_kind_of<T>::known && (T::kind == LayoutKind::colour || std::is_same_v<T, NoColour>);
/// A depth layout, or NoDepth.
template <class T>
constexpr bool is_depth_layout = detail::layout_kind_of<T>::known && (T::kind == LayoutKind::depth || std::is_same_v<T, NoDepth>);

}  // namespace rgbdgmm
