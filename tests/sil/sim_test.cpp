// Integration and conformance tests: wmaze-sim as a process, clients on its ptys (docs/arcos.md §2.2, §7; docs/protocol.md §5).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <sys/wait.h>

#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/read.hpp>
#include <asio/write.hpp>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "run/device_run.hpp"
#include "io/sim_camera.hpp"
#include "robot/arcos_client.hpp"
#include "robot/ir_client.hpp"
#include "run/run_options.hpp"
#include "process_state.hpp"
#include "run/sim_process.hpp"
#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/config_packet.hpp"
#include "wmaze/protocol/server_packets.hpp"
#include "wmaze/protocol/sip.hpp"

namespace wmaze {
namespace {

namespace fs = std::filesystem;

using std::chrono::milliseconds;
using Bytes = std::vector<std::uint8_t>;

std::unique_ptr<app::SimProcess> start_sim(std::vector<std::string> args = {"--speed", "max"}) {
  return std::make_unique<app::SimProcess>(WMAZE_SIM_PROGRAM, args);
}

Bytes frame(std::uint8_t id, Bytes payload = {}) {
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  const std::size_t n = protocol::encode_frame(id, payload, buf);
  return Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}
Bytes int_arg(std::int32_t v) {
  const auto m = static_cast<std::uint16_t>(std::abs(v));
  return {static_cast<std::uint8_t>(v < 0 ? 0x1B : 0x3B), static_cast<std::uint8_t>(m & 0xFF), static_cast<std::uint8_t>(m >> 8)};
}

// A client that writes exactly the bytes a test gives and records every frame it receives.
struct RawClient {
  asio::io_context io;
  robot::LinkSession session{io, "raw"};
  std::vector<Bytes> frames;
  std::size_t cursor = 0;

  explicit RawClient(const std::string& path) {
    session.set_on_frame([this](const protocol::FrameView& f) { frames.emplace_back(f.bytes().begin(), f.bytes().end()); });
    session.open(path, 9600);
  }
  void write(const Bytes& b) { ASSERT_TRUE(session.send(b)); }
  // The next frame (after the cursor) with this ID; empty on timeout.
  Bytes next(std::uint8_t id, milliseconds timeout = milliseconds(2000)) {
    Bytes out;
    session.run_until(
        [&] {
          for (; cursor < frames.size(); ++cursor) {
            if (frames[cursor][3] == id) {
              out = frames[cursor++];
              return true;
            }
          }
          return false;
        },
        timeout);
    return out;
  }
  void settle(milliseconds t) { session.run_until([] { return false; }, t); }
  // Runs until `n` more SIPs arrived; returns them.
  std::vector<protocol::StandardSip> sips(int n) {
    std::vector<protocol::StandardSip> out;
    Bytes f;  // one buffer for all (a fresh one per pass trips GCC 12's -Wfree-nonheap-object, a false positive)
    while (static_cast<int>(out.size()) < n) {
      f = next_sip();
      if (f.empty()) break;
      protocol::StandardSip s;
      protocol::decode_sip(protocol::FrameView(f), s);
      out.push_back(s);
    }
    return out;
  }
  Bytes next_sip() {
    Bytes out;
    session.run_until(
        [&] {
          for (; cursor < frames.size(); ++cursor) {
            const std::uint8_t id = frames[cursor][3];
            if (id == 0x32 || id == 0x33) {
              out = frames[cursor++];
              return true;
            }
          }
          return false;
        },
        milliseconds(3000));
    return out;
  }
  void handshake() {
    write(frame(0));
    ASSERT_FALSE(next(0).empty());
    write(frame(1));
    ASSERT_FALSE(next(1).empty());
    write(frame(2));
    ASSERT_FALSE(next(2).empty());
  }
};

nlohmann::json stat(const app::SimProcess& sim) { return nlohmann::json::parse(sim.control("stat")); }

// "Same behaviour, same tests, either way": the suites below run against both backends of wmaze-sim, the firmware
// cores through the host port and the cross-compiled images under qemu-system-arm (processor in the loop).
class Firmware : public ::testing::TestWithParam<const char*> {
 protected:
  std::unique_ptr<app::SimProcess> start_sim(std::vector<std::string> args = {"--speed", "max"}) const {
    args.insert(args.end(), {"--firmware", GetParam()});
    return wmaze::start_sim(args);
  }
  [[nodiscard]] bool qemu() const { return std::string(GetParam()) != "host"; }
};
std::string backend_name(const ::testing::TestParamInfo<const char*>& info) {
  std::string n = info.param;
  for (char& c : n)
    if (c == ':') c = '_';
  return n;
}
#define WMAZE_BOTH_BACKENDS(suite)                                                                          \
  INSTANTIATE_TEST_SUITE_P(Firmware, suite, ::testing::Values("host", "qemu:lm3s6965"), backend_name)
class SimHandshake : public Firmware {};
class SimWorld : public Firmware {};
class SimFaults : public Firmware {};
WMAZE_BOTH_BACKENDS(SimHandshake);
WMAZE_BOTH_BACKENDS(SimWorld);
WMAZE_BOTH_BACKENDS(SimFaults);

// --- handshake and session (docs/arcos.md §2.1, §2.2, §7.3, §7.4, §7.11) ---

TEST_P(SimHandshake, aria_style_with_radio_junk_and_open_with_an_int) {
  auto sim = start_sim();
  RawClient c(sim->pioneer());
  c.write({'W', 'M', 'S', '2', '\r'});
  c.write(frame(0));
  EXPECT_EQ(c.next(0), frame(0));
  c.write(frame(1));
  EXPECT_EQ(c.next(1), frame(1));
  c.write(frame(2));
  const Bytes id = c.next(2);
  ASSERT_FALSE(id.empty());
  protocol::Sync2Reply r;
  protocol::decode_sync2_reply(protocol::FrameView(id), r);
  EXPECT_EQ(std::string(r.robot_class.view().data(), r.robot_class.view().size()), "Pioneer");
  EXPECT_EQ(std::string(r.subclass.view().data(), r.subclass.view().size()), "p3dx-sh");
  for (const auto* s : {&r.name, &r.robot_class, &r.subclass}) EXPECT_LE(s->length, 19u);
  c.write(frame(1, int_arg(1)));
  EXPECT_EQ(c.sips(3).size(), 3u);
}

TEST_P(SimHandshake, p2os_style_bare_open_starts_and_bare_close_stops_the_sips) {
  auto sim = start_sim();
  RawClient c(sim->pioneer());
  c.handshake();
  c.write({0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01});  // OPEN without an argument
  EXPECT_EQ(c.sips(2).size(), 2u);
  c.write(frame(2));  // bare CLOSE
  c.settle(milliseconds(100));
  c.cursor = c.frames.size();
  EXPECT_TRUE(c.next_sip().empty());
}

TEST_P(SimHandshake, a_new_client_takes_over_a_session_left_open) {
  auto sim = start_sim();
  {
    RawClient old(sim->pioneer());
    old.handshake();
    old.write(frame(1, int_arg(1)));
    ASSERT_EQ(old.sips(1).size(), 1u);
  }  // gone without CLOSE
  asio::io_context io;
  robot::ArcosClient c(io);
  c.connect(sim->pioneer());
  EXPECT_TRUE(c.wait_sips(3));
}

TEST(SimConformance, nothing_is_sent_before_open) {
  auto sim = start_sim();
  RawClient c(sim->pioneer());
  c.handshake();
  const std::size_t after_handshake = c.frames.size();
  c.settle(milliseconds(400));  // four SIP cycles (no client paces the clock before OPEN: real time)
  EXPECT_EQ(c.frames.size(), after_handshake);
}

TEST(SimConformance, only_sips_arrive_unless_something_else_is_requested) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io);
  c.connect(sim->pioneer());
  ASSERT_TRUE(c.wait_sips(30));
  EXPECT_EQ(c.other_packets(), 0u);  // no 0xFE/0xFF resets, no packets nobody asked for
}

TEST(SimConformance, requested_encoder_packet_follows_the_next_sip_once) {
  auto sim = start_sim();
  RawClient c(sim->pioneer());
  c.handshake();
  c.write(frame(1, int_arg(1)));
  ASSERT_EQ(c.sips(1).size(), 1u);
  c.write(frame(protocol::command::kEncoder, int_arg(1)));
  c.sips(5);
  int encoders = 0;
  for (const Bytes& f : c.frames) encoders += f[3] == 0x90;
  EXPECT_EQ(encoders, 1);
}

TEST(SimConformance, sips_fit_200_bytes_and_config_has_a_byte_count_under_128) {
  auto sim = start_sim();
  RawClient c(sim->pioneer());
  c.handshake();
  c.write(frame(1, int_arg(1)));
  c.write(frame(protocol::command::kConfig, int_arg(1)));
  const Bytes config = c.next(0x20);
  ASSERT_FALSE(config.empty());
  EXPECT_LT(config[2], 128);
  protocol::ConfigPacket cp;
  protocol::decode_config(protocol::FrameView(config), cp);
  EXPECT_EQ(cp.sip_cycle, 100);
  EXPECT_EQ(cp.watchdog, 2000);
  EXPECT_EQ(cp.autobaud, 0);  // no HOSTBAUD exchange on a pty (docs/arcos.md §7.12)
  c.write(frame(protocol::command::kConfig));  // CONFIG without its argument (p2os)
  EXPECT_FALSE(c.next(0x20).empty());
  c.sips(40);
  int sips = 0;
  for (const Bytes& f : c.frames) {
    if (f[3] != 0x32 && f[3] != 0x33) continue;
    ++sips;
    EXPECT_LE(f.size(), 200u);
    // Always through DIGOUT, which p2os reads unconditionally: 3 header + 19 head + 1 count + 3n + 5 tail + 2.
    const std::size_t n = f[22];
    EXPECT_GE(f.size(), 3u + 20u + 3u * n + 5u + 2u);
  }
  EXPECT_GE(sips, 40);
}

TEST(SimConformance, each_sip_carries_only_new_sonar_readings) {
  auto sim = start_sim();
  RawClient c(sim->pioneer());
  c.handshake();
  c.write(frame(1, int_arg(1)));
  const auto sips = c.sips(40);
  ASSERT_EQ(sips.size(), 40u);
  std::array<int, 16> seen{};
  std::size_t total = 0;
  for (const auto& s : sips) {
    std::array<int, 16> in_this{};
    for (const auto& r : s.readings()) {
      ASSERT_LT(r.number, 16);
      EXPECT_EQ(++in_this[r.number], 1) << "disc " << int(r.number) << " twice in one SIP";
      ++seen[r.number];
    }
    EXPECT_LE(s.sonar_count, 6u);  // one disc per array every 40 ms: five (at most six) per 100 ms SIP
    total += s.sonar_count;
  }
  // 4 s of firing, two discs per 40 ms: about 200 readings, every disc 12 or 13 times, none re-sent.
  EXPECT_NEAR(static_cast<double>(total), 200.0, 6.0);
  for (int d = 0; d < 16; ++d) EXPECT_GE(seen[static_cast<std::size_t>(d)], 11) << "disc " << d;
}

TEST(SimConformance, vel2_drives_the_wheels_in_both_encodings) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io);
  c.connect(sim->pioneer());
  // left -5, right +10 units of 20 mm/s: ARIA sends 0x1B + magnitude, Player 0x3B + raw bytes (docs/arcos.md §3).
  for (const Bytes& cmd : {Bytes{0xFA, 0xFB, 0x06, 0x20, 0x1B, 0xF6, 0x04, 0x16, 0x1F},
                           Bytes{0xFA, 0xFB, 0x06, 0x20, 0x3B, 0x0A, 0xFB, 0x2B, 0x36}}) {
    c.stop();
    c.wait_sips(15);
    ASSERT_TRUE(c.session().send(cmd));
    c.wait_sips(15);
    EXPECT_NEAR(c.state().left_mps, -0.100, 0.002);
    EXPECT_NEAR(c.state().right_mps, 0.200, 0.002);
  }
}

// --- what real ARIA clients found (each failed before its fix) ---

// SIMSTAT 2 left on by one client used to follow every SIP of the next one (ARIA: "No packet handler wanted
// packet with ID: 0x62"). Everything a client asked for ends with its session.
TEST_P(SimHandshake, every_stream_a_client_asked_for_ends_with_its_session) {
  auto sim = start_sim();
  {
    RawClient first(sim->pioneer());
    first.handshake();
    first.write(frame(1, int_arg(1)));
    ASSERT_EQ(first.sips(1).size(), 1u);
    first.write(frame(protocol::command::kSimStat, int_arg(2)));
    first.write(frame(protocol::command::kEncoder, int_arg(2)));
    first.write(frame(protocol::command::kIoRequest, int_arg(2)));
    first.write(frame(protocol::command::kSonar, int_arg(0)));
    first.write(frame(protocol::command::kEnable, int_arg(1)));
    first.write(frame(protocol::command::kRVel, int_arg(20)));
    first.sips(10);
    int simstats = 0, encoders = 0, ios = 0;
    for (const Bytes& f : first.frames) {
      simstats += f[3] == 0x62;
      encoders += f[3] == 0x90;
      ios += f[3] == 0xF0;
    }
    ASSERT_GE(simstats, 5);
    ASSERT_GE(encoders, 5);
    ASSERT_GE(ios, 5);
    first.write(frame(2));  // CLOSE
    first.settle(milliseconds(200));
  }
  RawClient next(sim->pioneer());
  next.handshake();
  next.write(frame(1, int_arg(1)));
  const auto sips = next.sips(20);
  ASSERT_EQ(sips.size(), 20u);
  for (const Bytes& f : next.frames) {
    const std::uint8_t id = f[3];
    EXPECT_TRUE(id <= 2 || id == 0x32 || id == 0x33) << "packet 0x" << std::hex << int(id) << " nobody asked for";
  }
  for (const auto& s : sips) {
    EXPECT_EQ(s.flags & 0x1, 0) << "motors enabled";
    EXPECT_EQ(s.flags & 0x6, 0x6) << "sonar arrays";
    EXPECT_EQ(s.rot_vel, 0);
  }
}

// One corrupted count byte made the device's decoder hold every later command until 204 bytes had come (3.9 s
// with ARIA's traffic). The inter-byte timeout (100 ms of robot time) bounds what it costs.
TEST_P(SimFaults, a_corrupted_count_byte_holds_the_next_command_for_at_most_the_inter_byte_timeout) {
  auto sim = start_sim({"--speed", "1"});
  RawClient c(sim->pioneer());
  c.handshake();
  c.write(frame(1, int_arg(1)));
  ASSERT_EQ(c.sips(2).size(), 2u);
  c.write(frame(protocol::command::kEnable, int_arg(1)));
  c.write(frame(protocol::command::kSetRa, int_arg(500)));
  ASSERT_EQ(c.sips(2).size(), 2u);
  // RVEL 40 with its count byte hit (0x06 -> 0xC6: 198 bytes to wait for), then a good RVEL 30 right behind it.
  c.write(Bytes{0xFA, 0xFB, 0xC6, protocol::command::kRVel, 0x3B, 40, 0});
  c.write(frame(protocol::command::kRVel, int_arg(30)));
  // Before the timeout the device would sit on RVEL 30 until the watchdog: here it turns within a few SIPs
  // (100 ms timeout, one 100 ms SIP cycle, 60 ms of acceleration at 500 deg/s^2).
  int sips_until_turning = 0;
  for (; sips_until_turning < 20; ++sips_until_turning) {
    const auto s = c.sips(1);
    ASSERT_EQ(s.size(), 1u);
    if (s[0].rot_vel > 250) break;
  }
  EXPECT_LE(sips_until_turning, 4);
  // The host port's decoder counts it (under QEMU the board's own counters stay on the board).
  if (!qemu()) {
    EXPECT_GE(stat(*sim)["pioneer"]["rejected_bytes"].get<int>(), 7);
  }
}

// Driving into a wall set the stall bits but never the bumpers, though CONFIG says 5 front and 5 rear.
TEST_P(SimWorld, pushing_against_a_wall_presses_the_bumper_segment_that_faces_it) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io);
  c.connect(sim->pioneer());
  // Drives at v until three SIPs in a row show both stalls; returns the last one's stall and bumper bits.
  const auto push = [&](double v) -> std::int64_t {
    c.vel(v);
    int stalled = 0;
    for (int i = 0; i < 80 && stalled < 3; ++i) {
      if (!c.wait_sips(1)) break;
      stalled = (c.state().stall_bumpers & 0x0101) == 0x0101 ? stalled + 1 : 0;
    }
    const std::int64_t bits = c.state().stall_bumpers;
    c.e_stop();
    c.wait_sips(3);
    return bits;
  };
  c.sim_set_pose(3.4, 0.0, 0.0);  // facing the east wall (x = 4) head on
  c.wait_sips(2);
  const std::int64_t ahead = push(0.3);
  EXPECT_EQ(ahead, 0x0101 | (0x04 << 9)) << std::hex << ahead;  // both stalls, the middle front segment
  EXPECT_EQ(c.state().stall_bumpers, 0) << "no longer pushing";
  // Backing into it with the heading at 135 degrees: the wall is behind on the right, at -135 degrees, which is
  // the second rear segment (bits 1-5 run from the right round to the left).
  c.sim_set_pose(3.4, 0.0, 3.0 * std::numbers::pi / 4.0);
  c.wait_sips(2);
  const std::int64_t behind = push(-0.3);
  EXPECT_EQ(behind, 0x0101 | (0x02 << 1)) << std::hex << behind;
}

// The P3-DX fires its front and rear arrays side by side, one disc each every 40 ms: each disc of the ring is
// read every 320 ms (it was 640 ms, one disc at a time round the ring).
TEST_P(SimWorld, each_sonar_disc_is_read_every_320_ms) {
  auto sim = start_sim();
  RawClient c(sim->pioneer());
  c.handshake();
  c.write(frame(1, int_arg(1)));
  ASSERT_EQ(c.sips(5).size(), 5u);
  const auto sips = c.sips(32);  // 3.2 s: ten sweeps
  ASSERT_EQ(sips.size(), 32u);
  std::array<std::vector<int>, 16> at{};  // SIP index of each reading, per disc
  for (std::size_t i = 0; i < sips.size(); ++i)
    for (const auto& r : sips[i].readings()) at[r.number].push_back(static_cast<int>(i));
  for (int d = 0; d < 16; ++d) {
    const auto& a = at[static_cast<std::size_t>(d)];
    EXPECT_GE(a.size(), 9u) << "disc " << d;
    for (std::size_t k = 1; k < a.size(); ++k) EXPECT_LE(a[k] - a[k - 1], 4) << "disc " << d;  // <= 400 ms apart
  }
}

// --speed max with a client that refreshes by the wall clock (ARIA, every 500 ms) tripped the 2 s robot-time
// watchdog between refreshes, so the robot moved in bursts. --watchdog wall keeps it moving.
TEST(SimWatchdog, at_max_speed_a_wall_paced_client_keeps_the_robot_moving_with_the_wall_watchdog) {
  const auto share_stopped = [](std::vector<std::string> args) {
    auto sim = start_sim(args);
    RawClient c(sim->pioneer());
    c.handshake();
    c.write(frame(1, int_arg(1)));
    c.sips(2);
    c.write(frame(protocol::command::kEnable, int_arg(1)));
    c.write(frame(protocol::command::kRVel, int_arg(30)));
    const auto start = std::chrono::steady_clock::now();
    int counted = 0, stopped = 0;
    for (auto t = start; t - start < milliseconds(2600); t = std::chrono::steady_clock::now()) {
      c.write(frame(0));  // PULSE, as ARIA refreshes: every 500 ms of wall time
      const auto until = t + milliseconds(500);
      while (std::chrono::steady_clock::now() < until) {
        const auto s = c.sips(1);
        if (s.empty()) break;
        if (t - start < milliseconds(500)) continue;  // the first refresh period: accelerating
        ++counted;
        stopped += s[0].rot_vel < 250;
      }
    }
    EXPECT_GT(counted, 100);
    std::printf("watchdog %s: %d of %d SIPs show the robot stopped\n", args.size() > 2 ? "wall" : "robot", stopped, counted);
    return counted > 0 ? static_cast<double>(stopped) / counted : 1.0;
  };
  EXPECT_GT(share_stopped({"--speed", "max"}), 0.5);  // the robot-time watchdog: stopped most of the time
  EXPECT_EQ(share_stopped({"--speed", "max", "--watchdog", "wall"}), 0.0);
}

// --- motion, odometry, sonar, IR against the simulated world ---

TEST_P(SimWorld, odometry_follows_the_commanded_velocities_and_the_true_pose) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosOptions o;
  o.trans_accel_mm_s2 = 1000;
  o.rot_accel_deg_s2 = 100;
  robot::ArcosClient c(io, o);
  c.connect(sim->pioneer());
  c.sim_set_pose(0.0, 0.0, 0.0);
  c.wait_sips(2);
  const auto t0 = c.sim_stat();
  ASSERT_TRUE(t0.has_value());
  const double x0 = c.state().x_m;
  c.vel(0.2);
  c.wait_sips(20);  // 2 s at 0.2 m/s, 0.2 s of acceleration and of deceleration at 1 m/s^2: 0.40 m
  c.vel(0.0);
  c.wait_sips(5);
  const auto t1 = c.sim_stat();
  ASSERT_TRUE(t1.has_value());
  const double odo = c.state().x_m - x0;
  const double truth = static_cast<double>(t1->true_x - t0->true_x) / 1000.0;
  EXPECT_NEAR(odo, truth, 0.005);
  EXPECT_NEAR(truth, 0.40, 0.03);
  // 20 deg/s for 2 s, 0.2 s each of acceleration and deceleration at 100 deg/s^2: 40 deg.
  const double th0 = c.state().heading_rad;
  c.rvel(20.0 * std::numbers::pi / 180.0);
  c.wait_sips(20);
  c.rvel(0.0);
  c.wait_sips(5);
  EXPECT_NEAR((c.state().heading_rad - th0) * 180.0 / std::numbers::pi, 40.0, 2.5);
  const auto t2 = c.sim_stat();
  EXPECT_NEAR(static_cast<double>(t2->true_th - t1->true_th), 40.0, 2.5);
}

TEST_P(SimWorld, sonar_ranges_match_the_known_walls) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io);
  c.connect(sim->pioneer());
  c.sim_set_pose(3.0, 0.0, 0.0);  // 1 m from the east wall (x = 4), 5 m from north and south
  c.wait_sips(2);
  const std::uint64_t after = c.state().sips;
  c.wait_sips(20);  // a full ring takes 16 x 40 ms
  for (int d : {0, 3, 4, 7}) ASSERT_GT(c.state().sonar_sip[static_cast<std::size_t>(d)], after) << "disc " << d;

  // Discs 3, 4 sit 166 mm ahead of the centre, facing +-10 deg: the nearest wall in their 30 deg cone is 834 mm.
  EXPECT_NEAR(c.state().sonar_m[3], 0.834, 0.005);
  EXPECT_NEAR(c.state().sonar_m[4], 0.834, 0.005);
  // Discs 0 and 7 face north and south (5 m away), but the cone's edge ray at +-75 deg meets the east wall first:
  // (4 - 3.069) / cos 75 deg = 3.597 m.
  EXPECT_NEAR(c.state().sonar_m[0], 3.597, 0.005);
  EXPECT_NEAR(c.state().sonar_m[7], 3.597, 0.005);
  // Disc 11 looks back (-170 deg) towards the west wall, 7 m away: beyond the 5 m range.
  EXPECT_NEAR(c.state().sonar_m[11], 5.0, 1e-9);
}

TEST_P(SimWorld, the_ir_board_detects_the_platform_when_the_robot_is_over_it) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io);
  robot::IrClient ir(io);
  c.connect(sim->pioneer());
  ir.connect(sim->ir());
  ir.arm();
  ir.wait_statuses(3);
  EXPECT_FALSE(ir.platform());
  EXPECT_EQ(ir.state().active_mask, 0);
  // Each IRSTATUS is 100 ms of the IR board's clock. Under QEMU that clock is held within a few tens of ms of the
  // ARCOS board's (the pose change goes through it), but a busy machine delays the hold (QMP), so wait up to ten.
  auto wait_for = [&ir](bool detected) {
    for (int i = 0; i < 10 && (i < 3 || ir.state().detected != detected); ++i) ir.wait_statuses(1);
  };
  c.sim_set_pose(-1.0, -1.5, 0.0);  // the platform's centre in scenarios/sim.toml
  wait_for(true);
  EXPECT_TRUE(ir.platform());
  EXPECT_TRUE(ir.state().detected);
  EXPECT_EQ(ir.state().active_mask, 0xF);
  EXPECT_EQ(ir.state().platform_events, 1u);
  EXPECT_EQ(ir.state().recovered, 0u);
  c.sim_set_pose(2.0, 2.0, 0.0);
  wait_for(false);
  EXPECT_FALSE(ir.state().detected);
}

TEST_P(SimWorld, the_camera_socket_serves_the_blob_finder_vector) {
  auto sim = start_sim();
  asio::io_context io;
  io::SimCamera cam(io);
  cam.connect(sim->camera());
  const std::vector<float> v = cam.frame();
  EXPECT_EQ(v.size(), 54u);  // 3 cameras x 18 bins
  float sum = 0;
  for (float x : v) sum += x;
  EXPECT_GT(sum, 0.0f);  // panels in view from the first start
}

// --- watchdog, hang-up, faults ---

TEST_P(SimFaults, the_watchdog_stops_the_robot_within_2_1_s_of_robot_time_after_silence) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosOptions o;
  o.keepalive_sips = 1000000;  // this client goes silent
  o.trans_accel_mm_s2 = 2000;
  robot::ArcosClient c(io, o);
  c.connect(sim->pioneer());
  c.sim_set_pose(-3.0, 0.0, 0.0);  // 7 m of room ahead
  // Speed from odometry over 1.5 s of SIPs, ending before the watchdog's 2 s (a SIP's own wheel speeds carry the
  // encoder sampling: under QEMU the injected counts are 20 ms apart, 2 mm at 0.1 m/s).
  auto speed_mps = [&c] {
    const double x0 = c.state().x_m;
    c.wait_sips(15);
    return (c.state().x_m - x0) / 1.5;
  };
  // Under QEMU a SIP's odometry can be older still: the simulator sends the counts only while the board's injection
  // input is empty, which (likely) waits longer since both sonar arrays ping (two PINGs per 40 ms). Seen: 0.0973 m/s,
  // 4 mm short over the 1.5 s, in 2 of 6 runs.
  const double tolerance = qemu() ? 0.004 : 0.002;
  c.vel(0.1);
  c.wait_sips(3);
  ASSERT_NEAR(speed_mps(), 0.1, tolerance);
  c.pulse();  // the last packet; robot time from here is counted in SIPs
  std::vector<double> x;  // odometry at each SIP after it
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(c.wait_sips(1));
    x.push_back(c.state().x_m);
  }
  // Still driving at 1.9 s (watchdog 2 s), stopped for good by 2.1 s (decel 2 m/s^2 stops 0.1 m/s in 50 ms).
  EXPECT_GT(x[19] - x[18], 0.005);
  EXPECT_NEAR(x[21], x.back(), 1e-9);
  EXPECT_TRUE(stat(*sim)["watchdog_tripped"].get<bool>());
  // A command revives it: the setpoints are resumed.
  c.pulse();
  c.wait_sips(3);
  EXPECT_NEAR(speed_mps(), 0.1, tolerance);
}

TEST_P(SimFaults, the_client_reconnects_after_a_hang_up) {
  auto sim = start_sim();
  asio::io_context io;
  robot::ArcosClient c(io);
  c.connect(sim->pioneer());
  ASSERT_TRUE(c.wait_sips(5));
  const std::uint64_t before = c.state().sips;
  EXPECT_EQ(sim->control("hangup pioneer 300"), "ok");
  // The link is gone while the device is (its /dev/pts number may go to another pty meanwhile), then back.
  EXPECT_FALSE(fs::exists(fs::symlink_status(sim->pioneer()))) << sim->pioneer();
  EXPECT_FALSE(c.wait_sips(50));
  EXPECT_TRUE(c.lost());
  ASSERT_TRUE(c.reconnect());
  EXPECT_TRUE(c.wait_sips(5));
  EXPECT_TRUE(fs::is_symlink(sim->pioneer())) << sim->pioneer();
  EXPECT_GT(c.state().sips, before + 5);
  EXPECT_EQ(stat(*sim)["pioneer"]["hang_ups"].get<int>(), 1);
  EXPECT_GE(c.stats().reconnects, 1u);
}

TEST_P(SimFaults, tcp_serves_the_pioneer_as_mobilesim_does) {
  // A free port: bind to 0, read it back, release it.
  const int probe = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(probe, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ::getsockname(probe, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  ::close(probe);
  auto sim = start_sim({"--speed", "1", "--tcp", std::to_string(port)});
  asio::io_context io;
  asio::ip::tcp::socket s(io);
  s.connect({asio::ip::address_v4::loopback(), static_cast<unsigned short>(port)});
  auto roundtrip = [&](const Bytes& out, std::size_t want) {
    asio::write(s, asio::buffer(out));
    Bytes in(want);
    asio::read(s, asio::buffer(in));
    return in;
  };
  EXPECT_EQ(roundtrip(frame(0), 6), frame(0));
  EXPECT_EQ(roundtrip(frame(1), 6), frame(1));
  const Bytes id = roundtrip(frame(2), 3);
  EXPECT_EQ(id[0], 0xFA);
  EXPECT_EQ(id[1], 0xFB);
}

// --- training through the ptys ---

app::RunOptions small_run(int training, int evaluation) {
  app::RunOptions o;
  o.training = training;
  o.evaluation = evaluation;
  o.cache_dir = WMAZE_TEST_CACHE_DIR;
  o.threads = 1;
  return o;
}

TEST_P(SimFaults, corrupted_bytes_at_1_percent_are_rejected_and_counted_and_training_completes) {
  auto sim = start_sim({"--speed", "max", "--fault", "pioneer:corrupt=0.01", "--fault", "ir:corrupt=0.01"});
  // QEMU runs at about a tenth of the host port's speed: fewer episodes there (test time).
  app::RunOptions o = qemu() ? small_run(1, 1) : small_run(4, 2);
  o.untrained = !qemu();
  const app::Prepared p = app::prepare(o, app::load_named_scenario(o.scenario));
  app::DeviceOptions d;
  d.pioneer = sim->pioneer();
  d.ir = sim->ir();
  d.camera = sim->camera();
  const app::DeviceRunResult r = app::run_on_devices(o, p, d);
  ASSERT_TRUE(r.run.evaluation.has_value());
  EXPECT_EQ(r.run.result.episodes.size(), static_cast<std::size_t>(o.evaluation * (o.untrained ? 2 : 1) + o.training));
  EXPECT_GT(r.steps, 20u);
  // The host rejected what the simulator corrupted, and so did the device cores.
  EXPECT_GT(r.pioneer.bad_checksums + r.pioneer.rejected_bytes, 0u);
  EXPECT_GT(r.ir.bad_checksums + r.ir.rejected_bytes, 0u);
  const nlohmann::json s = stat(*sim);
  EXPECT_GT(s["pioneer"]["corrupted"].get<int>(), 0);
  EXPECT_GT(s["pioneer"]["rejected_bytes"].get<int>(), 0);
}

// The one-command form: `wmaze sim-run` starts wmaze-sim with the backend, trains through the ptys, stops it.
TEST_P(SimFaults, sim_run_starts_the_simulator_trains_through_the_ptys_and_stops_it) {
  std::string dir = ::testing::TempDir() + "/sim-run-XXXXXX";
  ASSERT_NE(::mkdtemp(dir.data()), nullptr);
  const std::string out = dir + "/" + backend_name({GetParam(), 0});
  const std::string cmd = std::string(WMAZE_PROGRAM) + " sim-run --firmware " + GetParam() +
                          " --training 1 --evaluation 1 --no-untrained --json --out " + out + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0;) text.append(buf.data(), n);
  const int status = ::pclose(pipe);
  ASSERT_EQ(status, 0) << text;
  const nlohmann::json j = nlohmann::json::parse(text.substr(text.find('{')), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << text;
  EXPECT_GE(j["steps"].get<int>(), 2);
  EXPECT_GT(j["robot_s"].get<double>(), 1.0);
  EXPECT_GT(j["pioneer"]["frames"].get<int>(), 10);
  EXPECT_GT(j["ir"]["frames"].get<int>(), 10);
  EXPECT_EQ(j["evaluation"]["episodes"].get<int>(), 1);
  std::printf("  sim-run --firmware %s: %d steps, %.0f s robot time in %.1f s wall (%.0fx)\n", GetParam(),
              j["steps"].get<int>(), j["robot_s"].get<double>(), j["wall_s"].get<double>(), j["real_time_factor"].get<double>());
}

// --- the QEMU backend's processes and errors ---

using wmaze::test::process_running;

TEST(SimQemu, the_qemu_boards_die_with_the_simulator_on_sigterm_and_on_sigkill) {
  // SIGTERM: wmaze-sim kills and reaps its two QEMUs; SIGKILL: their PR_SET_PDEATHSIG takes them down.
  for (const int sig : {SIGTERM, SIGKILL}) {
    app::SimProcess sim(WMAZE_SIM_PROGRAM, {"--speed", "1", "--firmware", "qemu:lm3s6965"});
    const std::vector<pid_t> boards = sim.status().at("qemu_pids").get<std::vector<pid_t>>();
    ASSERT_EQ(boards.size(), 2u);
    for (const pid_t p : boards) EXPECT_TRUE(process_running(p)) << p;
    ASSERT_EQ(::kill(sim.status().at("pid").get<pid_t>(), sig), 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while ((process_running(boards[0]) || process_running(boards[1])) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(milliseconds(20));
    for (const pid_t p : boards) EXPECT_FALSE(process_running(p)) << "QEMU " << p << " outlived wmaze-sim (signal " << sig << ")";
  }
}

int run_sim_status(const std::vector<std::string>& args) {
  std::string cmd = WMAZE_SIM_PROGRAM;
  for (const std::string& a : args) cmd += " '" + a + "'";
  const int st = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(SimQemu, a_missing_image_or_qemu_or_an_unknown_board_or_speed_n_is_refused_with_exit_code_2) {
  EXPECT_EQ(run_sim_status({"--firmware", "qemu:lm3s6965", "--image-dir", ::testing::TempDir() + "/no-images"}), 2);
  EXPECT_EQ(run_sim_status({"--firmware", "qemu:lm3s6965", "--qemu", ::testing::TempDir() + "/no-qemu"}), 2);
  EXPECT_EQ(run_sim_status({"--firmware", "qemu:z80"}), 2);
  EXPECT_EQ(run_sim_status({"--firmware", "qemu:lm3s6965", "--speed", "4"}), 2);
}

TEST(SimTraining, learning_through_the_ptys_has_the_shape_of_the_in_process_simrobot) {
  auto sim = start_sim();
  const app::RunOptions o = small_run(40, 12);
  const app::Prepared p = app::prepare(o, app::load_named_scenario(o.scenario));
  app::DeviceOptions d;
  d.pioneer = sim->pioneer();
  d.ir = sim->ir();
  d.camera = sim->camera();
  const app::DeviceRunResult pty = app::run_on_devices(o, p, d);
  const app::RunResult mem = app::run(o, p);
  ASSERT_TRUE(pty.run.untrained && pty.run.evaluation && mem.untrained && mem.evaluation);
  // Both learn: after training, fewer moves than the untrained weights need; and the two are alike.
  EXPECT_LT(pty.run.evaluation->mean_moves, pty.run.untrained->mean_moves - 5.0);
  EXPECT_LT(mem.evaluation->mean_moves, mem.untrained->mean_moves - 5.0);
  EXPECT_NEAR(pty.run.untrained->mean_moves, mem.untrained->mean_moves, 12.0);
  EXPECT_NEAR(pty.run.evaluation->mean_moves, mem.evaluation->mean_moves, 15.0);
  std::printf("  pty: untrained %.1f -> trained %.1f moves; SimRobot: %.1f -> %.1f; %.0f s robot time in %.2f s (%.0fx)\n",
              pty.run.untrained->mean_moves, pty.run.evaluation->mean_moves, mem.untrained->mean_moves,
              mem.evaluation->mean_moves, pty.robot_s, pty.wall_s, pty.robot_s / pty.wall_s);
}

}  // namespace
}  // namespace wmaze
