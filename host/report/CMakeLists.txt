# wmaze_report: how results are told: the means with their confidence intervals, the thesis' numbers beside ours,
# the verdict lines, and the plots of a run folder (gnuplot).
if(TARGET wmaze_experiment AND TARGET wmaze_world)
  add_library(wmaze_report STATIC report.cpp plot.cpp)
  target_include_directories(wmaze_report PUBLIC ${PROJECT_SOURCE_DIR}/host ${PROJECT_SOURCE_DIR})
  target_link_libraries(wmaze_report PUBLIC wmaze_experiment wmaze_world wmaze::cli wmaze::files
    nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
  wmaze_warnings(wmaze_report)
endif()
