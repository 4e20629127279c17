// Numbers given as text (options, control lines, sweep grids): the one reading and range check they all go through.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace wmaze::cli {

// Allowed values; an open end excludes its bound (a field of view lies in (0, 180)).
struct Bounds {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
};

// Each reads a decimal number that must be the whole text: real is finite (no nan, inf or hex), whole is an
// integer that fits 64 bits, natural is a whole number >= 0 (so "-1" is refused, not wrapped to 2^64 - 1).
// They return what is wrong, in words and with the text quoted, or "" once `out` is set.
[[nodiscard]] std::string read_real(std::string_view text, double& out);
[[nodiscard]] std::string read_whole(std::string_view text, std::int64_t& out);
[[nodiscard]] std::string read_natural(std::string_view text, std::uint64_t& out);
// "[0, 1]", "(0, 180)".
[[nodiscard]] std::string describe(const Bounds& b);
// "" when v lies in b, else "must be in [lo, hi], got TEXT".
[[nodiscard]] std::string outside(double v, const Bounds& b, std::string_view text);

// For tables that set parameters from text (the sweep grid); they throw std::invalid_argument("NAME: problem").
double real_in(std::string_view name, std::string_view text, const Bounds& b);
std::int64_t whole_in(std::string_view name, std::string_view text, const Bounds& b);
std::uint64_t natural(std::string_view name, std::string_view text);

}  // namespace wmaze::cli
