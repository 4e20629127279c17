# Unit tests of sim/world: kinematics, avoidance, cameras, the perceptual vector, scenario files.
add_executable(world_tests
  kinematics_test.cpp
  avoidance_test.cpp
  blob_finder_test.cpp
  scenario_test.cpp
  rng_test.cpp
  world_test.cpp)
target_link_libraries(world_tests PRIVATE wmaze_world GTest::gtest_main)
target_compile_definitions(world_tests PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wmaze_warnings(world_tests)
include(GoogleTest)
gtest_discover_tests(world_tests DISCOVERY_TIMEOUT 60)
