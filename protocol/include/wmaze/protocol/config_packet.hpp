// CONFIGpac (0x20, reply to CONFIG): all 67 fields of docs/arcos.md §4.2 as one table, in wire order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "wmaze/protocol/fields.hpp"
#include "wmaze/protocol/frame.hpp"

namespace wmaze::protocol {

// Values as on the wire. Missing trailing fields read as 0 / "" (ARIA's ArRobotConfigPacketReader).
struct ConfigPacket {
  WireString robot_type, subtype, serial_number, name, firmware_version, bootloader_version;
  std::int64_t four_mots = 0, rot_vel_top = 0, trans_vel_top = 0, rot_acc_top = 0, trans_acc_top = 0, pwm_max = 0,
      sip_cycle = 0, host_baud = 0, aux1_baud = 0, has_gripper = 0, front_sonar = 0, rear_sonar = 0,
      low_battery = 0, rev_count = 0, watchdog = 0, normal_mpacs = 0, stall_val = 0, stall_count = 0,
      joy_vel = 0, joy_rvel = 0, rot_vel_max = 0, trans_vel_max = 0, rot_accel = 0, rot_decel = 0,
      rot_kp = 0, rot_kv = 0, rot_ki = 0, trans_accel = 0, trans_decel = 0, trans_kp = 0,
      trans_kv = 0, trans_ki = 0, front_bumps = 0, rear_bumps = 0, charger = 0, sonar_cycle = 0,
      autobaud = 0, gyro_type = 0, drift_factor = 0, aux2_baud = 0, aux3_baud = 0, ticks_mm = 0,
      shutdown_voltage = 0, gyro_cw = 0, gyro_ccw = 0, kinematics_delay = 0, lat_vel_top = 0, lat_acc_top = 0,
      lat_vel_max = 0, lat_accel = 0, lat_decel = 0, powerbot_charge_threshold = 0, pdb_port = 0, gyro_rate_limit = 0,
      high_temp_shutdown = 0, power_bits = 0, battery_type = 0, state_of_charge_low = 0, state_of_charge_shutdown = 0, config_flags = 0,
      gyro_fw_version = 0;
  std::size_t fields_present = 67;  // how many leading fields are on the wire (AMR stops after 57)
};

inline constexpr Field<ConfigPacket> kConfigFields[] = {
    text_field("robot_type", &ConfigPacket::robot_type),
    text_field("subtype", &ConfigPacket::subtype),
    text_field("serial_number", &ConfigPacket::serial_number),
    number_field("four_mots", WireType::kU8, "", &ConfigPacket::four_mots),
    number_field("rot_vel_top", WireType::kU16, "deg/s", &ConfigPacket::rot_vel_top),
    number_field("trans_vel_top", WireType::kU16, "mm/s", &ConfigPacket::trans_vel_top),
    number_field("rot_acc_top", WireType::kU16, "deg/s2", &ConfigPacket::rot_acc_top),
    number_field("trans_acc_top", WireType::kU16, "mm/s2", &ConfigPacket::trans_acc_top),
    number_field("pwm_max", WireType::kU16, "pwm", &ConfigPacket::pwm_max),
    text_field("name", &ConfigPacket::name),
    number_field("sip_cycle", WireType::kU8, "ms", &ConfigPacket::sip_cycle),
    number_field("host_baud", WireType::kU8, "code", &ConfigPacket::host_baud),
    number_field("aux1_baud", WireType::kU8, "code", &ConfigPacket::aux1_baud),
    number_field("has_gripper", WireType::kU16, "", &ConfigPacket::has_gripper),
    number_field("front_sonar", WireType::kU16, "", &ConfigPacket::front_sonar),
    number_field("rear_sonar", WireType::kU8, "", &ConfigPacket::rear_sonar),
    number_field("low_battery", WireType::kU16, "0.1 V", &ConfigPacket::low_battery),
    number_field("rev_count", WireType::kU16, "ticks/rev", &ConfigPacket::rev_count),
    number_field("watchdog", WireType::kU16, "ms", &ConfigPacket::watchdog),
    number_field("normal_mpacs", WireType::kU8, "", &ConfigPacket::normal_mpacs),
    number_field("stall_val", WireType::kU16, "pwm", &ConfigPacket::stall_val),
    number_field("stall_count", WireType::kU16, "ms", &ConfigPacket::stall_count),
    number_field("joy_vel", WireType::kU16, "mm/s", &ConfigPacket::joy_vel),
    number_field("joy_rvel", WireType::kU16, "deg/s", &ConfigPacket::joy_rvel),
    number_field("rot_vel_max", WireType::kU16, "deg/s", &ConfigPacket::rot_vel_max),
    number_field("trans_vel_max", WireType::kU16, "mm/s", &ConfigPacket::trans_vel_max),
    number_field("rot_accel", WireType::kU16, "deg/s2", &ConfigPacket::rot_accel),
    number_field("rot_decel", WireType::kU16, "deg/s2", &ConfigPacket::rot_decel),
    number_field("rot_kp", WireType::kU16, "", &ConfigPacket::rot_kp),
    number_field("rot_kv", WireType::kU16, "", &ConfigPacket::rot_kv),
    number_field("rot_ki", WireType::kU16, "", &ConfigPacket::rot_ki),
    number_field("trans_accel", WireType::kU16, "mm/s2", &ConfigPacket::trans_accel),
    number_field("trans_decel", WireType::kU16, "mm/s2", &ConfigPacket::trans_decel),
    number_field("trans_kp", WireType::kU16, "", &ConfigPacket::trans_kp),
    number_field("trans_kv", WireType::kU16, "", &ConfigPacket::trans_kv),
    number_field("trans_ki", WireType::kU16, "", &ConfigPacket::trans_ki),
    number_field("front_bumps", WireType::kU8, "", &ConfigPacket::front_bumps),
    number_field("rear_bumps", WireType::kU8, "", &ConfigPacket::rear_bumps),
    number_field("charger", WireType::kU8, "", &ConfigPacket::charger),
    number_field("sonar_cycle", WireType::kU8, "ms", &ConfigPacket::sonar_cycle),
    number_field("autobaud", WireType::kU8, "", &ConfigPacket::autobaud),
    number_field("gyro_type", WireType::kU8, "", &ConfigPacket::gyro_type),
    number_field("drift_factor", WireType::kS16, "", &ConfigPacket::drift_factor),
    number_field("aux2_baud", WireType::kU8, "code", &ConfigPacket::aux2_baud),
    number_field("aux3_baud", WireType::kU8, "code", &ConfigPacket::aux3_baud),
    number_field("ticks_mm", WireType::kU16, "ticks/mm", &ConfigPacket::ticks_mm),
    number_field("shutdown_voltage", WireType::kU16, "0.1 V", &ConfigPacket::shutdown_voltage),
    text_field("firmware_version", &ConfigPacket::firmware_version),
    number_field("gyro_cw", WireType::kU16, "", &ConfigPacket::gyro_cw),
    number_field("gyro_ccw", WireType::kU16, "", &ConfigPacket::gyro_ccw),
    number_field("kinematics_delay", WireType::kU8, "ms", &ConfigPacket::kinematics_delay),
    number_field("lat_vel_top", WireType::kU16, "mm/s", &ConfigPacket::lat_vel_top),
    number_field("lat_acc_top", WireType::kU16, "mm/s2", &ConfigPacket::lat_acc_top),
    number_field("lat_vel_max", WireType::kU16, "mm/s", &ConfigPacket::lat_vel_max),
    number_field("lat_accel", WireType::kU16, "mm/s2", &ConfigPacket::lat_accel),
    number_field("lat_decel", WireType::kU16, "mm/s2", &ConfigPacket::lat_decel),
    number_field("powerbot_charge_threshold", WireType::kU16, "", &ConfigPacket::powerbot_charge_threshold),
    number_field("pdb_port", WireType::kU8, "", &ConfigPacket::pdb_port),
    number_field("gyro_rate_limit", WireType::kU16, "deg/s", &ConfigPacket::gyro_rate_limit),
    number_field("high_temp_shutdown", WireType::kS8, "degC", &ConfigPacket::high_temp_shutdown),
    number_field("power_bits", WireType::kU16, "bits", &ConfigPacket::power_bits),
    number_field("battery_type", WireType::kU8, "", &ConfigPacket::battery_type),
    number_field("state_of_charge_low", WireType::kU16, "%", &ConfigPacket::state_of_charge_low),
    number_field("state_of_charge_shutdown", WireType::kU16, "%", &ConfigPacket::state_of_charge_shutdown),
    text_field("bootloader_version", &ConfigPacket::bootloader_version),
    number_field("config_flags", WireType::kU32, "bits", &ConfigPacket::config_flags),
    number_field("gyro_fw_version", WireType::kS16, "", &ConfigPacket::gyro_fw_version),
};
inline constexpr std::size_t kConfigFieldCount = sizeof(kConfigFields) / sizeof(kConfigFields[0]);
static_assert(kConfigFieldCount == 67);

// Decodes a 0x20 frame leniently: any number of leading fields, the rest 0.
DecodeStatus decode_config(FrameView frame, ConfigPacket& out) noexcept;
// Encodes the first `fields_present` fields.
std::size_t encode_config(const ConfigPacket& config, std::span<std::uint8_t> out) noexcept;

}  // namespace wmaze::protocol
