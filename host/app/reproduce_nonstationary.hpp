// `wmaze reproduce` ids of the non-stationary experiments (thesis §4.2.2), the MLP (§4.2.1.5), and the comparison of
// non-stationary methods beyond the thesis.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_options.hpp"
#include "view/live.hpp"

namespace wmaze::app {

// moved-goal-50 ... mlp, nonstationary-compare, in the order `all` runs them.
[[nodiscard]] const std::vector<std::string>& nonstationary_ids();
[[nodiscard]] bool is_nonstationary_id(const std::string& id);
class TrialEngine;

// Runs one id (trials 0: the thesis' counts) through the engine's journal (a stage per run: "<id>.<run>", and "mlp"),
// prints its tables and verdicts, writes folder/<id>/... and the plots. Null when the engine runs a shard (its
// trials are in the journal, nothing is printed). live: the view that shows each run of trials (nullptr: none).
[[nodiscard]] nlohmann::json reproduce_nonstationary(const std::string& id, int trials, const RunOptions& base,
                                                     const LoadedScenario& scenario, const std::filesystem::path& folder,
                                                     TrialEngine& engine, view::LiveView* live = nullptr);

}  // namespace wmaze::app
