// robot::ArcosClient: the host's ARCOS client (docs/arcos.md): connect, OPEN, CONFIG, ENABLE, motion commands, PULSE,
// SIPs parsed into a robot state with unwrapped odometry and a sonar table, reconnect after a lost link.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "robot/link_session.hpp"
#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/config_packet.hpp"
#include "wmaze/protocol/server_packets.hpp"
#include "wmaze/protocol/sip.hpp"

namespace wmaze::robot {

inline constexpr int kSonarDiscs = 16;

// What the SIP stream says, in SI units. Robot time is counted in SIPs, never read from a wall clock.
struct ArcosState {
  std::uint64_t sips = 0;       // SIPs received in this client's life (across reconnects)
  double robot_time_s = 0.0;    // sips x SIP cycle
  // Odometry, unwrapped across the 15-bit position and 4096-unit angle wraps; starts at the first SIP.
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double left_mps = 0.0;
  double right_mps = 0.0;
  double rot_vel_rps = 0.0;  // from the ROTVEL field when sent, else from the wheels
  bool moving = false;       // SIP type 0x33
  bool motors_enabled = false;
  bool left_stalled = false;
  bool right_stalled = false;
  std::uint16_t flags = 0;
  double battery_v = 0.0;
  // Latest reading of each disc (infinity until one arrives) and the SIP number it came in.
  std::array<double, kSonarDiscs> sonar_m{};
  std::array<std::uint64_t, kSonarDiscs> sonar_sip{};
  std::uint64_t sonar_readings = 0;  // readings received in total
};

struct ArcosOptions {
  SessionOptions session{};
  double sip_cycle_s = 0.1;  // replaced by the CONFIG packet's SIPcycle when one arrives
  // Re-send CONFIG every 200 ms until a 0x20 arrives, for at most this long (ARIA: 1000 ms).
  std::chrono::milliseconds config_timeout{1000};
  // A PULSE goes out when no command was sent for this many SIPs (ARIA: at least every 500 ms).
  int keepalive_sips = 5;
  // The link counts as lost when no SIP arrives for this long on the wall clock (ARIA: 8000 ms).
  std::chrono::milliseconds sip_timeout{4000};
  bool enable_motors = true;
  bool enable_sonar = true;
  // Acceleration limits to set after OPEN (0 = leave the robot's): mm/s^2 and deg/s^2.
  int trans_accel_mm_s2 = 0;
  int rot_accel_deg_s2 = 0;
  int reconnect_tries = 5;
};

class ArcosClient {
 public:
  ArcosClient(asio::io_context& io, ArcosOptions options = {});

  // Opens the port, runs the handshake, OPEN, CONFIG, ENABLE, SONAR; waits for the first SIP. Throws LinkError.
  void connect(const std::string& path);
  // ENABLE 0, CLOSE 1, close the port (ARIA's disconnect).
  void disconnect();
  // Closes and connects again at the same path (after a hang-up); keeps the odometry continuous. False when
  // every try failed.
  bool reconnect();

  // Motion (SI units in, ARCOS units on the wire). Each returns false when the link is gone.
  bool vel(double speed_mps);
  bool rvel(double turn_rate_rps);
  bool vel2(double left_mps, double right_mps, protocol::Vel2Encoding encoding = protocol::Vel2Encoding::kAria);
  bool stop();
  bool e_stop();
  bool enable(bool on);
  bool pulse();
  bool command(std::uint8_t number);
  bool command_int(std::uint8_t number, std::int32_t value);
  // MobileSim's extensions (docs/arcos.md §3): true pose in mm and degrees; back to the start.
  bool sim_set_pose(double x_m, double y_m, double heading_rad);
  bool sim_reset();
  // SIM_STAT 1 and its 0x62 reply; nullopt when the server sends none (a real robot).
  std::optional<protocol::SimStat> sim_stat(std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));

  // Runs the links until `count` more SIPs arrived (PULSE sent as needed); false on a lost link or timeout.
  bool wait_sips(int count);
  // Sends a PULSE when none and no command went out for keepalive_sips SIPs.
  void keep_alive();

  [[nodiscard]] const ArcosState& state() const { return state_; }
  [[nodiscard]] const DeviceIdentity& identity() const { return identity_; }
  [[nodiscard]] const std::optional<protocol::ConfigPacket>& config() const { return config_; }
  [[nodiscard]] const protocol::StandardSip& last_sip() const { return last_sip_; }
  [[nodiscard]] const LinkStats& stats() const { return session_.stats(); }
  [[nodiscard]] LinkSession& session() { return session_; }
  [[nodiscard]] double sip_cycle_s() const { return options_.sip_cycle_s; }
  [[nodiscard]] bool lost() const { return session_.lost() || !session_.is_open(); }
  // Frames other than SIP, CONFIG, SIMSTAT, ENCODER (unsolicited ones show up here).
  [[nodiscard]] std::uint64_t other_packets() const { return other_packets_; }

 private:
  void on_frame(const protocol::FrameView& frame);
  void on_sip(const protocol::StandardSip& sip);
  void open_session();
  bool sent(bool ok);

  ArcosOptions options_;
  LinkSession session_;
  std::string path_;
  DeviceIdentity identity_;
  std::optional<protocol::ConfigPacket> config_;
  std::optional<protocol::SimStat> sim_stat_;
  std::uint64_t sim_stats_ = 0;
  protocol::StandardSip last_sip_{};
  ArcosState state_;
  bool have_raw_ = false;  // a previous SIP of this session to unwrap against
  std::int64_t raw_x_ = 0, raw_y_ = 0, raw_th_ = 0;
  std::uint64_t last_command_sip_ = 0;
  std::uint64_t other_packets_ = 0;
};

}  // namespace wmaze::robot
