// The conformance data in tests is read with the project's one CSV reader (tools/files/csv.hpp).
#pragma once

#include <string>

#include "files/csv.hpp"

namespace wmaze::test {

using CsvTable = files::CsvTable;

inline CsvTable read_csv(const std::string& path) { return files::read_csv(path); }

}  // namespace wmaze::test
