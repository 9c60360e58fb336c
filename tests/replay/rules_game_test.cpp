// Acceptance test of issue 2 item 1 on the three-agent game of ../shared/fixtures/rcssserver3d
// (rules_agent_T1/T2/O1.txt, 560 perceptions each; rules_cmds.json; rules_monitor_msgs.txt): two robots of
// team Test (left) and a type-4 robot of team Opp (right), a goal by the trainer's ball, hearing team-mates
// and opponents, players in vision, the goal pause and kick-off, kill, repos and select.
//
// Only T1's messages are recorded. T2 and O1 never move a joint (no HJ of theirs changes by more than
// 0.05 deg in the whole recording), so their messages are inferred from their own perceptions and the
// monitor: scene (T2 nao.rsg, O1 nao_hetero.rsg 4, sent so that their first perception has the recorded
// stamp, 1.30 and 1.40), init (their GS says unum 2 / Test and unum 1 / Opp), beams as the monitor shows
// them realized (rcssserver3d's beam noise was on; T1's too), the say texts one cycle pair before they are
// heard (T2 "hiFromT2" after its percept stamped 2.08, O1 "oppSays" after 2.58), O1's beam during Goal_Left
// (its FRP stops at 4.42: the beam lifted the sleeping robot) and (syn) otherwise. A beam O1 may have sent
// in PlayOn was ignored by rcssserver3d and is not replayed.
//
// Alignment: monitor frame f shows server time 0.56 + 0.04 f (frame 70 has game time 1.16, i.e. stamp 3.36);
// trainer command c of rules_cmds.json first shows in the perception stamped 0.62 + 0.04 c (PlayOn c = 40
// at 2.22, PlayOn c = 150 at 6.62, kickOff c = 230 at 9.82), so it goes with T1's reply to perception
// 2c - 33 (T1's perception k is stamped 1.24 + 0.02 k).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "protocol/monitor_decoder.hpp"
#include "replay_harness.hpp"
#include "shared_dir.hpp"

using namespace kicklab;
using namespace kicklab::replay;

namespace {

constexpr double kT1FirstStamp = 1.24;
constexpr double kMonitorFrame0 = 0.56;

int monitor_frame(double stamp) { return static_cast<int>(std::lround((stamp - kMonitorFrame0) / 0.04)); }
int t1_index(double stamp) { return static_cast<int>(std::lround((stamp - kT1FirstStamp) / 0.02)); }

// Every monitor frame's robots.
std::vector<std::vector<protocol::MonitorAgent>> monitor_robots(const std::vector<std::string>& frames) {
  protocol::MonitorDecoder d;
  std::vector<std::vector<protocol::MonitorAgent>> out;
  for (const auto& f : frames) {
    d.apply(f);
    out.push_back(d.agents());
  }
  return out;
}

// The beam that produced a robot's pose (inverse of the placement: left heading = rot - 90 deg, right team
// mirrored with heading = rot + 90 deg), from the first frame >= `from` where the robot has its number and
// stands within 10 m of the centre line (init places it at x = -+14.2 first).
std::string realized_beam(const std::vector<std::vector<protocol::MonitorAgent>>& robots, int from,
                          protocol::Side side, int unum) {
  for (std::size_t f = static_cast<std::size_t>(from); f < robots.size(); ++f) {
    for (const auto& a : robots[f]) {
      if (a.side != side || a.unum != unum || std::abs(a.torso(0, 3)) > 10.0) continue;
      const Eigen::Matrix4d& t = a.torso;
      const double heading = std::atan2(t(1, 0), t(0, 0)) * 180.0 / M_PI;
      const bool right = side == protocol::Side::Right;
      std::ostringstream s;
      s.precision(9);
      s << "(beam " << (right ? -t(0, 3) : t(0, 3)) << " " << (right ? -t(1, 3) : t(1, 3)) << " "
        << (right ? heading - 90.0 : heading + 90.0) << ")(syn)";
      return s.str();
    }
  }
  throw std::runtime_error("robot not found in the monitor frames from " + std::to_string(from));
}

// One inferred agent: its messages by own perception index.
struct InferredAgent {
  std::string label;
  std::string scene;
  double first_stamp = 0.0;
  std::map<int, std::string> replies;  // own perception index -> message; (syn) otherwise
};

struct AgentRun {
  std::vector<protocol::Perception> ours;
  std::vector<std::string> ours_text;
  std::vector<protocol::Perception> theirs;
  std::vector<std::string> theirs_text;
};

struct Game {
  AgentRun t1, t2, o1;
};

Game* play(const std::filesystem::path& dir) {
  const auto t1_sent = read_lines(dir / "rules_agent_T1.txt.sent");
  const auto commands = read_trainer_commands(dir / "rules_cmds.json");
  const auto frames = read_lines(dir / "rules_monitor_msgs.txt");
  auto* g = new Game;
  g->t1.theirs_text = read_lines(dir / "rules_agent_T1.txt");
  g->t2.theirs_text = read_lines(dir / "rules_agent_T2.txt");
  g->o1.theirs_text = read_lines(dir / "rules_agent_O1.txt");
  for (AgentRun* r : {&g->t1, &g->t2, &g->o1}) {
    for (const auto& l : r->theirs_text) r->theirs.push_back(protocol::parse_perception(l));
  }

  // Beams as realized: the first frame that shows each robot beamed (the full states sent while robots join
  // do not follow the 0.04 s grid), and O1's Goal_Left beam in the frame at 4.44 (game time 2.24).
  const auto robots = monitor_robots(frames);
  const std::string t1_beam = realized_beam(robots, 0, protocol::Side::Left, 1);
  InferredAgent t2{"127.0.0.1:40012", "(scene rsg/agent/nao/nao.rsg)", 1.30, {}};
  t2.replies[0] = "(init (unum 2)(teamname Test))";
  t2.replies[1] = realized_beam(robots, 0, protocol::Side::Left, 2);
  t2.replies[static_cast<int>(std::lround((2.08 - 1.30) / 0.02))] = "(say hiFromT2)(syn)";
  InferredAgent o1{"127.0.0.1:40013", "(scene rsg/agent/nao/nao_hetero.rsg 4)", 1.40, {}};
  o1.replies[0] = "(init (unum 1)(teamname Opp))";
  o1.replies[1] = realized_beam(robots, 0, protocol::Side::Right, 1);
  o1.replies[static_cast<int>(std::lround((2.58 - 1.40) / 0.02))] = "(say oppSays)(syn)";
  o1.replies[static_cast<int>(std::lround((4.38 - 1.40) / 0.02))] =
      realized_beam(robots, monitor_frame(4.44), protocol::Side::Right, 1);
  std::cout << "realized beams: T1 " << t1_beam << ", T2 " << t2.replies[1] << ", O1 " << o1.replies[1]
            << ", O1 in Goal_Left " << o1.replies[149] << "\n";

  std::multimap<int, std::string> trainer_at;
  for (const auto& [c, cmd] : commands) trainer_at.emplace(2 * c - 33, cmd);

  server::SimulationOptions o;
  o.seed = 7;
  o.noise = false;
  Replay rp(o);
  const auto id1 = rp.connect("127.0.0.1:40011");
  rp.sim.receive(id1, t1_sent.at(0));
  int latency = 0;  // cycles from a scene to the first perception
  std::string first;
  while (first.empty() && latency < 5) {
    rp.cycle();
    ++latency;
    auto& q = rp.inbox[id1];
    if (!q.empty()) {
      first = q.front();
      q.pop_front();
    }
  }
  if (first.empty()) throw std::runtime_error("no first perception for T1");
  std::optional<server::AgentId> id2, id3;
  // X's scene goes with T1's reply to perception j - latency, where j is T1's index of X's first stamp.
  const int t2_scene_at = t1_index(t2.first_stamp) - latency;
  const int o1_scene_at = t1_index(o1.first_stamp) - latency;

  std::string t1_text = first;
  const std::size_t n = g->t1.theirs.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (t1_text.empty()) throw std::runtime_error("no T1 perception " + std::to_string(k));
    g->t1.ours_text.push_back(t1_text);
    g->t1.ours.push_back(protocol::parse_perception(t1_text));
    auto take = [&](std::optional<server::AgentId> id, AgentRun& run) {
      if (!id) return;
      auto& q = rp.inbox[*id];
      while (!q.empty()) {
        run.ours_text.push_back(q.front());
        run.ours.push_back(protocol::parse_perception(q.front()));
        q.pop_front();
      }
    };
    take(id2, g->t2);
    take(id3, g->o1);
    if (k + 1 >= n) break;
    const int ki = static_cast<int>(k);
    for (auto [it, end] = trainer_at.equal_range(ki); it != end; ++it) rp.sim.receive_trainer(it->second);
    rp.sim.receive(id1, k == 1 ? t1_beam : t1_sent.at(k + 1));
    auto reply = [&](std::optional<server::AgentId> id, const AgentRun& run, const InferredAgent& who) {
      if (!id || run.ours.empty()) return;
      const int own = static_cast<int>(run.ours.size()) - 1;
      auto it = who.replies.find(own);
      rp.sim.receive(*id, it == who.replies.end() ? "(syn)" : it->second);
    };
    reply(id2, g->t2, t2);
    reply(id3, g->o1, o1);
    if (ki == t2_scene_at) {
      id2 = rp.connect(t2.label);
      rp.sim.receive(*id2, t2.scene);
    }
    if (ki == o1_scene_at) {
      id3 = rp.connect(o1.label);
      rp.sim.receive(*id3, o1.scene);
    }
    t1_text = rp.next(id1, 1);
  }
  // KICKLAB_REPLAY_DUMP=<prefix>: kicklab's perceptions of each agent, one a line, to <prefix>T1.txt etc.
  if (const char* d = std::getenv("KICKLAB_REPLAY_DUMP")) {
    for (auto [name, run] : {std::pair{"T1", &g->t1}, std::pair{"T2", &g->t2}, std::pair{"O1", &g->o1}}) {
      std::ofstream out(std::string(d) + name + ".txt");
      for (const auto& l : run->ours_text) out << l << "\n";
    }
  }
  return g;
}

// Per-agent comparison over the perceptions both have.
struct Diff {
  std::size_t compared = 0;
  std::size_t structure = 0, see_presence = 0, gs = 0, hear = 0, frp_presence = 0, see_names = 0;
  std::vector<long> frp_at, gs_at, hear_at, see_names_at, structure_at;
  MaxError joint, gyro, accel, landmark;
};

void note(std::vector<long>& v, std::size_t k) {
  if (v.size() < 12) v.push_back(static_cast<long>(k));
}

std::string player_name(const protocol::SeenPlayer& p) {
  std::string n = "P ";
  n.append(p.team).append(" ").append(std::to_string(p.id));
  return n;
}

Diff compare(const AgentRun& r, std::size_t from, std::size_t to) {
  Diff d;
  to = std::min({to, r.ours.size(), r.theirs.size()});
  for (std::size_t k = from; k < to; ++k) {
    const auto& a = r.ours[k];
    const auto& b = r.theirs[k];
    const long ki = static_cast<long>(k);
    ++d.compared;
    if (structure_without_forces(a) != structure_without_forces(b)) {
      ++d.structure;
      note(d.structure_at, k);
    }
    if (a.see.has_value() != b.see.has_value()) ++d.see_presence;
    const auto& ga = *a.game_state;
    const auto& gb = *b.game_state;
    if (ga.play_mode != gb.play_mode || std::abs(ga.game_time - gb.game_time) > 0.005 ||
        ga.score_left != gb.score_left || ga.score_right != gb.score_right || ga.unum != gb.unum ||
        ga.team != gb.team) {
      ++d.gs;
      note(d.gs_at, k);
    }
    bool hear_same = a.hear.size() == b.hear.size();
    for (std::size_t h = 0; hear_same && h < a.hear.size(); ++h) {
      hear_same = a.hear[h].message == b.hear[h].message && a.hear[h].team == b.hear[h].team &&
                  a.hear[h].self == b.hear[h].self &&
                  (a.hear[h].self || std::abs(a.hear[h].direction_deg - b.hear[h].direction_deg) < 1.0);
    }
    if (!hear_same) {
      ++d.hear;
      note(d.hear_at, k);
    }
    std::string fa, fb;
    for (const auto& f : a.forces) fa.append(f.name).append(" ");
    for (const auto& f : b.forces) fb.append(f.name).append(" ");
    if (fa != fb) {
      ++d.frp_presence;
      note(d.frp_at, k);
    }
    for (std::size_t j = 0; j < std::min(a.joints.size(), b.joints.size()); ++j) {
      d.joint.add(a.joints[j].angle_deg - b.joints[j].angle_deg, ki);
    }
    d.gyro.add((a.gyro->value - b.gyro->value).cwiseAbs().maxCoeff(), ki);
    d.accel.add((a.accel->value - b.accel->value).cwiseAbs().maxCoeff(), ki);
    if (a.see && b.see) {
      std::set<std::string> an, bn;
      for (const auto& x : a.see->objects) an.insert(x.name);
      for (const auto& x : b.see->objects) bn.insert(x.name);
      for (const auto& p : a.see->players) an.insert(player_name(p));
      for (const auto& p : b.see->players) bn.insert(player_name(p));
      if (an != bn) {
        ++d.see_names;
        note(d.see_names_at, k);
      }
      for (const auto& t : b.see->objects) {
        for (const auto& x : a.see->objects) {
          if (x.name == t.name && is_landmark(t.name)) d.landmark.add(x.pol.distance - t.pol.distance, ki);
        }
      }
    }
  }
  return d;
}

std::string list(const std::vector<long>& v) {
  std::string s;
  for (long x : v) s.append(" ").append(std::to_string(x));
  return s;
}

void print(const std::string& who, const Diff& d) {
  std::cout << who << ": " << d.compared << " perceptions; structure " << d.structure << list(d.structure_at)
            << "; See presence " << d.see_presence << "; GS " << d.gs << list(d.gs_at) << "; hear " << d.hear
            << list(d.hear_at) << "; FRP presence " << d.frp_presence << list(d.frp_at) << "; See names "
            << d.see_names << list(d.see_names_at) << "\n  joint " << d.joint.text() << ", GYR "
            << d.gyro.text() << ", ACC " << d.accel.text() << ", landmark distance " << d.landmark.text()
            << "\n";
}

}  // namespace

class RulesGameReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto dir = kicklab::testing::shared_file("fixtures/rcssserver3d/rules_cmds.json");
    if (!dir) return;
    game_ = play(dir->parent_path());
  }
  static void TearDownTestSuite() {
    delete game_;
    game_ = nullptr;
  }
  void SetUp() override {
    if (!game_) GTEST_SKIP() << "shared fixtures/rcssserver3d not found (KICKLAB_SHARED_DIR); skipping";
  }
  static Game* game_;
};

Game* RulesGameReplay::game_ = nullptr;

// Perception indices (T1's; T2's are 3 lower, O1's 8 lower: they joined 0.06 s and 0.16 s later).
constexpr std::size_t kT1Goal = 81;  // Goal_Left from the automatic referee (referee/referee.hpp)
constexpr std::size_t kT2Offset = 3;
constexpr std::size_t kO1Offset = 8;
constexpr std::size_t kO1Repos = 401;        // (repos (unum 1)(team Right)) lifts the sleeping O1 to z = 1.0
constexpr std::size_t kT2FirstRepeat = 396;  // T2's own index: after (kill (unum 2)(team Left)) (T1 399)
                                             // it gets its last perception (395, stamped 9.20) again

TEST_F(RulesGameReplay, EveryAgentGetsEveryPerceptionWithTheRecordedStructure) {
  EXPECT_EQ(game_->t1.ours.size(), 560u);
  EXPECT_EQ(game_->t2.ours.size(), 560u - kT2Offset);
  EXPECT_EQ(game_->o1.ours.size(), 560u - kO1Offset);
  for (const auto& [name, run] :
       {std::pair{"T1", &game_->t1}, std::pair{"T2", &game_->t2}, std::pair{"O1", &game_->o1}}) {
    const Diff d = compare(*run, 0, 10000);
    print(name, d);
    EXPECT_GT(d.compared, 550u) << name;
    EXPECT_EQ(d.structure, 0u) << name << " (HJ names of types 0 and 4, item order)" << list(d.structure_at);
    EXPECT_EQ(d.see_presence, 0u) << name;
    EXPECT_EQ(d.hear, 0u) << name << list(d.hear_at);
  }
}

TEST_F(RulesGameReplay, GameStateMatchesUntilTheGoalAndGameTimeThroughout) {
  // The automatic referee (referee/referee.hpp) reproduces the goal, the 3 s goal pause and KickOff_Right:
  // play mode and score match before the goal and over the whole game.
  for (const auto& [name, run, offset] :
       {std::tuple{"T1", &game_->t1, std::size_t{0}}, std::tuple{"T2", &game_->t2, kT2Offset},
        std::tuple{"O1", &game_->o1, kO1Offset}}) {
    const Diff before = compare(*run, 0, kT1Goal - offset);
    EXPECT_EQ(before.gs, 0u) << name << list(before.gs_at);
    const Diff whole = compare(*run, 0, 10000);
    EXPECT_EQ(whole.gs, 0u) << name << list(whole.gs_at);
    const std::size_t end = std::min(run->ours.size(), run->theirs.size());
    const std::size_t last = name == std::string("T2") ? kT2FirstRepeat : end;
    for (std::size_t k = 0; k < std::min(end, last); ++k) {
      EXPECT_NEAR(run->ours[k].game_state->game_time, run->theirs[k].game_state->game_time, 0.005)
          << name << " " << k;
      if (k + offset >= 269) {
        EXPECT_EQ(run->ours[k].game_state->play_mode, run->theirs[k].game_state->play_mode)
            << name << " " << k;
      }
    }
  }
}

TEST_F(RulesGameReplay, JointsGyroAndAccelMatchForEveryAgent) {
  // ACC from perception 5 (the init/beam ACC timing is a known difference, agent_session_test.cpp); O1 until
  // the repos (a known difference, below).
  for (const auto& [name, run, to] :
       {std::tuple{"T1", &game_->t1, std::size_t{10000}}, std::tuple{"T2", &game_->t2, kT2FirstRepeat},
        std::tuple{"O1", &game_->o1, kO1Repos}}) {
    const Diff d = compare(*run, 5, to);
    std::cout << name << " from 5: joint " << d.joint.text() << ", GYR " << d.gyro.text() << ", ACC "
              << d.accel.text() << "\n";
    EXPECT_LE(d.joint.value, 0.015) << name;
    EXPECT_LE(d.gyro.value, 0.015) << name;
    EXPECT_LE(d.accel.value, 0.03) << name;
  }
}

TEST_F(RulesGameReplay, SeeListsTheSamePlayersAndObjectsUntilTheGoal) {
  for (const auto& [name, run, offset] :
       {std::tuple{"T1", &game_->t1, std::size_t{0}}, std::tuple{"T2", &game_->t2, kT2Offset},
        std::tuple{"O1", &game_->o1, kO1Offset}}) {
    const Diff d = compare(*run, 0, kT1Goal - offset);
    const Diff all = compare(*run, 0, 10000);
    std::cout << name << ": before the goal See name sets differ " << d.see_names << ", landmark distance "
              << d.landmark.text() << "; over the whole game " << all.see_names << list(all.see_names_at)
              << ", landmark distance " << all.landmark.text() << "\n";
    EXPECT_EQ(d.see_names, 0u) << name << list(d.see_names_at);
    EXPECT_EQ(all.see_names, 0u) << name << list(all.see_names_at);
    EXPECT_LE(d.landmark.value, 0.1) << name;  // rcssserver3d's vision noise
    // O1's beam during Goal_Left (its perception 151, to (1.03, 1.00)) is honoured, as by rcssserver3d:
    // the whole game's name sets match too.
  }
}

TEST_F(RulesGameReplay, AKilledAgentGetsItsLastPerceptionAgainAndAgain) {
  const auto& t2 = game_->t2;
  ASSERT_GT(t2.ours_text.size(), kT2FirstRepeat + 10);
  const std::size_t first_repeat = kT2FirstRepeat;
  for (std::size_t k = first_repeat; k < t2.ours_text.size(); ++k) {
    EXPECT_EQ(t2.theirs_text[k], t2.theirs_text[first_repeat - 1]);
    EXPECT_EQ(t2.ours_text[k], t2.ours_text[first_repeat - 1]) << "T2 perception " << k;
  }
  EXPECT_NE(t2.ours_text[first_repeat - 2], t2.ours_text[first_repeat - 1]);
}

// T1 and T2 never send a hinge command; in rcssserver3d they keep FRP rf/lf in every perception for 11 s
// although they are auto-disabled (T2 until its kill, O1 until its Goal_Left beam lifted it), and so does
// kicklab. The automatic referee puts the game in Goal_Left as rcssserver3d did, so O1's beam there is
// honoured and O1 is compared over the whole game too.
TEST_F(RulesGameReplay, FootForcesOnTheSameCyclesForEveryAgent) {
  for (const auto& [name, run] :
       {std::pair{"T1", &game_->t1}, std::pair{"T2", &game_->t2}, std::pair{"O1", &game_->o1}}) {
    const Diff d = compare(*run, 0, 10000);
    EXPECT_GT(d.compared, 140u) << name;
    EXPECT_EQ(d.frp_presence, 0u) << name << " first at" << list(d.frp_at);
  }
}

// rcssserver3d's repos
// moves the sleeping O1 to (3.6, -10.5, 1.0) without waking it: it hangs there (ACC 9.81, no FRP) to the end.
// kicklab's robot falls 0.6 m and lands (ACC 0.01 from 402, 233.79 at 420, FRP from 419).
TEST_F(RulesGameReplay, ReposLeavesTheSleepingRobotHanging) {
  const Diff d = compare(game_->o1, kO1Repos, 10000);
  std::cout << "O1 after repos: ACC " << d.accel.text() << ", GYR " << d.gyro.text()
            << ", FRP presence differs " << d.frp_presence << "\n";
  EXPECT_LE(d.accel.value, 0.03);
  EXPECT_LE(d.gyro.value, 0.015);
  EXPECT_EQ(d.frp_presence, 0u);
}
