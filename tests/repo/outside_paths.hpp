// The check that the source tree names no path outside itself (a clone has nothing beside it).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tree.hpp"

namespace wmaze::repo {

struct OutsideReference {
  std::string file;  // relative to the source root
  int line = 0;
  std::string text;  // the offending path as written
};

// Paths in one file's text that leave the source tree: a run of "../" that climbs above the root from the
// file's folder (or from the root, after ${PROJECT_SOURCE_DIR}-like prefixes), the sibling spec folder by name,
// and absolute paths into the workplace.
[[nodiscard]] std::vector<OutsideReference> outside_references(std::string_view text, const std::string& file);

// The same over the repository's text files.
[[nodiscard]] std::vector<OutsideReference> scan_tree(const std::vector<TextFile>& files);

}  // namespace wmaze::repo
