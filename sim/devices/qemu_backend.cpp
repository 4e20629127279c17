// sim::QemuBackend: byte relays between the DeviceUarts and the boards' UART0, and the simulator's side of UART1.
#include "sim/devices/qemu_backend.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <thread>
#include <vector>

#include <poll.h>

#include "firmware/core/arcos/server.hpp"
#include "firmware/ports/inject/injection_link.hpp"
#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/wire.hpp"

namespace wmaze::sim {

namespace inject = firmware::inject;

namespace {

constexpr std::array<const char*, QemuBackend::kBoards> kImages{"arcos", "ir"};
constexpr std::uint32_t kWatchdogMs = 2000;       // ARCOS' watchdog (Params::watchdog_ms)
constexpr std::uint32_t kSessionQuietMs = 1000;  // no stream packet for this long: the session is closed

bool session_packet(int b, std::uint8_t id) {
  return b == 0 ? (id & 0xF0) == 0x30 : id == 0x70;  // SIP (0x32/0x33) / IRSTATUS
}

}  // namespace

std::string qemu_board_of(const std::string& firmware) {
  const std::string prefix = "qemu:";
  if (firmware.rfind(prefix, 0) != 0) throw std::invalid_argument("--firmware " + firmware + ": want host or qemu:<board>");
  const std::string board = firmware.substr(prefix.size());
  if (board != "lm3s6965" && board != "stm32f1")
    throw std::invalid_argument("--firmware " + firmware + ": unknown board '" + board + "' (lm3s6965 or stm32f1)");
  return board;
}

std::string qemu_machine(const std::string& board) { return board == "stm32f1" ? "stm32vldiscovery" : "lm3s6965evb"; }

QemuBackend::QemuBackend(const QemuOptions& options, RobotBody& body, std::array<DeviceUart*, kBoards> uarts)
    : options_(options), body_(&body), uarts_(uarts) {
  sink_link_ = std::make_unique<firmware::link::Link>(sink_, firmware::arcos::kP3dxIdentity);
  for (int b = 0; b < kBoards; ++b)
    boards_[static_cast<std::size_t>(b)].image = options_.image_dir + "/" + kImages[static_cast<std::size_t>(b)] + "-" + options_.board + ".elf";
}

QemuBackend::~QemuBackend() { stop(); }

void QemuBackend::stop() {
  for (Board& b : boards_) b.qemu.kill();
}

void QemuBackend::start(int timeout_ms) {
  const std::string qemu = find_qemu(options_.qemu);
  for (int b = 0; b < kBoards; ++b) {
    Board& board = boards_[static_cast<std::size_t>(b)];
    QemuBoardOptions o;
    o.qemu = qemu;
    o.machine = qemu_machine(options_.board);
    o.image = board.image;
    o.warp = options_.warp;
    if (!options_.log_dir.empty()) o.log = options_.log_dir + "/qemu-" + kImages[static_cast<std::size_t>(b)] + ".log";
    board.qemu.start(o);
  }
  // Up once each image has sent its first WHEELS frame (the injection link starts at boot).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!(boards_[0].has_time && boards_[1].has_time)) {
    if (std::chrono::steady_clock::now() > deadline) {
      for (const Board& b : boards_)
        if (!b.has_time) throw QemuError(b.image + ": the image did not start under QEMU within " + std::to_string(timeout_ms) + " ms");
    }
    const auto fds = poll_fds();
    std::array<pollfd, fds.size()> p{};
    for (std::size_t i = 0; i < fds.size(); ++i) p[i] = {fds[i], POLLIN, 0};
    ::poll(p.data(), p.size(), 10);
    service();
  }
}

std::array<int, 3 * QemuBackend::kBoards> QemuBackend::poll_fds() const {
  std::array<int, 3 * kBoards> fds{};
  for (std::size_t b = 0; b < boards_.size(); ++b) {
    QemuBoard& q = const_cast<QemuBoard&>(boards_[b].qemu);
    fds[3 * b] = q.uart0().fd();
    fds[3 * b + 1] = q.uart1().fd();
    fds[3 * b + 2] = q.qmp_fd();
  }
  return fds;
}

bool QemuBackend::session_open(int b) const {
  const Board& board = boards_[static_cast<std::size_t>(b)];
  return board.any_session_packet && board.board_ms - board.last_session_ms < kSessionQuietMs;
}

bool QemuBackend::watchdog_tripped() const {
  const Board& a = boards_[0];
  return session_open(0) && a.board_ms - a.last_client_frame_ms >= kWatchdogMs;
}

void QemuBackend::service() {
  for (int b = 0; b < kBoards; ++b) relay(b);
  send_world();
  for (Board& b : boards_) b.qemu.uart1().flush();
  for (DeviceUart* u : uarts_) {
    u->set_now(now_ms());
    u->flush_delayed();
  }
}

void QemuBackend::relay(int b) {
  Board& board = boards_[static_cast<std::size_t>(b)];
  DeviceUart& uart = *uarts_[static_cast<std::size_t>(b)];
  int status = 0;
  if (board.qemu.exited(status))
    throw QemuError("qemu-system-arm running " + board.image + " exited (status " + std::to_string(status) + ")");
  // Client -> board: what the DeviceUart lets through (faults applied), counted as the board's decoder sees it.
  std::array<std::uint8_t, 512> chunk{};
  for (std::size_t n; (n = static_cast<hal::Uart&>(uart).read(chunk)) > 0;) {
    const std::span<const std::uint8_t> bytes(chunk.data(), n);
    board.to_board.feed(bytes, [&](const protocol::DecoderEvent& e) {
      if (e.kind == protocol::DecoderEvent::Kind::kFrame) board.last_client_frame_ms = board.board_ms;
    });
    board.qemu.uart0().write(bytes);
  }
  board.qemu.uart0().flush();
  // Board -> client.
  std::vector<std::uint8_t> out;
  board.qemu.uart0().read(out);
  if (!out.empty()) {
    board.from_board.feed(std::span<const std::uint8_t>(out), [&](const protocol::DecoderEvent& e) {
      if (e.kind != protocol::DecoderEvent::Kind::kFrame || !session_packet(b, e.frame().id())) return;
      board.any_session_packet = true;
      board.last_session_ms = board.board_ms;
      ++board.session_packets;
    });
    static_cast<hal::Uart&>(uart).write(std::span<const std::uint8_t>(out));
  }
  // The injection link.
  std::vector<std::uint8_t> link;
  board.qemu.uart1().read(link);
  if (!link.empty()) {
    board.link.feed(std::span<const std::uint8_t>(link), [&](const protocol::DecoderEvent& e) {
      if (e.kind != protocol::DecoderEvent::Kind::kFrame) return;
      ++board.link_frames;
      on_link_frame(b, e.frame().id(), e.frame().payload());
    });
  }
  board.qemu.uart1().flush();
  board.qemu.service_qmp();
}

template <typename Fill>
void QemuBackend::send_link(int b, std::uint8_t id, Fill&& fill) {
  std::array<std::uint8_t, protocol::kMaxSendFrameBytes> out{};
  protocol::PacketWriter w(out, id);
  fill(w);
  const std::size_t n = w.finish();
  if (n > 0) boards_[static_cast<std::size_t>(b)].qemu.uart1().write({out.data(), n});
}

void QemuBackend::on_link_frame(int b, std::uint8_t id, std::span<const std::uint8_t> payload) {
  Board& board = boards_[static_cast<std::size_t>(b)];
  protocol::PayloadReader r(payload);
  if (b == 1) {
    // The IR board only reports its time; it gets the four levels under the body back.
    if (id != inject::id::kWheels) return;
    r.take(5);
    const std::uint32_t t = r.u32();
    if (!r.ok()) return;
    board.board_ms = t;
    board.has_time = true;
    return;
  }
  switch (id) {
    case inject::id::kWheels: on_arcos_wheels(payload); break;
    case inject::id::kPing: {
      const std::uint8_t disc = r.u8();
      if (r.ok() && disc < 16) send_sonar(disc, 1);
      break;
    }
    case inject::id::kSim: {
          // The board forwards each SIM_* command it accepted: the body is moved (SIM_SET_POSE, SIM_RESET) as the host
      // port's hook would, and the new true pose and ranges go back at once.
      const std::uint8_t command = r.u8();
      if (!r.ok()) return;
      firmware::link::Command c;
      c.id = command;
      c.payload = payload.subspan(1);
      static_cast<firmware::arcos::SimHook&>(*body_).command(c, *sink_link_);
      ++sim_commands_;
      if (command == protocol::command::kSimStat) simstat_mode_ = c.int_arg(1) >= 2 ? 2 : 0;
      send_true_pose();  // the board's SimRelay waits for it before a SIMSTAT
      encoders_due_ = true;
      break;
    }
    default: break;
  }
}

void QemuBackend::on_arcos_wheels(std::span<const std::uint8_t> payload) {
  Board& board = boards_[0];
  protocol::PayloadReader r(payload);
  const bool on = r.u8() != 0;
  const std::int16_t left = r.s16();
  const std::int16_t right = r.s16();
  const std::uint32_t t = r.u32();
  if (!r.ok()) return;
  // The body moves in the board's time with the wheels it had until now (at most 10 s at once: a reboot).
  if (board.has_time) {
    const std::uint32_t dt = t - board.board_ms;
    if (dt < 10000) {
      for (std::uint32_t i = 0; i < dt; ++i) body_->step(0.001);
    }
  }
  board.board_ms = t;
  board.has_time = true;
  hal::Drive& drive = *body_;
  drive.enable(on);
  drive.command({left, right});
  encoders_due_ = true;
}

void QemuBackend::send_world() {
  Board& arcos = boards_[0];
  const hal::Drive& drive = *body_;
  const hal::DriveStatus s = drive.status();
  const std::uint32_t bits = (s.left_stalled ? 1u : 0u) | (s.right_stalled ? 2u : 0u) | std::uint32_t{s.front_bumpers} << 8 |
                             std::uint32_t{s.rear_bumpers} << 16 | std::uint32_t{s.battery_dv} << 24;
  if (!status_sent_ || bits != status_bits_) {
    status_sent_ = true;
    status_bits_ = bits;
    send_link(0, inject::id::kStatus, [&](protocol::PacketWriter& w) {
      w.u8(static_cast<std::uint8_t>(bits & 3u));
      w.u8(s.front_bumpers);
      w.u8(s.rear_bumpers);
      w.u8(s.battery_dv);
    });
  }
  if (simstat_mode_ == 2 && arcos.has_time && static_cast<std::int32_t>(arcos.board_ms - next_pose_ms_) >= 0) {
    next_pose_ms_ = arcos.board_ms + 100;
    send_true_pose();
  }
  if (encoders_due_ && arcos.qemu.uart1().unread() == 0) {
    encoders_due_ = false;
    const hal::Encoders& encoders = *body_;
    const hal::EncoderCounts counts = encoders.counts();
    send_link(0, inject::id::kEncoders, [&](protocol::PacketWriter& w) {
      w.s32(counts.left);
      w.s32(counts.right);
    });
  }
  Board& ir = boards_[1];
  std::array<std::uint8_t, 4> levels{};
  for (int ch = 0; ch < 4; ++ch) levels[static_cast<std::size_t>(ch)] = body_->ir_level(ch);
  const bool refresh = ir.has_time && static_cast<std::int32_t>(ir.board_ms - next_ir_ms_) >= 0;
  if ((!ir_sent_ || levels != ir_levels_ || refresh) && ir.qemu.uart1().unread() == 0) {
    ir_sent_ = true;
    ir_levels_ = levels;
    next_ir_ms_ = ir.board_ms + 1000;
    send_ir();
  }
}

void QemuBackend::send_true_pose() {
  const world::Pose& p = body_->pose();
  send_link(0, inject::id::kTruePose, [&](protocol::PacketWriter& w) {
    w.s32(static_cast<std::int32_t>(std::llround(p.x_m * 1000.0)));
    w.s32(static_cast<std::int32_t>(std::llround(p.y_m * 1000.0)));
    w.s32(static_cast<std::int32_t>(std::llround(p.heading_rad * 180.0 / std::numbers::pi)));
    w.u16(100);
    w.u16(options_.real_interval_ms);
  });
}

void QemuBackend::send_sonar(int first, int count) {
  send_link(0, inject::id::kSonar, [&](protocol::PacketWriter& w) {
    w.u8(static_cast<std::uint8_t>(first));
    for (int d = first; d < first + count; ++d)
      w.u16(static_cast<std::uint16_t>(std::lround(body_->sonar_range_m(d) * 1000.0)));
  });
}

void QemuBackend::send_ir() {
  send_link(1, inject::id::kIr, [&](protocol::PacketWriter& w) {
    for (const std::uint8_t level : ir_levels_) w.u8(level);
  });
}

}  // namespace wmaze::sim
