// Differential-drive kinematics: exact constant-(v, w) arcs, stopped where the body would touch a wall.
#pragma once

#include "geometry.hpp"
#include "scenario.hpp"

namespace wmaze::world {

// The pose after driving at constant speed_mps and turn_rate_rps for t_s (closed form, no walls).
[[nodiscard]] Pose arc_end(const Pose& start, double speed_mps, double turn_rate_rps, double t_s);

// The cosine and sine of a heading, and the heading they belong to (the simulated world keeps them: a pose's
// perception and the move from it need the same two values, and a turn's end heading is the next pose's).
struct HeadingTrig {
  double heading_rad = 0.0;
  double cos_h = 1.0;
  double sin_h = 0.0;
  bool valid = false;
  // True when these are std::cos and std::sin of exactly this heading (bit for bit: -0 is not +0).
  [[nodiscard]] bool holds(double h) const noexcept;
  void set(double h) noexcept;  // computes them
};

// arc_end with `start_trig` holding start's heading; afterwards `end_trig` holds the end heading's values when the
// arc computed them (a turn that needed no wrapping), and is left as it was otherwise. Same numbers as arc_end.
[[nodiscard]] Pose arc_end(const Pose& start, const HeadingTrig& start_trig, double speed_mps, double turn_rate_rps,
                           double t_s, HeadingTrig& end_trig);

// Earliest time in [0, t_max_s] at which the robot's centre comes within radius_m of a wall line while
// driving the arc (forwards or, speed < 0, backwards); t_max_s itself when it never does. The start must be at
// least radius_m from every wall.
[[nodiscard]] double time_to_contact(const Scenario& scenario, const Pose& start, double speed_mps,
                                     double turn_rate_rps, double t_max_s, double radius_m);

// The shortest number of moves from start to strictly inside the platform when every move covers at most
// step_length_m: the floor no learner can beat (docs/experiments.md §7), ignoring headings and avoidance.
[[nodiscard]] int floor_moves(Vec2 start, Vec2 goal, double platform_radius_m, double step_length_m);
// The floor averaged over the scenario's starts (step length = fastest action x step time).
[[nodiscard]] double floor_mean_moves(const Scenario& scenario);
[[nodiscard]] double longest_move_m(const Scenario& scenario);

}  // namespace wmaze::world
