// Decode throughput of protocol/ (MB/s via SetBytesProcessed): a realistic SIP stream, clean and with line garbage;
// random bytes beside adversarial ones for the resynchronisation.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "wmaze/protocol/protocol.hpp"

namespace wp = wmaze::protocol;

namespace {

// One minute of a P3-DX at 10 Hz: SIPs with 0-8 new sonar readings, an ENCODER packet after each SIP.
// garbage_per_mille: chance per frame boundary of a burst of noise (a third of it 0xFA bytes).
std::vector<std::uint8_t> sip_stream(int garbage_per_mille, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::uint8_t> out;
  std::uint8_t buf[wp::kMaxFrameBytes];
  auto noise = [&] {
    if (static_cast<int>(rng() % 1000) >= garbage_per_mille) return;
    const int n = 1 + static_cast<int>(rng() % 24);
    for (int i = 0; i < n; ++i) out.push_back(rng() % 3 == 0 ? 0xFA : static_cast<std::uint8_t>(rng()));
  };
  for (int cycle = 0; cycle < 600; ++cycle) {
    wp::StandardSip sip;
    sip.moving = cycle % 50 != 0;
    sip.x_pos = (cycle * 30) & 0x7FFF;
    sip.y_pos = (cycle * 7) & 0x7FFF;
    sip.th_pos = (cycle * 11) % 2048;
    sip.left_vel = 300;
    sip.right_vel = 320;
    sip.battery = 130;
    sip.flags = 0x1F;
    sip.sonar_count = rng() % 9;
    for (std::size_t i = 0; i < sip.sonar_count; ++i)
      sip.sonar[i] = {static_cast<std::uint8_t>(rng() % 16), static_cast<std::uint16_t>(200 + rng() % 4800)};
    sip.dig_in = 0xFF;
    sip.battery_x10 = 130;
    sip.rot_vel = 15;
    sip.optional_fields = 4;
    std::size_t n = wp::encode_sip(sip, buf);
    out.insert(out.end(), buf, buf + n);
    noise();
    n = wp::encode_encoder({cycle * 1000LL, cycle * 1010LL}, buf);
    out.insert(out.end(), buf, buf + n);
    noise();
  }
  return out;
}

void frame_decoder(benchmark::State& state, int garbage_per_mille) {
  const auto stream = sip_stream(garbage_per_mille, 42);
  std::size_t frames = 0;
  for (auto _ : state) {
    wp::FrameDecoder decoder;
    decoder.feed(std::span<const std::uint8_t>(stream), [&](const wp::DecoderEvent& e) {
      if (e.kind == wp::DecoderEvent::Kind::kFrame) ++frames;
    });
    decoder.finish([](const wp::DecoderEvent&) {});
    benchmark::DoNotOptimize(frames);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(stream.size()));
  state.counters["stream_bytes"] = static_cast<double>(stream.size());
}

// Framing plus the message layer: every SIP and ENCODER decoded into its struct.
void frame_and_sip_decoder(benchmark::State& state, int garbage_per_mille) {
  const auto stream = sip_stream(garbage_per_mille, 42);
  std::int64_t sum = 0;
  for (auto _ : state) {
    wp::FrameDecoder decoder;
    wp::StandardSip sip;
    wp::EncoderPacket enc;
    decoder.feed(std::span<const std::uint8_t>(stream), [&](const wp::DecoderEvent& e) {
      if (e.kind != wp::DecoderEvent::Kind::kFrame) return;
      if (wp::decode_sip(e.frame(), sip) == wp::DecodeStatus::kOk) sum += sip.x_pos;
      else if (wp::decode_encoder(e.frame(), enc) == wp::DecodeStatus::kOk) sum += enc.left;
    });
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(stream.size()));
}

// Resynchronisation: random bytes beside inputs built to make a rescanning decoder re-read every byte many
// times: with a header FA FB CC (the largest count, 204) every three bytes, each byte lies inside 69 candidate frames.
std::vector<std::uint8_t> random_bytes(std::size_t n) {
  std::mt19937_64 rng(7);
  std::vector<std::uint8_t> out(n);
  for (auto& b : out) b = static_cast<std::uint8_t>(rng());
  return out;
}

std::vector<std::uint8_t> repeated(std::initializer_list<std::uint8_t> unit, std::size_t n) {
  std::vector<std::uint8_t> out;
  while (out.size() + unit.size() <= n) out.insert(out.end(), unit);
  return out;
}

// A maximal header, then FA bytes to the end of its frame: every one a candidate.
std::vector<std::uint8_t> max_headers_full_of_fa(std::size_t n) {
  std::vector<std::uint8_t> out;
  while (out.size() + wp::kMaxFrameBytes <= n) {
    out.insert(out.end(), {wp::kSync1, wp::kSync2, static_cast<std::uint8_t>(wp::kMaxCount)});
    out.insert(out.end(), wp::kMaxCount, wp::kSync1);
  }
  return out;
}

constexpr std::size_t kResyncBytes = 1 << 20;

void decoder_resync(benchmark::State& state, std::vector<std::uint8_t> (*make)()) {
  const auto input = make();
  std::size_t events = 0;
  for (auto _ : state) {
    wp::FrameDecoder decoder;
    auto count = [&](const wp::DecoderEvent& e) { events += e.bytes; };
    decoder.feed(std::span<const std::uint8_t>(input), count);
    decoder.finish(count);
    benchmark::DoNotOptimize(events);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(input.size()));
}

std::vector<std::uint8_t> random_input() { return random_bytes(kResyncBytes); }
std::vector<std::uint8_t> repeated_fafbcc() { return repeated({0xFA, 0xFB, 0xCC}, kResyncBytes); }
std::vector<std::uint8_t> repeated_fafb() { return repeated({0xFA, 0xFB}, kResyncBytes); }
std::vector<std::uint8_t> max_headers_with_fa() { return max_headers_full_of_fa(kResyncBytes); }

BENCHMARK_CAPTURE(decoder_resync, random_bytes, random_input);
BENCHMARK_CAPTURE(decoder_resync, repeated_FAFBCC, repeated_fafbcc);
BENCHMARK_CAPTURE(decoder_resync, repeated_FAFB, repeated_fafb);
BENCHMARK_CAPTURE(decoder_resync, max_headers_full_of_FA, max_headers_with_fa);

BENCHMARK_CAPTURE(frame_decoder, clean_sip_stream, 0);
BENCHMARK_CAPTURE(frame_decoder, sip_stream_with_garbage, 300);
BENCHMARK_CAPTURE(frame_and_sip_decoder, clean_sip_stream, 0);
BENCHMARK_CAPTURE(frame_and_sip_decoder, sip_stream_with_garbage, 300);

}  // namespace

BENCHMARK_MAIN();
