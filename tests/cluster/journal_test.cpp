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
#include <string_view>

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
std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

TEST(Journal, a_trial_round_trips_exactly_including_nan_goals_and_the_last_bit) {
  experiment::TrialResult t;
  experiment::EpisodeRecord e;
  e.trial = 3;
  e.phase = experiment::Phase::evaluation;
  e.episode = 7;
  e.start_index = -1;
  e.start = {0.1 + 0.2, -1.0 / 3.0, std::nextafter(1.0, 2.0)};
  e.moves = 17;
  e.found = true;
  e.total_reward = -0.0;
  e.obstacles = 4;
  e.empty_choices = 1;
  e.goal_segment = 2;
  t.episodes.push_back(e);
  // Whole numbers (kept as small integers) and the doubles around them (kept as their bits).
  e.phase = experiment::Phase::untrained;
  e.start = {3.0, -4.0, 9007199254740992.0};  // 2^53
  e.total_reward = -65.0;
  e.moves = std::numeric_limits<int>::max();
  e.goal_segment = std::numeric_limits<int>::min();
  t.episodes.push_back(e);
  e.start = {9007199254740994.0, -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::max()};
  e.total_reward = std::bit_cast<double>(std::uint64_t{0xfff8000000000123U});  // a NaN with a payload and a sign
  t.episodes.push_back(e);
  t.redos.push_back({3, experiment::Phase::training, 5, "fewer moves than the floor"});
  experiment::RecordedPath p;
  p.trial = 3;
  p.goal_x_m = std::numeric_limits<double>::quiet_NaN();
  p.goal_y_m = 1e-310;  // subnormal
  p.poses = {{1.0, 2.0, 3.0}, {4.5, -5.0, 6.25}};
  t.paths.push_back(p);
  const std::string record = app::trial_record(12, 34, t);
  const app::TrialRecord back = app::read_trial_record(record);
  EXPECT_EQ(back.cell, 12);
  EXPECT_EQ(back.trial, 34);
  ASSERT_EQ(back.result.episodes.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& a = t.episodes[k];
    const auto& b = back.result.episodes[k];
    EXPECT_EQ(b.trial, a.trial);
    EXPECT_EQ(b.phase, a.phase);
    EXPECT_EQ(b.episode, a.episode);
    EXPECT_EQ(b.start_index, a.start_index);
    EXPECT_EQ(bits(b.start.x_m), bits(a.start.x_m)) << k;
    EXPECT_EQ(bits(b.start.y_m), bits(a.start.y_m)) << k;
    EXPECT_EQ(bits(b.start.heading_rad), bits(a.start.heading_rad)) << k;
    EXPECT_EQ(b.moves, a.moves);
    EXPECT_EQ(b.found, a.found);
    EXPECT_EQ(bits(b.total_reward), bits(a.total_reward)) << k;
    EXPECT_EQ(b.obstacles, a.obstacles);
    EXPECT_EQ(b.empty_choices, a.empty_choices);
    EXPECT_EQ(b.goal_segment, a.goal_segment);
  }
  ASSERT_EQ(back.result.redos.size(), 1U);
  EXPECT_EQ(back.result.redos[0].reason, "fewer moves than the floor");
  EXPECT_EQ(back.result.redos[0].phase, experiment::Phase::training);
  ASSERT_EQ(back.result.paths.size(), 1U);
  EXPECT_EQ(bits(back.result.paths[0].goal_x_m), bits(p.goal_x_m));
  EXPECT_EQ(back.result.paths[0].goal_y_m, 1e-310);
  ASSERT_EQ(back.result.paths[0].poses.size(), 2U);
  EXPECT_EQ(back.result.paths[0].poses[1].x_m, 4.5);
  EXPECT_EQ(back.result.paths[0].poses[1].y_m, -5.0);
  // A record that is not one is refused, not half read: cut short, with bytes after its end, a phase out of range.
  EXPECT_THROW(static_cast<void>(app::read_trial_record(std::string_view(record).substr(0, record.size() - 1))),
               std::runtime_error);
  EXPECT_THROW(static_cast<void>(app::read_trial_record(record + '\0')), std::runtime_error);
  EXPECT_THROW(static_cast<void>(app::read_trial_record(std::string("\x01\x02\x01\x00\x07", 5))), std::runtime_error);
  EXPECT_THROW(static_cast<void>(app::read_trial_record(std::string("\x01\x02\x7f", 3))), std::runtime_error);
}

// A sweep's trial: most of its numbers are small whole numbers, so the record is far smaller than its CSV rows.
TEST(Journal, a_record_takes_a_few_bytes_an_episode) {
  experiment::TrialResult t;
  for (int k = 0; k < 300; ++k) {
    experiment::EpisodeRecord e;
    e.trial = 99;
    e.phase = k < 100 ? experiment::Phase::untrained : experiment::Phase::training;
    e.episode = k % 100;
    e.start_index = k % 4;
    e.start = {3.0, -4.0, 2.0344439357957027};
    e.moves = 50;
    e.total_reward = -65.0;
    e.obstacles = 2;
    e.empty_choices = 10;
    t.episodes.push_back(e);
  }
  const std::string record = app::trial_record(5, 99, t);
  EXPECT_LE(record.size(), 300U * 24U);
  EXPECT_EQ(app::read_trial_record(record).result.episodes.size(), 300U);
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
