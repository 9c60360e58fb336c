// Bad input over TCP against a running sync-mode server (issue 2, "Bad input"): each fault gets one log
// line naming the client, the client is answered or dropped, and a well-behaved agent connected at the same
// time gets every perception in order.
#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <thread>

#include "tcp_support.hpp"

using namespace kicklab;
using namespace kicklab::server;
using namespace kicklab::server::test;
using namespace std::chrono_literals;

namespace {

ServerOptions fault_options() {
  auto o = tcp_options(true, 9);
  o.sync_skip_timeout = 300ms;
  o.sync_drop_timeout = 1000ms;
  o.silent_timeout = 500ms;
  return o;
}

// A server with one good agent (stand) that runs until `done` is set, then stops. The good agent's
// perceptions are checked by the caller through `good()`.
class FaultBench {
 public:
  FaultBench()
      : srv_(fault_options(), RunLimits{std::nullopt, 60.0, [this](const Simulation& sim) {
                                          // Runs in the server's thread between cycles: the only place the
                                          // test reads its state.
                                          cycles_ = sim.cycles();
                                          robots_ = sim.robot_count();
                                          return done_.load();
                                        }}) {
    good_thread_ =
        std::thread([this] { good_ = run_tcp_agent(srv_.port(), ScriptedAgentConfig{}, 1000000); });
    // Let the good agent get going before the bad client arrives.
    while (cycles_ < 20) std::this_thread::sleep_for(1ms);
  }
  ~FaultBench() { finish(); }
  std::uint16_t port() const { return srv_.port(); }
  std::uint64_t cycles() const { return cycles_; }
  std::size_t robots() const { return robots_; }
  // Stops the server and waits for the good agent to see the end of its connection.
  const TcpAgentResult& finish() {
    // Enough cycles for the good agent's record to mean something.
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    while (!done_ && cycles_ < 80 && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(1ms);
    }
    done_ = true;
    srv_.join();
    srv_.close();
    if (good_thread_.joinable()) good_thread_.join();
    return good_;
  }

 private:
  std::atomic<bool> done_{false};
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::size_t> robots_{0};
  RunningServer srv_;
  std::thread good_thread_;
  TcpAgentResult good_;
};

// A bad client that first behaves: scene, then answers the handshake and a few perceptions with (syn).
std::unique_ptr<TcpClient> well_started_client(std::uint16_t port, std::size_t perceptions = 8) {
  auto c = std::make_unique<TcpClient>(port);
  ScriptedAgentConfig raw;
  raw.team = "Bad";
  raw.beam_x = -8;
  raw.beam_y = 5;
  const auto config = with_effectors(raw);
  c->send(scripted_scene(config));
  for (std::size_t i = 0; i < perceptions; ++i) {
    auto p = c->receive();
    if (!p) break;
    c->send(scripted_reply(config, i));
  }
  return c;
}

// Sends `bad` (one frame), then keeps answering (syn) and returns how many perceptions came afterwards.
std::size_t answered_after(TcpClient& c, std::string_view bad, std::size_t more = 10) {
  c.send(bad);
  c.send("(syn)");
  std::size_t got = 0;
  for (std::size_t i = 0; i < more; ++i) {
    if (!c.receive(2000ms)) break;
    ++got;
    c.send("(syn)");
  }
  return got;
}

void expect_good_agent_unharmed(const TcpAgentResult& good) {
  EXPECT_GT(good.perceptions.size(), 30u);
  EXPECT_TRUE(consecutive(good.perceptions));
  EXPECT_TRUE(good.closed);  // ended by the server's end, not by a fault
}

}  // namespace

TEST(TcpFaults, MalformedSExpressionIsLoggedOnceAndTheClientAnswered) {
  LogCapture log;
  FaultBench bench;
  auto bad = well_started_client(bench.port());
  const std::string name = bad->name();
  EXPECT_EQ(answered_after(*bad, "(he1 1.0)(he2"), 10u);
  EXPECT_EQ(log.count({name}), 1u);
  bad->close();
  expect_good_agent_unharmed(bench.finish());
}

TEST(TcpFaults, UnknownEffectorIsLoggedOnceAndTheClientAnswered) {
  LogCapture log;
  FaultBench bench;
  auto bad = well_started_client(bench.port());
  const std::string name = bad->name();
  EXPECT_EQ(answered_after(*bad, "(he1 0.5)(teleport 3 4)"), 10u);
  EXPECT_EQ(log.count({name, "teleport"}), 1u);
  bad->close();
  expect_good_agent_unharmed(bench.finish());
}

TEST(TcpFaults, WrongArityAndWrongTypeAreLoggedOnceEach) {
  LogCapture log;
  FaultBench bench;
  auto bad = well_started_client(bench.port());
  const std::string name = bad->name();
  EXPECT_EQ(answered_after(*bad, "(he1 1.0 2.0)", 3), 3u);
  EXPECT_EQ(answered_after(*bad, "(he2 fast)", 3), 3u);
  EXPECT_EQ(log.count({name}), 2u);
  bad->close();
  expect_good_agent_unharmed(bench.finish());
}

TEST(TcpFaults, LengthPrefixOverOneMebibyteDropsTheClient) {
  LogCapture log;
  FaultBench bench;
  auto bad = well_started_client(bench.port());
  const std::string name = bad->name();
  bad->send_raw(std::string("\x00\x20\x00\x01", 4) + "(syn)");  // 2 MiB + 1
  EXPECT_TRUE(bad->wait_closed(3000ms));
  EXPECT_EQ(log.count({name, "1 MiB"}), 1u);
  EXPECT_EQ(log.count({name}), 1u);
  const auto& good = bench.finish();
  expect_good_agent_unharmed(good);
}

TEST(TcpFaults, BinaryGarbageInAFrameIsAnsweredRawGarbageIsDropped) {
  LogCapture log;
  FaultBench bench;
  std::mt19937_64 rng(5);
  std::string garbage(300, '\0');
  for (auto& ch : garbage) ch = static_cast<char>(rng() & 0xff);
  garbage[0] = '\x7f';  // as a length prefix: far over 1 MiB
  // Framed: the payload is nonsense, the stream is intact.
  auto framed = well_started_client(bench.port());
  const std::string framed_name = framed->name();
  EXPECT_EQ(answered_after(*framed, garbage, 5), 5u);
  EXPECT_EQ(log.count({framed_name}), 1u);
  framed->close();
  // Unframed, right after connecting (no scene yet): the stream cannot be cut into frames.
  TcpClient raw(bench.port());
  const std::string raw_name = raw.name();
  raw.send_raw(garbage);
  EXPECT_TRUE(raw.wait_closed(3000ms));
  EXPECT_EQ(log.count({raw_name}), 1u);
  expect_good_agent_unharmed(bench.finish());
}

TEST(TcpFaults, SilentConnectionNeverHoldsACycleAndIsDropped) {
  LogCapture log;
  FaultBench bench;
  TcpClient silent(bench.port());
  const std::string name = silent.name();
  const auto c0 = bench.cycles();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(silent.wait_closed(5000ms));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(waited, 0.4);               // silent_timeout 0.5 s
  EXPECT_GT(bench.cycles() - c0, 50u);  // the good agent's cycles went on meanwhile
  EXPECT_EQ(log.count({name, "no valid scene"}), 1u);
  expect_good_agent_unharmed(bench.finish());
}

TEST(TcpFaults, DisconnectInTheMiddleOfAMessageIsLoggedAndTheRobotRemoved) {
  LogCapture log;
  FaultBench bench;
  auto bad = well_started_client(bench.port());
  const std::string name = bad->name();
  for (int k = 0; k < 200 && bench.robots() != 2; ++k) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(bench.robots(), 2u);
  bad->send_raw(std::string("\x00\x00\x00\x64", 4) + "(he1 1.0)");  // 100 bytes announced, 9 sent
  std::this_thread::sleep_for(50ms);
  bad->close();
  for (int k = 0; k < 200 && bench.robots() != 1; ++k) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(bench.robots(), 1u);
  EXPECT_EQ(log.count({name, "middle of a message"}), 1u);
  expect_good_agent_unharmed(bench.finish());
}

TEST(TcpFaults, AgentThatStopsSendingSynIsSkippedThenDropped) {
  LogCapture log;
  FaultBench bench;
  auto bad = well_started_client(bench.port(), 12);  // past the handshake, then silent
  const std::string name = bad->name();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(bad->wait_closed(5000ms));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(waited, 0.9);  // dropped after sync_drop_timeout = 1 s
  EXPECT_LT(waited, 3.0);
  EXPECT_EQ(log.count({name, "no (syn)"}), 1u);
  EXPECT_EQ(log.count({name, "dropped"}), 1u);
  const auto& good = bench.finish();
  expect_good_agent_unharmed(good);
  // The stall cost the good agent one wait of about the skip timeout, not one per cycle.
  double longest = 0;
  for (std::size_t i = 1; i < good.arrivals.size(); ++i) {
    longest =
        std::max(longest, std::chrono::duration<double>(good.arrivals[i] - good.arrivals[i - 1]).count());
  }
  EXPECT_GT(longest, 0.25);
  EXPECT_LT(longest, 0.8);
}

TEST(TcpFaults, AFloodOfBadMessagesIsRateLimitedInTheLog) {
  LogCapture log;
  FaultBench bench;
  auto bad = well_started_client(bench.port());
  const std::string name = bad->name();
  for (int k = 0; k < 2000; ++k) bad->send("(((");
  bad->send("(syn)");
  EXPECT_TRUE(bad->receive(2000ms).has_value());  // still answered
  bad->close();
  expect_good_agent_unharmed(bench.finish());
  const auto lines = log.count({name});
  EXPECT_GE(lines, 1u);
  EXPECT_LE(lines, 10u);  // burst of 5 per client, plus at most the disconnect line
}
