# The wmaze program: one binary, one subcommand per experiment-facing task.
# wmaze_app holds the commands (train, reproduce, sweep, plot, merge, view, run...) so tests can link them; what they
# run is below it: host/reproduce (the experiments), host/run (trials, options, journal), host/report.
if(TARGET wmaze_reproduce)
  add_library(wmaze_app STATIC cmd_train.cpp cmd_reproduce.cpp cmd_sweep.cpp cmd_plot.cpp cmd_merge.cpp cmd_view.cpp)
  target_include_directories(wmaze_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR})
  target_link_libraries(wmaze_app PUBLIC wmaze_reproduce wmaze_run wmaze_report wmaze::cli wmaze::files
    nlohmann_json::nlohmann_json wmaze::view)
  wmaze_warnings(wmaze_app)
  # The device-driving commands (run, sim-run, devices, bench sil) over host/robot and host/io.
  if(TARGET wmaze_robot)
    target_sources(wmaze_app PRIVATE cmd_run.cpp cmd_devices.cpp cmd_bench_sil.cpp)
  endif()
  # GCC 12 at -O3 reports std::string's operator+ as overlapping memcpy (GCC bug 105329, a false positive).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(wmaze_app PRIVATE -Wno-restrict)
  endif()
endif()

add_executable(wmaze main.cpp)
target_link_libraries(wmaze PRIVATE wmaze::cli)
if(TARGET wmaze_app)
  target_link_libraries(wmaze PRIVATE wmaze_app)
  target_compile_definitions(wmaze PRIVATE WMAZE_HAS_EXPERIMENT)
endif()

wmaze_warnings(wmaze)

# The camera and vision subcommands (render, vision, vision calibrate) in their own library.
add_library(wmaze_app_vision STATIC cmd_render.cpp cmd_vision.cpp)
target_include_directories(wmaze_app_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR})
target_link_libraries(wmaze_app_vision PUBLIC wmaze_run_vision wmaze::cli nlohmann_json::nlohmann_json)
wmaze_warnings(wmaze_app_vision)
target_link_libraries(wmaze PRIVATE wmaze_app_vision)
target_compile_definitions(wmaze PRIVATE WMAZE_HAS_VISION)

# wmaze-mpi: train, sweep and reproduce with the trials handed out to MPI ranks (Open MPI from Debian's packages);
# plain wmaze does not link MPI.
if(TARGET wmaze_run_mpi AND TARGET wmaze_app)
  add_executable(wmaze-mpi mpi_main.cpp)
  target_link_libraries(wmaze-mpi PRIVATE wmaze_app wmaze_run_mpi MPI::MPI_C)
  target_compile_definitions(wmaze-mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)  # the C API only
  wmaze_warnings(wmaze-mpi)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(wmaze-mpi PRIVATE -Wno-restrict)
  endif()
else()
  message(STATUS "MPI not found: no wmaze-mpi (install libopenmpi-dev, see tools/debian-packages.txt)")
endif()
