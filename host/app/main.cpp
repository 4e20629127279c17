// wmaze: the host controller's command line; each subcommand lives in its own file.
#include <CLI/CLI.hpp>
#include <functional>
#include <cstdio>
#include <stdexcept>

#include "cli/number_options.hpp"
#include "cli/parse.hpp"
#include "cli/version.hpp"
#include "run/progress.hpp"

#ifdef WMAZE_HAS_VISION
#include "vision_commands.hpp"
#endif
#ifdef WMAZE_HAS_EXPERIMENT
#include "cmd_plot.hpp"
#include "cmd_view.hpp"
#include "commands.hpp"
#include "run/run_options.hpp"
#include "sim/world/scenario.hpp"
#endif
#ifdef WMAZE_HAS_DEVICES
#include "io/serial_port.hpp"
#include "robot/link_session.hpp"
#include "sil_commands.hpp"
#endif

int main(int argc, char** argv) {
  CLI::App app{"wmaze - temporal-difference learning of spatial memory in a dry water maze"};
  app.set_version_flag("--version", wmaze::cli::version_line("wmaze"));
  app.require_subcommand(0, 1);
  std::function<int()> run;
  // --quiet anywhere on the line (before or after the subcommand): no progress on stderr.
  bool quiet = false;
  app.add_flag("--quiet", quiet, "No progress bar or progress lines on stderr");
  app.fallthrough();
#ifdef WMAZE_HAS_EXPERIMENT
  wmaze::app::add_train_command(app, run);
  wmaze::app::add_reproduce_command(app, run);
  wmaze::app::add_sweep_command(app, run);
  wmaze::app::add_plot_command(app, run);
  wmaze::app::add_merge_command(app, run);
  wmaze::app::add_view_command(app, run);
#endif
#ifdef WMAZE_HAS_DEVICES
  wmaze::app::add_run_command(app, run);
  wmaze::app::add_sim_run_command(app, run);
  wmaze::app::add_devices_command(app, run);
  wmaze::app::add_bench_command(app, run);
#endif
#ifdef WMAZE_HAS_VISION
  wmaze::app::add_render_command(app, run);
  wmaze::app::add_vision_command(app, run);
#endif
  wmaze::cli::check_numbers(app);
  if (const auto code = wmaze::cli::parse_or_exit(app, argc, argv)) return *code;
  wmaze::app::ProgressBar::set_quiet(quiet);
  if (!run) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  }
#ifdef WMAZE_HAS_EXPERIMENT
  try {
    return run();
  } catch (const wmaze::world::ScenarioError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
    return 2;
  } catch (const wmaze::app::UsageError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
    return 2;
  }
#ifdef WMAZE_HAS_DEVICES
  catch (const wmaze::robot::LinkError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
    return 1;
  } catch (const wmaze::io::IoError& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
    return 2;  // a device that cannot be opened or configured
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "wmaze: %s\n", e.what());
    return 1;
  }
#endif
#else
  return run();
#endif
}
