// Replays read back: a replay recorded here from a real Simulation run (two standing players, a goal driven
// through the trainer as a person at the monitor port would) is summarized and served again over TCP; the
// expected values come from the simulation's own game state at each monitor frame, not from the replay.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <zlib.h>

#include <asio.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "gzip_lines.hpp"
#include "temp_file.hpp"
#include "match/replay_reader.hpp"
#include "match/replay_server.hpp"
#include "match/replay_summary.hpp"
#include "protocol/framing.hpp"
#include "protocol/monitor_decoder.hpp"
#include "referee/play_mode.hpp"
#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"
#include "shared_dir.hpp"

namespace {

using namespace kicklab;
using protocol::Side;
namespace fs = std::filesystem;

// What the simulation itself said at every monitor frame.
struct FrameTruth {
  double time = 0.0;
  std::string mode;
  int score_left = 0;
  int score_right = 0;
};

struct Recording {
  fs::path file;
  std::vector<std::string> messages;
  std::vector<FrameTruth> truth;
};

fs::path temp_path(const std::string& name) { return kicklab::testing::unique_temp_path(name); }

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Two players (L 1 and R 1) stand; the trainer starts play, drops the ball into the right goal at t ~ 0.4 s
// and the referee gives Goal_Left, then KickOff_Right after the goal pause.
Recording record_goal_game() {
  Recording rec;
  rec.file = temp_path("replay_test_goal.log.gz");
  server::SimulationOptions o;
  o.seed = 7;
  o.noise = false;
  server::Simulation sim(o);
  for (Side side : {Side::Left, Side::Right}) {
    server::ScriptedAgentConfig c;
    c.team = side == Side::Left ? "L" : "R";
    c.unum = 1;
    c.beam_x = -3.0;
    sim.connect_inprocess(std::make_unique<server::ScriptedAgent>(c));
  }
  gzFile gz = gzopen(rec.file.c_str(), "wb");
  EXPECT_NE(gz, nullptr);
  sim.set_monitor_sink([&](const std::string& message, bool) {
    gzwrite(gz, message.data(), static_cast<unsigned>(message.size()));
    gzputc(gz, '\n');
    rec.messages.push_back(message);
    const auto& g = sim.game_state();
    rec.truth.push_back({g.time(), std::string(referee::play_mode_name(g.play_mode())), g.score(Side::Left),
                         g.score(Side::Right)});
  });
  for (int i = 0; i < 10; ++i) sim.cycle();
  sim.receive_trainer("(playMode PlayOn)");
  for (int i = 0; i < 20; ++i) sim.cycle();
  sim.receive_trainer("(ball (pos 15.2 0 0.1)(vel 0 0 0))");
  for (int i = 0; i < 220; ++i) sim.cycle();  // past the 3 s goal pause
  gzclose(gz);
  return rec;
}

class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { rec_ = new Recording(record_goal_game()); }
  static void TearDownTestSuite() {
    fs::remove(rec_->file);
    delete rec_;
  }
  static const Recording& rec() { return *rec_; }

 private:
  static Recording* rec_;
};
Recording* ReplayTest::rec_ = nullptr;

TEST_F(ReplayTest, ReaderGivesBackEveryMessage) {
  match::ReplayReader reader(rec().file);
  std::size_t n = 0;
  while (auto m = reader.next()) {
    ASSERT_LT(n, rec().messages.size());
    EXPECT_EQ(*m, rec().messages[n]) << "line " << n + 1;
    ++n;
    EXPECT_EQ(reader.line(), n);
  }
  EXPECT_EQ(n, rec().messages.size());
  EXPECT_GT(n, 100u);
}

TEST_F(ReplayTest, SummaryFindsScoreGoalTimeAndPlayModes) {
  const auto s = match::summarize_replay(rec().file);
  const auto& truth = rec().truth;
  ASSERT_FALSE(truth.empty());
  EXPECT_EQ(s.frames, truth.size());
  EXPECT_EQ(s.team_left, "L");
  EXPECT_EQ(s.team_right, "R");
  EXPECT_EQ(s.score_left, truth.back().score_left);
  EXPECT_EQ(s.score_right, truth.back().score_right);
  EXPECT_EQ(s.score_left, 1);
  EXPECT_EQ(s.score_right, 0);

  // The goal: the first frame where the simulation's left score was 1.
  double goal_time = NAN;
  for (const auto& f : truth) {
    if (f.score_left == 1) {
      goal_time = f.time;
      break;
    }
  }
  ASSERT_EQ(s.goals.size(), 1u);
  EXPECT_EQ(s.goals[0].team, Side::Left);
  EXPECT_EQ(s.goals[0].unum, 0);  // rcssserver3d's monitor stream does not say who scored
  EXPECT_NEAR(s.goals[0].time, goal_time, 1e-4);
  EXPECT_GT(s.goals[0].time, 0.2);

  // Play modes: every change the simulation went through, at the frame that first showed it.
  std::vector<match::ModeChange> expected;
  for (const auto& f : truth) {
    if (expected.empty() || expected.back().mode != f.mode) expected.push_back({f.time, f.mode});
  }
  ASSERT_EQ(s.play_modes.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(s.play_modes[i].mode, expected[i].mode) << i;
    EXPECT_NEAR(s.play_modes[i].time, expected[i].time, 1e-4) << i;
  }
  std::vector<std::string> names;
  for (const auto& m : s.play_modes) names.push_back(m.mode);
  EXPECT_EQ(names, (std::vector<std::string>{"BeforeKickOff", "PlayOn", "Goal_Left", "KickOff_Right"}));
  // Goal_Left lasts the goal pause (more than 3 s of game time) before the kick-off of the conceding team.
  EXPECT_GT(s.play_modes[3].time - s.play_modes[2].time, 3.0);
  EXPECT_LT(s.play_modes[3].time - s.play_modes[2].time, 3.2);

  ASSERT_EQ(s.halves.size(), 1u);
  EXPECT_EQ(s.halves[0].half, 1);
  EXPECT_NEAR(s.end_time, truth.back().time, 1e-4);
  EXPECT_NEAR(s.duration(), truth.back().time - truth.front().time, 1e-4);
  EXPECT_GE(s.full_states, 1u);

  const auto j = match::to_json(s);
  EXPECT_EQ(j["score_left"], 1);
  EXPECT_EQ(j["goals"][0]["team"], "left");
  EXPECT_EQ(j["play_modes"].size(), 4u);
  EXPECT_NE(match::to_text(s).find("L 1 - 0 R"), std::string::npos) << match::to_text(s);
}

TEST_F(ReplayTest, UncompressedLogGivesTheSameSummary) {
  const auto plain = temp_path("replay_test_plain.log");
  {
    std::ofstream out(plain, std::ios::binary);
    for (const auto& m : rec().messages) out << m << '\n';
  }
  const auto a = match::summarize_replay(rec().file);
  const auto b = match::summarize_replay(plain);
  EXPECT_EQ(b.frames, a.frames);
  EXPECT_EQ(b.score_left, a.score_left);
  ASSERT_EQ(b.goals.size(), a.goals.size());
  EXPECT_EQ(b.goals[0].time, a.goals[0].time);
  fs::remove(plain);
}

TEST_F(ReplayTest, TruncatedGzipIsAClearErrorNamingTheFile) {
  const std::string bytes = read_bytes(rec().file);
  ASSERT_GT(bytes.size(), 1000u);
  const auto cut = temp_path("replay_test_cut.log.gz");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    match::summarize_replay(cut);
    FAIL() << "a truncated replay was read without error";
  } catch (const match::ReplayError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(cut.string()), std::string::npos) << what;
    EXPECT_NE(what.find("truncated"), std::string::npos) << what;
    EXPECT_GT(e.line(), 1u) << what;  // the fault is past the messages that were intact
    EXPECT_LT(e.line(), rec().messages.size()) << what;
  }
  fs::remove(cut);
}

TEST_F(ReplayTest, GarbageLineIsAnErrorNamingFileAndLine) {
  auto lines = std::vector<std::string>(rec().messages.begin(), rec().messages.begin() + 5);
  lines.push_back("this is (not a monitor message");
  lines.push_back(rec().messages[5]);
  const auto bad = temp_path("replay_test_garbage.log.gz");
  kicklab::testing::write_gzip_lines(bad, lines);
  try {
    match::summarize_replay(bad);
    FAIL() << "garbage was read without error";
  } catch (const match::ReplayError& e) {
    EXPECT_EQ(e.line(), 6u) << e.what();
    EXPECT_NE(std::string(e.what()).find(bad.string() + ":6"), std::string::npos) << e.what();
  }
  fs::remove(bad);
}

TEST_F(ReplayTest, SummaryListsFoulsAndHalfChangesTheStreamCarries) {
  // The recording has neither: put a foul (index 1, type 2, left #5) and the second half into two updates.
  auto lines = rec().messages;
  const std::size_t foul_at = 60, half_at = 100;
  ASSERT_GT(lines.size(), half_at);
  ASSERT_EQ(lines[foul_at].rfind("((time ", 0), 0u) << lines[foul_at].substr(0, 40);
  lines[foul_at].insert(1, "(foul 1 2 1 5)");
  lines[half_at].insert(1, "(half 2)");
  const auto file = temp_path("replay_test_foul.log.gz");
  kicklab::testing::write_gzip_lines(file, lines);
  const auto s = match::summarize_replay(file);
  ASSERT_EQ(s.fouls.size(), 1u);
  EXPECT_NEAR(s.fouls[0].time, rec().truth[foul_at].time, 1e-4);
  EXPECT_EQ(s.fouls[0].foul.index, 1);
  EXPECT_EQ(s.fouls[0].foul.type, 2);
  EXPECT_EQ(s.fouls[0].foul.team, 1);
  EXPECT_EQ(s.fouls[0].foul.unum, 5);
  ASSERT_EQ(s.halves.size(), 2u);
  EXPECT_EQ(s.halves[1].half, 2);
  EXPECT_NEAR(s.halves[1].time, rec().truth[half_at].time, 1e-4);
  EXPECT_EQ(match::to_json(s)["fouls"][0]["team"], "left");
  fs::remove(file);
}

TEST(ReplayErrors, MissingFileAndUnterminatedLastLine) {
  EXPECT_THROW(match::summarize_replay(temp_path("no_such_replay.log.gz")), match::ReplayError);
  const auto file = temp_path("replay_test_unterminated.log");
  std::ofstream(file) << "((time 0))(RDS 0 1)()";  // no '\n': a log cut short
  try {
    match::ReplayReader r(file);
    r.next();
    FAIL() << "an unterminated line was accepted";
  } catch (const match::ReplayError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  fs::remove(file);
}

// --- serving ------------------------------------------------------------------------------------------

// A monitor: connects, optionally waits, reads frames until the server closes.
struct MonitorClient {
  std::vector<std::string> frames;
  std::string error;
  void run(std::uint16_t port, std::chrono::milliseconds delay, bool hang_up_at_once = false) {
    try {
      std::this_thread::sleep_for(delay);
      asio::io_context io;
      asio::ip::tcp::socket s(io);
      s.connect({asio::ip::make_address("127.0.0.1"), port});
      if (hang_up_at_once) return;
      protocol::FrameDecoder decoder;
      std::array<char, 65536> buf{};
      for (;;) {
        asio::error_code ec;
        const std::size_t n = s.read_some(asio::buffer(buf), ec);
        if (ec) break;
        decoder.feed(buf.data(), n);
        std::string payload;
        while (decoder.next(payload) == protocol::FrameDecoder::Status::Frame) frames.push_back(payload);
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
};

TEST_F(ReplayTest, ServeReEmitsEveryFrameFramedToAMonitor) {
  match::ReplayServeOptions o;
  o.port = 0;
  o.speed = 200.0;  // 5 s of game in ~ 30 ms
  match::ReplayServer server(rec().file, o);
  const auto port = server.port();
  ASSERT_NE(port, 0);
  MonitorClient client;
  std::thread t([&] { client.run(port, std::chrono::milliseconds(0)); });
  const auto stats = server.run();  // waits for the monitor, plays, closes
  t.join();
  EXPECT_EQ(client.error, "");
  EXPECT_EQ(stats.frames, rec().messages.size());
  ASSERT_EQ(client.frames.size(), rec().messages.size());
  for (std::size_t i = 0; i < client.frames.size(); ++i) ASSERT_EQ(client.frames[i], rec().messages[i]) << i;
  protocol::MonitorDecoder d;
  for (const auto& f : client.frames) d.apply(f);
  EXPECT_EQ(d.predicates().score_left, 1);
}

TEST_F(ReplayTest, ServeKeepsThePaceAndStartsLateMonitorsWithAFullState) {
  // At speed 10 the ~5 s recorded take ~0.5 s. A second monitor joins after 0.2 s, a third hangs up at once.
  match::ReplayServeOptions o;
  o.port = 0;
  o.speed = 10.0;
  std::vector<std::string> log;
  o.log = [&](std::string_view line) { log.emplace_back(line); };
  match::ReplayServer server(rec().file, o);
  const auto port = server.port();
  MonitorClient first, late, quitter;
  std::thread t1([&] { first.run(port, std::chrono::milliseconds(0)); });
  std::thread t2([&] { late.run(port, std::chrono::milliseconds(200)); });
  std::thread t3([&] { quitter.run(port, std::chrono::milliseconds(100), true); });
  const auto start = std::chrono::steady_clock::now();
  server.run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t1.join();
  t2.join();
  t3.join();
  const double recorded = rec().truth.back().time - rec().truth.front().time;
  // Game time stands still in BeforeKickOff: those frames take the idle step (0.04 s) each.
  std::size_t idle = 0;
  for (std::size_t i = 1; i < rec().truth.size(); ++i) idle += rec().truth[i].time == rec().truth[i - 1].time;
  const double expected = (recorded + 0.04 * static_cast<double>(idle)) / o.speed;
  EXPECT_GT(wall, 0.9 * expected);
  EXPECT_LT(wall, 1.5 * expected + 0.2);

  EXPECT_EQ(first.frames.size(), rec().messages.size());
  ASSERT_FALSE(late.frames.empty());
  EXPECT_LT(late.frames.size(), first.frames.size());
  EXPECT_NE(late.frames[0].find("(RSG 0 1)"), std::string::npos);
  // The late monitor builds the scene from its first frame and follows every update after it.
  protocol::MonitorDecoder a, b;
  for (const auto& f : first.frames) a.apply(f);
  for (const auto& f : late.frames) ASSERT_NO_THROW(b.apply(f));
  EXPECT_EQ(b.predicates().score_left, a.predicates().score_left);
  EXPECT_EQ(b.predicates().team_left, "L");
  EXPECT_EQ(b.predicates().time, a.predicates().time);
  EXPECT_EQ(b.predicates().play_mode_name(), "KickOff_Right");
  ASSERT_TRUE(b.ball_position() && a.ball_position());
  EXPECT_LT((*b.ball_position() - *a.ball_position()).norm(), 0.01);
  // The monitor that left got one log line; the others were served to the end.
  std::size_t left_lines = 0;
  for (const auto& l : log) left_lines += l.find("went away") != std::string::npos;
  EXPECT_EQ(left_lines, 1u) << ::testing::PrintToString(log);
}

TEST_F(ReplayTest, KicklabReplayPrintsTheSummaryAsJson) {
  const auto binary = kicklab::testing::binary_dir() / "kicklab";
  if (!fs::exists(binary)) GTEST_SKIP() << binary << " not built";
  if (std::system((binary.string() + " --help 2>&1 | grep -q '^  replay '").c_str()) != 0) {
    GTEST_SKIP() << "the replay subcommand is not registered in src/apps/commands.cpp yet";
  }
  const std::string cmd = binary.string() + " replay " + rec().file.string() + " --json";
  FILE* out = ::popen(cmd.c_str(), "r");
  ASSERT_NE(out, nullptr);
  std::string text;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, out)) text.append(buf, n);
  const int status = ::pclose(out);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << text;
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["score_left"], 1);
  EXPECT_EQ(j["frames"], rec().messages.size());
  ASSERT_EQ(j["goals"].size(), 1u);
  EXPECT_EQ(j["goals"][0]["team"], "left");
}

}  // namespace
