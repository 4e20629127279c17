// app::run_on_devices: the same experiment loop as `wmaze train`, with PioneerRobot as the robot.
#include "run/device_run.hpp"

#include <asio/io_context.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "run/camera_perception.hpp"
#include "cli/number_options.hpp"
#include "cli/output.hpp"
#include "io/dc1394_camera.hpp"
#include "io/file_camera.hpp"
#include "io/serial_port.hpp"
#include "io/sim_camera.hpp"
#include "io/usb_devices.hpp"
#include "robot/sim_clock.hpp"
#include "report/report.hpp"
#include "robot/pioneer_robot.hpp"
#include "sim/world/kinematics.hpp"
#include "vision/calibration.hpp"
#include "vision/vision_config.hpp"

namespace wmaze::app {

void add_device_options(CLI::App& cmd, DeviceOptions& d, bool with_paths) {
  if (with_paths) {
    cmd.add_option("--pioneer", d.pioneer, "Pioneer serial port: a tty path, VID:PID[/SERIAL] (see `wmaze devices`) or tcp:HOST:PORT (wmaze-sim --tcp, MobileSim)")->required();
    cmd.add_option("--ir", d.ir, "IR-board serial port: a tty path or VID:PID[/SERIAL]")->required();
    cmd.add_option_function<std::vector<std::string>>(
           "--camera",
           [&d](const std::vector<std::string>& specs) {
             d.camera = specs.front();
             d.more_cameras.assign(specs.begin() + 1, specs.end());
           },
           "Camera source: sim:PATH (wmaze-sim's camera socket), or one per camera in the vector's order: "
           "dc1394:[GUID|INDEX] (FireWire), files:DIR|VIDEO (replay); these go through the §3.4 pipeline")
        ->required()
        ->expected(1, 8);
    cmd.add_option("--calibration", d.calibrations,
                   "For dc1394/files cameras: the calibration file (wmaze vision calibrate), one for all or one per "
                   "--camera");
  }
  cmd.add_flag("--vision", d.vision,
               "Perceive through the simulator's rendered camera images and the §3.4 panel pipeline instead of its "
               "blob-finder vector (dc1394/files cameras always go through it)");
  cmd.add_option("--vision-config", d.vision_config, "With --vision: the pipeline's settings (default scenarios/vision/SCENARIO.toml)");
  cmd.add_option("--baud", d.baud, "Serial line rate of both devices")
      ->default_val(9600)
      ->check([](const std::string& v) {  // a whole number by now (cli::check_numbers)
        const long long b = std::stoll(v);
        return b > 0 && io::is_supported_baud(static_cast<unsigned>(b)) ? std::string() : io::unsupported_baud(v);
      });
  cmd.add_flag("--radio-preamble", d.radio_preamble, "Write ARIA's radio-modem string WMS2\\r before the handshake");
  cmd.add_flag("--lab-timing", d.lab_timing, "Do not stop between actions (thesis §3.2.2.1)");
  cmd.add_option("--avoid-trigger", d.avoid_trigger_m, "Front-sonar reading (m) that starts obstacle avoidance")
      ->default_val(0.8)->check(cli::range(0.1, 5.0));
  cmd.add_option("--accel", d.trans_accel_mm_s2, "Translational acceleration to set (mm/s^2, 0 = the robot's)")
      ->default_val(2000)->check(cli::range(0, 2000));
  cmd.add_option("--rot-accel", d.rot_accel_deg_s2, "Rotational acceleration to set (deg/s^2, 0 = the robot's)")
      ->default_val(300)->check(cli::range(0, 300));
  cmd.add_option("--position-fix", d.position_fix,
                 "Between episodes: sim (SIM_SET_POSE), wall (§3.3: 135 deg, wall, corner, sonar fix, drive to the "
                 "start; the robot starts at the scenario's first start) or none (placed by hand)")
      ->check(CLI::IsMember({"sim", "wall", "none"}));
  cmd.add_option("--reconnect-window", d.reconnect_window_s,
                 "After a lost link, keep reconnecting for this many seconds (wall clock: an outage has no robot "
                 "time); the episode it interrupted is run again")
      ->default_val(10.0)->check(CLI::Range(0.0, 3600.0));
  cmd.add_option("--episode-redos", d.episode_redos,
                 "How often a faulty episode (link outage, start not reached, platform found below the geometric "
                 "floor) is run again before the run gives up")
      ->default_val(3)->check(CLI::Range(0, 100));
}

experiment::EpisodeCheck floor_check(const world::Scenario& s) {
  const double step = world::longest_move_m(s);
  const world::Vec2 centre = s.platform.centre;
  const double radius = s.platform.radius_m;
  return [step, centre, radius](const experiment::EpisodeRecord& r) -> std::string {
    if (!r.found || step <= 0.0) return {};
    const int floor = world::floor_moves({r.start.x_m, r.start.y_m}, centre, radius, step);
    if (r.moves >= floor) return {};
    char why[160];
    std::snprintf(why, sizeof why, "found the platform in %d moves, below the geometric floor of %d from (%.2f, %.2f)",
                  r.moves, floor, r.start.x_m, r.start.y_m);
    return why;
  };
}

namespace {

std::string resolve(const std::string& name, const char* what) {
  if (!io::is_usb_device_name(name)) return name;
  std::string why;
  const auto path = io::resolve_serial_device(name, io::list_usb_serial(), &why);
  if (!path) throw UsageError(std::string("--") + what + " " + name + ": " + why);
  return *path;
}

// dc1394 / files cameras, each with its calibration, through the §3.4 pipeline; UsageError for bad input.
std::unique_ptr<PipelinePerception> camera_perception(const DeviceOptions& d, const world::Scenario& s) {
  std::vector<std::string> specs{d.camera};
  specs.insert(specs.end(), d.more_cameras.begin(), d.more_cameras.end());
  if (d.calibrations.empty()) {
    throw UsageError("--camera " + d.camera + ": give --calibration FILE for it (wmaze vision calibrate makes one)");
  }
  if (d.calibrations.size() > 1 && d.calibrations.size() != specs.size()) {
    throw UsageError("--calibration: give one file for all cameras or one per --camera (" + std::to_string(specs.size()) + "), not " +
                     std::to_string(d.calibrations.size()));
  }
  std::vector<vision::CameraCalibration> calibrations;
  try {
    for (std::size_t i = 0; i < specs.size(); ++i) {
      calibrations.push_back(vision::load_calibration(d.calibrations.size() == 1 ? d.calibrations[0] : d.calibrations[i]));
    }
  } catch (const std::exception& e) {
    throw UsageError(std::string("--calibration: ") + e.what());
  }
  vision::VisionConfig config;
  try {
    config = vision_config_for(d.vision_config, s.name);
  } catch (const std::exception& e) {
    throw UsageError(std::string("--vision-config: ") + e.what());
  }
  if (config.bins_per_camera() * static_cast<int>(specs.size()) != s.perception_size()) {
    throw UsageError(std::to_string(specs.size()) + " camera(s) x " + std::to_string(config.bins_per_camera()) + " bins (" + config.source +
                     ") = " + std::to_string(config.bins_per_camera() * static_cast<int>(specs.size())) +
                     " values, but scenario " + s.name + "'s perceptual vector has " + std::to_string(s.perception_size()));
  }
  std::vector<std::unique_ptr<io::CameraSource>> sources;
  for (const std::string& spec_text : specs) {
    io::CameraSpec spec;
    try {
      spec = io::parse_camera_spec(spec_text);
    } catch (const io::CameraError& e) {
      throw UsageError(std::string("--camera: ") + e.what());
    }
    std::unique_ptr<io::CameraSource> camera = io::open_camera(spec);
    if (!camera) throw UsageError("--camera " + spec_text + ": wmaze-sim's socket cannot be mixed with other cameras");
    sources.push_back(std::move(camera));
  }
  return std::make_unique<PipelinePerception>(config, std::move(sources), calibrations);
}

// The one robot, handed to the experiment for each trial in turn (threads = 1); after each action it tells `after_act`.
class RobotRef final : public experiment::Robot {
 public:
  RobotRef(experiment::Robot& r, const std::function<void()>& after_act) : r_(&r), after_act_(&after_act) {}
  [[nodiscard]] int perception_size() const override { return r_->perception_size(); }
  void perceive(Eigen::VectorXf& out) override { r_->perceive(out); }
  experiment::StepOutcome act(int action) override {
    const experiment::StepOutcome o = r_->act(action);
    if (*after_act_) (*after_act_)();
    return o;
  }
  void start_episode(const experiment::Pose& start) override {
    r_->start_episode(start);
    if (*after_act_) (*after_act_)();
  }
  [[nodiscard]] experiment::Pose pose() const override { return r_->pose(); }

 private:
  experiment::Robot* r_;
  const std::function<void()>* after_act_;
};

robot::ArcosOptions arcos_options(const DeviceOptions& d) {
  robot::ArcosOptions ao;
  ao.session.baud = d.baud;
  ao.session.radio_preamble = d.radio_preamble;
  ao.trans_accel_mm_s2 = d.trans_accel_mm_s2;
  ao.rot_accel_deg_s2 = d.rot_accel_deg_s2;
  ao.reconnect_window = std::chrono::milliseconds(std::llround(d.reconnect_window_s * 1000.0));
  return ao;
}

robot::IrOptions ir_options(const DeviceOptions& d) {
  robot::IrOptions iro;
  iro.session.baud = d.baud;
  iro.reconnect_window = std::chrono::milliseconds(std::llround(d.reconnect_window_s * 1000.0));
  return iro;
}

// The robot's behaviours from the scenario (actions, step, avoidance, arena, platform) and the device options.
robot::PioneerOptions pioneer_options(const world::Scenario& s, const DeviceOptions& d) {
  robot::PioneerOptions po;
  for (const world::Action& a : s.actions) po.actions.push_back({a.speed_mps, a.turn_rate_rps});
  po.step_s = s.step_s;
  po.lab_timing = d.lab_timing;
  po.avoidance.trigger_m = d.avoid_trigger_m;
  po.avoidance.away_rad = s.avoidance.away_rad;
  po.position_fix = d.position_fix == "sim"    ? robot::PositionFix::kSimSetPose
                    : d.position_fix == "wall" ? robot::PositionFix::kWall
                                               : robot::PositionFix::kNone;
  po.arena = {s.min_corner().x, s.min_corner().y, s.max_corner().x, s.max_corner().y};
  if (!s.starts.empty()) po.initial_pose = experiment::Pose{s.starts.front().x_m, s.starts.front().y_m, s.starts.front().heading_rad};
  else po.initial_pose = experiment::Pose{s.centre().x, s.centre().y, 0.0};
  // The IR sensors sit under the body: a detection puts the centre within the platform's radius plus the body's.
  po.platform = robot::PioneerOptions::Platform{s.platform.centre.x, s.platform.centre.y, s.platform.radius_m,
                                                s.robot_radius_m};
  return po;
}

// The links as the devices report them: counters of both clients, the latest sonar ranges, the IR level.
view::LinkCounters link_counters(const robot::ArcosClient& arcos, const robot::IrClient& ir, const robot::PioneerRobot& pioneer) {
  view::LinkCounters c;
  const robot::LinkStats a = arcos.stats();
  const robot::LinkStats b = ir.stats();
  c.frames = static_cast<std::int64_t>(a.frames + b.frames);
  c.pioneer_frames = static_cast<std::int64_t>(a.frames);
  c.ir_frames = static_cast<std::int64_t>(b.frames);
  c.rejected = static_cast<std::int64_t>(a.rejected_bytes + b.rejected_bytes);
  c.reconnects = static_cast<std::int64_t>(pioneer.reconnects());
  const robot::ArcosState& st = arcos.state();
  c.sonar_m.assign(st.sonar_m.begin(), st.sonar_m.end());
  c.ir = ir.state().detected ? 1 : 0;
  c.ir_events = static_cast<std::int64_t>(ir.state().platform_events);
  return c;
}

}  // namespace

DeviceRunResult run_on_devices(const RunOptions& o, const Prepared& p, const DeviceOptions& d,
                               const experiment::ProgressFn& progress, DeviceRunResult* finished, const LinkSink& links) {
  const world::Scenario& s = p.scenario.scenario;
  // Real (or replayed) cameras through the pipeline; checked before any device is opened.
  std::unique_ptr<PipelinePerception> pipeline;
  if (!io::is_sim_camera_spec(d.camera)) pipeline = camera_perception(d, s);
  else if (!d.more_cameras.empty()) throw UsageError("--camera " + d.camera + ": wmaze-sim's socket serves every camera; give it alone");
  asio::io_context io;
  robot::ArcosClient arcos(io, arcos_options(d));
  robot::IrClient ir(io, ir_options(d));
  io::SimCamera camera(io);
  // Before the first byte goes out: the simulator's clock does not move until the first report.
  std::optional<robot::SimClock> clock;
  if (!d.sim_clock.empty()) clock.emplace(io, d.sim_clock, arcos.session(), ir.session());
  if (!pipeline && d.vision) {
    pipeline = sim_socket_perception(d.camera, vision_config_for(d.vision_config, s.name), s.name, s.perception_size());
  } else if (!pipeline) {
    camera.connect(d.camera);
  }
  arcos.connect(resolve(d.pioneer, "pioneer"));
  ir.connect(resolve(d.ir, "ir"));
  robot::PioneerRobot::Camera perceive = [&camera] { return camera.frame(); };
  if (pipeline) perceive = [&pipeline] { return pipeline->perceive(); };

  robot::PioneerRobot pioneer(arcos, ir, perceive, s.perception_size(), pioneer_options(s, d));

  DeviceRunResult r;
  r.pioneer_identity = arcos.identity().name + " (" + arcos.identity().robot_class + " " + arcos.identity().subclass + ")";
  r.ir_identity = ir.identity().name + " (" + ir.identity().robot_class + " " + ir.identity().subclass + ")";
  r.run.config = make_config(o, p);
  r.run.config.threads = 1;
  r.run.config.episode_redos = d.episode_redos;
  const double robot0 = arcos.state().robot_time_s;
  const auto wall0 = std::chrono::steady_clock::now();
  std::function<void()> report;
  if (links) report = [&] { links(link_counters(arcos, ir, pioneer)); };
  const experiment::RobotFactory factory = [&pioneer, &report](int) -> std::unique_ptr<experiment::Robot> {
    return std::make_unique<RobotRef>(pioneer, report);
  };
  // Summaries and counters, also for a run that gave up (of what it finished).
  const auto fill = [&](DeviceRunResult& out) {
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    out.robot_s = arcos.state().robot_time_s - robot0;
    out.run.untrained = experiment::summarise(out.run.result, experiment::Phase::untrained);
    out.run.training = experiment::summarise(out.run.result, experiment::Phase::training);
    out.run.evaluation = experiment::summarise(out.run.result, experiment::Phase::evaluation);
    out.steps = pioneer.steps();
    out.avoidances = pioneer.avoidances();
    out.reconnects = pioneer.reconnects();
    out.pioneer = arcos.stats();
    out.ir = ir.stats();
    out.ir_recovered = ir.state().recovered;
    out.perception = !pipeline                         ? std::string("blob-finder vector")
                     : io::is_sim_camera_spec(d.camera) ? "rendered images -> panel pipeline (" + pipeline->config().source + ")"
                                                        : "camera images -> panel pipeline (" + pipeline->config().source + ")";
    out.camera_frames = pipeline ? pipeline->perceptions() : camera.frames();
    out.fixes = pioneer.fixes();
    out.fix_robot_s = pioneer.fix_robot_s();
  };
  try {
    r.run.result = experiment::run_experiment(r.run.config, factory, p.state_function(), progress, floor_check(s),
                                              finished != nullptr ? &finished->run.result : nullptr);
  } catch (const std::exception& e) {
    if (finished != nullptr) {
      finished->run.config = r.run.config;
      finished->pioneer_identity = r.pioneer_identity;
      finished->ir_identity = r.ir_identity;
      finished->fault = e.what();
      fill(*finished);
    }
    if (!arcos.lost()) {
      arcos.vel(0.0);
      arcos.rvel(0.0);
    }
    arcos.disconnect();
    ir.disconnect();
    throw;
  }
  fill(r);
  arcos.vel(0.0);
  arcos.rvel(0.0);
  arcos.disconnect();
  ir.disconnect();
  return r;
}

namespace {

nlohmann::json link_json(const robot::LinkStats& l) {
  return nlohmann::json{{"frames", l.frames},
                        {"rejected_bytes", l.rejected_bytes},
                        {"bad_checksums", l.bad_checksums},
                        {"handshake_attempts", l.handshake_attempts},
                        {"reconnects", l.reconnects},
                        {"retries",
                         {{"open", l.open_retries},
                          {"config", l.config_retries},
                          {"enable", l.enable_retries},
                          {"sonar", l.sonar_retries},
                          {"pose", l.pose_retries},
                          {"stop", l.stop_retries},
                          {"motion", l.motion_retries},
                          {"limits", l.limit_retries}}},
                        {"flushes", l.flushes}};
}

std::uint64_t retries(const robot::LinkStats& l) {
  return l.open_retries + l.config_retries + l.enable_retries + l.sonar_retries + l.pose_retries + l.stop_retries +
         l.motion_retries + l.limit_retries;
}

}  // namespace

nlohmann::json device_summary(const DeviceRunResult& r) {
  nlohmann::json redos = nlohmann::json::array();
  for (const experiment::EpisodeRedo& e : r.run.result.redos) {
    redos.push_back({{"trial", e.trial}, {"phase", experiment::to_string(e.phase)}, {"episode", e.episode}, {"reason", e.reason}});
  }
  nlohmann::json j = {{"status", r.fault.empty() ? "complete" : "partial"},
                      {"valid", r.fault.empty()},
                      {"links", {{"pioneer", link_json(r.pioneer)}, {"ir", link_json(r.ir)}, {"reconnects", r.reconnects},
                                 {"ir_recovered", r.ir_recovered}}},
                      {"episodes_redone", r.run.result.redos.size()},
                      {"redos", redos}};
  if (!r.fault.empty()) j["fault"] = r.fault;
  return j;
}

void print_device_run(const RunOptions& o, const Prepared& p, const DeviceRunResult& r, bool json,
                      const std::string& folder) {
  const double rtf = r.wall_s > 0 ? r.robot_s / r.wall_s : 0.0;
  if (json) {
    nlohmann::json j = {{"scenario", p.scenario.scenario.name},
                        {"seed", o.seed},
                        {"trials", o.trials},
                        {"robot_s", r.robot_s},
                        {"wall_s", r.wall_s},
                        {"real_time_factor", rtf},
                        {"steps", r.steps},
                        {"avoidances", r.avoidances},
                        {"reconnects", r.reconnects},
                        {"pioneer", link_json(r.pioneer)},
                        {"ir", link_json(r.ir)},
                        {"ir_recovered", r.ir_recovered},
                        {"episodes_redone", r.run.result.redos.size()},
                        {"perception", r.perception},
                        {"camera_frames", r.camera_frames},
                        {"position_fixes", r.fixes},
                        {"position_fix_robot_s", r.fix_robot_s},
                        {"geometric_floor", floor_json(p.scenario.scenario)},
                        {"run_folder", folder}};
    if (r.run.untrained) j["untrained"] = experiment::to_json(*r.run.untrained);
    if (r.run.training) j["training"] = experiment::to_json(*r.run.training);
    if (r.run.evaluation) j["evaluation"] = experiment::to_json(*r.run.evaluation);
    cli::print_json(j);
    return;
  }
  char line[256];
  std::printf("  pioneer %s, ir %s\n", r.pioneer_identity.c_str(), r.ir_identity.c_str());
  std::snprintf(line, sizeof line, "  %llu steps, %llu avoidances in %.0f s robot time, %.1f s wall: %.0fx real time\n",
                static_cast<unsigned long long>(r.steps), static_cast<unsigned long long>(r.avoidances), r.robot_s,
                r.wall_s, rtf);
  std::fputs(line, stdout);
  std::snprintf(line, sizeof line,
                "  links: pioneer %llu frames, %llu bytes rejected (%llu bad checksums); ir %llu frames, %llu bytes "
                "rejected; %llu reconnects; %llu platform detections recovered from IRSTATUS\n",
                static_cast<unsigned long long>(r.pioneer.frames), static_cast<unsigned long long>(r.pioneer.rejected_bytes),
                static_cast<unsigned long long>(r.pioneer.bad_checksums), static_cast<unsigned long long>(r.ir.frames),
                static_cast<unsigned long long>(r.ir.rejected_bytes), static_cast<unsigned long long>(r.reconnects),
                static_cast<unsigned long long>(r.ir_recovered));
  std::fputs(line, stdout);
  std::snprintf(line, sizeof line, "  commands sent again until the robot showed them: pioneer %llu, ir %llu; episodes redone: %zu\n",
                static_cast<unsigned long long>(retries(r.pioneer)), static_cast<unsigned long long>(retries(r.ir)),
                r.run.result.redos.size());
  std::fputs(line, stdout);
  for (const experiment::EpisodeRedo& e : r.run.result.redos) {
    std::printf("    redone: %s episode %d of trial %d: %s\n", std::string(experiment::to_string(e.phase)).c_str(), e.episode,
                e.trial, e.reason.c_str());
  }
  std::printf("  camera: %s, %llu perceptions\n", r.perception.c_str(), static_cast<unsigned long long>(r.camera_frames));
  if (r.fixes > 0) {
    std::snprintf(line, sizeof line, "  position fixes (wall): %llu, %.1f s robot time each on average\n",
                  static_cast<unsigned long long>(r.fixes), r.fix_robot_s / static_cast<double>(r.fixes));
    std::fputs(line, stdout);
  }
  std::snprintf(line, sizeof line, "\n  evaluation (%d episodes%s)   moves, mean [95%% CI]   not found   trials solving all\n",
                o.evaluation, o.trials > 1 ? " per trial" : "");
  std::fputs(line, stdout);
  auto row = [&](const char* label, const experiment::PhaseSummary& ps) {
    std::snprintf(line, sizeof line, "  %-30s %-22s %-11s %.0f%%\n", label, moves_with_ci(ps).c_str(),
                  not_found(ps).c_str(), 100.0 * ps.solved_all_share);
    std::fputs(line, stdout);
  };
  if (r.run.untrained) row("before training (untrained)", *r.run.untrained);
  if (r.run.evaluation) row("after training", *r.run.evaluation);
  std::snprintf(line, sizeof line, "  %-30s %s\n", "geometric floor", floor_text(p.scenario.scenario).c_str());
  std::fputs(line, stdout);
  std::printf("\n  run folder: %s\n", folder.c_str());
}

}  // namespace wmaze::app
