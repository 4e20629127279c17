// cortex_m::RingBuffer: single-producer single-consumer byte queue between an ISR and the main loop.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace wmaze::firmware::cortex_m {

// Capacity must be a power of two; one side only pushes, the other only pops.
//
// Why signal fences suffice: the ISR and the main loop run on the one core of a Cortex-M3, so to the C++ memory
// model an interrupt is a signal handler on the same thread, and the ordering that matters is the compiler's. The
// release fence keeps the byte's store to data_ before the index store that hands the slot over, the acquire fence
// keeps the read of data_ after the index load that saw it (and a slot's read before the index that frees it). A
// single core observes its own loads and stores in program order, interrupted or not, so the hardware needs no DMB
// (std::atomic's release/acquire stores and loads would emit one each). The indices are lock-free 32-bit atomics,
// a plain LDR/STR when relaxed: neither side reads a torn value or one the compiler kept in a register.
template <std::size_t Capacity>
class RingBuffer {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

 public:
  // Inlined as the volatile version was: -Os would otherwise call out for each byte, in the ISR too.
  [[gnu::always_inline]] bool push(std::uint8_t byte) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_relaxed) == Capacity) return false;
    std::atomic_signal_fence(std::memory_order_acquire);  // the consumer has read the slot before freeing it
    data_[head & (Capacity - 1)] = byte;
    std::atomic_signal_fence(std::memory_order_release);  // the byte is in place before the index publishes it
    head_.store(head + 1, std::memory_order_relaxed);
    return true;
  }
  [[gnu::always_inline]] bool pop(std::uint8_t& byte) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_relaxed) == tail) return false;
    std::atomic_signal_fence(std::memory_order_acquire);  // read the byte only after the index that published it
    byte = data_[tail & (Capacity - 1)];
    std::atomic_signal_fence(std::memory_order_release);  // the byte is read before the index frees its slot
    tail_.store(tail + 1, std::memory_order_relaxed);
    return true;
  }
  [[gnu::always_inline]] bool empty() const {
    return head_.load(std::memory_order_relaxed) == tail_.load(std::memory_order_relaxed);
  }
  [[gnu::always_inline]] std::size_t free_space() const {
    return Capacity - (head_.load(std::memory_order_relaxed) - tail_.load(std::memory_order_relaxed));
  }

 private:
  std::array<std::uint8_t, Capacity> data_{};
  std::atomic<std::uint32_t> head_{0};  // written by the producer only
  std::atomic<std::uint32_t> tail_{0};  // written by the consumer only
};

}  // namespace wmaze::firmware::cortex_m
