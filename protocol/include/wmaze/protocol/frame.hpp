// ARCOS framing: constants, a view of one decoded frame, and the frame encoder.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace wmaze::protocol {

inline constexpr std::uint8_t kSync1 = 0xFA;
inline constexpr std::uint8_t kSync2 = 0xFB;
inline constexpr std::size_t kHeaderBytes = 3;    // FA FB count
inline constexpr std::size_t kChecksumBytes = 2;  // high byte first
inline constexpr std::size_t kMinCount = 3;       // ID + checksum
inline constexpr std::size_t kMaxCount = 204;     // the server limit (docs/arcos.md §1.4)
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxCount;       // 207: the largest accepted frame
inline constexpr std::size_t kMaxSendFrameBytes = 200;                        // what we ever put on the wire
inline constexpr std::size_t kMaxPayloadBytes = kMaxCount - kChecksumBytes - 1;  // data after the ID: 201

// One whole frame as received: FA FB count ID data... ck_hi ck_lo. Valid as long as its bytes are.
class FrameView {
 public:
  constexpr FrameView() = default;
  constexpr explicit FrameView(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  constexpr std::span<const std::uint8_t> bytes() const { return bytes_; }
  constexpr std::uint8_t count() const { return bytes_[2]; }
  constexpr std::uint8_t id() const { return bytes_[3]; }
  // The bytes between the ID and the checksum.
  constexpr std::span<const std::uint8_t> payload() const {
    return bytes_.subspan(kHeaderBytes + 1, bytes_.size() - kHeaderBytes - 1 - kChecksumBytes);
  }
  // ID and payload: what the checksum covers.
  constexpr std::span<const std::uint8_t> body() const {
    return bytes_.subspan(kHeaderBytes, bytes_.size() - kHeaderBytes - kChecksumBytes);
  }

 private:
  std::span<const std::uint8_t> bytes_;
};

// Writes FA FB count ID payload checksum into `out`. Returns the frame length, or 0 when the frame
// would exceed `max_frame_bytes` (default: the 200-byte send limit) or does not fit into `out`.
std::size_t encode_frame(std::uint8_t id, std::span<const std::uint8_t> payload, std::span<std::uint8_t> out,
                         std::size_t max_frame_bytes = kMaxSendFrameBytes) noexcept;

}  // namespace wmaze::protocol
