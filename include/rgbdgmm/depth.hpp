// rgbdgmm/depth.hpp - reading a depth frame of any depth layout as millimetres.
#pragma once

#include <cstddef>
#include <vector>

#include "frame.hpp"
#include "layout.hpp"

namespace rgbdgmm {

/// Depth of pixel (x, y) in millimetres; returns 0 where there is no reading.
template <class DepthLayout>
inline int load_depth_mm(const ImageView& depth, int x, int y, float* mm)
{
    return DepthLayout::to_mm(depth.row<typename DepthLayout::element>(y)[x], mm);
}

/// Rows [y0, y1) of a depth frame as dense float millimetres, 0 = no reading,
/// into out (the whole frame's buffer: row y at out + y * width).
template <class DepthLayout>
void depth_rows_to_mm(const ImageView& depth, int y0, int y1, float* out)
{
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < depth.width; ++x) {
            float mm;
            load_depth_mm<DepthLayout>(depth, x, y, &mm);  // 0 mm where there is no reading
            out[static_cast<std::size_t>(y) * depth.width + x] = mm;
        }
}

/// A whole depth frame as dense float millimetres, 0 = no reading.
template <class DepthLayout>
void depth_to_mm(const ImageView& depth, float* out)
{
    depth_rows_to_mm<DepthLayout>(depth, 0, depth.height, out);
}

/// Depth registered into the colour grid as float millimetres (0 = no
/// reading), and the same in DepthLayout (its from_mm: whole millimetres for
/// Depth16), as the mixtures take it: the one host conversion back.
template <class DepthLayout>
struct RegisteredDepth {
    std::vector<float> mm;
    std::vector<layout_element_t<DepthLayout>> depth;
    void resize(std::size_t n)
    {
        mm.resize(n);
        depth.resize(n);
    }
    /// Elements [j0, j1) of mm into depth.
    void convert(int j0, int j1)
    {
        for (int j = j0; j < j1; ++j) depth[static_cast<std::size_t>(j)] = DepthLayout::from_mm(mm[static_cast<std::size_t>(j)]);
    }
    ImageView view(int width, int height) const { return ImageView::of<DepthLayout>(depth.data(), width, height); }
};

}  // namespace rgbdgmm
