# wmaze-sim: the simulator program (sim/devices bound to ptys, sockets and a virtual clock).
if(TARGET wmaze_sim_devices)
  add_executable(wmaze-sim main.cpp sim_view.cpp)
  target_link_libraries(wmaze-sim PRIVATE wmaze_sim_devices wmaze::cli wmaze::files wmaze::view_server)
  target_compile_definitions(wmaze-sim PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               WMAZE_CROSS_DIR="${PROJECT_BINARY_DIR}/cross")
  wmaze_warnings(wmaze-sim)
endif()
