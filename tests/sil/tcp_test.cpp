// The Pioneer over TCP at --speed max: the simulator paces a loopback TCP client by what it has read, as it
// paces a pty client; the host's tcp:HOST:PORT transport; a training run through it.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <asio/io_context.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

#include "run/device_run.hpp"
#include "io/serial_port.hpp"
#include "robot/arcos_client.hpp"
#include "run/run_options.hpp"
#include "sim/devices/tcp_read_probe.hpp"
#include "free_port.hpp"
#include "run/sim_process.hpp"

namespace wmaze {
namespace {

using test::free_port;

TEST(TcpReadProbe, sees_the_bytes_a_loopback_client_has_not_read_yet) {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(listener, 1), 0);
  socklen_t len = sizeof a;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&a), &len);
  const int client = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_EQ(::connect(client, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  const int server = ::accept(listener, nullptr, nullptr);
  ASSERT_GE(server, 0);
  sim::TcpReadProbe probe(server);
  ASSERT_TRUE(probe.available());
  EXPECT_EQ(probe.peer_has_read_all(), std::optional<bool>(true));  // nothing written yet

  std::array<std::uint8_t, 100> out{};
  ASSERT_EQ(::write(server, out.data(), out.size()), 100);
  pollfd pfd{client, POLLIN, 0};
  ASSERT_EQ(::poll(&pfd, 1, 1000), 1);  // delivered to the client's socket, not read by it
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto q = probe.queues();
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->written, 100u);
  EXPECT_EQ(q->peer_received, 100u);
  EXPECT_EQ(q->peer_unread, 100u);
  EXPECT_EQ(probe.peer_has_read_all(), std::optional<bool>(false));
  // Our own send queue says nothing about that: on loopback the bytes are acknowledged on arrival.
  std::printf("  100 bytes delivered, unread: SIOCOUTQ on the sender %u, the client's receive queue %u\n",
              q->our_unacked, q->peer_unread);

  std::array<std::uint8_t, 60> in{};
  ASSERT_EQ(::read(client, in.data(), in.size()), 60);
  EXPECT_EQ(probe.queues()->peer_unread, 40u);
  EXPECT_EQ(probe.peer_has_read_all(), std::optional<bool>(false));
  ASSERT_EQ(::read(client, in.data(), 40), 40);
  EXPECT_EQ(probe.peer_has_read_all(), std::optional<bool>(true));
  for (int fd : {client, server, listener}) ::close(fd);
}

TEST(TcpTransport, a_bad_endpoint_or_nobody_listening_is_an_io_error_naming_it) {
  asio::io_context io;
  io::SerialPort port(io);
  try {
    port.open("tcp:localhost", 9600);
    ADD_FAILURE() << "no port: accepted";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("want tcp:HOST:PORT"), std::string::npos) << e.what();
  }
  const std::string closed = "tcp:127.0.0.1:" + std::to_string(free_port());
  try {
    port.open(closed, 9600);
    ADD_FAILURE() << "nobody listens: accepted";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find(closed + ": cannot connect"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(port.is_open());
}

TEST(SimTcp, at_max_speed_a_tcp_client_is_paced_and_its_commands_land_when_meant) {
  const int port = free_port();
  auto sim = std::make_unique<app::SimProcess>(WMAZE_SIM_PROGRAM, std::vector<std::string>{"--speed", "max", "--tcp", std::to_string(port)});
  asio::io_context io;
  robot::ArcosOptions o;
  o.trans_accel_mm_s2 = 1000;
  o.rot_accel_deg_s2 = 100;
  robot::ArcosClient c(io, o);
  c.connect("tcp:127.0.0.1:" + std::to_string(port));
  c.sim_set_pose(0.0, 0.0, 0.0);
  ASSERT_TRUE(c.wait_sips(2));
  const auto t0 = c.sim_stat();
  ASSERT_TRUE(t0.has_value());
  const double x0 = c.state().x_m;
  const double robot0 = c.state().robot_time_s;
  const auto wall0 = std::chrono::steady_clock::now();
  // 20 SIPs at 0.2 m/s with 0.2 s of acceleration and deceleration at 1 m/s^2: 0.40 m, if every command
  // lands at the SIP it answers.
  c.vel(0.2);
  ASSERT_TRUE(c.wait_sips(20));
  c.vel(0.0);
  ASSERT_TRUE(c.wait_sips(5));
  for (int i = 0; i < 10; ++i) {  // and a few turns, one command per SIP
    c.rvel(i % 2 == 0 ? 0.3 : -0.3);
    ASSERT_TRUE(c.wait_sips(1));
  }
  c.rvel(0.0);
  ASSERT_TRUE(c.wait_sips(5));
  const double robot_s = c.state().robot_time_s - robot0;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const auto t1 = c.sim_stat();
  ASSERT_TRUE(t1.has_value());
  const double odo = c.state().x_m - x0;
  const double truth = static_cast<double>(t1->true_x - t0->true_x) / 1000.0;
  std::printf("  over TCP: %.2f m by odometry, %.3f m true, %.1f s robot time in %.3f s wall (%.0fx)\n", odo, truth,
              robot_s, wall_s, robot_s / wall_s);
  EXPECT_NEAR(truth, 0.40, 0.03);
  EXPECT_NEAR(odo, truth, 0.01);
  // Paced by the client (real time would be 1x); the bound is loose, the machine is shared.
  EXPECT_GT(robot_s / wall_s, 3.0);
}

TEST(SimTcp, a_training_run_over_tcp_at_max_speed_completes_faster_than_real_time) {
  const int port = free_port();
  auto sim = std::make_unique<app::SimProcess>(WMAZE_SIM_PROGRAM, std::vector<std::string>{"--speed", "max", "--tcp", std::to_string(port)});
  app::RunOptions o;
  o.training = 6;
  o.evaluation = 2;
  o.cache_dir = WMAZE_TEST_CACHE_DIR;
  o.threads = 1;
  const app::Prepared p = app::prepare(o, app::load_named_scenario(o.scenario));
  app::DeviceOptions d;
  d.pioneer = "tcp:127.0.0.1:" + std::to_string(port);
  d.ir = sim->ir();
  d.camera = sim->camera();
  const app::DeviceRunResult r = app::run_on_devices(o, p, d);
  ASSERT_TRUE(r.run.evaluation.has_value());
  EXPECT_EQ(r.run.result.episodes.size(), static_cast<std::size_t>(o.evaluation * 2 + o.training));
  EXPECT_GT(r.steps, 20u);
  EXPECT_EQ(r.pioneer.rejected_bytes, 0u);
  const nlohmann::json s = nlohmann::json::parse(sim->control("stat"));
  std::printf("  over TCP: %llu steps, %.0f s robot time in %.2f s wall (%.0fx real time); simulator %llu SIPs\n",
              static_cast<unsigned long long>(r.steps), r.robot_s, r.wall_s, r.robot_s / r.wall_s,
              static_cast<unsigned long long>(s["sips"].get<std::uint64_t>()));
  EXPECT_GT(r.robot_s / r.wall_s, 3.0);
}

}  // namespace
}  // namespace wmaze
