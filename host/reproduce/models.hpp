// `wmaze reproduce fmd-reference | fmd-dmp | models-compare` (docs/models.md): Foster, Morris & Dayan's model on
// their own pool tasks, and every learner side by side on the thesis' tasks.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "reproduce/catalogue.hpp"

namespace wmaze::app {

// fmd-reference and fmd-dmp: Foster, Morris & Dayan's actor-critic and coordinate models on their own pool
// (scenarios/fmd_pool.toml), into folder/<id>/. Not journaled.
[[nodiscard]] nlohmann::json reproduce_fmd_reference(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_fmd_dmp(const ExperimentContext& x);
// models-compare: every learner side by side on the thesis' tasks, into folder/models-compare/.
[[nodiscard]] nlohmann::json reproduce_models_compare(const ExperimentContext& x);

}  // namespace wmaze::app
