// The TD(lambda) multilayer perceptron of thesis §3.8 / §4.2.1.5 (docs/learning.md §5): Q values from the raw perceptual
// vector, no SOM; backpropagated TD error with an eligibility trace per weight.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "learner.hpp"
#include "mlp.hpp"
#include "random.hpp"
#include "reward.hpp"

namespace wmaze::learn {

enum class MlpStructure {
  per_action_outputs,  // (a) perception -> hidden... -> one output per action; the largest output wins
  state_action_input,  // (b) perception placed in the chosen action's block (5 x 54 = 270) -> hidden... -> 1
};
// accumulating: e <- gamma lambda e + grad (the thesis' "naive" traces: exploration does not cut them);
// replacing: per weight, e <- grad where |grad| >= |gamma lambda e|, else gamma lambda e;
// watkins: accumulating, cleared after an exploratory (non-greedy) action.
enum class MlpTrace { accumulating, replacing, watkins };
enum class MlpTarget { q_max, sarsa };

[[nodiscard]] const char* to_string(MlpStructure s) noexcept;
[[nodiscard]] const char* to_string(MlpTrace t) noexcept;

struct TdMlpParams {
  MlpStructure structure = MlpStructure::per_action_outputs;
  int perception_size = 54;
  int actions = 5;
  std::vector<int> hidden;  // (a) thesis: none; (b) thesis: {5}
  Activation hidden_activation = Activation::tanh;
  double learning_rate = 0.01;
  double lambda = 0.83;
  double gamma = 0.99;
  double exploration = 0.10;
  double input_scale = 1.0;  // raw pixel heights times this (1/120 maps a full-height panel to 1)
  double init_range = 0.1;   // weights uniform in +-init_range / sqrt(fan_in)
  double output_bias = 0.0;  // initial output bias: > 0 is an optimistic start, as the critic's 2 mu
  MlpTrace trace = MlpTrace::accumulating;
  MlpTarget target = MlpTarget::q_max;
};

class TdMlpLearner final : public Learner {
 public:
  TdMlpLearner(const TdMlpParams& params, RewardFunction reward, RandomStream stream);

  void observe(const Eigen::VectorXf& perception) override;
  void new_episode(int start_state, const StepContext& env) override;
  // r (outcome of the previous action) -> delta = r + gamma max_a Q(x, a) - Q(x_prev, a_prev) (no bootstrap on the
  // final tick), both under the current weights; e <- trace rule with grad Q(x_prev, a_prev); w += alpha delta e;
  // then epsilon-greedy on Q(x, .).
  int tick(int state, const StepContext& env) override;
  void absorb_final(const StepContext& env) override;
  int fallback_action() override { return stream_.modulo(params_.actions); }
  void set_learning(bool on) override { learning_ = on; }
  [[nodiscard]] double last_reward() const override { return last_reward_; }
  [[nodiscard]] std::unique_ptr<Learner> clone_with_stream(RandomStream stream) const override;
  [[nodiscard]] std::unique_ptr<Learner> clone() const override { return std::make_unique<TdMlpLearner>(*this); }
  [[nodiscard]] std::string name() const override;

  // Q(x, a) for every action at the last observed perception (current weights).
  [[nodiscard]] Eigen::VectorXd q_values();
  [[nodiscard]] double td_error() const noexcept { return td_error_; }
  [[nodiscard]] const Mlp& network() const noexcept { return net_; }
  // Largest |w| seen: how far the weights ran away (a non-converging net shows it).
  [[nodiscard]] double max_abs_weight() const noexcept { return net_.parameters().cwiseAbs().maxCoeff(); }

 private:
  [[nodiscard]] double q_at(const Eigen::VectorXd& x, int action, Eigen::VectorXd* grad);
  void fill_input(const Eigen::VectorXd& x, int action);

  TdMlpParams params_;
  RewardFunction reward_;
  RandomStream stream_;
  Mlp net_;
  Eigen::VectorXd trace_;
  Eigen::VectorXd grad_;
  Eigen::VectorXd x_;       // the scaled current perception
  Eigen::VectorXd x_prev_;  // the perception of the last (state, action)
  Eigen::VectorXd input_;   // scratch: the network's input
  int a_prev_ = -1;
  bool explored_prev_ = false;
  double last_reward_ = 0.0;
  double td_error_ = 0.0;
  bool learning_ = true;
};

}  // namespace wmaze::learn
