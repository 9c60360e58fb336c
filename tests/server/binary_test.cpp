// The `kicklab server` program: --port 0 prints the ports it picked, an agent can play, and (killsim) on the
// monitor port stops it cleanly (exit code 0).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include "shared_dir.hpp"
#include "test_agents.hpp"

using namespace kicklab::server::test;
using namespace std::chrono_literals;

TEST(KicklabServerBinary, PicksFreePortsServesAnAgentAndStopsOnKillsim) {
  const auto binary = kicklab::testing::binary_dir() / "kicklab";
  if (!std::filesystem::exists(binary)) GTEST_SKIP() << binary << " not built";
  const std::string cmd = binary.string() + " server --sync --port 0 --monitor-port 0 --no-noise 2>&1";
  FILE* out = ::popen(cmd.c_str(), "r");
  ASSERT_NE(out, nullptr);
  char line[512] = {};
  ASSERT_NE(std::fgets(line, sizeof line, out), nullptr);
  std::smatch m;
  const std::string text(line);
  ASSERT_TRUE(std::regex_search(
      text, m, std::regex(R"(agents on 127\.0\.0\.1:(\d+), monitors on 127\.0\.0\.1:(\d+))")))
      << text;
  const auto agent_port = static_cast<std::uint16_t>(std::stoi(m[1]));
  const auto monitor_port = static_cast<std::uint16_t>(std::stoi(m[2]));
  EXPECT_NE(agent_port, 0);
  EXPECT_NE(agent_port, monitor_port);
  {
    TcpClient agent(agent_port);
    agent.send("(scene rsg/agent/nao/nao.rsg)");
    std::size_t got = 0;
    for (int i = 0; i < 20; ++i) {
      auto p = agent.receive(3000ms);
      if (!p) break;
      ++got;
      agent.send(i == 0 ? "(init (unum 1)(teamname Bin))(syn)" : "(syn)");
    }
    EXPECT_EQ(got, 20u);
  }
  TcpClient monitor(monitor_port);
  monitor.send("(killsim)");
  std::string rest;
  while (std::fgets(line, sizeof line, out)) rest += line;
  const int status = ::pclose(out);
  ASSERT_TRUE(WIFEXITED(status)) << rest;
  EXPECT_EQ(WEXITSTATUS(status), 0) << rest;
}
