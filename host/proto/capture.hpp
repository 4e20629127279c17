// Decodes a byte capture incrementally into JSON objects, keeping the input bytes so every event shows its hex.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "packet_json.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::proto {

class CaptureDecoder {
 public:
  using Sink = std::function<void(const Json&)>;
  CaptureDecoder(Direction from, Sink sink) : from_(from), sink_(std::move(sink)) {}

  void feed(std::span<const std::uint8_t> bytes);
  // End of input (or an inter-byte gap): reports a frame in progress as truncated and pending garbage.
  void finish();
  bool idle() const { return decoder_.idle(); }
  std::size_t events() const { return events_; }
  const protocol::DecoderCounters& counters() const { return decoder_.counters(); }

 private:
  void on_event(const protocol::DecoderEvent& e);

  Direction from_;
  Sink sink_;
  protocol::FrameDecoder decoder_;
  std::vector<std::uint8_t> unreported_;  // input bytes not yet covered by an event
  std::size_t offset_ = 0;                // stream offset of unreported_[0]
  std::size_t events_ = 0;
};

// A decoder's counters as {"frames", "frame_bytes", "rejected": {cause: {"spans", "bytes"}}}.
Json counters_json(const protocol::DecoderCounters& c);

}  // namespace wmaze::proto
