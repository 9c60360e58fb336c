// Full games through play_match and the kicklab binary: halves, kick-offs, GameOver, goals, replays that
// repeat byte for byte, built-in teams over TCP, external team commands and the errors of bad teams.
#include "match/match.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "match/builtin_team.hpp"
#include "match/player_processes.hpp"
#include "referee/play_mode.hpp"
#include "shared_dir.hpp"
#include "run_command.hpp"
#include "temp_file.hpp"

namespace {

using kicklab::match::MatchConfig;
using kicklab::match::MatchResult;
using kicklab::protocol::Side;
using kicklab::referee::PlayMode;
namespace fs = std::filesystem;

struct ModeChange {
  double time;
  int half;
  PlayMode mode;
};

// Records every play-mode change (with game time and half) through MatchConfig::on_cycle.
struct ModeLog {
  std::vector<ModeChange> changes;
  void attach(MatchConfig& c) {
    c.on_cycle = [this](const kicklab::referee::GameState& g) {
      if (changes.empty() || changes.back().mode != g.play_mode() || changes.back().half != g.half())
        changes.push_back({g.time(), g.half(), g.play_mode()});
    };
  }
  std::vector<PlayMode> modes() const {
    std::vector<PlayMode> out;
    for (const auto& c : changes) out.push_back(c.mode);
    return out;
  }
  const ModeChange* first(PlayMode m, int half) const {
    for (const auto& c : changes) {
      if (c.mode == m && c.half == half) return &c;
    }
    return nullptr;
  }
  std::string text() const {
    std::string out;
    for (const auto& c : changes)
      out += std::to_string(c.time) + " h" + std::to_string(c.half) + " " +
             std::string(kicklab::referee::play_mode_name(c.mode)) + "\n";
    return out;
  }
};

MatchConfig short_game(double half_time) {
  MatchConfig c;
  c.physics = kicklab::sim::PhysicsMode::Fast;
  c.rules.half_time = half_time;
  return c;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path temp_path(const std::string& name) {
  const fs::path p = kicklab::testing::unique_temp_path(name);
  fs::remove_all(p);
  return p;
}

struct ProcessOutput {
  int status = -1;
  std::string out;  // stdout and stderr
};

// Runs the kicklab binary with `args` (shell syntax), stdout and stderr together.
ProcessOutput kicklab(const std::string& args) {
  const auto r = kicklab::testing::run_command((kicklab::testing::binary_dir() / "kicklab").string() + " " + args +
                                               " 2>&1");
  return ProcessOutput{r.status, r.out};
}

// The JSON object printed on the last line that starts with '{'.
nlohmann::json last_json(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{') last = line;
  }
  return nlohmann::json::parse(last);
}

bool binary_missing() { return !fs::exists(kicklab::testing::binary_dir() / "kicklab"); }

// --- a full game ----------------------------------------------------------------------------------------

TEST(MatchFullGame, StandingTeamsPlayTwoHalvesKickedOffByLeftThenRightToGameOverAtNilNil) {
  MatchConfig c;
  c.physics = kicklab::sim::PhysicsMode::Fast;
  ModeLog log;
  log.attach(c);
  const MatchResult r = kicklab::match::play_match(c);
  EXPECT_TRUE(r.completed);
  EXPECT_NEAR(r.game_time, 600.0, 1e-6);
  EXPECT_EQ(r.score_left, 0);
  EXPECT_EQ(r.score_right, 0);
  EXPECT_TRUE(r.goals.empty());
  EXPECT_EQ(r.team_left, "stand");
  EXPECT_EQ(r.team_right, "stand2");
  // 30000 game cycles plus the kick-off delay, the half-time pause and the frames after GameOver.
  EXPECT_GT(r.cycles, 30000u);
  EXPECT_LT(r.cycles, 30200u);

  const auto* k1 = log.first(PlayMode::KickOffLeft, 1);
  const auto* b2 = log.first(PlayMode::BeforeKickOff, 2);
  const auto* k2 = log.first(PlayMode::KickOffRight, 2);
  const auto* over = log.first(PlayMode::GameOver, 2);
  ASSERT_NE(k1, nullptr) << log.text();
  ASSERT_NE(b2, nullptr) << log.text();
  ASSERT_NE(k2, nullptr) << log.text();
  ASSERT_NE(over, nullptr) << log.text();
  EXPECT_NEAR(k1->time, 0.0, 0.021);  // the clock runs in the cycle the trainer kick-off lands in
  EXPECT_NEAR(b2->time, 300.0, 0.021);
  EXPECT_NEAR(k2->time, 300.0, 0.021);
  EXPECT_NEAR(over->time, 600.0, 0.021);
  EXPECT_EQ(log.first(PlayMode::KickOffRight, 1), nullptr) << log.text();
  EXPECT_EQ(log.first(PlayMode::KickOffLeft, 2), nullptr) << log.text();
  EXPECT_EQ(log.changes.back().mode, PlayMode::GameOver);
  // Nobody touches the ball: each kick-off ends in the drop ball 15 s later (rcssserver3d.md 6.4).
  const auto* p1 = log.first(PlayMode::PlayOn, 1);
  const auto* p2 = log.first(PlayMode::PlayOn, 2);
  ASSERT_NE(p1, nullptr) << log.text();
  ASSERT_NE(p2, nullptr) << log.text();
  EXPECT_NEAR(p1->time, 15.0, 0.05);
  EXPECT_NEAR(p2->time, 315.0, 0.05);
}

// --- goals ----------------------------------------------------------------------------------------------

// The shots come after the drop ball at 15 s: goals count only in PlayOn (rcssserver3d.md 6.5).
TEST(MatchGoals, TrainerShotIntoTheRightGoalScoresForLeftAndRightKicksOffAgain) {
  MatchConfig c = short_game(30.0);
  // Beside and behind the right goalie (beamed to x = 14, y = 0), rolling into the goal.
  c.trainer_events.push_back({20.0, "(ball (pos 14.5 0.7 0.042)(vel 4 0 0))"});
  ModeLog log;
  log.attach(c);
  const MatchResult r = kicklab::match::play_match(c);
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.score_left, 1) << log.text();
  EXPECT_EQ(r.score_right, 0);
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_EQ(r.goals[0].team, Side::Left);
  EXPECT_EQ(r.goals[0].unum, 0);  // nobody touched the ball
  // 0.5 m at 4 m/s (less rolling friction): the centre crosses x = 15 about 0.13 s after the shot.
  EXPECT_GT(r.goals[0].time, 20.05);
  EXPECT_LT(r.goals[0].time, 20.4);
  const auto* goal = log.first(PlayMode::GoalLeft, 1);
  ASSERT_NE(goal, nullptr) << log.text();
  EXPECT_NEAR(goal->time, r.goals[0].time, 0.021);
  // After the goal pause (3 s) the team that conceded kicks off.
  bool right_kick_after_goal = false;
  for (const auto& m : log.changes) {
    if (m.mode == PlayMode::KickOffRight && m.half == 1 && m.time > goal->time) right_kick_after_goal = true;
  }
  EXPECT_TRUE(right_kick_after_goal) << log.text();
}

// The "dribble" team (agent/behavior/play_ball.hpp) plays the ball: its players walk to it and the kick-off
// ends at the first touch (PlayOn) within seconds; the standing side never touches it in its own kick-off.
TEST(MatchPlay, TheDribbleTeamWalksToTheBallAndKicksOff) {
  MatchConfig c = short_game(25.0);
  c.rules.single_half = true;
  c.left.strategy = "dribble";
  c.left.players = 3;
  c.right.players = 1;
  ModeLog log;
  log.attach(c);
  const MatchResult r = kicklab::match::play_match(c);
  EXPECT_TRUE(r.completed);
  const auto* play_on = log.first(PlayMode::PlayOn, 1);
  ASSERT_NE(play_on, nullptr) << "nobody touched the ball:\n" << log.text();
  // Player 3 beams to (-10, -1.5): 10 m at about 0.4 m/s after standing up and turning (measured 12.5 s with
  // the full team).
  EXPECT_LT(play_on->time, 22.0) << log.text();
  EXPECT_GT(play_on->time, 5.0) << log.text();
}

TEST(MatchGoals, ShotIntoTheLeftGoalScoresForRight) {
  MatchConfig c = short_game(20.0);
  c.rules.single_half = true;
  c.trainer_events.push_back({16.0, "(ball (pos -14.5 -0.7 0.042)(vel -4 0 0))"});
  const MatchResult r = kicklab::match::play_match(c);
  EXPECT_TRUE(r.completed);
  EXPECT_NEAR(r.game_time, 20.0, 1e-6);  // single half
  EXPECT_EQ(r.score_left, 0);
  EXPECT_EQ(r.score_right, 1);
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_EQ(r.goals[0].team, Side::Right);
  EXPECT_GT(r.goals[0].time, 16.05);
  EXPECT_LT(r.goals[0].time, 16.4);
}

// --- replays --------------------------------------------------------------------------------------------

TEST(MatchReplay, SameSeedGivesTheSameBytesAnotherSeedOthers) {
  const auto play = [](std::uint64_t seed, const std::string& name) {
    MatchConfig c = short_game(1.0);
    c.seed = seed;
    c.replay = temp_path(name);
    const MatchResult r = kicklab::match::play_match(c);
    EXPECT_TRUE(r.completed);
    EXPECT_EQ(r.replay, c.replay->string());
    return read_bytes(*c.replay);
  };
  const std::string a = play(7, "replay_a.log.gz");
  const std::string b = play(7, "replay_b.log.gz");
  const std::string other = play(8, "replay_c.log.gz");
  ASSERT_GT(a.size(), 1000u);
  // gzip magic, deflate, and a zero time stamp (bytes 4..7): nothing of the wall clock in the file.
  EXPECT_EQ(static_cast<unsigned char>(a[0]), 0x1f);
  EXPECT_EQ(static_cast<unsigned char>(a[1]), 0x8b);
  EXPECT_EQ(a.substr(4, 4), std::string(4, '\0'));
  EXPECT_TRUE(a == b) << "same seed, different replay bytes";
  EXPECT_FALSE(a == other) << "seeds 7 and 8 gave identical replays (is the noise on?)";
}

// --- JSON -----------------------------------------------------------------------------------------------

TEST(MatchJson, ResultRoundTripsThroughTheJsonOfKicklabMatch) {
  MatchResult r;
  r.team_left = "a";
  r.team_right = "b";
  r.score_left = 2;
  r.score_right = 1;
  r.goals = {{12.5, Side::Left, 9}, {100.25, Side::Right, 0}, {300.5, Side::Left, 11}};
  r.replay = "runs/x/replay.log.gz";
  r.seed = 42;
  r.cycles = 30079;
  r.game_time = 600.0;
  r.wall_s = 120.0;
  r.fouls = 3;
  r.completed = true;
  const nlohmann::json j = kicklab::match::to_json(r);
  EXPECT_EQ(j.at("goals").at(1).at("team"), "right");
  EXPECT_DOUBLE_EQ(j.at("realtime_ratio").get<double>(), 5.0);
  const MatchResult back = kicklab::match::match_result_from_json(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(kicklab::match::to_json(back), j);
  EXPECT_THROW(kicklab::match::match_result_from_json(nlohmann::json::parse(R"({"score_left": 1})")),
               nlohmann::json::exception);
}

// --- teams ----------------------------------------------------------------------------------------------

TEST(MatchTeams, UnknownStrategyIsAnErrorListingTheKnownOnes) {
  MatchConfig c = short_game(1.0);
  c.right.strategy = "dance";
  try {
    kicklab::match::play_match(c);
    FAIL() << "no error for an unknown strategy";
  } catch (const kicklab::match::TeamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'dance'"), std::string::npos) << what;
    EXPECT_NE(what.find("stand"), std::string::npos) << what;
    EXPECT_NE(what.find("wiggle"), std::string::npos) << what;
  }
}

TEST(MatchTeams, BuiltInTeamFilesAreLegalFormations) {
  for (const auto& name : kicklab::match::known_strategies()) {
    const auto team = kicklab::match::load_team(name);
    ASSERT_EQ(team.players.size(), 11u) << name;
    std::set<int> types;
    for (std::size_t k = 0; k < team.players.size(); ++k) {
      const auto& p = team.players[k];
      EXPECT_EQ(p.unum, static_cast<int>(k) + 1) << name;
      types.insert(p.robot_type);
      EXPECT_LT(p.beam_x, 0.0) << name << " #" << p.unum;
      // Outside the centre circle with room for the robot (kick-off clearing would move it otherwise).
      EXPECT_GT(std::hypot(p.beam_x, p.beam_y), 2.5) << name << " #" << p.unum;
      for (std::size_t m = 0; m < k; ++m) {
        const auto& q = team.players[m];
        EXPECT_GE(std::hypot(p.beam_x - q.beam_x, p.beam_y - q.beam_y), 2.5) << name << " #" << p.unum;
      }
    }
    EXPECT_GE(types.size(), 3u) << name;
  }
  EXPECT_GE(kicklab::match::known_strategies().size(), 2u);
}

std::string team_file(const std::string& players, const std::string& extra = {}) {
  return "behaviour = \"stand\"\n" + extra + players;
}

std::string players_of_types(const std::vector<int>& types) {
  std::string out;
  for (std::size_t k = 0; k < types.size(); ++k) {
    out += "[[player]]\nunum = " + std::to_string(k + 1) + "\ntype = " + std::to_string(types[k]) +
           "\nbeam = [-" + std::to_string(3 + k) + ".0, 0.0, 0.0]\n";
  }
  return out;
}

TEST(MatchTeams, TeamFileErrorsNameTheFileAndTheKey) {
  const auto error_of = [](const std::string& name, const std::string& text) {
    kicklab::testing::TempFile f(name, text);
    try {
      kicklab::match::load_team_file(f.path());
    } catch (const kicklab::match::TeamError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::vector<int> legal = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4};
  EXPECT_EQ(error_of("legal.toml", team_file(players_of_types(legal))), "no error");
  const std::string unknown = error_of("unknown_key.toml", team_file(players_of_types(legal), "speed = 3\n"));
  EXPECT_NE(unknown.find("unknown_key.toml"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("speed"), std::string::npos) << unknown;
  const std::string eight =
      error_of("eight.toml", team_file(players_of_types({0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3})));
  EXPECT_NE(eight.find("player[7].type"), std::string::npos) << eight;
  // Types 0 and 1 together at most 9: the 10th of them is refused.
  const std::string two_types =
      error_of("two.toml", team_file(players_of_types({0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2})));
  EXPECT_NE(two_types.find("player[9].type"), std::string::npos) << two_types;
  const std::string ten = error_of("ten.toml", team_file(players_of_types({0, 0, 0, 1, 1, 2, 2, 3, 3, 4})));
  EXPECT_NE(ten.find("10 players"), std::string::npos) << ten;
  std::string bad_beam = players_of_types(legal);
  bad_beam.replace(bad_beam.find("beam = [-3.0"), 12, "beam = [3.0");
  const std::string beam = error_of("beam.toml", team_file(bad_beam));
  EXPECT_NE(beam.find("player[0].beam"), std::string::npos) << beam;
  // An agent team's play and walk (builtin_team.hpp): only for agent teams, checked.
  const auto agent_team = [&](const std::string& extra) {
    return "behaviour = \"agent\"\n" + extra + players_of_types(legal);
  };
  EXPECT_EQ(error_of("dribble.toml", agent_team("play = \"dribble\"\nwalk_sets = [\"initial\"]\n")), "no error");
  // A team strategy of data/formations/ (issue 10).
  for (const char* strategy : {"final", "allball", "static", "defense", "boxes", "nokick"}) {
    EXPECT_EQ(error_of("team.toml", agent_team(std::string("play = \"") + strategy + "\"\n")), "no error") << strategy;
  }
  const std::string dance = error_of("dance.toml", agent_team("play = \"dance\"\n"));
  EXPECT_NE(dance.find("play"), std::string::npos) << dance;
  EXPECT_NE(dance.find("dance"), std::string::npos) << dance;
  const std::string stand_play = error_of("stand_play.toml", team_file(players_of_types(legal), "play = \"dribble\"\n"));
  EXPECT_NE(stand_play.find("only an agent team"), std::string::npos) << stand_play;
  const std::string layers = error_of("layers.toml", agent_team("walk_layers = \"no/such/dir\"\n"));
  EXPECT_NE(layers.find("walk_layers"), std::string::npos) << layers;
  EXPECT_NE(layers.find("not a folder"), std::string::npos) << layers;
  const std::string sets = error_of("sets.toml", agent_team("walk_sets = \"initial\"\n"));
  EXPECT_NE(sets.find("walk_sets"), std::string::npos) << sets;
}

// --- processes ------------------------------------------------------------------------------------------

TEST(MatchProcesses, CommandPlaceholdersAreReplacedEverywhere) {
  EXPECT_EQ(kicklab::match::substitute_player_command("run {host}:{port} -u {unum} -t {team} {unum}",
                                                      "127.0.0.1", 3100, 7, "Foo"),
            "run 127.0.0.1:3100 -u 7 -t Foo 7");
  EXPECT_EQ(kicklab::match::shell_quote("it's"), "'it'\\''s'");
}

TEST(MatchProcesses, StopAllEndsPlayersThatIgnoreTermination) {
  kicklab::match::PlayerProcesses p;
  const pid_t quiet = p.start("exit 3", "quiet");
  const pid_t stubborn = p.start("trap '' TERM; while :; do sleep 0.05; done", "stubborn");
  ASSERT_GT(quiet, 0);
  ASSERT_GT(stubborn, 0);
  const auto t0 = std::chrono::steady_clock::now();
  p.stop_all(std::chrono::milliseconds(200));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(p.running(), 0u);
  EXPECT_EQ(::kill(stubborn, 0), -1);  // SIGKILLed after two grace periods, and reaped
  EXPECT_GT(s, 0.35);
  EXPECT_LT(s, 5.0);
}

TEST(MatchPlayer, BeamsOnItsSecondPerceptionAndAgainWhenBeamingIsAllowedAgain) {
  const auto team = kicklab::match::load_team("stand");
  kicklab::match::BuiltinPlayer p(kicklab::match::player_config(team, 2, "T"));
  const auto gs = [](const std::string& mode) {
    return "(time (now 1.00))(GS (sl 0) (sr 0) (t 0.00) (pm " + mode + "))";
  };
  EXPECT_EQ(p.connect(), "(scene rsg/agent/nao/nao.rsg)");  // #2 is type 0
  EXPECT_EQ(p.act(gs("BeforeKickOff")).rfind("(init (unum 2)(teamname T))", 0), 0u);
  EXPECT_EQ(p.act(gs("BeforeKickOff")).rfind("(beam -10.00 -5.00 0.00)", 0), 0u);
  EXPECT_EQ(p.act(gs("BeforeKickOff")).find("(beam"), std::string::npos);  // once per beaming phase
  EXPECT_EQ(p.act(gs("PlayOn")).find("(beam"), std::string::npos);
  const std::string after_goal = p.act(gs("Goal_Left"));
  EXPECT_EQ(after_goal.rfind("(beam -10.00 -5.00 0.00)", 0), 0u) << after_goal;
  EXPECT_NE(after_goal.find("(he1 0.000)"), std::string::npos) << after_goal;  // stand: joints held
  EXPECT_EQ(after_goal.substr(after_goal.size() - 5), "(syn)");
  EXPECT_EQ(p.act(gs("Goal_Left")).find("(beam"), std::string::npos);
  EXPECT_EQ(p.act(gs("KickOff_Right")).find("(beam"), std::string::npos);
  EXPECT_EQ(kicklab::match::perceived_play_mode(gs("corner_kick_left")), "corner_kick_left");
  EXPECT_EQ(kicklab::match::perceived_play_mode("(time (now 1.00))"), "");
}

// --- the kicklab binary ---------------------------------------------------------------------------------

TEST(MatchBinary, BuiltInTeamsOverTcpPlayAShortGame) {
  if (binary_missing()) GTEST_SKIP() << "kicklab not built";
  const fs::path replay = temp_path("tcp.log.gz");
  const ProcessOutput r =
      kicklab("match --tcp --physics fast --half-time 1 --seed 3 --json --replay " + replay.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = last_json(r.out);
  EXPECT_TRUE(j.at("completed").get<bool>()) << r.out;
  EXPECT_NEAR(j.at("game_time").get<double>(), 2.0, 1e-6);
  EXPECT_EQ(j.at("score_left"), 0);
  EXPECT_EQ(j.at("team_left"), "stand");
  EXPECT_EQ(j.at("team_right"), "stand2");
  EXPECT_EQ(j.at("replay"), replay.string());
  EXPECT_GT(fs::file_size(replay), 1000u);
}

TEST(MatchBinary, ExternalLeftCommandIsStartedOncePerPlayerWithItsPlaceholdersReplaced) {
  if (binary_missing()) GTEST_SKIP() << "kicklab not built";
  const fs::path marks = temp_path("ext_marks");
  fs::create_directories(marks);
  const std::string kicklab_bin = (kicklab::testing::binary_dir() / "kicklab").string();
  // Each player leaves a file named after its {team} and {unum}, then plays as `kicklab player`.
  const std::string cmd = "echo {host} {port} > " + marks.string() + "/{team}-{unum}; exec " + kicklab_bin +
                          " player --host {host} --port {port} --team {team} --unum {unum} --strategy wiggle";
  const ProcessOutput r =
      kicklab("match --left-cmd " + kicklab::match::shell_quote(cmd) +
              " --left-name Ext --right stand --players 4 --physics fast --half-time 1 --json --no-replay");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = last_json(r.out);
  EXPECT_TRUE(j.at("completed").get<bool>()) << r.out;
  EXPECT_EQ(j.at("team_left"), "Ext");  // the name the players sent in init
  EXPECT_EQ(j.at("replay"), "");
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(marks)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"Ext-1", "Ext-2", "Ext-3", "Ext-4"}));
  std::ifstream in(marks / "Ext-1");
  std::string host;
  int port = 0;
  in >> host >> port;
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_GT(port, 0);
}

TEST(MatchBinary, TeamThatNeverConnectsFailsNamingItAndItsProcessesAreStopped) {
  if (binary_missing()) GTEST_SKIP() << "kicklab not built";
  const fs::path pids = temp_path("silent_pids");
  fs::create_directories(pids);
  const std::string cmd = "echo $$ > " + pids.string() + "/{unum}; exec sleep 60";
  const ProcessOutput r =
      kicklab("match --right-cmd " + kicklab::match::shell_quote(cmd) +
              " --right-name Silent --players 2 --physics fast --half-time 1 --connect-timeout 1.5 "
              "--no-replay");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("right team 'Silent': 0 of 2 players arrived within 1.5 s"), std::string::npos)
      << r.out;
  int checked = 0;
  for (const auto& e : fs::directory_iterator(pids)) {
    std::ifstream in(e.path());
    pid_t pid = 0;
    in >> pid;
    ASSERT_GT(pid, 0);
    EXPECT_EQ(::kill(pid, 0), -1) << "player process " << pid << " still runs";
    EXPECT_EQ(errno, ESRCH);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

TEST(MatchBinary, BadFlagsAndBadTeamsGiveClearErrors) {
  if (binary_missing()) GTEST_SKIP() << "kicklab not built";
  const ProcessOutput physics = kicklab("match --physics slow");
  EXPECT_NE(physics.status, 0);
  EXPECT_NE(physics.out.find("--physics"), std::string::npos) << physics.out;
  const ProcessOutput both = kicklab("match --replay x.log.gz --no-replay");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.out.find("excludes"), std::string::npos) << both.out;
  const ProcessOutput team = kicklab("match --left dance --no-replay");
  EXPECT_EQ(team.status, 1);
  EXPECT_NE(team.out.find("unknown team strategy 'dance' (known: dribble, final, kicklab, stand, wiggle"), std::string::npos)
      << team.out;
}

}  // namespace
