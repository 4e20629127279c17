// CaptureDecoder: events partition the input in order, so each one takes its bytes off the front.
#include "capture.hpp"

#include <algorithm>

namespace wmaze::proto {

void CaptureDecoder::feed(std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) {
    unreported_.push_back(b);
    decoder_.feed(b, [this](const protocol::DecoderEvent& e) { on_event(e); });
  }
}

void CaptureDecoder::finish() {
  decoder_.finish([this](const protocol::DecoderEvent& e) { on_event(e); });
}

void CaptureDecoder::on_event(const protocol::DecoderEvent& e) {
  const std::size_t n = std::min(e.bytes, unreported_.size());
  const std::span<const std::uint8_t> bytes(unreported_.data(), n);
  if (e.kind == protocol::DecoderEvent::Kind::kFrame) {
    sink_(frame_to_json(e.frame(), from_, offset_));
  } else {
    sink_(rejected_to_json(e.cause, bytes, offset_));
  }
  ++events_;
  unreported_.erase(unreported_.begin(), unreported_.begin() + static_cast<std::ptrdiff_t>(n));
  offset_ += n;
}

Json counters_json(const protocol::DecoderCounters& c) {
  Json s;
  s["frames"] = c.frames;
  s["frame_bytes"] = c.frame_bytes;
  Json rejected = Json::object();
  for (std::size_t i = 0; i < protocol::kRejectCauseCount; ++i) {
    const auto cause = static_cast<protocol::RejectCause>(i);
    rejected[protocol::reject_cause_name(cause)] = {{"spans", c.spans(cause)}, {"bytes", c.bytes(cause)}};
  }
  s["rejected"] = std::move(rejected);
  return s;
}

}  // namespace wmaze::proto
