// sim::RobotBody: the simulated P3-DX in sim/world's arena, seen by the firmware cores through their HAL:
// wheels (hal::Drive), encoders, the sonar ring (ray casts with a beam width), the four IR sensors, and the
// MobileSim commands SIM_SET_POSE / SIM_RESET / SIM_STAT (arcos::SimHook; the server zeroes the odometry on SIM_RESET).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/core/arcos/server.hpp"
#include "firmware/hal/analog_in.hpp"
#include "firmware/hal/drive.hpp"
#include "firmware/hal/encoders.hpp"
#include "firmware/hal/sonar.hpp"
#include "sim/world/geometry.hpp"
#include "sim/world/rng.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::sim {

struct BodyOptions {
  double diff_conv = 0.0056;  // ARCOS DiffConvFactor: the wheel track is 2 / diff_conv mm (as the firmware's odometry)
  double ticks_per_mm = 128.0;
  double slip_sd = 0.0;        // relative std. dev. of each wheel's encoder travel per step (0 = exact)
  double sonar_beam_rad = 0.5235987755982988;  // 30 deg cone (AMRISim's pioneerSonar)
  int sonar_rays = 7;          // rays across the cone
  double sonar_min_m = 0.1;
  double sonar_max_m = 5.0;
  double sonar_noise_m = 0.0;  // std. dev. added to each range
  // IR sensors under the body (robot frame, metres) and the levels they read on and off the platform.
  std::array<world::Vec2, 4> ir_offsets{{{0.05, 0.05}, {0.05, -0.05}, {-0.05, 0.05}, {-0.05, -0.05}}};
  std::uint8_t ir_on_level = 200;
  std::uint8_t ir_off_level = 20;
  std::uint64_t noise_seed = 1;
};

class RobotBody final : public hal::Drive,
                        public hal::Encoders,
                        public hal::Sonar,
                        public firmware::arcos::SimHook {
 public:
  RobotBody(const world::Scenario& scenario, const BodyOptions& options);

  // Advances the body dt_s with the wheel speeds commanded (stopped where it would meet a wall).
  void step(double dt_s);
  // True pose; set_pose keeps the odometry (SIM_SET_POSE), reset() goes back to the first start.
  [[nodiscard]] const world::Pose& pose() const { return pose_; }
  void set_pose(const world::Pose& pose);
  void reset();
  [[nodiscard]] bool enabled() const { return enabled_; }
  [[nodiscard]] hal::WheelSpeeds commanded() const { return commanded_; }
  [[nodiscard]] bool stalled() const { return status_.left_stalled; }
  // Bumper segments pressed against a wall now (bit i = segment i, five each; see press_bumpers).
  [[nodiscard]] std::uint8_t front_bumpers() const { return status_.front_bumpers; }
  [[nodiscard]] std::uint8_t rear_bumpers() const { return status_.rear_bumpers; }
  [[nodiscard]] double travelled_m() const { return travelled_m_; }

  // Range the disc would echo at the current pose, metres (the cone's nearest wall, capped).
  [[nodiscard]] double sonar_range_m(int disc);
  // The range of the disc's last firing, metres (infinity: not fired yet); for watchers, which must not fire.
  [[nodiscard]] double last_range_m(int disc) const { return last_range_m_[static_cast<std::size_t>(disc)]; }
  // How many times the body was put somewhere (SIM_SET_POSE, SIM_RESET, the control socket's pose).
  [[nodiscard]] std::uint64_t placements() const { return placements_; }
  // The level IR channel i reads now.
  [[nodiscard]] std::uint8_t ir_level(int channel) const;
  [[nodiscard]] bool over_platform() const;

  // The IR board's analog inputs, bound to this body.
  class IrInputs final : public hal::AnalogIn {
   public:
    explicit IrInputs(const RobotBody& body) : body_(&body) {}

   private:
    std::uint8_t do_channels() const override { return 4; }
    std::uint8_t do_read(std::uint8_t channel) override { return body_->ir_level(channel); }
    const RobotBody* body_;
  };

  // SIM_STAT counters (sim_interval: virtual ms per SIP).
  void set_intervals(std::uint16_t sim_ms, std::uint16_t real_ms) {
    sim_interval_ms_ = sim_ms;
    real_interval_ms_ = real_ms;
  }
  [[nodiscard]] std::uint64_t sim_commands() const { return sim_commands_; }

 private:
  // hal::Drive
  void do_enable(bool on) override { enabled_ = on; }
  void do_command(hal::WheelSpeeds speeds) override { commanded_ = speeds; }
  hal::DriveStatus do_status() const override { return status_; }
  // hal::Encoders
  hal::EncoderCounts do_counts() const override;
  // hal::Sonar
  std::uint8_t do_discs() const override { return 16; }
  void do_fire(std::uint8_t disc) override;
  bool do_collect(hal::SonarEcho& out) override;
  // arcos::SimHook
  void do_command(const firmware::link::Command& command, firmware::link::Link& link) override;
  void do_after_sip(firmware::link::Link& link) override;
  void do_session_reset() override { simstat_mode_ = 0; }
  void send_simstat(firmware::link::Link& link);
  void press_bumpers();

  const world::Scenario* scenario_;
  BodyOptions options_;
  world::Rng rng_;
  world::Pose pose_;
  bool enabled_ = false;
  hal::WheelSpeeds commanded_{};
  hal::DriveStatus status_{};
  double left_mm_ = 0.0;  // encoder travel
  double right_mm_ = 0.0;
  double travelled_m_ = 0.0;
  bool pending_echo_ = false;
  std::array<double, 16> last_range_m_;
  std::uint64_t placements_ = 0;
  hal::SonarEcho echo_{};
  int simstat_mode_ = 0;  // SIM_STAT: 0 off, 2 one per SIP
  std::uint16_t sim_interval_ms_ = 100;
  std::uint16_t real_interval_ms_ = 100;
  std::uint64_t sim_commands_ = 0;
};

}  // namespace wmaze::sim
