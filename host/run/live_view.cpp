// start_live_view: what the page is told about the run, and the server started.
#include "run/live_view.hpp"

namespace wmaze::app {

view::RunInfo live_run_info(const RunOptions& o, const world::Scenario& s, const std::string& label, bool links) {
  view::RunInfo info;
  info.command = "wmaze " + label + ": scenario " + s.name + ", seed " + std::to_string(o.seed) + ", " +
                 std::to_string(o.trials) + " trial(s) of " + std::to_string(o.training) + " training + " +
                 std::to_string(o.evaluation) + " evaluation episodes";
  info.trials = o.trials;
  info.episodes_per_trial = o.training + o.evaluation * (o.untrained ? 2 : 1);
  info.links = links;
  info.extra = {{"seed", o.seed}, {"learner", o.learner}};
  return info;
}

std::unique_ptr<view::LiveView> start_live_view(const view::ViewOptions& options, const RunOptions& o,
                                                const Prepared& p, const std::string& label, bool links) {
  if (options.view.empty()) return nullptr;
  const world::Scenario& s = p.scenario.scenario;
  try {
    return std::make_unique<view::LiveView>(options, s, &p.som.som, live_run_info(o, s, label, links));
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

std::unique_ptr<view::LiveView> start_staged_view(const view::ViewOptions& options, const world::Scenario& s,
                                                  const std::string& command) {
  if (options.view.empty()) return nullptr;
  view::RunInfo info;
  info.command = command + " (starting)";
  try {
    return std::make_unique<view::LiveView>(options, s, nullptr, info);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

}  // namespace wmaze::app
