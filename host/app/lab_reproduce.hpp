// The thesis' lab experiments (§4.1, Tables 4.1 and 4.2) with rendered cameras through the vision pipeline.
#pragma once

#include <filesystem>
#include <string>

#include "run_options.hpp"
#include "view/live.hpp"

namespace wmaze::app {

[[nodiscard]] bool is_lab_experiment(const std::string& id);  // lab-single-corner, lab-four-corner
class TrialEngine;

// Runs it through the engine's journal (stages "<id>.rendered" and "<id>.blob-finder") into `folder` and prints
// before/after evaluation beside the thesis' table; trials 0 means the default. With sil, the rendered-camera runs
// are also made over the SIL links (outside the journal): wmaze-sim (next to the program) on ptys, its camera
// socket's images through the pipeline (wmaze sim-run --vision), one trial after another. A shard prints nothing
// after the header.
// live: the view to show each run in (nullptr: none).
int reproduce_lab(const std::string& id, int trials, const RunOptions& base, const std::filesystem::path& folder,
                  bool sil, TrialEngine& engine, view::LiveView* live = nullptr);

}  // namespace wmaze::app
