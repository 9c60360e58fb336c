// Sync mode over TCP with 1 and 22 agents, and byte-identical perceptions on the TCP and the in-process
// paths for the same seed (issue 2, acceptance 3).
#include <gtest/gtest.h>

#include <atomic>
#include <iostream>
#include <thread>

#include "protocol/perception.hpp"
#include "server/scripted_agent.hpp"
#include "tcp_support.hpp"

using namespace std::chrono_literals;

using namespace kicklab;
using namespace kicklab::server;
using namespace kicklab::server::test;

TEST(TcpSync, OneAgentGetsEveryPerceptionOneCycleApart) {
  constexpr std::uint64_t kCycles = 401;
  std::size_t robots = 0;  // seen by the server thread, read after join()
  RunningServer srv(tcp_options(true), RunLimits{kCycles, 60.0, [&robots](const Simulation& sim) {
                                                   robots = std::max(robots, sim.robot_count());
                                                   return false;
                                                 }});
  ScriptedAgentConfig c;
  c.behaviour = ScriptedAgentConfig::Behaviour::Wiggle;  // moving joints keep ODE busy (no auto-disable)
  const auto r = run_tcp_agent(srv.port(), c, kCycles - 2);
  const auto stats = srv.join();
  EXPECT_EQ(stats.cycles, kCycles);
  // The robot is built in cycle 1 and its first perception one step later (as rcssserver3d), in cycle 2;
  // perceptions are sent from cycle 3 on.
  ASSERT_EQ(r.perceptions.size(), kCycles - 2);
  EXPECT_NEAR(perception_time(r.perceptions.front()), 0.04, 1e-9);
  EXPECT_TRUE(consecutive(r.perceptions));
  EXPECT_EQ(robots, 1u);
  std::cout << "[ measure ] sync, 1 TCP agent (wiggle): " << stats.cycles_per_second() << " cycles/s\n";
  RecordProperty("cycles_per_second", std::to_string(stats.cycles_per_second()));
}

TEST(TcpSync, TwentyTwoAgentsEachGetEveryPerceptionAndTheirRobotsExist) {
  const auto configs = parse_inprocess_list("stand:22");
  constexpr std::uint64_t kMeasured = 100;
  RunningServer* srv_ptr = nullptr;
  std::atomic<std::uint64_t> measured_cycles{0};
  std::optional<std::uint64_t> all_in_at;
  // Run until every robot exists and has been beamed, then 100 cycles more.
  RunLimits limits{std::nullopt, 120.0, [&](const Simulation& sim) {
                     if (!all_in_at && sim.robot_count() == 22) all_in_at = sim.cycles();
                     return all_in_at && sim.cycles() >= *all_in_at + 5 + kMeasured;
                   }};
  RunningServer srv(tcp_options(true), limits);
  srv_ptr = &srv;
  std::vector<TcpAgentResult> results(configs.size());
  std::vector<std::thread> clients;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    clients.emplace_back([&, k] { results[k] = run_tcp_agent(srv_ptr->port(), configs[k], 100000); });
  }
  const auto stats = srv.join();
  EXPECT_EQ(srv.server().simulation().robot_count(), 22u);
  std::size_t left = 0;
  for (const auto& a : srv.server().simulation().agents()) left += a.side == protocol::Side::Left ? 1 : 0;
  EXPECT_EQ(left, 11u);
  srv.close();  // closes the sockets: the clients see the end
  for (auto& t : clients) t.join();
  for (std::size_t k = 0; k < results.size(); ++k) {
    EXPECT_GE(results[k].perceptions.size(), kMeasured) << "agent " << k;
    EXPECT_TRUE(consecutive(results[k].perceptions)) << "agent " << k;
    EXPECT_TRUE(results[k].closed) << "agent " << k;
  }
  (void)measured_cycles;
  std::cout << "[ measure ] sync, 22 TCP agents (stand), whole run incl. connecting: "
            << stats.cycles_per_second() << " cycles/s over " << stats.cycles << " cycles\n";
}

TEST(TcpSync, TwentyTwoAgentsCyclesPerSecond) {
  // The steady-state speed once everybody is in: a second run() on the same server.
  const auto configs = parse_inprocess_list("wiggle:22");  // every robot moving: ODE never sleeps
  auto options = tcp_options(true);
  auto server = std::make_unique<Server>(options);
  const auto port = server->agent_port();
  std::vector<std::thread> clients;
  for (const auto& c : configs) clients.emplace_back([port, c] { run_tcp_agent(port, c, 100000); });
  server->run(RunLimits{std::nullopt, 60.0,
                        [](const Simulation& sim) { return sim.robot_count() == 22 && sim.cycles() > 60; }});
  const auto stats = server->run(RunLimits{200, 60.0, {}});
  EXPECT_EQ(stats.cycles, 200u);
  EXPECT_EQ(server->simulation().robot_count(), 22u);
  std::cout << "[ measure ] sync, 22 TCP agents (wiggle): " << stats.cycles_per_second()
            << " cycles/s, ODE share " << stats.ode_seconds / stats.wall_seconds << "\n";
  server.reset();
  for (auto& t : clients) t.join();
}

TEST(TcpSync, SameSeedGivesByteIdenticalPerceptionsOverTcpAndInProcess) {
  constexpr std::uint64_t kCycles = 151;
  ScriptedAgentConfig c;
  c.behaviour = ScriptedAgentConfig::Behaviour::Wiggle;
  c.team = "Same";
  // In-process.
  auto in_opts = tcp_options(true, 77);
  in_opts.listen = false;
  Server in_server(in_opts);
  auto* recorder = new RecordingAgent(c);
  in_server.add_inprocess_agent(std::unique_ptr<InProcessAgent>(recorder));
  in_server.run(RunLimits{kCycles, 60.0, {}});
  // TCP.
  RunningServer srv(tcp_options(true, 77), RunLimits{kCycles, 60.0, {}});
  const auto r = run_tcp_agent(srv.port(), c, kCycles - 2);
  srv.join();
  ASSERT_EQ(recorder->perceptions.size(), kCycles - 2);
  ASSERT_EQ(r.perceptions.size(), kCycles - 2);
  std::size_t with_see = 0;
  for (std::size_t i = 0; i < r.perceptions.size(); ++i) {
    ASSERT_EQ(r.perceptions[i], recorder->perceptions[i]) << "perception " << i;
    with_see += r.perceptions[i].find("(See ") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(with_see, 50u);  // noisy vision included
}

TEST(TcpSync, AnActionRepliedToPerceptionTFirstShowsAtTPlus004OverTcp) {
  RunningServer srv(tcp_options(true, 3), RunLimits{40, 30.0, {}});
  TcpClient client(srv.port());
  client.send("(scene rsg/agent/nao/nao.rsg)");
  std::vector<protocol::Perception> got;
  for (int i = 0; i < 38; ++i) {  // 40 cycles: the first perception is built in cycle 2, sent in 3
    auto p = client.receive(3000ms);
    ASSERT_TRUE(p.has_value()) << i;
    got.push_back(protocol::parse_perception(*p));
    if (i == 0) {
      client.send("(init (unum 1)(teamname Lat))(syn)");
    } else if (i == 20) {
      client.send("(he1 2.0)(syn)");
    } else if (i == 21) {
      client.send("(he1 0.0)(syn)");
    } else {
      client.send("(syn)");
    }
  }
  srv.join();
  EXPECT_NEAR(got[21].joint("hj1")->angle_deg, 0.0, 0.01);  // t + 0.02: not yet
  EXPECT_NEAR(*got[22].time - *got[20].time, 0.04, 1e-9);
  EXPECT_GT(got[22].joint("hj1")->angle_deg, 1.5);  // t + 0.04: one step at 2 rad/s
  EXPECT_LT(got[22].joint("hj1")->angle_deg, 2.5);
}
