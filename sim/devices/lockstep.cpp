// sim::Lockstep: a link is in step when the host has read exactly what was delivered and everything it wrote is here.
#include "sim/devices/lockstep.hpp"

#include <algorithm>
#include <charconv>

namespace wmaze::sim {

namespace {

bool take_word(std::string_view& s, std::string_view& word) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  if (s.empty()) return false;
  const std::size_t end = std::min(s.find(' '), s.size());
  word = s.substr(0, end);
  s.remove_prefix(end);
  return true;
}

bool take_number(std::string_view& s, std::uint64_t& v) {
  std::string_view w;
  if (!take_word(s, w)) return false;
  const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  return ec == std::errc{} && p == w.data() + w.size();
}

}  // namespace

std::optional<HostReport> parse_host_report(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::string_view verb;
  if (!take_word(line, verb) || verb != "idle") return std::nullopt;
  HostReport r;
  for (int i = 0; i < kLockstepLinks; ++i) {
    std::uint64_t open = 0;
    if (!take_number(line, open) || open > 1 || !take_number(line, r.read[static_cast<std::size_t>(i)]) ||
        !take_number(line, r.written[static_cast<std::size_t>(i)]))
      return std::nullopt;
    r.open[static_cast<std::size_t>(i)] = open == 1;
  }
  std::string_view rest;
  if (take_word(line, rest)) return std::nullopt;
  return r;
}

void Lockstep::report(const HostReport& r, std::int64_t now_ms) {
  ++reports_;
  if (!last_ || !(*last_ == r)) {
    same_since_ms_ = now_ms;
    granted_ms_ = kGrantMs;
  }
  last_ = r;
  last_report_ms_ = now_ms;
}

bool Lockstep::engaged(const std::array<LinkCounts, kLockstepLinks>& sim) const {
  if (!last_) return false;
  for (std::size_t i = 0; i < sim.size(); ++i)
    if (sim[i].open && last_->open[i]) return true;
  return false;
}

bool Lockstep::in_step(const std::array<LinkCounts, kLockstepLinks>& sim, std::int64_t now_ms) {
  if (!last_) return false;
  bool step = true;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    // A link either side has closed is out of the handshake until both have it again (an outage runs in robot
    // time on the other link).
    if (!sim[i].open || !last_->open[i]) {
      mismatch_since_ms_[i] = -1;
      continue;
    }
    const auto delivered = static_cast<std::int64_t>(sim[i].delivered);
    const auto received = static_cast<std::int64_t>(sim[i].received);
    const std::int64_t host_read = static_cast<std::int64_t>(last_->read[i]) + read_offset_[i];
    const std::int64_t host_written = static_cast<std::int64_t>(last_->written[i]) + written_offset_[i];
    // Bytes the host wrote after its report may already be here (received above host_written): harmless.
    if (host_read == delivered && received >= host_written) {
      mismatch_since_ms_[i] = -1;
      continue;
    }
    if (mismatch_since_ms_[i] < 0) mismatch_since_ms_[i] = now_ms;
    const bool host_blocked = now_ms - last_report_ms_ <= 3 * kHeartbeatMs && now_ms - same_since_ms_ >= stall_ms_;
    if (host_blocked && now_ms - mismatch_since_ms_[i] >= stall_ms_) {
      mismatch_since_ms_[i] = -1;
      read_offset_[i] += delivered - host_read;
      if (received < host_written) written_offset_[i] += received - host_written;
      ++rebases_;
      continue;
    }
    step = false;
  }
  return step;
}

}  // namespace wmaze::sim
