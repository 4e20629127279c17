// A faulty link never yields a wrong result: `wmaze sim-run` / `wmaze run` through wmaze-sim's fault options and
// hang-ups either fail with a clear message or give numbers that obey the geometric floor and match a clean run's
// (within its 95 % CI); and with one seed, a run through faults and noise is the same run every time.
// The tests drive the programs and read only what they print and write (exit code, stderr, the run folder).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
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

#include <asio/io_context.hpp>

#include "robot/arcos_client.hpp"
#include "run/run_options.hpp"
#include "wmaze/protocol/commands.hpp"
#include "sim/world/kinematics.hpp"
#include "run/sim_process.hpp"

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

// What clean runs give: learner seeds 2008-2019 without faults, 20 training episodes each. sim-run keeps
// wmaze-sim's clock in lockstep with the host, so each of these runs, and each faulty run below with its fault
// seed, is the same every time: a bound that holds holds on every machine. One run's own CI is not the bound:
// learning is chaotic, so a fault's perturbation makes the run another draw from the distribution of runs, and
// one clean run's CI of its 20 episodes left out 2 of 6 other clean seeds (34.3 [26.1, 42.5] against 29.5-41.7).
// The bound is the 95 % prediction interval of one more run: mean +- t(0.975, n-1) sd sqrt(1 + 1/n). Five seeds
// estimated the spread too unsteadily: once the sonar arrays fired side by side, seeds 2008-2012 happened to
// lie within 36.4-43.2 ([32.1, 48.3]), while twelve span 27.4-43.2 (sd 5.3).
struct CleanRuns {
  std::vector<double> means;
  double low = 0.0, high = 0.0;
  bool mostly_found = true;  // every clean run found the platform in most training episodes
};

const CleanRuns& clean_runs() {
  static const CleanRuns runs = [] {
    constexpr std::array<int, 12> kSeeds{2008, 2009, 2010, 2011, 2012, 2013, 2014, 2015, 2016, 2017, 2018, 2019};
    constexpr double kT975Df11 = 2.201;  // Student's t, 97.5 % quantile, 11 degrees of freedom
    // Four at a time (each is a wmaze and a wmaze-sim), in seed order.
    std::vector<ProgramRun> done;
    for (std::size_t first = 0; first < kSeeds.size(); first += 4) {
      std::vector<std::future<ProgramRun>> pending;
      for (std::size_t i = first; i < first + 4 && i < kSeeds.size(); ++i) {
        pending.push_back(std::async(std::launch::async, [seed = kSeeds[i]] { return sim_run(seed, "", 0); }));
      }
      for (auto& f : pending) done.push_back(f.get());
    }
    CleanRuns c;
    for (const ProgramRun& r : done) {
      if (r.exit_code != 0) throw std::runtime_error("a clean run failed: " + r.err);
      const nlohmann::json t = phase(r.folder, "training");
      c.means.push_back(t.at("mean_moves").get<double>());
      if (2 * t.at("not_found").get<int>() >= t.at("episodes").get<int>()) c.mostly_found = false;
    }
    const double n = static_cast<double>(c.means.size());
    double mean = 0.0, ss = 0.0;
    for (double m : c.means) mean += m / n;
    for (double m : c.means) ss += (m - mean) * (m - mean);
    const double half = kT975Df11 * std::sqrt(ss / (n - 1.0)) * std::sqrt(1.0 + 1.0 / n);
    c.low = mean - half;
    c.high = mean + half;
    return c;
  }();
  return runs;
}

// The faulty run's training mean lies within the clean runs' prediction interval, and it finds the platform
// where clean runs mostly do (a robot whose commands never took finds nothing in 20 episodes: 50 moves each).
void expect_the_clean_training(const fs::path& folder) {
  const CleanRuns& clean = clean_runs();
  const nlohmann::json training = phase(folder, "training");
  ASSERT_FALSE(training.is_null()) << folder;
  const double moves = training.at("mean_moves").get<double>();
  EXPECT_GE(moves, clean.low) << folder;
  EXPECT_LE(moves, clean.high) << folder;
  if (clean.mostly_found) {
    EXPECT_LT(training.at("not_found").get<int>(), training.at("episodes").get<int>()) << folder;
  }
}

// Either a clear failure (a message naming the device; exit 2 when the device never came up, with no folder;
// exit 1 once episodes ran, the folder marked partial) or a result that obeys the floor and whose training mean
// lies where clean runs put theirs.
void expect_right_or_a_clear_failure(const ProgramRun& r, const std::string& what) {
  SCOPED_TRACE(what);
  const CleanRuns& clean = clean_runs();
  if (r.exit_code != 0) {
    EXPECT_EQ(r.exit_code, fs::exists(r.folder / "summary.json") ? 1 : 2) << r.err;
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
  std::printf("  %s: training %.1f moves (clean runs %.1f-%.1f, 95 %% prediction interval [%.1f, %.1f]), %.1f after "
              "training, %d episodes redone\n",
              what.c_str(), moves, *std::min_element(clean.means.begin(), clean.means.end()),
              *std::max_element(clean.means.begin(), clean.means.end()), clean.low, clean.high,
              eval.at("mean_moves").get<double>(), s.value("episodes_redone", -1));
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

// The results of a run: every episode (episodes.csv), the summary with its link counters (summary.json: no wall
// times or paths in it) and the robot time (parameters.json).
std::string results_of(const ProgramRun& r) {
  const nlohmann::json p = nlohmann::json::parse(slurp(r.folder / "parameters.json"));
  return slurp(r.folder / "episodes.csv") + slurp(r.folder / "summary.json") + "robot_s " +
         p.at("devices").at("robot_s").dump();
}

// One seed, one run: odometry slip, sonar noise and 1 % corrupted bytes, twice, give the same episodes, link
// counters and robot time (and the same exit code: a run that gives up gives up at the same episode); the noise
// does change them (so the comparison can fail), and so does another seed.
TEST(Lockstep, a_noisy_faulty_sim_run_gives_the_same_numbers_twice_with_one_seed) {
  const auto run = [](int seed, bool noise) {
    std::string args = "sim-run --speed max --no-untrained --training " + std::to_string(kTraining) +
                       " --evaluation " + std::to_string(kEvaluation) + " --seed " + std::to_string(seed) +
                       " --sim-arg=--fault --sim-arg=pioneer:corrupt=0.01";
    if (noise) args += " --sim-arg=--slip --sim-arg=0.02 --sim-arg=--sonar-noise --sim-arg=0.05";
    const ProgramRun r = wmaze(args, "run");
    EXPECT_TRUE(fs::exists(r.folder / "summary.json")) << r.err;
    return r;
  };
  const ProgramRun a = run(2008, true);
  const ProgramRun b = run(2008, true);
  EXPECT_EQ(a.exit_code, b.exit_code) << a.err << b.err;
  EXPECT_EQ(results_of(a), results_of(b));
  EXPECT_NE(results_of(a), results_of(run(2008, false)));
  EXPECT_NE(results_of(a), results_of(run(2009, true)));
  const nlohmann::json p = nlohmann::json::parse(slurp(a.folder / "parameters.json"));
  const nlohmann::json training = phase(a.folder, "training");
  std::printf("  noisy, corrupt=0.01, seed 2008, twice: exit %d, %zu episodes, training %.2f moves, robot %.1f s\n",
              a.exit_code, episodes(a.folder).size(), training.is_null() ? 0.0 : training.at("mean_moves").get<double>(),
              p.at("devices").at("robot_s").get<double>());
}

// A frame that passes the checksum but is not what was sent (two flipped bits that cancel) can change a working
// limit for good: SETRV 1 left every turn of one noisy faulty run at 1 deg/s, its steps ran on while the resent
// RVEL never showed, and its episodes came out below the floor. The client finds such a limit in the CONFIG and
// sets the session's again.
TEST(VerifiedState, a_working_limit_changed_on_the_wire_is_set_again) {
  app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "max"});
  asio::io_context io;
  robot::ArcosClient arcos(io, robot::ArcosOptions{});
  arcos.connect(sim.pioneer());
  ASSERT_TRUE(arcos.config().has_value());
  const std::int64_t rot_vel_max = arcos.config()->rot_vel_max;
  const std::int64_t trans_vel_max = arcos.config()->trans_vel_max;
  ASSERT_GT(rot_vel_max, 1);
  ASSERT_TRUE(arcos.ensure_limits());
  EXPECT_EQ(arcos.stats().limit_retries, 0u);  // nothing to set again
  ASSERT_TRUE(arcos.command_int(protocol::command::kSetRv, 1));
  ASSERT_TRUE(arcos.command_int(protocol::command::kSetV, 50));
  ASSERT_TRUE(arcos.wait_sips(2));
  ASSERT_TRUE(arcos.ensure_limits());
  EXPECT_EQ(arcos.stats().limit_retries, 1u);
  EXPECT_EQ(arcos.config()->rot_vel_max, rot_vel_max);
  EXPECT_EQ(arcos.config()->trans_vel_max, trans_vel_max);
  // And the robot turns at the commanded rate again.
  ASSERT_TRUE(arcos.set_speeds(0.0, 0.4));
  ASSERT_TRUE(arcos.wait_sips(arcos.sips_to_reach(0.0, 0.4) + 1));
  EXPECT_NEAR(arcos.state().rot_vel_rps, 0.4, 0.05);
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
