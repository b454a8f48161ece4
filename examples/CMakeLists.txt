add_executable(rgbdgmm_minimal minimal.cpp)
target_link_libraries(rgbdgmm_minimal PRIVATE rgbdgmm::rgbdgmm)

# A fusion rule of the example's own on every backend built, byte for byte (run by the tests).
add_executable(custom_fusion_rule custom_fusion_rule.cpp)
target_link_libraries(custom_fusion_rule PRIVATE rgbdgmm::rgbdgmm rgbdgmm::backends)

# F1 per built-in scene and modality for each fusion policy (README, "Accuracy on the built-in scenes").
add_executable(fusion_study fusion_study.cpp)
target_link_libraries(fusion_study PRIVATE rgbdgmm::rgbdgmm)

# An OpenCV MOG2 loop with rgbdgmm's drop-in swapped in (rgbdgmm/opencv/subtractor.hpp).
if(TARGET rgbdgmm::opencv)
    # The spatial stage against cv::medianBlur on MOG2's masks (README, "The spatial stage").
    add_executable(spatial_study spatial_study.cpp)
    target_link_libraries(spatial_study PRIVATE rgbdgmm::rgbdgmm rgbdgmm::opencv)
    add_executable(opencv_dropin opencv_dropin.cpp)
    target_link_libraries(opencv_dropin PRIVATE rgbdgmm::opencv rgbdgmm::backends)
endif()

# The examples run as tests too, so they stay true to the library.
if(RGBDGMM_BUILD_TESTS)
    add_test(NAME example_minimal COMMAND rgbdgmm_minimal)
    add_test(NAME example_custom_fusion_rule COMMAND custom_fusion_rule 120)
    if(TARGET opencv_dropin)
        add_test(NAME example_opencv_dropin COMMAND opencv_dropin /usr/share/doc/opencv-doc/examples/data/vtest.avi 60
                 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
        set_tests_properties(example_opencv_dropin PROPERTIES SKIP_RETURN_CODE 77)
    endif()
endif()
