// The ARCOS frame decoder's state machine and its resynchronisation.
#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::protocol {

const char* reject_cause_name(RejectCause cause) noexcept {
  switch (cause) {
    case RejectCause::kGarbage: return "garbage";
    case RejectCause::kBadHeader: return "bad_header";
    case RejectCause::kBadCount: return "bad_count";
    case RejectCause::kBadChecksum: return "bad_checksum";
    case RejectCause::kTruncated: return "truncated";
    case RejectCause::kTimedOut: return "timed_out";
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

inline unsigned FrameDecoder::pair_sum_through(unsigned x) const noexcept {
  const unsigned base = x - x % kCheckpointEvery + x % 2;
  unsigned sum = checkpoints_[x / kCheckpointEvery][x % 2];
  for (unsigned q = base + 2; q <= x; q += 2) sum += pair_at(q);
  return sum;
}

// The body (ID and data) starts at start + 3: its pairs begin at that parity, so their sum is the running
// sum through its last whole pair less the one through start + 1. A candidate checked as its last byte
// arrives (head_ == end) takes the first from the running sums: its last whole pair is one or two pairs
// before the latest of its parity.
inline bool FrameDecoder::checksum_matches(unsigned start, unsigned end) const noexcept {
  const auto length = static_cast<unsigned>(end - start - kHeaderBytes - kChecksumBytes);  // of the body, >= 1
  const unsigned received = pair_at(end - 2);
  unsigned sum;
  if (head_ != end) {
    sum = pair_sum_through(start + 1 + 2 * (length / 2));  // start + 1 when there is no whole pair
  } else if (length % 2 == 0) {  // the latest pair of that parity is the checksum itself
    sum = running_sum_[end % 2] - received;
  } else {  // ... or the last body byte and the checksum's high byte
    sum = running_sum_[(end - 3) % 2] - pair_at(end - 3);
  }
  sum -= pair_sum_through(start + 1);
  if (length % 2 != 0) sum ^= buffer_[end - 3];
  return (sum & 0xFFFF) == received;
}

// Each state falls through to the next while the bytes it needs are already in the window, and a rejection
// that only extends the pending span goes straight on to the next candidate: FA FB CC repeated takes one call
// per candidate and reports nothing until it ends. The positions are worked on in locals, written back on
// leaving, so that stores to the counters and to `e` do not make the compiler reload them.
bool FrameDecoder::step(DecoderEvent& e, bool ended) noexcept {
  static_assert(kHeaderBytes == 3 && kMaxCount < kSync1);
  const unsigned head = head_;
  unsigned cursor = cursor_;
  unsigned start = start_;
  unsigned end = end_;
  std::uint32_t garbage = garbage_;
  State state = state_;
  // Rejects the candidate [start, extent_end) up to its next FA at or after `from`, where hunting resumes
  // (the bytes before `from` are known not to be FA).
  auto reject = [&](RejectCause cause, unsigned from, unsigned extent_end) {
    unsigned keep = from;
    while (keep < extent_end && buffer_[keep] != kSync1) ++keep;
    cursor = keep;
    state = State::kHunt;
    return add_rejected(cause, keep - start, e);
  };
  auto end_garbage = [&] {
    const std::uint32_t n = garbage;
    garbage = 0;
    return n != 0 && add_rejected(RejectCause::kGarbage, n, e);
  };
  const bool event = [&] {
    for (;;) {
      switch (state) {
        case State::kHunt:
          if (cursor == head) break;
          if (buffer_[cursor] != kSync1) {
            ++garbage;
            ++cursor;
            continue;
          }
          start = cursor++;
          state = State::kExpectSync2;
          if (end_garbage()) return true;
          [[fallthrough]];
        case State::kExpectSync2:
          if (cursor == head) break;
          if (buffer_[cursor++] != kSync2) {
            if (reject(RejectCause::kBadHeader, start + 1, cursor)) return true;
            continue;
          }
          state = State::kCount;
          [[fallthrough]];
        case State::kCount: {
          if (cursor == head) break;
          const unsigned count = buffer_[cursor++];
          if (count < kMinCount || count > kMaxCount) {
            if (reject(RejectCause::kBadCount, start + 2, cursor)) return true;
            continue;
          }
          end = static_cast<unsigned>(start + kHeaderBytes + count);
          state = State::kWhole;
          [[fallthrough]];
        }
        case State::kWhole:
          if (head < end) break;
          if (!checksum_matches(start, end)) {
            if (reject(RejectCause::kBadChecksum, start + 3, end)) return true;  // past FB and a count (< FA)
            continue;
          }
          state = State::kGood;
          if (take_pending(e)) return true;
          [[fallthrough]];
        case State::kGood: {
          const std::size_t length = end - start;
          ++counters_.frames;
          counters_.frame_bytes += static_cast<std::uint32_t>(length);
          e = {DecoderEvent::Kind::kFrame, RejectCause::kGarbage, length, std::span<const std::uint8_t>(&buffer_[start], length)};
          cursor = end;
          state = State::kHunt;
          return true;
        }
      }
      // The window has run out in `state`.
      if (!ended) return false;
      if (state == State::kHunt) return end_garbage() || take_pending(e);
      if (reject(cut_cause_, start + 1, head)) return true;
    }
  }();
  cursor_ = static_cast<Index>(cursor);
  start_ = static_cast<Index>(start);
  end_ = static_cast<Index>(end);
  garbage_ = garbage;
  state_ = state;
  return event;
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
