# The module's tests: pytest under the interpreter the module is built for,
# one ctest entry per file. conftest.py makes a file whose tests were all
# skipped (vtest.avi or the tool missing) exit 77, which ctest reports as SKIP.
set(python_test_environment
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "RGBDGMM_SHARED_DATA=${RGBDGMM_SHARED_DATA}")
if(TARGET rgbdgmm)
    list(APPEND python_test_environment "RGBDGMM_TOOL=$<TARGET_FILE:rgbdgmm>")
endif()
foreach(name IN ITEMS mog2 mog2_api rgbd rgbd_tool arrays state synth metrics threads refusals paths)
    add_test(NAME python_${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${python_test_environment}" SKIP_RETURN_CODE 77)
endforeach()
# test_threads gives each test's threads 60 s; a hang must not hold ctest for its 1500 s default.
set_tests_properties(python_threads PROPERTIES TIMEOUT 600)
# examples/segment_video.py on a few frames of vtest.avi (77 without it).
add_test(NAME python_example_segment_video
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/segment_video.py --frames 5
                 --out ${CMAKE_CURRENT_BINARY_DIR}/segment_video --skip-without-video)
set_tests_properties(python_example_segment_video PROPERTIES ENVIRONMENT "${python_test_environment}" SKIP_RETURN_CODE 77)
# cmake --install puts the module where the interpreter finds it under the prefix.
if(RGBDGMM_INSTALL)
    add_test(NAME python_installed COMMAND ${CMAKE_COMMAND} -DRGBDGMM_BUILD=${PROJECT_BINARY_DIR}
             -DPYTHON=${Python3_EXECUTABLE} -DPACKAGES=${RGBDGMM_PYTHON_INSTALL_DIR}
             -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/installed -P ${CMAKE_CURRENT_SOURCE_DIR}/installed.cmake)
endif()
# RGBDGMM_REQUIRE_PYTHON, and Debian's interpreter chosen over PATH's.
add_test(NAME python_require COMMAND ${CMAKE_COMMAND} -DRGBDGMM_SOURCE=${PROJECT_SOURCE_DIR}
         -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/require_python -P ${CMAKE_CURRENT_SOURCE_DIR}/require_python.cmake)
