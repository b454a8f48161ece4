# Configures the project with pkg-config looking only into an empty folder,
# so that the GStreamer modules seem absent: with RGBDGMM_REQUIRE_GSTREAMER=ON
# the configure must fail naming the Debian packages, and with it OFF it must
# succeed without the plugin, so CI cannot lose the plugin's tests unnoticed.
#   cmake -DRGBDGMM_SOURCE=<source dir> -DSCRATCH=<dir> -P require_gstreamer.cmake
set(common -DRGBDGMM_BUILD_TESTS=OFF -DRGBDGMM_BUILD_EXAMPLES=OFF -DRGBDGMM_BUILD_BENCHMARKS=OFF
    -DRGBDGMM_BUILD_PYTHON=OFF -DRGBDGMM_BUILD_TOOLS=OFF)
file(REMOVE_RECURSE "${SCRATCH}")
file(MAKE_DIRECTORY "${SCRATCH}/no_pkgconfig_modules")
foreach(require IN ITEMS ON OFF)
    execute_process(COMMAND ${CMAKE_COMMAND} -E env "PKG_CONFIG_LIBDIR=${SCRATCH}/no_pkgconfig_modules"
                            "PKG_CONFIG_PATH=${SCRATCH}/no_pkgconfig_modules"
                            ${CMAKE_COMMAND} -S "${RGBDGMM_SOURCE}" -B "${SCRATCH}/${require}" ${common}
                            -DRGBDGMM_REQUIRE_GSTREAMER=${require}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(require AND rc EQUAL 0)
        message(FATAL_ERROR "configured without GStreamer's pkg-config modules although RGBDGMM_REQUIRE_GSTREAMER=ON")
    endif()
    # CMake wraps the message's lines: compare with the blanks collapsed.
    string(REGEX REPLACE "[ \t\r\n]+" " " err_flat "${err}")
    if(require AND NOT "${err_flat}" MATCHES "RGBDGMM_REQUIRE_GSTREAMER is ON but the GStreamer plugin needs the pkg-config modules gstreamer-1.0")
        message(FATAL_ERROR "the configure failed, but without saying GStreamer is missing:\n${err}")
    endif()
    if(require AND NOT "${err_flat}" MATCHES "libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev")
        message(FATAL_ERROR "the configure failed without naming the Debian packages to install:\n${err}")
    endif()
    if(NOT require AND NOT rc EQUAL 0)
        message(FATAL_ERROR "configure without GStreamer and RGBDGMM_REQUIRE_GSTREAMER=OFF failed:\n${err}")
    endif()
    if(NOT require AND NOT "${out}" MATCHES "the GStreamer plugin is not built")
        message(FATAL_ERROR "configure without GStreamer did not say that the plugin is not built:\n${out}")
    endif()
endforeach()
file(REMOVE_RECURSE "${SCRATCH}")
message(STATUS "RGBDGMM_REQUIRE_GSTREAMER=ON refuses a configure without GStreamer; OFF builds without the plugin")
