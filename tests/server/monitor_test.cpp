// The monitor/trainer port: a full state first, then an update every 2nd cycle, decodable with
// protocol::MonitorDecoder; trainer commands sent there take effect (rcssserver3d.md 7).
#include <gtest/gtest.h>

#include <thread>

#include "protocol/monitor_decoder.hpp"
#include "tcp_support.hpp"

using namespace kicklab;
using namespace kicklab::server;
using namespace kicklab::server::test;
using namespace std::chrono_literals;

TEST(MonitorPort, FullStateThenUpdatesEverySecondCycleAndTrainerCommandsApply) {
  auto options = tcp_options(true, 2);
  options.simulation.noise = false;
  std::atomic<bool> done{false};
  RunningServer srv(options, RunLimits{std::nullopt, 60.0, [&](const Simulation&) { return done.load(); }});
  TcpClient monitor(srv.monitor_port());
  std::this_thread::sleep_for(50ms);  // connected before the agent, so it sees every frame
  TcpAgentResult agent;
  std::thread agent_thread([&] { agent = run_tcp_agent(srv.port(), ScriptedAgentConfig{}, 200); });

  protocol::MonitorDecoder decoder;
  std::size_t frames = 0;
  bool sent_trainer = false;
  std::optional<std::size_t> play_on_at;
  while (frames < 90) {
    auto m = monitor.receive(3000ms);
    ASSERT_TRUE(m.has_value()) << "monitor frame " << frames;
    const auto kind = decoder.apply(*m);
    if (frames == 0) {
      EXPECT_EQ(kind, protocol::MonitorDecoder::Kind::FullState);
    }
    ++frames;
    if (frames == 40 && !sent_trainer) {
      monitor.send("(playMode PlayOn)(ball (pos 2.0 1.0 0.042)(vel 0 0 0))");
      sent_trainer = true;
    }
    if (!play_on_at && decoder.predicates().play_mode == 3) play_on_at = frames;
  }
  agent_thread.join();
  done = true;
  const auto stats = srv.join();
  srv.close();
  while (auto m = monitor.receive(1000ms)) {  // what was sent after frame 90
    decoder.apply(*m);
    ++frames;
  }
  ASSERT_TRUE(play_on_at.has_value());
  // The monitor client reads frames behind a sync-mode server running flat out, so how many frames pass
  // before its command lands depends on scheduling; only that it lands after it was sent is certain.
  EXPECT_GT(*play_on_at, 40u);
  const auto ball = decoder.ball_position();
  ASSERT_TRUE(ball.has_value());
  EXPECT_NEAR(ball->x(), 2.0, 0.01);
  EXPECT_NEAR(ball->y(), 1.0, 0.01);
  const auto robots = decoder.agents();
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_NEAR(robots[0].position().x(), -3.0, 0.05);  // beamed there, no noise
  EXPECT_EQ(robots[0].side, protocol::Side::Left);
  // One frame every 2nd cycle (plus the full states after a scene change).
  EXPECT_GE(decoder.full_states(), 2u);  // at connect, when the robot appeared (and at init)
  EXPECT_NEAR(static_cast<double>(frames), static_cast<double>(stats.cycles) / 2.0, 3.0);
  EXPECT_TRUE(consecutive(agent.perceptions));
}
