// The self-organising map (docs/learning.md §1): codebook, best-matching unit, Kohonen training, errors, file format.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace wmaze::learn {

// Training schedule. sigma and eta decay exponentially from their start to their end value over the run
// (per sample for online training, per epoch for batch training). sigma_start <= 0 means max(W, H) / 2.
struct SomTraining {
  int epochs = 20;
  double sigma_start = 0.0;
  double sigma_end = 0.5;
  double eta_start = 0.5;
  double eta_end = 0.01;
  bool batch = false;
};

// What a map file records besides the codebook.
struct SomMeta {
  std::string scenario;
  std::uint64_t seed = 0;
  SomTraining training{};
  int samples = 0;
  double quantisation_error = 0.0;
  double topographic_error = 0.0;
};

// A map file could not be read: the message names the file and the field.
class SomFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Som {
 public:
  // Below this magnitude (in the input units: pixels or pixel counts here) a trained weight is set to 0.
  static constexpr float kNegligibleWeight = 1e-6f;

  // Codebook: one row per node (node = y * width + x), one column per input dimension, so that a column, i.e. one
  // dimension of every node, is contiguous: the BMU search runs down the columns, all nodes at once.
  using Codebook = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;

  Som(int width, int height, int dim);

  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] int nodes() const noexcept { return width_ * height_; }
  [[nodiscard]] int dim() const noexcept { return static_cast<int>(codebook_.cols()); }
  [[nodiscard]] const Codebook& codebook() const noexcept { return codebook_; }
  void set_codebook(const Codebook& codebook);

  // The node whose codebook vector is nearest (Euclidean; ties to the lowest index). x has dim() entries.
  // Decided from bounds on every node's float distance over the dimensions where x is not 0; the float distances
  // of the nodes the bounds leave, when more than one (docs/learning.md §1). `hint` (a node, e.g. the previous BMU
  // of a moving robot) changes only the speed of the exact search that runs when the bounds cannot be used.
  [[nodiscard]] int bmu(const float* x, int hint = -1) const noexcept;
  [[nodiscard]] int bmu(const Eigen::VectorXf& x, int hint = -1) const noexcept { return bmu(x.data(), hint); }

  // Initialise from distinct random training samples (samples are columns of data: dim x N).
  void init_from_samples(const Eigen::MatrixXf& data, std::mt19937_64& rng);
  // Kohonen training over the samples (columns), sample order shuffled each epoch (online mode).
  // Components that decayed below kNegligibleWeight (bins the samples rarely fill shrink towards 0
  // geometrically) end as exactly 0: left as 1e-37 they make the BMU's squared differences subnormal,
  // which costs the CPU a microcode assist per operation (4-5x slower lookups).
  // `on_epoch(done, epochs)`, when given, is called after every epoch (for a progress display).
  void train(const Eigen::MatrixXf& data, const SomTraining& schedule, std::mt19937_64& rng,
             const std::function<void(int, int)>& on_epoch = {});

  // Mean Euclidean distance from each sample to its BMU (in the input units, pixels for raw heights).
  [[nodiscard]] double quantisation_error(const Eigen::MatrixXf& data) const;
  // Share of samples whose best and second-best nodes are not neighbours on the 8-neighbourhood.
  [[nodiscard]] double topographic_error(const Eigen::MatrixXf& data) const;

  // JSON map file: format tag, width, height, dim, the metadata and the codebook (row per node).
  void save(const std::filesystem::path& path, const SomMeta& meta) const;
  [[nodiscard]] static Som load(const std::filesystem::path& path, SomMeta* meta = nullptr);

 private:
  void train_online(const Eigen::MatrixXf& data, const SomTraining& schedule, std::mt19937_64& rng,
                    const std::function<void(int, int)>& on_epoch);
  void train_batch(const Eigen::MatrixXf& data, const SomTraining& schedule, const std::function<void(int, int)>& on_epoch);
  [[nodiscard]] double grid_distance_sq(int a, int b) const noexcept;
  // The partial distance search over the float distances (the reference the bounds reproduce; used in training).
  [[nodiscard]] int exact_bmu(const float* x, int hint) const noexcept;
  // Recomputes norms_ after the codebook changed.
  void refresh_norms();

  int width_;
  int height_;
  Codebook codebook_;
  // Per node, sum of the squared weights in double (in dimension order); empty while training or when not finite.
  std::vector<double> norms_;
};

}  // namespace wmaze::learn
