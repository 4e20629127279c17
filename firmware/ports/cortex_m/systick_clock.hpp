// cortex_m::SysTickClock: hal::Clock counting SysTick interrupts (1 ms), idle = wfi.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/hal/clock.hpp"
#include "firmware/ports/cortex_m/cortex_m.hpp"

namespace wmaze::firmware::cortex_m {

class SysTickClock final : public hal::Clock {
 public:
  constexpr SysTickClock() = default;
  // Only the ISR writes it: a load and a store; nothing else is published through it, so relaxed is enough.
  void on_tick() { ms_.store(ms_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }

 private:
  std::uint32_t do_now_ms() const override { return ms_.load(std::memory_order_relaxed); }
  void do_idle() override { wfi(); }
  std::atomic<std::uint32_t> ms_{0};
};

}  // namespace wmaze::firmware::cortex_m
