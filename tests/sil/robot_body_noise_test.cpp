// sim::RobotBody with odometry slip and sonar noise (wmaze-sim --slip, --sonar-noise): one seed gives one run, bit for
// bit, and another seed another (the noise is world::Rng's portable normals).
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "sim/devices/robot_body.hpp"
#include "sim/world/scenario.hpp"

namespace wmaze::sim {
namespace {

struct Trace {
  std::vector<std::int32_t> counts;  // left, right encoder ticks after each second
  std::vector<double> ranges_m;      // the 16 sonar ranges after each second
  bool operator==(const Trace&) const = default;
};

// Four seconds along an arc, stopped by the walls where it meets one; a reading every second.
Trace drive(std::uint64_t seed) {
  const world::Scenario scenario = world::load_scenario(WMAZE_SOURCE_DIR "/scenarios/sim.toml");
  BodyOptions o;
  o.slip_sd = 0.05;
  o.sonar_noise_m = 0.05;
  o.noise_seed = seed;
  RobotBody body(scenario, o);
  hal::Drive& drive = body;
  hal::Encoders& encoders = body;
  drive.enable(true);
  drive.command({300, 200});
  Trace t;
  for (int second = 0; second < 4; ++second) {
    for (int ms = 0; ms < 1000; ++ms) body.step(0.001);
    const hal::EncoderCounts c = encoders.counts();
    t.counts.push_back(c.left);
    t.counts.push_back(c.right);
    for (int disc = 0; disc < 16; ++disc) t.ranges_m.push_back(body.sonar_range_m(disc));
  }
  return t;
}

TEST(RobotBodyNoise, slip_and_sonar_noise_repeat_with_one_seed_and_differ_with_another) {
  const Trace a = drive(11);
  const Trace again = drive(11);
  const Trace other = drive(12);
  EXPECT_EQ(a, again);
  EXPECT_NE(a.counts, other.counts);
  EXPECT_NE(a.ranges_m, other.ranges_m);
  std::printf("  seed 11: encoders after 4 s %d, %d ticks; sonar 4 %.9f m, sonar 12 %.9f m\n", a.counts[6], a.counts[7],
              a.ranges_m[52], a.ranges_m[60]);
}

}  // namespace
}  // namespace wmaze::sim
