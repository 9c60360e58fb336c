// Real-time mode: 20 ms wall-clock cycles, 50 cycles/s within 2% over 10 s, and a late agent does not slow
// the server down: its actions simply apply to a later cycle (issue 2, acceptance 3).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "tcp_support.hpp"

using namespace kicklab;
using namespace kicklab::server;
using namespace kicklab::server::test;
using namespace std::chrono_literals;

TEST(RealTime, HoldsFiftyCyclesPerSecondWithinTwoPercentOverTenSecondsWithAPromptAndALateAgent) {
  RunningServer srv(tcp_options(false), RunLimits{std::nullopt, 10.0, {}});
  TcpAgentResult prompt;
  std::atomic<std::size_t> late_replies{0};
  std::thread prompt_thread(
      [&] { prompt = run_tcp_agent(srv.port(), ScriptedAgentConfig{}, 100000, 2000ms); });
  std::thread late_thread([&] {
    ScriptedAgentConfig c;
    c.beam_x = -6;
    c = with_effectors(c);
    TcpClient client(srv.port());
    client.send(scripted_scene(c));
    for (std::size_t i = 0;; ++i) {
      auto p = client.receive(2000ms);
      if (!p) break;
      std::this_thread::sleep_for(30ms);  // answers every perception 1.5 cycles late
      client.send(scripted_reply(c, i));
      ++late_replies;
    }
  });
  const auto stats = srv.join();
  srv.close();
  prompt_thread.join();
  late_thread.join();
  const double rate = static_cast<double>(stats.cycles) / stats.wall_seconds;
  std::cout << "[ measure ] real time: " << stats.cycles << " cycles in " << stats.wall_seconds
            << " s = " << rate << " cycles/s\n";
  EXPECT_NEAR(rate, 50.0, 1.0);
  EXPECT_NEAR(static_cast<double>(stats.cycles), 500.0, 10.0);
  // The prompt agent got one perception per cycle, in order.
  EXPECT_GE(prompt.perceptions.size(), stats.cycles - 3);
  EXPECT_TRUE(consecutive(prompt.perceptions));
  EXPECT_GT(late_replies.load(), 200u);
}
