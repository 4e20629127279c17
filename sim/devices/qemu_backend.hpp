// sim::QemuBackend: processor in the loop. The cross-compiled ARCOS and IR images run under qemu-system-arm (one
// QemuBoard each); this relays each board's UART0 to the device's DeviceUart (so the client's pty, faults and
// counters are the simulator's, as with the host port) and plays the world side of UART1's injection link
// (firmware/ports/inject): WHEELS move the RobotBody in the ARCOS board's time, and ENCODERS, STATUS, SONAR (the
// body's ray casts), TRUEPOSE and the IR levels go back; SIM_* commands the board forwards (0xAA) move the body.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "firmware/core/link/link.hpp"
#include "sim/devices/device_uart.hpp"
#include "sim/devices/qemu_board.hpp"
#include "sim/devices/robot_body.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::sim {

struct QemuOptions {
  std::string board;      // lm3s6965 or stm32f1
  std::string qemu;       // qemu-system-arm (found in PATH when empty)
  std::string image_dir;  // holds arcos-<board>.elf and ir-<board>.elf
  std::string log_dir;    // QEMU's output goes to LOG_DIR/qemu-<image>.log (empty: discarded)
  bool warp = false;      // --speed max: -icount sleep=off
  std::uint16_t real_interval_ms = 100;  // SIMSTAT's real interval per SIP
};

// "qemu:lm3s6965" -> "lm3s6965"; throws std::invalid_argument for an unknown backend or board.
[[nodiscard]] std::string qemu_board_of(const std::string& firmware);
// The QEMU machine of a board (lm3s6965evb, stm32vldiscovery).
[[nodiscard]] std::string qemu_machine(const std::string& board);

class QemuBackend {
 public:
  static constexpr int kBoards = 2;  // 0: ARCOS (the Pioneer), 1: the IR board
  QemuBackend(const QemuOptions& options, RobotBody& body, std::array<DeviceUart*, kBoards> uarts);
  QemuBackend(const QemuBackend&) = delete;
  QemuBackend& operator=(const QemuBackend&) = delete;
  ~QemuBackend();

  // Starts both images and waits (at most timeout_ms of wall time) until each has spoken on its injection link.
  // Throws QemuError naming what is missing or what failed.
  void start(int timeout_ms = 10000);
  // Kills both children (also done by the destructor).
  void stop();
  // The descriptors to poll for input (UART0, UART1, QMP of each board).
  [[nodiscard]] std::array<int, 3 * kBoards> poll_fds() const;
  // Moves every byte that is waiting, in both directions, and answers the injection link. Throws QemuError if a
  // board's QEMU exited.
  void service();

  // Board time of the ARCOS image (ms, from its WHEELS frames): the simulator's virtual time.
  [[nodiscard]] std::uint32_t now_ms() const { return boards_[0].board_ms; }
  [[nodiscard]] std::uint32_t board_ms(int b) const { return boards_[static_cast<std::size_t>(b)].board_ms; }
  [[nodiscard]] bool has_time(int b) const { return boards_[static_cast<std::size_t>(b)].has_time; }
  // A session is open while the board keeps sending its stream (SIPs, IRSTATUS) to the client.
  [[nodiscard]] bool session_open(int b) const;
  // Session packets (SIP / IRSTATUS) relayed to the client so far.
  [[nodiscard]] std::uint64_t session_packets(int b) const { return boards_[static_cast<std::size_t>(b)].session_packets; }
  // What the board received from the client (after faults), as its decoder counts it.
  [[nodiscard]] const protocol::DecoderCounters& received(int b) const {
    return boards_[static_cast<std::size_t>(b)].to_board.counters();
  }
  // 2 s of the ARCOS board's time without a packet from the client while open (the firmware's watchdog rule).
  [[nodiscard]] bool watchdog_tripped() const;
  [[nodiscard]] std::uint64_t sim_commands() const { return sim_commands_; }
  [[nodiscard]] std::uint64_t link_frames(int b) const { return boards_[static_cast<std::size_t>(b)].link_frames; }

  void set_paused(int b, bool paused) { boards_[static_cast<std::size_t>(b)].qemu.set_paused(paused); }
  [[nodiscard]] bool paused(int b) const { return boards_[static_cast<std::size_t>(b)].qemu.paused(); }
  [[nodiscard]] std::uint64_t pauses(int b) const { return boards_[static_cast<std::size_t>(b)].qemu.pauses(); }
  [[nodiscard]] const QemuOptions& options() const { return options_; }
  [[nodiscard]] pid_t pid(int b) const { return boards_[static_cast<std::size_t>(b)].qemu.pid(); }

 private:
  struct Board {
    QemuBoard qemu;
    std::string image;
    protocol::FrameDecoder to_board;    // client -> board, after the faults
    protocol::FrameDecoder from_board;  // board -> client
    protocol::FrameDecoder link;        // injection link, board -> simulator
    bool has_time = false;
    std::uint32_t board_ms = 0;
    std::uint32_t last_client_frame_ms = 0;
    std::uint32_t last_session_ms = 0;
    bool any_session_packet = false;
    std::uint64_t session_packets = 0;
    std::uint64_t link_frames = 0;
  };

  void relay(int b);
  void on_link_frame(int b, std::uint8_t id, std::span<const std::uint8_t> payload);
  void on_arcos_wheels(std::span<const std::uint8_t> payload);
  void send_true_pose();
  void send_sonar(int first, int count);
  void send_ir();
  // ENCODERS / STATUS / TRUEPOSE / IR when they changed, and once the previous bytes have reached the board:
  // QEMU's UARTs take about one byte per main-loop round, so stale values are replaced rather than queued.
  void send_world();
  template <typename Fill>
  void send_link(int b, std::uint8_t id, Fill&& fill);

  QemuOptions options_;
  RobotBody* body_;
  std::array<DeviceUart*, kBoards> uarts_;
  std::array<Board, kBoards> boards_;
  // SIM_* commands are handled by the body's SimHook; its replies (SIMSTAT) go nowhere: the board builds its own.
  DeviceUart sink_{0};
  std::unique_ptr<firmware::link::Link> sink_link_;
  std::uint64_t sim_commands_ = 0;
  bool encoders_due_ = true;
  bool status_sent_ = false;
  std::uint32_t status_bits_ = 0;
  int simstat_mode_ = 0;  // SIM_STAT 2: the true pose every 100 ms
  std::uint32_t next_pose_ms_ = 0;
  bool ir_sent_ = false;
  std::array<std::uint8_t, 4> ir_levels_{};
  std::uint32_t next_ir_ms_ = 0;
};

}  // namespace wmaze::sim
