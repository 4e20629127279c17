# Tests of the repository itself: a clone carries everything its build, tests and docs read.
add_executable(repo_tests tree.cpp outside_paths.cpp outside_paths_test.cpp citations.cpp citations_test.cpp)
target_link_libraries(repo_tests PRIVATE GTest::gtest_main)
target_compile_definitions(repo_tests PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wmaze_warnings(repo_tests)
include(GoogleTest)
gtest_discover_tests(repo_tests DISCOVERY_TIMEOUT 60)
