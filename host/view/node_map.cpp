// The map of winning SOM nodes.
#include "node_map.hpp"

#include <cmath>
#include <map>
#include <numbers>

#include "sim/world/avoidance.hpp"
#include "sim/world/world.hpp"

namespace wmaze::view {

NodeMap node_map(const world::Scenario& scenario, const learn::Som& som, double cell_m) {
  NodeMap m;
  const world::Vec2 lo = scenario.min_corner();
  const world::Vec2 hi = scenario.max_corner();
  m.x0_m = lo.x;
  m.y0_m = lo.y;
  m.cell_m = cell_m;
  m.columns = std::max(1, static_cast<int>(std::ceil((hi.x - lo.x) / cell_m)));
  m.rows = std::max(1, static_cast<int>(std::ceil((hi.y - lo.y) / cell_m)));
  m.winner.assign(static_cast<std::size_t>(m.columns) * static_cast<std::size_t>(m.rows), -1);
  world::Scenario quiet = scenario;
  quiet.height_noise_px = 0.0;  // the map is of the world, not of one draw of its noise
  world::World w(quiet, 0);
  if (w.perception_size() != som.dim()) return m;
  std::vector<float> x(static_cast<std::size_t>(w.perception_size()));
  constexpr int kHeadings = 8;
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.columns; ++c) {
      const world::Vec2 centre{lo.x + (c + 0.5) * cell_m, lo.y + (r + 0.5) * cell_m};
      if (scenario.clearance_m(centre) < scenario.robot_radius_m) continue;
      std::map<int, int> votes;
      int hint = -1;
      for (int h = 0; h < kHeadings; ++h) {
        w.place({centre.x, centre.y, 2.0 * std::numbers::pi * h / kHeadings});
        w.perceive(x.data());
        hint = som.bmu(x.data(), hint);
        ++votes[hint];
      }
      int best = -1;
      int best_votes = 0;
      for (const auto& [node, n] : votes) {
        if (n > best_votes) {
          best = node;
          best_votes = n;
        }
      }
      m.winner[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.columns) + static_cast<std::size_t>(c)] = best;
    }
  }
  return m;
}

nlohmann::json to_json(const NodeMap& m) {
  return {{"x0_m", m.x0_m}, {"y0_m", m.y0_m}, {"cell_m", m.cell_m}, {"columns", m.columns}, {"rows", m.rows},
          {"winner", m.winner}};
}

}  // namespace wmaze::view
