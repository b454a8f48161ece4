cmake_minimum_required(VERSION 3.25)
project(rgbdgmm VERSION 0.1.0 DESCRIPTION "RGB-D background subtraction with per-pixel Gaussian mixtures, bit-exact across backends" LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(RGBDGMM_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(RGBDGMM_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(RGBDGMM_BUILD_TOOLS "Build the rgbdgmm command-line tool (needs OpenCV)" ${PROJECT_IS_TOP_LEVEL})
option(RGBDGMM_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(RGBDGMM_INSTALL "Generate the install rules" ${PROJECT_IS_TOP_LEVEL})
option(RGBDGMM_NATIVE "Compile this project's own tests, examples and benchmarks for the building machine's CPU (-march=native)" ${PROJECT_IS_TOP_LEVEL})
option(RGBDGMM_REQUIRE_OPENCL "Fail at configure time when OpenCL is not found, instead of building without the OpenCL backend and its tests" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs videoio video)

# Every target is header-only. What they carry to a consumer's compile: the
# include directory, C++17, and -ffp-contract=off, without which the compiler
# may fuse a*b+c and the backends stop agreeing bit for bit (include/rgbdgmm/config.hpp
# refuses fast-math at compile time for the same reason).
add_library(rgbdgmm_core INTERFACE)
target_include_directories(rgbdgmm_core INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rgbdgmm_core INTERFACE cxx_std_17)
target_compile_options(rgbdgmm_core INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
target_link_libraries(rgbdgmm_core INTERFACE Eigen3::Eigen)

set(RGBDGMM_EXPORTED rgbdgmm_core)

# Backends: each is its folder under backends/ plus one rgbdgmm_backend() line
# (cmake/backends.cmake); the first registered is the reference.
include(cmake/backends.cmake)
rgbdgmm_backend(scalar TAG ScalarBackend)

add_library(rgbdgmm_rgbdgmm INTERFACE)
target_link_libraries(rgbdgmm_rgbdgmm INTERFACE rgbdgmm_core rgbdgmm_scalar)
list(APPEND RGBDGMM_EXPORTED rgbdgmm_rgbdgmm)

# Worker threads running the scalar row functions on row bands (backends/threaded).
find_package(Threads REQUIRED)
rgbdgmm_backend(threaded TAG ThreadedBackend LINK rgbdgmm_scalar Threads::Threads)

# OpenCL device backend (backends/opencl). The kernel sources are embedded
# into generated headers, so a program using it needs no kernel files.
find_package(OpenCL QUIET)
if(RGBDGMM_REQUIRE_OPENCL AND NOT OpenCL_FOUND)
    message(FATAL_ERROR "rgbdgmm: RGBDGMM_REQUIRE_OPENCL is ON but no OpenCL was found (headers and libOpenCL: "
                        "on Debian ocl-icd-opencl-dev and opencl-headers); install it or set RGBDGMM_REQUIRE_OPENCL=OFF")
endif()
if(NOT OpenCL_FOUND)
    message(STATUS "rgbdgmm: OpenCL not found: no OpenCL backend, and its tests are not built")
endif()
if(OpenCL_FOUND)
    include(cmake/embed_kernels.cmake)
    set(RGBDGMM_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
    rgbdgmm_embed_kernel(OUTPUT ${RGBDGMM_GENERATED_INCLUDE}/rgbdgmm/backends/opencl_program.hpp NAME program
        SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/backends/opencl/kernels/rgbdgmm.cl
        INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/backends/opencl/include)
    rgbdgmm_backend(opencl TAG OpenCLBackend LINK rgbdgmm_core OpenCL::OpenCL)
    target_include_directories(rgbdgmm_opencl INTERFACE $<BUILD_INTERFACE:${RGBDGMM_GENERATED_INCLUDE}>)
endif()
rgbdgmm_backend_list()

if(OpenCV_FOUND)
    # The cv::Mat adapter, calibration YAML and dataset readers/writers: the
    # headers that include OpenCV live in opencv/include, which only this
    # target serves, so the core stays usable without OpenCV.
    add_library(rgbdgmm_opencv INTERFACE)
    target_include_directories(rgbdgmm_opencv INTERFACE
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/opencv/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    # OpenCV's imported targets carry their include folder: the installed
    # target names no absolute path of this machine.
    target_link_libraries(rgbdgmm_opencv INTERFACE rgbdgmm_core ${OpenCV_LIBS})
    list(APPEND RGBDGMM_EXPORTED rgbdgmm_opencv)
endif()

foreach(target IN LISTS RGBDGMM_EXPORTED)
    string(REPLACE "rgbdgmm_" "" short ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${short})
    add_library(rgbdgmm::${short} ALIAS ${target})
endforeach()

if(RGBDGMM_INSTALL)
    # Each backend's folder is installed by its rgbdgmm_backend() line.
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    if(TARGET rgbdgmm_opencl)
        install(DIRECTORY ${RGBDGMM_GENERATED_INCLUDE}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})  # the embedded kernels
    endif()
    if(TARGET rgbdgmm_opencv)
        install(DIRECTORY opencv/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    endif()
    install(TARGETS ${RGBDGMM_EXPORTED} EXPORT rgbdgmmTargets)
    set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/rgbdgmm)
    install(EXPORT rgbdgmmTargets NAMESPACE rgbdgmm:: DESTINATION ${config_dir})
    configure_package_config_file(cmake/rgbdgmmConfig.cmake.in
        ${CMAKE_CURRENT_BINARY_DIR}/rgbdgmmConfig.cmake INSTALL_DESTINATION ${config_dir})
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rgbdgmmConfigVersion.cmake
        COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rgbdgmmConfig.cmake
        ${CMAKE_CURRENT_BINARY_DIR}/rgbdgmmConfigVersion.cmake DESTINATION ${config_dir})
    install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rgbdgmm)
endif()

# The project's own executables use the building CPU's widest vectors (16
# lanes with AVX-512, 8 with AVX, kernel/compat.h): the same bytes as any
# other width, faster. A directory option, not a usage requirement: consumers
# choose their own target. Turn it off to run the binaries on another CPU.
if(RGBDGMM_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    add_compile_options(-march=native)
endif()

if(RGBDGMM_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(RGBDGMM_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()
if(RGBDGMM_BUILD_TOOLS)
    add_subdirectory(tools)
endif()
if(RGBDGMM_BUILD_BENCHMARKS)
    add_subdirectory(bench)
endif()
# The GStreamer plugin (gstreamer/: RGBDGMM_BUILD_GSTREAMER).
add_subdirectory(gstreamer)
# The Python module (python/: RGBDGMM_BUILD_PYTHON, RGBDGMM_REQUIRE_PYTHON).
add_subdirectory(python)
