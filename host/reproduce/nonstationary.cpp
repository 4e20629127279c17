// Non-stationary runs: goal schedules on the simulated robot, baselines, per-phase summaries, run folders.
#include "reproduce/nonstationary.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "run/journal.hpp"
#include "run/progress.hpp"
#include "run/sim_robot.hpp"
#include "run/trial_engine.hpp"

namespace wmaze::app {

const std::vector<GoalSchedule>& goal_schedules() {
  static const std::vector<GoalSchedule> schedules = {
      {"two-moves", {{0.0, -2.0, 400}, {0.0, 2.0, 400}, {0.0, 0.0, 400}}},
      {"move-and-back", {kFirstGoal, kSecondGoal, kFirstGoal}},
      {"small-moves", {kFirstGoal, {0.0, -1.5, 400}, {0.0, -0.5, 400}}},
  };
  return schedules;
}

const GoalSchedule& goal_schedule(const std::string& slug) {
  for (const GoalSchedule& g : goal_schedules()) {
    if (g.slug == slug) return g;
  }
  throw std::invalid_argument("no goal schedule " + slug);
}

std::vector<double> mean_training_curve(const experiment::ExperimentResult& r) {
  std::vector<double> sum;
  std::vector<int> n;
  for (const auto& e : r.episodes) {
    if (e.phase != experiment::Phase::training) continue;
    const auto i = static_cast<std::size_t>(e.episode);
    if (sum.size() <= i) {
      sum.resize(i + 1, 0.0);
      n.resize(i + 1, 0);
    }
    sum[i] += e.moves;
    ++n[i];
  }
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] /= std::max(1, n[i]);
  return sum;
}

std::vector<double> moving_average(const std::vector<double>& v, int w) {
  std::vector<double> out(v.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    acc += v[i];
    if (i >= static_cast<std::size_t>(w)) acc -= v[i - static_cast<std::size_t>(w)];
    out[i] = acc / static_cast<double>(std::min<std::size_t>(i + 1, static_cast<std::size_t>(w)));
  }
  return out;
}

int episodes_to_reach(const std::vector<double>& curve, int first, int length, double target, double ratio,
                      int window) {
  const int end = std::min<int>(first + length, static_cast<int>(curve.size()));
  double acc = 0.0;
  for (int i = first; i < end; ++i) {
    acc += curve[static_cast<std::size_t>(i)];
    if (i - first >= window) acc -= curve[static_cast<std::size_t>(i - window)];
    if (i - first + 1 >= window && acc / window <= ratio * target) return i - first + 1;
  }
  return -1;
}

experiment::PhaseSummary summarise_range(const experiment::ExperimentResult& r, int first, int count) {
  experiment::ExperimentResult sub;
  sub.trials = r.trials;
  for (const auto& e : r.episodes) {
    if (e.phase == experiment::Phase::training && e.episode >= first && e.episode < first + count) {
      sub.episodes.push_back(e);
    }
  }
  return *experiment::summarise(sub, experiment::Phase::training);
}

NsRunner::NsRunner(const RunOptions& base, const LoadedScenario& scenario, TrialEngine* engine,
                   std::string stage_prefix)
    : base_(base), prepared_(prepare(base, scenario)), engine_(engine), stage_prefix_(std::move(stage_prefix)) {}

experiment::ExperimentConfig NsRunner::config_for(int trials, int episodes) const {
  RunOptions o = base_;
  o.trials = trials;
  o.training = episodes;
  o.evaluation = 0;
  o.untrained = false;
  o.starts = "fixed";  // §4.2.2.1: (-2,4), (3,3), (2,-4), (-3,-3) in that order
  return make_config(o, prepared_);
}

std::optional<experiment::ExperimentResult> NsRunner::run_config(const experiment::ExperimentConfig& c,
                                                                 const std::string& stage, const std::string& what) {
  const world::Scenario& s = prepared_.scenario.scenario;
  const std::uint64_t seed = base_.seed;
  const experiment::RobotFactory factory = [&s, seed](int trial) -> std::unique_ptr<experiment::Robot> {
    return std::make_unique<SimRobot>(
        s, learn::split_seed(seed, static_cast<std::uint64_t>(trial), learn::Stream::sensor_noise));
  };
  if (before_run_) before_run_(c, what);
  if (engine_ != nullptr) {
    ExperimentCell cell{c, factory, prepared_.state_function(),
                        {{"robot", "sim"},
                         {"run_options", run_options_json(base_)},
                         {"scenario_crc32", crc32_hex(prepared_.scenario.text)}}};
    auto results = engine_->run_experiments(stage_prefix_ + stage, {cell}, "  " + what);
    if (!results) return std::nullopt;
    return std::move(results->front());
  }
  ProgressBar bar("  " + what);
  return experiment::run_experiment(c, factory, prepared_.state_function(),
                                    [&](const experiment::Progress& p) { bar.update(p.episodes_done, p.episodes_total); });
}

const Baseline* NsRunner::baseline(const GoalPhase& goal, int trials) {
  const auto key = std::make_tuple(goal.x_m, goal.y_m, goal.episodes, trials);
  auto it = baselines_.find(key);
  if (it != baselines_.end()) return it->second ? &*it->second : nullptr;
  Baseline b;
  b.goal = goal;
  b.config = config_for(trials, goal.episodes);
  b.config.goal_schedule = {{0, goal.x_m, goal.y_m}};
  std::optional<experiment::ExperimentResult> r =
      run_config(b.config, fmt::format("baseline-at-{:g}_{:g}-{}ep-{}trials", goal.x_m, goal.y_m, goal.episodes, trials),
                 "baseline");
  if (!r) {
    baselines_.emplace(key, std::nullopt);
    return nullptr;
  }
  b.result = std::move(*r);
  const int n = std::min(100, goal.episodes);
  b.last100 = summarise_range(b.result, goal.episodes - n, n);
  b.curve = mean_training_curve(b.result);
  b.learning_episodes =
      episodes_to_reach(b.curve, 0, goal.episodes, b.last100.mean_moves, kRecoveryRatio, kRecoveryWindow);
  return &*baselines_.emplace(key, std::move(b)).first->second;
}

NsResult NsRunner::run(const NsSpec& spec) {
  std::optional<NsResult> r = try_run(spec);
  if (!r) throw std::logic_error("NsRunner::run: " + spec.slug + ": this process runs a shard of the trials only");
  return std::move(*r);
}

std::optional<NsResult> NsRunner::try_run(const NsSpec& spec) {
  NsResult r;
  r.spec = spec;
  int total = 0;
  for (const GoalPhase& g : spec.phases) total += g.episodes;
  r.config = config_for(spec.trials, total);
  r.config.learner.nonstationary = spec.method;
  int first = 0;
  for (const GoalPhase& g : spec.phases) {
    r.config.goal_schedule.push_back({first, g.x_m, g.y_m});
    // Trial 0's paths: the four episodes right after the move (one per start) and the phase's last four.
    for (int k = 0; k < 4 && k < g.episodes; ++k) {
      r.config.record_paths.push_back({0, first + k, 1});
    }
    for (int k = std::max(4, g.episodes - 4); k < g.episodes; ++k) {
      r.config.record_paths.push_back({0, first + k, 1});
    }
    first += g.episodes;
  }
  std::optional<experiment::ExperimentResult> learner = run_config(r.config, spec.slug, spec.slug);
  bool complete = learner.has_value();
  if (learner) {
    r.result = std::move(*learner);
    r.curve = mean_training_curve(r.result);
  }
  first = 0;
  for (const GoalPhase& g : spec.phases) {
    NsPhase p;
    p.goal = g;
    p.first_episode = first;
    p.baseline = baseline(g, spec.trials);
    first += g.episodes;
    if (p.baseline == nullptr || !complete) {
      complete = false;
      continue;
    }
    const int n = std::min(100, g.episodes);
    p.last100 = summarise_range(r.result, p.first_episode + g.episodes - n, n);
    p.recovery_episodes = episodes_to_reach(r.curve, p.first_episode, g.episodes, p.baseline->last100.mean_moves,
                                            kRecoveryRatio, kRecoveryWindow);
    r.phases.push_back(p);
  }
  if (!complete) return std::nullopt;
  return r;
}

void NsRunner::write(const std::filesystem::path& folder, const NsResult& r) {
  const std::filesystem::path dir = folder / r.spec.slug;
  nlohmann::json extra = run_extra(base_, prepared_);
  extra["experiment"] = {{"slug", r.spec.slug}, {"label", r.spec.label}};
  // Journaled runs are written again by a resume; the others refuse to overwrite a folder.
  const auto write_folder = [this](const std::filesystem::path& f, const experiment::ExperimentConfig& c,
                                   const experiment::ExperimentResult& res, const nlohmann::json& x) {
    if (engine_ != nullptr) {
      TrialEngine::write_results(f, c, res, x);
    } else {
      experiment::write_run_folder(f, c, res, x);
    }
  };
  write_folder(dir, r.config, r.result, extra);
  nlohmann::json phases = nlohmann::json::array();
  // The baselines numbered in the order of the phases that first use them (not by address: the same seed must name
  // the same folders in every build and run).
  std::vector<std::pair<const Baseline*, std::vector<int>>> offsets;
  for (const NsPhase& p : r.phases) {
    auto it = std::find_if(offsets.begin(), offsets.end(), [&](const auto& e) { return e.first == p.baseline; });
    if (it == offsets.end()) it = offsets.insert(offsets.end(), {p.baseline, {}});
    it->second.push_back(p.first_episode);
  }
  int k = 0;
  std::map<const Baseline*, std::string> names;
  for (const auto& [b, offs] : offsets) {
    const std::string name = "baseline-" + std::to_string(k++);
    names[b] = name;
    nlohmann::json bx = run_extra(base_, prepared_);
    bx["baseline"] = {{"goal", {b->goal.x_m, b->goal.y_m}}, {"episodes", b->goal.episodes}, {"offsets", offs},
                      {"learning_episodes", b->learning_episodes}};
    write_folder(dir / name, b->config, b->result, bx);
  }
  for (const NsPhase& p : r.phases) {
    phases.push_back({{"goal", {p.goal.x_m, p.goal.y_m}},
                      {"first_episode", p.first_episode},
                      {"episodes", p.goal.episodes},
                      {"last100", experiment::to_json(p.last100)},
                      {"baseline_folder", names[p.baseline]},
                      {"baseline_last100", experiment::to_json(p.baseline->last100)},
                      {"baseline_learning_episodes", p.baseline->learning_episodes},
                      {"recovery_episodes", p.recovery_episodes},
                      {"recovery_rule", "first episode after the move at which the trailing " +
                                            std::to_string(kRecoveryWindow) +
                                            "-episode mean of the trial-mean moves is within 20% of the baseline's "
                                            "last-100 mean (-1: never within the phase)"}});
  }
  std::ofstream(dir / "phases.json") << nlohmann::json{{"phases", phases}}.dump(2) << '\n';
}

}  // namespace wmaze::app
