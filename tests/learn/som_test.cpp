// SOM: BMU against brute force, ties, training lowers quantisation error, topographic error, map files.
#include "learn/som.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "learn/random.hpp"

namespace wmaze::learn {
namespace {

// Samples on a noisy 2-D ring embedded in 6 dimensions: structure a map can learn.
Eigen::MatrixXf ring_data(int n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  Eigen::MatrixXf data(6, n);
  for (int i = 0; i < n; ++i) {
    const double a = uniform(gen, 0.0, 6.283185307179586);
    const double r = 10.0 + uniform(gen, -1.0, 1.0);
    data(0, i) = static_cast<float>(r * std::cos(a));
    data(1, i) = static_cast<float>(r * std::sin(a));
    for (int d = 2; d < 6; ++d) {
      data(d, i) = static_cast<float>(uniform(gen, -0.5, 0.5));
    }
  }
  return data;
}

int brute_force_bmu(const Som& som, const Eigen::VectorXf& x) {
  int best = 0;
  double best_d = 1e300;
  for (int n = 0; n < som.nodes(); ++n) {
    double d = 0.0;
    for (int k = 0; k < som.dim(); ++k) {
      const double diff = static_cast<double>(som.codebook()(n, k)) - x[k];
      d += diff * diff;
    }
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

TEST(Som, bmu_matches_brute_force_search_on_random_maps) {
  std::mt19937_64 gen(3);
  Som som(8, 8, 54);
  Som::Codebook cb(64, 54);
  for (Eigen::Index i = 0; i < cb.size(); ++i) {
    cb.data()[i] = static_cast<float>(uniform(gen, 0.0, 120.0));
  }
  som.set_codebook(cb);
  for (int t = 0; t < 500; ++t) {
    Eigen::VectorXf x(54);
    for (int k = 0; k < 54; ++k) {
      x[k] = static_cast<float>(uniform(gen, 0.0, 120.0));
    }
    ASSERT_EQ(som.bmu(x), brute_force_bmu(som, x));
  }
}

TEST(Som, bmu_ties_go_to_the_lowest_index) {
  Som som(3, 1, 2);
  Som::Codebook cb(3, 2);
  cb << 1.0F, 0.0F, -1.0F, 0.0F, 1.0F, 0.0F;  // nodes 0 and 2 identical
  som.set_codebook(cb);
  Eigen::VectorXf x(2);
  x << 1.0F, 0.0F;
  EXPECT_EQ(som.bmu(x), 0);
  x << 0.0F, 0.0F;  // equidistant from all three
  EXPECT_EQ(som.bmu(x), 0);
  x << -1.0F, 0.1F;
  EXPECT_EQ(som.bmu(x), 1);
}

// The plain loop in float, dimensions in order, first strict minimum: the BMU the fast search must give exactly.
int sequential_bmu(const Som& som, const Eigen::VectorXf& x) {
  int best = 0;
  float best_d = 0.0F;
  for (int n = 0; n < som.nodes(); ++n) {
    float d = 0.0F;
    for (int k = 0; k < som.dim(); ++k) {
      const float diff = som.codebook()(n, k) - x[k];
      d += diff * diff;
    }
    if (n == 0 || d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

// Maps shaped like the trained ones: whole-pixel inputs with many empty (0) bins, codebooks with exact zeros and
// repeated rows (exact ties), every block size and tail the search has, and hints of every kind.
TEST(Som, bmu_with_any_hint_is_the_sequential_float_minimum_ties_included) {
  std::mt19937_64 gen(17);
  const int shapes[][2] = {{1, 1}, {3, 1}, {4, 2}, {4, 4}, {31, 1}, {32, 1}, {33, 1}, {6, 8}, {8, 8}, {9, 9},
                           {12, 12}, {20, 20}, {32, 32}, {33, 34}};
  for (const auto& shape : shapes) {
    for (const int dim : {1, 7, 8, 9, 54}) {
      Som som(shape[0], shape[1], dim);
      const int nodes = som.nodes();
      Som::Codebook cb(nodes, dim);
      for (int n = 0; n < nodes; ++n) {
        const bool copy = n > 0 && uniform_index(gen, 4) == 0;
        const int from = copy ? static_cast<int>(uniform_index(gen, static_cast<std::uint64_t>(n))) : n;
        for (int k = 0; k < dim; ++k) {
          cb(n, k) = copy ? cb(from, k)
                          : (uniform_index(gen, 3) == 0 ? 0.0F : static_cast<float>(uniform(gen, 0.0, 120.0)));
        }
      }
      som.set_codebook(cb);
      for (int t = 0; t < 60; ++t) {
        Eigen::VectorXf x(dim);
        if (t % 5 == 0) {
          x = cb.row(static_cast<Eigen::Index>(uniform_index(gen, static_cast<std::uint64_t>(nodes)))).transpose();
        } else {
          // A bin holds a panel with probability 1/2 or 1/4 (few seen dimensions: the quick lower bound runs).
          const std::uint64_t one_in = t % 2 == 0 ? 2 : 4;
          for (int k = 0; k < dim; ++k) {
            x[k] = uniform_index(gen, one_in) == 0 ? static_cast<float>(uniform_index(gen, 121)) : 0.0F;
          }
        }
        const int expected = sequential_bmu(som, x);
        ASSERT_EQ(som.bmu(x), expected) << nodes << " nodes, dim " << dim;
        for (const int hint : {0, nodes - 1, expected, static_cast<int>(uniform_index(gen, static_cast<std::uint64_t>(nodes))),
                               nodes + 5}) {
          ASSERT_EQ(som.bmu(x, hint), expected) << nodes << " nodes, dim " << dim << ", hint " << hint;
        }
      }
    }
  }
}

// Nodes one ulp apart, inputs on a node or between two, and the same maps scaled into the subnormal range and up
// to where the bounds give way to the exact search: the BMU is still the first index of the float minimum.
TEST(Som, bmu_is_the_sequential_float_minimum_in_near_ties_and_at_any_scale) {
  std::mt19937_64 gen(29);
  const int shapes[][2] = {{5, 3}, {8, 8}, {20, 20}};
  for (const auto& shape : shapes) {
    for (const float scale : {1.0F, 0x1p-140F, 0x1p-70F, 1e7F, 1e15F}) {
      constexpr int kDim = 54;
      Som som(shape[0], shape[1], kDim);
      const int nodes = som.nodes();
      Som::Codebook cb(nodes, kDim);
      for (int n = 0; n < nodes; ++n) {
        const bool near = n > 0 && uniform_index(gen, 2) == 0;
        const int from = near ? static_cast<int>(uniform_index(gen, static_cast<std::uint64_t>(n))) : n;
        for (int k = 0; k < kDim; ++k) {
          cb(n, k) = near ? cb(from, k)
                          : scale * (uniform_index(gen, 5) == 0 ? static_cast<float>(uniform_index(gen, 121)) : 0.0F);
        }
        if (near) {  // one component one ulp up or down (or a 0 made the smallest positive float)
          const auto k = static_cast<Eigen::Index>(uniform_index(gen, kDim));
          cb(n, k) = std::nextafter(cb(n, k), uniform_index(gen, 2) == 0 ? 1e38F : -1e38F);
        }
      }
      som.set_codebook(cb);
      for (int t = 0; t < 200; ++t) {
        Eigen::VectorXf x(kDim);
        const auto a = static_cast<Eigen::Index>(uniform_index(gen, static_cast<std::uint64_t>(nodes)));
        const auto b = static_cast<Eigen::Index>(uniform_index(gen, static_cast<std::uint64_t>(nodes)));
        if (t % 3 == 0) {
          x = cb.row(a).transpose();
        } else if (t % 3 == 1) {
          x = (0.5F * (cb.row(a) + cb.row(b))).transpose();
        } else {
          for (int k = 0; k < kDim; ++k) {
            x[k] = uniform_index(gen, 5) == 0 ? scale * static_cast<float>(uniform_index(gen, 121)) : 0.0F;
          }
        }
        ASSERT_EQ(som.bmu(x), sequential_bmu(som, x)) << nodes << " nodes, scale " << scale << ", input " << t;
      }
    }
  }
}

TEST(Som, online_training_lowers_quantisation_error) {
  const auto data = ring_data(2000, 11);
  std::mt19937_64 init_rng(1);
  std::mt19937_64 train_rng(2);
  SomTraining schedule;
  schedule.epochs = 5;
  // From the usual start (random samples) ...
  Som som(6, 6, 6);
  som.init_from_samples(data, init_rng);
  const double qe_before = som.quantisation_error(data);
  som.train(data, schedule, train_rng);
  const double qe_after = som.quantisation_error(data);
  EXPECT_LT(qe_after, 0.85 * qe_before);
  EXPECT_LT(som.topographic_error(data), 0.2);
  // ... and from a collapsed map (every node the same sample), where the QE is the ring's spread.
  Som collapsed(6, 6, 6);
  collapsed.set_codebook(data.col(0).transpose().replicate(36, 1));
  const double qe_collapsed = collapsed.quantisation_error(data);
  collapsed.train(data, schedule, train_rng);
  EXPECT_LT(collapsed.quantisation_error(data), 0.15 * qe_collapsed);
}

TEST(Som, batch_training_lowers_quantisation_error_too) {
  const auto data = ring_data(2000, 12);
  std::mt19937_64 rng(5);
  Som som(6, 6, 6);
  som.init_from_samples(data, rng);
  const double qe_before = som.quantisation_error(data);
  SomTraining schedule;
  schedule.epochs = 15;
  schedule.batch = true;
  som.train(data, schedule, rng);
  EXPECT_LT(som.quantisation_error(data), 0.85 * qe_before);
  EXPECT_LT(som.topographic_error(data), 0.2);
}

TEST(Som, training_leaves_no_weights_between_zero_and_negligible) {
  // A bin filled by one sample in a thousand: the weights of the nodes that never win it decay
  // geometrically towards 0 (to 1e-30 and below after enough updates) unless training flushes them.
  std::mt19937_64 gen(21);
  Eigen::MatrixXf data = Eigen::MatrixXf::Zero(3, 1000);
  for (int i = 0; i < data.cols(); ++i) {
    data(0, i) = static_cast<float>(uniform(gen, 0.0, 100.0));
    data(1, i) = static_cast<float>(uniform(gen, 0.0, 100.0));
  }
  data(2, 0) = 100.0f;
  for (const bool batch : {false, true}) {
    std::mt19937_64 rng(3);
    Som som(5, 5, 3);
    som.init_from_samples(data, rng);
    som.train(data, SomTraining{.epochs = 40, .batch = batch}, rng);
    int zeros = 0;
    for (const float w : som.codebook().reshaped()) {
      EXPECT_TRUE(w == 0.0f || std::abs(w) >= Som::kNegligibleWeight) << w << (batch ? " batch" : " online");
      zeros += w == 0.0f ? 1 : 0;
    }
    EXPECT_GT(zeros, 0) << (batch ? "batch" : "online");
  }
}

TEST(Som, the_same_seeds_train_the_same_map) {
  const auto data = ring_data(500, 13);
  const auto train = [&] {
    std::mt19937_64 a(split_seed(9, kSharedTrial, Stream::som_init));
    std::mt19937_64 b(split_seed(9, kSharedTrial, Stream::som_train));
    Som som(4, 4, 6);
    som.init_from_samples(data, a);
    som.train(data, SomTraining{.epochs = 2}, b);
    return som.codebook();
  };
  EXPECT_EQ(train(), train());
}

TEST(Som, topographic_error_counts_non_neighbouring_second_units) {
  Som som(3, 1, 1);
  Som::Codebook cb(3, 1);
  cb << 0.0F, 10.0F, 1.0F;  // nodes 0 and 2 nearest for x near 0.5, but not grid neighbours
  som.set_codebook(cb);
  Eigen::MatrixXf data(1, 2);
  data << 0.5F, 9.0F;  // 0.5: first 0, second 2 -> error; 9: first 1, second 2 -> neighbours
  EXPECT_DOUBLE_EQ(som.topographic_error(data), 0.5);
}

TEST(SomFile, save_and_load_round_trip_with_metadata) {
  const auto data = ring_data(300, 14);
  std::mt19937_64 rng(1);
  Som som(5, 4, 6);
  som.init_from_samples(data, rng);
  som.train(data, SomTraining{.epochs = 1}, rng);
  SomMeta meta;
  meta.scenario = "sim";
  meta.seed = 2008;
  meta.samples = 300;
  meta.training.epochs = 1;
  meta.quantisation_error = som.quantisation_error(data);
  const auto path = std::filesystem::temp_directory_path() / "wmaze_som_roundtrip.json";
  som.save(path, meta);
  SomMeta loaded_meta;
  const Som loaded = Som::load(path, &loaded_meta);
  EXPECT_EQ(loaded.width(), 5);
  EXPECT_EQ(loaded.height(), 4);
  EXPECT_EQ(loaded.codebook(), som.codebook());
  EXPECT_EQ(loaded_meta.scenario, "sim");
  EXPECT_EQ(loaded_meta.seed, 2008U);
  EXPECT_EQ(loaded_meta.training.epochs, 1);
  EXPECT_DOUBLE_EQ(loaded_meta.quantisation_error, meta.quantisation_error);
  std::filesystem::remove(path);
}

void expect_load_error(const std::string& content, const std::string& fragment) {
  const auto path = std::filesystem::temp_directory_path() / "wmaze_som_bad.json";
  {
    std::ofstream out(path);
    out << content;
  }
  try {
    (void)Som::load(path);
    ADD_FAILURE() << "no error for: " << content;
  } catch (const SomFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

TEST(SomFile, bad_files_give_errors_naming_file_and_field) {
  expect_load_error("{not json", "not valid JSON");
  expect_load_error(R"({"format":"other"})", "'format'");
  expect_load_error(R"({"format":"wmaze-som-1","width":2,"height":1})", "'dim'");
  expect_load_error(R"({"format":"wmaze-som-1","width":2,"height":1,"dim":1,"codebook":[[1]]})", "'codebook'");
  expect_load_error(R"({"format":"wmaze-som-1","width":2,"height":1,"dim":2,"codebook":[[1,2],[3]]})", "row 1");
  expect_load_error(R"({"format":"wmaze-som-1","width":-2,"height":1,"dim":2})", "'width'");
  try {
    (void)Som::load("/nonexistent/wmaze/map.json");
    ADD_FAILURE();
  } catch (const SomFileError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace wmaze::learn
