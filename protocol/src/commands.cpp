// The ARCOS command table and command decoding/encoding.
#include "wmaze/protocol/commands.hpp"

#include "wmaze/protocol/wire.hpp"

namespace wmaze::protocol {

namespace {

using K = ArgKind;
namespace c = command;

// Numbers, names and argument kinds: docs/arcos.md §3 (ARIA ArCommands.h, P3 manual), docs/protocol.md §5 (IR board).
constexpr CommandInfo kCommands[] = {
    {c::kPulse, "PULSE", "SYNC0", K::kNone, "", "reset the watchdog (SYNC0 in the wait state)"},
    {c::kOpen, "OPEN", "SYNC1", K::kNone, "", "start servers and the SIP stream (SYNC1 in the wait state)"},
    {c::kClose, "CLOSE", "SYNC2", K::kNone, "", "close: motors and sonar off (SYNC2 in the wait state)"},
    {c::kPolling, "POLLING", nullptr, K::kString, "", "sonar firing sequence"},
    {c::kEnable, "ENABLE", nullptr, K::kInt, "", "1 enable / 0 disable motors"},
    {c::kSetA, "SETA", nullptr, K::kInt, "mm/s2", "translational acceleration (+) or deceleration (-)"},
    {c::kSetV, "SETV", nullptr, K::kInt, "mm/s", "maximum translational velocity"},
    {c::kSetO, "SETO", nullptr, K::kNone, "", "reset odometry to 0,0,0"},
    {c::kMove, "MOVE", nullptr, K::kInt, "mm", "translate by a distance"},
    {c::kRotate, "ROTATE", nullptr, K::kInt, "deg/s", "rotational velocity (duplicate of RVEL)"},
    {c::kSetRv, "SETRV", nullptr, K::kInt, "deg/s", "maximum rotational velocity"},
    {c::kVel, "VEL", nullptr, K::kInt, "mm/s", "translational velocity"},
    {c::kHead, "HEAD", nullptr, K::kInt, "deg", "turn to an absolute heading"},
    {c::kDHead, "DHEAD", nullptr, K::kInt, "deg", "turn by a relative heading"},
    {c::kSay, "SAY", nullptr, K::kString, "", "play (duration x 20 ms, tone) pairs"},
    {c::kJoyRequest, "JOYREQUEST", nullptr, K::kInt, "", "joystick packets 0xF8: 0 stop, 1 one, 2 continuous"},
    {c::kConfig, "CONFIG", nullptr, K::kNone, "", "request the configuration packet (0x20, IR board 0x72)"},
    {c::kEncoder, "ENCODER", nullptr, K::kInt, "", "encoder packets 0x90: 0 stop, 1 one, >=2 continuous"},
    {c::kSetRvDir, "SETRVDIR", nullptr, K::kInt, "deg/s", "per-direction rotational maximum (ARIA only)"},
    {c::kRVel, "RVEL", nullptr, K::kInt, "deg/s", "rotational velocity, + counter-clockwise"},
    {c::kDcHead, "DCHEAD", nullptr, K::kInt, "deg", "relative heading setpoint (Colbert)"},
    {c::kSetRa, "SETRA", nullptr, K::kInt, "deg/s2", "rotational acceleration (+) or deceleration (-)"},
    {c::kImuRequest, "IMUREQUEST", nullptr, K::kInt, "", "Seekur IMU packets"},
    {c::kSonar, "SONAR", nullptr, K::kInt, "", "1 enable / 0 disable sonar"},
    {c::kStop, "STOP", nullptr, K::kNone, "", "stop (decelerate)"},
    {c::kDigOut, "DIGOUT", nullptr, K::kInt, "", "high byte: mask of outputs to change, low byte: new states"},
    {c::kVel2, "VEL2", nullptr, K::kVel2, "20 mm/s", "wheel velocities: high byte left, low byte right"},
    {c::kGripper, "GRIPPER", nullptr, K::kInt, "", "gripper server command"},
    {c::kAdSel, "ADSEL", nullptr, K::kInt, "", "select the A/D port reported in the SIP"},
    {c::kGripperVal, "GRIPPERVAL", nullptr, K::kInt, "", "gripper value"},
    {c::kGripRequest, "GRIPREQUEST", nullptr, K::kInt, "", "gripper packets 0xE0: 1 one, >1 continuous, 0 stop"},
    {c::kGyroCalCw, "GYROCALCW", nullptr, K::kUint, "", "gyro calibration, clockwise"},
    {c::kGyroCalCcw, "GYROCALCCW", nullptr, K::kUint, "", "gyro calibration, counter-clockwise"},
    {c::kIoRequest, "IOREQUEST", nullptr, K::kInt, "", "IO packets 0xF0: 1 one, >1 continuous, 0 stop"},
    {c::kPtuPos, "PTUPOS", nullptr, K::kInt, "", "high byte port, low byte pulse width"},
    {c::kTty2, "TTY2", nullptr, K::kString, "", "send bytes to AUX1"},
    {c::kGetAux, "GETAUX", nullptr, K::kUint, "bytes", "return bytes from AUX1 as SERAUX 0xB0; 0 flushes"},
    {c::kBumpStall, "BUMPSTALL", nullptr, K::kInt, "", "stall on bump: 0 none, 1 front, 2 rear, 3 either"},
    {c::kTcm2, "TCM2", nullptr, K::kInt, "", "compass module mode 0-7"},
    {c::kJoyDrive, "JOYDRIVE", nullptr, K::kInt, "", "1 allow joystick driving while connected"},
    {c::kSonarCycle, "SONARCYCLE", nullptr, K::kUint, "ms", "sonar cycle"},
    {c::kMovingBlink, "MOVINGBLINK", nullptr, K::kInt, "", "PatrolBot lamp"},
    {c::kHostBaud, "HOSTBAUD", nullptr, K::kInt, "", "host baud: 0=9600 1=19200 2=38400 3=57600 4=115200"},
    {c::kAux1Baud, "AUX1BAUD", nullptr, K::kInt, "", "AUX1 baud code"},
    {c::kAux2Baud, "AUX2BAUD", nullptr, K::kInt, "", "AUX2 baud code"},
    {c::kAux3Baud, "AUX3BAUD", nullptr, K::kInt, "", "AUX3 baud code"},
    {c::kEStop, "E_STOP", nullptr, K::kNone, "", "emergency stop"},
    {c::kEStall, "E_STALL", nullptr, K::kInt, "", "0 disable / 1 enable STOP-button e-stall"},
    {c::kGyro, "GYRO", nullptr, K::kInt, "", "1 enable / 0 disable gyro packets 0x98"},
    {c::kMessage, "MESSAGE", nullptr, K::kString, "", "message / LCD string"},
    {c::kTty4, "TTY4", nullptr, K::kString, "", "send bytes to AUX3"},
    {c::kGetAux3, "GETAUX3", nullptr, K::kUint, "bytes", "return bytes from AUX3 as SERAUX3 0xC8"},
    {c::kBatteryInfo, "BATTERYINFO", nullptr, K::kInt, "", "battery packets 0xFA"},
    {c::kCalComp, "CALCOMP", nullptr, K::kInt, "", "compass calibration"},
    {c::kTty3, "TTY3", nullptr, K::kString, "", "send bytes to AUX2"},
    {c::kGetAux2, "GETAUX2", nullptr, K::kUint, "bytes", "return bytes from AUX2 as SERAUX2 0xB8"},
    {c::kCharge, "CHARGE", nullptr, K::kInt, "", "0 release / 1 deploy autocharge"},
    {c::kArmInfo, "ARM_INFO", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmStatus, "ARM_STATUS", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmInit, "ARM_INIT", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmCheck, "ARM_CHECK", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmPower, "ARM_POWER", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmHome, "ARM_HOME", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmPark, "ARM_PARK", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmPos, "ARM_POS", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmSpeed, "ARM_SPEED", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmStop, "ARM_STOP", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmAutoPark, "ARM_AUTOPARK", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kArmGripPark, "ARM_GRIPPARK", nullptr, K::kInt, "", "Pioneer Arm"},
    {c::kRotKp, "ROTKP", nullptr, K::kInt, "", "rotational PID proportional gain"},
    {c::kRotKv, "ROTKV", nullptr, K::kInt, "", "rotational PID derivative gain"},
    {c::kRotKi, "ROTKI", nullptr, K::kInt, "", "rotational PID integral gain"},
    {c::kTransKp, "TRANSKP", nullptr, K::kInt, "", "translational PID proportional gain"},
    {c::kTransKv, "TRANSKV", nullptr, K::kInt, "", "translational PID derivative gain"},
    {c::kTransKi, "TRANSKI", nullptr, K::kInt, "", "translational PID integral gain"},
    {c::kRevCount, "REVCOUNT", nullptr, K::kInt, "ticks", "encoder ticks per revolution (working value)"},
    {c::kDriftFactor, "DRIFTFACTOR", nullptr, K::kInt, "", "odometry drift factor (working value)"},
    {c::kSound, "SOUND", nullptr, K::kInt, "", "play a stored sound"},
    {c::kPlaylist, "PLAYLIST", nullptr, K::kInt, "", "sound playlist"},
    {c::kSoundTog, "SOUNDTOG", nullptr, K::kInt, "", "0 mute / 1 enable sound"},
    {c::kTicksMm, "TICKSMM", nullptr, K::kInt, "ticks/mm", "encoder ticks per mm (working value)"},
    {c::kPowerPc, "POWER_PC", nullptr, K::kInt, "", "power output"},
    {c::kPowerLrf, "POWER_LRF", nullptr, K::kInt, "", "power output"},
    {c::kPower5V, "POWER_5V", nullptr, K::kInt, "", "power output"},
    {c::kPower12V, "POWER_12V", nullptr, K::kInt, "", "power output (also POWER_24V)"},
    {c::kIrThresh, "IRTHRESH", nullptr, K::kInt, "raw", "IR board: detection threshold"},
    {c::kIrDebounce, "IRDEBOUNCE", nullptr, K::kInt, "ms", "IR board: time all four must stay active"},
    {c::kIrPeriod, "IRPERIOD", nullptr, K::kInt, "ms", "IR board: status period (0 = events only)"},
    {c::kLatVel, "LATVEL", nullptr, K::kInt, "mm/s", "lateral velocity (Seekur)"},
    {c::kLatAccel, "LATACCEL", nullptr, K::kInt, "mm/s2", "lateral acceleration (+) / deceleration (-)"},
    {c::kPowerAuxPc, "POWER_AUX_PC", nullptr, K::kInt, "", "power output"},
    {c::kPowerTouchscreen, "POWER_TOUCHSCREEN", nullptr, K::kInt, "", "power output"},
    {c::kPowerPtz, "POWER_PTZ", nullptr, K::kInt, "", "power output"},
    {c::kPowerAudio, "POWER_AUDIO", nullptr, K::kInt, "", "power output"},
    {c::kPowerLrf2, "POWER_LRF2", nullptr, K::kInt, "", "power output"},
    {c::kSimSetPose, "SIM_SET_POSE", nullptr, K::kSimPose, "", "simulator: move the true pose"},
    {c::kSimReset, "SIM_RESET", nullptr, K::kNone, "", "simulator: back to the start pose, odometry 0"},
    {c::kSimModelConfig, "SIM_MODEL_CONFIG", nullptr, K::kVariable, "", "simulator: robot model description"},
    {c::kSimLrfEnable, "SIM_LRF_ENABLE", nullptr, K::kInt, "", "simulator: 1 laser 0x60, 2 extended 0x61, 0 off"},
    {c::kSimLrfSetFovStart, "SIM_LRF_SET_FOV_START", nullptr, K::kInt, "deg", "simulator: laser FOV start"},
    {c::kSimLrfSetFovEnd, "SIM_LRF_SET_FOV_END", nullptr, K::kInt, "deg", "simulator: laser FOV end"},
    {c::kSimLrfSetRes, "SIM_LRF_SET_RES", nullptr, K::kInt, "deg", "simulator: laser resolution"},
    {c::kSimCtrl, "SIM_CTRL", nullptr, K::kVariable, "", "simulator control operation"},
    {c::kSimStat, "SIM_STAT", nullptr, K::kNone, "", "simulator status 0x62: 0 stop, 1 one, 2 per SIP"},
    {c::kSimMessage, "SIM_MESSAGE", nullptr, K::kString, "", "simulator: log a message"},
    {c::kSimExit, "SIM_EXIT", nullptr, K::kInt, "", "simulator: exit with a code"},
    {c::kBatTest, "BATTEST", nullptr, K::kInt, "0.1 V", "fake battery voltage, 0 = real"},
    {c::kReset, "RESET", nullptr, K::kNone, "", "microcontroller reset"},
    {c::kMaintenance, "MAINTENANCE", nullptr, K::kNone, "", "maintenance (ARSHstub) mode"},
};

char upper(char ch) noexcept { return (ch >= 'a' && ch <= 'z') ? static_cast<char>(ch - 'a' + 'A') : ch; }

bool same_name(std::span<const char> a, const char* b) noexcept {
  std::size_t i = 0;
  for (; i < a.size(); ++i) {
    if (b[i] == '\0' || upper(a[i]) != upper(b[i])) return false;
  }
  return b[i] == '\0';
}

}  // namespace

const char* arg_kind_name(ArgKind kind) noexcept {
  switch (kind) {
    case ArgKind::kNone: return "none";
    case ArgKind::kInt: return "int";
    case ArgKind::kUint: return "uint";
    case ArgKind::kString: return "str";
    case ArgKind::kVel2: return "vel2";
    case ArgKind::kSimPose: return "sim_pose";
    case ArgKind::kVariable: return "args";
  }
  return "unknown";
}

std::span<const CommandInfo> command_table() noexcept { return kCommands; }

const CommandInfo* find_command(std::uint8_t number) noexcept {
  for (const CommandInfo& info : kCommands) {
    if (info.number == number) return &info;
  }
  return nullptr;
}

const CommandInfo* find_command(std::span<const char> name) noexcept {
  for (const CommandInfo& info : kCommands) {
    if (same_name(name, info.name) || (info.wait_name != nullptr && same_name(name, info.wait_name))) return &info;
  }
  return nullptr;
}

const CommandInfo* find_command(const char* name) noexcept {
  std::size_t n = 0;
  while (name[n] != '\0') ++n;
  return find_command(std::span<const char>(name, n));
}

Vel2 vel2_from_arg(std::int32_t value) noexcept {
  const auto word = static_cast<std::uint16_t>(static_cast<std::uint32_t>(value) & 0xFFFFU);
  return {static_cast<std::int8_t>(word >> 8), static_cast<std::int8_t>(word & 0xFFU)};
}

std::int32_t vel2_to_arg(Vel2 v, Vel2Encoding encoding) noexcept {
  const auto word = static_cast<std::uint16_t>((static_cast<std::uint8_t>(v.left) << 8) | static_cast<std::uint8_t>(v.right));
  return encoding == Vel2Encoding::kPlayer ? static_cast<std::int32_t>(word)
                                           : static_cast<std::int32_t>(static_cast<std::int16_t>(word));
}

CommandMessage decode_command(FrameView frame) noexcept {
  CommandMessage msg;
  msg.number = frame.id();
  msg.info = find_command(msg.number);
  const ArgKind kind = msg.info != nullptr ? msg.info->arg : ArgKind::kVariable;

  if (kind == ArgKind::kSimPose) {
    PayloadReader in(frame.payload());
    if (in.remaining() == 0) {
      msg.status = DecodeStatus::kMissingArgument;
      return msg;
    }
    in.u8();  // argument type: ignored
    const FieldsRead read = read_fields<SimPose>(kSimPoseFields, in, msg.pose);
    if (read.status != DecodeStatus::kOk) {
      msg.status = read.status;
    } else if (read.count < 3) {
      msg.status = DecodeStatus::kMissingFields;
    } else if (in.remaining() > 0) {
      msg.status = DecodeStatus::kExtraBytes;
    }
    return msg;
  }

  ArgReader reader(frame.payload());
  for (Arg arg = reader.next(); arg.status != ArgStatus::kEnd; arg = reader.next()) {
    if (msg.arg_count == kMaxCommandArgs) {
      msg.status = DecodeStatus::kTooManyItems;
      return msg;
    }
    msg.args[msg.arg_count++] = arg;
    if (!arg.usable()) {
      msg.status = DecodeStatus::kBadArgument;
      return msg;
    }
  }

  switch (kind) {
    case ArgKind::kNone:  // with or without one int (SETO: AMR also accepts 3 ints)
      if (msg.arg_count > (msg.number == command::kSetO ? 3U : 1U)) msg.status = DecodeStatus::kExtraBytes;
      for (std::size_t i = 0; i < msg.arg_count; ++i) {
        if (msg.args[i].type != ArgType::kInt) msg.status = DecodeStatus::kBadArgument;
      }
      break;
    case ArgKind::kInt:
    case ArgKind::kUint:
    case ArgKind::kVel2:
      if (msg.arg_count == 0) {
        msg.status = DecodeStatus::kMissingArgument;
      } else if (msg.args[0].type != ArgType::kInt) {
        msg.status = DecodeStatus::kBadArgument;
      } else if (msg.arg_count > 1) {
        msg.status = DecodeStatus::kExtraBytes;
      }
      if (kind == ArgKind::kVel2) msg.vel2 = vel2_from_arg(msg.int_value());
      break;
    case ArgKind::kString:
      if (msg.arg_count == 0) {
        msg.status = DecodeStatus::kMissingArgument;
      } else if (msg.args[0].type != ArgType::kString) {
        msg.status = DecodeStatus::kBadArgument;
      } else if (msg.arg_count > 1) {
        msg.status = DecodeStatus::kExtraBytes;
      }
      break;
    case ArgKind::kSimPose:
    case ArgKind::kVariable:
      break;
  }
  return msg;
}

std::size_t encode_command(std::uint8_t number, std::span<std::uint8_t> out) noexcept {
  PacketWriter w(out, number);
  return w.finish();
}

std::size_t encode_int_command(std::uint8_t number, std::int32_t value, std::span<std::uint8_t> out) noexcept {
  PacketWriter w(out, number);
  if (!write_int_arg(w, value)) return 0;
  return w.finish();
}

std::size_t encode_string_command(std::uint8_t number, std::span<const char> text, std::span<std::uint8_t> out,
                                  bool with_nul) noexcept {
  PacketWriter w(out, number);
  if (!write_string_arg(w, text, with_nul)) return 0;
  return w.finish();
}

std::size_t encode_vel2(Vel2 v, Vel2Encoding encoding, std::span<std::uint8_t> out) noexcept {
  return encode_int_command(command::kVel2, vel2_to_arg(v, encoding), out);
}

std::size_t encode_sim_set_pose(const SimPose& pose, std::span<std::uint8_t> out) noexcept {
  PacketWriter w(out, command::kSimSetPose);
  w.u8(0);  // argument type: ignored by the server; ARIA sends 0
  if (!write_fields<SimPose>(kSimPoseFields, 3, pose, w)) return 0;
  return w.finish();
}

}  // namespace wmaze::protocol
