// Unit tests of wmaze-sim's lockstep clock: the host's report lines, when the clock may run, the rebase of a link
// whose bytes were lost, the grant of virtual time, and the device uart's prefetch and cork it relies on.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "sim/devices/device_uart.hpp"
#include "sim/devices/lockstep.hpp"

namespace wmaze::sim {
namespace {

HostReport report(std::uint64_t p_read, std::uint64_t p_written, std::uint64_t i_read = 0, std::uint64_t i_written = 0,
                  bool ir_open = true) {
  HostReport r;
  r.open = {true, ir_open};
  r.read = {p_read, i_read};
  r.written = {p_written, i_written};
  return r;
}

std::array<LinkCounts, kLockstepLinks> sim(std::uint64_t p_delivered, std::uint64_t p_received,
                                           std::uint64_t i_delivered = 0, std::uint64_t i_received = 0) {
  return {LinkCounts{true, p_delivered, p_received}, LinkCounts{true, i_delivered, i_received}};
}

TEST(HostReport, parses_the_six_counts_and_refuses_anything_else) {
  const std::optional<HostReport> r = parse_host_report("idle 1 120 30 0 45 12");
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->open[0]);
  EXPECT_FALSE(r->open[1]);
  EXPECT_EQ(r->read[0], 120u);
  EXPECT_EQ(r->written[0], 30u);
  EXPECT_EQ(r->read[1], 45u);
  EXPECT_EQ(r->written[1], 12u);
  EXPECT_TRUE(parse_host_report("idle 1 0 0 1 0 0\r").has_value());
  for (const char* bad : {"", "idle", "idle 1 2 3 1 2", "idle 1 2 3 1 2 3 4", "idle 2 0 0 1 0 0", "idle 1 -1 0 1 0 0",
                          "idle 1 x 0 1 0 0", "stat", "idle 1 2 3 1 2 3x"})
    EXPECT_FALSE(parse_host_report(bad).has_value()) << bad;
}

TEST(Lockstep, the_clock_waits_for_the_first_report_then_for_the_host_to_read_all) {
  Lockstep l;
  EXPECT_FALSE(l.in_step(sim(0, 0), 0));
  l.report(report(0, 6), 0);
  EXPECT_FALSE(l.in_step(sim(0, 0), 0));  // the SYNC0 the host wrote is not here yet
  EXPECT_TRUE(l.in_step(sim(0, 6), 0));
  EXPECT_FALSE(l.in_step(sim(7, 6), 1));  // the echo went out: wait until the host has read it
  l.report(report(7, 6), 1);
  EXPECT_TRUE(l.in_step(sim(7, 6), 1));
  EXPECT_TRUE(l.in_step(sim(7, 9), 1));   // bytes written after the report may already be here
  EXPECT_FALSE(l.in_step(sim(7, 6, 5, 0), 1));  // nor may the IR board's be unread
  EXPECT_EQ(l.rebases(), 0u);
}

TEST(Lockstep, a_link_either_end_has_closed_does_not_hold_the_clock) {
  Lockstep l;
  l.report(report(10, 6, 0, 0, false), 0);
  EXPECT_TRUE(l.in_step(sim(10, 6, 99, 0), 0));  // the host has not opened the IR link yet
  EXPECT_TRUE(l.engaged(sim(10, 6)));
  std::array<LinkCounts, kLockstepLinks> hung = sim(20, 6, 99, 0);
  hung[0].open = false;
  EXPECT_TRUE(l.in_step(hung, 0));
  EXPECT_FALSE(l.engaged(hung));
}

TEST(Lockstep, bytes_a_blocked_host_never_reads_are_rebased_after_the_stall_time) {
  Lockstep l(250);
  l.report(report(100, 6), 0);
  EXPECT_FALSE(l.in_step(sim(130, 6), 10));  // 30 bytes the host will never read (a hung-up pty took them)
  // The host blocks and repeats its report: it reads before each one, so the same counts mean nothing came.
  std::int64_t t = Lockstep::kHeartbeatMs;
  for (; t < 260; t += Lockstep::kHeartbeatMs) {
    l.report(report(100, 6), t);
    EXPECT_FALSE(l.in_step(sim(130, 6), t)) << t;
  }
  EXPECT_EQ(l.rebases(), 0u);
  l.report(report(100, 6), t);
  EXPECT_TRUE(l.in_step(sim(130, 6), t));
  EXPECT_EQ(l.rebases(), 1u);
  // From there on the offset holds: 10 more bytes out, the host reads them.
  EXPECT_FALSE(l.in_step(sim(140, 6), t + 1));
  l.report(report(110, 6), t + 2);
  EXPECT_TRUE(l.in_step(sim(140, 6), t + 2));
}

TEST(Lockstep, a_busy_host_is_waited_for_however_long) {
  Lockstep l(250);
  l.report(report(100, 6), 0);
  EXPECT_FALSE(l.in_step(sim(130, 6), 10));  // a SIP went out; the host is computing, it sends no report
  EXPECT_FALSE(l.in_step(sim(130, 6), 60000));
  EXPECT_EQ(l.rebases(), 0u);
  l.report(report(130, 9), 60001);  // it read the SIP and answered
  EXPECT_FALSE(l.in_step(sim(130, 6), 60001));  // the answer is not here yet
  EXPECT_TRUE(l.in_step(sim(130, 9), 60001));
  EXPECT_EQ(l.rebases(), 0u);
}

TEST(Lockstep, each_new_report_grants_a_bounded_stretch_of_virtual_time) {
  Lockstep l;
  EXPECT_FALSE(l.may_tick());
  l.report(report(0, 6), 0);
  for (std::uint32_t i = 0; i < Lockstep::kGrantMs; ++i) {
    ASSERT_TRUE(l.may_tick()) << i;
    l.ticked();
  }
  EXPECT_FALSE(l.may_tick());
  l.report(report(0, 6), 50);  // a heartbeat: the same report grants nothing
  EXPECT_FALSE(l.may_tick());
  l.report(report(0, 12), 60);  // the host sent SYNC0 again
  EXPECT_TRUE(l.may_tick());
}

// A transport that records what it is given and serves scripted input.
class Recorder final : public hal::Uart {
 public:
  std::vector<std::uint8_t> out, in;

 private:
  std::size_t do_read(std::span<std::uint8_t> o) override {
    const std::size_t n = std::min(o.size(), in.size());
    std::copy_n(in.begin(), n, o.begin());
    in.erase(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }
  std::size_t do_write(std::span<const std::uint8_t> b) override {
    out.insert(out.end(), b.begin(), b.end());
    return b.size();
  }
  std::uint32_t do_dropped() const override { return 0; }
};

TEST(DeviceUartLockstep, the_core_reads_only_what_was_prefetched) {
  Recorder t;
  DeviceUart u(1);
  u.set_transport(&t);
  u.set_lockstep(true);
  t.in = {1, 2, 3};
  std::array<std::uint8_t, 8> buf{};
  hal::Uart& core = u;
  EXPECT_EQ(core.read(buf), 0u);  // still in the transport
  u.prefetch();
  EXPECT_EQ(u.bytes_in(), 3u);
  t.in = {4};                     // came later: not read until the next prefetch
  EXPECT_EQ(core.read(buf), 3u);
  EXPECT_EQ(buf[2], 3);
  EXPECT_EQ(core.read(buf), 0u);
}

TEST(DeviceUartLockstep, corked_output_is_delivered_at_uncork_and_counted_then) {
  Recorder t;
  DeviceUart u(1);
  u.set_transport(&t);
  hal::Uart& core = u;
  const std::array<std::uint8_t, 3> frame{7, 8, 9};
  u.cork();
  EXPECT_EQ(core.write(frame), 3u);
  EXPECT_TRUE(t.out.empty());
  EXPECT_TRUE(u.has_corked_output());
  EXPECT_EQ(u.bytes_delivered(), 0u);
  u.uncork();
  EXPECT_EQ(t.out, (std::vector<std::uint8_t>{7, 8, 9}));
  EXPECT_EQ(u.bytes_delivered(), 3u);
  EXPECT_EQ(u.bytes_sent(), 3u);
  EXPECT_FALSE(u.has_corked_output());
  EXPECT_EQ(core.write(frame), 3u);  // uncorked: straight through
  EXPECT_EQ(t.out.size(), 6u);
}

}  // namespace
}  // namespace wmaze::sim
