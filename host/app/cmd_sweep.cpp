// `wmaze sweep`: any grid over the run parameters (--grid NAME=V1,V2,...), one row per grid point.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/output.hpp"
#include "commands.hpp"
#include "experiment/results.hpp"
#include "report/report.hpp"
#include "run/journal.hpp"
#include "run/run_options.hpp"
#include "run/trial_engine.hpp"
#include "sim/world/kinematics.hpp"

namespace wmaze::app {

namespace {

struct SweepArgs {
  RunOptions base;
  std::vector<std::string> grid;
  std::string out;
  bool json = false;
  JournalOptions journal;
};

struct Axis {
  std::string name;
  std::vector<std::string> values;
};

std::vector<Axis> parse_grid(const std::vector<std::string>& specs) {
  std::vector<Axis> axes;
  for (const std::string& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
      throw UsageError("--grid " + spec + ": expected NAME=V1,V2,...");
    }
    Axis a{spec.substr(0, eq), {}};
    std::stringstream vs(spec.substr(eq + 1));
    for (std::string v; std::getline(vs, v, ',');) {
      if (v.empty()) throw UsageError("--grid " + spec + ": empty value");
      a.values.push_back(v);
    }
    RunOptions probe;
    for (const std::string& v : a.values) {
      try {
        set_parameter(probe, a.name, v);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--grid: ") + e.what());
      }
    }
    axes.push_back(std::move(a));
  }
  return axes;
}

int sweep(const SweepArgs& a) {
  const std::vector<Axis> axes = parse_grid(a.grid);
  if (axes.empty()) throw UsageError("sweep: give at least one --grid NAME=V1,V2,...");
  std::size_t points = 1;
  for (const Axis& ax : axes) points *= ax.values.size();
  const std::filesystem::path folder = journaled_folder(a.journal, a.out, "sweep");
  // The grid points, the last axis varying fastest; each is one cell of the journaled run.
  std::vector<RunOptions> cells;
  std::vector<std::string> slugs;
  std::vector<std::vector<std::string>> values_of;
  for (std::size_t i = 0; i < points; ++i) {
    RunOptions o = a.base;
    std::size_t rest = i;
    std::string slug;
    std::vector<std::string> values;
    for (auto ax = axes.rbegin(); ax != axes.rend(); ++ax) {
      const std::string& v = ax->values[rest % ax->values.size()];
      rest /= ax->values.size();
      set_parameter(o, ax->name, v);
      values.insert(values.begin(), v);
    }
    for (std::size_t k = 0; k < axes.size(); ++k) slug += (k ? "-" : "") + axes[k].name + values[k];
    cells.push_back(o);
    slugs.push_back(slug);
    values_of.push_back(values);
  }
  TrialEngine engine(folder, a.journal, "sweep");
  const auto results = engine.run("cells", cells, "  sweep");
  if (!results) {
    engine.finish();
    if (a.json) {
      cli::print_json({{"shard", engine.shard().text()}, {"run_folder", folder.string()}});
    } else {
      std::printf("shard %s done: its trials are in %s; join the shards with wmaze merge\n",
                  engine.shard().text().c_str(), folder.string().c_str());
    }
    return 0;
  }
  std::vector<int> widths;
  for (const Axis& ax : axes) {
    std::size_t w = ax.name.size();
    for (const std::string& v : ax.values) w = std::max(w, v.size());
    widths.push_back(static_cast<int>(w + 2));
  }
  if (!a.json) {
    for (std::size_t k = 0; k < axes.size(); ++k) std::printf("%-*s", widths[k], axes[k].name.c_str());
    std::printf("%-22s %-10s %-8s %-22s %s\n", "moves [95% CI]", "not found", "solved", "untrained", "floor");
  }
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < points; ++i) {
    const RunOptions& o = cells[i];
    const Prepared& p = engine.prepared(o);
    const world::Scenario& sc = p.scenario.scenario;
    const RunResult& r = (*results)[i];
    const std::vector<std::string>& values = values_of[i];
    TrialEngine::write_results(folder / slugs[i], r, run_extra(o, p));
    nlohmann::json row = {{"point", slugs[i]}, {"floor", floor_json(sc)}};
    for (std::size_t k = 0; k < axes.size(); ++k) row[axes[k].name] = values[k];
    if (r.evaluation) row["evaluation"] = experiment::to_json(*r.evaluation);
    if (r.untrained) row["untrained"] = experiment::to_json(*r.untrained);
    rows.push_back(row);
    if (!a.json) {
      for (std::size_t k = 0; k < values.size(); ++k) std::printf("%-*s", widths[k], values[k].c_str());
      std::printf("%-22s %-10s %-8s %-22s %.2f\n", moves_with_ci(*r.evaluation).c_str(), not_found(*r.evaluation).c_str(),
                  (std::to_string(static_cast<int>(100.0 * r.evaluation->solved_all_share + 0.5)) + "%").c_str(),
                  r.untrained ? moves_with_ci(*r.untrained).c_str() : "-", world::floor_mean_moves(sc));
    }
  }
  std::filesystem::create_directories(folder);
  write_file_atomically(folder / "sweep.json", rows.dump(2) + "\n");
  engine.finish();
  if (a.json) {
    cli::print_json(rows);
  } else {
    std::printf("run folder: %s\n", folder.string().c_str());
  }
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, std::function<int()>& run_fn) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a grid over any parameters (--grid NAME=V1,V2,...)");
  add_run_options(*cmd, args->base);
  std::string names;
  for (const auto& n : parameter_names()) names += " " + n;
  cmd->add_option("--grid", args->grid, "NAME=V1,V2,... (repeatable); names:" + names)->required();
  cmd->add_option("--out", args->out, "Run folder (default: runs/sweep-<UTC time>)");
  cmd->add_flag("--json", args->json, "Print the rows as JSON");
  add_journal_options(*cmd, args->journal);
  cmd->callback([args, &run_fn] { run_fn = [args] { return run_journaled([args] { return sweep(*args); }); }; });
}

}  // namespace wmaze::app
