// SimRobot: the Robot interface over the simulated world behaves like the world itself.
#include <gtest/gtest.h>

#include "run/sim_robot.hpp"
#include "run/run_options.hpp"

namespace wmaze::app {
namespace {

TEST(SimRobot, perceives_the_54_bins_of_the_world_and_moves_like_it) {
  const LoadedScenario s = load_named_scenario(std::string(WMAZE_SOURCE_DIR) + "/scenarios/sim.toml");
  SimRobot robot(s.scenario, 1);
  world::World reference(s.scenario, 1);
  EXPECT_EQ(robot.perception_size(), 54);
  robot.start_episode({-2.0, 4.0, -1.1});
  reference.place({-2.0, 4.0, -1.1});
  for (int a : {0, 2, 4, 1, 3, 2, 2}) {
    const auto out = robot.act(a);
    const auto ref = reference.step(a);
    EXPECT_EQ(out.goal, ref.goal);
    EXPECT_EQ(out.obstacle, ref.obstacle);
    EXPECT_DOUBLE_EQ(robot.pose().x_m, reference.pose().x_m);
    EXPECT_DOUBLE_EQ(robot.pose().heading_rad, reference.pose().heading_rad);
  }
  Eigen::VectorXf v;
  robot.perceive(v);
  ASSERT_EQ(v.size(), 54);
  std::vector<float> r(54);
  reference.perceive(r.data());
  for (int i = 0; i < 54; ++i) EXPECT_EQ(v[i], r[static_cast<std::size_t>(i)]);
  EXPECT_GT(v.sum(), 0.0f);
}

TEST(SimRobot, a_scenario_is_found_by_name_or_refused_naming_what_was_looked_for) {
  EXPECT_EQ(load_named_scenario("lab").scenario.name, "lab");
  try {
    (void)load_named_scenario("no-such-arena");
    FAIL() << "found a scenario that does not exist";
  } catch (const world::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-arena.toml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wmaze::app
