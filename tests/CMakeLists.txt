# The test suite (ctest): one folder per area; benchmarks and fuzzers are separate programs.
foreach(dir repo protocol learn world experiment firmware sil vision app fuzz bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
