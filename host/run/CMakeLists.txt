# What every command that runs trials shares: the options of a run (one table), the SOM cache, the journaled trial
# engine, the live view's feed, and the robots the trials run on (simulated, rendered cameras, the SIL devices).
#
# wmaze_run_vision: the camera side (vision config, camera perception), also used without the experiments.
add_library(wmaze_run_vision STATIC vision_app.cpp vision_analysis.cpp camera_perception.cpp)
target_include_directories(wmaze_run_vision PUBLIC ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR})
target_link_libraries(wmaze_run_vision PUBLIC wmaze_render wmaze_vision wmaze_camera wmaze::cli wmaze::files
  nlohmann_json::nlohmann_json)
wmaze_warnings(wmaze_run_vision)

if(TARGET wmaze_experiment AND TARGET wmaze_world AND TARGET wmaze_learn AND TARGET wmaze_report)
  add_library(wmaze_run STATIC run_options.cpp sweep_grid.cpp som_cache.cpp som_seeds.cpp journal.cpp trial_engine.cpp merge.cpp live_view.cpp
    rendered_robot.cpp)
  target_include_directories(wmaze_run PUBLIC ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR})
  target_link_libraries(wmaze_run PUBLIC wmaze_experiment wmaze_learn wmaze_world wmaze_report wmaze_run_vision
    wmaze::cli wmaze::files wmaze::view nlohmann_json::nlohmann_json PRIVATE fmt::fmt ZLIB::ZLIB)  # zlib: crc32
  wmaze_warnings(wmaze_run)
  # The robots over the SIL devices and real ones (host/robot, host/io): run, sim-run, bench sil, reproduce --sil.
  if(TARGET wmaze_robot)
    target_sources(wmaze_run PRIVATE device_run.cpp sim_process.cpp)
    target_link_libraries(wmaze_run PUBLIC wmaze_robot)
    target_compile_definitions(wmaze_run PUBLIC WMAZE_HAS_DEVICES)
  endif()
  # GCC 12 at -O3 reports std::string's operator+ as overlapping memcpy (GCC bug 105329, a false positive).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(wmaze_run PRIVATE -Wno-restrict)
  endif()
  # wmaze-mpi's ranks (Open MPI from Debian's packages); nothing else links MPI.
  if(MPI_C_FOUND)
    add_library(wmaze_run_mpi STATIC mpi_executor.cpp)
    target_link_libraries(wmaze_run_mpi PUBLIC wmaze_run PRIVATE MPI::MPI_C)
    target_compile_definitions(wmaze_run_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)  # the C API only
    wmaze_warnings(wmaze_run_mpi)
  endif()
endif()
