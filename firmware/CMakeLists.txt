# firmware/: the device cores (hardware-free), the HAL they need, the host port, and (cross builds) the board images.
set(WMAZE_FIRMWARE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# The cores and the injection link: freestanding C++ that builds unchanged for the host and the Cortex-M boards.
add_library(wmaze_firmware_core STATIC
  core/link/link.cpp
  core/arcos/motion.cpp
  core/arcos/odometry.cpp
  core/arcos/sonar_scheduler.cpp
  core/arcos/server.cpp
  core/ir/detector.cpp
  core/ir/board.cpp
  ports/inject/injection_link.cpp
  ports/inject/sim_relay.cpp)
add_library(wmaze::firmware_core ALIAS wmaze_firmware_core)
# Includes are spelled from the repository root ("firmware/core/..."), the same on every port.
target_include_directories(wmaze_firmware_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wmaze_firmware_core PUBLIC wmaze::protocol)
target_compile_features(wmaze_firmware_core PUBLIC cxx_std_20)
wmaze_warnings(wmaze_firmware_core)
wmaze_freestanding(wmaze_firmware_core)
# Its classes have vtables but no type info (-fno-rtti): UBSan's vptr check in a user compiled with RTTI would
# reference the typeinfo that was never emitted, so the users of the cores go without that one check.
target_compile_options(wmaze_firmware_core INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize=vptr>)

if(CMAKE_CROSSCOMPILING)
  include(${CMAKE_CURRENT_SOURCE_DIR}/images/images.cmake)
  return()
endif()

# The POSIX host port: pty-backed UART, caller-driven clock, plain-value sensors and actuators.
add_library(wmaze_firmware_host STATIC ports/host/fd_uart.cpp)
add_library(wmaze::firmware_host ALIAS wmaze_firmware_host)
target_link_libraries(wmaze_firmware_host PUBLIC wmaze::firmware_core)
wmaze_warnings(wmaze_firmware_host)

include(${CMAKE_CURRENT_SOURCE_DIR}/images/cross_builds.cmake)
