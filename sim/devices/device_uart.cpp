// sim::DeviceUart: faults are applied to bytes as they cross, so the cores' decoders see exactly what a noisy line gives.
#include "sim/devices/device_uart.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "cli/numbers.hpp"

namespace wmaze::sim {

void set_fault(FaultRates& rates, std::string_view key, std::string_view value) {
  constexpr cli::Bounds kRate{0.0, 1.0};
  if (key == "drop") rates.drop = cli::real_in(key, value, kRate);
  else if (key == "corrupt") rates.corrupt = cli::real_in(key, value, kRate);
  else if (key == "delay") rates.delay = cli::real_in(key, value, kRate);
  else if (key == "delay_ms") rates.delay_ms = static_cast<std::uint32_t>(cli::whole_in(key, value, {0, 60000}));
  else throw std::invalid_argument("unknown fault '" + std::string(key) + "' (drop, corrupt, delay, delay_ms)");
}

std::size_t DeviceUart::mangle(std::span<std::uint8_t> bytes, world::Rng& rng) {
  if (!rates_.any()) return bytes.size();
  std::size_t n = 0;
  for (std::uint8_t b : bytes) {
    if (chance(rates_.drop, rng)) {
      ++counters_.dropped;
      continue;
    }
    if (chance(rates_.corrupt, rng)) {
      b = static_cast<std::uint8_t>(b ^ (1u << rng.below(8)));
      ++counters_.corrupted;
    }
    bytes[n++] = b;
  }
  return n;
}

std::size_t DeviceUart::do_read(std::span<std::uint8_t> out) {
  if (lockstep_) {
    std::size_t n = 0;
    for (; n < out.size() && !in_queue_.empty(); ++n) {
      out[n] = in_queue_.front();
      in_queue_.pop_front();
    }
    return mangle(out.first(n), rng_in_);
  }
  if (transport_ == nullptr || !readable_) return 0;
  const std::size_t n = transport_->read(out);
  if (n == 0) readable_ = false;
  bytes_in_ += n;
  return mangle(out.first(n), rng_in_);
}

void DeviceUart::prefetch() {
  if (transport_ == nullptr) return;
  std::array<std::uint8_t, 512> buf{};
  for (;;) {
    const std::size_t n = transport_->read(buf);
    if (n == 0) return;
    bytes_in_ += n;
    in_queue_.insert(in_queue_.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  }
}

void DeviceUart::put(std::span<const std::uint8_t> bytes) {
  if (corked_) {
    cork_.insert(cork_.end(), bytes.begin(), bytes.end());
    return;
  }
  bytes_sent_ += bytes.size();
  bytes_delivered_ += transport_->write(bytes);
}

void DeviceUart::uncork() {
  corked_ = false;
  if (cork_.empty()) return;
  if (transport_ != nullptr) put(cork_);
  cork_.clear();
}

void DeviceUart::flush_delayed() {
  if (held_out_.empty()) return;
  std::array<std::uint8_t, 256> chunk{};
  std::size_t n = 0;
  while (!held_out_.empty() && static_cast<std::int32_t>(now_ms_ - held_out_.front().release_ms) >= 0 &&
         n < chunk.size()) {
    chunk[n++] = held_out_.front().byte;
    held_out_.pop_front();
  }
  if (n > 0 && transport_ != nullptr) put(std::span<const std::uint8_t>(chunk.data(), n));
}

std::size_t DeviceUart::do_write(std::span<const std::uint8_t> bytes) {
  bytes_out_ += bytes.size();
  ++writes_;
  if (transport_ == nullptr) return bytes.size();  // no client: the line is open, the bytes go nowhere
  if (!rates_.any()) {
    put(bytes);
    return bytes.size();
  }
  std::array<std::uint8_t, 512> buf{};
  std::size_t done = 0;
  while (done < bytes.size()) {
    const std::size_t take = std::min(buf.size(), bytes.size() - done);
    for (std::size_t i = 0; i < take; ++i) buf[i] = bytes[done + i];
    const std::size_t n = mangle(std::span(buf.data(), take), rng_);
    std::size_t direct = 0;  // bytes buf[0..direct) go out now, in one write
    for (std::size_t i = 0; i < n; ++i) {
      // Once one byte is held back, every later byte queues behind it (a line keeps byte order).
      if (held_out_.empty() && !chance(rates_.delay, rng_)) {
        buf[direct++] = buf[i];
      } else {
        if (held_out_.empty()) ++counters_.delayed;
        held_out_.push_back({held_out_.empty() ? now_ms_ + rates_.delay_ms : held_out_.back().release_ms, buf[i]});
      }
    }
    if (direct > 0) put(std::span<const std::uint8_t>(buf.data(), direct));
    done += take;
  }
  return bytes.size();
}

}  // namespace wmaze::sim
