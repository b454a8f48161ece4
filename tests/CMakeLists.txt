find_package(doctest REQUIRED)

# One doctest main shared by every test executable.
add_library(rgbdgmm_test_main STATIC test_main.cpp)
target_link_libraries(rgbdgmm_test_main PUBLIC doctest::doctest rgbdgmm::core)

# Path of the workplace's real data (videos with ground truth); tests that need
# it skip with a message when it is absent.
set(RGBDGMM_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with real test videos (optional)")

# rgbdgmm_add_test(<name> <source>... [LIBS <targets>...])
# LIBS may name `opencv` for the OpenCV adapter and the io/ headers.
function(rgbdgmm_add_test name)
    cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
    add_executable(test_${name} ${ARG_UNPARSED_ARGUMENTS})
    set(libs)
    foreach(lib IN LISTS ARG_LIBS)
        if(lib STREQUAL "opencv")
            list(APPEND libs rgbdgmm::opencv)
        else()
            list(APPEND libs ${lib})
        endif()
    endforeach()
    target_link_libraries(test_${name} PRIVATE rgbdgmm_test_main rgbdgmm::rgbdgmm ${libs})
    # The shared test headers (cross_check.hpp, test_files.hpp, ...) for tests in other folders too.
    target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(test_${name} PRIVATE RGBDGMM_SHARED_DATA="${RGBDGMM_SHARED_DATA}")
    add_test(NAME ${name} COMMAND test_${name})
    # Exit 77: a case could not run here (tests/skip.hpp): SKIP, not a pass.
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()

rgbdgmm_add_test(mixture test_mixture.cpp)
rgbdgmm_add_test(fusion test_fusion.cpp)
rgbdgmm_add_test(spatial test_spatial.cpp LIBS rgbdgmm::backends)
rgbdgmm_add_test(segmenter test_segmenter.cpp)
rgbdgmm_add_test(segmenter_registration test_segmenter_registration.cpp)
rgbdgmm_add_test(opencv_agreement test_opencv_agreement.cpp LIBS opencv)
rgbdgmm_add_test(opencv_agreement_wallflower test_opencv_agreement_wallflower.cpp LIBS opencv)
rgbdgmm_add_test(metrics test_metrics.cpp)
# A pool whose threads cannot all start must throw, not hang: the timeout
# turns a hang into a failure.
rgbdgmm_add_test(worker_pool test_worker_pool.cpp LIBS rgbdgmm::threaded)
set_tests_properties(worker_pool PROPERTIES TIMEOUT 30)
if(TARGET rgbdgmm::opencv)
    rgbdgmm_add_test(io test_io.cpp LIBS opencv)
    # The OpenCV drop-in subtractors (rgbdgmm/opencv/subtractor.hpp) against MOG2
    # on vtest.avi on every backend, and the RGB-D one against Segmenter.
    rgbdgmm_add_test(opencv_subtractor test_opencv_subtractor.cpp LIBS opencv rgbdgmm::backends)
endif()

# An outside project using an installed copy through find_package(rgbdgmm).
if(RGBDGMM_INSTALL)
    # With OpenCV it also uses rgbdgmm::opencv, whose headers only its install rule copies.
    set(consumer_opencv OFF)
    if(TARGET rgbdgmm::opencv)
        set(consumer_opencv ON)
    endif()
    add_test(NAME installed_consumer COMMAND ${CMAKE_COMMAND}
        -DRGBDGMM_BUILD=${PROJECT_BINARY_DIR} -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
        -DCONSUMER_OPENCV=${consumer_opencv}
        -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()
rgbdgmm_add_test(synth test_synth.cpp)

# An outside project vendoring the source tree with add_subdirectory().
add_test(NAME vendored_consumer COMMAND ${CMAKE_COMMAND} -DRGBDGMM_SOURCE=${PROJECT_SOURCE_DIR}
    -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/vendored -P ${CMAKE_CURRENT_SOURCE_DIR}/vendored/run.cmake)
# RGBDGMM_REQUIRE_OPENCL=ON turns a configure without OpenCL into an error.
add_test(NAME require_opencl COMMAND ${CMAKE_COMMAND} -DRGBDGMM_SOURCE=${PROJECT_SOURCE_DIR}
    -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/require_opencl -P ${CMAKE_CURRENT_SOURCE_DIR}/compile/require_opencl.cmake)
# .ci/setup without root or sudo stops with a clear message (tests/ci_setup_without_sudo.sh).
add_test(NAME ci_setup_without_sudo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ci_setup_without_sudo.sh
    ${PROJECT_SOURCE_DIR}/.ci/setup ${CMAKE_CURRENT_BINARY_DIR}/ci_setup_without_sudo)
# .ci/run fails, naming the step, when any step fails or a test skips (tests/ci_run_fails.sh).
add_test(NAME ci_run_fails COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ci_run_fails.sh
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ci_run_fails)
# The cross-checks' comparator reports one flipped bit, where it is.
rgbdgmm_add_test(comparator test_comparator.cpp)
if(TARGET rgbdgmm::opencl)
    # The pipelined OpenCL model against the scalar one after every frame.
    rgbdgmm_add_test(pipeline_state test_pipeline_state.cpp LIBS rgbdgmm::opencl)
    # Engines started on several threads as the process's first OpenCL calls.
    rgbdgmm_add_test(opencl_threads test_opencl_threads.cpp LIBS rgbdgmm::opencl)
endif()

# refused_compile(<test> <source in compile/> <flags> <expected> <include dir>...):
# a test that passes only if compiling the source fails with a message
# containing <expected> (compile/expect_error.cmake).
function(refused_compile test source flags expected)
    add_test(NAME ${test} COMMAND ${CMAKE_COMMAND}
        -DCOMPILER=${CMAKE_CXX_COMPILER} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile/${source}
        "-DINCLUDES=${ARGN}" "-DFLAGS=${flags}" "-DEXPECTED=${expected}"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/compile/expect_error.cmake)
endfunction()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # A translation unit built with fast-math must stop with config.hpp's #error.
    refused_compile(fast_math_refused fast_math.cpp -ffast-math
        "rgbdgmm: this translation unit is compiled with -ffast-math"
        ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/backends/scalar/include ${EIGEN3_INCLUDE_DIR})
    # A backend breaking the engine contract (rgbdgmm/engine_contract.hpp) stops
    # the build with the message naming what is missing.
    refused_compile(engine_contract_refused engine_without_clear.cpp ""
        "Engine<P> has no clear(); expected `void clear()`" ${PROJECT_SOURCE_DIR}/include ${EIGEN3_INCLUDE_DIR})
    # OpenCL kernel arguments that differ from stage_list.h stop the build.
    if(TARGET rgbdgmm::opencl)
        refused_compile(stage_args_refused stage_args_mismatch.cpp "" "these kernel arguments differ from stage_list.h"
            ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/backends/opencl/include)
    endif()
endif()
rgbdgmm_add_test(registration test_registration.cpp)
if(TARGET rgbdgmm::opencv)
    rgbdgmm_add_test(calibration_yaml test_calibration_yaml.cpp LIBS opencv)
endif()
# Integers in cv::FileStorage files: the tool's --params reader is compiled in.
if(TARGET rgbdgmm::opencv)
    rgbdgmm_add_test(robustness_yaml test_robustness_yaml.cpp ${PROJECT_SOURCE_DIR}/tools/rgbdgmm/params_file.cpp
        LIBS opencv)
    target_include_directories(test_robustness_yaml PRIVATE ${PROJECT_SOURCE_DIR}/tools/rgbdgmm)
    rgbdgmm_add_test(fuzz_yaml test_fuzz_yaml.cpp ${PROJECT_SOURCE_DIR}/tools/rgbdgmm/params_file.cpp LIBS opencv)
    target_include_directories(test_fuzz_yaml PRIVATE ${PROJECT_SOURCE_DIR}/tools/rgbdgmm)
    target_compile_definitions(test_fuzz_yaml PRIVATE RGBDGMM_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
    set_tests_properties(fuzz_yaml PROPERTIES TIMEOUT 120)
    # The dataset readers on damaged tiny sequences the test writes itself (no
    # seed files; fuzz/mutate.hpp wants the corpus path defined all the same).
    rgbdgmm_add_test(fuzz_sequence test_fuzz_sequence.cpp LIBS opencv)
    target_compile_definitions(test_fuzz_sequence PRIVATE RGBDGMM_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
    set_tests_properties(fuzz_sequence PROPERTIES TIMEOUT 60)
endif()

# Backend cross-checks: every backend built (rgbdgmm::backends, listed by
# cmake/backends.cmake) against the reference, every frame's state and masks
# byte for byte.
rgbdgmm_add_test(backends test_backends.cpp LIBS rgbdgmm::backends)
rgbdgmm_add_test(registration_backends test_registration_backends.cpp LIBS rgbdgmm::backends)
rgbdgmm_add_test(stream_batch test_stream_batch.cpp LIBS rgbdgmm::backends)
# The run-time choice of policy and backend (any_segmenter.hpp) against the Segmenter it names.
rgbdgmm_add_test(any_segmenter test_any_segmenter.cpp LIBS rgbdgmm::threaded)
# One call at a time on one Segmenter or StreamBatch; a concurrent call is refused.
rgbdgmm_add_test(exclusive_use test_exclusive_use.cpp LIBS Threads::Threads)
set_tests_properties(exclusive_use PROPERTIES TIMEOUT 60)  # an unrefused call would wait at the gate for ever
# No operator new inside Segmenter::apply once the first frames are done,
# on every backend (global operator new replaced by a counting one).
rgbdgmm_add_test(allocation test_allocation.cpp LIBS rgbdgmm::backends)
# The other M and every fusion rule: a second translation unit, compiled in parallel.
target_sources(test_backends PRIVATE test_backends_matrix.cpp test_backends_layouts.cpp)
# 10^5 frames on 8x8 pixels: the model's invariants after every frame.
rgbdgmm_add_test(long_run test_long_run.cpp)
# .ci/sanitize names the test programs it builds (RGBDGMM_SANITIZE_TESTS): one
# target over them, so make builds them in parallel (the goals of one make
# command line are built one after another).
if(RGBDGMM_SANITIZE_TESTS)
    add_custom_target(rgbdgmm_sanitize_tests)
    foreach(t IN LISTS RGBDGMM_SANITIZE_TESTS)
        add_dependencies(rgbdgmm_sanitize_tests test_${t})
    endforeach()
endif()
# The lane count never changes a byte: the scalar backend's digest of every
# cross-check run, built one lane wide, 8 lanes wide at the x86-64 baseline
# (SSE2, so each lane vector spans two registers), and with this build's own
# flags (RGBDGMM_NATIVE: the building CPU's widest lanes), must be the same.
set(lane_digests)
foreach(variant IN ITEMS one_lane eight_lanes this_build)
    add_executable(lane_digest_${variant} lane_digest.cpp)
    target_link_libraries(lane_digest_${variant} PRIVATE rgbdgmm::rgbdgmm)
    list(APPEND lane_digests $<TARGET_FILE:lane_digest_${variant}>)
endforeach()
target_compile_definitions(lane_digest_one_lane PRIVATE RGBDGMM_LANES=1)
target_compile_definitions(lane_digest_eight_lanes PRIVATE RGBDGMM_LANES=8)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    # -Wno-psabi: GCC notes that 32-byte vectors without AVX pass differently.
    target_compile_options(lane_digest_eight_lanes PRIVATE -march=x86-64 -Wno-psabi)
endif()
# And built by Clang, where there is one (PoCL's Debian package brings
# clang-15): another compiler must not change a byte either.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    find_program(RGBDGMM_CLANGXX NAMES clang++ clang++-15 clang++-14 DOC "Clang for the lane_widths test")
endif()
if(RGBDGMM_CLANGXX)
    set(clang_flags -std=c++17 -O3 -DNDEBUG -ffp-contract=off -Wall -Wextra)
    if(RGBDGMM_NATIVE)
        list(APPEND clang_flags -march=native)
    endif()
    set(clang_digest ${CMAKE_CURRENT_BINARY_DIR}/lane_digest_clang)
    add_custom_command(OUTPUT ${clang_digest}
        COMMAND ${RGBDGMM_CLANGXX} ${clang_flags} -I${PROJECT_SOURCE_DIR}/include
            -I${PROJECT_SOURCE_DIR}/backends/scalar/include -I${CMAKE_CURRENT_SOURCE_DIR} -isystem ${EIGEN3_INCLUDE_DIR}
            -MD -MF ${clang_digest}.d ${CMAKE_CURRENT_SOURCE_DIR}/lane_digest.cpp -o ${clang_digest}
        DEPENDS lane_digest.cpp DEPFILE ${clang_digest}.d
        COMMENT "Building lane_digest with ${RGBDGMM_CLANGXX}" VERBATIM)
    add_custom_target(lane_digest_clang ALL DEPENDS ${clang_digest})
    list(APPEND lane_digests ${clang_digest})
else()
    message(STATUS "rgbdgmm: no clang++ found; lane_widths compares GCC builds only")
endif()
add_test(NAME lane_widths COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${lane_digests}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/compile/same_output.cmake)

# tests/digests/run.sh's scenes (digests of whole runs before and after a
# change that must keep every byte).
if(TARGET rgbdgmm::opencv)
    add_executable(digest_scenes digests/write_scenes.cpp)
    target_link_libraries(digest_scenes PRIVATE rgbdgmm::opencv)
endif()

# The lane ABI (kernel/compat.h's lane namespace): lane_abi/side.cpp built one
# lane wide for the x86-64 baseline and with this CPU's own lanes
# (-march=native), linked into one program, each side giving the reference
# bytes; lane_abi_symbols reads the two objects: no weak function whose code
# depends on the lane count may be defined in both (the probe, the baseline's
# flags at 4 lanes, tells which functions depend on it).
set(lane_abi_baseline_flags)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    set(lane_abi_baseline_flags -march=x86-64)
endif()
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native RGBDGMM_HAS_MARCH_NATIVE)
foreach(side IN ITEMS baseline native probe)
    add_library(lane_abi_${side} OBJECT lane_abi/side.cpp)
    target_link_libraries(lane_abi_${side} PRIVATE rgbdgmm::threaded)
    target_include_directories(lane_abi_${side} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
target_compile_definitions(lane_abi_baseline PRIVATE RGBDGMM_LANES=1 RGBDGMM_LANE_ABI_SIDE=lane_abi_baseline)
target_compile_definitions(lane_abi_probe PRIVATE RGBDGMM_LANES=4 RGBDGMM_LANE_ABI_SIDE=lane_abi_baseline)
target_compile_definitions(lane_abi_native PRIVATE RGBDGMM_LANE_ABI_SIDE=lane_abi_native)
# GCC limits inlining by the growth of the whole translation unit, which the
# lane count changes: without a limit only a function's own code decides.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND lane_abi_baseline_flags --param=large-unit-insns=1000000000)
endif()
target_compile_options(lane_abi_baseline PRIVATE ${lane_abi_baseline_flags})
target_compile_options(lane_abi_probe PRIVATE ${lane_abi_baseline_flags})
if(RGBDGMM_HAS_MARCH_NATIVE)
    target_compile_options(lane_abi_native PRIVATE -march=native)
endif()
rgbdgmm_add_test(lane_abi lane_abi/main.cpp $<TARGET_OBJECTS:lane_abi_baseline> $<TARGET_OBJECTS:lane_abi_native>
    LIBS rgbdgmm::threaded)
add_dependencies(test_lane_abi lane_abi_probe)
find_program(RGBDGMM_CXXFILT NAMES c++filt llvm-cxxfilt llvm-cxxfilt-15 DOC "Demangler for the lane_abi_symbols test")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_NM AND CMAKE_OBJDUMP AND RGBDGMM_CXXFILT AND NOT APPLE AND NOT WIN32)
    add_test(NAME lane_abi_symbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lane_abi/symbols.sh ${CMAKE_NM} ${CMAKE_OBJDUMP}
        ${RGBDGMM_CXXFILT} $<TARGET_OBJECTS:lane_abi_baseline> $<TARGET_OBJECTS:lane_abi_native>
        $<TARGET_OBJECTS:lane_abi_probe>)
else()
    message(STATUS "rgbdgmm: no nm, objdump or c++filt for ELF objects: no lane_abi_symbols test")
endif()

# The same canary built with contraction on (-ffp-contract=fast -mfma): the
# check must find differences, showing it detects fused multiply-adds. Built without
# rgbdgmm::core's usage requirements, which would put -ffp-contract=off last.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    add_executable(test_backends_canary test_backends_canary.cpp)
    target_include_directories(test_backends_canary PRIVATE ${PROJECT_SOURCE_DIR}/include
        ${PROJECT_SOURCE_DIR}/backends/scalar/include ${PROJECT_SOURCE_DIR}/backends/threaded/include)
    target_compile_features(test_backends_canary PRIVATE cxx_std_17)
    target_compile_options(test_backends_canary PRIVATE -ffp-contract=fast -mfma)
    target_link_libraries(test_backends_canary PRIVATE doctest::doctest Eigen3::Eigen Threads::Threads)
    add_test(NAME backends_canary_fp_contract_fast COMMAND test_backends_canary)
    set_tests_properties(backends_canary_fp_contract_fast PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The rgbdgmm tool end to end (tools/rgbdgmm, added after tests/, so the
# target is named here by its generator expression only).
if(RGBDGMM_BUILD_TOOLS AND TARGET rgbdgmm::opencv)
    rgbdgmm_add_test(tool test_tool.cpp LIBS opencv)
    target_compile_definitions(test_tool PRIVATE RGBDGMM_TOOL="$<TARGET_FILE:rgbdgmm>")
    add_dependencies(test_tool rgbdgmm)
endif()
rgbdgmm_add_test(fusion_policies test_fusion_policies.cpp)
# RGBDGMM_FUSION_RULE refuses constants that are not names of float or int constants.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    foreach(case IN ITEMS 1 2)
        set(expected "the first argument must list the constants the body reads by name")
        if(case EQUAL 2)
            set(expected "the listed constants must be float or int constant expressions")
        endif()
        add_test(NAME fusion_rule_refused_constants_${case} COMMAND ${CMAKE_COMMAND}
            -DCOMPILER=${CMAKE_CXX_COMPILER} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile/fusion_rule_constants.cpp
            "-DINCLUDES=${PROJECT_SOURCE_DIR}/include" -DFLAGS=-DCASE=${case} "-DEXPECTED=${expected}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compile/expect_error.cmake)
    endforeach()
endif()
# A rule written outside the library with RGBDGMM_FUSION_RULE, on every backend.
rgbdgmm_add_test(fusion_user_rule test_fusion_user_rule.cpp LIBS rgbdgmm::backends)
rgbdgmm_add_test(robustness_state test_robustness_state.cpp)
# Deterministic mutation fuzzing of the readers (seeds in fuzz/corpus/<target>/).
rgbdgmm_add_test(fuzz_state test_fuzz_state.cpp)
target_compile_definitions(test_fuzz_state PRIVATE RGBDGMM_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
set_tests_properties(fuzz_state PROPERTIES TIMEOUT 120)
add_executable(fuzz_make_state_corpus EXCLUDE_FROM_ALL fuzz/make_state_corpus.cpp)
target_link_libraries(fuzz_make_state_corpus PRIVATE rgbdgmm::rgbdgmm)

# The README's F1 tables are what their commands print (tests/readme_outputs.py).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(RGBDGMM_BUILD_EXAMPLES AND Python3_Interpreter_FOUND)
    add_test(NAME readme_tables COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_outputs.py
        ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_BINARY_DIR})
endif()
