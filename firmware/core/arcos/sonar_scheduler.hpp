// arcos::SonarScheduler: fires each array's discs in the POLLING order, one per array every SONARCYCLE ms (the
// arrays half a cycle apart), and keeps the new readings.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "firmware/hal/sonar.hpp"

namespace wmaze::firmware::arcos {

class SonarScheduler {
 public:
  static constexpr std::uint8_t kMaxDiscs = 16;

  explicit SonarScheduler(hal::Sonar& sonar);

  // POLLING: sonar numbers 1..16 in firing order (ARCOS numbering); an empty sequence disables all.
  // Numbers outside 1..discs() are skipped. Returns how many were accepted.
  std::size_t set_polling(std::span<const std::uint8_t> sonar_numbers);
  void restore_default_polling();
  // SONAR: enable/disable arrays; bit i of array_mask = array i+1 (8 discs each).
  void enable_arrays(std::uint8_t array_mask, bool on);
  std::uint8_t enabled_arrays() const { return enabled_arrays_; }
  void set_cycle_ms(std::uint16_t cycle_ms) { cycle_ms_ = cycle_ms == 0 ? 1 : cycle_ms; }
  std::uint16_t cycle_ms() const { return cycle_ms_; }

  void tick(std::uint32_t now_ms);

  // The readings that arrived since the last clear_fresh(), at most one per disc (the latest), oldest first.
  std::span<const hal::SonarEcho> fresh() const { return {fresh_.data(), fresh_count_}; }
  void clear_fresh() { fresh_count_ = 0; }
  std::span<const std::uint8_t> polling() const { return {order_.data(), order_count_}; }

 private:
  bool disc_enabled(std::uint8_t disc) const { return (enabled_arrays_ >> (disc / 8)) & 1u; }
  void record(const hal::SonarEcho& echo);
  // Fires the next enabled disc of `array` in the sequence; false when it has none.
  bool fire_next(std::size_t array);

  static constexpr std::size_t kArrays = 2;  // front (discs 0-7) and rear (8-15), as on a P3-DX

  hal::Sonar* sonar_;
  std::array<std::uint8_t, kMaxDiscs> order_{};
  std::size_t order_count_ = 0;
  std::array<std::size_t, kArrays> next_{};  // per array: where in the sequence to look for its next disc
  std::size_t slot_ = 0;                      // the array whose turn is next
  std::uint32_t cycle_start_ms_ = 0;
  std::uint8_t enabled_arrays_ = 0;
  std::uint16_t cycle_ms_ = 40;
  bool started_ = false;
  std::array<hal::SonarEcho, kMaxDiscs> fresh_{};
  std::size_t fresh_count_ = 0;
};

}  // namespace wmaze::firmware::arcos
