// The durable pieces of a journaled run folder: files replaced atomically (write, fsync, rename, fsync of the
// folder), an append-only log of records with a checksum each, and the trial results as exact JSON.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "experiment/experiment.hpp"

namespace wmaze::app {

// CRC-32 (the IEEE 802.3 polynomial, reflected, as zlib computes it).
[[nodiscard]] std::uint32_t crc32(std::string_view bytes);
// The same as 8 hex digits.
[[nodiscard]] std::string crc32_hex(std::string_view bytes);

// Replaces `path` by `text`: a reader (or a run killed at any point) sees the old file or the whole new one.
// Throws std::runtime_error naming the file.
void write_file_durably(const std::filesystem::path& path, const std::string& text);
// The same without waiting for the disk (a killed process still leaves the old file or the new one); many files
// written so are made durable together by sync_filesystem.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);
// Waits until everything written to the filesystem holding `path` is on the disk (syncfs).
void sync_filesystem(const std::filesystem::path& path);
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

// One finished trial as the journal holds it: which unit of the run it is, and its results.
struct TrialRecord {
  int cell = 0;
  int trial = 0;
  experiment::TrialResult result;
};
// The journal's record of a trial: a compact binary form (varints; a double as a small integer when it is a whole
// number, else its 8 bytes), cheap to make on the trial's thread and about 20 bytes an episode. It is read back
// only on --resume, by wmaze merge and from another MPI rank; every double reads back to the same bits.
[[nodiscard]] std::string trial_record(int cell, int trial, const experiment::TrialResult& result);
// The same into `out` (replacing what it held): a thread that keeps its buffer allocates once, not per trial
// (fresh pages for every record cost more than making it).
void trial_record(int cell, int trial, const experiment::TrialResult& result, std::string& out);
// Throws std::runtime_error naming what is wrong when `payload` is not such a record (cut short, a field out of
// range, bytes left over).
[[nodiscard]] TrialRecord read_trial_record(std::string_view payload);

// An append-only log of binary records, each a header (the payload's length and the CRC-32 of the length and the
// payload, 4 bytes each, little-endian) and the payload. Each append is one write(2) of the whole record, done
// before append returns: from then on the record is in the kernel's page cache and survives a kill of the process
// (kill -9 included). The disk is a separate matter (an OS crash or a power cut): a syncer thread fdatasyncs the
// file at most every `sync_interval` while records are unsynced (group commit), and sync() and the destructor do
// it at once; so such a crash loses at most the last interval's records. A record cut short or with a wrong
// checksum ends the valid prefix.
class JournalLog {
 public:
  static constexpr std::size_t kHeaderBytes = 8;
  // The payloads of the valid prefix of `path` (none when it does not exist). With `repair`, a torn or corrupt
  // tail is cut off so that appends continue the prefix; *dropped_bytes says how much was cut.
  static std::vector<std::string> read_valid(const std::filesystem::path& path, bool repair,
                                             std::size_t* dropped_bytes = nullptr);

  // Opens for appending, creating it. A zero interval fdatasyncs after every append (on the appending thread).
  explicit JournalLog(const std::filesystem::path& path,
                      std::chrono::milliseconds sync_interval = std::chrono::milliseconds(1000));
  JournalLog(const JournalLog&) = delete;
  JournalLog& operator=(const JournalLog&) = delete;
  ~JournalLog();  // fdatasyncs what is unsynced

  // Writes one record; throws std::runtime_error when the write or an earlier
  // fdatasync failed.
  void append(std::string_view payload);
  // Returns once every record appended so far is fdatasync'd.
  void sync();

 private:
  void sync_loop();
  void sync_upto(std::unique_lock<std::mutex>& lock);  // called with the lock held; fdatasyncs without it
  std::filesystem::path path_;
  std::chrono::milliseconds interval_;
  int fd_ = -1;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::uint64_t written_ = 0;  // records written
  std::uint64_t synced_ = 0;   // records known on the disk
  bool syncing_ = false;       // an fdatasync is running (without the lock)
  bool entry_synced_ = false;  // the folder holding the file was fsync'd since the file was opened
  std::condition_variable synced_cv_;
  std::string error_;
  bool closing_ = false;
  std::thread syncer_;
};

}  // namespace wmaze::app
