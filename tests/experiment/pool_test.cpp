// Foster, Morris & Dayan's pool task: deterministic whatever the threads, the platform schedule of each task, and
// the scenario file's errors.
#include "experiment/pool.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace wmaze::experiment {
namespace {

PoolConfig small(PoolTask task) {
  PoolConfig c;
  c.scenario.starts = {{0.0, 0.95}, {0.95, 0.0}, {0.0, -0.95}, {-0.95, 0.0}};
  c.scenario.platforms = {{0.3, 0.0}, {0.0, 0.3}, {-0.3, 0.0}, {0.0, -0.3}, {0.5, 0.5}};
  c.scenario.field.circular = true;
  c.scenario.reference_days = 4;
  c.scenario.reference_move_day = 3;
  c.scenario.reference_platform = 1;
  c.scenario.reference_moved_platform = 4;
  c.scenario.dmp_days = 4;
  c.task = task;
  c.rats = 5;
  c.model.coordinates = true;
  return c;
}

TEST(Pool, one_seed_gives_the_same_latencies_with_one_and_two_threads_and_another_seed_does_not) {
  PoolConfig c = small(PoolTask::dmp);
  c.threads = 1;
  const PoolResult one = run_pool(c);
  c.threads = 2;
  const PoolResult two = run_pool(c);
  EXPECT_EQ(one.latency_s, two.latency_s);
  EXPECT_EQ(one.platform, two.platform);
  EXPECT_EQ(one.steps, two.steps);
  c.seed = 2009;
  EXPECT_NE(run_pool(c).latency_s, one.latency_s);
}

TEST(Pool, latencies_are_whole_steps_up_to_the_time_out) {
  const PoolConfig c = small(PoolTask::reference);
  const PoolResult r = run_pool(c);
  ASSERT_EQ(r.latency_s.size(), 5u * 4u * 4u);
  std::int64_t steps = 0;
  for (double l : r.latency_s) {
    EXPECT_GT(l, 0.0);
    EXPECT_LE(l, c.scenario.timeout_s);
    const double k = l / c.scenario.step_s;
    EXPECT_NEAR(k, std::round(k), 1e-6);
    steps += std::lround(k);
  }
  EXPECT_EQ(steps, r.steps);  // every simulated step is in a latency
}

TEST(Pool, the_reference_platform_stays_then_moves_and_the_dmp_platform_changes_every_day) {
  const PoolResult ref = run_pool(small(PoolTask::reference));
  const PoolResult dmp = run_pool(small(PoolTask::dmp));
  for (int rat = 0; rat < 5; ++rat) {
    EXPECT_EQ(ref.platform[static_cast<std::size_t>(rat * 4 + 0)], 1);
    EXPECT_EQ(ref.platform[static_cast<std::size_t>(rat * 4 + 1)], 1);
    EXPECT_EQ(ref.platform[static_cast<std::size_t>(rat * 4 + 2)], 4);  // day 3 on: moved
    EXPECT_EQ(ref.platform[static_cast<std::size_t>(rat * 4 + 3)], 4);
    for (int d = 1; d < 4; ++d) {
      EXPECT_NE(dmp.platform[static_cast<std::size_t>(rat * 4 + d)], dmp.platform[static_cast<std::size_t>(rat * 4 + d - 1)]);
    }
  }
}

TEST(Pool, a_bad_scenario_field_is_named_with_its_file) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "wmaze_pool_test_bad.toml";
  std::ofstream(file) << "[pool]\nradius_m = 1.0\nplatform_radius_m = 0.05\nstarts = [[0.0, 1.5]]\n";
  try {
    (void)load_pool_scenario(file);
    FAIL() << "accepted a start outside the pool";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("pool.starts[0]"), std::string::npos) << what;
    EXPECT_NE(what.find("outside the pool"), std::string::npos) << what;
  }
  std::filesystem::remove(file);
}


// The pool's loader is the scenarios' validating reader: the line of the bad field, unknown keys refused, and no
// NaN or infinity taken for a number.
TEST(Pool, errors_name_the_line_refuse_unknown_keys_and_non_finite_numbers) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "wmaze_pool_test_lines.toml";
  auto error_of = [&](const std::string& text) {
    std::ofstream(file) << text;
    try {
      (void)load_pool_scenario(file);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string head = "[pool]\nradius_m = 1.0\n";
  EXPECT_EQ(error_of(head + "platform_radius = 0.05\n"),
            file.string() + ":3: pool.platform_radius: unknown key (allowed: radius_m platform_radius_m starts platforms)");
  EXPECT_EQ(error_of(head + "platform_radius_m = nan\n"), file.string() + ":3: pool.platform_radius_m: must be a finite number, got nan");
  EXPECT_EQ(error_of(head + "platform_radius_m = 2.0\n"), file.string() + ":3: pool.platform_radius_m: must be in [0.001, 1], got 2");
  EXPECT_EQ(error_of("[pool]\nradius_m = \"one\"\n"), file.string() + ":2: pool.radius_m: must be a number");
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace wmaze::experiment
