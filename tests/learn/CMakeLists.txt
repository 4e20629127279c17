# Tests of wmaze::learn: random streams, SOM, the WMtk critic with its golden replays, naive Q, rewards, place cells,
# the Foster-Morris-Dayan model and the successor representation.
add_executable(learn_tests
  random_test.cpp
  som_test.cpp
  wmtk_golden_test.cpp
  critic_test.cpp
  naive_q_test.cpp
  reward_place_cells_test.cpp
  nonstationary_test.cpp
  mlp_test.cpp
  models_test.cpp)
target_link_libraries(learn_tests PRIVATE wmaze::learn wmaze::files GTest::gtest_main)
# The recorded WMtk traces and rand() streams live in the repository (tests/data/wmtk/README.md).
target_compile_definitions(learn_tests PRIVATE WMAZE_WMTK_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/wmtk")
wmaze_warnings(learn_tests)
include(GoogleTest)
gtest_discover_tests(learn_tests DISCOVERY_TIMEOUT 60)
