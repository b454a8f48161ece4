# The rgbdgmm command-line tool (demo, segment, evaluate), built as
# build/tools/rgbdgmm. Needs OpenCV for image and video I/O; each backend
# built (RGBDGMM_BACKENDS) gets its own translation unit, generated from
# rgbdgmm/dispatch_backend.cpp.in, so they compile in parallel.
if(NOT TARGET rgbdgmm::opencv)
    message(STATUS "rgbdgmm: OpenCV not found: the rgbdgmm tool is not built")
    return()
endif()

add_executable(rgbdgmm
    rgbdgmm/main.cpp rgbdgmm/help.cpp rgbdgmm/cli.cpp rgbdgmm/common.cpp rgbdgmm/params_file.cpp
    rgbdgmm/pictures.cpp rgbdgmm/dispatch.cpp
    rgbdgmm/segment.cpp rgbdgmm/evaluate.cpp rgbdgmm/demo.cpp)
target_link_libraries(rgbdgmm PRIVATE rgbdgmm::backends rgbdgmm::opencv)
target_include_directories(rgbdgmm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/rgbdgmm)
foreach(backend IN LISTS RGBDGMM_BACKENDS)
    set(RGBDGMM_BACKEND_NAME ${backend})
    get_property(RGBDGMM_BACKEND_TAG GLOBAL PROPERTY RGBDGMM_BACKEND_${backend}_TAG)
    get_property(RGBDGMM_BACKEND_HEADER GLOBAL PROPERTY RGBDGMM_BACKEND_${backend}_HEADER)
    configure_file(rgbdgmm/dispatch_backend.cpp.in dispatch_${backend}.cpp @ONLY)
    target_sources(rgbdgmm PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/dispatch_${backend}.cpp)
endforeach()
if(RGBDGMM_INSTALL)
    install(TARGETS rgbdgmm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
