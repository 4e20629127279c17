// The field's other models through the program: the quick versions of fmd-reference, fmd-dmp and models-compare,
// and the new learners learning on the thesis' robot.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "run/run_options.hpp"
#include "sim_fixture.hpp"

namespace wmaze::app {
namespace {

namespace fs = std::filesystem;

nlohmann::json reproduce_json(const std::string& args, const fs::path& out) {
  fs::remove_all(out);
  const auto r = wmaze::test::run_command(std::string(WMAZE_PROGRAM) + " reproduce " + args + " --json --out " +
                                          out.string() + " 2>/dev/null");
  EXPECT_EQ(r.code, 0) << r.output;
  return nlohmann::json::parse(r.output).at("tables").at(0);
}

// The paper's claims, as the reproduction checks them (CIs apart), at its default 20 rats.
TEST(Models, fmd_dmp_shows_one_trial_learning_with_coordinates_and_not_without) {
  const fs::path out = fs::temp_directory_path() / "wmaze_models_dmp";
  const nlohmann::json t = reproduce_json("fmd-dmp", out);
  ASSERT_EQ(t.at("verdicts").size(), 2u);
  for (const auto& v : t.at("verdicts")) EXPECT_TRUE(v.at("agrees").get<bool>()) << v.dump();
  for (const auto& m : t.at("models")) {
    ASSERT_EQ(m.at("days").size(), 9u);
    EXPECT_TRUE(fs::is_regular_file(fs::path(m.at("folder").get<std::string>()) / "latencies.csv"));
  }
  // Late days, fmd-coord: trial 2 at least 15 s faster than trial 1 on average.
  const auto& coord = t.at("models").at(1).at("days");
  double gain = 0.0;
  for (int d = 6; d < 9; ++d) {
    gain += coord.at(d).at("trials").at(0).at("mean").get<double>() - coord.at(d).at("trials").at(1).at("mean").get<double>();
  }
  EXPECT_GT(gain / 3.0, 15.0);
  fs::remove_all(out);
}

TEST(Models, fmd_reference_learns_over_days_and_relearns_slowly_after_the_move) {
  const fs::path out = fs::temp_directory_path() / "wmaze_models_ref";
  const nlohmann::json t = reproduce_json("fmd-reference", out);
  ASSERT_EQ(t.at("verdicts").size(), 2u);
  for (const auto& v : t.at("verdicts")) EXPECT_TRUE(v.at("agrees").get<bool>()) << v.dump();
  fs::remove_all(out);
}

TEST(Models, models_compare_tabulates_every_learner_on_both_schedules_and_plots_them) {
  const fs::path out = fs::temp_directory_path() / "wmaze_models_compare";
  const fs::path cache = fs::temp_directory_path() / "wmaze_models_compare_cache";
  const nlohmann::json t = reproduce_json("models-compare --trials 2 --cache-dir " + cache.string(), out);
  const auto& rows = t.at("learners");
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& r : rows) {
    const double eval = r.at("evaluation").at("mean_moves").get<double>();
    EXPECT_GE(eval, 1.0) << r.dump();
    EXPECT_LE(eval, 50.0) << r.dump();
    ASSERT_EQ(r.at("schedules").size(), 2u);
  }
  EXPECT_TRUE(fs::is_regular_file(t.at("plot").get<std::string>()));
  fs::remove_all(out);
  fs::remove_all(cache);
}

using ModelsOnTheRobot = testing::OnTheSimMaze;

TEST_F(ModelsOnTheRobot, the_fmd_actor_critics_learn_well_below_their_untrained_level) {
  for (const char* learner : {"fmd-ac", "fmd-coord"}) {
    RunOptions o;
    o.learner = learner;
    o.trials = 6;
    const RunResult r = run_with(o);
    ASSERT_TRUE(r.untrained && r.evaluation);
    EXPECT_LT(r.evaluation->ci95_high, r.untrained->ci95_low) << learner;
    EXPECT_EQ(r.config.learner.kind, learner_kind(learner));
  }
}

TEST_F(ModelsOnTheRobot, every_new_learner_gives_the_same_episodes_with_one_and_two_threads) {
  for (const std::string learner : {"fmd-ac", "fmd-coord", "sr"}) {
    for (const std::string states : {"som", "place-cells"}) {
      if (learner != "sr" && states != "som") continue;
      RunOptions o;
      o.no_cache = true;
      o.learner = learner;
      o.sr_states = states;
      o.trials = 3;
      o.training = 30;
      o.evaluation = 10;
      o.threads = 1;
      const RunResult one = run_with(o);
      o.threads = 2;
      const RunResult two = run_with(o);
      ASSERT_EQ(one.result.episodes.size(), two.result.episodes.size());
      for (std::size_t i = 0; i < one.result.episodes.size(); ++i) {
        ASSERT_EQ(one.result.episodes[i].moves, two.result.episodes[i].moves) << learner << " " << states << " " << i;
        ASSERT_EQ(one.result.episodes[i].total_reward, two.result.episodes[i].total_reward) << learner << " " << i;
      }
    }
  }
}

TEST_F(ModelsOnTheRobot, som_seeds_spreads_the_trials_over_soms_and_keeps_the_first_soms_trials) {
  RunOptions o;
  o.no_cache = true;
  o.trials = 2;
  o.training = 20;
  o.evaluation = 10;
  const RunResult plain = run_with(o);
  o.trials = 4;
  o.som_seeds = 2;
  const RunResult spread = run_with(o);
  ASSERT_EQ(spread.result.trials, 4);
  // Trials 0 and 2 are the first (seed, SOM) pair's trials 0 and 1: the plain run's.
  std::vector<int> plain_moves, spread_moves, other_moves;
  for (const auto& e : plain.result.episodes) plain_moves.push_back(e.moves);
  for (const auto& e : spread.result.episodes) {
    if (e.trial % 2 == 0) spread_moves.push_back(e.moves);
    if (e.trial == 1) other_moves.push_back(e.moves);
  }
  EXPECT_EQ(spread_moves, plain_moves);
  ASSERT_FALSE(other_moves.empty());
  EXPECT_NE(other_moves, std::vector<int>(plain_moves.begin(), plain_moves.begin() + static_cast<long>(other_moves.size())));
  for (std::size_t i = 1; i < spread.result.episodes.size(); ++i) {
    ASSERT_LE(spread.result.episodes[i - 1].trial, spread.result.episodes[i].trial);  // ordered as one run
  }
  EXPECT_NE(som_seed(2008, 1), 2008u);
  EXPECT_EQ(som_seed(2008, 0), 2008u);
}

TEST(SomSeeds, the_interval_over_soms_is_over_the_soms_means) {
  // Four trials of one episode each, 10, 20, 30, 40 moves; two SOMs: SOM 0 has trials 0 and 2 (mean 20), SOM 1
  // trials 1 and 3 (mean 30). Mean 25, sd 7.071, se 5, t(1) = 12.706: half-width 63.53.
  experiment::ExperimentResult r;
  r.trials = 4;
  for (int t = 0; t < 4; ++t) {
    experiment::EpisodeRecord e;
    e.trial = t;
    e.phase = experiment::Phase::evaluation;
    e.moves = 10 * (t + 1);
    r.episodes.push_back(e);
  }
  const auto s = summarise_over_soms(r, experiment::Phase::evaluation, 2);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->mean_moves, 25.0);
  EXPECT_NEAR(s->standard_error, 5.0, 1e-12);
  EXPECT_NEAR(s->ci95_high - s->mean_moves, 12.706 * 5.0, 0.01);
  EXPECT_FALSE(summarise_over_soms(r, experiment::Phase::evaluation, 1));
  EXPECT_FALSE(summarise_over_soms(r, experiment::Phase::training, 2));
}

}  // namespace
}  // namespace wmaze::app
