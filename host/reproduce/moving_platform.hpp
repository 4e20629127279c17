// `wmaze reproduce` ids of the non-stationary experiments (thesis §4.2.2), the MLP (§4.2.1.5), and the comparison of
// non-stationary methods beyond the thesis. Each runs through the engine's journal (a stage per run: "<id>.<run>",
// and "mlp"), prints its tables and verdicts, writes folder/<id>/... and the plots; null when the engine runs a
// shard (its trials are in the journal, nothing is printed).
#pragma once

#include <nlohmann/json.hpp>

#include "reproduce/catalogue.hpp"

namespace wmaze::app {

[[nodiscard]] nlohmann::json reproduce_moved_goal_50(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_moved_goal_100(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_moved_goal_400(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_moved_goal_long(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_two_moves(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_move_and_back(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_adaptive_rates(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_forgetting_two_moves(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_forgetting_move_and_back(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_mlp(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_nonstationary_compare(const ExperimentContext& x);

}  // namespace wmaze::app
