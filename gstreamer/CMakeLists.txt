# The GStreamer 1.0 plugin (libgstrgbdgmm.so): rgbdgmmsegment (BGR -> mask)
# and rgbdgmmrgbd (colour + depth -> fused mask). Built into
# <build>/gstreamer/plugins, the folder tests point GST_PLUGIN_PATH at, and
# installed into <libdir>/gstreamer-1.0 (component "gstreamer").
# Each element is one translation unit: each instantiates only the policies
# its caps can carry (ColourBgr8 alone; ColourBgr8 + Depth16 with every rule).
option(RGBDGMM_REQUIRE_GSTREAMER "Fail at configure time when the GStreamer plugin or its tests cannot be built, instead of building without them" OFF)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
    pkg_check_modules(RGBDGMM_GST IMPORTED_TARGET gstreamer-1.0 gstreamer-base-1.0 gstreamer-video-1.0)
endif()
# What the plugin lacks here, as the Debian packages that bring it.
set(gst_missing)
if(NOT PkgConfig_FOUND)
    list(APPEND gst_missing "pkg-config (Debian: pkg-config)")
elseif(NOT RGBDGMM_GST_FOUND)
    list(APPEND gst_missing "the pkg-config modules gstreamer-1.0, gstreamer-base-1.0 and gstreamer-video-1.0 \
(Debian: libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev)")
endif()
if(NOT TARGET rgbdgmm::opencv)
    list(APPEND gst_missing "OpenCV (Debian: libopencv-dev)")
endif()
list(JOIN gst_missing "; " gst_missing_text)
set(gst_default OFF)
# Required: ON from the first configure, so that a missing package is named below.
if(RGBDGMM_REQUIRE_GSTREAMER OR (PROJECT_IS_TOP_LEVEL AND NOT gst_missing))
    set(gst_default ON)
endif()
option(RGBDGMM_BUILD_GSTREAMER "Build the GStreamer plugin (needs gstreamer-1.0, gstreamer-base-1.0, gstreamer-video-1.0 and OpenCV)"
       ${gst_default})
if(RGBDGMM_REQUIRE_GSTREAMER AND NOT RGBDGMM_BUILD_GSTREAMER)
    message(FATAL_ERROR "rgbdgmm: RGBDGMM_REQUIRE_GSTREAMER is ON but RGBDGMM_BUILD_GSTREAMER is OFF (an earlier "
                        "configure may have cached OFF when GStreamer was missing): set -DRGBDGMM_BUILD_GSTREAMER=ON")
endif()
if(NOT RGBDGMM_BUILD_GSTREAMER)
    if(PROJECT_IS_TOP_LEVEL)
        message(STATUS "rgbdgmm: the GStreamer plugin is not built (pkg-config modules or OpenCV missing, or RGBDGMM_BUILD_GSTREAMER=OFF)")
    endif()
    return()
endif()
if(gst_missing)
    if(RGBDGMM_REQUIRE_GSTREAMER)
        message(FATAL_ERROR "rgbdgmm: RGBDGMM_REQUIRE_GSTREAMER is ON but the GStreamer plugin needs ${gst_missing_text}; "
                            "install them or set RGBDGMM_REQUIRE_GSTREAMER=OFF")
    endif()
    message(FATAL_ERROR "rgbdgmm: RGBDGMM_BUILD_GSTREAMER is ON but the GStreamer plugin needs ${gst_missing_text}")
endif()

# GStreamer and GLib headers as SYSTEM includes: warnings are for our code.
get_target_property(gst_includes PkgConfig::RGBDGMM_GST INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(PkgConfig::RGBDGMM_GST PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${gst_includes}")

set(RGBDGMM_GSTREAMER_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
add_library(gstrgbdgmm MODULE src/plugin.cpp src/settings.cpp src/group.cpp src/segment.cpp src/rgbd.cpp)
target_link_libraries(gstrgbdgmm PRIVATE PkgConfig::RGBDGMM_GST rgbdgmm::backends rgbdgmm::opencv)
target_compile_definitions(gstrgbdgmm PRIVATE RGBDGMM_VERSION="${PROJECT_VERSION}")
set_target_properties(gstrgbdgmm PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${RGBDGMM_GSTREAMER_PLUGIN_DIR}
    CXX_VISIBILITY_PRESET hidden)
if(RGBDGMM_INSTALL)
    install(TARGETS gstrgbdgmm LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gstreamer-1.0 COMPONENT gstreamer)
endif()

if(RGBDGMM_BUILD_TESTS)
    add_subdirectory(tests)
endif()
