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

// On the host everything of a Pass is inlined into step(), so that its members are registers, not memory (left
// to itself GCC kept them in memory: 1.4-2.7x slower on bench_protocol). On the Cortex-M images the compiler
// decides: forced, the IR image's 8 KB of flash overflowed by 216 bytes.
#if defined(__arm__) && !defined(__aarch64__)
#define WMAZE_PASS_INLINE inline
#else
#define WMAZE_PASS_INLINE [[gnu::always_inline]] inline
#endif

// One call of step(): the decoder's positions, state and pending span in locals, written back on leaving, so that
// stores to the counters and to `e` do not make the compiler reload them. The pending span's bytes added in this
// call (`unsynced`) reach the counters when the span goes out or the call ends, so a run of rejections of one
// cause is additions in registers, not in memory.
class FrameDecoder::Pass {
 public:
  WMAZE_PASS_INLINE Pass(FrameDecoder& d, DecoderEvent& e) noexcept
      : d_(d), e_(e), head_(d.head_), cursor_(d.cursor_), start_(d.start_), end_(d.end_), garbage_(d.garbage_),
        state_(d.state_), pending_(d.pending_bytes_), pending_cause_(d.pending_cause_) {}

  WMAZE_PASS_INLINE ~Pass() {
    d_.cursor_ = static_cast<Index>(cursor_);
    d_.start_ = static_cast<Index>(start_);
    d_.end_ = static_cast<Index>(end_);
    d_.garbage_ = garbage_;
    d_.state_ = state_;
    sync_pending();
    d_.pending_bytes_ = pending_;
    d_.pending_cause_ = pending_cause_;
  }
  Pass(const Pass&) = delete;
  Pass& operator=(const Pass&) = delete;

  // Each state falls through to the next while the bytes it needs are already in the window, and a rejection
  // that only extends the pending span goes straight on to the next candidate: FA FB CC repeated takes one call
  // per candidate and reports nothing until it ends.
  WMAZE_PASS_INLINE bool run(bool ended) noexcept {
    for (;;) {
      Go go = Go::kOn;
      switch (state_) {
        case State::kHunt:
          if ((go = hunt()) != Go::kOn) break;
          [[fallthrough]];
        case State::kExpectSync2:
          if ((go = expect_sync2()) != Go::kOn) break;
          [[fallthrough]];
        case State::kCount:
          if ((go = count()) != Go::kOn) break;
          [[fallthrough]];
        case State::kWhole:
          if ((go = whole()) != Go::kOn) break;
          [[fallthrough]];
        case State::kGood:
          go = good();
          break;
      }
      if (go == Go::kEvent) return true;
      if (go == Go::kAgain) continue;
      // The window has run out in `state_`.
      if (!ended) return false;
      if (state_ == State::kHunt) return end_garbage() || take_pending();
      if (reject(d_.cut_cause_, start_ + 1, head_)) return true;
    }
  }

 private:
  // What a state did: go on to the next state (kOn), look at the state again (kAgain), the window ran out (kOut),
  // or `e` holds an event (kEvent).
  enum class Go : std::uint8_t { kOn, kAgain, kOut, kEvent };

  WMAZE_PASS_INLINE Go hunt() noexcept {
    if (cursor_ == head_) return Go::kOut;
    if (d_.buffer_[cursor_] != kSync1) {
      ++garbage_;
      ++cursor_;
      return Go::kAgain;
    }
    start_ = cursor_++;
    state_ = State::kExpectSync2;
    return end_garbage() ? Go::kEvent : Go::kOn;
  }

  WMAZE_PASS_INLINE Go expect_sync2() noexcept {
    if (cursor_ == head_) return Go::kOut;
    if (d_.buffer_[cursor_++] != kSync2) return reject(RejectCause::kBadHeader, start_ + 1, cursor_) ? Go::kEvent : Go::kAgain;
    state_ = State::kCount;
    return Go::kOn;
  }

  WMAZE_PASS_INLINE Go count() noexcept {
    if (cursor_ == head_) return Go::kOut;
    const unsigned count = d_.buffer_[cursor_++];
    if (count < kMinCount || count > kMaxCount) {
      return reject(RejectCause::kBadCount, start_ + 2, cursor_) ? Go::kEvent : Go::kAgain;
    }
    end_ = static_cast<unsigned>(start_ + kHeaderBytes + count);
    state_ = State::kWhole;
    return Go::kOn;
  }

  // A bad candidate whose rescan begins with a whole valid header (FA FB CC repeated) goes straight on to that
  // candidate's checksum; anything else is hunted for as usual.
  WMAZE_PASS_INLINE Go whole() noexcept {
    for (;;) {
      if (head_ < end_) return Go::kOut;
      if (d_.checksum_matches(start_, end_)) break;
      if (reject(RejectCause::kBadChecksum, start_ + 3, end_)) return Go::kEvent;  // past FB and a count (< FA)
      const unsigned next = cursor_;
      if (next + 2 >= head_ || d_.buffer_[next] != kSync1 || d_.buffer_[next + 1] != kSync2) return Go::kAgain;
      const unsigned count = d_.buffer_[next + 2];
      if (count < kMinCount || count > kMaxCount) return Go::kAgain;
      start_ = next;
      cursor_ = static_cast<unsigned>(next + kHeaderBytes);
      end_ = static_cast<unsigned>(next + kHeaderBytes + count);
      state_ = State::kWhole;
    }
    state_ = State::kGood;
    return take_pending() ? Go::kEvent : Go::kOn;
  }

  WMAZE_PASS_INLINE Go good() noexcept {
    const std::size_t length = end_ - start_;
    ++d_.counters_.frames;
    d_.counters_.frame_bytes += static_cast<std::uint32_t>(length);
    e_ = {DecoderEvent::Kind::kFrame, RejectCause::kGarbage, length, std::span<const std::uint8_t>(&d_.buffer_[start_], length)};
    cursor_ = end_;
    state_ = State::kHunt;
    return Go::kEvent;
  }

  WMAZE_PASS_INLINE void sync_pending() noexcept {
    d_.counters_.rejected_bytes[static_cast<std::size_t>(pending_cause_)] += unsynced_;
    unsynced_ = 0;
  }

  WMAZE_PASS_INLINE bool take_pending() noexcept {
    if (pending_ == 0) return false;
    sync_pending();
    e_ = {DecoderEvent::Kind::kRejected, pending_cause_, pending_, {}};
    pending_ = 0;
    return true;
  }

  // Rejected bytes join the pending span when of its cause, else push it out into `e` (true) and become it.
  WMAZE_PASS_INLINE bool add_rejected(RejectCause cause, std::uint32_t bytes) noexcept {
    if (pending_ != 0 && pending_cause_ == cause) {
      pending_ += bytes;
      unsynced_ += bytes;
      return false;
    }
    const bool out = take_pending();
    ++d_.counters_.rejected_spans[static_cast<std::size_t>(cause)];
    pending_cause_ = cause;
    pending_ = bytes;
    unsynced_ = bytes;
    return out;
  }

  // Rejects the candidate [start, extent_end) up to its next FA at or after `from`, where hunting resumes (the
  // bytes before `from` are known not to be FA).
  WMAZE_PASS_INLINE bool reject(RejectCause cause, unsigned from, unsigned extent_end) noexcept {
    unsigned keep = from;
    while (keep < extent_end && d_.buffer_[keep] != kSync1) ++keep;
    cursor_ = keep;
    state_ = State::kHunt;
    return add_rejected(cause, keep - start_);
  }

  WMAZE_PASS_INLINE bool end_garbage() noexcept {
    const std::uint32_t n = garbage_;
    garbage_ = 0;
    return n != 0 && add_rejected(RejectCause::kGarbage, n);
  }

  FrameDecoder& d_;
  DecoderEvent& e_;
  const unsigned head_;
  unsigned cursor_;
  unsigned start_;
  unsigned end_;
  std::uint32_t garbage_;
  State state_;
  std::uint32_t pending_;
  RejectCause pending_cause_;
  std::uint32_t unsynced_ = 0;
};

bool FrameDecoder::step(DecoderEvent& e, bool ended) noexcept {
  static_assert(kHeaderBytes == 3 && kMaxCount < kSync1);
  return Pass(*this, e).run(ended);
}

}  // namespace wmaze::protocol
