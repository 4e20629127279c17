// Summaries and run folders.
#include "results.hpp"

#include <array>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace wmaze::experiment {

namespace {

// Two-sided 95% quantiles of Student's t for 1..10 degrees of freedom (standard table values).
constexpr std::array<double, 10> kT95Small = {12.706205, 4.302653, 3.182446, 2.776445, 2.570582,
                                              2.446912,  2.364624, 2.306004, 2.262157, 2.228139};

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) {
    s += x;
  }
  return s / static_cast<double>(v.size());
}

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) {
    return 0.0;
  }
  const double m = mean_of(v);
  double ss = 0.0;
  for (const double x : v) {
    ss += (x - m) * (x - m);
  }
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

MeanCi mean_ci(const std::vector<double>& units) {
  MeanCi m;
  m.n = static_cast<int>(units.size());
  if (units.empty()) return m;
  m.mean = mean_of(units);
  if (units.size() >= 2) {
    m.standard_error = sample_sd(units) / std::sqrt(static_cast<double>(units.size()));
    m.half_width = t_critical_95(m.n - 1) * m.standard_error;
  }
  m.low = m.mean - m.half_width;
  m.high = m.mean + m.half_width;
  return m;
}

namespace {

const char* schedule_name(ScheduleKind k) { return k == ScheduleKind::fixed_order ? "fixed_order" : "balanced_random"; }

nlohmann::json to_json(const StartSchedule& s) {
  nlohmann::json starts = nlohmann::json::array();
  for (const auto& p : s.starts) {
    nlohmann::json j = {{"x_m", p.x_m}, {"y_m", p.y_m}};
    j["heading_rad"] = p.heading_rad ? nlohmann::json(*p.heading_rad) : nlohmann::json("facing_centre");
    starts.push_back(j);
  }
  return {{"kind", schedule_name(s.kind)},
          {"block", s.block},
          {"noise", {{"position_m", s.noise.position_m}, {"heading_rad", s.noise.heading_rad}}},
          {"starts", starts}};
}

nlohmann::json goal_schedule_json(const std::vector<GoalMove>& moves) {
  nlohmann::json j = nlohmann::json::array();
  for (const GoalMove& m : moves) {
    j.push_back({{"episode", m.episode}, {"x_m", m.x_m}, {"y_m", m.y_m}});
  }
  return j;
}

}  // namespace

double t_critical_95(int df) {
  if (df < 1) {
    throw std::invalid_argument("t_critical_95: df must be >= 1");
  }
  if (df <= static_cast<int>(kT95Small.size())) {
    return kT95Small[static_cast<std::size_t>(df - 1)];
  }
  // Cornish-Fisher expansion of the t quantile around the normal one, four terms in 1/df
  // (Abramowitz & Stegun 26.7.5): error below 1e-5 from df 11 on, shrinking as 1/df^5.
  constexpr double z = 1.959963984540054;  // normal 97.5% quantile
  constexpr double z2 = z * z;
  constexpr double z3 = z2 * z;
  constexpr double z5 = z3 * z2;
  constexpr double z7 = z5 * z2;
  constexpr double z9 = z7 * z2;
  const double inv = 1.0 / static_cast<double>(df);
  const double g1 = (z3 + z) / 4.0;
  const double g2 = (5.0 * z5 + 16.0 * z3 + 3.0 * z) / 96.0;
  const double g3 = (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / 384.0;
  const double g4 = (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) / 92160.0;
  return z + inv * (g1 + inv * (g2 + inv * (g3 + inv * g4)));
}

std::optional<PhaseSummary> summarise(const ExperimentResult& result, Phase phase) {
  std::vector<std::vector<const EpisodeRecord*>> by_trial(static_cast<std::size_t>(result.trials));
  int episodes = 0;
  for (const auto& e : result.episodes) {
    if (e.phase == phase) {
      by_trial.at(static_cast<std::size_t>(e.trial)).push_back(&e);
      ++episodes;
    }
  }
  if (episodes == 0) {
    return std::nullopt;
  }
  PhaseSummary s;
  s.phase = phase;
  s.episodes = episodes;
  std::vector<double> trial_means;
  std::vector<double> all_moves;
  int solved_all = 0;
  double reward = 0.0;
  for (const auto& rows : by_trial) {
    if (rows.empty()) {
      continue;
    }
    double sum = 0.0;
    bool all_found = true;
    for (const auto* e : rows) {
      sum += e->moves;
      all_moves.push_back(e->moves);
      reward += e->total_reward;
      if (!e->found) {
        ++s.not_found;
        all_found = false;
      }
    }
    trial_means.push_back(sum / static_cast<double>(rows.size()));
    solved_all += all_found ? 1 : 0;
  }
  s.trials = static_cast<int>(trial_means.size());
  s.mean_moves = mean_of(all_moves);
  const std::vector<double>& unit = s.trials >= 2 ? trial_means : all_moves;
  if (unit.size() >= 2) {
    // Centred on the mean over all episodes (equal to the units' mean when every trial has as many episodes).
    const MeanCi u = mean_ci(unit);
    s.standard_error = u.standard_error;
    s.ci95_low = s.mean_moves - u.half_width;
    s.ci95_high = s.mean_moves + u.half_width;
  } else {
    s.ci95_low = s.ci95_high = s.mean_moves;
  }
  s.not_found_share = static_cast<double>(s.not_found) / episodes;
  s.solved_all_share = static_cast<double>(solved_all) / s.trials;
  s.mean_total_reward = reward / episodes;
  return s;
}

std::vector<PhaseSummary> summarise_all(const ExperimentResult& result) {
  std::vector<PhaseSummary> out;
  for (const Phase p : {Phase::untrained, Phase::training, Phase::evaluation}) {
    if (auto s = summarise(result, p)) {
      out.push_back(*s);
    }
  }
  return out;
}

namespace {

nlohmann::json nonstationary_json(const learn::NonStationaryParams& ns) {
  return {{"method", learn::to_string(ns.method)},
          {"trend", {{"long_n", ns.trend.long_n}, {"short_n", ns.trend.short_n}, {"median_m", ns.trend.median_m}}},
          {"forgetting",
           {{"epsilon", ns.forgetting.epsilon}, {"eta", ns.forgetting.eta}, {"when", learn::to_string(ns.forgetting.when)}}},
          {"adaptive_rates",
           {{"k_alpha", ns.rates.k_alpha}, {"k_epsilon", ns.rates.k_epsilon}, {"q_alpha", ns.rates.q_alpha},
            {"q_epsilon", ns.rates.q_epsilon}, {"d", ns.rates.d}, {"alpha_max", ns.rates.alpha_max},
            {"epsilon_max", ns.rates.epsilon_max}, {"epsilon_f", ns.rates.epsilon_f}}},
          {"change_point",
           {{"drift", ns.change_point.drift}, {"threshold", ns.change_point.threshold},
            {"min_episodes", ns.change_point.min_episodes}, {"decay", ns.change_point.decay}}}};
}

nlohmann::json mlp_json(const learn::TdMlpParams& m) {
  return {{"structure", learn::to_string(m.structure)},
          {"perception_size", m.perception_size},
          {"actions", m.actions},
          {"hidden", m.hidden},
          {"hidden_activation", learn::to_string(m.hidden_activation)},
          {"learning_rate", m.learning_rate},
          {"lambda", m.lambda},
          {"gamma", m.gamma},
          {"exploration", m.exploration},
          {"input_scale", m.input_scale},
          {"init_range", m.init_range},
          {"output_bias", m.output_bias},
          {"trace", learn::to_string(m.trace)},
          {"target", m.target == learn::MlpTarget::q_max ? "q_max" : "sarsa"}};
}

nlohmann::json fmd_json(const LearnerConfig& l) {
  const auto& f = l.fmd;
  return {{"directions", f.model.directions},
          {"gamma", f.model.gamma},
          {"critic_rate", f.model.critic_rate},
          {"actor_rate", f.model.actor_rate},
          {"softmax_factor", f.model.softmax_factor},
          {"coordinates", l.kind == LearnerKind::fmd_coord},
          {"coord_rate", f.model.coord_rate},
          {"coord_lambda", f.model.coord_lambda},
          {"field_sigma_m", f.field.sigma_m},
          {"field_spacing_m", f.field.spacing_m},
          {"field_cutoff_sigmas", f.field.cutoff_sigmas},
          {"action_turns_rad", f.action_turns_rad}};
}

// The learner: its kind, random generator and reward, and the parameters of that kind.
nlohmann::json learner_json(const LearnerConfig& l) {
  nlohmann::json learner = {
      {"kind", to_string(l.kind)},
      {"rng", l.rng == RngMode::glibc ? "glibc" : "project"},
      {"reward",
       {{"kind", l.reward.kind == learn::RewardKind::original ? "original" : "constant"},
        {"constant_goal_reward", l.reward.constant_goal_reward}}},
  };
  if (l.kind == LearnerKind::wmtk) {
    const auto& cp = l.critic;
    learner["critic"] = {{"coding", learn::to_string(cp.coding)}, {"chunks", cp.chunks},
                         {"learning_rate", cp.learning_rate},     {"lambda", cp.lambda},
                         {"gamma", cp.gamma},                     {"exploration", cp.exploration},
                         {"initial_mean", cp.initial_mean},       {"initial_spread", cp.initial_spread}};
    if (l.nonstationary.method != learn::Adaptation::none) learner["nonstationary"] = nonstationary_json(l.nonstationary);
  } else if (l.kind == LearnerKind::td_mlp) {
    learner["mlp"] = mlp_json(l.mlp);
  } else if (l.kind == LearnerKind::fmd_ac || l.kind == LearnerKind::fmd_coord) {
    learner["fmd"] = fmd_json(l);
  } else if (l.kind == LearnerKind::sr) {
    const auto& r = l.sr;
    learner["sr"] = {{"states", r.place_cells ? "place-cells" : "som"},
                     {"cells", {r.cells_x, r.cells_y}},
                     {"directions", r.directions},
                     {"gamma", r.model.gamma},
                     {"sr_rate", r.model.sr_rate},
                     {"reward_rate", r.model.reward_rate},
                     {"exploration", r.model.exploration}};
  } else {
    const auto& nq = l.naive_q;
    learner["naive_q"] = {{"actions", nq.actions},           {"learning_rate", nq.learning_rate},
                          {"lambda", nq.lambda},             {"gamma", nq.gamma},
                          {"exploration", nq.exploration},   {"initial_mean", nq.initial_mean},
                          {"initial_spread", nq.initial_spread}, {"gamma_in_trace", nq.gamma_in_trace},
                          {"replacing", nq.replacing}};
  }
  return learner;
}

}  // namespace

nlohmann::json to_json(const ExperimentConfig& c) {
  const nlohmann::json learner = learner_json(c.learner);
  return {{"seed", c.seed},
          {"seed_split", "splitmix64(splitmix64(splitmix64(seed) + trial) + stream)"},
          {"trials", c.trials},
          {"training_episodes", c.training_episodes},
          {"evaluation_episodes", c.evaluation_episodes},
          {"max_moves", c.max_moves},
          {"untrained_level", c.untrained_level},
          {"moves_definition", "actions executed, including the one landing on the platform; max_moves if not found"},
          {"learner", learner},
          {"bounds",
           {{"x_min_m", c.bounds.x_min_m},
            {"x_max_m", c.bounds.x_max_m},
            {"y_min_m", c.bounds.y_min_m},
            {"y_max_m", c.bounds.y_max_m}}},
          {"training_starts", to_json(c.training_starts)},
          {"evaluation_starts", to_json(c.evaluation_starts)},
          {"goal_schedule", goal_schedule_json(c.goal_schedule)}};
}

nlohmann::json to_json(const PhaseSummary& s) {
  return {{"phase", to_string(s.phase)},
          {"trials", s.trials},
          {"episodes", s.episodes},
          {"mean_moves", s.mean_moves},
          {"standard_error", s.standard_error},
          {"ci95", {s.ci95_low, s.ci95_high}},
          {"ci_unit", s.trials >= 2 ? "per-trial means" : "episodes"},
          {"not_found", s.not_found},
          {"not_found_share", s.not_found_share},
          {"solved_all_share", s.solved_all_share},
          {"mean_total_reward", s.mean_total_reward}};
}

std::vector<std::pair<std::string, std::string>> run_folder_files(const ExperimentConfig& config,
                                                                  const ExperimentResult& result,
                                                                  const nlohmann::json& extra,
                                                                  const nlohmann::json& summary_extra) {
  std::vector<std::pair<std::string, std::string>> files;
  nlohmann::json params = to_json(config);
  params.update(extra);
  files.emplace_back("parameters.json", params.dump(2) + "\n");

  std::string csv =
      "trial,phase,episode,start_index,start_x_m,start_y_m,start_heading_rad,moves,found,total_reward,obstacles,"
      "empty_choices,goal_segment\n";
  for (const auto& e : result.episodes) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", e.trial, to_string(e.phase), e.episode,
                       e.start_index, e.start.x_m, e.start.y_m, e.start.heading_rad, e.moves, e.found ? 1 : 0,
                       e.total_reward, e.obstacles, e.empty_choices, e.goal_segment);
  }
  files.emplace_back("episodes.csv", std::move(csv));

  nlohmann::json phases = nlohmann::json::array();
  for (const auto& s : summarise_all(result)) {
    phases.push_back(to_json(s));
  }
  nlohmann::json summary{{"trials", result.trials}, {"phases", phases}};
  summary.update(summary_extra);
  files.emplace_back("summary.json", summary.dump(2) + "\n");
  if (!result.paths.empty()) {
    // One row per pose: the start (step 0), then after every move.
    std::string paths = "trial,phase,episode,goal_x_m,goal_y_m,moves,found,step,x_m,y_m,heading_rad\n";
    for (const RecordedPath& rp : result.paths) {
      for (std::size_t k = 0; k < rp.poses.size(); ++k) {
        const Pose& q = rp.poses[k];
        paths += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", rp.trial, to_string(rp.phase), rp.episode,
                             rp.goal_x_m, rp.goal_y_m, rp.moves, rp.found ? 1 : 0, k, q.x_m, q.y_m, q.heading_rad);
      }
    }
    files.emplace_back("paths.csv", std::move(paths));
  }
  return files;
}

void write_run_folder(const std::filesystem::path& folder, const ExperimentConfig& config,
                      const ExperimentResult& result, const nlohmann::json& extra,
                      const nlohmann::json& summary_extra) {
  for (const char* name : {"parameters.json", "episodes.csv", "summary.json", "paths.csv"}) {
    const auto p = folder / name;
    if (std::filesystem::exists(p)) {
      throw std::runtime_error(p.string() + ": already exists; choose another output folder");
    }
  }
  std::filesystem::create_directories(folder);
  for (const auto& [name, text] : run_folder_files(config, result, extra, summary_extra)) {
    const auto p = folder / name;
    std::ofstream out(p);
    out << text;
    if (!out) {
      throw std::runtime_error(p.string() + ": write failed");
    }
  }
}

}  // namespace wmaze::experiment
