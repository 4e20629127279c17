// Differential-drive kinematics: exact constant-(v, w) arcs, stopped where the body would touch a wall.
#pragma once

#include "geometry.hpp"
#include "scenario.hpp"

namespace wmaze::world {

// The pose after driving at constant speed_mps and turn_rate_rps for t_s (closed form, no walls).
[[nodiscard]] Pose arc_end(const Pose& start, double speed_mps, double turn_rate_rps, double t_s);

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
