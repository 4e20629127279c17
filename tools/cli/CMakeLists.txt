# wmaze_cli: command-line plumbing every program shares (wmaze, wmaze-sim, wmaze-proto): the number checks.
add_library(wmaze_cli STATIC numbers.cpp number_options.cpp version.cpp)
add_library(wmaze::cli ALIAS wmaze_cli)
target_include_directories(wmaze_cli PUBLIC ${PROJECT_SOURCE_DIR}/tools)
# --version: the git describe of the tree, refreshed at every build (the header changes only when it does).
set(describe_header ${CMAKE_CURRENT_BINARY_DIR}/generated/wmaze_describe.hpp)
add_custom_target(wmaze_describe ALL
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${describe_header}
                          -P ${PROJECT_SOURCE_DIR}/tools/cmake/describe.cmake
                  BYPRODUCTS ${describe_header}
                  COMMENT "git describe for --version")
add_dependencies(wmaze_cli wmaze_describe)
target_include_directories(wmaze_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(wmaze_cli PRIVATE WMAZE_PROJECT_VERSION="${PROJECT_VERSION}")
target_link_libraries(wmaze_cli PUBLIC CLI11::CLI11)
wmaze_warnings(wmaze_cli)
# GCC 12 at -O3 reports std::string's operator+ as overlapping memcpy (GCC bug 105329, a false positive).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(wmaze_cli PRIVATE -Wno-restrict)
endif()
