// repo::text_files: the repository's own text files (no build trees, .git, recorded data or binary inputs).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wmaze::repo {

struct TextFile {
  std::string path;  // relative to the root, with '/'
  std::string text;
};

[[nodiscard]] std::vector<TextFile> text_files(const std::filesystem::path& root);

}  // namespace wmaze::repo
