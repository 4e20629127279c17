// world::Rng: its normals are Marsaglia's polar method on its own uniforms, so one seed gives the same numbers with
// any standard library (std::normal_distribution's would not).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "sim/world/rng.hpp"

namespace wmaze::world {
namespace {

// The standard fixes mt19937_64 exactly ([rand.predef]: the 10000th output of a default-constructed engine).
TEST(Rng, the_engine_under_it_is_the_standards_mt19937_64) {
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
}

// Worked out here from the raw engine by the method's own steps: uniforms from the top 53 bits, a pair (u, v)
// accepted inside the unit disc, u*m first and v*m next with m = sqrt(-2 ln s / s).
std::vector<double> polar_by_hand(std::uint64_t seed, std::size_t count) {
  std::mt19937_64 e(seed);
  const auto uniform = [&e] { return static_cast<double>(e() >> 11) * 0x1.0p-53; };
  std::vector<double> out;
  while (out.size() < count) {
    const double u = 2.0 * uniform() - 1.0;
    const double v = 2.0 * uniform() - 1.0;
    const double s = u * u + v * v;
    if (s >= 1.0 || s == 0.0) continue;  // outside the disc: both uniforms are spent, draw a new pair
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    out.push_back(u * m);
    out.push_back(v * m);
  }
  out.resize(count);
  return out;
}

TEST(Rng, the_first_normals_of_two_seeds_are_the_polar_method_on_the_uniform_stream) {
  for (const std::uint64_t seed : {std::uint64_t{1}, std::uint64_t{2008}}) {
    const std::vector<double> expected = polar_by_hand(seed, 8);
    Rng rng(seed);
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(rng.normal(), expected[i]) << "seed " << seed << ", draw " << i;  // bit for bit
    }
  }
}

TEST(Rng, the_spare_normal_survives_uniform_draws_in_between) {
  const std::vector<double> pair = polar_by_hand(7, 2);
  Rng rng(7);
  EXPECT_EQ(rng.normal(), pair[0]);
  static_cast<void>(rng.uniform());
  static_cast<void>(rng.uniform(-1.0, 1.0));
  EXPECT_EQ(rng.normal(), pair[1]);  // the pair's kept second value, not one from the later uniforms
}

TEST(Rng, normals_have_mean_zero_and_unit_variance) {
  Rng rng(3);
  constexpr int kDraws = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / kDraws;
  EXPECT_NEAR(mean, 0.0, 0.01);  // 4.5 standard errors
  EXPECT_NEAR(sum2 / kDraws - mean * mean, 1.0, 0.015);
}

}  // namespace
}  // namespace wmaze::world
