// Journaled trials: the journal of a run folder, signals, resume, shards, and the threads (or ranks) running them.
#include "run/trial_engine.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <thread>

#include "cli/number_options.hpp"
#include "cli/numbers.hpp"
#include "cli/version.hpp"
#include "experiment/observer.hpp"
#include "run/journal.hpp"
#include "learn/random.hpp"
#include "run/progress.hpp"
#include "run/sim_robot.hpp"

namespace wmaze::app {

namespace fs = std::filesystem;

namespace journal_files {
fs::path dir(const fs::path& folder) { return folder / "journal"; }
fs::path command(const fs::path& folder) { return dir(folder) / "command.json"; }
fs::path status(const fs::path& folder) { return dir(folder) / "status.json"; }
fs::path stage(const fs::path& folder, const std::string& stage) { return dir(folder) / (stage + ".json"); }
fs::path log(const fs::path& folder, const std::string& stage) { return dir(folder) / (stage + ".log"); }
std::string program_version() { return cli::version_line("wmaze"); }
// 2: the trial records are binary (1: a line of JSON each).
std::string format() { return "wmaze-journal 2"; }
}  // namespace journal_files

namespace {

// Signals: the first asks the running trials to finish, the second stops them at their next episode, a third
// ends the process at once (the journal is a valid prefix whatever happens).
std::atomic<int> g_signals{0};
std::atomic<int> g_last_signal{0};

void on_run_signal(int signal) {
  g_last_signal.store(signal);
  const int n = g_signals.fetch_add(1) + 1;
  if (n == 1) {
    constexpr char msg[] = "\nwmaze: stopping after the running trials (signal again to stop now)\n";
    [[maybe_unused]] const auto w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  } else if (n == 2) {
    constexpr char msg[] = "\nwmaze: stopping now\n";
    [[maybe_unused]] const auto w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  } else {
    ::_exit(128 + signal);
  }
}

struct SignalGuard {
  struct sigaction old_int{};
  struct sigaction old_term{};
  SignalGuard() {
    struct sigaction sa{};
    sa.sa_handler = on_run_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
};

struct StopNow {};  // thrown out of a trial by the second signal

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return stamp;
}

std::shared_ptr<UnitExecutor>& executor_slot() {
  static std::shared_ptr<UnitExecutor> slot;
  return slot;
}

// Threads of this process.
class LocalExecutor final : public UnitExecutor {
 public:
  void execute(const std::vector<nlohmann::json>&, const std::vector<Unit>& todo, int threads,
               const std::function<void(std::size_t)>& local, const std::function<void(std::size_t, const std::string&)>&,
               const std::function<bool()>& stopping) override {
    std::atomic<std::size_t> next{0};
    std::mutex error_mutex;
    std::exception_ptr error;
    std::atomic<bool> failed{false};
    const auto worker = [&] {
      for (std::size_t i = next++; i < todo.size() && !failed && !stopping(); i = next++) {
        try {
          local(i);
        } catch (...) {
          const std::scoped_lock lock(error_mutex);
          if (!error) error = std::current_exception();
          failed = true;
        }
      }
    };
    {
      std::vector<std::jthread> pool;
      for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
      worker();
    }
    if (error) std::rethrow_exception(error);
  }
};

std::string prepared_key(const RunOptions& o) {
  return o.scenario + "|" + std::to_string(o.som_size) + "|" + std::to_string(o.som_epochs) + "|" +
         std::to_string(o.som_batch) + "|" + std::to_string(o.seed) + "|" + std::to_string(o.place_cells) + "|" +
         std::to_string(o.cells_x) + "x" + std::to_string(o.cells_y) + "|" + o.cache_dir + "|" +
         std::to_string(o.no_cache);
}

std::int64_t episodes_of(const RunOptions& o) {
  return static_cast<std::int64_t>(o.training) + static_cast<std::int64_t>(o.evaluation) * (o.untrained ? 2 : 1);
}

// One trial of a prepared cell, as run() runs each of its trials.
experiment::TrialResult run_one(const RunOptions& o, const Prepared& p, const experiment::ExperimentConfig& config,
                                const experiment::StateFunction& state, int trial,
                                const std::function<void()>& on_episode) {
  SimRobot robot(p.scenario.scenario,
                 learn::split_seed(o.seed, static_cast<std::uint64_t>(trial), learn::Stream::sensor_noise));
  experiment::TrialResult out;
  experiment::run_trial_into(config, trial, robot, state, on_episode, {}, out);
  return out;
}

// With --som-seeds N, trial t of a cell is trial t / N of the k-th (seed, SOM) pair, k = t mod N (run_over_soms);
// its records are then numbered t again.
struct UnitRun {
  RunOptions options;
  int trial = 0;
  int pair = 0;
};
UnitRun unit_run(const RunOptions& o, int trial) {
  const int n = std::min(o.som_seeds, o.trials);
  if (n <= 1) return {o, trial, 0};
  UnitRun u{o, trial / n, trial % n};
  u.options.som_seeds = 1;
  u.options.seed = som_seed(o.seed, u.pair);
  return u;
}
void number_as(experiment::TrialResult& r, int trial) {
  for (auto& e : r.episodes) e.trial = trial;
  for (auto& p : r.paths) p.trial = trial;
  for (auto& x : r.redos) x.trial = trial;
}

// Where two identities first differ, in words ("cell 3, lambda: 0.83 in the folder, 0.95 here").
std::string first_difference(const nlohmann::json& folder, const nlohmann::json& here, const std::string& where) {
  if (folder.type() != here.type()) {
    return where + ": " + folder.dump() + " in the folder, " + here.dump() + " here";
  }
  if (folder.is_object()) {
    for (const auto& [k, v] : folder.items()) {
      if (!here.contains(k)) return where + k + ": in the folder only";
      if (v != here.at(k)) return first_difference(v, here.at(k), where + k + " ");
    }
    for (const auto& [k, v] : here.items()) {
      if (!folder.contains(k)) return where + k + ": here only";
    }
  } else if (folder.is_array()) {
    if (folder.size() != here.size()) {
      return where + std::to_string(folder.size()) + " entries in the folder, " + std::to_string(here.size()) + " here";
    }
    for (std::size_t i = 0; i < folder.size(); ++i) {
      if (folder[i] != here[i]) return first_difference(folder[i], here[i], where + "[" + std::to_string(i) + "] ");
    }
  }
  std::string text = folder.dump();
  if (text.size() > 60) text = text.substr(0, 60) + "...";
  std::string mine = here.dump();
  if (mine.size() > 60) mine = mine.substr(0, 60) + "...";
  return where + ": " + text + " in the folder, " + mine + " here";
}

// The command line as given, without the options that name this process's folder and slice (a resumed or merged
// run gives its own) and --sync-interval (no result depends on it), for wmaze merge to run the command again on
// the merged journal.
nlohmann::json recorded_argv() {
  nlohmann::json argv = nlohmann::json::array();
  std::string cmdline;
  try {
    cmdline = read_file("/proc/self/cmdline");
  } catch (const std::exception&) {
    return argv;
  }
  std::vector<std::string> args;
  for (std::size_t start = 0; start < cmdline.size();) {
    const std::size_t end = cmdline.find('\0', start);
    args.push_back(cmdline.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    bool skip_value = false;
    for (const char* opt : {"--out", "--resume", "--shard", "--sync-interval"}) {
      if (a == opt) skip_value = true;
    }
    if (skip_value) {
      ++i;
      continue;
    }
    if (a.starts_with("--out=") || a.starts_with("--resume=") || a.starts_with("--shard=") ||
        a.starts_with("--sync-interval=")) {
      continue;
    }
    argv.push_back(a);
  }
  return argv;
}

}  // namespace

void add_journal_options(CLI::App& cmd, JournalOptions& j) {
  cmd.add_option("--resume", j.resume,
                 "Continue the run in FOLDER (killed or stopped); the parameters must be the same")
      ->type_name("FOLDER");
  cmd.add_option("--shard", j.shard,
                 "Run the slice K of N of the trials (K/N, 1-based), or 'slurm' for SLURM_ARRAY_TASK_ID/COUNT; "
                 "join the slices with wmaze merge")
      ->type_name("K/N");
  cmd.add_option("--sync-interval", j.sync_interval_s,
                 "Seconds between the journal's fdatasyncs at most (every trial is written at once and survives a "
                 "kill; this bounds what an OS crash or a power cut loses); 0: after every trial")
      ->check(cli::range(0.0, 3600.0))
      ->default_val(j.sync_interval_s);
  cmd.add_flag_callback("--no-journal", [&j] { j.enabled = false; },
               "No journal: the results are written at the end only (no --resume, no --shard)");
}

Shard parse_shard(const std::string& spec) {
  if (spec.empty()) return {};
  Shard s;
  if (spec == "slurm") {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    if (id == nullptr || count == nullptr) {
      throw UsageError("--shard slurm: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are not set (not an array job)");
    }
    try {
      const std::uint64_t k = cli::natural("SLURM_ARRAY_TASK_ID", id);
      const std::uint64_t n = cli::natural("SLURM_ARRAY_TASK_COUNT", count);
      const std::uint64_t first = min != nullptr ? cli::natural("SLURM_ARRAY_TASK_MIN", min) : 0;
      if (n < 1 || n > 100000 || k < first || k - first >= n) {
        throw UsageError("--shard slurm: task " + std::string(id) + " is not in an array of " + count + " from " +
                         std::to_string(first));
      }
      s.index = static_cast<int>(k - first);
      s.count = static_cast<int>(n);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--shard slurm: ") + e.what());
    }
    return s;
  }
  const auto slash = spec.find('/');
  if (slash == std::string::npos) throw UsageError("--shard " + spec + ": expected K/N (e.g. 2/4) or slurm");
  try {
    const std::uint64_t k = cli::natural("K", spec.substr(0, slash));
    const std::uint64_t n = cli::natural("N", spec.substr(slash + 1));
    if (n < 1 || n > 100000 || k < 1 || k > n) {
      throw UsageError("--shard " + spec + ": K must be in 1..N and N in 1..100000");
    }
    s.index = static_cast<int>(k - 1);
    s.count = static_cast<int>(n);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--shard " + spec + ": " + e.what());
  }
  return s;
}

fs::path journaled_folder(const JournalOptions& j, const std::string& out, const std::string& prefix) {
  if (!j.resume.empty()) {
    if (!out.empty()) throw UsageError("--resume and --out: give one (a resumed run stays in its folder)");
    std::error_code ec;
    if (!fs::exists(journal_files::command(j.resume), ec)) {
      throw UsageError("--resume " + j.resume + ": no journal there (" + journal_files::command(j.resume).string() +
                       " is missing)");
    }
    return j.resume;
  }
  if (!out.empty()) {
    std::error_code ec;
    if (fs::exists(journal_files::command(out), ec)) {
      throw UsageError("--out " + out + ": already holds a journal; continue it with --resume " + out);
    }
  }
  return run_folder(out, prefix);
}

RunStopped::RunStopped(int signal)
    : std::runtime_error(std::string("stopped by ") + (signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal") +
                         "; the finished trials are in the run folder's journal (status partial): continue with --resume"),
      signal_(signal) {}

int run_journaled(const std::function<int()>& command) {
  try {
    return command();
  } catch (const RunStopped& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "wmaze: %s\n", e.what());
    return e.exit_code();
  }
}

const Prepared& PreparedCache::get(const RunOptions& o) {
  auto& p = prepared_[prepared_key(o)];
  if (!p) {
    auto& sc = scenarios_[o.scenario];
    if (!sc) sc = std::make_unique<LoadedScenario>(load_named_scenario(o.scenario));
    p = std::make_unique<Prepared>(prepare(o, *sc));
  }
  return *p;
}

void set_unit_executor(std::shared_ptr<UnitExecutor> executor) { executor_slot() = std::move(executor); }

nlohmann::json cell_spec(const RunOptions& o) {
  nlohmann::json j = run_options_json(o);
  j["cache-dir"] = o.cache_dir;
  j["no-cache"] = o.no_cache;
  return j;
}

std::string run_unit_from_spec(const nlohmann::json& spec, int cell, int trial, PreparedCache& cache) {
  const UnitRun u = unit_run(run_options_from_json(spec), trial);
  const Prepared& p = cache.get(u.options);
  const experiment::ExperimentConfig config = make_config(u.options, p);
  experiment::TrialResult r = run_one(u.options, p, config, p.state_function(), u.trial, {});
  number_as(r, trial);
  return trial_record(cell, trial, r);
}

TrialEngine::TrialEngine(fs::path folder, JournalOptions options, std::string command)
    : folder_(std::move(folder)), options_(std::move(options)), command_(std::move(command)),
      shard_(parse_shard(options_.shard)), started_utc_(utc_now()) {
  if (!options_.enabled) {
    if (!options_.resume.empty() || sharded()) throw UsageError("--no-journal: not with --resume or --shard (they need the journal)");
    return;
  }
  const fs::path command_file = journal_files::command(folder_);
  if (!options_.resume.empty()) {
    nlohmann::json c;
    try {
      c = nlohmann::json::parse(read_file(command_file));
    } catch (const std::exception& e) {
      throw UsageError("--resume " + folder_.string() + ": " + command_file.string() + " is not a journal (" + e.what() + ")");
    }
    const auto field = [&](const char* name) { return c.value(name, nlohmann::json()).dump(); };
    if (c.value("format", "") != journal_files::format()) {
      throw UsageError("--resume " + folder_.string() + ": its journal is of format " + field("format") +
                       ", this build reads \"" + journal_files::format() + "\" only (resume it with the build that wrote it)");
    }
    if (c.value("command", "") != command_) {
      throw UsageError("--resume " + folder_.string() + ": the folder is a run of wmaze " + field("command") +
                       ", not of wmaze " + command_);
    }
    if (c.value("version", "") != journal_files::program_version()) {
      throw UsageError("--resume " + folder_.string() + ": written by " + field("version") + ", this is " +
                       journal_files::program_version() + " (results could differ: resume with the same build)");
    }
    const Shard folder_shard{c.at("shard").at("index").get<int>(), c.at("shard").at("count").get<int>()};
    if (!options_.shard.empty() && !(folder_shard == shard_)) {
      throw UsageError("--resume " + folder_.string() + ": the folder is shard " + folder_shard.text() + ", not " +
                       shard_.text());
    }
    shard_ = folder_shard;
    try {
      const nlohmann::json s = nlohmann::json::parse(read_file(journal_files::status(folder_)));
      started_utc_ = s.value("started_utc", started_utc_);
      stages_ = s.value("stages", nlohmann::json::object());
    } catch (const std::exception&) {
      // a status lost to a kill: the journal itself says what is done
    }
  } else {
    fs::create_directories(journal_files::dir(folder_));
    const nlohmann::json c = {{"format", journal_files::format()},
                              {"command", command_},
                              {"version", journal_files::program_version()},
                              {"shard", {{"index", shard_.index}, {"count", shard_.count}}},
                              {"argv", recorded_argv()}};
    write_file_durably(command_file, c.dump(2) + "\n");
  }
  write_status("running");
  static_cast<void>(g_signals.exchange(0));
}

TrialEngine::~TrialEngine() = default;

void TrialEngine::write_status(const std::string& status, const std::string& note) {
  if (!options_.enabled) return;
  nlohmann::json s = {{"status", status},
                      {"shard", shard_.text()},
                      {"stages", stages_},
                      {"started_utc", started_utc_},
                      {"updated_utc", utc_now()}};
  if (!note.empty()) s["note"] = note;
  // "running" is a progress note (a resume reads what is done from the journal, and copes with a lost status), so
  // it is not waited for; the end of a run, partial or complete, is.
  if (status == "running") {
    write_file_atomically(journal_files::status(folder_), s.dump(2) + "\n");
  } else {
    write_file_durably(journal_files::status(folder_), s.dump(2) + "\n");
  }
}

void TrialEngine::finish() {
  // The results were written without waiting for the disk, each by a rename; one sync makes them all durable
  // before the status says complete.
  std::error_code ec;
  if (options_.enabled || fs::exists(folder_, ec)) sync_filesystem(folder_);
  last_log_.reset();  // the last stage's log was in that sync too: this stops its syncer
  write_status("complete", sharded() ? "this shard's trials only: join the shards with wmaze merge" : "");
}

void TrialEngine::write_results(const fs::path& folder, const RunResult& r, const nlohmann::json& extra) {
  write_results(folder, r.config, r.result, extra);
}

void TrialEngine::write_results(const fs::path& folder, const experiment::ExperimentConfig& config,
                                const experiment::ExperimentResult& result, const nlohmann::json& extra) {
  fs::create_directories(folder);
  for (const auto& [name, text] : experiment::run_folder_files(config, result, extra)) {
    write_file_atomically(folder / name, text);
  }
}

// A stage as run_units runs it: what its results depend on, the trials of each cell and their episodes, how this
// process prepares (before the clock) and runs one trial, and the cells as another process needs them.
struct StageWork {
  nlohmann::json identity;
  std::vector<int> trials;
  std::vector<std::int64_t> episodes;  // of one trial, per cell
  std::vector<nlohmann::json> specs;   // empty: only this process's threads run the trials
  int threads = 0;                     // 0: every core
  std::function<void(const Unit&)> prepare;
  std::function<experiment::TrialResult(const Unit&, const std::function<void()>& on_episode)> run;
};

namespace {
// One cell's trials in trial order, as run_experiment puts them together.
experiment::ExperimentResult gather(TrialEngine::Trials& have, int cell, int trials) {
  experiment::ExperimentResult r;
  r.trials = trials;
  for (int t = 0; t < trials; ++t) {
    experiment::TrialResult& tr = have.at({cell, t});
    r.episodes.insert(r.episodes.end(), tr.episodes.begin(), tr.episodes.end());
    r.redos.insert(r.redos.end(), tr.redos.begin(), tr.redos.end());
    for (auto& path : tr.paths) r.paths.push_back(std::move(path));
  }
  return r;
}
}  // namespace

std::optional<std::vector<RunResult>> TrialEngine::run(const std::string& stage, const std::vector<RunOptions>& cells,
                                                       const std::string& label) {
  StageWork w;
  // What the results depend on: every cell's recorded parameters and its scenario's text.
  w.identity = {{"stage", stage}, {"cells", nlohmann::json::array()}};
  std::map<std::string, std::string> scenario_crc;
  for (const RunOptions& o : cells) {
    w.identity["cells"].push_back(run_options_json(o));
    if (!scenario_crc.contains(o.scenario)) scenario_crc[o.scenario] = crc32_hex(load_named_scenario(o.scenario).text);
    w.trials.push_back(o.trials);
    w.episodes.push_back(episodes_of(o));
    w.specs.push_back(cell_spec(o));
  }
  w.identity["scenario_crc32"] = scenario_crc;
  w.threads = cells.front().threads;
  // The cells this process runs, prepared in order (the SOMs are trained or loaded before the clock).
  struct CellRun {
    const Prepared* prepared = nullptr;
    std::optional<experiment::ExperimentConfig> config;
    std::optional<experiment::StateFunction> state;
  };
  std::map<std::pair<int, int>, CellRun> runs;  // by (cell, SOM pair)
  w.prepare = [&](const Unit& u) {
    const UnitRun ur = unit_run(cells[static_cast<std::size_t>(u.cell)], u.trial);
    CellRun& cr = runs[{u.cell, ur.pair}];
    if (cr.prepared != nullptr) return;
    cr.prepared = &cache_.get(ur.options);
    cr.config = make_config(ur.options, *cr.prepared);
    cr.state = cr.prepared->state_function();
  };
  w.run = [&](const Unit& u, const std::function<void()>& on_episode) {
    const UnitRun ur = unit_run(cells[static_cast<std::size_t>(u.cell)], u.trial);
    const CellRun& cr = runs.at({u.cell, ur.pair});
    experiment::TrialResult r = run_one(ur.options, *cr.prepared, *cr.config, *cr.state, ur.trial, on_episode);
    number_as(r, u.trial);
    return r;
  };
  std::optional<Trials> have = run_units(stage, w, label);
  if (!have) return std::nullopt;
  std::vector<RunResult> results;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const RunOptions& o = cells[c];
    RunResult r;
    r.config = make_config(o, cache_.get(o));
    r.result = gather(*have, static_cast<int>(c), o.trials);
    r.untrained = experiment::summarise(r.result, experiment::Phase::untrained);
    r.training = experiment::summarise(r.result, experiment::Phase::training);
    r.evaluation = experiment::summarise(r.result, experiment::Phase::evaluation);
    results.push_back(std::move(r));
  }
  return results;
}

std::optional<std::vector<experiment::ExperimentResult>> TrialEngine::run_experiments(
    const std::string& stage, const std::vector<ExperimentCell>& cells, const std::string& label) {
  StageWork w;
  w.identity = {{"stage", stage}, {"cells", nlohmann::json::array()}};
  for (const ExperimentCell& c : cells) {
    nlohmann::json id = c.identity;
    id["trials"] = c.config.trials;
    id["config"] = experiment::to_json(c.config);
    nlohmann::json paths = nlohmann::json::array();
    for (const experiment::PathRequest& p : c.config.record_paths) paths.push_back({p.trial, p.phase, p.episode});
    id["record_paths"] = paths;
    id["episode_redos"] = c.config.episode_redos;
    w.identity["cells"].push_back(id);
    w.trials.push_back(c.config.trials);
    w.episodes.push_back(static_cast<std::int64_t>(c.config.training_episodes) +
                         static_cast<std::int64_t>(c.config.evaluation_episodes) * (c.config.untrained_level ? 2 : 1));
  }
  w.threads = cells.front().config.threads;
  w.run = [&](const Unit& u, const std::function<void()>& on_episode) {
    const ExperimentCell& c = cells[static_cast<std::size_t>(u.cell)];
    const std::unique_ptr<experiment::Robot> robot = c.robot(u.trial);
    if (!robot) throw std::runtime_error("experiment: the robot factory returned no robot for trial " + std::to_string(u.trial));
    experiment::TrialResult r;
    experiment::run_trial_into(c.config, u.trial, *robot, c.state, on_episode, {}, r);
    return r;
  };
  std::optional<Trials> have = run_units(stage, w, label);
  if (!have) return std::nullopt;
  std::vector<experiment::ExperimentResult> results;
  for (std::size_t c = 0; c < cells.size(); ++c) results.push_back(gather(*have, static_cast<int>(c), cells[c].config.trials));
  return results;
}

// The units of a stage this shard owns: the ones still to run, and the episodes done and to do (for the bar).
struct UnitPlan {
  std::vector<Unit> todo;
  std::int64_t shard_units = 0;
  std::int64_t total_episodes = 0;
  std::int64_t done_episodes = 0;
  [[nodiscard]] std::int64_t done_before() const { return shard_units - static_cast<std::int64_t>(todo.size()); }
};

std::unique_ptr<JournalLog> TrialEngine::open_stage(const std::string& stage, const StageWork& work, std::size_t units,
                                                    Trials& have) {
  const fs::path stage_file = journal_files::stage(folder_, stage);
  const fs::path log_file = journal_files::log(folder_, stage);
  std::error_code ec;
  if (fs::exists(stage_file, ec)) {
    const nlohmann::json before = nlohmann::json::parse(read_file(stage_file)).at("identity");
    if (before != work.identity) {
      throw UsageError("--resume " + folder_.string() + ": other parameters than the folder's (" +
                       first_difference(before, work.identity, stage + " ") + ")");
    }
  } else {
    write_file_durably(stage_file, nlohmann::json{{"identity", work.identity}, {"trials_total", units}}.dump(2) + "\n");
  }
  std::size_t dropped = 0;
  for (const std::string& payload : JournalLog::read_valid(log_file, true, &dropped)) {
    TrialRecord r = read_trial_record(payload);
    if (r.cell >= static_cast<int>(work.trials.size()) || r.trial >= work.trials[static_cast<std::size_t>(r.cell)]) {
      throw UsageError(log_file.string() + ": a record of cell " + std::to_string(r.cell) + ", trial " +
                       std::to_string(r.trial) + " that this run does not have");
    }
    have.emplace(std::pair{r.cell, r.trial}, std::move(r.result));
  }
  if (dropped > 0) {
    std::fprintf(stderr, "wmaze: %s: cut %zu bytes of a record the stopped run did not finish\n",
                 log_file.string().c_str(), dropped);
  }
  return std::make_unique<JournalLog>(log_file,
                                      std::chrono::milliseconds(std::llround(1000.0 * options_.sync_interval_s)));
}

std::int64_t TrialEngine::run_planned(const StageWork& work, const std::string& label, const UnitPlan& plan,
                                      Trials& have, JournalLog* log) {
  const std::vector<Unit>& todo = plan.todo;
  const auto& executor = executor_slot();
  const bool remote = executor != nullptr && !work.specs.empty();
  if (work.prepare) {
    for (const Unit& u : todo) work.prepare(u);
  }
  const auto episodes_of_unit = [&](const Unit& u) { return work.episodes[static_cast<std::size_t>(u.cell)]; };
  ProgressBar bar(label, "trials");
  bar.restart(plan.done_before());
  std::mutex progress_mutex;
  std::atomic<std::int64_t> running_episodes{0};
  std::int64_t finished = plan.done_before();
  std::int64_t finished_episodes = plan.done_episodes;
  const auto show = [&] {
    const double f = static_cast<double>(finished_episodes + running_episodes.load()) /
                     static_cast<double>(std::max<std::int64_t>(1, plan.total_episodes));
    bar.update(finished, plan.shard_units, std::min(1.0, f));
  };
  const std::function<void()> on_episode = [&] {
    if (g_signals.load() >= 2) throw StopNow{};
    ++running_episodes;
    const std::unique_lock lock(progress_mutex, std::try_to_lock);
    if (lock.owns_lock()) show();
  };
  std::mutex have_mutex;
  const auto keep = [&](const Unit& u, experiment::TrialResult r, const std::string* record) {
    // The record is made outside the lock; only the map, the journal and the bar are shared. The record is in
    // the journal (the page cache) before the bar counts it.
    thread_local std::string made;  // this thread's buffer, kept from trial to trial
    if (log != nullptr && record == nullptr) {
      trial_record(u.cell, u.trial, r, made);
      record = &made;
    }
    {
      const std::scoped_lock lock(have_mutex);
      have.emplace(std::pair{u.cell, u.trial}, std::move(r));
      if (log != nullptr) log->append(*record);
    }
    const std::scoped_lock lock(progress_mutex);
    ++finished;
    finished_episodes += episodes_of_unit(u);
    show();
  };
  const auto local = [&](std::size_t i) {
    const Unit& u = todo[i];
    experiment::TrialResult r;
    experiment::set_observed_unit({u.cell, u.trial});  // for the live view: which trial of which cell this is
    try {
      r = work.run(u, on_episode);
    } catch (const StopNow&) {
      experiment::set_observed_unit({});
      return;  // the second signal: this trial is dropped, the journal keeps the finished ones
    }
    experiment::set_observed_unit({});
    running_episodes -= episodes_of_unit(u);
    keep(u, std::move(r), nullptr);
  };
  const auto done = [&](std::size_t i, const std::string& record) {
    const Unit& u = todo[i];
    TrialRecord r = read_trial_record(record);
    if (r.cell != u.cell || r.trial != u.trial) {
      throw std::runtime_error("journal: a record of cell " + std::to_string(r.cell) + " trial " +
                               std::to_string(r.trial) + " came back for cell " + std::to_string(u.cell) + " trial " +
                               std::to_string(u.trial));
    }
    keep(u, std::move(r.result), &record);
  };
  const int hw = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  const int wanted = work.threads > 0 ? work.threads : hw;
  const int threads = std::clamp(wanted, 1, static_cast<int>(todo.size()));
  const auto stopping = [] { return g_signals.load() > 0; };
  if (remote) {
    executor->execute(work.specs, todo, threads, local, done, stopping);
  } else {
    LocalExecutor().execute(work.specs, todo, threads, local, done, stopping);
  }
  bar.finish();
  return finished;
}

std::optional<TrialEngine::Trials> TrialEngine::run_units(const std::string& stage, const StageWork& work,
                                                          const std::string& label) {
  const SignalGuard signals;
  // Every unit in order; this shard's; the ones already journaled.
  std::vector<Unit> all;
  for (std::size_t c = 0; c < work.trials.size(); ++c) {
    for (int t = 0; t < work.trials[c]; ++t) all.push_back({static_cast<int>(c), t});
  }
  Trials have;
  std::unique_ptr<JournalLog> log;
  if (options_.enabled) log = open_stage(stage, work, all.size(), have);
  UnitPlan plan;
  for (std::size_t u = 0; u < all.size(); ++u) {
    if (static_cast<int>(u % static_cast<std::size_t>(shard_.count)) != shard_.index) continue;
    ++plan.shard_units;
    const std::int64_t e = work.episodes[static_cast<std::size_t>(all[u].cell)];
    plan.total_episodes += e;
    if (have.contains({all[u].cell, all[u].trial})) {
      plan.done_episodes += e;
    } else {
      plan.todo.push_back(all[u]);
    }
  }
  stages_[stage] = {{"trials_total", all.size()}, {"trials_in_shard", plan.shard_units},
                    {"trials_done", plan.done_before()}};
  write_status("running");
  if (!plan.todo.empty() && g_signals.load() == 0) {
    stages_[stage]["trials_done"] = run_planned(work, label, plan, have, log.get());
  }
  if (g_signals.load() > 0) {
    if (log) log->sync();  // every record on the disk before the status says partial
    write_status("partial", "stopped by a signal; continue with --resume");
    throw RunStopped(g_last_signal.load());
  }
  // The last records reach the disk with the syncer's next round, or in finish() at the latest, while the results
  // are made: not waited for here. (The previous stage's log, long synced by then, is closed.)
  if (log) last_log_ = std::move(log);
  write_status("running");
  if (have.size() < all.size()) return std::nullopt;
  return have;
}

}  // namespace wmaze::app
