// Checksum and frame encoder against the docs/arcos.md golden vectors.
#include <gtest/gtest.h>

#include "golden_vectors.hpp"
#include "test_util.hpp"
#include "wmaze/protocol/args.hpp"
#include "wmaze/protocol/checksum.hpp"
#include "wmaze/protocol/frame.hpp"
#include "wmaze/protocol/wire.hpp"

namespace wp = wmaze::protocol;
using wp::test::Bytes;
using wp::test::hex;

namespace {

Bytes encode(std::uint8_t id, const Bytes& payload) {
  Bytes out(wp::kMaxFrameBytes);
  const std::size_t n = wp::encode_frame(id, payload, out);
  out.resize(n);
  return out;
}

TEST(Framing, every_golden_vector_has_the_right_count_and_checksum) {
  for (const auto& v : wp::test::kGoldenVectors) {
    const Bytes frame = hex(v.hex);
    ASSERT_GE(frame.size(), 6U) << v.name;
    EXPECT_EQ(frame[0], 0xFA) << v.name;
    EXPECT_EQ(frame[1], 0xFB) << v.name;
    EXPECT_EQ(frame[2], frame.size() - 3) << v.name;
    const std::span<const std::uint8_t> body(frame.data() + 3, frame.size() - 5);
    const std::uint16_t sum = wp::checksum(body);
    EXPECT_EQ(frame[frame.size() - 2], sum >> 8) << v.name;
    EXPECT_EQ(frame[frame.size() - 1], sum & 0xFF) << v.name;
  }
}

TEST(Framing, encoder_reproduces_every_golden_vector) {
  for (const auto& v : wp::test::kGoldenVectors) {
    const Bytes frame = hex(v.hex);
    const Bytes payload(frame.begin() + 4, frame.end() - 2);
    EXPECT_EQ(encode(frame[3], payload), frame) << v.name;
  }
}

TEST(Framing, checksum_of_an_odd_body_xors_the_last_byte_into_the_low_byte) {
  const Bytes body{0x12, 0x34, 0x56};
  EXPECT_EQ(wp::checksum(body), 0x1234 ^ 0x56);
  const Bytes wraps{0xFF, 0xFF, 0x00, 0x02};
  EXPECT_EQ(wp::checksum(wraps), 0x0001);  // 0xFFFF + 0x0002 wraps mod 2^16
  static_assert(wp::checksum(std::span<const std::uint8_t>()) == 0);
}

TEST(Framing, int_commands_encode_as_in_arcos) {
  Bytes out(wp::kMaxFrameBytes);
  wp::PacketWriter w(out, 11);
  ASSERT_TRUE(wp::write_int_arg(w, -100));
  out.resize(w.finish());
  EXPECT_EQ(out, hex("FA FB 06 0B 1B 64 00 6F 1B"));
}

TEST(Framing, encoder_refuses_frames_over_the_send_limit) {
  const Bytes payload(wp::kMaxSendFrameBytes - 6, 0x55);  // 195 data bytes: 200-byte frame
  EXPECT_EQ(encode(0x42, payload).size(), wp::kMaxSendFrameBytes);
  const Bytes too_long(wp::kMaxSendFrameBytes - 5, 0x55);
  EXPECT_TRUE(encode(0x42, too_long).empty());
  Bytes out(wp::kMaxFrameBytes);
  EXPECT_EQ(wp::encode_frame(0x42, Bytes(wp::kMaxPayloadBytes, 1), out, wp::kMaxFrameBytes), wp::kMaxFrameBytes);
  EXPECT_EQ(wp::encode_frame(0x42, Bytes(wp::kMaxPayloadBytes + 1, 1), out, wp::kMaxFrameBytes), 0U);
}

TEST(Framing, encoder_refuses_a_buffer_too_small) {
  Bytes out(8);
  EXPECT_EQ(wp::encode_frame(11, Bytes{0x3B, 0x01, 0x00}, out), 0U);
  EXPECT_EQ(wp::encode_frame(0, Bytes{}, std::span<std::uint8_t>(out.data(), 6)), 6U);
}

}  // namespace
