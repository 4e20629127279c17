# wmaze_reproduce: the experiments of `wmaze reproduce`, declared once in the catalogue (catalogue.cpp): the
# thesis' stationary tables, the moving-platform figures, the lab experiments and the field's other models.
if(TARGET wmaze_run)
  add_library(wmaze_reproduce STATIC catalogue.cpp reproduce.cpp stationary.cpp nonstationary.cpp moving_platform.cpp models.cpp
    lab.cpp)
  target_include_directories(wmaze_reproduce PUBLIC ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR})
  target_link_libraries(wmaze_reproduce PUBLIC wmaze_run wmaze_report PRIVATE fmt::fmt)
  wmaze_warnings(wmaze_reproduce)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(wmaze_reproduce PRIVATE -Wno-restrict)
  endif()
endif()
