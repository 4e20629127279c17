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

namespace {

// Moves n bytes to a lower address. On the Cortex-M images a byte loop: memmove would be a library call that
// the IR image's 8 KB of flash has no room for. Elsewhere memmove, which makes room for FA FB CC repeated in
// about half the instructions.
void move_down(void* to, const void* from, std::size_t n) noexcept {
#if defined(__arm__) && !defined(__aarch64__)
  auto* d = static_cast<std::uint8_t*>(to);
  const auto* s = static_cast<const std::uint8_t*>(from);
  for (std::size_t i = 0; i < n; ++i) d[i] = s[i];
#else
  __builtin_memmove(to, from, n);
#endif
}

}  // namespace

// Keeps the candidate (or, hunting, the last byte, which the next pair needs) from its checkpoint block on.
void FrameDecoder::make_room() noexcept {
  const Index keep_from = state_ == State::kHunt ? static_cast<Index>(head_ - 1) : start_;
  const auto shift = static_cast<Index>(keep_from - keep_from % kCheckpointEvery);
  const Index kept = head_ - shift;
  move_down(&buffer_[0], &buffer_[shift], kept);
  move_down(&checkpoints_[0], &checkpoints_[shift / kCheckpointEvery],
            (kept + kCheckpointEvery - 1) / kCheckpointEvery * sizeof checkpoints_[0]);
  head_ = kept;
  cursor_ = static_cast<Index>(cursor_ - shift);
  start_ = static_cast<Index>(start_ - shift);
  end_ = static_cast<Index>(end_ - shift);
}

void FrameDecoder::push_run(const std::uint8_t* in, std::size_t n) noexcept {
  if (n == 0) return;
  if (head_ == 0) {  // the very first byte completes no pair
    buffer_[head_++] = *in++;
    --n;
  }
  unsigned h = head_;
  unsigned prev = buffer_[h - 1];
  // `now`: the running sum of the parity of the pair the next byte completes (that of h - 1); `other`: the next.
  std::uint16_t now = running_sum_[(h - 1) % 2];
  std::uint16_t other = running_sum_[h % 2];
  for (const std::uint8_t* stop = in + n; in != stop; ++in, ++h) {
    const unsigned byte = *in;
    buffer_[h] = static_cast<std::uint8_t>(byte);
    const unsigned q = h - 1;
    now = static_cast<std::uint16_t>(now + ((prev << 8) | byte));
    if (q % kCheckpointEvery < 2) checkpoints_[q / kCheckpointEvery][q % 2] = now;
    prev = byte;
    const std::uint16_t t = now;
    now = other;
    other = t;
  }
  // `other` now holds the sum of the parity of the last pair (h - 2), `now` the other one.
  running_sum_[h % 2] = other;
  running_sum_[(h - 1) % 2] = now;
  head_ = static_cast<Index>(h);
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
  // The pending span too: its bytes added in this call (`unsynced`) reach the counters when the span goes out
  // or the call ends, so a run of rejections of one cause is additions in registers, not in memory.
  std::uint32_t pending = pending_bytes_;
  RejectCause pending_cause = pending_cause_;
  std::uint32_t unsynced = 0;
  auto sync_pending = [&] {
    counters_.rejected_bytes[static_cast<std::size_t>(pending_cause)] += unsynced;
    unsynced = 0;
  };
  auto take_pending = [&] {
    if (pending == 0) return false;
    sync_pending();
    e = {DecoderEvent::Kind::kRejected, pending_cause, pending, {}};
    pending = 0;
    return true;
  };
  // Rejected bytes join the pending span when of its cause, else push it out into `e` (true) and become it.
  auto add_rejected = [&](RejectCause cause, std::uint32_t bytes) {
    if (pending != 0 && pending_cause == cause) {
      pending += bytes;
      unsynced += bytes;
      return false;
    }
    const bool out = take_pending();
    ++counters_.rejected_spans[static_cast<std::size_t>(cause)];
    pending_cause = cause;
    pending = bytes;
    unsynced = bytes;
    return out;
  };
  // Rejects the candidate [start, extent_end) up to its next FA at or after `from`, where hunting resumes
  // (the bytes before `from` are known not to be FA).
  auto reject = [&](RejectCause cause, unsigned from, unsigned extent_end) {
    unsigned keep = from;
    while (keep < extent_end && buffer_[keep] != kSync1) ++keep;
    cursor = keep;
    state = State::kHunt;
    return add_rejected(cause, keep - start);
  };
  auto end_garbage = [&] {
    const std::uint32_t n = garbage;
    garbage = 0;
    return n != 0 && add_rejected(RejectCause::kGarbage, n);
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
        case State::kWhole: {
          // A bad candidate whose rescan begins with a whole valid header (FA FB CC repeated) goes straight on to
          // that candidate's checksum; anything else is hunted for as usual.
          bool good = false;
          for (;;) {
            if (head < end) goto window_out;
            if (checksum_matches(start, end)) {
              good = true;
              break;
            }
            if (reject(RejectCause::kBadChecksum, start + 3, end)) return true;  // past FB and a count (< FA)
            const unsigned next = cursor;
            if (next + 2 >= head || buffer_[next] != kSync1 || buffer_[next + 1] != kSync2) break;
            const unsigned count = buffer_[next + 2];
            if (count < kMinCount || count > kMaxCount) break;
            start = next;
            cursor = static_cast<unsigned>(next + kHeaderBytes);
            end = static_cast<unsigned>(next + kHeaderBytes + count);
            state = State::kWhole;
          }
          if (!good) continue;
          state = State::kGood;
        }
          if (take_pending()) return true;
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
    window_out:
      // The window has run out in `state`.
      if (!ended) return false;
      if (state == State::kHunt) return end_garbage() || take_pending();
      if (reject(cut_cause_, start + 1, head)) return true;
    }
  }();
  cursor_ = static_cast<Index>(cursor);
  start_ = static_cast<Index>(start);
  end_ = static_cast<Index>(end);
  garbage_ = garbage;
  state_ = state;
  sync_pending();
  pending_bytes_ = pending;
  pending_cause_ = pending_cause;
  return event;
}

}  // namespace wmaze::protocol
