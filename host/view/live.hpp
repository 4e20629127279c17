// What a command needs to offer the live view: the --view options, and a LiveView that starts the server,
// installs the feed as the episode observer for the length of a run, and says where to look.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "feed.hpp"
#include "learn/som.hpp"
#include "view/server.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::view {

struct ViewOptions {
  std::string view;      // [HOST:]PORT; empty: no view
  double speed = 0.0;    // moves per second of the trial shown; 0: as fast as the run goes
  bool wait = false;     // start the run only once a page (or Foxglove) has connected
  bool hold = false;     // after the run, keep serving until Ctrl-C
};

// --view, --view-speed, --view-wait, --view-hold.
void add_view_options(CLI::App& cmd, ViewOptions& o);

// What the page shows of a run besides its scenario and SOM (the command line, the schedule).
struct RunInfo {
  std::string command;
  int trials = 1;
  int episodes_per_trial = 0;
  bool links = false;  // over serial links (sim-run, run, reproduce --sil): link counters, sonar and IR to show
  bool images = false;  // rendered cameras (reproduce lab-*): camera images to show
  nlohmann::json extra = nlohmann::json::object();
};

class LiveView {
 public:
  // Starts the server and installs the feed; prints the URL (and, for an address beyond this machine, a
  // warning) on stderr. Throws std::runtime_error when the address cannot be used.
  LiveView(const ViewOptions& options, const world::Scenario& scenario, const learn::Som* som, const RunInfo& run);
  // Removes the observer; shows the finished run to the pages, holds if asked, prints what the server did.
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  [[nodiscard]] LiveFeed& feed() { return *feed_; }
  [[nodiscard]] Server& server() { return *server_; }
  // The run is over (before the results are printed): the pages see it finished.
  void finish();
  // Many-stage runs (reproduce): the trials that follow are of another stage (its scenario, SOM and cells); the
  // pages start again with it. Between two stages only.
  void stage(const world::Scenario& scenario, const learn::Som* som, const RunInfo& run);
  // What follows is not shown (a stage that does not run through the observer's trials); `why` is on the page.
  void unobserved(const world::Scenario& scenario, const std::string& why);

 private:
  ViewOptions options_;
  std::unique_ptr<LiveFeed> feed_;
  std::unique_ptr<Server> server_;
  bool finished_ = false;
};

// Blocks until SIGINT or SIGTERM (wmaze view, --view-hold).
void wait_for_interrupt();

// The hello of a live run: mode, scene, SOM size and map, run info.
[[nodiscard]] nlohmann::json live_hello(const world::Scenario& scenario, const learn::Som* som, const RunInfo& run);

}  // namespace wmaze::view
