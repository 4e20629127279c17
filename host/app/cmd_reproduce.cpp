// `wmaze reproduce ID`: the thesis' stationary experiments (§4.2.1), our numbers beside Tables 4.3-4.7.
#include <algorithm>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "reproduce_models.hpp"
#include "catalogue.hpp"
#include "cli/number_options.hpp"
#include "commands.hpp"
#include "lab_reproduce.hpp"
#include "experiment/results.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "reproduce_nonstationary.hpp"
#include "journal.hpp"
#include "live_view.hpp"
#include "run_options.hpp"
#include "trial_engine.hpp"
#include "thesis_tables.hpp"

namespace wmaze::app {

namespace {

struct ReproduceArgs {
  std::string id;
  int trials = 0;  // 0: as the thesis
  RunOptions base;
  std::string out;
  bool sil = false;  // lab-*: also over the SIL links
  bool list = false;  // --list: print the catalogue
  bool json = false;
  JournalOptions journal;
  view::ViewOptions view;
};

struct Cell {
  std::string slug;  // folder name
  std::string label;
  RunOptions options;
  double thesis = 0.0;
  RunResult result;
};

// Runs the cells of one experiment through the journaled engine (their trials in parallel, each journaled as it
// finishes), one SOM per distinct SOM setting, and writes their run folders.
class Runner {
 public:
  Runner(std::filesystem::path folder, const JournalOptions& journal, view::LiveView* live)
      : folder_(std::move(folder)), engine_(folder_, journal, "reproduce"), live_(live) {}

  // False when this process holds only a shard of the trials (nothing to print yet).
  bool run_cells(std::vector<Cell>& cells, const std::string& title) {
    std::vector<RunOptions> options;
    for (const Cell& c : cells) options.push_back(c.options);
    if (live_ != nullptr && !cells.empty()) show_stage(cells, title);
    const auto results = engine_.run(title, options, "  " + title);
    if (!results) return false;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      Cell& c = cells[i];
      c.result = (*results)[i];
      TrialEngine::write_results(folder_ / title / c.slug, c.result, run_extra(c.options, engine_.prepared(c.options)));
    }
    return true;
  }
  TrialEngine& engine() { return engine_; }

 private:
  // The view shows this stage's trials: the first cell's scenario and SOM (the cells of a stage share them but
  // for place-cells, whose two cells have SOMs of 4x4 and 8x8).
  void show_stage(const std::vector<Cell>& cells, const std::string& title) {
    const Prepared& p = engine_.prepared(cells.front().options);
    const world::Scenario& s = p.scenario.scenario;
    view::RunInfo info = live_run_info(cells.front().options, s, "reproduce " + title);
    int trials = 0;
    for (const Cell& c : cells) trials += c.options.trials;
    info.command = "wmaze reproduce " + title + ": " + std::to_string(cells.size()) + " cell(s), " +
                   std::to_string(trials) + " trials; SOM and node map of cell 0 (" + cells.front().label + ")";
    info.trials = trials;
    info.extra["cells"] = nlohmann::json::array();
    for (const Cell& c : cells) info.extra["cells"].push_back(c.label);
    live_->stage(s, &p.som.som, info);
  }

  std::filesystem::path folder_;
  TrialEngine engine_;
  view::LiveView* live_;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Pads to `width` characters (not bytes: the ± sign takes two).
std::string pad(std::string s, std::size_t width) {
  std::size_t chars = 0;
  for (unsigned char ch : s) chars += (ch & 0xC0U) != 0x80U ? 1 : 0;
  if (chars < width) s.append(width - chars, ' ');
  return s;
}

nlohmann::json cells_json(const std::vector<Cell>& cells) {
  nlohmann::json j = nlohmann::json::array();
  for (const Cell& c : cells) {
    nlohmann::json e = {{"cell", c.slug}, {"label", c.label}, {"thesis", c.thesis}};
    if (c.result.evaluation) e["evaluation"] = experiment::to_json(*c.result.evaluation);
    if (c.result.untrained) e["untrained"] = experiment::to_json(*c.result.untrained);
    j.push_back(e);
  }
  return j;
}

void print_common(const world::Scenario& s, const std::optional<experiment::PhaseSummary>& untrained,
                  const std::string& untrained_note) {
  if (untrained) {
    std::printf("  untrained level (initial weights): %s, not found %s%s\n", moves_with_ci(*untrained).c_str(),
                not_found(*untrained).c_str(), untrained_note.c_str());
  }
  std::printf("  geometric floor: %s\n", floor_text(s).c_str());
}

nlohmann::json sweep(Runner& runner, const ReproduceArgs& a, const world::Scenario& s, int som, const char* table,
                     const thesis::SweepTable& ref) {
  std::vector<Cell> cells;
  const int trials = a.trials > 0 ? a.trials : 25;
  for (std::size_t e = 0; e < 2; ++e) {
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t l = 0; l < 6; ++l) {
        Cell c;
        c.options = a.base;
        c.options.som_size = som;
        c.options.trials = trials;
        c.options.training = 100;
        c.options.evaluation = 100;
        c.options.starts = "balanced";
        c.options.epsilon = thesis::kExplorations[e];
        c.options.alpha = thesis::kLearningRates[r];
        c.options.lambda = thesis::kLambdas[l];
        c.options.untrained = cells.empty();  // the same initial weights in every cell: measure them once
        c.thesis = ref[e][r][l];
        c.slug = "eps" + fmt("%.2f", c.options.epsilon) + "-alpha" + fmt("%g", c.options.alpha) + "-lambda" +
                 fmt("%.2f", c.options.lambda);
        c.label = c.slug;
        cells.push_back(std::move(c));
      }
    }
  }
  const std::string id = "sweep-som" + std::to_string(som);
  std::printf("%s: %dx%d SOM, %d trials x (100 training + 100 evaluation), balanced random starts; vs %s\n", id.c_str(),
              som, som, trials, table);
  if (!runner.run_cells(cells, id)) return nullptr;
  std::printf("  mean evaluation moves: ours ±95%% CI (thesis)\n");
  for (std::size_t e = 0; e < 2; ++e) {
    std::printf("\n  exploration %-5.2f", thesis::kExplorations[e]);
    for (double l : thesis::kLambdas) std::printf(" lambda %-9.2f", l);
    std::printf("\n");
    for (std::size_t r = 0; r < 3; ++r) {
      std::printf("  alpha %-11g", thesis::kLearningRates[r]);
      for (std::size_t l = 0; l < 6; ++l) {
        const Cell& c = cells[e * 18 + r * 6 + l];
        std::printf(" %s", pad(moves_pm(*c.result.evaluation) + " (" + fmt("%.1f", c.thesis) + ")", 16).c_str());
      }
      std::printf("\n");
    }
  }
  std::printf("\n  trials solving every start (%%), same layout:\n");
  for (std::size_t e = 0; e < 2; ++e) {
    for (std::size_t r = 0; r < 3; ++r) {
      std::printf("  eps %.2f alpha %-7g", thesis::kExplorations[e], thesis::kLearningRates[r]);
      for (std::size_t l = 0; l < 6; ++l) {
        std::printf(" %-16.0f", 100.0 * cells[e * 18 + r * 6 + l].result.evaluation->solved_all_share);
      }
      std::printf("\n");
    }
  }
  std::printf("\n");
  const auto& untrained = cells.front().result.untrained;
  print_common(s, untrained, " (thesis: ~33, where alpha 0.1 / lambda 0.95 stayed)");
  // The shape the thesis reports, checked on our numbers.
  for (std::size_t e = 0; e < 2; ++e) {
    const Cell* worst = nullptr;
    for (std::size_t l = 0; l < 6; ++l) {
      const Cell& c = cells[e * 18 + 2 * 6 + l];
      if (worst == nullptr || c.result.evaluation->mean_moves > worst->result.evaluation->mean_moves) worst = &c;
    }
    const Cell& unstable = cells[e * 18 + 2 * 6 + 5];
    int learned = 0;
    for (std::size_t k = 0; k < 18; ++k) {
      const auto& ev = *cells[e * 18 + k].result.evaluation;
      if (untrained && ev.ci95_high < untrained->ci95_low) ++learned;
    }
    const double small_lo = cells[e * 18 + 0].result.evaluation->mean_moves;
    const double small_hi = cells[e * 18 + 5].result.evaluation->mean_moves;
    std::printf("  exploration %.2f: %d/18 cells well below untrained (CI apart); worst of the alpha 0.1 row: lambda %.2f"
                " (%.1f); alpha 0.1 / lambda 0.95 at %.0f%% of the untrained level; alpha 0.001: lambda 0.95 %.1f vs 0.70 %.1f\n",
                thesis::kExplorations[e], learned, worst->options.lambda, worst->result.evaluation->mean_moves,
                untrained ? 100.0 * unstable.result.evaluation->mean_moves / untrained->mean_moves : 0.0, small_hi,
                small_lo);
  }
  return {{"experiment", id}, {"cells", cells_json(cells)}};
}

nlohmann::json pair(Runner& runner, const ReproduceArgs& a, const world::Scenario& s, const std::string& id,
                    const char* table, Cell with, Cell without, const std::string& setup) {
  std::vector<Cell> cells{std::move(with), std::move(without)};
  std::printf("%s: %s; vs %s\n", id.c_str(), setup.c_str(), table);
  if (!runner.run_cells(cells, id)) return nullptr;
  for (const Cell& c : cells) {
    std::printf("  %-38s %-22s not found %-10s trials solving all %3.0f%%   thesis %.2f\n", c.label.c_str(),
                moves_with_ci(*c.result.evaluation).c_str(), not_found(*c.result.evaluation).c_str(),
                100.0 * c.result.evaluation->solved_all_share, c.thesis);
  }
  const double d = cells[0].result.evaluation->mean_moves - cells[1].result.evaluation->mean_moves;
  std::printf("  difference (first - second): ours %+.2f, thesis %+.2f\n", d, cells[0].thesis - cells[1].thesis);
  if (cells[0].options.starts == "random") {
    if (cells[0].result.untrained) {
      std::printf("  untrained level (initial weights): %s, not found %s\n",
                  moves_with_ci(*cells[0].result.untrained).c_str(), not_found(*cells[0].result.untrained).c_str());
    }
    std::printf("  geometric floor: %.2f moves on average over the %zu evaluation starts (no learner does better)\n",
                floor_mean_over(s, cells[0].result.config.evaluation_starts.starts),
                cells[0].result.config.evaluation_starts.starts.size());
  } else {
    print_common(s, cells[0].result.untrained, "");
  }
  (void)a;
  return {{"experiment", id}, {"cells", cells_json(cells)}};
}

Cell fixed_order_cell(const ReproduceArgs& a, const std::string& slug, const std::string& label, double thesis_value) {
  Cell c;
  c.options = a.base;
  c.options.trials = a.trials > 0 ? a.trials : 25;
  c.options.training = 100;
  c.options.evaluation = 100;
  c.options.starts = "fixed";
  c.slug = slug;
  c.label = label;
  c.thesis = thesis_value;
  return c;
}

// `reproduce --list`: the catalogue as a table (or, with --json, as an array).
int list_catalogue(bool json) {
  if (json) {
    nlohmann::json j = nlohmann::json::array();
    for (const CatalogueEntry& e : catalogue()) {
      j.push_back({{"id", e.id}, {"group", e.group}, {"thesis", e.thesis}, {"title", e.title}, {"work", e.work},
                   {"runs", experiments_of(e.id)}});
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%-26s %-14s %-18s %s\n", "id", "group", "thesis", "what (work at the default trials)");
  for (const CatalogueEntry& e : catalogue()) {
    if (e.group == "group") {
      std::string members;
      for (const std::string& id : experiments_of(e.id)) members += " " + id;
      std::printf("%-26s %-14s %-18s %s:%s\n", e.id.c_str(), "(group)", e.thesis.c_str(), e.title.c_str(), members.c_str());
    } else {
      std::printf("%-26s %-14s %-18s %s (%s)\n", e.id.c_str(), e.group.c_str(), e.thesis.c_str(), e.title.c_str(),
                  e.work.c_str());
    }
  }
  return 0;
}

int reproduce(const ReproduceArgs& a);

// --json: the report goes to stderr while the experiments run, then their tables.json (what every run writes)
// to stdout, so that stdout is one JSON document.
int reproduce_as_json(const ReproduceArgs& a) {
  ReproduceArgs b = a;
  b.json = false;
  if (a.journal.resume.empty()) b.out = journaled_folder(a.journal, a.out, "reproduce-" + a.id).string();
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  const auto restore = [saved] {
    std::fflush(stdout);
    ::dup2(saved, STDOUT_FILENO);
    ::close(saved);
  };
  int code = 0;
  try {
    code = reproduce(b);
  } catch (...) {
    restore();
    throw;
  }
  restore();
  if (code != 0) return code;
  const auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
  };
  const std::filesystem::path folder(a.journal.resume.empty() ? b.out : a.journal.resume);
  if (!std::filesystem::exists(folder / "tables.json")) {  // a shard: its trials only
    std::printf("%s\n", nlohmann::json{{"folder", folder.string()}, {"shard", a.journal.shard}}.dump(2).c_str());
    return 0;
  }
  nlohmann::json out;
  if (a.id == "lab") {
    out = nlohmann::json::array();
    for (const std::string& id : experiments_of(a.id)) out.push_back(read(folder / id / "tables.json"));
  } else {
    out = read(folder / "tables.json");
  }
  std::printf("%s\n", nlohmann::json{{"folder", folder.string()}, {"tables", out}}.dump(2).c_str());
  return 0;
}

int reproduce(const ReproduceArgs& a) {
  if (a.list) return list_catalogue(a.json);
  if (a.json) return reproduce_as_json(a);
  if (a.id.empty()) throw UsageError("reproduce: name an experiment or a group (--list shows them)");
  std::vector<std::string> ids = experiments_of(a.id);
  if (ids.empty()) throw UsageError("reproduce: " + unknown_experiment(a.id));
  if (a.sil && a.id != "lab" && !is_lab_experiment(a.id)) {
    throw UsageError("--sil: only for lab-single-corner and lab-four-corner");
  }
  if (a.sil && (!a.journal.resume.empty() || !a.journal.shard.empty())) {
    throw UsageError("--sil: the trials over the SIL links run one after another in one wmaze-sim process, outside "
                     "the journal; --resume and --shard are for the runs without --sil");
  }
  const std::unique_ptr<view::LiveView> live =
      start_staged_view(a.view, load_named_scenario(a.base.scenario).scenario, "wmaze reproduce " + a.id);
  if (a.id == "lab" || is_lab_experiment(a.id)) {
    const std::filesystem::path folder = journaled_folder(a.journal, a.out, "reproduce-" + a.id);
    TrialEngine engine(folder, a.journal, "reproduce");
    int code = 0;
    for (const std::string& id : ids) {
      code = std::max(code, reproduce_lab(id, a.trials, a.base, a.id == "lab" ? folder / id : folder, a.sil, engine,
                                          live.get()));
    }
    engine.finish();
    if (live) live->finish();
    if (engine.sharded()) {
      std::printf("shard %s done: its trials are in %s; join the shards with wmaze merge\n",
                  engine.shard().text().c_str(), folder.string().c_str());
    }
    return code;
  }
  if (!a.journal.resume.empty() || !a.journal.shard.empty()) {
    for (const std::string& id : ids) {
      if (is_models_id(id)) {
        throw UsageError("reproduce " + a.id + ": --resume and --shard cover the stationary, moving-platform and lab "
                         "experiments, not " + id + " (the models' runs are not journaled)");
      }
    }
  }
  const LoadedScenario scenario = load_named_scenario(a.base.scenario);
  const world::Scenario& s = scenario.scenario;
  const std::filesystem::path folder = journaled_folder(a.journal, a.out, "reproduce-" + a.id);
  Runner runner(folder, a.journal, live.get());
  nlohmann::json all = nlohmann::json::array();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  // The pool tasks have their own scenario (printed by them); every other id runs on this one.
  const bool pool_only = std::all_of(ids.begin(), ids.end(), [](const std::string& id) {
    return id == "fmd-reference" || id == "fmd-dmp";
  });
  if (!pool_only) {
    std::printf("scenario %s (%s), seed %llu; its assumptions (also in each parameters.json):\n", s.name.c_str(),
                scenario.path.string().c_str(), static_cast<unsigned long long>(a.base.seed));
    for (const std::string& line : s.assumptions) std::printf("  - %s\n", line.c_str());
    std::printf("\n");
  }
  for (const std::string& id : ids) {
    const auto c0 = std::chrono::steady_clock::now();
    if (id == "sweep-som8") {
      all.push_back(sweep(runner, a, s, 8, "Table 4.4", thesis::kTable44));
    } else if (id == "sweep-som20") {
      all.push_back(sweep(runner, a, s, 20, "Table 4.3", thesis::kTable43));
    } else if (id == "start-noise") {
      Cell with = fixed_order_cell(a, "with-noise", "with start noise (±0.5 m, ±5 deg)", thesis::kStartNoiseWith);
      with.options.start_noise_m = 0.5;
      with.options.start_noise_deg = 5.0;
      Cell without = fixed_order_cell(a, "no-noise", "without", thesis::kStartNoiseWithout);
      all.push_back(pair(runner, a, s, id, "Table 4.5", std::move(with), std::move(without),
                         "starts in the fixed order of §4.2.1.2, 100 training + 100 evaluation episodes"));
    } else if (id == "constant-reward") {
      Cell constant = fixed_order_cell(a, "constant", "constant goal reward (+5)", thesis::kConstantReward);
      constant.options.reward = "constant";
      Cell original = fixed_order_cell(a, "original", "original goal reward (1 + (m-n)/10)", thesis::kOriginalReward);
      all.push_back(pair(runner, a, s, id, "Table 4.6", std::move(constant), std::move(original),
                         "starts in the fixed order, 100 training + 100 evaluation episodes"));
    } else if (id == "place-cells") {
      auto make = [&](bool cells) {
        Cell c;
        c.options = a.base;
        c.options.trials = a.trials > 0 ? a.trials : 8;
        c.options.training = 1000;
        c.options.evaluation = 1000;
        c.options.starts = "random";
        c.options.random_starts = 1000;
        c.options.place_cells = cells;
        c.options.cells_x = 4;
        c.options.cells_y = 5;
        c.options.som_size = cells ? 4 : 8;
        c.slug = cells ? "som4-place-cells" : "som8";
        c.label = cells ? "4x4 SOM x 20 place cells (320 states)" : "8x8 SOM alone (64 states)";
        c.thesis = cells ? thesis::kPlaceCellsWith : thesis::kPlaceCellsWithout;
        return c;
      };
      all.push_back(pair(runner, a, s, id, "Table 4.7", make(true), make(false),
                         "1,000 training + 1,000 evaluation episodes from two fixed sets of 1,000 uniform random starts"));
    } else if (is_models_id(id)) {
      if (live) live->unobserved(s, "wmaze reproduce " + id + ": not shown in the view (the pool tasks and model comparisons are not)");
      all.push_back(reproduce_models(id, a.trials, a.base, scenario, folder));
    } else if (is_nonstationary_id(id)) {
      all.push_back(reproduce_nonstationary(id, a.trials, a.base, scenario, folder, runner.engine(), live.get()));
    } else {
      throw UsageError("reproduce: " + unknown_experiment(id));
    }
    std::printf("  wall time %.1f s\n\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
  }
  if (live) live->finish();
  if (runner.engine().sharded()) {
    runner.engine().finish();
    std::printf("shard %s done: its trials are in %s; join the shards with wmaze merge\n",
                runner.engine().shard().text().c_str(), folder.string().c_str());
    return 0;
  }
  std::filesystem::create_directories(folder);
  write_file_atomically(folder / "tables.json", all.dump(2) + "\n");
  runner.engine().finish();
  // CPU time of all threads too: on a shared machine the wall time says little about the program.
  std::printf("total wall time %.1f s, CPU time %.1f s; run folder: %s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC, folder.string().c_str());
  return 0;
}

}  // namespace

void add_reproduce_command(CLI::App& app, std::function<int()>& run_fn) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "Run an experiment of the thesis (or a group of them) and print ours beside its table or figures");
  std::string ids_help = "An experiment or a group (--list describes each):";
  for (const std::string& n : catalogue_names()) ids_help += " " + n;
  cmd->add_option("id", args->id, ids_help)->check(CLI::IsMember(catalogue_names()));
  cmd->add_flag("--list", args->list, "List the experiments and groups: thesis reference, what each runs");
  cmd->add_flag("--json", args->json,
                "Print the results (the run folder's tables.json) as JSON on stdout, the report on stderr; with --list, "
                "the catalogue");
  cmd->add_option("--trials", args->trials, "Trials per cell (default: as the thesis, 25; place-cells 8)")
      ->check(cli::range(1, 100000));
  add_run_options(*cmd, args->base, {"scenario", "seed", "threads", "coding", "mu", "som-epochs", "cache-dir", "no-cache"});
  cmd->add_option("--out", args->out, "Run folder (default: runs/reproduce-ID-<UTC time>)");
  cmd->add_flag("--sil", args->sil,
                "lab-*: also run the rendered-camera trials over the SIL links (wmaze-sim's ptys and camera socket)");
  add_journal_options(*cmd, args->journal);
  view::add_view_options(*cmd, args->view);
  cmd->callback([args, &run_fn] { run_fn = [args] { return run_journaled([args] { return reproduce(*args); }); }; });
}

}  // namespace wmaze::app
