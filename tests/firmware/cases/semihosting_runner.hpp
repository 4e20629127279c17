// The on-target runner of the shared test cases (the core and the hardware-driver test images): each case on a
// Checker that reports its failures through semihosting, then [ OK ] or [FAIL] and its name.
#pragma once

#include <cstddef>

#include "firmware/ports/cortex_m/semihosting.hpp"
#include "tests/firmware/cases/check.hpp"

namespace wmaze::firmware::testing {

class SemihostingChecker final : public Checker {
 private:
  void do_fail(const char* file, int line, const char* what, long long a, long long b) override {
    namespace sh = cortex_m::semihosting;
    sh::write("  failed: ");
    sh::write(file);
    sh::write(":");
    sh::write_number(line);
    sh::write(": ");
    sh::write(what);
    sh::write(" (values ");
    sh::write_number(a);
    sh::write(", ");
    sh::write_number(b);
    sh::write(")\n");
  }
};

// Runs the cases in order, counting into passed and failed.
inline void run_cases(const Case* cases, std::size_t count, int& passed, int& failed) {
  namespace sh = cortex_m::semihosting;
  for (std::size_t i = 0; i < count; ++i) {
    SemihostingChecker checker;
    cases[i].run(checker);
    sh::write(checker.failures() == 0 ? "[ OK ] " : "[FAIL] ");
    sh::write(cases[i].name);
    sh::write("\n");
    ++(checker.failures() == 0 ? passed : failed);
  }
}

}  // namespace wmaze::firmware::testing
