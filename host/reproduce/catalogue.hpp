// The experiment catalogue of `wmaze reproduce`: every id and group, declared once, with the function that runs
// it. The command's allowed values, its help, `--list`, what `all` runs, the unknown-id error and the dispatch are
// all read from here: a new experiment is one entry plus its function.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run/run_options.hpp"
#include "view/live.hpp"

namespace wmaze::app {

class TrialEngine;

// What an experiment runs with.
struct ExperimentContext {
  std::string id;                   // the experiment's id
  int trials = 0;                   // per cell; 0: the experiment's own (the thesis') count
  const RunOptions& base;           // --scenario, --seed, --threads, --coding, --mu, the SOM cache
  const LoadedScenario& scenario;   // --scenario's, loaded
  std::filesystem::path folder;     // where it writes: the run folder (lab: see CatalogueEntry::own_folder)
  TrialEngine& engine;              // the run folder's journal: every trial goes through it
  view::LiveView* live = nullptr;   // the view that shows each stage (nullptr: none)
  bool sil = false;                 // lab-*: also over the SIL links
};

// Runs the experiment, prints its report and writes its files under ctx.folder; returns its tables (the entry of
// tables.json), or null when the engine holds only a shard of the trials (nothing to report yet).
using ExperimentFn = nlohmann::json (*)(const ExperimentContext& ctx);

struct CatalogueEntry {
  std::string id;
  std::string group;   // stationary | nonstationary | models | lab; "group" for an entry that names a group
  std::string thesis;  // where in the thesis (a table or section), or "beyond the thesis"
  std::string title;
  std::string work;    // what it runs at its default trials (cells x trials x episodes)
  ExperimentFn run = nullptr;  // null for a group
  bool journaled = true;       // --resume and --shard cover it (the models' runs are not journaled)
  bool own_scenario = false;   // runs on its own scenario, not --scenario's (the pool tasks, the lab arena)
  bool own_folder = false;     // writes tables.json itself, into the run folder (alone) or folder/<id> (in a group)
};

// The experiments in the order `all` runs them, then the lab ones, then the groups.
[[nodiscard]] const std::vector<CatalogueEntry>& catalogue();
[[nodiscard]] const CatalogueEntry* find_in_catalogue(const std::string& id);
// The experiment ids an id stands for: itself, or a group's members (`all`: stationary and nonstationary, in
// order; the lab experiments run on their own). Empty for an unknown id.
[[nodiscard]] std::vector<std::string> experiments_of(const std::string& id);
// The ids of one group, in catalogue order.
[[nodiscard]] std::vector<std::string> ids_in_group(const std::string& group);
// Every id and group name, for the option's allowed values.
[[nodiscard]] std::vector<std::string> catalogue_names();
// "unknown experiment "X" (known: ...)".
[[nodiscard]] std::string unknown_experiment(const std::string& id);
// `reproduce --list`: the catalogue as a table, or with json as an array (id, group, thesis, title, work, runs,
// and the last measured wall time of each id when `times` has one).
void print_catalogue(bool json, const nlohmann::json& times);

}  // namespace wmaze::app
