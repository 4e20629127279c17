// The core test image: runs the shared core test cases on the target and reports through semihosting.
#include <cstdint>

#include "firmware/ports/cortex_m/semihosting.hpp"
#include "tests/firmware/cases/arcos_cases.hpp"
#include "tests/firmware/cases/semihosting_runner.hpp"

extern "C" std::uint32_t _ebss, _estack, _stack_bytes;

namespace {

namespace sh = wmaze::firmware::cortex_m::semihosting;

// The start-up code painted the RAM between .bss and the stack; the first overwritten word is the high-water.
std::uint32_t stack_high_water_bytes() {
  std::uint32_t* word = &_ebss;
  while (word < &_estack && *word == 0x57AC57ACu) ++word;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&_estack) - reinterpret_cast<std::uintptr_t>(word));
}

}  // namespace

int main() {
  using namespace wmaze::firmware::testing;
  int passed = 0;
  int failed = 0;
  run_cases(kArcosCases, kArcosCaseCount, passed, failed);
  run_cases(kIrCases, kIrCaseCount, passed, failed);
  // Deeper than the reserved stack means the rigs may have overwritten .bss: that counts as a failure.
  const std::uint32_t used = stack_high_water_bytes();
  const auto reserved = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&_stack_bytes));
  sh::write("stack high-water ");
  sh::write_number(used);
  sh::write(" B of ");
  sh::write_number(reserved);
  sh::write(" B reserved\n");
  if (used > reserved) ++failed;
  sh::write_number(passed);
  sh::write(" passed, ");
  sh::write_number(failed);
  sh::write(" failed\n");
  sh::exit(failed == 0 && passed > 0 ? 0 : 1);
}
