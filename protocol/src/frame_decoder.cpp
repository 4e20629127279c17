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

// Keeps the candidate (or, hunting, the last byte, which the next pair needs) from its checkpoint block on.
void FrameDecoder::make_room() noexcept {
  const Index keep_from = state_ == State::kHunt ? static_cast<Index>(head_ - 1) : start_;
  const auto shift = static_cast<Index>(keep_from - keep_from % kCheckpointEvery);
  const Index kept = head_ - shift;
  for (Index i = 0; i < kept; ++i) buffer_[i] = buffer_[shift + i];
  for (Index i = 0; i * kCheckpointEvery < kept; ++i) checkpoints_[i] = checkpoints_[shift / kCheckpointEvery + i];
  head_ = kept;
  cursor_ = static_cast<Index>(cursor_ - shift);
  start_ = static_cast<Index>(start_ - shift);
  end_ = static_cast<Index>(end_ - shift);
}

inline std::uint16_t FrameDecoder::pair_sum_through(Index x) const noexcept {
  const auto base = static_cast<Index>(x - x % kCheckpointEvery + x % 2);
  std::uint16_t sum = checkpoints_[x / kCheckpointEvery][x % 2];
  for (Index q = base + 2; q <= x; q = static_cast<Index>(q + 2)) {
    sum = static_cast<std::uint16_t>(sum + ((buffer_[q] << 8) | buffer_[q + 1]));
  }
  return sum;
}

// The body (ID and data) starts at start_ + 3: its pairs begin at that parity, so their sum is the running
// sum through its last whole pair less the one through start_ + 1. A candidate checked as its last byte
// arrives (head_ == end_) takes the first from the running sums: its last whole pair is one or two pairs
// before the latest of its parity.
inline bool FrameDecoder::checksum_matches() const noexcept {
  const auto body = static_cast<Index>(start_ + kHeaderBytes);
  const auto length = static_cast<Index>(end_ - body - kChecksumBytes);
  const auto received = static_cast<std::uint16_t>((buffer_[end_ - 2] << 8) | buffer_[end_ - 1]);
  std::uint16_t through_last_pair;
  if (head_ != end_) {
    through_last_pair = pair_sum_through(static_cast<Index>(body + 2 * (length / 2) - 2));  // start_ + 1 if none
  } else if (length % 2 == 0) {  // the latest pair of that parity is the checksum itself
    through_last_pair = static_cast<std::uint16_t>(running_sum_[(end_ - 2) % 2] - received);
  } else {  // ... or the last body byte and the checksum's high byte
    const auto pair = static_cast<std::uint16_t>((buffer_[end_ - 3] << 8) | buffer_[end_ - 2]);
    through_last_pair = static_cast<std::uint16_t>(running_sum_[(end_ - 3) % 2] - pair);
  }
  auto sum = static_cast<std::uint16_t>(through_last_pair - pair_sum_through(static_cast<Index>(start_ + 1)));
  if (length % 2 != 0) sum = static_cast<std::uint16_t>(sum ^ buffer_[body + length - 1]);
  return sum == received;
}

// Each state falls through to the next while the bytes it needs are already in the window, and a rejection
// that only extends the pending span goes straight on to the next candidate: FA FB CC repeated takes one call
// per candidate and reports nothing until it ends.
bool FrameDecoder::step(DecoderEvent& e) noexcept {
  for (;;) {
    switch (state_) {
      case State::kHunt:
        if (cursor_ == head_) return false;
        if (buffer_[cursor_] != kSync1) {
          ++garbage_;
          ++cursor_;
          continue;
        }
        start_ = cursor_++;
        state_ = State::kExpectSync2;
        if (end_garbage(e)) return true;
        [[fallthrough]];
      case State::kExpectSync2:
        if (cursor_ == head_) return false;
        if (buffer_[cursor_++] != kSync2) {
          if (reject(RejectCause::kBadHeader, cursor_, e)) return true;
          continue;
        }
        state_ = State::kCount;
        [[fallthrough]];
      case State::kCount: {
        if (cursor_ == head_) return false;
        const std::uint8_t count = buffer_[cursor_++];
        if (count < kMinCount || count > kMaxCount) {
          if (reject(RejectCause::kBadCount, cursor_, e)) return true;
          continue;
        }
        end_ = static_cast<Index>(start_ + kHeaderBytes + count);
        state_ = State::kWhole;
        [[fallthrough]];
      }
      case State::kWhole:
        if (head_ < end_) return false;
        if (!checksum_matches()) {
          if (reject(RejectCause::kBadChecksum, end_, e)) return true;
          continue;
        }
        state_ = State::kGood;
        if (take_pending(e)) return true;
        [[fallthrough]];
      case State::kGood: {
        const std::size_t length = end_ - start_;
        ++counters_.frames;
        counters_.frame_bytes += static_cast<std::uint32_t>(length);
        e = {DecoderEvent::Kind::kFrame, RejectCause::kGarbage, length, std::span<const std::uint8_t>(&buffer_[start_], length)};
        cursor_ = end_;
        state_ = State::kHunt;
        return true;
      }
    }
  }
}

bool FrameDecoder::reject(RejectCause cause, Index extent_end, DecoderEvent& e) noexcept {
  Index keep = start_ + 1;
  while (keep < extent_end && buffer_[keep] != kSync1) ++keep;
  const auto bytes = static_cast<std::uint32_t>(keep - start_);
  cursor_ = keep;
  state_ = State::kHunt;
  return add_rejected(cause, bytes, e);
}

bool FrameDecoder::end_garbage(DecoderEvent& e) noexcept {
  if (garbage_ == 0) return false;
  const std::uint32_t n = garbage_;
  garbage_ = 0;
  return add_rejected(RejectCause::kGarbage, n, e);
}

bool FrameDecoder::add_rejected(RejectCause cause, std::uint32_t bytes, DecoderEvent& e) noexcept {
  const auto c = static_cast<std::size_t>(cause);
  counters_.rejected_bytes[c] += bytes;
  if (pending_bytes_ != 0 && pending_cause_ == cause) {
    pending_bytes_ += bytes;
    return false;
  }
  const bool out = take_pending(e);
  ++counters_.rejected_spans[c];
  pending_cause_ = cause;
  pending_bytes_ = bytes;
  return out;
}

bool FrameDecoder::take_pending(DecoderEvent& e) noexcept {
  if (pending_bytes_ == 0) return false;
  e = {DecoderEvent::Kind::kRejected, pending_cause_, pending_bytes_, {}};
  pending_bytes_ = 0;
  return true;
}

}  // namespace wmaze::protocol
