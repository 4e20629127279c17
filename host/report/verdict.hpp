// The one rule behind every verdict a reproduction prints (docs/verdicts.md): a claimed difference agrees when the
// two 95% confidence intervals are apart in the claimed direction; a claimed sameness ("as if untrained", "no real
// improvement") agrees when they overlap. Means alone, or a margin on them, never decide a verdict.
#pragma once

#include <cstdio>
#include <string>

namespace wmaze::app {

inline constexpr const char* kVerdictRule = "rule: 95% CIs apart";

// A mean with its 95% CI.
struct Interval {
  double mean = 0.0;
  double low = 0.0;
  double high = 0.0;
};

// a is above b: a's whole interval lies above b's.
[[nodiscard]] inline bool ci_above(const Interval& a, const Interval& b) noexcept { return a.low > b.high; }
[[nodiscard]] inline bool ci_below(const Interval& a, const Interval& b) noexcept { return a.high < b.low; }
[[nodiscard]] inline bool ci_overlap(const Interval& a, const Interval& b) noexcept {
  return !ci_above(a, b) && !ci_below(a, b);
}

enum class Agreement { agrees, partly, disagrees };

[[nodiscard]] inline const char* to_string(Agreement a) noexcept {
  switch (a) {
    case Agreement::agrees:
      return "AGREES";
    case Agreement::partly:
      return "PARTLY AGREES";
    case Agreement::disagrees:
      return "DOES NOT AGREE";
  }
  return "?";
}

// "  verdict (rule: 95% CIs apart): <source>: <claim> | ours: <ours> -> AGREES"
inline void print_verdict(const std::string& source, const std::string& claim, Agreement a, const std::string& ours) {
  std::printf("  verdict (%s): %s: %s | ours: %s -> %s\n", kVerdictRule, source.c_str(), claim.c_str(), ours.c_str(),
              to_string(a));
}

}  // namespace wmaze::app
