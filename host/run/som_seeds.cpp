// Trials spread over several SOMs: the intervals then include the variance the SOM itself brings.
#include <algorithm>
#include <cmath>

#include "experiment/results.hpp"

#include "learn/random.hpp"
#include "run/run_options.hpp"

namespace wmaze::app {

std::uint64_t som_seed(std::uint64_t seed, int k) {
  return k == 0 ? seed : learn::splitmix64(learn::splitmix64(seed) ^ (0x50D5EED5ULL + static_cast<std::uint64_t>(k)));
}

RunResult run_over_soms(const RunOptions& o, const Prepared& p, const experiment::ProgressFn& progress) {
  const int n = std::min(o.som_seeds, o.trials);
  RunResult out;
  experiment::Progress total;
  total.trials_total = o.trials;
  std::int64_t episodes_before = 0;
  std::vector<experiment::EpisodeRecord> episodes;
  for (int k = 0; k < n; ++k) {
    RunOptions ok = o;
    ok.som_seeds = 1;
    ok.seed = som_seed(o.seed, k);
    ok.trials = (o.trials - k + n - 1) / n;  // trials k, k + n, k + 2n, ...
    const Prepared own = k == 0 ? Prepared{} : prepare(ok, p.scenario);
    const Prepared& pk = k == 0 ? p : own;
    const RunResult r = run(ok, pk, [&](const experiment::Progress& pr) {
      if (!progress) return;
      experiment::Progress q = pr;
      q.trials_total = o.trials;
      q.episodes_total = pr.episodes_total * o.trials / std::max(1, ok.trials);
      q.episodes_done = episodes_before + pr.episodes_done;
      progress(q);
    });
    episodes_before += static_cast<std::int64_t>(r.result.episodes.size());
    if (k == 0) out.config = r.config;
    for (experiment::EpisodeRecord e : r.result.episodes) {
      e.trial = e.trial * n + k;
      episodes.push_back(e);
    }
    for (experiment::RecordedPath path : r.result.paths) {
      path.trial = path.trial * n + k;
      out.result.paths.push_back(std::move(path));
    }
    for (experiment::EpisodeRedo redo : r.result.redos) {
      redo.trial = redo.trial * n + k;
      out.result.redos.push_back(std::move(redo));
    }
  }
  // Ordered as one run's: by trial, then phase, then episode (stable: each trial's own order is kept).
  std::stable_sort(episodes.begin(), episodes.end(),
                   [](const auto& a, const auto& b) { return a.trial < b.trial; });
  out.config.trials = o.trials;
  out.result.trials = o.trials;
  out.result.episodes = std::move(episodes);
  std::stable_sort(out.result.paths.begin(), out.result.paths.end(),
                   [](const auto& a, const auto& b) { return a.trial < b.trial; });
  std::stable_sort(out.result.redos.begin(), out.result.redos.end(),
                   [](const auto& a, const auto& b) { return a.trial < b.trial; });
  out.untrained = experiment::summarise(out.result, experiment::Phase::untrained);
  out.training = experiment::summarise(out.result, experiment::Phase::training);
  out.evaluation = experiment::summarise(out.result, experiment::Phase::evaluation);
  return out;
}

std::optional<experiment::PhaseSummary> summarise_over_soms(const experiment::ExperimentResult& r,
                                                           experiment::Phase phase, int soms) {
  std::optional<experiment::PhaseSummary> whole = experiment::summarise(r, phase);
  if (!whole || soms < 2) return std::nullopt;
  // Per trial, then per SOM: the mean of its trials' means.
  std::vector<double> sum(static_cast<std::size_t>(r.trials), 0.0);
  std::vector<int> count(static_cast<std::size_t>(r.trials), 0);
  for (const auto& e : r.episodes) {
    if (e.phase != phase) continue;
    sum[static_cast<std::size_t>(e.trial)] += e.moves;
    ++count[static_cast<std::size_t>(e.trial)];
  }
  std::vector<double> som_sum(static_cast<std::size_t>(soms), 0.0);
  std::vector<int> som_trials(static_cast<std::size_t>(soms), 0);
  for (int t = 0; t < r.trials; ++t) {
    if (count[static_cast<std::size_t>(t)] == 0) continue;
    som_sum[static_cast<std::size_t>(t % soms)] += sum[static_cast<std::size_t>(t)] / count[static_cast<std::size_t>(t)];
    ++som_trials[static_cast<std::size_t>(t % soms)];
  }
  std::vector<double> means;
  for (int k = 0; k < soms; ++k) {
    if (som_trials[static_cast<std::size_t>(k)] > 0) means.push_back(som_sum[static_cast<std::size_t>(k)] / som_trials[static_cast<std::size_t>(k)]);
  }
  if (means.size() < 2) return std::nullopt;
  const experiment::MeanCi m = experiment::mean_ci(means);
  whole->mean_moves = m.mean;
  whole->standard_error = m.standard_error;
  whole->ci95_low = m.low;
  whole->ci95_high = m.high;
  return whole;
}

}  // namespace wmaze::app
