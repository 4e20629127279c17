// Arcs against their closed form and a fine numerical integration; moves stopping at walls; the floor.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/kinematics.hpp"
#include "test_scenarios.hpp"

namespace wmaze::world {
namespace {

Pose integrate(Pose p, double v, double w, double t, int steps) {
  const double dt = t / steps;
  for (int i = 0; i < steps; ++i) {  // midpoint rule
    const double mid = p.heading_rad + 0.5 * w * dt;
    p.x_m += v * dt * std::cos(mid);
    p.y_m += v * dt * std::sin(mid);
    p.heading_rad += w * dt;
  }
  p.heading_rad = wrap_angle(p.heading_rad);
  return p;
}

TEST(Kinematics, every_action_ends_on_the_chord_of_its_arc) {
  const Scenario s = testing::shipped("sim");
  const Pose start{1.0, -2.0, 0.7};
  for (const Action& a : s.actions) {
    const Pose end = arc_end(start, a.speed_mps, a.turn_rate_rps, s.step_s);
    const double turn = a.turn_rate_rps * s.step_s;
    // Chord of a circular arc: length 2R sin(turn/2) along the mean heading (R = v/w); v t when straight.
    const double chord = turn == 0.0 ? a.speed_mps * s.step_s : 2.0 * a.speed_mps / a.turn_rate_rps * std::sin(turn / 2.0);
    EXPECT_NEAR(end.x_m, start.x_m + chord * std::cos(start.heading_rad + turn / 2.0), 1e-12) << a.name;
    EXPECT_NEAR(end.y_m, start.y_m + chord * std::sin(start.heading_rad + turn / 2.0), 1e-12) << a.name;
    EXPECT_NEAR(end.heading_rad, start.heading_rad + turn, 1e-12) << a.name;
    const Pose numeric = integrate(start, a.speed_mps, a.turn_rate_rps, s.step_s, 10000);
    EXPECT_NEAR(end.x_m, numeric.x_m, 1e-9) << a.name;
    EXPECT_NEAR(end.y_m, numeric.y_m, 1e-9) << a.name;
  }
}

TEST(Kinematics, forward_covers_exactly_thirty_centimetres_and_turns_cover_a_little_less) {
  const Scenario s = testing::shipped("sim");
  const Pose start{0.0, 0.0, 0.0};
  const Pose fwd = arc_end(start, 0.3, 0.0, 1.0);
  EXPECT_NEAR(fwd.x_m, 0.3, 1e-12);
  EXPECT_NEAR(fwd.y_m, 0.0, 1e-12);
  const Pose hard = arc_end(start, 0.3, 0.4, 1.0);
  EXPECT_LT(std::hypot(hard.x_m, hard.y_m), 0.3);
  EXPECT_GT(hard.y_m, 0.0);  // positive turn rate: to the left
}

TEST(Kinematics, driving_straight_at_a_wall_stops_with_the_body_touching_it) {
  const Scenario s = testing::shipped("sim");
  const Pose start{0.0, -5.0 + 0.4, -std::numbers::pi / 2.0};  // 0.4 m from the south wall, facing it
  const double t = time_to_contact(s, start, 0.3, 0.0, 1.0, s.robot_radius_m);
  EXPECT_NEAR(t, (0.4 - 0.25) / 0.3, 1e-12);
  const Pose end = arc_end(start, 0.3, 0.0, t);
  EXPECT_NEAR(s.clearance_m({end.x_m, end.y_m}), s.robot_radius_m, 1e-12);
}

TEST(Kinematics, a_curved_move_into_a_wall_stops_at_the_first_touch) {
  const Scenario s = testing::shipped("sim");
  const Pose start{4.0 - 0.45, 0.0, -0.5};  // near the east wall, heading right of it, turning left into it
  const double t = time_to_contact(s, start, 0.3, 0.4, 1.0, s.robot_radius_m);
  ASSERT_LT(t, 1.0);
  const Pose end = arc_end(start, 0.3, 0.4, t);
  EXPECT_NEAR(4.0 - end.x_m, s.robot_radius_m, 1e-9);
  for (double u = 0.0; u < t; u += t / 50.0) {  // never closer before
    EXPECT_GT(4.0 - arc_end(start, 0.3, 0.4, u).x_m, s.robot_radius_m - 1e-12);
  }
}

// Backing up meets walls too (the simulated Pioneer used to reverse through them: its bumpers never fired).
TEST(Kinematics, backing_into_a_wall_stops_with_the_body_touching_it) {
  const Scenario s = testing::shipped("sim");
  const Pose start{0.0, -5.0 + 0.4, std::numbers::pi / 2.0};  // 0.4 m from the south wall, its back to it
  const double t = time_to_contact(s, start, -0.3, 0.0, 1.0, s.robot_radius_m);
  EXPECT_NEAR(t, (0.4 - 0.25) / 0.3, 1e-12);
  const Pose end = arc_end(start, -0.3, 0.0, t);
  EXPECT_NEAR(s.clearance_m({end.x_m, end.y_m}), s.robot_radius_m, 1e-12);
  const Pose curved{4.0 - 0.45, 0.0, std::numbers::pi - 0.5};  // backing towards the east wall, turning
  const double tc = time_to_contact(s, curved, -0.3, 0.4, 1.0, s.robot_radius_m);
  ASSERT_LT(tc, 1.0);
  EXPECT_NEAR(4.0 - arc_end(curved, -0.3, 0.4, tc).x_m, s.robot_radius_m, 1e-9);
  EXPECT_EQ(time_to_contact(s, {0.0, -4.7, -std::numbers::pi / 2.0}, -0.3, 0.0, 1.0, s.robot_radius_m), 1.0);  // away
}

TEST(Kinematics, a_move_along_a_wall_or_away_from_it_is_not_cut_short) {
  const Scenario s = testing::shipped("sim");
  EXPECT_EQ(time_to_contact(s, {0.0, -4.7, 0.0}, 0.3, 0.0, 1.0, s.robot_radius_m), 1.0);
  EXPECT_EQ(time_to_contact(s, {0.0, -4.7, 1.0}, 0.3, -0.4, 1.0, s.robot_radius_m), 1.0);
  EXPECT_EQ(time_to_contact(s, {0.0, -4.7, -1.0}, 0.0, 0.4, 1.0, s.robot_radius_m), 1.0);  // turning in place
}

TEST(Kinematics, the_geometric_floor_is_16_18_11_6_moves_from_the_four_starts) {
  const Scenario s = testing::shipped("sim");
  ASSERT_EQ(s.starts.size(), 4U);
  const int expected[4] = {16, 18, 11, 6};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(floor_moves({s.starts[i].x_m, s.starts[i].y_m}, s.platform.centre, s.platform.radius_m, 0.3),
              expected[i]);
  }
  EXPECT_DOUBLE_EQ(floor_mean_moves(s), 12.75);
}

TEST(Kinematics, the_floor_needs_one_more_move_when_a_move_would_end_exactly_on_the_rim) {
  EXPECT_EQ(floor_moves({0.0, 0.0}, {1.5, 0.0}, 0.5, 0.5), 3);  // 2 moves end on the rim, not inside
  EXPECT_EQ(floor_moves({0.0, 0.0}, {0.1, 0.0}, 0.8, 0.3), 1);  // already inside: the platform counts after a move
}

}  // namespace
}  // namespace wmaze::world
