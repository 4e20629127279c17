// The validating TOML reader: every error names the source, the line and the key.
#include <gtest/gtest.h>

#include <stdexcept>

#include "files/toml_reader.hpp"

namespace wmaze::files {
namespace {

struct TestError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
using Reader = TomlReader<TestError>;

template <typename F>
std::string error_of(std::string_view text, F&& read) {
  try {
    const toml::table t = parse_toml_text<TestError>(text, "t.toml");
    read(Reader("t.toml"), t);
  } catch (const TestError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(TomlReader, errors_name_the_line_and_the_key) {
  auto speed = [](const Reader& r, const toml::table& t) {
    const toml::table& swim = r.table(t, "", "swim");
    r.only_keys(swim, "swim", {"speed", "steps"});
    (void)r.number_in(swim, "swim", "speed", 0.0, 2.0);
    (void)r.integer_in(swim, "swim", "steps", 1, 10);
  };
  EXPECT_EQ(error_of("[swim]\nspeed = 1.0\nsteps = 3\n", speed), "(accepted)");
  EXPECT_EQ(error_of("[swim]\nspeed = 1.0\nstep = 3\n", speed), "t.toml:3: swim.step: unknown key (allowed: speed steps)");
  EXPECT_EQ(error_of("[swim]\nspeed = 3.0\nsteps = 3\n", speed), "t.toml:2: swim.speed: must be in [0, 2], got 3");
  EXPECT_EQ(error_of("[swim]\nspeed = inf\nsteps = 3\n", speed), "t.toml:2: swim.speed: must be a finite number, got inf");
  EXPECT_EQ(error_of("[swim]\nspeed = 1\nsteps = 2.5\n", speed), "t.toml:3: swim.steps: must be an integer");
  EXPECT_EQ(error_of("[swim]\nspeed = 1\nsteps = 11\n", speed), "t.toml:3: swim.steps: must be an integer in [1, 10], got 11");
  EXPECT_EQ(error_of("[swim]\nsteps = 1\n", speed), "t.toml:1: swim.speed: missing");
  EXPECT_EQ(error_of("swim = 1\n", speed), "t.toml:1: swim: must be a table");
  EXPECT_EQ(error_of("[swim\n", speed).rfind("t.toml:1: (TOML syntax): ", 0), 0u);
}

TEST(TomlReader, optional_keys_leave_the_default_and_pairs_are_checked) {
  double gain = 0.5;
  int passes = 2;
  auto read = [&](const Reader& r, const toml::table& t) {
    r.maybe_number_in(t, "", "gain", 0.0, 1.0, gain);
    r.maybe_integer_in(t, "", "passes", 0, 5, passes);
    if (const toml::node* p = t.get("at")) (void)r.pair(*p, "at", "a point [x, y] in metres");
  };
  EXPECT_EQ(error_of("", read), "(accepted)");
  EXPECT_EQ(gain, 0.5);
  EXPECT_EQ(passes, 2);
  EXPECT_EQ(error_of("gain = 0.25\npasses = 4\n", read), "(accepted)");
  EXPECT_EQ(gain, 0.25);
  EXPECT_EQ(passes, 4);
  EXPECT_EQ(error_of("at = [1.0]\n", read), "t.toml:1: at: must be a point [x, y] in metres");
}

}  // namespace
}  // namespace wmaze::files
