// proto::conform: every check talks to the target through one LinkProbe and judges the frames it read, with the wall
// time each arrived at; robot-side durations are wall durations times the target's time scale.
#include "conform.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include "link_probe.hpp"
#include "wmaze/protocol/protocol.hpp"

namespace wmaze::proto {

namespace wp = wmaze::protocol;
namespace cmd = wp::command;
using std::chrono::milliseconds;

const char* check_status_name(CheckStatus status) {
  switch (status) {
    case CheckStatus::kPass: return "PASS";
    case CheckStatus::kFail: return "FAIL";
    case CheckStatus::kDeviates: return "DEVIATES";
    case CheckStatus::kSkip: return "SKIP";
  }
  return "?";
}

const char* check_kind_name(CheckKind kind) {
  switch (kind) {
    case CheckKind::kArcos: return "real ARCOS";
    case CheckKind::kSimulator: return "simulator extension";
    case CheckKind::kIrBoard: return "IR board";
  }
  return "?";
}

int ConformReport::count(CheckStatus status) const {
  return static_cast<int>(std::count_if(checks.begin(), checks.end(), [&](const CheckResult& c) { return c.status == status; }));
}

namespace {

constexpr std::uint8_t kSip0 = wp::packet::kSipStopped;
constexpr std::uint8_t kSip1 = wp::packet::kSipMoving;
constexpr std::uint8_t kEncoderPac = wp::packet::kEncoder;
constexpr std::uint8_t kIoPac = wp::packet::kIo;
constexpr std::uint8_t kSimStatPac = wp::packet::kSimStat;
constexpr std::uint8_t kConfigPac = wp::packet::kConfig;
constexpr std::uint8_t kIrStatusPac = wp::packet::kIrStatus;
constexpr std::uint8_t kIrConfigPac = wp::packet::kIrConfig;
constexpr int kVel2UnitMmS = 20;  // a P3-DX's Vel2Divisor (docs/arcos.md §3)

bool is_sip(std::uint8_t id) { return id == kSip0 || id == kSip1; }

// The moving checks, in the order they run, with their titles (also for the reports that skip them).
constexpr std::array<std::array<const char*, 2>, 7> kMovingChecks{{{"enable", "ENABLE 1 enables the motors"},
                                                                   {"vel", "VEL against odometry"},
                                                                   {"rvel", "RVEL against odometry"},
                                                                   {"vel2", "VEL2 wheel velocities"},
                                                                   {"move", "MOVE against odometry"},
                                                                   {"head", "HEAD and DHEAD against odometry"},
                                                                   {"watchdog", "Watchdog"}}};

std::string text(const wp::WireString& s) { return std::string(s.view().data(), s.view().size()); }

std::string fmt(const char* format, double value) {
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), format, value);
  return buf.data();
}
std::string ms(double seconds) { return fmt("%.0f ms", seconds * 1000.0); }

double seconds_between(ProbeClock::time_point a, ProbeClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// 15-bit positions and 4096ths of a turn, as clients unwrap them (docs/arcos.md §4.1).
std::int64_t pos_delta(std::int64_t now, std::int64_t then) { return ((now - then + 0x4000) & 0x7FFF) - 0x4000; }
double angle_delta_deg(std::int64_t now, std::int64_t then) {
  return static_cast<double>(((now - then + 2048) & 4095) - 2048) * 360.0 / 4096.0;
}
double wrap_deg(double a) {
  while (a > 180.0) a -= 360.0;
  while (a <= -180.0) a += 360.0;
  return a;
}
double th_deg(const wp::StandardSip& s) { return wrap_deg(static_cast<double>(s.th_pos) * 360.0 / 4096.0); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct SipAt {
  ProbeClock::time_point at;
  wp::StandardSip sip;
  bool ok = false;
};

class Runner {
 public:
  Runner(const ConformOptions& options, ConformReport& report) : o_(options), report_(report), probe_(io_) {
    probe_.set_trace(o_.trace);
  }

  void run() {
    probe_.open(o_.target, o_.baud);  // throws io::IoError: exit code 2
    const auto start = ProbeClock::now();
    if (!check_handshake()) {
      report_.suite = o_.suite == Suite::kIr ? "ir" : "arcos";
      skip_rest("the handshake failed");
    } else {
      const bool ir = o_.suite == Suite::kIr || (o_.suite == Suite::kAuto && identity_.robot_class == "IRBoard");
      report_.suite = ir ? "ir" : "arcos";
      check_identity(ir);
      check_quiet_before_open();
      if (ir) {
        run_ir();
      } else {
        run_arcos();
      }
    }
    report_.seconds = seconds_between(start, ProbeClock::now());
    probe_.close();
  }

 private:
  // --- time, frames, results ---

  // A robot-side duration in ms as the wall time it takes on this target.
  [[nodiscard]] ProbeClock::duration scaled(double robot_ms) const {
    return std::chrono::duration_cast<ProbeClock::duration>(std::chrono::duration<double, std::milli>(robot_ms / o_.time_scale));
  }
  [[nodiscard]] double robot_seconds(ProbeClock::time_point a, ProbeClock::time_point b) const {
    return seconds_between(a, b) * o_.time_scale;
  }
  [[nodiscard]] double cycle_ms() const { return config_ && config_->sip_cycle > 0 ? static_cast<double>(config_->sip_cycle) : 100.0; }
  [[nodiscard]] std::size_t mark() const { return probe_.frames().size(); }
  const std::vector<ReceivedFrame>& frames() const { return probe_.frames(); }

  [[nodiscard]] std::size_t count_id(std::size_t from, std::uint8_t id) const {
    std::size_t n = 0;
    for (std::size_t i = from; i < frames().size(); ++i) n += frames()[i].id() == id ? 1 : 0;
    return n;
  }
  [[nodiscard]] std::size_t count_status(std::size_t from) const {
    std::size_t n = 0;
    for (std::size_t i = from; i < frames().size(); ++i) n += is_status(frames()[i].id()) ? 1 : 0;
    return n;
  }
  // The stream a session sends unasked: SIPs, or the IR board's IRSTATUS.
  [[nodiscard]] bool is_status(std::uint8_t id) const { return ir_ ? id == kIrStatusPac : is_sip(id); }

  // Waits for a frame with this ID at or after `from`; its index.
  std::optional<std::size_t> wait_id(std::size_t from, std::uint8_t id, ProbeClock::duration timeout) {
    std::optional<std::size_t> found;
    probe_.wait(
        [&] {
          for (std::size_t i = from; i < frames().size(); ++i) {
            if (frames()[i].id() == id) {
              found = i;
              return true;
            }
          }
          return false;
        },
        timeout);
    return found;
  }
  // Waits until `n` status packets (SIPs / IRSTATUS) arrived at or after `from`.
  bool wait_status(std::size_t from, std::size_t n, ProbeClock::duration timeout) {
    return probe_.wait([&] { return count_status(from) >= n; }, timeout);
  }
  std::vector<SipAt> sips(std::size_t from) const {
    std::vector<SipAt> out;
    for (std::size_t i = from; i < frames().size(); ++i) {
      if (!is_sip(frames()[i].id())) continue;
      SipAt s;
      s.at = frames()[i].at;
      s.ok = wp::decode_sip(frames()[i].view(), s.sip) == wp::DecodeStatus::kOk;
      out.push_back(s);
    }
    return out;
  }
  // The latest SIP (waiting for one if none came since `from`).
  std::optional<SipAt> latest_sip(std::size_t from = 0) {
    wait_status(from, 1, scaled(cycle_ms() * 5) + milliseconds(500));
    const auto all = sips(from);
    if (all.empty()) return std::nullopt;
    return all.back();
  }
  // Waits for a SIP that satisfies pred; the SIP.
  std::optional<SipAt> wait_sip(std::size_t from, const std::function<bool(const wp::StandardSip&)>& pred,
                                ProbeClock::duration timeout) {
    std::optional<SipAt> found;
    std::size_t scanned = from;
    probe_.wait(
        [&] {
          for (; scanned < frames().size(); ++scanned) {
            if (!is_sip(frames()[scanned].id())) continue;
            SipAt s;
            s.at = frames()[scanned].at;
            if (wp::decode_sip(frames()[scanned].view(), s.sip) != wp::DecodeStatus::kOk) continue;
            if (pred(s.sip)) {
              found = s;
              return true;
            }
          }
          return false;
        },
        timeout);
    return found;
  }

  CheckResult start(const std::string& id, const std::string& title, CheckKind kind, const std::string& expected,
                    const std::string& tolerance = "") {
    CheckResult r;
    r.id = id;
    r.title = title;
    r.kind = kind;
    r.expected = expected;
    r.tolerance = tolerance;
    r.tries = 1;
    started_ = ProbeClock::now();
    return r;
  }
  void record(CheckResult r, CheckStatus status, const std::string& seen) {
    r.status = status;
    r.seen = seen;
    r.seconds = seconds_between(started_, ProbeClock::now());
    if (o_.on_result) o_.on_result(r);
    report_.checks.push_back(std::move(r));
  }
  void skip(const std::string& id, const std::string& title, CheckKind kind, const std::string& why) {
    record(start(id, title, kind, ""), CheckStatus::kSkip, why);
  }
  void skip_rest(const std::string& why) { skipped_all_ = why; }
  void skip_moving(std::size_t from, const std::string& why) {
    for (std::size_t i = from; i < kMovingChecks.size(); ++i) skip(kMovingChecks[i][0], kMovingChecks[i][1], CheckKind::kArcos, why);
  }
  [[nodiscard]] bool skipping(const std::string& id, const std::string& title, CheckKind kind) {
    if (skipped_all_.empty()) return false;
    skip(id, title, kind, "not run: " + skipped_all_);
    return true;
  }
  [[nodiscard]] CheckKind link_kind() const { return ir_ ? CheckKind::kIrBoard : CheckKind::kArcos; }

  // --- session ---

  // SYNC0, SYNC1 echoed byte for byte and the SYNC2 answer, up to three attempts as ARIA does them.
  bool sync(std::string& seen, int& attempts) {
    std::string note;
    const std::size_t before = mark();
    probe_.pause(scaled(300));
    if (mark() > before) {
      // A previous client left a session open (ARIA answers SIPs with CLOSE 1 and starts again).
      probe_.send_int(cmd::kClose, 1);
      probe_.pause(scaled(300) + milliseconds(100));
      note = "a session was left open (packets came unasked): sent CLOSE 1 first; ";
    }
    const auto echo_timeout = std::max<ProbeClock::duration>(scaled(1000), milliseconds(500));
    std::string why;
    for (attempts = 1; attempts <= 3; ++attempts) {
      bool ok = true;
      for (std::uint8_t step = 0; step <= 2 && ok; ++step) {
        const std::size_t from = mark();
        const auto sent_at = ProbeClock::now();
        probe_.send_command(step);
        if (!probe_.wait([&] { return mark() > from; }, echo_timeout)) {
          why = "no answer to SYNC" + std::to_string(step) + " within " + ms(std::chrono::duration<double>(echo_timeout).count());
          ok = false;
          break;
        }
        const ReceivedFrame& f = frames()[from];
        const double took = seconds_between(sent_at, f.at);
        if (is_sip(f.id()) || f.id() == kIrStatusPac) {
          why = "a status packet (0x" + to_hex(std::span(&f.bytes[3], 1)) + ") instead of the SYNC" + std::to_string(step) +
                " echo: a session was open";
          probe_.send_int(cmd::kClose, 1);
          probe_.pause(scaled(300) + milliseconds(100));
          ok = false;
          break;
        }
        if (step < 2) {
          std::array<std::uint8_t, 8> expected{};
          const std::size_t n = wp::encode_command(step, expected);
          if (!std::equal(f.bytes.begin(), f.bytes.end(), expected.begin(), expected.begin() + static_cast<std::ptrdiff_t>(n)) ||
              f.bytes.size() != n) {
            why = "SYNC" + std::to_string(step) + " answered with " + to_hex(f.bytes) + ", not its echo";
            ok = false;
          }
        } else if (f.id() != wp::packet::kSync2Reply) {
          why = "SYNC2 answered with packet 0x" + to_hex(std::span(&f.bytes[3], 1)) + ", not 0x02";
          ok = false;
        } else {
          sync2_ = f;
          note += "SYNC2 answer after " + ms(took);
        }
        probe_.pause(milliseconds(20));  // an answer may come twice (a slow target repeating): let it show
      }
      if (ok) {
        seen = note;
        return true;
      }
      probe_.pause(scaled(200));
    }
    seen = note + why;
    return false;
  }

  bool check_handshake() {
    auto r = start("handshake", "SYNC0/SYNC1/SYNC2 handshake", CheckKind::kArcos,
                   "SYNC0 and SYNC1 echoed byte for byte, SYNC2 answered by packet 0x02, each within 1 s; nothing "
                   "sent unasked before it",
                   "3 attempts (ARIA restarts at SYNC0 on a wrong or missing answer)");
    std::string seen;
    int attempts = 0;
    const bool ok = sync(seen, attempts);
    r.tries = std::min(attempts, 3);
    if (ok) {
      wp::Sync2Reply reply;
      sync2_status_ = wp::decode_sync2_reply(sync2_->view(), reply);
      identity_ = {text(reply.name), text(reply.robot_class), text(reply.subclass)};
      identity_lengths_ = {reply.name.length, reply.robot_class.length, reply.subclass.length};
      report_.name = identity_.name;
      report_.robot_class = identity_.robot_class;
      report_.subclass = identity_.subclass;
    }
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail,
           ok ? seen + (attempts > 1 ? " (" + std::to_string(attempts) + " attempts)" : "") : seen);
    return ok;
  }

  void check_identity(bool ir) {
    ir_ = ir;
    auto r = start("identity", "SYNC2 identity strings", CheckKind::kArcos,
                   "three NUL-terminated strings (name, class, subclass), each 1-19 characters" +
                       std::string(ir ? "; class IRBoard" : ""),
                   "");
    const std::string seen = "name '" + identity_.name + "', class '" + identity_.robot_class + "', subclass '" +
                             identity_.subclass + "'";
    if (sync2_status_ != wp::DecodeStatus::kOk) {
      record(r, CheckStatus::kFail, seen + "; decode: " + wp::decode_status_name(sync2_status_));
      return;
    }
    if (identity_.robot_class.empty() || identity_.subclass.empty()) {
      record(r, CheckStatus::kFail, seen + ": an empty class or subclass");
      return;
    }
    if (std::any_of(identity_lengths_.begin(), identity_lengths_.end(), [](std::size_t n) { return n > 19; })) {
      record(r, CheckStatus::kDeviates, seen + ": a string longer than 19 characters (p2os copies them into 20-byte arrays)");
      return;
    }
    record(r, CheckStatus::kPass, seen);
  }

  void check_quiet_before_open() {
    auto r = start("quiet_before_open", "Nothing sent before OPEN", CheckKind::kArcos,
                   "no packet between the SYNC2 answer and OPEN (p2os reads one packet per command)", "watched for 300 ms");
    const std::size_t from = mark();
    probe_.pause(scaled(300));
    const std::size_t n = mark() - from;
    record(r, n == 0 ? CheckStatus::kPass : CheckStatus::kFail,
           n == 0 ? "silent for 300 ms" : std::to_string(n) + " packet(s) arrived unasked, first 0x" +
                                              to_hex(std::span(&frames()[from].bytes[3], 1)));
  }

  // OPEN 1 and the first status packet; false when no stream started.
  bool open_session(std::string& seen, double& first_after_s) {
    const std::size_t from = mark();
    const auto sent = ProbeClock::now();
    probe_.send_int(cmd::kOpen, 1);
    if (!wait_status(from, 1, scaled(cycle_ms() * 3) + milliseconds(1000))) {
      seen = "no " + std::string(ir_ ? "IRSTATUS" : "SIP") + " within " + ms(1.0 + cycle_ms() * 3 / 1000.0) + " of OPEN";
      return false;
    }
    for (std::size_t i = from; i < frames().size(); ++i) {
      if (is_status(frames()[i].id())) {
        first_after_s = robot_seconds(sent, frames()[i].at);
        break;
      }
    }
    seen = "first after " + ms(first_after_s);
    return true;
  }

  // CONFIG every 200 ms until the reply (0x20, or the IR board's 0x72) or 1.5 s, as ARIA asks for it.
  std::optional<std::size_t> request_config(std::size_t& tries) {
    const std::uint8_t reply = ir_ ? kIrConfigPac : kConfigPac;
    const std::size_t from = mark();
    tries = 0;
    const auto deadline = ProbeClock::now() + milliseconds(1500);
    while (ProbeClock::now() < deadline) {
      ++tries;
      probe_.send_int(cmd::kConfig, 1);
      if (auto at = wait_id(from, reply, milliseconds(200))) return at;
    }
    return std::nullopt;
  }

  // The target's answer to an oversized reply: a span of bad count starting FA FB N with N > 204.
  [[nodiscard]] std::string oversized_since(std::size_t rejected_from) const {
    for (std::size_t i = rejected_from; i < probe_.rejected().size(); ++i) {
      const auto& s = probe_.rejected()[i];
      if (s.cause == wp::RejectCause::kBadCount && s.bytes.size() >= 3)
        return "a frame with byte count " + std::to_string(s.bytes[2]) + " was rejected (the limit is 204)";
    }
    return "";
  }

  // --- the ARCOS suite ---

  void run_arcos() {
    check_open_arcos();
    check_config();
    check_sip_period();
    check_sonar_ranges();
    check_sonar_enable();
    check_encoder_stream();
    check_simstat_stream();
    if (o_.safe) {
      skip_moving(0, "--safe: moving checks not run");
    } else if (skipped_all_.empty() && o_.confirm_motion && !o_.confirm_motion()) {
      skip_moving(0, o_.declined);
    } else {
      run_motion();
    }
    check_resync_garbage();
    check_bad_checksum();
    check_interbyte_timeout();
    check_close_and_reconnect();
    // Leave the robot as a client leaves it: motors off, session closed.
    probe_.send_int(cmd::kEnable, 0);
    probe_.send_int(cmd::kClose, 1);
    probe_.pause(milliseconds(100));
  }

  void check_open_arcos() {
    auto r = start("open", "OPEN starts the SIP stream", CheckKind::kArcos,
                   "OPEN 1 answered by SIPs (0x32 at rest) that decode, the first about one SIP cycle after OPEN, "
                   "motors disabled until ENABLE",
                   "first SIP within 3 SIP cycles + 1 s");
    std::string seen;
    double first = 0.0;
    const std::size_t from = mark();
    if (!open_session(seen, first)) {
      record(r, CheckStatus::kFail, seen);
      skip_rest("OPEN started no SIP stream");
      return;
    }
    wait_status(from, 5, scaled(cycle_ms() * 10) + milliseconds(500));
    const auto all = sips(from);
    std::size_t bad = 0, moving = 0, enabled = 0;
    for (const auto& s : all) {
      bad += s.ok ? 0 : 1;
      moving += s.sip.moving ? 1 : 0;
      enabled += (s.sip.flags & 1) != 0 ? 1 : 0;
    }
    seen += "; " + std::to_string(all.size()) + " SIPs, " + std::to_string(bad) + " not decodable, " +
            std::to_string(moving) + " typed moving (0x33), " + std::to_string(enabled) + " with motors enabled";
    record(r, bad == 0 && moving == 0 && enabled == 0 ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_config() {
    if (skipping("config_size", "CONFIG packet size", CheckKind::kArcos) ||
        skipping("config_fields", "CONFIG fields", CheckKind::kArcos))
      return;
    auto r = start("config_size", "CONFIG packet size", CheckKind::kArcos,
                   "CONFIG 1 answered by packet 0x20 with byte count < 128 (within 1.5 s, CONFIG re-sent every 200 ms)");
    const std::size_t rejected_from = probe_.rejected().size();
    std::size_t tries = 0;
    const auto at = request_config(tries);
    r.tries = static_cast<int>(tries);
    if (!at) {
      const std::string oversized = oversized_since(rejected_from);
      record(r, CheckStatus::kFail, "no CONFIG packet after " + std::to_string(tries) + " requests" +
                                        (oversized.empty() ? "" : ": " + oversized));
      skip("config_fields", "CONFIG fields", CheckKind::kArcos, "no CONFIG packet to read (see config_size)");
      return;
    }
    const ReceivedFrame& f = frames()[*at];
    const int count = f.bytes[2];
    const std::string size = "byte count " + std::to_string(count) + " (" + std::to_string(f.bytes.size()) + " bytes)";
    if (count >= 128) {
      record(r, CheckStatus::kDeviates,
             size + ": a real P3DX-SH sends 137, but AriaCoda builds of 2021-2025 read counts >= 128 as negative and "
                    "drop the packet");
    } else {
      record(r, CheckStatus::kPass, size);
    }

    auto r2 = start("config_fields", "CONFIG fields", CheckKind::kArcos,
                    "decodes; type/subtype/name equal the SYNC2 class/subclass/name; SIP cycle, watchdog, top speeds "
                    "and accelerations > 0; working limits <= tops");
    wp::ConfigPacket c;
    const wp::DecodeStatus st = wp::decode_config(f.view(), c);
    config_ = c;
    first_config_ = c;
    std::ostringstream seen;
    seen << "type '" << text(c.robot_type) << "', subtype '" << text(c.subtype) << "', name '" << text(c.name)
         << "', " << c.fields_present << " fields, SIP cycle " << c.sip_cycle << " ms, watchdog " << c.watchdog
         << " ms, tops " << c.trans_vel_top << " mm/s " << c.rot_vel_top << " deg/s " << c.trans_acc_top << " mm/s2 "
         << c.rot_acc_top << " deg/s2, working " << c.trans_vel_max << " mm/s " << c.rot_vel_max << " deg/s "
         << c.trans_accel << "/" << c.trans_decel << " mm/s2 " << c.rot_accel << "/" << c.rot_decel << " deg/s2";
    std::vector<std::string> fails, deviations;
    if (st != wp::DecodeStatus::kOk) fails.push_back(std::string("decode: ") + wp::decode_status_name(st));
    if (c.fields_present < 20) fails.push_back("fewer than 20 fields (ARIA needs through the watchdog)");
    if (c.sip_cycle <= 0) fails.push_back("SIP cycle 0");
    if (c.watchdog <= 0) deviations.push_back("watchdog 0 (none)");
    if (c.trans_vel_top <= 0 || c.rot_vel_top <= 0 || c.trans_acc_top <= 0 || c.rot_acc_top <= 0)
      fails.push_back("a top speed or acceleration of 0");
    if (c.trans_vel_max > c.trans_vel_top || c.rot_vel_max > c.rot_vel_top) fails.push_back("a working speed above its top");
    if (c.trans_accel > c.trans_acc_top || c.trans_decel > c.trans_acc_top || c.rot_accel > c.rot_acc_top ||
        c.rot_decel > c.rot_acc_top)
      fails.push_back("a working acceleration above its top");
    if (text(c.robot_type) != identity_.robot_class || text(c.subtype) != identity_.subclass)
      deviations.push_back("type/subtype differ from the SYNC2 class/subclass");
    if (text(c.name) != identity_.name) deviations.push_back("name differs from the SYNC2 name");
    std::string why;
    for (const auto& s : fails.empty() ? deviations : fails) why += "; " + s;
    record(r2, !fails.empty() ? CheckStatus::kFail : !deviations.empty() ? CheckStatus::kDeviates : CheckStatus::kPass,
           seen.str() + why);
  }

  // Median interval of the status stream over ~20 packets, against `expected_ms`.
  void period_check(CheckResult r, double expected_ms, std::uint8_t id_a, std::uint8_t id_b) {
    std::string seen;
    bool ok = false;
    for (int attempt = 1; attempt <= o_.repeats && !ok; ++attempt) {
      r.tries = attempt;
      const std::size_t from = mark();
      probe_.wait([&] { return count_id(from, id_a) + (id_a != id_b ? count_id(from, id_b) : 0) >= 21; },
                  scaled(expected_ms * 30) + milliseconds(1000));
      std::vector<double> intervals;
      std::optional<ProbeClock::time_point> previous;
      for (std::size_t i = from; i < frames().size(); ++i) {
        if (frames()[i].id() != id_a && frames()[i].id() != id_b) continue;
        if (previous) intervals.push_back(robot_seconds(*previous, frames()[i].at) * 1000.0);
        previous = frames()[i].at;
      }
      if (intervals.size() < 5) {
        seen = std::to_string(intervals.size() + (previous ? 1 : 0)) + " packets in " +
               ms(std::chrono::duration<double>(scaled(expected_ms * 30)).count() + 1.0);
        continue;
      }
      const double med = median(intervals);
      const double worst = *std::max_element(intervals.begin(), intervals.end());
      seen = "median " + fmt("%.1f", med) + " ms over " + std::to_string(intervals.size()) + " intervals (longest " +
             fmt("%.0f", worst) + " ms)";
      ok = std::abs(med - expected_ms) <= 0.1 * expected_ms;
    }
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_sip_period() {
    if (skipping("sip_period", "SIP period", CheckKind::kArcos)) return;
    const double expected = cycle_ms();
    auto r = start("sip_period", "SIP period", CheckKind::kArcos,
                   "one SIP every " + fmt("%.0f", expected) + " ms (CONFIG's SIP cycle" +
                       std::string(config_ ? "" : "; no CONFIG: ARCOS' 100 ms") + ")",
                   "median of 20 intervals within 10 %, up to " + std::to_string(o_.repeats) + " windows" +
                       (o_.time_scale != 1.0 ? "; target time = wall time x " + fmt("%g", o_.time_scale) : ""));
    period_check(r, expected, kSip0, kSip1);
  }

  [[nodiscard]] int sonar_discs() const {
    if (!config_) return 16;
    return 8 * static_cast<int>((config_->front_sonar != 0 ? 1 : 0) + (config_->rear_sonar != 0 ? 1 : 0));
  }

  void check_sonar_ranges() {
    if (skipping("sonar_ranges", "Sonar readings", CheckKind::kArcos)) return;
    const int discs = sonar_discs();
    auto r = start("sonar_ranges", "Sonar readings", CheckKind::kArcos,
                   "after OPEN every disc (" + std::to_string(discs) + ", from CONFIG's sonar arrays) reports, numbers " +
                       "below " + std::to_string(discs) + ", at most one reading per disc in a SIP, SIP flags show the arrays on",
                   "all discs within 3 s");
    if (discs == 0) {
      record(r, CheckStatus::kSkip, "CONFIG says no sonar");
      return;
    }
    const std::size_t from = mark();
    const auto t0 = ProbeClock::now();
    std::map<int, int> first_range;
    double sweep_s = 0.0;
    bool bad_number = false, duplicate = false;
    std::int64_t lo = 1 << 30, hi = -1;
    std::size_t per_sip_max = 0;
    std::int64_t flags = 0;
    std::size_t scanned = from;
    probe_.wait(
        [&] {
          for (; scanned < frames().size(); ++scanned) {
            if (!is_sip(frames()[scanned].id())) continue;
            wp::StandardSip s;
            if (wp::decode_sip(frames()[scanned].view(), s) != wp::DecodeStatus::kOk) continue;
            flags = s.flags;
            std::map<int, int> in_this;
            per_sip_max = std::max(per_sip_max, s.sonar_count);
            for (const auto& reading : s.readings()) {
              if (reading.number >= discs) bad_number = true;
              if (++in_this[reading.number] > 1) duplicate = true;
              lo = std::min<std::int64_t>(lo, reading.range_mm);
              hi = std::max<std::int64_t>(hi, reading.range_mm);
              if (!first_range.count(reading.number)) {
                first_range[reading.number] = static_cast<int>(reading.range_mm);
                if (static_cast<int>(first_range.size()) == discs) sweep_s = robot_seconds(t0, frames()[scanned].at);
              }
            }
          }
          return static_cast<int>(first_range.size()) >= discs;
        },
        scaled(3000));
    std::string seen = std::to_string(first_range.size()) + " of " + std::to_string(discs) + " discs";
    if (static_cast<int>(first_range.size()) >= discs) seen += " within " + ms(sweep_s);
    if (hi >= 0) seen += ", ranges " + std::to_string(lo) + "-" + std::to_string(hi) + " mm";
    seen += ", at most " + std::to_string(per_sip_max) + " readings in a SIP, SIP flags 0x" + to_hex(std::array<std::uint8_t, 1>{static_cast<std::uint8_t>(flags & 0xFF)});
    std::vector<std::string> fails;
    if (static_cast<int>(first_range.size()) < discs) fails.push_back("not every disc reported");
    if (bad_number) fails.push_back("a disc number out of range");
    if (duplicate) fails.push_back("a disc twice in one SIP (only new readings, one per disc)");
    if ((flags & 0x1E) == 0) fails.push_back("SIP flags show no sonar array on");
    for (const auto& f : fails) seen += "; " + f;
    record(r, fails.empty() ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_sonar_enable() {
    if (skipping("sonar_enable", "SONAR off and on", CheckKind::kArcos)) return;
    auto r = start("sonar_enable", "SONAR off and on", CheckKind::kArcos,
                   "SONAR 0: the SIP flags' sonar bits clear and no readings after 2 SIPs; SONAR 1: readings and "
                   "bits back",
                   "off within 2 SIPs, watched for 5 more; on within 1 s");
    probe_.send_int(cmd::kSonar, 0);
    std::size_t from = mark();
    wait_status(from, 7, scaled(cycle_ms() * 10) + milliseconds(500));
    auto all = sips(from);
    std::size_t readings_after = 0, flagged_after = 0;
    for (std::size_t i = 2; i < all.size(); ++i) {
      readings_after += all[i].sip.sonar_count;
      flagged_after += (all[i].sip.flags & 0x1E) != 0 ? 1 : 0;
    }
    std::string seen = "off: " + std::to_string(readings_after) + " readings and " + std::to_string(flagged_after) +
                       " SIPs with sonar bits in " + std::to_string(all.size() > 2 ? all.size() - 2 : 0) + " SIPs";
    bool ok = all.size() > 2 && readings_after == 0 && flagged_after == 0;
    probe_.send_int(cmd::kSonar, 1);
    from = mark();
    const auto back = wait_sip(from, [](const wp::StandardSip& s) { return s.sonar_count > 0 && (s.flags & 0x1E) != 0; },
                               scaled(1000) + milliseconds(200));
    seen += std::string("; on: ") + (back ? "readings back" : "no readings within 1 s");
    ok = ok && back.has_value();
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  // A stream asked for with `arg` 2: one packet `id` after every SIP; `off` then stops it.
  struct StreamSeen {
    std::size_t sips = 0, packets = 0, missing = 0;
  };
  StreamSeen watch_stream(std::uint8_t id, std::size_t sip_count) {
    const std::size_t from = mark();
    wait_status(from, sip_count + 1, scaled(cycle_ms() * static_cast<double>(sip_count + 4)) + milliseconds(500));
    probe_.pause(scaled(cycle_ms() / 2));  // the packets after the last SIP
    StreamSeen s;
    bool first = true, got = true;
    for (std::size_t i = from; i < frames().size(); ++i) {
      if (is_sip(frames()[i].id())) {
        if (!first) {
          ++s.sips;
          s.missing += got ? 0 : 1;
        }
        first = false;
        got = false;
      } else if (frames()[i].id() == id) {
        ++s.packets;
        got = true;
      }
    }
    return s;
  }

  void check_encoder_stream() {
    if (skipping("encoder_stream", "ENCODER stream", CheckKind::kArcos)) return;
    auto r = start("encoder_stream", "ENCODER stream", CheckKind::kArcos,
                   "ENCODER 2: an ENCODERpac (0x90) after every SIP; ENCODER 0: none after 2 SIPs; ENCODER 1: exactly one",
                   "at most 1 SIP of 8 without one; off and once watched for 4 SIPs");
    probe_.send_int(cmd::kEncoder, 2);
    const auto on = watch_stream(kEncoderPac, 8);
    probe_.send_int(cmd::kEncoder, 0);
    probe_.pause(scaled(cycle_ms() * 2) + milliseconds(50));
    std::size_t from = mark();
    wait_status(from, 4, scaled(cycle_ms() * 7) + milliseconds(500));
    const std::size_t after_off = count_id(from, kEncoderPac);
    probe_.send_int(cmd::kEncoder, 1);
    from = mark();
    wait_status(from, 4, scaled(cycle_ms() * 7) + milliseconds(500));
    const std::size_t once = count_id(from, kEncoderPac);
    const std::string seen = "on: " + std::to_string(on.packets) + " in " + std::to_string(on.sips) + " SIPs (" +
                             std::to_string(on.missing) + " SIPs without); off: " + std::to_string(after_off) +
                             " in 4 SIPs; once: " + std::to_string(once) + " in 4 SIPs";
    const bool ok = on.sips >= 4 && on.missing <= 1 && after_off == 0 && once == 1;
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_simstat_stream() {
    if (skipping("simstat_stream", "SIMSTAT stream", CheckKind::kSimulator)) return;
    auto r = start("simstat_stream", "SIMSTAT stream", CheckKind::kSimulator,
                   "SIM_STAT 2 (MobileSim's 237): a SIMSTAT (0x62) after every SIP; SIM_STAT 0: none after 2 SIPs "
                   "(a real ARCOS ignores 237: then this check is skipped)",
                   "at most 1 SIP of 8 without one; off watched for 4 SIPs");
    probe_.send_int(cmd::kSimStat, 2);
    const std::size_t first = mark();
    if (!wait_id(first, kSimStatPac, scaled(cycle_ms() * 5) + milliseconds(500))) {
      probe_.send_int(cmd::kSimStat, 0);
      simulator_ = false;
      record(r, CheckStatus::kSkip, "no SIMSTAT: not a simulator (a real ARCOS ignores command 237)");
      return;
    }
    simulator_ = true;
    const auto on = watch_stream(kSimStatPac, 8);
    probe_.send_int(cmd::kSimStat, 0);
    probe_.pause(scaled(cycle_ms() * 2) + milliseconds(50));
    const std::size_t from = mark();
    wait_status(from, 4, scaled(cycle_ms() * 7) + milliseconds(500));
    const std::size_t after_off = count_id(from, kSimStatPac);
    const std::string seen = "on: " + std::to_string(on.packets) + " in " + std::to_string(on.sips) + " SIPs (" +
                             std::to_string(on.missing) + " SIPs without); off: " + std::to_string(after_off) + " in 4 SIPs";
    record(r, on.sips >= 4 && on.missing <= 1 && after_off == 0 ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  // --- motion (not in --safe) ---

  struct Keepalive {
    LinkProbe& probe;
    bool before;
    Keepalive(LinkProbe& p, bool on, ProbeClock::duration every) : probe(p), before(p.keepalive()) {
      probe.set_keepalive(on, std::chrono::duration_cast<milliseconds>(every));
    }
    ~Keepalive() { probe.set_keepalive(before); }
  };

  [[nodiscard]] double trans_accel() const { return config_ && config_->trans_accel > 0 ? static_cast<double>(config_->trans_accel) : 300.0; }
  [[nodiscard]] double trans_decel() const { return config_ && config_->trans_decel > 0 ? static_cast<double>(config_->trans_decel) : 300.0; }
  [[nodiscard]] double rot_accel() const { return config_ && config_->rot_accel > 0 ? static_cast<double>(config_->rot_accel) : 100.0; }
  [[nodiscard]] double trans_max() const { return config_ && config_->trans_vel_max > 0 ? static_cast<double>(config_->trans_vel_max) : 1000.0; }
  [[nodiscard]] double rot_max() const { return config_ && config_->rot_vel_max > 0 ? static_cast<double>(config_->rot_vel_max) : 150.0; }

  static bool near(double value, double target, double rel) { return std::abs(value - target) <= rel * std::abs(target); }
  static bool at_rest(const wp::StandardSip& s) { return s.left_vel == 0 && s.right_vel == 0; }

  // Wheels to rest, then 0x32 (a few SIPs later at most); false when the robot kept moving.
  bool settle(double from_speed_mm_s) {
    const auto timeout = scaled(std::abs(from_speed_mm_s) / trans_decel() * 1000.0 + 2000.0);
    return wait_sip(mark(), [](const wp::StandardSip& s) { return at_rest(s) && !s.moving; }, timeout).has_value();
  }
  void stop_robot() {
    probe_.send_int(cmd::kVel, 0);
    probe_.send_int(cmd::kRVel, 0);
    probe_.send_command(cmd::kStop);
    settle(trans_max());
  }

  void run_motion() {
    if (!skipped_all_.empty()) {
      skip_moving(0, "not run: " + skipped_all_);
      return;
    }
    Keepalive keepalive(probe_, true, scaled(400));
    auto r = start("enable", "ENABLE 1 enables the motors", CheckKind::kArcos,
                   "the SIP flags' bit 0 set within 5 SIPs of ENABLE 1");
    probe_.send_int(cmd::kEnable, 1);
    const bool on = wait_sip(mark(), [](const wp::StandardSip& s) { return (s.flags & 1) != 0; },
                             scaled(cycle_ms() * 5) + milliseconds(300)).has_value();
    record(r, on ? CheckStatus::kPass : CheckStatus::kFail, on ? "motors enabled" : "bit 0 stayed clear");
    if (!on) {
      skip_moving(1, "the motors did not enable");
      return;
    }
    check_vel();
    check_rvel();
    check_vel2();
    check_move();
    check_head();
    check_watchdog();
    stop_robot();
    probe_.send_int(cmd::kEnable, 0);
  }

  // Distance along the path (mm) and turn (deg) between two SIPs of a list.
  static double path_mm(const std::vector<SipAt>& s, std::size_t a, std::size_t b) {
    double d = 0.0;
    for (std::size_t i = a + 1; i <= b; ++i) {
      const double dx = static_cast<double>(pos_delta(s[i].sip.x_pos, s[i - 1].sip.x_pos));
      const double dy = static_cast<double>(pos_delta(s[i].sip.y_pos, s[i - 1].sip.y_pos));
      d += std::hypot(dx, dy);
    }
    return d;
  }
  static double turn_deg(const std::vector<SipAt>& s, std::size_t a, std::size_t b) {
    double t = 0.0;
    for (std::size_t i = a + 1; i <= b; ++i) t += angle_delta_deg(s[i].sip.th_pos, s[i - 1].sip.th_pos);
    return t;
  }

  // Over a window of about 1 s of SIPs from now: odometry speed (mm/s) and turn rate (deg/s) from the SIPs'
  // positions and their arrival times.
  struct Window {
    double speed = 0.0, turn_rate = 0.0;
    bool all_moving = true;
    std::size_t sips = 0;
  };
  Window measure_window() {
    const std::size_t from = mark();
    wait_status(from, 1, scaled(cycle_ms() * 3) + milliseconds(300));
    probe_.pause(scaled(1000));
    const auto s = sips(from);
    Window w;
    w.sips = s.size();
    if (s.size() < 3) return w;
    const double dt = robot_seconds(s.front().at, s.back().at);
    w.speed = path_mm(s, 0, s.size() - 1) / dt;
    w.turn_rate = turn_deg(s, 0, s.size() - 1) / dt;
    for (const auto& x : s) w.all_moving = w.all_moving && x.sip.moving;
    return w;
  }

  void check_vel() {
    const double v = std::min(200.0, trans_max());
    auto r = start("vel", "VEL against odometry", CheckKind::kArcos,
                   "VEL " + fmt("%.0f", v) + ": both wheels at " + fmt("%.0f", v) + " mm/s, odometry advancing at that " +
                       "speed, SIPs typed moving (0x33); VEL 0: back to rest and 0x32",
                   "wheels within 10 % within the ramp time + 1.5 s; odometry speed within 15 % over 1 s, up to " +
                       std::to_string(o_.repeats) + " windows");
    probe_.send_int(cmd::kVel, static_cast<std::int32_t>(v));
    const auto reached = wait_sip(mark(), [&](const wp::StandardSip& s) { return near(static_cast<double>(s.left_vel), v, 0.1) && near(static_cast<double>(s.right_vel), v, 0.1); },
                                  scaled(v / trans_accel() * 1000.0 + 1500.0));
    std::string seen;
    bool ok = reached.has_value();
    if (!ok) {
      const auto last = latest_sip();
      seen = "wheels reached only " + (last ? std::to_string(last->sip.left_vel) + "/" + std::to_string(last->sip.right_vel) : "?") + " mm/s";
    } else {
      Window w;
      ok = false;
      for (int attempt = 1; attempt <= o_.repeats && !ok; ++attempt) {
        r.tries = attempt;
        w = measure_window();
        ok = near(w.speed, v, 0.15) && w.all_moving;
      }
      seen = "wheels at speed; odometry " + fmt("%.0f", w.speed) + " mm/s over " + std::to_string(w.sips) + " SIPs" +
             (w.all_moving ? "" : ", a SIP typed at rest while moving");
    }
    probe_.send_int(cmd::kVel, 0);
    const bool rest = settle(v);
    seen += rest ? "; at rest after VEL 0" : "; still moving after VEL 0";
    record(r, ok && rest ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_rvel() {
    const double w0 = std::min(30.0, rot_max());
    auto r = start("rvel", "RVEL against odometry", CheckKind::kArcos,
                   "RVEL " + fmt("%.0f", w0) + ": heading turning counter-clockwise at " + fmt("%.0f", w0) +
                       " deg/s, the left wheel backwards and the right forwards; RVEL 0: back to rest",
                   "turn rate within 15 % over 1 s after the ramp, up to " + std::to_string(o_.repeats) + " windows");
    probe_.send_int(cmd::kRVel, static_cast<std::int32_t>(w0));
    probe_.pause(scaled(w0 / rot_accel() * 1000.0 + 300.0));
    Window w;
    bool ok = false;
    for (int attempt = 1; attempt <= o_.repeats && !ok; ++attempt) {
      r.tries = attempt;
      w = measure_window();
      ok = near(w.turn_rate, w0, 0.15);
    }
    const auto last = latest_sip();
    const bool wheels = last && last->sip.left_vel < 0 && last->sip.right_vel > 0;
    std::string seen = "heading " + fmt("%.1f", w.turn_rate) + " deg/s; wheels " +
                       (last ? std::to_string(last->sip.left_vel) + "/" + std::to_string(last->sip.right_vel) : "?") + " mm/s";
    probe_.send_int(cmd::kRVel, 0);
    const bool rest = settle(200);
    seen += rest ? "; at rest after RVEL 0" : "; still moving after RVEL 0";
    record(r, ok && wheels && rest ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_vel2() {
    auto r = start("vel2", "VEL2 wheel velocities", CheckKind::kArcos,
                   "VEL2 5,5 (ARIA's encoding, 20 mm/s units of a P3-DX): both wheels at 100 mm/s; VEL2 -5,5 (0x1B "
                   "form): left -100, right +100 and the heading turning counter-clockwise; VEL2 0,0: at rest",
                   "wheels within 10 % within the ramp time + 1.5 s");
    std::array<std::uint8_t, 16> buf{};
    auto vel2 = [&](int left, int right) {
      const std::size_t n = wp::encode_vel2({static_cast<std::int8_t>(left), static_cast<std::int8_t>(right)}, wp::Vel2Encoding::kAria, buf);
      probe_.send(std::span(buf.data(), n));
    };
    const double u = kVel2UnitMmS;
    auto reach = [&](double left, double right) {
      return wait_sip(mark(), [&](const wp::StandardSip& s) { return near(static_cast<double>(s.left_vel), left, 0.1) && near(static_cast<double>(s.right_vel), right, 0.1); },
                      scaled(2 * 5 * u / trans_accel() * 1000.0 + 1500.0));
    };
    vel2(5, 5);
    const bool straight = reach(5 * u, 5 * u).has_value();
    vel2(-5, 5);
    const auto spin_at = reach(-5 * u, 5 * u);
    double rate = 0.0;
    if (spin_at) rate = measure_window().turn_rate;
    const auto last = latest_sip();
    vel2(0, 0);
    const bool rest = settle(100);
    const bool ok = straight && spin_at && rate > 0.0 && rest;
    std::string seen = std::string("5,5: ") + (straight ? "both at 100 mm/s" : "not reached") + "; -5,5: " +
                       (spin_at ? "wheels " + std::to_string(last->sip.left_vel) + "/" + std::to_string(last->sip.right_vel) +
                                      " mm/s, heading " + fmt("%.1f", rate) + " deg/s"
                                : "not reached") +
                       (rest ? "; at rest after 0,0" : "; still moving after 0,0");
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_move() {
    const double d = 300.0;
    auto r = start("move", "MOVE against odometry", CheckKind::kArcos,
                   "MOVE 300: the robot drives 300 mm forward along its heading and stops by itself (0x32)",
                   "within 15 mm, stopped within the profile time + 3 s");
    const auto before = latest_sip();
    const std::size_t from = mark();
    probe_.send_int(cmd::kMove, static_cast<std::int32_t>(d));
    // Moving first (0x33), then at rest.
    const auto moving = wait_sip(from, [](const wp::StandardSip& s) { return s.moving || !at_rest(s); }, scaled(cycle_ms() * 5) + milliseconds(500));
    const double profile_s = 2.0 * std::sqrt(d / std::min(trans_accel(), trans_decel())) + d / std::min(trans_max(), 400.0);
    const auto done = moving ? wait_sip(mark(), [](const wp::StandardSip& s) { return !s.moving && at_rest(s); }, scaled(profile_s * 1000.0 + 3000.0))
                             : std::nullopt;
    std::string seen;
    bool ok = false;
    if (!before || !moving) {
      seen = "the robot did not start moving";
    } else if (!done) {
      seen = "the robot did not stop by itself";
    } else {
      const double heading = th_deg(before->sip) * std::numbers::pi / 180.0;
      const double dx = static_cast<double>(pos_delta(done->sip.x_pos, before->sip.x_pos));
      const double dy = static_cast<double>(pos_delta(done->sip.y_pos, before->sip.y_pos));
      const double along = dx * std::cos(heading) + dy * std::sin(heading);
      seen = "drove " + fmt("%.1f", along) + " mm along the heading (" + fmt("%.1f", std::hypot(dx, dy)) + " mm in all) in " +
             fmt("%.2f", robot_seconds(before->at, done->at)) + " s";
      ok = std::abs(along - d) <= 15.0;
    }
    if (!done) stop_robot();
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  // HEAD / DHEAD to a goal: the heading reached there (deg) and whether it stopped.
  std::optional<double> turn_to(std::uint8_t command, double arg, double turn_deg_estimate) {
    const std::size_t from = mark();
    probe_.send_int(command, static_cast<std::int32_t>(std::lround(arg)));
    const auto moving = wait_sip(from, [](const wp::StandardSip& s) { return s.moving || !at_rest(s); }, scaled(cycle_ms() * 5) + milliseconds(500));
    if (!moving) return std::nullopt;
    const double profile_s = 2.0 * std::sqrt(std::abs(turn_deg_estimate) / rot_accel()) + std::abs(turn_deg_estimate) / rot_max();
    const auto done = wait_sip(mark(), [](const wp::StandardSip& s) { return !s.moving && at_rest(s); }, scaled(profile_s * 1000.0 + 3000.0));
    if (!done) return std::nullopt;
    return th_deg(done->sip);
  }

  void check_head() {
    auto r = start("head", "HEAD and DHEAD against odometry", CheckKind::kArcos,
                   "HEAD h0+90: odometric heading h0+90; then DHEAD -45: h0+45; each stopping by itself", "within 3 deg");
    const auto before = latest_sip();
    if (!before) {
      record(r, CheckStatus::kFail, "no SIP");
      return;
    }
    const double h0 = th_deg(before->sip);
    const double goal1 = wrap_deg(h0 + 90.0);
    const auto h1 = turn_to(cmd::kHead, goal1, 90.0);
    const double goal2 = wrap_deg(goal1 - 45.0);
    std::optional<double> h2;
    if (h1) h2 = turn_to(cmd::kDHead, -45.0, 45.0);
    std::string seen = "from " + fmt("%.1f", h0) + " deg: HEAD " + fmt("%.0f", goal1) + " -> " +
                       (h1 ? fmt("%.1f", *h1) : std::string("no stop")) + ", DHEAD -45 -> " +
                       (h2 ? fmt("%.1f", *h2) + " (goal " + fmt("%.1f", goal2) + ")" : std::string("not done"));
    const double miss1 = h1 ? std::abs(wrap_deg(h1.value_or(0.0) - goal1)) : 180.0;
    const double miss2 = h2 ? std::abs(wrap_deg(h2.value_or(0.0) - goal2)) : 180.0;
    const bool ok = miss1 <= 3.0 && miss2 <= 3.0;
    if (!h1 || !h2) stop_robot();
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_watchdog() {
    const double watchdog_ms = config_ && config_->watchdog > 0 ? static_cast<double>(config_->watchdog) : 2000.0;
    const double v = std::min(150.0, trans_max());
    const double decel_ms = v / trans_decel() * 1000.0;
    auto r = start("watchdog", "Watchdog", CheckKind::kArcos,
                   "VEL " + fmt("%.0f", v) + ", then silence: the robot keeps moving for the watchdog time (" +
                       fmt("%.0f", watchdog_ms) + " ms, CONFIG) and then decelerates to rest; the next command resumes the setpoint",
                   "stopped between " + fmt("%.0f", watchdog_ms - 300) + " and " + fmt("%.0f", watchdog_ms + decel_ms + 700) +
                       " ms after the last command");
    std::string seen;
    bool ok = false;
    // A stop outside the window may be a loaded machine's delay: measured again (the robot is held at rest, and the
    // next VEL releases it). A robot that never stops is not measured again.
    for (int attempt = 1; attempt <= o_.repeats && !ok; ++attempt) {
      r.tries = attempt;
      probe_.send_int(cmd::kVel, static_cast<std::int32_t>(v));
      const bool reached = wait_sip(mark(), [&](const wp::StandardSip& s) { return near(static_cast<double>(s.left_vel), v, 0.1); },
                                    scaled(v / trans_accel() * 1000.0 + 1500.0)).has_value();
      if (!reached) {
        stop_robot();
        record(r, CheckStatus::kFail, "VEL " + fmt("%.0f", v) + " not reached");
        return;
      }
      Keepalive quiet(probe_, false, scaled(400));
      probe_.send_int(cmd::kVel, static_cast<std::int32_t>(v));  // the last command: the watchdog counts from here
      const auto last_command = probe_.last_sent();
      const std::size_t from = mark();
      const auto stopped = wait_sip(from, [](const wp::StandardSip& s) { return at_rest(s); },
                                    scaled(watchdog_ms + decel_ms + 3000.0));
      if (!stopped) {
        seen += (seen.empty() ? "" : "; ") + std::string("still moving ") + ms(robot_seconds(last_command, ProbeClock::now())) +
                " after the last command: no watchdog";
        break;
      }
      const double after_ms = robot_seconds(last_command, stopped->at) * 1000.0;
      seen += (seen.empty() ? "" : "; ") + std::string("at rest ") + fmt("%.0f", after_ms) + " ms after the last command";
      ok = after_ms >= watchdog_ms - 300.0 && after_ms <= watchdog_ms + decel_ms + 700.0;
    }
    if (ok) {
      // ARCOS holds the setpoints: the next packet (a PULSE) lets the robot accelerate back to them.
      probe_.send_command(cmd::kPulse);
      const bool resumed = wait_sip(mark(), [&](const wp::StandardSip& s) { return near(static_cast<double>(s.left_vel), v, 0.1); },
                                    scaled(v / trans_accel() * 1000.0 + 1500.0)).has_value();
      seen += resumed ? "; resumed VEL " + fmt("%.0f", v) + " after a PULSE" : "; did not resume the setpoint after a PULSE";
      stop_robot();
      record(r, resumed ? CheckStatus::kPass : CheckStatus::kDeviates, seen + (resumed ? "" : " (MobileSim-like: a real ARCOS resumes)"));
      return;
    }
    stop_robot();
    record(r, CheckStatus::kFail, seen);
  }

  // --- link robustness (both suites) ---

  // A command with a visible, harmless answer: ENCODER 1 (one ENCODERpac) on the Pioneer, CONFIG on the IR board.
  [[nodiscard]] std::uint8_t probe_command() const { return ir_ ? cmd::kConfig : cmd::kEncoder; }
  [[nodiscard]] std::uint8_t probe_reply() const { return ir_ ? kIrConfigPac : kEncoderPac; }
  [[nodiscard]] std::string probe_name() const { return ir_ ? "CONFIG (answered by IRCONFIG 0x72)" : "ENCODER 1 (answered by one ENCODERpac 0x90)"; }
  [[nodiscard]] ProbeClock::duration prompt() const { return scaled(cycle_ms() * 5) + milliseconds(200); }

  // Sends the probe command until answered (every 300 ms, at most 3 s); the time from `since` to the answer.
  std::optional<double> recover(ProbeClock::time_point since) {
    const auto deadline = ProbeClock::now() + scaled(3000);
    while (ProbeClock::now() < deadline) {
      const std::size_t from = mark();
      probe_.send_int(probe_command(), 1);
      if (auto at = wait_id(from, probe_reply(), scaled(300))) return robot_seconds(since, frames()[*at].at);
    }
    return std::nullopt;
  }

  void check_resync_garbage() {
    if (skipping("resync_garbage", "Resynchronisation after garbage", link_kind())) return;
    auto r = start("resync_garbage", "Resynchronisation after garbage", link_kind(),
                   "after 45 bytes of garbage (ARIA's WMS2\\r, noise, stray FA bytes, a short FA FB 02) a good " +
                       probe_name() + " is acted on",
                   "answer within 5 SIP cycles + 200 ms");
    std::vector<std::uint8_t> junk{'W', 'M', 'S', '2', '\r'};
    std::uint32_t x = 2008;
    for (int i = 0; i < 32; ++i) {
      x = x * 1103515245u + 12345u;
      auto b = static_cast<std::uint8_t>(x >> 16);
      if (b == 0xFA) b = 0x55;
      junk.push_back(b);
    }
    for (const int b : {0xFA, 0x00, 0xFA, 0xFA, 0xFB, 0x02, 0x11, 0x22}) junk.push_back(static_cast<std::uint8_t>(b));
    probe_.send(junk);
    // As long as the bytes take on a 9600-baud line (1 ms each): a pty or TCP delivers them at once, and a small
    // receive buffer overrunning (the IR image's is 32 bytes) is not what this check is about.
    probe_.pause(milliseconds(static_cast<int>(junk.size())));
    const std::size_t from = mark();
    const auto sent = ProbeClock::now();
    probe_.send_int(probe_command(), 1);
    const auto at = wait_id(from, probe_reply(), prompt());
    if (at) {
      record(r, CheckStatus::kPass, "answered after " + ms(robot_seconds(sent, frames()[*at].at)));
      return;
    }
    const auto late = recover(sent);
    record(r, CheckStatus::kFail, "not acted on; " + (late ? "a repeated command was answered " + ms(*late) + " later" : std::string("no answer for 3 s")));
  }

  void check_bad_checksum() {
    if (skipping("bad_checksum", "Bad checksum dropped", link_kind())) return;
    auto r = start("bad_checksum", "Bad checksum dropped", link_kind(),
                   probe_name() + " with a wrong checksum is not acted on; the same command right after it, correct, is",
                   "watched 5 SIP cycles + 200 ms each");
    std::array<std::uint8_t, 16> buf{};
    const std::size_t n = wp::encode_int_command(probe_command(), 1, buf);
    buf[n - 1] ^= 0x5A;
    std::size_t from = mark();
    probe_.send(std::span(buf.data(), n));
    const bool acted_on_bad = wait_id(from, probe_reply(), prompt()).has_value();
    from = mark();
    const auto sent = ProbeClock::now();
    probe_.send_int(probe_command(), 1);
    const auto good = wait_id(from, probe_reply(), prompt());
    std::string seen = std::string(acted_on_bad ? "the corrupt frame was acted on" : "the corrupt frame was ignored") +
                       (good ? "; the good one answered after " + ms(robot_seconds(sent, frames()[*good].at)) : "; the good one was not answered");
    if (!good) {
      const auto late = recover(sent);
      seen += late ? " (a repeat was, " + ms(*late) + " later)" : " (nor a repeat for 3 s)";
    }
    record(r, !acted_on_bad && good ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_interbyte_timeout() {
    if (skipping("interbyte_timeout", "Inter-byte timeout", link_kind())) return;
    const double pause_ms = 500.0;
    auto r = start("interbyte_timeout", "Inter-byte timeout", link_kind(),
                   "after a frame cut short (FA FB 40 and 2 of its 64 bytes) and a pause of " + fmt("%.0f", pause_ms) +
                       " ms, a good " + probe_name() + " is acted on promptly: the receiver gave the cut frame up "
                       "(ARIA's gives up after ~100 ms between bytes)",
                   "answer within 5 SIP cycles + 200 ms of the good command");
    Keepalive quiet(probe_, false, scaled(400));  // a PULSE would fill the cut frame and hide the fault
    const std::array<std::uint8_t, 5> cut{0xFA, 0xFB, 0x40, probe_command(), 0x3B};
    probe_.send(cut);
    probe_.pause(scaled(pause_ms));
    const std::size_t from = mark();
    const auto sent = ProbeClock::now();
    probe_.send_int(probe_command(), 1);
    const auto at = wait_id(from, probe_reply(), prompt());
    if (at) {
      record(r, CheckStatus::kPass, "answered after " + ms(robot_seconds(sent, frames()[*at].at)));
      return;
    }
    // The receiver is still collecting the cut frame: complete it with a frame's worth of zeros, then carry on.
    const std::array<std::uint8_t, wp::kMaxFrameBytes> zeros{};
    probe_.send(zeros);
    const auto late = recover(sent);
    record(r, CheckStatus::kFail,
           "not answered within " + ms(std::chrono::duration<double>(prompt()).count() * o_.time_scale) +
               ": the receiver kept waiting for the rest of the cut frame" +
               (late ? " (answered after a frame of zero bytes completed it, " + ms(*late) + " after the command)" : ""));
  }

  // Which of the streams the first session turned on (so a new session can be seen to reset them).
  struct FirstSessionStreams {
    bool encoder = false, io = false, simstat = false;
  };

  // CLOSE: the stream stops and the target is back in its wait state (SYNC0 echoed). Then a new session must not
  // inherit anything of the old one (docs/arcos.md §2.1 item 6).
  void check_close_and_reconnect() {
    const CheckKind k = link_kind();
    if (skipping("close", "CLOSE", k)) {
      for (const char* id : ir_ ? std::vector<const char*>{"reconnect_settings"}
                                : std::vector<const char*>{"reconnect_encoder_stream", "reconnect_io_stream", "reconnect_simstat_stream", "reconnect_parameters"})
        skip(id, id, k, "not run: " + skipped_all_);
      return;
    }
    const FirstSessionStreams streams = leave_first_session_state();
    std::string sync_seen;
    const bool synced = check_close(k, sync_seen);
    std::string open_seen;
    double first = 0.0;
    const bool reopened = synced && open_session(open_seen, first);
    const std::string no_session = reopened ? "" : "no new session: " + (synced ? open_seen : sync_seen);
    if (ir_) {
      check_ir_reset(no_session);
      return;
    }
    const std::size_t from = mark();
    if (reopened) wait_status(from, 10, scaled(cycle_ms() * 14) + milliseconds(500));
    check_streams_reset(from, streams, no_session);
    check_parameters_reset(from, no_session);
  }

  // What the first session leaves behind: the IR board's settings changed, or the Pioneer's streams on, sonar off
  // and the working speeds halved.
  FirstSessionStreams leave_first_session_state() {
    FirstSessionStreams on;
    if (ir_) {
      ir_change_settings();
      return on;
    }
    probe_.send_int(cmd::kEncoder, 2);
    probe_.send_int(cmd::kIoRequest, 2);
    if (simulator_) probe_.send_int(cmd::kSimStat, 2);
    probe_.send_int(cmd::kSonar, 0);
    probe_.send_int(cmd::kSetV, static_cast<std::int32_t>(trans_max() / 2));
    probe_.send_int(cmd::kSetRv, static_cast<std::int32_t>(rot_max() / 2));
    const std::size_t from = mark();
    wait_status(from, 4, scaled(cycle_ms() * 8) + milliseconds(500));
    on.encoder = count_id(from, kEncoderPac) > 0;
    on.io = count_id(from, kIoPac) > 0;
    on.simstat = count_id(from, kSimStatPac) > 0;
    return on;
  }

  // CLOSE 1, then silence and a new handshake; true when the handshake was answered (else sync_seen says why).
  bool check_close(CheckKind k, std::string& sync_seen) {
    auto r = start("close", "CLOSE", k,
                   "CLOSE 1: no more status packets after the one in flight, and the target back in its wait state "
                   "(a new SYNC0/1/2 handshake answered)",
                   "silence watched for 500 ms after a 150 ms grace");
    probe_.send_int(cmd::kClose, 1);
    probe_.pause(scaled(100) + milliseconds(50));
    const std::size_t from = mark();
    probe_.pause(scaled(500));
    const std::size_t after = count_status(from);
    int attempts = 0;
    const bool synced = sync(sync_seen, attempts);
    std::string seen = std::to_string(after) + " status packets after CLOSE; " +
                       (synced ? "handshake answered again" : "no new handshake: " + sync_seen);
    record(r, after == 0 && synced ? CheckStatus::kPass : CheckStatus::kFail, seen);
    return synced;
  }

  // The new session's first 10 SIPs (from `from`) carry none of the streams the old session had on.
  void check_streams_reset(std::size_t from, const FirstSessionStreams& was_on, const std::string& no_session) {
    const std::size_t sips_seen = count_status(from);
    auto stream_reset = [&](const std::string& id, const std::string& title, CheckKind kind, std::uint8_t pac,
                            const std::string& what, bool on) {
      auto rr = start(id, title, kind, "after CLOSE and a new OPEN no " + what + " unless asked again (the old session's "
                                       "stream was on)", "watched for 10 SIPs");
      if (!no_session.empty()) return record(rr, CheckStatus::kSkip, no_session);
      if (!on) return record(rr, CheckStatus::kSkip, "the stream could not be turned on in the first session");
      const std::size_t n = count_id(from, pac);
      record(rr, n == 0 ? CheckStatus::kPass : CheckStatus::kFail,
             std::to_string(n) + " " + what + " in " + std::to_string(sips_seen) + " SIPs of the new session");
    };
    stream_reset("reconnect_encoder_stream", "ENCODER stream reset by a new session", CheckKind::kArcos, kEncoderPac, "ENCODERpac", was_on.encoder);
    stream_reset("reconnect_io_stream", "IOREQUEST stream reset by a new session", CheckKind::kArcos, kIoPac, "IOpac", was_on.io);
    if (simulator_) {
      stream_reset("reconnect_simstat_stream", "SIMSTAT stream reset by a new session", CheckKind::kSimulator, kSimStatPac, "SIMSTAT", was_on.simstat);
    } else {
      skip("reconnect_simstat_stream", "SIMSTAT stream reset by a new session", CheckKind::kSimulator, "not a simulator (no SIMSTAT)");
    }
  }

  // The new session's CONFIG shows the first session's working speeds; its SIPs show sonar on, motors disabled.
  void check_parameters_reset(std::size_t from, const std::string& no_session) {
    auto rp = start("reconnect_parameters", "Parameters reset by a new session", CheckKind::kArcos,
                    "after SONAR 0, SETV and SETRV to half and CLOSE, the new session's CONFIG shows the first "
                    "session's working speeds again, the SIPs show sonar on and the motors disabled");
    if (!no_session.empty()) {
      record(rp, CheckStatus::kSkip, no_session);
      return;
    }
    const auto last = latest_sip(from);
    std::size_t tries = 0;
    const auto at = request_config(tries);
    std::string pseen;
    bool ok = true;
    if (at && first_config_) {
      wp::ConfigPacket c;
      wp::decode_config(frames()[*at].view(), c);
      pseen = "working speeds " + std::to_string(c.trans_vel_max) + " mm/s " + std::to_string(c.rot_vel_max) + " deg/s (first session " +
              std::to_string(first_config_->trans_vel_max) + ", " + std::to_string(first_config_->rot_vel_max) + ")";
      ok = c.trans_vel_max == first_config_->trans_vel_max && c.rot_vel_max == first_config_->rot_vel_max;
    } else {
      pseen = "no CONFIG to compare";
    }
    if (last) {
      pseen += std::string("; sonar ") + ((last->sip.flags & 0x1E) != 0 ? "on" : "off") + ", motors " + ((last->sip.flags & 1) != 0 ? "enabled" : "disabled");
      ok = ok && (last->sip.flags & 0x1E) != 0 && (last->sip.flags & 1) == 0;
    } else {
      ok = false;
    }
    record(rp, ok ? CheckStatus::kPass : CheckStatus::kFail, pseen);
  }

  // --- the IR board suite (docs/protocol.md §5) ---

  void run_ir() {
    std::string seen;
    double first = 0.0;
    auto r = start("ir_open", "OPEN starts the IRSTATUS stream", CheckKind::kIrBoard,
                   "OPEN 1 answered by IRSTATUS packets (0x70) that decode", "first within 3 periods + 1 s");
    const std::size_t from = mark();
    if (!open_session(seen, first)) {
      record(r, CheckStatus::kFail, seen);
      skip_rest("OPEN started no IRSTATUS stream");
    } else {
      wait_status(from, 3, scaled(1000));
      std::size_t bad = 0, n = 0;
      for (std::size_t i = from; i < frames().size(); ++i) {
        if (frames()[i].id() != kIrStatusPac) continue;
        wp::IrStatus s;
        ++n;
        bad += wp::decode_ir_status(frames()[i].view(), s) == wp::DecodeStatus::kOk ? 0 : 1;
      }
      record(r, bad == 0 ? CheckStatus::kPass : CheckStatus::kFail, seen + "; " + std::to_string(n) + " packets, " + std::to_string(bad) + " not decodable");
    }
    check_ir_config();
    check_ir_period();
    check_ir_fields();
    check_ir_settings();
    check_resync_garbage();
    check_bad_checksum();
    check_interbyte_timeout();
    check_close_and_reconnect();
    probe_.send_int(cmd::kClose, 1);
    probe_.pause(milliseconds(100));
  }

  std::optional<wp::IrConfig> ir_config(std::size_t* count = nullptr) {
    std::size_t tries = 0;
    const auto at = request_config(tries);
    if (!at) return std::nullopt;
    wp::IrConfig c;
    if (wp::decode_ir_config(frames()[*at].view(), c) != wp::DecodeStatus::kOk) return std::nullopt;
    if (count != nullptr) *count = frames()[*at].bytes[2];
    return c;
  }

  void check_ir_config() {
    if (skipping("ir_config", "IRCONFIG", CheckKind::kIrBoard)) return;
    auto r = start("ir_config", "IRCONFIG", CheckKind::kIrBoard,
                   "CONFIG answered by IRCONFIG (0x72) with byte count < 128, 4 sensors, a period > 0");
    std::size_t count = 0;
    const auto c = ir_config(&count);
    if (!c) {
      record(r, CheckStatus::kFail, "no decodable IRCONFIG within 1.5 s");
      return;
    }
    ir_defaults_ = c;
    const std::string seen = "threshold " + std::to_string(c->threshold) + ", debounce " + std::to_string(c->debounce_ms) +
                             " ms, period " + std::to_string(c->period_ms) + " ms, " + std::to_string(c->sensor_count) +
                             " sensors, version '" + text(c->firmware_version) + "', byte count " + std::to_string(count);
    record(r, count < 128 && c->sensor_count == 4 && c->period_ms > 0 ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_ir_period() {
    if (skipping("ir_status_period", "IRSTATUS period", CheckKind::kIrBoard)) return;
    const double expected = ir_defaults_ && ir_defaults_->period_ms > 0 ? static_cast<double>(ir_defaults_->period_ms) : 100.0;
    auto r = start("ir_status_period", "IRSTATUS period", CheckKind::kIrBoard,
                   "one IRSTATUS every " + fmt("%.0f", expected) + " ms (IRCONFIG's period)",
                   "median of 20 intervals within 10 %, up to " + std::to_string(o_.repeats) + " windows");
    period_check(r, expected, kIrStatusPac, kIrStatusPac);
  }

  void check_ir_fields() {
    if (skipping("ir_status_fields", "IRSTATUS fields", CheckKind::kIrBoard)) return;
    auto r = start("ir_status_fields", "IRSTATUS fields", CheckKind::kIrBoard,
                   "sequence numbers +1 per packet, board time advancing by the period, active mask within 4 bits, "
                   "'detected' only with all four active",
                   "board time step within 10 % of the period (median)");
    const std::size_t from = mark();
    wait_status(from, 11, scaled(2500));
    std::vector<wp::IrStatus> st;
    for (std::size_t i = from; i < frames().size(); ++i) {
      wp::IrStatus s;
      if (frames()[i].id() == kIrStatusPac && wp::decode_ir_status(frames()[i].view(), s) == wp::DecodeStatus::kOk) st.push_back(s);
    }
    std::size_t gaps = 0, bad_mask = 0;
    std::vector<double> steps;
    for (std::size_t i = 0; i < st.size(); ++i) {
      if ((st[i].active_mask & ~0xF) != 0 || (st[i].detected != 0 && st[i].active_mask != 0xF)) ++bad_mask;
      if (i == 0) continue;
      if (((st[i].sequence - st[i - 1].sequence) & 0xFF) != 1) ++gaps;
      steps.push_back(static_cast<double>(st[i].time_ms - st[i - 1].time_ms));
    }
    const double period = ir_defaults_ ? static_cast<double>(ir_defaults_->period_ms) : 100.0;
    const double step = median(steps);
    const std::string seen = std::to_string(st.size()) + " packets, " + std::to_string(gaps) + " sequence gaps, board time step " +
                             fmt("%.0f", step) + " ms, " + std::to_string(bad_mask) + " with an impossible mask";
    record(r, st.size() >= 5 && gaps == 0 && bad_mask == 0 && near(step, period, 0.1) ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void ir_change_settings() {
    if (!ir_defaults_) return;
    probe_.send_int(cmd::kIrThresh, static_cast<std::int32_t>(ir_defaults_->threshold + 10));
    probe_.send_int(cmd::kIrDebounce, static_cast<std::int32_t>(ir_defaults_->debounce_ms + 10));
    probe_.send_int(cmd::kIrPeriod, static_cast<std::int32_t>(ir_defaults_->period_ms * 2));
    probe_.pause(scaled(100));
  }

  void check_ir_settings() {
    if (skipping("ir_settings", "IRTHRESH, IRDEBOUNCE, IRPERIOD", CheckKind::kIrBoard)) return;
    auto r = start("ir_settings", "IRTHRESH, IRDEBOUNCE, IRPERIOD", CheckKind::kIrBoard,
                   "the new threshold, debounce and a doubled period in IRCONFIG, IRSTATUS at the new period; "
                   "IRPERIOD 0: no IRSTATUS",
                   "period median within 10 %; silence watched for 500 ms");
    if (!ir_defaults_) {
      record(r, CheckStatus::kSkip, "no IRCONFIG to start from");
      return;
    }
    ir_change_settings();
    const auto c = ir_config();
    std::string seen;
    bool ok = c && c->threshold == ir_defaults_->threshold + 10 && c->debounce_ms == ir_defaults_->debounce_ms + 10 &&
              c->period_ms == ir_defaults_->period_ms * 2;
    seen = c ? "IRCONFIG threshold " + std::to_string(c->threshold) + ", debounce " + std::to_string(c->debounce_ms) + ", period " + std::to_string(c->period_ms)
             : "no IRCONFIG";
    std::size_t from = mark();
    wait_status(from, 8, scaled(static_cast<double>(ir_defaults_->period_ms) * 20));
    std::vector<double> intervals;
    std::optional<ProbeClock::time_point> prev;
    for (std::size_t i = from; i < frames().size(); ++i) {
      if (frames()[i].id() != kIrStatusPac) continue;
      if (prev) intervals.push_back(robot_seconds(*prev, frames()[i].at) * 1000.0);
      prev = frames()[i].at;
    }
    const double med = median(intervals);
    seen += "; period measured " + fmt("%.0f", med) + " ms";
    ok = ok && near(med, static_cast<double>(ir_defaults_->period_ms * 2), 0.1);
    probe_.send_int(cmd::kIrPeriod, 0);
    probe_.pause(scaled(200));
    from = mark();
    probe_.pause(scaled(500));
    const std::size_t n = count_status(from);
    seen += "; IRPERIOD 0: " + std::to_string(n) + " IRSTATUS in 500 ms";
    ok = ok && n == 0;
    probe_.send_int(cmd::kIrPeriod, static_cast<std::int32_t>(ir_defaults_->period_ms));
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail, seen);
  }

  void check_ir_reset(const std::string& no_session) {
    auto r = start("reconnect_settings", "Settings reset by a new session", CheckKind::kIrBoard,
                   "after changed settings and CLOSE, the new session's IRCONFIG shows the defaults of the first");
    if (!no_session.empty() || !ir_defaults_) {
      record(r, CheckStatus::kSkip, no_session.empty() ? "no IRCONFIG from the first session" : no_session);
      return;
    }
    const auto c = ir_config();
    const bool ok = c && c->threshold == ir_defaults_->threshold && c->debounce_ms == ir_defaults_->debounce_ms &&
                    c->period_ms == ir_defaults_->period_ms;
    record(r, ok ? CheckStatus::kPass : CheckStatus::kFail,
           c ? "threshold " + std::to_string(c->threshold) + ", debounce " + std::to_string(c->debounce_ms) + ", period " + std::to_string(c->period_ms)
             : "no IRCONFIG in the new session");
  }

  struct Identity {
    std::string name, robot_class, subclass;
  };

  const ConformOptions& o_;
  ConformReport& report_;
  asio::io_context io_;
  LinkProbe probe_;
  ProbeClock::time_point started_{};
  std::optional<ReceivedFrame> sync2_;
  wp::DecodeStatus sync2_status_ = wp::DecodeStatus::kOk;
  Identity identity_;
  std::array<std::size_t, 3> identity_lengths_{};
  bool ir_ = false;
  bool simulator_ = false;
  std::optional<wp::ConfigPacket> config_, first_config_;
  std::optional<wp::IrConfig> ir_defaults_;
  std::string skipped_all_;
};

}  // namespace

ConformReport run_conformance(const ConformOptions& options) {
  ConformReport report;
  report.target = options.target;
  report.safe = options.safe;
  report.time_scale = options.time_scale;
  Runner runner(options, report);
  runner.run();
  return report;
}

std::string format_check(const CheckResult& c) {
  std::string out = std::string(check_status_name(c.status));
  out.resize(9, ' ');
  out += c.id + " - " + c.title + " [" + check_kind_name(c.kind) + "]\n";
  if (c.status != CheckStatus::kPass && c.status != CheckStatus::kSkip && !c.expected.empty()) out += "         expected: " + c.expected + "\n";
  out += "         seen: " + c.seen + "\n";
  if (c.status != CheckStatus::kPass && c.status != CheckStatus::kSkip && !c.tolerance.empty())
    out += "         tolerance: " + c.tolerance + (c.tries > 1 ? " (" + std::to_string(c.tries) + " tries)" : "") + "\n";
  return out;
}

std::string format_summary(const ConformReport& r) {
  return r.suite + " suite on " + r.target + ": " + std::to_string(r.count(CheckStatus::kPass)) + " passed, " +
         std::to_string(r.count(CheckStatus::kFail)) + " failed, " + std::to_string(r.count(CheckStatus::kDeviates)) +
         " deviate, " + std::to_string(r.count(CheckStatus::kSkip)) + " skipped in " + fmt("%.1f", r.seconds) + " s" +
         (r.safe ? " (--safe: nothing moved)" : "") + "\n";
}

Json report_json(const ConformReport& r) {
  Json j;
  j["target"] = r.target;
  j["suite"] = r.suite;
  j["identity"] = {{"name", r.name}, {"class", r.robot_class}, {"subclass", r.subclass}};
  j["safe"] = r.safe;
  j["time_scale"] = r.time_scale;
  Json checks = Json::array();
  for (const auto& c : r.checks) {
    Json one;
    one["id"] = c.id;
    one["title"] = c.title;
    one["status"] = check_status_name(c.status);
    one["kind"] = check_kind_name(c.kind);
    one["expected"] = c.expected;
    one["seen"] = c.seen;
    if (!c.tolerance.empty()) one["tolerance"] = c.tolerance;
    one["tries"] = c.tries;
    one["seconds"] = c.seconds;
    checks.push_back(std::move(one));
  }
  j["checks"] = std::move(checks);
  j["summary"] = {{"pass", r.count(CheckStatus::kPass)},
                  {"fail", r.count(CheckStatus::kFail)},
                  {"deviates", r.count(CheckStatus::kDeviates)},
                  {"skip", r.count(CheckStatus::kSkip)}};
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace wmaze::proto
