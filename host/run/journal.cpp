// Durable files and the append-only journal of a run folder.
#include "run/journal.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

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
#include <iterator>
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

// head, payload and a newline in one writev (a short write is continued): no copy of the record to join them.
void write_line(int fd, std::string_view head, std::string_view payload, const std::filesystem::path& p) {
  std::array<std::string_view, 3> parts{head, payload, std::string_view("\n")};
  std::size_t first = 0;
  while (first < parts.size()) {
    std::array<iovec, 3> iov{};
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

void sync_folder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rename is done; only its durability across a power cut is weaker
  ::fsync(fd);
  ::close(fd);
}

// A double of a record: a number, or (NaN, the infinities) its bits in hex.
double real(const nlohmann::json& j) {
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s.size() != 16 || s.find_first_not_of("0123456789abcdef") != std::string::npos) {
      throw std::runtime_error("journal record: \"" + s + "\" is not the bits of a double");
    }
    return std::bit_cast<double>(static_cast<std::uint64_t>(std::stoull(s, nullptr, 16)));
  }
  if (!j.is_number()) throw std::runtime_error("journal record: " + j.dump() + " is not a number");
  return j.get<double>();
}

experiment::Phase phase_of(int p) {
  if (p < 0 || p > 2) throw std::runtime_error("journal record: phase " + std::to_string(p) + " out of range");
  return static_cast<experiment::Phase>(p);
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

nlohmann::json trial_to_json(const experiment::TrialResult& t) { return nlohmann::json::parse(trial_record(t)); }

namespace {
// A double as trial_record writes it: fmt's shortest form reads back (strtod) to the same bits; NaN and the
// infinities as their bits in hex, quoted.
void put(fmt::memory_buffer& out, double v) {
  if (std::isfinite(v)) {
    const std::size_t start = out.size();
    fmt::format_to(std::back_inserter(out), FMT_COMPILE("{}"), v);
    // "5" or "-0" would read back as an integer (and -0 as +0): keep it a real number.
    bool real = false;
    for (std::size_t k = start; k < out.size() && !real; ++k) real = out[k] == '.' || out[k] == 'e';
    if (!real) out.append(std::string_view(".0"));
  } else {
    fmt::format_to(std::back_inserter(out), FMT_COMPILE("\"{:016x}\""), std::bit_cast<std::uint64_t>(v));
  }
}
void put(fmt::memory_buffer& out, const std::string& text) {
  const std::string quoted = nlohmann::json(text).dump();
  out.append(quoted.data(), quoted.data() + quoted.size());
}
}  // namespace

std::string trial_record(const experiment::TrialResult& t, const std::string& prefix) {
  // Written by hand (not through a JSON tree): this runs once per trial on the trial's own thread.
  fmt::memory_buffer out;
  out.push_back('{');
  out.append(prefix.data(), prefix.data() + prefix.size());
  fmt::format_to(std::back_inserter(out), FMT_COMPILE("\"episodes\":["));
  for (std::size_t i = 0; i < t.episodes.size(); ++i) {
    const experiment::EpisodeRecord& e = t.episodes[i];
    fmt::format_to(std::back_inserter(out), FMT_COMPILE("{}[{},{},{},{},"), i > 0 ? "," : "", e.trial, static_cast<int>(e.phase),
                   e.episode, e.start_index);
    put(out, e.start.x_m);
    out.push_back(',');
    put(out, e.start.y_m);
    out.push_back(',');
    put(out, e.start.heading_rad);
    fmt::format_to(std::back_inserter(out), FMT_COMPILE(",{},{},"), e.moves, e.found);
    put(out, e.total_reward);
    fmt::format_to(std::back_inserter(out), FMT_COMPILE(",{},{},{}]"), e.obstacles, e.empty_choices, e.goal_segment);
  }
  fmt::format_to(std::back_inserter(out), FMT_COMPILE("],\"redos\":["));
  for (std::size_t i = 0; i < t.redos.size(); ++i) {
    const experiment::EpisodeRedo& r = t.redos[i];
    fmt::format_to(std::back_inserter(out), FMT_COMPILE("{}[{},{},{},"), i > 0 ? "," : "", r.trial, static_cast<int>(r.phase), r.episode);
    put(out, r.reason);
    out.push_back(']');
  }
  fmt::format_to(std::back_inserter(out), FMT_COMPILE("],\"paths\":["));
  for (std::size_t i = 0; i < t.paths.size(); ++i) {
    const experiment::RecordedPath& p = t.paths[i];
    fmt::format_to(std::back_inserter(out), FMT_COMPILE("{}[{},{},{},"), i > 0 ? "," : "", p.trial, static_cast<int>(p.phase), p.episode);
    put(out, p.goal_x_m);
    out.push_back(',');
    put(out, p.goal_y_m);
    fmt::format_to(std::back_inserter(out), FMT_COMPILE(",{},{},["), p.moves, p.found);
    for (std::size_t k = 0; k < p.poses.size(); ++k) {
      if (k > 0) out.push_back(',');
      out.push_back('[');
      put(out, p.poses[k].x_m);
      out.push_back(',');
      put(out, p.poses[k].y_m);
      out.push_back(',');
      put(out, p.poses[k].heading_rad);
      out.push_back(']');
    }
    out.append(std::string_view("]]"));
  }
  out.append(std::string_view("]}"));
  return fmt::to_string(out);
}

experiment::TrialResult trial_from_json(const nlohmann::json& j) {
  experiment::TrialResult t;
  for (const nlohmann::json& e : j.at("episodes")) {
    if (e.size() != 13) throw std::runtime_error("journal record: an episode has " + std::to_string(e.size()) + " fields");
    experiment::EpisodeRecord r;
    r.trial = e[0].get<int>();
    r.phase = phase_of(e[1].get<int>());
    r.episode = e[2].get<int>();
    r.start_index = e[3].get<int>();
    r.start.x_m = real(e[4]);
    r.start.y_m = real(e[5]);
    r.start.heading_rad = real(e[6]);
    r.moves = e[7].get<int>();
    r.found = e[8].get<bool>();
    r.total_reward = real(e[9]);
    r.obstacles = e[10].get<int>();
    r.empty_choices = e[11].get<int>();
    r.goal_segment = e[12].get<int>();
    t.episodes.push_back(r);
  }
  for (const nlohmann::json& r : j.at("redos")) {
    t.redos.push_back({r.at(0).get<int>(), phase_of(r.at(1).get<int>()), r.at(2).get<int>(), r.at(3).get<std::string>()});
  }
  for (const nlohmann::json& p : j.at("paths")) {
    experiment::RecordedPath rp;
    rp.trial = p.at(0).get<int>();
    rp.phase = phase_of(p.at(1).get<int>());
    rp.episode = p.at(2).get<int>();
    rp.goal_x_m = real(p.at(3));
    rp.goal_y_m = real(p.at(4));
    rp.moves = p.at(5).get<int>();
    rp.found = p.at(6).get<bool>();
    for (const nlohmann::json& q : p.at(7)) rp.poses.push_back({real(q.at(0)), real(q.at(1)), real(q.at(2))});
    t.paths.push_back(std::move(rp));
  }
  return t;
}

std::vector<std::string> JournalLog::read_valid(const std::filesystem::path& path, bool repair,
                                                std::size_t* dropped_bytes) {
  std::vector<std::string> payloads;
  if (dropped_bytes != nullptr) *dropped_bytes = 0;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return payloads;
  const std::string text = read_file(path);
  std::size_t valid = 0;
  while (valid < text.size()) {
    const std::size_t end = text.find('\n', valid);
    if (end == std::string::npos || end - valid < 10 || text[valid + 8] != ' ') break;
    const std::string_view line(text.data() + valid, end - valid);
    std::uint32_t want = 0;
    bool hex = true;
    for (std::size_t k = 0; k < 8; ++k) {
      const char c = line[k];
      const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
      if (d < 0) hex = false;
      want = (want << 4U) | static_cast<std::uint32_t>(d < 0 ? 0 : d);
    }
    const std::string_view payload = line.substr(9);
    if (!hex || crc32(payload) != want) break;
    payloads.emplace_back(payload);
    valid = end + 1;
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
  sync_folder(path.parent_path());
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
  char head[10];
  std::snprintf(head, sizeof head, "%08x ", crc32(payload));
  std::unique_lock lock(mutex_);
  if (!error_.empty()) throw std::runtime_error(error_);
  // Under the lock: one writer at a time, so lines never interleave (a short write is continued at once).
  try {
    write_line(fd_, std::string_view(head, 9), payload, path_);
  } catch (const std::exception& e) {
    error_ = e.what();  // a torn line would end the valid prefix: no record may follow it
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
    lock.unlock();
    const bool ok = ::fdatasync(fd_) == 0;
    const std::string problem = ok ? "" : path_.string() + ": fdatasync failed: " + std::strerror(errno);
    lock.lock();
    syncing_ = false;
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
