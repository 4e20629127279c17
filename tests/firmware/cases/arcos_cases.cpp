// Core test cases of the ARCOS server: handshake, every command's effect, profile, odometry, SIP, sonar, watchdog.
#include "tests/firmware/cases/arcos_cases.hpp"

#include <cmath>

#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/packet_types.hpp"
#include "tests/firmware/cases/rig.hpp"

namespace wmaze::firmware::testing {
namespace {

namespace cmd = protocol::command;
constexpr std::uint8_t kSip = protocol::packet::kSipStopped;
constexpr std::uint8_t kSipMoving = protocol::packet::kSipMoving;

// SIP payload offsets (after the ID byte, docs/arcos.md §4.1).
constexpr std::size_t kX = 0, kY = 2, kTh = 4, kLVel = 6, kRVel = 8, kBattery = 10, kStall = 11, kFlags = 15,
                      kSonarCount = 18, kReadings = 19;

const Recorded* last_sip(const ArcosRig& rig) {
  const Recorded* a = rig.client.rec.last(kSip);
  const Recorded* b = rig.client.rec.last(kSipMoving);
  if (a == nullptr) return b;
  if (b == nullptr) return a;
  return a->at_ms >= b->at_ms ? a : b;
}
std::uint32_t sip_count_of(const Client& c) { return c.rec.count(kSip) + c.rec.count(kSipMoving); }
std::uint32_t sip_count(const ArcosRig& rig) { return sip_count_of(rig.client); }

bool is_text(std::span<const std::uint8_t> d, std::size_t at, const char* s) {
  const std::size_t n = std::strlen(s);
  return at + n < d.size() && std::memcmp(d.data() + at, s, n) == 0 && d[at + n] == 0;
}

void handshake_as_aria(Checker& t) {
  ArcosRig rig;
  rig.server.tick(0);
  rig.client.raw("WMS2\r");  // ARIA's radio-modem string comes first on a serial port
  rig.client.send(0);
  rig.run(20);
  FW_REQUIRE(t, rig.client.rec.total() == 1);
  FW_EXPECT_EQ(t, rig.client.rec.recent(0)->id, 0);
  FW_EXPECT_EQ(t, rig.client.rec.recent(0)->size, 0);
  FW_EXPECT_EQ(t, rig.client.rec.last_frame_bytes(), 6u);  // FA FB 03 00 00 00
  rig.client.send(1);
  rig.run(20);
  FW_REQUIRE(t, rig.client.rec.total() == 2);
  FW_EXPECT_EQ(t, rig.client.rec.recent(0)->id, 1);
  rig.client.send(2);
  rig.run(20);
  FW_REQUIRE(t, rig.client.rec.total() == 3);
  const Recorded* id = rig.client.rec.recent(0);
  FW_EXPECT_EQ(t, id->id, 2);
  FW_EXPECT(t, is_text(id->data(), 0, "wmaze"));
  FW_EXPECT(t, is_text(id->data(), 6, "Pioneer"));
  FW_EXPECT(t, is_text(id->data(), 14, "p3dx-sh"));
  FW_EXPECT_EQ(t, id->size, 22);
  FW_EXPECT(t, !rig.server.link().is_open());
  FW_EXPECT_EQ(t, sip_count(rig), 0u);
  rig.client.send_int(1, 1);  // ARIA: OPEN with an int
  rig.run(10);
  FW_EXPECT(t, rig.server.link().is_open());
  rig.client.send_int(cmd::kConfig, 1);
  rig.run(200);
  FW_EXPECT_EQ(t, rig.client.rec.count(protocol::packet::kConfig), 1);
  FW_EXPECT(t, sip_count(rig) >= 1u);
  FW_EXPECT(t, rig.client.decoder_counters().total_rejected_bytes() == 0u);
}

void handshake_as_p2os(Checker& t) {
  ArcosRig rig;
  rig.server.tick(0);
  for (std::uint8_t id = 0; id < 3; ++id) {
    rig.client.send(id);
    rig.run(200);  // p2os sleeps 200 ms between its sync tries
    FW_REQUIRE(t, rig.client.rec.total() == id + 1u);
    FW_EXPECT_EQ(t, rig.client.rec.recent(0)->id, id);
  }
  rig.client.send(1);  // OPEN without an argument
  rig.client.send(0);  // PULSE
  rig.run(110);
  FW_EXPECT(t, rig.server.link().is_open());
  FW_EXPECT_EQ(t, sip_count(rig), 1u);  // paced by SIPs: p2os blocks for exactly one packet
  rig.client.send_int(cmd::kSonar, 0);
  rig.client.send_int(cmd::kSetA, 500);
  rig.client.send_int(cmd::kSetA, -400);
  rig.client.send_int(cmd::kBumpStall, 0);
  rig.client.send_int(cmd::kSonar, 1);
  const std::uint8_t seto_argtype_only[] = {protocol::kArgInt};
  rig.client.send_payload(cmd::kSetO, seto_argtype_only);  // p2os' SETO: the argtype and no integer bytes
  rig.run(100);
  FW_EXPECT_EQ(t, rig.server.params().trans_accel_mm_s2, 500);
  FW_EXPECT_EQ(t, rig.server.params().trans_decel_mm_s2, 400);
  FW_EXPECT(t, rig.server.link().is_open());
  rig.client.send(cmd::kStop);
  rig.client.send(2);  // bare CLOSE
  rig.run(20);
  FW_EXPECT(t, !rig.server.link().is_open());
}

void sync_out_of_sequence_restarts_at_sync0(Checker& t) {
  ArcosRig rig;
  rig.server.tick(0);
  rig.client.send(0);
  rig.run(10);
  rig.client.send(2);  // SYNC2 where SYNC1 belongs
  rig.run(10);
  FW_EXPECT_EQ(t, rig.client.rec.total(), 1u);
  rig.client.send(1);  // the handshake restarted: SYNC1 alone is not echoed
  rig.run(10);
  FW_EXPECT_EQ(t, rig.client.rec.total(), 1u);
  FW_EXPECT(t, rig.server.link().state() == link::State::kWaitSync0);
  FW_EXPECT(t, rig.connect_like_aria());
}

void garbage_and_bad_frames_before_sync0_are_skipped(Checker& t) {
  ArcosRig rig;
  rig.server.tick(0);
  const std::uint8_t junk[] = {0x00, 0xFA, 0x13, 0xFA, 0xFB, 0x03, 0x00, 0x00, 0x01, 0x55};  // bad checksum inside
  rig.client.raw(junk);
  rig.client.send(0);
  rig.run(10);
  FW_EXPECT_EQ(t, rig.client.rec.total(), 1u);
  FW_EXPECT_EQ(t, rig.client.rec.recent(0)->id, 0);
}

void close_is_accepted_in_any_state(Checker& t) {
  ArcosRig rig;
  rig.server.tick(0);
  rig.client.send(0);
  rig.client.send(1);
  rig.run(10);
  rig.client.send_int(2, 1);  // CLOSE 1 while waiting for SYNC2: back to the wait state, no identity
  rig.run(10);
  FW_EXPECT_EQ(t, rig.client.rec.total(), 2u);
  FW_EXPECT(t, rig.server.link().state() == link::State::kWaitSync0);
  FW_REQUIRE(t, rig.open_and_enable());
  rig.client.send_int(cmd::kVel, 200);
  rig.run(500);
  FW_EXPECT(t, rig.drive.commanded().left_mm_s > 0);
  rig.client.send_int(2, 1);
  rig.run(10);
  const std::uint32_t sips = sip_count(rig);
  rig.run(500);
  FW_EXPECT_EQ(t, sip_count(rig), sips);  // the SIP stream stopped
  FW_EXPECT(t, !rig.drive.enabled());
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
  FW_EXPECT_EQ(t, rig.server.params().trans_accel_mm_s2, arcos::Params{}.trans_accel_mm_s2);
}

void sync0_while_open_is_a_pulse(Checker& t) {
  ArcosRig rig;
  rig.pulse = false;
  FW_REQUIRE(t, rig.connect_like_aria());
  rig.client.rec.clear();
  rig.run(1500);
  rig.client.send(0);
  rig.run(1500);
  FW_EXPECT(t, rig.server.link().is_open());
  FW_EXPECT_EQ(t, rig.client.rec.count(0), 0);  // no echo once open, only SIPs
  FW_EXPECT(t, !rig.server.watchdog_tripped());
  FW_EXPECT_EQ(t, sip_count(rig), 30u);
}

void sip_every_cycle_with_the_p3dx_fields(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.run(1000);
  FW_EXPECT_EQ(t, sip_count(rig), 10u);
  const Recorded* a = rig.client.rec.recent(0);
  const Recorded* b = rig.client.rec.recent(1);
  FW_REQUIRE(t, a != nullptr && b != nullptr);
  FW_EXPECT_EQ(t, a->at_ms - b->at_ms, 100u);
  FW_EXPECT_EQ(t, a->id, kSip);  // at rest
  const auto d = a->data();
  FW_EXPECT_EQ(t, le16(d, kX), 0);
  FW_EXPECT_EQ(t, le16(d, kY), 0);
  FW_EXPECT_EQ(t, sle16(d, kTh), 0);
  FW_EXPECT_EQ(t, d[kBattery], 130);
  FW_EXPECT_EQ(t, le16(d, kFlags) & 0x1F, 0x07);  // motors enabled, sonar arrays 1 and 2
  const std::size_t after = kReadings + 3u * d[kSonarCount];
  FW_EXPECT_EQ(t, d.size(), after + 12u);  // through FAULTFLAGS
  FW_EXPECT_EQ(t, d[after + 3], 0xFF);     // DIGIN
  FW_EXPECT_EQ(t, le16(d, after + 5), 130u);  // BATTERYX10
}

void vel_accelerates_at_seta_and_stops_at_setv(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.client.send_int(cmd::kSetA, 200);
  rig.client.send_int(cmd::kSetV, 300);
  rig.client.send_int(cmd::kVel, 800);
  rig.run(10);
  rig.run(500);
  FW_EXPECT_NEAR(t, rig.drive.commanded().left_mm_s, 100, 3);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, rig.drive.commanded().right_mm_s);
  rig.run(2000);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 300);
  const Recorded* sip = last_sip(rig);
  FW_REQUIRE(t, sip != nullptr);
  FW_EXPECT_EQ(t, sip->id, kSipMoving);
  FW_EXPECT_NEAR(t, sle16(sip->data(), kLVel), 300, 2);
  FW_EXPECT_NEAR(t, sle16(sip->data(), kRVel), 300, 2);
  rig.client.send_int(cmd::kSetA, -600);  // deceleration
  rig.client.send_int(cmd::kVel, 0);
  rig.run(10);
  rig.run(250);
  FW_EXPECT_NEAR(t, rig.drive.commanded().left_mm_s, 150, 8);
  rig.run(300);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
  rig.client.send_int(cmd::kSetV, 5000);  // clamped to the top
  rig.run(10);
  FW_EXPECT_EQ(t, rig.server.params().trans_vel_max_mm_s, rig.server.params().trans_vel_top_mm_s);
}

void rvel_and_rotate_turn_at_setra(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.client.send_int(cmd::kSetRa, 60);
  rig.client.send_int(cmd::kRVel, 30);
  rig.run(10);
  rig.run(250);
  FW_EXPECT_NEAR(t, rig.server.motion().rot_velocity_deg_s(), 15.0, 0.7);
  rig.run(1000);
  FW_EXPECT_NEAR(t, rig.server.motion().rot_velocity_deg_s(), 30.0, 0.01);
  // Counter-clockwise: the right wheel forward, left backward, by w / DiffConv each.
  const double half = 30.0 * 3.14159265 / 180.0 / 0.0056;
  FW_EXPECT_NEAR(t, rig.drive.commanded().right_mm_s, half, 1);
  FW_EXPECT_NEAR(t, rig.drive.commanded().left_mm_s, -half, 1);
  rig.client.send_int(cmd::kRotate, -20);
  rig.client.send_int(cmd::kSetRv, 10);
  rig.run(2000);
  FW_EXPECT_NEAR(t, rig.server.motion().rot_velocity_deg_s(), -10.0, 0.01);
}

void vel2_decodes_both_encodings(Checker& t) {
  {
    ArcosRig rig;
    FW_REQUIRE(t, rig.open_and_enable());
    const std::uint8_t aria[] = {0x1B, 0xF6, 0x04};  // left -5, right +10 units as ARIA sends it
    rig.client.send_payload(cmd::kVel2, aria);
    rig.run(3000);
    FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, -100);
    FW_EXPECT_EQ(t, rig.drive.commanded().right_mm_s, 200);
  }
  {
    ArcosRig rig;
    FW_REQUIRE(t, rig.open_and_enable());
    const std::uint8_t player[] = {0x3B, 0x0A, 0xFB};  // the same command as Player sends it
    rig.client.send_payload(cmd::kVel2, player);
    rig.run(3000);
    FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, -100);
    FW_EXPECT_EQ(t, rig.drive.commanded().right_mm_s, 200);
    rig.client.send_int(cmd::kVel, 0);  // back to (v, w) control
    rig.client.send_int(cmd::kRVel, 0);
    rig.run(3000);
    FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
    FW_EXPECT_EQ(t, rig.drive.commanded().right_mm_s, 0);
  }
}

void move_travels_the_distance_and_stops(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.client.send_int(cmd::kMove, 500);
  rig.run(10);
  FW_EXPECT(t, !rig.server.motion().move_done());
  rig.run(6000);
  FW_EXPECT(t, rig.server.motion().move_done());
  FW_EXPECT_NEAR(t, rig.server.odometry().x_mm(), 500.0, 3.0);
  FW_EXPECT_NEAR(t, rig.server.odometry().y_mm(), 0.0, 0.5);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
  const Recorded* sip = last_sip(rig);
  FW_REQUIRE(t, sip != nullptr);
  FW_EXPECT_EQ(t, sip->id, kSip);
  FW_EXPECT_NEAR(t, le16(sip->data(), kX), 500, 3);
  rig.client.send_int(cmd::kMove, -200);  // backwards
  rig.run(5000);
  FW_EXPECT_NEAR(t, rig.server.odometry().x_mm(), 300.0, 3.0);
}

void head_and_dhead_turn_to_the_heading(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.client.send_int(cmd::kHead, 90);
  rig.run(5000);
  FW_EXPECT(t, rig.server.motion().heading_done());
  FW_EXPECT_NEAR(t, rig.heading_deg(), 90.0, 1.0);
  const Recorded* sip = last_sip(rig);
  FW_REQUIRE(t, sip != nullptr);
  FW_EXPECT_NEAR(t, sle16(sip->data(), kTh), 1024, 12);  // 4096 units per turn
  rig.client.send_int(cmd::kDHead, -45);
  rig.run(5000);
  FW_EXPECT_NEAR(t, rig.heading_deg(), 45.0, 1.0);
  rig.client.send_int(cmd::kHead, -90);  // ARIA sends negative headings (0x1B form)
  rig.run(6000);
  FW_EXPECT_NEAR(t, rig.heading_deg(), -90.0, 1.0);
  FW_EXPECT_NEAR(t, rig.server.odometry().x_mm(), 0.0, 1.0);  // turned on the spot
}

void stop_decelerates_and_e_stop_is_immediate(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.client.send_int(cmd::kVel, 400);
  rig.run(3000);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 400);
  rig.client.send(cmd::kStop);
  rig.run(20);
  FW_EXPECT(t, rig.drive.commanded().left_mm_s > 350);  // decelerating at 300 mm/s2
  rig.run(2000);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
  rig.client.send_int(cmd::kVel, 400);
  rig.run(3000);
  rig.client.send_int(cmd::kEStop, 1);
  rig.run(10);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
  FW_EXPECT_EQ(t, rig.drive.commanded().right_mm_s, 0);
}

void motion_needs_enabled_motors(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.connect_like_aria());
  rig.client.send_int(cmd::kVel, 300);
  rig.run(1000);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
  FW_EXPECT(t, !rig.drive.enabled());
  const Recorded* sip = last_sip(rig);
  FW_REQUIRE(t, sip != nullptr);
  FW_EXPECT_EQ(t, le16(sip->data(), kFlags) & 1, 0);
  rig.client.send_int(cmd::kEnable, 1);
  rig.client.send_int(cmd::kVel, 300);
  rig.run(2000);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 300);
  rig.client.send_int(cmd::kEnable, 0);
  rig.run(10);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
}

void odometry_matches_the_closed_form_arc(Checker& t) {
  ArcosRig rig;
  rig.plant = false;
  FW_REQUIRE(t, rig.connect_like_aria());
  // Wheels at constant speeds: an arc of radius r = track/2 * (R+L)/(R-L), turning rate w = (R-L)/track.
  const double ticks_per_mm = rig.server.params().ticks_per_mm;
  const double track = 2.0 / 0.0056;
  const double left = 200.0, right = 300.0;  // mm/s
  const double w = (right - left) / track;
  const double v = 0.5 * (left + right);
  double t_s = 0.0;
  for (int i = 0; i < 400; ++i) {  // 4 s
    t_s += 0.01;
    rig.encoders.set({static_cast<std::int32_t>(std::lround(left * t_s * ticks_per_mm)),
                      static_cast<std::int32_t>(std::lround(right * t_s * ticks_per_mm))});
    rig.step();
  }
  const double th = w * t_s;
  const double x = v / w * std::sin(th);
  const double y = v / w * (1.0 - std::cos(th));
  FW_EXPECT_NEAR(t, rig.server.odometry().x_mm(), x, 1.0);
  FW_EXPECT_NEAR(t, rig.server.odometry().y_mm(), y, 1.0);
  FW_EXPECT_NEAR(t, rig.server.odometry().heading_rad(), th, 0.002);
  const Recorded* sip = last_sip(rig);
  FW_REQUIRE(t, sip != nullptr);
  FW_EXPECT_NEAR(t, le16(sip->data(), kX), std::lround(x), 2);
  FW_EXPECT_NEAR(t, le16(sip->data(), kY), std::lround(y), 2);
  FW_EXPECT_NEAR(t, sle16(sip->data(), kTh), std::lround(th * 4096.0 / (2.0 * 3.14159265358979)), 1);
  FW_EXPECT_NEAR(t, sle16(sip->data(), kLVel), left, 2);
  FW_EXPECT_NEAR(t, sle16(sip->data(), kRVel), right, 2);
  rig.client.send(cmd::kSetO);
  rig.run(100);
  const Recorded* reset = last_sip(rig);
  FW_REQUIRE(t, reset != nullptr);
  FW_EXPECT_NEAR(t, le16(reset->data(), kX), 0, 1);
  FW_EXPECT_NEAR(t, sle16(reset->data(), kTh), 0, 1);
}

void sonar_fires_in_polling_order_and_reports_only_new_readings(Checker& t) {
  ArcosRig rig;
  for (std::uint8_t i = 0; i < 16; ++i) rig.sonar.set_range(i, static_cast<std::uint16_t>(1000 + i));
  FW_REQUIRE(t, rig.connect_like_aria());
  const std::uint8_t order[] = {3, 1, 2};  // sonar numbers are 1-based: discs 2, 0, 1
  rig.client.send_str(cmd::kPolling, order);
  rig.client.send_int(cmd::kSonarCycle, 20);
  rig.run(10);
  rig.tick_ms = 1;
  std::uint8_t fired[6] = {};
  std::uint32_t seen = rig.sonar.fired_count();
  for (int n = 0; n < 6;) {
    rig.step();
    if (rig.sonar.fired_count() != seen) {
      seen = rig.sonar.fired_count();
      fired[n++] = rig.sonar.last_fired();
    }
  }
  const std::uint8_t expected[6] = {2, 0, 1, 2, 0, 1};
  for (int i = 0; i < 6; ++i) FW_EXPECT_EQ(t, fired[i], expected[i]);
  rig.client.rec.clear();
  rig.run(100);  // 5 pings per SIP: each of the three discs once, with its latest range
  const Recorded* sip = last_sip(rig);
  FW_REQUIRE(t, sip != nullptr);
  const auto d = sip->data();
  FW_EXPECT_EQ(t, d[kSonarCount], 3);
  for (std::size_t i = 0; i < d[kSonarCount] && i < 3; ++i) {
    const std::uint8_t disc = d[kReadings + 3 * i];
    FW_EXPECT(t, disc <= 2);
    FW_EXPECT_EQ(t, le16(d, kReadings + 3 * i + 1), 1000u + disc);
  }
  rig.client.send_int(cmd::kSonar, 0);
  rig.run(300);
  const Recorded* off = last_sip(rig);
  FW_REQUIRE(t, off != nullptr);
  FW_EXPECT_EQ(t, off->data()[kSonarCount], 0);
  FW_EXPECT_EQ(t, le16(off->data(), kFlags) & 0x1E, 0);
}

// As on a P3-DX, each array fires one disc per 40 ms cycle, the rear one half a cycle after the front: the whole
// ring (both arrays of eight) in 320 ms, the front discs in ring order at 0, 40, 80 ... ms.
void default_sonar_sweeps_all_sixteen_in_eight_cycles(Checker& t) {
  ArcosRig rig;
  rig.tick_ms = 1;
  FW_REQUIRE(t, rig.connect_like_aria());
  rig.client.rec.clear();
  // OPEN fired the first front disc already (the connection ran 10 ms past it): record 17, check from a front one.
  std::uint32_t seen = rig.sonar.fired_count();
  std::uint8_t all[17] = {};
  std::uint32_t all_ms[17] = {};
  for (int n = 0; n < 17 && rig.now_ms < 2000;) {
    rig.step();
    if (rig.sonar.fired_count() != seen) {
      seen = rig.sonar.fired_count();
      all_ms[n] = rig.now_ms;
      all[n++] = rig.sonar.last_fired();
    }
  }
  const int k = all[0] >= 8 ? 1 : 0;
  const std::uint8_t* fired = all + k;
  const std::uint32_t* at_ms = all_ms + k;
  FW_EXPECT(t, at_ms[15] - at_ms[0] < 320u);
  std::uint32_t each = 0;
  for (int i = 0; i < 16; ++i) each |= 1u << fired[i];
  FW_EXPECT_EQ(t, each, 0xFFFFu);  // every disc once
  for (int i = 0; i < 16; i += 2) {
    FW_EXPECT_EQ(t, fired[i] + 8, fired[i + 1]);                          // a front disc, then its rear twin
    if (i > 0) FW_EXPECT_EQ(t, fired[i], (fired[i - 2] + 1) % 8);       // in ring order
    FW_EXPECT_EQ(t, at_ms[i + 1] - at_ms[i], 20u);                       // half a cycle apart
    if (i > 0) FW_EXPECT_EQ(t, at_ms[i] - at_ms[i - 2], 40u);            // one per array per cycle
  }
  rig.tick_ms = 10;
  rig.run(500);
  const Recorded* sip = last_sip(rig);
  FW_REQUIRE(t, sip != nullptr);
  FW_EXPECT(t, sip->data()[kSonarCount] >= 4);  // 100 ms: five pings, two per 40 ms cycle
  FW_EXPECT(t, sip->data()[kSonarCount] <= 6);
}

void watchdog_stops_and_resumes_on_the_next_command(Checker& t) {
  ArcosRig rig;
  rig.pulse = false;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.client.send_int(cmd::kVel, 300);
  rig.run(1900);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 300);
  FW_EXPECT(t, !rig.server.watchdog_tripped());
  rig.run(200);  // over 2 s of silence
  FW_EXPECT(t, rig.server.watchdog_tripped());
  rig.run(1500);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
  FW_EXPECT(t, rig.server.link().is_open());  // still connected, SIPs still flowing
  rig.client.send(0);  // PULSE
  rig.run(10);
  FW_EXPECT(t, !rig.server.watchdog_tripped());
  rig.run(1500);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 300);  // back to the last setpoint
}

void config_packet_reports_the_working_values(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.connect_like_aria());
  rig.client.send_int(cmd::kSetV, 450);
  rig.client.send_int(cmd::kConfig, 1);
  rig.run(10);
  const Recorded* c = rig.client.rec.last(protocol::packet::kConfig);
  FW_REQUIRE(t, c != nullptr);
  FW_EXPECT(t, rig.client.rec.last_frame_bytes() - 3u < 128u);  // byte count under 128 (docs/arcos.md §7.1)
  const auto d = c->data();
  FW_EXPECT(t, is_text(d, 0, "Pioneer"));
  FW_EXPECT(t, is_text(d, 8, "p3dx-sh"));
  protocol::PayloadReader r(d);
  r.cstring();
  r.cstring();
  r.cstring();
  r.u8();
  FW_EXPECT_EQ(t, r.u16(), 360);   // RotVelTop
  FW_EXPECT_EQ(t, r.u16(), 1000);  // TransVelTop
  r.u16();
  r.u16();
  r.u16();
  r.cstring();
  FW_EXPECT_EQ(t, r.u8(), 100);  // SIP cycle
  r.u8();
  r.u8();
  r.u16();
  r.u16();
  r.u8();
  r.u16();
  r.u16();
  FW_EXPECT_EQ(t, r.u16(), 2000);  // watchdog
  r.u8();
  r.u16();
  r.u16();
  r.u16();
  r.u16();
  r.u16();
  FW_EXPECT_EQ(t, r.u16(), 450);  // TransVelMax, the working value
  FW_EXPECT(t, r.ok());
}

void encoder_and_io_streams(Checker& t) {
  ArcosRig rig;
  rig.plant = false;
  FW_REQUIRE(t, rig.connect_like_aria());
  rig.encoders.set({123456, -42});
  rig.client.send_int(cmd::kEncoder, 2);
  rig.client.rec.clear();
  rig.run(500);
  FW_EXPECT_EQ(t, rig.client.rec.count(protocol::packet::kEncoder), sip_count(rig));
  const Recorded* e = rig.client.rec.last(protocol::packet::kEncoder);
  FW_REQUIRE(t, e != nullptr);
  FW_EXPECT_EQ(t, static_cast<std::int32_t>(le32(e->data(), 0)), 123456);
  FW_EXPECT_EQ(t, static_cast<std::int32_t>(le32(e->data(), 4)), -42);
  FW_EXPECT(t, rig.client.rec.recent(0)->id == protocol::packet::kEncoder);  // right after its SIP
  rig.client.send_int(cmd::kEncoder, 0);
  rig.client.send_int(cmd::kIoRequest, 1);
  rig.run(10);
  rig.client.rec.clear();
  rig.run(500);
  FW_EXPECT_EQ(t, rig.client.rec.count(protocol::packet::kEncoder), 0);
  FW_EXPECT_EQ(t, rig.client.rec.count(protocol::packet::kIo), 1);
}

void bumpstall_and_stall_flags(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.drive.status_in().right_stalled = true;
  rig.run(200);
  const Recorded* s = last_sip(rig);
  FW_REQUIRE(t, s != nullptr);
  FW_EXPECT_EQ(t, le16(s->data(), kStall), 0x0100);
  rig.drive.status_in().right_stalled = false;
  rig.client.send_int(cmd::kBumpStall, 1);  // stall on front bumpers
  rig.client.send_int(cmd::kVel, 300);
  rig.run(2000);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 300);
  rig.drive.status_in().rear_bumpers = 0x01;  // rear: not selected, no stall
  rig.run(100);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 300);
  rig.drive.status_in().front_bumpers = 0x04;
  rig.run(100);
  FW_EXPECT_EQ(t, rig.drive.commanded().left_mm_s, 0);
  const Recorded* b = last_sip(rig);
  FW_REQUIRE(t, b != nullptr);
  FW_EXPECT_EQ(t, le16(b->data(), kStall), 0x0100 | 0x0001 | (0x04 << 9) | (0x01 << 1));
}

void unknown_and_unsupported_commands_are_silently_acknowledged(Checker& t) {
  ArcosRig rig;
  FW_REQUIRE(t, rig.open_and_enable());
  rig.client.send_int(33, 1);   // GRIPPER
  rig.client.send_int(70, 5);   // ARM_*
  const std::uint8_t tune[] = {10, 60};
  rig.client.send_str(15, tune);  // SAY
  rig.client.send_int(50, 2);   // HOSTBAUD: AUTOBAUD is 0, so no switch
  rig.client.send(200);
  rig.client.send_int(224, 5);  // SIM_SET_POSE without a simulator hook
  rig.run(1000);
  FW_EXPECT(t, rig.server.link().is_open());
  FW_EXPECT_EQ(t, rig.client.rec.total(), sip_count(rig));  // nothing but SIPs came back
  FW_EXPECT_EQ(t, sip_count(rig), 10u);
}

class RecordingHook final : public arcos::SimHook {
 public:
  int commands = 0;
  int after_sips = 0;
  int session_resets = 0;
  std::uint8_t last_id = 0;

 private:
  void do_command(const link::Command& c, link::Link& l) override {
    ++commands;
    last_id = c.id;
    std::array<std::uint8_t, 8> out;
    protocol::PacketWriter w(out, 0x62);
    l.send({out.data(), w.finish()});
  }
  void do_after_sip(link::Link&) override { ++after_sips; }
  void do_session_reset() override { ++session_resets; }
};

// A server with a board hook, on plain devices and no plant; tick(ms) runs it in 10 ms steps.
template <typename Hook>
struct HookedRig {
  TestUart uart;
  host::PlainDrive drive;
  host::PlainEncoders encoders;
  host::PlainSonar sonar{16};
  Hook hook;
  arcos::Server server{{uart, drive, encoders, sonar}, arcos::kP3dxIdentity, &hook};
  Client client{uart};
  std::uint32_t now = 0;

  void tick(int ms) {
    for (int i = 0; i < ms; i += 10) {
      server.tick(now += 10);
      client.drain(now);
    }
  }
};

void sim_commands_reach_the_board_hook(Checker& t) {
  HookedRig<RecordingHook> rig;
  auto& [uart, drive, encoders, sonar, hook, server, client, now] = rig;
  for (std::uint8_t id = 0; id < 3; ++id) client.send(id);
  client.send_int(1, 1);
  client.send_int(237, 2);  // SIM_STAT
  for (int i = 0; i < 32; ++i) {
    server.tick(now += 10);
    client.drain(now);
  }
  FW_EXPECT_EQ(t, hook.commands, 1);
  FW_EXPECT_EQ(t, hook.last_id, 237);
  FW_EXPECT_EQ(t, hook.after_sips, 3);
  FW_EXPECT_EQ(t, client.rec.count(0x62), 1);
}

void sim_reset_through_a_hook_zeroes_the_odometry(Checker& t) {
  HookedRig<RecordingHook> rig;
  auto& [uart, drive, encoders, sonar, hook, server, client, now] = rig;
  for (std::uint8_t id = 0; id < 3; ++id) client.send(id);
  client.send_int(1, 1);
  // Both wheels 100 mm apart and turned: the odometry leaves 0, 0, 0.
  std::int32_t left = 0, right = 0;
  for (int i = 0; i < 100; ++i) {
    left += 64;
    right += 192;
    encoders.set({left, right});
    server.tick(now += 10);
    client.drain(now);
  }
  FW_REQUIRE(t, std::fabs(server.odometry().x_mm()) > 50.0f);
  FW_REQUIRE(t, std::fabs(server.odometry().heading_rad()) > 0.1f);
  client.send(cmd::kSimReset);
  for (int i = 0; i < 12; ++i) {
    server.tick(now += 10);
    client.drain(now);
  }
  FW_EXPECT_EQ(t, hook.commands, 1);
  FW_EXPECT_EQ(t, hook.last_id, cmd::kSimReset);
  FW_EXPECT_EQ(t, server.odometry().x_mm(), 0.0f);
  FW_EXPECT_EQ(t, server.odometry().y_mm(), 0.0f);
  FW_EXPECT_EQ(t, server.odometry().heading_rad(), 0.0f);
  const Recorded* a = client.rec.last(kSip);
  FW_REQUIRE(t, a != nullptr);
  FW_EXPECT_EQ(t, le16(a->data(), kX), 0);
  FW_EXPECT_EQ(t, le16(a->data(), kY), 0);
  FW_EXPECT_EQ(t, sle16(a->data(), kTh), 0);
  // The path length (MOVE's reference) is kept, as SETO keeps it.
  FW_EXPECT(t, server.odometry().distance_mm() > 50.0f);
}


// A board hook that streams as the simulator's does: SIM_STAT 2 starts one 0x62 packet after every SIP.
class StreamingHook final : public arcos::SimHook {
 public:
  bool streaming = false;

 private:
  void do_command(const link::Command& c, link::Link&) override {
    if (c.id == cmd::kSimStat) streaming = c.int_arg(1) >= 2;
  }
  void do_after_sip(link::Link& l) override {
    if (!streaming) return;
    std::array<std::uint8_t, 8> out;
    protocol::PacketWriter w(out, 0x62);
    l.send({out.data(), w.finish()});
  }
  void do_session_reset() override { streaming = false; }
};

// Everything one client asked for ends with its session: a new OPEN starts as the first one did.
void a_new_session_starts_with_every_stream_and_setting_reset(Checker& t) {
  HookedRig<StreamingHook> rig;
  auto& [uart, drive, encoders, sonar, hook, server, client, now] = rig;
  const auto run = [&rig](int ms) { rig.tick(ms); };
  auto open = [&] {
    for (std::uint8_t id = 0; id < 3; ++id) client.send(id);
    client.send_int(1, 1);
    run(20);
  };
  open();
  FW_REQUIRE(t, server.link().is_open());
  client.send_int(cmd::kSimStat, 2);
  client.send_int(cmd::kEncoder, 2);
  client.send_int(cmd::kIoRequest, 2);
  client.send_int(cmd::kSonar, 0);
  client.send_int(cmd::kSetV, 200);
  client.send_int(cmd::kEnable, 1);
  client.send_int(cmd::kRVel, 20);
  run(300);
  FW_REQUIRE(t, client.rec.count(0x62) >= 2);
  FW_REQUIRE(t, client.rec.count(protocol::packet::kEncoder) >= 2);
  FW_REQUIRE(t, client.rec.count(protocol::packet::kIo) >= 2);
  FW_REQUIRE(t, server.motors_enabled());
  client.send(2);  // CLOSE
  run(200);
  open();
  client.rec.clear();
  run(1000);
  FW_EXPECT(t, sip_count_of(client) >= 9u);
  FW_EXPECT_EQ(t, client.rec.count(0x62), 0);  // SIMSTAT: off
  FW_EXPECT_EQ(t, client.rec.count(protocol::packet::kEncoder), 0);
  FW_EXPECT_EQ(t, client.rec.count(protocol::packet::kIo), 0);
  FW_EXPECT_EQ(t, client.rec.total(), sip_count_of(client));  // nothing but SIPs
  FW_EXPECT(t, !server.motors_enabled());
  FW_EXPECT_EQ(t, drive.commanded().left_mm_s, 0);
  FW_EXPECT_EQ(t, drive.commanded().right_mm_s, 0);
  FW_EXPECT_EQ(t, server.params().trans_vel_max_mm_s, arcos::Params{}.trans_vel_max_mm_s);
  FW_EXPECT_EQ(t, server.sonar().enabled_arrays(), 0x03);  // both arrays on again
  // Enabling the motors again does not bring back the old session's rotation.
  client.send_int(cmd::kEnable, 1);
  run(500);
  FW_EXPECT_EQ(t, drive.commanded().left_mm_s, 0);
  FW_EXPECT_EQ(t, drive.commanded().right_mm_s, 0);
}

// One corrupted count byte (the decoder then waits for up to 204 bytes) costs at most the inter-byte timeout:
// the command behind it is decoded again when the link has been silent that long (docs/protocol.md §2).
void a_corrupted_count_byte_delays_the_next_command_by_at_most_the_inter_byte_timeout(Checker& t) {
  ArcosRig rig;
  rig.pulse = false;
  rig.tick_ms = 1;
  FW_REQUIRE(t, rig.open_and_enable());
  const std::uint16_t timeout = rig.server.link().inter_byte_timeout_ms();
  FW_REQUIRE(t, timeout == link::kDefaultInterByteTimeoutMs);
  // VEL 100 with its count byte hit: 0x06 became 0xC6 (198 bytes to wait for).
  const std::uint8_t corrupt[] = {0xFA, 0xFB, 0xC6, cmd::kVel, 0x3B, 100, 0};
  rig.client.raw(corrupt);
  rig.run(30);
  rig.client.send_int(cmd::kVel, 300);  // 30 ms later: swallowed by the candidate at first
  const std::uint32_t sent_ms = rig.now_ms;
  std::uint32_t applied_ms = 0;
  for (int i = 0; i < 3000 && applied_ms == 0; ++i) {
    rig.step();
    if (rig.drive.commanded().left_mm_s > 0) applied_ms = rig.now_ms;
  }
  FW_REQUIRE(t, applied_ms != 0);
  // Released when the link has been silent for the timeout; the wheels then need a few ms (at 300 mm/s^2) to
  // reach the 1 mm/s the drive's integer command shows.
  FW_EXPECT(t, applied_ms - sent_ms <= timeout + 8u);
  FW_EXPECT(t, applied_ms - sent_ms >= timeout);  // it was held: the timeout, not chance, released it
  FW_EXPECT_EQ(t, rig.server.link().decoder_counters().spans(protocol::RejectCause::kTimedOut), 1u);
  // A command after a silence longer than the timeout is acted on at once.
  rig.client.raw(corrupt);
  rig.run(timeout + 20);
  rig.client.send_int(cmd::kEnable, 0);
  rig.run(2);
  FW_EXPECT(t, !rig.server.motors_enabled());
  FW_EXPECT_EQ(t, rig.server.link().decoder_counters().spans(protocol::RejectCause::kTimedOut), 2u);
}
}  // namespace

const Case kArcosCases[] = {
    {"handshake_as_aria", handshake_as_aria},
    {"handshake_as_p2os", handshake_as_p2os},
    {"sync_out_of_sequence_restarts_at_sync0", sync_out_of_sequence_restarts_at_sync0},
    {"garbage_and_bad_frames_before_sync0_are_skipped", garbage_and_bad_frames_before_sync0_are_skipped},
    {"close_is_accepted_in_any_state", close_is_accepted_in_any_state},
    {"sync0_while_open_is_a_pulse", sync0_while_open_is_a_pulse},
    {"sip_every_cycle_with_the_p3dx_fields", sip_every_cycle_with_the_p3dx_fields},
    {"vel_accelerates_at_seta_and_stops_at_setv", vel_accelerates_at_seta_and_stops_at_setv},
    {"rvel_and_rotate_turn_at_setra", rvel_and_rotate_turn_at_setra},
    {"vel2_decodes_both_encodings", vel2_decodes_both_encodings},
    {"move_travels_the_distance_and_stops", move_travels_the_distance_and_stops},
    {"head_and_dhead_turn_to_the_heading", head_and_dhead_turn_to_the_heading},
    {"stop_decelerates_and_e_stop_is_immediate", stop_decelerates_and_e_stop_is_immediate},
    {"motion_needs_enabled_motors", motion_needs_enabled_motors},
    {"odometry_matches_the_closed_form_arc", odometry_matches_the_closed_form_arc},
    {"sonar_fires_in_polling_order_and_reports_only_new_readings", sonar_fires_in_polling_order_and_reports_only_new_readings},
    {"default_sonar_sweeps_all_sixteen_in_eight_cycles", default_sonar_sweeps_all_sixteen_in_eight_cycles},
    {"watchdog_stops_and_resumes_on_the_next_command", watchdog_stops_and_resumes_on_the_next_command},
    {"config_packet_reports_the_working_values", config_packet_reports_the_working_values},
    {"encoder_and_io_streams", encoder_and_io_streams},
    {"bumpstall_and_stall_flags", bumpstall_and_stall_flags},
    {"unknown_and_unsupported_commands_are_silently_acknowledged", unknown_and_unsupported_commands_are_silently_acknowledged},
    {"sim_commands_reach_the_board_hook", sim_commands_reach_the_board_hook},
    {"sim_reset_through_a_hook_zeroes_the_odometry", sim_reset_through_a_hook_zeroes_the_odometry},
    {"a_new_session_starts_with_every_stream_and_setting_reset", a_new_session_starts_with_every_stream_and_setting_reset},
    {"a_corrupted_count_byte_delays_the_next_command_by_at_most_the_inter_byte_timeout",
     a_corrupted_count_byte_delays_the_next_command_by_at_most_the_inter_byte_timeout},
};
const std::size_t kArcosCaseCount = sizeof(kArcosCases) / sizeof(kArcosCases[0]);

}  // namespace wmaze::firmware::testing
