# wmaze_sim_devices: the firmware cores (host port) bound to the simulated world, ptys, sockets, faults.
if(TARGET wmaze_firmware_host AND TARGET wmaze_world AND TARGET wmaze_render)
  add_library(wmaze_sim_devices STATIC
    pty.cpp
    device_uart.cpp
    lockstep.cpp
    robot_body.cpp
    simulator.cpp
    tcp_read_probe.cpp
    camera_server.cpp
    simulator_qemu.cpp
    qemu_board.cpp
    qemu_backend.cpp)
  target_include_directories(wmaze_sim_devices PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(wmaze_sim_devices
    PUBLIC wmaze_firmware_host wmaze_world wmaze_render wmaze::cli
    PRIVATE nlohmann_json::nlohmann_json util)
  wmaze_warnings(wmaze_sim_devices)
endif()
