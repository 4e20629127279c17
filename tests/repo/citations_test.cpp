// Every citation of a design note resolves to a doc of the repository and a section it has.
#include "citations.hpp"

#include <gtest/gtest.h>

#include "tree.hpp"

namespace wmaze::repo {
namespace {

const DocSections kDocs = {{"arcos", {"1", "3", "3.2"}}, {"world", {}}};
// Citations assembled at run time, so that this file does not cite anything itself.
const std::string kArcos = std::string("docs/") + "arcos.md";

TEST(Citations, reads_numbered_headings_outside_code_fences) {
  EXPECT_EQ(numbered_headings("# Title\n## 1. One\n### 1.2 Two\n```\n## 9 not a heading\n```\n## Plain\n"),
            (std::set<std::string>{"1", "1.2"}));
}

TEST(Citations, a_section_the_doc_does_not_have_is_broken) {
  EXPECT_TRUE(broken_citations("// see " + kArcos + " §3.2\n", "host/a.cpp", kDocs).empty());
  const auto bad = broken_citations("ok\n// " + kArcos + " §2, §3\n", "host/a.cpp", kDocs);
  ASSERT_EQ(bad.size(), 1U);
  EXPECT_EQ(bad[0].line, 2);
  EXPECT_EQ(bad[0].why, kArcos + " has no section §2");
}

TEST(Citations, a_missing_doc_or_a_spec_name_is_broken) {
  EXPECT_EQ(broken_citations("see " + std::string("docs/") + "nowhere.md\n", "README.md", kDocs).size(), 1U);
  EXPECT_EQ(broken_citations(std::string("per ARCOS") + ".md §3\n", "host/a.cpp", kDocs).size(), 1U);
}

TEST(Citations, bare_sections_mean_the_doc_itself_and_thesis_sections_are_the_thesis) {
  EXPECT_EQ(broken_citations("as in §4\n", "docs/arcos.md", kDocs).size(), 1U);
  EXPECT_TRUE(broken_citations("as in §1 and thesis §4.2.1\n", "docs/arcos.md", kDocs).empty());
  EXPECT_TRUE(broken_citations("as in §4\n", "host/a.cpp", kDocs).empty());
}

TEST(SourceTree, every_doc_citation_resolves) {
  const std::vector<TextFile> files = text_files(WMAZE_SOURCE_DIR);
  DocSections docs;
  for (const TextFile& f : files)
    if (f.path.starts_with("docs/") && f.path.ends_with(".md") && f.path.find('/', 5) == std::string::npos)
      docs[f.path.substr(5, f.path.size() - 8)] = numbered_headings(f.text);
  ASSERT_FALSE(docs.empty());
  std::size_t broken = 0;
  for (const TextFile& f : files) {
    for (const BrokenCitation& b : broken_citations(f.text, f.path, docs)) {
      ADD_FAILURE() << b.file << ":" << b.line << ": " << b.why;
      ++broken;
    }
  }
  EXPECT_EQ(broken, 0U);
}

}  // namespace
}  // namespace wmaze::repo
