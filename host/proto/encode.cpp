// Command-line encoding through protocol/'s command table and field tables.
#include "encode.hpp"

#include "hex.hpp"

#include <algorithm>
#include <cctype>
#include <span>

#include "packet_json.hpp"
#include "wmaze/protocol/protocol.hpp"

namespace wmaze::proto {

namespace wp = wmaze::protocol;

namespace {

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

std::vector<std::uint8_t> finish(std::vector<std::uint8_t> buf, std::size_t n, const std::string& what) {
  if (n == 0) throw UsageError(what + ": does not fit a frame of at most 200 bytes, or a value is out of range");
  buf.resize(n);
  return buf;
}

std::int32_t int_arg(const std::string& word, const std::string& what, std::int64_t lo, std::int64_t hi) {
  const std::int64_t v = parse_integer(word, what);
  if (v < lo || v > hi) {
    throw UsageError(what + ": " + word + " is out of range " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return static_cast<std::int32_t>(v);
}

void expect_count(const std::string& name, const std::vector<std::string>& args, std::size_t lo, std::size_t hi) {
  if (args.size() < lo || args.size() > hi) {
    std::string want = lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
    throw UsageError(name + " takes " + want + " argument(s), got " + std::to_string(args.size()));
  }
}

// Sets table fields from name=value words; returns the index of the last field set (or -1).
template <typename M>
void set_field(std::span<const wp::Field<M>> fields, M& m, const std::string& key, const std::string& value,
               const std::string& packet, std::ptrdiff_t& last) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto& f = fields[i];
    if (key != f.name) continue;
    if (f.text != nullptr) {
      if (!(m.*f.text).assign(std::span<const char>(value.data(), value.size()))) {
        throw UsageError(packet + " field " + key + ": string longer than " + std::to_string(wp::kMaxWireString));
      }
    } else {
      const std::int64_t v = parse_integer(value, packet + " field " + key);
      if (!wp::fits(f.type, v)) {
        throw UsageError(packet + " field " + key + ": " + value + " does not fit " + wp::wire_type_name(f.type));
      }
      m.*f.number = v;
    }
    last = std::max(last, static_cast<std::ptrdiff_t>(i));
    return;
  }
  throw UsageError(packet + ": no field named '" + key + "'");
}

std::pair<std::string, std::string> split_kv(const std::string& word, const std::string& packet) {
  const auto eq = word.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError(packet + ": expected field=value, got '" + word + "'");
  return {word.substr(0, eq), word.substr(eq + 1)};
}

template <typename M>
std::ptrdiff_t set_fields(std::span<const wp::Field<M>> fields, M& m, const std::vector<std::string>& words,
                          const std::string& packet) {
  std::ptrdiff_t last = -1;
  for (const auto& w : words) {
    const auto [k, v] = split_kv(w, packet);
    set_field<M>(fields, m, k, v, packet, last);
  }
  return last;
}

}  // namespace

std::int64_t parse_integer(const std::string& word, const std::string& what) {
  std::size_t used = 0;
  std::int64_t v = 0;
  try {
    const bool hex = word.size() > 2 && (word.rfind("0x", 0) == 0 || word.rfind("0X", 0) == 0);
    v = hex ? std::stoll(word.substr(2), &used, 16) : std::stoll(word, &used, 10);
    if (hex) used += 2;
  } catch (const std::exception&) {
    throw UsageError(what + ": '" + word + "' is not an integer");
  }
  if (used != word.size()) throw UsageError(what + ": '" + word + "' is not an integer");
  return v;
}

std::vector<std::uint8_t> encode_command_words(const std::string& name, const std::vector<std::string>& args,
                                               const EncodeOptions& options) {
  const wp::CommandInfo* info = wp::find_command(name.c_str());
  if (info == nullptr) throw UsageError("unknown command '" + name + "' (see `wmaze-proto commands`)");
  const std::string what = info->name;
  std::vector<std::uint8_t> buf(wp::kMaxFrameBytes);
  std::size_t n = 0;
  switch (info->arg) {
    case wp::ArgKind::kNone: {
      expect_count(what, args, 0, info->number == wp::command::kSetO ? 3 : 1);
      wp::PacketWriter w(buf, info->number);
      for (const auto& a : args) wp::write_int_arg(w, int_arg(a, what, wp::kMinIntArg, wp::kMaxIntArg));
      n = w.finish();
      break;
    }
    case wp::ArgKind::kInt:
      expect_count(what, args, 1, 1);
      n = wp::encode_int_command(info->number, int_arg(args[0], what, wp::kMinIntArg, wp::kMaxIntArg), buf);
      break;
    case wp::ArgKind::kUint:
      expect_count(what, args, 1, 1);
      n = wp::encode_int_command(info->number, int_arg(args[0], what, 0, wp::kMaxIntArg), buf);
      break;
    case wp::ArgKind::kString:
      expect_count(what, args, 1, 1);
      if (args[0].size() > wp::kMaxStringArg) {
        throw UsageError(what + ": string longer than " + std::to_string(wp::kMaxStringArg) + " characters");
      }
      n = wp::encode_string_command(info->number, std::span<const char>(args[0].data(), args[0].size()), buf,
                                    options.with_nul);
      break;
    case wp::ArgKind::kVel2: {
      expect_count(what, args, 2, 2);
      const wp::Vel2 v{static_cast<std::int8_t>(int_arg(args[0], what + " left", -128, 127)),
                       static_cast<std::int8_t>(int_arg(args[1], what + " right", -128, 127))};
      n = wp::encode_vel2(v, options.player_vel2 ? wp::Vel2Encoding::kPlayer : wp::Vel2Encoding::kAria, buf);
      break;
    }
    case wp::ArgKind::kSimPose: {
      expect_count(what, args, 3, 3);
      const std::int64_t lo = -2147483648LL, hi = 2147483647LL;
      n = wp::encode_sim_set_pose({int_arg(args[0], what + " x", lo, hi), int_arg(args[1], what + " y", lo, hi),
                                   int_arg(args[2], what + " th", lo, hi)},
                                  buf);
      break;
    }
    case wp::ArgKind::kVariable: {
      expect_count(what, args, 0, wp::kMaxCommandArgs);
      wp::PacketWriter w(buf, info->number);
      for (const auto& a : args) wp::write_int_arg(w, int_arg(a, what, wp::kMinIntArg, wp::kMaxIntArg));
      n = w.finish();
      break;
    }
  }
  return finish(std::move(buf), n, what);
}

namespace {

using Bytes = std::span<std::uint8_t>;

// SIP words: the table fields, plus moving=0|1 and sonar=NUM:RANGE,NUM:RANGE...; optional fields up to the last one
// given.
std::size_t encode_sip_words(const std::vector<std::string>& words, const std::string& name, Bytes buf) {
  wp::StandardSip sip;
  std::ptrdiff_t last_optional = -1;
  for (const auto& w : words) {
    const auto [k, v] = split_kv(w, name);
    if (k == "moving") {
      sip.moving = parse_integer(v, "SIP moving") != 0;
    } else if (k == "sonar") {
      std::size_t pos = 0;
      while (pos < v.size()) {
        const std::size_t comma = std::min(v.find(',', pos), v.size());
        const std::string pair = v.substr(pos, comma - pos);
        const auto colon = pair.find(':');
        if (colon == std::string::npos) throw UsageError("SIP sonar: expected NUM:RANGE, got '" + pair + "'");
        if (sip.sonar_count == wp::kMaxSonarReadings) throw UsageError("SIP sonar: too many readings");
        const auto num = parse_integer(pair.substr(0, colon), "SIP sonar number");
        const auto range = parse_integer(pair.substr(colon + 1), "SIP sonar range");
        if (num < 0 || num > 255 || range < 0 || range > 65535) throw UsageError("SIP sonar: '" + pair + "' out of range");
        sip.sonar[sip.sonar_count++] = {static_cast<std::uint8_t>(num), static_cast<std::uint16_t>(range)};
        pos = comma + 1;
      }
    } else {
      std::ptrdiff_t ignored = -1;
      bool done = false;
      for (auto table : {std::span<const wp::Field<wp::StandardSip>>(wp::kSipHeadFields),
                         std::span<const wp::Field<wp::StandardSip>>(wp::kSipRequiredTailFields)}) {
        if (std::any_of(table.begin(), table.end(), [&](const auto& f) { return k == f.name; })) {
          set_field<wp::StandardSip>(table, sip, k, v, name, ignored);
          done = true;
        }
      }
      if (!done) set_field<wp::StandardSip>(wp::kSipOptionalFields, sip, k, v, name, last_optional);
    }
  }
  sip.optional_fields = static_cast<std::size_t>(last_optional + 1);
  return wp::encode_sip(sip, buf);
}

std::size_t encode_simstat_words(const std::vector<std::string>& words, const std::string& name, Bytes buf) {
  wp::SimStat s;
  const auto last = set_fields<wp::SimStat>(wp::kSimStatFields, s, words, name);
  s.fields_present = std::max(wp::kSimStatRequiredFields, static_cast<std::size_t>(last + 1));
  return wp::encode_simstat(s, buf);
}

std::size_t encode_seraux_words(const std::vector<std::string>& words, const std::string& name, Bytes buf) {
  wp::SerAuxPacket s;
  for (const auto& w : words) {
    const auto [k, v] = split_kv(w, name);
    if (k == "port") {
      s.port = static_cast<std::uint8_t>(parse_integer(v, "SERAUX port"));
      if (wp::seraux_id(s.port) == 0) throw UsageError("SERAUX port: " + v + " is not 1, 2 or 3");
    } else if (k == "data") {
      const auto bytes = parse_hex({v}, "SERAUX data");
      if (bytes.size() > s.data.size()) throw UsageError("SERAUX data: too long");
      std::copy(bytes.begin(), bytes.end(), s.data.begin());
      s.length = bytes.size();
    } else {
      throw UsageError("SERAUX: no field named '" + k + "' (port, data)");
    }
  }
  return wp::encode_seraux(s, buf);
}

// A packet whose words are exactly its field table's name=value pairs.
template <typename M, const auto& kFields, std::size_t (*kEncode)(const M&, Bytes) noexcept>
std::size_t encode_table_words(const std::vector<std::string>& words, const std::string& name, Bytes buf) {
  M m;
  set_fields<M>(kFields, m, words, name);
  return kEncode(m, buf);
}

struct RobotPacket {
  const char* name;
  std::size_t (*encode)(const std::vector<std::string>& words, const std::string& name, Bytes buf);
};

// The robot packets `encode --from robot` knows, in the order the help and the error list them.
constexpr RobotPacket kRobotPackets[] = {
    {"SIP", encode_sip_words},
    {"CONFIG", encode_table_words<wp::ConfigPacket, wp::kConfigFields, wp::encode_config>},
    {"SYNC2", encode_table_words<wp::Sync2Reply, wp::kSync2ReplyFields, wp::encode_sync2_reply>},
    {"ENCODER", encode_table_words<wp::EncoderPacket, wp::kEncoderFields, wp::encode_encoder>},
    {"SIMSTAT", encode_simstat_words},
    {"SERAUX", encode_seraux_words},
    {"IRSTATUS", encode_table_words<wp::IrStatus, wp::kIrStatusFields, wp::encode_ir_status>},
    {"IRPLATFORM", encode_table_words<wp::IrPlatform, wp::kIrPlatformFields, wp::encode_ir_platform>},
    {"IRCONFIG", encode_table_words<wp::IrConfig, wp::kIrConfigFields, wp::encode_ir_config>},
};

}  // namespace

std::vector<std::string> robot_packet_names() {
  std::vector<std::string> names;
  for (const RobotPacket& p : kRobotPackets) names.emplace_back(p.name);
  return names;
}

std::vector<std::uint8_t> encode_robot_words(const std::string& raw_name, const std::vector<std::string>& words) {
  const std::string name = upper(raw_name);
  const auto* packet = std::find_if(std::begin(kRobotPackets), std::end(kRobotPackets),
                                    [&](const RobotPacket& p) { return name == p.name; });
  if (packet == std::end(kRobotPackets)) {
    std::string known;
    for (const auto& k : robot_packet_names()) known += " " + k;
    throw UsageError("unknown robot packet '" + raw_name + "' (known:" + known + ")");
  }
  std::vector<std::uint8_t> buf(wp::kMaxFrameBytes);
  const std::size_t n = packet->encode(words, name, buf);
  return finish(std::move(buf), n, name);
}

}  // namespace wmaze::proto
