// Unit tests of the host's serial side (ARCOS client, IR client, behaviours, device naming) against scripted
// fake devices on pty pairs.
#include <gtest/gtest.h>

#include <asio/io_context.hpp>
#include <cmath>
#include <numbers>

#include "fake_device.hpp"
#include "io/serial_port.hpp"
#include "io/sim_camera.hpp"
#include "io/usb_devices.hpp"
#include "robot/arcos_client.hpp"
#include "robot/behaviours.hpp"
#include "robot/ir_client.hpp"
#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/config_packet.hpp"
#include "wmaze/protocol/ir_board.hpp"
#include "wmaze/protocol/server_packets.hpp"
#include "wmaze/protocol/sip.hpp"

namespace wmaze {
namespace {

using test::FakeDevice;
using std::chrono::milliseconds;

void send(FakeDevice& d, std::uint8_t id, std::span<const std::uint8_t> payload = {}) {
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  d.write(std::span(buf.data(), protocol::encode_frame(id, payload, buf)));
}

void send_identity(FakeDevice& d, const char* name, const char* cls, const char* sub) {
  protocol::Sync2Reply r;
  r.name.assign(name);
  r.robot_class.assign(cls);
  r.subclass.assign(sub);
  std::array<std::uint8_t, 128> buf{};
  d.write(std::span(buf.data(), protocol::encode_sync2_reply(r, buf)));
}

// A scripted Pioneer: handshake, OPEN starts SIPs from `poses` (x, y, th in ARCOS units), CONFIG answered.
struct FakePioneer {
  int ignore_syncs = 0;         // SYNC0s to leave unanswered
  bool stale_session = false;   // streams SIPs until it sees a CLOSE
  std::vector<std::array<std::int64_t, 3>> poses{{0, 0, 0}};
  std::vector<protocol::SonarReading> sonar;  // sent once, in the first SIP
  std::atomic<int> ignore_enables{0};         // ENABLE 1 commands to lose (the motors stay disabled)
  std::atomic<bool> motors{false};            // the SIP's motors-enabled bit, set by ENABLE
  std::atomic<bool> sonar_on{false};          // the SIP's sonar bit, set by SONAR
  std::atomic<bool> open{false};
  std::atomic<std::size_t> sip_index{0};
  std::atomic<int> closes{0};

  void sip(FakeDevice& d) {
    protocol::StandardSip s;
    const std::size_t i = std::min<std::size_t>(sip_index, poses.size() - 1);
    s.x_pos = poses[i][0];
    s.y_pos = poses[i][1];
    s.th_pos = poses[i][2];
    s.flags = (motors ? 1 : 0) | (sonar_on ? 2 : 0);
    s.battery = 130;
    if (sip_index == 0) {
      for (const auto& r : sonar) s.sonar[s.sonar_count++] = r;
    }
    ++sip_index;
    std::array<std::uint8_t, protocol::kMaxSendFrameBytes> buf{};
    d.write(std::span(buf.data(), protocol::encode_sip(s, buf)));
  }

  std::unique_ptr<FakeDevice> start() {
    return std::make_unique<FakeDevice>(
        [this](std::uint8_t id, std::span<const std::uint8_t> payload, FakeDevice& d) {
          if (open && (id == protocol::command::kEnable || id == protocol::command::kSonar)) {
            const bool on = payload.size() >= 2 && payload[1] != 0;
            if (id == protocol::command::kSonar) {
              sonar_on = on;
            } else if (!(on && ignore_enables > 0 && ignore_enables-- > 0)) {
              motors = on;
            }
            return;
          }
          if (open && id == protocol::command::kConfig) {
            protocol::ConfigPacket c;
            c.robot_type.assign("Pioneer");
            c.subtype.assign("p3dx-sh");
            c.sip_cycle = 100;
            c.fields_present = 57;
            std::array<std::uint8_t, protocol::kMaxSendFrameBytes> buf{};
            d.write(std::span(buf.data(), protocol::encode_config(c, buf)));
            return;
          }
          if (id == 2 && (open || stale_session)) {  // CLOSE
            ++closes;
            open = false;
            stale_session = false;
            return;
          }
          if (open) return;
          if (id == 2 && !payload.empty()) {  // CLOSE 1 in the wait state: back to the start, silently
            d.state = 0;
            return;
          }
          if (id == 0 && ignore_syncs > 0) {
            --ignore_syncs;
            return;
          }
          if (id == 0 || id == 1) send(d, id);
          if (id == 2) send_identity(d, "fake", "Pioneer", "p3dx-sh");
          if (id == 1 && d.state == 2) open = true;  // OPEN after SYNC2
          d.state = id == 2 ? 2 : d.state.load();
        },
        [this](FakeDevice& d) {
          if (open || stale_session) sip(d);
        });
  }
};

robot::ArcosOptions fast_options() {
  robot::ArcosOptions o;
  o.session.sync_timeout = milliseconds(200);
  o.config_timeout = milliseconds(500);
  o.sip_timeout = milliseconds(1000);
  return o;
}

TEST(ArcosClient, handshakes_opens_with_an_int_and_reads_config_and_sips) {
  FakePioneer script;
  auto dev = script.start();
  asio::io_context io;
  robot::ArcosClient c(io, fast_options());
  c.connect(dev->path());
  EXPECT_EQ(c.identity().name, "fake");
  EXPECT_EQ(c.identity().robot_class, "Pioneer");
  EXPECT_EQ(c.identity().subclass, "p3dx-sh");
  ASSERT_TRUE(c.config().has_value());
  EXPECT_EQ(c.config()->sip_cycle, 100);
  ASSERT_TRUE(c.wait_sips(3));
  EXPECT_GE(c.state().sips, 4u);
  EXPECT_NEAR(c.state().robot_time_s, 0.1 * static_cast<double>(c.state().sips), 1e-9);
  bool open_with_int = false, enable = false;
  for (const auto& f : dev->received()) {
    if (f[0] == 1 && f.size() == 4 && f[1] == 0x3B && f[2] == 1) open_with_int = true;
    if (f[0] == 4 && f.size() == 4 && f[2] == 1) enable = true;
  }
  EXPECT_TRUE(open_with_int);
  EXPECT_TRUE(enable);
}

TEST(ArcosClient, enable_is_sent_again_until_the_sips_show_the_motors_enabled) {
  FakePioneer script;
  script.ignore_enables = 2;
  auto dev = script.start();
  asio::io_context io;
  robot::ArcosClient c(io, fast_options());
  c.connect(dev->path());
  EXPECT_TRUE(c.state().motors_enabled);
  EXPECT_EQ(c.stats().enable_retries, 2u);
}

TEST(ArcosClient, motors_that_never_enable_are_a_clear_error_not_a_silent_run) {
  FakePioneer script;
  script.ignore_enables = 1000;
  auto dev = script.start();
  asio::io_context io;
  robot::ArcosClient c(io, fast_options());
  try {
    c.connect(dev->path());
    FAIL() << "connected with the motors disabled";
  } catch (const robot::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("motors stay disabled"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.stats().enable_retries, 5u);  // 6 tries
}

TEST(ArcosClient, retries_sync0_when_the_device_stays_silent) {
  FakePioneer script;
  script.ignore_syncs = 2;
  auto dev = script.start();
  asio::io_context io;
  robot::ArcosClient c(io, fast_options());
  c.connect(dev->path());
  EXPECT_GE(c.stats().handshake_attempts, 5u);  // 2 silent SYNC0s, then SYNC0/1/2
  EXPECT_TRUE(c.wait_sips(1));
}

TEST(ArcosClient, closes_a_session_left_open_by_a_previous_client) {
  FakePioneer script;
  script.stale_session = true;
  auto dev = script.start();
  asio::io_context io;
  robot::ArcosClient c(io, fast_options());
  c.connect(dev->path());
  EXPECT_GE(script.closes.load(), 1);
  EXPECT_TRUE(c.wait_sips(1));
}

TEST(ArcosClient, odometry_is_unwrapped_across_the_15_bit_and_angle_wraps) {
  FakePioneer script;
  // x climbs through the 2^15 wrap; theta through +2047 -> -2048.
  script.poses = {{32700, 0, 2000}, {32740, 0, 2030}, {32767, 0, 2047}, {20, 0, -2040}, {60, 0, -2000}};
  auto dev = script.start();
  asio::io_context io;
  robot::ArcosClient c(io, fast_options());
  c.connect(dev->path());
  ASSERT_TRUE(c.wait_sips(6));
  // From the first SIP: +128 mm (32700 -> 60 across the wrap) and +96 angle units (2000 -> -2000 = 2096).
  EXPECT_NEAR(c.state().x_m, 0.128, 1e-9);
  EXPECT_NEAR(c.state().heading_rad, 96.0 * 2.0 * std::numbers::pi / 4096.0, 1e-9);
}

TEST(ArcosClient, sonar_table_keeps_the_latest_reading_of_each_disc) {
  FakePioneer script;
  script.sonar = {{3, 1500}, {12, 800}};
  auto dev = script.start();
  asio::io_context io;
  robot::ArcosClient c(io, fast_options());
  c.connect(dev->path());
  ASSERT_TRUE(c.wait_sips(2));
  EXPECT_DOUBLE_EQ(c.state().sonar_m[3], 1.5);
  EXPECT_DOUBLE_EQ(c.state().sonar_m[12], 0.8);
  EXPECT_TRUE(std::isinf(c.state().sonar_m[0]));
  EXPECT_EQ(c.state().sonar_readings, 2u);
}

TEST(ArcosClient, notices_a_hang_up) {
  FakePioneer script;
  auto dev = script.start();
  asio::io_context io;
  robot::ArcosClient c(io, fast_options());
  c.connect(dev->path());
  ASSERT_TRUE(c.wait_sips(1));
  dev->hang_up();
  EXPECT_FALSE(c.wait_sips(5));
  EXPECT_TRUE(c.lost());
}

TEST(ArcosClient, gives_up_on_a_device_that_never_answers) {
  FakeDevice dev([](std::uint8_t, std::span<const std::uint8_t>, FakeDevice&) {});
  asio::io_context io;
  robot::ArcosOptions o = fast_options();
  o.session.sync_timeout = milliseconds(50);
  robot::ArcosClient c(io, o);
  EXPECT_THROW(c.connect(dev.path()), robot::LinkError);
}

// A scripted IR board: handshake, CONFIG -> IRCONFIG, and what the test queues.
struct FakeIr {
  std::atomic<int> ignore_configs{0};  // CONFIG commands to leave unanswered (a lost request or reply)
  std::atomic<int> threshold{128}, debounce{20}, period{100};
  std::atomic<bool> open{false};
  std::atomic<int> detected{0};
  std::atomic<bool> send_platform_event{false};
  std::uint8_t seq = 0;

  std::unique_ptr<FakeDevice> start() {
    return std::make_unique<FakeDevice>(
        [this](std::uint8_t id, std::span<const std::uint8_t> payload, FakeDevice& d) {
          if (open) {
            // IRTHRESH, IRDEBOUNCE, IRPERIOD: kept and reported in the IRCONFIG, as the board does.
            if ((id == protocol::command::kIrThresh || id == protocol::command::kIrDebounce ||
                 id == protocol::command::kIrPeriod) && payload.size() >= 3) {
              const int v = payload[1] | payload[2] << 8;
              (id == protocol::command::kIrThresh ? threshold : id == protocol::command::kIrDebounce ? debounce : period) = v;
              return;
            }
            if (id == protocol::command::kConfig && ignore_configs > 0) {
              --ignore_configs;
              return;
            }
            if (id == protocol::command::kConfig) {
              protocol::IrConfig c;
              c.threshold = threshold;
              c.debounce_ms = debounce;
              c.period_ms = period;
              c.firmware_version.assign("fake");
              std::array<std::uint8_t, 64> buf{};
              d.write(std::span(buf.data(), protocol::encode_ir_config(c, buf)));
            }
            return;
          }
          if (id == 0 || id == 1) send(d, id);
          if (id == 2) send_identity(d, "fake-ir", "IRBoard", "4ir");
          if (id == 1 && d.state == 2) open = true;
          d.state = id == 2 ? 2 : d.state.load();
        },
        [this](FakeDevice& d) {
          if (!open) return;
          if (send_platform_event.exchange(false)) {
            const protocol::IrPlatform p{seq, 0};
            std::array<std::uint8_t, 16> buf{};
            d.write(std::span(buf.data(), protocol::encode_ir_platform(p, buf)));
          }
          protocol::IrStatus s;
          s.sequence = seq++;
          s.detected = detected;
          s.active_mask = detected ? 0xF : 0;
          std::array<std::uint8_t, 32> buf{};
          d.write(std::span(buf.data(), protocol::encode_ir_status(s, buf)));
        });
  }
};

TEST(IrClient, configures_threshold_debounce_and_period) {
  FakeIr script;
  auto dev = script.start();
  asio::io_context io;
  robot::IrOptions o;
  o.session.sync_timeout = milliseconds(200);
  o.threshold = 150;
  o.debounce_ms = 30;
  o.period_ms = 50;
  robot::IrClient c(io, o);
  c.connect(dev->path());
  EXPECT_EQ(c.identity().robot_class, "IRBoard");
  std::map<int, int> values;
  for (const auto& f : dev->received())
    if (f.size() == 4 && f[1] == 0x3B) values[f[0]] = f[2] | f[3] << 8;
  EXPECT_EQ(values[100], 150);
  EXPECT_EQ(values[101], 30);
  EXPECT_EQ(values[102], 50);
}

TEST(IrClient, config_is_sent_again_when_no_irconfig_comes_back_as_sync0_is) {
  FakeIr script;
  script.ignore_configs = 3;
  auto dev = script.start();
  asio::io_context io;
  robot::IrOptions o;
  o.session.sync_timeout = milliseconds(200);
  o.reply_timeout = milliseconds(200);
  robot::IrClient c(io, o);
  c.connect(dev->path());
  EXPECT_EQ(c.stats().config_retries, 3u);
  FakeIr silent;
  silent.ignore_configs = 1000;
  auto dev2 = silent.start();
  robot::IrClient d(io, o);
  try {
    d.connect(dev2->path());
    FAIL() << "connected without an IRCONFIG";
  } catch (const robot::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("no IRCONFIG reply to CONFIG after 6 tries"), std::string::npos) << e.what();
  }
}

TEST(IrClient, a_lost_platform_event_is_recovered_from_the_status_level) {
  FakeIr script;
  auto dev = script.start();
  asio::io_context io;
  robot::IrOptions o;
  o.session.sync_timeout = milliseconds(200);
  robot::IrClient c(io, o);
  c.connect(dev->path());
  c.arm();
  ASSERT_TRUE(c.wait_statuses(2));
  EXPECT_FALSE(c.platform());
  script.detected = 1;  // the level rises, but no IRPLATFORM arrives
  ASSERT_TRUE(c.wait_statuses(3));
  EXPECT_TRUE(c.platform());
  EXPECT_EQ(c.state().recovered, 1u);
  EXPECT_EQ(c.state().platform_events, 0u);
}

TEST(IrClient, a_platform_event_counts_at_once) {
  FakeIr script;
  auto dev = script.start();
  asio::io_context io;
  robot::IrOptions o;
  o.session.sync_timeout = milliseconds(200);
  robot::IrClient c(io, o);
  c.connect(dev->path());
  c.arm();
  script.send_platform_event = true;
  ASSERT_TRUE(c.session().run_until([&] { return c.state().platform_events > 0; }, milliseconds(2000)));
  EXPECT_TRUE(c.platform());
  EXPECT_EQ(c.state().recovered, 0u);
  c.arm();
  EXPECT_FALSE(c.platform());
}

// Front sonar readings of a straight wall, given its distance from the robot centre and its direction
// relative to the heading (the direction of the wall's normal pointing away from the robot).
robot::FrontRanges wall_readings(double distance_m, double normal_rad) {
  robot::FrontRanges r{};
  for (int i = 0; i < robot::kFrontSonarCount; ++i) {
    const robot::SonarMount& m = robot::kP3dxSonarMounts[static_cast<std::size_t>(i)];
    const double nx = std::cos(normal_rad), ny = std::sin(normal_rad);
    const double along = nx * std::cos(m.heading_rad) + ny * std::sin(m.heading_rad);
    const double gap = distance_m - (nx * m.x_m + ny * m.y_m);
    r[static_cast<std::size_t>(i)] = along > 1e-6 ? std::min(gap / along, 5.0) : 5.0;
  }
  return r;
}

TEST(Behaviours, a_wall_straight_ahead_is_90_degrees_the_wrong_way) {
  const auto r = wall_readings(0.6, 0.0);
  EXPECT_NEAR(robot::wall_away_rad(r, 5.0), -std::numbers::pi / 2, 1e-6);
  EXPECT_TRUE(robot::avoidance_needed(r, {}));
}

TEST(Behaviours, a_parallel_wall_on_the_left_is_parallel_and_avoided_by_turning_right) {
  const auto r = wall_readings(0.5, std::numbers::pi / 2);
  EXPECT_NEAR(robot::wall_away_rad(r, 5.0), 0.0, 1e-6);
  EXPECT_EQ(robot::avoidance_turn_sign(r), -1);
}

TEST(Behaviours, heading_40_degrees_away_from_a_near_wall_needs_no_avoidance) {
  // The wall's outward normal at 130 deg: the heading points 40 deg away from the wall line.
  const auto r = wall_readings(0.5, std::numbers::pi / 180.0 * 130.0);
  EXPECT_NEAR(robot::wall_away_rad(r, 5.0), std::numbers::pi / 180.0 * 40.0, 1e-6);
  EXPECT_FALSE(robot::avoidance_needed(r, {}));
}

TEST(Behaviours, nothing_in_range_needs_no_avoidance) {
  robot::FrontRanges r{};
  r.fill(5.0);
  EXPECT_FALSE(robot::avoidance_needed(r, {}));
}

TEST(DeviceNames, usb_names_resolve_to_the_adapters_tty) {
  std::vector<io::UsbSerialAdapter> a(3);
  a[0] = {0x0403, 0x6001, "A1", "FTDI", "FT232R", "1-1", {"/dev/ttyUSB0"}};
  a[1] = {0x0403, 0x6001, "B2", "FTDI", "FT232R", "1-2", {"/dev/ttyUSB1"}};
  a[2] = {0x067b, 0x2303, "", "Prolific", "PL2303", "1-3", {"/dev/ttyUSB2"}};
  EXPECT_EQ(io::resolve_serial_device("0403:6001/B2", a), "/dev/ttyUSB1");
  EXPECT_EQ(io::resolve_serial_device("usb:067b:2303", a), "/dev/ttyUSB2");
  std::string why;
  EXPECT_FALSE(io::resolve_serial_device("0403:6001", a, &why).has_value());
  EXPECT_NE(why.find("2 adapters"), std::string::npos);
  EXPECT_FALSE(io::resolve_serial_device("1234:5678", a, &why).has_value());
  EXPECT_NE(why.find("no USB-serial adapter"), std::string::npos);
  EXPECT_EQ(io::resolve_serial_device("/dev/ttyS0", a), "/dev/ttyS0");
  EXPECT_FALSE(io::is_usb_device_name("/dev/ttyUSB0"));
}

TEST(DeviceNames, camera_specs_name_the_simulator_socket) {
  EXPECT_TRUE(io::is_sim_camera_spec("sim:/tmp/x/camera.sock"));
  EXPECT_TRUE(io::is_sim_camera_spec("unix:/tmp/x.sock"));
  EXPECT_FALSE(io::is_sim_camera_spec("/dev/video0"));
}

TEST(SerialPort, a_missing_device_is_a_clear_error) {
  asio::io_context io;
  io::SerialPort p(io);
  try {
    p.open("/nonexistent/ttyX", 9600);
    FAIL() << "opened a missing device";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyX"), std::string::npos);
  }
}

TEST(SerialPort, a_pty_is_put_in_raw_mode) {
  // A fresh pty slave is cooked (ICRNL, OPOST/ONLCR, ECHO); opening it as a serial port must make it raw.
  int master = -1, slave = -1;
  std::array<char, 128> name{};
  ASSERT_EQ(::openpty(&master, &slave, name.data(), nullptr, nullptr), 0);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  asio::io_context io;
  io::SerialPort p(io);
  p.open(name.data(), 38400);
  const std::array<std::uint8_t, 3> out{'\n', 0xFF, 0x03};
  ASSERT_TRUE(p.write(out));
  std::array<std::uint8_t, 16> buf{};
  ::usleep(20000);
  const ssize_t n = ::read(master, buf.data(), buf.size());
  ASSERT_EQ(n, 3);  // no "\r\n" from ONLCR
  EXPECT_EQ(buf[0], '\n');
  EXPECT_EQ(buf[1], 0xFF);
  const std::array<std::uint8_t, 2> in{'\r', 0x03};  // ^C must not be a signal, CR must not become LF
  ASSERT_EQ(::write(master, in.data(), in.size()), 2);
  std::vector<std::uint8_t> got;
  p.start_reading([&](std::span<const std::uint8_t> b) { got.insert(got.end(), b.begin(), b.end()); }, {});
  io::run_until(io, [&] { return got.size() >= 2; }, milliseconds(500));
  EXPECT_EQ(got, (std::vector<std::uint8_t>{'\r', 0x03}));
  ::usleep(20000);
  EXPECT_LT(::read(master, buf.data(), buf.size()), 1);  // and nothing echoed back
  p.close();
  ::close(slave);
  ::close(master);
}


// The host's receiver has the inter-byte timeout too: a frame a corrupted count byte left open is abandoned
// after 100 ms of silence, and the SIP it swallowed is delivered then (without it: never, until 198 more bytes).
TEST(LinkSession, a_frame_left_open_by_a_corrupted_count_byte_is_abandoned_after_the_inter_byte_timeout) {
  int master = -1, slave = -1;
  std::array<char, 128> name{};
  termios raw{};
  ::cfmakeraw(&raw);
  ASSERT_EQ(::openpty(&master, &slave, name.data(), &raw, nullptr), 0);
  asio::io_context io;
  robot::LinkSession session(io, "test");
  std::vector<std::vector<std::uint8_t>> frames;
  session.set_on_frame([&](const protocol::FrameView& f) { frames.emplace_back(f.bytes().begin(), f.bytes().end()); });
  session.open(name.data(), 9600);
  const std::vector<std::uint8_t> vel{0xFA, 0xFB, 0x06, 0x0B, 0x1B, 0x64, 0x00, 0x6F, 0x1B};
  std::vector<std::uint8_t> bytes{0xFA, 0xFB, 0xC6, 0x0B, 0x3B, 40, 0};  // count 198
  bytes.insert(bytes.end(), vel.begin(), vel.end());
  const auto sent = std::chrono::steady_clock::now();
  ASSERT_EQ(::write(master, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  session.run_until([&] { return !frames.empty(); }, milliseconds(2000));
  const auto waited = std::chrono::steady_clock::now() - sent;
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], vel);
  EXPECT_GE(waited, milliseconds(95));  // held until the silence, not released by chance
  EXPECT_EQ(session.decoder_counters().spans(protocol::RejectCause::kTimedOut), 1u);
  session.close();
  ::close(slave);
  ::close(master);
}

}  // namespace
}  // namespace wmaze
