// proto::conform: the ARCOS server and IR board conformance suites of `wmaze-proto conform` (docs/conformance.md).
// Each check judges only what a client can see on the link, so the same suite runs against a real Pioneer, MobileSim,
// a flashed board or wmaze-sim.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "packet_json.hpp"

namespace wmaze::proto {

enum class CheckStatus { kPass, kFail, kDeviates, kSkip };
const char* check_status_name(CheckStatus status);

// Whose rule a check applies: a real ARCOS server's, a simulator's extension (MobileSim's SIM_* commands), or the IR
// board's (docs/protocol.md §5).
enum class CheckKind { kArcos, kSimulator, kIrBoard };
const char* check_kind_name(CheckKind kind);

struct CheckResult {
  std::string id;
  std::string title;
  CheckKind kind = CheckKind::kArcos;
  CheckStatus status = CheckStatus::kSkip;
  std::string expected;
  std::string seen;
  std::string tolerance;  // timing and measurement checks: how far from expected still passes
  int tries = 0;          // measurement windows used (a timing check repeats before it fails)
  double seconds = 0.0;
};

enum class Suite { kAuto, kArcos, kIr };

struct ConformOptions {
  std::string target;  // device path, pty, or tcp:HOST:PORT
  unsigned baud = 9600;
  Suite suite = Suite::kAuto;
  bool safe = false;          // only commands that do not move the robot
  double time_scale = 1.0;    // the target's clock runs this many times real time (a simulator's --speed)
  int repeats = 3;            // measurement windows a timing check may use before it fails
  // Asked once, right before the first moving check (not at all with `safe`); false skips the moving checks, with
  // `declined` as the reason.
  std::function<bool()> confirm_motion;
  std::string declined = "moving checks not confirmed";
  std::function<void(const Json&)> trace;             // every byte both ways as JSON lines (--trace)
  std::function<void(const CheckResult&)> on_result;  // each check as it finishes
};

struct ConformReport {
  std::string target;
  std::string suite;  // "arcos" or "ir"
  std::string name, robot_class, subclass;  // the SYNC2 identity, when the handshake worked
  bool safe = false;
  double time_scale = 1.0;
  std::vector<CheckResult> checks;
  double seconds = 0.0;

  [[nodiscard]] int count(CheckStatus status) const;
  [[nodiscard]] bool failed() const { return count(CheckStatus::kFail) > 0; }
};

// Runs the suite. Throws io::IoError when the target cannot be opened (exit code 2 in the program).
ConformReport run_conformance(const ConformOptions& options);

// The report as text (one block per check, then the summary) or as one JSON object.
std::string format_check(const CheckResult& check);
std::string format_summary(const ConformReport& report);
Json report_json(const ConformReport& report);

}  // namespace wmaze::proto
