# wmaze::view — the live view: the feed the run publishes into, the HTTP/WebSocket server (Boost.Beast) on its
# own thread, the Foxglove channels, replays of run folders, and the page (page/), embedded at build time.
# Linked by the programs only (wmaze), never by the libraries the run is made of.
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

add_library(wmaze_view STATIC feed.cpp scene.cpp foxglove.cpp server.cpp live.cpp replay.cpp ${assets_cpp})
add_library(wmaze::view ALIAS wmaze_view)
target_include_directories(wmaze_view PUBLIC ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmaze_view
  PUBLIC wmaze_experiment wmaze_learn wmaze_world wmaze::cli nlohmann_json::nlohmann_json Threads::Threads
         opencv_core wmaze::codecs  # camera images: the frames rendered runs show, JPEG-encoded
  PRIVATE Boost::headers wmaze::files)
# Beast and Asio as Boost packages them, inside this library only (the rest of wmaze uses standalone Asio).
target_compile_definitions(wmaze_view PRIVATE BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
wmaze_warnings(wmaze_view)
