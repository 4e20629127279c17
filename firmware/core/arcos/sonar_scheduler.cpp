// arcos::SonarScheduler: per array one ping per sonar cycle, round-robin over its enabled discs of the polling
// sequence. A P3-DX fires its front and rear arrays together, so each disc of a full ring is read every 8 cycles
// (320 ms at the default 40 ms); the HAL has one transducer in flight, so here the rear array fires half a cycle
// after the front one: the same rate, and each echo has half a cycle (docs/arcos.md §5.3).
#include "firmware/core/arcos/sonar_scheduler.hpp"

namespace wmaze::firmware::arcos {

SonarScheduler::SonarScheduler(hal::Sonar& sonar) : sonar_(&sonar) { restore_default_polling(); }

void SonarScheduler::restore_default_polling() {
  const std::uint8_t discs = sonar_->discs() < kMaxDiscs ? sonar_->discs() : kMaxDiscs;
  for (std::uint8_t i = 0; i < discs; ++i) order_[i] = i;
  order_count_ = discs;
  next_.fill(0);
}

std::size_t SonarScheduler::set_polling(std::span<const std::uint8_t> sonar_numbers) {
  order_count_ = 0;
  for (const std::uint8_t number : sonar_numbers) {
    if (number == 0 || number > sonar_->discs() || number > kMaxDiscs || order_count_ == kMaxDiscs) continue;
    order_[order_count_++] = static_cast<std::uint8_t>(number - 1);
  }
  next_.fill(0);
  return order_count_;
}

void SonarScheduler::enable_arrays(std::uint8_t array_mask, bool on) {
  enabled_arrays_ = on ? static_cast<std::uint8_t>(enabled_arrays_ | array_mask)
                       : static_cast<std::uint8_t>(enabled_arrays_ & ~array_mask);
}

void SonarScheduler::record(const hal::SonarEcho& echo) {
  for (std::size_t i = 0; i < fresh_count_; ++i) {
    if (fresh_[i].disc == echo.disc) {
      // Keep one reading per disc: the newest, moved to the end so the list stays in arrival order.
      for (std::size_t j = i; j + 1 < fresh_count_; ++j) fresh_[j] = fresh_[j + 1];
      fresh_[fresh_count_ - 1] = echo;
      return;
    }
  }
  if (fresh_count_ < fresh_.size()) fresh_[fresh_count_++] = echo;
}

bool SonarScheduler::fire_next(std::size_t array) {
  std::size_t& next = next_[array];
  for (std::size_t tries = 0; tries < order_count_; ++tries) {
    const std::uint8_t disc = order_[next];
    next = (next + 1) % order_count_;
    if (disc / 8 == array && disc_enabled(disc)) {
      sonar_->fire(disc);
      return true;
    }
  }
  return false;
}

void SonarScheduler::tick(std::uint32_t now_ms) {
  if (!started_) {
    started_ = true;
    cycle_start_ms_ = now_ms;
    slot_ = 0;
  }
  // Up to one echo per array can be in flight.
  hal::SonarEcho echo;
  for (std::size_t i = 0; i < kArrays && sonar_->collect(echo); ++i) {
    if (disc_enabled(echo.disc)) record(echo);
  }
  // Slot 0 (front) at the cycle's start, slot 1 (rear) half a cycle later.
  const std::uint32_t due_ms = cycle_start_ms_ + (slot_ == 0 ? 0u : cycle_ms_ / 2u);
  if (static_cast<std::int32_t>(now_ms - due_ms) < 0) return;
  const std::size_t array = slot_;
  if (++slot_ == kArrays) {
    slot_ = 0;
    cycle_start_ms_ += cycle_ms_;
    if (static_cast<std::int32_t>(now_ms - cycle_start_ms_) >= 0) cycle_start_ms_ = now_ms + cycle_ms_;  // fell behind
  }
  if (enabled_arrays_ == 0 || order_count_ == 0) return;
  fire_next(array);
}

}  // namespace wmaze::firmware::arcos
