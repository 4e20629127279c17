# wmaze::experiment — the episode loop, start schedules, trials in parallel, results; the Robot interface only;
# and Foster, Morris & Dayan's pool task (no robot: the model swims in a simulated pool).
add_library(wmaze_experiment
  starts.cpp
  episode.cpp
  observer.cpp
  experiment.cpp
  results.cpp
  pool.cpp)
add_library(wmaze::experiment ALIAS wmaze_experiment)
target_include_directories(wmaze_experiment PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(wmaze_experiment
  PUBLIC wmaze::learn Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE fmt::fmt wmaze::files)
wmaze_warnings(wmaze_experiment)
