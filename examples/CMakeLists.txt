add_executable(rgbdgmm_minimal minimal.cpp)
target_link_libraries(rgbdgmm_minimal PRIVATE rgbdgmm::rgbdgmm)

# F1 per built-in scene and modality for each fusion policy (README, "Accuracy on the built-in scenes").
add_executable(fusion_study fusion_study.cpp)
target_link_libraries(fusion_study PRIVATE rgbdgmm::rgbdgmm)

# An OpenCV MOG2 loop with rgbdgmm's drop-in swapped in (rgbdgmm/opencv/subtractor.hpp).
if(TARGET rgbdgmm::opencv)
    add_executable(opencv_dropin opencv_dropin.cpp)
    target_link_libraries(opencv_dropin PRIVATE rgbdgmm::opencv rgbdgmm::backends)
endif()
