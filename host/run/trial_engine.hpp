// Journaled runs of many trials (train, sweep, reproduce): the trials of every cell run in parallel, each written
// to the run folder's journal as it finishes, so that the folder is always complete or a valid prefix. A signal
// stops the run cleanly, --resume continues it, --shard K/N runs a deterministic slice (wmaze merge joins the
// slices), and wmaze-mpi hands the trials to MPI ranks. Whatever happened, one seed gives the same results
// byte for byte (docs/cluster.md).
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "run/run_options.hpp"

namespace wmaze::app {

// The options every journaled command takes.
struct JournalOptions {
  std::string resume;  // --resume FOLDER
  std::string shard;   // --shard K/N, or "slurm" (SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT)
  bool enabled = true;  // false (--no-journal): results written at the end only; --resume and --shard need one
  // How often the journal is fdatasync'd at most (the records are written at once either way); 0: after every
  // trial. What an OS crash or a power cut can cost, never a killed process (docs/cluster.md §2).
  double sync_interval_s = 1.0;
};
void add_journal_options(CLI::App& cmd, JournalOptions& j);

// A slice of the trials: unit u (cells x trials in order, trials fastest) belongs to shard u % count.
struct Shard {
  int index = 0;  // 0-based; printed 1-based as "K/N"
  int count = 1;
  [[nodiscard]] std::string text() const { return std::to_string(index + 1) + "/" + std::to_string(count); }
  [[nodiscard]] bool operator==(const Shard&) const = default;
};
// "K/N" with 1 <= K <= N, or "slurm" from the array job's environment; throws UsageError naming the option.
[[nodiscard]] Shard parse_shard(const std::string& spec);

// The run folder of a journaled command: --resume FOLDER (which must hold a journal), else a fresh folder as
// run_folder makes it (refusing one that holds results or a journal). Throws UsageError.
[[nodiscard]] std::filesystem::path journaled_folder(const JournalOptions& j, const std::string& out,
                                                     const std::string& prefix);

// SIGINT or SIGTERM stopped the run: the journal holds every finished trial, the status says partial.
class RunStopped : public std::runtime_error {
 public:
  explicit RunStopped(int signal);
  [[nodiscard]] int exit_code() const { return 128 + signal_; }

 private:
  int signal_;
};
// Runs a journaled command: a RunStopped becomes its message on stderr and the exit code 128 + signal.
int run_journaled(const std::function<int()>& command);

// SOMs and place cells, prepared once per distinct setting.
class PreparedCache {
 public:
  const Prepared& get(const RunOptions& o);

 private:
  std::map<std::string, std::unique_ptr<LoadedScenario>> scenarios_;
  std::map<std::string, std::unique_ptr<Prepared>> prepared_;
};

// One trial of one cell.
struct Unit {
  int cell = 0;
  int trial = 0;
};

// Who runs the trials: threads here (the default), or MPI ranks (wmaze-mpi installs its own).
class UnitExecutor {
 public:
  virtual ~UnitExecutor() = default;
  // Runs the units of `todo`: `local(i)` runs todo[i] in this process and keeps its result; `done(i, record)`
  // takes the journal record of one another process ran. Both may be called from any thread. Stops handing out
  // units once `stopping()`. `cells[c]` describes cell c for another process (cell_spec).
  virtual void execute(const std::vector<nlohmann::json>& cells, const std::vector<Unit>& todo, int threads,
                       const std::function<void(std::size_t)>& local,
                       const std::function<void(std::size_t, const std::string&)>& done,
                       const std::function<bool()>& stopping) = 0;
};
void set_unit_executor(std::shared_ptr<UnitExecutor> executor);

// A cell as another process needs it to run one of its trials; and that run, returning the journal record.
[[nodiscard]] nlohmann::json cell_spec(const RunOptions& o);
[[nodiscard]] std::string run_unit_from_spec(const nlohmann::json& spec, int cell, int trial, PreparedCache& cache);

// A cell given as an experiment rather than as run options (the moving-platform, MLP and lab ids of reproduce):
// its config, the robot of each trial, the state function, and what else its results depend on (`identity`: the
// run options it was made from, the scenario's checksum, the kind of robot...), which a resume must match.
struct ExperimentCell {
  experiment::ExperimentConfig config;
  experiment::RobotFactory robot;
  experiment::StateFunction state;
  nlohmann::json identity = nlohmann::json::object();
};

struct StageWork;
struct UnitPlan;
class JournalLog;

class TrialEngine {
 public:
  using Trials = std::map<std::pair<int, int>, experiment::TrialResult>;  // by (cell, trial)

  // `command` names the command in the journal ("train", "sweep", "reproduce"); a resumed folder must be of the
  // same command and program version.
  TrialEngine(std::filesystem::path folder, JournalOptions options, std::string command);
  TrialEngine(const TrialEngine&) = delete;
  TrialEngine& operator=(const TrialEngine&) = delete;
  ~TrialEngine();

  // Runs the trials of `cells` (cell c has cells[c].trials trials) that this shard owns and the journal does not
  // hold, journaling each as it finishes. Returns every cell's result once the journal holds all of them; nullopt
  // when it holds only this shard's. Throws RunStopped after a signal, UsageError when a resumed stage was run
  // with other parameters.
  std::optional<std::vector<RunResult>> run(const std::string& stage, const std::vector<RunOptions>& cells,
                                            const std::string& label);
  // The same for cells given as experiments, on this process's threads (config.threads of the first cell; a
  // remote executor is not used: another process could not make their robots): every cell's result as
  // run_experiment gives it, once the journal holds all of them; nullopt when it holds only this shard's.
  std::optional<std::vector<experiment::ExperimentResult>> run_experiments(const std::string& stage,
                                                                           const std::vector<ExperimentCell>& cells,
                                                                           const std::string& label);
  [[nodiscard]] const Prepared& prepared(const RunOptions& o) { return cache_.get(o); }
  [[nodiscard]] bool sharded() const { return shard_.count > 1; }
  [[nodiscard]] const Shard& shard() const { return shard_; }
  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }
  // The whole command is done: the status says complete (or, for a shard, that its part is).
  void finish();
  // Writes a run folder's files, each replaced atomically (a resumed run rewrites them); finish() makes them durable.
  static void write_results(const std::filesystem::path& folder, const RunResult& r, const nlohmann::json& extra);
  static void write_results(const std::filesystem::path& folder, const experiment::ExperimentConfig& config,
                            const experiment::ExperimentResult& result, const nlohmann::json& extra);

 private:
  std::optional<Trials> run_units(const std::string& stage, const StageWork& work, const std::string& label);
  // run_units' parts: the stage's journal (checked against the resumed folder's, its records read into `have`),
  // then the trials this process runs, each kept (and journaled) as it finishes; returns how many are done.
  std::unique_ptr<JournalLog> open_stage(const std::string& stage, const StageWork& work, std::size_t units,
                                         Trials& have);
  std::int64_t run_planned(const StageWork& work, const std::string& label, const UnitPlan& plan, Trials& have,
                           JournalLog* log);
  void write_status(const std::string& status, const std::string& note = "");
  std::filesystem::path folder_;
  JournalOptions options_;
  std::string command_;
  Shard shard_;
  PreparedCache cache_;
  nlohmann::json stages_ = nlohmann::json::object();
  std::string started_utc_;
  std::unique_ptr<JournalLog> last_log_;  // of the last finished stage, open (and syncing) until finish()
};

// The journal's layout, for wmaze merge.
namespace journal_files {
[[nodiscard]] std::filesystem::path dir(const std::filesystem::path& folder);
[[nodiscard]] std::filesystem::path command(const std::filesystem::path& folder);  // command.json
[[nodiscard]] std::filesystem::path status(const std::filesystem::path& folder);   // status.json (timestamps)
[[nodiscard]] std::filesystem::path stage(const std::filesystem::path& folder, const std::string& stage);  // STAGE.json
[[nodiscard]] std::filesystem::path log(const std::filesystem::path& folder, const std::string& stage);    // STAGE.log
[[nodiscard]] std::string program_version();
[[nodiscard]] std::string format();  // command.json's "format": the layout of the journal, its records' form
}  // namespace journal_files

}  // namespace wmaze::app
