// arcos::Server: command handling, the control step and the SIP/CONFIG/ENCODER/IO packets of a P3-DX-SH.
#include "firmware/core/arcos/server.hpp"

#include <cmath>
#include <numbers>

#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/config_packet.hpp"
#include "wmaze/protocol/server_packets.hpp"
#include "wmaze/protocol/sip.hpp"

namespace wmaze::firmware::arcos {
namespace {

namespace cmd = protocol::command;

constexpr const char* kSerial = "wm0001";
constexpr const char* kFirmwareVersion = "1.0";

std::uint16_t clamp_u16(std::int32_t value, std::uint16_t top) {
  if (value < 0) value = -value;
  return static_cast<std::uint16_t>(value > top ? top : value);
}

std::int16_t round_s16(float value) {
  if (value > 32767.0f) return 32767;
  if (value < -32768.0f) return -32768;
  return static_cast<std::int16_t>(std::lround(value));
}

std::int32_t delta(std::int32_t now, std::int32_t then) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(now) - static_cast<std::uint32_t>(then));
}

}  // namespace

Server::Server(const Devices& devices, const link::Identity& identity, SimHook* sim_hook)
    : dev_(devices),
      link_(devices.uart, identity),
      identity_name_(identity.name),
      sim_hook_(sim_hook),
      motion_(params_),
      odometry_(params_.ticks_per_mm, params_.diff_conv),
      sonar_(devices.sonar) {
  dev_.drive.enable(false);
  dev_.drive.command({});
}

void Server::reset_session() {
  // Operating parameters revert to the FLASH defaults on every OPEN and CLOSE (docs/arcos.md §2.1 item 6).
  params_ = Params{};
  motion_.e_stop();
  motion_.hold(false);
  motors_enabled_ = false;
  watchdog_tripped_ = false;
  dev_.drive.command({});
  dev_.drive.enable(false);
  sonar_.enable_arrays(0xFF, false);
  sonar_.restore_default_polling();
  sonar_.set_cycle_ms(params_.sonar_cycle_ms);
  sonar_.clear_fresh();
  bump_stall_ = 0;
  digout_ = 0;
  adsel_ = 0;
  pid_ = {40, 20, 0, 40, 20, 0};
  encoder_stream_ = Stream::kOff;
  io_stream_ = Stream::kOff;
  // The board's streams too: a SIMSTAT stream left on by one client would follow every SIP of the next.
  if (sim_hook_ != nullptr) sim_hook_->session_reset();
}

void Server::on_open(std::uint32_t now_ms) {
  reset_session();
  // OPEN starts the servers: sonar on, SIP stream on; the motors stay disabled until ENABLE 1.
  const std::uint8_t arrays = static_cast<std::uint8_t>((1u << ((dev_.sonar.discs() + 7) / 8)) - 1u);
  sonar_.enable_arrays(arrays, true);
  next_sip_ms_ = now_ms + params_.sip_cycle_ms;
  sip_counts_ = dev_.encoders.counts();
  sip_counts_ms_ = now_ms;
}

void Server::on_close(std::uint32_t) { reset_session(); }

void Server::on_command(const link::Command& c, std::uint32_t) {
  if (watchdog_tripped_) {
    // Communication is back: resume the last setpoints (docs/arcos.md §2.1 item 5).
    watchdog_tripped_ = false;
    motion_.hold(false);
  }
  const std::int32_t arg = c.int_arg();
  switch (c.id) {
    case cmd::kPulse: break;
    case cmd::kPolling: sonar_.set_polling(c.string_arg()); break;
    case cmd::kEnable:
      motors_enabled_ = arg != 0;
      if (!motors_enabled_) motion_.e_stop();
      dev_.drive.enable(motors_enabled_);
      break;
    case cmd::kSetA:
      if (arg >= 0) params_.trans_accel_mm_s2 = clamp_u16(arg, params_.trans_acc_top_mm_s2);
      else params_.trans_decel_mm_s2 = clamp_u16(arg, params_.trans_acc_top_mm_s2);
      break;
    case cmd::kSetRa:
      if (arg >= 0) params_.rot_accel_deg_s2 = clamp_u16(arg, params_.rot_acc_top_deg_s2);
      else params_.rot_decel_deg_s2 = clamp_u16(arg, params_.rot_acc_top_deg_s2);
      break;
    case cmd::kSetV: params_.trans_vel_max_mm_s = clamp_u16(arg, params_.trans_vel_top_mm_s); break;
    case cmd::kSetRv: params_.rot_vel_max_deg_s = clamp_u16(arg, params_.rot_vel_top_deg_s); break;
    case cmd::kSetO: odometry_.reset_pose(); break;
    case cmd::kMove: if (motors_enabled_) motion_.move(static_cast<float>(arg), pose()); break;
    case cmd::kRotate:
    case cmd::kRVel: if (motors_enabled_) motion_.set_rot_velocity(static_cast<float>(arg)); break;
    case cmd::kVel: if (motors_enabled_) motion_.set_velocity(static_cast<float>(arg)); break;
    case cmd::kHead: if (motors_enabled_) motion_.head(static_cast<float>(arg)); break;
    case cmd::kDHead: if (motors_enabled_) motion_.turn_by(static_cast<float>(arg), pose()); break;
    case cmd::kVel2:
      if (motors_enabled_) {
        // Both encodings (ARIA 0x1B + magnitude, Player 0x3B + raw bytes) share the same low 16 bits.
        const protocol::Vel2 v = protocol::vel2_from_arg(arg);
        motion_.set_wheels(static_cast<float>(v.left * params_.vel2_divisor), static_cast<float>(v.right * params_.vel2_divisor));
      }
      break;
    case cmd::kStop: motion_.stop(); break;
    case cmd::kEStop: motion_.e_stop(); break;
    case cmd::kConfig: send_config(); break;
    case cmd::kEncoder:
      encoder_stream_ = stream_mode(arg);
      break;
    case cmd::kIoRequest: io_stream_ = stream_mode(arg); break;
    case cmd::kSonar: {
      // Bit 0: on/off; bits 1-4: which arrays (none = all), as in AROS.
      const auto selected = static_cast<std::uint8_t>((arg >> 1) & 0x0F);
      sonar_.enable_arrays(selected == 0 ? std::uint8_t{0x0F} : selected, (arg & 1) != 0);
      if (sonar_.enabled_arrays() == 0) sonar_.clear_fresh();
      break;
    }
    case cmd::kSonarCycle: sonar_.set_cycle_ms(clamp_u16(arg, 255)); break;
    case cmd::kBumpStall: bump_stall_ = static_cast<std::uint8_t>(arg & 3); break;
    case cmd::kDigOut: {
      const auto mask = static_cast<std::uint8_t>((arg >> 8) & 0xFF);
      const auto states = static_cast<std::uint8_t>(arg & 0xFF);
      digout_ = static_cast<std::uint8_t>((digout_ & ~mask) | (states & mask));
      break;
    }
    case cmd::kAdSel: adsel_ = static_cast<std::uint8_t>(arg & 0xFF); break;
    case cmd::kSimReset:
      // MobileSim: the board's hook puts the body back at its start, and the odometry restarts at 0, 0, 0
      // (docs/arcos.md §3). Without a simulator board a real ARCOS ignores it, and so does this one.
      if (sim_hook_ != nullptr) {
        sim_hook_->command(c, link_);
        odometry_.reset_pose();
      }
      break;
    default:
      if (c.id >= cmd::kRotKp && c.id <= cmd::kTransKi) {
        pid_[static_cast<std::size_t>(c.id - cmd::kRotKp)] = clamp_u16(arg, 0xFFFF);
      } else if (c.id >= cmd::kSimSetPose && c.id <= cmd::kSimExit && sim_hook_ != nullptr) {
        sim_hook_->command(c, link_);
      }
      // Anything else (gripper, arm, sound, baud changes...) is acknowledged by silence, as ARCOS does.
      break;
  }
}

void Server::trip_watchdog() {
  if (watchdog_tripped_ || !link_.is_open()) return;
  watchdog_tripped_ = true;  // no packet for the watchdog time: stop, keep the setpoints
  motion_.hold(true);
}

bool Server::bump_stalled(const hal::DriveStatus& status) const {
  return ((bump_stall_ & 1) != 0 && status.front_bumpers != 0) || ((bump_stall_ & 2) != 0 && status.rear_bumpers != 0);
}

void Server::tick(std::uint32_t now_ms) {
  const std::uint32_t dt_ms = ticked_ ? now_ms - last_tick_ms_ : 0;
  ticked_ = true;
  last_tick_ms_ = now_ms;

  link_.poll(now_ms, *this);
  odometry_.update(dev_.encoders.counts());
  const hal::DriveStatus status = dev_.drive.status();

  if (!link_.is_open()) {
    dev_.drive.command({});
    return;
  }
  if (!external_watchdog_ && now_ms - link_.last_packet_ms() > params_.watchdog_ms) trip_watchdog();
  if (bump_stalled(status)) motion_.e_stop();

  const hal::WheelSpeeds wheels = motion_.step(static_cast<float>(dt_ms) * 0.001f, pose());
  dev_.drive.command(motors_enabled_ ? wheels : hal::WheelSpeeds{});

  sonar_.tick(now_ms);
  if (static_cast<std::int32_t>(now_ms - next_sip_ms_) >= 0) {
    next_sip_ms_ += params_.sip_cycle_ms;
    if (static_cast<std::int32_t>(now_ms - next_sip_ms_) >= 0) next_sip_ms_ = now_ms + params_.sip_cycle_ms;
    send_sip(now_ms, status);
    send_after_sip(status);
  }
}

void Server::send_sip(std::uint32_t now_ms, const hal::DriveStatus& status) {
  const hal::EncoderCounts counts = dev_.encoders.counts();
  const float dt_s = static_cast<float>(now_ms - sip_counts_ms_) * 0.001f;
  const float per_tick = 1.0f / static_cast<float>(params_.ticks_per_mm);
  const float left_mm_s = dt_s > 0.0f ? static_cast<float>(delta(counts.left, sip_counts_.left)) * per_tick / dt_s : 0.0f;
  const float right_mm_s = dt_s > 0.0f ? static_cast<float>(delta(counts.right, sip_counts_.right)) * per_tick / dt_s : 0.0f;
  sip_counts_ = counts;
  sip_counts_ms_ = now_ms;

  const bool stalled = bump_stalled(status);
  std::uint16_t stall_bumpers = static_cast<std::uint16_t>((status.rear_bumpers & 0x7F) << 1 | (status.front_bumpers & 0x7F) << 9);
  if (status.left_stalled || stalled) stall_bumpers |= 0x0001;
  if (status.right_stalled || stalled) stall_bumpers |= 0x0100;
  const float rot_deg_s = 0.5f * (right_mm_s - left_mm_s) * params_.diff_conv * 180.0f / std::numbers::pi_v<float>;

  protocol::StandardSip sip;
  sip.moving = motion_.moving();
  sip.x_pos = odometry_.x_arcos();
  sip.y_pos = odometry_.y_arcos();
  sip.th_pos = odometry_.th_arcos();
  sip.left_vel = round_s16(left_mm_s);
  sip.right_vel = round_s16(right_mm_s);
  sip.battery = status.battery_dv;
  sip.stall_bumpers = stall_bumpers;
  sip.control = motion_.rot_mode() == Motion::RotMode::kHeading
                    ? Odometry::angle_to_arcos(motion_.heading_goal_deg() * std::numbers::pi_v<float> / 180.0f)
                    : odometry_.th_arcos();
  sip.flags = (motors_enabled_ ? 1 : 0) | (sonar_.enabled_arrays() & 0x0F) << 1;
  sip.compass = 0;  // none fitted
  for (const hal::SonarEcho& echo : sonar_.fresh()) sip.sonar[sip.sonar_count++] = {echo.disc, echo.range_mm};
  sonar_.clear_fresh();
  sip.an_port = adsel_;
  sip.dig_in = 0xFF;  // no input pulled low
  sip.dig_out = digout_;
  // Through FAULTFLAGS, as AMRISim sends (docs/arcos.md §4.1).
  sip.battery_x10 = status.battery_dv;
  sip.charge_state = 0xFF;  // unknown
  sip.rot_vel = round_s16(rot_deg_s * 10.0f);
  sip.fault_flags = 0;
  sip.optional_fields = 4;
  std::array<std::uint8_t, protocol::kMaxSendFrameBytes> out;
  link_.send({out.data(), protocol::encode_sip(sip, out)});
  ++sips_sent_;
}

void Server::send_after_sip(const hal::DriveStatus& status) {
  if (io_stream_ != Stream::kOff) {
    send_io(status);
    if (io_stream_ == Stream::kOnce) io_stream_ = Stream::kOff;
  }
  if (encoder_stream_ != Stream::kOff) {
    send_encoders();
    if (encoder_stream_ == Stream::kOnce) encoder_stream_ = Stream::kOff;
  }
  if (sim_hook_ != nullptr) sim_hook_->after_sip(link_);
}

void Server::send_encoders() {
  const hal::EncoderCounts counts = dev_.encoders.counts();
  const protocol::EncoderPacket packet{counts.left, counts.right};
  std::array<std::uint8_t, 16> out;
  link_.send({out.data(), protocol::encode_encoder(packet, out)});
}

void Server::send_io(const hal::DriveStatus& status) {
  protocol::IoPacket io;
  io.dig_in[0] = 0xFF;
  io.dig_in_count = 1;
  io.dig_out[0] = digout_;
  io.dig_out_count = 1;
  io.has_battery_ad = true;
  io.battery_ad = static_cast<std::uint16_t>(status.battery_dv * 1023u / 255u);  // 10-bit A/D
  std::array<std::uint8_t, 24> out;
  link_.send({out.data(), protocol::encode_io(io, out)});
}

void Server::send_config() {
  const Params& p = params_;
  protocol::ConfigPacket c;
  c.robot_type.assign("Pioneer");
  c.subtype.assign("p3dx-sh");
  c.serial_number.assign(kSerial);
  c.name.assign(identity_name_);
  c.firmware_version.assign(kFirmwareVersion);
  c.rot_vel_top = p.rot_vel_top_deg_s;
  c.trans_vel_top = p.trans_vel_top_mm_s;
  c.rot_acc_top = p.rot_acc_top_deg_s2;
  c.trans_acc_top = p.trans_acc_top_mm_s2;
  c.pwm_max = 500;
  c.sip_cycle = p.sip_cycle_ms;
  c.host_baud = 0;  // 9600
  c.front_sonar = 1;
  c.rear_sonar = dev_.sonar.discs() > 8 ? 1 : 0;
  c.low_battery = 110;
  c.rev_count = p.rev_count;
  c.watchdog = p.watchdog_ms;
  c.normal_mpacs = 1;
  c.stall_val = 400;
  c.stall_count = 100;
  c.joy_vel = 300;
  c.joy_rvel = 50;
  c.rot_vel_max = p.rot_vel_max_deg_s;
  c.trans_vel_max = p.trans_vel_max_mm_s;
  c.rot_accel = p.rot_accel_deg_s2;
  c.rot_decel = p.rot_decel_deg_s2;
  c.rot_kp = pid_[0];
  c.rot_kv = pid_[1];
  c.rot_ki = pid_[2];
  c.trans_accel = p.trans_accel_mm_s2;
  c.trans_decel = p.trans_decel_mm_s2;
  c.trans_kp = pid_[3];
  c.trans_kv = pid_[4];
  c.trans_ki = pid_[5];
  c.front_bumps = 5;
  c.rear_bumps = 5;
  c.sonar_cycle = sonar_.cycle_ms();
  c.autobaud = 0;  // no HOSTBAUD exchange (docs/arcos.md §7.12)
  c.ticks_mm = p.ticks_per_mm;
  // Up to the PowerBot charge threshold (as AMRISim), so the byte count stays under 128 (docs/arcos.md §7.1).
  c.fields_present = 57;
  std::array<std::uint8_t, protocol::kMaxSendFrameBytes> out;
  link_.send({out.data(), protocol::encode_config(c, out)});
}

}  // namespace wmaze::firmware::arcos
