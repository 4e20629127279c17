// What one wmaze run is made of (scenario, seed, SOM, learner, schedule, output), and how it is prepared and run.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/number_options.hpp"
#include "cli/usage_error.hpp"
#include "experiment/experiment.hpp"
#include "experiment/results.hpp"
#include "experiment/state_function.hpp"
#include "learn/place_cells.hpp"
#include "learn/som.hpp"
#include "sim/world/scenario.hpp"
#include "run/som_cache.hpp"

namespace wmaze::app {

// Every parameter a run takes; the defaults are the thesis' (§4.2.1.1, Appendix B).
struct RunOptions {
  std::string scenario = "sim";  // a name in scenarios/ or a path to a .toml file
  std::uint64_t seed = 2008;
  int som_size = 8;  // W = H
  int som_epochs = 20;
  bool som_batch = false;
  std::string learner = "wmtk";  // wmtk | naive_q | fmd-ac | fmd-coord | sr
  std::string sr_states = "som";  // sr over: som (nodes) | place-cells (the cells-x x cells-y grid)
  double field_sigma_m = 0.5;     // fmd-*: Gaussian place-field width on the robot's arena
  double field_spacing_m = 0.25;  // fmd-*: grid step of the place-field centres
  double epsilon = 0.10;
  double alpha = 0.01;
  double lambda = 0.83;
  double gamma = 0.99;
  double mu = 2.5;
  std::string coding = "state_conjunctive";
  std::string reward = "original";  // original | constant
  double goal_reward = 5.0;
  int trials = 1;
  int training = 100;
  int evaluation = 100;
  bool untrained = true;  // also evaluate each trial's initial weights
  std::string starts = "balanced";  // balanced | fixed | random (fixed sets of uniform random starts)
  int random_starts = 1000;  // with starts = random: size of each of the two sets
  double start_noise_m = 0.0;
  double start_noise_deg = 0.0;
  bool place_cells = false;
  int cells_x = 4;
  int cells_y = 5;
  int som_seeds = 1;  // > 1: the trials spread over this many SOMs (and seeds), so the CIs hold the SOM's variance
  int threads = 0;  // 0: all cores
  std::string cache_dir;  // empty: <build>/cache next to the program
  bool no_cache = false;
};

// The range of each number parameter: the options, the sweep grid and reproduce all check against these.
namespace bounds {
inline constexpr cli::Bounds kSomSize{1, 64};
inline constexpr cli::Bounds kSomEpochs{1, 10000};
inline constexpr cli::Bounds kProbability{0.0, 1.0};  // epsilon, lambda, gamma
inline constexpr cli::Bounds kAlpha{0.0, 10.0};
inline constexpr cli::Bounds kMu{-100.0, 100.0};
inline constexpr cli::Bounds kGoalReward{-1000.0, 1000.0};
inline constexpr cli::Bounds kTrials{1, 1000000};
inline constexpr cli::Bounds kTraining{0, 10000000};
inline constexpr cli::Bounds kEvaluation{1, 10000000};
inline constexpr cli::Bounds kRandomStarts{1, 10000000};
inline constexpr cli::Bounds kStartNoiseM{0.0, 10.0};
inline constexpr cli::Bounds kStartNoiseDeg{0.0, 180.0};
inline constexpr cli::Bounds kCells{1, 100};
inline constexpr cli::Bounds kFieldMetres{0.01, 10.0};
inline constexpr cli::Bounds kSomSeeds{1, 64};
inline constexpr cli::Bounds kThreads{0, 1024};
}  // namespace bounds

// Adds the options of RunOptions to a subcommand: all of them, or the ones named (as in their table, run_options.cpp).
void add_run_options(CLI::App& cmd, RunOptions& o);
void add_run_options(CLI::App& cmd, RunOptions& o, std::initializer_list<const char*> names);
// Sets one parameter by its option name (without the dashes), as the sweep grid does; throws
// std::invalid_argument with a message naming the parameter.
void set_parameter(RunOptions& o, const std::string& name, const std::string& value);
[[nodiscard]] std::vector<std::string> parameter_names();
// Every parameter that can change a run's results, by option name, with its value (parameters.json "run_options").
[[nodiscard]] nlohmann::json run_options_json(const RunOptions& o);

// The inverse of run_options_json (and of the same object with the unrecorded parameters added): every parameter
// present is set, the others keep their defaults. Throws nlohmann::json::exception on a value of the wrong type.
[[nodiscard]] RunOptions run_options_from_json(const nlohmann::json& j);

// The scenario as loaded, with the text it came from (for the SOM cache key and the run folder).
struct LoadedScenario {
  world::Scenario scenario;
  std::string text;
  std::filesystem::path path;
};
// Finds the scenario (a file, or NAME.toml in ./scenarios, next to the program's source tree); throws
// world::ScenarioError when it is missing or invalid.
[[nodiscard]] LoadedScenario load_named_scenario(const std::string& name_or_path);
// The file a scenario name stands for (scenarios/NAME.toml here, beside the program, or in the source tree) or the
// path itself; world::ScenarioError naming every place looked in when there is none.
[[nodiscard]] std::filesystem::path find_scenario_file(const std::string& name_or_path);

// Bad command-line values (not the scenario file's): reported with exit code 2.
using cli::UsageError;

// The things a run needs that outlive its experiment: scenario, SOM, place cells.
struct Prepared {
  LoadedScenario scenario;
  SomResult som;
  std::optional<learn::PlaceCells> cells;
  [[nodiscard]] experiment::StateFunction state_function() const;
};
[[nodiscard]] std::filesystem::path default_cache_dir();
[[nodiscard]] Prepared prepare(const RunOptions& o, const LoadedScenario& scenario);

[[nodiscard]] experiment::ExperimentConfig make_config(const RunOptions& o, const Prepared& p);
// The learner a --learner name stands for (the names are the parameter table's choices).
[[nodiscard]] experiment::LearnerKind learner_kind(const std::string& name);

struct RunResult {
  experiment::ExperimentConfig config;
  experiment::ExperimentResult result;
  std::optional<experiment::PhaseSummary> untrained;
  std::optional<experiment::PhaseSummary> training;
  std::optional<experiment::PhaseSummary> evaluation;
};
[[nodiscard]] RunResult run(const RunOptions& o, const Prepared& p, const experiment::ProgressFn& progress = {});
// o.som_seeds > 1 (run() comes here): trial t runs with SOM k = t mod N, the k-th of N independent (SOM, seed)
// pairs: k = 0 is o.seed with p's SOM, k > 0 the seed som_seed(o.seed, k) with a SOM trained from it. Trials are
// numbered as in one run (the k-th pair's j-th trial is trial j N + k), so the summaries' CIs are over all trials.
[[nodiscard]] RunResult run_over_soms(const RunOptions& o, const Prepared& p, const experiment::ProgressFn& progress = {});
[[nodiscard]] std::uint64_t som_seed(std::uint64_t seed, int k);
// The phase's mean moves with the t-based 95% CI over the N SOMs' means (trial t belongs to SOM t mod N): the
// interval that counts each SOM once; nullopt when the phase is empty or N < 2.
[[nodiscard]] std::optional<experiment::PhaseSummary> summarise_over_soms(const experiment::ExperimentResult& r,
                                                                          experiment::Phase phase, int soms);

// What goes into parameters.json beside the experiment config: scenario, SOM, options, assumptions, floor.
[[nodiscard]] nlohmann::json run_extra(const RunOptions& o, const Prepared& p);

// A fresh run folder: `requested` if given (it must not hold results yet), else runs/<prefix>-<UTC time>.
[[nodiscard]] std::filesystem::path run_folder(const std::string& requested, const std::string& prefix);

}  // namespace wmaze::app
