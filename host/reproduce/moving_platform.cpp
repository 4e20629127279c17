// The non-stationary experiments of §4.2.2 (Figs 4.8-4.17), the MLP of §4.2.1.5, and the comparison of methods.
#include "report/verdict.hpp"
#include "reproduce/moving_platform.hpp"

#include "reproduce/catalogue.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <functional>

#include "experiment/results.hpp"
#include "run/journal.hpp"
#include "reproduce/nonstationary.hpp"
#include "report/plot.hpp"
#include "run/progress.hpp"
#include "report/report.hpp"
#include "run/sim_robot.hpp"
#include "run/trial_engine.hpp"

namespace wmaze::app {

namespace {

using learn::Adaptation;
using learn::ForgetWhen;

learn::NonStationaryParams method(Adaptation a, ForgetWhen when = ForgetWhen::every_update) {
  learn::NonStationaryParams p;
  p.method = a;
  p.forgetting.when = when;
  return p;
}

std::string ci(const experiment::PhaseSummary& s) { return moves_with_ci(s); }

bool above(const experiment::PhaseSummary& a, const experiment::PhaseSummary& b) { return a.ci95_low > b.ci95_high; }

// Per phase: ours (last 100) beside the baseline, recovery.
void print_phases(const NsResult& r) {
  std::printf("  %s\n", r.spec.label.c_str());
  std::printf("    %-5s %-16s %-9s %-28s %-28s %-10s %s\n", "phase", "goal", "episodes", "ours, last 100 (95% CI)",
              "baseline, last 100 (95% CI)", "recovery", "baseline learns in");
  for (std::size_t k = 0; k < r.phases.size(); ++k) {
    const NsPhase& p = r.phases[k];
    const std::string rec = p.recovery_episodes < 0 ? "never" : std::to_string(p.recovery_episodes);
    const std::string bl =
        p.baseline->learning_episodes < 0 ? "never" : std::to_string(p.baseline->learning_episodes);
    std::printf("    %-5zu %-16s %4d-%-4d %-28s %-28s %-10s %s\n", k + 1,
                fmt::format("({:g}, {:g})", p.goal.x_m, p.goal.y_m).c_str(), p.first_episode + 1,
                p.first_episode + p.goal.episodes, ci(p.last100).c_str(), ci(p.baseline->last100).c_str(), rec.c_str(),
                bl.c_str());
  }
}

nlohmann::json phases_json(const NsResult& r) {
  nlohmann::json j = nlohmann::json::array();
  for (const NsPhase& p : r.phases) {
    j.push_back({{"goal", {p.goal.x_m, p.goal.y_m}},
                 {"first_episode", p.first_episode},
                 {"ours", experiment::to_json(p.last100)},
                 {"baseline", experiment::to_json(p.baseline->last100)},
                 {"recovery_episodes", p.recovery_episodes},
                 {"baseline_learning_episodes", p.baseline->learning_episodes}});
  }
  return {{"run", r.spec.slug}, {"label", r.spec.label}, {"phases", j}};
}

void verdict(const std::string& claim, bool agrees, const std::string& ours, bool partly = false) {
  print_verdict("thesis", claim, agrees ? (partly ? Agreement::partly : Agreement::agrees) : Agreement::disagrees, ours);
}

Interval interval(const experiment::PhaseSummary& s) { return {s.mean_moves, s.ci95_low, s.ci95_high}; }

// "Well above" the baseline, by the one verdict rule: the CIs apart (verdict.hpp).
bool well_above(const experiment::PhaseSummary& a, const experiment::PhaseSummary& b) {
  return ci_above(interval(a), interval(b));
}
// "As if untrained", "back at the baseline": not separable from it (the CIs overlap), or below it.
bool not_above(const experiment::PhaseSummary& a, const experiment::PhaseSummary& b) {
  return !ci_above(interval(a), interval(b));
}

// Thrown when the engine runs a shard: the id's stages have run (this shard's trials of them), nothing to print.
struct ShardPart {};

struct Context {
  NsRunner& runner;
  std::filesystem::path folder;  // folder/<id>
  int trials;                    // 0: the thesis' count
  nlohmann::json runs = nlohmann::json::array();
  // Runs every spec (each with its baselines) before any is printed, so that a shard runs all of them.
  std::vector<NsResult> go_all(std::vector<NsSpec> specs, int thesis_trials) {
    std::vector<std::optional<NsResult>> got;
    bool complete = true;
    for (NsSpec& spec : specs) {
      spec.trials = trials > 0 ? trials : thesis_trials;
      got.push_back(runner.try_run(spec));
      complete = complete && got.back().has_value();
    }
    if (!complete) throw ShardPart{};
    std::vector<NsResult> out;
    for (std::optional<NsResult>& r : got) {
      runner.write(folder, *r);
      print_phases(*r);
      runs.push_back(phases_json(*r));
      out.push_back(std::move(*r));
    }
    return out;
  }
  NsResult go(NsSpec spec, int thesis_trials) {
    std::vector<NsSpec> one;
    one.push_back(std::move(spec));
    return std::move(go_all(std::move(one), thesis_trials).front());
  }
};

void moved_goal(Context& c, int before) {
  NsSpec s;
  s.slug = "moved-after-" + std::to_string(before);
  s.label = fmt::format("goal (-1, -1.5) for {} episodes, then (0, 2.5) for 400; no forgetting", before);
  s.phases = {{-1.0, -1.5, before}, kSecondGoal};
  const NsResult r = c.go(s, 6);
  const NsPhase& p = r.phases.back();
  verdict("after the move the plateau is 20-30 moves vs 10-20 for the baseline (Figs 4.8-4.11)",
          well_above(p.last100, p.baseline->last100),
          fmt::format("{:.1f} after the move vs {:.1f} baseline ({:+.1f}, CIs {})", p.last100.mean_moves,
                      p.baseline->last100.mean_moves, p.last100.mean_moves - p.baseline->last100.mean_moves,
                      above(p.last100, p.baseline->last100) ? "apart" : "overlap"));
}

void moved_goal_long(Context& c) {
  NsSpec s;
  s.slug = "moved-after-400-then-4000";
  s.label = "goal (-1, -1.5) for 400 episodes, then (0, 2.5) for 4,000; no forgetting";
  s.phases = {kFirstGoal, {0.0, 2.5, 4000}};
  const NsResult r = c.go(s, 5);
  const NsPhase& p = r.phases.back();
  std::printf("    after the move, mean moves per 500-episode block:");
  std::vector<double> blocks;
  for (int b = 0; b < 8; ++b) {
    blocks.push_back(summarise_range(r.result, 400 + 500 * b, 500).mean_moves);
    std::printf(" %.1f", blocks.back());
  }
  std::printf("   (baseline after 400: %.1f)\n", p.baseline->last100.mean_moves);
  const double base = p.baseline->last100.mean_moves;
  const bool early_above = well_above(summarise_range(r.result, 400, 500), p.baseline->last100);
  const bool late_near = not_above(p.last100, p.baseline->last100);
  verdict("keeps improving slowly; reaches the baseline level only after ~4,000 episodes (Fig 4.12)",
          early_above && late_near,
          fmt::format("first 500 after the move {:.1f}, last 100 {:.1f}, baseline {:.1f}", blocks.front(),
                      p.last100.mean_moves, base));
}

NsSpec two_moves_spec(Adaptation a, ForgetWhen w, const std::string& slug, const std::string& what) {
  NsSpec s;
  s.slug = slug;
  s.label = "goal (0, -2) -> (0, 2) -> (0, 0), 400 episodes each; " + what;
  s.phases = goal_schedule("two-moves").phases;
  s.method = method(a, w);
  return s;
}

NsSpec move_and_back_spec(Adaptation a, ForgetWhen w, const std::string& slug, const std::string& what) {
  NsSpec s;
  s.slug = slug;
  s.label = "goal (-1, -1.5) -> (0, 2.5) -> (-1, -1.5), 400 episodes each; " + what;
  s.phases = goal_schedule("move-and-back").phases;
  s.method = method(a, w);
  return s;
}

// Mean moves of training episodes [first, first + n) of the learner, and of the baseline's first n.
double window_mean(const experiment::ExperimentResult& r, int first, int n) {
  return summarise_range(r, first, n).mean_moves;
}

void later_phases_verdict(const NsResult& r, bool forgetting, const std::string& figure) {
  bool all_above = true;
  bool all_near = true;
  std::string ours;
  for (std::size_t k = 1; k < r.phases.size(); ++k) {
    const NsPhase& p = r.phases[k];
    all_above = all_above && well_above(p.last100, p.baseline->last100);
    all_near = all_near && not_above(p.last100, p.baseline->last100);
    ours += fmt::format("{}phase {}: {:.1f} vs baseline {:.1f} ({:+.0f}%, CIs {})", k > 1 ? "; " : "", k + 1,
                        p.last100.mean_moves, p.baseline->last100.mean_moves,
                        100.0 * (p.last100.mean_moves / p.baseline->last100.mean_moves - 1.0),
                        above(p.last100, p.baseline->last100) || above(p.baseline->last100, p.last100) ? "apart"
                                                                                                      : "overlap");
  }
  if (forgetting) {
    verdict("with forgetting it adapts to every new location as if untrained (" + figure + ")", all_near,
            ours + (all_near ? " (no phase above the baseline)" : " (not every phase back at the baseline)"));
  } else {
    verdict("later phases plateau well above the no-prior-learning baseline (" + figure + ")", all_above,
            ours + (all_above ? " (every phase above the baseline)" : " (not every phase above the baseline)"));
  }
}

void two_moves(Context& c) {
  const NsResult r = c.go(two_moves_spec(Adaptation::none, ForgetWhen::every_update, "two-moves", "no forgetting"), 10);
  later_phases_verdict(r, false, "Fig 4.13");
  const NsPhase& p2 = r.phases[1];
  const NsPhase& p3 = r.phases[2];
  const double gap2 = p2.last100.mean_moves - p2.baseline->last100.mean_moves;
  const double gap3 = p3.last100.mean_moves - p3.baseline->last100.mean_moves;
  // "Further degrades": above the baseline again, and by more than at the second location.
  verdict("worse again at the third location, performance further degrades (Fig 4.13)",
          well_above(p3.last100, p3.baseline->last100),
          fmt::format("gap to the baseline {:+.1f} at the second, {:+.1f} at the third location{}", gap2, gap3,
                      gap3 > gap2 ? "" : " (worse than the baseline again, but not further degraded)"),
          gap3 <= gap2);
}

void move_and_back(Context& c, bool forgetting) {
  if (forgetting) {
    const std::vector<NsResult> rs =
        c.go_all({move_and_back_spec(Adaptation::forgetting, ForgetWhen::every_update, "forgetting-every-update",
                                     "forgetting, f_p in every update"),
                  move_and_back_spec(Adaptation::forgetting, ForgetWhen::once_per_episode,
                                     "forgetting-once-per-episode", "forgetting, f_p once per episode")},
                 10);
    later_phases_verdict(rs[0], true, "Fig 4.17, f_p in every update");
    later_phases_verdict(rs[1], true, "Fig 4.17, f_p once per episode");
    return;
  }
  const NsResult r =
      c.go(move_and_back_spec(Adaptation::none, ForgetWhen::every_update, "move-and-back", "no forgetting"), 10);
  // Fig 4.14: the second location is hindered by the first; moving back shows no spike, but slower convergence.
  const NsPhase& p2 = r.phases[1];
  verdict("the second location plateaus well above the no-prior-learning baseline (Fig 4.14)",
          well_above(p2.last100, p2.baseline->last100),
          fmt::format("{:.1f} vs baseline {:.1f} ({:+.0f}%)", p2.last100.mean_moves, p2.baseline->last100.mean_moves,
                      100.0 * (p2.last100.mean_moves / p2.baseline->last100.mean_moves - 1.0)));
  // No spike when moved back: the first 20 episodes back at the first goal vs the baseline's (untrained) first 20.
  const NsPhase& p3 = r.phases[2];
  const double back = window_mean(r.result, p3.first_episode, 20);
  const double fresh = window_mean(p3.baseline->result, 0, 20);
  const double before = window_mean(r.result, p3.first_episode - 20, 20);
  const bool no_spike = ci_below(interval(summarise_range(r.result, p3.first_episode, 20)),
                                 interval(summarise_range(p3.baseline->result, 0, 20)));
  verdict("no spike when moved back: earlier learning retained (Fig 4.14)", no_spike,
          fmt::format("first 20 episodes back {:.1f} vs {:.1f} just before the move and {:.1f} for an untrained "
                      "start",
                      back, before, fresh));
  const int rec3 = p3.recovery_episodes;
  const int rec1 = r.phases[0].recovery_episodes;
  const bool higher = well_above(p3.last100, r.phases[0].last100);
  verdict("slower convergence after moving back (Fig 4.14)", higher,
          fmt::format("phase 3 last 100 {:.1f} vs phase 1 {:.1f}; within 20% of the baseline after {} vs {} episodes{}",
                      p3.last100.mean_moves, r.phases[0].last100.mean_moves, rec3, rec1,
                      rec3 >= 0 && rec3 < rec1 ? " (it gets near sooner, but settles higher)" : ""),
          higher && rec3 >= 0 && rec3 < rec1);
}

void forgetting_two_moves(Context& c) {
  const std::vector<NsResult> rs =
      c.go_all({two_moves_spec(Adaptation::forgetting, ForgetWhen::every_update, "forgetting-every-update",
                               "forgetting, f_p in every update"),
                two_moves_spec(Adaptation::forgetting, ForgetWhen::once_per_episode, "forgetting-once-per-episode",
                               "forgetting, f_p once per episode")},
               10);
  later_phases_verdict(rs[0], true, "Fig 4.16, f_p in every update");
  later_phases_verdict(rs[1], true, "Fig 4.16, f_p once per episode");
}

void adaptive_rates(Context& c) {
  NsSpec plain;
  plain.slug = "plain";
  plain.label = "goal (-1, -1.5) for 400 episodes, then (0, 2.5) for 400; fixed rates";
  plain.phases = {kFirstGoal, kSecondGoal};
  NsSpec adaptive = plain;
  adaptive.slug = "adaptive";
  adaptive.label = "the same with adaptive alpha and epsilon (maxima: alpha 0.03, epsilon 0.25)";
  adaptive.method = method(Adaptation::adaptive_rates);
  const std::vector<NsResult> rs = c.go_all({plain, adaptive}, 6);
  const NsResult& a = rs[0];
  const NsResult& b = rs[1];
  const auto& pa = a.phases.back();
  const auto& pb = b.phases.back();
  // No real improvement: adaptive rates still plateau well above the baseline, or are not significantly better.
  const bool no_real_improvement =
      !(pb.last100.ci95_high < pa.last100.ci95_low) || well_above(pb.last100, pb.baseline->last100);
  verdict("adaptive rates give no real improvement over Fig 4.11 (Fig 4.15)", no_real_improvement,
          fmt::format("after the move {:.1f} adaptive vs {:.1f} fixed, baseline {:.1f}", pb.last100.mean_moves,
                      pa.last100.mean_moves, pb.baseline->last100.mean_moves));
}

// The MLP: the thesis' structures as written, then what we tried to make them learn.
struct MlpCell {
  std::string slug;
  std::string label;
  learn::TdMlpParams p;
  int training = 100;
  bool critic = false;  // the SOM + WMtk critic on the same task, for reference
};

// The networks of §4.2.1.5 (the thesis' two, then variants that try to make them learn) and the critic's reference.
std::vector<MlpCell> mlp_cells(int perception_size) {
  std::vector<MlpCell> cells;
  learn::TdMlpParams a;  // (a) 54 -> 5, raw input, accumulating naive traces, the critic's alpha / lambda / epsilon
  a.perception_size = perception_size;
  learn::TdMlpParams b = a;
  b.structure = learn::MlpStructure::state_action_input;
  b.hidden = {5};
  cells.push_back({"a-raw", "(a) 54 -> 5, raw pixels, alpha 0.01 (thesis)", a});
  cells.push_back({"b-raw", "(b) 270 -> 5 -> 1, raw pixels, alpha 0.01 (thesis)", b});
  auto scaled = [](learn::TdMlpParams p) {
    p.input_scale = 1.0 / 120.0;
    return p;
  };
  learn::TdMlpParams a2 = scaled(a);
  cells.push_back({"a-scaled", "(a) inputs / 120", a2});
  learn::TdMlpParams a3 = a2;
  a3.learning_rate = 0.1;
  cells.push_back({"a-scaled-alpha0.1", "(a) inputs / 120, alpha 0.1", a3});
  learn::TdMlpParams a4 = a3;
  a4.trace = learn::MlpTrace::replacing;
  cells.push_back({"a-scaled-replacing", "(a) inputs / 120, alpha 0.1, replacing traces", a4});
  learn::TdMlpParams a5 = a3;
  a5.output_bias = 5.0;
  cells.push_back({"a-scaled-optimistic", "(a) inputs / 120, alpha 0.1, optimistic output bias 5", a5});
  learn::TdMlpParams a6 = a5;
  a6.hidden = {20};
  cells.push_back({"a-hidden20-optimistic", "(a) 54 -> 20 -> 5, inputs / 120, alpha 0.1, bias 5", a6});
  learn::TdMlpParams b2 = scaled(b);
  b2.learning_rate = 0.1;
  b2.output_bias = 5.0;
  cells.push_back({"b-scaled-optimistic", "(b) inputs / 120, alpha 0.1, bias 5", b2});
  learn::TdMlpParams b3 = scaled(b);
  cells.push_back({"b-scaled", "(b) inputs / 120", b3});
  cells.push_back({"a-scaled-1000", "(a) inputs / 120, 1,000 training episodes", a2, 1000});
  learn::TdMlpParams a7 = a2;
  a7.trace = learn::MlpTrace::replacing;
  cells.push_back({"a-scaled-replacing-1000", "(a) inputs / 120, replacing, 1,000 training episodes", a7, 1000});
  cells.push_back({"critic-reference", "reference: 8x8 SOM + WMtk critic, 100 episodes", a, 100, true});
  return cells;
}

// Every network's trials in one stage of the journal.
std::vector<ExperimentCell> mlp_stage(NsRunner& runner, const std::vector<MlpCell>& cells, int trials,
                                      std::vector<RunOptions>& options) {
  std::vector<ExperimentCell> stage;
  const world::Scenario& s = runner.prepared().scenario.scenario;
  const std::uint64_t seed = runner.options().seed;
  const experiment::RobotFactory factory = [&s, seed](int trial) -> std::unique_ptr<experiment::Robot> {
    return std::make_unique<SimRobot>(
        s, learn::split_seed(seed, static_cast<std::uint64_t>(trial), learn::Stream::sensor_noise));
  };
  for (const MlpCell& cell : cells) {
    RunOptions o = runner.options();
    o.trials = trials;
    o.training = cell.training;
    o.evaluation = 100;
    o.untrained = true;
    o.starts = "fixed";
    experiment::ExperimentConfig cfg = make_config(o, runner.prepared());
    if (!cell.critic) {
      cfg.learner.kind = experiment::LearnerKind::td_mlp;
      cfg.learner.mlp = cell.p;
    }
    stage.push_back({cfg, factory, runner.prepared().state_function(),
                     {{"cell", cell.slug},
                      {"robot", "sim"},
                      {"run_options", run_options_json(o)},
                      {"scenario_crc32", crc32_hex(runner.prepared().scenario.text)}}});
    options.push_back(o);
  }
  return stage;
}

// One network's row: written into folder/<slug>, printed, and as JSON.
nlohmann::json mlp_row(NsRunner& runner, const MlpCell& cell, const RunOptions& o, const experiment::ExperimentConfig& cfg,
                       const experiment::ExperimentResult& r, const std::filesystem::path& folder) {
  const auto early = summarise_range(r, 0, 20);
  const auto late = summarise_range(r, cell.training - 20, 20);
  const auto eval = *experiment::summarise(r, experiment::Phase::evaluation);
  const auto untrained = *experiment::summarise(r, experiment::Phase::untrained);
  nlohmann::json extra = run_extra(o, runner.prepared());
  extra["experiment"] = {{"slug", cell.slug}, {"label", "mlp " + cell.label}};
  TrialEngine::write_results(folder / cell.slug, cfg, r, extra);
  const bool ok = eval.ci95_high < untrained.ci95_low;
  std::printf("  %-52s %-22s %-22s %-22s %-9.1f %s\n", cell.label.c_str(), ci(early).c_str(), ci(late).c_str(),
              ci(eval).c_str(), untrained.mean_moves, ok ? "learned" : "no");
  return {{"cell", cell.slug},
          {"label", cell.label},
          {"training_first20", experiment::to_json(early)},
          {"training_last20", experiment::to_json(late)},
          {"evaluation", experiment::to_json(eval)},
          {"untrained", experiment::to_json(untrained)},
          {"learned", ok}};
}

nlohmann::json mlp(NsRunner& runner, TrialEngine& engine, const std::filesystem::path& folder, int trials_arg) {
  const int trials = trials_arg > 0 ? trials_arg : 25;
  const std::vector<MlpCell> cells = mlp_cells(runner.prepared().scenario.scenario.perception_size());
  std::printf("mlp: TD(lambda) MLP on the raw 54-D perception, %d trials x 100 training episodes (unless said), then 100 "
              "evaluation episodes (learning and exploration off) and the untrained level; fixed start order\n",
              trials);
  std::printf("  %-52s %-22s %-22s %-22s %-9s %s\n", "network", "training 1-20", "training last 20", "evaluation",
              "untrained", "learned?");
  std::vector<RunOptions> options;
  const std::vector<ExperimentCell> stage = mlp_stage(runner, cells, trials, options);
  const auto results = engine.run_experiments("mlp", stage, "  mlp");
  if (!results) return nullptr;  // a shard: its trials are in the journal
  nlohmann::json out = nlohmann::json::array();
  int learned = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    out.push_back(mlp_row(runner, cells[i], options[i], stage[i].config, (*results)[i], folder));
    learned += out.back()["learned"].get<bool>() && !cells[i].critic ? 1 : 0;
  }
  std::printf("  (\"learned\": evaluation CI entirely below the untrained level's)\n");
  const bool thesis_cells_failed = !out[0]["learned"].get<bool>() && !out[1]["learned"].get<bool>();
  verdict("neither MLP structure converged (§4.2.1.5)", thesis_cells_failed,
          fmt::format("thesis settings: (a) {}, (b) {}; {} of {} MLP variants learned",
                      out[0]["learned"].get<bool>() ? "learned" : "did not learn",
                      out[1]["learned"].get<bool>() ? "learned" : "did not learn", learned, cells.size() - 1));
  return {{"experiment", "mlp"}, {"cells", out}};
}

learn::NonStationaryParams cp_with_decay(double d) {
  learn::NonStationaryParams p = method(Adaptation::change_point);
  p.change_point.decay = d;
  return p;
}

// Beyond the thesis: none, reset, forgetting, adaptive rates, change-point decay on three schedules.
nlohmann::json compare(Context& c) {
  struct Method {
    std::string slug;
    std::string label;
    learn::NonStationaryParams p;
  };
  const std::vector<Method> methods = {
      {"none", "none", method(Adaptation::none)},
      {"reset", "reset", method(Adaptation::reset)},
      {"forgetting", "forgetting (every update)", method(Adaptation::forgetting, ForgetWhen::every_update)},
      {"forgetting-once", "forgetting (once/episode)", method(Adaptation::forgetting, ForgetWhen::once_per_episode)},
      {"adaptive", "adaptive rates", method(Adaptation::adaptive_rates)},
      {"change-point", "change-point decay (ours)", method(Adaptation::change_point)},
      {"change-point-0.5", "change-point decay 0.5", cp_with_decay(0.5)},
      {"change-point-0.7", "change-point decay 0.7", cp_with_decay(0.7)},
  };
  const std::vector<GoalSchedule>& schedules = goal_schedules();
  std::vector<NsSpec> specs;
  for (const GoalSchedule& s : schedules) {
    for (const Method& m : methods) {
      NsSpec spec;
      spec.slug = s.slug + "-" + m.slug;
      spec.label = s.slug + ", " + m.label;
      spec.phases = s.phases;
      spec.method = m.p;
      specs.push_back(std::move(spec));
    }
  }
  const std::vector<NsResult> rs = c.go_all(std::move(specs), 30);  // beyond the thesis: 30 trials, enough to separate ~3 moves
  std::string table = "| schedule | method | phase 1 | phase 2 | phase 3 | recovery after move 1 | recovery after move 2 |\n"
                      "|---|---|---|---|---|---|---|\n";
  nlohmann::json j = nlohmann::json::array();
  std::size_t next = 0;
  for (const GoalSchedule& s : schedules) {
    std::string baseline_row = "| " + s.slug + " | baseline (no prior learning) |";
    for (const Method& m : methods) {
      const NsResult& r = rs[next++];
      std::string row = "| " + s.slug + " | " + m.label + " |";
      for (const NsPhase& p : r.phases) row += " " + moves_pm(p.last100) + " |";
      for (std::size_t k = 1; k < r.phases.size(); ++k) {
        const int e = r.phases[k].recovery_episodes;
        row += " " + (e < 0 ? std::string("never") : std::to_string(e)) + " |";
      }
      table += row + "\n";
      if (&m == &methods.front()) {
        for (const NsPhase& p : r.phases) baseline_row += " " + moves_pm(p.baseline->last100) + " |";
        for (std::size_t k = 1; k < r.phases.size(); ++k) {
          const int e = r.phases[k].baseline->learning_episodes;
          baseline_row += " " + (e < 0 ? std::string("never") : std::to_string(e)) + " (learning from scratch) |";
        }
      }
      j.push_back(phases_json(r));
    }
    table += baseline_row + "\n";
  }
  std::printf("\nnonstationary-compare: mean moves over each phase's last 100 episodes (±95%% CI over trials), and "
              "episodes after each move until the trailing %d-episode mean is within 20%% of the baseline\n\n%s\n",
              kRecoveryWindow, table.c_str());
  std::ofstream(c.folder / "compare.md") << table;
  return {{"experiment", "nonstationary-compare"}, {"table_markdown", table}, {"runs", j}};
}


// Shows each run of trials in the view, then runs `body` on the id's folder and plots what it wrote.
nlohmann::json run_in_folder(const ExperimentContext& x,
                             const std::function<nlohmann::json(NsRunner&, const std::filesystem::path&)>& body) {
  NsRunner runner(x.base, x.scenario, &x.engine, x.id + ".");
  if (x.live != nullptr) {
    runner.set_before_run([live = x.live, &runner, id = x.id](const experiment::ExperimentConfig& c, const std::string& what) {
      const Prepared& p = runner.prepared();
      view::RunInfo info;
      info.command = "wmaze reproduce " + id + ": " + what + ", " + std::to_string(c.trials) + " trial(s) of " +
                     std::to_string(c.training_episodes) + " training episodes";
      info.trials = c.trials;
      info.episodes_per_trial = c.training_episodes + c.evaluation_episodes * (c.untrained_level ? 2 : 1);
      info.extra = {{"seed", c.seed}};
      live->stage(p.scenario.scenario, &p.som.som, info);
    });
  }
  const std::filesystem::path dir = x.folder / x.id;
  std::filesystem::create_directories(dir);
  const nlohmann::json result = body(runner, dir);
  if (result.is_null()) return nullptr;  // a shard
  const auto t0 = std::chrono::steady_clock::now();
  const auto files = plot_folder(dir);
  std::printf("  plots: %zu files under %s (%.1f s)\n", files.size(), dir.string().c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return result;
}

// One of the moving-platform schedules of §4.2.2: `body` runs its specs through the Context.
template <typename Body>
nlohmann::json run_schedules(const ExperimentContext& x, Body body) {
  return run_in_folder(x, [&](NsRunner& runner, const std::filesystem::path& dir) -> nlohmann::json {
    Context c{runner, dir, x.trials};
    std::printf("%s: fixed start order (-2,4), (3,3), (2,-4), (-3,-3); figures are the mean moves over each phase's "
                "last 100 training episodes; baseline = the plain learner trained from scratch on that goal, same "
                "seeds\n",
                x.id.c_str());
    nlohmann::json result;
    try {
      result = body(c);
    } catch (const ShardPart&) {
      return nullptr;  // this shard's trials of every run of the id are in the journal
    }
    return result.is_null() ? nlohmann::json{{"experiment", x.id}, {"runs", c.runs}} : result;
  });
}

// For the schedules that report their runs only (the tables.json entry is made from Context::runs).
template <typename F>
auto runs_only(F f) {
  return [f](Context& c) -> nlohmann::json {
    f(c);
    return nullptr;
  };
}

}  // namespace

nlohmann::json reproduce_moved_goal_50(const ExperimentContext& x) {
  return run_schedules(x, runs_only([](Context& c) { moved_goal(c, 50); }));
}
nlohmann::json reproduce_moved_goal_100(const ExperimentContext& x) {
  return run_schedules(x, runs_only([](Context& c) { moved_goal(c, 100); }));
}
nlohmann::json reproduce_moved_goal_400(const ExperimentContext& x) {
  return run_schedules(x, runs_only([](Context& c) { moved_goal(c, 400); }));
}
nlohmann::json reproduce_moved_goal_long(const ExperimentContext& x) { return run_schedules(x, runs_only(moved_goal_long)); }
nlohmann::json reproduce_two_moves(const ExperimentContext& x) { return run_schedules(x, runs_only(two_moves)); }
nlohmann::json reproduce_move_and_back(const ExperimentContext& x) {
  return run_schedules(x, runs_only([](Context& c) { move_and_back(c, false); }));
}
nlohmann::json reproduce_adaptive_rates(const ExperimentContext& x) { return run_schedules(x, runs_only(adaptive_rates)); }
nlohmann::json reproduce_forgetting_two_moves(const ExperimentContext& x) {
  return run_schedules(x, runs_only(forgetting_two_moves));
}
nlohmann::json reproduce_forgetting_move_and_back(const ExperimentContext& x) {
  return run_schedules(x, runs_only([](Context& c) { move_and_back(c, true); }));
}
nlohmann::json reproduce_nonstationary_compare(const ExperimentContext& x) { return run_schedules(x, compare); }

nlohmann::json reproduce_mlp(const ExperimentContext& x) {
  return run_in_folder(x, [&](NsRunner& runner, const std::filesystem::path& dir) {
    if (x.live != nullptr) x.live->unobserved(runner.prepared().scenario.scenario, "wmaze reproduce mlp: not shown in the view");
    return mlp(runner, x.engine, dir, x.trials);
  });
}

}  // namespace wmaze::app
