// Long runs as users meet them: killed (kill -9, SIGINT, SIGTERM) and resumed, sharded and merged, across MPI
// ranks; every time the results must be the uninterrupted single-process run's, byte for byte (cmp).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run/journal.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wmaze-cluster-test-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Starts PROGRAM ARGS with stdout and stderr to `log`; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log, const std::vector<std::string>& env = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// The exit code, or 128 + the signal that ended it.
int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::vector<std::string>& args, const fs::path& log, const std::vector<std::string>& env = {}) {
  return wait_for(spawn(args, log, env));
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The whole records in a journal log (none when it does not exist yet).
std::size_t records_of(const fs::path& p) { return wmaze::app::JournalLog::read_valid(p, false).size(); }

bool same_bytes(const fs::path& a, const fs::path& b) {
  return std::system(("cmp " + a.string() + " " + b.string()).c_str()) == 0;
}

// summary.json and episodes.csv of every cell, and sweep.json, against the reference folder.
void expect_same_results(const fs::path& got, const fs::path& want, const std::vector<std::string>& cells) {
  for (const std::string& c : cells) {
    for (const char* f : {"summary.json", "episodes.csv"}) {
      EXPECT_TRUE(same_bytes(got / c / f, want / c / f)) << (got / c / f);
    }
  }
  if (fs::exists(want / "sweep.json")) {
    EXPECT_TRUE(same_bytes(got / "sweep.json", want / "sweep.json"));
  }
}

const std::string kProgram = WMAZE_PROGRAM;

// A small sweep: 2 cells x 24 trials of 60 + 2 x 30 episodes, about a second of work on two threads.
std::vector<std::string> sweep_args(const fs::path& cache, const std::string& seed = "2008") {
  return {kProgram, "sweep", "--grid", "lambda=0.7,0.95", "--trials", "24", "--training", "60", "--evaluation", "30",
          "--seed", seed, "--cache-dir", cache.string(), "--threads", "2"};
}
const std::vector<std::string> kCells = {"lambda0.7", "lambda0.95"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

class Cluster : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch(::testing::UnitTest::GetInstance()->current_test_info()->name());
    ASSERT_EQ(run(with(sweep_args(dir_ / "cache"), {"--out", (dir_ / "single").string()}), dir_ / "single.log"), 0)
        << text_of(dir_ / "single.log");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

// kill -9 at random points (after the journal grew, then up to 80 ms more; at most 12 times), resumed each time, then finished:
// the results are the uninterrupted run's.
TEST_F(Cluster, killed_with_sigkill_again_and_again_and_resumed_gives_the_same_bytes) {
  const fs::path run_dir = dir_ / "killed";
  const fs::path log = run_dir / "journal" / "cells.log";
  std::mt19937 rng(20261218);
  std::uniform_int_distribution<int> extra_ms(0, 80);
  int kills = 0;
  std::size_t records_before = 0;
  for (int attempt = 0; attempt < 12; ++attempt) {
    const std::vector<std::string> args =
        with(sweep_args(dir_ / "cache"), {attempt == 0 ? "--out" : "--resume", run_dir.string(), "--quiet"});
    const pid_t pid = spawn(args, dir_ / "killed.log");
    // Wait for at least one more finished trial (or the end), then a random moment more.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    bool exited = false;
    int code = 0;
    while (records_of(log) <= records_before && std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (exited) {
      ASSERT_EQ(code, 0) << text_of(dir_ / "killed.log");
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms(rng)));
    ::kill(pid, SIGKILL);
    if (wait_for(pid) == 128 + SIGKILL) ++kills;
    records_before = records_of(log);
  }
  // Finish whatever is left.
  ASSERT_EQ(run(with(sweep_args(dir_ / "cache"), {"--resume", run_dir.string(), "--quiet"}), dir_ / "killed.log"), 0)
      << text_of(dir_ / "killed.log");
  std::printf("  killed %d times with SIGKILL before the run could finish\n", kills);
  EXPECT_GE(kills, 2) << "the run ended before it could be killed twice: make it longer";
  expect_same_results(run_dir, dir_ / "single", kCells);
  EXPECT_NE(text_of(run_dir / "journal" / "status.json").find("\"complete\""), std::string::npos);
}

// The progress line says "trials K/48": a kill -9 at once must find at least K records in the journal (each is
// written before it is counted, not queued), and the resume must still give the uninterrupted run's bytes. With
// the journal's group commit of an hour, no record is on the disk yet: the page cache alone must keep them.
TEST_F(Cluster, every_trial_the_progress_reports_is_in_the_journal_at_a_kill_9) {
  const fs::path run_dir = dir_ / "reported";
  const fs::path log = run_dir / "journal" / "cells.log";
  const fs::path out = dir_ / "reported.log";
  const pid_t pid = spawn(with(sweep_args(dir_ / "cache"), {"--out", run_dir.string(), "--sync-interval", "3600"}), out);
  long reported = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (reported == 0 && std::chrono::steady_clock::now() < deadline) {
    const std::string text = text_of(out);
    for (std::size_t at = text.find("trials "); at != std::string::npos; at = text.find("trials ", at + 1)) {
      reported = std::max(reported, std::strtol(text.c_str() + at + 7, nullptr, 10));
    }
    if (reported == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGKILL);
  ASSERT_EQ(wait_for(pid), 128 + SIGKILL) << "the run ended before the kill: " << text_of(out);
  ASSERT_GT(reported, 0) << text_of(out);
  std::printf("  the progress said %ld trials; after kill -9 the journal held %zu\n", reported, records_of(log));
  EXPECT_GE(static_cast<long>(records_of(log)), reported) << text_of(out);
  ASSERT_EQ(run(with(sweep_args(dir_ / "cache"), {"--resume", run_dir.string(), "--quiet"}), out), 0) << text_of(out);
  expect_same_results(run_dir, dir_ / "single", kCells);
}

// SIGINT: the running trials finish, the folder says partial, exit 130; SIGTERM likewise (143); resume completes.
TEST_F(Cluster, sigint_and_sigterm_stop_cleanly_with_a_partial_folder_that_resumes) {
  const fs::path run_dir = dir_ / "stopped";
  const fs::path log = run_dir / "journal" / "cells.log";
  int attempt = 0;
  for (const int sig : {SIGINT, SIGTERM}) {
    const pid_t pid =
        spawn(with(sweep_args(dir_ / "cache"), {attempt++ == 0 ? "--out" : "--resume", run_dir.string()}),
              dir_ / "stopped.log");
    const std::size_t before = records_of(log);
    while (records_of(log) <= before) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ::kill(pid, sig);
    ASSERT_EQ(wait_for(pid), 128 + sig) << text_of(dir_ / "stopped.log");
    const std::string status = text_of(run_dir / "journal" / "status.json");
    EXPECT_NE(status.find("\"partial\""), std::string::npos) << status;
    EXPECT_FALSE(fs::exists(run_dir / "sweep.json"));
  }
  EXPECT_NE(text_of(dir_ / "stopped.log").find("continue with --resume"), std::string::npos);
  ASSERT_EQ(run(with(sweep_args(dir_ / "cache"), {"--resume", run_dir.string()}), dir_ / "stopped.log"), 0);
  expect_same_results(run_dir, dir_ / "single", kCells);
}

// A resume with other parameters is refused (exit 2) naming the parameter; so is --out on a journaled folder, and
// a folder of an older journal format.
TEST_F(Cluster, resume_with_other_parameters_is_refused_naming_the_difference) {
  const fs::path log = dir_ / "refused.log";
  EXPECT_EQ(run(with(sweep_args(dir_ / "cache", "2009"), {"--resume", (dir_ / "single").string()}), log), 2);
  EXPECT_NE(text_of(log).find("seed"), std::string::npos) << text_of(log);
  EXPECT_EQ(run({kProgram, "train", "--resume", (dir_ / "single").string()}, log), 2);
  EXPECT_NE(text_of(log).find("not of wmaze train"), std::string::npos) << text_of(log);
  EXPECT_EQ(run(with(sweep_args(dir_ / "cache"), {"--out", (dir_ / "single").string()}), log), 2);
  EXPECT_EQ(run(with(sweep_args(dir_ / "cache"), {"--resume", (dir_ / "nowhere").string()}), log), 2);
  EXPECT_NE(text_of(log).find("no journal there"), std::string::npos) << text_of(log);
  // A folder of the journal's format 1 (JSON lines, an earlier build): refused on resume and merge, naming it.
  const fs::path old = dir_ / "format-1";
  fs::create_directories(old);
  fs::copy(dir_ / "single" / "journal", old / "journal");
  std::string command = text_of(old / "journal" / "command.json");
  const std::size_t at = command.find("wmaze-journal 2");
  ASSERT_NE(at, std::string::npos) << command;
  command.replace(at, 15, "wmaze-journal 1");
  std::ofstream(old / "journal" / "command.json", std::ios::trunc) << command;
  EXPECT_EQ(run(with(sweep_args(dir_ / "cache"), {"--resume", old.string()}), log), 2);
  EXPECT_NE(text_of(log).find("of format \"wmaze-journal 1\""), std::string::npos) << text_of(log);
  EXPECT_EQ(run({kProgram, "merge", old.string(), "--out", (dir_ / "merged-old").string()}, log), 2);
  EXPECT_FALSE(fs::exists(dir_ / "merged-old"));
  // A complete folder resumed again: nothing to run, the same results.
  EXPECT_EQ(run(with(sweep_args(dir_ / "cache"), {"--resume", (dir_ / "single").string()}), log), 0) << text_of(log);
}

// --shard K/N and wmaze merge: the merged folder is the single run's; bad sets of shards are refused, named.
TEST_F(Cluster, shards_merge_into_the_single_run_and_bad_sets_are_refused) {
  const fs::path log = dir_ / "shards.log";
  for (const char* k : {"1/3", "2/3", "3/3"}) {
    const std::string name = std::string("shard-") + k[0];
    ASSERT_EQ(run(with(sweep_args(dir_ / "cache"), {"--shard", k, "--out", (dir_ / name).string()}), log), 0)
        << text_of(log);
    EXPECT_FALSE(fs::exists(dir_ / name / "sweep.json"));
  }
  ASSERT_EQ(run({kProgram, "merge", (dir_ / "shard-3").string(), (dir_ / "shard-1").string(),
                 (dir_ / "shard-2").string(), "--out", (dir_ / "merged").string()},
                log),
            0)
      << text_of(log);
  expect_same_results(dir_ / "merged", dir_ / "single", kCells);

  EXPECT_EQ(run({kProgram, "merge", (dir_ / "shard-1").string(), (dir_ / "shard-3").string()}, log), 2);
  EXPECT_NE(text_of(log).find("shard(s) 2/3 missing"), std::string::npos) << text_of(log);
  EXPECT_EQ(run({kProgram, "merge", (dir_ / "shard-1").string(), (dir_ / "shard-1").string(),
                 (dir_ / "shard-2").string(), (dir_ / "shard-3").string()},
                log),
            2);
  EXPECT_NE(text_of(log).find("shard 1/3 given twice"), std::string::npos) << text_of(log);
  ASSERT_EQ(run(with(sweep_args(dir_ / "cache", "7"), {"--shard", "2/3", "--out", (dir_ / "other-seed").string()}), log), 0);
  EXPECT_EQ(run({kProgram, "merge", (dir_ / "shard-1").string(), (dir_ / "other-seed").string(),
                 (dir_ / "shard-3").string()},
                log),
            2);
  EXPECT_NE(text_of(log).find("different parameters"), std::string::npos) << text_of(log);
  ASSERT_EQ(run(with(sweep_args(dir_ / "cache"), {"--shard", "2/2", "--out", (dir_ / "of-two").string()}), log), 0);
  EXPECT_EQ(run({kProgram, "merge", (dir_ / "shard-1").string(), (dir_ / "of-two").string()}, log), 2);
  EXPECT_NE(text_of(log).find("is a shard of 2"), std::string::npos) << text_of(log);
  EXPECT_EQ(run({kProgram, "merge", (dir_ / "single" / "lambda0.7").string()}, log), 2);
  EXPECT_NE(text_of(log).find("not a journaled run folder"), std::string::npos) << text_of(log);
}

// Every result file under `want` (not the journal, not the plots) has the same bytes under `got`; returns how many.
std::size_t expect_same_files(const fs::path& got, const fs::path& want) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(want)) {
    const fs::path rel = fs::relative(e.path(), want);
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || *rel.begin() == "journal" || (ext != ".csv" && ext != ".json" && ext != ".md")) continue;
    EXPECT_TRUE(same_bytes(got / rel, want / rel)) << (got / rel);
    ++n;
  }
  return n;
}

// A moving-platform id runs through the journal too (a stage per learner and per baseline): its shards merge into
// the single run, and a folder cut as a kill -9 leaves it (half of every stage's records, a torn one) resumes to
// the same bytes, the printed tables included.
TEST_F(Cluster, a_moving_platform_reproduce_id_shards_merges_and_resumes_to_the_same_bytes) {
  const fs::path log = dir_ / "moving.log";
  const std::vector<std::string> args = {kProgram, "reproduce", "moved-goal-50", "--trials", "4", "--cache-dir",
                                         (dir_ / "cache").string(), "--quiet", "--threads", "2"};
  ASSERT_EQ(run(with(args, {"--out", (dir_ / "ref").string()}), dir_ / "ref.txt"), 0) << text_of(dir_ / "ref.txt");
  for (const char* k : {"1/2", "2/2"}) {
    ASSERT_EQ(run(with(args, {"--shard", k, "--out", (dir_ / (std::string("part-") + k[0])).string()}), log), 0)
        << text_of(log);
  }
  ASSERT_EQ(run({kProgram, "merge", (dir_ / "part-2").string(), (dir_ / "part-1").string(), "--out",
                 (dir_ / "merged").string()},
                dir_ / "merged.txt"),
            0)
      << text_of(dir_ / "merged.txt");
  EXPECT_GE(expect_same_files(dir_ / "merged", dir_ / "ref"), 10U);

  // The reference's journal, every stage cut to half its records and 40 bytes of the next, and no results: as kill -9 leaves it.
  const fs::path cut = dir_ / "cut";
  fs::create_directories(cut);
  fs::copy(dir_ / "ref" / "journal", cut / "journal");
  int stages = 0;
  for (const auto& e : fs::directory_iterator(cut / "journal")) {
    if (e.path().extension() != ".log") continue;
    ++stages;
    const std::string text = text_of(e.path());
    const std::vector<std::string> records = wmaze::app::JournalLog::read_valid(e.path(), false);
    ASSERT_GE(records.size(), 3U) << e.path();
    ASSERT_GT(records[2].size(), 40U) << e.path();  // so the third record is torn
    std::size_t at = 0;
    for (int k = 0; k < 2; ++k) at += wmaze::app::JournalLog::kHeaderBytes + records[static_cast<std::size_t>(k)].size();
    std::ofstream(e.path(), std::ios::binary | std::ios::trunc) << text.substr(0, at) << text.substr(at, 40);
  }
  EXPECT_EQ(stages, 3);  // the learner and the baselines of its two goals
  ASSERT_EQ(run(with(args, {"--resume", cut.string()}), dir_ / "cut.txt"), 0) << text_of(dir_ / "cut.txt");
  EXPECT_GE(expect_same_files(cut, dir_ / "ref"), 10U);
  // The printed tables too (the timings and the folder aside).
  const auto tables = [](const fs::path& p) {
    std::istringstream in(text_of(p));
    std::string kept;
    for (std::string line; std::getline(in, line);) {
      if (line.find("wall time") == std::string::npos && line.find("plots:") == std::string::npos &&
          line.find("cut ") == std::string::npos) {
        kept += line + "\n";
      }
    }
    return kept;
  };
  EXPECT_EQ(tables(dir_ / "cut.txt"), tables(dir_ / "ref.txt"));
  EXPECT_NE(tables(dir_ / "ref.txt").find("moved-goal-50"), std::string::npos);
}

// The Slurm array's environment read as the shard (the form every array task runs), then merged.
TEST_F(Cluster, slurm_array_environment_is_read_as_the_shard) {
  const fs::path log = dir_ / "slurm-env.log";
  for (int task = 4; task <= 5; ++task) {
    ASSERT_EQ(run(with(sweep_args(dir_ / "cache"), {"--shard", "slurm", "--out", (dir_ / ("task-" + std::to_string(task))).string()}),
                  log, {"SLURM_ARRAY_TASK_ID=" + std::to_string(task), "SLURM_ARRAY_TASK_COUNT=2", "SLURM_ARRAY_TASK_MIN=4"}),
              0)
        << text_of(log);
  }
  EXPECT_NE(text_of(dir_ / "task-5" / "journal" / "command.json").find("\"index\": 1"), std::string::npos);
  ASSERT_EQ(run({kProgram, "merge", (dir_ / "task-4").string(), (dir_ / "task-5").string(), "--out",
                 (dir_ / "merged").string()},
                log),
            0)
      << text_of(log);
  expect_same_results(dir_ / "merged", dir_ / "single", kCells);
  EXPECT_EQ(run(with(sweep_args(dir_ / "cache"), {"--shard", "slurm", "--out", (dir_ / "no-array").string()}), log), 2);
  EXPECT_NE(text_of(log).find("not an array job"), std::string::npos) << text_of(log);
}

// wmaze-mpi on three ranks (oversubscribed on two cores): rank 0 hands the trials out and writes the one folder.
TEST_F(Cluster, mpi_ranks_write_the_single_process_run) {
  const std::string mpi = WMAZE_MPI_PROGRAM;
  const std::string mpirun = WMAZE_MPIEXEC;
  ASSERT_FALSE(mpi.empty() || mpirun.empty())
      << "wmaze-mpi was not built: CMake found no MPI (install libopenmpi-dev and openmpi-bin, tools/debian-packages.txt)";
  std::vector<std::string> args = {mpirun, "--oversubscribe", "--bind-to", "none", "-np", "3", mpi};
  std::vector<std::string> sweep = sweep_args(dir_ / "cache");
  sweep.back() = "1";  // --threads 1: each rank computes on one thread
  args.insert(args.end(), sweep.begin() + 1, sweep.end());
  args = with(args, {"--out", (dir_ / "mpi").string()});
  const int code = run(args, dir_ / "mpi.log",
                       {"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1", "OMPI_MCA_rmaps_base_oversubscribe=1"});
  ASSERT_EQ(code, 0) << text_of(dir_ / "mpi.log");
  expect_same_results(dir_ / "mpi", dir_ / "single", kCells);
}

}  // namespace
