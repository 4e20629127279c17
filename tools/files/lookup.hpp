// The one lookup of the files shipped with the sources (scenarios, vision configs), the same for every program.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace wmaze::files {

struct Lookup {
  std::filesystem::path found;               // empty when none of `tried` exists
  std::vector<std::filesystem::path> tried;  // in the order looked at
  // " (looked for: A B C)", for messages.
  [[nodiscard]] std::string tried_text() const;
};

// A shipped file by its path in the source tree, e.g. "scenarios/vision/lab.toml", looked for in this order:
// under the working directory, beside the program (build/bin/../../, the tree it was built in, wherever that
// tree has moved) and in the source tree the program was built from.
[[nodiscard]] Lookup find_shipped(const std::filesystem::path& relative);
// A scenario: a name is scenarios/NAME.toml through find_shipped; anything with a '/' or ending in ".toml" is a
// path, taken as given.
[[nodiscard]] Lookup find_scenario(std::string_view name_or_path);

}  // namespace wmaze::files
