// The episode loop: call order, reward timing, fallback, the extra final tick, moves.
#include "experiment/episode.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "grid_robot.hpp"
#include "learn/wmtk_critic.hpp"

namespace wmaze::experiment {
namespace {

// A learner that records what it is shown and replays a script of choices.
class ScriptedLearner final : public learn::Learner {
 public:
  struct Call {
    char kind;  // 'n' new_episode, 't' tick, 'a' absorb, 'f' fallback
    int state;
    learn::StepContext env;
  };
  explicit ScriptedLearner(std::vector<int> script) : script_(std::move(script)) {}
  void new_episode(int start_state, const learn::StepContext& env) override {
    calls.push_back({'n', start_state, env});
  }
  int tick(int state, const learn::StepContext& env) override {
    calls.push_back({'t', state, env});
    last_ = reward_(false, env);
    const int a = script_[next_ % script_.size()];
    ++next_;
    return a;
  }
  void absorb_final(const learn::StepContext& env) override { calls.push_back({'a', -1, env}); }
  int fallback_action() override {
    calls.push_back({'f', -1, {}});
    return 2;
  }
  void set_learning(bool) override {}
  [[nodiscard]] double last_reward() const override { return last_; }
  [[nodiscard]] std::unique_ptr<learn::Learner> clone_with_stream(learn::RandomStream) const override {
    return std::make_unique<ScriptedLearner>(*this);
  }
  [[nodiscard]] std::unique_ptr<learn::Learner> clone() const override { return std::make_unique<ScriptedLearner>(*this); }
  [[nodiscard]] std::string name() const override { return "scripted"; }

  std::vector<Call> calls;

 private:
  std::vector<int> script_;
  std::size_t next_ = 0;
  double last_ = 0.0;
  learn::RewardFunction reward_{};
};

TEST(EpisodeLoop, goal_is_seen_on_the_extra_final_tick_and_counted_in_the_moves) {
  test::GridRobot robot(3, 0);
  const auto som = test::grid_som();
  const StateFunction states(som);
  ScriptedLearner learner({2});  // always forward, heading east from (0, 0): goal after 3 moves
  Eigen::VectorXf buf(3);
  const auto o = run_episode(robot, states, learner, {0.5, 0.5, 0.0}, 50, buf);
  EXPECT_TRUE(o.found);
  EXPECT_EQ(o.moves, 3);
  EXPECT_EQ(robot.actions(), 3);
  ASSERT_EQ(learner.calls.size(), 5U);  // new_episode + 3 ticks before moves + 1 final tick
  EXPECT_EQ(learner.calls[0].kind, 'n');
  EXPECT_EQ(learner.calls[0].state, 0);
  EXPECT_EQ(learner.calls[1].state, 0);  // tick 0 at the start state
  for (int k = 1; k <= 4; ++k) {
    EXPECT_EQ(learner.calls[static_cast<std::size_t>(k)].kind, 't');
    EXPECT_EQ(learner.calls[static_cast<std::size_t>(k)].env.moves_n, k - 1);  // n before the robot acts
  }
  EXPECT_TRUE(learner.calls[4].env.goal);
  EXPECT_EQ(learner.calls[4].state, (0 * 5 + 3) * 4 + 0);
  EXPECT_DOUBLE_EQ(o.total_reward, 1.0 + (50 - 3) / 10.0);  // only the final tick's goal reward
}

TEST(EpisodeLoop, obstacle_flag_reaches_the_learner_one_tick_after_the_move) {
  test::GridRobot robot(4, 4);
  const auto som = test::grid_som();
  const StateFunction states(som);
  ScriptedLearner learner({2});  // forward, heading south from (0, 0): blocked at once
  Eigen::VectorXf buf(3);
  const auto o = run_episode(robot, states, learner, {0.5, 0.5, -std::numbers::pi / 2.0}, 3, buf);
  EXPECT_FALSE(o.found);
  EXPECT_EQ(o.moves, 3);  // max moves when not found
  EXPECT_EQ(o.obstacles, 1);
  EXPECT_FALSE(learner.calls[1].env.obstacle);
  EXPECT_TRUE(learner.calls[2].env.obstacle);   // the move of tick 0, seen at tick 1
  EXPECT_FALSE(learner.calls[3].env.obstacle);  // turned round, now free
  EXPECT_EQ(learner.calls.back().env.moves_n, 3);  // the timeout is seen on the extra tick after the 3rd move
  EXPECT_DOUBLE_EQ(o.total_reward, -5.0 + -5.0);  // obstacle at tick 1, timeout at the final tick
}

TEST(EpisodeLoop, empty_store_runs_a_fallback_but_never_on_the_final_tick) {
  test::GridRobot robot(1, 0);
  const auto som = test::grid_som();
  const StateFunction states(som);
  ScriptedLearner learner({learn::kEmptyStore});
  Eigen::VectorXf buf(3);
  const auto o = run_episode(robot, states, learner, {0.5, 0.5, 0.0}, 50, buf);  // fallback 2 = forward -> goal
  EXPECT_TRUE(o.found);
  EXPECT_EQ(o.moves, 1);
  EXPECT_EQ(o.empty_choices, 1);
  std::string kinds;
  for (const auto& c : learner.calls) {
    kinds += c.kind;
  }
  EXPECT_EQ(kinds, "ntft");
}

TEST(EpisodeLoop, wmtk_learner_final_reward_is_absorbed_by_the_next_episode_start) {
  test::GridRobot robot(1, 0);
  const auto som = test::grid_som();
  const StateFunction states(som);
  learn::CriticParams p;
  p.states = states.states();
  p.exploration = 0.0;
  p.learning_rate = 0.1;
  learn::WmtkLearner learner(p, learn::RewardFunction{}, learn::RandomStream::mt(1));
  Eigen::VectorXf buf(3);
  (void)run_episode(robot, states, learner, {0.5, 0.5, 0.0}, 50, buf);
  const double reward = learner.last_reward();  // the final tick's reward: goal or empty-store penalty
  const double v_last = learner.critic().value(4, learner.critic().held());
  const Eigen::VectorXd before = learner.critic().input_weights();
  learner.absorb_final(learn::StepContext{});
  EXPECT_DOUBLE_EQ(learner.critic().td_error(), reward - v_last);
  EXPECT_NE(learner.critic().input_weights(), before);
}

TEST(StateFunctionTest, place_cells_multiply_the_states) {
  const auto som = test::grid_som();
  const learn::PlaceCells cells({0.0, 5.0, 0.0, 5.0}, 5, 5);
  const StateFunction plain(som);
  const StateFunction with_cells(som, cells);
  EXPECT_EQ(plain.states(), 100);
  EXPECT_EQ(with_cells.states(), 2500);
  test::GridRobot robot;
  robot.start_episode({2.5, 3.5, 0.0});
  Eigen::VectorXf buf(3);
  robot.perceive(buf);
  const int node = (3 * 5 + 2) * 4;
  EXPECT_EQ(plain(buf, robot), node);
  EXPECT_EQ(with_cells(buf, robot), node * 25 + 3 * 5 + 2);
}

}  // namespace
}  // namespace wmaze::experiment
