// Helpers for protocol tests: hex strings to bytes, and a decoder run that records every event.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::protocol::test {

using Bytes = std::vector<std::uint8_t>;

// "FA FB 03 00 00 00" or "FAFB03000000" -> bytes; throws on bad hex (tests only).
Bytes hex(std::string_view text);
std::string to_hex(const Bytes& bytes);

struct Recorded {
  DecoderEvent::Kind kind;
  RejectCause cause;
  Bytes data;         // frame bytes (empty for a rejected span)
  std::size_t bytes;  // span length
};

struct Run {
  std::vector<Recorded> events;
  DecoderCounters counters;
  std::vector<Bytes> frames() const;
  std::vector<Recorded> rejected() const;
};

// Feeds the chunks in order into one decoder, then finish().
Run decode_chunks(const std::vector<Bytes>& chunks);
inline Run decode(const Bytes& bytes) { return decode_chunks({bytes}); }

Bytes concat(std::initializer_list<Bytes> parts);

}  // namespace wmaze::protocol::test
