#!/usr/bin/env bash
# Installs the plugin component into a scratch prefix and checks that
# GStreamer finds both elements under <prefix>/<libdir>/gstreamer-1.0.
#   install.sh <build dir> <scratch dir> <libdir> <gst-inspect-1.0>
set -eu
build=$1 scratch=$2 libdir=$3 inspect=$4
rm -rf "$scratch"
cmake --install "$build" --component gstreamer --prefix "$scratch/prefix" >/dev/null
plugin_dir=$scratch/prefix/$libdir/gstreamer-1.0
[ -f "$plugin_dir/libgstrgbdgmm.so" ] || { echo "FAIL: no $plugin_dir/libgstrgbdgmm.so"; exit 1; }
for element in rgbdgmmsegment rgbdgmmrgbd; do
    GST_REGISTRY=$scratch/registry.bin GST_PLUGIN_PATH=$plugin_dir "$inspect" "$element" >/dev/null ||
        { echo "FAIL: gst-inspect-1.0 finds no $element with GST_PLUGIN_PATH=$plugin_dir"; exit 1; }
done
rm -rf "$scratch"
echo "installed into $plugin_dir; both elements found"
