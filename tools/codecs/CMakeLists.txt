# wmaze_codecs: OpenCV's image and video codecs (imgcodecs, videoio) in a plugin opened at first use, so that the
# programs start without loading the ~230 libraries those two need (codecs.hpp says why).
add_library(wmaze_codecs_plugin MODULE codecs_plugin.cpp)
set_target_properties(wmaze_codecs_plugin PROPERTIES
  OUTPUT_NAME wmaze_codecs
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/wmaze
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(wmaze_codecs_plugin PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
target_include_directories(wmaze_codecs_plugin PRIVATE ${OpenCV_INCLUDE_DIRS})
wmaze_warnings(wmaze_codecs_plugin)

add_library(wmaze_codecs STATIC codecs.cpp)
add_library(wmaze::codecs ALIAS wmaze_codecs)
target_include_directories(wmaze_codecs PUBLIC ${PROJECT_SOURCE_DIR}/tools ${OpenCV_INCLUDE_DIRS})
target_link_libraries(wmaze_codecs PUBLIC opencv_core PRIVATE ${CMAKE_DL_LIBS})
# Every program that can read or write an image needs the plugin built with it.
add_dependencies(wmaze_codecs wmaze_codecs_plugin)
wmaze_warnings(wmaze_codecs)
