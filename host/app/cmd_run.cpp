// `wmaze run` (real or emulated devices on serial ports) and `wmaze sim-run` (start wmaze-sim, run, stop it).
#include <cstdio>
#include <memory>

#include "run/device_run.hpp"
#include "run/live_view.hpp"
#include "io/camera_source.hpp"
#include "io/image_file.hpp"
#include "vision/vision_config.hpp"
#include "run/vision_app.hpp"
#include "experiment/results.hpp"
#include "run/progress.hpp"
#include "robot/link_session.hpp"
#include "robot/position_fix.hpp"
#include "io/serial_port.hpp"
#include "sil_commands.hpp"
#include "run/sim_process.hpp"

namespace wmaze::app {

namespace {

struct RunArgs {
  RunOptions run;
  DeviceOptions devices;
  std::string out;
  bool json = false;
  view::ViewOptions view;
  // sim-run only
  std::string speed = "max";
  std::string sim_program;
  std::string firmware = "host";
  std::vector<std::string> sim_args;
  bool no_lockstep = false;
};

int run_devices(const RunArgs& a, const std::string& label) {
  const LoadedScenario scenario = load_named_scenario(a.run.scenario);
  const std::filesystem::path folder = run_folder(a.out, label);
  if (!a.json) {
    std::printf("wmaze %s: scenario %s, seed %llu, %d %s of %d training + %d evaluation episodes on pioneer %s, ir %s, camera %s\n",
                label.c_str(), scenario.scenario.name.c_str(), static_cast<unsigned long long>(a.run.seed), a.run.trials,
                a.run.trials == 1 ? "trial" : "trials", a.run.training, a.run.evaluation, a.devices.pioneer.c_str(),
                a.devices.ir.c_str(), a.devices.camera.c_str());
    std::fflush(stdout);
  }
  const Prepared p = prepare(a.run, scenario);
  std::unique_ptr<view::LiveView> live = start_live_view(a.view, a.run, p, label, true);
  LinkSink links;
  if (live) links = [feed = &live->feed()](const view::LinkCounters& c) { feed->set_links(c); };
  ProgressBar bar("  " + label);
  const auto extra = [&](const DeviceRunResult& r) {
    nlohmann::json e = run_extra(a.run, p);
    e["devices"] = {{"pioneer", a.devices.pioneer}, {"ir", a.devices.ir}, {"camera", a.devices.camera},
                    {"perception", r.perception}, {"robot_s", r.robot_s}, {"wall_s", r.wall_s},
                    {"lab_timing", a.devices.lab_timing}, {"reconnect_window_s", a.devices.reconnect_window_s},
                    {"episode_redos", a.devices.episode_redos}};
    return e;
  };
  DeviceRunResult r;
  DeviceRunResult finished;  // what a run that gave up had done
  // A device or link that failed once the run was under way: the finished episodes go to the folder, marked partial.
  // Before any episode finished, `code` says why (2: a device that cannot be opened, bad input); after, 1.
  const auto failed = [&](const std::exception& e, int code = 1) {
    bar.finish();
    if (live) live->finish();
    std::fprintf(stderr, "wmaze %s: %s\n", label.c_str(), e.what());
    if (finished.fault.empty()) return code;
    experiment::write_run_folder(folder, finished.run.config, finished.run.result, extra(finished), device_summary(finished));
    std::fprintf(stderr, "wmaze %s: the run is not valid; %zu finished episodes in %s (summary.json: status partial)\n",
                 label.c_str(), finished.run.result.episodes.size(), folder.string().c_str());
    return 1;
  };
  try {
    r = run_on_devices(a.run, p, a.devices, [&bar](const experiment::Progress& pr) {
      bar.update(pr.episodes_done, pr.episodes_total);
    }, &finished, links);
  } catch (const robot::LinkError& e) {
    // Before the run: a port that opened but has no working device behind it (no answer to SYNC0, no SIP
    // stream), like one that cannot be opened: 2. Once episodes ran: 1 (failed() decides).
    return failed(e, 2);
  } catch (const io::IoError& e) {
    return failed(e, 2);  // a device that cannot be opened or configured
  } catch (const io::ImageError& e) {  // a bad file in a files: camera
    return failed(e, 2);
  } catch (const io::CameraError& e) {
    return failed(e);
  } catch (const experiment::EpisodeFault& e) {
    return failed(e);
  } catch (const robot::PositionFixError& e) {
    return failed(e);
  } catch (const VisionInputError& e) {
    bar.finish();
    std::fprintf(stderr, "wmaze %s: %s\n", label.c_str(), e.what());
    return 2;
  } catch (const vision::VisionConfigError& e) {
    bar.finish();
    std::fprintf(stderr, "wmaze %s: %s\n", label.c_str(), e.what());
    return 2;
  }
  bar.finish();
  if (live) live->finish();
  experiment::write_run_folder(folder, r.run.config, r.run.result, extra(r), device_summary(r));
  print_device_run(a.run, p, r, a.json, folder.string());
  return 0;
}

int sim_run(RunArgs a) {
  std::vector<std::string> args{"--speed", a.speed, "--scenario", a.run.scenario, "--firmware", a.firmware};
  // At --speed max the simulator's clock keeps step with this host, so one seed gives one run.
  const bool lockstep = a.speed == "max" && a.firmware == "host" && !a.no_lockstep;
  if (lockstep) args.emplace_back("--lockstep");
  args.insert(args.end(), a.sim_args.begin(), a.sim_args.end());
  SimProcess sim(sim_program(a.sim_program), args);
  if (lockstep) a.devices.sim_clock = sim.control_socket();
  a.devices.pioneer = sim.pioneer();
  a.devices.ir = sim.ir();
  a.devices.camera = sim.camera();
  const int rc = run_devices(a, "sim-run");
  if (!a.json) std::printf("  simulator: %s\n", sim.control("stat").c_str());
  sim.stop();
  return rc;
}

}  // namespace

void add_run_command(CLI::App& app, std::function<int()>& run_fn) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Train through serial ports: a real Pioneer + IR board, or wmaze-sim's ptys");
  add_run_options(*cmd, args->run);
  add_device_options(*cmd, args->devices, true);
  cmd->add_option("--out", args->out, "Run folder (default: runs/run-<UTC time>)");
  cmd->add_flag("--json", args->json, "Print the summary as JSON instead of text");
  view::add_view_options(*cmd, args->view);
  cmd->callback([args, &run_fn] {
    args->run.trials = std::max(args->run.trials, 1);
    run_fn = [args] { return run_devices(*args, "run"); };
  });
}

void add_sim_run_command(CLI::App& app, std::function<int()>& run_fn) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("sim-run", "Start wmaze-sim, train through its ptys, stop it (the whole system in one command)");
  add_run_options(*cmd, args->run);
  add_device_options(*cmd, args->devices, false);
  cmd->add_option("--speed", args->speed, "Simulator speed: 1, N or max")->default_val("max");
  cmd->add_option("--firmware", args->firmware,
                  "Firmware under the simulator: host (the cores through the host port) or qemu:lm3s6965 / qemu:stm32f1 "
                  "(the cross images under qemu-system-arm)")
      ->default_val("host");
  cmd->add_flag("--no-lockstep", args->no_lockstep,
                "At --speed max, pace wmaze-sim by what its ptys show (as for any client) instead of by this host's "
                "reports: faster to start, but the numbers then depend on scheduling");
  cmd->add_option("--sim-program", args->sim_program, "wmaze-sim to start (default: next to wmaze)");
  cmd->add_option("--sim-arg", args->sim_args, "Extra argument for wmaze-sim (repeatable), e.g. --sim-arg=--fault --sim-arg=pioneer:corrupt=0.01");
  cmd->add_option("--out", args->out, "Run folder (default: runs/sim-run-<UTC time>)");
  cmd->add_flag("--json", args->json, "Print the summary as JSON instead of text");
  view::add_view_options(*cmd, args->view);
  cmd->callback([args, &run_fn] { run_fn = [args] { return sim_run(*args); }; });
}

}  // namespace wmaze::app
