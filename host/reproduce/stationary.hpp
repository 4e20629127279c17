// `wmaze reproduce` ids of the thesis' stationary experiments (§4.2.1): each runs its cells through the engine's
// journal (a stage named after the id), prints ours beside the thesis' table, writes folder/<id>/<cell>/ and
// returns its tables.json entry; null when the engine runs a shard.
#pragma once

#include <nlohmann/json.hpp>

#include "reproduce/catalogue.hpp"

namespace wmaze::app {

[[nodiscard]] nlohmann::json reproduce_sweep_som8(const ExperimentContext& x);     // Table 4.4
[[nodiscard]] nlohmann::json reproduce_sweep_som20(const ExperimentContext& x);    // Table 4.3
[[nodiscard]] nlohmann::json reproduce_start_noise(const ExperimentContext& x);    // Table 4.5
[[nodiscard]] nlohmann::json reproduce_constant_reward(const ExperimentContext& x);  // Table 4.6
[[nodiscard]] nlohmann::json reproduce_place_cells(const ExperimentContext& x);    // Table 4.7

}  // namespace wmaze::app
