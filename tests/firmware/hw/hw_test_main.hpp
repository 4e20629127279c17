// The hardware-driver test images' runner: cases on the Checker of tests/firmware/cases, results via semihosting.
#pragma once

#include <cstddef>

#include "firmware/ports/cortex_m/semihosting.hpp"
#include "tests/firmware/cases/check.hpp"
#include "tests/firmware/cases/semihosting_runner.hpp"

namespace wmaze::firmware::testing {

// Runs the cases in order (they share the one chip, so order matters) and exits with the verdict.
[[noreturn]] inline void run_and_exit(const Case* cases, std::size_t count) {
  namespace sh = cortex_m::semihosting;
  int passed = 0;
  int failed = 0;
  run_cases(cases, count, passed, failed);
  sh::write_number(passed);
  sh::write(" passed, ");
  sh::write_number(failed);
  sh::write(" failed\n");
  sh::exit(failed == 0 && passed > 0 ? 0 : 1);
}

}  // namespace wmaze::firmware::testing
