# bench_loop: the in-process control loop (SimRobot + SOM + critic) in steps/s; a program, not a ctest test.
if(TARGET wmaze_app)
  add_executable(bench_loop bench_loop.cpp)
  target_link_libraries(bench_loop PRIVATE wmaze_app benchmark::benchmark)
  target_compile_definitions(bench_loop PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  wmaze_warnings(bench_loop)
endif()

# bench_journal: the journal's cost on the `wmaze sweep` command, with and without it alternately in one run
# (docs/performance.md).
if(TARGET wmaze)
  add_executable(bench_journal bench_journal.cpp)
  target_compile_definitions(bench_journal PRIVATE WMAZE_PROGRAM="$<TARGET_FILE:wmaze>")
  add_dependencies(bench_journal wmaze)
  wmaze_warnings(bench_journal)
endif()
