// Trains a scenario's SOM from random-pose or roaming vectors, caching the map file by a digest of its inputs.
#include "run/som_cache.hpp"

#include "run/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <sstream>
#include <system_error>

#include "learn/random.hpp"
#include "sim/world/world.hpp"

namespace wmaze::app {

namespace {
std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}
}  // namespace

std::string som_cache_key(const std::string& scenario_text, const SomRequest& r) {
  std::ostringstream s;
  s << scenario_text << "\n--\n" << r.width << 'x' << r.height << " seed " << r.seed << " epochs "
    << r.training.epochs << " sigma " << r.training.sigma_start << ' ' << r.training.sigma_end << " eta "
    << r.training.eta_start << ' ' << r.training.eta_end << " batch " << r.training.batch << " v2";
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(s.str())));
  return hex;
}

SomResult scenario_som(const world::Scenario& scenario, const std::string& scenario_text, const SomRequest& r) {
  SomResult out;
  if (!r.cache_dir.empty()) {
    std::ostringstream name;
    name << "som-" << scenario.name << '-' << r.width << 'x' << r.height << "-seed" << r.seed << '-'
         << som_cache_key(scenario_text, r) << ".json";
    out.file = r.cache_dir / name.str();
    std::error_code ec;
    if (std::filesystem::exists(out.file, ec)) {
      try {
        out.som = learn::Som::load(out.file, &out.meta);
        if (out.som.width() == r.width && out.som.height() == r.height &&
            out.som.dim() == scenario.perception_size()) {
          out.from_cache = true;
          return out;
        }
      } catch (const learn::SomFileError&) {
        // A damaged cache entry is rebuilt below (and overwritten), never trusted.
      }
    }
  }
  const auto data_seed = learn::split_seed(r.seed, learn::kSharedTrial, learn::Stream::som_data);
  const std::vector<float> rows = world::som_training_vectors(scenario, data_seed);
  const int dim = scenario.perception_size();
  const auto count = static_cast<Eigen::Index>(rows.size() / static_cast<std::size_t>(dim));
  const Eigen::MatrixXf data = Eigen::Map<const Eigen::MatrixXf>(rows.data(), dim, count);
  learn::Som som(r.width, r.height, dim);
  std::mt19937_64 init(learn::split_seed(r.seed, learn::kSharedTrial, learn::Stream::som_init));
  std::mt19937_64 train(learn::split_seed(r.seed, learn::kSharedTrial, learn::Stream::som_train));
  som.init_from_samples(data, init);
  {
    ProgressBar bar("  SOM " + std::to_string(r.width) + "x" + std::to_string(r.height) + " training", "epochs");
    som.train(data, r.training, train, [&bar](int done, int epochs) { bar.update(done, epochs); });
  }
  out.meta.scenario = scenario.name;
  out.meta.seed = r.seed;
  out.meta.training = r.training;
  out.meta.samples = static_cast<int>(count);
  out.meta.quantisation_error = som.quantisation_error(data);
  out.meta.topographic_error = som.topographic_error(data);
  out.som = std::move(som);
  if (!out.file.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(r.cache_dir, ec);
    // A private temporary name, then an atomic rename: concurrent runs never see half a file.
    const auto tmp = std::filesystem::path(out.file.string() + ".tmp" + std::to_string(getpid()));
    try {
      out.som.save(tmp, out.meta);
      std::filesystem::rename(tmp, out.file, ec);
    } catch (const std::exception&) {
      std::filesystem::remove(tmp, ec);  // no cache is no error: the map is in memory
      out.file.clear();
    }
  }
  return out;
}

}  // namespace wmaze::app
