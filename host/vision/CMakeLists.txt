# wmaze::vision — camera images -> panels -> the perceptual vector (OpenCV); knows nothing of the simulator.
add_library(wmaze_vision
  colour_rules.cpp
  vision_config.cpp
  calibration.cpp
  median3.cpp
  panel_pipeline.cpp
  overlay.cpp
  compare.cpp)
add_library(wmaze::vision ALIAS wmaze_vision)
target_include_directories(wmaze_vision PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(wmaze_vision PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d PRIVATE wmaze::files)
wmaze_warnings(wmaze_vision)
