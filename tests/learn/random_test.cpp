// Random streams: glibc rand() against the recorded outputs, the seed split, portable draws.
#include "learn/random.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "csv.hpp"

namespace wmaze::learn {
namespace {

TEST(GlibcRand, reproduces_recorded_rand_streams_for_three_seeds) {
  const auto table = test::read_csv(std::string(WMAZE_WMTK_DATA_DIR) + "/glibc_rand.csv");
  ASSERT_EQ(table.rows.size(), 200U);
  for (const auto& [column, seed] : {std::pair{"srand_1", 1U}, {"srand_2008", 2008U}, {"srand_12345", 12345U}}) {
    GlibcRand rand(seed);
    for (std::size_t i = 0; i < table.rows.size(); ++i) {
      ASSERT_EQ(static_cast<long long>(rand()), table.integer(i, column)) << column << " row " << i;
    }
  }
}

TEST(GlibcRand, seed_zero_behaves_like_seed_one) {
  GlibcRand zero(0);
  GlibcRand one(1);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(zero(), one());
  }
}

TEST(RandomStream, glibc_mode_counts_draws_and_scales_exactly) {
  auto s = RandomStream::glibc(1);
  EXPECT_EQ(s.next31(), 1804289383U);
  EXPECT_EQ(s.uniform01(), 846930886.0 / 2147483648.0);
  EXPECT_EQ(s.draws(), 2U);
  // pick(7) on 1681692777: floor(7 * 1681692777 / 2^31) = 5.
  EXPECT_EQ(s.pick(7), 5);
  // 1714636915 % 5 == 0
  EXPECT_EQ(s.modulo(5), 0);
  EXPECT_EQ(s.draws(), 4U);
}

TEST(RandomStream, mt_mode_stays_in_range_and_is_reproducible) {
  auto a = RandomStream::mt(42);
  auto b = RandomStream::mt(42);
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next31();
    EXPECT_LT(x, 1U << 31U);
    EXPECT_EQ(x, b.next31());
  }
  auto c = RandomStream::mt(43);
  EXPECT_NE(RandomStream::mt(42).next31(), c.next31());
}

TEST(SeedSplit, streams_and_trials_get_distinct_seeds) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t trial = 0; trial < 50; ++trial) {
    for (const Stream s : {Stream::som_init, Stream::som_train, Stream::weights, Stream::exploration,
                           Stream::start_noise, Stream::sensor_noise}) {
      seeds.insert(split_seed(2008, trial, s));
    }
  }
  EXPECT_EQ(seeds.size(), 300U);
  EXPECT_EQ(split_seed(1, 2, Stream::weights), split_seed(1, 2, Stream::weights));
  EXPECT_NE(split_seed(1, 2, Stream::weights), split_seed(2, 2, Stream::weights));
}

TEST(PortableDraws, uniform_index_covers_range_evenly_and_shuffle_permutes) {
  std::mt19937_64 gen(7);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 50000; ++i) {
    ++counts[static_cast<std::size_t>(uniform_index(gen, 5))];
  }
  for (const int c : counts) {
    EXPECT_NEAR(c, 10000, 400);
  }
  std::vector<int> items{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  shuffle(std::span<int>(items), gen);
  std::vector<int> sorted = items;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_NE(items, sorted);
  const double u = uniform(gen, -0.5, 0.5);
  EXPECT_GE(u, -0.5);
  EXPECT_LT(u, 0.5);
}

}  // namespace
}  // namespace wmaze::learn
