// The arena as JSON, and the map of winning SOM nodes.
#include "scene.hpp"

#include <cmath>
#include <map>
#include <numbers>

#include "sim/world/avoidance.hpp"
#include "sim/world/world.hpp"

namespace wmaze::view {

nlohmann::json scene_json(const world::Scenario& s) {
  nlohmann::json walls = nlohmann::json::array();
  for (const world::Wall& w : s.walls) walls.push_back({{"name", w.name}, {"from", {w.from.x, w.from.y}}, {"to", {w.to.x, w.to.y}}});
  nlohmann::json panels = nlohmann::json::array();
  for (const world::Panel& p : s.panels) {
    panels.push_back({{"colour", std::string(world::colour_name(p.colour))},
                      {"a", {p.end_a.x, p.end_a.y}},
                      {"b", {p.end_b.x, p.end_b.y}},
                      {"bottom_m", p.bottom_m},
                      {"top_m", p.top_m}});
  }
  nlohmann::json starts = nlohmann::json::array();
  for (const world::Pose& p : s.starts) starts.push_back({p.x_m, p.y_m, p.heading_rad});
  nlohmann::json cameras = nlohmann::json::array();
  for (const world::Camera& c : s.cameras) cameras.push_back({{"heading_rad", c.heading_rad}, {"fov_rad", c.fov_rad}});
  // The P3-DX sonar ring in the robot's frame, for the rays of runs over serial links.
  nlohmann::json sonars = nlohmann::json::array();
  for (const world::SonarMount& m : world::kP3dxSonars) sonars.push_back({m.x_m, m.y_m, m.heading_rad});
  const world::Vec2 lo = s.min_corner();
  const world::Vec2 hi = s.max_corner();
  const auto bins = s.bins_per_colour();
  nlohmann::json colours = nlohmann::json::array();
  for (int c = 0; c < world::kColourCount; ++c) {
    for (int i = 0; i < bins[static_cast<std::size_t>(c)]; ++i) {
      colours.push_back(std::string(world::colour_name(static_cast<world::Colour>(c))));
    }
  }
  return {{"name", s.name},
          {"bounds", {lo.x, lo.y, hi.x, hi.y}},
          {"walls", walls},
          {"panels", panels},
          {"platform", {{"centre", {s.platform.centre.x, s.platform.centre.y}}, {"radius_m", s.platform.radius_m}}},
          {"starts", starts},
          {"robot_radius_m", s.robot_radius_m},
          {"sonars", sonars},
          {"cameras", cameras},
          {"bins_per_camera", s.bins_per_camera()},
          {"bin_colours", colours},
          {"actions", [&] {
             nlohmann::json a = nlohmann::json::array();
             for (const world::Action& x : s.actions) a.push_back(x.name);
             return a;
           }()},
          {"max_moves", s.max_moves}};
}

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
