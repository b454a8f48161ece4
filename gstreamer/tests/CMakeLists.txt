# The plugin against the tool: gst-launch-1.0 pipelines on a synthetic
# sequence, masks compared pixel for pixel with `rgbdgmm segment`'s; the
# error paths through gst_parse_launch in process; the install rule.
# RGBDGMM_REQUIRE_GSTREAMER=ON turns a configure without GStreamer into an error.
add_test(NAME gstreamer_require COMMAND ${CMAKE_COMMAND} -DRGBDGMM_SOURCE=${PROJECT_SOURCE_DIR}
    -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/require_gstreamer -P ${CMAKE_CURRENT_SOURCE_DIR}/require_gstreamer.cmake)
set_tests_properties(gstreamer_require PROPERTIES TIMEOUT 300)

find_program(RGBDGMM_GST_LAUNCH gst-launch-1.0)
find_program(RGBDGMM_GST_INSPECT gst-inspect-1.0)
if(NOT RGBDGMM_GST_LAUNCH OR NOT RGBDGMM_GST_INSPECT OR NOT TARGET rgbdgmm)
    if(RGBDGMM_REQUIRE_GSTREAMER)
        message(FATAL_ERROR "rgbdgmm: RGBDGMM_REQUIRE_GSTREAMER is ON but the GStreamer plugin's tests need "
                            "gst-launch-1.0 and gst-inspect-1.0 (Debian: gstreamer1.0-tools) and the rgbdgmm tool "
                            "(RGBDGMM_BUILD_TOOLS=ON); install them, or set RGBDGMM_REQUIRE_GSTREAMER=OFF or "
                            "RGBDGMM_BUILD_TESTS=OFF")
    endif()
    message(STATUS "rgbdgmm: gst-launch-1.0 / gst-inspect-1.0 (gstreamer1.0-tools) or the rgbdgmm tool missing: "
                   "the GStreamer plugin's tests are not built")
    return()
endif()

string(REPLACE ";" "," backend_names "${RGBDGMM_BACKENDS}")
rgbdgmm_add_test(gstreamer test_gstreamer.cpp LIBS opencv PkgConfig::RGBDGMM_GST)
target_compile_definitions(test_gstreamer PRIVATE
    RGBDGMM_TOOL="$<TARGET_FILE:rgbdgmm>"
    RGBDGMM_GST_PLUGIN_DIR="$<TARGET_FILE_DIR:gstrgbdgmm>"
    RGBDGMM_GST_LAUNCH="${RGBDGMM_GST_LAUNCH}"
    RGBDGMM_BACKEND_NAMES="${backend_names}")
add_dependencies(test_gstreamer gstrgbdgmm rgbdgmm)
set_tests_properties(gstreamer PROPERTIES TIMEOUT 600)

if(RGBDGMM_INSTALL)
    # `cmake --install --component gstreamer` into a scratch prefix; GStreamer
    # finds both elements there through GST_PLUGIN_PATH.
    add_test(NAME gstreamer_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${PROJECT_BINARY_DIR}
        ${CMAKE_CURRENT_BINARY_DIR}/install_scratch ${CMAKE_INSTALL_LIBDIR} ${RGBDGMM_GST_INSPECT})
endif()
