// `wmaze view RUN_FOLDER`: serves the run folder's episodes, paths and scenario to the view page until Ctrl-C.
#include "cli/output.hpp"
#include "cmd_view.hpp"

#include <cstdio>
#include <memory>
#include <thread>

#include "cli/number_options.hpp"
#include "run/run_options.hpp"
#include "view/live.hpp"
#include "view/replay.hpp"
#include "view/options.hpp"
#include "view/server.hpp"

namespace wmaze::app {

namespace {

struct ViewArgs {
  std::string folder;
  std::string at = "127.0.0.1:8088";
  double exit_after_s = 0.0;
  bool json = false;
};

int serve(const ViewArgs& a) {
  nlohmann::json hello;
  try {
    hello = view::replay_hello(a.folder);
  } catch (const view::ReplayError& e) {
    throw UsageError(e.what());
  }
  const std::size_t episodes = hello["episodes"].size();
  const std::size_t paths = hello["paths"].size();
  const view::Endpoint endpoint = view::parse_endpoint("--view", a.at);
  std::unique_ptr<view::Server> server;
  try {
    server = std::make_unique<view::Server>(endpoint, std::move(hello), nullptr);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  if (!view::is_loopback(endpoint.host)) {
    std::fprintf(stderr, "wmaze: warning: --view %s listens beyond this machine: whoever reaches it sees the run\n",
                 a.at.c_str());
  }
  if (a.json) {
    std::printf("%s\n", nlohmann::json{{"url", server->url()}, {"folder", a.folder}, {"episodes", episodes}, {"paths", paths}}
                            .dump()
                            .c_str());
    std::fflush(stdout);
  } else {
    std::printf("wmaze view: %s (%zu episodes, %zu recorded paths) at %s  (Ctrl-C to stop)\n", a.folder.c_str(),
                static_cast<std::size_t>(episodes), static_cast<std::size_t>(paths), server->url().c_str());
    std::fflush(stdout);
  }
  if (a.exit_after_s > 0.0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(a.exit_after_s));
  } else {
    view::wait_for_interrupt();
  }
  return 0;
}

}  // namespace

void add_view_command(CLI::App& app, std::function<int()>& run_fn) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand("view", "Show a finished run folder in the browser view (episodes, paths, curve)");
  cmd->add_option("RUN_FOLDER", args->folder, "A run folder (parameters.json, episodes.csv, paths.csv if recorded)")
      ->required();
  cmd->add_option("--view", args->at, "Serve at [HOST:]PORT (127.0.0.1 unless a host is named; port 0: any free one)")
      ->capture_default_str()
      ->check(view::endpoint_check());
  cmd->add_option("--exit-after", args->exit_after_s, "Stop serving after this many seconds (0: at Ctrl-C)")
      ->check(cli::range(0.0, 1e7));
  cmd->add_flag("--json", args->json, "Print the URL and what was loaded as one JSON line");
  cmd->callback([args, &run_fn] { run_fn = [args] { return serve(*args); }; });
}

}  // namespace wmaze::app
