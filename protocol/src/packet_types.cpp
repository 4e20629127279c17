// Names of the server packet types (docs/arcos.md §4, docs/protocol.md §5).
#include "wmaze/protocol/packet_types.hpp"

namespace wmaze::protocol {

namespace {
namespace p = packet;
constexpr PacketTypeInfo kPacketTypes[] = {
    {p::kSync0, "SYNC0", "echo of SYNC0 in the wait state"},
    {p::kSync1, "SYNC1", "echo of SYNC1 in the wait state"},
    {p::kSync2Reply, "SYNC2", "identity reply: name, class, subclass"},
    {p::kConfig, "CONFIG", "robot configuration (reply to CONFIG)"},
    {p::kSipStopped, "SIP", "standard server information packet, motors stopped"},
    {p::kSipMoving, "SIP", "standard server information packet, robot moving"},
    {p::kSimLaser, "SIM_LASER", "simulated laser"},
    {p::kSimLaserExt, "SIM_LASER_EXT", "simulated extended laser"},
    {p::kSimStat, "SIMSTAT", "simulator status"},
    {p::kSimInfo, "SIMINFO", "simulator information"},
    {p::kSimDeviceData, "SIM_DEVICE_DATA", "simulated device data"},
    {p::kSimMapChanged, "SIM_MAP_CHANGED", "simulator map changed"},
    {p::kIrStatus, "IRSTATUS", "IR board status"},
    {p::kIrPlatform, "IRPLATFORM", "IR board: platform detected"},
    {p::kIrConfig, "IRCONFIG", "IR board configuration"},
    {p::kEncoder, "ENCODER", "accumulated encoder counts"},
    {p::kGyro, "GYRO", "gyro readings"},
    {p::kSerAux, "SERAUX", "bytes from AUX1"},
    {p::kSerAux2, "SERAUX2", "bytes from AUX2"},
    {p::kCompass, "COMPASS", "TCM2 compass"},
    {p::kSerAux3, "SERAUX3", "bytes from AUX3"},
    {p::kGripper, "GRIPPER", "gripper state"},
    {p::kIo, "IO", "digital and analog inputs and outputs"},
    {p::kJoystick, "JOYSTICK", "joystick"},
    {p::kBatteryInfo, "BATTERYINFO", "battery information"},
    {p::kReset, "RESET", "microcontroller reset notification"},
    {p::kResetAlt, "RESET", "microcontroller reset notification"},
};
}  // namespace

std::span<const PacketTypeInfo> packet_type_table() noexcept { return kPacketTypes; }

const PacketTypeInfo* find_packet_type(std::uint8_t id) noexcept {
  for (const PacketTypeInfo& info : kPacketTypes) {
    if (info.id == id) return &info;
  }
  return nullptr;
}

}  // namespace wmaze::protocol
