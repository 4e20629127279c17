# wmaze_robot: ARCOS and IR-board clients on protocol/, PioneerRobot and its behaviours (act, avoid, position fix).
add_library(wmaze_robot STATIC
  link_session.cpp
  arcos_client.cpp
  ir_client.cpp
  behaviours.cpp
  pioneer_robot.cpp
  position_fix.cpp
  sim_clock.cpp)
add_library(wmaze::robot ALIAS wmaze_robot)
target_include_directories(wmaze_robot PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(wmaze_robot PUBLIC wmaze::io wmaze::protocol wmaze::experiment Eigen3::Eigen)
wmaze_warnings(wmaze_robot)
