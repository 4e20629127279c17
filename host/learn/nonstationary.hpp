// The WMtk critic with a non-stationary method on top (thesis §3.7, §4.2.2.2, and one beyond the thesis):
// forgetting, adaptive alpha/epsilon, plain resets, or a change-point detector that triggers one decay.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "learner.hpp"
#include "reward_trend.hpp"
#include "wmtk_critic.hpp"

namespace wmaze::learn {

enum class Adaptation {
  none,            // the plain critic (but the end rewards are still tracked)
  forgetting,      // §3.7: every weight decays towards mu by f_p
  adaptive_rates,  // §4.2.2.2: alpha and epsilon from r_s, r_l
  reset,           // the thesis' untested alternative: when r_s < r_l - eps, back to the trial's initial weights
  change_point,    // beyond the thesis: a one-sided CUSUM on the end rewards; an alarm triggers one partial decay
};
[[nodiscard]] const char* to_string(Adaptation a) noexcept;
[[nodiscard]] Adaptation adaptation_from_string(const std::string& name);  // throws std::invalid_argument

// When f_p acts: inside every weight update (the formula as written, ~20-50 times an episode) or once per episode.
enum class ForgetWhen { every_update, once_per_episode };
[[nodiscard]] const char* to_string(ForgetWhen w) noexcept;
[[nodiscard]] ForgetWhen forget_when_from_string(const std::string& name);

struct ForgettingParams {
  double epsilon = 0.5;  // epsilon_f
  double eta = 0.09;     // eta_f
  ForgetWhen when = ForgetWhen::every_update;
};

// g_t = max(0, g_{t-1} + (mean_{t-1} - R_t) - drift); alarm when g_t > threshold (after min_episodes since the last
// alarm), mean = the mean end reward since the last alarm. The alarm decays every weight towards mu by `decay` once
// and restarts the statistics.
struct ChangePointParams {
  double drift = 1.0;
  double threshold = 15.0;
  int min_episodes = 10;
  double decay = 0.9;
};

struct NonStationaryParams {
  Adaptation method = Adaptation::none;
  TrendParams trend{};
  ForgettingParams forgetting{};
  AdaptiveRateParams rates{};
  ChangePointParams change_point{};
};

class NonStationaryLearner final : public Learner {
 public:
  NonStationaryLearner(const CriticParams& critic, const NonStationaryParams& params, RewardFunction reward,
                       RandomStream stream);

  void new_episode(int start_state, const StepContext& env) override;
  int tick(int state, const StepContext& env) override;
  void absorb_final(const StepContext& env) override;
  int fallback_action() override { return critic_.stream().modulo(critic_.params().chunks); }
  void set_learning(bool on) override { critic_.set_learning(on); }
  [[nodiscard]] double last_reward() const override { return critic_.last_reward(); }
  [[nodiscard]] std::unique_ptr<Learner> clone_with_stream(RandomStream stream) const override;
  [[nodiscard]] std::unique_ptr<Learner> clone() const override { return std::make_unique<NonStationaryLearner>(*this); }
  [[nodiscard]] std::string name() const override;

  [[nodiscard]] const WmtkCritic& critic() const noexcept { return critic_; }
  [[nodiscard]] const RewardTrend& trend() const noexcept { return trend_; }
  [[nodiscard]] double forgetting_factor() const noexcept { return f_p_; }
  // Episodes that ended with forgetting active, resets done, change-point alarms raised.
  [[nodiscard]] int forgetting_episodes() const noexcept { return forgetting_episodes_; }
  [[nodiscard]] int resets() const noexcept { return resets_; }
  [[nodiscard]] int alarms() const noexcept { return alarms_; }
  [[nodiscard]] double cusum() const noexcept { return cusum_; }

 private:
  // R_t arrived (the reward of the previous episode's extra tick): update the statistics and the method's state.
  // Returns the one-shot decay to apply after the terminal update (0: none).
  double end_of_episode(double end_reward);
  void after_terminal_update(double one_shot_decay);

  WmtkCritic critic_;
  NonStationaryParams params_;
  RewardFunction reward_;
  RewardTrend trend_;
  Eigen::VectorXd initial_weights_;
  double initial_bias_ = 0.0;
  double f_p_ = 0.0;
  bool pending_ = false;  // a training episode ran whose end reward is not recorded yet
  bool reset_pending_ = false;
  int forgetting_episodes_ = 0;
  int resets_ = 0;
  int alarms_ = 0;
  double cusum_ = 0.0;
  double cp_mean_ = 0.0;
  int cp_count_ = 0;
};

}  // namespace wmaze::learn
