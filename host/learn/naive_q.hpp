// The textbook naive Q(lambda) the thesis writes down (§2.2): Q table, no bias, no empty option, outcome rewards
// credited to the action that caused them.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "learner.hpp"
#include "random.hpp"
#include "reward.hpp"
#include "sparse_trace.hpp"

namespace wmaze::learn {

struct NaiveQParams {
  int states = 64;
  int actions = 5;
  double learning_rate = 0.01;
  double lambda = 0.83;
  double gamma = 0.99;
  double exploration = 0.10;
  double initial_mean = 2.5;  // Q starts at 2 mu +- initial_spread, where WMtk's V starts
  double initial_spread = 0.001;
  bool gamma_in_trace = false;  // e <- lambda e as the thesis' formula; true: gamma lambda
  bool replacing = false;       // accumulating (e += 1) or replacing (e = 1) traces
};

class NaiveQLearner final : public Learner {
 public:
  NaiveQLearner(const NaiveQParams& params, RewardFunction reward, RandomStream stream);

  void new_episode(int start_state, const StepContext& env) override;
  // r (outcome of the previous action) -> delta = r + gamma max_a Q(s, a) - Q(s_prev, a_prev) (no bootstrap on
  // the final tick), then epsilon-greedy selection.
  int tick(int state, const StepContext& env) override;
  void absorb_final(const StepContext& env) override;
  int fallback_action() override { return stream_.modulo(params_.actions); }
  void set_learning(bool on) override { learning_ = on; }
  [[nodiscard]] double last_reward() const override { return last_reward_; }
  [[nodiscard]] std::unique_ptr<Learner> clone_with_stream(RandomStream stream) const override;
  [[nodiscard]] std::unique_ptr<Learner> clone() const override { return std::make_unique<NaiveQLearner>(*this); }
  [[nodiscard]] std::string name() const override { return "naive_q"; }

  [[nodiscard]] double q(int state, int action) const noexcept {
    return q_[static_cast<Eigen::Index>(state) * params_.actions + action];
  }
  [[nodiscard]] double td_error() const noexcept { return td_error_; }

 private:
  NaiveQParams params_;
  RewardFunction reward_;
  RandomStream stream_;
  Eigen::VectorXd q_;
  SparseTrace trace_;
  int prev_ = -1;  // index of the last (state, action), -1 at the start of an episode
  double last_reward_ = 0.0;
  double td_error_ = 0.0;
  bool learning_ = true;
};

}  // namespace wmaze::learn
