// arcos::Server: the Pioneer 3-DX-SH ARCOS server core (motion, odometry, sonar, SIP stream), driven by tick(now).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "firmware/core/arcos/motion.hpp"
#include "firmware/core/arcos/odometry.hpp"
#include "firmware/core/arcos/params.hpp"
#include "firmware/core/arcos/sonar_scheduler.hpp"
#include "firmware/core/link/link.hpp"
#include "firmware/hal/drive.hpp"
#include "firmware/hal/encoders.hpp"
#include "firmware/hal/sonar.hpp"
#include "firmware/hal/uart.hpp"

namespace wmaze::firmware::arcos {

// Lets a board (the simulator's) handle the SIM_* commands 224-239 and add packets after each SIP.
class SimHook {
 public:
  // A command in 224..239 (SIM_SET_POSE .. SIM_EXIT) while open; send replies through `link`.
  void command(const link::Command& command, link::Link& link) { do_command(command, link); }
  // Called right after every standard SIP (SIM_STAT 2 wants one SIMSTAT per SIP).
  void after_sip(link::Link& link) { do_after_sip(link); }
  // A session begins or ends (OPEN, CLOSE): what a client asked for (the SIMSTAT stream) ends with it.
  void session_reset() { do_session_reset(); }

 protected:
  SimHook() = default;
  SimHook(const SimHook&) = default;
  SimHook& operator=(const SimHook&) = default;
  ~SimHook() = default;

 private:
  virtual void do_command(const link::Command& command, link::Link& link) = 0;
  virtual void do_after_sip(link::Link& link) = 0;
  virtual void do_session_reset() = 0;
};

struct Devices {
  hal::Uart& uart;
  hal::Drive& drive;
  hal::Encoders& encoders;
  hal::Sonar& sonar;
};

// ARCOS' answer to SYNC2 for this server (class Pioneer, subclass p3dx-sh, docs/arcos.md §2.1).
inline constexpr link::Identity kP3dxIdentity{"wmaze", "Pioneer", "p3dx-sh"};

class Server {
 public:
  Server(const Devices& devices, const link::Identity& identity = kP3dxIdentity, SimHook* sim_hook = nullptr);

  // One step at board time now_ms: read commands, integrate odometry, run the profile, drive, send due packets.
  void tick(std::uint32_t now_ms);

  // Link callbacks.
  void on_open(std::uint32_t now_ms);
  void on_close(std::uint32_t now_ms);
  void on_command(const link::Command& command, std::uint32_t now_ms);

  const link::Link& link() const { return link_; }
  // The inter-byte timeout of the client link, board ms (link::Link::set_inter_byte_timeout_ms).
  void set_inter_byte_timeout_ms(std::uint16_t ms) { link_.set_inter_byte_timeout_ms(ms); }
  // The board measures the watchdog in a clock of its own (the simulator's wall clock, for clients that pace
  // themselves by it at --speed max): tick() stops tripping it, trip_watchdog() does.
  void set_external_watchdog(bool on) { external_watchdog_ = on; }
  // Holds the robot as a watchdog trip does, until the next command (nothing when closed or already tripped).
  void trip_watchdog();
  const Motion& motion() const { return motion_; }
  const Odometry& odometry() const { return odometry_; }
  const Params& params() const { return params_; }
  const SonarScheduler& sonar() const { return sonar_; }
  bool motors_enabled() const { return motors_enabled_; }
  bool watchdog_tripped() const { return watchdog_tripped_; }
  std::uint32_t sips_sent() const { return sips_sent_; }

 private:
  enum class Stream : std::uint8_t { kOff, kOnce, kContinuous };
  static Stream stream_mode(std::int32_t arg) { return arg <= 0 ? Stream::kOff : (arg == 1 ? Stream::kOnce : Stream::kContinuous); }

  void reset_session();
  PoseFeedback pose() const { return {odometry_.distance_mm(), odometry_.heading_deg()}; }
  bool bump_stalled(const hal::DriveStatus& status) const;
  void send_sip(std::uint32_t now_ms, const hal::DriveStatus& status);
  void send_config();
  void send_encoders();
  void send_io(const hal::DriveStatus& status);
  void send_after_sip(const hal::DriveStatus& status);

  Devices dev_;
  link::Link link_;
  const char* identity_name_;
  SimHook* sim_hook_;
  Params params_{};
  Motion motion_;
  Odometry odometry_;
  SonarScheduler sonar_;

  bool motors_enabled_ = false;
  bool watchdog_tripped_ = false;
  bool external_watchdog_ = false;
  bool ticked_ = false;
  std::uint32_t last_tick_ms_ = 0;
  std::uint32_t next_sip_ms_ = 0;
  std::uint32_t sips_sent_ = 0;
  std::uint8_t bump_stall_ = 0;  // BUMPSTALL: 0 none, 1 front, 2 rear, 3 either
  std::uint8_t digout_ = 0;
  std::uint8_t adsel_ = 0;
  std::array<std::uint16_t, 6> pid_{40, 20, 0, 40, 20, 0};  // ROTKP ROTKV ROTKI TRANSKP TRANSKV TRANSKI
  Stream encoder_stream_ = Stream::kOff;
  Stream io_stream_ = Stream::kOff;
  // Encoder counts at the previous SIP, for the measured wheel speeds it reports.
  hal::EncoderCounts sip_counts_{};
  std::uint32_t sip_counts_ms_ = 0;
};

}  // namespace wmaze::firmware::arcos
