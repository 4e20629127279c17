// robot behaviours on sonar readings: the front-eight-sonar avoidance rule (§3.2.2.3) as pure functions.
#pragma once

#include <array>

namespace wmaze::robot {

// P3-DX sonar ring (docs/arcos.md §5.2) in the robot frame: +x forward, +y left; metres and radians.
struct SonarMount {
  double x_m;
  double y_m;
  double heading_rad;
};
extern const std::array<SonarMount, 16> kP3dxSonarMounts;
inline constexpr int kFrontSonarCount = 8;  // #0..#7, left (+90 deg) to right (-90 deg)

using FrontRanges = std::array<double, kFrontSonarCount>;

// Index of the shortest front reading.
[[nodiscard]] int nearest_front_sonar(const FrontRanges& ranges_m);
// How far (radians, signed) the heading points away from the wall the two nearest adjacent front sonars see
// (the line through their echo points); +pi/2 when nothing is in range (< max_range_m).
[[nodiscard]] double wall_away_rad(const FrontRanges& ranges_m, double max_range_m);
// Which way to turn to get away: -1 (clockwise) when the nearest echo is on the left half, +1 otherwise.
[[nodiscard]] int avoidance_turn_sign(const FrontRanges& ranges_m);

struct AvoidanceRule {
  double trigger_m = 0.8;        // any front reading at or below this starts the behaviour
  double away_rad = 0.5235987755982988;  // 30 deg beyond parallel
  double max_range_m = 5.0;
  double turn_rate_rps = 0.4;    // rotation in place while avoiding
};
// Whether the behaviour must run on these readings (a wall near, and not already pointing away from it).
[[nodiscard]] bool avoidance_needed(const FrontRanges& ranges_m, const AvoidanceRule& rule);

}  // namespace wmaze::robot
