// The incremental ARCOS frame decoder: one byte-at-a-time state machine with rejection counters.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "wmaze/protocol/frame.hpp"

namespace wmaze::protocol {

// Why a span of input bytes did not become a frame.
enum class RejectCause : std::uint8_t {
  kGarbage,      // bytes seen while hunting for FA
  kBadHeader,    // FA not followed by FB
  kBadCount,     // byte count < 3 or > 204
  kBadChecksum,  // whole frame, checksum mismatch
  kTruncated,    // the input ended (finish()) inside a frame
  kTimedOut,     // a live link fell silent (time_out()) inside a frame: the inter-byte timeout
};
inline constexpr std::size_t kRejectCauseCount = 6;
// snake_case name, e.g. "bad_checksum".
const char* reject_cause_name(RejectCause cause) noexcept;

struct DecoderCounters {
  std::uint32_t frames = 0;       // good frames
  std::uint32_t frame_bytes = 0;  // bytes in good frames
  // By cause: spans as reported (each a maximal run of adjacent bytes rejected for that cause, so FA FB CC
  // repeated is one bad_checksum span however long), counted when the span begins; and their bytes.
  std::array<std::uint32_t, kRejectCauseCount> rejected_spans{};
  std::array<std::uint32_t, kRejectCauseCount> rejected_bytes{};

  std::uint32_t spans(RejectCause c) const noexcept { return rejected_spans[static_cast<std::size_t>(c)]; }
  std::uint32_t bytes(RejectCause c) const noexcept { return rejected_bytes[static_cast<std::size_t>(c)]; }
  std::uint32_t total_rejected_bytes() const noexcept;
};

// What the decoder reports. Good frames and rejected spans partition the input: every byte fed
// ends up (after finish()) in exactly one of them, reported in input order. Adjacent rejected bytes of
// one cause make one span, so a span is reported only once what follows it is known: just before the
// next event (a frame, or a span of another cause), or by finish().
struct DecoderEvent {
  enum class Kind : std::uint8_t { kNone, kFrame, kRejected };
  Kind kind = Kind::kNone;
  RejectCause cause = RejectCause::kGarbage;  // for kRejected
  std::size_t bytes = 0;                      // length of the frame or of the rejected span
  // The frame's bytes (kFrame), valid only during the callback. Empty for kRejected: a span may be longer
  // than the decoder keeps; a caller that wants its bytes keeps its own input (as wmaze-proto does).
  std::span<const std::uint8_t> data;

  FrameView frame() const noexcept { return FrameView(data); }
};

// Hunt FA, FB, count, then wait for the whole frame and check its checksum. After a rejected frame it
// resumes at the next FA inside the rejected bytes, so a good frame starting inside a bad one is never lost.
// The bytes since the candidate's FA stay in a buffer, with running sums of byte pairs checkpointed every 8
// bytes, so each candidate's checksum takes a few additions whatever its length: a rescan costs one step per
// candidate FA, not one per byte after it, and the worst case (FA FB CC repeated) is linear in the input.
// A rejection of the pending span's cause only lengthens it (in a register), and feed(span) stores a run of bytes
// before running the machine over it once, so that input costs a loop turn per candidate and no events. It needs no more memory than the rescanning decoder did (the IR board has 2 KB of RAM for two).
// No heap, no time: call finish() at the end of the input, time_out() after an inter-byte timeout.
class FrameDecoder {
 public:
  // Feeds one byte; `on_event(const DecoderEvent&)` is called for each frame or span it completes.
  template <typename OnEvent>
  void feed(std::uint8_t byte, OnEvent&& on_event) {
    push(byte);
    // The commonest bytes take no call: noise while hunting, a frame's inside before its end, and the FB after
    // an FA (waiting for input, the machine has looked at every byte before this one).
    if (state_ == State::kHunt && byte != kSync1) {
      ++garbage_;
      ++cursor_;
      return;
    }
    if (state_ == State::kWhole && head_ < end_) return;
    if (state_ == State::kExpectSync2 && byte == kSync2) {
      ++cursor_;
      state_ = State::kCount;
      return;
    }
    DecoderEvent e;
    while (step(e, false)) on_event(e);
  }

  // Feeds a run of bytes: stored as many at a time as the buffer has room for, then the machine runs over them
  // in one call, so a burst of candidates (sync bytes repeated) costs a loop turn each, not a call each. The
  // events are the same, in the same order, as feeding the bytes one by one.
  template <typename OnEvent>
  void feed(std::span<const std::uint8_t> bytes, OnEvent&& on_event) {
    const std::uint8_t* in = bytes.data();
    std::size_t left = bytes.size();
    while (left != 0) {
      if (head_ == kBuffer) make_room();
      const std::size_t room = kBuffer - head_;
      const std::size_t n = left < room ? left : room;
      push_run(in, n);
      in += n;
      left -= n;
      DecoderEvent e;
      while (step(e, false)) on_event(e);
    }
  }

  // Ends the input: a frame in progress is reported truncated (and its tail rescanned), the pending span reported.
  template <typename OnEvent>
  void finish(OnEvent&& on_event) {
    end_input(RejectCause::kTruncated, on_event);
  }
  // The inter-byte timeout of a live link: as finish(), but a frame in progress is reported timed out, and
  // decoding goes on with the next byte fed. A reader calls it when no byte has come for its timeout while the
  // decoder is not idle(), so one corrupted count byte holds back what follows for at most that long: the
  // frames received meanwhile are found again in the rescan of the abandoned candidate.
  template <typename OnEvent>
  void time_out(OnEvent&& on_event) {
    end_input(RejectCause::kTimedOut, on_event);
  }

  const DecoderCounters& counters() const noexcept { return counters_; }
  // True when no frame is in progress and no rejected span is waiting to be reported.
  bool idle() const noexcept { return state_ == State::kHunt && garbage_ == 0 && pending_bytes_ == 0; }

 private:
  // kGood: the candidate is a good frame, reported once the span before it has been.
  enum class State : std::uint8_t { kHunt, kExpectSync2, kCount, kWhole, kGood };
  // Indices into buffer_; moved down together when it fills (by a multiple of 8, so parities and the
  // checkpoints keep their places).
  using Index = std::uint16_t;
  static constexpr Index kBuffer = 256;
  static constexpr Index kCheckpointEvery = 8;
  static_assert(kBuffer >= kMaxFrameBytes + 2 * kCheckpointEvery && kBuffer % kCheckpointEvery == 0);

  template <typename OnEvent>
  void end_input(RejectCause cause, OnEvent& on_event) {
    cut_cause_ = cause;
    DecoderEvent e;
    while (step(e, true)) on_event(e);
  }
  // Stores the byte and the pair sum it completes, making room first when the buffer is full.
  void push(std::uint8_t byte) noexcept {
    if (head_ == kBuffer) make_room();
    const Index p = head_++;
    buffer_[p] = byte;
    if (p == 0) return;  // the very first byte (later the buffer always keeps one before head_)
    const Index q = p - 1;
    std::uint16_t& sum = running_sum_[q % 2];
    sum = static_cast<std::uint16_t>(sum + ((buffer_[q] << 8) | byte));
    if (q % kCheckpointEvery < 2) checkpoints_[q / kCheckpointEvery][q % 2] = sum;
  }
  // push() for n bytes that fit, the positions and sums in locals (a byte store may alias any member).
  void push_run(const std::uint8_t* in, std::size_t n) noexcept;
  void make_room() noexcept;
  // Runs the machine over the bytes in the window until it has an event for `e` (true) or needs more input
  // (false). Once the input has `ended`, a candidate short of bytes is truncated, then the pending span goes.
  bool step(DecoderEvent& e, bool ended) noexcept;
  // The sum (mod 2^16, in the low bits) of the pairs (b[q] << 8 | b[q + 1]) for q <= x, q = x mod 2, since
  // the first byte.
  unsigned pair_sum_through(unsigned x) const noexcept;
  unsigned pair_at(unsigned q) const noexcept { return static_cast<unsigned>((buffer_[q] << 8) | buffer_[q + 1]); }
  bool checksum_matches(unsigned start, unsigned end) const noexcept;

  State state_ = State::kHunt;
  std::array<std::uint8_t, kBuffer> buffer_{};
  // checkpoints_[i][r]: pair_sum_through(8 i + r), r = 0, 1.
  std::array<std::array<std::uint16_t, 2>, kBuffer / kCheckpointEvery> checkpoints_{};
  std::array<std::uint16_t, 2> running_sum_{};  // the latest pair sum of each parity
  Index head_ = 0;    // bytes in the buffer
  Index cursor_ = 0;  // the next byte to examine
  Index start_ = 0;   // the candidate's FA
  Index end_ = 0;     // one past the candidate's checksum, once the count is known
  std::uint32_t garbage_ = 0;        // the garbage run in progress
  std::uint32_t pending_bytes_ = 0;  // the rejected span not yet reported (0: none)
  RejectCause pending_cause_ = RejectCause::kGarbage;
  RejectCause cut_cause_ = RejectCause::kTruncated;  // what an ended input makes of a frame in progress
  DecoderCounters counters_;
};

}  // namespace wmaze::protocol
