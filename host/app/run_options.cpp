// Options of a run, scenario lookup, SOM preparation, the experiment config, and the run folder's name.
#include "run_options.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "learn/random.hpp"
#include "learn/wmtk_critic.hpp"
#include "sim/world/kinematics.hpp"
#include "report.hpp"
#include "sim_robot.hpp"

namespace wmaze::app {

using namespace bounds;

void add_run_options(CLI::App& cmd, RunOptions& o) {
  cmd.add_option("--scenario", o.scenario, "Scenario name (scenarios/NAME.toml) or path to a .toml file")
      ->capture_default_str();
  cmd.add_option("--seed", o.seed, "Experiment seed (every random stream is split from it)")->capture_default_str();
  cmd.add_option("--som-size", o.som_size, "SOM width = height (nodes = size^2)")
      ->check(cli::range(kSomSize))
      ->capture_default_str();
  cmd.add_option("--som-epochs", o.som_epochs, "SOM training epochs")->check(cli::range(kSomEpochs))->capture_default_str();
  cmd.add_flag("--som-batch", o.som_batch, "Batch SOM training instead of online");
  cmd.add_option("--learner", o.learner, "wmtk (the thesis' WMtk critic) or naive_q (textbook Q(lambda))")
      ->check(CLI::IsMember({"wmtk", "naive_q"}))
      ->capture_default_str();
  cmd.add_option("--epsilon", o.epsilon, "Exploration probability")->check(cli::range(kProbability))->capture_default_str();
  cmd.add_option("--alpha", o.alpha, "Learning rate")->check(cli::range(kAlpha))->capture_default_str();
  cmd.add_option("--lambda", o.lambda, "Temporal credit assignment (trace decay)")
      ->check(cli::range(kProbability))
      ->capture_default_str();
  cmd.add_option("--gamma", o.gamma, "Discount")->check(cli::range(kProbability))->capture_default_str();
  cmd.add_option("--mu", o.mu, "Initial mean weight")->check(cli::range(kMu))->capture_default_str();
  cmd.add_option("--coding", o.coding, "AFV layout: state_conjunctive (390), state_conjunctive_320, chunk_conjunctive")
      ->check(CLI::IsMember({"state_conjunctive", "state_conjunctive_320", "chunk_conjunctive"}))
      ->capture_default_str();
  cmd.add_option("--reward", o.reward, "Goal reward: original (1 + (m-n)/10) or constant")
      ->check(CLI::IsMember({"original", "constant"}))
      ->capture_default_str();
  cmd.add_option("--goal-reward", o.goal_reward, "Goal reward of the constant variant")->check(cli::range(kGoalReward))->capture_default_str();
  cmd.add_option("--trials", o.trials, "Trials (fresh weights each)")->check(cli::range(kTrials))->capture_default_str();
  cmd.add_option("--training", o.training, "Training episodes per trial")->check(cli::range(kTraining))->capture_default_str();
  cmd.add_option("--evaluation", o.evaluation, "Evaluation episodes per trial (learning and exploration off)")
      ->check(cli::range(kEvaluation))
      ->capture_default_str();
  cmd.add_flag("!--no-untrained", o.untrained, "Skip the evaluation with each trial's initial weights");
  cmd.add_option("--starts", o.starts,
                 "balanced (random, each start equally often per 100), fixed (the scenario's order), random (two "
                 "fixed sets of uniform random starts: training, evaluation)")
      ->check(CLI::IsMember({"balanced", "fixed", "random"}))
      ->capture_default_str();
  cmd.add_option("--random-starts", o.random_starts, "Size of each uniform random start set (--starts random)")
      ->check(cli::range(kRandomStarts))
      ->capture_default_str();
  cmd.add_option("--start-noise-m", o.start_noise_m, "Uniform noise on start x and y, +- metres")
      ->check(cli::range(kStartNoiseM))
      ->capture_default_str();
  cmd.add_option("--start-noise-deg", o.start_noise_deg, "Uniform noise on start headings, +- degrees")
      ->check(cli::range(kStartNoiseDeg))
      ->capture_default_str();
  cmd.add_flag("--place-cells", o.place_cells, "State = SOM node x nearest place cell");
  cmd.add_option("--cells-x", o.cells_x, "Place cells across x")->check(cli::range(kCells))->capture_default_str();
  cmd.add_option("--cells-y", o.cells_y, "Place cells across y")->check(cli::range(kCells))->capture_default_str();
  cmd.add_option("--threads", o.threads, "Threads for trials (0: all cores; results do not depend on it)")
      ->check(cli::range(kThreads))
      ->capture_default_str();
  cmd.add_option("--cache-dir", o.cache_dir, "Where trained SOMs are cached (default: build/cache)");
  cmd.add_flag("--no-cache", o.no_cache, "Always train the SOM, write no cache");
}

namespace {

std::string one_of(const std::string& name, const std::string& v, std::initializer_list<const char*> allowed) {
  for (const char* a : allowed) {
    if (v == a) return v;
  }
  std::string msg = name + ": must be one of";
  for (const char* a : allowed) msg += std::string(" ") + a;
  throw std::invalid_argument(msg + ", got \"" + v + "\"");
}

using Setter = std::function<void(RunOptions&, const std::string&, const std::string&)>;
const std::map<std::string, Setter>& setters() {
  const auto real = [](double RunOptions::*member, cli::Bounds b) -> Setter {
    return [member, b](RunOptions& o, const std::string& n, const std::string& v) { o.*member = cli::real_in(n, v, b); };
  };
  const auto whole = [](int RunOptions::*member, cli::Bounds b) -> Setter {
    return [member, b](RunOptions& o, const std::string& n, const std::string& v) {
      o.*member = static_cast<int>(cli::whole_in(n, v, b));
    };
  };
  static const std::map<std::string, Setter> table = {
      {"scenario", [](RunOptions& o, const std::string&, const std::string& v) { o.scenario = v; }},
      {"seed", [](RunOptions& o, const std::string& n, const std::string& v) { o.seed = cli::natural(n, v); }},
      {"som-size", whole(&RunOptions::som_size, kSomSize)},
      {"som-epochs", whole(&RunOptions::som_epochs, kSomEpochs)},
      {"learner", [](RunOptions& o, const std::string& n, const std::string& v) { o.learner = one_of(n, v, {"wmtk", "naive_q"}); }},
      {"epsilon", real(&RunOptions::epsilon, kProbability)},
      {"alpha", real(&RunOptions::alpha, kAlpha)},
      {"lambda", real(&RunOptions::lambda, kProbability)},
      {"gamma", real(&RunOptions::gamma, kProbability)},
      {"cells-x", whole(&RunOptions::cells_x, kCells)},
      {"cells-y", whole(&RunOptions::cells_y, kCells)},
      {"random-starts", whole(&RunOptions::random_starts, kRandomStarts)},
      {"mu", real(&RunOptions::mu, kMu)},
      {"coding", [](RunOptions& o, const std::string& n, const std::string& v) {
         o.coding = one_of(n, v, {"state_conjunctive", "state_conjunctive_320", "chunk_conjunctive"});
       }},
      {"reward", [](RunOptions& o, const std::string& n, const std::string& v) { o.reward = one_of(n, v, {"original", "constant"}); }},
      {"goal-reward", real(&RunOptions::goal_reward, kGoalReward)},
      {"training", whole(&RunOptions::training, kTraining)},
      {"evaluation", whole(&RunOptions::evaluation, kEvaluation)},
      {"starts", [](RunOptions& o, const std::string& n, const std::string& v) { o.starts = one_of(n, v, {"balanced", "fixed", "random"}); }},
      {"start-noise-m", real(&RunOptions::start_noise_m, kStartNoiseM)},
      {"start-noise-deg", real(&RunOptions::start_noise_deg, kStartNoiseDeg)},
      {"place-cells", [](RunOptions& o, const std::string& n, const std::string& v) {
         o.place_cells = one_of(n, v, {"on", "off"}) == "on";
       }},
  };
  return table;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path program_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : exe.parent_path();
}

}  // namespace

void set_parameter(RunOptions& o, const std::string& name, const std::string& value) {
  const auto it = setters().find(name);
  if (it == setters().end()) {
    std::string msg = "unknown parameter \"" + name + "\" (known:";
    for (const auto& n : parameter_names()) msg += " " + n;
    throw std::invalid_argument(msg + ")");
  }
  it->second(o, name, value);
}

std::vector<std::string> parameter_names() {
  std::vector<std::string> names;
  for (const auto& [k, v] : setters()) names.push_back(k);
  return names;
}

LoadedScenario load_named_scenario(const std::string& name_or_path) {
  std::vector<std::filesystem::path> candidates;
  if (name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".toml")) {
    candidates.emplace_back(name_or_path);
  } else {
    const std::string file = name_or_path + ".toml";
    candidates.push_back(std::filesystem::path("scenarios") / file);
    candidates.push_back(program_dir() / ".." / ".." / "scenarios" / file);  // build/bin -> source tree
    candidates.push_back(std::filesystem::path(WMAZE_SOURCE_DIR) / "scenarios" / file);
  }
  for (const auto& c : candidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(c, ec)) {
      LoadedScenario s;
      s.path = c.lexically_normal();
      s.text = read_text(c);
      s.scenario = world::parse_scenario(s.text, s.path.string());
      return s;
    }
  }
  std::string msg = "scenario \"" + name_or_path + "\" not found (looked for:";
  for (const auto& c : candidates) msg += " " + c.lexically_normal().string();
  throw world::ScenarioError(msg + ")");
}

std::filesystem::path default_cache_dir() { return (program_dir() / ".." / "cache").lexically_normal(); }

experiment::StateFunction Prepared::state_function() const {
  return cells ? experiment::StateFunction(som.som, *cells) : experiment::StateFunction(som.som);
}

namespace {
learn::ArenaBounds bounds_of(const world::Scenario& s) {
  const world::Vec2 lo = s.min_corner();
  const world::Vec2 hi = s.max_corner();
  return {lo.x, hi.x, lo.y, hi.y};
}
}  // namespace

Prepared prepare(const RunOptions& o, const LoadedScenario& scenario) {
  Prepared p;
  p.scenario = scenario;
  SomRequest req;
  req.width = o.som_size;
  req.height = o.som_size;
  req.seed = o.seed;
  req.training.epochs = o.som_epochs;
  req.training.batch = o.som_batch;
  if (!o.no_cache) req.cache_dir = o.cache_dir.empty() ? default_cache_dir() : std::filesystem::path(o.cache_dir);
  p.som = scenario_som(scenario.scenario, scenario.text, req);
  if (o.place_cells) p.cells.emplace(bounds_of(scenario.scenario), o.cells_x, o.cells_y);
  return p;
}

experiment::ExperimentConfig make_config(const RunOptions& o, const Prepared& p) {
  const world::Scenario& s = p.scenario.scenario;
  experiment::ExperimentConfig c;
  c.seed = o.seed;
  c.trials = o.trials;
  c.training_episodes = o.training;
  c.evaluation_episodes = o.evaluation;
  c.max_moves = s.max_moves;
  c.untrained_level = o.untrained;
  c.threads = o.threads;
  c.bounds = bounds_of(s);
  const int states = p.state_function().states();
  auto& l = c.learner;
  l.kind = o.learner == "naive_q" ? experiment::LearnerKind::naive_q : experiment::LearnerKind::wmtk;
  l.critic.states = states;
  l.critic.chunks = static_cast<int>(s.actions.size());
  l.critic.coding = learn::coding_from_string(o.coding);
  l.critic.learning_rate = o.alpha;
  l.critic.lambda = o.lambda;
  l.critic.gamma = o.gamma;
  l.critic.exploration = o.epsilon;
  l.critic.initial_mean = o.mu;
  l.naive_q.states = states;
  l.naive_q.actions = static_cast<int>(s.actions.size());
  l.naive_q.learning_rate = o.alpha;
  l.naive_q.lambda = o.lambda;
  l.naive_q.gamma = o.gamma;
  l.naive_q.exploration = o.epsilon;
  l.naive_q.initial_mean = o.mu;
  l.reward.kind = o.reward == "constant" ? learn::RewardKind::constant : learn::RewardKind::original;
  l.reward.constant_goal_reward = o.goal_reward;

  experiment::StartSchedule sched;
  sched.noise.position_m = o.start_noise_m;
  sched.noise.heading_rad = o.start_noise_deg * std::numbers::pi / 180.0;
  if (o.starts == "random") {
    std::mt19937_64 rng(learn::split_seed(o.seed, learn::kSharedTrial, learn::Stream::start_set));
    sched.kind = experiment::ScheduleKind::fixed_order;
    c.training_starts = sched;
    c.evaluation_starts = sched;
    c.training_starts.starts = experiment::uniform_random_starts(c.bounds, o.random_starts, s.robot_radius_m, rng);
    c.evaluation_starts.starts = experiment::uniform_random_starts(c.bounds, o.random_starts, s.robot_radius_m, rng);
    return c;
  }
  sched.kind = o.starts == "fixed" ? experiment::ScheduleKind::fixed_order : experiment::ScheduleKind::balanced_random;
  sched.block = 100;
  for (const world::Pose& st : s.starts) sched.starts.push_back({st.x_m, st.y_m, st.heading_rad});
  c.training_starts = sched;
  c.evaluation_starts = sched;
  return c;
}

RunResult run(const RunOptions& o, const Prepared& p, const experiment::ProgressFn& progress) {
  RunResult r;
  r.config = make_config(o, p);
  const world::Scenario& s = p.scenario.scenario;
  const std::uint64_t seed = o.seed;
  const experiment::RobotFactory factory = [&s, seed](int trial) -> std::unique_ptr<experiment::Robot> {
    return std::make_unique<SimRobot>(
        s, learn::split_seed(seed, static_cast<std::uint64_t>(trial), learn::Stream::sensor_noise));
  };
  const experiment::StateFunction state_of = p.state_function();
  r.result = experiment::run_experiment(r.config, factory, state_of, progress);
  r.untrained = experiment::summarise(r.result, experiment::Phase::untrained);
  r.training = experiment::summarise(r.result, experiment::Phase::training);
  r.evaluation = experiment::summarise(r.result, experiment::Phase::evaluation);
  return r;
}

nlohmann::json run_extra(const RunOptions& o, const Prepared& p) {
  const world::Scenario& s = p.scenario.scenario;
  return {
      {"scenario",
       {{"name", s.name}, {"file", p.scenario.path.string()}, {"text", p.scenario.text}, {"assumptions", s.assumptions}}},
      {"geometric_floor", floor_json(s)},
      {"som",
       {{"width", p.som.som.width()},
        {"height", p.som.som.height()},
        {"samples", p.som.meta.samples},
        {"quantisation_error_px", p.som.meta.quantisation_error},
        {"topographic_error", p.som.meta.topographic_error},
        {"from_cache", p.som.from_cache},
        {"file", p.som.file.string()}}},
      {"options",
       {{"learner", o.learner}, {"coding", o.coding}, {"reward", o.reward}, {"starts", o.starts},
        {"place_cells", o.place_cells}, {"som_epochs", o.som_epochs}, {"som_batch", o.som_batch}}},
  };
}

std::filesystem::path run_folder(const std::string& requested, const std::string& prefix) {
  if (!requested.empty()) {
    const std::filesystem::path p(requested);
    std::error_code ec;
    for (const char* f : {"parameters.json", "episodes.csv", "summary.json"}) {
      if (std::filesystem::exists(p / f, ec)) {
        throw UsageError("--out " + requested + ": already holds results (" + f + "); nothing was overwritten");
      }
    }
    return p;
  }
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &utc);
  std::filesystem::path base = std::filesystem::path("runs") / (prefix + "-" + stamp);
  std::filesystem::path p = base;
  std::error_code ec;
  for (int i = 2; std::filesystem::exists(p, ec); ++i) p = base.string() + "-" + std::to_string(i);
  return p;
}

}  // namespace wmaze::app
