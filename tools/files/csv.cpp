// The CSV reader.
#include "files/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace wmaze::files {

namespace {

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    if (comma == std::string_view::npos) {
      fields.emplace_back(line.substr(from));
      return fields;
    }
    fields.emplace_back(line.substr(from, comma - from));
    from = comma + 1;
  }
}

}  // namespace

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw CsvError(source + ": line 1: no column \"" + std::string(name) + "\"");
}

bool CsvTable::has_column(std::string_view name) const {
  for (const std::string& h : header) {
    if (h == name) return true;
  }
  return false;
}

const std::string& CsvTable::at(std::size_t row, std::string_view name) const {
  return rows.at(row).at(column(name));
}

double CsvTable::number(std::size_t row, std::string_view name) const {
  const std::string& field = at(row, name);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE || !std::isfinite(v)) {
    throw CsvError(source + ": line " + std::to_string(lines.at(row)) + ": " + std::string(name) + ": \"" + field +
                   "\" is not a number");
  }
  return v;
}

long long CsvTable::integer(std::size_t row, std::string_view name) const {
  const std::string& field = at(row, name);
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(field.c_str(), &end, 10);
  if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE) {
    throw CsvError(source + ": line " + std::to_string(lines.at(row)) + ": " + std::string(name) + ": \"" + field +
                   "\" is not a whole number");
  }
  return v;
}

CsvTable parse_csv(std::string_view text, std::string source, std::initializer_list<std::string_view> required) {
  CsvTable t;
  t.source = std::move(source);
  int line_no = 0;
  bool have_header = false;
  std::size_t from = 0;
  while (from < text.size()) {
    std::size_t eol = text.find('\n', from);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(from, eol - from);
    from = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!have_header) {
      t.header = split(line);
      have_header = true;
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> fields = split(line);
    if (fields.size() != t.header.size()) {
      throw CsvError(t.source + ": line " + std::to_string(line_no) + ": " + std::to_string(fields.size()) +
                     " fields, the header has " + std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(fields));
    t.lines.push_back(line_no);
  }
  if (!have_header) throw CsvError(t.source + ": empty (no header line)");
  for (std::string_view r : required) (void)t.column(r);
  return t;
}

CsvTable read_csv(const std::filesystem::path& file, std::initializer_list<std::string_view> required) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CsvError(file.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), file.string(), required);
}

}  // namespace wmaze::files
