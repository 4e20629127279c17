# The live view: unit tests of host/view (C++), and the end-to-end tests in Node (tests/view/*.test.mjs): the page
# in headless chromium, the Foxglove client, bad clients. The Node ones are skipped when `npm ci` has not run here.
if(TARGET wmaze_view)
  find_package(Boost 1.74 REQUIRED)
  add_executable(view_test view_test.cpp)
  target_link_libraries(view_test PRIVATE wmaze_view GTest::gtest_main Boost::headers)  # a Beast client in one test
  # Beast as tools/view builds it (the same templates must have the same layout in both).
  target_compile_definitions(view_test PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BOOST_ASIO_NO_DEPRECATED
                                               BOOST_BEAST_USE_STD_STRING_VIEW)
  wmaze_warnings(view_test)
  add_test(NAME view_test COMMAND view_test)
  set_tests_properties(view_test PROPERTIES LABELS view)
endif()

find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE AND TARGET wmaze)
  set(node_tests live foxglove bad_clients reproduce events camera)
  if(TARGET wmaze-sim AND TARGET wmaze_robot)
    list(APPEND node_tests sil sim)  # sim-run: wmaze-sim next to wmaze (sim: wmaze-sim --view)
  endif()
  foreach(name IN LISTS node_tests)
    add_test(NAME view_${name}_test
             COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_test.mjs ${name}.test.mjs
                     --wmaze $<TARGET_FILE:wmaze> --out ${PROJECT_BINARY_DIR}/test-output/view/${name})
    # Each starts its own run on a port of its own (port 0, the URL read from its output), so they may run in parallel.
    set_tests_properties(view_${name}_test PROPERTIES LABELS view TIMEOUT 180)
  endforeach()
endif()
