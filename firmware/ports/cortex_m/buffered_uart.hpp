// cortex_m::BufferedUart: the hal::Uart of a bare-metal port: ring buffers filled/drained by the UART interrupt.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/hal/uart.hpp"
#include "firmware/ports/cortex_m/cortex_m.hpp"
#include "firmware/ports/cortex_m/ring_buffer.hpp"

namespace wmaze::firmware::cortex_m {

// Device: a static class of the board with
//   static bool rx_ready(); static std::uint8_t rx_byte(); static bool tx_ready(); static void tx_byte(std::uint8_t);
//   static void tx_interrupt(bool on);
// (compile-time wiring, as modm does it). on_irq() is called from the UART's interrupt handler.
template <typename Device, std::size_t RxBytes, std::size_t TxBytes>
class BufferedUart final : public hal::Uart {
 public:
  using Registers = Device;
  constexpr BufferedUart() = default;

  void on_irq() {
    while (Device::rx_ready()) {
      if (!rx_.push(Device::rx_byte())) {
        // Only the ISR writes it, so a load and a store (no read-modify-write) count every overrun.
        overruns_.store(overruns_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      }
    }
    pump();
  }

 private:
  // Moves queued bytes into the transmitter while it has room; the TX interrupt continues when it runs out.
  void pump() {
    std::uint8_t byte = 0;
    while (Device::tx_ready() && !tx_.empty()) {
      tx_.pop(byte);
      Device::tx_byte(byte);
    }
    Device::tx_interrupt(!tx_.empty());
  }

  std::size_t do_read(std::span<std::uint8_t> out) override {
    std::size_t n = 0;
    while (n < out.size() && rx_.pop(out[n])) ++n;
    return n;
  }
  std::size_t do_write(std::span<const std::uint8_t> bytes) override {
    // All or nothing, so a frame never goes out truncated.
    if (tx_.free_space() < bytes.size()) {
      overflows_ += static_cast<std::uint32_t>(bytes.size());
      return 0;
    }
    for (const std::uint8_t b : bytes) tx_.push(b);
    const CriticalSection lock;
    pump();
    return bytes.size();
  }
  std::uint32_t do_dropped() const override { return overruns_.load(std::memory_order_relaxed) + overflows_; }

  RingBuffer<RxBytes> rx_;
  RingBuffer<TxBytes> tx_;
  std::atomic<std::uint32_t> overruns_{0};  // ISR: counts alone, nothing is published through it (relaxed)
  std::uint32_t overflows_ = 0;            // main loop only
};

}  // namespace wmaze::firmware::cortex_m
