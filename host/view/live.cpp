// LiveView: the server and the feed around one run.
#include "live.hpp"

#include <csignal>
#include <cstdio>
#include <thread>

#include "cli/number_options.hpp"
#include "experiment/observer.hpp"
#include "node_map.hpp"
#include "view/options.hpp"
#include "view/scene.hpp"

namespace wmaze::view {

void add_view_options(CLI::App& cmd, ViewOptions& o) {
  cmd.add_option("--view", o.view,
                 "Serve a live view of the run at [HOST:]PORT (127.0.0.1 unless a host is named; port 0: any free "
                 "one); open the URL it prints")
      ->check(endpoint_check());
  cmd.add_option("--view-speed", o.speed, "Moves per second of the trial shown (0: as fast as it runs)")
      ->check(cli::range(0.0, 10000.0))
      ->capture_default_str();
  cmd.add_flag("--view-wait", o.wait,
               "Start the run once a page has drawn its first state (or a Foxglove client is connected)");
  cmd.add_flag("--view-hold", o.hold, "After the run, keep serving the view until Ctrl-C");
}

nlohmann::json live_hello(const world::Scenario& scenario, const learn::Som* som, const RunInfo& run) {
  nlohmann::json hello = {{"mode", "live"},
                          {"command", run.command},
                          {"scene", scene_json(scenario)},
                          {"run", {{"trials", run.trials}, {"episodes_per_trial", run.episodes_per_trial}}}};
  for (const auto& [key, value] : run.extra.items()) hello["run"][key] = value;
  if (run.links) hello["links"] = true;
  if (run.images) hello["images"] = true;
  if (som != nullptr) {
    hello["som"] = {{"width", som->width()}, {"height", som->height()}, {"nodes", som->nodes()}};
    hello["map"] = to_json(node_map(scenario, *som));
  }
  return hello;
}

LiveView::LiveView(const ViewOptions& options, const world::Scenario& scenario, const learn::Som* som,
                   const RunInfo& run)
    : options_(options) {
  const Endpoint at = parse_endpoint("--view", options.view);
  feed_ = std::make_unique<LiveFeed>(run.episodes_per_trial, scenario.platform.centre.x, scenario.platform.centre.y,
                                     som != nullptr ? som->nodes() : 0);
  feed_->set_speed(options.speed);
  server_ = std::make_unique<Server>(at, live_hello(scenario, som, run), feed_.get());
  announce("wmaze", "--view", options.view, at, *server_, "sees the run and can pause it");
  if (options.wait) {
    std::fprintf(stderr, "wmaze: waiting for a page (or a Foxglove client) to connect and be ready...\n");
    while (!server_->wait_for_client(std::chrono::seconds(1))) {
    }
    std::fprintf(stderr, "wmaze: a client is connected; the run starts\n");
  }
  std::fflush(stderr);
  experiment::set_episode_observer(feed_.get());
}

void LiveView::finish() {
  if (finished_) return;
  finished_ = true;
  experiment::set_episode_observer(nullptr);
  feed_->mark_finished();
  server_->flush(std::chrono::milliseconds(200));
}

void LiveView::stage(const world::Scenario& scenario, const learn::Som* som, const RunInfo& run) {
  experiment::set_episode_observer(nullptr);
  feed_->restart(run.episodes_per_trial, scenario.platform.centre.x, scenario.platform.centre.y,
                 som != nullptr ? som->nodes() : 0);
  server_->restart(live_hello(scenario, som, run));
  experiment::set_episode_observer(feed_.get());
}

void LiveView::unobserved(const world::Scenario& scenario, const std::string& why) {
  experiment::set_episode_observer(nullptr);
  feed_->restart(0, scenario.platform.centre.x, scenario.platform.centre.y, 0);
  RunInfo info;
  info.command = why;
  server_->restart(live_hello(scenario, nullptr, info));
}

LiveView::~LiveView() {
  finish();
  if (options_.hold) {
    std::fprintf(stderr, "wmaze: the run is over; the view stays at %s until Ctrl-C\n", server_->url().c_str());
    wait_for_interrupt();
  }
  print_stats("wmaze", *server_);
}

namespace {
volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_interrupt(int /*signal*/) { interrupted = 1; }
}  // namespace

void wait_for_interrupt() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  struct sigaction old_int {};
  struct sigaction old_term {};
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  while (interrupted == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

}  // namespace wmaze::view
