// The experiment catalogue of `wmaze reproduce`: every id and group, declared once. The command's allowed values,
// its help, `--list`, what `all` runs and the unknown-id error are all read from here.
#pragma once

#include <string>
#include <vector>

namespace wmaze::app {

struct CatalogueEntry {
  std::string id;
  std::string group;   // stationary | nonstationary | lab; "group" for an entry that names a group
  std::string thesis;  // where in the thesis (a table or section), or "beyond the thesis"
  std::string title;
  std::string work;    // what it runs at its default trials (cells x trials x episodes)
};

// The experiments in the order `all` runs them, then the lab ones, then the groups.
[[nodiscard]] const std::vector<CatalogueEntry>& catalogue();
[[nodiscard]] const CatalogueEntry* find_in_catalogue(const std::string& id);
// The experiment ids an id stands for: itself, or a group's members (`all`: stationary and nonstationary, in
// order; the lab experiments run on their own). Empty for an unknown id.
[[nodiscard]] std::vector<std::string> experiments_of(const std::string& id);
// Every id and group name, for the option's allowed values.
[[nodiscard]] std::vector<std::string> catalogue_names();
// "unknown experiment "X" (known: ...)".
[[nodiscard]] std::string unknown_experiment(const std::string& id);

}  // namespace wmaze::app
