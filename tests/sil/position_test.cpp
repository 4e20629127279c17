// Positions through wmaze-sim: SIM_RESET's odometry (docs/arcos.md §3) and the §3.3 wall-and-corner position fix.
#include <gtest/gtest.h>

#include <asio/io_context.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "run/device_run.hpp"
#include "robot/arcos_client.hpp"
#include "robot/behaviours.hpp"
#include "robot/position_fix.hpp"
#include "run/run_options.hpp"
#include "run/sim_process.hpp"

namespace wmaze {
namespace {


constexpr double kDeg = std::numbers::pi / 180.0;

// A SIP position field (15 bits, docs/arcos.md §4.1) as a signed value near 0.
int signed15(std::int64_t v) { return static_cast<int>((v & 0x7FFF) >= 0x4000 ? (v & 0x7FFF) - 0x8000 : (v & 0x7FFF)); }

std::unique_ptr<app::SimProcess> start_sim(std::vector<std::string> args = {"--speed", "max"}) {
  return std::make_unique<app::SimProcess>(WMAZE_SIM_PROGRAM, args);
}

// --- the corner geometry on synthetic readings (the sonar model: a disc within 15 deg of a wall's normal reads
// its own perpendicular distance) ---

// What disc d at robot pose `at` reads off the wall n . X = c (n towards the wall, arena frame).
double perpendicular_range(const experiment::Pose& at, int d, double nx, double ny, double c) {
  const robot::SonarMount& m = robot::kP3dxSonarMounts[static_cast<std::size_t>(d)];
  const double ch = std::cos(at.heading_rad), sh = std::sin(at.heading_rad);
  const double px = at.x_m + ch * m.x_m - sh * m.y_m, py = at.y_m + sh * m.x_m + ch * m.y_m;
  return c - (nx * px + ny * py);
}

TEST(CornerGeometry, readings_in_either_corner_approach_give_back_the_pose) {
  const robot::ArenaBox box{0.0, 0.0, 6.06, 5.26};  // the lab arena
  const double h = 135.0 * kDeg;
  // Wall on the left: following x = 0 towards +y; the wall ahead is y = 5.26.
  {
    const experiment::Pose truth{0.62, 4.71, (90.0 + 3.0) * kDeg};
    std::array<double, robot::kSonarDiscs> r{};
    r.fill(std::numeric_limits<double>::infinity());
    for (int d : {0, 15}) r[static_cast<std::size_t>(d)] = perpendicular_range(truth, d, -1.0, 0.0, 0.0);
    for (int d : {3, 4}) r[static_cast<std::size_t>(d)] = perpendicular_range(truth, d, 0.0, 1.0, 5.26);
    const auto w = robot::side_wall(r, robot::WallSide::kLeft);
    ASSERT_TRUE(w.has_value());
    EXPECT_NEAR(w->heading_rad, 3.0 * kDeg, 1e-9);
    EXPECT_NEAR(w->distance_m, 0.62, 1e-9);
    const auto ahead = robot::front_wall_m(r, w->heading_rad);
    ASSERT_TRUE(ahead.has_value());
    EXPECT_NEAR(*ahead, 5.26 - 4.71, 1e-9);
    const auto g = robot::corner_geometry(box, h, robot::WallSide::kLeft);
    const experiment::Pose p = robot::pose_in_corner(g, w->distance_m, *ahead, w->heading_rad);
    EXPECT_NEAR(p.x_m, truth.x_m, 1e-9);
    EXPECT_NEAR(p.y_m, truth.y_m, 1e-9);
    EXPECT_NEAR(p.heading_rad, truth.heading_rad, 1e-9);
  }
  // Wall on the right: following y = 5.26 towards -x; the wall ahead is x = 0.
  {
    const experiment::Pose truth{0.55, 4.66, (180.0 - 4.0) * kDeg};
    std::array<double, robot::kSonarDiscs> r{};
    r.fill(std::numeric_limits<double>::infinity());
    for (int d : {7, 8}) r[static_cast<std::size_t>(d)] = perpendicular_range(truth, d, 0.0, 1.0, 5.26);
    for (int d : {3, 4}) r[static_cast<std::size_t>(d)] = perpendicular_range(truth, d, -1.0, 0.0, 0.0);
    const auto w = robot::side_wall(r, robot::WallSide::kRight);
    ASSERT_TRUE(w.has_value());
    EXPECT_NEAR(w->heading_rad, -4.0 * kDeg, 1e-9);
    const auto ahead = robot::front_wall_m(r, w->heading_rad);
    ASSERT_TRUE(ahead.has_value());
    const auto g = robot::corner_geometry(box, h, robot::WallSide::kRight);
    const experiment::Pose p = robot::pose_in_corner(g, w->distance_m, *ahead, w->heading_rad);
    EXPECT_NEAR(p.x_m, truth.x_m, 1e-9);
    EXPECT_NEAR(p.y_m, truth.y_m, 1e-9);
    EXPECT_NEAR(std::remainder(p.heading_rad - truth.heading_rad, 2.0 * std::numbers::pi), 0.0, 1e-9);
  }
  // A missing reading is no fix.
  std::array<double, robot::kSonarDiscs> none{};
  none.fill(std::numeric_limits<double>::infinity());
  EXPECT_FALSE(robot::side_wall(none, robot::WallSide::kLeft).has_value());
  EXPECT_FALSE(robot::front_wall_m(none, 0.0).has_value());
}

TEST(CornerGeometry, the_wall_line_fit_recovers_a_wall_from_readings_along_it) {
  // The wall y = 5 (normal +y, 90 deg), disc positions along a path 0.5-0.7 m from it, 2 deg off parallel.
  std::vector<robot::WallSample> samples;
  for (int k = 0; k < 20; ++k) {
    const double x = -3.0 + 0.2 * k, y = 4.4 + 0.2 * k * std::tan(2.0 * kDeg);
    samples.push_back({x, y, 5.0 - y});
  }
  const auto line = robot::fit_wall_line(samples, 80.0 * kDeg);  // started 10 deg off
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(line->normal_rad, 90.0 * kDeg, 1e-6);
  EXPECT_NEAR(line->offset_m, 5.0, 1e-6);
  EXPECT_NEAR(line->spread_m, 3.8, 1e-3);
  EXPECT_LT(line->rms_m, 1e-6);
  EXPECT_FALSE(robot::fit_wall_line({samples[0], samples[1]}, 0.0).has_value());
}

// --- SIM_RESET (docs/arcos.md §3: back to the start pose, odometry reset to 0,0,0) ---

TEST(SimConformance, sim_reset_puts_the_body_at_the_start_and_the_next_sip_shows_odometry_0_0_0) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io);
  c.connect(sim->pioneer());
  const auto start = c.sim_stat();
  ASSERT_TRUE(start.has_value());
  // Drive an arc away from the start: the SIPs' odometry leaves 0, 0, 0.
  c.vel(0.3);
  c.rvel(0.3);
  ASSERT_TRUE(c.wait_sips(20));
  c.vel(0.0);
  c.rvel(0.0);
  // At rest (on a loaded machine a command may land a SIP late), so nothing moves after the reset.
  for (int i = 0; i < 50 && (c.state().moving || c.state().left_mps != 0.0 || c.state().right_mps != 0.0); ++i)
    ASSERT_TRUE(c.wait_sips(1));
  ASSERT_TRUE(c.wait_sips(2));
  const protocol::StandardSip moved = c.last_sip();
  ASSERT_GT(std::hypot(signed15(moved.x_pos), signed15(moved.y_pos)), 300.0);
  ASSERT_GT(std::abs(static_cast<int>(moved.th_pos)), 50);
  const auto away = c.sim_stat();
  ASSERT_TRUE(away.has_value());
  ASSERT_GT(std::hypot(static_cast<double>(away->true_x - start->true_x), static_cast<double>(away->true_y - start->true_y)), 300.0);

  ASSERT_TRUE(c.sim_reset());
  ASSERT_TRUE(c.wait_sips(2));
  const protocol::StandardSip after = c.last_sip();
  EXPECT_EQ(after.x_pos, 0);
  EXPECT_EQ(after.y_pos, 0);
  EXPECT_EQ(after.th_pos, 0);
  const auto back = c.sim_stat();
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->true_x, start->true_x);
  EXPECT_EQ(back->true_y, start->true_y);
  EXPECT_EQ(back->true_th, start->true_th);
  // The odometry goes on from 0, 0, 0: a straight run forward shows up as +x only.
  c.vel(0.2);
  ASSERT_TRUE(c.wait_sips(10));
  c.vel(0.0);
  ASSERT_TRUE(c.wait_sips(8));
  EXPECT_GT(signed15(c.last_sip().x_pos), 100);
  EXPECT_NEAR(signed15(c.last_sip().y_pos), 0, 2);
  EXPECT_NEAR(static_cast<double>(c.last_sip().th_pos), 0.0, 1.0);
}

// --- the §3.3 position fix on sonar and odometry (no simulator commands in the behaviour) ---

struct Placed {
  double x_m, y_m, heading_deg;
};

// The sim scenario's arena (sim.toml): x in [-4, 4], y in [-5, 5].
constexpr robot::ArenaBox kSimArena{-4.0, -5.0, 4.0, 5.0};

robot::ArcosOptions device_like_options() {
  robot::ArcosOptions o;
  o.trans_accel_mm_s2 = 2000;  // what `wmaze run` sets
  o.rot_accel_deg_s2 = 300;
  return o;
}

double angle_deg(double a_rad) { return std::remainder(a_rad, 2.0 * std::numbers::pi) / kDeg; }

// Places the body with SIM_SET_POSE (the test's doing, not the behaviour's), gives the estimate an error of the
// size an episode's odometry leaves (§3.3: within 10-15 deg), runs the fix, and returns the estimate's error
// against SIM_STAT's true pose: metres and degrees.
struct FixError {
  double position_m;
  double heading_deg;
  robot::WallFixResult result;
};
FixError fix_from(robot::ArcosClient& c, const Placed& at, double estimate_dx_m, double estimate_dth_deg,
                  const std::optional<experiment::Pose>& next_start = std::nullopt) {
  c.sim_set_pose(at.x_m, at.y_m, at.heading_deg * kDeg);
  EXPECT_TRUE(c.wait_sips(8));
  robot::PoseEstimate estimate;
  estimate.reset({at.x_m + estimate_dx_m, at.y_m - estimate_dx_m, (at.heading_deg + estimate_dth_deg) * kDeg}, c.state());
  robot::WallPositionFix fix(c, [&c](int n) { ASSERT_TRUE(c.wait_sips(n)); }, kSimArena);
  FixError e{};
  e.result = next_start ? fix.run(estimate, *next_start) : fix.fix(estimate);
  const auto truth = c.sim_stat();
  EXPECT_TRUE(truth.has_value());
  if (!truth) return e;
  const experiment::Pose est = estimate.pose(c.state());
  e.position_m = std::hypot(est.x_m - static_cast<double>(truth->true_x) / 1000.0, est.y_m - static_cast<double>(truth->true_y) / 1000.0);
  e.heading_deg = std::abs(angle_deg(est.heading_rad - static_cast<double>(truth->true_th) * kDeg));
  return e;
}

TEST(SimPositionFix, from_several_poses_the_corner_fix_leaves_the_estimate_within_5_cm_and_2_deg_of_the_truth) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io, device_like_options());
  c.connect(sim->pioneer());
  // Starts across the arena, headings all round; the estimate off by 0.3 m and by up to 12 deg each way.
  const Placed poses[] = {{0.0, 0.0, 0.0}, {3.0, -4.0, 120.0}, {-3.0, -4.0, -90.0}, {2.5, 4.0, 200.0}, {-3.2, 3.0, 45.0}};
  const double heading_errors_deg[] = {12.0, -12.0, 8.0, -5.0, 10.0};
  int left = 0, right = 0;
  for (std::size_t i = 0; i < std::size(poses); ++i) {
    const FixError e = fix_from(c, poses[i], 0.3, heading_errors_deg[i]);
    std::printf("  from (%.1f, %.1f, %.0f deg): wall on the %s, error %.3f m, %.2f deg after %.1f s robot time\n",
                poses[i].x_m, poses[i].y_m, poses[i].heading_deg, e.result.side == robot::WallSide::kLeft ? "left" : "right",
                e.position_m, e.heading_deg, e.result.fix_robot_s);
    EXPECT_LT(e.position_m, 0.05) << "pose " << i;
    EXPECT_LT(e.heading_deg, 2.0) << "pose " << i;
    // Before the fix the estimate was as wrong as it was made.
    EXPECT_GT(std::hypot(e.result.before.x_m - e.result.fixed.x_m, e.result.before.y_m - e.result.fixed.y_m), 0.2);
    // It ends in the 135 deg corner (-4, 5), a little over half a metre from both walls.
    EXPECT_NEAR(e.result.fixed.x_m, -4.0 + 0.6, 0.15);
    EXPECT_NEAR(e.result.fixed.y_m, 5.0 - 0.6, 0.15);
    (e.result.side == robot::WallSide::kLeft ? left : right) += 1;
  }
  EXPECT_GT(left, 0);  // both ways into the corner were taken
  EXPECT_GT(right, 0);
}

// Without noise the fix is within a millimetre, but a short follow leaves the heading to the two side discs,
// whose 1 mm range resolution over 0.226 m is +-0.25 deg: up to 4-6 cm at the end of a 9.5 m drive.
TEST(SimPositionFix, after_the_fix_the_robot_drives_to_the_next_start_within_8_cm_and_2_deg) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io, device_like_options());
  c.connect(sim->pioneer());
  const experiment::Pose start{2.0, -3.0, 135.0 * kDeg};
  const FixError e = fix_from(c, {1.0, 1.0, -30.0}, -0.25, -10.0, start);
  const auto truth = c.sim_stat();
  ASSERT_TRUE(truth.has_value());
  const double dx = static_cast<double>(truth->true_x) / 1000.0 - start.x_m, dy = static_cast<double>(truth->true_y) / 1000.0 - start.y_m;
  std::printf("  at the start: %.3f m and %.1f deg from it; estimate error %.3f m, %.2f deg; %.1f s robot time (fix %.1f s)\n",
              std::hypot(dx, dy), std::abs(angle_deg(static_cast<double>(truth->true_th) * kDeg - start.heading_rad)),
              e.position_m, e.heading_deg, e.result.robot_s, e.result.fix_robot_s);
  EXPECT_LT(std::hypot(dx, dy), 0.08);
  EXPECT_LT(std::abs(angle_deg(static_cast<double>(truth->true_th) * kDeg - start.heading_rad)), 2.0);
  EXPECT_LT(e.position_m, 0.08);
  EXPECT_LT(e.heading_deg, 2.0);
}

// Measured 1-8.4 cm and 0.2-0.8 deg over 8 runs of the three (the error grows with the drive to the start).
TEST(SimPositionFix, with_encoder_slip_and_sonar_noise_the_fix_and_drive_stay_within_15_cm_and_3_deg) {
  auto sim = start_sim({"--speed", "max", "--slip", "0.02", "--sonar-noise", "0.01", "--seed", "7"});
  asio::io_context io;
  robot::ArcosClient c(io, device_like_options());
  c.connect(sim->pioneer());
  const Placed poses[] = {{0.5, -2.0, 60.0}, {-2.0, -4.0, 170.0}, {3.0, 3.0, -120.0}};
  for (const Placed& at : poses) {
    const FixError e = fix_from(c, at, 0.3, 10.0, experiment::Pose{0.0, -2.0, 90.0 * kDeg});
    std::printf("  noisy, from (%.1f, %.1f, %.0f deg): error %.3f m, %.2f deg; wall fitted to %d readings over %.2f m; "
                "%.1f s robot time (fix %.1f s)\n", at.x_m, at.y_m, at.heading_deg, e.position_m, e.heading_deg,
                e.result.wall_samples, e.result.wall_baseline_m, e.result.robot_s, e.result.fix_robot_s);
    EXPECT_LT(e.position_m, 0.15);
    EXPECT_LT(e.heading_deg, 3.0);
  }
}

TEST(SimPositionFix, a_short_training_run_with_the_wall_fix_completes) {
  auto sim = start_sim();
  app::RunOptions o;
  o.training = 6;
  o.evaluation = 2;
  o.cache_dir = WMAZE_TEST_CACHE_DIR;
  o.threads = 1;
  const app::Prepared p = app::prepare(o, app::load_named_scenario(o.scenario));
  app::DeviceOptions d;
  d.pioneer = sim->pioneer();
  d.ir = sim->ir();
  d.camera = sim->camera();
  d.position_fix = "wall";
  const app::DeviceRunResult r = app::run_on_devices(o, p, d);
  ASSERT_TRUE(r.run.evaluation.has_value());
  const std::size_t episodes = static_cast<std::size_t>(o.evaluation * 2 + o.training);
  EXPECT_EQ(r.run.result.episodes.size(), episodes);
  EXPECT_EQ(r.fixes, episodes);  // one fix before every episode
  EXPECT_GT(r.steps, 20u);
  std::printf("  %zu episodes, %llu steps, %llu fixes averaging %.1f s robot time; %.0f s robot time in %.1f s wall\n",
              episodes, static_cast<unsigned long long>(r.steps), static_cast<unsigned long long>(r.fixes),
              r.fix_robot_s / static_cast<double>(r.fixes), r.robot_s, r.wall_s);
}

}  // namespace
}  // namespace wmaze
