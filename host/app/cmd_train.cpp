// `wmaze train`: the main job. Train the SOM (or load it), run the trials, print before/after, write the run folder.
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/output.hpp"
#include "commands.hpp"
#include "experiment/results.hpp"
#include "run/progress.hpp"
#include "report/report.hpp"
#include "run/run_options.hpp"
#include "run/trial_engine.hpp"
#include "run/live_view.hpp"

namespace wmaze::app {

namespace {

struct TrainArgs {
  RunOptions run;
  std::string out;
  bool json = false;
  JournalOptions journal;
  view::ViewOptions view;
};

void print_header(const TrainArgs& a, const LoadedScenario& scenario) {
  const world::Scenario& s = scenario.scenario;
  std::printf("wmaze train: scenario %s (%s), seed %llu, %d %s of %d training + %d evaluation episodes\n",
              s.name.c_str(), scenario.path.string().c_str(), static_cast<unsigned long long>(a.run.seed), a.run.trials,
              a.run.trials == 1 ? "trial" : "trials", a.run.training, a.run.evaluation);
  std::fflush(stdout);
}

void print_setup(const TrainArgs& a, const world::Scenario& s, const Prepared& p) {
  std::printf("  SOM %dx%d on %d %s vectors: quantisation error %.1f px, topographic error %.3f%s\n",
              p.som.som.width(), p.som.som.height(), p.som.meta.samples,
              s.som_data.method == world::SomDataMethod::kRandomPoses ? "random-pose" : "roaming",
              p.som.meta.quantisation_error, p.som.meta.topographic_error,
              p.som.from_cache ? " (cached)" : "");
  std::printf("  learner %s: epsilon %.2f, alpha %g, lambda %.2f, mu %.1f, %s AFV, %s reward%s\n",
              a.run.learner.c_str(), a.run.epsilon, a.run.alpha, a.run.lambda, a.run.mu, a.run.coding.c_str(),
              a.run.reward.c_str(), a.run.place_cells ? ", place cells" : "");
  std::fflush(stdout);
}

nlohmann::json train_json(const TrainArgs& a, const world::Scenario& s, const RunResult& r,
                          const std::filesystem::path& folder, double run_seconds) {
  nlohmann::json j = {{"scenario", s.name},
                      {"seed", a.run.seed},
                      {"trials", a.run.trials},
                      {"geometric_floor", floor_json(s)},
                      {"run_folder", folder.string()},
                      {"run_seconds", run_seconds}};  // the trials alone, wall clock (not a result: it varies)
  if (r.untrained) j["untrained"] = experiment::to_json(*r.untrained);
  if (r.training) j["training"] = experiment::to_json(*r.training);
  if (r.evaluation) j["evaluation"] = experiment::to_json(*r.evaluation);
  if (const auto e = summarise_over_soms(r.result, experiment::Phase::evaluation, a.run.som_seeds)) {
    j["evaluation_over_soms"] = experiment::to_json(*e);
  }
  return j;
}

void print_result(const TrainArgs& a, const LoadedScenario& scenario, const RunResult& r,
                  const std::filesystem::path& folder) {
  const world::Scenario& s = scenario.scenario;
  std::printf("\n  evaluation (%d episodes%s)   moves, mean [95%% CI]   not found   trials solving all\n",
              a.run.evaluation, a.run.trials > 1 ? " per trial" : "");
  auto row = [](const char* label, const experiment::PhaseSummary& ps) {
    std::printf("  %-30s %-22s %-11s %.0f%%\n", label, moves_with_ci(ps).c_str(), not_found(ps).c_str(),
                100.0 * ps.solved_all_share);
  };
  if (r.untrained) row("before training (untrained)", *r.untrained);
  if (r.evaluation) row("after training", *r.evaluation);
  if (const auto e = summarise_over_soms(r.result, experiment::Phase::evaluation, a.run.som_seeds)) {
    std::printf("  %-30s %-22s (the CI over the %d SOMs' means: it counts each SOM once)\n", "  over SOMs",
                moves_with_ci(*e).c_str(), a.run.som_seeds);
  }
  std::printf("  %-30s %s\n", "geometric floor", floor_text(s).c_str());
  if (a.run.trials == 1) {
    std::printf("  (one trial is one draw: evaluation is deterministic, so a start is solved every time or never;\n"
                "   --trials 25 gives a mean over trials with its CI)\n");
  }
  std::printf("\n  run folder: %s\n", folder.string().c_str());
  std::printf("  assumptions of scenario %s (%s, also in parameters.json):\n", s.name.c_str(),
              scenario.path.string().c_str());
  for (const std::string& line : s.assumptions) std::printf("    - %s\n", line.c_str());
}

// Runs the trials (journaled), writes the run folder, then prints the result as a table or JSON.
int train(const TrainArgs& a) {
  const LoadedScenario scenario = load_named_scenario(a.run.scenario);
  const std::filesystem::path folder = journaled_folder(a.journal, a.out, "train");
  const world::Scenario& s = scenario.scenario;
  if (!a.json) print_header(a, scenario);
  TrialEngine engine(folder, a.journal, "train");
  const Prepared& p = engine.prepared(a.run);
  if (!a.json) print_setup(a, s, p);
  const std::unique_ptr<view::LiveView> live = start_live_view(a.view, a.run, p, "train");
  const auto started = std::chrono::steady_clock::now();
  const auto results = engine.run("trials", {a.run}, "  training");
  const double run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (live) live->finish();
  if (!results) {
    engine.finish();
    if (a.json) {
      cli::print_json({{"shard", engine.shard().text()}, {"run_folder", folder.string()}});
    } else {
      std::printf("  shard %s done: its trials are in %s; join the shards with wmaze merge\n",
                  engine.shard().text().c_str(), folder.string().c_str());
    }
    return 0;
  }
  const RunResult& r = results->front();
  TrialEngine::write_results(folder, r, run_extra(a.run, p));
  engine.finish();
  if (a.json) {
    cli::print_json(train_json(a, s, r, folder, run_seconds));
  } else {
    print_result(a, scenario, r, folder);
  }
  return 0;
}

}  // namespace

void add_train_command(CLI::App& app, std::function<int()>& run_fn) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand("train", "Train on the simulated robot and show evaluation before/after (the main job)");
  add_run_options(*cmd, args->run);
  cmd->add_option("--out", args->out, "Run folder (default: runs/train-<UTC time>)");
  cmd->add_flag("--json", args->json, "Print the summary as JSON instead of text");
  add_journal_options(*cmd, args->journal);
  view::add_view_options(*cmd, args->view);
  cmd->callback([args, &run_fn] { run_fn = [args] { return run_journaled([args] { return train(*args); }); }; });
}

}  // namespace wmaze::app
