# Configures the project as if pybind11 were absent: with RGBDGMM_REQUIRE_PYTHON=ON
# the configure must fail saying why, with it OFF succeed without the module.
# And with another python3 first on PATH the module is still built for
# /usr/bin/python3 (Debian's, which Debian's pybind11 and numpy serve).
#   cmake -DRGBDGMM_SOURCE=<source dir> -DSCRATCH=<dir> -P require_python.cmake
set(common -DRGBDGMM_BUILD_TESTS=OFF -DRGBDGMM_BUILD_EXAMPLES=OFF -DRGBDGMM_BUILD_BENCHMARKS=OFF
    -DRGBDGMM_BUILD_TOOLS=OFF)
file(REMOVE_RECURSE "${SCRATCH}")
foreach(require IN ITEMS ON OFF)
    execute_process(COMMAND ${CMAKE_COMMAND} -S "${RGBDGMM_SOURCE}" -B "${SCRATCH}/${require}" ${common}
                            -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON -DRGBDGMM_REQUIRE_PYTHON=${require}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(require AND rc EQUAL 0)
        message(FATAL_ERROR "configured without pybind11 although RGBDGMM_REQUIRE_PYTHON=ON")
    endif()
    if(require AND NOT "${err}" MATCHES "RGBDGMM_REQUIRE_PYTHON is ON but the Python module needs pybind11")
        message(FATAL_ERROR "the configure failed, but without saying pybind11 is missing:\n${err}")
    endif()
    if(NOT require AND (NOT rc EQUAL 0 OR NOT "${out}" MATCHES "the Python module is not built: missing pybind11"))
        message(FATAL_ERROR "configure without pybind11 and RGBDGMM_REQUIRE_PYTHON=OFF failed or was silent:\n${out}${err}")
    endif()
endforeach()
if(EXISTS /usr/bin/python3)
    file(MAKE_DIRECTORY "${SCRATCH}/bin")
    file(CREATE_LINK /usr/bin/python3 "${SCRATCH}/bin/python3" SYMBOLIC)
    set(ENV{PATH} "${SCRATCH}/bin:$ENV{PATH}")
    execute_process(COMMAND ${CMAKE_COMMAND} -S "${RGBDGMM_SOURCE}" -B "${SCRATCH}/path" ${common}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0 OR NOT "${out}" MATCHES "Python module for /usr/bin/python3 ")
        message(FATAL_ERROR "with ${SCRATCH}/bin/python3 first on PATH the module is not built for /usr/bin/python3:\n${out}${err}")
    endif()
endif()
file(REMOVE_RECURSE "${SCRATCH}")
message(STATUS "RGBDGMM_REQUIRE_PYTHON=ON refuses a configure without pybind11; OFF builds without the module; "
               "the module is built for /usr/bin/python3 whatever python3 comes first on PATH")
