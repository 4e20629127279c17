# Host dependencies, all Debian packages (tools/debian-packages.txt), as imported targets.
include_guard(GLOBAL)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)  # the journal's CRC-32
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(MPI COMPONENTS C QUIET)  # wmaze-mpi only (libopenmpi-dev); without it there is no wmaze-mpi
pkg_check_modules(tomlplusplus REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(libusb REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(libdc1394 REQUIRED IMPORTED_TARGET libdc1394-2)
# Image sizes from the headers, before OpenCV decodes the pixels.
pkg_check_modules(libpng REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(libjpeg REQUIRED IMPORTED_TARGET libjpeg)

# Standalone Asio is header-only and ships no CMake package.
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)
if(NOT TARGET wmaze::asio)
  add_library(wmaze_asio INTERFACE)
  add_library(wmaze::asio ALIAS wmaze_asio)
  target_include_directories(wmaze_asio SYSTEM INTERFACE ${ASIO_INCLUDE_DIR})
  target_compile_definitions(wmaze_asio INTERFACE ASIO_STANDALONE ASIO_NO_DEPRECATED)
  target_link_libraries(wmaze_asio INTERFACE Threads::Threads)
endif()
