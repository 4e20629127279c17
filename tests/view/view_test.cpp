// The view without a browser: the --view address, the store and the feed's sampling and controls, the Foxglove
// channels, the node map, replays.
#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "learn/naive_q.hpp"
#include "sim/world/scenario.hpp"
#include "experiment/observer.hpp"
#include "view/feed.hpp"
#include "view/foxglove.hpp"
#include "view/node_map.hpp"
#include "view/replay.hpp"
#include "view/scene.hpp"
#include "view/server.hpp"

namespace wmaze::view {
namespace {

TEST(ViewEndpoint, ReadsPortAndHostPort) {
  const Endpoint a = parse_endpoint("--view", "8080");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8080);
  const Endpoint b = parse_endpoint("--view", "0.0.0.0:0");
  EXPECT_EQ(b.host, "0.0.0.0");
  EXPECT_EQ(b.port, 0);
  const Endpoint c = parse_endpoint("--view", "[::1]:9");
  EXPECT_EQ(c.host, "::1");
  EXPECT_EQ(c.port, 9);
  EXPECT_TRUE(is_loopback("127.0.0.1"));
  EXPECT_TRUE(is_loopback("localhost"));
  EXPECT_FALSE(is_loopback("0.0.0.0"));
}

TEST(ViewEndpoint, RefusesBadAddresses) {
  for (const char* bad : {"", "host:", ":80", "70000", "abc", "-1", "1.5", "[::1]9"}) {
    EXPECT_THROW((void)parse_endpoint("--view", bad), std::invalid_argument) << bad;
  }
  try {
    (void)parse_endpoint("--view", "localhost:99999");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--view"), std::string::npos) << e.what();
  }
}

class StillRobot final : public experiment::Robot {
 public:
  [[nodiscard]] int perception_size() const override { return 3; }
  void perceive(Eigen::VectorXf& out) override { out.setConstant(1.0F); }
  experiment::StepOutcome act(int /*action*/) override {
    x_ += 0.1;
    return {};
  }
  void start_episode(const experiment::Pose& start) override { x_ = start.x_m; }
  [[nodiscard]] experiment::Pose pose() const override { return {x_, 0.0, 0.0}; }
  void set_goal(double x, double y) override {
    goal_x = x;
    goal_y = y;
  }
  double goal_x = 0.0;
  double goal_y = 0.0;

 private:
  double x_ = 0.0;
};

learn::NaiveQLearner small_learner() {
  learn::NaiveQParams p;
  p.states = 4;
  return learn::NaiveQLearner(p, learn::RewardFunction{}, learn::RandomStream::mt(1));
}

TEST(ViewFeed, KeepsTheTrailEveryEpisodeAndTheGreedyTable) {
  LiveFeed feed(10, 1.0, 2.0, 4);
  feed.add_viewer(1);
  StillRobot robot;
  const learn::NaiveQLearner learner = small_learner();
  Eigen::VectorXf x(3);
  feed.begin_episode({0, experiment::Phase::training, 0, 1, {0.5, 0.0, 0.0}, NAN, NAN});
  robot.start_episode({0.5, 0.0, 0.0});
  for (int i = 0; i < 5; ++i) {
    feed.decision(robot, learner, x, 2, 2, 1);
    robot.act(1);
  }
  experiment::EpisodeRecord r;
  r.moves = 4;
  feed.end_episode(r);
  LiveSample s;
  ASSERT_TRUE(feed.copy_sample_if_newer(0, s));
  EXPECT_EQ(s.step, 1);  // published at the first decision; the others within 33 ms are sampled away
  EXPECT_EQ(s.greedy.size(), 4U);
  EXPECT_EQ(s.platform_x_m, 1.0);
  EXPECT_FALSE(feed.copy_sample_if_newer(s.version, s));
  std::vector<EpisodeRow> rows;
  EXPECT_EQ(feed.copy_episodes(0, rows), 1U);
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].moves, 4);
  std::vector<std::vector<TrailPoint>> trails;
  EXPECT_EQ(feed.copy_recent_trails(0, trails), 1U);
  ASSERT_EQ(trails.size(), 1U);
  EXPECT_EQ(trails[0].size(), 5U);  // every decision is in the trail, sampled or not
}

TEST(ViewFeed, PublishesNothingWithoutAViewer) {
  LiveFeed feed(10, 0.0, 0.0, 4);
  StillRobot robot;
  const learn::NaiveQLearner learner = small_learner();
  Eigen::VectorXf x(3);
  feed.begin_episode({0, experiment::Phase::training, 0, 0, {}, NAN, NAN});
  feed.decision(robot, learner, x, 0, 0, 0);
  experiment::EpisodeRecord r;
  feed.end_episode(r);
  LiveSample s;
  EXPECT_FALSE(feed.copy_sample_if_newer(0, s));
  EXPECT_EQ(feed.episodes_done(), 1U);  // the curve is kept all the same, for a page that connects later
}

TEST(ViewFeed, PauseHoldsTheRunAndStepLetsOneDecisionThrough) {
  LiveFeed feed(10, 0.0, 0.0, 4);
  StillRobot robot;
  const learn::NaiveQLearner learner = small_learner();
  Eigen::VectorXf x(3);
  feed.pause(true);
  std::atomic<int> decisions{0};
  std::thread run([&] {
    feed.begin_episode({0, experiment::Phase::training, 0, 0, {}, NAN, NAN});
    for (int i = 0; i < 3; ++i) {
      feed.decision(robot, learner, x, 0, 0, 0);
      ++decisions;
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(decisions.load(), 0);
  feed.single_step();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(decisions.load(), 1);
  feed.move_platform(3.0, -4.0);
  feed.pause(false);
  run.join();
  EXPECT_EQ(decisions.load(), 3);
  EXPECT_EQ(robot.goal_x, 3.0);  // applied by the run thread at its next decision
  EXPECT_EQ(robot.goal_y, -4.0);
  EXPECT_NE(feed.last_notice().find("platform moved"), std::string::npos);
}

TEST(ViewFeed, ShowsOneTrialUntilItHasHadAllItsEpisodes) {
  LiveFeed feed(1, 0.0, 0.0, 4);
  feed.add_viewer(1);
  StillRobot robot;
  const learn::NaiveQLearner learner = small_learner();
  Eigen::VectorXf x(3);
  feed.begin_episode({3, experiment::Phase::training, 0, 0, {}, NAN, NAN});
  feed.decision(robot, learner, x, 0, 0, 0);
  LiveSample s;
  ASSERT_TRUE(feed.copy_sample_if_newer(0, s));
  EXPECT_EQ(s.trial, 3);
  std::thread other([&] {
    feed.begin_episode({5, experiment::Phase::training, 0, 0, {}, NAN, NAN});
    feed.decision(robot, learner, x, 0, 0, 0);  // not the trial shown: publishes nothing
  });
  other.join();
  EXPECT_FALSE(feed.copy_sample_if_newer(s.version, s));
  experiment::EpisodeRecord r;
  r.trial = 3;
  feed.end_episode(r);  // trial 3 has had its one episode: the next to begin is shown
  std::this_thread::sleep_for(std::chrono::milliseconds(40));  // past the ~30-a-second sampling
  std::thread next([&] {
    feed.begin_episode({5, experiment::Phase::evaluation, 1, 0, {}, NAN, NAN});
    feed.decision(robot, learner, x, 0, 0, 0);
  });
  next.join();
  ASSERT_TRUE(feed.copy_sample_if_newer(s.version, s));
  EXPECT_EQ(s.trial, 5);
}

TEST(ViewFeed, TellsTheSameTrialOfTwoCellsApart) {
  // reproduce runs the trials of several cells at once: trial 0 of cell 0 and trial 0 of cell 1 are two trials.
  LiveFeed feed(2, 0.0, 0.0, 4);
  feed.add_viewer(1);
  const learn::NaiveQLearner learner = small_learner();
  Eigen::VectorXf x(3);
  const auto episode = [&](int cell, double start_x) {
    experiment::set_observed_unit({cell, 0});
    StillRobot robot;
    robot.start_episode({start_x, 0.0, 0.0});
    feed.begin_episode({0, experiment::Phase::training, 0, 0, {}, NAN, NAN});
    feed.decision(robot, learner, x, 0, 0, 0);
    experiment::EpisodeRecord r;
    r.moves = cell + 1;
    feed.end_episode(r);
    experiment::set_observed_unit({});
  };
  std::thread first([&] { episode(0, 1.0); });
  first.join();
  LiveSample s;
  ASSERT_TRUE(feed.copy_sample_if_newer(0, s));
  EXPECT_EQ(s.cell, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));  // past the ~30-a-second sampling
  std::thread second([&] { episode(1, 2.0); });  // the same trial number, another cell: not the one shown
  second.join();
  EXPECT_FALSE(feed.copy_sample_if_newer(s.version, s));
  std::vector<EpisodeRow> rows;
  feed.copy_episodes(0, rows);
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].cell, 0);
  EXPECT_EQ(rows[1].cell, 1);
  EXPECT_EQ(rows[1].trial, 0);
}

TEST(ViewFeed, RestartForgetsTheLastStage) {
  LiveFeed feed(10, 0.0, 0.0, 4);
  feed.add_viewer(1);
  StillRobot robot;
  const learn::NaiveQLearner learner = small_learner();
  Eigen::VectorXf x(3);
  feed.begin_episode({0, experiment::Phase::training, 0, 0, {}, NAN, NAN});
  feed.decision(robot, learner, x, 0, 0, 0);
  feed.end_episode(experiment::EpisodeRecord{});
  LiveSample s;
  ASSERT_TRUE(feed.copy_sample_if_newer(0, s));
  feed.restart(5, 1.5, -2.0, 9);
  EXPECT_EQ(feed.episodes_done(), 0U);
  EXPECT_FALSE(feed.copy_sample_if_newer(0, s));  // nothing of the new stage yet
  feed.begin_episode({0, experiment::Phase::training, 0, 0, {}, NAN, NAN});
  feed.decision(robot, learner, x, 0, 0, 0);
  LiveSample t;
  ASSERT_TRUE(feed.copy_sample_if_newer(s.version, t));  // versions keep rising across stages
  EXPECT_EQ(t.platform_x_m, 1.5);
}

// A page over a real socket (Beast's client): the hello, then after Server::restart the new stage's hello.
TEST(ViewServer, RestartSendsEveryPageTheNewHello) {
  namespace beast = boost::beast;
  namespace net = boost::asio;
  LiveFeed feed(10, 0.0, 0.0, 4);
  Server server({"127.0.0.1", 0}, {{"mode", "live"}, {"command", "first"}}, &feed);
  net::io_context io;
  beast::websocket::stream<net::ip::tcp::socket> ws(io);
  ws.next_layer().connect({net::ip::make_address("127.0.0.1"), server.port()});
  ws.handshake("127.0.0.1", "/ws");
  beast::flat_buffer buffer;
  ws.read(buffer);
  const auto first = nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
  EXPECT_EQ(first["type"], "hello");
  EXPECT_EQ(first["command"], "first");
  buffer.consume(buffer.size());
  server.restart({{"mode", "live"}, {"command", "second stage"}, {"links", true}});
  ws.read(buffer);
  const auto second = nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
  EXPECT_EQ(second["type"], "hello");
  EXPECT_EQ(second["command"], "second stage");
  ws.close(beast::websocket::close_code::normal);
}

// What wmaze-sim does: a store of its own, filled with no experiment or learner behind it.
TEST(ViewStore, PublishesOnlyWhileWatchedAndKeepsItsOwnPose) {
  Store store(1.0, -2.0);
  EXPECT_FALSE(store.watched());
  store.add_viewer(1);
  ASSERT_TRUE(store.watched());
  EXPECT_TRUE(store.try_publish([](LiveSample& s) {
    s.pose = {0.5, 0.25, 1.5};
    s.clock_ms = 1234;
  }));
  LiveSample s;
  ASSERT_TRUE(store.copy_sample_if_newer(0, s));
  EXPECT_EQ(s.version, 1U);
  EXPECT_DOUBLE_EQ(s.pose.heading_rad, 1.5);
  EXPECT_EQ(s.clock_ms, 1234);
  EXPECT_DOUBLE_EQ(s.platform_x_m, 1.0);  // the platform given at the start, until a publisher changes it
  EXPECT_GT(s.published_unix_ms, 0);
  EXPECT_FALSE(store.copy_sample_if_newer(s.version, s));
  LinkCounters links;
  links.frames = 7;
  store.set_links(links);
  ASSERT_TRUE(store.links().has_value());
  EXPECT_EQ(store.links()->frames, 7);
  store.add_recent_trail({{0.0F, 0.0F}, {1.0F, 1.0F}});
  std::vector<std::vector<TrailPoint>> trails;
  EXPECT_EQ(store.copy_recent_trails(0, trails), 1U);
  ASSERT_EQ(trails.size(), 1U);
  EXPECT_EQ(trails[0].size(), 2U);
  store.add_viewer(-1);
  EXPECT_FALSE(store.watched());
}

TEST(ViewFoxglove, AStreamWithoutALearnerAdvertisesNoLearnerChannels) {
  const auto topics = [](const nlohmann::json& advertise) {
    std::vector<std::string> t;
    for (const auto& c : advertise["channels"]) t.push_back(c["topic"]);
    return t;
  };
  const std::vector<std::string> all = topics(foxglove::advertise(true));
  EXPECT_EQ(all.size(), 6U);
  const std::vector<std::string> sim = topics(foxglove::advertise(true, false, false));
  EXPECT_EQ(sim, (std::vector<std::string>{"/wmaze/robot_pose", "/wmaze/scene", "/wmaze/links"}));
  EXPECT_FALSE(foxglove::known_channel(static_cast<std::uint32_t>(foxglove::Channel::som), true, false, false));
  EXPECT_TRUE(foxglove::known_channel(static_cast<std::uint32_t>(foxglove::Channel::links), true, false, false));
}

world::Scenario sim_scenario() {
  return world::load_scenario(std::filesystem::path(WMAZE_SOURCE_DIR) / "scenarios" / "sim.toml");
}

TEST(ViewScene, NodeMapCoversTheArena) {
  const world::Scenario s = sim_scenario();
  learn::Som som(3, 2, s.perception_size());
  const NodeMap m = node_map(s, som, 0.5);
  EXPECT_EQ(m.columns, 16);  // x in [-4, 4]
  EXPECT_EQ(m.rows, 20);     // y in [-5, 5]
  ASSERT_EQ(m.winner.size(), 320U);
  int inside = 0;
  for (int w : m.winner) {
    EXPECT_GE(w, -1);
    EXPECT_LT(w, 6);
    inside += w >= 0 ? 1 : 0;
  }
  EXPECT_GT(inside, 200);  // all but the cells where the body does not fit
  const nlohmann::json scene = scene_json(s);
  EXPECT_EQ(scene["walls"].size(), s.walls.size());
  EXPECT_EQ(scene["panels"].size(), s.panels.size());
  EXPECT_EQ(scene["bin_colours"].size(), static_cast<std::size_t>(s.bins_per_camera()));
}

TEST(ViewReplay, NamesWhatIsWrongWithARunFolder) {
  const auto dir = std::filesystem::temp_directory_path() / ("wmaze_view_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  EXPECT_THROW((void)replay_hello(dir), ReplayError);
  std::filesystem::create_directories(dir);
  const auto expect_message = [&](const std::string& part) {
    try {
      (void)replay_hello(dir);
      ADD_FAILURE() << "no error, expected " << part;
    } catch (const ReplayError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_message("parameters.json: cannot be read");
  std::ofstream(dir / "parameters.json") << "{not json";
  expect_message("parameters.json: not valid JSON");
  std::ifstream in(std::filesystem::path(WMAZE_SOURCE_DIR) / "scenarios" / "sim.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "parameters.json") << nlohmann::json{{"scenario", {{"text", text}}}}.dump();
  expect_message("episodes.csv: cannot be read");
  std::ofstream(dir / "episodes.csv") << "trial,phase,episode,start_index,moves\n";
  expect_message("no column \"found\"");
  std::ofstream(dir / "episodes.csv") << "trial,phase,episode,start_index,moves,found\n0,training,0,1,12,1\n0,bogus,1,1,3,0\n";
  expect_message("line 3: phase \"bogus\"");
  std::ofstream(dir / "episodes.csv") << "trial,phase,episode,start_index,moves,found\n0,training,0,1,12,1\n";
  const nlohmann::json hello = replay_hello(dir);
  EXPECT_EQ(hello["mode"], "replay");
  ASSERT_EQ(hello["episodes"].size(), 1U);
  EXPECT_EQ(hello["episodes"][0][4], 12);
  EXPECT_TRUE(hello["paths"].empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wmaze::view
