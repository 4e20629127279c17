// robot::ArcosClient: session set-up as ARIA does it, then SIPs into ArcosState (docs/arcos.md §2.2, §4.1).
#include "robot/arcos_client.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/packet_types.hpp"

namespace wmaze::robot {

namespace {
constexpr double kAngleUnitRad = 2.0 * std::numbers::pi / 4096.0;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

int to_int(double v) { return static_cast<int>(std::lround(v)); }

// The shortest signed difference of two values on a ring of `modulus` units.
std::int64_t ring_delta(std::int64_t now, std::int64_t before, std::int64_t modulus) {
  std::int64_t d = (now - before) % modulus;
  if (d < 0) d += modulus;
  if (d >= modulus / 2) d -= modulus;
  return d;
}
}  // namespace

ArcosClient::ArcosClient(asio::io_context& io, ArcosOptions options)
    : options_(options), session_(io, "pioneer") {
  state_.sonar_m.fill(std::numeric_limits<double>::infinity());
  session_.set_on_frame([this](const protocol::FrameView& f) { on_frame(f); });
}

void ArcosClient::connect(const std::string& path) {
  path_ = path;
  session_.open(path, options_.session.baud);
  open_session();
}

void ArcosClient::open_session() {
  identity_ = session_.handshake(options_.session);
  have_raw_ = false;
  // ARIA: OPEN carries an int; then CONFIG every 200 ms until the 0x20 arrives.
  session_.send_int(protocol::command::kOpen, 1);
  config_.reset();
  const auto deadline = std::chrono::steady_clock::now() + options_.config_timeout;
  while (!config_ && std::chrono::steady_clock::now() < deadline && !session_.lost()) {
    session_.send_int(protocol::command::kConfig, 1);
    session_.run_until([this] { return config_.has_value(); }, std::chrono::milliseconds(200));
  }
  if (config_ && config_->sip_cycle > 0) options_.sip_cycle_s = static_cast<double>(config_->sip_cycle) / 1000.0;
  if (options_.trans_accel_mm_s2 > 0) {
    session_.send_int(protocol::command::kSetA, options_.trans_accel_mm_s2);
    session_.send_int(protocol::command::kSetA, -options_.trans_accel_mm_s2);
  }
  if (options_.rot_accel_deg_s2 > 0) {
    session_.send_int(protocol::command::kSetRa, options_.rot_accel_deg_s2);
    session_.send_int(protocol::command::kSetRa, -options_.rot_accel_deg_s2);
  }
  if (options_.enable_sonar) session_.send_int(protocol::command::kSonar, 1);
  if (options_.enable_motors) session_.send_int(protocol::command::kEnable, 1);
  last_command_sip_ = state_.sips;
  const std::uint64_t before = state_.sips;
  if (!session_.run_until([&] { return state_.sips > before || session_.lost(); }, options_.sip_timeout) ||
      session_.lost())
    throw LinkError("pioneer " + path_ + ": no SIP after OPEN");
}

void ArcosClient::disconnect() {
  if (session_.is_open() && !session_.lost()) {
    session_.send_int(protocol::command::kEnable, 0);
    session_.send_int(protocol::command::kClose, 1);
  }
  session_.close();
}

bool ArcosClient::reconnect() {
  for (int i = 0; i < options_.reconnect_tries; ++i) {
    ++session_.stats().reconnects;
    try {
      session_.open(path_, options_.session.baud);
      open_session();
      return true;
    } catch (const io::IoError&) {
      // The device (or its link) is not back yet: wait a little on the wall clock and retry.
      session_.run_until([] { return false; }, std::chrono::milliseconds(200));
    } catch (const LinkError&) {
    }
  }
  return false;
}

void ArcosClient::on_frame(const protocol::FrameView& frame) {
  switch (frame.id()) {
    case protocol::packet::kSipStopped:
    case protocol::packet::kSipMoving: {
      protocol::StandardSip sip;
      const protocol::DecodeStatus st = protocol::decode_sip(frame, sip);
      if (st == protocol::DecodeStatus::kOk || st == protocol::DecodeStatus::kExtraBytes ||
          st == protocol::DecodeStatus::kPartialField)
        on_sip(sip);
      break;
    }
    case protocol::packet::kConfig: {
      protocol::ConfigPacket c;
      protocol::decode_config(frame, c);
      config_ = c;
      break;
    }
    case protocol::packet::kSimStat: {
      protocol::SimStat s;
      if (protocol::decode_simstat(frame, s) != protocol::DecodeStatus::kWrongId) {
        sim_stat_ = s;
        ++sim_stats_;
      }
      break;
    }
    case protocol::packet::kEncoder: break;
    default: ++other_packets_; break;
  }
}

void ArcosClient::on_sip(const protocol::StandardSip& sip) {
  last_sip_ = sip;
  ++state_.sips;
  state_.robot_time_s = static_cast<double>(state_.sips) * options_.sip_cycle_s;
  const std::int64_t x = sip.x_pos & 0x7FFF;
  const std::int64_t y = sip.y_pos & 0x7FFF;
  const std::int64_t th = sip.th_pos;
  if (have_raw_) {
    // Odometry is integrated from deltas, so it stays continuous across wraps and reconnects.
    state_.x_m += static_cast<double>(ring_delta(x, raw_x_, 0x8000)) / 1000.0;
    state_.y_m += static_cast<double>(ring_delta(y, raw_y_, 0x8000)) / 1000.0;
    state_.heading_rad += static_cast<double>(ring_delta(th, raw_th_, 4096)) * kAngleUnitRad;
  }
  have_raw_ = true;
  raw_x_ = x;
  raw_y_ = y;
  raw_th_ = th;
  state_.left_mps = static_cast<double>(sip.left_vel) / 1000.0;
  state_.right_mps = static_cast<double>(sip.right_vel) / 1000.0;
  if (sip.optional_fields >= 3) {
    state_.rot_vel_rps = static_cast<double>(sip.rot_vel) / 10.0 * kRadPerDeg;
  } else {
    state_.rot_vel_rps = (state_.right_mps - state_.left_mps) * 1000.0 / 2.0 * 0.0056;
  }
  state_.moving = sip.moving;
  state_.flags = static_cast<std::uint16_t>(sip.flags);
  state_.motors_enabled = (sip.flags & 1) != 0;
  state_.left_stalled = (sip.stall_bumpers & 0x1) != 0;
  state_.right_stalled = (sip.stall_bumpers & 0x100) != 0;
  state_.battery_v = static_cast<double>(sip.battery) / 10.0;
  for (const protocol::SonarReading& r : sip.readings()) {
    if (r.number >= kSonarDiscs) continue;
    state_.sonar_m[r.number] = static_cast<double>(r.range_mm) / 1000.0;
    state_.sonar_sip[r.number] = state_.sips;
    ++state_.sonar_readings;
  }
}

bool ArcosClient::sent(bool ok) {
  if (ok) last_command_sip_ = state_.sips;
  return ok;
}

bool ArcosClient::command(std::uint8_t number) { return sent(session_.send_command(number)); }
bool ArcosClient::command_int(std::uint8_t number, std::int32_t value) {
  return sent(session_.send_int(number, value));
}
bool ArcosClient::vel(double speed_mps) { return command_int(protocol::command::kVel, to_int(speed_mps * 1000.0)); }
bool ArcosClient::rvel(double turn_rate_rps) {
  return command_int(protocol::command::kRVel, to_int(turn_rate_rps / kRadPerDeg));
}
bool ArcosClient::vel2(double left_mps, double right_mps, protocol::Vel2Encoding encoding) {
  auto units = [](double mps) {
    return static_cast<std::int8_t>(std::clamp(to_int(mps * 1000.0 / 20.0), -127, 127));
  };
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  const std::size_t n = protocol::encode_vel2({units(left_mps), units(right_mps)}, encoding, buf);
  return sent(session_.send(std::span(buf.data(), n)));
}
bool ArcosClient::stop() { return command(protocol::command::kStop); }
bool ArcosClient::e_stop() { return command_int(protocol::command::kEStop, 1); }
bool ArcosClient::enable(bool on) { return command_int(protocol::command::kEnable, on ? 1 : 0); }
bool ArcosClient::pulse() { return command(protocol::command::kPulse); }

bool ArcosClient::sim_set_pose(double x_m, double y_m, double heading_rad) {
  protocol::SimPose p;
  p.x_mm = std::llround(x_m * 1000.0);
  p.y_mm = std::llround(y_m * 1000.0);
  p.th_deg = std::llround(heading_rad / kRadPerDeg);
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  const std::size_t n = protocol::encode_sim_set_pose(p, buf);
  return sent(session_.send(std::span(buf.data(), n)));
}

bool ArcosClient::sim_reset() { return command(protocol::command::kSimReset); }

std::optional<protocol::SimStat> ArcosClient::sim_stat(std::chrono::milliseconds timeout) {
  const std::uint64_t before = sim_stats_;
  if (!command_int(protocol::command::kSimStat, 1)) return std::nullopt;
  if (!session_.run_until([&] { return sim_stats_ > before || session_.lost(); }, timeout) || sim_stats_ == before)
    return std::nullopt;
  return sim_stat_;
}

void ArcosClient::keep_alive() {
  if (state_.sips >= last_command_sip_ + static_cast<std::uint64_t>(options_.keepalive_sips)) pulse();
}

bool ArcosClient::wait_sips(int count) {
  const std::uint64_t target = state_.sips + static_cast<std::uint64_t>(std::max(count, 0));
  while (state_.sips < target) {
    const std::uint64_t before = state_.sips;
    if (!session_.run_until([&] { return state_.sips > before || session_.lost(); }, options_.sip_timeout) ||
        session_.lost())
      return false;
    keep_alive();
  }
  return true;
}

}  // namespace wmaze::robot
