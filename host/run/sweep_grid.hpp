// wmaze sweep's grid: --grid NAME=V1,V2,... parsed against the run options' table, and every point of the grid
// as a cell of options, the last axis varying fastest.
#pragma once

#include <string>
#include <vector>

#include "run/run_options.hpp"

namespace wmaze::app {

struct Axis {
  std::string name;
  std::vector<std::string> values;
};

// One grid point: its options, its folder name ("lambda0.7-alpha0.01") and its value on each axis.
struct GridPoint {
  RunOptions options;
  std::string slug;
  std::vector<std::string> values;
};

// Each --grid spec as an axis, every value checked by the options' table. UsageError names the spec.
[[nodiscard]] std::vector<Axis> parse_grid(const std::vector<std::string>& specs);
// Every point of the grid over `base`, the last axis varying fastest.
[[nodiscard]] std::vector<GridPoint> expand_grid(const RunOptions& base, const std::vector<Axis>& axes);

}  // namespace wmaze::app
