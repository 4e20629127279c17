# wmaze_config: the one validating TOML reader (toml_reader.hpp) of the scenario, vision and pool loaders.
add_library(wmaze_config INTERFACE)
add_library(wmaze::config ALIAS wmaze_config)
target_include_directories(wmaze_config INTERFACE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(wmaze_config INTERFACE PkgConfig::tomlplusplus)
