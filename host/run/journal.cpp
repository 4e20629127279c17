// Durable files and the append-only journal of a run folder.
#include "run/journal.hpp"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace wmaze::app {

namespace {

[[noreturn]] void fail(const std::filesystem::path& p, const char* what) {
  throw std::runtime_error(p.string() + ": " + what + ": " + std::strerror(errno));
}

void write_all(int fd, std::string_view bytes, const std::filesystem::path& p) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(p, "write failed");
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

// The header and the payload in one writev (a short write is continued): no copy of the record to join them.
void write_record(int fd, std::string_view head, std::string_view payload, const std::filesystem::path& p) {
  std::array<std::string_view, 2> parts{head, payload};
  std::size_t first = 0;
  while (first < parts.size()) {
    std::array<iovec, 2> iov{};
    int n = 0;
    for (std::size_t k = first; k < parts.size(); ++k) {
      iov[static_cast<std::size_t>(n++)] = {const_cast<char*>(parts[k].data()), parts[k].size()};
    }
    const ssize_t w = ::writev(fd, iov.data(), n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail(p, "write failed");
    auto left = static_cast<std::size_t>(w);
    while (first < parts.size() && left >= parts[first].size()) left -= parts[first++].size();
    if (first < parts.size()) parts[first].remove_prefix(left);
  }
}

// A record's header: the payload's length and the CRC-32 of that length and the payload, 4 bytes each, little-endian.
std::array<char, JournalLog::kHeaderBytes> record_header(std::string_view payload) {
  std::array<char, JournalLog::kHeaderBytes> h{};
  const auto length = static_cast<std::uint32_t>(payload.size());
  for (unsigned k = 0; k < 4; ++k) h[k] = static_cast<char>((length >> (8U * k)) & 0xFFU);
  uLong c = ::crc32_z(0L, Z_NULL, 0);
  c = ::crc32_z(c, reinterpret_cast<const Bytef*>(h.data()), 4);
  c = ::crc32_z(c, reinterpret_cast<const Bytef*>(payload.data()), payload.size());
  for (unsigned k = 0; k < 4; ++k) h[4 + k] = static_cast<char>((static_cast<std::uint32_t>(c) >> (8U * k)) & 0xFFU);
  return h;
}

std::uint32_t le32(const char* p) {
  std::uint32_t v = 0;
  for (unsigned k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(p[k])) << (8U * k);
  return v;
}

void sync_folder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rename is done; only its durability across a power cut is weaker
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  // zlib's, several bytes a cycle (a table byte by byte cost the trials 0.5 % of a sweep's CPU time).
  uLong c = ::crc32_z(0L, Z_NULL, 0);
  c = ::crc32_z(c, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size());
  return static_cast<std::uint32_t>(c);
}

std::string crc32_hex(std::string_view bytes) {
  char hex[16];
  std::snprintf(hex, sizeof hex, "%08x", crc32(bytes));
  return hex;
}

namespace {
void replace_file(const std::filesystem::path& path, const std::string& text, bool durable) {
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(tmp, "cannot create");
  try {
    write_all(fd, text, tmp);
    if (durable && ::fdatasync(fd) != 0) fail(tmp, "fdatasync failed");
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    fail(path, "rename failed");
  }
  if (durable) sync_folder(path.parent_path());
}
}  // namespace

void write_file_durably(const std::filesystem::path& path, const std::string& text) { replace_file(path, text, true); }

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  replace_file(path, text, false);
}

void sync_filesystem(const std::filesystem::path& path) {
  const int fd = ::open(path.empty() ? "." : path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot open");
  const int rc = ::syncfs(fd);
  ::close(fd);
  if (rc != 0) fail(path, "syncfs failed");
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

// The record's bytes: unsigned varints (7 bits a byte, low first), signed ones zigzagged, and each double as an
// even varint (its value doubled, zigzagged) when it is a whole number of at most 2^53 in size, which most starts
// and rewards are, else 1 and its 8 bytes (little-endian), which keeps fractions, -0, NaN and infinities exact.
class RecordWriter {
 public:
  explicit RecordWriter(std::string& out) : out_(out) {}
  void natural(std::uint64_t v) {
    while (v >= 0x80U) {
      out_.push_back(static_cast<char>((v & 0x7FU) | 0x80U));
      v >>= 7U;
    }
    out_.push_back(static_cast<char>(v));
  }
  void integer(std::int64_t v) { natural((static_cast<std::uint64_t>(v) << 1U) ^ static_cast<std::uint64_t>(v >> 63)); }
  void byte(int v) { out_.push_back(static_cast<char>(v)); }
  void real(double v) {
    constexpr double kWhole = 9007199254740992.0;  // 2^53: every integer up to it is a double
    if (v >= -kWhole && v <= kWhole && static_cast<double>(static_cast<std::int64_t>(v)) == v &&
        !(v == 0.0 && std::signbit(v))) {
      const auto i = static_cast<std::int64_t>(v);
      natural(((static_cast<std::uint64_t>(i) << 1U) ^ static_cast<std::uint64_t>(i >> 63)) << 1U);
      return;
    }
    out_.push_back(1);
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (unsigned k = 0; k < 8; ++k) out_.push_back(static_cast<char>((bits >> (8U * k)) & 0xFFU));
  }
  void text(const std::string& s) {
    natural(s.size());
    out_.append(s);
  }

 private:
  std::string& out_;
};

class RecordReader {
 public:
  explicit RecordReader(std::string_view in) : in_(in) {}
  std::uint64_t natural() {
    std::uint64_t v = 0;
    for (unsigned shift = 0;; shift += 7) {
      if (shift > 63) bad("a number longer than 64 bits");
      const auto b = static_cast<std::uint8_t>(next());
      v |= static_cast<std::uint64_t>(b & 0x7FU) << shift;
      if ((b & 0x80U) == 0) return v;
    }
  }
  std::int64_t integer() {
    const std::uint64_t u = natural();
    return static_cast<std::int64_t>(u >> 1U) ^ -static_cast<std::int64_t>(u & 1U);
  }
  int whole(const char* what) {
    const std::int64_t v = integer();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      bad(std::string(what) + " " + std::to_string(v) + " out of range");
    }
    return static_cast<int>(v);
  }
  // How many of something follow, each at least one byte: more than the bytes left is a broken record.
  std::size_t count(const char* what) {
    const std::uint64_t n = natural();
    if (n > in_.size() - at_) bad(std::string("a count of ") + std::to_string(n) + " " + what + " beyond its end");
    return static_cast<std::size_t>(n);
  }
  experiment::Phase phase() {
    const int p = static_cast<std::uint8_t>(next());
    if (p > 2) bad("phase " + std::to_string(p) + " out of range");
    return static_cast<experiment::Phase>(p);
  }
  bool flag() {
    const int f = static_cast<std::uint8_t>(next());
    if (f > 1) bad("a flag of " + std::to_string(f));
    return f == 1;
  }
  double real() {
    const std::uint64_t u = natural();
    if (u == 1) {
      if (in_.size() - at_ < 8) bad("cut short");
      std::uint64_t bits = 0;
      for (unsigned k = 0; k < 8; ++k) bits |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(in_[at_++])) << (8U * k);
      return std::bit_cast<double>(bits);
    }
    if ((u & 1U) != 0) bad("a number tagged " + std::to_string(u & 0xFFU));
    const std::uint64_t z = u >> 1U;
    const std::int64_t i = static_cast<std::int64_t>(z >> 1U) ^ -static_cast<std::int64_t>(z & 1U);
    if (i < -(std::int64_t{1} << 53) || i > (std::int64_t{1} << 53)) bad("a whole number beyond 2^53");
    return static_cast<double>(i);
  }
  std::string text() {
    const std::size_t n = count("bytes of text");
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  void end() const {
    if (at_ != in_.size()) bad(std::to_string(in_.size() - at_) + " bytes after its end");
  }

 private:
  char next() {
    if (at_ >= in_.size()) bad("cut short");
    return in_[at_++];
  }
  [[noreturn]] static void bad(const std::string& what) { throw std::runtime_error("journal record: " + what); }
  std::string_view in_;
  std::size_t at_ = 0;
};

}  // namespace

void trial_record(int cell, int trial, const experiment::TrialResult& t, std::string& out) {
  out.clear();
  // About 26 bytes an episode in a sweep (its ints one byte each, most doubles one or two): one allocation.
  std::size_t bytes = 16 + 40 * t.episodes.size();
  for (const experiment::RecordedPath& p : t.paths) bytes += 32 + 30 * p.poses.size();
  for (const experiment::EpisodeRedo& r : t.redos) bytes += 16 + r.reason.size();
  out.reserve(bytes);
  RecordWriter w(out);
  w.natural(static_cast<std::uint64_t>(cell));
  w.natural(static_cast<std::uint64_t>(trial));
  w.natural(t.episodes.size());
  for (const experiment::EpisodeRecord& e : t.episodes) {
    w.integer(e.trial);
    w.byte(static_cast<int>(e.phase));
    w.integer(e.episode);
    w.integer(e.start_index);
    w.real(e.start.x_m);
    w.real(e.start.y_m);
    w.real(e.start.heading_rad);
    w.integer(e.moves);
    w.byte(e.found ? 1 : 0);
    w.real(e.total_reward);
    w.integer(e.obstacles);
    w.integer(e.empty_choices);
    w.integer(e.goal_segment);
  }
  w.natural(t.redos.size());
  for (const experiment::EpisodeRedo& r : t.redos) {
    w.integer(r.trial);
    w.byte(static_cast<int>(r.phase));
    w.integer(r.episode);
    w.text(r.reason);
  }
  w.natural(t.paths.size());
  for (const experiment::RecordedPath& p : t.paths) {
    w.integer(p.trial);
    w.byte(static_cast<int>(p.phase));
    w.integer(p.episode);
    w.real(p.goal_x_m);
    w.real(p.goal_y_m);
    w.integer(p.moves);
    w.byte(p.found ? 1 : 0);
    w.natural(p.poses.size());
    for (const experiment::Pose& q : p.poses) {
      w.real(q.x_m);
      w.real(q.y_m);
      w.real(q.heading_rad);
    }
  }
}

std::string trial_record(int cell, int trial, const experiment::TrialResult& t) {
  std::string out;
  trial_record(cell, trial, t, out);
  return out;
}

TrialRecord read_trial_record(std::string_view payload) {
  RecordReader r(payload);
  TrialRecord out;
  const std::uint64_t cell = r.natural();
  const std::uint64_t trial = r.natural();
  if (cell > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
      trial > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("journal record: cell " + std::to_string(cell) + ", trial " + std::to_string(trial) +
                             " out of range");
  }
  out.cell = static_cast<int>(cell);
  out.trial = static_cast<int>(trial);
  experiment::TrialResult& t = out.result;
  t.episodes.resize(r.count("episodes"));
  for (experiment::EpisodeRecord& e : t.episodes) {
    e.trial = r.whole("trial");
    e.phase = r.phase();
    e.episode = r.whole("episode");
    e.start_index = r.whole("start index");
    e.start.x_m = r.real();
    e.start.y_m = r.real();
    e.start.heading_rad = r.real();
    e.moves = r.whole("moves");
    e.found = r.flag();
    e.total_reward = r.real();
    e.obstacles = r.whole("obstacles");
    e.empty_choices = r.whole("empty choices");
    e.goal_segment = r.whole("goal segment");
  }
  t.redos.resize(r.count("redos"));
  for (experiment::EpisodeRedo& x : t.redos) {
    x.trial = r.whole("trial");
    x.phase = r.phase();
    x.episode = r.whole("episode");
    x.reason = r.text();
  }
  t.paths.resize(r.count("paths"));
  for (experiment::RecordedPath& p : t.paths) {
    p.trial = r.whole("trial");
    p.phase = r.phase();
    p.episode = r.whole("episode");
    p.goal_x_m = r.real();
    p.goal_y_m = r.real();
    p.moves = r.whole("moves");
    p.found = r.flag();
    p.poses.resize(r.count("poses"));
    for (experiment::Pose& q : p.poses) {
      q.x_m = r.real();
      q.y_m = r.real();
      q.heading_rad = r.real();
    }
  }
  r.end();
  return out;
}

std::vector<std::string> JournalLog::read_valid(const std::filesystem::path& path, bool repair,
                                                std::size_t* dropped_bytes) {
  std::vector<std::string> payloads;
  if (dropped_bytes != nullptr) *dropped_bytes = 0;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return payloads;
  const std::string text = read_file(path);
  std::size_t valid = 0;
  while (text.size() - valid >= kHeaderBytes) {
    const std::uint32_t length = le32(text.data() + valid);
    if (length > text.size() - valid - kHeaderBytes) break;
    const std::string_view payload(text.data() + valid + kHeaderBytes, length);
    if (std::memcmp(text.data() + valid, record_header(payload).data(), kHeaderBytes) != 0) break;
    payloads.emplace_back(payload);
    valid += kHeaderBytes + length;
  }
  if (dropped_bytes != nullptr) *dropped_bytes = text.size() - valid;
  if (repair && valid < text.size()) {
    std::filesystem::resize_file(path, valid, ec);
    if (ec) throw std::runtime_error(path.string() + ": cannot cut the torn tail: " + ec.message());
  }
  return payloads;
}

JournalLog::JournalLog(const std::filesystem::path& path, std::chrono::milliseconds sync_interval)
    : path_(path), interval_(sync_interval) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path, "cannot open the journal");
  if (interval_.count() > 0) syncer_ = std::thread([this] { sync_loop(); });
}

JournalLog::~JournalLog() {
  {
    const std::scoped_lock lock(mutex_);
    closing_ = true;
  }
  wake_.notify_all();
  if (syncer_.joinable()) syncer_.join();
  {
    std::unique_lock lock(mutex_);
    sync_upto(lock);
  }
  ::close(fd_);
}

void JournalLog::append(std::string_view payload) {
  if (payload.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::runtime_error(path_.string() + ": a record of " + std::to_string(payload.size()) + " bytes is too long");
  }
  const std::array<char, kHeaderBytes> head = record_header(payload);
  std::unique_lock lock(mutex_);
  if (!error_.empty()) throw std::runtime_error(error_);
  // Under the lock: one writer at a time, so records never interleave (a short write is continued at once).
  try {
    write_record(fd_, std::string_view(head.data(), head.size()), payload, path_);
  } catch (const std::exception& e) {
    error_ = e.what();  // a torn record would end the valid prefix: no record may follow it
    throw;
  }
  ++written_;
  if (interval_.count() == 0) {
    sync_upto(lock);
    if (!error_.empty()) throw std::runtime_error(error_);
  } else if (written_ == synced_ + 1) {
    wake_.notify_all();  // the first unsynced record starts the syncer's interval
  }
}

void JournalLog::sync() {
  std::unique_lock lock(mutex_);
  sync_upto(lock);
  if (!error_.empty()) throw std::runtime_error(error_);
}

void JournalLog::sync_upto(std::unique_lock<std::mutex>& lock) {
  const std::uint64_t target = written_;
  while (synced_ < target && error_.empty()) {
    if (syncing_) {  // the syncer's fdatasync may not cover everything up to target: wait for it, then look again
      synced_cv_.wait(lock);
      continue;
    }
    syncing_ = true;
    const std::uint64_t upto = written_;
    const bool first = !entry_synced_;
    lock.unlock();
    const bool ok = ::fdatasync(fd_) == 0;
    const std::string problem = ok ? "" : path_.string() + ": fdatasync failed: " + std::strerror(errno);
    // The file's name in its folder, with its first durable records (not when it was opened: no one waits then).
    if (ok && first) sync_folder(path_.parent_path());
    lock.lock();
    syncing_ = false;
    if (ok) entry_synced_ = true;
    if (ok) synced_ = std::max(synced_, upto);
    else error_ = problem;
    synced_cv_.notify_all();
  }
}

// Group commit: the first unsynced record starts an interval; at its end everything written so far is
// fdatasync'd in one call. The trials never wait for the disk.
void JournalLog::sync_loop() {
  std::unique_lock lock(mutex_);
  while (!closing_) {
    wake_.wait(lock, [this] { return (written_ > synced_ && error_.empty()) || closing_; });
    if (closing_) break;
    wake_.wait_for(lock, interval_, [this] { return closing_; });
    if (closing_) break;  // the destructor syncs
    sync_upto(lock);
  }
}

}  // namespace wmaze::app
