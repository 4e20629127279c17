// Strict reading of numbers given as text: decimal, finite, whole where whole, in range.
#include "cli/numbers.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace wmaze::cli {

namespace {

std::string quoted(std::string_view text) { return "\"" + std::string(text) + "\""; }

// from_chars takes no leading '+', which people type.
std::string_view unsigned_part(std::string_view text) {
  return text.size() > 1 && text[0] == '+' && text[1] != '-' ? text.substr(1) : text;
}

bool is_real(std::string_view text) {
  double v = 0.0;
  return read_real(text, v).empty();
}

// A whole number of type Int, or why not: "-1" for an unsigned type is negative (CLI11 would wrap it).
template <typename Int>
std::string read_integer(std::string_view text, Int& out) {
  const std::string_view digits = unsigned_part(text);
  Int v{};
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v, 10);
  if (ec == std::errc() && !digits.empty() && end == digits.data() + digits.size()) {
    out = v;
    return {};
  }
  std::ostringstream s;
  s << quoted(text);
  const bool negative = std::is_unsigned_v<Int> && !text.empty() && text[0] == '-';
  if (!is_real(text)) {
    s << " is not a number";
    return s.str();
  }
  if (ec == std::errc::result_out_of_range || negative) {
    s << (negative ? " is negative" : " does not fit") << ": want a whole number from " << +std::numeric_limits<Int>::min()
      << " to " << +std::numeric_limits<Int>::max();
  } else {
    s << " is not a whole number";
  }
  return s.str();
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

void invalid(std::string_view name, const std::string& problem) {
  throw std::invalid_argument(std::string(name) + ": " + problem);
}

}  // namespace

std::string read_real(std::string_view text, double& out) {
  const std::string_view digits = unsigned_part(text);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v, std::chars_format::general);
  if (digits.empty() || end != digits.data() + digits.size()) return quoted(text) + " is not a number";
  if (ec == std::errc::result_out_of_range) return quoted(text) + " is beyond the range of a double";
  if (ec != std::errc() || !std::isfinite(v)) return quoted(text) + " is not a finite number";
  out = v;
  return {};
}

std::string read_whole(std::string_view text, std::int64_t& out) { return read_integer(text, out); }

std::string read_natural(std::string_view text, std::uint64_t& out) { return read_integer(text, out); }

std::string describe(const Bounds& b) {
  return (b.lo_open ? "(" : "[") + number_text(b.lo) + ", " + number_text(b.hi) + (b.hi_open ? ")" : "]");
}

std::string outside(double v, const Bounds& b, std::string_view text) {
  const bool above_lo = b.lo_open ? v > b.lo : v >= b.lo;
  const bool below_hi = b.hi_open ? v < b.hi : v <= b.hi;
  if (above_lo && below_hi) return {};
  return "must be in " + describe(b) + ", got " + std::string(text);
}

double real_in(std::string_view name, std::string_view text, const Bounds& b) {
  double v = 0.0;
  if (std::string p = read_real(text, v); !p.empty()) invalid(name, p);
  if (std::string p = outside(v, b, text); !p.empty()) invalid(name, p);
  return v;
}

std::int64_t whole_in(std::string_view name, std::string_view text, const Bounds& b) {
  std::int64_t v = 0;
  if (std::string p = read_whole(text, v); !p.empty()) invalid(name, p);
  if (std::string p = outside(static_cast<double>(v), b, text); !p.empty()) invalid(name, p);
  return v;
}

std::uint64_t natural(std::string_view name, std::string_view text) {
  std::uint64_t v = 0;
  if (std::string p = read_natural(text, v); !p.empty()) invalid(name, p);
  return v;
}

}  // namespace wmaze::cli
