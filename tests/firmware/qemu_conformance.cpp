// QEMU conformance check: boots a cross image with UART0/UART1 on ptys this program owns, then speaks the protocol.
//
//   wmaze_qemu_conformance --qemu qemu-system-arm --machine lm3s6965evb --image arcos-lm3s6965.elf --device arcos
//
// UART0 carries the client protocol (ARCOS or IR board); on UART1 this program plays the simulator over the
// injection link (firmware/ports/inject): it integrates the wheel commands into encoder counts, and injects sonar
// ranges and IR levels. Exit status 0 when every check passed, 1 when one failed, 2 on bad arguments.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <functional>
#include <optional>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <string>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <termios.h>
#include <utility>
#include <unistd.h>
#include <vector>

#include "firmware/ports/inject/injection_link.hpp"
#include "wmaze/protocol/args.hpp"
#include "wmaze/protocol/frame_decoder.hpp"
#include "wmaze/protocol/wire.hpp"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
namespace inject = wmaze::firmware::inject;
namespace protocol = wmaze::protocol;

struct Frame {
  Clock::time_point at;
  double plant_left_mm = 0;  // distance the simulated left wheel had covered when the frame was seen
  std::uint32_t board_ms = 0;  // the board's clock (last WHEELS frame) when the frame was seen
  std::uint8_t id = 0;
  std::vector<std::uint8_t> payload;
};

double ms_since(Clock::time_point since, Clock::time_point now = Clock::now()) {
  return std::chrono::duration<double, std::milli>(now - since).count();
}

// One pty pair: the master stays here, QEMU opens the slave by path. The slave is also held open (raw mode),
// so reads on the master do not fail with EIO while QEMU is starting.
class Pty {
 public:
  bool open() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) return false;
    path_ = ::ptsname(master_);
    slave_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY);
    if (slave_ < 0) return false;
    termios raw{};
    if (::tcgetattr(slave_, &raw) != 0) return false;
    ::cfmakeraw(&raw);
    if (::tcsetattr(slave_, TCSANOW, &raw) != 0) return false;
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    return true;
  }
  ~Pty() {
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
  }
  const std::string& path() const { return path_; }
  int fd() const { return master_; }
  void write(std::span<const std::uint8_t> bytes) const {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
      if (n > 0) done += static_cast<std::size_t>(n);
      else ::usleep(1000);
    }
  }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
};

// Decodes one pty's frames with protocol::FrameDecoder.
class Endpoint {
 public:
  explicit Endpoint(const Pty& pty) : pty_(&pty) {}
  void pump() {
    std::array<std::uint8_t, 512> buf;
    for (;;) {
      const ssize_t n = ::read(pty_->fd(), buf.data(), buf.size());
      if (n <= 0) return;
      const auto now = Clock::now();
      decoder_.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), [&](const protocol::DecoderEvent& e) {
        if (e.kind != protocol::DecoderEvent::Kind::kFrame) return;
        frames_.push_back({now, 0.0, 0, e.frame().id(), {e.frame().payload().begin(), e.frame().payload().end()}});
      });
    }
  }
  std::vector<Frame> take() { return std::exchange(frames_, {}); }
  template <typename Fill>
  void send(std::uint8_t id, Fill&& fill) {
    std::array<std::uint8_t, protocol::kMaxSendFrameBytes> out;
    protocol::PacketWriter w(out, id);
    fill(w);
    pty_->write({out.data(), w.finish()});
  }
  void send(std::uint8_t id) { send(id, [](protocol::PacketWriter&) {}); }
  void send_int(std::uint8_t id, std::int32_t v) { send(id, [v](protocol::PacketWriter& w) { protocol::write_int_arg(w, v); }); }
  void raw(const char* text) { pty_->write({reinterpret_cast<const std::uint8_t*>(text), std::strlen(text)}); }
  const protocol::DecoderCounters& counters() const { return decoder_.counters(); }

 private:
  const Pty* pty_;
  protocol::FrameDecoder decoder_;
  std::vector<Frame> frames_;
};

// The simulated robot behind UART1: wheels -> encoder counts (128 ticks/mm), fixed sonar ranges, IR levels.
struct Plant {
  bool enabled = false;
  bool has_board_time = false;
  std::uint32_t board_ms = 0;  // the board's clock, from its WHEELS frames
  double left_mm_s = 0, right_mm_s = 0;
  double left_ticks = 0, right_ticks = 0;
  std::uint8_t ir_level = 0;
  std::uint32_t pings = 0;
  std::uint32_t wheel_frames = 0;
  std::uint32_t steps = 0;
  std::uint8_t ir_sent = 0;
  std::vector<std::uint8_t> echoes_due;  // pinged discs still to be answered

  // A fired disc's echo: the board collects it once this SONAR frame arrives.
  void answer_pings(Endpoint& link) {
    for (const std::uint8_t disc : std::exchange(echoes_due, {})) {
      link.send(inject::id::kSonar, [disc](protocol::PacketWriter& w) {
        w.u8(disc);
        w.u16(static_cast<std::uint16_t>(1000 + 100 * disc));
      });
    }
  }

  void on_frame(const Frame& f) {
    protocol::PayloadReader r(f.payload);
    if (f.id == inject::id::kWheels) {
      const bool on = r.u8() != 0;
      const double left = r.s16();
      const double right = r.s16();
      const std::uint32_t t = r.u32();
      // Processor in the loop: the wheels move in the board's time, so a QEMU short of host CPU stays consistent.
      if (has_board_time && enabled) {
        const double dt = static_cast<double>(t - board_ms) * 0.001;
        left_ticks += left_mm_s * dt * 128.0;
        right_ticks += right_mm_s * dt * 128.0;
      }
      has_board_time = true;
      board_ms = t;
      enabled = on;
      left_mm_s = left;
      right_mm_s = right;
      ++wheel_frames;
    } else if (f.id == inject::id::kPing) {
      ++pings;
      protocol::PayloadReader p(f.payload);
      const std::uint8_t disc = p.u8();
      if (p.ok() && disc < 16) echoes_due.push_back(disc);
    }
  }
  void step(Endpoint& link) {
    link.send(inject::id::kEncoders, [&](protocol::PacketWriter& w) {
      w.s32(static_cast<std::int32_t>(std::lround(left_ticks)));
      w.s32(static_cast<std::int32_t>(std::lround(right_ticks)));
    });
    // Ranges and IR levels change rarely: every 5th step once the board is up (what it receives before its UART
    // is on is lost), so the injection stays near what 9600 baud carries.
    if (wheel_frames > 0 && steps++ % 5 != 0 && ir_level == ir_sent) return;
    ir_sent = ir_level;
    link.send(inject::id::kSonar, [](protocol::PacketWriter& w) {
      w.u8(0);
      for (int disc = 0; disc < 16; ++disc) w.u16(static_cast<std::uint16_t>(1000 + 100 * disc));
    });
    link.send(inject::id::kIr, [&](protocol::PacketWriter& w) {
      for (int i = 0; i < 4; ++i) w.u8(ir_level);
    });
  }
};

class Session {
 public:
  Session(Endpoint& client, Endpoint& link) : client_(client), link_(link) {}

  // Runs the loop (reading both ptys, feeding the plant every 20 ms) until `done` or the timeout.
  std::optional<Frame> wait_for(double timeout_ms, const std::function<bool(const Frame&)>& done) {
    const auto start = Clock::now();
    while (ms_since(start) < timeout_ms) {
      service();
      while (!pending_.empty()) {
        Frame f = std::move(pending_.front());
        pending_.erase(pending_.begin());
        seen_.push_back(f);
        if (done(f)) return f;
      }
      ::usleep(2000);
    }
    return std::nullopt;
  }
  std::optional<Frame> wait_id(std::uint8_t id, double timeout_ms) {
    return wait_for(timeout_ms, [id](const Frame& f) { return f.id == id; });
  }
  // Runs until `done()` holds (board time runs slower than the host's when QEMU is short of CPU, so
  // waits are conditions with a generous timeout, not fixed sleeps). Returns whether it held.
  bool wait_until(double timeout_ms, const std::function<bool()>& done) {
    const auto start = Clock::now();
    while (ms_since(start) < timeout_ms) {
      service();
      for (Frame& f : pending_) seen_.push_back(std::move(f));
      pending_.clear();
      if (done()) return true;
      ::usleep(2000);
    }
    return false;
  }
  // Collects everything until `n` frames satisfying `counts` have arrived (or the timeout): counts, not host
  // durations, since QEMU's board time runs slower than the host's when the machine is busy.
  std::vector<Frame> collect_until(std::size_t n, double timeout_ms, const std::function<bool(const Frame&)>& counts) {
    seen_.clear();
    std::size_t got = 0;
    wait_for(timeout_ms, [&](const Frame& f) { return counts(f) && ++got >= n; });
    return seen_;
  }
  // Collects everything for a while.
  std::vector<Frame> collect(double ms) {
    seen_.clear();
    wait_for(ms, [](const Frame&) { return false; });
    return seen_;
  }
  void service() {
    client_.pump();
    link_.pump();
    for (Frame& f : client_.take()) {
      f.plant_left_mm = plant.left_ticks / 128.0;
      f.board_ms = plant.board_ms;
      pending_.push_back(std::move(f));
    }
    for (const Frame& f : link_.take()) plant.on_frame(f);
    plant.answer_pings(link_);
    if (ms_since(last_plant_) >= 20.0) {
      plant.step(link_);
      last_plant_ = Clock::now();
    }
  }

  Plant plant;

 private:
  Endpoint& client_;
  Endpoint& link_;
  std::vector<Frame> pending_;
  std::vector<Frame> seen_;
  Clock::time_point last_plant_ = Clock::now();
};

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "  ok  " : "  FAIL", what.c_str());
  if (!ok) ++failures;
}

std::string cstring_at(const std::vector<std::uint8_t>& d, std::size_t& at) {
  std::string s;
  while (at < d.size() && d[at] != 0) s.push_back(static_cast<char>(d[at++]));
  ++at;
  return s;
}

bool handshake(Session& s, Endpoint& client, const char* robot_class, const char* subclass, Clock::time_point& synced) {
  client.raw("WMS2\r");  // ARIA's radio-modem string
  for (std::uint8_t id = 0; id < 3; ++id) {
    const auto sent = Clock::now();
    client.send(id);
    const auto reply = s.wait_for(1000, [](const Frame&) { return true; });
    if (!reply || reply->id != id) {
      check(false, "SYNC" + std::to_string(id) + " answered");
      return false;
    }
    char line[96];
    std::snprintf(line, sizeof line, "SYNC%u echoed in %.1f ms", id, ms_since(sent, reply->at));
    if (id < 2) check(reply->payload.empty(), line);
    if (id == 2) {
      std::size_t at = 0;
      const std::string name = cstring_at(reply->payload, at);
      const std::string cls = cstring_at(reply->payload, at);
      const std::string sub = cstring_at(reply->payload, at);
      check(cls == robot_class && sub == subclass, "SYNC2 identity: name '" + name + "', class '" + cls + "', subclass '" + sub + "'");
      synced = reply->at;
    }
  }
  return true;
}

double mean_interval_ms(const std::vector<Frame>& frames) {
  if (frames.size() < 2) return 0.0;
  return ms_since(frames.front().at, frames.back().at) / static_cast<double>(frames.size() - 1);
}
// The same in the board's time (resolution: the 20 ms of the WHEELS frames).
double mean_board_interval_ms(const std::vector<Frame>& frames) {
  if (frames.size() < 2) return 0.0;
  return static_cast<double>(frames.back().board_ms - frames.front().board_ms) / static_cast<double>(frames.size() - 1);
}

void arcos_conformance(Session& s, Endpoint& client) {
  Clock::time_point synced;
  if (!handshake(s, client, "Pioneer", "p3dx-sh", synced)) return;
  const auto opened = Clock::now();
  client.send_int(1, 1);  // OPEN 1, as ARIA
  const auto first = s.wait_for(1000, [](const Frame& f) { return f.id == 0x32 || f.id == 0x33; });
  check(first.has_value(), "SIP stream starts after OPEN");
  if (!first) return;
  std::printf("  handshake-to-first-SIP: %.1f ms (SYNC2 reply to first SIP), OPEN-to-first-SIP: %.1f ms (host clock)\n",
              ms_since(synced, first->at), ms_since(opened, first->at));
  client.send_int(18, 1);  // CONFIG
  const auto config = s.wait_id(0x20, 1000);
  check(config.has_value() && config->payload.size() + 3 < 128, "CONFIG 0x20 arrives with byte count " +
        std::to_string(config ? config->payload.size() + 3 : 0) + " < 128");
  // The period is judged in the board's time (the host clock is shown too: QEMU shares a busy machine).
  std::vector<Frame> frames = s.collect_until(20, 10000, [](const Frame& f) { return f.id == 0x32 || f.id == 0x33; });
  std::vector<Frame> sips;
  for (const Frame& f : frames) {
    if (f.id == 0x32 || f.id == 0x33) sips.push_back(f);
  }
  char line[128];
  std::snprintf(line, sizeof line, "SIP every cycle: %zu SIPs collected, mean interval %.1f ms board time (%.1f ms host)",
                sips.size(), mean_board_interval_ms(sips), mean_interval_ms(sips));
  check(sips.size() >= 8 && std::fabs(mean_board_interval_ms(sips) - 100.0) < 10.0, line);
  std::size_t readings = 0;
  bool ranges_ok = true;
  for (const Frame& f : sips) {
    if (f.payload.size() < 19) continue;
    const std::size_t n = f.payload[18];
    readings += n;
    for (std::size_t i = 0; i < n && 19 + 3 * i + 2 < f.payload.size(); ++i) {
      const std::size_t disc = f.payload[19 + 3 * i];
      const unsigned range = f.payload[20 + 3 * i] | f.payload[21 + 3 * i] << 8;
      if (range != 1000 + 100 * disc) {
        if (ranges_ok) std::printf("  unexpected sonar reading: disc %zu range %u mm\n", disc, range);
        ranges_ok = false;
      }
    }
  }
  check(readings >= 2 * sips.size() && ranges_ok, "sonar: " + std::to_string(readings) + " new readings in " + std::to_string(sips.size()) + " SIPs, ranges as injected on UART1");
  check(s.plant.pings >= 2 * sips.size(), "sonar pings reported on UART1: " + std::to_string(s.plant.pings));

  client.send_int(4, 1);    // ENABLE
  client.send_int(11, 200);  // VEL 200 mm/s
  s.wait_until(5000, [&] { return std::lround(s.plant.left_mm_s) == 200 && std::lround(s.plant.right_mm_s) == 200; });
  s.collect(200);
  check(s.plant.enabled && std::lround(s.plant.left_mm_s) == 200 && std::lround(s.plant.right_mm_s) == 200,
        "VEL 200: wheel command on UART1 is " + std::to_string(std::lround(s.plant.left_mm_s)) + "/" +
            std::to_string(std::lround(s.plant.right_mm_s)) + " mm/s");
  // Odometry from the injected encoder counts: the SIP's x against the counts injected when it arrived, and the
  // wheel speeds averaged over a second of SIPs (the plant moves in board time, so they must match VEL).
  std::size_t moving = 0;
  double left_sum = 0, right_sum = 0;
  int x_last = 0;
  double worst_x_error = 0;
  for (const Frame& f : s.collect_until(10, 6000, [](const Frame& g) { return g.id == 0x33; })) {
    if (f.id != 0x33 || f.payload.size() < 10) continue;
    ++moving;
    x_last = f.payload[0] | f.payload[1] << 8;
    worst_x_error = std::max(worst_x_error, std::fabs(x_last - f.plant_left_mm));
    left_sum += static_cast<std::int16_t>(f.payload[6] | f.payload[7] << 8);
    right_sum += static_cast<std::int16_t>(f.payload[8] | f.payload[9] << 8);
  }
  check(moving >= 4, "SIP type 0x33 while moving: " + std::to_string(moving) + " of 10 collected");
  const double left_mean = moving > 0 ? left_sum / static_cast<double>(moving) : 0.0;
  const double right_mean = moving > 0 ? right_sum / static_cast<double>(moving) : 0.0;
  std::snprintf(line, sizeof line, "odometry from the injected encoders: x = %d mm (injected-count distance within %.0f mm)",
                x_last, worst_x_error);
  check(x_last > 100 && worst_x_error < 25.0, line);
  std::snprintf(line, sizeof line, "SIP wheel speeds %.0f/%.0f mm/s for VEL 200", left_mean, right_mean);
  check(std::fabs(left_mean - 200.0) < 12.0 && std::fabs(right_mean - 200.0) < 12.0, line);
  client.send(29);  // STOP
  s.wait_until(5000, [&] { return std::lround(s.plant.left_mm_s) == 0; });
  check(std::lround(s.plant.left_mm_s) == 0, "STOP brings the wheels to 0");
  client.send_int(2, 1);  // CLOSE
  s.collect(200);
  const auto after_close = s.collect(500);
  std::size_t late = 0;
  for (const Frame& f : after_close) late += (f.id == 0x32 || f.id == 0x33) ? 1 : 0;
  check(late == 0 && !s.plant.enabled, "CLOSE stops the SIP stream and disables the motors");
  client.send(0);
  const auto again = s.wait_id(0, 1000);
  check(again.has_value(), "back in the wait state: SYNC0 echoed again");
}

void ir_conformance(Session& s, Endpoint& client) {
  Clock::time_point synced;
  if (!handshake(s, client, "IRBoard", "4ir", synced)) return;
  const auto opened = Clock::now();
  client.send_int(1, 1);
  const auto first = s.wait_id(0x70, 1000);
  check(first.has_value(), "IRSTATUS stream starts after OPEN");
  if (!first) return;
  std::printf("  handshake-to-first-IRSTATUS: %.1f ms, OPEN-to-first-IRSTATUS: %.1f ms\n", ms_since(synced, first->at),
              ms_since(opened, first->at));
  client.send_int(18, 1);
  const auto config = s.wait_id(0x72, 1000);
  check(config.has_value() && config->payload.size() >= 7 && (config->payload[0] | config->payload[1] << 8) == 128 &&
            config->payload[6] == 4,
        "IRCONFIG: threshold 128, 4 sensors");
  auto frames = s.collect_until(20, 10000, [](const Frame& f) { return f.id == 0x70; });
  std::vector<Frame> status;
  for (const Frame& f : frames) {
    if (f.id == 0x70) status.push_back(f);
  }
  char line[128];
  std::snprintf(line, sizeof line, "IRSTATUS every period: %zu collected, mean interval %.1f ms host clock", status.size(), mean_interval_ms(status));
  check(status.size() >= 8, line);
  // The board's own clock in IRSTATUS: exactly one period between consecutive reports.
  bool board_period = status.size() >= 2;
  for (std::size_t i = 1; i < status.size(); ++i) {
    protocol::PayloadReader a(status[i - 1].payload), b(status[i].payload);
    a.take(11);
    b.take(11);
    if (b.u32() - a.u32() != 100u) board_period = false;
  }
  check(board_period, "IRSTATUS board time advances by exactly 100 ms per report");
  s.plant.ir_level = 200;  // the robot drives onto the platform
  const auto platform = s.wait_id(0x71, 1000);
  check(platform.has_value(), "IRPLATFORM when all four IR levels rise (injected on UART1)");
  const auto detected = s.wait_for(2000, [](const Frame& f) { return f.id == 0x70 && f.payload.size() >= 3 && f.payload[2] == 1; });
  check(detected.has_value() && detected->payload[1] == 0x0F, "IRSTATUS: mask 0x0F, detected 1");
  client.send_int(100, 250);  // IRTHRESH above the level
  const auto gone = s.wait_for(2000, [](const Frame& f) { return f.id == 0x70 && f.payload.size() >= 3 && f.payload[2] == 0; });
  check(gone.has_value(), "IRTHRESH 250: detection falls");
  client.send_int(2, 1);
  s.collect(200);
  std::size_t late = 0;
  for (const Frame& f : s.collect(400)) late += f.id == 0x70 ? 1 : 0;
  check(late == 0, "CLOSE stops the IRSTATUS stream");
}

// Symbols from `nm` (address of _ebss, _estack, value of _stack_bytes).
std::optional<std::uint32_t> symbol(const std::string& nm, const std::string& image, const char* name) {
  const std::string cmd = "'" + nm + "' '" + image + "'";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  std::optional<std::uint32_t> value;
  char line[512];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    char sym[256] = {};
    unsigned long addr = 0;
    char type = 0;
    if (std::sscanf(line, "%lx %c %255s", &addr, &type, sym) == 3 && std::strcmp(sym, name) == 0) {
      value = static_cast<std::uint32_t>(addr);
    }
  }
  ::pclose(pipe);
  return value;
}

// Reads guest memory through the QEMU monitor: `xp /Nxw addr`.
std::vector<std::uint32_t> read_guest(const std::string& monitor_path, std::uint32_t addr, std::size_t words) {
  std::vector<std::uint32_t> out;
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::snprintf(sa.sun_path, sizeof sa.sun_path, "%s", monitor_path.c_str());
  if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    if (fd >= 0) ::close(fd);
    return out;
  }
  char cmd[64];
  std::snprintf(cmd, sizeof cmd, "xp /%zuxw 0x%x\n", words, addr);
  std::string text;
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  bool sent = false;
  char buf[4096];
  while (Clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) break;
      text.append(buf, static_cast<std::size_t>(n));
    }
    if (!sent && text.find("(qemu)") != std::string::npos) {
      text.clear();
      if (::write(fd, cmd, std::strlen(cmd)) < 0) break;
      sent = true;
    } else if (sent && text.find("(qemu)", 1) != std::string::npos) {
      break;
    }
  }
  ::close(fd);
  // Lines "00000000200005a0: 0x57ac57ac 0x57ac57ac ..."
  std::size_t pos = 0;
  while ((pos = text.find(": ", pos)) != std::string::npos) {
    pos += 2;
    while (pos + 10 <= text.size() && text.compare(pos, 2, "0x") == 0) {
      out.push_back(static_cast<std::uint32_t>(std::strtoul(text.substr(pos, 10).c_str(), nullptr, 16)));
      pos += 11;
    }
  }
  return out;
}

// The start-up code paints the RAM between .bss and the stack with 0x57AC57AC; what is still painted after the
// run was never reached by the stack.
void check_stack(const std::string& nm, const std::string& image, const std::string& monitor_path) {
  const auto ebss = symbol(nm, image, "_ebss");
  const auto estack = symbol(nm, image, "_estack");
  const auto reserved = symbol(nm, image, "_stack_bytes");
  if (!ebss || !estack || !reserved || *estack <= *ebss) {
    check(false, "stack symbols (_ebss, _estack, _stack_bytes) found with " + nm);
    return;
  }
  const std::size_t words = (*estack - *ebss) / 4;
  const std::vector<std::uint32_t> ram = read_guest(monitor_path, *ebss, words);
  if (ram.size() != words) {
    check(false, "read the free RAM through the QEMU monitor (" + std::to_string(ram.size()) + " of " + std::to_string(words) + " words)");
    return;
  }
  std::size_t untouched = 0;
  while (untouched < ram.size() && ram[untouched] == 0x57AC57ACu) ++untouched;
  const std::size_t used = (words - untouched) * 4;
  char line[160];
  std::snprintf(line, sizeof line, "stack high-water %zu B of %u B reserved (%zu B free below the stack top)", used, *reserved,
                words * 4);
  check(untouched > 0 && used <= *reserved, line);
}

int usage(const char* why) {
  std::fprintf(stderr, "wmaze_qemu_conformance: %s\nusage: wmaze_qemu_conformance --qemu PATH --machine NAME --image ELF --device arcos|ir [--nm arm-none-eabi-nm]\n"
               "  --nm: also measure the stack high-water mark (start-up paints free RAM) against the reserved stack\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string qemu, machine, image, device, nm;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage("boots a firmware image in QEMU and checks the serial protocol");
      return 0;
    }
    if (i + 1 >= argc) return usage(("missing value after " + arg).c_str());
    if (arg == "--qemu") qemu = argv[++i];
    else if (arg == "--machine") machine = argv[++i];
    else if (arg == "--image") image = argv[++i];
    else if (arg == "--device") device = argv[++i];
    else if (arg == "--nm") nm = argv[++i];
    else return usage(("unknown option " + arg).c_str());
  }
  if (qemu.empty() || machine.empty() || image.empty()) return usage("--qemu, --machine and --image are required");
  if (device != "arcos" && device != "ir") return usage("--device must be arcos or ir");
  if (::access(image.c_str(), R_OK) != 0) return usage(("cannot read image " + image).c_str());

  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  Pty uart0, uart1;
  if (!uart0.open() || !uart1.open()) {
    std::perror("wmaze_qemu_conformance: pty");
    return 1;
  }
  // Instruction counting: timer deadlines happen in virtual time, so a QEMU starved of host CPU (a busy CI
  // machine) delays the guest's SysTicks instead of dropping them; sleep=on keeps virtual time near real time.
  const char* tmp = std::getenv("TMPDIR");
  const std::string monitor_path = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/wmaze-qemu-monitor-" +
                                   std::to_string(::getpid()) + ".sock";
  std::vector<std::string> args = {qemu, "-M", machine, "-nographic", "-monitor", "unix:" + monitor_path + ",server,nowait",
                                   "-icount", "shift=4,sleep=on", "-kernel", image, "-serial", uart0.path(), "-serial", uart1.path()};
  std::vector<char*> cargs;
  for (std::string& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::printf("booting %s on %s: UART0 %s, UART1 %s\n", image.c_str(), machine.c_str(), uart0.path().c_str(), uart1.path().c_str());
  pid_t pid = 0;
  const auto boot = Clock::now();
  if (::posix_spawnp(&pid, qemu.c_str(), nullptr, nullptr, cargs.data(), environ) != 0) {
    std::fprintf(stderr, "wmaze_qemu_conformance: cannot start %s\n", qemu.c_str());
    return 1;
  }
  Endpoint client(uart0), link(uart1);
  Session session(client, link);
  // The image is up once it speaks on the injection link (the wheel command goes out at boot).
  const auto up_deadline = Clock::now() + std::chrono::seconds(5);
  while (session.plant.wheel_frames == 0 && Clock::now() < up_deadline) {
    session.service();
    ::usleep(2000);
  }
  check(session.plant.wheel_frames > 0, "image booted (first UART1 frame after " + std::to_string(std::lround(ms_since(boot))) + " ms)");
  if (failures == 0) {
    if (device == "arcos") arcos_conformance(session, client);
    else ir_conformance(session, client);
  }
  const auto& c = client.counters();
  std::printf("  UART0 decoder: %u good frames, %u rejected bytes\n", c.frames, c.total_rejected_bytes());
  check(c.total_rejected_bytes() == 0, "no malformed bytes from the image");
  if (!nm.empty()) check_stack(nm, image, monitor_path);
  ::kill(pid, SIGTERM);
  ::unlink(monitor_path.c_str());
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::printf("%s: %s\n", device.c_str(), failures == 0 ? "conformance passed" : "conformance FAILED");
  return failures == 0 ? 0 : 1;
}
