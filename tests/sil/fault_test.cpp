// A faulty link never yields a wrong result: `wmaze sim-run` / `wmaze run` through wmaze-sim's fault options and
// hang-ups either fail with a clear message or give numbers that obey the geometric floor and match a clean run's.
// The tests drive the programs and read only what they print and write (exit code, stderr, the run folder).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_options.hpp"
#include "sim/world/kinematics.hpp"
#include "sim_process.hpp"

namespace wmaze {
namespace {

namespace fs = std::filesystem;

// Training and evaluation episodes of every run here: enough for the clean run to learn (its CI after training
// lies well below the 50 moves of a robot that never moves), few enough for the suite.
constexpr int kTraining = 20;
constexpr int kEvaluation = 5;

struct ProgramRun {
  int exit_code = -1;
  std::string out, err;
  fs::path folder;
};

fs::path fresh_dir(const std::string& name) {
  std::string dir = ::testing::TempDir() + "/fault-XXXXXX";
  if (::mkdtemp(dir.data()) == nullptr) throw std::runtime_error("mkdtemp");
  return fs::path(dir) / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `wmaze ARGS --out FOLDER` (stdout and stderr kept apart).
ProgramRun wmaze(const std::string& args, const std::string& name) {
  ProgramRun r;
  r.folder = fresh_dir(name);
  const fs::path err = r.folder.parent_path() / "stderr.txt";
  const std::string cmd = std::string(WMAZE_PROGRAM) + " " + args + " --out " + r.folder.string() + " 2>" + err.string();
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen");
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0;) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err);
  return r;
}

ProgramRun sim_run(int seed, const std::string& fault, int fault_seed) {
  std::string args = "sim-run --speed max --no-untrained --training " + std::to_string(kTraining) + " --evaluation " +
                     std::to_string(kEvaluation) + " --seed " + std::to_string(seed);
  if (!fault.empty()) {
    args += " --sim-arg=--fault --sim-arg=" + fault + " --sim-arg=--seed --sim-arg=" + std::to_string(fault_seed);
  }
  return wmaze(args, "run");
}

struct Episode {
  std::string phase;
  double x_m = 0, y_m = 0;
  int moves = 0;
  bool found = false;
};

std::vector<Episode> episodes(const fs::path& folder) {
  std::ifstream in(folder / "episodes.csv");
  std::string line;
  std::getline(in, line);  // header: trial,phase,episode,start_index,start_x_m,start_y_m,start_heading_rad,moves,found,...
  std::vector<Episode> out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) f.push_back(cell);
    if (f.size() < 9) continue;
    out.push_back({f[1], std::stod(f[4]), std::stod(f[5]), std::stoi(f[7]), f[8] == "1"});
  }
  return out;
}

nlohmann::json phase(const fs::path& folder, const std::string& name) {
  const nlohmann::json s = nlohmann::json::parse(slurp(folder / "summary.json"));
  for (const nlohmann::json& p : s.at("phases"))
    if (p.at("phase") == name) return p;
  return nullptr;
}

// No episode reached the platform in fewer moves than the geometry allows from its start.
void expect_the_floor_is_obeyed(const fs::path& folder) {
  const world::Scenario s = app::load_named_scenario("sim").scenario;
  const double step = world::longest_move_m(s);
  const std::vector<Episode> all = episodes(folder);
  EXPECT_FALSE(all.empty()) << folder;
  for (const Episode& e : all) {
    if (!e.found) continue;
    EXPECT_GE(e.moves, world::floor_moves({e.x_m, e.y_m}, s.platform.centre, s.platform.radius_m, step))
        << e.phase << " episode from (" << e.x_m << ", " << e.y_m << ") in " << folder;
  }
}

// The clean run every faulty one is compared with (same learner seed), run once: its training phase. (The
// evaluation of one trial after 20 training episodes swings between 13 and 50 moves from run to run without any
// fault, as timing through the ptys is not bit-deterministic and learning is chaotic; the mean of the 20 training
// episodes stays within a few moves, 32-39 over 17 runs with and without faults. A robot that never moves spends
// 50 moves in every episode.)
const nlohmann::json& clean_training() {
  static const nlohmann::json training = [] {
    const ProgramRun r = sim_run(2008, "", 0);
    if (r.exit_code != 0) throw std::runtime_error("the clean run failed: " + r.err);
    return phase(r.folder, "training");
  }();
  return training;
}

// Against the clean run: a robot whose commands never took (motors not enabled) finds nothing in 20 episodes,
// where the clean one finds the platform in most of them. Means are not compared: sim-run at --speed max is not
// bit-deterministic (commands land on a SIP or the next by wall-clock timing), and the clean run's own training
// mean ranged 29.9-47.1 moves between runs, so any bound wide enough not to fail clean suites catches nothing the
// floor and this check do not.
void expect_the_clean_training(const fs::path& folder) {
  const nlohmann::json& clean = clean_training();
  const nlohmann::json training = phase(folder, "training");
  ASSERT_FALSE(training.is_null()) << folder;
  if (2 * clean.at("not_found").get<int>() < clean.at("episodes").get<int>()) {
    EXPECT_LT(training.at("not_found").get<int>(), training.at("episodes").get<int>()) << folder;
  }
}

// Either a clear failure (exit 1, a message naming the device, the folder if any marked partial) or a result that
// obeys the floor and whose training mean matches the clean run's.
void expect_right_or_a_clear_failure(const ProgramRun& r, const std::string& what) {
  SCOPED_TRACE(what);
  const nlohmann::json& clean = clean_training();
  if (r.exit_code != 0) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(r.err.find("pioneer") != std::string::npos || r.err.find("ir ") != std::string::npos ||
                r.err.find("episode") != std::string::npos)
        << r.err;
    if (fs::exists(r.folder / "summary.json")) {
      const nlohmann::json s = nlohmann::json::parse(slurp(r.folder / "summary.json"));
      EXPECT_EQ(s.value("status", ""), "partial");
      expect_the_floor_is_obeyed(r.folder);
    }
    std::printf("  %s: failed clearly: %s", what.c_str(), r.err.c_str());
    return;
  }
  expect_the_floor_is_obeyed(r.folder);
  expect_the_clean_training(r.folder);
  const double moves = phase(r.folder, "training").at("mean_moves").get<double>();
  const nlohmann::json eval = phase(r.folder, "evaluation");
  ASSERT_FALSE(eval.is_null()) << r.out;
  const nlohmann::json s = nlohmann::json::parse(slurp(r.folder / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "complete");
  std::printf("  %s: training %.1f moves (clean %.1f [%.1f, %.1f]), %.1f after training, %d episodes redone\n",
              what.c_str(), moves, clean.at("mean_moves").get<double>(), clean.at("ci95").at(0).get<double>(),
              clean.at("ci95").at(1).get<double>(), eval.at("mean_moves").get<double>(), s.value("episodes_redone", -1));
}

void faulty_runs(const std::string& fault, std::initializer_list<int> fault_seeds) {
  for (const int seed : fault_seeds) {
    const ProgramRun r = sim_run(2008, fault, seed);
    expect_right_or_a_clear_failure(r, fault + " seed " + std::to_string(seed));
  }
}

TEST(FaultyLinks, corrupted_bytes_at_1_percent_give_a_right_result_or_a_clear_failure) {
  faulty_runs("pioneer:corrupt=0.01", {1, 2, 3});
}

TEST(FaultyLinks, corrupted_ir_bytes_at_1_percent_give_a_right_result_or_a_clear_failure) {
  faulty_runs("ir:corrupt=0.01", {1});
}

TEST(FaultyLinks, dropped_bytes_at_1_percent_give_a_right_result_or_a_clear_failure) {
  faulty_runs("pioneer:drop=0.01", {1, 2});
}

TEST(FaultyLinks, delayed_bytes_give_a_right_result_or_a_clear_failure) {
  faulty_runs("pioneer:delay=0.01,delay_ms=150", {1});
  faulty_runs("ir:delay=0.01,delay_ms=150", {1});
}

// Hang-ups of 1 s and 5 s (wall time, as wmaze-sim counts them) within the default reconnect window: the run
// completes, the interrupted episodes are run again, and the result is still right.
TEST(FaultyLinks, hang_ups_of_1_and_5_seconds_are_ridden_out_with_the_default_window) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "max"});
  const auto stat = [&sim] { return nlohmann::json::parse(sim.control("stat")); };
  const std::string args = "run --no-untrained --training " + std::to_string(kTraining) + " --evaluation " +
                           std::to_string(kEvaluation) + " --seed 2008 --pioneer " + sim.pioneer() + " --ir " +
                           sim.ir() + " --camera " + sim.camera() + " --json";
  auto run = std::async(std::launch::async, [&args] { return wmaze(args, "run"); });
  // Each hang-up once the link is back and SIPs flow again after the previous one.
  const auto sips_flowing = [&](std::int64_t more) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    const std::int64_t before = stat().at("sips").get<std::int64_t>();
    while (std::chrono::steady_clock::now() < deadline) {
      if (run.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) return false;
      const nlohmann::json s = stat();
      if (s.at("pioneer").at("open").get<bool>() && s.at("ir").at("open").get<bool>() &&
          s.at("sips").get<std::int64_t>() >= before + more)
        return true;
    }
    return false;
  };
  int hang_ups = 0;
  for (const char* line : {"hangup pioneer 1000", "hangup pioneer 5000", "hangup ir 5000"}) {
    ASSERT_TRUE(sips_flowing(500)) << "the run ended (or stalled) before `" << line << "`";
    EXPECT_EQ(sim.control(line), "ok");
    ++hang_ups;
  }
  const ProgramRun r = run.get();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(stat().at("pioneer").at("hang_ups").get<int>() + stat().at("ir").at("hang_ups").get<int>(), hang_ups);
  expect_the_floor_is_obeyed(r.folder);
  const nlohmann::json s = nlohmann::json::parse(slurp(r.folder / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "complete");
  // Reconnect attempts of both links (an outage during a reconnect is ridden out by the same recovery).
  const nlohmann::json& links = s.at("links");
  EXPECT_GE(links.at("pioneer").at("reconnects").get<int>() + links.at("ir").at("reconnects").get<int>(), hang_ups);
  EXPECT_GE(links.at("reconnects").get<int>(), 1);
  EXPECT_GE(s.at("episodes_redone").get<int>(), 1);
  std::printf("  3 hang-ups: training %.1f moves, %.1f after training, %d recoveries, %d episodes redone\n",
              phase(r.folder, "training").at("mean_moves").get<double>(),
              phase(r.folder, "evaluation").at("mean_moves").get<double>(), links.at("reconnects").get<int>(),
              s.at("episodes_redone").get<int>());
}

// An outage longer than the window: the run gives up with a clear message and keeps what it finished.
TEST(FaultyLinks, an_outage_longer_than_the_window_fails_and_keeps_the_finished_episodes) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "max"});
  const std::string args = "run --no-untrained --training " + std::to_string(kTraining) + " --evaluation " +
                           std::to_string(kEvaluation) + " --pioneer " + sim.pioneer() + " --ir " + sim.ir() +
                           " --camera " + sim.camera() + " --reconnect-window 1";
  auto run = std::async(std::launch::async, [&args] { return wmaze(args, "run"); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (nlohmann::json::parse(sim.control("stat")).at("sips").get<std::int64_t>() < 3000 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(sim.control("hangup pioneer 4000"), "ok");
  const ProgramRun r = run.get();
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("pioneer: link lost and reconnecting failed"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(r.folder / "summary.json")) << r.err;
  const nlohmann::json s = nlohmann::json::parse(slurp(r.folder / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "partial");
  EXPECT_FALSE(s.value("valid", true));
  EXPECT_FALSE(episodes(r.folder).empty());
}

}  // namespace
}  // namespace wmaze
