// The experiment catalogue: one entry per reproduce id and group, with the function that runs it.
#include "reproduce/catalogue.hpp"

#include <cstdio>

#include "reproduce/lab.hpp"
#include "reproduce/models.hpp"
#include "reproduce/moving_platform.hpp"
#include "reproduce/stationary.hpp"

namespace wmaze::app {

const std::vector<CatalogueEntry>& catalogue() {
  static const std::vector<CatalogueEntry> entries = {
      {"sweep-som8", "stationary", "Table 4.4", "8x8 SOM: 2 explorations x 3 learning rates x 6 lambdas",
       "36 cells x 25 trials x 200 episodes", reproduce_sweep_som8},
      {"sweep-som20", "stationary", "Table 4.3", "20x20 SOM: 2 explorations x 3 learning rates x 6 lambdas",
       "36 cells x 25 trials x 200 episodes", reproduce_sweep_som20},
      {"start-noise", "stationary", "Table 4.5", "fixed start order with +-0.5 m, +-5 deg start noise, against none",
       "2 cells x 25 trials x 200 episodes", reproduce_start_noise},
      {"constant-reward", "stationary", "Table 4.6", "goal reward +5 against 1 + (m - n)/10, fixed start order",
       "2 cells x 25 trials x 200 episodes", reproduce_constant_reward},
      {"place-cells", "stationary", "Table 4.7", "4x4 SOM x 20 place cells against the 8x8 SOM alone",
       "2 cells x 8 trials x 2,000 episodes", reproduce_place_cells},
      {"moved-goal-50", "nonstationary", "Figs 4.8-4.11", "the platform moves after 50 episodes, then 400",
       "6 trials x 450 episodes, and baselines", reproduce_moved_goal_50},
      {"moved-goal-100", "nonstationary", "Figs 4.8-4.11", "the platform moves after 100 episodes, then 400",
       "6 trials x 500 episodes, and baselines", reproduce_moved_goal_100},
      {"moved-goal-400", "nonstationary", "Figs 4.8-4.11", "the platform moves after 400 episodes, then 400",
       "6 trials x 800 episodes, and baselines", reproduce_moved_goal_400},
      {"moved-goal-long", "nonstationary", "Fig 4.12", "400 episodes, then 4,000 at the moved platform",
       "5 trials x 4,400 episodes, and baselines", reproduce_moved_goal_long},
      {"two-moves", "nonstationary", "Fig 4.13", "three platform places, 400 episodes each",
       "10 trials x 1,200 episodes, and baselines", reproduce_two_moves},
      {"move-and-back", "nonstationary", "Fig 4.14", "the platform moves and comes back, 400 episodes each",
       "10 trials x 1,200 episodes, and baselines", reproduce_move_and_back},
      {"adaptive-rates", "nonstationary", "Fig 4.15", "as moved-goal-400 with adaptive learning and exploration rates",
       "6 trials x 800 episodes, and baselines", reproduce_adaptive_rates},
      {"forgetting-two-moves", "nonstationary", "Fig 4.16", "two-moves with forgetting (both readings)",
       "10 trials x 1,200 episodes per reading, and baselines", reproduce_forgetting_two_moves},
      {"forgetting-move-and-back", "nonstationary", "Fig 4.17", "move-and-back with forgetting (both readings)",
       "10 trials x 1,200 episodes per reading, and baselines", reproduce_forgetting_move_and_back},
      {"mlp", "nonstationary", "§4.2.1.5", "the TD(lambda) multilayer perceptron, structures (a) and (b)",
       "2 structures x 25 trials x 100 episodes", reproduce_mlp},
      {"nonstationary-compare", "nonstationary", "beyond the thesis",
       "no adaptation, reset, forgetting, adaptive rates and change-point decay on the same schedules",
       "3 schedules x 5 methods x 30 trials", reproduce_nonstationary_compare},
      {"fmd-reference", "models", "Foster et al. 2000", "FMD actor-critic and coordinates: reference memory task in their pool",
       "2 models x 20 rats x 9 days x 4 trials", reproduce_fmd_reference, false, true},
      {"fmd-dmp", "models", "Foster et al. 2000", "FMD: delayed matching-to-place, a new platform every day",
       "2 models x 20 rats x 9 days x 4 trials", reproduce_fmd_dmp, false, true},
      {"models-compare", "models", "beyond the thesis",
       "WMtk (with and without forgetting), fmd-ac, fmd-coord and SR on the stationary and moving-platform tasks",
       "6 learners x (10 trials x 200 episodes + 2 schedules x 10 trials x 1,200 episodes, and baselines)", reproduce_models_compare, false},
      {"lab-single-corner", "lab", "Table 4.1", "rendered cameras through the vision pipeline, one corner",
       "4 trials x 180 episodes (15-40 s a trial)", reproduce_lab_single_corner, true, true, true},
      {"lab-four-corner", "lab", "Table 4.2", "rendered cameras through the vision pipeline, four corners",
       "4 trials x 180 episodes (15-40 s a trial)", reproduce_lab_four_corner, true, true, true},
      {"stationary", "group", "§4.2.1", "every stationary experiment", ""},
      {"nonstationary", "group", "§4.2.2", "every non-stationary experiment and the comparison", ""},
      {"lab", "group", "§4.1", "both lab experiments", ""},
      {"models", "group", "beyond the thesis", "the field's other water-maze models (docs/models.md)", ""},
      {"all", "group", "§4.2", "the stationary and non-stationary experiments (the lab ones run on their own)", ""},
  };
  return entries;
}

const CatalogueEntry* find_in_catalogue(const std::string& id) {
  for (const CatalogueEntry& e : catalogue()) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

std::vector<std::string> experiments_of(const std::string& id) {
  const CatalogueEntry* e = find_in_catalogue(id);
  if (e == nullptr) return {};
  if (e->group != "group") return {id};
  std::vector<std::string> ids;
  for (const CatalogueEntry& x : catalogue()) {
    const bool member = id == "all" ? (x.group == "stationary" || x.group == "nonstationary") : x.group == id;
    if (member) ids.push_back(x.id);
  }
  return ids;
}

std::vector<std::string> ids_in_group(const std::string& group) {
  std::vector<std::string> ids;
  for (const CatalogueEntry& x : catalogue()) {
    if (x.group == group) ids.push_back(x.id);
  }
  return ids;
}

std::vector<std::string> catalogue_names() {
  std::vector<std::string> names;
  for (const CatalogueEntry& e : catalogue()) names.push_back(e.id);
  return names;
}

std::string unknown_experiment(const std::string& id) {
  std::string msg = "unknown experiment \"" + id + "\" (known:";
  for (const CatalogueEntry& e : catalogue()) msg += " " + e.id;
  return msg + ")";
}

namespace {

// "12.3 s (2 trials, 2026-12-21)" from a measured_times entry; "" when there is none.
std::string measured(const nlohmann::json& times, const std::string& id) {
  if (!times.contains(id)) return "";
  const nlohmann::json& t = times.at(id);
  char buf[96];
  const int trials = t.value("trials", 0);
  const std::string when = t.value("when", std::string()).substr(0, 10);
  std::snprintf(buf, sizeof buf, "%.1f s (%s, %s)", t.value("wall_s", 0.0),
                trials > 0 ? (std::to_string(trials) + " trials").c_str() : "default trials", when.c_str());
  return buf;
}

}  // namespace

void print_catalogue(bool json, const nlohmann::json& times) {
  if (json) {
    nlohmann::json j = nlohmann::json::array();
    for (const CatalogueEntry& e : catalogue()) {
      nlohmann::json x = {{"id", e.id},       {"group", e.group}, {"thesis", e.thesis},
                          {"title", e.title}, {"work", e.work},   {"runs", experiments_of(e.id)}};
      if (times.contains(e.id)) x["measured"] = times.at(e.id);
      j.push_back(x);
    }
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("%-26s %-14s %-18s %s\n", "id", "group", "thesis", "what (work at the default trials); last wall time here");
  for (const CatalogueEntry& e : catalogue()) {
    if (e.group == "group") {
      std::string members;
      for (const std::string& id : experiments_of(e.id)) members += " " + id;
      std::printf("%-26s %-14s %-18s %s:%s\n", e.id.c_str(), "(group)", e.thesis.c_str(), e.title.c_str(), members.c_str());
    } else {
      const std::string t = measured(times, e.id);
      std::printf("%-26s %-14s %-18s %s (%s)%s%s\n", e.id.c_str(), e.group.c_str(), e.thesis.c_str(), e.title.c_str(),
                  e.work.c_str(), t.empty() ? "" : "; ", t.c_str());
    }
  }
}

}  // namespace wmaze::app
