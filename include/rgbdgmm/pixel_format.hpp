// rgbdgmm/pixel_format.hpp - what one pixel of an input frame is: a value
// each layout (layout.hpp) defines for itself, so a new layout needs no
// central list of formats.
#pragma once

#include <cstring>

namespace rgbdgmm {

struct PixelFormat {
    const char* name = "none";                   ///< short and unique, e.g. "bgr8"; formats compare by it
    const char* description = "no pixel format";  ///< for messages, e.g. "8-bit BGR (3 channels)"
    int bytes_per_pixel = 0;
    int element_size = 1;                         ///< bytes of one element (a row stride must be a multiple)
};

inline bool operator==(const PixelFormat& a, const PixelFormat& b) { return std::strcmp(a.name, b.name) == 0; }
inline bool operator!=(const PixelFormat& a, const PixelFormat& b) { return !(a == b); }

inline const char* to_string(const PixelFormat& f) { return f.description; }
inline std::size_t bytes_per_pixel(const PixelFormat& f) { return static_cast<std::size_t>(f.bytes_per_pixel); }
inline std::size_t element_size(const PixelFormat& f) { return static_cast<std::size_t>(f.element_size); }

}  // namespace rgbdgmm
