// wmaze-sim: the software-in-the-loop simulator: the firmware cores on ptys against the simulated arena.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "cli/number_options.hpp"
#include "cli/version.hpp"
#include "files/lookup.hpp"
#include "sim/devices/qemu_backend.hpp"
#include "sim/devices/qemu_board.hpp"
#include "sim/devices/simulator.hpp"
#include "sim/world/scenario.hpp"
#include "sim_view.hpp"
#include "view/options.hpp"

namespace {

std::atomic<bool> g_stop{false};  // set by SIGINT/SIGTERM/SIGHUP only
extern "C" void on_signal(int) { g_stop.store(true); }

namespace fs = std::filesystem;

fs::path find_scenario(const std::string& name) {
  const wmaze::files::Lookup l = wmaze::files::find_scenario(name);
  if (l.found.empty()) throw wmaze::world::ScenarioError("--scenario " + name + ": not found" + l.tried_text());
  return l.found;
}

// "pioneer:corrupt=0.01,drop=0.001" -> device and rates.
void parse_fault(const std::string& spec, wmaze::sim::SimOptions& o) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) throw CLI::ValidationError("--fault", spec + ": want DEVICE:KEY=RATE[,KEY=RATE]");
  const std::string dev = spec.substr(0, colon);
  const int index = dev == "pioneer" ? 0 : dev == "ir" ? 1 : -1;
  if (index < 0) throw CLI::ValidationError("--fault", spec + ": device must be pioneer or ir");
  wmaze::sim::FaultRates& r = o.faults[static_cast<std::size_t>(index)];
  std::string rest = spec.substr(colon + 1);
  std::size_t pos = 0;
  while (pos <= rest.size()) {
    const std::size_t comma = rest.find(',', pos);
    const std::string kv = rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw CLI::ValidationError("--fault", spec + ": '" + kv + "' is not KEY=RATE");
    try {
      wmaze::sim::set_fault(r, std::string_view(kv).substr(0, eq), std::string_view(kv).substr(eq + 1));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--fault " + spec, e.what());
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
}

// The cross images of a board: next to this program's build tree (build/bin/../cross/<board>/images), else the build
// tree this program was configured in.
fs::path default_image_dir(const std::string& board) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path().parent_path() / "cross" / board / "images";
    if (fs::is_directory(beside)) return beside;
  }
  return fs::path(WMAZE_CROSS_DIR) / board / "images";
}

// --own-link-dir: the directory goes with this process on every way out of main (the caller may be dead by then:
// its death signal is what ends this process).
class OwnedDir {
 public:
  explicit OwnedDir(fs::path dir) : dir_(std::move(dir)) {}
  OwnedDir(const OwnedDir&) = delete;
  OwnedDir& operator=(const OwnedDir&) = delete;
  ~OwnedDir() {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }

 private:
  fs::path dir_;
};

// Bad input found after parsing (a clear message; exit code 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The command line's values, as CLI11 fills them.
struct Args {
  std::string link_dir, status_file, speed_text = "1", scenario_name = "sim", firmware = "host", qemu_program, image_dir;
  std::vector<std::string> faults;
  int tcp_port = 0;
  double slip = 0.0, sonar_noise = 0.0;
  std::uint64_t seed = 1;
  bool own_link_dir = false;
  bool lockstep = false;
  std::string watchdog = "robot";
  std::string view;  // --view [HOST:]PORT; empty: no view
  int inter_byte_timeout_ms = wmaze::firmware::link::kDefaultInterByteTimeoutMs;
};

void add_options(CLI::App& app, Args& a) {
  app.set_version_flag("--version", wmaze::cli::version_line("wmaze-sim"));
  app.option_defaults()->always_capture_default();  // --help shows every default
  app.add_option("--link-dir", a.link_dir, "Make DIR/pioneer and DIR/ir symlinks to the ptys (and DIR/camera.sock, DIR/control.sock)");
  app.add_flag("--own-link-dir", a.own_link_dir,
               "Remove --link-dir when this program ends, however it ends (the caller made it for this run)");
  app.add_option("--status", a.status_file, "Write the status JSON here once everything is listening");
  app.add_option("--speed", a.speed_text, "Virtual time: 1 (real time), N (x real time) or max (as fast as the clients read)");
  app.add_option("--scenario", a.scenario_name, "Scenario name (scenarios/NAME.toml) or file");
  app.add_option("--tcp", a.tcp_port, "Also serve the Pioneer on 127.0.0.1:PORT, as MobileSim does (off by default)")
      ->check(wmaze::cli::range(1, 65535));
  app.add_option("--firmware", a.firmware,
                 "host: the firmware cores through the host port; qemu:lm3s6965 or qemu:stm32f1: the cross-compiled "
                 "images under qemu-system-arm (processor in the loop; --speed 1 or max)");
  app.add_option("--qemu", a.qemu_program, "qemu-system-arm to run (default: from PATH)");
  app.add_option("--image-dir", a.image_dir, "Directory with arcos-<board>.elf and ir-<board>.elf (default: the build tree's cross/<board>/images)");
  app.add_option("--fault", a.faults, "Faults from the start, e.g. pioneer:corrupt=0.01,drop=0.001,delay=0.001,delay_ms=50");
  app.add_option("--slip", a.slip, "Relative std. dev. of encoder travel per ms (odometry slip)")->check(wmaze::cli::range(0.0, 1.0));
  app.add_option("--sonar-noise", a.sonar_noise, "Std. dev. of sonar ranges, metres")->check(wmaze::cli::range(0.0, 1.0));
  app.add_option("--seed", a.seed, "Seed of the noise and fault streams");
  app.add_flag("--lockstep", a.lockstep,
               "With --speed max: the clock runs only as the host's 'idle' reports on the control socket allow, so "
               "one seed gives one run (wmaze sim-run does this; other clients leave the clock stopped)");
  app.add_option("--watchdog", a.watchdog,
                 "robot: the ARCOS watchdog (2 s without a packet stops the robot) counts robot time, as on a real "
                 "Pioneer; wall: it counts wall time, for clients that refresh their commands by the wall clock "
                 "(ARIA: every 500 ms) at --speed max (host firmware only; docs/sil.md)")
      ->check(CLI::IsMember({"robot", "wall"}));
  app.add_option("--inter-byte-timeout", a.inter_byte_timeout_ms,
                 "A silence this long (ms of robot time) inside a frame abandons it, on both devices (0: never; "
                 "host firmware only)")
      ->check(CLI::Range(0, 60000));
  app.add_option("--view", a.view,
                 "Serve a live view of what the simulator knows (true pose and trail, platform, arena, sonar, IR "
                 "detector, link counters) at [HOST:]PORT, for a browser or Foxglove: 127.0.0.1 unless a host is "
                 "named (then with a warning); port 0: any free one; the URL goes to stderr (docs/view.md)")
      ->check(wmaze::view::endpoint_check());
  wmaze::cli::check_numbers(app);
}

// From here on a stop signal only asks the loop to end (before it starts: at once), so the way out is main's.
// A caller may hand them over blocked (wmaze's SimProcess does, so that its death signal waits for these handlers).
void take_stop_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigaddset(&stops, SIGHUP);
  ::sigprocmask(SIG_UNBLOCK, &stops, nullptr);
}

// --speed: 1, a factor N > 0, or max (0).
double parse_speed(const std::string& text) {
  if (text == "max") return 0.0;
  double speed = 0.0;
  bool ok = false;
  try {
    ok = wmaze::cli::read_real(text, speed).empty() && speed > 0.0;
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) throw UsageError("--speed " + text + ": want 1, a factor N > 0, or max");
  return speed;
}

// --firmware qemu:<board>: the board's images and qemu-system-arm must be there (fills in their defaults).
void check_qemu_firmware(Args& a, double speed) {
  std::string board;
  try {
    board = wmaze::sim::qemu_board_of(a.firmware);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (speed > 0.0 && speed != 1.0) {
    throw UsageError("--speed " + a.speed_text + " with --firmware " + a.firmware +
                     ": QEMU's clock runs at real time (1) or as fast as it can (max), not at a factor N");
  }
  if (a.image_dir.empty()) a.image_dir = default_image_dir(board).string();
  for (const char* image : {"arcos", "ir"}) {
    const fs::path elf = fs::path(a.image_dir) / (std::string(image) + "-" + board + ".elf");
    if (!fs::is_regular_file(elf)) {
      throw UsageError("--firmware " + a.firmware + ": no image " + elf.string() +
                       " (build the cross images: cmake --build build, or give --image-dir)");
    }
  }
  try {
    a.qemu_program = wmaze::sim::find_qemu(a.qemu_program);
  } catch (const wmaze::sim::QemuError& e) {
    throw UsageError("--firmware " + a.firmware + ": " + e.what());
  }
}

// The simulator's options from the command line; bad input throws UsageError.
wmaze::sim::SimOptions sim_options(Args& a) {
  wmaze::sim::SimOptions o;
  o.speed = parse_speed(a.speed_text);
  if (a.firmware != "host") check_qemu_firmware(a, o.speed);
  o.firmware = a.firmware;
  o.qemu_program = a.qemu_program;
  o.qemu_image_dir = a.image_dir;
  try {
    for (const std::string& f : a.faults) parse_fault(f, o);
    o.scenario = wmaze::world::load_scenario(find_scenario(a.scenario_name));
  } catch (const CLI::ValidationError& e) {
    throw UsageError(e.what());
  } catch (const wmaze::world::ScenarioError& e) {
    throw UsageError(e.what());
  }
  o.link_dir = a.link_dir;
  o.tcp_port = a.tcp_port;
  o.body.slip_sd = a.slip;
  o.body.sonar_noise_m = a.sonar_noise;
  o.body.noise_seed = a.seed;
  o.fault_seed = a.seed;
  o.lockstep = a.lockstep;
  o.watchdog_wall = a.watchdog == "wall";
  o.inter_byte_timeout_ms = a.inter_byte_timeout_ms;
  if ((o.watchdog_wall || a.inter_byte_timeout_ms != wmaze::firmware::link::kDefaultInterByteTimeoutMs) &&
      a.firmware != "host") {
    throw UsageError("--watchdog wall and --inter-byte-timeout need --firmware host (the images keep their "
                     "robot-time watchdog and their 100 ms timeout)");
  }
  if (a.lockstep && (o.speed > 0.0 || a.firmware != "host" || a.tcp_port > 0))
    throw UsageError("--lockstep needs --speed max and --firmware host, without --tcp");
  return o;
}

// Starts the simulator, announces its status (stdout, and --status atomically), and runs it until a stop signal.
void run_simulator(wmaze::sim::SimOptions o, const std::string& status_file, wmaze::sim::SimView* view) {
  wmaze::sim::Simulator sim(std::move(o));
  if (view != nullptr) {
    sim.set_watcher([view](const wmaze::sim::Simulator& s) { view->observe(s); }, wmaze::sim::SimView::kPeriodMs);
  }
  sim.start();
  const std::string status = sim.status_json();
  if (!status_file.empty()) {
    const std::string tmp = status_file + ".tmp";
    std::ofstream(tmp) << status << '\n';
    fs::rename(tmp, status_file);
  }
  std::printf("%s\n", status.c_str());
  std::fflush(stdout);
  sim.run(g_stop);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmaze-sim - the Pioneer (ARCOS) and IR-board firmware cores against the simulated arena, on ptys"};
  Args args;
  add_options(app, args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return e.get_exit_code() == 0 ? 0 : 2;
  }
  const OwnedDir owned(args.own_link_dir ? fs::path(args.link_dir) : fs::path());
  take_stop_signals();
  wmaze::sim::SimOptions o;
  try {
    o = sim_options(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "wmaze-sim: %s\n", e.what());
    return 2;
  }
  // The view first: an address that cannot be used is bad input (exit code 2), found before any pty is made.
  std::unique_ptr<wmaze::sim::SimView> view;
  if (!args.view.empty()) {
    std::string command = "wmaze-sim";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    try {
      view = std::make_unique<wmaze::sim::SimView>(args.view, o.scenario, command);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "wmaze-sim: %s\n", e.what());
      return 2;
    }
  }
  try {
    run_simulator(std::move(o), args.status_file, view.get());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmaze-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
