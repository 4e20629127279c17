// robot::IrClient: the host's client of the IR platform detector (docs/protocol.md §5): handshake, IRTHRESH, IRDEBOUNCE,
// IRPERIOD, CONFIG; IRPLATFORM events latched, with the level-triggered IRSTATUS flag as the recovery for lost ones.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "robot/link_session.hpp"
#include "wmaze/protocol/ir_board.hpp"

namespace wmaze::robot {

struct IrOptions {
  SessionOptions session{};
  int threshold = -1;    // raw units; < 0 leaves the board's
  int debounce_ms = -1;  // < 0 leaves the board's
  int period_ms = -1;    // < 0 leaves the board's (100 ms)
  // Each CONFIG waits this long for its IRCONFIG; it is sent up to command_tries times (as SYNC0 is).
  std::chrono::milliseconds reply_timeout{1000};
  int command_tries = 6;
  std::chrono::milliseconds status_timeout{4000};
  // After a lost link, keep trying to reconnect for this long on the wall clock.
  std::chrono::milliseconds reconnect_window{10000};
};

struct IrState {
  std::uint64_t statuses = 0;        // IRSTATUS packets received
  std::uint64_t platform_events = 0;  // IRPLATFORM packets received
  std::uint8_t active_mask = 0;
  bool detected = false;  // the level in the latest IRSTATUS
  std::array<std::uint16_t, 4> raw{};
  std::uint32_t board_time_ms = 0;
  std::uint64_t sequence_gaps = 0;  // IRSTATUS sequence numbers skipped (lost packets)
  std::uint64_t recovered = 0;      // detections seen only through the IRSTATUS level (IRPLATFORM lost)
};

class IrClient {
 public:
  IrClient(asio::io_context& io, IrOptions options = {});

  // Handshake, OPEN, the configured IRTHRESH/IRDEBOUNCE/IRPERIOD, CONFIG; waits for the IRCONFIG. Throws LinkError.
  void connect(const std::string& path);
  void disconnect();
  bool reconnect();

  bool set_threshold(int raw);
  bool set_debounce_ms(int ms);
  bool set_period_ms(int ms);
  bool pulse();
  // CONFIG and its 0x72 reply, retried like the handshake's SYNC0.
  std::optional<protocol::IrConfig> request_config();

  // Starts a detection window (e.g. one action): forgets earlier events.
  void arm();
  // Whether the platform was detected since arm(): an IRPLATFORM event, or (recovery) a detected level.
  [[nodiscard]] bool platform() const { return latched_; }
  // Runs the links until `count` more IRSTATUS packets arrived; false on timeout or a lost link.
  bool wait_statuses(int count);

  [[nodiscard]] const IrState& state() const { return state_; }
  [[nodiscard]] const DeviceIdentity& identity() const { return identity_; }
  [[nodiscard]] const LinkStats& stats() const { return session_.stats(); }
  [[nodiscard]] LinkSession& session() { return session_; }
  [[nodiscard]] bool lost() const { return session_.lost() || !session_.is_open(); }

 private:
  void on_frame(const protocol::FrameView& frame);
  void open_session();
  // Whether the IRCONFIG shows the threshold, debounce and period asked for.
  [[nodiscard]] bool settings_took(const protocol::IrConfig& c) const;

  IrOptions options_;
  LinkSession session_;
  std::string path_;
  DeviceIdentity identity_;
  std::optional<protocol::IrConfig> config_;
  std::uint64_t configs_ = 0;
  IrState state_;
  bool have_sequence_ = false;
  std::uint8_t last_sequence_ = 0;
  bool latched_ = false;
  bool event_since_arm_ = false;
};

}  // namespace wmaze::robot
