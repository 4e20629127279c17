// `wmaze bench sil`: command-to-SIP latency over wmaze-sim's pty at --speed 1, and the real-time factor of a
// training run over the ptys at --speed max.
#include <algorithm>
#include <asio/io_context.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "cli/output.hpp"
#include "cli/number_options.hpp"
#include "run/device_run.hpp"
#include "run/progress.hpp"
#include "robot/arcos_client.hpp"
#include "sil_commands.hpp"
#include "run/sim_process.hpp"
#include "wmaze/protocol/commands.hpp"

namespace wmaze::app {

namespace {

using Clock = std::chrono::steady_clock;

struct BenchArgs {
  int samples = 60;
  int episodes = 20;
  std::string sim_program;
  bool json = false;
  std::uint64_t seed = 2008;
  std::string firmware = "host";
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

struct Latency {
  std::vector<double> to_sip_ms;     // VEL from rest -> first SIP that says "moving"
  std::vector<double> to_reply_ms;   // CONFIG -> its 0x20 reply
};

Latency measure_latency(const BenchArgs& a) {
  SimProcess sim(sim_program(a.sim_program), {"--speed", "1", "--firmware", a.firmware});
  asio::io_context io;
  robot::ArcosClient arcos(io);
  arcos.connect(sim.pioneer());
  Latency l;
  ProgressBar bar("  bench sil latency", "samples");
  for (int i = 0; i < a.samples; ++i) {
    bar.update(i, a.samples);
    // From rest: wait for a SIP that says stopped, then command and time the first SIP that says moving.
    arcos.vel(0.0);
    for (int k = 0; k < 20 && (arcos.state().moving || arcos.state().left_mps != 0.0); ++k) arcos.wait_sips(1);
    arcos.wait_sips(1);
    const auto t0 = Clock::now();
    arcos.vel(0.1);
    while (!arcos.state().moving) {
      if (!arcos.wait_sips(1)) throw robot::LinkError("bench: SIP stream stopped");
    }
    l.to_sip_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    // CONFIG round trip (the server answers on its next 1 ms tick).
    const auto t1 = Clock::now();
    arcos.session().send_int(protocol::command::kConfig, 1);
    const std::uint64_t frames = arcos.stats().frames;
    const std::uint64_t sips = arcos.state().sips;
    arcos.session().run_until([&] { return arcos.stats().frames > frames + (arcos.state().sips - sips); },
                              std::chrono::milliseconds(1000));
    l.to_reply_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t1).count());
  }
  bar.update(a.samples, a.samples);
  bar.finish();
  arcos.vel(0.0);
  arcos.disconnect();
  return l;
}

int bench_sil(const BenchArgs& a) {
  const Latency l = measure_latency(a);
  RunOptions o;
  o.seed = a.seed;
  o.training = a.episodes;
  o.evaluation = std::max(1, a.episodes / 4);
  o.untrained = false;
  const LoadedScenario scenario = load_named_scenario(o.scenario);
  const Prepared p = prepare(o, scenario);
  // As sim-run runs it: host firmware in lockstep with this host (QEMU boards pace themselves).
  const bool lockstep = a.firmware == "host";
  std::vector<std::string> args{"--speed", "max", "--firmware", a.firmware};
  if (lockstep) args.emplace_back("--lockstep");
  SimProcess sim(sim_program(a.sim_program), args);
  DeviceOptions d;
  if (lockstep) d.sim_clock = sim.control_socket();
  d.pioneer = sim.pioneer();
  d.ir = sim.ir();
  d.camera = sim.camera();
  const DeviceRunResult r = run_on_devices(o, p, d);
  const double rtf = r.robot_s / r.wall_s;
  if (a.json) {
    nlohmann::json j = {
        {"firmware", a.firmware},
        {"latency_speed1", {{"samples", l.to_sip_ms.size()},
                            {"command_to_sip_ms", {{"median", percentile(l.to_sip_ms, 0.5)}, {"p99", percentile(l.to_sip_ms, 0.99)}}},
                            {"command_to_reply_ms", {{"median", percentile(l.to_reply_ms, 0.5)}, {"p99", percentile(l.to_reply_ms, 0.99)}}}}},
        {"training_speed_max", {{"episodes", o.training + o.evaluation}, {"steps", r.steps}, {"robot_s", r.robot_s},
                                {"wall_s", r.wall_s}, {"real_time_factor", rtf}, {"lockstep", lockstep}}}};
    cli::print_json(j);
    return 0;
  }
  std::printf("wmaze bench sil (firmware %s)\n", a.firmware.c_str());
  std::printf("  --speed 1, %zu samples: command -> first SIP showing it: median %.1f ms, p99 %.1f ms\n", l.to_sip_ms.size(),
              percentile(l.to_sip_ms, 0.5), percentile(l.to_sip_ms, 0.99));
  std::printf("                          CONFIG -> 0x20 reply:           median %.2f ms, p99 %.2f ms\n",
              percentile(l.to_reply_ms, 0.5), percentile(l.to_reply_ms, 0.99));
  std::printf("  --speed max%s, training %d + evaluation %d episodes: %llu steps, %.0f s robot time in %.2f s wall = %.0fx real time\n",
              lockstep ? " --lockstep" : "", o.training, o.evaluation, static_cast<unsigned long long>(r.steps), r.robot_s,
              r.wall_s, rtf);
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, std::function<int()>& run_fn) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks of whole-system paths");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sil = bench->add_subcommand("sil", "Latency over wmaze-sim's pty at --speed 1; real-time factor of training at --speed max");
  sil->add_option("--samples", args->samples, "Latency samples")->check(cli::range(1, 10000));
  sil->add_option("--episodes", args->episodes, "Training episodes for the real-time factor")->check(cli::range(1, 100000));
  sil->add_option("--seed", args->seed, "Experiment seed");
  sil->add_option("--sim-program", args->sim_program, "wmaze-sim to start (default: next to wmaze)");
  sil->add_option("--firmware", args->firmware, "Backend of wmaze-sim: host or qemu:lm3s6965 / qemu:stm32f1");
  sil->add_flag("--json", args->json, "Print as JSON");
  sil->callback([args, &run_fn] { run_fn = [args] { return bench_sil(*args); }; });
}

}  // namespace wmaze::app
