// `wmaze reproduce ID`: runs an experiment or a group of them from the catalogue into one journaled run folder,
// prints ours beside the thesis' tables, and writes tables.json (the results of every id, in order).
#pragma once

#include <string>

#include "run/run_options.hpp"
#include "run/trial_engine.hpp"
#include "view/live.hpp"

namespace wmaze::app {

struct ReproduceRequest {
  std::string id;    // an experiment or a group of the catalogue
  int trials = 0;    // per cell; 0: as the thesis
  RunOptions base;   // --scenario, --seed, --threads, ...
  std::string out;   // the run folder; empty: runs/reproduce-ID-<UTC time>
  bool sil = false;  // lab-*: also over the SIL links
  JournalOptions journal;
  view::ViewOptions view;
};

// Returns the exit code; UsageError for an unknown id or options the ids do not take.
[[nodiscard]] int run_reproduce(const ReproduceRequest& r);

// The last measured wall time of each id (wall_s, trials, threads, when), kept in the SOM cache folder so that
// `--list` can say what an id costs on this machine; an empty object when none was measured.
[[nodiscard]] nlohmann::json measured_times(const RunOptions& o);

}  // namespace wmaze::app
