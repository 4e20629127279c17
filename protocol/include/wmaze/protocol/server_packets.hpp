// Other server packets: SYNC2 identity reply, ENCODER 0x90, IOpac 0xF0, SERAUX 0xB0/0xB8/0xC8, SIMSTAT 0x62, GYRO 0x98.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "wmaze/protocol/fields.hpp"
#include "wmaze/protocol/frame.hpp"

namespace wmaze::protocol {

// Reply to SYNC2: ID 0x02, three NUL-terminated strings (each <= 19 chars for p2os clients).
struct Sync2Reply {
  WireString name, robot_class, subclass;
};
inline constexpr Field<Sync2Reply> kSync2ReplyFields[] = {
    text_field("name", &Sync2Reply::name),
    text_field("class", &Sync2Reply::robot_class),
    text_field("subclass", &Sync2Reply::subclass),
};
inline constexpr std::size_t kMaxIdentityChars = 19;
DecodeStatus decode_sync2_reply(FrameView frame, Sync2Reply& out) noexcept;
std::size_t encode_sync2_reply(const Sync2Reply& reply, std::span<std::uint8_t> out) noexcept;

// ENCODERpac: accumulated encoder counts.
struct EncoderPacket {
  std::int64_t left = 0, right = 0;
};
inline constexpr Field<EncoderPacket> kEncoderFields[] = {
    number_field("left", WireType::kS32, "ticks", &EncoderPacket::left),
    number_field("right", WireType::kS32, "ticks", &EncoderPacket::right),
};
DecodeStatus decode_encoder(FrameView frame, EncoderPacket& out) noexcept;
std::size_t encode_encoder(const EncoderPacket& packet, std::span<std::uint8_t> out) noexcept;

// IOpac: counted digital inputs, digital outputs, 10-bit analog inputs, then ARCOS' battery A/D.
inline constexpr std::size_t kMaxIoChannels = 64;
struct IoPacket {
  std::array<std::uint8_t, kMaxIoChannels> dig_in{};
  std::size_t dig_in_count = 0;
  std::array<std::uint8_t, kMaxIoChannels> dig_out{};
  std::size_t dig_out_count = 0;
  std::array<std::uint16_t, kMaxIoChannels> analog{};  // 0-1023 = 0-5 V
  std::size_t analog_count = 0;
  bool has_battery_ad = false;
  std::uint16_t battery_ad = 0;
};
DecodeStatus decode_io(FrameView frame, IoPacket& out) noexcept;
std::size_t encode_io(const IoPacket& packet, std::span<std::uint8_t> out) noexcept;

// SERAUXpac: raw bytes from an auxiliary serial port (1: 0xB0, 2: 0xB8, 3: 0xC8).
struct SerAuxPacket {
  std::uint8_t port = 1;
  std::array<std::uint8_t, kMaxPayloadBytes> data{};
  std::size_t length = 0;
  std::span<const std::uint8_t> bytes() const noexcept { return {data.data(), length}; }
};
// 0 for an ID that is no SERAUX packet.
std::uint8_t seraux_port(std::uint8_t id) noexcept;
std::uint8_t seraux_id(std::uint8_t port) noexcept;
DecodeStatus decode_seraux(FrameView frame, SerAuxPacket& out) noexcept;
std::size_t encode_seraux(const SerAuxPacket& packet, std::span<std::uint8_t> out) noexcept;

// SIMSTAT: what AMRISim/MobileSim write (docs/arcos.md §4.3). Fields after true_th are optional.
struct SimStat {
  std::int64_t reserved0 = 0, reserved1 = 0, flags = 0, sim_interval = 0, real_interval = 0, last_interval = 0,
               true_x = 0, true_y = 0, true_z = 0, true_th = 0, latitude = 0, longitude = 0, altitude = 0,
               gps_dop = 0, odom_error_x = 0, odom_error_y = 0, odom_error_th = 0;
  std::size_t fields_present = 17;
};
inline constexpr Field<SimStat> kSimStatFields[] = {
    number_field("reserved0", WireType::kU8, "", &SimStat::reserved0),
    number_field("reserved1", WireType::kU8, "", &SimStat::reserved1),
    number_field("flags", WireType::kU32, "bits", &SimStat::flags),
    number_field("sim_interval", WireType::kU16, "ms", &SimStat::sim_interval),
    number_field("real_interval", WireType::kU16, "ms", &SimStat::real_interval),
    number_field("last_interval", WireType::kU16, "ms", &SimStat::last_interval),
    number_field("true_x", WireType::kS32, "mm", &SimStat::true_x),
    number_field("true_y", WireType::kS32, "mm", &SimStat::true_y),
    number_field("true_z", WireType::kS32, "mm", &SimStat::true_z),
    number_field("true_th", WireType::kS32, "deg", &SimStat::true_th),
    number_field("latitude", WireType::kS32, "1e-7 deg", &SimStat::latitude),
    number_field("longitude", WireType::kS32, "1e-7 deg", &SimStat::longitude),
    number_field("altitude", WireType::kS32, "cm", &SimStat::altitude),
    number_field("gps_dop", WireType::kS32, "0.01", &SimStat::gps_dop),
    number_field("odom_error_x", WireType::kS32, "1e-7", &SimStat::odom_error_x),
    number_field("odom_error_y", WireType::kS32, "1e-7", &SimStat::odom_error_y),
    number_field("odom_error_th", WireType::kS32, "1e-7", &SimStat::odom_error_th),
};
inline constexpr std::size_t kSimStatRequiredFields = 10;  // through true_th
DecodeStatus decode_simstat(FrameView frame, SimStat& out) noexcept;
std::size_t encode_simstat(const SimStat& stat, std::span<std::uint8_t> out) noexcept;

// GYROpac: count x {u16 rate (512 = still), u8 temperature}.
struct GyroReading {
  std::uint16_t rate = 0;
  std::uint8_t temperature = 0;
};
inline constexpr std::size_t kMaxGyroReadings = 64;
struct GyroPacket {
  std::array<GyroReading, kMaxGyroReadings> readings{};
  std::size_t count = 0;
};
DecodeStatus decode_gyro(FrameView frame, GyroPacket& out) noexcept;
std::size_t encode_gyro(const GyroPacket& packet, std::span<std::uint8_t> out) noexcept;

}  // namespace wmaze::protocol
