# The host controller: io, robot, vision, learn, experiment, the wmaze-proto tool, the live view and the wmaze program.
foreach(dir io robot vision learn experiment proto view report run reproduce app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
