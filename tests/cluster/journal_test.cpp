// The journal's pieces: the checksum, the valid prefix of a torn or corrupt log, exact records, durable files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "run/journal.hpp"
#include "run/run_options.hpp"
#include "run/trial_engine.hpp"

namespace {

namespace fs = std::filesystem;
using namespace wmaze;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wmaze-journal-test-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Journal, crc32_is_the_ieee_checksum) {
  EXPECT_EQ(app::crc32("123456789"), 0xCBF43926U);  // the standard check value
  EXPECT_EQ(app::crc32(""), 0U);
  EXPECT_NE(app::crc32("trial 1"), app::crc32("trial 2"));
}

TEST(Journal, a_torn_or_corrupt_tail_ends_the_valid_prefix_and_is_cut_on_repair) {
  const fs::path dir = scratch("log");
  const fs::path log = dir / "cells.log";
  {
    app::JournalLog j(log);
    j.append("{\"a\":1}");
    j.append("{\"b\":2}");
    j.append("{\"c\":3}");
  }
  const std::uintmax_t whole = fs::file_size(log);
  EXPECT_EQ(app::JournalLog::read_valid(log, false).size(), 3U);
  // A kill in the middle of the last write: half a line.
  fs::resize_file(log, whole - 4);
  std::size_t dropped = 0;
  std::vector<std::string> ok = app::JournalLog::read_valid(log, false, &dropped);
  ASSERT_EQ(ok.size(), 2U);
  EXPECT_EQ(ok[1], "{\"b\":2}");
  EXPECT_GT(dropped, 0U);
  EXPECT_EQ(fs::file_size(log), whole - 4);  // read only: nothing cut
  ok = app::JournalLog::read_valid(log, true, &dropped);
  EXPECT_EQ(ok.size(), 2U);
  {
    app::JournalLog j(log);  // appends continue the prefix
    j.append("{\"d\":4}");
  }
  ok = app::JournalLog::read_valid(log, false);
  ASSERT_EQ(ok.size(), 3U);
  EXPECT_EQ(ok[2], "{\"d\":4}");
  // One flipped byte inside a record: its checksum fails, the records after it are not trusted either.
  std::string text = app::read_file(log);
  text[text.find("\"b\"") + 1] = 'x';
  std::ofstream(log, std::ios::binary | std::ios::trunc) << text;
  ok = app::JournalLog::read_valid(log, false);
  ASSERT_EQ(ok.size(), 1U);
  EXPECT_EQ(ok[0], "{\"a\":1}");
  fs::remove_all(dir);
}


// kill -9 right after append returned, long before the next group commit: every record is in the file (the page
// cache keeps it for the next reader), whole and with its checksum. A journal that queued its records for a
// writer thread, or buffered them in the process, would lose the last ones here.
TEST(Journal, a_record_survives_kill_9_right_after_append_returns) {
  const fs::path dir = scratch("kill9");
  const fs::path log = dir / "cells.log";
  constexpr int kRecords = 40;
  std::string big(20000, 'x');  // as large as a trial of many episodes
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    app::JournalLog j(log, std::chrono::milliseconds(60000));  // no fdatasync before the kill
    for (int k = 0; k < kRecords; ++k) {
      j.append("{\"k\":" + std::to_string(k) + (k % 2 == 1 ? ",\"pad\":\"" + big + "\"}" : "}"));
    }
    ::kill(::getpid(), SIGKILL);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  std::size_t dropped = 1;
  const std::vector<std::string> ok = app::JournalLog::read_valid(log, false, &dropped);
  ASSERT_EQ(ok.size(), static_cast<std::size_t>(kRecords));
  EXPECT_EQ(dropped, 0U);
  EXPECT_EQ(ok.back().substr(0, 8), "{\"k\":39,");
  fs::remove_all(dir);
}

// With no interval every append is fdatasync'd before it returns; sync() with nothing new returns at once.
TEST(Journal, a_zero_sync_interval_syncs_every_record_and_sync_is_idempotent) {
  const fs::path dir = scratch("sync0");
  const fs::path log = dir / "cells.log";
  {
    app::JournalLog j(log, std::chrono::milliseconds(0));
    j.append("{\"a\":1}");
    j.sync();
    j.sync();
    j.append("{\"b\":2}");
  }
  EXPECT_EQ(app::JournalLog::read_valid(log, false).size(), 2U);
  fs::remove_all(dir);
}
TEST(Journal, a_trial_round_trips_exactly_including_nan_goals_and_the_last_bit) {
  experiment::TrialResult t;
  experiment::EpisodeRecord e;
  e.trial = 3;
  e.phase = experiment::Phase::evaluation;
  e.episode = 7;
  e.start_index = 2;
  e.start = {0.1 + 0.2, -1.0 / 3.0, std::nextafter(1.0, 2.0)};
  e.moves = 17;
  e.found = true;
  e.total_reward = -0.0;
  e.obstacles = 4;
  e.empty_choices = 1;
  e.goal_segment = 2;
  t.episodes.push_back(e);
  t.redos.push_back({3, experiment::Phase::training, 5, "fewer moves than the floor"});
  experiment::RecordedPath p;
  p.trial = 3;
  p.goal_x_m = std::numeric_limits<double>::quiet_NaN();
  p.goal_y_m = 1e-310;  // subnormal
  p.poses = {{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}};
  t.paths.push_back(p);
  const experiment::TrialResult back = app::trial_from_json(nlohmann::json::parse(app::trial_to_json(t).dump()));
  ASSERT_EQ(back.episodes.size(), 1U);
  const auto& b = back.episodes[0];
  EXPECT_EQ(b.trial, 3);
  EXPECT_EQ(b.phase, experiment::Phase::evaluation);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(b.start.x_m), std::bit_cast<std::uint64_t>(e.start.x_m));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(b.start.heading_rad), std::bit_cast<std::uint64_t>(e.start.heading_rad));
  EXPECT_TRUE(std::signbit(b.total_reward));
  EXPECT_EQ(b.goal_segment, 2);
  ASSERT_EQ(back.redos.size(), 1U);
  EXPECT_EQ(back.redos[0].reason, "fewer moves than the floor");
  ASSERT_EQ(back.paths.size(), 1U);
  EXPECT_TRUE(std::isnan(back.paths[0].goal_x_m));
  EXPECT_EQ(back.paths[0].goal_y_m, 1e-310);
  EXPECT_EQ(back.paths[0].poses.size(), 2U);
  // A record that is not one is refused, not half read.
  EXPECT_ANY_THROW(static_cast<void>(app::trial_from_json(nlohmann::json::parse(R"({"episodes":[[1,2]],"redos":[],"paths":[]})"))));
  EXPECT_ANY_THROW(static_cast<void>(app::trial_from_json(nlohmann::json::parse(R"({"episodes":[]})"))));
}

TEST(Journal, a_durable_write_replaces_the_whole_file_and_leaves_no_temporary) {
  const fs::path dir = scratch("durable");
  app::write_file_durably(dir / "summary.json", "old\n");
  app::write_file_durably(dir / "summary.json", "new\n");
  EXPECT_EQ(app::read_file(dir / "summary.json"), "new\n");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& f : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1U);
  EXPECT_THROW(app::write_file_durably(dir / "no-such-folder" / "x", "x"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Shard, k_of_n_is_one_based_and_slurm_reads_the_array_environment) {
  EXPECT_EQ(app::parse_shard("2/4").index, 1);
  EXPECT_EQ(app::parse_shard("2/4").count, 4);
  EXPECT_EQ(app::parse_shard("").count, 1);
  for (const char* bad : {"0/4", "5/4", "1/0", "x/2", "2", "-1/3", "1/2/3"}) {
    EXPECT_THROW(static_cast<void>(app::parse_shard(bad)), app::UsageError) << bad;
  }
  ::setenv("SLURM_ARRAY_TASK_ID", "7", 1);
  ::setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "5", 1);
  const app::Shard s = app::parse_shard("slurm");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  ::setenv("SLURM_ARRAY_TASK_ID", "8", 1);  // outside 5..7
  EXPECT_THROW(static_cast<void>(app::parse_shard("slurm")), app::UsageError);
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  EXPECT_THROW(static_cast<void>(app::parse_shard("slurm")), app::UsageError);
  ::unsetenv("SLURM_ARRAY_TASK_COUNT");
  ::unsetenv("SLURM_ARRAY_TASK_MIN");
}

// Every parameter survives the trip to another rank (what wmaze-mpi sends).
TEST(CellSpec, the_options_round_trip_through_json) {
  app::RunOptions o;
  o.seed = 77;
  o.lambda = 0.95;
  o.trials = 9;
  o.untrained = false;
  o.starts = "random";
  o.no_cache = true;
  o.cache_dir = "/somewhere";
  const app::RunOptions back = app::run_options_from_json(app::cell_spec(o));
  EXPECT_EQ(app::run_options_json(back), app::run_options_json(o));
  EXPECT_EQ(back.cache_dir, "/somewhere");
  EXPECT_TRUE(back.no_cache);
  EXPECT_FALSE(back.untrained);
}

}  // namespace
