// repo::outside_references: find "../" runs that climb out of the source tree, and names of the workplace's folders.
#include "outside_paths.hpp"

#include <algorithm>
#include <array>
#include <regex>
#include <sstream>

namespace wmaze::repo {

namespace {

// Variables that stand for the source root in CMake files and presets.
const std::regex kRootPrefixed(
    R"(\$\{(?:PROJECT_SOURCE_DIR|CMAKE_SOURCE_DIR|sourceDir|WMAZE_SOURCE_DIR)\}/((?:\.\./)*\.\.)(?![A-Za-z0-9_.]))");
// A run of ".." segments that starts a path (or follows some base we cannot read, taken as the file's folder).
const std::regex kClimb(R"((?:^|[\s"'`(=:<\[,/])((?:\.\./)*\.\.)(?=/|$|[^A-Za-z0-9_.\-]))");

// Names that only exist beside the repository on the machines it was written on. Built from pieces so that this
// file does not name them itself.
const std::array<std::string, 4> kForeignNames = {
    std::string("shared") + "/spec", std::string("shared") + "/conformance", std::string("shared") + "/reference",
    std::string("/") + "work/"};

int segments(const std::string& climb) { return static_cast<int>(std::count(climb.begin(), climb.end(), '/')) + 1; }

int folder_depth(const std::string& file) { return static_cast<int>(std::count(file.begin(), file.end(), '/')); }

}  // namespace

std::vector<OutsideReference> outside_references(std::string_view text, const std::string& file) {
  std::vector<OutsideReference> found;
  const int depth = folder_depth(file);
  std::istringstream in{std::string(text)};
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    auto add = [&](const std::string& what) { found.push_back({file, number, what}); };
    bool flagged = false;
    for (std::sregex_iterator it(line.begin(), line.end(), kRootPrefixed), end; it != end; ++it) {
      add(it->str());
      flagged = true;
    }
    if (!flagged) {
      for (std::sregex_iterator it(line.begin(), line.end(), kClimb), end; it != end; ++it) {
        if (segments((*it)[1].str()) > depth) {
          add((*it)[1].str() + line.substr(static_cast<std::size_t>(it->position(1) + it->length(1)), 40));
          flagged = true;
        }
      }
    }
    if (!flagged) {
      for (const std::string& name : kForeignNames)
        if (line.find(name) != std::string::npos) add(name);
    }
  }
  return found;
}

std::vector<OutsideReference> scan_tree(const std::vector<TextFile>& files) {
  std::vector<OutsideReference> found;
  for (const TextFile& f : files) {
    const auto refs = outside_references(f.text, f.path);
    found.insert(found.end(), refs.begin(), refs.end());
  }
  return found;
}

}  // namespace wmaze::repo
