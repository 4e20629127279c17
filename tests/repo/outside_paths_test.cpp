// The source tree names no path outside itself; and the check itself catches what it should.
#include "outside_paths.hpp"

#include <gtest/gtest.h>

namespace wmaze::repo {
namespace {

// The sibling folder's name, assembled so that this file does not contain it.
const std::string kSibling = std::string("..") + "/shared";

TEST(OutsidePaths, flags_a_climb_above_the_root_from_the_files_folder) {
  const auto refs = outside_references("set(x ${CMAKE_CURRENT_SOURCE_DIR}/../../" + std::string("..") + "/data)\n",
                                       "tests/learn/CMakeLists.txt");
  ASSERT_EQ(refs.size(), 1U);
  EXPECT_EQ(refs[0].line, 1);
  EXPECT_TRUE(outside_references("set(x ../../data)\n", "tests/learn/CMakeLists.txt").empty());
}

TEST(OutsidePaths, flags_a_climb_after_the_root_variable) {
  EXPECT_EQ(outside_references("set(_s ${PROJECT_SOURCE_DIR}/" + kSibling + ")\n", "CMakeLists.txt").size(), 1U);
  const std::string preset = "\"binaryDir\": \"${sourceDir}/" + std::string("..") + "/b\"";
  EXPECT_EQ(outside_references(preset, "CMakePresets.json").size(), 1U);
  EXPECT_TRUE(outside_references("set(_s ${PROJECT_SOURCE_DIR}/tests/data)\n", "CMakeLists.txt").empty());
}

TEST(OutsidePaths, flags_the_sibling_folder_and_the_workplace_by_name) {
  EXPECT_EQ(outside_references("see `" + kSibling + "/spec/X.md`\n", "docs/A.md").size(), 1U);
  EXPECT_EQ(outside_references("data in /" "work/shared\n", "tests/x.cpp").size(), 1U);
  const auto refs = outside_references("line one\nread " + kSibling.substr(3) + "/conformance/y\n", "README.md");
  ASSERT_EQ(refs.size(), 1U);
  EXPECT_EQ(refs[0].line, 2);
}

TEST(OutsidePaths, leaves_paths_inside_and_ellipses_alone) {
  EXPECT_TRUE(outside_references("cd \"$(dirname \"${BASH_SOURCE[0]}\")/..\"\n", ".ci/run").empty());
  EXPECT_TRUE(outside_references("[readme](../README.md) and so on...\n", "docs/A.md").empty());
  EXPECT_TRUE(outside_references("#include \"../core/link.hpp\"\nfor i in 1..5\n", "firmware/ports/a.cpp").empty());
}

TEST(SourceTree, names_no_path_outside_itself) {
  const auto refs = scan_tree(text_files(WMAZE_SOURCE_DIR));
  for (const OutsideReference& r : refs)
    ADD_FAILURE() << r.file << ":" << r.line << ": names a path outside the source tree: " << r.text;
  EXPECT_TRUE(refs.empty());
}

}  // namespace
}  // namespace wmaze::repo
