// The thesis' lab experiments (§4.1, Tables 4.1 and 4.2) with rendered cameras through the vision pipeline.
//
// Each runs through the engine's journal (stages "<id>.rendered" and "<id>.blob-finder") into ctx.folder and prints
// before/after evaluation beside the thesis' table; trials 0 means the default. With ctx.sil, the rendered-camera
// runs are also made over the SIL links (outside the journal): wmaze-sim (next to the program) on ptys, its camera
// socket's images through the pipeline (wmaze sim-run --vision), one trial after another. Null for a shard.
#pragma once

#include <nlohmann/json.hpp>

#include "reproduce/catalogue.hpp"

namespace wmaze::app {

[[nodiscard]] nlohmann::json reproduce_lab_single_corner(const ExperimentContext& x);
[[nodiscard]] nlohmann::json reproduce_lab_four_corner(const ExperimentContext& x);

}  // namespace wmaze::app
