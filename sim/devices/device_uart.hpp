// sim::DeviceUart: the hal::Uart a device core sees: forwards to the current transport (pty or TCP client)
// and injects faults on demand (drop, corrupt or delay bytes at a rate, both directions), from a seeded stream.
#pragma once

#include <cstdint>
#include <deque>
#include <span>
#include <string_view>
#include <vector>

#include "firmware/hal/uart.hpp"
#include "sim/world/rng.hpp"

namespace wmaze::sim {

struct FaultRates {
  double drop = 0.0;     // probability that a byte is lost
  double corrupt = 0.0;  // probability that a byte has one bit flipped
  double delay = 0.0;    // probability that a byte (and so all after it) is held back delay_ms
  std::uint32_t delay_ms = 50;
  [[nodiscard]] bool any() const { return drop > 0.0 || corrupt > 0.0 || delay > 0.0; }
};

// Sets one fault from KEY=VALUE text, as --fault and the control socket give it: drop, corrupt and delay are
// probabilities in [0, 1], delay_ms whole milliseconds up to 60000. Throws std::invalid_argument naming the key.
void set_fault(FaultRates& rates, std::string_view key, std::string_view value);

struct FaultCounters {
  std::uint64_t dropped = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t delayed = 0;
};

class DeviceUart final : public hal::Uart {
 public:
  // One seeded stream per direction, so which bytes are hit does not depend on how reads and writes interleave.
  explicit DeviceUart(std::uint64_t fault_seed) : rng_(fault_seed), rng_in_(fault_seed ^ 0x9E3779B97F4A7C15ull) {}

  // nullptr: no client transport (bytes written are discarded, nothing is read).
  void set_transport(hal::Uart* transport) { transport_ = transport; }
  [[nodiscard]] hal::Uart* transport() const { return transport_; }
  void set_faults(const FaultRates& rates) { rates_ = rates; }
  [[nodiscard]] const FaultRates& faults() const { return rates_; }
  [[nodiscard]] const FaultCounters& fault_counters() const { return counters_; }
  // Virtual time, for delayed bytes.
  void set_now(std::uint32_t now_ms) { now_ms_ = now_ms; }
  // Hint from the simulator's poll(): skip the read system call when the transport has nothing.
  void set_readable(bool readable) { readable_ = readable; }
  [[nodiscard]] bool readable() const { return readable_; }
  [[nodiscard]] std::uint64_t bytes_out() const { return bytes_out_; }
  // Bytes handed to the transport (bytes_out less those dropped or still held back by a delay fault): what the
  // client can read, so what the max-speed clock waits for.
  [[nodiscard]] std::uint64_t bytes_sent() const { return bytes_sent_; }
  [[nodiscard]] std::uint64_t bytes_in() const { return bytes_in_; }
  // Writes the device made: the firmware's links write one frame a call, so its frames sent.
  [[nodiscard]] std::uint64_t writes() const { return writes_; }
  // Writes whose release time has come (delayed bytes); called every tick.
  void flush_delayed();

  // Lockstep (docs/sil.md): the clock moves only once the client has read every byte the transport accepted and
  // the device holds every byte the client wrote. Both need the transport's own counts, and the input must be
  // taken off the transport at a moment of the clock's choosing, not by the core in the middle of a tick.
  // While lockstepped, the core reads only what prefetch() moved into the input queue.
  void set_lockstep(bool on) { lockstep_ = on; }
  // Moves everything the transport has into the input queue (counted in bytes_in, faults not yet applied).
  void prefetch();
  // Bytes the transport accepted for the client (what it can read, once the kernel passed them on).
  [[nodiscard]] std::uint64_t bytes_delivered() const { return bytes_delivered_; }
  // A corked port keeps what the core writes until uncork(): a tick's output on two links goes out one link
  // at a time, so the client sees the two in one order, whatever its kernel and scheduler do.
  void cork() { corked_ = true; }
  void uncork();
  [[nodiscard]] bool has_corked_output() const { return !cork_.empty(); }

 private:
  std::size_t do_read(std::span<std::uint8_t> out) override;
  std::size_t do_write(std::span<const std::uint8_t> bytes) override;
  std::uint32_t do_dropped() const override { return transport_ ? transport_->dropped() : 0; }

  // Applies drop/corrupt to bytes in place; returns the new length.
  std::size_t mangle(std::span<std::uint8_t> bytes, world::Rng& rng);
  static bool chance(double p, world::Rng& rng) { return p > 0.0 && rng.uniform() < p; }

  hal::Uart* transport_ = nullptr;
  FaultRates rates_{};
  FaultCounters counters_{};
  world::Rng rng_;     // device -> client (and delays)
  world::Rng rng_in_;  // client -> device
  std::uint32_t now_ms_ = 0;
  bool readable_ = true;
  struct Held {
    std::uint32_t release_ms;
    std::uint8_t byte;
  };
  std::deque<Held> held_out_;
  std::uint64_t bytes_out_ = 0;
  std::uint64_t writes_ = 0;
  std::uint64_t bytes_sent_ = 0;
  std::uint64_t bytes_in_ = 0;
  std::uint64_t bytes_delivered_ = 0;
  bool lockstep_ = false;
  std::deque<std::uint8_t> in_queue_;  // prefetched, not yet read by the core
  bool corked_ = false;
  std::vector<std::uint8_t> cork_;

  // Hands bytes to the transport (or to the cork).
  void put(std::span<const std::uint8_t> bytes);
};

}  // namespace wmaze::sim
