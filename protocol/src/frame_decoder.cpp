// The ARCOS frame decoder's state machine and its resynchronisation.
#include "wmaze/protocol/frame_decoder.hpp"

#include "wmaze/protocol/checksum.hpp"

namespace wmaze::protocol {

const char* reject_cause_name(RejectCause cause) noexcept {
  switch (cause) {
    case RejectCause::kGarbage: return "garbage";
    case RejectCause::kBadHeader: return "bad_header";
    case RejectCause::kBadCount: return "bad_count";
    case RejectCause::kBadChecksum: return "bad_checksum";
    case RejectCause::kTruncated: return "truncated";
  }
  return "unknown";
}

std::uint32_t DecoderCounters::total_rejected_bytes() const noexcept {
  std::uint32_t sum = 0;
  for (std::uint32_t b : rejected_bytes) sum += b;
  return sum;
}

// The body (ID and data) starts at start_ + 3: its pairs begin at that parity, so their sum is a difference
// of two running sums, the one just before the body (start_ + 1) and the one of the last whole pair.
bool FrameDecoder::checksum_matches() const noexcept {
  const Position body = start_ + static_cast<Position>(kHeaderBytes);
  const Position length = end_ - body - static_cast<Position>(kChecksumBytes);
  const Position pairs = length / 2;
  const Position last_pair = body + 2 * pairs - 2;  // == start_ + 1 when there is none
  auto sum = static_cast<std::uint16_t>(pair_sums_[last_pair % kWindow] - pair_sums_[(start_ + 1) % kWindow]);
  if (length % 2 != 0) sum = static_cast<std::uint16_t>(sum ^ at(body + length - 1));
  const auto received = static_cast<std::uint16_t>((at(end_ - 2) << 8) | at(end_ - 1));
  return sum == received;
}

// Each state falls through to the next while the bytes it needs are already in the window, so a candidate
// met in a rescan takes one call, not one per header byte.
bool FrameDecoder::step(DecoderEvent& e) noexcept {
  e = {};
  switch (state_) {
    case State::kHunt:
      if (cursor_ == head_) return false;
      if (at(cursor_) != kSync1) {
        ++garbage_;
        ++cursor_;
        return true;
      }
      e = end_garbage();
      start_ = cursor_++;
      state_ = State::kExpectSync2;
      if (e.kind != DecoderEvent::Kind::kNone) return true;
      [[fallthrough]];
    case State::kExpectSync2:
      if (cursor_ == head_) return false;
      if (at(cursor_++) != kSync2) {
        e = reject(RejectCause::kBadHeader, cursor_);
        return true;
      }
      state_ = State::kCount;
      [[fallthrough]];
    case State::kCount: {
      if (cursor_ == head_) return false;
      const std::uint8_t count = at(cursor_++);
      if (count < kMinCount || count > kMaxCount) {
        e = reject(RejectCause::kBadCount, cursor_);
        return true;
      }
      end_ = start_ + static_cast<Position>(kHeaderBytes + count);
      state_ = State::kWhole;
      [[fallthrough]];
    }
    case State::kWhole: {
      if (head_ - start_ < end_ - start_) return false;
      if (!checksum_matches()) {
        e = reject(RejectCause::kBadChecksum, end_);
        return true;
      }
      const std::size_t length = end_ - start_;
      ++counters_.frames;
      counters_.frame_bytes += static_cast<std::uint32_t>(length);
      e = {DecoderEvent::Kind::kFrame, RejectCause::kGarbage, length, std::span<const std::uint8_t>(from(start_), length)};
      cursor_ = end_;
      state_ = State::kHunt;
      return true;
    }
  }
  return false;
}

DecoderEvent FrameDecoder::reject(RejectCause cause, Position extent_end) noexcept {
  const Position extent = extent_end - start_;
  Position keep = 1;
  while (keep < extent && at(start_ + keep) != kSync1) ++keep;
  const auto c = static_cast<std::size_t>(cause);
  ++counters_.rejected_spans[c];
  counters_.rejected_bytes[c] += keep;
  cursor_ = start_ + keep;
  state_ = State::kHunt;
  return {DecoderEvent::Kind::kRejected, cause, keep, std::span<const std::uint8_t>(from(start_), keep)};
}

DecoderEvent FrameDecoder::end_garbage() noexcept {
  if (garbage_ == 0) return {};
  const std::uint32_t n = garbage_;
  garbage_ = 0;
  const auto c = static_cast<std::size_t>(RejectCause::kGarbage);
  ++counters_.rejected_spans[c];
  counters_.rejected_bytes[c] += n;
  return {DecoderEvent::Kind::kRejected, RejectCause::kGarbage, n, {}};
}

}  // namespace wmaze::protocol
