# Configures the project as if OpenCL were absent (CMAKE_DISABLE_FIND_PACKAGE_OpenCL):
# with RGBDGMM_REQUIRE_OPENCL=ON the configure must fail saying why, and with
# it OFF it must succeed, so CI cannot lose the OpenCL tests without noticing.
#   cmake -DRGBDGMM_SOURCE=<source dir> -DSCRATCH=<dir> -P require_opencl.cmake
set(common -DCMAKE_DISABLE_FIND_PACKAGE_OpenCL=ON -DRGBDGMM_BUILD_TESTS=OFF -DRGBDGMM_BUILD_EXAMPLES=OFF
    -DRGBDGMM_BUILD_BENCHMARKS=OFF)
foreach(require IN ITEMS ON OFF)
    file(REMOVE_RECURSE "${SCRATCH}/${require}")
    execute_process(COMMAND ${CMAKE_COMMAND} -S "${RGBDGMM_SOURCE}" -B "${SCRATCH}/${require}" ${common}
                            -DRGBDGMM_REQUIRE_OPENCL=${require}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(require AND rc EQUAL 0)
        message(FATAL_ERROR "configured without OpenCL although RGBDGMM_REQUIRE_OPENCL=ON")
    endif()
    if(require AND NOT "${err}" MATCHES "RGBDGMM_REQUIRE_OPENCL is ON but no OpenCL was found")
        message(FATAL_ERROR "the configure failed, but without saying OpenCL is missing:\n${err}")
    endif()
    if(NOT require AND NOT rc EQUAL 0)
        message(FATAL_ERROR "configure without OpenCL and RGBDGMM_REQUIRE_OPENCL=OFF failed:\n${err}")
    endif()
endforeach()
file(REMOVE_RECURSE "${SCRATCH}")
message(STATUS "RGBDGMM_REQUIRE_OPENCL=ON refuses a configure without OpenCL; OFF builds without it")
