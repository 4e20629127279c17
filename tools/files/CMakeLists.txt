# wmaze_files: the readers of the files the programs load, shared so that each exists once: the validating TOML
# reader (toml_reader.hpp; scenarios, vision configs, the pool task) and the CSV reader (csv.hpp; plots, replays,
# the golden data in tests), and the lookup of shipped files (lookup.hpp).
add_library(wmaze_files STATIC csv.cpp lookup.cpp)
add_library(wmaze::files ALIAS wmaze_files)
target_include_directories(wmaze_files PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(wmaze_files PUBLIC PkgConfig::tomlplusplus)
wmaze_warnings(wmaze_files)
target_compile_definitions(wmaze_files PRIVATE WMAZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
