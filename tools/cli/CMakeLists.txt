# wmaze_cli: command-line plumbing every program shares (wmaze, wmaze-sim, wmaze-proto): the number checks.
add_library(wmaze_cli STATIC numbers.cpp number_options.cpp)
add_library(wmaze::cli ALIAS wmaze_cli)
target_include_directories(wmaze_cli PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(wmaze_cli PUBLIC CLI11::CLI11)
wmaze_warnings(wmaze_cli)
# GCC 12 at -O3 reports std::string's operator+ as overlapping memcpy (GCC bug 105329, a false positive).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(wmaze_cli PRIVATE -Wno-restrict)
endif()
