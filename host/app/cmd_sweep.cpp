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
#include "run/sweep_grid.hpp"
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

// One grid point's result, as sweep.json and --json have it.
nlohmann::json point_json(const std::vector<Axis>& axes, const GridPoint& pt, const world::Scenario& sc, const RunResult& r) {
  nlohmann::json row = {{"point", pt.slug}, {"floor", floor_json(sc)}};
  for (std::size_t k = 0; k < axes.size(); ++k) row[axes[k].name] = pt.values[k];
  if (r.evaluation) row["evaluation"] = experiment::to_json(*r.evaluation);
  if (r.untrained) row["untrained"] = experiment::to_json(*r.untrained);
  return row;
}

// The table: a column per axis, then the evaluation, the untrained evaluation and the floor.
void print_sweep(const std::vector<Axis>& axes, const std::vector<GridPoint>& grid, const std::vector<RunResult>& results,
                 const std::vector<double>& floors) {
  std::vector<int> widths;
  for (const Axis& ax : axes) {
    std::size_t w = ax.name.size();
    for (const std::string& v : ax.values) w = std::max(w, v.size());
    widths.push_back(static_cast<int>(w + 2));
  }
  for (std::size_t k = 0; k < axes.size(); ++k) std::printf("%-*s", widths[k], axes[k].name.c_str());
  std::printf("%-22s %-10s %-8s %-22s %s\n", "moves [95% CI]", "not found", "solved", "untrained", "floor");
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const RunResult& r = results[i];
    for (std::size_t k = 0; k < axes.size(); ++k) std::printf("%-*s", widths[k], grid[i].values[k].c_str());
    std::printf("%-22s %-10s %-8s %-22s %.2f\n", moves_with_ci(*r.evaluation).c_str(), not_found(*r.evaluation).c_str(),
                (std::to_string(static_cast<int>(100.0 * r.evaluation->solved_all_share + 0.5)) + "%").c_str(),
                r.untrained ? moves_with_ci(*r.untrained).c_str() : "-", floors[i]);
  }
}

// The grid run (journaled; a shard runs its slice and stops), its results written, then the table or the JSON.
int sweep(const SweepArgs& a) {
  const std::vector<Axis> axes = parse_grid(a.grid);
  if (axes.empty()) throw UsageError("sweep: give at least one --grid NAME=V1,V2,...");
  const std::filesystem::path folder = journaled_folder(a.journal, a.out, "sweep");
  const std::vector<GridPoint> grid = expand_grid(a.base, axes);
  std::vector<RunOptions> cells;
  for (const GridPoint& pt : grid) cells.push_back(pt.options);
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
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> floors;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const Prepared& p = engine.prepared(grid[i].options);
    TrialEngine::write_results(folder / grid[i].slug, (*results)[i], run_extra(grid[i].options, p));
    rows.push_back(point_json(axes, grid[i], p.scenario.scenario, (*results)[i]));
    floors.push_back(world::floor_mean_moves(p.scenario.scenario));
  }
  std::filesystem::create_directories(folder);
  write_file_atomically(folder / "sweep.json", rows.dump(2) + "\n");
  engine.finish();
  if (a.json) {
    cli::print_json(rows);
  } else {
    print_sweep(axes, grid, *results, floors);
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
