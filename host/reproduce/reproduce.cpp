// `wmaze reproduce ID`: the catalogue's experiments, one after another, through one journaled run folder.
#include "reproduce/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>

#include "reproduce/catalogue.hpp"
#include "run/journal.hpp"
#include "run/live_view.hpp"

namespace wmaze::app {

namespace {

std::filesystem::path times_file(const RunOptions& o) {
  return (o.cache_dir.empty() ? default_cache_dir() : std::filesystem::path(o.cache_dir)) / "reproduce-times.json";
}

// Keeps the id's wall time for `--list` (not with --no-cache: that run leaves nothing behind).
void record_time(const RunOptions& o, const std::string& id, int trials, double wall_s) {
  if (o.no_cache) return;
  nlohmann::json times = measured_times(o);
  char when[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  times[id] = {{"wall_s", wall_s}, {"trials", trials}, {"threads", o.threads}, {"when", when}};
  std::error_code ec;
  std::filesystem::create_directories(times_file(o).parent_path(), ec);
  try {
    write_file_atomically(times_file(o), times.dump(2) + "\n");
  } catch (const std::exception&) {
    // A read-only cache folder costs the --list column, not the run.
  }
}

// The checks that depend on which ids run; UsageError for the first that fails.
void check_request(const ReproduceRequest& a, const std::vector<const CatalogueEntry*>& entries) {
  const bool all_lab = std::all_of(entries.begin(), entries.end(), [](const CatalogueEntry* e) { return e->group == "lab"; });
  if (a.sil && !all_lab) throw UsageError("--sil: only for lab-single-corner and lab-four-corner");
  const bool journal_options = !a.journal.resume.empty() || !a.journal.shard.empty();
  if (a.sil && journal_options) {
    throw UsageError("--sil: the trials over the SIL links run one after another in one wmaze-sim process, outside "
                     "the journal; --resume and --shard are for the runs without --sil");
  }
  if (!journal_options) return;
  for (const CatalogueEntry* e : entries) {
    if (!e->journaled) {
      throw UsageError("reproduce " + a.id + ": --resume and --shard cover the stationary, moving-platform and lab "
                       "experiments, not " + e->id + " (the models' runs are not journaled)");
    }
  }
}

void print_scenario(const ReproduceRequest& a, const LoadedScenario& scenario) {
  const world::Scenario& s = scenario.scenario;
  std::printf("scenario %s (%s), seed %llu; its assumptions (also in each parameters.json):\n", s.name.c_str(),
              scenario.path.string().c_str(), static_cast<unsigned long long>(a.base.seed));
  for (const std::string& line : s.assumptions) std::printf("  - %s\n", line.c_str());
  std::printf("\n");
}

}  // namespace

nlohmann::json measured_times(const RunOptions& o) {
  std::ifstream in(times_file(o));
  if (!in) return nlohmann::json::object();
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() ? j : nlohmann::json::object();
}

int run_reproduce(const ReproduceRequest& a) {
  if (a.id.empty()) throw UsageError("reproduce: name an experiment or a group (--list shows them)");
  const std::vector<std::string> ids = experiments_of(a.id);
  if (ids.empty()) throw UsageError("reproduce: " + unknown_experiment(a.id));
  std::vector<const CatalogueEntry*> entries;
  for (const std::string& id : ids) entries.push_back(find_in_catalogue(id));
  check_request(a, entries);
  const LoadedScenario scenario = load_named_scenario(a.base.scenario);
  const std::unique_ptr<view::LiveView> live = start_staged_view(a.view, scenario.scenario, "wmaze reproduce " + a.id);
  const std::filesystem::path folder = journaled_folder(a.journal, a.out, "reproduce-" + a.id);
  TrialEngine engine(folder, a.journal, "reproduce");
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  // The pool tasks and the lab experiments have their own scenario (printed by them); the others run on this one.
  if (!std::all_of(entries.begin(), entries.end(), [](const CatalogueEntry* e) { return e->own_scenario; })) {
    print_scenario(a, scenario);
  }
  nlohmann::json tables = nlohmann::json::array();
  bool any_tables = false;  // an id that reports into the run folder's tables.json
  for (const CatalogueEntry* e : entries) {
    const auto c0 = std::chrono::steady_clock::now();
    // An experiment with its own tables.json writes it into the run folder, or folder/<id> in a group.
    const std::filesystem::path where = e->own_folder && a.id != e->id ? folder / e->id : folder;
    const ExperimentContext ctx{e->id, a.trials, a.base, scenario, where, engine, live.get(), a.sil};
    nlohmann::json result = e->run(ctx);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    if (!result.is_null()) record_time(a.base, e->id, a.trials, wall_s);
    if (e->own_folder) continue;
    any_tables = true;
    tables.push_back(std::move(result));
    std::printf("  wall time %.1f s\n\n", wall_s);
  }
  if (live) live->finish();
  if (engine.sharded()) {
    engine.finish();
    std::printf("shard %s done: its trials are in %s; join the shards with wmaze merge\n", engine.shard().text().c_str(),
                folder.string().c_str());
    return 0;
  }
  if (!any_tables) {
    engine.finish();
    return 0;
  }
  std::filesystem::create_directories(folder);
  write_file_atomically(folder / "tables.json", tables.dump(2) + "\n");
  engine.finish();
  // CPU time of all threads too: on a shared machine the wall time says little about the program.
  std::printf("total wall time %.1f s, CPU time %.1f s; run folder: %s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC, folder.string().c_str());
  return 0;
}

}  // namespace wmaze::app
