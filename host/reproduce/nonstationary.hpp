// Non-stationary runs (thesis §4.2.2): a goal schedule over one long training phase, per-phase summaries of the last
// 100 episodes beside the no-prior-learning baseline on the same goal and seeds, recovery times, run folders.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "experiment/experiment.hpp"
#include "experiment/results.hpp"
#include "learn/nonstationary.hpp"
#include "run/run_options.hpp"

namespace wmaze::app {

struct GoalPhase {
  double x_m = 0.0;
  double y_m = 0.0;
  int episodes = 400;
};

// The goals of §4.2.2 and the named multi-move schedules (Figs 4.13, 4.14 and ours), declared once.
inline constexpr GoalPhase kFirstGoal{-1.0, -1.5, 400};
inline constexpr GoalPhase kSecondGoal{0.0, 2.5, 400};
struct GoalSchedule {
  std::string slug;
  std::vector<GoalPhase> phases;
};
// two-moves (Fig 4.13), move-and-back (Fig 4.14), small-moves (beyond the thesis), in that order.
[[nodiscard]] const std::vector<GoalSchedule>& goal_schedules();
[[nodiscard]] const GoalSchedule& goal_schedule(const std::string& slug);

struct NsSpec {
  std::string slug;   // folder name
  std::string label;  // printed
  std::vector<GoalPhase> phases;
  int trials = 10;
  learn::NonStationaryParams method{};
};

// The plain learner trained from scratch on one goal: the reference every phase is compared with.
struct Baseline {
  GoalPhase goal;
  experiment::ExperimentConfig config;
  experiment::ExperimentResult result;
  experiment::PhaseSummary last100;
  std::vector<double> curve;  // trial-mean moves per episode
  int learning_episodes = -1;  // its own episodes to come within 20% of its plateau
};

struct NsPhase {
  GoalPhase goal;
  int first_episode = 0;
  experiment::PhaseSummary last100;  // this learner, the phase's last min(100, length) episodes
  const Baseline* baseline = nullptr;
  int recovery_episodes = -1;  // episodes after the move until within 20% of the baseline plateau; -1: never
};

struct NsResult {
  NsSpec spec;
  experiment::ExperimentConfig config;
  experiment::ExperimentResult result;
  std::vector<NsPhase> phases;
  std::vector<double> curve;  // trial-mean moves per training episode
};

class TrialEngine;

// Runs the experiments of one reproduce id: SOM prepared once, baselines shared by (goal, length, trials). With an
// engine, every run (the learner of a spec, each baseline) is a stage of its journal, named `stage_prefix` + the
// run's name, so that it can be resumed and sharded.
class NsRunner {
 public:
  NsRunner(const RunOptions& base, const LoadedScenario& scenario, TrialEngine* engine = nullptr,
           std::string stage_prefix = "");

  // The learner and its baselines; nullopt when the engine runs a shard (every stage of the spec is run anyway).
  std::optional<NsResult> try_run(const NsSpec& spec);
  NsResult run(const NsSpec& spec);  // throws std::logic_error for a shard
  [[nodiscard]] const Prepared& prepared() const { return prepared_; }
  // Called before each run of trials with its configuration and what it is (the live view shows each).
  void set_before_run(std::function<void(const experiment::ExperimentConfig&, const std::string&)> f) {
    before_run_ = std::move(f);
  }
  [[nodiscard]] const RunOptions& options() const { return base_; }
  // Writes folder/<slug>/ (the learner's run folder, phases.json, baseline-<k>/ run folders).
  void write(const std::filesystem::path& folder, const NsResult& r);

 private:
  const Baseline* baseline(const GoalPhase& goal, int trials);  // nullptr for a shard
  std::optional<experiment::ExperimentResult> run_config(const experiment::ExperimentConfig& c,
                                                         const std::string& stage, const std::string& what);
  [[nodiscard]] experiment::ExperimentConfig config_for(int trials, int episodes) const;

  RunOptions base_;
  Prepared prepared_;
  TrialEngine* engine_;
  std::string stage_prefix_;
  std::map<std::tuple<double, double, int, int>, std::optional<Baseline>> baselines_;
  std::function<void(const experiment::ExperimentConfig&, const std::string&)> before_run_;
};

// Trial-mean moves per training episode, and a trailing moving average (window w, partial at the start).
[[nodiscard]] std::vector<double> mean_training_curve(const experiment::ExperimentResult& r);
[[nodiscard]] std::vector<double> moving_average(const std::vector<double>& v, int w);
// First i (counted in episodes, i + 1) with the trailing `window` mean of curve[first..] within `ratio` x target;
// full windows only; -1 when it never gets there before first + length.
[[nodiscard]] int episodes_to_reach(const std::vector<double>& curve, int first, int length, double target,
                                    double ratio, int window);
// The summary of training episodes [first, first + count) over all trials.
[[nodiscard]] experiment::PhaseSummary summarise_range(const experiment::ExperimentResult& r, int first, int count);

inline constexpr int kRecoveryWindow = 10;
inline constexpr double kRecoveryRatio = 1.2;

}  // namespace wmaze::app
