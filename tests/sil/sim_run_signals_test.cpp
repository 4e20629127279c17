// `wmaze sim-run` killed from outside (SIGKILL, SIGTERM, SIGINT): its wmaze-sim child and temporary link folder go too.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "process_state.hpp"

namespace wmaze {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

using wmaze::test::process_running;

pid_t parent_of(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("PPid:", 0) == 0) return static_cast<pid_t>(std::stol(line.substr(5)));
  }
  return -1;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

// A long real-time `wmaze sim-run` whose temporary folders land in its own TMPDIR, so that what is left is visible.
struct SimRun {
  fs::path root;
  fs::path tmp;
  pid_t wmaze = -1;
  pid_t sim = -1;

  SimRun() {
    std::string t = ::testing::TempDir() + "/sim-run-signals-XXXXXX";
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp");
    root = t;
    tmp = root / "tmp";
    fs::create_directories(tmp);
    const std::vector<std::string> args = {WMAZE_PROGRAM, "sim-run", "--speed", "1", "--training", "100000",
                                           "--evaluation", "1", "--no-untrained", "--cache-dir", WMAZE_TEST_CACHE_DIR,
                                           "--out", (root / "run").string()};
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const std::string log = (root / "log").string();
    const std::string tmpdir = tmp.string();
    wmaze = ::fork();
    if (wmaze == 0) {
      // As a shell's foreground job would have them (a background job of a script starts with SIGINT ignored).
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      ::setenv("TMPDIR", tmpdir.c_str(), 1);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }

  ~SimRun() {
    if (wmaze > 0) {
      ::kill(wmaze, SIGKILL);
      ::waitpid(wmaze, nullptr, 0);
    }
    if (sim > 0 && process_running(sim)) ::kill(sim, SIGKILL);
    std::error_code ec;
    fs::remove_all(root, ec);
  }

  [[nodiscard]] std::string log() const {
    std::ifstream in(root / "log");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  // The simulator's pid from the status file in its link folder, once it is up.
  bool wait_for_simulator() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      for (const fs::directory_entry& e : fs::directory_iterator(tmp)) {
        std::ifstream in(e.path() / "status.json");
        const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
        if (!j.is_discarded() && j.contains("pid")) {
          sim = j["pid"].get<pid_t>();
          return true;
        }
      }
      if (::waitpid(wmaze, nullptr, WNOHANG) == wmaze) {
        wmaze = -1;
        return false;
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    return false;
  }

  // Kills wmaze with `sig`; its wait status.
  int kill_wmaze(int sig) {
    ::kill(wmaze, sig);
    int st = 0;
    ::waitpid(wmaze, &st, 0);
    wmaze = -1;
    return st;
  }
};

TEST(SimRunSignals, sigkill_of_sim_run_takes_its_simulator_and_link_folder_down) {
  SimRun run;
  ASSERT_TRUE(run.wait_for_simulator()) << run.log();
  ASSERT_EQ(parent_of(run.sim), run.wmaze);
  ASSERT_EQ(entries(run.tmp).size(), 1u);
  const int st = run.kill_wmaze(SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << st;
  // Nobody is left to wait for: the simulator's death signal ends it, and it removes the folder it owns.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((process_running(run.sim) || !entries(run.tmp).empty()) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(milliseconds(20));
  EXPECT_FALSE(process_running(run.sim)) << "wmaze-sim " << run.sim << " outlived sim-run";
  EXPECT_EQ(entries(run.tmp), std::vector<std::string>{}) << "left in TMPDIR";
}

TEST(SimRunSignals, sigterm_or_sigint_of_sim_run_stops_its_simulator_and_removes_the_folder_before_it_dies) {
  for (const int sig : {SIGTERM, SIGINT}) {
    SimRun run;
    ASSERT_TRUE(run.wait_for_simulator()) << run.log();
    ASSERT_EQ(parent_of(run.sim), run.wmaze);
    const int st = run.kill_wmaze(sig);
    // It still dies of the signal (what a shell reports), but only after its child has gone: nothing to poll for.
    EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig) << "signal " << sig << ", status " << st << '\n' << run.log();
    EXPECT_FALSE(process_running(run.sim)) << "wmaze-sim " << run.sim << " outlived sim-run (signal " << sig << ")";
    EXPECT_EQ(entries(run.tmp), std::vector<std::string>{}) << "left in TMPDIR (signal " << sig << ")";
  }
}

}  // namespace
}  // namespace wmaze
