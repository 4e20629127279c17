// The map of which SOM node wins where, for the page (from the world's own perception on a grid, computed once
// per SOM).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "learn/som.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::view {

// The winning node of each grid cell: cells of `cell_m` over the bounding box, row-major from the low corner;
// the winner is the node that wins most often over eight headings at the cell's centre (-1 where the robot's
// body does not fit).
struct NodeMap {
  double x0_m = 0.0;
  double y0_m = 0.0;
  double cell_m = 0.0;
  int columns = 0;
  int rows = 0;
  std::vector<int> winner;
};
[[nodiscard]] NodeMap node_map(const world::Scenario& scenario, const learn::Som& som, double cell_m = 0.25);
[[nodiscard]] nlohmann::json to_json(const NodeMap& map);

}  // namespace wmaze::view
