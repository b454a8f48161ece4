// The plugin's entry: registers rgbdgmmsegment and rgbdgmmrgbd.
// GST_PLUGIN_DEFINE names the package by this macro.
#define PACKAGE "rgbdgmm"

#include "elements.hpp"

namespace {

gboolean plugin_init(GstPlugin* plugin)
{
    return gst_element_register(plugin, "rgbdgmmsegment", GST_RANK_NONE, rgbdgmm_segment_get_type()) &&
           gst_element_register(plugin, "rgbdgmmrgbd", GST_RANK_NONE, rgbdgmm_rgbd_get_type());
}

}  // namespace

GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, rgbdgmm,
                  "RGB-D background subtraction with per-pixel Gaussian mixtures, bit-exact across backends", plugin_init,
                  RGBDGMM_VERSION, "MIT/X11", "rgbdgmm", "the rgbdgmm source tree")
