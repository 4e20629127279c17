// The field's models side by side: FMD on its pool tasks, and WMtk, FMD and SR on the thesis' tasks.
#include "reproduce/models.hpp"

#include <fmt/format.h>

#include <cmath>
#include <chrono>
#include <cstdio>
#include <fstream>

#include "experiment/pool.hpp"
#include "experiment/results.hpp"
#include "reproduce/nonstationary.hpp"
#include "report/plot.hpp"
#include "run/progress.hpp"
#include "report/report.hpp"
#include "run/sim_robot.hpp"
#include "report/verdict.hpp"

namespace wmaze::app {

namespace {

using experiment::mean_ci;
using experiment::MeanCi;

std::string text(const MeanCi& m) { return fmt::format("{:.1f} [{:.1f}, {:.1f}]", m.mean, m.low, m.high); }
nlohmann::json to_json(const MeanCi& m) {
  return {{"mean", m.mean}, {"ci95_low", m.low}, {"ci95_high", m.high}, {"n", m.n}};
}

// The project's one verdict rule (verdict.hpp, docs/verdicts.md).
constexpr const char* kRule = kVerdictRule;
bool apart_below(const MeanCi& a, const MeanCi& b) { return ci_below({a.mean, a.low, a.high}, {b.mean, b.low, b.high}); }

void verdict(const std::string& claim, bool agrees, const std::string& ours) {
  print_verdict("paper", claim, agrees ? Agreement::agrees : Agreement::disagrees, ours);
}

struct PoolModel {
  std::string slug;
  bool coordinates;
};
const std::vector<PoolModel> kPoolModels = {{"fmd-ac", false}, {"fmd-coord", true}};

// Per-rat mean latency of `trial` (0-based; -1: all trials of the day) over days [first, last] (1-based).
std::vector<double> per_rat(const experiment::PoolResult& r, int first, int last, int trial) {
  std::vector<double> out;
  for (int rat = 0; rat < r.rats; ++rat) {
    double sum = 0.0;
    int n = 0;
    for (int d = first - 1; d < last; ++d) {
      for (int k = 0; k < r.trials_per_day; ++k) {
        if (trial >= 0 && k != trial) continue;
        sum += r.latency(rat, d, k);
        ++n;
      }
    }
    out.push_back(sum / n);
  }
  return out;
}

void write_pool_folder(const std::filesystem::path& dir, const experiment::PoolConfig& c,
                       const experiment::PoolResult& r, const std::filesystem::path& scenario_file) {
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "latencies.csv");
    csv << "rat,day,trial,platform,latency_s\n";
    for (int rat = 0; rat < r.rats; ++rat) {
      for (int d = 0; d < r.days; ++d) {
        for (int k = 0; k < r.trials_per_day; ++k) {
          csv << rat << ',' << d + 1 << ',' << k + 1 << ',' << r.platform[static_cast<std::size_t>(rat * r.days + d)]
              << ',' << fmt::format("{:.1f}", r.latency(rat, d, k)) << '\n';
        }
      }
    }
  }
  const learn::FmdParams& m = c.model;
  const nlohmann::json params = {
      {"task", c.task == experiment::PoolTask::dmp ? "dmp" : "reference"},
      {"rats", c.rats},
      {"seed", c.seed},
      {"scenario", {{"file", scenario_file.string()}, {"name", c.scenario.name}, {"assumptions", c.scenario.assumptions}}},
      {"model",
       {{"learner", m.coordinates ? "fmd-coord" : "fmd-ac"}, {"directions", m.directions}, {"gamma", m.gamma},
        {"critic_rate", m.critic_rate}, {"actor_rate", m.actor_rate}, {"softmax_factor", m.softmax_factor},
        {"coord_rate", m.coord_rate}, {"coord_lambda", m.coord_lambda}}},
      {"place_cells",
       {{"sigma_m", c.scenario.field.sigma_m}, {"spacing_m", c.scenario.field.spacing_m},
        {"cutoff_sigmas", c.scenario.field.cutoff_sigmas}}}};
  std::ofstream(dir / "parameters.json") << params.dump(2) << '\n';
}

// Latency per day and trial for one model, the table printed and returned.
nlohmann::json print_latencies(const std::string& label, const experiment::PoolResult& r) {
  std::printf("  %s: escape latency (s), mean [95%% CI] over %d rats\n", label.c_str(), r.rats);
  std::printf("    %-4s", "day");
  for (int k = 0; k < r.trials_per_day; ++k) std::printf(" %-20s", fmt::format("trial {}", k + 1).c_str());
  std::printf(" %s\n", "day mean");
  nlohmann::json days = nlohmann::json::array();
  for (int d = 1; d <= r.days; ++d) {
    std::printf("    %-4d", d);
    nlohmann::json trials = nlohmann::json::array();
    for (int k = 0; k < r.trials_per_day; ++k) {
      const MeanCi m = mean_ci(per_rat(r, d, d, k));
      std::printf(" %-20s", text(m).c_str());
      trials.push_back(to_json(m));
    }
    const MeanCi all = mean_ci(per_rat(r, d, d, -1));
    std::printf(" %s\n", text(all).c_str());
    days.push_back({{"day", d}, {"trials", trials}, {"day_mean", to_json(all)}});
  }
  return days;
}

nlohmann::json fmd_task(const std::string& id, int trials, const RunOptions& base, const std::filesystem::path& folder) {
  const std::filesystem::path file = find_scenario_file("fmd_pool");
  experiment::PoolConfig c;
  try {
    c.scenario = experiment::load_pool_scenario(file);
  } catch (const std::runtime_error& e) {
    throw world::ScenarioError(e.what());
  }
  c.task = id == "fmd-dmp" ? experiment::PoolTask::dmp : experiment::PoolTask::reference;
  c.rats = trials > 0 ? trials : 20;
  c.seed = base.seed;
  c.threads = base.threads;
  const bool dmp = c.task == experiment::PoolTask::dmp;
  const int days = dmp ? c.scenario.dmp_days : c.scenario.reference_days;
  std::printf("%s: Foster, Morris & Dayan (2000) %s on their pool (%s: radius %.2f m, platform %.2f m, %d days x %d "
              "trials, time-out %.0f s), %d simulated rats\n",
              id.c_str(), dmp ? "delayed matching-to-place (a new platform every day)" : "reference memory task",
              file.string().c_str(), c.scenario.radius_m, c.scenario.platform_radius_m, days,
              c.scenario.trials_per_day, c.scenario.timeout_s, c.rats);
  std::printf("  the paper's values: its figures could not be read here (the full text was not available); the "
              "claims below are its abstract's, checked with %s\n", kRule);
  nlohmann::json models = nlohmann::json::array();
  std::vector<experiment::PoolResult> results;
  for (const PoolModel& pm : kPoolModels) {
    c.model = learn::FmdParams{};
    c.model.coordinates = pm.coordinates;
    const auto t0 = std::chrono::steady_clock::now();
    results.push_back(experiment::run_pool(c));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const experiment::PoolResult& r = results.back();
    write_pool_folder(folder / id / pm.slug, c, r, file);
    std::printf("\n");
    nlohmann::json table = print_latencies(pm.slug, r);
    std::printf("    (%lld steps in %.1f s)\n", static_cast<long long>(r.steps), s);
    models.push_back({{"learner", pm.slug}, {"days", table}, {"folder", (folder / id / pm.slug).string()}});
  }
  std::printf("\n");
  nlohmann::json verdicts = nlohmann::json::array();
  const auto say = [&](const std::string& claim, bool agrees, const std::string& ours) {
    verdict(claim, agrees, ours);
    verdicts.push_back({{"claim", claim}, {"ours", ours}, {"agrees", agrees}, {"rule", kRule}});
  };
  const int late_first = std::max(1, days - 2);
  if (dmp) {
    for (std::size_t m = 0; m < kPoolModels.size(); ++m) {
      const MeanCi t1 = mean_ci(per_rat(results[m], late_first, days, 0));
      const MeanCi t2 = mean_ci(per_rat(results[m], late_first, days, 1));
      const std::string ours = fmt::format("days {}-{}: trial 1 {} s, trial 2 {} s", late_first, days, text(t1), text(t2));
      if (kPoolModels[m].coordinates) {
        say("fmd-coord: one-trial learning, trial 2 far below trial 1 in late days", apart_below(t2, t1), ours);
      } else {
        say("fmd-ac: no one-trial learning, trial 2 not below trial 1", !apart_below(t2, t1), ours);
      }
    }
  } else {
    const int moved = c.scenario.reference_move_day;
    const int before = moved > 0 ? moved - 1 : days;
    const MeanCi first = mean_ci(per_rat(results[0], 1, 1, -1));
    const MeanCi last = mean_ci(per_rat(results[0], before, before, -1));
    say("fmd-ac learns the reference memory task: latencies fall over days", apart_below(last, first),
        fmt::format("day 1 {} s, day {} {} s", text(first), before, text(last)));
    if (moved > 0) {
      const MeanCi after = mean_ci(per_rat(results[0], moved, moved, -1));
      say("fmd-ac is inflexible: after the platform moves, latencies rise", apart_below(last, after),
          fmt::format("day {} {} s, day {} (moved) {} s", before, text(last), moved, text(after)));
    }
  }
  return {{"experiment", id}, {"rule", kRule}, {"models", models}, {"verdicts", verdicts}};
}

// ---- models-compare ----

struct CompareModel {
  std::string slug;
  std::string label;
  std::string learner;
  std::string sr_states = "som";
  bool forgetting = false;
};

const std::vector<CompareModel> kCompareModels = {
    {"wmtk", "WMtk critic (thesis)", "wmtk"},
    {"wmtk-forgetting", "WMtk critic + forgetting", "wmtk", "som", true},
    {"fmd-ac", "FMD actor-critic", "fmd-ac"},
    {"fmd-coord", "FMD + coordinates", "fmd-coord"},
    {"sr-som", "SR over SOM nodes", "sr", "som"},
    {"sr-place", "SR over place cells", "sr", "place-cells"},
};

learn::NonStationaryParams forgetting_params(bool on) {
  learn::NonStationaryParams p;
  p.method = on ? learn::Adaptation::forgetting : learn::Adaptation::none;
  return p;
}

RunOptions compare_options(const RunOptions& base, const CompareModel& m) {
  RunOptions o = base;
  o.learner = m.learner;
  o.sr_states = m.sr_states;
  if (m.sr_states == "place-cells") {
    o.cells_x = 16;
    o.cells_y = 20;
  }
  return o;
}

std::string rec_text(int e) { return e < 0 ? std::string("never") : std::to_string(e); }

// One learner on the stationary task (balanced starts, 100 training + 100 evaluation episodes), into
// folder/<slug>/stationary; its evaluation summary.
experiment::PhaseSummary compare_stationary(const CompareModel& m, const RunOptions& base, const LoadedScenario& scenario,
                                            const std::filesystem::path& folder, int trials) {
  RunOptions o = compare_options(base, m);
  o.trials = trials;
  o.training = 100;
  o.evaluation = 100;
  o.untrained = false;
  const Prepared p = prepare(o, scenario);
  experiment::ExperimentConfig cfg = make_config(o, p);
  cfg.learner.nonstationary = forgetting_params(m.forgetting);
  const world::Scenario& s = scenario.scenario;
  const std::uint64_t seed = o.seed;
  const experiment::RobotFactory factory = [&s, seed](int trial) -> std::unique_ptr<experiment::Robot> {
    return std::make_unique<SimRobot>(
        s, learn::split_seed(seed, static_cast<std::uint64_t>(trial), learn::Stream::sensor_noise));
  };
  ProgressBar bar("  " + m.slug + " stationary");
  const experiment::ExperimentResult r = experiment::run_experiment(
      cfg, factory, p.state_function(), [&](const experiment::Progress& pr) { bar.update(pr.episodes_done, pr.episodes_total); });
  bar.finish();
  experiment::write_run_folder(folder / m.slug / "stationary", cfg, r, run_extra(o, p));
  return *experiment::summarise(r, experiment::Phase::evaluation);
}

// One learner on one moving-platform schedule, into folder/<slug>; appends its smoothed curve and its cells of
// the markdown row, prints its line and returns its JSON.
nlohmann::json compare_schedule(const CompareModel& m, NsRunner& ns, const GoalSchedule& sc, const std::filesystem::path& folder,
                                int trials, std::vector<std::vector<double>>& curves, std::string& row) {
  NsSpec spec;
  spec.slug = m.slug + "-" + sc.slug;
  spec.label = m.label + ", " + sc.slug;
  spec.phases = sc.phases;
  spec.trials = trials;
  spec.method = forgetting_params(m.forgetting);
  const NsResult nr = ns.run(spec);
  ns.write(folder / m.slug, nr);
  curves.push_back(moving_average(nr.curve, 20));
  const int r1 = nr.phases[1].recovery_episodes;
  const int r2 = nr.phases[2].recovery_episodes;
  row += " " + rec_text(r1) + ", " + rec_text(r2) + " | " + moves_with_ci(nr.phases[2].last100) + " |";
  std::printf("  %-26s %-14s recovery after move 1: %-6s after move 2: %-6s plateau 3: %s\n", "", sc.slug.c_str(),
              rec_text(r1).c_str(), rec_text(r2).c_str(), moves_with_ci(nr.phases[2].last100).c_str());
  return {{"schedule", sc.slug},
          {"recovery_episodes", {r1, r2}},
          {"plateau_phase3", experiment::to_json(nr.phases[2].last100)},
          {"phases_last100",
           {experiment::to_json(nr.phases[0].last100), experiment::to_json(nr.phases[1].last100),
            experiment::to_json(nr.phases[2].last100)}}};
}

// One learning-curve plot per schedule, every learner on it: curves.csv, models_compare.gp and its PNG.
void plot_compare(const std::filesystem::path& folder, const std::vector<GoalSchedule>& schedules,
                  const std::vector<std::vector<double>>& curves) {
  {
    std::ofstream csv(folder / "curves.csv");
    csv << "episode";
    for (const CompareModel& m : kCompareModels) {
      for (const GoalSchedule& sc : schedules) csv << ',' << m.slug << ':' << sc.slug;
    }
    csv << '\n';
    const std::size_t n = curves.empty() ? 0 : curves[0].size();
    for (std::size_t e = 0; e < n; ++e) {
      csv << e + 1;
      for (const auto& c : curves) csv << ',' << fmt::format("{:.3f}", e < c.size() ? c[e] : std::nan(""));
      csv << '\n';
    }
  }
  {
    std::ofstream gp(folder / "models_compare.gp");
    gp << "set datafile separator ','\nset terminal pngcairo size 1200,900\nset output 'models_compare.png'\n"
          "set multiplot layout 2,1\nset key outside right\nset xlabel 'training episode'\n"
          "set ylabel 'moves (20-episode mean over trials)'\nset yrange [0:*]\n"
          "set arrow from 400, graph 0 to 400, graph 1 nohead dt 2\nset arrow from 800, graph 0 to 800, graph 1 nohead dt 2\n";
    for (std::size_t k = 0; k < schedules.size(); ++k) {
      gp << "set title '" << schedules[k].slug << " (platform moves at the dashed lines)'\nplot ";
      for (std::size_t m = 0; m < kCompareModels.size(); ++m) {
        const std::size_t col = 2 + m * schedules.size() + k;
        gp << (m > 0 ? ", " : "") << "'curves.csv' using 1:" << col << " with lines lw 2 title '"
           << kCompareModels[m].label << "'";
      }
      gp << '\n';
    }
    gp << "unset multiplot\n";
  }
  run_gnuplot(folder, "models_compare.gp");
}

nlohmann::json models_compare(int trials, const RunOptions& base, const LoadedScenario& scenario,
                              const std::filesystem::path& folder) {
  const int stationary_trials = trials > 0 ? trials : 10;
  const int moving_trials = trials > 0 ? trials : 10;
  const std::vector<GoalSchedule> schedules = {goal_schedule("two-moves"), goal_schedule("move-and-back")};
  std::printf("models-compare: every learner on the thesis' tasks (%s): stationary (%d trials x 100 training + 100 "
              "evaluation episodes, balanced starts) and the moving-platform schedules (%d trials x 3 x 400 episodes, "
              "fixed start order). The place-cell learners read the simulator's pose (the thesis' place-cell variant "
              "does the same).\n",
              scenario.path.string().c_str(), stationary_trials, moving_trials);
  std::string table =
      "| learner | after training (evaluation) | two-moves: recovery 1, 2 | two-moves: plateau 3 | move-and-back: recovery 1, 2 | move-and-back: plateau 3 |\n"
      "|---|---|---|---|---|---|\n";
  nlohmann::json rows = nlohmann::json::array();
  std::filesystem::create_directories(folder);
  std::vector<std::vector<double>> curves;  // per (model, schedule): trial-mean moves per episode, smoothed
  for (const CompareModel& m : kCompareModels) {
    const experiment::PhaseSummary eval = compare_stationary(m, base, scenario, folder, stationary_trials);
    NsRunner ns(compare_options(base, m), scenario);
    std::string row = "| " + m.label + " | " + moves_with_ci(eval) + " |";
    nlohmann::json sched_json = nlohmann::json::array();
    std::printf("  %-26s after training %s\n", m.label.c_str(), moves_with_ci(eval).c_str());
    for (const GoalSchedule& sc : schedules) {
      sched_json.push_back(compare_schedule(m, ns, sc, folder, moving_trials, curves, row));
    }
    table += row + "\n";
    rows.push_back({{"learner", m.slug}, {"label", m.label}, {"evaluation", experiment::to_json(eval)},
                    {"schedules", sched_json}});
  }
  std::printf("\n%s", table.c_str());
  std::printf("  (recovery: episodes after a move until the trailing %d-episode mean is within 20%% of the same "
              "learner's from-scratch baseline on that goal; plateau: the last 100 episodes of phase 3, mean [95%% CI] "
              "over trials with one SOM)\n",
              kRecoveryWindow);
  plot_compare(folder, schedules, curves);
  std::printf("  plot: %s\n", (folder / "models_compare.png").string().c_str());
  return {{"experiment", "models-compare"}, {"table_markdown", table}, {"learners", rows},
          {"plot", (folder / "models_compare.png").string()}};
}

}  // namespace

namespace {

// The pool tasks and the model comparisons are not drawn: the view says so.
void not_shown(const ExperimentContext& x) {
  if (x.live == nullptr) return;
  x.live->unobserved(x.scenario.scenario, "wmaze reproduce " + x.id +
                                              ": not shown in the view (the pool tasks and model comparisons are not)");
}

}  // namespace

nlohmann::json reproduce_fmd_reference(const ExperimentContext& x) {
  not_shown(x);
  return fmd_task(x.id, x.trials, x.base, x.folder);
}
nlohmann::json reproduce_fmd_dmp(const ExperimentContext& x) {
  not_shown(x);
  return fmd_task(x.id, x.trials, x.base, x.folder);
}
nlohmann::json reproduce_models_compare(const ExperimentContext& x) {
  not_shown(x);
  return models_compare(x.trials, x.base, x.scenario, x.folder / x.id);
}

}  // namespace wmaze::app
