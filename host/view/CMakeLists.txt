# wmaze::view — the host's side of the live view: the EpisodeObserver that fills the view's store from the
# episode loop (feed), the SOM's node map, replays of run folders, and the --view options and wiring (live).
# The store, server, Foxglove channels and page are tools/view's (wmaze_view_server), which wmaze-sim shares.
# Linked by the programs only (wmaze), never by the libraries the run is made of.
add_library(wmaze_view STATIC feed.cpp node_map.cpp live.cpp replay.cpp)
add_library(wmaze::view ALIAS wmaze_view)
target_include_directories(wmaze_view PUBLIC ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmaze_view
  PUBLIC wmaze_view_server wmaze_experiment wmaze_learn wmaze_world wmaze::cli nlohmann_json::nlohmann_json
         Threads::Threads opencv_core
  PRIVATE wmaze::files)
wmaze_warnings(wmaze_view)
