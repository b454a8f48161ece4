add_executable(rgbdgmm_minimal minimal.cpp)
target_link_libraries(rgbdgmm_minimal PRIVATE rgbdgmm::rgbdgmm)

# F1 per built-in scene and modality for each fusion policy (README, "Accuracy on the built-in scenes").
add_executable(fusion_study fusion_study.cpp)
target_link_libraries(fusion_study PRIVATE rgbdgmm::rgbdgmm)
