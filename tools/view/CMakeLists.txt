# wmaze_view_server: what a live view is made of, below both the simulator and the host: the store a run publishes
# into (store.hpp: plain data, no experiment or learner type), the HTTP/WebSocket server (Boost.Beast) on its own
# thread, the Foxglove channels, the scene JSON of a scenario (sim/world) and the page (page/), embedded at build
# time. Linked by the programs that serve a view: wmaze (through host/view) and wmaze-sim.
find_package(Boost 1.74 REQUIRED)

set(page_files index.html view.js view.css favicon.svg)
set(page_sources)
foreach(f IN LISTS page_files)
  list(APPEND page_sources ${CMAKE_CURRENT_SOURCE_DIR}/page/${f})
endforeach()
set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
add_custom_command(
  OUTPUT ${assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/page "-DFILES=${page_files}" -DOUTPUT=${assets_cpp}
          -P ${PROJECT_SOURCE_DIR}/tools/cmake/embed_files.cmake
  DEPENDS ${page_sources} ${PROJECT_SOURCE_DIR}/tools/cmake/embed_files.cmake
  COMMENT "Embedding the view page"
  VERBATIM)

add_library(wmaze_view_server STATIC store.cpp scene.cpp foxglove.cpp server.cpp options.cpp ${assets_cpp})
add_library(wmaze::view_server ALIAS wmaze_view_server)
target_include_directories(wmaze_view_server PUBLIC ${PROJECT_SOURCE_DIR}/tools PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmaze_view_server
  PUBLIC wmaze_world wmaze::cli nlohmann_json::nlohmann_json Threads::Threads
         opencv_core wmaze::codecs  # camera images: cv::Mat in the store, JPEG-encoded by the server (the plugin)
  PRIVATE Boost::headers)
# Beast and Asio as Boost packages them, inside this library only (the rest of wmaze uses standalone Asio).
target_compile_definitions(wmaze_view_server PRIVATE BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
wmaze_warnings(wmaze_view_server)
