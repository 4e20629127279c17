// sim::Simulator with --firmware qemu:<board>: the boards run under QEMU; the loop relays bytes, plays the injection
// link and, at --speed max, pauses a board (QMP stop/cont) while its client still owes a read or an answer.
#include <chrono>
#include <cmath>

#include "sim/devices/qemu_backend.hpp"
#include "sim/devices/simulator.hpp"

namespace wmaze::sim {

void Simulator::start_qemu() {
  QemuOptions q;
  q.board = qemu_board_of(options_.firmware);
  q.qemu = options_.qemu_program;
  q.image_dir = options_.qemu_image_dir;
  q.log_dir = dir_;
  q.warp = options_.speed <= 0.0;
  q.real_interval_ms = options_.speed > 0.0 ? static_cast<std::uint16_t>(std::lround(100.0 / options_.speed)) : 0;
  qemu_ = std::make_unique<QemuBackend>(q, *body_, std::array<DeviceUart*, 2>{ports_[0].uart.get(), ports_[1].uart.get()});
  qemu_->start();
  const auto fds = qemu_->poll_fds();
  extra_poll_fds_.assign(fds.begin(), fds.end());
  now_ms_ = qemu_->now_ms();
}

// --speed max: a board that sent its client a stream packet (SIP, IRSTATUS) is paused until the client has read
// everything written to it and, for the Pioneer, sent its next command (or the response window passed): the port's
// Pace (simulator.hpp) with the board's packets as the writes. Its QEMU keeps running for the few microseconds the
// stop takes.
struct Simulator::QemuHold {
  std::uint64_t seen_packets = 0;
  std::uint32_t frames_at_hold = 0;  // frames received from the client when the hold began
};

// One board's hold moved on (the table in simulator.hpp); true while the board should stay paused.
bool Simulator::advance_hold(int device, QemuHold& h, std::int64_t wall, std::int64_t now_us, std::int64_t& timeout_us) {
  Port& p = ports_[static_cast<std::size_t>(device)];
  const bool on_pty = p.fd_uart && p.uart->transport() == &*p.fd_uart && p.pty.is_open();
  if (qemu_->session_packets(device) != h.seen_packets) {
    h.seen_packets = qemu_->session_packets(device);
    if (on_pty && qemu_->session_open(device)) {
      p.pace = Pace::kWritten;
      p.unread_since_wall_ms = wall;
      p.answer_deadline_us = -1;
      h.frames_at_hold = qemu_->received(device).frames;
    }
  }
  if (p.pace == Pace::kWritten || p.pace == Pace::kReading) {
    if (!on_pty) {
      p.pace = Pace::kClear;
    } else {
      if (p.pty.client_read() && p.pace == Pace::kWritten) p.pace = Pace::kReading;
      if (p.pace == Pace::kReading && p.pty.unread_by_client() == 0) {
        p.pace = answers(device) ? Pace::kAnswering : Pace::kClear;
      } else if (wall - p.unread_since_wall_ms >= 1000) {  // nobody reads this link: it no longer holds the board
        p.pace = Pace::kClear;
      }
    }
  }
  if (p.pace == Pace::kAnswering) {
    if (p.answer_deadline_us < 0) p.answer_deadline_us = now_us + options_.response_window_us;
    if (qemu_->received(device).frames > h.frames_at_hold || now_us >= p.answer_deadline_us) {
      p.pace = Pace::kClear;
    } else {
      timeout_us = std::min(timeout_us, std::max<std::int64_t>(p.answer_deadline_us - now_us, 0));
    }
  }
  return p.pace != Pace::kClear;
}

void Simulator::run_qemu(const std::atomic<bool>& stop) {
  const bool max_speed = options_.speed <= 0.0;
  std::array<QemuHold, kDeviceCount> holds{};
  std::int64_t timeout_us = 1000;
  while (!stop.load(std::memory_order_relaxed) && !quit_) {
    const std::int64_t wall = wall_ms();
    reopen_ports(wall);
    watch(wall);
    service_io_us(timeout_us);
    // Reads from before this round's writes do not count.
    for (Port& p : ports_) {
      if (p.pace != Pace::kWritten && p.pace != Pace::kReading && p.pty.is_open()) p.pty.client_read();
    }
    qemu_->service();
    now_ms_ = qemu_->now_ms();
    timeout_us = 1000;
    if (!max_speed) continue;

    std::array<bool, kDeviceCount> pause{};
    const std::int64_t now_us = wall_us();
    for (int i = 0; i < kDeviceCount; ++i)
      pause[static_cast<std::size_t>(i)] = advance_hold(i, holds[static_cast<std::size_t>(i)], wall, now_us, timeout_us);
    // The two QEMUs warp independently: the IR board is held within 20 ms of the ARCOS board's time, and the ARCOS
    // board within 100 ms of the IR board's.
    if (qemu_->has_time(0) && qemu_->has_time(1)) {
      const auto ir_ahead = static_cast<std::int32_t>(qemu_->board_ms(1) - qemu_->board_ms(0));
      if (ir_ahead > 20) pause[1] = true;
      if (ir_ahead < -100) pause[0] = true;
    }
    for (int i = 0; i < kDeviceCount; ++i) qemu_->set_paused(i, pause[static_cast<std::size_t>(i)]);
  }
  qemu_->stop();
}

}  // namespace wmaze::sim
