// The water-maze pool task of Foster, Morris & Dayan (2000).
#include "pool.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>
#include <toml++/toml.h>

#include "files/toml_reader.hpp"

#include "learn/random.hpp"

namespace wmaze::experiment {

namespace {

using Reader = files::TomlReader<std::runtime_error>;

// A non-empty list of [x, y] inside the pool.
std::vector<std::array<double, 2>> points(const Reader& r, const toml::table& t, const std::string& path,
                                          std::string_view key, double radius) {
  const toml::array& a = r.array(t, path, key);
  const std::string list = Reader::join(path, key);
  if (a.empty()) r.fail(&a, list, "must not be empty (a list of [x, y] in metres)");
  std::vector<std::array<double, 2>> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string where = Reader::index(list, i);
    const auto xy = r.pair(*a.get(i), where, "an [x, y] pair in metres");
    if (std::hypot(xy[0], xy[1]) >= radius) r.fail(a.get(i), where, "outside the pool");
    out.push_back(xy);
  }
  return out;
}

}  // namespace

PoolScenario load_pool_scenario(const std::filesystem::path& file) {
  const toml::table t = files::parse_toml_file<std::runtime_error>(file);
  const Reader r(file.string());
  r.only_keys(t, "", {"name", "assumptions", "pool", "swim", "tasks", "place_cells"});
  PoolScenario s;
  if (auto name = r.maybe_string(t, "", "name")) s.name = *name;
  s.assumptions = r.maybe_strings(t, "", "assumptions");
  const toml::table& pool = r.table(t, "", "pool");
  r.only_keys(pool, "pool", {"radius_m", "platform_radius_m", "starts", "platforms"});
  s.radius_m = r.number_in(pool, "pool", "radius_m", 0.1, 100.0);
  s.platform_radius_m = r.number_in(pool, "pool", "platform_radius_m", 0.001, s.radius_m);
  s.starts = points(r, pool, "pool", "starts", s.radius_m);
  s.platforms = points(r, pool, "pool", "platforms", s.radius_m);
  const int sites = static_cast<int>(s.platforms.size());
  if (sites < 2) r.fail(pool.get("platforms"), "pool.platforms", "the DMP task needs at least two sites");

  const toml::table& swim = r.table(t, "", "swim");
  r.only_keys(swim, "swim", {"speed_mps", "step_s", "timeout_s", "momentum"});
  s.speed_mps = r.number_in(swim, "swim", "speed_mps", 1e-3, 100.0);
  s.step_s = r.number_in(swim, "swim", "step_s", 1e-3, 10.0);
  s.timeout_s = r.number_in(swim, "swim", "timeout_s", s.step_s, 1e5);
  s.momentum = r.number_in(swim, "swim", "momentum", 0.0, 0.99);

  const toml::table& tasks = r.table(t, "", "tasks");
  r.only_keys(tasks, "tasks", {"trials_per_day", "reference_days", "reference_platform", "reference_move_day",
                               "reference_moved_platform", "dmp_days"});
  s.trials_per_day = r.integer_in(tasks, "tasks", "trials_per_day", 1, 1000);
  s.reference_days = r.integer_in(tasks, "tasks", "reference_days", 1, 1000);
  s.reference_platform = r.integer_in(tasks, "tasks", "reference_platform", 0, sites - 1);
  s.reference_move_day = r.integer_in(tasks, "tasks", "reference_move_day", 0, s.reference_days);
  s.reference_moved_platform = r.integer_in(tasks, "tasks", "reference_moved_platform", 0, sites - 1);
  s.dmp_days = r.integer_in(tasks, "tasks", "dmp_days", 1, 1000);

  s.field.circular = true;
  s.field.radius_m = s.radius_m;
  s.field.x_min_m = s.field.y_min_m = -s.radius_m;
  s.field.x_max_m = s.field.y_max_m = s.radius_m;
  const toml::table& cells = r.table(t, "", "place_cells");
  r.only_keys(cells, "place_cells", {"sigma_m", "spacing_m", "cutoff_sigmas"});
  s.field.sigma_m = r.number_in(cells, "place_cells", "sigma_m", 1e-3, s.radius_m);
  s.field.spacing_m = r.number_in(cells, "place_cells", "spacing_m", 1e-3, s.radius_m);
  s.field.cutoff_sigmas = r.number_in(cells, "place_cells", "cutoff_sigmas", 1.0, 10.0);
  return s;
}

namespace {

struct RatRun {
  const PoolConfig& config;
  const learn::GaussianPlaceField& field;
  int rat;
  PoolResult& out;
  std::int64_t steps = 0;

  // The platform of each day: fixed (moved from reference_move_day) or, in the DMP, a new site every day (never
  // the previous day's).
  std::vector<int> schedule(std::mt19937_64& gen, int days) const {
    const PoolScenario& s = config.scenario;
    std::vector<int> site(static_cast<std::size_t>(days));
    for (int d = 0; d < days; ++d) {
      if (config.task == PoolTask::reference) {
        site[static_cast<std::size_t>(d)] =
            s.reference_move_day > 0 && d + 1 >= s.reference_move_day ? s.reference_moved_platform : s.reference_platform;
      } else {
        const auto n = static_cast<std::uint64_t>(s.platforms.size());
        int k = static_cast<int>(learn::uniform_index(gen, d == 0 ? n : n - 1));
        if (d > 0 && k >= site[static_cast<std::size_t>(d - 1)]) ++k;
        site[static_cast<std::size_t>(d)] = k;
      }
    }
    return site;
  }

  // One trial: returns the latency in seconds (the time-out if the platform was not reached).
  double trial(learn::FmdAgent& agent, learn::RandomStream& choices, const std::array<double, 2>& start,
               const std::array<double, 2>& goal) {
    const PoolScenario& s = config.scenario;
    const double step_m = s.speed_mps * s.step_s;
    const int max_steps = static_cast<int>(std::lround(s.timeout_s / s.step_s));
    double x = start[0];
    double y = start[1];
    double heading = std::atan2(-y, -x);  // facing the centre
    learn::FieldActivity now;
    learn::FieldActivity next;
    field.activate(x, y, now);
    agent.new_trial();
    for (int t = 0; t < max_steps; ++t) {
      const int action = agent.choose(now, choices, false);
      const double chosen = agent.direction(action, now);
      // Momentum: the step's direction mixes the previous heading with the chosen one.
      const double hx = s.momentum * std::cos(heading) + (1.0 - s.momentum) * std::cos(chosen);
      const double hy = s.momentum * std::sin(heading) + (1.0 - s.momentum) * std::sin(chosen);
      heading = std::hypot(hx, hy) > 1e-12 ? std::atan2(hy, hx) : chosen;
      double nx = x + step_m * std::cos(heading);
      double ny = y + step_m * std::sin(heading);
      const double r = std::hypot(nx, ny);
      if (r > s.radius_m) {
        // The wall reflects: the point comes back inside by as much as it went out, the heading mirrors about
        // the wall's tangent.
        const double back = std::max(0.0, 2.0 * s.radius_m - r) / r;
        nx *= back;
        ny *= back;
        const double normal = std::atan2(ny, nx);
        heading = 2.0 * (normal + std::numbers::pi / 2.0) - heading;
      }
      field.activate(nx, ny, next);
      const bool found = std::hypot(nx - goal[0], ny - goal[1]) <= s.platform_radius_m;
      agent.learn(now, action, found ? 1.0 : 0.0, found ? nullptr : &next);
      agent.learn_coordinates(now, next, nx - x, ny - y);
      ++steps;
      if (found) {
        agent.store_goal(next);
        return (t + 1) * s.step_s;
      }
      x = nx;
      y = ny;
      std::swap(now, next);
    }
    // Timed out: the rat is put on the platform and sees where it is (the goal's coordinates are stored).
    field.activate(goal[0], goal[1], next);
    agent.store_goal(next);
    return s.timeout_s;
  }

  void run() {
    const PoolScenario& s = config.scenario;
    const int days = config.task == PoolTask::reference ? s.reference_days : s.dmp_days;
    const auto r = static_cast<std::uint64_t>(rat);
    std::mt19937_64 sites(learn::split_seed(config.seed, r, learn::Stream::start_set));
    std::mt19937_64 starts(learn::split_seed(config.seed, r, learn::Stream::start_schedule));
    learn::RandomStream choices = learn::RandomStream::mt(learn::split_seed(config.seed, r, learn::Stream::exploration));
    learn::FmdAgent agent(config.model, field.count());
    const std::vector<int> site = schedule(sites, days);
    for (int d = 0; d < days; ++d) {
      out.platform[static_cast<std::size_t>(rat * days + d)] = site[static_cast<std::size_t>(d)];
      for (int k = 0; k < s.trials_per_day; ++k) {
        const auto start = s.starts[learn::uniform_index(starts, s.starts.size())];
        const double latency = trial(agent, choices, start, s.platforms[static_cast<std::size_t>(site[static_cast<std::size_t>(d)])]);
        out.latency_s[static_cast<std::size_t>((rat * days + d) * s.trials_per_day + k)] = latency;
      }
    }
  }
};

}  // namespace

PoolResult run_pool(const PoolConfig& config) {
  if (config.rats < 1) throw std::invalid_argument("run_pool: rats >= 1");
  const PoolScenario& s = config.scenario;
  const learn::GaussianPlaceField field(s.field);
  PoolResult out;
  out.rats = config.rats;
  out.days = config.task == PoolTask::reference ? s.reference_days : s.dmp_days;
  out.trials_per_day = s.trials_per_day;
  out.latency_s.assign(static_cast<std::size_t>(out.rats * out.days * out.trials_per_day), 0.0);
  out.platform.assign(static_cast<std::size_t>(out.rats * out.days), 0);
  const int threads = std::max(1, std::min(config.rats, config.threads > 0 ? config.threads
                                                                            : static_cast<int>(std::thread::hardware_concurrency())));
  std::atomic<int> next{0};
  std::atomic<std::int64_t> steps{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      for (int rat = next++; rat < config.rats; rat = next++) {
        RatRun run{config, field, rat, out};
        run.run();
        steps += run.steps;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  out.steps = steps;
  return out;
}

}  // namespace wmaze::experiment
