# tests/sil: the host's serial side against fake devices on ptys, and wmaze-sim as a process (integration,
# conformance of the emulated Pioneer with docs/arcos.md §2.2 and §7, training through the ptys).
if(TARGET wmaze_robot)
  add_executable(sil_client_test client_test.cpp)
  target_include_directories(sil_client_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sil_client_test PRIVATE wmaze_robot GTest::gtest_main util)
  wmaze_warnings(sil_client_test)
  add_test(NAME sil_client_test COMMAND sil_client_test)
  set_tests_properties(sil_client_test PROPERTIES TIMEOUT 120 LABELS input)
  wmaze_input_test(sil_client_test)
endif()

if(TARGET wmaze-sim AND TARGET wmaze_app)
  add_executable(sil_sim_test sim_test.cpp)
  target_link_libraries(sil_sim_test PRIVATE wmaze_app GTest::gtest)
  target_sources(sil_sim_test PRIVATE sim_test_main.cpp)
  target_compile_definitions(sil_sim_test PRIVATE
    WMAZE_SIM_PROGRAM="$<TARGET_FILE:wmaze-sim>"
    WMAZE_PROGRAM="$<TARGET_FILE:wmaze>"
    WMAZE_TEST_CACHE_DIR="${PROJECT_BINARY_DIR}/cache")
  add_dependencies(sil_sim_test wmaze-sim wmaze)
  wmaze_warnings(sil_sim_test)
  # The host-port backend, and the same suites against the cross images under QEMU (processor in the loop).
  add_test(NAME sil_sim_test COMMAND sil_sim_test --gtest_filter=-*qemu*:SimQemu.*)
  set_tests_properties(sil_sim_test PROPERTIES TIMEOUT 300 LABELS input)
  wmaze_input_test(sil_sim_test)
  add_test(NAME sil_sim_qemu_test COMMAND sil_sim_test --gtest_filter=*qemu*:SimQemu.*)
  # Alone: two QEMUs and the client share the two cores (and would slow the timing of the other tests).
  set_tests_properties(sil_sim_qemu_test PROPERTIES TIMEOUT 300 RUN_SERIAL ON)
  # wmaze-sim finds the images in build/cross/<board>/images: build them first (the ExternalProject of
  # firmware/images/cross_builds.cmake); without the cross compiler or QEMU the qemu tests fail with the reason.
  if(TARGET wmaze_cross_lm3s6965)
    add_dependencies(sil_sim_test wmaze_cross_lm3s6965)
  endif()
endif()

if(TARGET wmaze-sim AND TARGET wmaze_app)
  add_executable(sil_position_test position_test.cpp sim_test_main.cpp)
  target_link_libraries(sil_position_test PRIVATE wmaze_app GTest::gtest)
  target_compile_definitions(sil_position_test PRIVATE
    WMAZE_SIM_PROGRAM="$<TARGET_FILE:wmaze-sim>"
    WMAZE_TEST_CACHE_DIR="${PROJECT_BINARY_DIR}/cache")
  add_dependencies(sil_position_test wmaze-sim)
  wmaze_warnings(sil_position_test)
  add_test(NAME sil_position_test COMMAND sil_position_test)
  set_tests_properties(sil_position_test PROPERTIES TIMEOUT 300 LABELS input)
  wmaze_input_test(sil_position_test)
endif()

if(TARGET wmaze-sim AND TARGET wmaze_app AND TARGET wmaze_sim_devices)
  add_executable(sil_tcp_test tcp_test.cpp sim_test_main.cpp)
  target_link_libraries(sil_tcp_test PRIVATE wmaze_app wmaze_sim_devices GTest::gtest)
  target_compile_definitions(sil_tcp_test PRIVATE
    WMAZE_SIM_PROGRAM="$<TARGET_FILE:wmaze-sim>"
    WMAZE_TEST_CACHE_DIR="${PROJECT_BINARY_DIR}/cache")
  add_dependencies(sil_tcp_test wmaze-sim)
  wmaze_warnings(sil_tcp_test)
  add_test(NAME sil_tcp_test COMMAND sil_tcp_test)
  set_tests_properties(sil_tcp_test PROPERTIES TIMEOUT 300 LABELS input)
  wmaze_input_test(sil_tcp_test)
endif()

if(TARGET wmaze-sim AND TARGET wmaze)
  add_executable(sil_sim_run_signals_test sim_run_signals_test.cpp)
  target_link_libraries(sil_sim_run_signals_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(sil_sim_run_signals_test PRIVATE
    WMAZE_PROGRAM="$<TARGET_FILE:wmaze>"
    WMAZE_TEST_CACHE_DIR="${PROJECT_BINARY_DIR}/cache")
  add_dependencies(sil_sim_run_signals_test wmaze-sim wmaze)
  wmaze_warnings(sil_sim_run_signals_test)
  add_test(NAME sil_sim_run_signals_test COMMAND sil_sim_run_signals_test)
  set_tests_properties(sil_sim_run_signals_test PROPERTIES TIMEOUT 120)
endif()

if(TARGET wmaze_sim_devices)
  add_executable(sil_robot_body_noise_test robot_body_noise_test.cpp)
  target_link_libraries(sil_robot_body_noise_test PRIVATE wmaze_sim_devices GTest::gtest_main)
  target_compile_definitions(sil_robot_body_noise_test PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  wmaze_warnings(sil_robot_body_noise_test)
  add_test(NAME sil_robot_body_noise_test COMMAND sil_robot_body_noise_test)

  add_executable(sil_lockstep_test lockstep_test.cpp)
  target_link_libraries(sil_lockstep_test PRIVATE wmaze_sim_devices GTest::gtest_main)
  wmaze_warnings(sil_lockstep_test)
  add_test(NAME sil_lockstep_test COMMAND sil_lockstep_test)
  set_tests_properties(sil_lockstep_test PROPERTIES LABELS input)
  wmaze_input_test(sil_lockstep_test)
endif()

# A faulty link never yields a wrong result: wmaze sim-run / wmaze run through wmaze-sim's faults and hang-ups.
if(TARGET wmaze-sim AND TARGET wmaze_app)
  add_executable(sil_fault_test fault_test.cpp sim_test_main.cpp)
  target_link_libraries(sil_fault_test PRIVATE wmaze_app GTest::gtest)
  target_compile_definitions(sil_fault_test PRIVATE
    WMAZE_SIM_PROGRAM="$<TARGET_FILE:wmaze-sim>"
    WMAZE_PROGRAM="$<TARGET_FILE:wmaze>")
  add_dependencies(sil_fault_test wmaze-sim wmaze)
  wmaze_warnings(sil_fault_test)
  add_test(NAME sil_fault_test COMMAND sil_fault_test)
  set_tests_properties(sil_fault_test PROPERTIES TIMEOUT 900)
endif()

# wmaze-proto conform and sniff: against wmaze-sim (both backends), and against a test double of a Pioneer that
# breaks one ARCOS rule per run (wmaze_broken_arcos).
if(TARGET wmaze-sim AND TARGET wmaze_app AND TARGET wmaze-proto AND TARGET wmaze_sim_devices)
  add_executable(wmaze_broken_arcos broken_arcos_server.cpp)
  target_link_libraries(wmaze_broken_arcos PRIVATE wmaze_sim_devices wmaze::firmware_host CLI11::CLI11)
  wmaze_warnings(wmaze_broken_arcos)

  add_executable(sil_conform_test conform_test.cpp sim_test_main.cpp)
  target_link_libraries(sil_conform_test PRIVATE wmaze_app GTest::gtest)
  target_compile_definitions(sil_conform_test PRIVATE
    WMAZE_SIM_PROGRAM="$<TARGET_FILE:wmaze-sim>"
    WMAZE_PROTO_PROGRAM="$<TARGET_FILE:wmaze-proto>"
    WMAZE_BROKEN_ARCOS_PROGRAM="$<TARGET_FILE:wmaze_broken_arcos>")
  add_dependencies(sil_conform_test wmaze-sim wmaze-proto wmaze_broken_arcos)
  wmaze_warnings(sil_conform_test)
  add_test(NAME sil_conform_test COMMAND sil_conform_test --gtest_filter=-ConformSimQemu.*)
  # Alone too: every run is judged on wall-clock timing (SIP period, watchdog), which a parallel test's load skews.
  set_tests_properties(sil_conform_test PROPERTIES TIMEOUT 600 LABELS input RUN_SERIAL ON)
  wmaze_input_test(sil_conform_test)
  # As sil_sim_qemu_test: alone, since QEMU and the client share the two cores and the checks are timed.
  add_test(NAME sil_conform_qemu_test COMMAND sil_conform_test --gtest_filter=ConformSimQemu.*)
  set_tests_properties(sil_conform_qemu_test PROPERTIES TIMEOUT 300 RUN_SERIAL ON)
  if(TARGET wmaze_cross_lm3s6965)
    add_dependencies(sil_conform_test wmaze_cross_lm3s6965)
  endif()
endif()
