// Obstacle avoidance: the simulator's wall rule (§3.1) and the lab's front-eight-sonar rule (§3.2.2.3).
#pragma once

#include <array>

#include "geometry.hpp"
#include "scenario.hpp"

namespace wmaze::world {

// Sim rule, docs/experiments.md §3: for every wall nearer than trigger_m
// (perpendicular distance of the centre), unless the heading already points at least away_rad away
// from it, rotate in place to away_rad beyond parallel, turning the shorter way; in a corner, to a
// heading that leaves every near wall. Returns true when it rotated (the step counts as an obstacle).
bool avoid_walls(const Scenario& scenario, Pose& pose);

// P3-DX sonar ring (docs/arcos.md §5.2): position in the robot frame (+x forward, +y left) and heading.
struct SonarMount {
  double x_m;
  double y_m;
  double heading_rad;
};
inline constexpr int kSonarCount = 16;
extern const std::array<SonarMount, kSonarCount> kP3dxSonars;
inline constexpr int kFrontSonars = 8;  // #0..#7, left (+90 deg) to right (-90 deg)

// Range along each sonar's axis to the nearest wall, capped at max_range_m (an ideal, noise-free ray).
[[nodiscard]] std::array<double, kSonarCount> read_sonars(const Scenario& scenario, const Pose& pose,
                                                          double max_range_m);

// How many degrees the heading points away from the wall the sonars see, estimated from the two
// adjacent front sonars with the shortest readings (the line through their echo points).
[[nodiscard]] double sonar_wall_away_rad(const Scenario& scenario, const Pose& pose, double max_range_m);

// Lab rule: if any front sonar reads <= trigger_m, rotate in place, away from the side of the
// shortest reading, in turn_increment_rad steps until the sonars say the heading points at least
// away_rad away from the wall (a full turn at most). Returns true when it rotated: a robot already
// pointing away, as on the sim rule, is left alone and the step is no obstacle.
bool avoid_sonar(const Scenario& scenario, Pose& pose);

// Whichever rule the scenario names.
bool avoid(const Scenario& scenario, Pose& pose);

}  // namespace wmaze::world
