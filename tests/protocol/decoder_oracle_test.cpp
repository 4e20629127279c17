// The frame decoder against the rescanning decoder it replaced: the same events (the oracle's adjacent rejected
// spans of one cause joined), at the same byte, with the same bytes and counters, on random, adversarial and
// fuzz-corpus input fed whole, in chunks and byte by byte.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "rescanning_decoder.hpp"
#include "wmaze/protocol/frame.hpp"
#include "wmaze/protocol/frame_decoder.hpp"

namespace wp = wmaze::protocol;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<std::uint8_t>;
using Kind = wp::DecoderEvent::Kind;

struct Seen {
  Kind kind;
  wp::RejectCause cause;
  std::size_t bytes;
  Bytes data;       // a frame's bytes
  std::size_t fed;  // bytes fed when the event came
  bool operator==(const Seen&) const = default;
};

struct Trace {
  std::vector<Seen> events;
  wp::DecoderCounters counters;
  bool idle_after_finish = false;
};

// Feeds `input` in chunks, handing each event to `on_event(event, fed)`.
template <typename Decoder, typename OnEvent>
Decoder run(const Bytes& input, std::size_t chunk, OnEvent&& on_event) {
  Decoder d;
  std::size_t fed = 0;
  auto record = [&](const wp::DecoderEvent& e) { on_event(e, fed); };
  for (std::size_t i = 0; i < input.size(); i += chunk) {
    const std::size_t n = std::min(chunk, input.size() - i);
    fed = i + n;
    d.feed(std::span<const std::uint8_t>(input.data() + i, n), record);
  }
  d.finish(record);
  return d;
}

Seen seen(const wp::DecoderEvent& e, std::size_t fed) {
  const Bytes data = e.kind == Kind::kFrame ? Bytes(e.data.begin(), e.data.end()) : Bytes{};
  return {e.kind, e.cause, e.bytes, data, fed};
}

Trace trace(const Bytes& input, std::size_t chunk) {
  Trace t;
  const auto d = run<wp::FrameDecoder>(input, chunk, [&](const wp::DecoderEvent& e, std::size_t fed) {
    EXPECT_TRUE(e.kind == Kind::kFrame || e.data.empty()) << "a rejected span comes without bytes";
    t.events.push_back(seen(e, fed));
  });
  t.counters = d.counters();
  t.idle_after_finish = d.idle();
  return t;
}

// The oracle's events with adjacent rejected spans of one cause joined, each joined span reported just before
// the event after it (or at the end), and the counters that go with them.
Trace oracle_trace(const Bytes& input, std::size_t chunk) {
  Trace t;
  std::optional<Seen> pending;
  auto flush = [&](std::size_t fed) {
    if (!pending) return;
    pending->fed = fed;
    t.events.push_back(*pending);
    ++t.counters.rejected_spans[static_cast<std::size_t>(pending->cause)];
    pending.reset();
  };
  std::size_t last_fed = 0;
  const auto d = run<wp::test::RescanningDecoder>(input, chunk, [&](const wp::DecoderEvent& e, std::size_t fed) {
    last_fed = fed;
    if (e.kind == Kind::kRejected && pending && pending->cause == e.cause) {
      pending->bytes += e.bytes;
      return;
    }
    flush(fed);
    if (e.kind == Kind::kRejected) pending = seen(e, fed);
    else t.events.push_back(seen(e, fed));
  });
  flush(last_fed);
  t.counters.frames = d.counters().frames;
  t.counters.frame_bytes = d.counters().frame_bytes;
  t.counters.rejected_bytes = d.counters().rejected_bytes;
  t.idle_after_finish = d.idle();
  return t;
}

void expect_same(const Bytes& input, const std::string& what) {
  for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, input.size() + 1}) {
    const Trace oracle = oracle_trace(input, chunk);
    const Trace now = trace(input, chunk);
    ASSERT_EQ(now.events.size(), oracle.events.size()) << what << ", chunk " << chunk;
    for (std::size_t i = 0; i < now.events.size(); ++i) {
      ASSERT_TRUE(now.events[i] == oracle.events[i]) << what << ", chunk " << chunk << ", event " << i;
    }
    EXPECT_EQ(now.counters.frames, oracle.counters.frames) << what;
    EXPECT_EQ(now.counters.frame_bytes, oracle.counters.frame_bytes) << what;
    EXPECT_EQ(now.counters.rejected_spans, oracle.counters.rejected_spans) << what;
    EXPECT_EQ(now.counters.rejected_bytes, oracle.counters.rejected_bytes) << what;
    EXPECT_TRUE(now.idle_after_finish) << what;
  }
}

// Bytes drawn mostly from the ones that steer the decoder (FA, FB, small and maximal counts, checksum-ish pairs),
// with real frames planted in between, so every path through the state machine comes up.
Bytes steering_bytes(std::mt19937_64& rng, std::size_t n) {
  static const std::uint8_t kPicks[] = {0xFA, 0xFA, 0xFA, 0xFB, 0xFB, 0x03, 0x04, 0x06, 0xCC, 0xCD, 0x00, 0x01, 0x02};
  Bytes out;
  std::uint8_t frame[wp::kMaxFrameBytes];
  while (out.size() < n) {
    const std::uint64_t r = rng() % 100;
    if (r < 60) {
      out.push_back(kPicks[rng() % std::size(kPicks)]);
    } else if (r < 90) {
      out.push_back(static_cast<std::uint8_t>(rng()));
    } else {
      Bytes payload(rng() % 40);
      for (auto& b : payload) b = rng() % 3 == 0 ? 0xFA : static_cast<std::uint8_t>(rng());
      const std::size_t len = wp::encode_frame(static_cast<std::uint8_t>(rng()), payload, frame);
      out.insert(out.end(), frame, frame + len);
    }
  }
  return out;
}

TEST(DecoderOracle, random_and_steering_bytes_give_the_rescanning_decoders_events) {
  std::mt19937_64 rng(20081);
  for (int trial = 0; trial < 300; ++trial) {
    Bytes input = steering_bytes(rng, 1 + rng() % 700);
    expect_same(input, "steering trial " + std::to_string(trial));
    for (auto& b : input) b = static_cast<std::uint8_t>(rng());
    expect_same(input, "random trial " + std::to_string(trial));
  }
}

TEST(DecoderOracle, adversarial_headers_give_the_rescanning_decoders_events) {
  auto repeated = [](Bytes unit, std::size_t n) {
    Bytes out;
    while (out.size() + unit.size() <= n) out.insert(out.end(), unit.begin(), unit.end());
    return out;
  };
  expect_same(repeated({0xFA, 0xFB, 0xCC}, 3000), "FA FB CC repeated");
  expect_same(repeated({0xFA, 0xFB, 0xCC}, 3001), "FA FB CC repeated, one byte over");
  expect_same(repeated({0xFA, 0xFB}, 2000), "FA FB repeated");
  expect_same(repeated({0xFA}, 500), "FA repeated");
  Bytes max_header_then_fa(603, 0xFA);
  max_header_then_fa[1] = 0xFB;
  max_header_then_fa[2] = 0xCC;
  expect_same(max_header_then_fa, "a maximal header, then FA bytes");
  // A good frame right after a maximal header, and one that starts at every offset inside it.
  Bytes good(wp::kMaxFrameBytes);
  good.resize(wp::encode_frame(0x20, Bytes(30, 0xFA), good, wp::kMaxFrameBytes));
  for (std::size_t at = 0; at < 210; at += 13) {
    Bytes input(3 + at, 0x55);
    input[0] = 0xFA;
    input[1] = 0xFB;
    input[2] = 0xCC;
    input.insert(input.end(), good.begin(), good.end());
    expect_same(input, "good frame at " + std::to_string(at));
  }
}

TEST(DecoderOracle, the_fuzz_corpus_gives_the_rescanning_decoders_events) {
  std::size_t files = 0;
  for (const char* dir : {"corpus/frame_decoder", "regressions/frame_decoder"}) {
    const fs::path root = fs::path(WMAZE_FUZZ_DIR) / dir;
    if (!fs::exists(root)) continue;
    for (const auto& file : fs::directory_iterator(root)) {
      std::ifstream in(file.path(), std::ios::binary);
      const Bytes data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      expect_same(data, file.path().string());
      ++files;
    }
  }
  EXPECT_GE(files, 20U);
}

}  // namespace
