// The WMtk critic as the thesis used it (docs/learning.md §2): one-slot store, linear optimistic critic with a shared
// bias, epsilon-greedy over [empty, chunks..., held], Sarsa-like TD(lambda) with accumulating traces.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "learner.hpp"
#include "random.hpp"
#include "reward.hpp"
#include "sparse_trace.hpp"

namespace wmaze::learn {

// How the state one-hot and the slot (chunk one-hot + EMPTY bit) form the aggregate feature vector.
enum class Coding {
  // WMtk state conjunctive: index state * (C+1) + slot (slot C = EMPTY), then a (C+1)-wide OR block that stays
  // zero: 64 states, 5 chunks -> 390 inputs. What the golden traces B and C use.
  state_conjunctive,
  // The thesis' text: state x chunk without the EMPTY element (64 x 5 = 320); an empty store is the zero vector.
  state_conjunctive_320,
  // WMtk's compiled-in default (golden trace A): [state one-hot | chunk one-hot + EMPTY | (C+1)-wide OR block].
  // With one slot this is also what concatenation gives.
  chunk_conjunctive,
};

[[nodiscard]] const char* to_string(Coding coding) noexcept;
[[nodiscard]] Coding coding_from_string(const std::string& name);  // throws std::invalid_argument

struct CriticParams {
  int states = 64;
  int chunks = 5;
  Coding coding = Coding::state_conjunctive;
  double learning_rate = 0.01;  // alpha
  double lambda = 0.83;
  double gamma = 0.99;
  double exploration = 0.10;  // epsilon, used as a probability
  double initial_mean = 2.5;  // mu; weights start uniform in mu +- initial_spread
  double initial_spread = 0.001;
};

// The active inputs of one aggregate feature vector (all binary, in index order).
struct Afv {
  std::array<int, 2> index{};
  int count = 0;
};

class WmtkCritic {
 public:
  // Draws one value per weight (inputs in index order, bias last): w = (u / 2^31) * (hi - lo) + lo.
  WmtkCritic(const CriticParams& params, RandomStream stream);

  // newEpisode: terminal update on the previous vector (delta = r_prev - V(prev)), traces cleared; then the reward
  // function runs with the old store (reward(held) -> double), the store is cleared, prev = (start_state, EMPTY).
  template <class RewardOfStore>
  void new_episode(int start_state, RewardOfStore&& reward) {
    if (!absorbed_) {
      terminal_update();
    }
    absorbed_ = false;
    r_prev_ = reward(held_);
    begin(start_state);
  }
  // The final reward's terminal update without starting another episode (the store is kept).
  template <class RewardOfStore>
  void absorb_final(RewardOfStore&& reward) {
    if (!absorbed_) {
      terminal_update();
      r_prev_ = reward(held_);
      absorbed_ = true;
    }
  }
  // tick: value the options, select (one draw, a second when exploring), learn on the previous vector, then the
  // reward function sees the new store. Returns the chunk now held, or kEmptyStore.
  template <class RewardOfStore>
  int tick(int state, RewardOfStore&& reward) {
    select_and_learn(state);
    r_prev_ = reward(held_);
    return held_;
  }

  void set_learning(bool on) noexcept { learning_ = on; }
  [[nodiscard]] bool learning() const noexcept { return learning_; }

  [[nodiscard]] const CriticParams& params() const noexcept { return params_; }
  [[nodiscard]] int inputs() const noexcept { return static_cast<int>(weights_.size()); }
  [[nodiscard]] int held() const noexcept { return held_; }
  [[nodiscard]] double last_reward() const noexcept { return r_prev_; }
  [[nodiscard]] double td_error() const noexcept { return td_error_; }
  // Inputs with a non-zero eligibility trace (the live view shows it).
  [[nodiscard]] std::size_t trace_length() const noexcept { return trace_.active(); }
  [[nodiscard]] double value_of_chosen_pre_update() const noexcept { return value_new_pre_; }
  [[nodiscard]] double value_old() const noexcept { return value_old_; }
  [[nodiscard]] bool explored() const noexcept { return explored_; }
  // V(state, chunk) under the current weights (chunk = kEmptyStore for the empty store).
  [[nodiscard]] double value(int state, int chunk) const noexcept { return value(afv(state, chunk)); }
  [[nodiscard]] Afv afv(int state, int chunk) const noexcept;
  [[nodiscard]] const Eigen::VectorXd& input_weights() const noexcept { return weights_; }
  [[nodiscard]] double bias() const noexcept { return bias_; }
  [[nodiscard]] RandomStream& stream() noexcept { return stream_; }
  [[nodiscard]] const RandomStream& stream() const noexcept { return stream_; }
  void set_stream(RandomStream stream) noexcept { stream_ = stream; }

  // Hooks for the non-stationary methods (forgetting, adaptive rates, resets; see nonstationary.hpp).
  // f_p applied inside every weight update: w <- [w + alpha delta e - mu](1 - f_p) + mu, all weights and the bias.
  void set_forgetting(double f_p) noexcept { forgetting_ = f_p; }
  [[nodiscard]] double forgetting() const noexcept { return forgetting_; }
  // One decay of every weight (and the bias) towards mu: w <- (w - mu)(1 - f) + mu.
  void decay_towards_mean(double f) noexcept;
  void set_learning_rate(double alpha) noexcept { params_.learning_rate = alpha; }
  void set_exploration(double epsilon) noexcept { params_.exploration = epsilon; }
  void set_weights(const Eigen::VectorXd& inputs, double bias);

 private:
  [[nodiscard]] double value(const Afv& x) const noexcept {
    double v = 0.0;
    for (int k = 0; k < x.count; ++k) {
      v += weights_[x.index[static_cast<std::size_t>(k)]];
    }
    return v + bias_;
  }
  void terminal_update();
  void begin(int start_state) noexcept;
  void select_and_learn(int state);
  // e <- (gamma lambda) e + x_prev (bias trace + 1), then the weight update.
  void learn(double delta);
  // The one place weights change: w <- w + step * e (bias likewise), then the forgetting decay when f_p > 0.
  void update_weights(double step) noexcept;

  CriticParams params_;
  RandomStream stream_;
  Eigen::VectorXd weights_;
  double bias_ = 0.0;
  SparseTrace trace_;
  double bias_trace_ = 0.0;
  double gamma_lambda_;
  Afv prev_{};  // all zeros before the first call
  int held_ = kEmptyStore;
  double r_prev_ = 0.0;
  double td_error_ = 0.0;
  double value_new_pre_ = 0.0;
  double value_old_ = 0.0;
  double forgetting_ = 0.0;
  bool explored_ = false;
  bool learning_ = true;
  bool absorbed_ = false;
};

// The critic behind the Learner interface, with a reward function over the store and the StepContext.
class WmtkLearner final : public Learner {
 public:
  WmtkLearner(const CriticParams& params, RewardFunction reward, RandomStream stream)
      : critic_(params, stream), reward_(reward) {}

  void new_episode(int start_state, const StepContext& env) override {
    critic_.new_episode(start_state, [&](int held) { return reward_(held == kEmptyStore, env); });
  }
  int tick(int state, const StepContext& env) override {
    return critic_.tick(state, [&](int held) { return reward_(held == kEmptyStore, env); });
  }
  void absorb_final(const StepContext& env) override {
    critic_.absorb_final([&](int held) { return reward_(held == kEmptyStore, env); });
  }
  int fallback_action() override { return critic_.stream().modulo(critic_.params().chunks); }
  void set_learning(bool on) override { critic_.set_learning(on); }
  [[nodiscard]] double last_reward() const override { return critic_.last_reward(); }
  [[nodiscard]] std::unique_ptr<Learner> clone_with_stream(RandomStream stream) const override {
    auto copy = std::make_unique<WmtkLearner>(*this);
    copy->critic_.set_stream(stream);
    return copy;
  }
  [[nodiscard]] std::unique_ptr<Learner> clone() const override { return std::make_unique<WmtkLearner>(*this); }
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] const WmtkCritic& critic() const noexcept { return critic_; }

 private:
  WmtkCritic critic_;
  RewardFunction reward_;
};

}  // namespace wmaze::learn
