// Client -> server commands: every ARCOS command number (plus simulator and IR-board ones) and their decoding.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "wmaze/protocol/args.hpp"
#include "wmaze/protocol/fields.hpp"
#include "wmaze/protocol/frame.hpp"

namespace wmaze::protocol {

// Command numbers (docs/arcos.md §3; docs/protocol.md §5 for 100-102).
namespace command {
inline constexpr std::uint8_t kPulse = 0, kOpen = 1, kClose = 2, kPolling = 3, kEnable = 4, kSetA = 5, kSetV = 6,
                              kSetO = 7, kMove = 8, kRotate = 9, kSetRv = 10, kVel = 11, kHead = 12, kDHead = 13,
                              kSay = 15, kJoyRequest = 17, kConfig = 18, kEncoder = 19, kSetRvDir = 20, kRVel = 21,
                              kDcHead = 22, kSetRa = 23, kImuRequest = 26, kSonar = 28, kStop = 29, kDigOut = 30,
                              kVel2 = 32, kGripper = 33, kAdSel = 35, kGripperVal = 36, kGripRequest = 37,
                              kGyroCalCw = 38, kGyroCalCcw = 39, kIoRequest = 40, kPtuPos = 41, kTty2 = 42,
                              kGetAux = 43, kBumpStall = 44, kTcm2 = 45, kJoyDrive = 47, kSonarCycle = 48,
                              kMovingBlink = 49, kHostBaud = 50, kAux1Baud = 51, kAux2Baud = 52, kAux3Baud = 53,
                              kEStop = 55, kEStall = 56, kGyro = 58, kMessage = 59, kTty4 = 60, kGetAux3 = 61,
                              kBatteryInfo = 62, kCalComp = 65, kTty3 = 66, kGetAux2 = 67, kCharge = 68,
                              kArmInfo = 70, kArmStatus = 71, kArmInit = 72, kArmCheck = 73, kArmPower = 74,
                              kArmHome = 75, kArmPark = 76, kArmPos = 77, kArmSpeed = 78, kArmStop = 79,
                              kArmAutoPark = 80, kArmGripPark = 81, kRotKp = 82, kRotKv = 83, kRotKi = 84,
                              kTransKp = 85, kTransKv = 86, kTransKi = 87, kRevCount = 88, kDriftFactor = 89,
                              kSound = 90, kPlaylist = 91, kSoundTog = 92, kTicksMm = 93, kPowerPc = 95,
                              kPowerLrf = 96, kPower5V = 97, kPower12V = 98, kIrThresh = 100, kIrDebounce = 101,
                              kIrPeriod = 102, kLatVel = 110, kLatAccel = 113, kPowerAuxPc = 125,
                              kPowerTouchscreen = 126, kPowerPtz = 127, kPowerAudio = 128, kPowerLrf2 = 129,
                              kSimSetPose = 224, kSimReset = 225, kSimModelConfig = 226, kSimLrfEnable = 230,
                              kSimLrfSetFovStart = 231, kSimLrfSetFovEnd = 232, kSimLrfSetRes = 233, kSimCtrl = 236,
                              kSimStat = 237, kSimMessage = 238, kSimExit = 239, kBatTest = 250, kReset = 253,
                              kMaintenance = 255;
}  // namespace command

// What a command carries after its ID.
enum class ArgKind : std::uint8_t {
  kNone,      // nothing, but real clients may add an int (ARIA's OPEN 1, CLOSE 1...) or a bare type byte (p2os SETO)
  kInt,       // one typed int, signed
  kUint,      // one typed int, meant unsigned
  kString,    // one 0x2B string
  kVel2,      // one int whose two bytes are the wheel velocities (both encodings)
  kSimPose,   // an ignored argtype byte + s32 x, y, th
  kVariable,  // any sequence of typed arguments
};
const char* arg_kind_name(ArgKind kind) noexcept;

struct CommandInfo {
  std::uint8_t number;
  const char* name;       // as in ARIA's ArCommands (upper case)
  const char* wait_name;  // the name in the server's wait state (SYNC0/1/2), else nullptr
  ArgKind arg;
  const char* unit;       // unit of the int argument, "" if none
  const char* meaning;
};

// The whole table, in number order.
std::span<const CommandInfo> command_table() noexcept;
// nullptr for a number ARCOS does not define.
const CommandInfo* find_command(std::uint8_t number) noexcept;
// Case-insensitive match of `name` or `wait_name`; nullptr if unknown.
const CommandInfo* find_command(std::span<const char> name) noexcept;
const CommandInfo* find_command(const char* name) noexcept;

// VEL2 wheel velocities, in Vel2Divisor units (20 mm/s on a P3-DX).
struct Vel2 {
  std::int8_t left = 0;
  std::int8_t right = 0;
};
enum class Vel2Encoding : std::uint8_t {
  kAria,    // comInt of the signed word: 0x1B + magnitude when the left byte is negative
  kPlayer,  // 0x3B + raw bytes [right, left]
};
// From the int argument as read (either encoding): right = low byte, left = high byte of the 16-bit word.
Vel2 vel2_from_arg(std::int32_t value) noexcept;
// The int argument value to write for the encoding (Player values are 0..65535).
std::int32_t vel2_to_arg(Vel2 v, Vel2Encoding encoding) noexcept;

// SIM_SET_POSE (224): true pose in the simulator.
struct SimPose {
  std::int64_t x_mm = 0;
  std::int64_t y_mm = 0;
  std::int64_t th_deg = 0;
};
inline constexpr Field<SimPose> kSimPoseFields[] = {
    number_field("x", WireType::kS32, "mm", &SimPose::x_mm),
    number_field("y", WireType::kS32, "mm", &SimPose::y_mm),
    number_field("th", WireType::kS32, "deg", &SimPose::th_deg),
};

inline constexpr std::size_t kMaxCommandArgs = 8;

// A decoded command. Spans point into the frame's bytes.
struct CommandMessage {
  std::uint8_t number = 0;
  const CommandInfo* info = nullptr;  // nullptr: a number ARCOS does not define (args still decoded)
  DecodeStatus status = DecodeStatus::kOk;
  std::array<Arg, kMaxCommandArgs> args{};
  std::size_t arg_count = 0;
  Vel2 vel2;     // ArgKind::kVel2
  SimPose pose;  // ArgKind::kSimPose

  // The first argument's int value; 0 when absent (ARCOS' lenient reading).
  std::int32_t int_value() const noexcept { return arg_count > 0 ? args[0].value : 0; }
  bool has_arg() const noexcept { return arg_count > 0; }
};

CommandMessage decode_command(FrameView frame) noexcept;

// Encoders: return the frame length written into `out`, 0 if it does not fit or a value is out of range.
std::size_t encode_command(std::uint8_t number, std::span<std::uint8_t> out) noexcept;
std::size_t encode_int_command(std::uint8_t number, std::int32_t value, std::span<std::uint8_t> out) noexcept;
std::size_t encode_string_command(std::uint8_t number, std::span<const char> text, std::span<std::uint8_t> out,
                                  bool with_nul = false) noexcept;
std::size_t encode_vel2(Vel2 v, Vel2Encoding encoding, std::span<std::uint8_t> out) noexcept;
std::size_t encode_sim_set_pose(const SimPose& pose, std::span<std::uint8_t> out) noexcept;

}  // namespace wmaze::protocol
