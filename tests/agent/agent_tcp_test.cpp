// The same agent in-process and over TCP (issue 5: "identical behaviour"): with the same seeds, kicklab's
// server in sync mode over loopback gives the agent the same perceptions, so it sends the same action
// strings and the robot ends in the same pose, bit for bit. Also the TCP client's failure to connect.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "agent/tcp_client.hpp"
#include "field_harness.hpp"
#include "protocol/framing.hpp"
#include "server/server.hpp"

using namespace kicklab;
using namespace kicklab::agent_test;

namespace {

agent::AgentConfig config() {
  agent::AgentConfig c;
  c.team = "Twin";
  c.unum = 6;
  c.robot_type = 1;
  c.seed = 21;
  return c;
}

constexpr std::uint64_t kSimSeed = 5;
constexpr std::uint64_t kCycles = 200;  // 4 s: connect, init, beam, stand

}  // namespace

TEST(AgentOverTcp, BehavesExactlyAsInProcess) {
  // In-process.
  AgentOnField f(config(), kSimSeed);
  for (std::uint64_t i = 0; i < kCycles; ++i) f.sim().cycle();
  const Eigen::Isometry3d inprocess_pose = f.torso();
  const std::vector<std::string> inprocess_replies = f.player().replies;
  ASSERT_GT(inprocess_replies.size(), kCycles - 5);

  // Over TCP: kicklab's server in sync mode on a free loopback port, the agent in another thread.
  server::ServerOptions o;
  o.sync = true;
  o.agent_port = 0;
  o.monitor_port = 0;
  o.simulation = field_options(kSimSeed);
  o.handshake_timeout = std::chrono::milliseconds(10000);  // a loaded machine must not change the run
  o.sync_skip_timeout = std::chrono::milliseconds(30000);
  o.sync_drop_timeout = std::chrono::milliseconds(60000);
  server::Server server(o);
  agent::Agent tcp_agent(config());
  std::vector<std::string> tcp_replies;
  std::atomic<bool> stop{false};
  agent::ClientReport report;
  agent::ClientOptions co;
  std::atomic<std::size_t> acted{0};
  co.on_cycle = [&](std::string_view, std::string_view reply) {
    tcp_replies.emplace_back(reply);
    ++acted;
  };
  std::thread client([&] { report = agent::run_tcp_agent(tcp_agent, "127.0.0.1", server.agent_port(), co, &stop); });
  const auto stats = server.run(server::RunLimits{kCycles, 120.0, {}});
  EXPECT_EQ(stats.cycles, kCycles);
  const auto agents = server.simulation().agents();
  ASSERT_EQ(agents.size(), 1u);
  ASSERT_TRUE(agents[0].robot);
  const Eigen::Isometry3d tcp_pose = server.simulation().world().torso_pose(*agents[0].robot);
  // The last cycle's perception is on its way: let the agent answer it, as the in-process one did.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (acted.load() < inprocess_replies.size() && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  stop = true;
  client.join();
  EXPECT_EQ(report.end, "stopped");
  EXPECT_EQ(report.skipped, 0u);  // sync mode: nothing ever queues

  ASSERT_EQ(tcp_replies.size(), inprocess_replies.size());
  for (std::size_t i = 0; i < tcp_replies.size(); ++i) {
    ASSERT_EQ(tcp_replies[i], inprocess_replies[i]) << "reply " << i;
  }
  EXPECT_TRUE(tcp_pose.matrix() == inprocess_pose.matrix()) << tcp_pose.matrix() << "\nvs\n"
                                                           << inprocess_pose.matrix();
  EXPECT_EQ(tcp_agent.cycles(), f.agent().cycles());
  EXPECT_EQ(tcp_agent.lost_cycles(), 0u);
}

TEST(AgentOverTcp, ACloseByTheServerEndsTheRun) {
  server::ServerOptions o;
  o.sync = true;
  o.agent_port = 0;
  o.monitor_port = 0;
  o.simulation = field_options(1, false);
  auto server = std::make_unique<server::Server>(o);
  agent::Agent a(config());
  agent::ClientReport report;
  std::thread client([&] { report = agent::run_tcp_agent(a, "127.0.0.1", server->agent_port()); });
  server->run(server::RunLimits{50, 60.0, {}});
  server.reset();  // closes every socket
  client.join();
  EXPECT_EQ(report.end, "server closed the connection");
  EXPECT_GT(report.perceptions, 40u);
}

TEST(AgentOverTcp, ActsOnTheNewestOfQueuedPerceptionsAndCountsTheOthersAsSkipped) {
  // Real perceptions of a run, replayed by a hand-made server: one, then three at once (the agent was slow
  // in real-time mode), then one more.
  AgentOnField f(config(), kSimSeed);
  for (int i = 0; i < 60; ++i) f.sim().cycle();
  const auto& p = f.player().perceptions;
  ASSERT_GT(p.size(), 20u);

  asio::io_context io;
  asio::ip::tcp::acceptor acceptor(io, asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  agent::Agent a(config());
  std::vector<std::string> seen;
  agent::ClientOptions co;
  co.on_cycle = [&](std::string_view perception, std::string_view) { seen.emplace_back(perception); };
  agent::ClientReport report;
  std::thread client([&] { report = agent::run_tcp_agent(a, "127.0.0.1", acceptor.local_endpoint().port(), co); });
  asio::ip::tcp::socket s(io);
  acceptor.accept(s);
  protocol::FrameDecoder decoder;
  const auto next_frame = [&] {
    std::string payload;
    char buf[4096];
    while (decoder.next(payload) != protocol::FrameDecoder::Status::Frame) {
      const std::size_t n = s.read_some(asio::buffer(buf));
      decoder.feed(buf, n);
    }
    return payload;
  };
  const auto send = [&](std::initializer_list<std::size_t> which) {
    std::string bytes;
    for (std::size_t i : which) protocol::append_frame(bytes, p[i]);
    asio::write(s, asio::buffer(bytes));
  };
  EXPECT_EQ(next_frame(), "(scene rsg/agent/nao/nao_hetero.rsg 1)");
  send({10});
  EXPECT_EQ(next_frame().rfind("(init", 0), 0u);
  send({11, 12, 13});
  next_frame();
  send({14});
  next_frame();
  s.close();
  client.join();
  EXPECT_EQ(report.end, "server closed the connection");
  EXPECT_EQ(report.perceptions, 3u);
  EXPECT_EQ(report.skipped, 2u);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[1], p[13]);  // the newest of the three
  EXPECT_EQ(a.cycles(), 3u);
  EXPECT_EQ(a.lost_cycles(), 2u);  // 11 and 12 were never acted on
}

TEST(AgentOverTcp, AFailedConnectionNamesHostAndPort) {
  agent::Agent a(config());
  // A port nobody listens on: bind one, note it, close it.
  std::uint16_t port = 0;
  {
    asio::io_context io;
    asio::ip::tcp::acceptor acceptor(io, asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
    port = acceptor.local_endpoint().port();
  }
  try {
    agent::run_tcp_agent(a, "127.0.0.1", port);
    FAIL() << "connected to a closed port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(port)), std::string::npos) << e.what();
  }
}
