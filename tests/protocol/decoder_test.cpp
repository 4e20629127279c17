// The incremental frame decoder: good frames, every malformed input, resynchronisation, counters.
#include <gtest/gtest.h>

#include <random>

#include "golden_vectors.hpp"
#include "test_util.hpp"
#include "wmaze/protocol/frame.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wp = wmaze::protocol;
using wp::RejectCause;
using wp::test::Bytes;
using wp::test::concat;
using wp::test::decode;
using wp::test::hex;

namespace {

const Bytes kVel = hex("FA FB 06 0B 1B 64 00 6F 1B");
const Bytes kSync0 = hex("FA FB 03 00 00 00");
const Bytes kSip = hex(wp::test::kGoldenVectors[8].hex);

std::size_t accounted_bytes(const wp::test::Run& run) {
  std::size_t n = 0;
  for (const auto& e : run.events) n += e.bytes;
  return n;
}

TEST(Decoder, decodes_every_golden_vector) {
  for (const auto& v : wp::test::kGoldenVectors) {
    const Bytes frame = hex(v.hex);
    const auto run = decode(frame);
    ASSERT_EQ(run.frames().size(), 1U) << v.name;
    EXPECT_EQ(run.frames()[0], frame) << v.name;
    EXPECT_TRUE(run.rejected().empty()) << v.name;
    EXPECT_EQ(run.counters.frames, 1U);
    EXPECT_EQ(run.counters.frame_bytes, frame.size());
  }
}

TEST(Decoder, frame_view_splits_id_and_payload) {
  wp::FrameDecoder d;
  int seen = 0;
  d.feed(kVel, [&](const wp::DecoderEvent& e) {
    ASSERT_EQ(e.kind, wp::DecoderEvent::Kind::kFrame);
    EXPECT_EQ(e.frame().id(), 0x0B);
    EXPECT_EQ(e.frame().count(), 6);
    EXPECT_EQ(Bytes(e.frame().payload().begin(), e.frame().payload().end()), hex("1B 64 00"));
    ++seen;
  });
  EXPECT_EQ(seen, 1);
  EXPECT_TRUE(d.idle());
}

TEST(Decoder, several_frames_in_one_read) {
  const auto run = decode(concat({kSync0, kVel, kSip, kVel}));
  ASSERT_EQ(run.frames().size(), 4U);
  EXPECT_EQ(run.frames()[2], kSip);
  EXPECT_TRUE(run.rejected().empty());
}

TEST(Decoder, frame_split_at_every_byte_boundary) {
  const Bytes stream = concat({kVel, kSip});
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    const Bytes a(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(cut));
    const Bytes b(stream.begin() + static_cast<std::ptrdiff_t>(cut), stream.end());
    const auto run = wp::test::decode_chunks({a, b});
    ASSERT_EQ(run.frames().size(), 2U) << "cut at " << cut;
    EXPECT_EQ(run.frames()[0], kVel);
    EXPECT_EQ(run.frames()[1], kSip);
  }
  std::vector<Bytes> singles;
  for (auto byte : stream) singles.push_back({byte});
  EXPECT_EQ(wp::test::decode_chunks(singles).frames().size(), 2U);
}

TEST(Decoder, decoder_resyncs_after_garbage) {
  const Bytes wms2{'W', 'M', 'S', '2', '\r'};  // ARIA's radio-modem string
  const auto run = decode(concat({wms2, kSync0, Bytes{0x00, 0x13, 0x37}, kVel}));
  ASSERT_EQ(run.frames().size(), 2U);
  const auto rejected = run.rejected();
  ASSERT_EQ(rejected.size(), 2U);
  EXPECT_EQ(rejected[0].cause, RejectCause::kGarbage);
  EXPECT_EQ(rejected[0].bytes, 5U);
  EXPECT_EQ(rejected[1].bytes, 3U);
  EXPECT_EQ(run.counters.bytes(RejectCause::kGarbage), 8U);
  EXPECT_EQ(run.counters.spans(RejectCause::kGarbage), 2U);
  // Events come in input order.
  EXPECT_EQ(run.events[0].kind, wp::DecoderEvent::Kind::kRejected);
  EXPECT_EQ(run.events[1].kind, wp::DecoderEvent::Kind::kFrame);
}

TEST(Decoder, garbage_at_the_end_is_reported_by_finish) {
  const auto run = decode(concat({kVel, Bytes{1, 2, 3}}));
  ASSERT_EQ(run.rejected().size(), 1U);
  EXPECT_EQ(run.rejected()[0].cause, RejectCause::kGarbage);
  EXPECT_EQ(run.rejected()[0].bytes, 3U);
}

TEST(Decoder, bad_header_is_rejected_and_the_next_frame_kept) {
  const auto run = decode(concat({Bytes{0xFA, 0x00}, kVel, Bytes{0xFA, 0xFA}, kSync0}));
  ASSERT_EQ(run.frames().size(), 2U);
  // FA 00; then FA FA FA FB: the two FA not followed by FB make one 2-byte span.
  EXPECT_EQ(run.counters.spans(RejectCause::kBadHeader), 2U);
  EXPECT_EQ(run.counters.bytes(RejectCause::kBadHeader), 4U);
  const auto rejected = run.rejected();
  ASSERT_EQ(rejected.size(), 2U);
  EXPECT_EQ(rejected[0].bytes, 2U);
  EXPECT_EQ(rejected[1].bytes, 2U);
}

TEST(Decoder, adjacent_rejections_of_one_cause_are_one_span) {
  // Every FA FB CC starts a 207-byte candidate whose checksum fails; each is rejected up to the next FA, the
  // last one (no FA inside) whole, which leaves 3 bytes of garbage before the frame.
  Bytes stream;
  for (int i = 0; i < 100; ++i) stream.insert(stream.end(), {0xFA, 0xFB, 0xCC});
  const Bytes filler(wp::kMaxFrameBytes, 0x55);
  const auto run = decode(concat({stream, filler, kVel}));
  ASSERT_EQ(run.events.size(), 3U);
  EXPECT_EQ(run.events[0].cause, RejectCause::kBadChecksum);
  EXPECT_EQ(run.events[0].bytes, 297U + wp::kMaxFrameBytes);
  EXPECT_EQ(run.events[1].cause, RejectCause::kGarbage);
  EXPECT_EQ(run.events[1].bytes, 3U);
  EXPECT_EQ(run.frames()[0], kVel);
  EXPECT_EQ(run.counters.spans(RejectCause::kBadChecksum), 1U);
  EXPECT_EQ(run.counters.bytes(RejectCause::kBadChecksum), 297U + wp::kMaxFrameBytes);
}

TEST(Decoder, rejected_span_is_reported_once_what_follows_it_is_known) {
  Bytes bad = kVel;
  bad.back() ^= 0x01;
  wp::FrameDecoder d;
  std::vector<wp::DecoderEvent::Kind> kinds;
  auto record = [&](const wp::DecoderEvent& e) { kinds.push_back(e.kind); };
  d.feed(bad, record);
  EXPECT_TRUE(kinds.empty());  // a bad frame right after could still join its span
  EXPECT_FALSE(d.idle());
  d.feed(bad, record);
  EXPECT_TRUE(kinds.empty());
  d.feed(kVel, record);
  EXPECT_EQ(kinds, (std::vector{wp::DecoderEvent::Kind::kRejected, wp::DecoderEvent::Kind::kFrame}));
  EXPECT_EQ(d.counters().spans(RejectCause::kBadChecksum), 1U);
  EXPECT_EQ(d.counters().bytes(RejectCause::kBadChecksum), 2 * bad.size());
  d.feed(bad, record);
  d.finish(record);
  EXPECT_EQ(kinds.size(), 3U);
  EXPECT_TRUE(d.idle());
}

TEST(Decoder, count_below_three_is_rejected) {
  for (std::uint8_t count : {std::uint8_t{0}, std::uint8_t{1}, std::uint8_t{2}}) {
    const auto run = decode(concat({Bytes{0xFA, 0xFB, count}, kVel}));
    ASSERT_EQ(run.frames().size(), 1U) << int(count);
    EXPECT_EQ(run.frames()[0], kVel);
    ASSERT_EQ(run.rejected().size(), 1U);
    EXPECT_EQ(run.rejected()[0].cause, RejectCause::kBadCount);
    EXPECT_EQ(run.rejected()[0].bytes, 3U);
  }
}

TEST(Decoder, count_above_204_is_rejected_and_204_accepted) {
  const auto run = decode(concat({Bytes{0xFA, 0xFB, 205}, kVel}));
  EXPECT_EQ(run.counters.spans(RejectCause::kBadCount), 1U);
  ASSERT_EQ(run.frames().size(), 1U);

  Bytes big(wp::kMaxFrameBytes);
  ASSERT_EQ(wp::encode_frame(0x77, Bytes(wp::kMaxPayloadBytes, 0x11), big, wp::kMaxFrameBytes), big.size());
  EXPECT_EQ(big[2], 204);
  const auto ok = decode(big);
  ASSERT_EQ(ok.frames().size(), 1U);
  EXPECT_EQ(ok.frames()[0], big);
}

TEST(Decoder, count_of_FA_rescans_from_that_byte) {
  // FA FB FA: count 250 is bad, and the count byte itself starts the next frame.
  const auto run = decode(concat({Bytes{0xFA, 0xFB}, kVel}));
  ASSERT_EQ(run.frames().size(), 1U);
  EXPECT_EQ(run.frames()[0], kVel);
  ASSERT_EQ(run.rejected().size(), 1U);
  EXPECT_EQ(run.rejected()[0].bytes, 2U);
}

TEST(Decoder, bad_checksum_is_rejected_and_counted) {
  Bytes bad = kVel;
  bad.back() ^= 0x01;
  const auto run = decode(concat({bad, kVel}));
  ASSERT_EQ(run.frames().size(), 1U);
  ASSERT_EQ(run.rejected().size(), 1U);
  EXPECT_EQ(run.rejected()[0].cause, RejectCause::kBadChecksum);
  EXPECT_EQ(run.rejected()[0].bytes, bad.size());
  EXPECT_TRUE(run.rejected()[0].data.empty());
  EXPECT_EQ(run.counters.spans(RejectCause::kBadChecksum), 1U);
  EXPECT_EQ(run.counters.bytes(RejectCause::kBadChecksum), bad.size());
}

TEST(Decoder, truncated_frame_is_reported_at_finish) {
  const Bytes partial(kSip.begin(), kSip.begin() + 10);
  const auto run = decode(concat({kVel, partial}));
  ASSERT_EQ(run.frames().size(), 1U);
  ASSERT_EQ(run.rejected().size(), 1U);
  EXPECT_EQ(run.rejected()[0].cause, RejectCause::kTruncated);
  EXPECT_EQ(run.rejected()[0].bytes, 10U);
}

TEST(Decoder, good_frame_starting_inside_a_bad_one_is_not_lost) {
  // A header announcing 20 bytes swallows a whole VEL frame; the checksum then fails.
  Bytes outer = concat({Bytes{0xFA, 0xFB, 20, 0x55}, kVel});
  while (outer.size() < 23) outer.push_back(0x00);
  const auto run = decode(concat({outer, kSync0}));
  ASSERT_EQ(run.frames().size(), 2U);
  EXPECT_EQ(run.frames()[0], kVel);
  EXPECT_EQ(run.frames()[1], kSync0);
  const auto rejected = run.rejected();
  ASSERT_GE(rejected.size(), 2U);
  EXPECT_EQ(rejected[0].cause, RejectCause::kBadChecksum);
  EXPECT_EQ(rejected[0].bytes, 4U);  // FA FB 14 55, up to the inner FA
  EXPECT_EQ(accounted_bytes(run), outer.size() + kSync0.size());
}

TEST(Decoder, good_frame_inside_a_truncated_one_is_found_at_finish) {
  const auto run = decode(concat({Bytes{0xFA, 0xFB, 100, 0x01}, kVel}));
  ASSERT_EQ(run.frames().size(), 1U);
  EXPECT_EQ(run.frames()[0], kVel);
  EXPECT_EQ(run.counters.spans(RejectCause::kTruncated), 1U);
}

TEST(Decoder, nested_bad_frames_all_rescan) {
  // Bad frame containing a bad header containing a bad count containing a good frame.
  Bytes stream = concat({Bytes{0xFA, 0xFB, 30, 0x01, 0xFA, 0x02, 0xFA, 0xFB, 0x01}, kVel, kSync0});
  while (stream.size() < 33) stream.push_back(0xEE);
  stream = concat({stream, kSync0});
  const auto run = decode(stream);
  ASSERT_EQ(run.frames().size(), 3U);
  EXPECT_EQ(run.frames()[0], kVel);
  EXPECT_EQ(accounted_bytes(run), stream.size());
}

TEST(Decoder, events_partition_random_noise_with_frames) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 200; ++trial) {
    Bytes stream;
    std::size_t planted = 0;
    for (int part = 0; part < 6; ++part) {
      const int noise = byte(rng) % 12;
      for (int i = 0; i < noise; ++i) stream.push_back(static_cast<std::uint8_t>(byte(rng) % 2 ? 0xFA : byte(rng)));
      const Bytes& f = part % 2 ? kVel : kSip;
      stream.insert(stream.end(), f.begin(), f.end());
      ++planted;
    }
    const auto run = decode(stream);
    EXPECT_GE(run.frames().size(), planted) << "trial " << trial;
    EXPECT_EQ(accounted_bytes(run), stream.size()) << "trial " << trial;
    EXPECT_EQ(run.counters.frame_bytes + run.counters.total_rejected_bytes(), stream.size());
  }
}

TEST(Decoder, reject_cause_names_are_snake_case) {
  EXPECT_STREQ(wp::reject_cause_name(RejectCause::kGarbage), "garbage");
  EXPECT_STREQ(wp::reject_cause_name(RejectCause::kBadHeader), "bad_header");
  EXPECT_STREQ(wp::reject_cause_name(RejectCause::kBadCount), "bad_count");
  EXPECT_STREQ(wp::reject_cause_name(RejectCause::kBadChecksum), "bad_checksum");
  EXPECT_STREQ(wp::reject_cause_name(RejectCause::kTruncated), "truncated");
  EXPECT_STREQ(wp::reject_cause_name(RejectCause::kTimedOut), "timed_out");
}

// A live link's inter-byte timeout: the candidate a corrupted count byte opened is dropped, what it swallowed is
// decoded, and the decoder goes on as if nothing had happened.
TEST(Decoder, time_out_abandons_the_frame_in_progress_finds_what_it_swallowed_and_goes_on) {
  wp::FrameDecoder d;
  std::vector<wp::DecoderEvent::Kind> kinds;
  std::vector<Bytes> frames;
  std::vector<RejectCause> causes;
  const auto on = [&](const wp::DecoderEvent& e) {
    kinds.push_back(e.kind);
    if (e.kind == wp::DecoderEvent::Kind::kFrame) frames.emplace_back(e.data.begin(), e.data.end());
    if (e.kind == wp::DecoderEvent::Kind::kRejected) causes.push_back(e.cause);
  };
  d.feed(concat({Bytes{0xFA, 0xFB, 0xC6, 0x0B, 0x3B, 40, 0}, kVel}), on);  // count 198: the VEL is inside it
  EXPECT_TRUE(frames.empty());
  EXPECT_FALSE(d.idle());
  d.time_out(on);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0], kVel);
  ASSERT_EQ(causes.size(), 1U);
  EXPECT_EQ(causes[0], RejectCause::kTimedOut);
  EXPECT_TRUE(d.idle());
  EXPECT_EQ(d.counters().spans(RejectCause::kTimedOut), 1U);
  EXPECT_EQ(d.counters().bytes(RejectCause::kTimedOut), 7U);
  EXPECT_EQ(d.counters().spans(RejectCause::kTruncated), 0U);
  // Decoding goes on: frames after it, split anyhow, and a timeout with nothing in progress reports nothing.
  d.feed(Bytes(kSip.begin(), kSip.begin() + 5), on);
  d.feed(Bytes(kSip.begin() + 5, kSip.end()), on);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(frames[1], kSip);
  const std::size_t events = kinds.size();
  d.time_out(on);
  EXPECT_EQ(kinds.size(), events);
  EXPECT_EQ(d.counters().frames, 2U);
}

}  // namespace
