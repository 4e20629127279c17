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
  // SIPs lost on the way: the bytes the decoder rejected between two SIPs, in SIP lengths (a SIP carries no time,
  // so a lost one would otherwise stretch every interval counted in SIPs).
  std::uint64_t lost_sips = 0;
  std::uint64_t cycles = 0;     // sips + lost_sips: robot time in SIP cycles
  double robot_time_s = 0.0;    // cycles x SIP cycle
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
  std::int64_t stall_bumpers = 0;  // the SIP's stall and bumper bits as sent (docs/arcos.md §4.1)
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
  // Re-send CONFIG every 200 ms until a 0x20 arrives, for at most this long (ARIA: 1000 ms; longer here, as a
  // CONFIG reply is ~150 bytes and a noisy line loses most of them).
  std::chrono::milliseconds config_timeout{10000};
  // A PULSE goes out when no command was sent for this many SIPs (ARIA: at least every 500 ms).
  int keepalive_sips = 5;
  // The link counts as lost when no SIP arrives for this long on the wall clock (ARIA: 8000 ms).
  std::chrono::milliseconds sip_timeout{4000};
  bool enable_motors = true;
  bool enable_sonar = true;
  // Acceleration limits to set after OPEN (0 = leave the robot's): mm/s^2 and deg/s^2.
  int trans_accel_mm_s2 = 0;
  int rot_accel_deg_s2 = 0;
  // After a lost link, keep trying to reconnect for this long on the wall clock (an outage has no robot time: no
  // SIPs arrive during it; wmaze-sim's `hangup DEV MS` is wall time too).
  std::chrono::milliseconds reconnect_window{10000};
  // A command whose effect the SIPs report (ENABLE, SONAR, SIM_SET_POSE, the stop...) is sent at most this many
  // times, each followed by confirm_sips SIPs to show the effect in.
  int command_tries = 6;
  int confirm_sips = 3;
  // SIM_SET_POSE counts as done when SIMSTAT's true pose is this close to the one commanded.
  double pose_tolerance_m = 0.02;
  double heading_tolerance_rad = 0.05;
};

class ArcosClient {
 public:
  ArcosClient(asio::io_context& io, ArcosOptions options = {});

  // Opens the port, runs the handshake, OPEN, CONFIG, ENABLE, SONAR; waits for the first SIP. Throws LinkError.
  void connect(const std::string& path);
  // ENABLE 0, CLOSE 1, close the port (ARIA's disconnect).
  void disconnect();
  // Closes and connects again at the same path (after a hang-up); keeps the odometry continuous. False when
  // no try succeeded within the reconnect window.
  bool reconnect();

  // Commanded state, verified in the SIPs; each returns false when the link is gone and throws LinkError when the
  // robot answers but every try left the state unchanged.
  // The motors-enabled bit set (ENABLE 1 again while it is clear).
  bool ensure_motors_enabled();
  // At rest: VEL 0 and RVEL 0 until the SIPs show no motion.
  bool halt(int max_sips);
  // The working limits the session started with (top speeds SETV/SETRV, accelerations SETA/SETRA) still in force,
  // as CONFIG shows them, set again where not. A corrupted frame that passes the checksum (two flipped bits that
  // cancel) can change one for good: SETRV 1 leaves every turn at 1 deg/s. Throws LinkError when they do not take.
  bool ensure_limits();
  // MobileSim's SIM_SET_POSE until SIMSTAT reports the robot there (at rest); throws LinkError when the server
  // sends no SIMSTAT (a real robot cannot be placed).
  bool place(double x_m, double y_m, double heading_rad);

  // Motion (SI units in, ARCOS units on the wire). Each returns false when the link is gone.
  bool vel(double speed_mps);
  bool rvel(double turn_rate_rps);
  bool vel2(double left_mps, double right_mps, protocol::Vel2Encoding encoding = protocol::Vel2Encoding::kAria);
  bool stop();
  // VEL and RVEL, each sent twice: they set absolute setpoints, so a copy does no harm, and a line that loses one
  // frame in 15 (1 % of bytes) loses both copies of one in 200.
  bool set_speeds(double speed_mps, double turn_rate_rps);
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
  // The same, waiting at most `sips` SIP cycles of robot time (a lost reply costs robot time, not wall time).
  std::optional<protocol::SimStat> sim_stat_within(int sips);

  // Runs the links until `count` more SIP cycles passed (received or lost SIPs; PULSE sent as needed); false on a
  // lost link or timeout.
  bool wait_sips(int count);
  // SIP cycles a change of speeds takes at the CONFIG's accelerations, plus the SIPs a command needs to show.
  [[nodiscard]] int sips_to_reach(double speed_mps, double turn_rate_rps) const;
  // Sends a PULSE when none and no command went out for keepalive_sips SIPs.
  void keep_alive();

  [[nodiscard]] const ArcosState& state() const { return state_; }
  [[nodiscard]] const ArcosOptions& options() const { return options_; }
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
  void on_sip(const protocol::StandardSip& sip, std::size_t frame_bytes);
  void open_session();
  bool sent(bool ok);
  // Sends with `send` until `took()`, at most command_tries times, waiting confirm_sips SIPs after each; every send
  // after the first is counted in `retries`.
  enum class Confirm { kTook, kLost, kNoEffect };
  template <typename Send, typename Took>
  Confirm confirm(Send&& send, Took&& took, std::uint64_t& retries);
  // CONFIG until a 0x20 arrives (two SIP cycles a try, as ARIA's 200 ms); false when none came.
  bool request_config();
  // SETA and SETRA, accelerations and decelerations, as the options ask for them.
  void send_accelerations();
  // The accelerations the options ask for, as the robot clamps them; true when the CONFIG shows them.
  [[nodiscard]] bool accelerations_set() const;
  [[nodiscard]] LinkError error(const std::string& what) const;

  ArcosOptions options_;
  LinkSession session_;
  std::string path_;
  DeviceIdentity identity_;
  std::optional<protocol::ConfigPacket> config_;
  struct Limits {
    std::int64_t trans_vel_max = 0, rot_vel_max = 0;
  };
  std::optional<Limits> limits_;  // from the session's first CONFIG
  std::optional<protocol::SimStat> sim_stat_;
  std::uint64_t sim_stats_ = 0;
  protocol::StandardSip last_sip_{};
  ArcosState state_;
  bool have_raw_ = false;  // a previous SIP of this session to unwrap against
  std::int64_t raw_x_ = 0, raw_y_ = 0, raw_th_ = 0;
  std::uint64_t last_command_sip_ = 0;
  std::uint64_t rejected_at_sip_ = 0;  // the session's rejected bytes at the last SIP
  double mean_sip_bytes_ = 0.0;
  std::uint64_t other_packets_ = 0;
};

}  // namespace wmaze::robot
