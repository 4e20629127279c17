// The message layer: golden decodes of the docs/arcos.md examples and round trips of every message.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "golden_vectors.hpp"
#include "test_util.hpp"
#include "wmaze/protocol/protocol.hpp"

namespace wp = wmaze::protocol;
using wp::DecodeStatus;
using wp::test::Bytes;
using wp::test::hex;

namespace {

Bytes golden(std::string_view name) {
  for (const auto& v : wp::test::kGoldenVectors)
    if (v.name == name) return hex(v.hex);
  ADD_FAILURE() << "no golden vector " << name;
  return {};
}

wp::FrameView view(const Bytes& b) { return wp::FrameView(std::span<const std::uint8_t>(b)); }

std::string str(const wp::WireString& s) { return std::string(s.view().begin(), s.view().end()); }

template <typename Encode>
Bytes encoded(Encode&& encode) {
  Bytes out(wp::kMaxFrameBytes);
  out.resize(encode(std::span<std::uint8_t>(out)));
  return out;
}

// Fills every numeric field of a table with a random in-range value.
template <typename M>
void randomize(std::span<const wp::Field<M>> fields, M& m, std::mt19937_64& rng) {
  for (const auto& f : fields) {
    if (f.number == nullptr) continue;
    std::int64_t lo = 0, hi = 0;
    switch (f.type) {
      case wp::WireType::kU8: hi = 255; break;
      case wp::WireType::kS8: lo = -128; hi = 127; break;
      case wp::WireType::kU16: hi = 65535; break;
      case wp::WireType::kS16: lo = -32768; hi = 32767; break;
      case wp::WireType::kU32: hi = 4294967295LL; break;
      case wp::WireType::kS32: lo = -2147483648LL; hi = 2147483647LL; break;
      case wp::WireType::kCString: break;
    }
    m.*f.number = std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
  }
}

template <typename M>
void expect_same_fields(std::span<const wp::Field<M>> fields, const M& a, const M& b) {
  for (const auto& f : fields) {
    if (f.number != nullptr) {
      EXPECT_EQ(a.*f.number, b.*f.number) << f.name;
    } else {
      EXPECT_EQ(str(a.*f.text), str(b.*f.text)) << f.name;
    }
  }
}

TEST(Commands, golden_commands_decode_to_their_names_and_values) {
  struct Case {
    const char* vector;
    const char* name;
    bool has_arg;
    std::int32_t value;
  };
  for (const Case& c : {Case{"SYNC0", "PULSE", false, 0}, Case{"SYNC1", "OPEN", false, 0},
                        Case{"SYNC2", "CLOSE", false, 0}, Case{"ENABLE 1", "ENABLE", true, 1},
                        Case{"OPEN int 1", "OPEN", true, 1}, Case{"VEL -100", "VEL", true, -100},
                        Case{"RVEL -10", "RVEL", true, -10}}) {
    const Bytes frame = golden(c.vector);
    const wp::CommandMessage m = wp::decode_command(view(frame));
    ASSERT_NE(m.info, nullptr) << c.vector;
    EXPECT_STREQ(m.info->name, c.name);
    EXPECT_EQ(m.status, DecodeStatus::kOk) << c.vector;
    EXPECT_EQ(m.has_arg(), c.has_arg);
    EXPECT_EQ(m.int_value(), c.value);
  }
}

TEST(Commands, wait_state_names_find_the_sync_commands) {
  EXPECT_EQ(wp::find_command("sync0")->number, 0);
  EXPECT_EQ(wp::find_command("SYNC2")->number, 2);
  EXPECT_EQ(wp::find_command("vel")->number, 11);
  EXPECT_EQ(wp::find_command("VELX"), nullptr);
  EXPECT_EQ(wp::find_command("VE"), nullptr);
  EXPECT_STREQ(wp::find_command(std::uint8_t{0})->wait_name, "SYNC0");
}

TEST(Commands, table_is_sorted_unique_and_names_round_trip) {
  std::uint8_t last = 0;
  bool first = true;
  for (const auto& info : wp::command_table()) {
    if (!first) {
      EXPECT_GT(info.number, last) << info.name;
    }
    first = false;
    last = info.number;
    EXPECT_EQ(wp::find_command(info.name), &info);
    EXPECT_EQ(wp::find_command(info.number), &info);
  }
  // Every number docs/arcos.md §3 lists, the simulator extensions and the IR board's three.
  for (int n : {0,   1,   2,   3,   4,   5,   6,   7,   8,   9,   10,  11,  12,  13,  15,  17,  18,  19,  20,
                21,  22,  23,  26,  28,  29,  30,  32,  33,  35,  36,  37,  38,  39,  40,  41,  42,  43,  44,
                45,  47,  48,  49,  50,  51,  52,  53,  55,  56,  58,  59,  60,  61,  62,  65,  66,  67,  68,
                70,  71,  72,  73,  74,  75,  76,  77,  78,  79,  80,  81,  82,  83,  84,  85,  86,  87,  88,
                89,  90,  91,  92,  93,  95,  96,  97,  98,  100, 101, 102, 110, 113, 125, 126, 127, 128, 129,
                224, 225, 226, 230, 231, 232, 233, 236, 237, 238, 239, 250, 253, 255}) {
    EXPECT_NE(wp::find_command(static_cast<std::uint8_t>(n)), nullptr) << n;
  }
}

TEST(Commands, every_command_round_trips_its_argument_kind) {
  for (const auto& info : wp::command_table()) {
    Bytes frame;
    switch (info.arg) {
      case wp::ArgKind::kNone:
      case wp::ArgKind::kVariable:
        frame = encoded([&](auto out) { return wp::encode_command(info.number, out); });
        break;
      case wp::ArgKind::kInt:
      case wp::ArgKind::kUint:
      case wp::ArgKind::kVel2:
        frame = encoded([&](auto out) { return wp::encode_int_command(info.number, -1234, out); });
        break;
      case wp::ArgKind::kString:
        frame = encoded([&](auto out) { return wp::encode_string_command(info.number, std::string("abc"), out); });
        break;
      case wp::ArgKind::kSimPose:
        frame = encoded([&](auto out) { return wp::encode_sim_set_pose({1, -2, 3}, out); });
        break;
    }
    ASSERT_FALSE(frame.empty()) << info.name;
    const auto m = wp::decode_command(view(frame));
    EXPECT_EQ(m.info, &info);
    EXPECT_EQ(m.status, DecodeStatus::kOk) << info.name;
    if (info.arg == wp::ArgKind::kInt) {
      EXPECT_EQ(m.int_value(), -1234);
    }
    if (info.arg == wp::ArgKind::kString) {
      EXPECT_EQ(m.args[0].text.size(), 3U);
    }
  }
}

TEST(Commands, open_close_config_stop_estop_seto_accept_missing_or_present_argument) {
  for (std::uint8_t n : {wp::command::kOpen, wp::command::kClose, wp::command::kConfig, wp::command::kStop,
                         wp::command::kEStop, wp::command::kSetO}) {
    const Bytes bare = encoded([&](auto out) { return wp::encode_command(n, out); });
    const Bytes with_int = encoded([&](auto out) { return wp::encode_int_command(n, 1, out); });
    const Bytes p2os_type_only = encoded([&](auto out) { return wp::encode_frame(n, Bytes{0x3B}, out); });
    for (const Bytes* f : {&bare, &with_int, &p2os_type_only}) {
      EXPECT_EQ(wp::decode_command(view(*f)).status, DecodeStatus::kOk) << int(n);
    }
    EXPECT_EQ(wp::decode_command(view(with_int)).int_value(), 1);
    EXPECT_EQ(wp::decode_command(view(p2os_type_only)).int_value(), 0);
  }
}

TEST(Commands, int_command_without_argument_is_flagged_but_reads_zero) {
  const Bytes bare_vel = encoded([&](auto out) { return wp::encode_command(wp::command::kVel, out); });
  const auto m = wp::decode_command(view(bare_vel));
  EXPECT_EQ(m.status, DecodeStatus::kMissingArgument);
  EXPECT_EQ(m.int_value(), 0);
  const Bytes str_vel = encoded([&](auto out) { return wp::encode_string_command(wp::command::kVel, std::string("x"), out); });
  EXPECT_EQ(wp::decode_command(view(str_vel)).status, DecodeStatus::kBadArgument);
  const Bytes junk = encoded([&](auto out) { return wp::encode_frame(wp::command::kVel, Bytes{0x99, 1, 2}, out); });
  EXPECT_EQ(wp::decode_command(view(junk)).status, DecodeStatus::kBadArgument);
}

TEST(Commands, int_commands_round_trip_every_int16) {
  Bytes out(wp::kMaxFrameBytes);
  for (std::int32_t v = -32768; v <= 32767; ++v) {
    const std::size_t n = wp::encode_int_command(wp::command::kVel, v, out);
    ASSERT_EQ(n, 9U);
    const auto m = wp::decode_command(wp::FrameView(std::span<const std::uint8_t>(out.data(), n)));
    ASSERT_EQ(m.int_value(), v);
  }
  EXPECT_EQ(wp::encode_int_command(wp::command::kVel, 70000, out), 0U);
}

TEST(Commands, vel2_decodes_both_encodings_of_the_arcos_example) {
  for (const char* name : {"VEL2 ARIA", "VEL2 Player"}) {
    const auto m = wp::decode_command(view(golden(name)));
    EXPECT_EQ(m.status, DecodeStatus::kOk);
    EXPECT_EQ(m.vel2.left, -5) << name;
    EXPECT_EQ(m.vel2.right, 10) << name;
  }
  EXPECT_EQ(encoded([](auto out) { return wp::encode_vel2({-5, 10}, wp::Vel2Encoding::kAria, out); }),
            golden("VEL2 ARIA"));
  EXPECT_EQ(encoded([](auto out) { return wp::encode_vel2({-5, 10}, wp::Vel2Encoding::kPlayer, out); }),
            golden("VEL2 Player"));
}

TEST(Commands, vel2_round_trips_every_wheel_pair_in_both_encodings) {
  Bytes out(wp::kMaxFrameBytes);
  for (int left = -128; left <= 127; ++left) {
    for (int right = -128; right <= 127; ++right) {
      const wp::Vel2 v{static_cast<std::int8_t>(left), static_cast<std::int8_t>(right)};
      for (auto enc : {wp::Vel2Encoding::kAria, wp::Vel2Encoding::kPlayer}) {
        const std::size_t n = wp::encode_vel2(v, enc, out);
        ASSERT_EQ(n, 9U);
        const auto m = wp::decode_command(wp::FrameView(std::span<const std::uint8_t>(out.data(), n)));
        ASSERT_EQ(m.vel2.left, left);
        ASSERT_EQ(m.vel2.right, right);
      }
    }
  }
}

TEST(Commands, sim_set_pose_round_trips_and_ignores_the_type_byte) {
  const wp::SimPose pose{-2000000000, 123456, -179};
  const Bytes f = encoded([&](auto out) { return wp::encode_sim_set_pose(pose, out); });
  EXPECT_EQ(f.size(), 4U + 1 + 12 + 2);
  EXPECT_EQ(f[4], 0x00);
  auto m = wp::decode_command(view(f));
  EXPECT_EQ(m.status, DecodeStatus::kOk);
  EXPECT_EQ(m.pose.x_mm, pose.x_mm);
  EXPECT_EQ(m.pose.y_mm, pose.y_mm);
  EXPECT_EQ(m.pose.th_deg, pose.th_deg);
  Bytes other_type = f;
  other_type[4] = 0x3B;
  other_type = encoded([&](auto out) {
    return wp::encode_frame(other_type[3], Bytes(other_type.begin() + 4, other_type.end() - 2), out);
  });
  EXPECT_EQ(wp::decode_command(view(other_type)).pose.y_mm, 123456);
  const Bytes short_pose = encoded([](auto out) { return wp::encode_frame(224, Bytes{0, 1, 2, 3, 4}, out); });
  EXPECT_NE(wp::decode_command(view(short_pose)).status, DecodeStatus::kOk);
}

TEST(Commands, ir_board_commands_are_in_the_table) {
  EXPECT_STREQ(wp::find_command(std::uint8_t{100})->name, "IRTHRESH");
  EXPECT_STREQ(wp::find_command(std::uint8_t{101})->name, "IRDEBOUNCE");
  EXPECT_STREQ(wp::find_command(std::uint8_t{102})->name, "IRPERIOD");
  const Bytes f = encoded([](auto out) { return wp::encode_int_command(wp::command::kIrPeriod, 250, out); });
  EXPECT_EQ(wp::decode_command(view(f)).int_value(), 250);
}

TEST(Sip, worked_example_decodes_every_field) {
  wp::StandardSip sip;
  ASSERT_EQ(wp::decode_sip(view(golden("SIP worked example")), sip), DecodeStatus::kOk);
  EXPECT_FALSE(sip.moving);
  EXPECT_EQ(sip.x_pos, 1000);
  EXPECT_EQ(sip.y_pos, (-500) & 0x7FFF);
  EXPECT_EQ(sip.th_pos, 1024);
  EXPECT_EQ(sip.left_vel, 100);
  EXPECT_EQ(sip.right_vel, 120);
  EXPECT_EQ(sip.battery, 130);
  EXPECT_EQ(sip.stall_bumpers, 0);
  EXPECT_EQ(sip.control, 0);
  EXPECT_EQ(sip.flags, 0x1F);
  EXPECT_EQ(sip.compass, 0);
  ASSERT_EQ(sip.sonar_count, 1U);
  EXPECT_EQ(sip.sonar[0], (wp::SonarReading{3, 1500}));
  EXPECT_EQ(sip.dig_in, 0xFF);
  EXPECT_EQ(sip.dig_out, 0);
  EXPECT_EQ(sip.optional_fields, 4U);  // ends after FAULTFLAGS
  EXPECT_EQ(sip.battery_x10, 130);
  EXPECT_EQ(sip.charge_state, 0);
  EXPECT_EQ(sip.rot_vel, 32);
  EXPECT_EQ(sip.fault_flags, 0);
  EXPECT_EQ(encoded([&](auto out) { return wp::encode_sip(sip, out); }), golden("SIP worked example"));
}

TEST(Sip, may_end_after_any_field_from_digout_on) {
  std::mt19937_64 rng(7);
  for (std::size_t optional = 0; optional <= std::size(wp::kSipOptionalFields); ++optional) {
    for (std::size_t sonar = 0; sonar <= 16; sonar += 4) {
      wp::StandardSip sip;
      randomize<wp::StandardSip>(wp::kSipHeadFields, sip, rng);
      randomize<wp::StandardSip>(wp::kSipRequiredTailFields, sip, rng);
      randomize<wp::StandardSip>(wp::kSipOptionalFields, sip, rng);
      sip.moving = sonar % 8 == 0;
      sip.sonar_count = sonar;
      for (std::size_t i = 0; i < sonar; ++i)
        sip.sonar[i] = {static_cast<std::uint8_t>(i), static_cast<std::uint16_t>(rng())};
      sip.optional_fields = optional;
      const Bytes f = encoded([&](auto out) { return wp::encode_sip(sip, out); });
      ASSERT_FALSE(f.empty());
      wp::StandardSip back;
      ASSERT_EQ(wp::decode_sip(view(f), back), DecodeStatus::kOk);
      EXPECT_EQ(back.moving, sip.moving);
      EXPECT_EQ(back.optional_fields, optional);
      expect_same_fields<wp::StandardSip>(wp::kSipHeadFields, back, sip);
      expect_same_fields<wp::StandardSip>(wp::kSipRequiredTailFields, back, sip);
      for (std::size_t i = 0; i < optional; ++i) {
        EXPECT_EQ(back.*wp::kSipOptionalFields[i].number, sip.*wp::kSipOptionalFields[i].number);
      }
      for (std::size_t i = 0; i < sonar; ++i) EXPECT_EQ(back.sonar[i], sip.sonar[i]);
    }
  }
}

TEST(Sip, missing_digout_or_partial_field_is_reported) {
  const Bytes full = golden("SIP worked example");
  // Cut the payload right before DIGOUT: required field missing.
  const Bytes payload(full.begin() + 4, full.end() - 2);
  const std::size_t digout_at = 19 + 3 + 4;  // head 18 + count 1 + one pair 3 + 4 tail bytes
  const Bytes cut = encoded([&](auto out) {
    return wp::encode_frame(0x32, Bytes(payload.begin(), payload.begin() + digout_at), out);
  });
  wp::StandardSip sip;
  EXPECT_EQ(wp::decode_sip(view(cut), sip), DecodeStatus::kMissingFields);
  const Bytes partial = encoded([&](auto out) {
    return wp::encode_frame(0x32, Bytes(payload.begin(), payload.end() - 1), out);  // half of FAULTFLAGS
  });
  EXPECT_EQ(wp::decode_sip(view(partial), sip), DecodeStatus::kPartialField);
  EXPECT_EQ(sip.optional_fields, 3U);
  EXPECT_EQ(wp::decode_sip(view(golden("VEL -100")), sip), DecodeStatus::kWrongId);
}

TEST(Sip, out_of_range_values_are_refused_by_the_encoder) {
  wp::StandardSip sip;
  sip.x_pos = 70000;
  EXPECT_TRUE(encoded([&](auto out) { return wp::encode_sip(sip, out); }).empty());
  sip.x_pos = 0;
  sip.th_pos = -40000;
  EXPECT_TRUE(encoded([&](auto out) { return wp::encode_sip(sip, out); }).empty());
}

wp::ConfigPacket real_p3dx_sh_config() {
  // The real P3DX-SH sample of docs/arcos.md §4.2 (first 13 fields) plus the other real values seen.
  wp::ConfigPacket c;
  c.robot_type.assign("Pioneer");
  c.subtype.assign("p3dx-sh");
  c.serial_number.assign("GJC_3156");
  c.rot_vel_top = 360;
  c.trans_vel_top = 1000;
  c.rot_acc_top = 300;
  c.trans_acc_top = 2000;
  c.pwm_max = 500;
  c.name.assign("FAPESP_3156");
  c.sip_cycle = 100;
  c.rev_count = 16570;
  c.ticks_mm = 128;
  c.watchdog = 2000;
  c.drift_factor = -3;
  c.firmware_version.assign("S.0");
  c.high_temp_shutdown = -40;
  c.config_flags = 0xDEADBEEF;
  c.gyro_fw_version = -7;
  c.bootloader_version.assign("boot 1.2");
  return c;
}

TEST(Config, round_trips_all_67_fields) {
  const wp::ConfigPacket c = real_p3dx_sh_config();
  const Bytes f = encoded([&](auto out) { return wp::encode_config(c, out); });
  ASSERT_FALSE(f.empty());
  EXPECT_EQ(f[3], 0x20);
  wp::ConfigPacket back;
  ASSERT_EQ(wp::decode_config(view(f), back), DecodeStatus::kOk);
  EXPECT_EQ(back.fields_present, 67U);
  expect_same_fields<wp::ConfigPacket>(wp::kConfigFields, back, c);
  EXPECT_EQ(str(back.subtype), "p3dx-sh");
}

TEST(Config, random_values_round_trip_at_every_length) {
  std::mt19937_64 rng(99);
  for (std::size_t present = 0; present <= wp::kConfigFieldCount; ++present) {
    wp::ConfigPacket c = real_p3dx_sh_config();
    randomize<wp::ConfigPacket>(wp::kConfigFields, c, rng);
    c.fields_present = present;
    const Bytes f = encoded([&](auto out) { return wp::encode_config(c, out); });
    ASSERT_FALSE(f.empty()) << present;
    wp::ConfigPacket back;
    ASSERT_EQ(wp::decode_config(view(f), back), DecodeStatus::kOk);
    ASSERT_EQ(back.fields_present, present);
    for (std::size_t i = 0; i < wp::kConfigFieldCount; ++i) {
      const auto& field = wp::kConfigFields[i];
      if (field.number == nullptr) {
        EXPECT_EQ(str(back.*field.text), i < present ? str(c.*field.text) : "") << field.name;
      } else {
        EXPECT_EQ(back.*field.number, i < present ? c.*field.number : 0) << field.name;  // missing fields read 0
      }
    }
  }
}

TEST(Config, amr_style_config_stops_after_the_charge_threshold) {
  wp::ConfigPacket c = real_p3dx_sh_config();
  c.serial_number.assign("");
  c.name.assign("AMRISim");
  c.fields_present = 57;
  const Bytes f = encoded([&](auto out) { return wp::encode_config(c, out); });
  EXPECT_LT(f[2], 128);  // keeps old AriaCoda builds' signed-count bug away
  wp::ConfigPacket back;
  EXPECT_EQ(wp::decode_config(view(f), back), DecodeStatus::kOk);
  EXPECT_EQ(back.powerbot_charge_threshold, c.powerbot_charge_threshold);
  EXPECT_EQ(back.config_flags, 0);
}

TEST(Sync2Reply, emu_example_decodes_and_reencodes) {
  wp::Sync2Reply r;
  ASSERT_EQ(wp::decode_sync2_reply(view(golden("SYNC2 reply emu")), r), DecodeStatus::kOk);
  EXPECT_EQ(str(r.name), "emu");
  EXPECT_EQ(str(r.robot_class), "Pioneer");
  EXPECT_EQ(str(r.subclass), "p3dx-sh");
  EXPECT_EQ(encoded([&](auto out) { return wp::encode_sync2_reply(r, out); }), golden("SYNC2 reply emu"));
  wp::Sync2Reply ir;
  ir.name.assign("irboard");
  ir.robot_class.assign("IRBoard");
  ir.subclass.assign("4ir");
  const Bytes f = encoded([&](auto out) { return wp::encode_sync2_reply(ir, out); });
  ASSERT_EQ(wp::decode_sync2_reply(view(f), r), DecodeStatus::kOk);
  EXPECT_EQ(str(r.robot_class), "IRBoard");
}

TEST(Encoder, arcos_example_decodes) {
  wp::EncoderPacket e;
  ASSERT_EQ(wp::decode_encoder(view(golden("ENCODER")), e), DecodeStatus::kOk);
  EXPECT_EQ(e.left, 123456);
  EXPECT_EQ(e.right, -42);
  EXPECT_EQ(encoded([&](auto out) { return wp::encode_encoder(e, out); }), golden("ENCODER"));
}

TEST(Encoder, extreme_counts_round_trip) {
  for (std::int64_t v : {-2147483648LL, -1LL, 0LL, 1LL, 2147483647LL}) {
    const wp::EncoderPacket e{v, -v - 1};
    wp::EncoderPacket back;
    ASSERT_EQ(wp::decode_encoder(view(encoded([&](auto out) { return wp::encode_encoder(e, out); })), back),
              DecodeStatus::kOk);
    EXPECT_EQ(back.left, e.left);
    EXPECT_EQ(back.right, e.right);
  }
}

TEST(SerAux, arcos_example_carries_ok_cr) {
  wp::SerAuxPacket s;
  ASSERT_EQ(wp::decode_seraux(view(golden("SERAUX")), s), DecodeStatus::kOk);
  EXPECT_EQ(s.port, 1);
  EXPECT_EQ(Bytes(s.bytes().begin(), s.bytes().end()), (Bytes{'O', 'K', '\r'}));
  EXPECT_EQ(encoded([&](auto out) { return wp::encode_seraux(s, out); }), golden("SERAUX"));
  for (std::uint8_t port : {std::uint8_t{1}, std::uint8_t{2}, std::uint8_t{3}}) {
    s.port = port;
    wp::SerAuxPacket back;
    const Bytes f = encoded([&](auto out) { return wp::encode_seraux(s, out); });
    ASSERT_EQ(wp::decode_seraux(view(f), back), DecodeStatus::kOk);
    EXPECT_EQ(back.port, port);
  }
  EXPECT_EQ(wp::seraux_id(2), 0xB8);
  EXPECT_EQ(wp::seraux_id(3), 0xC8);
}

TEST(Io, round_trips_with_and_without_battery) {
  wp::IoPacket io;
  io.dig_in_count = 2;
  io.dig_in[0] = 0xAA;
  io.dig_in[1] = 0x55;
  io.dig_out_count = 1;
  io.dig_out[0] = 0x0F;
  io.analog_count = 3;
  io.analog = {0, 512, 1023};
  for (bool battery : {false, true}) {
    io.has_battery_ad = battery;
    io.battery_ad = 777;
    wp::IoPacket back;
    const Bytes f = encoded([&](auto out) { return wp::encode_io(io, out); });
    ASSERT_EQ(wp::decode_io(view(f), back), DecodeStatus::kOk);
    EXPECT_EQ(back.dig_in_count, 2U);
    EXPECT_EQ(back.dig_in[1], 0x55);
    EXPECT_EQ(back.dig_out[0], 0x0F);
    EXPECT_EQ(back.analog_count, 3U);
    EXPECT_EQ(back.analog[2], 1023);
    EXPECT_EQ(back.has_battery_ad, battery);
    if (battery) {
      EXPECT_EQ(back.battery_ad, 777);
    }
  }
  const Bytes lying = encoded([](auto out) { return wp::encode_frame(0xF0, Bytes{5, 1, 2}, out); });
  wp::IoPacket back;
  EXPECT_EQ(wp::decode_io(view(lying), back), DecodeStatus::kMissingFields);
}

TEST(SimStat, round_trips_with_and_without_gps_fields) {
  std::mt19937_64 rng(5);
  for (std::size_t present = wp::kSimStatRequiredFields; present <= std::size(wp::kSimStatFields); ++present) {
    wp::SimStat s;
    randomize<wp::SimStat>(wp::kSimStatFields, s, rng);
    s.fields_present = present;
    wp::SimStat back;
    const Bytes f = encoded([&](auto out) { return wp::encode_simstat(s, out); });
    ASSERT_EQ(wp::decode_simstat(view(f), back), DecodeStatus::kOk);
    EXPECT_EQ(back.fields_present, present);
    EXPECT_EQ(back.true_th, s.true_th);
    if (present == std::size(wp::kSimStatFields)) {
      EXPECT_EQ(back.odom_error_th, s.odom_error_th);
    }
  }
  wp::SimStat too_short;
  too_short.fields_present = 3;
  EXPECT_TRUE(encoded([&](auto out) { return wp::encode_simstat(too_short, out); }).empty());
}

TEST(Gyro, round_trips) {
  wp::GyroPacket g;
  g.count = 3;
  g.readings[0] = {512, 20};
  g.readings[2] = {1023, 255};
  wp::GyroPacket back;
  ASSERT_EQ(wp::decode_gyro(view(encoded([&](auto out) { return wp::encode_gyro(g, out); })), back),
            DecodeStatus::kOk);
  EXPECT_EQ(back.count, 3U);
  EXPECT_EQ(back.readings[2].rate, 1023);
  EXPECT_EQ(back.readings[0].temperature, 20);
}

TEST(IrBoard, status_platform_and_config_round_trip) {
  std::mt19937_64 rng(11);
  wp::IrStatus st;
  randomize<wp::IrStatus>(wp::kIrStatusFields, st, rng);
  wp::IrStatus st_back;
  const Bytes fs = encoded([&](auto out) { return wp::encode_ir_status(st, out); });
  EXPECT_EQ(fs[3], 0x70);
  EXPECT_EQ(fs[2], 3 + 3 + 8 + 4);
  ASSERT_EQ(wp::decode_ir_status(view(fs), st_back), DecodeStatus::kOk);
  expect_same_fields<wp::IrStatus>(wp::kIrStatusFields, st_back, st);

  wp::IrPlatform pl{17, 123456789};
  wp::IrPlatform pl_back;
  const Bytes fp = encoded([&](auto out) { return wp::encode_ir_platform(pl, out); });
  EXPECT_EQ(fp[3], 0x71);
  ASSERT_EQ(wp::decode_ir_platform(view(fp), pl_back), DecodeStatus::kOk);
  EXPECT_EQ(pl_back.time_ms, 123456789);

  wp::IrConfig cfg;
  cfg.threshold = 600;
  cfg.debounce_ms = 50;
  cfg.period_ms = 100;
  cfg.firmware_version.assign("ir 0.1");
  wp::IrConfig cfg_back;
  const Bytes fc = encoded([&](auto out) { return wp::encode_ir_config(cfg, out); });
  EXPECT_EQ(fc[3], 0x72);
  ASSERT_EQ(wp::decode_ir_config(view(fc), cfg_back), DecodeStatus::kOk);
  EXPECT_EQ(cfg_back.sensor_count, 4);
  EXPECT_EQ(str(cfg_back.firmware_version), "ir 0.1");
  EXPECT_EQ(wp::decode_ir_config(view(fp), cfg_back), DecodeStatus::kWrongId);
}

TEST(IrBoard, short_status_is_missing_fields) {
  const Bytes f = encoded([](auto out) { return wp::encode_frame(0x70, Bytes{1, 0x0F, 1, 0, 0}, out); });
  wp::IrStatus st;
  EXPECT_EQ(wp::decode_ir_status(view(f), st), DecodeStatus::kMissingFields);  // ends after raw0
  const Bytes g = encoded([](auto out) { return wp::encode_frame(0x70, Bytes{1, 0x0F, 1, 0, 0, 0}, out); });
  EXPECT_EQ(wp::decode_ir_status(view(g), st), DecodeStatus::kPartialField);  // ends inside raw1
}

TEST(PacketTypes, names_of_server_packets) {
  EXPECT_STREQ(wp::find_packet_type(0x32)->name, "SIP");
  EXPECT_STREQ(wp::find_packet_type(0x20)->name, "CONFIG");
  EXPECT_STREQ(wp::find_packet_type(0x72)->name, "IRCONFIG");
  EXPECT_EQ(wp::find_packet_type(0x44), nullptr);
}

}  // namespace

namespace {

// The SIP tables against the offsets docs/arcos.md §4.1 gives (from the 0xFA byte; the payload starts at 4).
TEST(Layouts, sip_field_offsets_match_arcos) {
  const std::span<const wp::Field<wp::StandardSip>> head(wp::kSipHeadFields);
  const std::vector<std::pair<const char*, std::size_t>> head_offsets = {
      {"x_pos", 4},          {"y_pos", 6},    {"th_pos", 8}, {"left_vel", 10}, {"right_vel", 12},
      {"battery", 14},       {"stall_bumpers", 15}, {"control", 17}, {"flags", 19}, {"compass", 21}};
  ASSERT_EQ(head.size(), head_offsets.size());
  for (std::size_t i = 0; i < head.size(); ++i) {
    EXPECT_STREQ(head[i].name, head_offsets[i].first);
    EXPECT_EQ(4 + wp::field_offset(head, i), head_offsets[i].second) << head[i].name;
  }
  EXPECT_EQ(4 + wp::field_offset(head, head.size()), 22U);  // SONAR COUNT
  // After the sonar pairs: "+N" offsets of the required tail followed by the optional fields.
  const std::vector<std::size_t> tail_offsets = {0, 1, 2, 3, 4, 5, 7, 8, 10, 12, 14, 15, 16, 20};
  std::vector<wp::Field<wp::StandardSip>> tail(std::begin(wp::kSipRequiredTailFields),
                                               std::end(wp::kSipRequiredTailFields));
  tail.insert(tail.end(), std::begin(wp::kSipOptionalFields), std::end(wp::kSipOptionalFields));
  ASSERT_EQ(tail.size(), tail_offsets.size());
  for (std::size_t i = 0; i < tail.size(); ++i) {
    EXPECT_EQ(wp::field_offset(std::span<const wp::Field<wp::StandardSip>>(tail), i), tail_offsets[i]) << tail[i].name;
  }
}

TEST(Layouts, offsets_after_a_string_are_variable) {
  const std::span<const wp::Field<wp::ConfigPacket>> config(wp::kConfigFields);
  EXPECT_EQ(wp::field_offset(config, 0), 0U);
  EXPECT_EQ(wp::field_offset(config, 1), wp::kVariableOffset);
  const std::span<const wp::Field<wp::IrStatus>> ir(wp::kIrStatusFields);
  EXPECT_EQ(wp::field_offset(ir, 7), 11U);  // u32 time after 3 x u8 and 4 x u16
}

}  // namespace
