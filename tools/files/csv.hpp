// The one CSV reader: a header line, comma-separated fields without quoting (what every file the programs write
// looks like: episodes.csv, paths.csv, curves.csv, the golden traces). Errors name the file and the line.
#pragma once

#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wmaze::files {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CsvTable {
  std::string source;  // the file, for messages
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // each row's line in the file (1 is the header)

  // The index of a column; CsvError "SOURCE: line 1: no column "NAME"" when there is none.
  [[nodiscard]] std::size_t column(std::string_view name) const;
  [[nodiscard]] bool has_column(std::string_view name) const;
  [[nodiscard]] const std::string& at(std::size_t row, std::string_view name) const;
  // The whole field as a finite number; CsvError naming the line and the column otherwise.
  [[nodiscard]] double number(std::size_t row, std::string_view name) const;
  [[nodiscard]] long long integer(std::size_t row, std::string_view name) const;
};

// Every row must have the header's number of fields (a trailing comma is an empty last field); blank lines and
// a trailing CR are ignored. `required` columns must be in the header.
[[nodiscard]] CsvTable parse_csv(std::string_view text, std::string source, std::initializer_list<std::string_view> required = {});
// As parse_csv; CsvError "FILE: cannot be read" when it cannot be opened.
[[nodiscard]] CsvTable read_csv(const std::filesystem::path& file, std::initializer_list<std::string_view> required = {});

}  // namespace wmaze::files
