// The one CSV reader: rows by name, numbers checked whole, and errors that name the file and the line.
#include <gtest/gtest.h>

#include "files/csv.hpp"

namespace wmaze::files {
namespace {

std::string error_of(std::string_view text, std::initializer_list<std::string_view> required = {}) {
  try {
    (void)parse_csv(text, "e.csv", required);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Csv, reads_rows_by_column_name_with_their_lines) {
  const CsvTable t = parse_csv("trial,moves,note\r\n0,12,\n\n1,7.5,x\n", "e.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.lines, (std::vector<int>{2, 4}));
  EXPECT_EQ(t.integer(0, "trial"), 0);
  EXPECT_DOUBLE_EQ(t.number(1, "moves"), 7.5);
  EXPECT_EQ(t.at(0, "note"), "");  // a trailing comma is an empty last field
  EXPECT_EQ(t.at(1, "note"), "x");
  EXPECT_TRUE(t.has_column("moves"));
  EXPECT_FALSE(t.has_column("found"));
}

TEST(Csv, errors_name_the_file_the_line_and_the_column) {
  EXPECT_EQ(error_of(""), "e.csv: empty (no header line)");
  EXPECT_EQ(error_of("a,b\n1,2\n3\n"), "e.csv: line 3: 1 fields, the header has 2");
  EXPECT_EQ(error_of("a,b\n1,2\n", {"c"}), "e.csv: line 1: no column \"c\"");
  const CsvTable t = parse_csv("a,b\n1,nan\n2,3x\n", "e.csv");
  auto number_error = [&](std::size_t row, std::string_view col) {
    try {
      (void)t.number(row, col);
    } catch (const CsvError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(number_error(0, "b"), "e.csv: line 2: b: \"nan\" is not a number");
  EXPECT_EQ(number_error(1, "b"), "e.csv: line 3: b: \"3x\" is not a number");
  EXPECT_THROW((void)t.integer(1, "b"), CsvError);
  EXPECT_THROW((void)read_csv("/nonexistent/e.csv"), CsvError);
}

}  // namespace
}  // namespace wmaze::files
