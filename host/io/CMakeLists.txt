# wmaze_io: serial ports on Asio, USB-serial and FireWire device discovery, simulator camera frames.
add_library(wmaze_io STATIC
  serial_port.cpp
  usb_devices.cpp
  sim_camera.cpp)
add_library(wmaze::io ALIAS wmaze_io)
target_include_directories(wmaze_io PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(wmaze_io PUBLIC wmaze::asio PRIVATE PkgConfig::libusb PkgConfig::libdc1394)
wmaze_warnings(wmaze_io)

# wmaze::camera — camera sources behind one interface: libdc1394 FireWire, image files/videos, frame functions,
# wmaze-sim's rendered cameras over its socket.
add_library(wmaze_camera
  camera_source.cpp
  file_camera.cpp
  image_file.cpp
  dc1394_camera.cpp
  sim_socket_camera.cpp
  stop_signal.cpp)
add_library(wmaze::camera ALIAS wmaze_camera)
target_include_directories(wmaze_camera PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(wmaze_camera PUBLIC opencv_core opencv_imgproc wmaze::codecs PRIVATE wmaze_io nlohmann_json::nlohmann_json PkgConfig::libdc1394
  PkgConfig::libpng PkgConfig::libjpeg)
wmaze_warnings(wmaze_camera)
