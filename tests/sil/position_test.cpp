// Positions through wmaze-sim: SIM_RESET's odometry (ARCOS.md §3) and the §3.3 wall-and-corner position fix.
#include <gtest/gtest.h>

#include <asio/io_context.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "robot/arcos_client.hpp"
#include "sim_process.hpp"

namespace wmaze {
namespace {


// A SIP position field (15 bits, ARCOS.md §4.1) as a signed value near 0.
int signed15(std::int64_t v) { return static_cast<int>((v & 0x7FFF) >= 0x4000 ? (v & 0x7FFF) - 0x8000 : (v & 0x7FFF)); }

std::unique_ptr<app::SimProcess> start_sim(std::vector<std::string> args = {"--speed", "max"}) {
  return std::make_unique<app::SimProcess>(WMAZE_SIM_PROGRAM, args);
}

// --- SIM_RESET (ARCOS.md §3: back to the start pose, odometry reset to 0,0,0) ---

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
  ASSERT_TRUE(c.wait_sips(10));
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

}  // namespace
}  // namespace wmaze
