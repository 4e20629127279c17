# Tests of the shared file readers (tools/files): CSV and the validating TOML reader.
add_executable(files_tests csv_test.cpp toml_reader_test.cpp)
target_link_libraries(files_tests PRIVATE wmaze::files GTest::gtest_main)
wmaze_warnings(files_tests)
include(GoogleTest)
gtest_discover_tests(files_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS input)
wmaze_input_test(files_tests)
