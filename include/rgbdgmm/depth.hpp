// rgbdgmm/depth.hpp - reading a depth frame of any depth layout as millimetres.
#pragma once

#include <cstddef>

#include "frame.hpp"
#include "layout.hpp"

namespace rgbdgmm {

/// Depth of pixel (x, y) in millimetres; returns 0 where there is no reading.
template <class DepthLayout>
inline int load_depth_mm(const ImageView& depth, int x, int y, float* mm)
{
    return DepthLayout::to_mm(depth.row<typename DepthLayout::element>(y)[x], mm);
}

/// A whole depth frame as dense float millimetres, 0 = no reading.
template <class DepthLayout>
void depth_to_mm(const ImageView& depth, float* out)
{
    for (int y = 0; y < depth.height; ++y)
        for (int x = 0; x < depth.width; ++x) {
            float mm;
            out[static_cast<std::size_t>(y) * depth.width + x] = load_depth_mm<DepthLayout>(depth, x, y, &mm) ? mm : 0.0f;
        }
}

}  // namespace rgbdgmm
