// The live view of a run of the experiment commands (train, run, sim-run, reproduce): --view and its options,
// started after the SOM is ready (docs/view.md).
#pragma once

#include <memory>
#include <string>

#include "run/run_options.hpp"
#include "view/live.hpp"

namespace wmaze::app {

// What the page is told about a run of `o` (label: the command, e.g. "train"); links: over serial links.
[[nodiscard]] view::RunInfo live_run_info(const RunOptions& o, const world::Scenario& s, const std::string& label,
                                          bool links = false);

// nullptr when --view was not given; throws UsageError when its address cannot be used.
[[nodiscard]] std::unique_ptr<view::LiveView> start_live_view(const view::ViewOptions& options, const RunOptions& o,
                                                              const Prepared& p, const std::string& label,
                                                              bool links = false);
// The same for a command of many stages (reproduce): the view starts with no run; each stage is shown with
// LiveView::stage. nullptr when --view was not given.
[[nodiscard]] std::unique_ptr<view::LiveView> start_staged_view(const view::ViewOptions& options,
                                                                const world::Scenario& s, const std::string& command);

}  // namespace wmaze::app
