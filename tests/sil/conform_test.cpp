// wmaze-proto conform and sniff end to end: the suite against wmaze-sim (host port and QEMU backends, Pioneer and IR
// board), against a test double that breaks one rule per run (each makes exactly its check fail), and sniff between
// our own client and wmaze-sim.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <asio/io_context.hpp>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "robot/arcos_client.hpp"
#include "free_port.hpp"
#include "run/sim_process.hpp"

namespace wmaze {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Statuses = std::map<std::string, std::string>;

// A program of ours in the background, its stdout to a file; SIGTERM and reaped at the end.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const fs::path& stdout_file) {
    std::vector<std::string> args = argv;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      const int fd = ::open(stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) ::dup2(fd, STDOUT_FILENO);
      std::vector<char*> cargs;
      for (auto& a : args) cargs.push_back(a.data());
      cargs.push_back(nullptr);
      ::execv(cargs[0], cargs.data());
      ::_exit(127);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { stop(); }
  int stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    int st = 0;
    ::waitpid(pid_, &st, 0);
    pid_ = -1;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

bool wait_for_path(const fs::path& p, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (fs::exists(p, ec)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

struct Conform {
  int code = -1;
  Json report;
  std::string output;
  std::string errors;
  Statuses statuses;
};

Conform run_conform(const std::string& args) {
  Conform c;
  static int calls = 0;
  const fs::path errors = fs::path(::testing::TempDir()) / ("conform-stderr-" + std::to_string(::getpid()) + "-" + std::to_string(++calls));
  const std::string command = std::string(WMAZE_PROTO_PROGRAM) + " conform " + args + " </dev/null 2>" + errors.string();
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return c;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) c.output += buf;
  const int st = ::pclose(p);
  c.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(errors);
  c.errors.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::error_code ec;
  fs::remove(errors, ec);
  c.report = Json::parse(c.output, nullptr, false);
  if (!c.report.is_discarded() && c.report.contains("checks")) {
    for (const auto& check : c.report["checks"]) c.statuses[check["id"].get<std::string>()] = check["status"].get<std::string>();
  }
  return c;
}

std::string describe(const Conform& c) {
  if (c.report.is_discarded() || !c.report.contains("checks")) return c.output;
  std::string out;
  for (const auto& check : c.report["checks"])
    out += check["status"].get<std::string>() + " " + check["id"].get<std::string>() + ": " + check["seen"].get<std::string>() + "\n";
  return out;
}

// Every check of the report has the status given, or PASS when not named.
void expect_statuses(const Conform& c, const Statuses& expected_not_pass, const std::set<std::string>& must_exist) {
  ASSERT_FALSE(c.statuses.empty()) << c.output << c.errors;
  for (const auto& id : must_exist) EXPECT_TRUE(c.statuses.count(id)) << "no check " << id << "\n" << describe(c);
  for (const auto& [id, status] : c.statuses) {
    const auto it = expected_not_pass.find(id);
    EXPECT_EQ(status, it == expected_not_pass.end() ? "PASS" : it->second) << id << "\n" << describe(c);
  }
  bool any_fail = false;
  for (const auto& [id, status] : c.statuses) any_fail = any_fail || status == "FAIL";
  EXPECT_EQ(c.code, any_fail ? 1 : 0);
}

const std::set<std::string> kArcosChecks{"handshake", "identity", "quiet_before_open", "open", "config_size", "config_fields",
                                         "sip_period", "sonar_ranges", "sonar_enable", "encoder_stream", "simstat_stream",
                                         "enable", "vel", "rvel", "vel2", "move", "head", "watchdog", "resync_garbage",
                                         "bad_checksum", "interbyte_timeout", "close", "reconnect_encoder_stream",
                                         "reconnect_io_stream", "reconnect_simstat_stream", "reconnect_parameters"};
const std::set<std::string> kIrChecks{"handshake", "identity", "quiet_before_open", "ir_open", "ir_config", "ir_status_period",
                                      "ir_status_fields", "ir_settings", "resync_garbage", "bad_checksum", "interbyte_timeout",
                                      "close", "reconnect_settings"};

// What wmaze-sim is allowed to fail: nothing. Before the emulator fixes of issue #16 (main's 4102310) these two failed,
// reconnect_simstat_stream (10 SIMSTAT in the 10 SIPs of a new session, fault 1) and interbyte_timeout (the command
// after a cut frame swallowed until more bytes came, fault 2, on both images); after them every check passes.
const Statuses kSimPioneerToday{};
const Statuses kSimIrToday{};

// --- against wmaze-sim ---

// --speed 2 (and --time-scale 2) halves the run; every check holds in robot time, the wall-time ones are scaled.
TEST(ConformSim, the_host_port_pioneer_passes_every_check_but_todays_known_faults) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "2", "--firmware", "host"});
  const Conform c = run_conform(sim.pioneer() + " --yes --json --time-scale 2");
  expect_statuses(c, kSimPioneerToday, kArcosChecks);
  EXPECT_EQ(c.report["identity"]["class"], "Pioneer");
}

TEST(ConformSim, the_ir_board_is_recognised_by_its_identity_and_passes_its_suite) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "2", "--firmware", "host"});
  const Conform c = run_conform(sim.ir() + " --json --time-scale 2");  // no --yes needed: nothing moves
  EXPECT_EQ(c.report["suite"], "ir");
  expect_statuses(c, kSimIrToday, kIrChecks);
}

// The simulator's true pose (SIMSTAT through our own client), to see that nothing moved.
std::array<std::int64_t, 3> true_pose(const std::string& pioneer) {
  asio::io_context io;
  robot::ArcosClient client(io);
  client.connect(pioneer);
  const auto stat = client.sim_stat();
  client.disconnect();
  if (!stat) return {-1, -1, -1};
  return {stat->true_x, stat->true_y, stat->true_th};
}

using test::free_port;

// Over TCP, as against MobileSim; the pose is read back through the pty.
TEST(ConformSim, safe_mode_over_tcp_skips_every_moving_check_and_leaves_the_robot_where_it_was) {
  const int port = free_port();
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "2", "--firmware", "host", "--tcp", std::to_string(port)});
  const auto before = true_pose(sim.pioneer());
  const Conform c = run_conform("tcp:127.0.0.1:" + std::to_string(port) + " --safe --json --time-scale 2");
  Statuses expected = kSimPioneerToday;
  for (const char* id : {"enable", "vel", "rvel", "vel2", "move", "head", "watchdog"}) expected[id] = "SKIP";
  expect_statuses(c, expected, kArcosChecks);
  EXPECT_EQ(true_pose(sim.pioneer()), before);
}

// Processor in the loop: the cross-compiled image under QEMU (--speed 1 only). Its board clock runs at 0.85-0.93x of
// real time there (QEMU's own work between the guest's ticks is not counted, docs/sil.md "Time with QEMU"): a SIP
// every ~110-117 ms of wall time. That is the target's time scale, so the suite is told it.
TEST(ConformSimQemu, the_qemu_pioneer_passes_every_check_but_todays_known_faults) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "1", "--firmware", "qemu:lm3s6965"});
  const Conform c = run_conform(sim.pioneer() + " --yes --json --time-scale 0.9");
  expect_statuses(c, kSimPioneerToday, kArcosChecks);
}

TEST(ConformSimQemu, the_qemu_ir_board_passes_its_suite) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "1", "--firmware", "qemu:lm3s6965"});
  const Conform c = run_conform(sim.ir() + " --json --time-scale 0.9");  // the same QEMU clock as the Pioneer's
  expect_statuses(c, kSimIrToday, kIrChecks);
}

// --- against the broken test double ---

struct Variant {
  const char* rule;
  const char* failing_check;  // nullptr: none
  const char* status = "FAIL";  // what that check reports
};

class ConformBroken : public ::testing::TestWithParam<Variant> {};

TEST_P(ConformBroken, each_broken_rule_fails_exactly_its_check) {
  const Variant v = GetParam();
  const fs::path dir = fs::path(::testing::TempDir()) / (std::string("conform-broken-") + v.rule + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path link = dir / "pioneer";
  Child server({WMAZE_BROKEN_ARCOS_PROGRAM, "--link", link.string(), "--break", v.rule, "--speed", "2"}, dir / "server.out");
  ASSERT_TRUE(wait_for_path(link, std::chrono::milliseconds(5000)));
  const Conform c = run_conform(link.string() + " --yes --json --time-scale 2");
  // The double has no simulator hook: the SIMSTAT checks are skipped; an oversized CONFIG leaves no fields to read.
  Statuses expected{{"simstat_stream", "SKIP"}, {"reconnect_simstat_stream", "SKIP"}};
  if (v.failing_check != nullptr) expected[v.failing_check] = v.status;
  if (std::string(v.rule) == "config-oversized") expected["config_fields"] = "SKIP";
  expect_statuses(c, expected, kArcosChecks);
  server.stop();
  std::error_code ec;
  fs::remove_all(dir, ec);
}

INSTANTIATE_TEST_SUITE_P(
    Rules, ConformBroken,
    ::testing::Values(Variant{"none", nullptr}, Variant{"sip-period", "sip_period"},
                      Variant{"config-oversized", "config_size"}, Variant{"config-like-p3dx", "config_size", "DEVIATES"},
                      Variant{"no-watchdog", "watchdog"},
                      Variant{"stale-stream", "reconnect_encoder_stream"}, Variant{"no-resync", "resync_garbage"},
                      Variant{"no-interbyte-timeout", "interbyte_timeout"},
                      Variant{"bad-checksum-accepted", "bad_checksum"}),
    [](const ::testing::TestParamInfo<Variant>& variant) {
      std::string n = variant.param.rule;
      for (char& ch : n)
        if (ch == '-') ch = '_';
      return n;
    });

// --- usage ---

TEST(ConformUsage, a_target_that_cannot_be_opened_or_bad_options_exit_with_2) {
  EXPECT_EQ(run_conform(::testing::TempDir() + "/no-such-device --safe").code, 2);
  EXPECT_EQ(run_conform("tcp:127.0.0.1 --safe").code, 2);  // no port
  EXPECT_EQ(run_conform("/dev/null --safe --baud 12345").code, 2);
  EXPECT_EQ(run_conform("/dev/null --safe --time-scale nan").code, 2);
  EXPECT_EQ(run_conform("--safe").code, 2);  // no target
}

TEST(ConformUsage, moving_checks_without_a_terminal_and_without_yes_are_skipped) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "2", "--firmware", "host"});
  const Conform c = run_conform(sim.pioneer() + " --json --time-scale 2");  // stdin is /dev/null: nobody to ask
  Statuses expected = kSimPioneerToday;
  for (const char* id : {"enable", "vel", "rvel", "vel2", "move", "head", "watchdog"}) expected[id] = "SKIP";
  expect_statuses(c, expected, kArcosChecks);
  EXPECT_NE(c.errors.find("--yes"), std::string::npos) << c.errors;
}

TEST(ConformUsage, a_silent_target_fails_the_handshake_with_exit_code_1) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  const Conform c = run_conform(slave + " --safe --json");  // nobody answers on the master side
  ::close(master);
  EXPECT_EQ(c.code, 1);
  ASSERT_EQ(c.statuses.size(), 1u) << c.output;
  EXPECT_EQ(c.statuses.at("handshake"), "FAIL");
  EXPECT_NE(c.report["checks"][0]["seen"].get<std::string>().find("no answer to SYNC0"), std::string::npos) << c.output;
}

TEST(ConformUsage, help_and_version) {
  const Conform help = run_conform("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.output.find("--safe"), std::string::npos) << help.output;
  FILE* p = ::popen((std::string(WMAZE_PROTO_PROGRAM) + " --version").c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[256] = {};
  ASSERT_NE(std::fgets(buf, sizeof buf, p), nullptr);
  EXPECT_EQ(::pclose(p), 0);
  EXPECT_EQ(std::string(buf).rfind("wmaze-proto ", 0), 0u) << buf;
}

// --- sniff ---

TEST(Sniff, forwards_a_whole_session_unchanged_and_decodes_both_directions_with_time_stamps) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "1", "--firmware", "host"});
  const fs::path dir = fs::path(::testing::TempDir()) / ("sniff-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path link = dir / "client";
  const fs::path out = dir / "sniff.jsonl";
  Child sniff({WMAZE_PROTO_PROGRAM, "sniff", sim.pioneer(), "--link", link.string(), "--summary"}, out);
  ASSERT_TRUE(wait_for_path(link, std::chrono::milliseconds(5000)));
  {
    asio::io_context io;
    robot::ArcosClient client(io);
    client.connect(link.string());  // through the sniffer: handshake, OPEN, CONFIG, SONAR, ENABLE
    ASSERT_TRUE(client.vel(0.1));
    ASSERT_TRUE(client.wait_sips(10));
    EXPECT_GT(client.state().x_m, 0.02);
    ASSERT_TRUE(client.stop());
    ASSERT_TRUE(client.wait_sips(5));
    client.disconnect();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(sniff.stop(), 0);
  std::ifstream in(out);
  std::string line;
  std::vector<Json> lines;
  while (std::getline(in, line)) lines.push_back(Json::parse(line));
  ASSERT_GT(lines.size(), 10u);
  EXPECT_TRUE(lines.front().contains("sniff"));
  EXPECT_TRUE(lines.back().contains("summary"));
  std::multiset<std::string> host, device;
  double last_t = 0.0;
  std::size_t rejected = 0;
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    const Json& j = lines[i];
    ASSERT_TRUE(j.contains("t") && j.contains("dir")) << j.dump();
    EXPECT_GE(j["t"].get<double>(), last_t);
    last_t = j["t"].get<double>();
    if (j.contains("rejected")) {
      ++rejected;
      continue;
    }
    (j["dir"] == "host->device" ? host : device).insert(j["packet"].get<std::string>());
  }
  EXPECT_EQ(rejected, 0u);
  for (const char* p : {"SYNC0", "SYNC1", "SYNC2", "CONFIG", "ENABLE", "VEL", "CLOSE"}) EXPECT_TRUE(host.count(p)) << p;
  for (const char* p : {"SYNC0", "SYNC1", "SYNC2", "SIP", "CONFIG"}) EXPECT_TRUE(device.count(p)) << p;
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST(Sniff, a_device_that_cannot_be_opened_exits_with_2) {
  FILE* p = ::popen((std::string(WMAZE_PROTO_PROGRAM) + " sniff " + ::testing::TempDir() + "/no-such-device --link " +
                     ::testing::TempDir() + "/sniff-never 2>&1")
                        .c_str(),
                    "r");
  ASSERT_NE(p, nullptr);
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) {
  }
  const int st = ::pclose(p);
  EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 2);
}

}  // namespace
}  // namespace wmaze
