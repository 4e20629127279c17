// Reproduction smoke tests (seconds each): the shape of the thesis' results on the simulated maze.
#include <gtest/gtest.h>

#include <filesystem>

#include "run/run_options.hpp"
#include "sim_fixture.hpp"

namespace wmaze::app {
namespace {

using Reproduction = testing::OnTheSimMaze;

TEST_F(Reproduction, after_training_evaluation_moves_are_well_below_the_untrained_level) {
  RunOptions o;
  o.trials = 10;
  const RunResult r = run_with(o);
  ASSERT_TRUE(r.untrained && r.evaluation);
  EXPECT_LT(r.evaluation->mean_moves, 0.8 * r.untrained->mean_moves);
  EXPECT_LT(r.evaluation->not_found, r.untrained->not_found / 2);
}

TEST_F(Reproduction, alpha_0_1_with_lambda_0_95_learns_much_worse_than_a_small_rate) {
  RunOptions unstable;
  unstable.trials = 12;
  unstable.alpha = 0.1;
  unstable.lambda = 0.95;
  unstable.untrained = false;
  RunOptions stable = unstable;
  stable.alpha = 0.001;
  const RunResult bad = run_with(unstable);
  const RunResult good = run_with(stable);
  EXPECT_GT(bad.evaluation->mean_moves, good.evaluation->mean_moves + 5.0);
  EXPECT_GT(bad.evaluation->ci95_low, good.evaluation->ci95_high);
}

TEST_F(Reproduction, the_same_seed_gives_identical_results_with_one_and_two_threads) {
  RunOptions o;
  o.trials = 4;
  o.training = 30;
  o.evaluation = 20;
  o.threads = 1;
  const RunResult one = run_with(o);
  o.threads = 2;
  const RunResult two = run_with(o);
  ASSERT_EQ(one.result.episodes.size(), two.result.episodes.size());
  for (std::size_t i = 0; i < one.result.episodes.size(); ++i) {
    const auto& a = one.result.episodes[i];
    const auto& b = two.result.episodes[i];
    ASSERT_EQ(a.trial, b.trial);
    ASSERT_EQ(a.moves, b.moves) << i;
    ASSERT_EQ(a.found, b.found) << i;
    ASSERT_EQ(a.total_reward, b.total_reward) << i;  // bit-identical, not merely close
  }
  o.seed = 2009;
  const RunResult other = run_with(o);
  bool differs = false;
  for (std::size_t i = 0; i < one.result.episodes.size(); ++i) {
    differs = differs || one.result.episodes[i].moves != other.result.episodes[i].moves;
  }
  EXPECT_TRUE(differs);  // and the seed matters
}

}  // namespace
}  // namespace wmaze::app
