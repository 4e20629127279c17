// How the programs print: text through C stdio (printf), JSON documents through print_json, so that a command's
// lines never interleave two buffered streams.
#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>

namespace wmaze::cli {

// The document, indented by two, and a newline, on stdout.
inline void print_json(const nlohmann::json& j) { std::printf("%s\n", j.dump(2).c_str()); }

}  // namespace wmaze::cli
