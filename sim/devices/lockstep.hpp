// sim::Lockstep: the clock handshake of `wmaze-sim --lockstep` (docs/sil.md §Lockstep). Each time the host blocks
// waiting for its devices it reports, per link, how many bytes it has read and written; the clock runs only
// while the host has read every byte the simulator delivered and the simulator holds every byte the host wrote.
// What the host sees, and at which virtual time its answers land, then no longer depends on how either process
// was scheduled, so one seed gives one run.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace wmaze::sim {

inline constexpr int kLockstepLinks = 2;  // pioneer, ir

// One report line: "idle OPEN READ WRITTEN OPEN READ WRITTEN" (pioneer, then ir; OPEN is 0 or 1; byte counts since
// the host started, over all its sessions on the link).
struct HostReport {
  std::array<bool, kLockstepLinks> open{};
  std::array<std::uint64_t, kLockstepLinks> read{};
  std::array<std::uint64_t, kLockstepLinks> written{};
  bool operator==(const HostReport&) const = default;
};
// nullopt when the line is not a report.
[[nodiscard]] std::optional<HostReport> parse_host_report(std::string_view line);

// The simulator's side of one link, in the same units.
struct LinkCounts {
  bool open = false;            // the simulator's end exists (not hung up)
  std::uint64_t delivered = 0;  // bytes the pty accepted for the host
  std::uint64_t received = 0;   // bytes taken off the pty from the host
};

class Lockstep {
 public:
  // The host repeats its report every kHeartbeatMs while it stays blocked. A link whose counts have disagreed
  // for stall_ms while the host kept repeating the same report (it is blocked and has read all it will: bytes
  // were lost with a hung-up pty) is taken as in step from there: a rebase, counted. A host that stopped
  // reporting is busy, not blocked, and is waited for however long it takes.
  static constexpr std::int64_t kHeartbeatMs = 50;
  // Virtual time a new report lets pass without any output. A host waits for output, so in a session the next SIP
  // (every 100 ms) comes long before; a host waiting out a wall-clock timeout (an echo of a lost SYNC0, before any
  // stream) would otherwise see as much virtual time pass as its wait happened to take.
  static constexpr std::uint32_t kGrantMs = 1000;
  explicit Lockstep(std::int64_t stall_ms = 250) : stall_ms_(stall_ms) {}

  // A report arrived at wall time now_ms.
  void report(const HostReport& r, std::int64_t now_ms);
  // Whether the clock may run now. Rebases a stalled link (see the constructor).
  [[nodiscard]] bool in_step(const std::array<LinkCounts, kLockstepLinks>& sim, std::int64_t now_ms);
  // Whether the grant of the last new report has virtual time left; ticked() spends one millisecond of it.
  [[nodiscard]] bool may_tick() const { return granted_ms_ > 0; }
  void ticked() {
    if (granted_ms_ > 0) --granted_ms_;
  }
  // Some link is open at both ends (else the clock has nobody to keep step with).
  [[nodiscard]] bool engaged(const std::array<LinkCounts, kLockstepLinks>& sim) const;
  // A first report arrived (before it the clock does not run at all).
  [[nodiscard]] bool started() const { return last_.has_value(); }
  [[nodiscard]] std::uint64_t reports() const { return reports_; }
  [[nodiscard]] std::uint64_t rebases() const { return rebases_; }

 private:
  std::int64_t stall_ms_;
  std::optional<HostReport> last_;
  std::int64_t same_since_ms_ = 0;  // wall time since which the host's reports have not changed
  std::int64_t last_report_ms_ = 0;
  std::array<std::int64_t, kLockstepLinks> mismatch_since_ms_{-1, -1};
  std::array<std::int64_t, kLockstepLinks> read_offset_{};     // added to the host's read counts
  std::array<std::int64_t, kLockstepLinks> written_offset_{};  // added to the host's written counts
  std::uint64_t reports_ = 0;
  std::uint64_t rebases_ = 0;
  std::uint32_t granted_ms_ = 0;
};

}  // namespace wmaze::sim
