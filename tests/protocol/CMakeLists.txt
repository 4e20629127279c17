# Conformance and unit tests of protocol/: golden vectors, round trips, malformed input.
include(GoogleTest)
add_executable(protocol_tests
  test_util.cpp
  framing_test.cpp
  decoder_test.cpp
  args_test.cpp
  messages_test.cpp
  decoder_oracle_test.cpp)
target_link_libraries(protocol_tests PRIVATE wmaze::protocol GTest::gtest_main)
target_compile_definitions(protocol_tests PRIVATE WMAZE_FUZZ_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz")
wmaze_warnings(protocol_tests)
gtest_discover_tests(protocol_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS input)
wmaze_input_test(protocol_tests)

# wmaze-proto end to end (runs the binary).
add_executable(wmaze_proto_cli_tests cli_test.cpp)
target_link_libraries(wmaze_proto_cli_tests PRIVATE wmaze::protocol nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(wmaze_proto_cli_tests PRIVATE WMAZE_PROTO_BIN="$<TARGET_FILE:wmaze-proto>")
add_dependencies(wmaze_proto_cli_tests wmaze-proto)
wmaze_warnings(wmaze_proto_cli_tests)
gtest_discover_tests(wmaze_proto_cli_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS input)
wmaze_input_test(wmaze_proto_cli_tests)

# The fuzzers' properties on their seed corpora and on every kept crash input, in the normal build.
add_executable(protocol_fuzz_replay_tests fuzz_replay_test.cpp)
target_link_libraries(protocol_fuzz_replay_tests PRIVATE wmaze::protocol GTest::gtest_main)
target_compile_definitions(protocol_fuzz_replay_tests PRIVATE WMAZE_FUZZ_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz")
wmaze_warnings(protocol_fuzz_replay_tests)
gtest_discover_tests(protocol_fuzz_replay_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS input)
wmaze_input_test(protocol_fuzz_replay_tests)
