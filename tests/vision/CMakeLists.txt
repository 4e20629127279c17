# Tests of the renderer (sim/world/render*), the vision pipeline (host/vision) and the camera sources (host/io).
# The tests may use the simulator's ground truth; host/vision itself never includes a sim/ header.
add_executable(vision_tests
  render_test.cpp
  pipeline_test.cpp
  calibration_test.cpp
  camera_test.cpp)
target_link_libraries(vision_tests PRIVATE wmaze_render wmaze_vision wmaze_camera GTest::gtest_main)
target_compile_definitions(vision_tests PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wmaze_warnings(vision_tests)
include(GoogleTest)
gtest_discover_tests(vision_tests DISCOVERY_TIMEOUT 60)

# Accuracy over a few hundred rendered poses across the lighting and noise ranges; prints its figures.
add_executable(vision_accuracy_test accuracy_test.cpp)
target_link_libraries(vision_accuracy_test PRIVATE wmaze_render wmaze_vision wmaze_learn GTest::gtest_main)
target_compile_definitions(vision_accuracy_test PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wmaze_warnings(vision_accuracy_test)
add_test(NAME vision_accuracy COMMAND vision_accuracy_test)

# Benchmark (a Google Benchmark program, never a test): pipeline pairs/s and render pairs/s on one core.
add_executable(bench_vision bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE wmaze_render wmaze_vision benchmark::benchmark)
target_compile_definitions(bench_vision PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wmaze_warnings(bench_vision)

# wmaze-sim's rendered cameras over its socket, and a short lab run through the ptys with --vision.
if(TARGET wmaze-sim AND TARGET wmaze_app)
  add_executable(vision_sil_test sim_socket_test.cpp)
  target_link_libraries(vision_sil_test PRIVATE wmaze_app wmaze_render wmaze_vision wmaze_camera GTest::gtest)
  target_compile_definitions(vision_sil_test PRIVATE
    WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WMAZE_SIM_PROGRAM="$<TARGET_FILE:wmaze-sim>"
    WMAZE_TEST_CACHE_DIR="${PROJECT_BINARY_DIR}/cache")
  add_dependencies(vision_sil_test wmaze-sim)
  wmaze_warnings(vision_sil_test)
  add_test(NAME vision_sil COMMAND vision_sil_test)
  set_tests_properties(vision_sil PROPERTIES TIMEOUT 180)
endif()
