# wmaze: one CMake build for the host controller, simulator, protocol library, firmware and tests.
cmake_minimum_required(VERSION 3.25)
project(wmaze VERSION 0.1.0 DESCRIPTION "TD learning of spatial memory in a dry water maze" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(WMAZE_WERROR "Treat warnings as errors on wmaze's own targets (CI turns this on)" OFF)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/tools/cmake)
include(WmazeTargets)

# The cross builds (toolchain/arm-none-eabi.cmake) contain only what runs on a microcontroller.
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(protocol)
  if(EXISTS ${PROJECT_SOURCE_DIR}/firmware/CMakeLists.txt)
    add_subdirectory(firmware)
  endif()
  return()
endif()

enable_testing()
include(WmazeDependencies)

foreach(dir protocol tools/cli tools/files tools/codecs tools/view firmware sim host tests)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
