// Number options of CLI11 programs: every one read by cli/numbers.hpp, so no program takes nan, inf or a wrapped -1.
#pragma once

#include <CLI/CLI.hpp>

#include "cli/numbers.hpp"

namespace wmaze::cli {

// A CLI11 check that an option's value lies in b (whether it is a number of the option's type is
// check_numbers()' part); the range shows in --help.
[[nodiscard]] CLI::Validator range(const Bounds& b);
[[nodiscard]] inline CLI::Validator range(double lo, double hi) { return range(Bounds{lo, hi}); }

// Gives every number option of `app` and of its subcommands (CLI11 types INT, UINT, FLOAT) the strict
// reading above, ahead of its other checks. Call once, after every option is added and before parse().
void check_numbers(CLI::App& app);

}  // namespace wmaze::cli
