// The arena as JSON.
#include "scene.hpp"

#include "sim/world/avoidance.hpp"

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

}  // namespace wmaze::view
