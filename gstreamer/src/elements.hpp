// The plugin's two element types.
#pragma once

#include "gst_headers.hpp"

G_BEGIN_DECLS

/// rgbdgmmsegment: BGR frames -> GRAY8 mask (segment.cpp).
G_DECLARE_FINAL_TYPE(RgbdgmmSegment, rgbdgmm_segment, RGBDGMM, SEGMENT, GstVideoFilter)
/// rgbdgmmrgbd: colour (BGR) + depth (GRAY16_LE mm) -> GRAY8 fused mask (rgbd.cpp).
G_DECLARE_FINAL_TYPE(RgbdgmmRgbd, rgbdgmm_rgbd, RGBDGMM, RGBD, GstAggregator)

G_END_DECLS
