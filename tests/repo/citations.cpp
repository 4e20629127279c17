// repo::broken_citations: docs/X.md §N references against the numbered headings of docs/.
#include "citations.hpp"

#include <regex>
#include <sstream>

namespace wmaze::repo {

namespace {
const std::regex kHeading(R"(^#+\s+(\d+(?:\.\d+)*)\.?\s)");
const std::string kRef = R"(§\d+(?:\.\d+)*)";
// An owner (a doc's path, "thesis ", or nothing), then one reference and any joined to it.
const std::regex kChain("(`?docs/([a-z_]+)\\.md`?\\s+|([Tt]hesis\\s+)|)(" + kRef + "(?:(?:, | and |-|/)" + kRef +
                        ")*)");
const std::regex kRefOnly(kRef);
const std::regex kDocName(R"(docs/([a-z_]+)\.md)");
// The specification files the repository was written from; its own notes replace them.
const std::regex kSpecName(R"(\b(ARCOS|LEARNING|EXPERIMENTS|PROTOCOL|DESIGN)\.md\b)");
}  // namespace

std::set<std::string> numbered_headings(std::string_view markdown) {
  std::set<std::string> out;
  std::istringstream in{std::string(markdown)};
  std::string line;
  bool fenced = false;
  while (std::getline(in, line)) {
    if (line.starts_with("```")) fenced = !fenced;
    std::smatch m;
    if (!fenced && std::regex_search(line, m, kHeading)) out.insert(m[1].str());
  }
  return out;
}

std::vector<BrokenCitation> broken_citations(std::string_view text, const std::string& file, const DocSections& docs) {
  std::vector<BrokenCitation> out;
  std::string own;
  if (file.starts_with("docs/") && file.ends_with(".md") && file.find('/', 5) == std::string::npos) {
    const std::string stem = file.substr(5, file.size() - 8);
    if (auto it = docs.find(stem); it != docs.end() && !it->second.empty()) own = stem;
  }
  std::istringstream in{std::string(text)};
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    auto add = [&](const std::string& why) { out.push_back({file, n, why}); };
    for (std::sregex_iterator it(line.begin(), line.end(), kSpecName), end; it != end; ++it)
      add("cites " + it->str() + ", which is not in the repository");
    for (std::sregex_iterator it(line.begin(), line.end(), kDocName), end; it != end; ++it)
      if (!docs.contains((*it)[1].str())) add(it->str() + " does not exist");
    for (std::sregex_iterator it(line.begin(), line.end(), kChain), end; it != end; ++it) {
      if ((*it)[3].matched) continue;  // the thesis' own numbering
      const std::string doc = (*it)[2].matched ? (*it)[2].str() : own;
      const auto d = docs.find(doc);
      if (doc.empty() || d == docs.end()) continue;
      const std::string refs = (*it)[4].str();
      for (std::sregex_iterator r(refs.begin(), refs.end(), kRefOnly), rend; r != rend; ++r) {
        // "§" is two bytes in UTF-8.
        const std::string number = r->str().substr(std::string("§").size());
        if (!d->second.contains(number)) add("docs/" + doc + ".md has no section §" + number);
      }
    }
  }
  return out;
}

}  // namespace wmaze::repo
