# The Python module rgbdgmm (pybind11 + numpy) over the OpenCV drop-in
# subtractors, the scene generator, the saved state and the metrics. Built
# into build/python/ (PYTHONPATH=build/python imports it), installed into the
# interpreter's package folder under the prefix (RGBDGMM_PYTHON_INSTALL_DIR).
option(RGBDGMM_BUILD_PYTHON "Build the Python module where pybind11, Python 3's development files and OpenCV are found"
       ${PROJECT_IS_TOP_LEVEL})
option(RGBDGMM_REQUIRE_PYTHON "Fail at configure time when the Python module cannot be built, instead of building without it" OFF)
if(RGBDGMM_REQUIRE_PYTHON AND NOT RGBDGMM_BUILD_PYTHON)
    message(FATAL_ERROR "rgbdgmm: RGBDGMM_REQUIRE_PYTHON is ON but RGBDGMM_BUILD_PYTHON is OFF")
endif()
if(NOT RGBDGMM_BUILD_PYTHON)
    return()
endif()

# Debian's interpreter unless told otherwise: Debian's pybind11 and numpy
# packages serve it, and FindPython would take whatever python3 comes first
# on PATH (pyenv, an activated venv). pip (scikit-build-core) names its own.
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED SKBUILD AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the rgbdgmm module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)

set(missing)
if(NOT Python3_FOUND)
    list(APPEND missing "Python 3 with its development files (Debian: python3-dev)")
endif()
if(NOT pybind11_FOUND)
    list(APPEND missing "pybind11 (Debian: pybind11-dev python3-pybind11)")
endif()
if(NOT TARGET rgbdgmm::opencv)
    list(APPEND missing "OpenCV (Debian: libopencv-dev)")
endif()
if(missing)
    list(JOIN missing ", " missing_text)
    if(RGBDGMM_REQUIRE_PYTHON)
        message(FATAL_ERROR "rgbdgmm: RGBDGMM_REQUIRE_PYTHON is ON but the Python module needs ${missing_text}; "
                            "install them or set RGBDGMM_REQUIRE_PYTHON=OFF")
    endif()
    message(STATUS "rgbdgmm: the Python module is not built: missing ${missing_text}")
    return()
endif()
message(STATUS "rgbdgmm: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION})")

# NO_EXTRAS: no link-time optimisation, which would re-optimise the kernels
# without the compile's own flags (-ffp-contract=off among them).
pybind11_add_module(rgbdgmm_python MODULE NO_EXTRAS src/bindings.cpp src/subtractors.cpp)
set_target_properties(rgbdgmm_python PROPERTIES OUTPUT_NAME rgbdgmm LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(rgbdgmm_python PRIVATE rgbdgmm::opencv rgbdgmm::backends)
target_compile_definitions(rgbdgmm_python PRIVATE RGBDGMM_VERSION="${PROJECT_VERSION}")

if(DEFINED SKBUILD)
    # pip install: the wheel's root is the package folder.
    install(TARGETS rgbdgmm_python LIBRARY DESTINATION .)
elseif(RGBDGMM_INSTALL)
    # The folder the interpreter searches under a prefix: Debian's builds
    # search lib/python3.X/dist-packages, others lib/python3.X/site-packages.
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(any(p.endswith('dist-packages') for p in sys.path))"
                    OUTPUT_VARIABLE debian_layout OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(packages site-packages)
    if(debian_layout STREQUAL "True")
        set(packages dist-packages)
    endif()
    set(RGBDGMM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${packages}"
        CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
    install(TARGETS rgbdgmm_python LIBRARY DESTINATION ${RGBDGMM_PYTHON_INSTALL_DIR})
endif()

if(RGBDGMM_BUILD_TESTS)
    add_subdirectory(tests)
endif()
