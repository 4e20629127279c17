// The frame decoder as it was before its linear-time rescan: it re-steps every rejected byte after the
// candidate's FA through the state machine. Kept as the oracle the decoder's events are compared with.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "wmaze/protocol/checksum.hpp"
#include "wmaze/protocol/frame.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wmaze::protocol::test {

class RescanningDecoder {
 public:
  // Feeds one byte; `on_event(const DecoderEvent&)` is called for each frame or span it completes.
  template <typename OnEvent>
  void feed(std::uint8_t byte, OnEvent&& on_event) {
    emit(step(byte), on_event);
    while (replay_pos_ < replay_len_) emit(step(replay_[replay_pos_++]), on_event);
  }

  template <typename OnEvent>
  void feed(std::span<const std::uint8_t> bytes, OnEvent&& on_event) {
    for (std::uint8_t b : bytes) feed(b, on_event);
  }

  // Ends the input: a frame in progress is reported truncated (and its tail rescanned), pending garbage reported.
  template <typename OnEvent>
  void finish(OnEvent&& on_event) {
    while (state_ != State::kHunt) {
      emit(reject(RejectCause::kTruncated), on_event);
      while (replay_pos_ < replay_len_) emit(step(replay_[replay_pos_++]), on_event);
    }
    emit(end_garbage(), on_event);
  }

  const DecoderCounters& counters() const noexcept { return counters_; }
  // True when no frame is in progress and no garbage is pending.
  bool idle() const noexcept { return state_ == State::kHunt && garbage_ == 0; }

 private:
  enum class State : std::uint8_t { kHunt, kExpectSync2, kCount, kBody, kChecksumHigh, kChecksumLow };

  // The state machine: consumes one byte, returns the event it completes (kind kNone if none).
  DecoderEvent step(std::uint8_t byte) noexcept;
  DecoderEvent reject(RejectCause cause) noexcept;
  DecoderEvent end_garbage() noexcept;

  template <typename OnEvent>
  static void emit(const DecoderEvent& e, OnEvent& on_event) {
    if (e.kind != DecoderEvent::Kind::kNone) on_event(e);
  }

  State state_ = State::kHunt;
  std::array<std::uint8_t, kMaxFrameBytes> frame_{};   // the candidate frame, from its FA
  std::size_t frame_len_ = 0;
  std::size_t frame_end_ = 0;                          // header + count once the count is known
  std::array<std::uint8_t, kMaxFrameBytes> replay_{};  // rejected bytes still to rescan
  std::size_t replay_pos_ = 0;
  std::size_t replay_len_ = 0;
  std::uint32_t garbage_ = 0;  // garbage bytes not yet reported
  DecoderCounters counters_;
};


inline DecoderEvent RescanningDecoder::step(std::uint8_t byte) noexcept {
  switch (state_) {
    case State::kHunt: {
      if (byte != kSync1) {
        ++garbage_;
        return {};
      }
      const DecoderEvent garbage = end_garbage();
      frame_[0] = byte;
      frame_len_ = 1;
      state_ = State::kExpectSync2;
      return garbage;
    }
    case State::kExpectSync2:
      frame_[frame_len_++] = byte;
      if (byte != kSync2) return reject(RejectCause::kBadHeader);
      state_ = State::kCount;
      return {};
    case State::kCount:
      frame_[frame_len_++] = byte;
      if (byte < kMinCount || byte > kMaxCount) return reject(RejectCause::kBadCount);
      frame_end_ = kHeaderBytes + byte;
      state_ = State::kBody;
      return {};
    case State::kBody:  // ID and data: count - 2 >= 1 bytes
      frame_[frame_len_++] = byte;
      if (frame_len_ == frame_end_ - kChecksumBytes) state_ = State::kChecksumHigh;
      return {};
    case State::kChecksumHigh:
      frame_[frame_len_++] = byte;
      state_ = State::kChecksumLow;
      return {};
    case State::kChecksumLow: {
      frame_[frame_len_++] = byte;
      const std::span<const std::uint8_t> frame(frame_.data(), frame_len_);
      const FrameView view(frame);
      const auto received = static_cast<std::uint16_t>((frame_[frame_len_ - 2] << 8) | byte);
      if (checksum(view.body()) != received) return reject(RejectCause::kBadChecksum);
      state_ = State::kHunt;
      ++counters_.frames;
      counters_.frame_bytes += static_cast<std::uint32_t>(frame_len_);
      return {DecoderEvent::Kind::kFrame, RejectCause::kGarbage, frame_len_, frame};
    }
  }
  return {};
}

// Rejects the candidate frame up to its next FA and queues the rest for rescanning, in front of any
// bytes still queued. While rescanning, the candidate's bytes are the ones just before replay_pos_
// (the candidate began after the rejection that filled the queue), so stepping back re-queues them.
inline DecoderEvent RescanningDecoder::reject(RejectCause cause) noexcept {
  std::size_t keep_from = 1;
  while (keep_from < frame_len_ && frame_[keep_from] != kSync1) ++keep_from;
  const std::size_t requeue = frame_len_ - keep_from;
  if (replay_pos_ < replay_len_) {
    replay_pos_ -= requeue;
  } else {
    for (std::size_t i = 0; i < requeue; ++i) replay_[i] = frame_[keep_from + i];
    replay_pos_ = 0;
    replay_len_ = requeue;
  }
  const auto c = static_cast<std::size_t>(cause);
  ++counters_.rejected_spans[c];
  counters_.rejected_bytes[c] += static_cast<std::uint32_t>(keep_from);
  state_ = State::kHunt;
  frame_len_ = 0;
  return {DecoderEvent::Kind::kRejected, cause, keep_from, std::span<const std::uint8_t>(frame_.data(), keep_from)};
}

inline DecoderEvent RescanningDecoder::end_garbage() noexcept {
  if (garbage_ == 0) return {};
  const std::uint32_t n = garbage_;
  garbage_ = 0;
  const auto c = static_cast<std::size_t>(RejectCause::kGarbage);
  ++counters_.rejected_spans[c];
  counters_.rejected_bytes[c] += n;
  return {DecoderEvent::Kind::kRejected, RejectCause::kGarbage, n, {}};
}

}  // namespace wmaze::protocol::test
