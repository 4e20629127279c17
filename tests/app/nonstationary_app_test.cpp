// Non-stationary runs in the app: SimRobot moves its platform, a small goal schedule runs end to end into a run
// folder with baselines and phases, and `plot` draws it with gnuplot.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "reproduce/nonstationary.hpp"
#include "report/plot.hpp"
#include "run/run_options.hpp"
#include "run/sim_robot.hpp"

namespace wmaze::app {
namespace {

TEST(SimRobotGoal, set_goal_moves_the_platform_the_robot_lands_on) {
  const LoadedScenario s = load_named_scenario(std::string(WMAZE_SOURCE_DIR) + "/scenarios/sim.toml");
  SimRobot robot(s.scenario, 1);
  robot.start_episode({0.0, 0.0, 0.0});
  EXPECT_FALSE(robot.act(2).goal);  // the scenario's platform is at (-1, -1.5)
  robot.set_goal(0.6, 0.0);
  robot.start_episode({0.0, 0.0, 0.0});
  EXPECT_TRUE(robot.act(2).goal);  // 0.3 m forward: inside 0.8 m of (0.6, 0)
  EXPECT_DOUBLE_EQ(robot.world().scenario().platform.centre.x, 0.6);
}

TEST(NonStationaryApp, a_two_phase_schedule_writes_phases_baselines_and_plots) {
  RunOptions o;
  o.no_cache = true;
  o.som_size = 4;
  o.som_epochs = 2;
  o.threads = 2;
  const LoadedScenario s = load_named_scenario(std::string(WMAZE_SOURCE_DIR) + "/scenarios/sim.toml");
  NsRunner runner(o, s);
  NsSpec spec;
  spec.slug = "tiny";
  spec.label = "tiny schedule";
  spec.trials = 3;
  spec.phases = {{-1.0, -1.5, 24}, {0.0, 2.5, 24}};
  spec.method.method = learn::Adaptation::forgetting;
  const NsResult r = runner.run(spec);
  ASSERT_EQ(r.phases.size(), 2U);
  EXPECT_EQ(r.phases[1].first_episode, 24);
  EXPECT_EQ(r.phases[1].last100.episodes, 3 * 24);
  EXPECT_EQ(r.phases[0].baseline->goal.x_m, -1.0);
  EXPECT_EQ(r.curve.size(), 48U);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("wmaze-ns-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                    std::to_string(std::hash<std::string>{}(std::filesystem::current_path().string())));
  std::filesystem::remove_all(dir);
  runner.write(dir, r);
  EXPECT_TRUE(std::filesystem::exists(dir / "tiny" / "episodes.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "tiny" / "paths.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "tiny" / "baseline-0" / "episodes.csv"));
  std::ifstream phases(dir / "tiny" / "phases.json");
  const auto j = nlohmann::json::parse(phases);
  EXPECT_EQ(j["phases"].size(), 2U);
  const auto files = plot_folder(dir);
  ASSERT_EQ(files.size(), 4U);  // learning curve and paths, PNG and SVG; baselines are not plotted on their own
  for (const auto& f : files) {
    EXPECT_GT(std::filesystem::file_size(f), 1000U) << f;
  }
  std::ifstream curves(dir / "tiny" / "curves.csv");
  std::string header;
  std::getline(curves, header);
  EXPECT_EQ(header, "episode,mean_ma4,ci95_low,ci95_high,baseline_ma4");
  EXPECT_THROW((void)plot_folder(dir / "tiny" / "baseline-0" / "nothing"), UsageError);
  std::filesystem::remove_all(dir);
}

TEST(NonStationaryApp, recovery_counts_full_windows_within_the_ratio) {
  const std::vector<double> curve = {50, 50, 50, 50, 20, 20, 20, 20, 20, 20};
  EXPECT_EQ(episodes_to_reach(curve, 0, 10, 20.0, 1.2, 2), 6);   // window {20, 20} first at index 5
  EXPECT_EQ(episodes_to_reach(curve, 4, 6, 20.0, 1.2, 2), 2);
  EXPECT_EQ(episodes_to_reach(curve, 0, 4, 20.0, 1.2, 2), -1);
  const auto ma = moving_average({4, 8, 0}, 2);
  EXPECT_DOUBLE_EQ(ma[0], 4.0);
  EXPECT_DOUBLE_EQ(ma[1], 6.0);
  EXPECT_DOUBLE_EQ(ma[2], 4.0);
}

}  // namespace
}  // namespace wmaze::app
