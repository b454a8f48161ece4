# Installs the build tree into a scratch prefix, then configures, builds and
# runs tests/consumer against it with find_package(rgbdgmm).
# CONSUMER_OPENCV=ON also builds and runs its rgbdgmm::opencv program.
#   cmake -DRGBDGMM_BUILD=<build dir> -DCONSUMER_SOURCE=<tests/consumer> -DSCRATCH=<dir>
#         [-DCONSUMER_OPENCV=ON] -P run.cmake
file(REMOVE_RECURSE "${SCRATCH}")
include(${CMAKE_CURRENT_LIST_DIR}/../step.cmake)
step(${CMAKE_COMMAND} --install "${RGBDGMM_BUILD}" --prefix "${SCRATCH}/prefix")
step(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE}" -B "${SCRATCH}/build" -DCMAKE_BUILD_TYPE=Release
     "-DCMAKE_PREFIX_PATH=${SCRATCH}/prefix" "-DCONSUMER_OPENCV=${CONSUMER_OPENCV}")
step(${CMAKE_COMMAND} --build "${SCRATCH}/build")
step("${SCRATCH}/build/consumer")
if(CONSUMER_OPENCV)
    step("${SCRATCH}/build/consumer_opencv")
endif()
