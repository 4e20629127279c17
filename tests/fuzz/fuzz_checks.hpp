// The properties each fuzz target checks, shared by the libFuzzer targets and the regression replay test.
// Each returns nullptr when the input is handled correctly, else what went wrong.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "wmaze/protocol/protocol.hpp"

namespace wmaze::protocol::fuzz {

struct SeenEvent {
  DecoderEvent::Kind kind;
  RejectCause cause;
  std::size_t bytes;
};

// Runs the decoder over `input` fed in chunks; checks each event against the input as it arrives
// (no copies, so the fuzzer stays fast). `failure` is set to the first broken property.
inline std::vector<SeenEvent> run_decoder(std::span<const std::uint8_t> input, std::size_t chunk,
                                          const char** failure = nullptr) {
  FrameDecoder d;
  std::vector<SeenEvent> events;
  std::size_t offset = 0;
  const char* first_failure = nullptr;
  auto fail = [&](const char* what) {
    if (first_failure == nullptr) first_failure = what;
  };
  auto record = [&](const DecoderEvent& e) {
    events.push_back({e.kind, e.cause, e.bytes});
    if (e.bytes == 0) return fail("empty event");
    if (offset + e.bytes > input.size()) return fail("events cover more bytes than fed");
    if (e.kind == DecoderEvent::Kind::kFrame) {
      if (e.data.size() != e.bytes || std::memcmp(e.data.data(), input.data() + offset, e.bytes) != 0) {
        return fail("frame bytes are not the input bytes at its offset");
      }
    } else if (!e.data.empty()) {
      return fail("rejected span with bytes");
    }
    if (events.size() >= 2 && e.kind == DecoderEvent::Kind::kRejected) {
      const SeenEvent& before = events[events.size() - 2];
      if (before.kind == DecoderEvent::Kind::kRejected && before.cause == e.cause) {
        return fail("adjacent rejected spans of one cause");
      }
    }
    if (e.kind == DecoderEvent::Kind::kFrame) {
      const FrameView f = e.frame();
      if (e.bytes < 6 || e.bytes > kMaxFrameBytes || f.count() != e.bytes - 3) return fail("frame with a bad length");
      const std::uint16_t sum = checksum(f.body());
      if (e.data[e.bytes - 2] != (sum >> 8) || e.data[e.bytes - 1] != (sum & 0xFF)) {
        return fail("frame with a bad checksum");
      }
    } else if (e.cause != RejectCause::kGarbage && input[offset] != kSync1) {
      return fail("rejected frame span does not start at FA");
    }
    offset += e.bytes;
  };
  for (std::size_t i = 0; i < input.size(); i += chunk) d.feed(input.subspan(i, std::min(chunk, input.size() - i)), record);
  d.finish(record);
  if (!d.idle()) fail("decoder not idle after finish()");
  if (offset != input.size()) fail("events do not cover the input");
  const auto& c = d.counters();
  if (c.frame_bytes + c.total_rejected_bytes() != input.size()) fail("counters do not add up to the input");
  if (failure != nullptr) *failure = first_failure;
  return events;
}

// Frame decoder: events partition the input in order, frames are valid, chunking changes nothing.
inline const char* check_frame_decoder(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return nullptr;
  const std::size_t chunk = 1 + data[0] % 16;
  const std::span<const std::uint8_t> input(data + 1, size - 1);
  const char* failure = nullptr;
  const auto events = run_decoder(input, chunk, &failure);
  if (failure != nullptr) return failure;
  const auto bytewise = run_decoder(input, 1, &failure);
  if (failure != nullptr) return failure;
  if (bytewise.size() != events.size()) return "chunking changed the events";
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (bytewise[i].kind != events[i].kind || bytewise[i].cause != events[i].cause ||
        bytewise[i].bytes != events[i].bytes) {
      return "chunking changed an event";
    }
  }
  return nullptr;
}

// Argument reader: always makes progress, values in range; a re-encoded int reads back the same.
inline const char* check_args(const std::uint8_t* data, std::size_t size) {
  ArgReader r(std::span<const std::uint8_t>(data, size));
  for (int guard = 0; guard <= static_cast<int>(size) + 1; ++guard) {
    const std::size_t before = r.remaining();
    const Arg a = r.next();
    if (a.status == ArgStatus::kEnd) return before == 0 ? nullptr : "end before the payload's end";
    if (r.remaining() >= before) return "argument reader made no progress";
    if (a.type == ArgType::kInt) {
      if (a.value < kMinIntArg || a.value > kMaxIntArg) return "int out of range";
      std::uint8_t buf[kMaxFrameBytes];
      PacketWriter w(buf, 11);
      if (!write_int_arg(w, a.value)) return "in-range int refused by the writer";
      const std::size_t n = w.finish();
      ArgReader back(std::span<const std::uint8_t>(buf + 4, n - 6));
      if (back.next().value != a.value) return "int does not round trip";
    }
    if (a.type == ArgType::kString && a.text.size() > 255) return "string longer than its length byte allows";
  }
  return "argument reader did not end";
}

inline std::size_t frame_from(const std::uint8_t* data, std::size_t size, std::uint8_t* out) {
  if (size == 0) return 0;
  const std::size_t payload = std::min(size - 1, kMaxPayloadBytes);
  return encode_frame(data[0], std::span<const std::uint8_t>(data + 1, payload), std::span<std::uint8_t>(out, kMaxFrameBytes),
                      kMaxFrameBytes);
}

// Commands: a frame from (ID, payload); a cleanly decoded single-int command re-encodes to the same bytes.
inline const char* check_commands(const std::uint8_t* data, std::size_t size) {
  std::uint8_t frame[kMaxFrameBytes];
  const std::size_t n = frame_from(data, size, frame);
  if (n == 0) return nullptr;
  const FrameView f(std::span<const std::uint8_t>(frame, n));
  const CommandMessage m = decode_command(f);
  if (m.arg_count > kMaxCommandArgs) return "too many arguments";
  if (m.info != nullptr && m.info->number != f.id()) return "wrong table entry";
  // 0x1B 00 00 ("-0") reads as 0 and re-encodes as 0x3B 00 00: the one int with two encodings.
  const bool negative_zero = m.arg_count > 0 && m.args[0].type_byte == kArgNegInt && m.args[0].value == 0;
  if (m.status == DecodeStatus::kOk && m.info != nullptr && m.info->arg == ArgKind::kInt &&
      m.args[0].status == ArgStatus::kOk && !negative_zero) {
    std::uint8_t again[kMaxFrameBytes];
    const std::size_t k = encode_int_command(f.id(), m.int_value(), again);
    if (k != n || std::memcmp(again, frame, n) != 0) return "int command does not re-encode to its bytes";
  }
  if (m.info != nullptr && m.info->arg == ArgKind::kSimPose && m.status == DecodeStatus::kOk) {
    std::uint8_t again[kMaxFrameBytes];
    const std::size_t k = encode_sim_set_pose(m.pose, again);
    // Same x, y, th bytes; the ignored type byte (and so the checksum) may differ.
    if (k != n || std::memcmp(again + 5, frame + 5, n - 7) != 0) return "SIM_SET_POSE does not re-encode";
  }
  return nullptr;
}

// decode(x) ok => encode(decode(x)) decodes ok and re-encodes to the same bytes.
template <typename M, typename Decode, typename Encode>
const char* round_trip(FrameView f, Decode decode, Encode encode, const char* what) {
  M first{};
  const DecodeStatus s = decode(f, first);
  if (s != DecodeStatus::kOk) return nullptr;
  std::uint8_t a[kMaxFrameBytes];
  const std::size_t na = encode(first, std::span<std::uint8_t>(a));
  // Over the 200-byte send limit the encoder refuses; a last string without its NUL grows by one byte.
  if (na == 0) return f.bytes().size() + 1 > kMaxSendFrameBytes ? nullptr : what;
  M second{};
  if (decode(FrameView(std::span<const std::uint8_t>(a, na)), second) != DecodeStatus::kOk) return what;
  std::uint8_t b[kMaxFrameBytes];
  const std::size_t nb = encode(second, std::span<std::uint8_t>(b));
  if (nb != na || std::memcmp(a, b, na) != 0) return what;
  return nullptr;
}

inline const char* check_robot_packets(const std::uint8_t* data, std::size_t size) {
  std::uint8_t frame[kMaxFrameBytes];
  const std::size_t n = frame_from(data, size, frame);
  if (n == 0) return nullptr;
  const FrameView f(std::span<const std::uint8_t>(frame, n));
  const char* r = nullptr;
  if ((r = round_trip<StandardSip>(f, decode_sip, encode_sip, "SIP round trip")) != nullptr) return r;
  if ((r = round_trip<ConfigPacket>(f, decode_config, encode_config, "CONFIG round trip")) != nullptr) return r;
  if ((r = round_trip<Sync2Reply>(f, decode_sync2_reply, encode_sync2_reply, "SYNC2 round trip")) != nullptr) return r;
  if ((r = round_trip<EncoderPacket>(f, decode_encoder, encode_encoder, "ENCODER round trip")) != nullptr) return r;
  if ((r = round_trip<IoPacket>(f, decode_io, encode_io, "IO round trip")) != nullptr) return r;
  if ((r = round_trip<SerAuxPacket>(f, decode_seraux, encode_seraux, "SERAUX round trip")) != nullptr) return r;
  if ((r = round_trip<SimStat>(f, decode_simstat, encode_simstat, "SIMSTAT round trip")) != nullptr) return r;
  if ((r = round_trip<GyroPacket>(f, decode_gyro, encode_gyro, "GYRO round trip")) != nullptr) return r;
  return nullptr;
}

inline const char* check_ir_board(const std::uint8_t* data, std::size_t size) {
  std::uint8_t frame[kMaxFrameBytes];
  const std::size_t n = frame_from(data, size, frame);
  if (n == 0) return nullptr;
  const FrameView f(std::span<const std::uint8_t>(frame, n));
  const char* r = nullptr;
  if ((r = round_trip<IrStatus>(f, decode_ir_status, encode_ir_status, "IRSTATUS round trip")) != nullptr) return r;
  if ((r = round_trip<IrPlatform>(f, decode_ir_platform, encode_ir_platform, "IRPLATFORM round trip")) != nullptr) {
    return r;
  }
  return round_trip<IrConfig>(f, decode_ir_config, encode_ir_config, "IRCONFIG round trip");
}

}  // namespace wmaze::protocol::fuzz
