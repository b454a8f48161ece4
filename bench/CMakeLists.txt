# Frames per second of every backend per stream combination and frame size,
# OpenCV's MOG2 on the same frames, memory bandwidth; --summary sets ours
# beside OpenCV's (bench/README.md):
#   cmake --build <build> --target bench_backends && <build>/bench/bench_backends --summary
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
    message(STATUS "rgbdgmm: Google Benchmark not found; bench/ skipped")
    return()
endif()

add_executable(bench_backends bench_backends.cpp)
target_include_directories(bench_backends PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# Rows for every backend built (rgbdgmm::backends, cmake/backends.cmake).
target_link_libraries(bench_backends PRIVATE rgbdgmm::rgbdgmm rgbdgmm::backends benchmark::benchmark)
if(OpenCV_FOUND)
    target_link_libraries(bench_backends PRIVATE ${OpenCV_LIBS})
    target_include_directories(bench_backends PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(bench_backends PRIVATE RGBDGMM_BENCH_OPENCV=1)
endif()

# The per-pixel mixture update alone, one thread (for tuning kernel/mixture.h):
#   cmake --build <build> --target bench_mixture && <build>/bench/bench_mixture
add_executable(bench_mixture bench_mixture.cpp)
target_include_directories(bench_mixture PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_mixture PRIVATE rgbdgmm::rgbdgmm benchmark::benchmark)

# The same update one lane wide (RGBDGMM_LANES=1: a pixel at a time, nothing
# side by side), to measure what running lanes in parallel gains:
#   <build>/bench/bench_mixture_one_lane against <build>/bench/bench_mixture
add_executable(bench_mixture_one_lane bench_mixture.cpp)
target_include_directories(bench_mixture_one_lane PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_mixture_one_lane PRIVATE rgbdgmm::rgbdgmm benchmark::benchmark)
target_compile_definitions(bench_mixture_one_lane PRIVATE RGBDGMM_LANES=1)

# N VGA RGB-D streams in one StreamBatch against N Segmenters (threaded, OpenCL):
#   cmake --build <build> --target bench_streams && <build>/bench/bench_streams
add_executable(bench_streams bench_streams.cpp)
target_include_directories(bench_streams PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_streams PRIVATE rgbdgmm::rgbdgmm rgbdgmm::backends benchmark::benchmark)
