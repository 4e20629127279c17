// The shipped-file lookup.
#include "files/lookup.hpp"

#include <algorithm>
#include <system_error>

namespace wmaze::files {

namespace {

std::filesystem::path program_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : exe.parent_path();
}

Lookup first_of(const std::vector<std::filesystem::path>& candidates) {
  Lookup l;
  for (const auto& candidate : candidates) {
    const std::filesystem::path c = candidate.lexically_normal();
    if (std::find(l.tried.begin(), l.tried.end(), c) != l.tried.end()) continue;  // the same place twice
    l.tried.push_back(c);
    std::error_code ec;
    if (l.found.empty() && std::filesystem::is_regular_file(c, ec)) l.found = c;
  }
  return l;
}

}  // namespace

std::string Lookup::tried_text() const {
  std::string s = " (looked for:";
  for (const auto& t : tried) {
    s.push_back(' ');
    s.append(t.string());
  }
  s.push_back(')');
  return s;
}

Lookup find_shipped(const std::filesystem::path& relative) {
  return first_of({relative, program_dir() / ".." / ".." / relative, std::filesystem::path(WMAZE_SOURCE_DIR) / relative});
}

Lookup find_scenario(std::string_view name_or_path) {
  const std::string s(name_or_path);
  if (s.find('/') != std::string::npos || s.ends_with(".toml")) return first_of({std::filesystem::path(s)});
  return find_shipped(std::filesystem::path("scenarios") / (s + ".toml"));
}

}  // namespace wmaze::files
