// The check that every citation of a design note names a doc of the repository and a section it has.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace wmaze::repo {

struct BrokenCitation {
  std::string file;
  int line = 0;
  std::string why;
};

// docs/<name>.md -> the numbers of its numbered headings ("## 3.2 Title" gives "3.2").
using DocSections = std::map<std::string, std::set<std::string>>;

[[nodiscard]] std::set<std::string> numbered_headings(std::string_view markdown);

// Citations in one file: `docs/X.md` must exist; `docs/X.md §N` (and chains like "§2, §3.1-§4") must name a heading
// of X; inside a doc that numbers its sections a bare §N means that doc ("thesis §N" is the thesis'); the specs'
// own file names, which are not in the repository, are never cited.
[[nodiscard]] std::vector<BrokenCitation> broken_citations(std::string_view text, const std::string& file,
                                                           const DocSections& docs);

}  // namespace wmaze::repo
