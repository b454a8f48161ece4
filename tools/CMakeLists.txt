# The rgbdgmm command-line tool (demo, segment, evaluate), built as
# build/tools/rgbdgmm. Needs OpenCV for image and video I/O; each backend
# built in gets its own dispatch file.
if(NOT TARGET rgbdgmm::opencv)
    message(STATUS "rgbdgmm: OpenCV not found: the rgbdgmm tool is not built")
    return()
endif()

add_executable(rgbdgmm
    rgbdgmm/main.cpp rgbdgmm/help.cpp rgbdgmm/cli.cpp rgbdgmm/common.cpp rgbdgmm/params_file.cpp
    rgbdgmm/pictures.cpp rgbdgmm/dispatch.cpp rgbdgmm/dispatch_scalar.cpp
    rgbdgmm/segment.cpp rgbdgmm/evaluate.cpp rgbdgmm/demo.cpp)
target_link_libraries(rgbdgmm PRIVATE rgbdgmm::rgbdgmm rgbdgmm::opencv)
if(TARGET rgbdgmm::threaded)
    target_sources(rgbdgmm PRIVATE rgbdgmm/dispatch_threaded.cpp)
    target_link_libraries(rgbdgmm PRIVATE rgbdgmm::threaded)
    target_compile_definitions(rgbdgmm PRIVATE RGBDGMM_TOOL_HAVE_THREADED=1)
endif()
if(TARGET rgbdgmm::opencl)
    target_sources(rgbdgmm PRIVATE rgbdgmm/dispatch_opencl.cpp)
    target_link_libraries(rgbdgmm PRIVATE rgbdgmm::opencl)
    target_compile_definitions(rgbdgmm PRIVATE RGBDGMM_TOOL_HAVE_OPENCL=1)
endif()
if(RGBDGMM_INSTALL)
    install(TARGETS rgbdgmm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
