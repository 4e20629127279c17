// The thesis' stationary experiments (§4.2.1): the parameter sweeps of Tables 4.3 and 4.4, and the pairs of
// Tables 4.5-4.7, run through the journaled engine and printed beside the thesis' numbers.
#include "reproduce/stationary.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include "experiment/results.hpp"
#include "report/report.hpp"
#include "reproduce/thesis_tables.hpp"
#include "run/live_view.hpp"
#include "run/run_options.hpp"
#include "run/trial_engine.hpp"

namespace wmaze::app {

namespace {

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
  Runner(std::filesystem::path folder, TrialEngine& engine, view::LiveView* live)
      : folder_(std::move(folder)), engine_(engine), live_(live) {}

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
  TrialEngine& engine_;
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

void print_sweep_tables(const std::vector<Cell>& cells);
void print_sweep_shape(const world::Scenario& s, const std::vector<Cell>& cells);

nlohmann::json sweep(Runner& runner, const ExperimentContext& a, const world::Scenario& s, int som, const char* table,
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
  print_sweep_tables(cells);
  print_sweep_shape(s, cells);
  return {{"experiment", id}, {"cells", cells_json(cells)}};
}

// The two tables of Tables 4.3/4.4: mean evaluation moves, and the share of trials that solve every start.
void print_sweep_tables(const std::vector<Cell>& cells) {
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
}

// The shape the thesis reports, checked on our numbers.
void print_sweep_shape(const world::Scenario& s, const std::vector<Cell>& cells) {
  const auto& untrained = cells.front().result.untrained;
  print_common(s, untrained, " (thesis: ~33, where alpha 0.1 / lambda 0.95 stayed)");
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
}

nlohmann::json pair(Runner& runner, const ExperimentContext& a, const world::Scenario& s, const std::string& id,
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

Cell fixed_order_cell(const ExperimentContext& a, const std::string& slug, const std::string& label, double thesis_value) {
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

Cell place_cells_cell(const ExperimentContext& a, bool cells) {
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
}

}  // namespace

nlohmann::json reproduce_sweep_som8(const ExperimentContext& x) {
  Runner runner(x.folder, x.engine, x.live);
  return sweep(runner, x, x.scenario.scenario, 8, "Table 4.4", thesis::kTable44);
}

nlohmann::json reproduce_sweep_som20(const ExperimentContext& x) {
  Runner runner(x.folder, x.engine, x.live);
  return sweep(runner, x, x.scenario.scenario, 20, "Table 4.3", thesis::kTable43);
}

nlohmann::json reproduce_start_noise(const ExperimentContext& x) {
  Runner runner(x.folder, x.engine, x.live);
  Cell with = fixed_order_cell(x, "with-noise", "with start noise (±0.5 m, ±5 deg)", thesis::kStartNoiseWith);
  with.options.start_noise_m = 0.5;
  with.options.start_noise_deg = 5.0;
  Cell without = fixed_order_cell(x, "no-noise", "without", thesis::kStartNoiseWithout);
  return pair(runner, x, x.scenario.scenario, x.id, "Table 4.5", std::move(with), std::move(without),
              "starts in the fixed order of §4.2.1.2, 100 training + 100 evaluation episodes");
}

nlohmann::json reproduce_constant_reward(const ExperimentContext& x) {
  Runner runner(x.folder, x.engine, x.live);
  Cell constant = fixed_order_cell(x, "constant", "constant goal reward (+5)", thesis::kConstantReward);
  constant.options.reward = "constant";
  Cell original = fixed_order_cell(x, "original", "original goal reward (1 + (m-n)/10)", thesis::kOriginalReward);
  return pair(runner, x, x.scenario.scenario, x.id, "Table 4.6", std::move(constant), std::move(original),
              "starts in the fixed order, 100 training + 100 evaluation episodes");
}

nlohmann::json reproduce_place_cells(const ExperimentContext& x) {
  Runner runner(x.folder, x.engine, x.live);
  return pair(runner, x, x.scenario.scenario, x.id, "Table 4.7", place_cells_cell(x, true), place_cells_cell(x, false),
              "1,000 training + 1,000 evaluation episodes from two fixed sets of 1,000 uniform random starts");
}

}  // namespace wmaze::app
