# wmaze-proto: the person's window onto both serial links (decode captures to JSON lines, encode frames).
add_library(wmaze_proto_tool STATIC packet_json.cpp capture.cpp encode.cpp)
target_include_directories(wmaze_proto_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmaze_proto_tool PUBLIC wmaze::protocol nlohmann_json::nlohmann_json)
wmaze_warnings(wmaze_proto_tool)

add_executable(wmaze-proto main.cpp)
target_link_libraries(wmaze-proto PRIVATE wmaze_proto_tool wmaze::cli)
wmaze_warnings(wmaze-proto)
# GCC 12 at -O3 reports std::string's operator+ as overlapping memcpy (GCC bug 105329, a false positive).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(wmaze-proto PRIVATE -Wno-restrict)
endif()
