// The central conformance test: replay golden WMtk setups A, B and C row by row and compare to the recorded traces.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "csv.hpp"
#include "learn/random.hpp"
#include "learn/reward.hpp"
#include "learn/wmtk_critic.hpp"

namespace wmaze::learn {
namespace {

constexpr double kTolerance = 1e-9;

std::string golden(const std::string& file) { return std::string(WMAZE_WMTK_DATA_DIR) + "/" + file; }

// One learning call as our critic saw it, in the trace's columns.
struct Row {
  int episode = 0;
  int tick = -1;
  bool is_tick = false;
  int state = 0;
  int chosen = -1;
  double reward = 0.0;
  double td = 0.0;
  double value_post = 0.0;
  double value_pre = 0.0;
  double value_old = 0.0;
  int executed = -1;  // -1: blank
  int moves_n = -1;   // -1: blank
  int explored = -1;  // -1: blank
  long long draws_before = 0;
};

Row record(const WmtkCritic& critic, int episode, int tick, bool is_tick, int state, long long draws_before) {
  Row r;
  r.episode = episode;
  r.tick = tick;
  r.is_tick = is_tick;
  r.state = state;
  r.chosen = critic.held();
  r.reward = critic.last_reward();
  r.td = critic.td_error();
  r.value_old = critic.value_old();
  if (is_tick) {
    r.value_post = critic.value(state, critic.held());
    r.value_pre = critic.value_of_chosen_pre_update();
    r.explored = critic.explored() ? 1 : 0;
  }
  r.draws_before = draws_before;
  return r;
}

struct Deviation {
  double trace = 0.0;
  double weights = 0.0;
};

Deviation compare(const std::vector<Row>& ours, const test::CsvTable& trace, bool has_env_columns) {
  Deviation dev;
  EXPECT_EQ(ours.size(), trace.rows.size());
  const std::size_t n = std::min(ours.size(), trace.rows.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Row& r = ours[i];
    SCOPED_TRACE("trace row " + std::to_string(i));
    EXPECT_EQ(trace.integer(i, "episode"), r.episode);
    EXPECT_EQ(trace.integer(i, "tick"), r.tick);
    EXPECT_EQ(trace.at(i, "call"), r.is_tick ? "tick" : "new_episode");
    EXPECT_EQ(trace.integer(i, "state_node"), r.state);
    EXPECT_EQ(trace.integer(i, "chosen"), r.chosen);
    EXPECT_NEAR(trace.number(i, "reward_returned_by_reward_fn"), r.reward, 1e-12);
    EXPECT_EQ(trace.integer(i, "rng_draws_before"), r.draws_before);
    const auto check = [&](const char* column, double value) {
      const double d = std::abs(trace.number(i, column) - value);
      dev.trace = std::max(dev.trace, d);
      EXPECT_LE(d, kTolerance) << column;
    };
    check("td_error", r.td);
    check("value_old", r.value_old);
    if (r.is_tick) {
      check("value_of_chosen", r.value_post);
      check("value_of_chosen_pre_update", r.value_pre);
      EXPECT_EQ(trace.integer(i, "explored"), r.explored);
    } else {
      EXPECT_EQ(trace.at(i, "value_of_chosen"), "");
      EXPECT_EQ(trace.at(i, "explored"), "");
    }
    if (has_env_columns) {
      EXPECT_EQ(trace.integer(i, "moves_n"), r.moves_n);
      if (r.executed < 0) {
        EXPECT_EQ(trace.at(i, "executed_action"), "");
      } else {
        EXPECT_EQ(trace.integer(i, "executed_action"), r.executed);
      }
    }
  }
  return dev;
}

double compare_weights(const WmtkCritic& critic, const Eigen::VectorXd& initial_inputs, double initial_bias,
                       const std::string& file) {
  const auto table = test::read_csv(golden(file));
  EXPECT_EQ(table.rows.size(), static_cast<std::size_t>(critic.inputs() + 1));
  double dev = 0.0;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const bool bias = table.at(i, "kind") == "bias";
    EXPECT_EQ(bias, i + 1 == table.rows.size()) << "row " << i;
    EXPECT_EQ(table.integer(i, "index"), static_cast<long long>(i));
    const auto idx = static_cast<Eigen::Index>(i);
    const double init = bias ? initial_bias : initial_inputs[idx];
    const double fin = bias ? critic.bias() : critic.input_weights()[idx];
    const double d = std::max(std::abs(init - table.number(i, "initial_weight")),
                              std::abs(fin - table.number(i, "final_weight")));
    dev = std::max(dev, d);
    EXPECT_LE(d, kTolerance) << "weight " << i;
  }
  return dev;
}

TEST(WmtkGolden, setup_a_replays_the_research_note_smoke_test) {
  CriticParams p;
  p.states = 4;
  p.chunks = 2;
  p.coding = Coding::chunk_conjunctive;
  p.initial_mean = 2.0;
  p.learning_rate = 0.1;
  p.lambda = 0.5;
  p.exploration = 0.0;
  WmtkCritic critic(p, RandomStream::glibc(1));
  ASSERT_EQ(critic.inputs(), 10);
  const Eigen::VectorXd initial = critic.input_weights();
  const double initial_bias = critic.bias();

  int tick_calls = 0;
  const auto reward = [&](int held) { return held == kEmptyStore ? -5.0 : -1.0; };
  const auto tick_reward = [&](int held) {
    ++tick_calls;
    return tick_calls == 3 ? 10.0 : reward(held);
  };
  std::vector<Row> rows;
  const auto draws = [&] { return static_cast<long long>(critic.stream().draws()); };
  long long before = draws();
  critic.new_episode(0, reward);
  rows.push_back(record(critic, 0, -1, false, 0, before));
  for (int t = 0; t < 3; ++t) {
    before = draws();
    critic.tick(t, tick_reward);
    rows.push_back(record(critic, 0, t, true, t, before));
  }
  before = draws();
  critic.new_episode(2, reward);
  rows.push_back(record(critic, 1, -1, false, 2, before));

  const auto trace = test::read_csv(golden("A_trace.csv"));
  const Deviation dev = compare(rows, trace, false);
  const double wdev = compare_weights(critic, initial, initial_bias, "A_weights.csv");
  std::printf("golden A: max |delta| trace %.3g, weights %.3g\n", dev.trace, wdev);
  // The research note's TD errors, to its printed precision.
  EXPECT_NEAR(rows[0].td, -1.99995, 1e-5);
  EXPECT_NEAR(rows[4].td, 4.96136, 1e-5);
}

struct ToyEnvironment {
  int node = 0;
  StepContext env{};
};

// Setups B and C: the thesis-shaped toy environment node <- (7 node + 3 a + 1) mod 64, goal 42, obstacles node % 9.
void replay_thesis_shaped(double lambda, double epsilon, const std::string& trace_file, const std::string& weights_file,
                          int expected_goals) {
  CriticParams p;
  p.states = 64;
  p.chunks = 5;
  p.coding = Coding::state_conjunctive;
  p.initial_mean = 2.5;
  p.learning_rate = 0.01;
  p.lambda = lambda;
  p.exploration = epsilon;
  WmtkCritic critic(p, RandomStream::glibc(2008));
  ASSERT_EQ(critic.inputs(), 390);
  ASSERT_EQ(critic.stream().draws(), 391U);
  const Eigen::VectorXd initial = critic.input_weights();
  const double initial_bias = critic.bias();
  const RewardFunction reward_fn{};
  ToyEnvironment world;
  world.env.max_moves = 50;
  const auto reward = [&](int held) { return reward_fn(held == kEmptyStore, world.env); };
  const auto draws = [&] { return static_cast<long long>(critic.stream().draws()); };
  const auto reset = [&](int k) {
    world.node = (13 * k) % 64;
    world.env.moves_n = 0;
    world.env.obstacle = false;
    world.env.goal = false;
  };

  std::vector<Row> rows;
  int goals = 0;
  for (int k = 0; k <= 30; ++k) {
    reset(k);
    long long before = draws();
    critic.new_episode(world.node, reward);
    Row start = record(critic, k, -1, false, world.node, before);
    start.moves_n = 0;
    rows.push_back(start);
    if (k == 30) {
      break;
    }
    for (int t = 0;; ++t) {
      before = draws();
      const int held = critic.tick(world.node, reward);
      Row row = record(critic, k, t, true, world.node, before);
      row.moves_n = world.env.moves_n;
      if (world.env.goal || world.env.moves_n >= world.env.max_moves) {
        rows.push_back(row);
        goals += world.env.goal ? 1 : 0;
        break;
      }
      const int action = held == kEmptyStore ? critic.stream().modulo(5) : held;
      row.executed = action;
      rows.push_back(row);
      world.node = (7 * world.node + 3 * action + 1) % 64;
      world.env.moves_n += 1;
      world.env.obstacle = world.node % 9 == 0;
      world.env.goal = world.node == 42;
    }
  }
  EXPECT_EQ(goals, expected_goals);
  const auto trace = test::read_csv(golden(trace_file));
  const Deviation dev = compare(rows, trace, true);
  const double wdev = compare_weights(critic, initial, initial_bias, weights_file);
  std::printf("golden %s: %zu rows, %llu draws, max |delta| trace %.3g, weights %.3g\n", trace_file.c_str(),
              rows.size(), static_cast<unsigned long long>(critic.stream().draws()), dev.trace, wdev);
}

TEST(WmtkGolden, setup_b_replays_thesis_defaults_with_exploration) {
  replay_thesis_shaped(0.83, 0.10, "B_trace.csv", "B_weights.csv", 27);
}

TEST(WmtkGolden, setup_c_replays_greedy_td0) { replay_thesis_shaped(0.0, 0.0, "C_trace.csv", "C_weights.csv", 24); }

}  // namespace
}  // namespace wmaze::learn
