// The world's seeded random stream (sensor noise, random poses, roaming, line faults): same seed, same numbers, with
// any standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace wmaze::world {

// Only the engine comes from <random>: std::mt19937_64 is specified bit for bit by the standard, the std
// distributions are not (libstdc++ and libc++ return the two normals of a polar pair in opposite orders).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n).
  int below(int n) { return static_cast<int>(uniform() * n); }
  // Standard normal by Marsaglia's polar method (Marsaglia and Bray 1964) on uniform(): a pair u, v = 2 uniform() - 1
  // is drawn until 0 < s = u^2 + v^2 < 1, and gives two normals u m and v m with m = sqrt(-2 ln(s) / s). The first is
  // returned; the second is kept and returned by the next call, whatever uniform() calls come between (as a
  // std::normal_distribution member kept it). sqrt is exact in IEEE 754 and std::log is the C library's, so the
  // numbers are the same under libstdc++ and libc++ over one libm.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace wmaze::world
