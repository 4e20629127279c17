# The test suite (ctest): one folder per area; benchmarks and fuzzers are separate programs.

# The tests of the code that reads outside input (serial links, sockets, capture files, QMP): label `input`, and
# this target builds only them and what they run, so CI can run them under the sanitizers (build-asan).
add_custom_target(wmaze_input_tests)
function(wmaze_input_test target)
  add_dependencies(wmaze_input_tests ${target})
endfunction()

foreach(dir repo protocol files learn world experiment firmware sil vision app cluster view fuzz bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
