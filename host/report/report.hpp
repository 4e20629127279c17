// Plain-text formatting of results: moves with their 95% CI, not-found counts, the geometric floor.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiment/results.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::app {

// "17.2 [15.0, 19.4]"
[[nodiscard]] std::string moves_with_ci(const experiment::PhaseSummary& s);
// "17.2±2.2" (half-width of the 95% CI)
[[nodiscard]] std::string moves_pm(const experiment::PhaseSummary& s);
// "12/100"
[[nodiscard]] std::string not_found(const experiment::PhaseSummary& s);
// "floor 12.75 (16 18 11 6 from the scenario's starts)"
[[nodiscard]] std::string floor_text(const world::Scenario& s);
// The floor averaged over explicit start positions (e.g. a set of uniform random starts).
[[nodiscard]] double floor_mean_over(const world::Scenario& s, const std::vector<experiment::StartPoint>& starts);
// {"per_start": [16, 18, 11, 6], "mean": 12.75}
[[nodiscard]] nlohmann::json floor_json(const world::Scenario& s);

}  // namespace wmaze::app
