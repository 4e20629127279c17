# wmaze_world: the simulated arena, robot kinematics, avoidance and blob-finder cameras (no host headers).
add_library(wmaze_world
  scenario.cpp
  kinematics.cpp
  avoidance.cpp
  blob_finder.cpp
  world.cpp)
target_include_directories(wmaze_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wmaze_world PRIVATE wmaze::files)
wmaze_warnings(wmaze_world)

# wmaze_render: the cameras as rendered RGB images (OpenCV), with ground truth per panel.
add_library(wmaze_render
  render_lens.cpp
  render.cpp
  render_chessboard.cpp)
target_include_directories(wmaze_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wmaze_render PUBLIC wmaze_world opencv_core opencv_imgproc opencv_calib3d)
wmaze_warnings(wmaze_render)
