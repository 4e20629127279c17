// Exact arcs for constant speeds, first contact of an arc with a wall, and the geometric floor.
#include "kinematics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace wmaze::world {

namespace {
constexpr double kStraight_rps = 1e-12;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double mod_two_pi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}
}  // namespace

Pose arc_end(const Pose& start, double speed_mps, double turn_rate_rps, double t_s) {
  const double th1 = start.heading_rad + turn_rate_rps * t_s;
  if (std::abs(turn_rate_rps) < kStraight_rps) {
    return {start.x_m + speed_mps * t_s * std::cos(start.heading_rad),
            start.y_m + speed_mps * t_s * std::sin(start.heading_rad), wrap_angle(th1)};
  }
  const double r = speed_mps / turn_rate_rps;  // signed turning radius
  return {start.x_m + r * (std::sin(th1) - std::sin(start.heading_rad)),
          start.y_m - r * (std::cos(th1) - std::cos(start.heading_rad)), wrap_angle(th1)};
}

double time_to_contact(const Scenario& scenario, const Pose& start, double speed_mps, double turn_rate_rps,
                       double t_max_s, double radius_m) {
  if (speed_mps < 0.0) {
    // Backwards the centre drives the same arc as a robot facing the other way driving forwards.
    Pose reversed = start;
    reversed.heading_rad += std::numbers::pi;
    return time_to_contact(scenario, reversed, -speed_mps, turn_rate_rps, t_max_s, radius_m);
  }
  if (speed_mps == 0.0) return t_max_s;  // turning in place never moves the centre
  double best = t_max_s;
  const Vec2 p0{start.x_m, start.y_m};
  for (const Wall& w : scenario.walls) {
    // h(t): clearance beyond the body radius; dh/dt = v cos(phi(t) - alpha), alpha = direction of the inward normal.
    const double h0 = dot(w.inward_normal, p0) - w.offset_m - radius_m;
    if (h0 > speed_mps * t_max_s) continue;  // out of reach within the step (the usual case)
    const double alpha = std::atan2(w.inward_normal.y, w.inward_normal.x);
    const double approach = std::cos(start.heading_rad - alpha);  // < 0: heading towards the wall
    if (h0 <= 1e-12 && approach < 0.0) return 0.0;
    double t = std::numeric_limits<double>::infinity();
    if (std::abs(turn_rate_rps) < kStraight_rps) {
      if (approach < 0.0) t = h0 / (-speed_mps * approach);
    } else {
      // h(t) = h0 + (v/w)(sin(phi - alpha) - sin(theta0 - alpha)); it falls through 0 where
      // sin(phi - alpha) = K with cos(phi - alpha) < 0, i.e. phi - alpha = pi - asin(K).
      const double k = std::sin(start.heading_rad - alpha) - turn_rate_rps * h0 / speed_mps;
      if (std::abs(k) <= 1.0) {
        const double phi = alpha + std::numbers::pi - std::asin(k);
        const double swept = turn_rate_rps > 0.0 ? mod_two_pi(phi - start.heading_rad)
                                                 : mod_two_pi(start.heading_rad - phi);
        t = swept / std::abs(turn_rate_rps);
      }
    }
    best = std::min(best, std::max(t, 0.0));
  }
  return best;
}

int floor_moves(Vec2 start, Vec2 goal, double platform_radius_m, double step_length_m) {
  assert(step_length_m > 0.0);
  const double gap = norm(goal - start) - platform_radius_m;  // must be covered, then a little more (strictly inside)
  if (gap < 0.0) return 1;  // the platform only counts after a move
  return static_cast<int>(std::floor(gap / step_length_m)) + 1;
}

double longest_move_m(const Scenario& scenario) {
  double v = 0.0;
  for (const Action& a : scenario.actions) v = std::max(v, a.speed_mps);
  return v * scenario.step_s;
}

double floor_mean_moves(const Scenario& scenario) {
  const double step = longest_move_m(scenario);
  if (step <= 0.0 || scenario.starts.empty()) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (const Pose& s : scenario.starts) {
    sum += floor_moves({s.x_m, s.y_m}, scenario.platform.centre, scenario.platform.radius_m, step);
  }
  return sum / static_cast<double>(scenario.starts.size());
}

}  // namespace wmaze::world
