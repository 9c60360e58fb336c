// Issue 5's acceptance test: 11 agents started by scripts/start.sh against `kicklab server` over TCP take
// 11 distinct uniform numbers with legal robot types, beam to the kick-off formation and stand; then
// scripts/kill.sh ends exactly those processes. Watched through a monitor connection, as RoboViz would.
// Also `kicklab agent`'s own errors (bad flags, no server).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "../server/test_agents.hpp"
#include "agent/behavior/formation.hpp"
#include "process_support.hpp"
#include "protocol/monitor_decoder.hpp"
#include "referee/rules.hpp"
#include "referee/team_composition.hpp"
#include "server/scripted_agent.hpp"
#include "shared_dir.hpp"
#include "temp_file.hpp"

using namespace kicklab;
using namespace kicklab::agent_test;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

fs::path kicklab_binary() { return kicklab::testing::binary_dir() / "kicklab"; }

bool has_agent_command() {
  return fs::exists(kicklab_binary()) && shell(quoted(kicklab_binary().string()) + " agent --help").exit_code == 0;
}

const double kUprightCos = std::cos(20.0 * std::numbers::pi / 180.0);
constexpr double kStandingHeight = 0.25;   // m, torso centre (lying: below 0.12)
constexpr double kBeamTolerance = 0.2;     // m: beam noise (0.05) and settling
constexpr int kFramesPerSecond = 25;       // a monitor frame every 2nd cycle

struct Watched {
  int type = -1;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  double min_up = 1.0, min_height = 10.0, max_offset = 0.0;
};

}  // namespace

// Sync mode: a cycle once every agent has answered, so a loaded CI machine only slows the run down. Real
// time: 20 ms cycles whatever the agents do, as in a competition (a slow agent loses cycles and acts on
// the newest perception).
class StartAndKillScripts : public ::testing::TestWithParam<bool> {};

TEST_P(StartAndKillScripts, ElevenAgentsTakeNumbersAndLegalTypesBeamToTheFormationStandAndAreKilled) {
  if (!has_agent_command()) GTEST_SKIP() << kicklab_binary() << " without the agent command";
  const bool sync = GetParam();
  const fs::path dir = kicklab::testing::unique_temp_path(sync ? "start-kill-sync" : "start-kill-rt");
  fs::create_directories(dir);
  const fs::path pidfile = dir / "team.pids";

  std::vector<std::string> server_args{kicklab_binary().string(), "server", "--port", "0", "--monitor-port", "0",
                                       "--seed", "3"};
  if (sync) {
    for (const char* a : {"--sync", "--sync-skip-timeout", "20s", "--sync-drop-timeout", "40s"})
      server_args.emplace_back(a);
  }
  Child server(server_args, dir / "server.log");
  const auto ports =
      server.wait_for_output(std::regex(R"(agents on 127\.0\.0\.1:(\d+), monitors on 127\.0\.0\.1:(\d+))"), 20s);
  ASSERT_TRUE(ports) << server.output();
  const int agent_port = std::stoi((*ports)[1]);
  const auto monitor_port = static_cast<std::uint16_t>(std::stoi((*ports)[2]));

  const std::string env = "KICKLAB_BIN=" + quoted(kicklab_binary().string()) + " KICKLAB_PIDFILE=" +
                          quoted(pidfile.string()) + " KICKLAB_LOGDIR=" + quoted(dir.string());
  const fs::path scripts = kicklab::testing::source_dir() / "scripts";
  const auto started = shell(env + " " + quoted((scripts / "start.sh").string()) + " 127.0.0.1 " +
                             std::to_string(agent_port) + " Accept");
  ASSERT_EQ(started.exit_code, 0) << started.output;
  std::vector<pid_t> pids;
  {
    std::istringstream in(read_text(pidfile));
    for (pid_t p = 0; in >> p;) pids.push_back(p);
  }
  ASSERT_EQ(pids.size(), 11u) << read_text(pidfile);
  for (pid_t p : pids) EXPECT_TRUE(process_alive(p)) << p;

  // Watch: once all 11 are on the field with their numbers, give them 1 s to beam and settle, then 5 s
  // of standing.
  server::test::TcpClient monitor(monitor_port);
  protocol::MonitorDecoder decoder;
  const auto formation = agent::load_default_kickoff_formation();
  std::map<int, Watched> watched;  // by unum
  int frames_after_all_here = -1;
  const int settle = 1 * kFramesPerSecond, window = 5 * kFramesPerSecond;
  const auto give_up = std::chrono::steady_clock::now() + 60s;
  while (frames_after_all_here < settle + window && std::chrono::steady_clock::now() < give_up) {
    const auto frame = monitor.receive(5000ms);
    if (!frame) continue;
    decoder.apply(*frame);
    const auto robots = decoder.agents();
    if (frames_after_all_here < 0) {
      int here = 0;
      for (const auto& r : robots) here += r.unum && r.side == protocol::Side::Left ? 1 : 0;
      if (here == 11) frames_after_all_here = 0;
      continue;
    }
    ++frames_after_all_here;
    if (frames_after_all_here <= settle) continue;
    for (const auto& r : robots) {
      if (!r.unum) continue;
      Watched& w = watched[*r.unum];
      w.type = r.robot_type;
      w.last = r.position();
      w.min_up = std::min(w.min_up, r.torso(2, 2));
      w.min_height = std::min(w.min_height, r.position().z());
      const auto& s = formation.spot(*r.unum);
      w.max_offset = std::max(w.max_offset, std::hypot(r.position().x() - s.x, r.position().y() - s.y));
    }
  }
  ASSERT_EQ(frames_after_all_here, settle + window) << "all 11 on the field: " << (frames_after_all_here >= 0)
                                                    << "\n" << server.output();

  // 11 distinct numbers 1..11 with the types start.sh gave, which keep the league's rules.
  ASSERT_EQ(watched.size(), 11u);
  std::vector<int> types;
  const referee::RefereeRules rules;
  for (const auto& [unum, w] : watched) {
    EXPECT_GE(unum, 1);
    EXPECT_LE(unum, 11);
    EXPECT_EQ(w.type, server::kLegalTeamTypes[unum - 1]) << "unum " << unum;
    EXPECT_FALSE(referee::robot_type_refusal(types, w.type, rules)) << "unum " << unum << " type " << w.type;
    types.push_back(w.type);
    EXPECT_LT(w.max_offset, kBeamTolerance) << "unum " << unum << " last at " << w.last.transpose();
    EXPECT_GT(w.min_up, kUprightCos) << "unum " << unum;
    EXPECT_GT(w.min_height, kStandingHeight) << "unum " << unum;
  }
  EXPECT_GE(std::set<int>(types.begin(), types.end()).size(), 3u);

  // kill.sh ends exactly those PIDs and removes the file.
  const auto killed = shell(env + " " + quoted((scripts / "kill.sh").string()) + " Accept");
  EXPECT_EQ(killed.exit_code, 0) << killed.output;
  for (pid_t p : pids) EXPECT_FALSE(process_alive(p)) << p;
  EXPECT_FALSE(fs::exists(pidfile));
  EXPECT_TRUE(process_alive(server.pid()));  // not one of them
  // Each agent ended on SIGTERM with its summary line.
  for (int unum = 1; unum <= 11; ++unum) {
    const std::string log = read_text(dir / ("kicklab-Accept-" + std::to_string(unum) + ".log"));
    EXPECT_NE(log.find("perceptions"), std::string::npos) << unum << ": " << log;
    EXPECT_NE(log.find("stopped"), std::string::npos) << unum << ": " << log;
  }
  monitor.send("(killsim)");
  const auto status = server.wait(20s);
  ASSERT_TRUE(status);
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << server.output();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Modes, StartAndKillScripts, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Sync" : "RealTime"; });

TEST(StartAndKillScriptsErrors, RefuseIllegalTypesAndAMissingPidFile) {
  const fs::path scripts = kicklab::testing::source_dir() / "scripts";
  const fs::path pidfile = kicklab::testing::unique_temp_path("none.pids");
  const std::string env = "KICKLAB_BIN=/bin/true KICKLAB_PIDFILE=" + quoted(pidfile.string());
  auto r = shell(env + " KICKLAB_TYPES='0 0 0 0 0 0 0 0 1 2 3' " + quoted((scripts / "start.sh").string()) +
                 " 127.0.0.1 3100 T");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("at most 7"), std::string::npos) << r.output;
  // With 11 players, two types break "any two at most 9" before "at least 3 types" can.
  r = shell(env + " KICKLAB_TYPES='0 0 0 0 0 1 1 1 1 1 1' " + quoted((scripts / "start.sh").string()) +
            " 127.0.0.1 3100 T");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("at most 9"), std::string::npos) << r.output;
  r = shell(env + " KICKLAB_TYPES='0 1 2 3 0 1 2 3 0 1 5' " + quoted((scripts / "start.sh").string()) +
            " 127.0.0.1 3100 T");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("'5' is not 0..4"), std::string::npos) << r.output;
  r = shell(env + " " + quoted((scripts / "start.sh").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("usage"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(pidfile));
  r = shell(env + " " + quoted((scripts / "kill.sh").string()) + " T");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(pidfile.string()), std::string::npos) << r.output;
}

TEST(KicklabAgentBinary, BadFlagsAndNoServerAreClearErrors) {
  if (!has_agent_command()) GTEST_SKIP() << kicklab_binary() << " without the agent command";
  const std::string bin = quoted(kicklab_binary().string());
  auto r = shell(bin + " agent --unum 12");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--unum"), std::string::npos) << r.output;
  r = shell(bin + " agent --type 7");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--type"), std::string::npos) << r.output;
  r = shell(bin + " agent --params /nonexistent.toml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent.toml"), std::string::npos) << r.output;
  r = shell(bin + " agent --bogus");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("bogus"), std::string::npos) << r.output;
  // A free port nobody listens on.
  std::uint16_t port = 0;
  {
    asio::io_context io;
    asio::ip::tcp::acceptor acceptor(io, asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
    port = acceptor.local_endpoint().port();
  }
  r = shell(bin + " agent --host 127.0.0.1 --port " + std::to_string(port) + " --unum 3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("127.0.0.1:" + std::to_string(port)), std::string::npos) << r.output;
}

TEST(KicklabAgentBinary, PlaysAgainstKicklabServerAndPrintsASummaryWhenTheServerCloses) {
  if (!has_agent_command()) GTEST_SKIP() << kicklab_binary() << " without the agent command";
  const fs::path dir = kicklab::testing::unique_temp_path("agent-bin");
  fs::create_directories(dir);
  Child server({kicklab_binary().string(), "server", "--sync", "--port", "0", "--monitor-port", "0"},
               dir / "server.log");
  const auto ports =
      server.wait_for_output(std::regex(R"(agents on 127\.0\.0\.1:(\d+), monitors on 127\.0\.0\.1:(\d+))"), 20s);
  ASSERT_TRUE(ports) << server.output();
  Child agent({kicklab_binary().string(), "agent", "--port", (*ports)[1].str(), "--team", "Solo", "--unum", "4",
               "--type", "2", "--seed", "9"},
              dir / "agent.log");
  // 100 cycles of it, then (killsim): the server closes the connection and the agent ends.
  server::test::TcpClient monitor(static_cast<std::uint16_t>(std::stoi((*ports)[2])));
  protocol::MonitorDecoder decoder;
  int frames = 0;
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  while (frames < 50 && std::chrono::steady_clock::now() < give_up) {
    if (const auto f = monitor.receive(2000ms)) {
      decoder.apply(*f);
      if (!decoder.agents().empty() && decoder.agents()[0].unum) ++frames;
    }
  }
  ASSERT_EQ(frames, 50) << agent.output();
  monitor.send("(killsim)");
  const auto status = agent.wait(20s);
  ASSERT_TRUE(status) << agent.output();
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << agent.output();
  const std::string out = agent.output();
  EXPECT_NE(out.find("kicklab agent Solo #4 type 2"), std::string::npos) << out;
  EXPECT_NE(out.find("server closed the connection"), std::string::npos) << out;
  EXPECT_NE(out.find(" 0 malformed"), std::string::npos) << out;
  server.wait(20s);
  fs::remove_all(dir);
}
