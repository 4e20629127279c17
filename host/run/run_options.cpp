// Options of a run, scenario lookup, SOM preparation, the experiment config, and the run folder's name.
#include "run/run_options.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <algorithm>
#include <map>
#include <type_traits>
#include <variant>
#include <numbers>
#include <sstream>

#include "files/lookup.hpp"
#include "learn/random.hpp"
#include "learn/wmtk_critic.hpp"
#include "sim/world/kinematics.hpp"
#include "report/report.hpp"
#include "run/sim_robot.hpp"

namespace wmaze::app {

using namespace bounds;

namespace {

// Every parameter of a run, declared once: the CLI11 options, `sweep --grid` (set_parameter) and the names in
// its errors all read this table. A new parameter is one entry here plus the code that uses it.
struct Parameter {
  enum class Kind : std::uint8_t {
    kReal,     // a double within `bounds`
    kWhole,    // an int within `bounds`
    kNatural,  // a std::uint64_t >= 0 (the seed)
    kChoice,   // a std::string out of `choices`
    kText,     // a std::string (a name or a path)
    kFlag,     // a bool: --NAME sets it (in the grid: on | off)
    kNoFlag,   // a bool: --no-NAME clears it
  };
  const char* name;  // the option without its dashes (for kNoFlag, the name after "no-")
  Kind kind;
  std::variant<double RunOptions::*, int RunOptions::*, std::uint64_t RunOptions::*, std::string RunOptions::*,
               bool RunOptions::*>
      member;
  const char* help;
  cli::Bounds bounds{};
  std::vector<std::string> choices{};
  bool grid = true;          // sweep --grid may set it
  bool show_default = true;  // --help shows the default
  bool recorded = true;      // in parameters.json ("run_options"): it can change the results
};

using K = Parameter::Kind;

const std::vector<Parameter>& parameters() {
  static const std::vector<Parameter> table = {
      {"scenario", K::kText, &RunOptions::scenario, "Scenario name (scenarios/NAME.toml) or path to a .toml file"},
      {"seed", K::kNatural, &RunOptions::seed, "Experiment seed (every random stream is split from it)"},
      {"som-size", K::kWhole, &RunOptions::som_size, "SOM width = height (nodes = size^2)", kSomSize},
      {"som-epochs", K::kWhole, &RunOptions::som_epochs, "SOM training epochs", kSomEpochs},
      {"som-batch", K::kFlag, &RunOptions::som_batch, "Batch SOM training instead of online", {}, {}, false},
      {"learner", K::kChoice, &RunOptions::learner,
       "wmtk (the thesis' WMtk critic), naive_q (textbook Q(lambda)), fmd-ac (Foster-Morris-Dayan actor-critic over "
       "place cells), fmd-coord (with their coordinate system), sr (successor representation)",
       {}, {"wmtk", "naive_q", "fmd-ac", "fmd-coord", "sr"}},
      {"sr-states", K::kChoice, &RunOptions::sr_states, "States of --learner sr: som (SOM nodes) or place-cells "
       "(the --cells-x x --cells-y grid on the pose estimate)", {}, {"som", "place-cells"}},
      {"field-sigma", K::kReal, &RunOptions::field_sigma_m, "fmd-*: place-field width (m)", kFieldMetres},
      {"field-spacing", K::kReal, &RunOptions::field_spacing_m, "fmd-*: grid step of place-field centres (m)",
       kFieldMetres},
      {"epsilon", K::kReal, &RunOptions::epsilon, "Exploration probability", kProbability},
      {"alpha", K::kReal, &RunOptions::alpha, "Learning rate", kAlpha},
      {"lambda", K::kReal, &RunOptions::lambda, "Temporal credit assignment (trace decay)", kProbability},
      {"gamma", K::kReal, &RunOptions::gamma, "Discount", kProbability},
      {"mu", K::kReal, &RunOptions::mu, "Initial mean weight", kMu},
      {"coding", K::kChoice, &RunOptions::coding, "AFV layout: state_conjunctive (390), state_conjunctive_320, chunk_conjunctive",
       {}, {"state_conjunctive", "state_conjunctive_320", "chunk_conjunctive"}},
      {"reward", K::kChoice, &RunOptions::reward, "Goal reward: original (1 + (m-n)/10) or constant", {},
       {"original", "constant"}},
      {"goal-reward", K::kReal, &RunOptions::goal_reward, "Goal reward of the constant variant", kGoalReward},
      {"trials", K::kWhole, &RunOptions::trials, "Trials (fresh weights each)", kTrials, {}, false},
      {"training", K::kWhole, &RunOptions::training, "Training episodes per trial", kTraining},
      {"evaluation", K::kWhole, &RunOptions::evaluation, "Evaluation episodes per trial (learning and exploration off)",
       kEvaluation},
      {"untrained", K::kNoFlag, &RunOptions::untrained, "Skip the evaluation with each trial's initial weights", {}, {},
       false},
      {"starts", K::kChoice, &RunOptions::starts,
       "balanced (random, each start equally often per 100), fixed (the scenario's order), random (two fixed sets of "
       "uniform random starts: training, evaluation)",
       {}, {"balanced", "fixed", "random"}},
      {"random-starts", K::kWhole, &RunOptions::random_starts, "Size of each uniform random start set (--starts random)",
       kRandomStarts},
      {"start-noise-m", K::kReal, &RunOptions::start_noise_m, "Uniform noise on start x and y, +- metres", kStartNoiseM},
      {"start-noise-deg", K::kReal, &RunOptions::start_noise_deg, "Uniform noise on start headings, +- degrees",
       kStartNoiseDeg},
      {"place-cells", K::kFlag, &RunOptions::place_cells, "State = SOM node x nearest place cell"},
      {"cells-x", K::kWhole, &RunOptions::cells_x, "Place cells across x", kCells},
      {"cells-y", K::kWhole, &RunOptions::cells_y, "Place cells across y", kCells},
      {"som-seeds", K::kWhole, &RunOptions::som_seeds,
       "Spread the trials over this many SOMs, each with its own seed, so the CIs include the SOM's variance",
       kSomSeeds, {}, false},
      {"threads", K::kWhole, &RunOptions::threads, "Threads for trials (0: all cores; results do not depend on it)",
       kThreads, {}, false, true, false},
      {"cache-dir", K::kText, &RunOptions::cache_dir, "Where trained SOMs are cached (default: build/cache)", {}, {},
       false, false, false},
      {"no-cache", K::kFlag, &RunOptions::no_cache, "Always train the SOM, write no cache", {}, {}, false, true, false},
  };
  return table;
}

const Parameter* find_parameter(const std::string& name) {
  for (const Parameter& p : parameters()) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

// The CLI11 option of one parameter, with its range or choices and (unless a flag) its default shown.
void add_option(CLI::App& cmd, RunOptions& o, const Parameter& p) {
  const std::string flag = std::string("--") + p.name;
  std::visit(
      [&](auto member) {
        auto& field = o.*member;
        using Field = std::remove_reference_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, bool>) {
          cmd.add_flag(p.kind == K::kNoFlag ? "!--no-" + std::string(p.name) : flag, field, p.help);
        } else {
          CLI::Option* opt = cmd.add_option(flag, field, p.help);
          if (p.kind == K::kReal || p.kind == K::kWhole) opt->check(cli::range(p.bounds));
          if (p.kind == K::kChoice) opt->check(CLI::IsMember(p.choices));
          if (p.show_default) opt->capture_default_str();
        }
      },
      p.member);
}

std::string one_of(const std::string& name, const std::string& v, const std::vector<std::string>& allowed) {
  for (const std::string& a : allowed) {
    if (v == a) return v;
  }
  std::string msg = name + ": must be one of";
  for (const std::string& a : allowed) msg += " " + a;
  throw std::invalid_argument(msg + ", got \"" + v + "\"");
}

}  // namespace

void add_run_options(CLI::App& cmd, RunOptions& o) {
  for (const Parameter& p : parameters()) add_option(cmd, o, p);
}

void add_run_options(CLI::App& cmd, RunOptions& o, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const Parameter* p = find_parameter(name);
    if (p == nullptr) throw std::logic_error(std::string("add_run_options: no parameter ") + name);
    add_option(cmd, o, *p);
  }
}

namespace {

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
  const Parameter* p = find_parameter(name);
  if (p == nullptr || !p->grid) {
    std::string msg = "unknown parameter \"" + name + "\" (known:";
    for (const auto& n : parameter_names()) msg += " " + n;
    throw std::invalid_argument(msg + ")");
  }
  std::visit(
      [&](auto member) {
        auto& field = o.*member;
        using Field = std::remove_reference_t<decltype(field)>;
        if constexpr (std::is_same_v<Field, bool>) {
          field = one_of(name, value, {"on", "off"}) == "on";
        } else if constexpr (std::is_same_v<Field, double>) {
          field = cli::real_in(name, value, p->bounds);
        } else if constexpr (std::is_same_v<Field, int>) {
          field = static_cast<int>(cli::whole_in(name, value, p->bounds));
        } else if constexpr (std::is_same_v<Field, std::uint64_t>) {
          field = cli::natural(name, value);
        } else {
          field = p->kind == K::kChoice ? one_of(name, value, p->choices) : value;
        }
      },
      p->member);
}

nlohmann::json run_options_json(const RunOptions& o) {
  nlohmann::json j = nlohmann::json::object();
  for (const Parameter& p : parameters()) {
    if (p.recorded) std::visit([&](auto member) { j[p.name] = o.*member; }, p.member);
  }
  return j;
}

RunOptions run_options_from_json(const nlohmann::json& j) {
  RunOptions o;
  for (const Parameter& p : parameters()) {
    if (!j.contains(p.name)) continue;
    std::visit([&](auto member) { j.at(p.name).get_to(o.*member); }, p.member);
  }
  return o;
}

std::vector<std::string> parameter_names() {
  std::vector<std::string> names;
  for (const Parameter& p : parameters()) {
    if (p.grid) names.emplace_back(p.name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path find_scenario_file(const std::string& name_or_path) {
  const files::Lookup l = files::find_scenario(name_or_path);
  if (l.found.empty()) throw world::ScenarioError("scenario \"" + name_or_path + "\" not found" + l.tried_text());
  return l.found;
}

LoadedScenario load_named_scenario(const std::string& name_or_path) {
  LoadedScenario s;
  s.path = find_scenario_file(name_or_path);
  s.text = read_text(s.path);
  s.scenario = world::parse_scenario(s.text, s.path.string());
  return s;
}

std::filesystem::path default_cache_dir() { return (program_dir() / ".." / "cache").lexically_normal(); }

experiment::StateFunction Prepared::state_function() const {
  return cells ? experiment::StateFunction(som.som, *cells) : experiment::StateFunction(som.som);
}

experiment::LearnerKind learner_kind(const std::string& name) {
  using experiment::LearnerKind;
  if (name == "naive_q") return LearnerKind::naive_q;
  if (name == "fmd-ac") return LearnerKind::fmd_ac;
  if (name == "fmd-coord") return LearnerKind::fmd_coord;
  if (name == "sr") return LearnerKind::sr;
  return LearnerKind::wmtk;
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
  l.kind = learner_kind(o.learner);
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
  const learn::ArenaBounds b = c.bounds;
  std::vector<double> turns;
  for (const auto& a : s.actions) turns.push_back(a.turn_rate_rps * s.step_s);
  l.fmd.field = {b.x_min_m, b.x_max_m, b.y_min_m, b.y_max_m, o.field_spacing_m, o.field_sigma_m};
  l.fmd.action_turns_rad = turns;
  l.fmd.model.gamma = o.gamma;
  l.sr.model.states = states;
  l.sr.model.gamma = o.gamma;
  l.sr.model.exploration = o.epsilon;
  l.sr.place_cells = o.sr_states == "place-cells";
  l.sr.cells_x = o.cells_x;
  l.sr.cells_y = o.cells_y;
  l.sr.bounds = b;
  l.sr.action_turns_rad = turns;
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
  if (o.som_seeds > 1) return run_over_soms(o, p, progress);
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
      {"run_options", run_options_json(o)},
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
